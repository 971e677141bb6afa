"""Resilient modulus analyses: the per-cycle records that fix
servo/haversine writes (Mr of the paper's Eq. 3 is computed there, in C++,
and only read here), the cycle a test reports, the paper's Table 2,
normalised Mr (Fig. 14) and the MEPDG universal model.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Dict, Iterable, Iterator, List, Optional, Sequence, Union

import numpy as np

from .readers import MalformedFileError, Table

PathLike = Union[str, Path]
PA_KPA = 101.3  # atmospheric pressure of the MEPDG model [kPa]

# the cycle file of fix servo/haversine (docs/rig.md), in order
CYCLE_COLUMNS = ["seq", "cycle", "time_s", "q_max_Pa", "q_min_Pa", "strain_max", "strain_perm", "strain_rec",
                 "Mr_Pa", "peak_err", "rms_err", "inertial_max", "peak_gain", "perm_total", "q_target_max_Pa"]


def _data_rows(path: PathLike, names: Sequence[str], optional_last: bool = False) -> Iterator[List[float]]:
    """The numeric rows of a whitespace table with ``#`` comment lines, each
    of len(names) values (with optional_last, a row one short gets NaN for
    the last column: files written before that column existed).

    Raises
    ------
    MalformedFileError
        A row with the wrong number of values or a non-number (file, line).
    """
    with open(path) as fh:
        for k, line in enumerate(fh, start=1):
            text = line.strip()
            if not text or text.startswith("#"):
                continue
            parts = text.split()
            if optional_last and len(parts) == len(names) - 1:
                parts.append("nan")
            if len(parts) != len(names):
                raise MalformedFileError(path, k, f"{len(parts)} values, expected {len(names)} ({list(names)})")
            try:
                vals = [float(v) for v in parts]
            except ValueError as exc:
                raise MalformedFileError(path, k, f"not a number: {exc}") from None
            yield vals


def read_cycles(path: PathLike) -> Table:
    """Read a fix servo/haversine cycle file (``cycles.txt``).

    Comment lines (``#``, including ``# terminated: ...``) are skipped.  A
    test continued from a restart file appends to the same file; a cycle
    written twice (a crash between a restart file and the end of a cycle)
    is kept once, the later copy.

    Raises
    ------
    MalformedFileError
        A row with the wrong number of values or a non-number (file, line).
    """
    rows: Dict[tuple, List[float]] = {}
    for vals in _data_rows(path, CYCLE_COLUMNS, optional_last=True):
        rows[(vals[0], vals[1])] = vals
    data = np.array(list(rows.values()), float).reshape(-1, len(CYCLE_COLUMNS))
    return Table(list(CYCLE_COLUMNS), data, str(path))


HISTORY_COLUMNS = ["time_s", "seq", "cycle", "q_target_Pa", "q_Pa", "strain", "carried_confining_Pa", "eps_v", "Sr",
                   "suction_Pa", "inertial", "water_m3", "water_drift", "ruptures", "formations"]


def read_history(path: PathLike) -> np.ndarray:
    """Rows of inputs/mr_test.in's ``history.txt`` (columns HISTORY_COLUMNS).

    A test continued from a restart file appends to the file, starting again
    at the restart's programme time; the rows the interrupted run wrote after
    that time are dropped (the continued run's rows replace them).

    Raises
    ------
    MalformedFileError
        A row with the wrong number of values or a non-number (file, line).
    """
    rows: List[List[float]] = []
    for vals in _data_rows(path, HISTORY_COLUMNS):
        while rows and rows[-1][0] >= vals[0]:
            rows.pop()
        rows.append(vals)
    return np.array(rows, float).reshape(-1, len(HISTORY_COLUMNS))


def terminated(path: PathLike) -> bool:
    """True when the test was stopped by T307's permanent-strain limit."""
    with open(path) as fh:
        return any(line.startswith("# terminated") for line in fh)


@dataclass
class ReportedMr:
    """The Mr a sequence reports: T307's mean of the last five cycles when
    there are 100 or more, else the paper's fifth cycle (the last one when
    there are fewer than five, flagged ``short``)."""

    seq: int
    mr_pa: float
    cycles: int
    rule: str   # "mean_last_5", "cycle_5" or "short"


def reported_mr(cycles: Table) -> List[ReportedMr]:
    """One :class:`ReportedMr` per sequence, in the file's order."""
    out = []
    seqs = cycles["seq"]
    for s in dict.fromkeys(seqs.tolist()):
        sel = seqs == s
        mr, cyc = cycles["Mr_Pa"][sel], cycles["cycle"][sel]
        order = np.argsort(cyc)
        mr, n = mr[order], int(sel.sum())
        if n >= 100:
            out.append(ReportedMr(int(s), float(np.mean(mr[-5:])), n, "mean_last_5"))
        elif n >= 5:
            out.append(ReportedMr(int(s), float(mr[4]), n, "cycle_5"))
        else:
            out.append(ReportedMr(int(s), float(mr[-1]), n, "short"))
    return out


def table2(records: Iterable[Dict[str, float]]) -> List[Dict[str, float]]:
    """The paper's Table 2: largest and smallest Mr over the saturations
    for each deviator stress.

    Parameters
    ----------
    records : iterable of dict
        ``summary.json`` ``mr`` records with ``sigma_d_kPa`` and ``Mr_MPa``.

    Returns
    -------
    list of dict
        ``sigma_d_kPa``, ``Mr_max_MPa``, ``Mr_min_MPa``, ``n``, sorted by
        deviator stress.
    """
    by: Dict[float, List[float]] = {}
    for r in records:
        by.setdefault(round(float(r["sigma_d_kPa"]), 6), []).append(float(r["Mr_MPa"]))
    return [{"sigma_d_kPa": d, "Mr_max_MPa": max(v), "Mr_min_MPa": min(v), "n": len(v)} for d, v in sorted(by.items())]


def normalised_mr(mr: Sequence[float]) -> np.ndarray:
    """Mr scaled to [0, 1] by its largest and smallest values (the paper's
    Fig. 14: (Mr - Mr_min) / (Mr_max - Mr_min)); all zeros when they are equal."""
    mr = np.asarray(mr, float)
    span = mr.max() - mr.min()
    return (mr - mr.min()) / span if span > 0 else np.zeros_like(mr)


def mepdg_fit(sigma3_kpa: Sequence[float], sigma_d_kpa: Sequence[float], mr_kpa: Sequence[float]) -> Dict[str, float]:
    """Fit the MEPDG universal model (NCHRP 1-37A):

    ``Mr = k1 pa (theta / pa)^k2 (tau_oct / pa + 1)^k3``, ``theta = sigma1 +
    2 sigma3 = sigma_d + 3 sigma3`` (triaxial), ``tau_oct = sqrt(2)/3
    sigma_d``, ``pa`` = 101.3 kPa.  Linear least squares in logarithms.

    Returns
    -------
    dict
        ``k1``, ``k2``, ``k3``, ``r2`` (of log Mr), ``rmse_rel`` (of Mr),
        ``points``.

    Raises
    ------
    ValueError
        Fewer than three stress states, or states that do not determine
        k2 and k3 (rank-deficient).
    """
    s3 = np.asarray(sigma3_kpa, float)
    sd = np.asarray(sigma_d_kpa, float)
    mr = np.asarray(mr_kpa, float)
    if mr.size < 3:
        raise ValueError(f"the MEPDG model has three parameters: need at least 3 stress states, got {mr.size}")
    theta = sd + 3.0 * s3
    tau = np.sqrt(2.0) / 3.0 * sd
    A = np.c_[np.ones_like(mr), np.log(theta / PA_KPA), np.log(tau / PA_KPA + 1.0)]
    y = np.log(mr / PA_KPA)
    if np.linalg.matrix_rank(A) < 3:
        raise ValueError("the stress states do not determine k2 and k3 (vary the deviator or the confining stress)")
    coef, *_ = np.linalg.lstsq(A, y, rcond=None)
    fitted = A @ coef
    ss = float(np.sum((y - y.mean()) ** 2))
    r2 = 1.0 - float(np.sum((y - fitted) ** 2)) / ss if ss > 0 else 1.0
    rel = np.exp(fitted - y) - 1.0
    return {"k1": float(np.exp(coef[0])), "k2": float(coef[1]), "k3": float(coef[2]), "r2": r2,
            "rmse_rel": float(np.sqrt(np.mean(rel ** 2))), "points": int(mr.size)}


def mepdg_mr(k1: float, k2: float, k3: float, sigma3_kpa, sigma_d_kpa) -> np.ndarray:
    """Mr [kPa] of the MEPDG universal model at the given stresses."""
    s3 = np.asarray(sigma3_kpa, float)
    sd = np.asarray(sigma_d_kpa, float)
    return k1 * PA_KPA * ((sd + 3 * s3) / PA_KPA) ** k2 * (np.sqrt(2) / 3 * sd / PA_KPA + 1) ** k3


def plot_mr(cycles: Table, path: PathLike, history: Optional[PathLike] = None) -> Path:
    """Mr per cycle for each sequence and, with the deck's ``history.txt``,
    the stress-strain loops of every cycle (the paper's Figs. 13 and Eq. 3)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = 2 if history is not None else 1
    fig, ax = plt.subplots(1, n, figsize=(6 * n, 4), squeeze=False)
    ax = ax[0]
    for s in dict.fromkeys(cycles["seq"].tolist()):
        sel = cycles["seq"] == s
        ax[0].plot(cycles["cycle"][sel], cycles["Mr_Pa"][sel] / 1e6, "o-", label=f"sequence {int(s)}")
    ax[0].set_xlabel("cycle")
    ax[0].set_ylabel("Mr (MPa)")
    ax[0].legend()
    if history is not None:
        h = read_history(history)
        # time seq cycle q_target q strain ...
        for s in np.unique(h[:, 1]):
            for c in np.unique(h[(h[:, 1] == s) & (h[:, 2] > 0), 2]):
                sel = (h[:, 1] == s) & (h[:, 2] == c)
                ax[1].plot(100 * h[sel, 5], h[sel, 4] / 1e3, "-", lw=0.8)
        ax[1].set_xlabel("axial strain (%)")
        ax[1].set_ylabel("deviator stress (kPa)")
        ax[1].set_title("stress-strain loops")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
