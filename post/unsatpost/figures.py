"""Shared plotting steps of the report's figures (matplotlib, Agg)."""
from __future__ import annotations

from pathlib import Path
from typing import Iterable


def save(fig, path: Path, legend_axes: Iterable = (), dpi: int = 110) -> None:
    """Give each of ``legend_axes`` a small legend, lay the figure out,
    write it to ``path`` (PNG) and close it."""
    import matplotlib.pyplot as plt

    for a in legend_axes:
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
