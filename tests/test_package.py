"""unsatpost outside the source tree (issue: a package that works outside
the tree): ``pip install ./post`` into a fresh virtual environment in a
temporary directory, then, from a directory outside the checkout, with no
``lmp_unsat`` on PATH:

- the decks are the package's own copy of ``inputs/`` (byte for byte);
- ``unsatpost report``, ``swcc`` and ``mr`` on a finished results folder
  (the tiny main job's, copied) give the same numbers as the checkout's
  package gave on it (summary.json, the SWCC table, the reported Mr);
- ``unsatpost run`` stops with an error that names lmp_unsat and how to
  give it; ``--lmp`` and ``UNSAT_LMP`` find it, and the main job's cases
  read the installed decks.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

from conftest import LMP, ROOT

CHECKOUT_CLI = ROOT / ".venv" / "bin" / "unsatpost"


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """A fresh venv with ``pip install ./post`` (not editable) of a copy of
    the checkout's post/ and inputs/; returns its bin/."""
    base = tmp_path_factory.mktemp("venv")
    venv = base / "v"
    subprocess.run(["python3", "-m", "venv", str(venv)], check=True)
    # built from a copy of post/ and inputs/ (as a checkout has them), so
    # that pip's in-tree build leaves nothing in this checkout
    src = base / "src"
    shutil.copytree(ROOT / "post", src / "post", ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
    shutil.copytree(ROOT / "inputs", src / "inputs")
    pip = [str(venv / "bin" / "python"), "-m", "pip", "install", "-q", "--disable-pip-version-check"]
    p = subprocess.run(pip + [str(src / "post")], capture_output=True, text=True, cwd=base)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    return venv / "bin"


def _outside_env(bindir: Path) -> dict:
    """The environment of a user outside the checkout: the installed venv's
    bin/ first on PATH, no lmp_unsat there, no project variables."""
    env = {k: v for k, v in os.environ.items() if not k.startswith(("UNSAT_", "VIRTUAL_ENV", "PYTHON"))}
    env["PATH"] = os.pathsep.join([str(bindir), "/usr/local/bin", "/usr/bin", "/bin"])
    return env


def _run(cli: Path, args, cwd: Path, env=None) -> subprocess.CompletedProcess:
    p = subprocess.run([str(cli)] + [str(a) for a in args], cwd=cwd, capture_output=True, text=True,
                       env=env or _outside_env(cli.parent), timeout=600)
    return p


def test_decks_are_package_data(installed, tmp_path):
    """The installed package's decks are the checkout's inputs/ (not the
    shipped specimens), and nothing points back into the checkout."""
    code = "from unsatpost.locate import inputs_dir, source_tree; print(inputs_dir()); print(source_tree())"
    p = subprocess.run([str(installed / "python"), "-c", code], cwd=tmp_path, capture_output=True, text=True,
                       env=_outside_env(installed), check=True)
    where, tree = p.stdout.split()
    assert tree == "None" and "site-packages" in Path(where).parts
    n = 0
    for f in (ROOT / "inputs").rglob("*"):
        rel = f.relative_to(ROOT / "inputs")
        if f.is_file() and rel.parts[0] != "specimens":
            assert (Path(where) / rel).read_bytes() == f.read_bytes(), rel
            n += 1
    assert n >= 8 and not (Path(where) / "specimens").exists()


def test_post_processing_outside_the_tree(installed, main_job_run, tmp_path):
    """report, swcc and mr from the installed package, run outside the
    checkout on a copy of the tiny main job's results, give what the
    checkout's package gives on the same files."""
    results = tmp_path / "results"
    shutil.copytree(main_job_run[0], results)
    for f in ("summary.json", "report.md"):
        (results / f).unlink()
    p = _run(installed / "unsatpost", ["report", results], tmp_path)
    assert p.returncode == 0, p.stdout + p.stderr
    mine, ref = (json.loads(d.joinpath("summary.json").read_text()) for d in (results, main_job_run[0]))
    for key in ("mr", "swcc", "table2", "particles", "water_conservation_rel_error"):
        assert mine[key] == ref[key], key
    assert (results / "report.md").is_file()
    log = results / "swcc" / "log.liggghts"
    case = results / "mr_Sr05"
    for name, args in (("swcc", ["swcc", log]), ("mr", ["mr", case / "cycles.txt", "--history", case / "history.txt"])):
        out = {}
        for who, cli in (("installed", installed / "unsatpost"), ("checkout", CHECKOUT_CLI)):
            d = tmp_path / f"{name}_{who}"
            p = _run(cli, args + ["--out", d], tmp_path, env=None if who == "installed" else dict(os.environ))
            assert p.returncode == 0, p.stdout + p.stderr
            out[who] = p.stdout
            assert any(d.glob("*.png")) and any(d.glob("*.csv"))
        assert out["installed"] == out["checkout"], name


def test_run_finds_lmp_or_says_how(installed, tmp_path, built):
    """Without lmp_unsat anywhere, ``unsatpost run`` stops with an error that
    names it and the two ways to give it; --lmp and UNSAT_LMP are found; the
    main job's cases read the installed decks."""
    p = _run(installed / "unsatpost", ["run", "--np", "1", "--out", tmp_path / "r"], tmp_path)
    assert p.returncode != 0 and not (tmp_path / "r").exists()
    assert "lmp_unsat not found" in p.stderr and "--lmp" in p.stderr and "$UNSAT_LMP" in p.stderr, p.stderr
    code = ("import sys; from pathlib import Path; from unsatpost.locate import executable; "
            "from unsatpost.run import MainJob; "
            "print(executable('lmp_unsat', Path(sys.argv[1]) if len(sys.argv) > 1 else None)); "
            "print(*sorted({str(Path(c.deck).parent) for c in MainJob().cases()}))")
    env = _outside_env(installed)
    given = subprocess.run([str(installed / "python"), "-c", code, str(LMP)], cwd=tmp_path, env=env,
                           capture_output=True, text=True, check=True).stdout.split("\n")
    env["UNSAT_LMP"] = str(LMP)
    by_env = subprocess.run([str(installed / "python"), "-c", code], cwd=tmp_path, env=env,
                            capture_output=True, text=True, check=True).stdout.split("\n")
    assert given[0] == by_env[0] == str(LMP.resolve())
    decks = Path(given[1])
    assert "site-packages" in decks.parts and decks.name == "inputs" and (decks / "mr_test.in").is_file()
