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
from typing import Dict, List, Union

import numpy as np

from .readers import MalformedFileError, Table, read_thermo

# thermo columns of inputs/swcc_series.in, in order (after Step)
SERIES_COLUMNS = ["N", "Sr", "bridges", "meniscus_bonds", "bulk_bonds", "meniscus_water_m3", "bulk_water_m3",
                  "bridge_water_m3", "suction_Pa", "triangles", "clusters", "largest_cluster", "void_volume_m3",
                  "water_once_m3", "overlap_m3"]

SERIES_FIRST = "f_water[21]"  # the header name of N, the series' first column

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
        """summary.json ``swcc`` records: N, Sr (per cent), suction (kPa), fractions."""
        return [{"N": float(n), "Sr": float(100 * s), "suction_kPa": float(p / 1000), "meniscus_fraction": float(m),
                 "bulk_fraction": float(b)}
                for n, s, p, m, b in zip(self["N"], self["Sr"], self["suction_Pa"], self.meniscus_fraction,
                                         self.bulk_fraction)]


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
    s = series["suction_Pa"] / 1000
    pos = s > 0
    ax[1].semilogx(s[pos], Sr[pos], "o-")
    ax[1].set_xlabel("mean suction (kPa)")
    ax[1].set_ylabel("Sr (%)")
    ax[1].set_title("SWCC" + ("" if pos.all() else f" ({(~pos).sum()} points with s <= 0 not shown)"))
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
