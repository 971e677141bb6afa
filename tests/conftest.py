"""Shared helpers for the LIGGGHTS-Unsat test suite."""
from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path
from typing import Dict, List, Optional, Tuple

import pytest

from unsatpost.pipeline import deck_variables, mpi_env

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "build"
INPUTS = ROOT / "inputs"
LMP = BUILD / "lmp_unsat"
BRIDGE = BUILD / "unsat-bridge"


# the opening lines of the tests' small granular decks (SI units, fixed box)
GRANULAR_PROLOGUE = """atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
"""


def run_lmp(deck: Path, workdir: Path, np_ranks: int = 1, variables: Optional[Dict[str, object]] = None,
            timeout: float = 600, check: bool = True) -> subprocess.CompletedProcess:
    """Run build/lmp_unsat on a deck with np_ranks MPI ranks (oversubscribed
    when there are more ranks than cores) inside workdir."""
    workdir.mkdir(parents=True, exist_ok=True)
    # np_ranks = 0: run the executable directly (an MPI singleton), which
    # avoids mpirun's slow teardown after a failing run.
    mpi = ["mpirun", "-np", str(np_ranks), "--oversubscribe"] if np_ranks > 0 else []
    cmd: List[str] = mpi + [str(LMP), "-in", str(deck), "-log", str(workdir / "log.liggghts")]
    # the rig decks' contact-law include, also for decks written elsewhere
    for k, v in deck_variables(deck, {"contact_law": INPUTS / "contact_law.in", **(variables or {})}).items():
        cmd += ["-var", k, v]
    proc = subprocess.run(cmd, cwd=workdir, env=mpi_env(), capture_output=True, text=True,
                          errors="replace", timeout=timeout)
    if check and proc.returncode != 0:
        raise AssertionError(f"lmp_unsat failed ({proc.returncode}):\n{proc.stdout[-3000:]}\n{proc.stderr[-2000:]}")
    return proc


def read_specimen_atoms(path: Path) -> "np.ndarray":
    """(type, diameter, x, y, z) rows from the Atoms section of a
    specimen.data, gzipped or not (atom style granular: id type diameter
    density x y z)."""
    import gzip

    import numpy as np

    text = gzip.open(path, "rt").read() if path.suffix == ".gz" else path.read_text()
    lines = text.splitlines()
    start = lines.index("Atoms") + 2
    rows = []
    for line in lines[start:]:
        if not line.strip():
            break
        v = line.split()
        rows.append([float(v[1]), float(v[2]), float(v[4]), float(v[5]), float(v[6])])
    return np.array(rows)


@pytest.fixture(scope="session")
def built() -> None:
    for exe in (LMP, BRIDGE):
        assert exe.is_file(), f"{exe} missing: run 'make'"


# The tiny main job of the suite (issue 5): an 8 mm x 8 mm specimen of the
# scaled grading (about 600 particles, 3 vibration cycles), the wetting
# series, Mr tests at Sr 5 and 40 % under sequences 6 and 8, one cycle each
# (ts 0.005: not quasi-static; the plumbing and the water, not Mr itself).
TINY_JOB = {"D": 8e-3, "H": 8e-3, "vib_max": 3, "saturations": [0.05, 0.4], "seqs": "6 8", "cycles": 1, "cond": 0,
            "ts": 0.005, "t_rest": 0.9, "exact_swcc": "0.4 0.6 0.8", "exact_saturations": [0.4]}
MAIN_CLI = [sys.executable, "-m", "unsatpost.cli"]


def start_main_job(out: Path, job: Path) -> subprocess.Popen:
    """``unsatpost run --np 2`` of the job file ``job`` into ``out`` (own process group)."""
    return subprocess.Popen(MAIN_CLI + ["run", "--np", "2", "--out", str(out), "--job", str(job)], cwd=ROOT,
                            env=mpi_env(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)


@pytest.fixture(scope="session")
def tiny_job_file(tmp_path_factory) -> Path:
    f = tmp_path_factory.mktemp("job") / "tiny.json"
    f.write_text(json.dumps(TINY_JOB))
    return f


# The bridge-table tests solve on two processes; they run after the rest of
# tests/post (one process each), so that the tiny specimen case started in
# the background at the session's start (1 rank) has a core of its own
# while the first tests run.
TWO_PROCESS_EARLY = ("tests/post/test_bridge_table.py",)


def pytest_collection_modifyitems(session, config, items) -> None:
    """Move TWO_PROCESS_EARLY's tests behind the other tests of their
    folder (a stable reorder; the order within each file is kept)."""
    def late(item) -> bool:
        return any(item.nodeid.startswith(f) for f in TWO_PROCESS_EARLY)

    post = [k for k, it in enumerate(items) if it.nodeid.startswith("tests/post/")]
    if not post:
        return
    lo, hi = post[0], post[-1] + 1
    block = items[lo:hi]
    items[lo:hi] = [it for it in block if not late(it)] + [it for it in block if late(it)]


@pytest.fixture(scope="session", autouse=True)
def _tiny_specimen_started(request, tmp_path_factory, tiny_job_file):
    """The tiny job's specimen case started in the background when the
    session begins, if any selected test needs it: the case runs on 1 rank
    (``Case.ranks``), so the suite's first tests (most of them on one
    process) share the machine's other core with it instead of waiting for
    it later.  ``unsatpost case 0`` into its own directory, output in its
    case.log; yields the process and the directory (None when no test
    needs them)."""
    if not any("tiny_specimen" in getattr(item, "fixturenames", ()) for item in request.session.items):
        yield None
        return
    out = tmp_path_factory.mktemp("tiny_job")
    log = open(out / "case.log", "w")
    cmd = MAIN_CLI + ["case", "0", "--np", "2", "--out", str(out), "--job", str(tiny_job_file), "--lmp", str(LMP)]
    p = subprocess.Popen(cmd, cwd=ROOT, env=mpi_env(), stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        yield p, out
    finally:
        if p.poll() is None:  # the session ended before a test needed it (interrupted, or -x)
            os.killpg(p.pid, signal.SIGTERM)
            p.wait(timeout=60)
        log.close()


@pytest.fixture(scope="session")
def tiny_specimen(built, _tiny_specimen_started) -> Path:
    """The tiny job's specimen case -- its first case, the same
    ``unsatpost.pipeline.Case`` that ``unsatpost run`` runs (1 rank,
    inputs/prepare_specimen.in), by ``unsatpost case 0`` -- prepared once
    for the session (started when the session began): the deck tests
    (tests/test_decks.py) use it, and the main job's runs start from it as
    a finished case.  Returns the case directory (specimen.data, .json,
    .restart, loose.restart, compaction.txt, done.json)."""
    p, out = _tiny_specimen_started
    rc = p.wait(timeout=1800)
    assert rc == 0, (out / "case.log").read_text()[-3000:]
    return out / "specimen"


@pytest.fixture(scope="session")
def main_job_run(tmp_path_factory, tiny_specimen, tiny_job_file) -> Tuple[Path, str]:
    """The tiny main job through the CLI, uninterrupted, from its specimen
    case (copied finished: ``specimen: finished before, skipped``); returns
    the results directory and the CLI's output."""
    out = tmp_path_factory.mktemp("results")
    shutil.copytree(tiny_specimen, out / "specimen")
    p = start_main_job(out, tiny_job_file)
    text, _ = p.communicate(timeout=1500)
    assert p.returncode == 0, text[-3000:]
    return out, text
