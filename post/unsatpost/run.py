"""The main job (``make run``): a wet, shaken packing and its water budget.

Runs ``inputs/wet_packing.in`` with ``mpirun``, shows progress, and writes
``water.csv``, ``water.png`` and ``summary.json`` to the output directory.
"""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path
from typing import Dict, List, Optional

from .readers import read_table
from .water import plot_water, water_budget

_THERMO = re.compile(r"^\s*(\d+)\s+\d+\s")


def mpirun_command(np_ranks: int) -> List[str]:
    """``mpirun`` with the options this project's machines need."""
    cmd = ["mpirun", "-np", str(np_ranks)]
    if np_ranks > (os.cpu_count() or 1):
        cmd.append("--oversubscribe")
    return cmd


def mpi_env() -> Dict[str, str]:
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    return env


def run_deck(lmp: Path, deck: Path, out: Path, np_ranks: int, variables: Dict[str, str],
             nsteps: int, label: str = "case 1/1") -> float:
    """Run one LIGGGHTS deck, printing progress from its thermo lines.

    Returns the wall time in seconds.  Raises ``RuntimeError`` with the log
    tail if LIGGGHTS fails.
    """
    out.mkdir(parents=True, exist_ok=True)
    cmd = mpirun_command(np_ranks) + [str(lmp), "-in", str(deck.resolve()), "-log", str((out / "log.liggghts").resolve())]
    for k, v in variables.items():
        cmd += ["-var", k, v]
    cmd += ["-var", "out", str(out.resolve())]
    t0 = time.time()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=mpi_env(), cwd=out)
    tail: List[str] = []
    assert proc.stdout is not None
    for line in proc.stdout:
        tail = (tail + [line])[-30:]
        m = _THERMO.match(line)
        if m:
            step = int(m.group(1))
            el = time.time() - t0
            frac = step / nsteps if nsteps else 1.0
            rem = el / frac - el if frac > 0 else float("nan")
            print(f"  {label}: step {step}/{nsteps}  elapsed {el:6.1f} s  remaining ~{rem:6.1f} s", flush=True)
    rc = proc.wait()
    if rc != 0:
        raise RuntimeError(f"LIGGGHTS failed (exit {rc}):\n" + "".join(tail))
    return time.time() - t0


def main_run(np_ranks: int, out: Path, lmp: Optional[Path] = None, inputs: Optional[Path] = None,
             n: int = 10, nsteps: int = 10000) -> Dict[str, object]:
    """Run the default case and post-process it; returns the summary."""
    root = Path(__file__).resolve().parents[2]
    lmp = lmp or root / "build" / "lmp_unsat"
    inputs = inputs or root / "inputs"
    case = out / "wet_packing"
    print(f"LIGGGHTS-Unsat main job: {n**3} particles, {nsteps} steps, {np_ranks} MPI ranks -> {out}/")
    wall = run_deck(lmp, inputs / "wet_packing.in", case, np_ranks, {"n": str(n), "nsteps": str(nsteps)}, nsteps)
    table = read_table(case / "water.txt")
    table.to_csv(out / "water.csv")
    plot_water(table, out / "water.png")
    summary: Dict[str, object] = {
        "case": "wet_packing",
        "particles": n**3,
        "mpi_ranks": np_ranks,
        "wall_seconds": round(wall, 3),
    }
    summary.update(water_budget(table))
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(f"  water: total {summary['total_water_m3']:.6e} m^3, conservation error "
          f"{summary['water_conservation_rel_error']:.1e}; bridges {summary['bridges_first']} -> "
          f"{summary['bridges_last']}, ruptured {summary.get('ruptured')}, formed {summary.get('formed')}")
    print(f"  wrote {out}/water.csv, water.png, summary.json")
    return summary


if __name__ == "__main__":  # pragma: no cover
    main_run(int(sys.argv[1]) if len(sys.argv) > 1 else 2, Path("results"))
