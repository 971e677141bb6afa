#!/usr/bin/env python3
"""LIGGGHTS-Unsat benchmark harness (``make bench``; docs/performance.md).

Runs each benchmark ``--repeat`` times and writes ``bench/results/``:
``bench.csv`` (one row per figure: median, min, max, repeats), ``bench.md``
(the same as a table, with the machine, commit and rank counts) and
``bench.png``.  Not part of the test suite: these are measurements.

Benchmarks (packings from bench/packing.in, built once and cached in
bench/cache/):

1. cost per time step of plain Hertz, LIGGGHTS' easo/capillary/viscous,
   capillary/unsat with meniscus water only and complete, each as a ratio
   to plain Hertz measured in the same harness run; in two regimes: free
   (the wetted packing contracts under its capillary forces) and settled
   (after damped creep: the quasi-static regime of a loaded specimen), and
   with the toroidal and Lian rupture rules;
   plain Hertz also on the complete model's settled configuration, each
   grain held where it is (the water pulls the packing into contact; let
   go, the dry packing loses about 90 % of those contacts), alternated with
   the complete model's settled runs: the water model's own cost; every
   row reports its contacts at the start and end of the timed steps;
   1b. the complete model against ``resolve_tol`` (the accuracy of the
   adaptive window of the line between neck solves; 0: the fixed window):
   cost and the share of the bridges on the line;
   1a. the complete model with toroidal and with exact (``young_laplace``)
   bridges, the runs alternated, the ratio the median of the pairs' ratios;
   1c. the floor of the physics: the kernel's own work per bridge
   (``build/kernel_floor``, no LIGGGHTS: a bridge on its line, a warm neck
   solve, a bulk-triangle test), and with the settled complete model's
   bridge count and line share, plain Hertz plus that work alone -- what
   any implementation of this physics costs at least;
2. MPI strong scaling of plain and complete: 1, 2 and 4 ranks (4 is
   oversubscribed on a 2-core machine and marked so);
3. time per 100,000 steps against particle count (complete model, settled);
4. memory per particle (LIGGGHTS' "Memory usage per processor"), and the
   time per haversine loading cycle of the paper-scale specimen
   (``--cycle-specimen``, default build/specimens/paper_gap_20k.data, made by
   ``make specimens``: the Mr deck on it, wet and dry, one T307 sequence-8
   cycle at a short time scale; the cost per step of the loading chunks
   times the steps of one cycle at time scales 0.1 and 1 gives the time per
   cycle), and plain Hertz on the same grains without the rig, let go
   (bench/specimen_plain.in: they lose most of their contacts) and held by
   rigid walls where the rig holds them (bench/specimen_walls.in: contacts
   kept): the rig's own cost.

Usage: ``python bench/run_bench.py [--quick] [--repeat 3] [--np 2]``.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import platform
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Dict, List, Optional, Tuple

from unsatpost.pipeline import deck_variables, mpi_env, mpirun_command
from unsatpost.progress import RunProgress

ROOT = Path(__file__).resolve().parents[1]
LMP = ROOT / "build" / "lmp_unsat"
CACHE = ROOT / "bench" / "cache"
OUT = ROOT / "bench" / "results"
MODELS = {1: "plain hertz", 2: "easo/capillary/viscous", 3: "unsat meniscus only", 4: "unsat complete"}

DEFAULT_RT = "1e-05 (default)"  # unsat::kDefaultResolveTol, as the floor rows name it
_LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
_MEM = re.compile(r"Memory usage per processor = ([0-9.eE+-]+) Mbytes")
_NEIGH = re.compile(r"Ave neighs/atom = ([0-9.eE+-]+)")
_FACTOR = re.compile(r"bond range factor ([0-9.eE+-]+)")


def lmp(deck: Path, np_ranks: int, variables: Dict[str, str], wd: Path) -> str:
    """Run one deck; returns its screen output (raises with the tail on
    failure).  A run longer than a minute shows a progress line (steps,
    steps per second) every minute."""
    wd.mkdir(parents=True, exist_ok=True)
    cmd = mpirun_command(np_ranks) + [str(LMP), "-in", str(deck), "-log", "none"]
    for k, v in deck_variables(deck, variables).items():
        cmd += ["-var", k, v]
    prog = RunProgress(f"    {deck.name} in {wd.name}", every=60.0)
    out: List[str] = []
    with subprocess.Popen(cmd, cwd=wd, env=mpi_env(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          errors="replace") as p:
        assert p.stdout is not None
        for line in p.stdout:
            out.append(line)
            prog.feed(line)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n" + "".join(out[-20:]))
    return "".join(out)


def packing(n: int, np_ranks: int) -> Path:
    """The cached packing of about n grains (built on first use)."""
    CACHE.mkdir(parents=True, exist_ok=True)
    f = CACHE / f"packing_{n}.data"
    if not f.exists():
        print(f"  building the {n}-grain packing (cached in {f.relative_to(ROOT)}) ...", flush=True)
        tmp = f.with_suffix(".tmp")
        lmp(ROOT / "bench" / "packing.in", np_ranks, {"n": n, "out": tmp}, CACHE)
        tmp.rename(f)
    return f


def cost(n: int, model: int, np_ranks: int, steps: int, settle: int, lian: bool = True,
         resolve_tol: Optional[float] = None, start: Optional[Path] = None,
         save: Optional[Path] = None, young_laplace: bool = False, N: Optional[float] = None,
         hold: bool = False) -> Dict[str, float]:
    """One timed run of bench/cost.in: seconds per step, memory, neighbours
    per atom, the bond range factor (unsat models), water figures.  lian:
    rupture at Lian's gap (the model's default) or the toroidal limit;
    resolve_tol: the adaptive window's accuracy (0: the fixed window);
    start: a data file instead of the cached packing; save: write the
    configuration after the settling steps there; young_laplace: exact
    bridges from the shipped table (model 4); hold: the timed steps hold
    every grain where it starts (forces and velocities zeroed: the contacts
    of ``start`` are kept).  Every run reports its contacts (pairs in
    touch) at the start and the end of its timed steps."""
    v = {"packing": start or packing(n, 2), "model": model, "steps": steps, "settle": settle, "lian": int(lian)}
    if young_laplace:
        v["yl"], v["table"] = 1, ROOT / "inputs" / "bridge_tables" / "exact_theta0.table"
    if N is not None:
        v["N"] = N
    if resolve_tol is not None:
        v["rt"] = resolve_tol
    if save is not None:
        v["wsave"], v["wdata"] = 1, save
    if hold:
        v["hold"] = 1
    out = lmp(ROOT / "bench" / "cost.in", np_ranks, v, OUT / "work")
    loops = _LOOP.findall(out)
    if not loops:
        raise RuntimeError("no 'Loop time' line in the output")
    t, procs, nsteps, atoms = loops[-1]
    mem = _MEM.findall(out)
    res = {"s_per_step": float(t) / int(nsteps), "atoms": int(atoms), "procs": int(procs),
           "mem_MB_per_proc": float(mem[-1]) if mem else float("nan")}
    nb = _NEIGH.findall(out)
    if nb:
        res["neighbours_per_atom"] = float(nb[-1])
    fac = _FACTOR.findall(out)
    if fac:
        res["bond_range_factor"] = float(fac[-1])
    # last thermo row of the unsat models: Sr, bridges, bulk bonds, line
    # fraction; ruptures and bond-graph rebuilds over the timed run (its
    # first and last rows)
    rows = [l.split() for l in out.splitlines() if re.match(r"^\s*\d+\s+\d+\s", l)]
    if len(rows) >= 2:  # contacts: the last column (bench/cost.in)
        res["contacts_start"], res["contacts_end"] = float(rows[-2][-1]), float(rows[-1][-1])
    if model >= 3 and len(rows) >= 2 and len(rows[-1]) >= 11:
        r, r0 = rows[-1], rows[-2]
        res.update({"Sr": float(r[3]), "bridges": float(r[4]), "bulk_bonds": float(r[5]),
                    "line_fraction": float(r[6]), "evaluations_per_solve": float(r[7]),
                    "bulk_triangles": float(r[8]), "ruptures_timed": float(r[9]) - float(r0[9]),
                    "graph_builds_per_step": (float(r[10]) - float(r0[10])) / steps})
    return res


def cycle_cost(specimen: Path, np_ranks: int, ts: float, sr: float, contact: str = "hertz") -> Dict[str, float]:
    """The Mr deck (inputs/mr_test.in) on a specimen: wetted to ``sr``, one
    T307 sequence-8 cycle after its hold, no conditioning, at time scale
    ``ts``, with contact law ``contact`` (inputs/contact_law.in; hertz, the
    law of the plain-Hertz baselines, by default).  Returns the seconds per step of the loading chunks (each one
    cycle period long: its step count is the steps per cycle), the steps per
    cycle, atoms and memory per particle."""
    wd = OUT / "work" / f"cycle_Sr{sr:g}"
    v = {"specimen": specimen.resolve(), "Sr": sr, "seqs": "8", "cycles": 1, "cond": 0, "ts": ts,
         "t_ramp": 0.5 * ts, "hist": 1000, "maxbonds": 160, "contact": contact, "out": wd.resolve()}
    out = lmp(ROOT / "inputs" / "mr_test.in", np_ranks, v, wd)
    loops = [(float(t), int(p), int(n), int(na)) for t, p, n, na in _LOOP.findall(out)]
    if not loops:
        raise RuntimeError("no 'Loop time' line in the Mr deck's output")
    period = max(n for _, _, n, _ in loops)
    chunks = [(t, n, na) for t, _, n, na in loops if n == period]
    mem = _MEM.findall(out)
    atoms = chunks[-1][2]
    return {"s_per_step": sum(t for t, _, _ in chunks) / sum(n for _, n, _ in chunks), "steps_per_cycle": period,
            "atoms": atoms, "bytes_per_particle": (float(mem[-1]) * np_ranks * 1e6 / atoms) if mem else float("nan")}


def specimen_plain_cost(specimen: Path, np_ranks: int, steps: int, walls: bool = False) -> Dict[str, float]:
    """Plain Hertz on the specimen's grains without the rig: let go
    (bench/specimen_plain.in) or held by rigid walls where the rig holds
    them (walls, bench/specimen_walls.in).  Seconds per step and atoms."""
    deck = "specimen_walls" if walls else "specimen_plain"
    out = lmp(ROOT / "bench" / f"{deck}.in", np_ranks, {"specimen": specimen.resolve(), "steps": steps},
              OUT / "work" / deck)
    t, _, nsteps, atoms = _LOOP.findall(out)[-1]
    return {"s_per_step": float(t) / int(nsteps), "atoms": int(atoms)}


MEASURED = ("Sr", "bridges", "bulk_bonds", "line_fraction", "mem_MB_per_proc", "neighbours_per_atom",
            "bond_range_factor", "ruptures_timed", "graph_builds_per_step", "contacts_start", "contacts_end")


def measured(run: Dict[str, float]) -> Dict[str, float]:
    """The figures of one cost run that a table row shows beside its time."""
    return {k: run[k] for k in MEASURED if k in run}


def repeat(fn, k: int) -> Tuple[List[float], Dict[str, float]]:
    vals, last = [], {}
    for _ in range(k):
        last = fn()
        vals.append(last["s_per_step"])
    return vals, last


def paired(fa, fb, k: int) -> Tuple[List[float], List[float], Dict[str, float]]:
    """k runs of fa and of fb, alternated (a, b, a, b, ...) so that a drift
    in the machine's speed falls on both alike; the s/step of each and fb's
    last result."""
    va, vb, last = [], [], {}
    for _ in range(k):
        va.append(fa()["s_per_step"])
        last = fb()
        vb.append(last["s_per_step"])
    return va, vb, last


def git_commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                              text=True).stdout.strip() or "unknown"
    except OSError:
        return "unknown"


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--np", type=int, default=2, help="ranks for the cost benchmarks")
    ap.add_argument("--n", type=int, default=20000, help="grains of the main packing")
    ap.add_argument("--steps", type=int, default=200, help="timed steps per run")
    ap.add_argument("--sizes", default="2000,9000,20000,27000", help="particle counts for the size scan")
    ap.add_argument("--quick", action="store_true", help="4,000 grains, 1 repeat, 100 steps (a smoke run)")
    ap.add_argument("--cycle-specimen", type=Path, default=ROOT / "build" / "specimens" / "paper_gap_20k.data",
                    help="specimen data file for the time per loading cycle (skipped if missing)")
    ap.add_argument("--cycle-ts", type=float, default=0.01, help="time scale of the timed cycle")
    ap.add_argument("--cycle-sr", type=float, default=0.4, help="degree of saturation of the timed cycle")
    ap.add_argument("--cycle-contact", default="hertz", choices=("hertz", "pfc"),
                    help="contact law of the timed cycle (hertz: the baselines' law)")
    ap.add_argument("--only", default="", help="comma list of benchmarks to run: cost,young_laplace,resolve,floor,scaling,size,cycle")
    a = ap.parse_args(argv)
    if a.quick:
        a.n, a.repeat, a.steps, a.sizes = 4000, 1, 100, "2000,4000"
    if not LMP.exists():
        print("build/lmp_unsat missing: run make first", file=sys.stderr)
        return 2
    OUT.mkdir(parents=True, exist_ok=True)
    rows: List[Dict[str, object]] = []
    t0 = time.time()

    def record(bench: str, case: str, vals: List[float], extra: Dict[str, object]) -> None:
        med = statistics.median(vals)
        row = {"benchmark": bench, "case": case, "median": med, "min": min(vals), "max": max(vals),
               "repeats": len(vals)}
        row.update(extra)
        rows.append(row)
        print(f"  [{time.time() - t0:7.1f} s] {bench:12s} {case:48s} {med:.4g}", flush=True)

    only = set(x for x in a.only.split(",") if x)
    # the settled regime's plain-Hertz cost and complete-model runs (by resolve_tol), for the floor
    settled_plain: Optional[float] = None
    settled_complete: Dict[str, Dict[str, float]] = {}

    def want(b: str) -> bool:
        return not only or b in only

    # 1. cost per step, ratios to plain in the same harness run
    if want("cost"):
        print(f"1. cost per step, {a.n} grains, {a.np} ranks, {a.steps} steps, {a.repeat} repeats")
        for regime, settle in (("free", 0), ("settled", 1000)):
            base_vals, base = repeat(lambda: cost(a.n, 1, a.np, a.steps, settle, False), a.repeat)
            base_med = statistics.median(base_vals)
            if regime == "settled":
                settled_plain = base_med
            record("cost", f"{regime}: {MODELS[1]} [ms/step]", [1e3 * v for v in base_vals],
                   dict({"ratio_to_plain": 1.0, "ranks": a.np, "atoms": base["atoms"]}, **measured(base)))
            for model in (2, 3, 4):
                for lian in ((True, False) if model >= 3 else (True,)):
                    name = MODELS[model] + ("" if lian else " (toroidal rupture)")
                    if regime == "settled" and model == 4 and lian:
                        # the water pulls the settled packing into contact (several
                        # times the contacts of the dry one): plain Hertz on the
                        # complete model's settled configuration, each grain held
                        # where it is (let go, the dry packing loses about 90 % of
                        # those contacts in 1,000 steps), evaluates the same
                        # contacts, so the ratio to it is the water model's own
                        # cost.  The two runs alternate, and the ratio is the median
                        # of the pairs' ratios, so that the machine's drift over the
                        # harness run falls on both alike
                        wet = (OUT / "work" / "settled_wet.data").resolve()
                        runs = []
                        for _ in range(a.repeat):
                            cw = cost(a.n, model, a.np, a.steps, settle, lian, save=wet)
                            runs.append((cw, cost(a.n, 1, a.np, a.steps, 1, start=wet, hold=True)))
                        vals = [cw["s_per_step"] for cw, _ in runs]
                        held = [ph["s_per_step"] for _, ph in runs]
                        last, last_held = runs[-1]
                        settled_complete[DEFAULT_RT] = dict(last, s_per_step=statistics.median(vals))
                    else:
                        vals, last = repeat(lambda: cost(a.n, model, a.np, a.steps, settle, lian), a.repeat)
                    extra = {"ratio_to_plain": statistics.median(vals) / base_med, "ranks": a.np, "atoms": last["atoms"]}
                    record("cost", f"{regime}: {name} [ms/step]", [1e3 * v for v in vals], dict(extra, **measured(last)))
                    if regime == "settled" and model == 4 and lian:
                        record("cost", f"{regime}: {MODELS[1]} on the complete model's contacts, held [ms/step]",
                               [1e3 * v for v in held],
                               dict({"ratio_to_plain": statistics.median(held) / base_med, "ranks": a.np,
                                     "atoms": last_held["atoms"]}, **measured(last_held)))
                        record("cost", f"{regime}: {MODELS[4]} / plain Hertz on its contacts, held [-]",
                               [c / p for c, p in zip(vals, held)], {"ranks": a.np, "atoms": last["atoms"]})

    # 1a. the bridge model: toroidal (the paper's) against young_laplace (exact
    # bridges from the table), the complete model in the settled regime, at a
    # neck ratio whose bridges the shipped table holds (V/R2^3 <= 0.1)
    if want("young_laplace"):
        print("1a. complete model (settled, N 0.3): toroidal against young_laplace bridges")
        # the two alternated; the ratio is the median of each pair's (run k of one over run k of the other)
        tor_vals, yl_vals, last = paired(lambda: cost(a.n, 4, a.np, a.steps, 1000, N=0.3),
                                         lambda: cost(a.n, 4, a.np, a.steps, 1000, young_laplace=True, N=0.3), a.repeat)
        record("young_laplace", "toroidal bridges, N 0.3 [ms/step]", [1e3 * v for v in tor_vals], {"ratio_to_toroidal": 1.0})
        record("young_laplace", "young_laplace bridges, N 0.3 [ms/step]", [1e3 * v for v in yl_vals],
               {"ratio_to_toroidal": statistics.median(y / t for y, t in zip(yl_vals, tor_vals)), "ranks": a.np,
                "atoms": last["atoms"], "bridges": last.get("bridges", float("nan")), "Sr": last.get("Sr", float("nan"))})

    # 1b. the line between solves: cost and share of the bridges on it against
    # resolve_tol (0: the fixed window resolve_gap 5e-5)
    if want("resolve"):
        print("1b. complete model (settled) against resolve_tol")
        for rt in (0.0, 1e-6, 1e-5, 1e-4):
            vals, last = repeat(lambda: cost(a.n, 4, a.np, a.steps, 1000, resolve_tol=rt), a.repeat)
            if rt == 1e-5:  # the cost benchmark's run at the default: one floor row per resolve_tol
                settled_complete.pop(DEFAULT_RT, None)
            name = f"{rt:g}" if rt > 0 else "0 (fixed window 5e-5)"
            settled_complete[name] = dict(last, s_per_step=statistics.median(vals))
            record("resolve", f"resolve_tol {name} [ms/step]", [1e3 * v for v in vals],
                   {"ranks": a.np, "atoms": last["atoms"], "resolve_tol": rt,
                    "line_fraction": last.get("line_fraction", float("nan")),
                    "evaluations_per_solve": last.get("evaluations_per_solve", float("nan"))})

    # 1c. the floor of the physics: the kernel's own work per bridge and step
    if want("floor"):
        print("1c. the kernel's cost per bridge (build/kernel_floor, no LIGGGHTS)")
        exe = ROOT / "build" / "kernel_floor"
        if not exe.exists():
            raise RuntimeError(f"{exe} missing: run 'make {exe.relative_to(ROOT)}'")
        runs = [json.loads(subprocess.run([str(exe), "50000", "5"], capture_output=True, text=True,
                                          check=True).stdout) for _ in range(a.repeat)]
        for key, label in (("ns_line", "bridge on its line"), ("ns_solve", "warm neck solve"),
                           ("ns_eval", "one bridge evaluation"), ("ns_triangle", "one bulk-triangle test")):
            record("floor", f"{label} [ns]", [r[key] for r in runs],
                   {"evaluations_per_solve": runs[-1]["evaluations_per_solve"]})
        for g in ("2e-5", "2e-4", "1e-3"):
            record("floor", f"line's force error at resolve_gap {g} [-]", [r[f"line_error_{g}"] for r in runs],
                   {"relative_to": "the gorge force"})
        t_line = statistics.median(r["ns_line"] for r in runs) * 1e-9
        t_solve = statistics.median(r["ns_solve"] for r in runs) * 1e-9
        t_tri = statistics.median(r["ns_triangle"] for r in runs) * 1e-9
        # with the bridge counts and line shares of the settled complete-model
        # runs of this harness run (cost and resolve benchmarks)
        plain = settled_plain
        for rt_name, c in (settled_complete.items() if plain is not None else ()):
            if "bridges" not in c:
                continue
            per_rank = c["bridges"] / a.np
            f_line = c["line_fraction"]
            kernel = (per_rank * (f_line * t_line + (1.0 - f_line) * t_solve)
                      + c.get("bulk_triangles", 0.0) / a.np * t_tri)
            record("floor", f"settled, resolve_tol {rt_name}: plain Hertz + the kernel's work alone [ms/step]",
                   [1e3 * (plain + kernel)],
                   {"ratio_to_plain": 1.0 + kernel / plain, "ranks": a.np, "bridges": c["bridges"],
                    "line_fraction": f_line, "bulk_triangles": c.get("bulk_triangles", float("nan")),
                    "measured_ratio_to_plain": c["s_per_step"] / plain,
                    "solve_share_for_1.3x": max(0.0, (0.3 * plain / per_rank - t_line) / (t_solve - t_line))})

    # 2. strong scaling (settled)
    if want("scaling"):
        print("2. MPI strong scaling (settled regime)")
        for model in (1, 4):
            t1 = None
            for nr in (1, 2, 4):
                vals, last = repeat(lambda: cost(a.n, model, nr, a.steps, 1000), a.repeat)
                med = statistics.median(vals)
                t1 = med if nr == 1 else t1
                sp = t1 / med
                over = nr > (os.cpu_count() or 1)
                record("scaling", f"{MODELS[model]}, {nr} ranks{' (oversubscribed)' if over else ''} [ms/step]",
                       [1e3 * v for v in vals], {"speedup": sp, "efficiency": sp / nr, "ranks": nr,
                                                 "oversubscribed": over})

    # 3. time per 100,000 steps against particle count; 4. memory per particle
    if want("size"):
        print("3./4. size scan (complete model, settled) and memory per particle")
        for n in [int(s) for s in a.sizes.split(",") if s]:
            vals, last = repeat(lambda: cost(n, 4, a.np, a.steps, 1000), a.repeat)
            mem_pp = last["mem_MB_per_proc"] * last["procs"] * 1e6 / last["atoms"]
            record("size", f"{last['atoms']} atoms [s per 100,000 steps]", [1e5 * v for v in vals],
                   {"atoms": last["atoms"], "bytes_per_particle": mem_pp, "ranks": a.np})

    # 4. time per loading cycle of the paper-scale specimen: wet, dry, and
    # plain Hertz on its grains without the rig (the rig's own cost)
    if want("cycle"):
        if a.cycle_specimen.exists():
            print(f"4. time per loading cycle: {a.cycle_specimen}, Sr {a.cycle_sr:g} and dry, ts {a.cycle_ts:g}, "
                  f"{a.np} ranks")
            # the four cases run in turn, --repeat times: a ratio is the
            # median of the ratios within one round (cases run minutes
            # apart), the figures the medians over the rounds
            runs: Dict[str, List[Dict[str, float]]] = {"plain": [], "walls": [], "dry": [], "wet": []}
            for rep in range(a.repeat):
                runs["plain"].append(specimen_plain_cost(a.cycle_specimen, a.np, a.steps * 5))
                runs["walls"].append(specimen_plain_cost(a.cycle_specimen, a.np, a.steps * 5, walls=True))
                runs["dry"].append(cycle_cost(a.cycle_specimen, a.np, a.cycle_ts, 0.0, a.cycle_contact))
                runs["wet"].append(cycle_cost(a.cycle_specimen, a.np, a.cycle_ts, a.cycle_sr, a.cycle_contact))
                print(f"      round {rep + 1}/{a.repeat}: ms/step " + ", ".join(
                    f"{k} {1e3 * v[-1]['s_per_step']:.3g}" for k, v in runs.items()), flush=True)

            def ms(case: str) -> List[float]:
                return [1e3 * r["s_per_step"] for r in runs[case]]

            def ratio(num: str, den: str) -> float:
                return statistics.median(n["s_per_step"] / d["s_per_step"] for n, d in zip(runs[num], runs[den]))

            record("cycle", "plain Hertz on the specimen's grains, no rig [ms/step]", ms("plain"),
                   {"ranks": a.np, "atoms": runs["plain"][0]["atoms"]})
            record("cycle", "plain Hertz on the specimen's grains held by rigid walls, no rig [ms/step]", ms("walls"),
                   {"ranks": a.np, "atoms": runs["walls"][0]["atoms"]})
            for case, sr in (("dry", 0.0), ("wet", a.cycle_sr)):
                c = runs[case][0]
                label = "dry" if sr == 0 else f"wet (Sr {sr:g})"
                base = {"ranks": a.np, "atoms": c["atoms"], "steps_per_cycle_at_ts": c["steps_per_cycle"],
                        "time_scale": a.cycle_ts, "Sr": sr, "bytes_per_particle": c["bytes_per_particle"]}
                extra = dict(base, ratio_to_dry=ratio(case, "dry"), ratio_to_plain_specimen=ratio(case, "plain"),
                             ratio_to_walls_specimen=ratio(case, "walls"))
                record("cycle", f"{label}: loading cost [ms/step]", ms(case), extra)
                print(f"      {label}: {extra['ratio_to_dry']:.3g}x dry, {extra['ratio_to_walls_specimen']:.3g}x walls "
                      f"(medians of the rounds' ratios)", flush=True)
                for ts in (0.1, 1.0):
                    per = [v / 1e3 * c["steps_per_cycle"] * ts / a.cycle_ts for v in ms(case)]
                    record("cycle", f"{label}: one T307 cycle at time scale {ts:g} [h]", [p / 3600.0 for p in per], base)
        else:
            print(f"4. time per loading cycle: skipped ({a.cycle_specimen} missing: 'make specimens' unpacks the "
                  "shipped 20,000-grain specimen)")

    # tables
    keys: List[str] = []
    for r in rows:
        for k in r:
            if k not in keys:
                keys.append(k)
    with open(OUT / "bench.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    meta = {"machine": platform.node(), "cpu_count": os.cpu_count(), "platform": platform.platform(),
            "commit": git_commit(), "date": time.strftime("%Y-%m-%d %H:%M:%S"), "repeat": a.repeat,
            "steps": a.steps, "n": a.n}
    (OUT / "bench.json").write_text(json.dumps({"meta": meta, "rows": rows}, indent=1) + "\n")
    md = [f"# Benchmarks ({meta['date']}, commit {meta['commit']})", "",
          f"Machine: {meta['machine']}, {meta['cpu_count']} cores, {meta['platform']}; "
          f"{a.repeat} repeats of {a.steps} timed steps; median [min, max].", ""]
    md.append("| benchmark | case | median | min | max | extra |")
    md.append("|---|---|---|---|---|---|")
    for r in rows:
        extra = ", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}" for k, v in r.items()
                          if k not in ("benchmark", "case", "median", "min", "max", "repeats"))
        md.append(f"| {r['benchmark']} | {r['case']} | {r['median']:.4g} | {r['min']:.4g} | {r['max']:.4g} | {extra} |")
    (OUT / "bench.md").write_text("\n".join(md) + "\n")
    plot(rows, OUT / "bench.png")
    print(f"wrote {OUT.relative_to(ROOT)}/bench.csv, bench.md, bench.json, bench.png ({time.time() - t0:.0f} s)")
    return 0


def plot(rows: List[Dict[str, object]], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
    cost_rows = [r for r in rows if r["benchmark"] == "cost" and "ratio_to_plain" in r]
    ax[0].barh([str(r["case"]).replace(" [ms/step]", "") for r in cost_rows],
               [float(r["ratio_to_plain"]) for r in cost_rows], color="tab:blue")
    ax[0].axvline(1.3, color="tab:red", ls="--", label="target 1.3")
    ax[0].set_xscale("log")
    ax[0].set_xlabel("cost per step / plain Hertz")
    ax[0].legend()
    ax[0].tick_params(axis="y", labelsize=7)
    for model in ("plain hertz", "unsat complete"):
        sc = [r for r in rows if r["benchmark"] == "scaling" and str(r["case"]).startswith(model)]
        ax[1].plot([r["ranks"] for r in sc], [r["speedup"] for r in sc], "o-", label=model)
    ax[1].plot([1, 4], [1, 4], "k:", label="ideal")
    ax[1].set_xlabel("MPI ranks (4: oversubscribed)")
    ax[1].set_ylabel("speed-up")
    ax[1].legend()
    sz = [r for r in rows if r["benchmark"] == "size"]
    ax[2].plot([r["atoms"] for r in sz], [r["median"] for r in sz], "o-")
    ax[2].set_xlabel("particles")
    ax[2].set_ylabel("s per 100,000 steps (complete model)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
