"""Shared helpers for the LIGGGHTS-Unsat test suite."""
from __future__ import annotations

import os
import subprocess
from pathlib import Path
from typing import Dict, List, Optional

import pytest

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "build"
INPUTS = ROOT / "inputs"
LMP = BUILD / "lmp_unsat"
BRIDGE = BUILD / "unsat-bridge"


def mpi_env() -> Dict[str, str]:
    env = dict(os.environ)
    env["OMPI_ALLOW_RUN_AS_ROOT"] = "1"
    env["OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"] = "1"
    return env


def run_lmp(deck: Path, workdir: Path, np_ranks: int = 1, variables: Optional[Dict[str, object]] = None,
            timeout: float = 600, check: bool = True) -> subprocess.CompletedProcess:
    """Run build/lmp_unsat on a deck with np_ranks MPI ranks (oversubscribed
    when there are more ranks than cores) inside workdir."""
    workdir.mkdir(parents=True, exist_ok=True)
    # np_ranks = 0: run the executable directly (an MPI singleton), which
    # avoids mpirun's slow teardown after a failing run.
    mpi = ["mpirun", "-np", str(np_ranks), "--oversubscribe"] if np_ranks > 0 else []
    cmd: List[str] = mpi + [str(LMP), "-in", str(deck), "-log", str(workdir / "log.liggghts")]
    for k, v in (variables or {}).items():
        cmd += ["-var", k, str(v)]
    proc = subprocess.run(cmd, cwd=workdir, env=mpi_env(), capture_output=True, text=True,
                          errors="replace", timeout=timeout)
    if check and proc.returncode != 0:
        raise AssertionError(f"lmp_unsat failed ({proc.returncode}):\n{proc.stdout[-3000:]}\n{proc.stderr[-2000:]}")
    return proc


@pytest.fixture(scope="session")
def built() -> None:
    for exe in (LMP, BRIDGE):
        assert exe.is_file(), f"{exe} missing: run 'make'"
