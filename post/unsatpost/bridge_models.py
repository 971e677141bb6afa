"""The two bridge models side by side: the paper's toroidal bridges and
exact (Young-Laplace) ones (``young_laplace on``, ``docs/model.md`` Sec. 9).

The main job (:mod:`unsatpost.run`) runs its wetting series and its Mr test
at Sr 40 % a second time with exact bridges (cases ``swcc_exact`` and
``mr_Sr40_exact``); this module pairs the two runs' results -- the series
at the same neck ratios, the Mr at the same target saturation and deviator
stress -- and draws and tabulates them.  Every number comes from the
LIGGGHTS output of the two runs; nothing is recomputed here.
"""
from __future__ import annotations

from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

from .figures import save
from .swcc import bulk_crossover_sr

EXACT_SUFFIX = "_exact"  # an exact-bridge case's directory: its toroidal case's name and this


def exact_case(name: str) -> str:
    """The directory of the exact-bridge twin of case ``name`` (``swcc`` -> ``swcc_exact``)."""
    return name + EXACT_SUFFIX


def compare_bridge_models(toroidal_swcc: Sequence[Dict[str, float]], exact_swcc: Sequence[Dict[str, float]],
                          toroidal_mr: Sequence[Dict[str, object]], exact_mr: Sequence[Dict[str, object]]
                          ) -> Dict[str, object]:
    """Pair the runs of the two bridge models.

    Parameters
    ----------
    toroidal_swcc, exact_swcc : sequence of dict
        The wetting series' records (:meth:`unsatpost.swcc.Series.records`:
        ``N``, ``Sr`` [%], ``suction_kPa``, ``bulk_fraction``, ...).
    toroidal_mr, exact_mr : sequence of dict
        The Mr records of the report (``case``, ``Sr`` [%], ``sigma_d_kPa``,
        ``Mr_MPa``); an exact case ``mr_SrXX_exact`` is paired with
        ``mr_SrXX``.

    Returns
    -------
    dict
        ``swcc``: one row per neck ratio of the exact series (the toroidal
        series' numbers at the same N, NaN where it has none);
        ``crossover_Sr``: the Sr [%] at which bulk water overtakes meniscus
        water in each series (None: it does not); ``mr``: one row per exact
        Mr record with the toroidal one at the same case and deviator stress.
    """
    nan = float("nan")
    by_n = {round(float(r["N"]), 6): r for r in toroidal_swcc}
    swcc: List[Dict[str, float]] = []
    for e in exact_swcc:
        t = by_n.get(round(float(e["N"]), 6), {})
        row = {"N": float(e["N"]), "Sr_toroidal": float(t.get("Sr", nan)), "Sr_exact": float(e["Sr"]),
               "suction_toroidal_kPa": float(t.get("suction_kPa", nan)), "suction_exact_kPa": float(e["suction_kPa"]),
               "bulk_fraction_toroidal": float(t.get("bulk_fraction", nan)),
               "bulk_fraction_exact": float(e["bulk_fraction"])}
        row["suction_exact_over_toroidal"] = (row["suction_exact_kPa"] / row["suction_toroidal_kPa"]
                                              if row["suction_toroidal_kPa"] else nan)
        swcc.append(row)
    mr: List[Dict[str, object]] = []
    for e in exact_mr:
        name = str(e["case"])
        base = name[:-len(EXACT_SUFFIX)] if name.endswith(EXACT_SUFFIX) else name
        t = next((r for r in toroidal_mr if r["case"] == base and r["sigma_d_kPa"] == e["sigma_d_kPa"]), None)
        mt = float(t["Mr_MPa"]) if t else nan  # type: ignore[arg-type]
        me = float(e["Mr_MPa"])  # type: ignore[arg-type]
        mr.append({"case": base, "sigma_d_kPa": e["sigma_d_kPa"], "cycle": e["cycle"],
                   "Sr_toroidal": float(t["Sr"]) if t else nan, "Sr_exact": float(e["Sr"]),  # type: ignore[arg-type]
                   "Mr_toroidal_MPa": mt, "Mr_exact_MPa": me, "Mr_exact_over_toroidal": me / mt if mt else nan})
    return {"swcc": swcc, "mr": mr,
            "crossover_Sr": {"toroidal": bulk_crossover_sr(toroidal_swcc), "exact": bulk_crossover_sr(exact_swcc)}}


def draw_bridge_models(out: Path, models: Dict[str, object]) -> List[Tuple[str, str]]:
    """``fig_bridges.png``: the SWCC, the bulk share of the water, and Mr
    against the deviator stress, for both models; returns [(file, caption)]."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sw: List[Dict[str, float]] = models["swcc"]  # type: ignore[assignment]
    mr: List[Dict[str, object]] = models["mr"]  # type: ignore[assignment]
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
    style = {"toroidal": ("o-", "toroidal (the paper's)"), "exact": ("s--", "exact (Young-Laplace)")}
    suctions = [r[f"suction_{m}_kPa"] for r in sw for m in style]
    for m, (fmt, lab) in style.items():
        pts = sorted((r[f"Sr_{m}"], r[f"suction_{m}_kPa"], r[f"bulk_fraction_{m}"]) for r in sw)
        ax[0].plot([p[0] for p in pts], [p[1] for p in pts], fmt, label=lab)
        ax[1].plot([p[0] for p in pts], [100 * p[2] for p in pts], fmt, label=lab)
    if suctions and min(suctions) > 0:
        ax[0].set_yscale("log")
    else:  # a negative mean suction (convex bridges) on a symmetric-log axis
        ax[0].set_yscale("symlog", linthresh=0.01)
    ax[0].set_xlabel("Sr (%)")
    ax[0].set_ylabel("mean suction (kPa)")
    ax[0].set_title("SWCC")
    ax[1].axhline(50, color="0.6", lw=0.8)
    ax[1].set_xlabel("Sr (%)")
    ax[1].set_ylabel("bulk share of the water (%)")
    ax[1].set_title("bulk / meniscus water")
    for case in sorted({str(r["case"]) for r in mr}):
        grp = sorted((r for r in mr if r["case"] == case), key=lambda r: float(r["sigma_d_kPa"]))  # type: ignore[arg-type]
        for m, (fmt, lab) in style.items():
            ax[2].plot([r["sigma_d_kPa"] for r in grp], [r[f"Mr_{m}_MPa"] for r in grp], fmt,
                       label=f"{lab}, Sr {float(grp[0][f'Sr_{m}']):.0f} %")  # type: ignore[arg-type]
    ax[2].set_xlabel("deviator stress (kPa)")
    ax[2].set_ylabel("Mr (MPa)")
    ax[2].set_title("resilient modulus")
    save(fig, out / "fig_bridges.png", ax)
    return [("fig_bridges.png", "The paper's toroidal bridges and exact (Young-Laplace) ones on the same specimen: "
                                "the SWCC, the bulk share of the water, and Mr against the deviator stress "
                                "(docs/model.md Sec. 9).")]


def _fmt(x: Optional[float], spec: str) -> str:
    return "-" if x is None or x != x else format(x, spec)


def markdown_bridge_models(models: Dict[str, object]) -> List[str]:
    """The report's section on the two bridge models."""
    sw: List[Dict[str, float]] = models["swcc"]  # type: ignore[assignment]
    mr: List[Dict[str, object]] = models["mr"]  # type: ignore[assignment]
    co: Dict[str, Optional[float]] = models["crossover_Sr"]  # type: ignore[assignment]
    L = ["## Toroidal and exact bridges", "",
         "The wetting series and the Mr test run again with exact (Young-Laplace) bridges (`young_laplace on`, "
         "the shipped table; `docs/model.md` Sec. 9) instead of the paper's toroidal ones, on the same specimen "
         "(`swcc_exact/`, `mr_Sr*_exact/`; `bridge_models.csv`, `bridge_models_mr.csv`).", ""]
    L.append("Bulk water overtakes meniscus water at Sr = "
             f"{_fmt(co.get('toroidal'), '.1f')} % with toroidal bridges and {_fmt(co.get('exact'), '.1f')} % "
             "with exact ones ('-': not in the series).")
    L.append("")
    if sw:
        L += ["| N | Sr (%) toroidal | Sr (%) exact | suction (kPa) toroidal | suction (kPa) exact | exact / toroidal "
              "| bulk toroidal | bulk exact |", "|---|---|---|---|---|---|---|---|"]
        L += [f"| {r['N']:.3g} | {_fmt(r['Sr_toroidal'], '.3g')} | {r['Sr_exact']:.3g} | "
              f"{_fmt(r['suction_toroidal_kPa'], '.4g')} | {r['suction_exact_kPa']:.4g} | "
              f"{_fmt(r['suction_exact_over_toroidal'], '.3f')} | {_fmt(r['bulk_fraction_toroidal'], '.3f')} | "
              f"{r['bulk_fraction_exact']:.3f} |" for r in sw]
        L.append("")
    if mr:
        L += ["| case | deviator (kPa) | cycle | Sr (%) toroidal | Sr (%) exact | Mr (MPa) toroidal | Mr (MPa) exact "
              "| exact / toroidal |", "|---|---|---|---|---|---|---|---|"]
        L += [f"| {r['case']} | {r['sigma_d_kPa']:g} | {r['cycle']} | {_fmt(r['Sr_toroidal'], '.1f')} | "  # type: ignore[str-format]
              f"{float(r['Sr_exact']):.1f} | {_fmt(r['Mr_toroidal_MPa'], '.3f')} | "  # type: ignore[arg-type]
              f"{float(r['Mr_exact_MPa']):.3f} | {_fmt(r['Mr_exact_over_toroidal'], '.3f')} |"  # type: ignore[arg-type]
              for r in mr]
        L.append("")
    return L
