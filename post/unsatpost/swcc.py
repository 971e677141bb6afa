"""Wetting series and soil-water characteristic curve (SWCC).

Reads the thermo rows written by ``inputs/swcc_series.in`` (one per neck
ratio N), tabulates Sr, suction and the meniscus/bulk split, and fits the
5th-order polynomial Sr(N) of the paper's Eq. (2) for the packing at hand.
The paper's printed coefficients give Sr = 14.5 at N = 0.62, not the 40 %
its text states (docs/model.md), so the form is refitted, not reused.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Union

import numpy as np

from .readers import MalformedFileError, Table, read_thermo

# thermo columns of inputs/swcc_series.in, in order (after Step)
SERIES_COLUMNS = ["N", "Sr", "bridges", "meniscus_bonds", "bulk_bonds", "meniscus_water_m3", "bulk_water_m3",
                  "bridge_water_m3", "suction_Pa", "triangles", "clusters", "largest_cluster", "void_volume_m3",
                  "water_once_m3", "overlap_m3", "voxel_water_m3", "voxel_void_m3", "Sr_once"]

SERIES_FIRST = "f_water[21]"  # the header name of N, the series' first column

#: Sr / Sr_once above this: the bridges overlap so much that the pendular
#: (pairwise) model is outside its range; the report flags such points.
PENDULAR_RATIO_LIMIT = 1.2


def outside_pendular(sr: float, sr_once: float) -> bool:
    """True where the summed Sr exceeds the water counted once by more than
    ``PENDULAR_RATIO_LIMIT`` (the pendular model outside its range)."""
    return bool(sr_once > 0 and sr > PENDULAR_RATIO_LIMIT * sr_once)


# paper's Eq. (2): Sr = 7.6N^5 - 28.9N^4 + 36.7N^3 + 18.2N^2 + 4.2N - 0.3 (as printed)
PAPER_EQ2 = (7.6, -28.9, 36.7, 18.2, 4.2, -0.3)


@dataclass
class Series:
    """One wetting series: a row per neck ratio."""

    table: Table

    def __getitem__(self, name: str) -> np.ndarray:
        return self.table[name]

    @property
    def meniscus_fraction(self) -> np.ndarray:
        w = self["meniscus_water_m3"] + self["bulk_water_m3"]
        return np.divide(self["meniscus_water_m3"], w, out=np.zeros_like(w), where=w > 0)

    @property
    def bulk_fraction(self) -> np.ndarray:
        return 1.0 - self.meniscus_fraction

    def records(self) -> List[Dict[str, float]]:
        """summary.json ``swcc`` records: N, Sr and Sr_once (per cent), suction (kPa), fractions.

        ``Sr`` is the paper's (summed bridge volumes over the void volume),
        ``Sr_once`` counts the water once where bridges overlap; ``outside_range``
        marks the points where Sr / Sr_once exceeds ``PENDULAR_RATIO_LIMIT``.
        """
        return [{"N": float(n), "Sr": float(100 * s), "Sr_once": float(100 * so), "suction_kPa": float(p / 1000),
                 "meniscus_fraction": float(m), "bulk_fraction": float(b), "outside_range": outside_pendular(s, so)}
                for n, s, so, p, m, b in zip(self["N"], self["Sr"], self["Sr_once"], self["suction_Pa"],
                                             self.meniscus_fraction, self.bulk_fraction)]


def read_series(log: Union[str, Path]) -> Series:
    """Read the wetting series from the log of ``inputs/swcc_series.in``.

    Raises
    ------
    MalformedFileError
        If a thermo block does not have the series' columns.
    """
    rows = []
    for block in read_thermo(log):
        # a series row starts with N (f_water[21]); other blocks (a set-up
        # 'run 0' reading sizes off a specimen) are not part of the series
        # (LIGGGHTS prints 'f_water[21]' cut to 'water[21')
        if len(block.columns) < 2 or block.columns[1] not in (SERIES_FIRST, SERIES_FIRST[2:10]):
            continue
        if len(block.columns) != 1 + len(SERIES_COLUMNS):
            raise MalformedFileError(log, 0, f"thermo block with {len(block.columns)} columns, expected "
                                             f"{1 + len(SERIES_COLUMNS)} (Step + {SERIES_COLUMNS})")
        rows.append(block.data[-1, 1:])
    if not rows:
        raise MalformedFileError(log, 0, f"no wetting-series thermo block (a header starting 'Step {SERIES_FIRST}')")
    return Series(Table(list(SERIES_COLUMNS), np.asarray(rows), str(log)))


def fit_sr_polynomial(N: np.ndarray, Sr: np.ndarray, degree: int = 5) -> Dict[str, object]:
    """Least-squares polynomial Sr(N), the form of the paper's Eq. (2).

    Parameters
    ----------
    N, Sr : array_like
        Neck ratios and degrees of saturation (per cent, as in the paper).
    degree : int
        Polynomial degree (5 as in Eq. 2).

    Returns
    -------
    dict
        ``coefficients`` (highest power first, like Eq. 2), ``rmse`` and
        ``max_abs_residual`` (per cent points), ``r2``.
    """
    N = np.asarray(N, float)
    Sr = np.asarray(Sr, float)
    if N.size < degree + 1:
        raise ValueError(f"need at least {degree + 1} points for a degree-{degree} fit, got {N.size}")
    coef = np.polyfit(N, Sr, degree)
    res = Sr - np.polyval(coef, N)
    ss = float(np.sum((Sr - Sr.mean()) ** 2))
    return {"coefficients": [float(c) for c in coef], "rmse": float(np.sqrt(np.mean(res ** 2))),
            "max_abs_residual": float(np.max(np.abs(res))), "r2": 1.0 - float(np.sum(res ** 2)) / ss if ss else 1.0}


def plot_series(series: Series, fit: Dict[str, object], path: Union[str, Path]) -> Path:
    """Three panels: Sr(N) with the fit, the SWCC (Sr against suction), and
    meniscus/bulk water against Sr (paper Figs. 9 and 12)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    N, Sr = series["N"], 100 * series["Sr"]
    fig, ax = plt.subplots(1, 3, figsize=(14, 4))
    nn = np.linspace(N.min(), N.max(), 200)
    ax[0].plot(N, Sr, "o", label="DEM")
    ax[0].plot(nn, np.polyval(fit["coefficients"], nn), "-", label=f"5th-order fit (rmse {fit['rmse']:.2g})")
    ax[0].plot(nn, np.polyval(PAPER_EQ2, nn), ":", label="paper Eq. (2) as printed")
    ax[0].set_xlabel("neck ratio N")
    ax[0].set_ylabel("Sr (%)")
    ax[0].legend()
    draw_swcc(ax[1], series)
    ax[2].plot(Sr, 100 * series.meniscus_fraction * series["Sr"], "o-", label="meniscus water")
    ax[2].plot(Sr, 100 * series.bulk_fraction * series["Sr"], "s-", label="bulk water")
    ax[2].set_xlabel("Sr (%)")
    ax[2].set_ylabel("water / void volume (%)")
    ax[2].legend()
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def draw_swcc(ax, series: Series, vg: Optional[Dict[str, float]] = None,
              ae: Optional[Dict[str, float]] = None) -> None:
    """The SWCC panel: Sr against the mean suction at every wetting point.

    The suction axis is symmetric-logarithmic (linear within 0.01 kPa of
    zero), so the points of negative mean suction (convex toroidal menisci
    at large neck ratios, docs/model.md Sec. 5) are drawn beside the rest;
    they are marked apart.  With ``vg`` (:func:`fit_van_genuchten`) the fit
    is drawn over the positive suctions, with ``ae`` the air-entry and
    residual suctions as vertical lines.
    """
    s = series["suction_Pa"] / 1000
    Sr = 100 * series["Sr"]
    pos = s > 0
    ax.plot(s, Sr, "-", color="0.7", lw=0.8)
    ax.plot(s[pos], Sr[pos], "o", label="DEM (mean suction)")
    if (~pos).any():
        ax.plot(s[~pos], Sr[~pos], "x", color="C3", label=f"mean suction <= 0 ({int((~pos).sum())} points)")
    if vg and pos.any():
        ss = np.logspace(np.log10(s[pos].min()), np.log10(s[pos].max()), 200)
        ax.plot(ss, 100 * van_genuchten(ss, vg["alpha_per_kPa"], vg["n"], vg["sr_res"], vg["sr_sat"]), "-",
                label=f"van Genuchten (R2 {vg['r2']:.3f})")
    for key, lab in (("air_entry_kPa", "air entry"), ("residual_suction_kPa", "residual")):
        if ae and ae.get(key):
            ax.axvline(ae[key], ls=":", color="grey")
            ax.text(ae[key], 0.5, lab, rotation=90, fontsize=8, transform=ax.get_xaxis_transform())
    ax.set_xscale("symlog", linthresh=0.01)
    ax.axvline(0.0, color="k", lw=0.5)
    ax.set_xlabel("mean suction (kPa; symmetric log, linear within 0.01)")
    ax.set_ylabel("Sr (%)")
    ax.set_title("SWCC")
    ax.legend(fontsize=8)


# ---------------------------------------------------------------------------
# van Genuchten fit, air-entry value, residual state, suction stress
# ---------------------------------------------------------------------------

def van_genuchten(s: np.ndarray, alpha: float, n: float, sr_res: float, sr_sat: float = 1.0) -> np.ndarray:
    """van Genuchten (1980) SWCC, Sr as a fraction.

    ``Sr = Sr_res + (Sr_sat - Sr_res) [1 + (alpha s)^n]^(-m)``, ``m = 1 - 1/n``.

    Parameters
    ----------
    s : array_like
        Suction [kPa] (>= 0).
    alpha : float
        Inverse of the suction scale [1/kPa] (> 0).
    n : float
        Pore-size exponent [-] (> 1).
    sr_res, sr_sat : float
        Residual and saturated degree of saturation [-].
    """
    s = np.asarray(s, float)
    m = 1.0 - 1.0 / n
    return sr_res + (sr_sat - sr_res) * (1.0 + (alpha * np.clip(s, 0.0, None)) ** n) ** (-m)


def fit_van_genuchten(s_kpa: np.ndarray, sr: np.ndarray, sr_sat: float = 1.0) -> Dict[str, float]:
    """Least-squares van Genuchten fit of an SWCC (Sr as a fraction).

    Fits ``alpha`` [1/kPa], ``n`` [-] and ``sr_res`` [-] with ``Sr_sat``
    fixed (1 by default), parametrised as ``log alpha``, ``log(n - 1)`` and
    a logistic ``sr_res`` so that alpha > 0, n > 1 and 0 < sr_res < sr_sat
    hold; Levenberg-Marquardt (``scipy.optimize.least_squares``); only points
    with a positive suction are used.

    Returns
    -------
    dict
        ``alpha_per_kPa``, ``n``, ``m``, ``sr_res``, ``sr_sat``, ``rmse``
        (in Sr, a fraction), ``r2`` and ``points``.

    Raises
    ------
    ValueError
        Fewer than four points with a positive suction.
    """
    s = np.asarray(s_kpa, float)
    y = np.asarray(sr, float)
    keep = s > 0
    s, y = s[keep], y[keep]
    if s.size < 4:
        raise ValueError(f"a van Genuchten fit needs at least 4 points with suction > 0, got {s.size}")
    # start: alpha from the suction at half the Sr range, n = 2, sr_res = min(Sr)
    half = 0.5 * (y.max() + y.min())
    s_half = float(np.exp(np.interp(half, y[np.argsort(y)], np.log(s[np.argsort(y)]))))
    # sr_res = sr_sat / (1 + exp(-p2)) keeps 0 < sr_res < sr_sat
    r0 = min(max(0.5 * float(y.min()), 1e-6), 0.5 * sr_sat)
    p0 = np.array([np.log(1.0 / s_half), np.log(1.0), np.log(r0 / (sr_sat - r0))])

    def unpack(p: np.ndarray):
        # (the logistic function as 0.5 (1 + tanh(p/2)): no overflow for any p)
        return float(np.exp(p[0])), 1.0 + float(np.exp(p[1])), sr_sat * 0.5 * (1.0 + float(np.tanh(0.5 * p[2])))

    def res(p: np.ndarray) -> np.ndarray:
        a, n, r = unpack(p)
        return van_genuchten(s, a, n, r, sr_sat) - y

    from scipy.optimize import least_squares

    p = least_squares(res, p0, method="lm", xtol=1e-12, ftol=1e-12, gtol=1e-12).x
    r = res(p)
    ss = float(np.sum((y - y.mean()) ** 2))
    alpha, n, sr_res = unpack(p)
    return {"alpha_per_kPa": alpha, "n": n, "m": 1.0 - 1.0 / n, "sr_res": sr_res,
            "sr_sat": float(sr_sat), "rmse": float(np.sqrt(np.mean(r ** 2))),
            "r2": 1.0 - float(np.sum(r ** 2)) / ss if ss > 0 else 1.0, "points": int(s.size)}


def air_entry_and_residual(fit: Dict[str, float]) -> Dict[str, float]:
    """Air-entry value and residual state of a fitted van Genuchten SWCC.

    The graphical construction on the semi-logarithmic SWCC (Vanapalli et
    al. 1998; Fredlund and Xing 1994): the tangent at the inflection point of
    Sr against log10 s meets the line Sr = Sr_sat at the air-entry suction
    and the line Sr = Sr_res at the residual suction.  For van Genuchten
    the inflection point is at ``(alpha s_i)^n = 1/m`` (d2 Sr / d(ln s)^2 = 0).

    Returns
    -------
    dict
        ``air_entry_kPa``, ``residual_suction_kPa``, ``sr0`` (the residual
        degree of saturation Sr_res, a fraction), ``inflection_kPa``,
        ``inflection_sr`` and ``slope_per_decade`` (d Sr / d log10 s there).
    """
    a, n, m = fit["alpha_per_kPa"], fit["n"], fit["m"]
    sr_res, sr_sat = fit["sr_res"], fit["sr_sat"]
    si = (1.0 / m) ** (1.0 / n) / a
    x = (a * si) ** n
    sri = sr_res + (sr_sat - sr_res) * (1.0 + x) ** (-m)
    # d Sr / d ln s = -(Sr_sat - Sr_res) m n x (1 + x)^(-m-1)
    dln = -(sr_sat - sr_res) * m * n * x * (1.0 + x) ** (-m - 1.0)
    slope10 = dln * np.log(10.0)
    aev = si * 10 ** ((sr_sat - sri) / slope10)
    res_s = si * 10 ** ((sr_res - sri) / slope10)
    return {"air_entry_kPa": float(aev), "residual_suction_kPa": float(res_s), "sr0": float(sr_res),
            "inflection_kPa": float(si), "inflection_sr": float(sri), "slope_per_decade": float(slope10)}


def suction_stress(sr: np.ndarray, s_kpa: np.ndarray, sr0: float) -> np.ndarray:
    """Suction stress of the paper's Eq. (1) (Karube and Kato 1994) [kPa].

    ``p_s = (Sr - Sr0) / (100 - Sr0) s`` with Sr, Sr0 in per cent; Sr and
    ``sr0`` are given here as fractions, so ``p_s = (Sr - Sr0)/(1 - Sr0) s``.
    Below the residual state (Sr <= Sr0) the water is taken to add no
    suction stress (p_s = 0): Eq. (1) is written for Sr >= Sr0.
    """
    sr = np.asarray(sr, float)
    s = np.asarray(s_kpa, float)
    if not (0.0 <= sr0 < 1.0):
        raise ValueError(f"the residual degree of saturation Sr0 must be in [0, 1), got {sr0}")
    return np.where(sr > sr0, (sr - sr0) / (1.0 - sr0) * s, 0.0)


def bulk_crossover_sr(recs: Sequence[Dict[str, float]]) -> Optional[float]:
    """Sr [%] at which the bulk share of the water first reaches one half
    (linear between a series' records, :meth:`Series.records`); None if it
    does not."""
    pts = sorted((r["Sr"], r["bulk_fraction"]) for r in recs)
    for (s0, b0), (s1, b1) in zip(pts, pts[1:]):
        if b0 < 0.5 <= b1:
            return float(s0 + (0.5 - b0) * (s1 - s0) / (b1 - b0)) if b1 > b0 else float(s1)
    return None


def swcc_characteristics(series: Series) -> Dict[str, object]:
    """van Genuchten fit of a wetting series' SWCC (mean suction, Sr), its
    air-entry and residual state, and the suction stress of Eq. (1) at each
    point; ``{"van_genuchten": None, ...}`` with a ``reason`` when the series
    has fewer than four points with a positive suction."""
    s_kpa = series["suction_Pa"] / 1000.0
    sr = series["Sr"]
    # the SWCC is the branch on which suction falls as Sr rises: from the
    # largest suction of the series on (a series whose smallest N still
    # gives a rising suction starts its branch later; docs/model.md Sec. 5,
    # "Negative suctions")
    order = np.argsort(sr)
    start = int(np.argmax(s_kpa[order]))
    branch = order[start:]
    try:
        vg = fit_van_genuchten(s_kpa[branch], sr[branch])
    except ValueError as exc:
        return {"van_genuchten": None, "reason": str(exc), "suction_stress": []}
    ch = air_entry_and_residual(vg)
    ps = suction_stress(sr, s_kpa, max(0.0, ch["sr0"]))
    return {"van_genuchten": vg, "air_entry_and_residual": ch, "swcc_branch_from_N": float(series["N"][order[start]]),
            "suction_stress": [{"Sr": float(100 * a), "p_s_kPa": float(b)} for a, b in zip(sr, ps)]}
