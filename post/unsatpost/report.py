"""The study's report: ``summary.json``, CSV tables, figures and ``report.md``.

Reads the case directories of the main job (``unsatpost.run``) or of the
study: ``swcc/log.liggghts`` (the wetting series) and, per saturation,
``mr_SrXX/cycles.txt`` (fix servo/haversine), ``history.txt`` (the Mr deck's
stress-strain record), ``start.dump`` / ``final.dump`` (particle positions
at the start and the end of loading).  All physics comes from the LIGGGHTS
output (Mr per cycle from the servo fix, Sr, suction and water split from
fix unsat/water); this module only tabulates, fits and plots.
"""
from __future__ import annotations

import csv
import json
import re
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from .bridge_models import compare_bridge_models, draw_bridge_models, markdown_bridge_models
from .figures import save
from .mr import cycle_loops, mepdg_fit, normalised_mr, read_cycles, read_history, reported_mr, table2, terminated
from .paper import CROSSOVER_SR_PCT, TABLE2_MPA, compare_with_paper, markdown_table
from .readers import MalformedFileError, read_dump_custom
from .swcc import (PENDULAR_RATIO_LIMIT, bulk_crossover_sr, draw_swcc, fit_sr_polynomial, outside_pendular,
                   read_series, swcc_characteristics)

PathLike = Union[str, Path]

def displacement_by_direction(start: PathLike, final: PathLike, nbins: int = 12,
                              types: Sequence[int] = (1,)) -> Dict[str, List[float]]:
    """Particle displacements between two dumps, averaged by direction (Fig. 16).

    The displacement of each particle (ids present in both dumps, of the
    given atom types) is split into its radial component (from the specimen
    axis, the mean x, y of the first dump's particles) and its axial one;
    particles are grouped by the direction of their displacement in the
    (radial, axial) plane, in ``nbins`` sectors of equal angle from the
    radial direction (0) counter-clockwise towards +z (90 degrees).

    Returns
    -------
    dict
        ``angle_deg`` (sector centres), ``count``, ``mean_m`` (mean magnitude
        of the displacements in the sector [m]), ``mean_radial_m``,
        ``mean_axial_m`` (mean components over all particles [m]).

    Raises
    ------
    MalformedFileError
        A dump without the id, type, x, y, z columns.
    """
    snaps = []
    for p in (start, final):
        s = read_dump_custom(p)
        if not s:
            raise MalformedFileError(p, 0, "no snapshot")
        t = s[-1][1]
        for col in ("id", "type", "x", "y", "z"):
            if col not in t.columns:
                raise MalformedFileError(p, 0, f"no column {col!r} (columns {t.columns})")
        snaps.append(t)
    a, b = snaps
    keep_a = np.isin(a["type"], types)
    ida = a["id"][keep_a].astype(int)
    xa = np.c_[a["x"], a["y"], a["z"]][keep_a]
    pos_b = {int(i): k for k, i in enumerate(b["id"].astype(int))}
    xb_all = np.c_[b["x"], b["y"], b["z"]]
    sel = np.array([i in pos_b for i in ida], bool)
    xa, ida = xa[sel], ida[sel]
    xb = xb_all[[pos_b[int(i)] for i in ida]]
    u = xb - xa
    c = xa[:, :2].mean(axis=0)
    rvec = xa[:, :2] - c
    rn = np.linalg.norm(rvec, axis=1)
    er = np.divide(rvec, rn[:, None], out=np.zeros_like(rvec), where=rn[:, None] > 0)
    ur = np.sum(u[:, :2] * er, axis=1)
    uz = u[:, 2]
    ang = np.degrees(np.arctan2(uz, ur)) % 360.0
    mag = np.hypot(ur, uz)
    edges = np.linspace(0.0, 360.0, nbins + 1)
    idx = np.minimum(np.digitize(ang, edges) - 1, nbins - 1)
    count = np.bincount(idx, minlength=nbins)
    total = np.bincount(idx, weights=mag, minlength=nbins)
    mean = np.divide(total, count, out=np.zeros(nbins), where=count > 0)
    return {"angle_deg": list(0.5 * (edges[:-1] + edges[1:])), "count": [int(v) for v in count],
            "mean_m": [float(v) for v in mean], "mean_radial_m": float(ur.mean()) if ur.size else 0.0,
            "mean_axial_m": float(uz.mean()) if uz.size else 0.0}


def sequence_peak_targets(history: PathLike) -> Dict[int, float]:
    """Largest target axial (deviator) stress of each sequence [Pa]: the T307
    maximum axial stress that fix servo/haversine programmed (contact plus
    cyclic), from the Mr deck's history (``q_target_Pa`` column)."""
    h = read_history(history)
    seq = h["seq"]
    return {int(sq): float(h["q_target_Pa"][seq == sq].max()) for sq in np.unique(seq) if sq > 0}


def water_drift(history: PathLike) -> float:
    """Largest relative change of the total water over a Mr history
    (``total_water_m3`` column of inputs/mr_test.in's history.txt); 0 when dry."""
    w = read_history(history)["total_water_m3"]
    if not np.any(w > 0):
        return 0.0
    return float(np.max(np.abs(w / w[0] - 1.0)))


def _write_csv(path: Path, rows: List[Dict[str, object]]) -> None:
    keys: List[str] = []
    for r in rows:
        for k in r:
            if k not in keys:
                keys.append(k)
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)


def _interp_suction_stress(sr_pct: float, ps: List[Dict[str, float]]) -> float:
    """Suction stress [kPa] at Sr [%] by linear interpolation in the SWCC's table."""
    pts = sorted((p["Sr"], p["p_s_kPa"]) for p in ps)
    if not pts:
        return float("nan")
    x, y = zip(*pts)
    return float(np.interp(sr_pct, x, y))


def build_report(out: Path, mr_cases: List[str], meta: Dict[str, object], confining_kpa: float = 27.6,
                 swcc_case: str = "swcc", specimen_case: str = "specimen", exact_swcc_case: Optional[str] = None,
                 exact_mr_cases: Sequence[str] = ()) -> Dict[str, object]:
    """Tables, figures, ``summary.json`` and ``report.md`` in ``out`` from the case directories.

    ``exact_swcc_case`` and ``exact_mr_cases`` name the cases run again with
    exact (Young-Laplace) bridges (``unsatpost.run``, ``young_laplace on``):
    each ``mr_SrXX_exact`` beside ``mr_SrXX``; with any of them the report
    compares the two bridge models (``bridge_models`` in the summary,
    ``bridge_models.csv``, ``bridge_models_mr.csv``, ``fig_bridges.png``).

    Returns the summary (the ``summary.json`` contract: ``swcc``, ``mr``,
    ``suction_stress``, ``water_conservation_rel_error``, ``particles``,
    ``mpi_ranks``, ``wall_seconds``, and more).
    """
    out = Path(out)
    figs: List[Tuple[str, str]] = []
    # -- SWCC ------------------------------------------------------------------
    series = read_series(out / swcc_case / "log.liggghts")
    swcc_recs = series.records()
    fit = fit_sr_polynomial(series["N"], 100 * series["Sr"])
    ch = swcc_characteristics(series)
    _write_csv(out / "swcc.csv", swcc_recs)
    _write_csv(out / "suction_stress.csv", ch["suction_stress"])
    # the micromechanical capillary stress of each wetting (bonds_N.local),
    # beside the suction stress of Eq. (1) at the same Sr
    cap = capillary_series(out / swcc_case, series, ch["suction_stress"])
    if cap:
        _write_csv(out / "capillary_stress.csv", cap)
    # -- Mr ----------------------------------------------------------------------
    mr_recs: List[Dict[str, object]] = []
    cycle_rows: List[Dict[str, object]] = []
    drifts: List[float] = []
    per_sr: List[Dict[str, object]] = []
    for name in mr_cases:
        recs, rows, drift, case = _mr_case(out / name, confining_kpa)
        mr_recs += recs
        cycle_rows += rows
        drifts.append(drift)
        per_sr.append(case)
    _write_csv(out / "mr_cycles.csv", cycle_rows)
    _write_csv(out / "mr.csv", mr_recs)
    # a sequence cut by T307's permanent-strain stop reports no Mr (a
    # specimen in failure): mr.csv keeps it, flagged; the rest leaves it out
    stopped = [r for r in mr_recs if r["rule"] == "stopped"]
    mr_recs = [r for r in mr_recs if r["rule"] != "stopped"]
    t2 = table2(mr_recs)
    _write_csv(out / "table2.csv", t2)
    # normalised Mr against Sr, per deviator stress, and the suction stress at each Sr
    for r in mr_recs:
        r["p_s_kPa"] = _interp_suction_stress(float(r["Sr"]), ch["suction_stress"])
    for sd in sorted({r["sigma_d_kPa"] for r in mr_recs}):
        grp = [r for r in mr_recs if r["sigma_d_kPa"] == sd]
        for r, v in zip(grp, normalised_mr([g["Mr_MPa"] for g in grp])):
            r["Mr_normalised"] = float(v)
    mepdg: Dict[str, object] = {}
    for p in per_sr:
        grp = [r for r in mr_recs if r["case"] == p["case"]]
        try:
            mepdg[p["case"]] = mepdg_fit([r["sigma_c_kPa"] for r in grp], [r["sigma_d_kPa"] for r in grp],
                                         [1e3 * r["Mr_MPa"] for r in grp])
        except ValueError as exc:
            mepdg[p["case"]] = {"error": str(exc)}
    # -- the exact bridges beside the toroidal ones ------------------------------
    models: Optional[Dict[str, object]] = None
    if exact_swcc_case or exact_mr_cases:
        exact_series = read_series(out / exact_swcc_case / "log.liggghts") if exact_swcc_case else None
        exact_mr: List[Dict[str, object]] = []
        for name in exact_mr_cases:
            recs, _, drift, _ = _mr_case(out / name, confining_kpa)
            exact_mr += recs
            drifts.append(drift)
        models = compare_bridge_models(swcc_recs, exact_series.records() if exact_series else [], mr_recs, exact_mr)
        _write_csv(out / "bridge_models.csv", models["swcc"])  # type: ignore[arg-type]
        _write_csv(out / "bridge_models_mr.csv", models["mr"])  # type: ignore[arg-type]
    # -- figures -----------------------------------------------------------------
    figs += _figures(out, series, fit, ch, mr_recs, per_sr, cap)
    if models:
        figs += draw_bridge_models(out, models)
    # -- summary -----------------------------------------------------------------
    spec = json.loads((out / specimen_case / "specimen.json").read_text()) \
        if (out / specimen_case / "specimen.json").exists() else {}
    summary: Dict[str, object] = {
        "swcc": swcc_recs,
        "mr": [{k: r[k] for k in ("Sr", "Sr_once", "sigma_c_kPa", "sigma_d_kPa", "cycle", "Mr_MPa", "seq", "rule",
                                  "p_s_kPa", "Mr_normalised") if k in r} for r in mr_recs],
        "mr_stopped": [{k: r[k] for k in ("Sr", "Sr_once", "sigma_c_kPa", "sigma_d_kPa", "cycle", "Mr_MPa", "seq",
                                          "case") if k in r} for r in stopped],
        "suction_stress": ch["suction_stress"],
        "water_conservation_rel_error": max(drifts) if drifts else 0.0,
        "particles": int(spec.get("particles", 0)),
        "mpi_ranks": meta.get("mpi_ranks"),
        "wall_seconds": meta.get("wall_seconds"),
        "specimen": spec,
        "swcc_fit": {"sr_polynomial_of_N": fit, "van_genuchten": ch.get("van_genuchten"),
                     "air_entry_and_residual": ch.get("air_entry_and_residual")},
        "bulk_overtakes_meniscus_Sr": bulk_crossover_sr(swcc_recs),
        "capillary_stress": cap,
        "table2": t2,
        "mepdg": mepdg,
        "mr_cases": [{k: v for k, v in p.items() if k != "history"} for p in per_sr],
        "case_wall_seconds": meta.get("case_wall_seconds"),
        "job": meta.get("job"),
    }
    if models:
        summary["bridge_models"] = models
    summary["paper_comparison"] = compare_with_paper(summary)
    _write_csv(out / "paper_comparison.csv", summary["paper_comparison"])
    (out / "summary.json").write_text(json.dumps(summary, indent=1, default=_json_default) + "\n")
    _write_markdown(out, summary, figs)
    return summary


def _mr_case(d: Path, confining_kpa: float) -> Tuple[List[Dict[str, object]], List[Dict[str, object]], float,
                                                    Dict[str, object]]:
    """One Mr case directory: its reported Mr (one record per sequence), its
    cycles (one row each), the largest relative change of its total water,
    and its description (Sr, range, termination, inertial number,
    displacements, history file)."""
    name = d.name
    wet_sr, wet_once = _wetted_sr(d / "log.liggghts")
    cyc = read_cycles(d / "cycles.txt")
    stopped = terminated(d / "cycles.txt")  # by T307's permanent-strain limit
    cycle_rows: List[Dict[str, object]] = []
    for r in range(len(cyc)):
        row: Dict[str, object] = {k: float(cyc[k][r]) for k in cyc.columns}
        row["case"] = name
        cycle_rows.append(row)
    # the T307 maximum axial stress the servo programmed for each sequence
    qt = cyc["q_target_max_Pa"]
    if np.all(np.isfinite(qt)):
        peak = {int(sq): float(qt[cyc["seq"] == sq].max()) for sq in np.unique(cyc["seq"])}
    else:  # a cycle file without the target column: from the history's samples
        peak = sequence_peak_targets(d / "history.txt")
    recs: List[Dict[str, object]] = [
        {"Sr": 100 * wet_sr, "Sr_once": 100 * wet_once, "sigma_c_kPa": confining_kpa,
         "sigma_d_kPa": round(peak.get(rm.seq, float("nan")) / 1e3, 1), "seq": rm.seq,
         "cycle": rm.cycles if rm.rule != "cycle_5" else 5, "rule": rm.rule, "Mr_MPa": rm.mr_pa / 1e6, "case": name}
        for rm in reported_mr(cyc, stopped=stopped)]
    disp = None
    if (d / "start.dump").exists() and (d / "final.dump").exists():
        disp = displacement_by_direction(d / "start.dump", d / "final.dump")
    inertial = float(np.max(cyc["inertial_max"])) if len(cyc) else float("nan")
    case = {"case": name, "Sr": 100 * wet_sr, "Sr_once": 100 * wet_once,
            "outside_range": outside_pendular(wet_sr, wet_once), "terminated": stopped,
            "inertial_number_max": inertial, "displacement": disp, "history": str(d / "history.txt")}
    return recs, cycle_rows, water_drift(d / "history.txt"), case


def capillary_series(swcc_dir: Path, series, suction_stress: List[Dict[str, float]]) -> List[Dict[str, float]]:
    """p_cap = tr(sigma_cap)/3 [kPa] of each wetting of the series whose bond
    dump ``bonds_N.local`` exists (``swcc_series.in -var bonds 1``), averaged
    over the specimen region (its volume from the deck's SR_REGION_VOLUME
    line), with the suction stress p_s of Eq. (1) at the same Sr."""
    from .capillary import bond_dump_pressure

    log = swcc_dir / "log.liggghts"
    m = re.findall(r"SR_REGION_VOLUME ([0-9.eE+-]+)", log.read_text(errors="replace")) if log.exists() else []
    if not m:
        return []
    vol = float(m[-1])
    rows = []
    for k, n in enumerate(series["N"]):
        f = swcc_dir / f"bonds_{n:g}.local"
        if not f.exists():
            continue
        r = bond_dump_pressure(f, vol)
        rows.append({"N": float(n), "Sr": float(100 * series["Sr"][k]), "p_cap_kPa": r["p_cap_Pa"] / 1e3,
                     "bonds": r["bonds"],
                     "p_s_kPa": suction_stress[k]["p_s_kPa"] if k < len(suction_stress) else float("nan")})
    return rows


def _json_default(o: object) -> object:
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    if isinstance(o, tuple):
        return list(o)
    raise TypeError(f"not JSON serialisable: {type(o)}")


def _wetted_sr(log: Path) -> Tuple[float, float]:
    """Sr and Sr_once (fractions) the Mr deck wetted to (fix unsat/water's
    'wetted to Sr ... Sr_once ...' line); (0, 0) for a dry test."""
    try:
        text = log.read_text()
    except OSError as exc:
        raise MalformedFileError(log, 0, f"cannot read: {exc.strerror}") from None
    m = re.findall(r"wetted to Sr ([0-9.eE+-]+) \(target[^\n]*?Sr_once ([0-9.eE+-]+)", text)
    if m:
        return float(m[-1][0]), float(m[-1][1])
    if "wetted to Sr" in text:
        raise MalformedFileError(log, 0, "a 'wetted to Sr' line without its Sr_once (a log of an older version)")
    return 0.0, 0.0


def _panel_grid(plt, n: int, size: Tuple[float, float], **kw):
    """A figure of n >= 1 panels, three to a row (one per saturation); the
    flat list of the n panels (the rest of the last row hidden)."""
    ncol = min(n, 3)
    nrow = -(-n // ncol)
    fig, ax = plt.subplots(nrow, ncol, figsize=(size[0] * ncol, size[1] * nrow), squeeze=False, **kw)
    for a in ax.flat[n:]:
        a.set_visible(False)
    return fig, list(ax.flat[:n])


def _figures(out: Path, series, fit, ch, mr_recs, per_sr, cap) -> List[Tuple[str, str]]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figs: List[Tuple[str, str]] = []
    Sr = 100 * series["Sr"]
    # SWCC with the van Genuchten fit; bulk / meniscus split (Figs. 9-12)
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
    nn = np.linspace(series["N"].min(), series["N"].max(), 200)
    ax[0].plot(series["N"], Sr, "o", label="DEM: Sr (summed, the paper's)")
    ax[0].plot(series["N"], 100 * series["Sr_once"], "^", mfc="none", label="DEM: Sr_once (water counted once)")
    ax[0].plot(nn, np.polyval(fit["coefficients"], nn), "-", label="5th-order fit, Eq. (2) form")
    ax[0].set_xlabel("neck ratio N")
    ax[0].set_ylabel("Sr (%)")
    ax[0].legend()
    vg = ch.get("van_genuchten")
    draw_swcc(ax[1], series, vg, ch.get("air_entry_and_residual"))
    ax[2].plot(Sr, 100 * series.meniscus_fraction, "o-", label="meniscus water")
    ax[2].plot(Sr, 100 * series.bulk_fraction, "s-", label="bulk water")
    ax[2].set_xlabel("Sr (%)")
    ax[2].set_ylabel("share of the water (%)")
    ax[2].set_title("bulk / meniscus water (paper Fig. 12)")
    ax[2].legend()
    fig.tight_layout()
    fig.savefig(out / "fig_swcc.png", dpi=110)
    plt.close(fig)
    figs.append(("fig_swcc.png", "Wetting series: Sr(N) with the fit of the paper's Eq. (2) form; the SWCC with "
                                 "its van Genuchten fit; bulk and meniscus water against Sr (paper Figs. 9-12)."))
    # suction stress (Eq. 1) beside the micromechanical capillary stress
    if cap:
        fig, ax = plt.subplots(figsize=(6, 4.2))
        ax.plot([r["Sr"] for r in cap], [r["p_cap_kPa"] for r in cap], "o-", label="p_cap = tr(sigma_cap)/3 (bonds)")
        ax.plot([r["Sr"] for r in cap], [r["p_s_kPa"] for r in cap], "s--", label="p_s, Eq. (1) from the SWCC")
        ax.set_xscale("log")
        ax.set_xlabel("Sr (%)")
        ax.set_ylabel("stress (kPa), compression +")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(out / "fig_suction_stress.png", dpi=110)
        plt.close(fig)
        figs.append(("fig_suction_stress.png", "Suction stress of the paper's Eq. (1) from the SWCC beside the mean "
                                               "micromechanical capillary stress of the bridges' forces and branch "
                                               "vectors, over the specimen volume."))
    # stress-strain loops per saturation (Fig. 13)
    n = max(len(per_sr), 1)
    fig, ax = _panel_grid(plt, n, (5, 4))
    fewest = None  # the fewest history samples any drawn cycle has
    for a, p in zip(ax, per_sr):
        for _, _, strain, q in cycle_loops(read_history(p["history"])):
            fewest = len(q) if fewest is None else min(fewest, len(q))
            a.plot(100 * strain, q / 1e3, "-", lw=0.8)
        a.set_title(f"Sr {p['Sr']:.0f} %")
        a.set_xlabel("axial strain (%)")
        a.set_ylabel("deviator stress (kPa)")
    fig.tight_layout()
    fig.savefig(out / "fig_loops.png", dpi=110)
    plt.close(fig)
    figs.append(("fig_loops.png", "Stress-strain loops of every loading cycle (paper Fig. 13)"
                 + (f"; each cycle drawn from at least {fewest} history samples." if fewest else ".")))
    # Mr against Sr per deviator, normalised Mr against Sr and against suction stress (Figs. 14, 15)
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
    for sd in sorted({r["sigma_d_kPa"] for r in mr_recs}):
        grp = sorted((r for r in mr_recs if r["sigma_d_kPa"] == sd), key=lambda r: r["Sr"])
        lab = f"deviator {sd:g} kPa"
        ax[0].plot([r["Sr"] for r in grp], [r["Mr_MPa"] for r in grp], "o-", label=lab)
        ax[1].plot([r["Sr"] for r in grp], [r.get("Mr_normalised", 0) for r in grp], "o-", label=lab)
        by_ps = sorted(grp, key=lambda r: r["p_s_kPa"])  # a curve along its own axis
        ax[2].plot([r["p_s_kPa"] for r in by_ps], [r["Mr_MPa"] for r in by_ps], "o-", label=lab)
    ax[0].set_xlabel("Sr (%)")
    ax[0].set_ylabel("Mr (MPa)")
    ax[1].set_xlabel("Sr (%)")
    ax[1].set_ylabel("normalised Mr (paper Fig. 14)")
    ax[2].set_xlabel("suction stress p_s (kPa), Eq. (1)")
    ax[2].set_ylabel("Mr (MPa) (paper Fig. 15)")
    save(fig, out / "fig_mr.png", ax)
    figs.append(("fig_mr.png", "Mr against Sr for each deviator stress; normalised Mr (paper Fig. 14); Mr "
                               "against the suction stress of Eq. (1) (paper Fig. 15)."))
    # displacement field by direction (Fig. 16)
    withd = [p for p in per_sr if p["displacement"]]
    if withd:
        fig, ax = _panel_grid(plt, len(withd), (4.5, 4.5), subplot_kw={"projection": "polar"})
        for a, p in zip(ax, withd):
            d = p["displacement"]
            th = np.radians(d["angle_deg"])
            a.bar(th, np.asarray(d["mean_m"]) * 1e6, width=2 * np.pi / len(th), alpha=0.7)
            a.set_title(f"Sr {p['Sr']:.0f} %: mean |u| by direction (um)", fontsize=9)
        fig.tight_layout()
        fig.savefig(out / "fig_displacement.png", dpi=110)
        plt.close(fig)
        figs.append(("fig_displacement.png", "Particle displacements over the loading, averaged by direction in the "
                                             "(radial, axial) plane: 0 deg outwards, 90 deg upwards (paper Fig. 16)."))
    return figs


def _write_markdown(out: Path, s: Dict[str, object], figs: List[Tuple[str, str]]) -> None:
    L: List[str] = ["# LIGGGHTS-Unsat study report", ""]
    spec = s.get("specimen") or {}
    runs = (f"{s['mpi_ranks']} MPI ranks, {s['wall_seconds']} s of LIGGGHTS runs" if s.get("mpi_ranks") is not None
            else "no record of the runs (done.json)")
    L.append(f"{s['particles']} particles, void ratio {spec.get('e', float('nan')):.3f} "
             f"(e_max {spec.get('e_max', float('nan')):.3f}), {runs}.  Water conservation: largest relative change "
             f"of the total water over the Mr tests {s['water_conservation_rel_error']:.1e}.")
    job = s.get("job")
    law = job.get("contact", "hertz") if isinstance(job, dict) else None  # jobs before the option ran Hertz
    L.append("Contact law: " + ("the paper's, PFC3D's linear model with the deformability method (`model hooke/pfc`, "
                                "`docs/contact_law.md`)." if law == "pfc" else
                                "Hertz-Mindlin (`model hertz`), not the paper's (`docs/contact_law.md`)." if law else
                                "not recorded (no `job.json` in the results directory)."))
    L.append("")
    if s.get("paper_comparison"):
        L.append("## Against the paper")
        L.append("")
        L.append("This run beside the seed paper's PFC3D study (its Table 2 and the shapes it describes; "
                 "`paper_comparison.csv`).  The default case of `make run` is small and fast (see "
                 "`docs/main_job.md`), so expect the trends, not the numbers; `make study` is the paper's case.")
        L.append("")
        L += markdown_table(s["paper_comparison"])  # type: ignore[arg-type]
        L.append("")
    co = s.get("bulk_overtakes_meniscus_Sr")
    L.append("## Soil-water characteristic curve")
    L.append("")
    vg = (s.get("swcc_fit") or {}).get("van_genuchten")
    if vg:
        L.append(f"van Genuchten fit: alpha {vg['alpha_per_kPa']:.4g} 1/kPa, n {vg['n']:.4g}, "
                 f"R2 {vg['r2']:.4f} over {vg['points']} points.")
    ae = (s.get("swcc_fit") or {}).get("air_entry_and_residual") or {}
    if ae:
        L.append(f"Air-entry value {ae.get('air_entry_kPa', float('nan')):.4g} kPa, residual suction "
                 f"{ae.get('residual_suction_kPa', float('nan')):.4g} kPa, Sr0 {ae.get('sr0', float('nan')):.4g}.")
    L.append(f"Bulk water overtakes meniscus water at Sr = {co:.1f} % (the paper: about {CROSSOVER_SR_PCT:g} %)."
             if co is not None else
             f"Bulk water does not overtake meniscus water in this series (the paper: at about {CROSSOVER_SR_PCT:g} %).")
    L.append("")
    L.append("Sr is the paper's (summed bridge volumes over the void volume); Sr_once counts the water once where "
             f"bridges overlap.  Marked *: Sr / Sr_once above {PENDULAR_RATIO_LIMIT:g}, where the pendular model "
             "(pairwise bridges) is outside its range (`docs/model.md` Sec. 5).")
    L.append("")
    L.append("| N | Sr (%) | Sr_once (%) | suction (kPa) | meniscus | bulk |")
    L.append("|---|---|---|---|---|---|")
    for r in s["swcc"]:
        L.append(f"| {r['N']:.3g} | {r['Sr']:.3g}{' *' if r['outside_range'] else ''} | {r['Sr_once']:.3g} | "
                 f"{r['suction_kPa']:.4g} | {r['meniscus_fraction']:.3f} | {r['bulk_fraction']:.3f} |")
    L.append("")
    L.append("## Resilient modulus")
    L.append("")
    L.append("| Sr (%) | Sr_once (%) | confining (kPa) | deviator (kPa) | cycle | Mr (MPa) | p_s (kPa) |")
    L.append("|---|---|---|---|---|---|---|")
    for r in s["mr"]:
        flag = " *" if outside_pendular(float(r["Sr"]), float(r["Sr_once"])) else ""
        L.append(f"| {r['Sr']:.1f}{flag} | {r['Sr_once']:.1f} | {r['sigma_c_kPa']:g} | "
                 f"{r['sigma_d_kPa']:g} | {r['cycle']} | {r['Mr_MPa']:.3f} | "
                 f"{r.get('p_s_kPa', float('nan')):.3g} |")
    L.append("")
    for r in s.get("mr_stopped", []):
        L.append(f"{r['case']}: sequence {r['seq']} ({r['sigma_d_kPa']:g} kPa deviator) was stopped by the T307 "
                 f"permanent-strain limit after cycle {r['cycle']}; a specimen in failure reports no Mr (its last "
                 f"cycle's, {r['Mr_MPa']:.3f} MPa, is in `mr.csv`, rule `stopped`), and Table 2 leaves it out.")
        L.append("")
    lo = min(v for mm in TABLE2_MPA.values() for v in mm)
    hi = max(v for mm in TABLE2_MPA.values() for v in mm)
    L.append(f"Table 2 (largest and smallest Mr over the saturations; the paper's Table 2 ranges {lo:.2f}-{hi:.2f} "
             "MPa over its conditions):")
    L.append("")
    L.append("| deviator (kPa) | Mr max (MPa) | Mr min (MPa) |")
    L.append("|---|---|---|")
    for r in s["table2"]:
        L.append(f"| {r['sigma_d_kPa']:g} | {r['Mr_max_MPa']:.3f} | {r['Mr_min_MPa']:.3f} |")
    L.append("")
    for c in s.get("mr_cases", []):
        L.append(f"- {c['case']}: Sr {c['Sr']:.1f} % (Sr_once {c['Sr_once']:.1f} %"
                 f"{'; outside the pendular range' if c['outside_range'] else ''}), "
                 f"largest inertial number {c['inertial_number_max']:.2g}"
                 f"{' (quasi-static: below 1e-3)' if c['inertial_number_max'] < 1e-3 else ' (above 1e-3: not quasi-static; longer pulses, ts, are needed for a measurement)'}"
                 f"{', stopped by the T307 permanent-strain limit' if c['terminated'] else ''}.")
    L.append("")
    if s.get("bridge_models"):
        L += markdown_bridge_models(s["bridge_models"])  # type: ignore[arg-type]
    L.append("## Figures")
    L.append("")
    for f, cap in figs:
        L.append(f"![{cap}]({f})")
        L.append("")
        L.append(cap)
        L.append("")
    if s.get("capillary_stress"):
        table = ["", "Suction stress (Eq. 1) and mean capillary stress of the bonds:", "",
                 "| Sr (%) | p_s (kPa) | p_cap (kPa) | bonds |", "|---|---|---|---|"]
        table += [f"| {r['Sr']:.3g} | {r['p_s_kPa']:.4g} | {r['p_cap_kPa']:.4g} | {r['bonds']} |"
                  for r in s["capillary_stress"]]
        i = L.index("## Resilient modulus")
        L[i:i] = table + [""]
    L.append("Tables: `swcc.csv`, `suction_stress.csv`, `capillary_stress.csv`, `mr.csv`, `mr_cycles.csv`, "
             "`table2.csv`, `paper_comparison.csv`"
             + (", `bridge_models.csv`, `bridge_models_mr.csv`" if s.get("bridge_models") else "")
             + "; all numbers: `summary.json`.")
    (out / "report.md").write_text("\n".join(L) + "\n")
