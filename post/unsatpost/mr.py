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

from .readers import Table, read_titled

PathLike = Union[str, Path]
PA_KPA = 101.3  # atmospheric pressure of the MEPDG model [kPa]

# the cycle file of fix servo/haversine (docs/rig.md Sec. 4), read by name
# from its title; the last column is absent from files written before it existed
CYCLE_COLUMNS = ["seq", "cycle", "time_s", "q_max_Pa", "q_min_Pa", "strain_max", "strain_perm", "strain_rec",
                 "Mr_Pa", "peak_err", "rms_err", "inertial_max", "peak_gain", "perm_total"]
CYCLE_OPTIONAL = ["q_target_max_Pa"]


def read_cycles(path: PathLike) -> Table:
    """Read a fix servo/haversine cycle file (``cycles.txt``), its columns
    by the names of its title line (:func:`unsatpost.readers.read_titled`).

    Comment lines (``#``, including ``# terminated: ...``) are skipped.  A
    test continued from a restart file appends to the same file; a cycle
    written twice (a crash between a restart file and the end of a cycle)
    is kept once, the later copy.

    Raises
    ------
    MalformedFileError
        No title, a column missing from it, a row with the wrong number of
        values or a non-number (file, line).
    """
    t = read_titled(path, CYCLE_COLUMNS, CYCLE_OPTIONAL)
    rows: Dict[tuple, np.ndarray] = {}
    for r, s, c in zip(t.data, t["seq"], t["cycle"]):
        rows[(s, c)] = r
    data = np.array(list(rows.values()), float).reshape(-1, len(t.columns))
    return Table(t.columns, data, str(path))


# the columns of inputs/mr_test.in's history.txt the package reads, by name
# (the names of the fixes' outputs they come from: docs/rig.md, docs/fix_unsat_water.md)
HISTORY_COLUMNS = ["time_s", "seq", "cycle", "q_target_Pa", "q_Pa", "strain", "carried_confining_Pa", "eps_v", "Sr",
                   "suction_Pa", "inertial", "total_water_m3", "water_drift", "ruptures", "formations"]


def read_history(path: PathLike) -> Table:
    """Rows of inputs/mr_test.in's ``history.txt``, the columns
    HISTORY_COLUMNS by the names of its title line.

    A test continued from a restart file appends to the file (its title
    again, then rows starting at the restart's programme time); the rows the
    interrupted run wrote after that time are dropped (the continued run's
    rows replace them).

    Raises
    ------
    MalformedFileError
        No title, a column missing from it, a row with the wrong number of
        values or a non-number (file, line).
    """
    t = read_titled(path, HISTORY_COLUMNS)
    times = t["time_s"]
    keep: List[int] = []
    for k, time in enumerate(times):
        while keep and times[keep[-1]] >= time:
            keep.pop()
        keep.append(k)
    return Table(t.columns, t.data[keep], str(path))


def cycle_loops(history: Table) -> Iterator[tuple]:
    """The stress-strain loop of every loading cycle of a history, in order:
    (sequence, cycle, axial strain [-], deviator [Pa]) arrays of its rows."""
    seq, cyc = history["seq"], history["cycle"]
    for s in dict.fromkeys(seq.tolist()):
        for c in dict.fromkeys(cyc[(seq == s) & (cyc > 0)].tolist()):
            sel = (seq == s) & (cyc == c)
            yield int(s), int(c), history["strain"][sel], history["q_Pa"][sel]


def terminated(path: PathLike) -> bool:
    """True when the test was stopped by T307's permanent-strain limit."""
    with open(path) as fh:
        return any(line.startswith("# terminated") for line in fh)


@dataclass
class ReportedMr:
    """The Mr a sequence reports: T307's mean of the last five cycles when
    there are 100 or more, else the paper's fifth cycle (the last one when
    there are fewer than five, flagged ``short``).  The sequence a T307
    permanent-strain stop cut (the last of a stopped test) is flagged
    ``stopped``, with its last cycle's Mr: a specimen in failure, whose Mr
    is not a resilient modulus (T307 reports none for it), so Table 2 and
    the trends of the report leave it out."""

    seq: int
    mr_pa: float
    cycles: int
    rule: str   # "mean_last_5", "cycle_5", "short" or "stopped"


def reported_mr(cycles: Table, stopped: bool = False) -> List[ReportedMr]:
    """One :class:`ReportedMr` per sequence, in the file's order.

    Parameters
    ----------
    cycles : Table
        A cycle file (:func:`read_cycles`).
    stopped : bool
        The test was stopped by T307's permanent-strain limit
        (:func:`terminated` of the file): its last sequence is ``stopped``.
    """
    out = []
    seqs = cycles["seq"]
    order_of_seqs = list(dict.fromkeys(seqs.tolist()))
    for k, s in enumerate(order_of_seqs):
        sel = seqs == s
        mr, cyc = cycles["Mr_Pa"][sel], cycles["cycle"][sel]
        order = np.argsort(cyc)
        mr, n = mr[order], int(sel.sum())
        if stopped and k == len(order_of_seqs) - 1:  # the sequence the stop cut
            out.append(ReportedMr(int(s), float(mr[-1]), n, "stopped"))
        elif n >= 100:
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
        for _, _, strain, q in cycle_loops(read_history(history)):
            ax[1].plot(100 * strain, q / 1e3, "-", lw=0.8)
        ax[1].set_xlabel("axial strain (%)")
        ax[1].set_ylabel("deviator stress (kPa)")
        ax[1].set_title("stress-strain loops")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
