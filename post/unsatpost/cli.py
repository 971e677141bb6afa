"""Command line: ``unsatpost run|study|case|report|water|swcc|mr|grading|scale|bridge|bridge-table``."""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path
from typing import List, Optional

from .bridge import BridgeError, bridge
from .readers import MalformedFileError, read_table
from .water import water_budget


def main(argv: Optional[List[str]] = None) -> int:
    p = argparse.ArgumentParser(prog="unsatpost", description="LIGGGHTS-Unsat post-processing")
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="the main job: run the default case and post-process it")
    r.add_argument("--np", type=int, default=2, help="MPI ranks (default 2)")
    r.add_argument("--out", type=Path, default=Path("results"), help="output directory")
    lmp_help = "lmp_unsat executable (default: $UNSAT_LMP, the checkout's build/, or PATH)"
    r.add_argument("--lmp", type=Path, default=None, help=lmp_help)
    r.add_argument("--job", type=Path, default=None, help="JSON file of MainJob fields (default: the embedded case)")
    st = sub.add_parser("study", help="the paper-scale study (or, with --slurm, a Slurm job array for it)")
    st.add_argument("--np", type=int, default=2, help="MPI ranks per case")
    st.add_argument("--out", type=Path, default=Path("study"), help="output directory")
    st.add_argument("--job", type=Path, default=None, help="JSON file of MainJob fields (default: the paper-scale case)")
    st.add_argument("--slurm", action="store_true", help="write study.sbatch and submit.sh instead of running")
    st.add_argument("--lmp", type=Path, default=None, help=lmp_help)
    ca = sub.add_parser("case", help="run one case of a job (by its index; used by the Slurm array)")
    ca.add_argument("index", type=int)
    ca.add_argument("--np", type=int, default=2)
    ca.add_argument("--out", type=Path, required=True)
    ca.add_argument("--job", type=Path, required=True)
    ca.add_argument("--lmp", type=Path, default=None, help=lmp_help)
    rep = sub.add_parser("report", help="report.md, summary.json, tables and figures from a run's case directories")
    rep.add_argument("out", type=Path, help="the run's output directory (holds specimen/, swcc/, mr_Sr*/)")
    w = sub.add_parser("water", help="summarise a water table written by fix unsat/water + fix print")
    w.add_argument("table", type=Path)
    sw = sub.add_parser("swcc", help="wetting series (log of inputs/swcc_series.in) -> table, Eq. (2) fit, plot")
    sw.add_argument("log", type=Path)
    sw.add_argument("--out", type=Path, default=Path("."), help="output directory")
    mr = sub.add_parser("mr", help="per-cycle file of fix servo/haversine -> reported Mr per sequence, table, plot")
    mr.add_argument("cycles", type=Path)
    mr.add_argument("--history", type=Path, default=None, help="history.txt of inputs/mr_test.in (loops)")
    mr.add_argument("--out", type=Path, default=Path("."), help="output directory")
    gr = sub.add_parser("grading", help="grading CSV -> LIGGGHTS include file for the specimen deck")
    gr.add_argument("csv", type=Path)
    gr.add_argument("--out", type=Path, required=True, help="include file to write")
    gr.add_argument("--density", type=float, default=2690.0, help="particle density [kg/m^3]")
    gr.add_argument("--type", type=int, default=1, help="atom type of the specimen particles")
    gr.add_argument("--scale", type=float, default=1.0, help="multiply every size by this factor")
    sc = sub.add_parser("scale", help="specimen.data (+ specimen.json) of write_data scaled by a length factor")
    sc.add_argument("data", type=Path)
    sc.add_argument("--factor", type=float, required=True, help="length scale factor [-]")
    sc.add_argument("--out", type=Path, required=True, help="data file to write (a .json beside it if one is beside the input)")
    b = sub.add_parser("bridge", help="one bridge through unsat-bridge (JSON)")
    b.add_argument("--r1", type=float, required=True)
    b.add_argument("--r2", type=float, required=True)
    b.add_argument("--gap", type=float, required=True)
    g = b.add_mutually_exclusive_group(required=True)
    g.add_argument("--neck-ratio", type=float)
    g.add_argument("--volume", type=float)
    b.add_argument("--theta", type=float, default=0.0, help="contact angle [degrees]")
    b.add_argument("--gamma", type=float, default=0.0728, help="surface tension [N/m]")
    b.add_argument("--exact", action="store_true",
                   help="also the exact (Young-Laplace) bridge of that volume, under the key 'exact' (needs --volume)")
    bt = sub.add_parser("bridge-table", help="a table of exact (Young-Laplace) bridges for the young-laplace bridge model")
    bt.add_argument("--out", type=Path, required=True, help="table file to write (docs/model.md Sec. 9)")
    bt.add_argument("--theta", type=float, nargs=3, default=None, metavar=("LO", "HI", "N"),
                    help="contact angles [degrees]: N nodes from LO to HI (default: 0 only)")
    bt.add_argument("--q", type=float, nargs=3, default=None, metavar=("LO", "HI", "N"),
                    help="radius ratios R2/R1 (smaller over larger): N nodes from LO to HI, regular in p = sqrt(1 - R2/R1) (default 0.15 1 18)")
    bt.add_argument("--q-extra", type=float, nargs="+", default=[], metavar="Q",
                    help="more radius-ratio nodes R2/R1 (default: none; the shipped table adds 0.9816, halving the "
                         "third p interval, docs/model.md Sec. 9)")
    bt.add_argument("--volume", type=float, nargs=3, default=None, metavar=("LO", "HI", "N"),
                    help="volumes V/R2^3, N nodes even in ln V (default 1e-8 1.5 50; with --extend: OLD's volume axis)")
    bt.add_argument("--volume-extra", type=float, nargs="+", default=[], metavar="V",
                    help="more volume nodes V/R2^3, between LO and HI (default: none; the shipped table adds 0.843 1.238, "
                         "halving the last two intervals, docs/model.md Sec. 9)")
    bt.add_argument("--w", type=int, default=None, help="gap nodes from rupture to contact (default 44)")
    bt.add_argument("--w-map", type=float, default=None, metavar="KAPPA",
                    help="the w nodes' crowding at contact, over gaps of KAPPA sqrt(V) [R2] (default 0.25)")
    bt.add_argument("--u", type=int, default=None, help="gap nodes from contact to h_min, the deepest overlap (default 8)")
    bt.add_argument("--h-min", type=float, nargs=2, default=None, metavar=("A", "B"),
                    help="the table's smallest gap h_min(V) = -A sqrt(V) / sqrt(1 + (A/B)^2 V) [R2] (default 0.1 0.05)")
    bt.add_argument("--extend", type=Path, default=None, metavar="OLD",
                    help="take every axis, and every bridge, from table OLD; solve only the volume nodes (--volume and "
                         "--volume-extra, which must hold OLD's) and radius-ratio nodes (--q-extra) OLD lacks (not with "
                         "--theta, --q, --w, --u, --h-min, --w-map)")
    bt.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="processes (default: the cores)")
    a = p.parse_args(argv)
    try:
        if a.cmd == "run":
            from .run import main_run

            if a.np < 1:
                p.error("--np must be >= 1")
            from .run import load_job

            main_run(a.np, a.out, lmp=a.lmp, job=load_job(a.job) if a.job else None)
        elif a.cmd in ("study", "case"):
            from .pipeline import run_cases
            from .locate import executable
            from .run import load_job, main_run, slurm_script, study_job

            if a.np < 1:
                p.error("--np must be >= 1")
            job = load_job(a.job) if a.job else study_job()
            if a.cmd == "study" and a.slurm:
                a.out.mkdir(parents=True, exist_ok=True)
                jf = a.out / "study_job.json"
                if not a.job:
                    import dataclasses

                    jf.write_text(json.dumps(dataclasses.asdict(job), indent=1) + "\n")
                else:
                    jf.write_text(a.job.read_text())
                print(f"wrote {slurm_script(job, a.out, a.np, jf, a.lmp)} and {a.out / 'submit.sh'}")
            elif a.cmd == "study":
                main_run(a.np, a.out, lmp=a.lmp, job=job)
            else:
                cases = job.cases()
                if not 0 <= a.index < len(cases):
                    p.error(f"case index {a.index} not in 0..{len(cases) - 1}")
                run_cases(executable("lmp_unsat", a.lmp), [cases[a.index]], a.out, a.np)
        elif a.cmd == "report":
            from .pipeline import recorded_runs
            from .report import build_report
            from .run import recorded_job

            from .bridge_models import EXACT_SUFFIX, exact_case

            done = sorted(p.name for p in a.out.glob("mr_Sr*") if (p / "cycles.txt").exists())
            mr_cases = [c for c in done if not c.endswith(EXACT_SUFFIX)]
            exact_swcc = exact_case("swcc")
            meta = recorded_runs(a.out)
            meta["job"] = recorded_job(a.out)  # the contact law and programme the run used (None: not recorded)
            s = build_report(a.out, mr_cases, meta,
                             exact_swcc_case=exact_swcc if (a.out / exact_swcc / "log.liggghts").exists() else None,
                             exact_mr_cases=[c for c in done if c.endswith(EXACT_SUFFIX)])
            print(json.dumps({k: s[k] for k in ("particles", "water_conservation_rel_error",
                                                "bulk_overtakes_meniscus_Sr", "table2")}, indent=2))
        elif a.cmd == "swcc":
            from .swcc import fit_sr_polynomial, plot_series, read_series, swcc_characteristics

            series = read_series(a.log)
            a.out.mkdir(parents=True, exist_ok=True)
            series.table.to_csv(a.out / "swcc.csv")
            fit = fit_sr_polynomial(series["N"], 100 * series["Sr"])
            plot_series(series, fit, a.out / "swcc.png")
            out = {"fit_Sr_percent_of_N": fit, "swcc": series.records()}
            out.update(swcc_characteristics(series))
            (a.out / "swcc_fit.json").write_text(json.dumps(out, indent=2) + "\n")
            print(json.dumps({k: out[k] for k in out if k != "swcc"}, indent=2))
        elif a.cmd == "mr":
            from .mr import plot_mr, read_cycles, reported_mr, terminated

            t = read_cycles(a.cycles)
            a.out.mkdir(parents=True, exist_ok=True)
            t.to_csv(a.out / "mr_cycles.csv")
            stopped = terminated(a.cycles)
            rep = [vars(r) for r in reported_mr(t, stopped=stopped)]
            res = {"reported": rep, "terminated": stopped, "cycles": len(t)}
            plot_mr(t, a.out / "mr.png", history=a.history)
            (a.out / "mr.json").write_text(json.dumps(res, indent=2) + "\n")
            print(json.dumps(res, indent=2))
        elif a.cmd == "grading":
            from .grading import read_grading, write_liggghts_include

            g = read_grading(a.csv)
            if a.scale != 1.0:
                g = g.scaled(a.scale)
            write_liggghts_include(g, a.out, density=a.density, atom_type=a.type, source=a.csv.name)
            print(json.dumps({"classes": [{"d_m": d, "mass_fraction": f} for d, f in g.classes()]}, indent=2))
        elif a.cmd == "scale":
            from .specimen import scale_data, scale_specimen_json

            n = scale_data(a.data, a.out, a.factor)
            res = {"atoms": n, "factor": a.factor, "data": str(a.out)}
            js = a.data.with_suffix(".json")
            if js.exists():
                res["json"] = scale_specimen_json(js, a.out.with_suffix(".json"), a.factor)
            print(json.dumps(res, indent=2))
        elif a.cmd == "bridge-table":
            from . import bridge_table as bt_

            def axis(name: str, lo: float, hi: float, n: float) -> "bt_.Axis":
                if n != int(n) or n < 1:
                    p.error(f"--{name} N must be a whole number >= 1, got {n}")
                return bt_.Axis(name, lo, hi, int(n))

            old = None
            if a.extend is not None:
                try:
                    old = bt_.read(a.extend)
                except ValueError as exc:
                    p.error(f"--extend {a.extend}: {exc}")
            if a.volume is None and old is not None:
                lnv = old.lnv  # the table's own volume axis
                vol = [math.exp(lnv.lo), math.exp(lnv.hi)]
            else:
                vol = a.volume or [1e-8, 1.5, 50]
                if not 0 < vol[0] < vol[1]:
                    p.error("--volume needs 0 < LO < HI")
                lnv = axis("lnV", math.log(vol[0]), math.log(vol[1]), vol[2])
            if a.volume_extra:
                if not all(vol[0] < x < vol[1] for x in a.volume_extra):
                    p.error(f"--volume-extra: each volume must lie between --volume's LO and HI ({vol[0]:g}, {vol[1]:g})")
                lnv = bt_.with_nodes(lnv, [math.log(x) for x in a.volume_extra])
            if not all(0.0 < x <= 1.0 for x in a.q_extra):
                p.error("--q-extra: each radius ratio R2/R1 must lie in (0, 1]")
            p_extra = [math.sqrt(1.0 - x) for x in a.q_extra]
            said = "made by: unsatpost " + " ".join(argv or sys.argv[1:])
            if old is not None:
                fixed = [o for o, v in (("--theta", a.theta), ("--q", a.q), ("--w", a.w), ("--u", a.u), ("--h-min", a.h_min),
                                        ("--w-map", a.w_map)) if v is not None]
                if fixed:
                    p.error(f"--extend takes the table's own axes: {', '.join(fixed)} cannot be given with it")
                try:
                    table = bt_.extend(old, lnv, bt_.with_nodes(old.p, p_extra), jobs=a.jobs)
                except ValueError as exc:
                    p.error(f"--extend {a.extend}: {exc}")
                said = said.replace("made by:", "extended by:")
            else:
                theta = a.theta or [0.0, 0.0, 1]
                th = axis("theta", math.radians(theta[0]), math.radians(theta[1]), theta[2])
                q = a.q or [0.15, 1.0, 18]
                try:
                    p_ax = bt_.with_nodes(bt_.p_axis(q[0], q[1], axis("q", *q).n), p_extra)
                except ValueError as exc:
                    p.error(f"--q: {exc}")
                h_min = a.h_min or [0.1, 0.05]
                table = bt_.make(th, p_ax, lnv, axis("w", 0.0, 1.0, 44 if a.w is None else a.w), axis("u", 0.0, 1.0, 8 if a.u is None else a.u), h_min[0],
                                 h_min[1], kappa=bt_.KAPPA if a.w_map is None else a.w_map, jobs=a.jobs)
            bt_.write(table, a.out, comments=[said])
            print(json.dumps({"table": str(a.out), "nodes": int(table.values.size // len(bt_.yl.FIELDS)),
                              "bytes": a.out.stat().st_size}, indent=2))
        elif a.cmd == "water":
            print(json.dumps(water_budget(read_table(a.table)), indent=2))
        else:
            if a.exact and a.volume is None:
                p.error("--exact needs --volume")
            res = bridge(a.r1, a.r2, a.gap, neck_ratio=a.neck_ratio, volume=a.volume, theta_deg=a.theta, gamma=a.gamma)
            if a.exact:
                from .young_laplace import bridge_si

                res["exact"] = bridge_si(a.r1, a.r2, a.gap, a.volume, a.theta, a.gamma)
            print(json.dumps(res, indent=2))
    except (MalformedFileError, BridgeError, FileNotFoundError, RuntimeError, ValueError) as exc:  # NoExactBridge is a ValueError
        print(f"unsatpost: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
