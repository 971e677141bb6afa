"""Water budget of a LIGGGHTS-Unsat run (from the ``fix unsat/water`` table)."""
from __future__ import annotations

from pathlib import Path
from typing import Any, Dict, Union

import numpy as np

from .readers import MalformedFileError, Table

REQUIRED = ("step", "bridges", "bridge_water_m3", "particle_water_m3", "total_water_m3", "drift")


def water_budget(table: Table) -> Dict[str, Any]:
    """Summarise a water table written by ``inputs/wet_packing.in``.

    Parameters
    ----------
    table : Table
        Columns at least ``step bridges bridge_water_m3 particle_water_m3
        total_water_m3 drift`` (``ruptured``, ``formed`` optional).

    Returns
    -------
    dict
        ``total_water_m3`` (first row), ``water_conservation_rel_error``
        (max |drift|, and max |W - W_first| / W_first from the columns
        themselves), bridge counts, ruptures and formations.

    Raises
    ------
    MalformedFileError
        If a required column is missing.
    """
    missing = [c for c in REQUIRED if c not in table]
    if missing:
        raise MalformedFileError(table.source, 0, f"missing columns {missing}")
    total = table["total_water_m3"]
    w0 = total[0]
    recomputed = table["bridge_water_m3"] + table["particle_water_m3"]
    rel = float(np.max(np.abs(recomputed - w0)) / w0) if w0 > 0 else 0.0
    out: Dict[str, Any] = {
        "steps": int(table["step"][-1]),
        "total_water_m3": float(w0),
        "water_conservation_rel_error": max(rel, float(np.max(np.abs(table["drift"])))),
        "bridges_first": int(table["bridges"][0]),
        "bridges_last": int(table["bridges"][-1]),
        "bridge_water_fraction_last": float(table["bridge_water_m3"][-1] / w0) if w0 > 0 else 0.0,
    }
    for col in ("ruptured", "formed"):
        if col in table:
            out[col] = int(table[col][-1])
    return out


def plot_water(table: Table, path: Union[str, Path]) -> Path:
    """Plot bridges and the water split against step; returns the PNG path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    step = table["step"]
    w0 = table["total_water_m3"][0]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    a1.plot(step, table["bridges"], color="tab:blue", label="bridges")
    if "ruptured" in table:
        a1.plot(step, table["ruptured"], color="tab:red", label="ruptured (cumulative)")
        a1.plot(step, table["formed"], color="tab:green", label="formed from films (cumulative)")
    a1.set_xlabel("step")
    a1.set_ylabel("count")
    a1.legend()
    a1.set_title("Liquid bridges")
    a2.plot(step, table["bridge_water_m3"] / w0, label="in bridges")
    a2.plot(step, table["particle_water_m3"] / w0, label="held by particles")
    a2.plot(step, table["total_water_m3"] / w0, "k--", label="total")
    a2.set_xlabel("step")
    a2.set_ylabel("water / initial total")
    a2.set_title(f"Water budget (max drift {np.max(np.abs(table['drift'])):.1e})")
    a2.legend()
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
