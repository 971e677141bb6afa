"""The seed paper's reported results, and this run's beside them.

The paper ([P]: the PFC3D study this project reproduces,
``shared/seed/000_e1a0bf77d6b15ae6.txt``) reports its numbers in Table 2
(Mr at the fifth cycle, maximum and minimum over the saturations, per
deviator stress, 27.6 kPa confining), and describes its SWCC (Sec. 4,
Fig. 9) and its bulk / meniscus split (Fig. 12) in words.  This module holds
those numbers once, each with its place in the paper, and lines a report's
summary up against them: :func:`compare_with_paper`.  It computes no
physics; the run's side comes from ``summary.json`` (the report).
"""
from __future__ import annotations

from typing import Dict, List, Mapping, Optional, Sequence

import numpy as np

#: [P] Table 2: deviator stress [kPa] -> (max Mr, min Mr) over Sr 1-99 % [MPa]
TABLE2_MPA: Dict[float, tuple] = {13.8: (4.09, 4.08), 41.4: (3.99, 3.98), 68.9: (3.04, 2.99)}
#: [P] Sec. 4 / Fig. 9: Sr begins to fall at about this suction [kPa]
AIR_ENTRY_KPA = 0.1
#: [P] Sec. 4 / Fig. 9: Sr stabilises near zero at about this suction [kPa]
RESIDUAL_KPA = 10.0
#: [P] Sec. 4 / Fig. 12 and conclusion (1): bulk water dominates above this Sr [%]
CROSSOVER_SR_PCT = 25.0
#: [P] Sec. 4 / Fig. 15: at 13.8 kPa the Mr tracks the suction stress, highest near this Sr [%]
PEAK_MR_SR_PCT_13_8 = 5.0
#: [P] Sec. 3: particles of the specimen, cycles per condition
PARTICLES = 20000
CYCLES = 5


def _fmt(v: Optional[float], digits: int = 3) -> str:
    return "n/a" if v is None or not np.isfinite(v) else f"{v:.{digits}g}"


def _num(v: Optional[object]) -> float:
    """A summary value as a float, NaN where the summary has none."""
    return float(v) if v is not None else float("nan")  # type: ignore[arg-type]


def _slope_sign(x: Sequence[float], y: Sequence[float]) -> Optional[float]:
    """Sign of the least-squares slope of y on x (None with fewer than two distinct x)."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    if len(np.unique(x)) < 2:
        return None
    return float(np.sign(np.polyfit(x, y, 1)[0]))


def compare_with_paper(summary: Mapping[str, object]) -> List[Dict[str, object]]:
    """Rows of the side-by-side comparison of a run with the paper.

    Parameters
    ----------
    summary : mapping
        The report's summary (``summary.json``): uses ``table2``, ``mr``,
        ``mr_stopped`` (sequences a T307 permanent-strain stop cut: a
        deviator stress with only those reads "failed"),
        ``swcc_fit.air_entry_and_residual``, ``bulk_overtakes_meniscus_Sr``,
        ``particles``.

    Returns
    -------
    list of dict
        One row per quantity: ``quantity``, ``this_run`` and ``paper`` (text),
        ``this_run_value`` and ``paper_value`` (numbers where the quantity is
        one, else NaN), ``source`` (where in the paper).
    """
    rows: List[Dict[str, object]] = []

    def add(quantity: str, ours: str, paper: str, source: str, ours_v: float = float("nan"),
            paper_v: float = float("nan")) -> None:
        rows.append({"quantity": quantity, "this_run": ours, "paper": paper, "this_run_value": ours_v,
                     "paper_value": paper_v, "source": source})

    t2 = {round(float(r["sigma_d_kPa"]), 1): r for r in summary.get("table2", [])}  # type: ignore[union-attr]
    stopped: Dict[float, List[Mapping[str, object]]] = {}
    for r in summary.get("mr_stopped", []):  # type: ignore[union-attr]
        stopped.setdefault(round(float(r["sigma_d_kPa"]), 1), []).append(r)
    for sd, (pmax, pmin) in TABLE2_MPA.items():
        r = t2.get(sd)
        if r:
            ours = f"{r['Mr_max_MPa']:.2f} / {r['Mr_min_MPa']:.2f}"
        elif sd in stopped:
            ours = "failed: " + ", ".join(f"Sr {float(x['Sr']):.3g} % stopped by T307 after cycle {x['cycle']}"
                                          for x in stopped[sd])
        else:
            ours = "not run"
        add(f"Mr max / min over Sr at {sd:g} kPa deviator (MPa)", ours, f"{pmax:.2f} / {pmin:.2f}",
            "Table 2", float(r["Mr_max_MPa"]) if r else float("nan"), pmax)
    common = sorted(sd for sd in t2 if sd in TABLE2_MPA)
    if len(common) >= 2:
        mx = [float(t2[sd]["Mr_max_MPa"]) for sd in common]
        falls = all(b < a for a, b in zip(mx, mx[1:]))
        failed = sorted(sd for sd in stopped if sd in TABLE2_MPA and sd not in t2)
        over = (" (over " + ", ".join(f"{sd:g}" for sd in common) + " kPa; " + ", ".join(f"{sd:g}" for sd in failed)
                + " kPa failed)") if failed else ""
        add("Mr falls as the deviator stress rises (max Mr)", "yes" + over if falls else
            "no (" + ", ".join(f"{v:.2f}" for v in mx) + " MPa)" + over, "yes", "Table 2, Sec. 4")
    # Mr against Sr, per deviator stress: the sign of the slope
    mr = list(summary.get("mr", []))  # type: ignore[arg-type]
    by_sd: Dict[float, List[Mapping[str, object]]] = {}
    for r in mr:
        by_sd.setdefault(round(float(r["sigma_d_kPa"]), 1), []).append(r)
    signs = [s for s in (_slope_sign([float(r["Sr"]) for r in grp], [float(r["Mr_MPa"]) for r in grp])
                         for grp in by_sd.values()) if s is not None]
    if signs:
        n_up = sum(1 for s in signs if s < 0)
        add("Mr rises as Sr falls (least-squares slope of Mr on Sr < 0)",
            f"at {n_up} of {len(signs)} deviator stresses", "broadly yes", "Fig. 14, Sec. 4")
    g13 = by_sd.get(13.8, [])
    if len(g13) >= 2:
        best = max(g13, key=lambda r: float(r["Mr_MPa"]))
        add("Sr of the largest Mr at 13.8 kPa (%)", _fmt(float(best["Sr"])), f"about {PEAK_MR_SR_PCT_13_8:g}",
            "Sec. 4, Fig. 15", float(best["Sr"]), PEAK_MR_SR_PCT_13_8)
    ae = ((summary.get("swcc_fit") or {}).get("air_entry_and_residual") or {})  # type: ignore[union-attr]
    a = ae.get("air_entry_kPa")
    add("SWCC: air-entry suction, Sr begins to fall (kPa)", _fmt(a), f"about {AIR_ENTRY_KPA:g}", "Sec. 4, Fig. 9",
        _num(a), AIR_ENTRY_KPA)
    rs = ae.get("residual_suction_kPa")
    add("SWCC: residual suction, Sr near zero (kPa)", _fmt(rs), f"about {RESIDUAL_KPA:g}", "Sec. 4, Fig. 9",
        _num(rs), RESIDUAL_KPA)
    co = summary.get("bulk_overtakes_meniscus_Sr")
    add("Bulk water overtakes meniscus water at Sr (%)",
        _fmt(_num(co)) if co is not None else "does not in this series", f"about {CROSSOVER_SR_PCT:g}",
        "Sec. 4, Fig. 12, conclusion (1)", _num(co), CROSSOVER_SR_PCT)
    n = summary.get("particles")
    add("particles", f"{int(n):,}" if n else "n/a", f"about {PARTICLES:,}", "Sec. 3",
        float(n) if n else float("nan"), float(PARTICLES))
    cyc = sorted({int(r["cycle"]) for r in mr})
    add("cycle Mr is reported from", ", ".join(str(c) for c in cyc) if cyc else "n/a", f"{CYCLES} (the fifth)",
        "Sec. 4, Table 2")
    return rows


def markdown_table(rows: List[Dict[str, object]]) -> List[str]:
    """The comparison as Markdown lines (quantity | this run | the paper | where in the paper)."""
    out = ["| quantity | this run | the paper | where in the paper |", "|---|---|---|---|"]
    out += [f"| {r['quantity']} | {r['this_run']} | {r['paper']} | {r['source']} |" for r in rows]
    return out
