"""Every repository path a doc, a comment or a deck cites exists.

A path is a word starting with one of the tree's top folders (``src_ext/``,
``docs/``, ``inputs/``, ``tests/``, ``bench/``, ``post/``, ``tools/``); it
must name a file or folder of the tree, or lie under a folder that
``.gitignore`` lists as generated output (``bench/results/``,
``bench/cache/``: made by ``make bench``).  Globs (``*``) are not checked.
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Dict, List

from conftest import ROOT

TOP = ("src_ext", "docs", "inputs", "tests", "bench", "post", "tools")
CITED = re.compile(r"(?<![\w/.-])((?:" + "|".join(TOP) + r")/[A-Za-z0-9_./*-]+)")
SUFFIXES = {".md", ".h", ".cpp", ".py", ".in", ".toml", ".sh", ".ipynb"}
SKIP = {".venv", "build", ".git", "results", "__pycache__", ".pytest_cache"}


def _generated() -> List[str]:
    """Folders .gitignore anchors at the root (/bench/results/ and the like)."""
    lines = (ROOT / ".gitignore").read_text().splitlines()
    return [ln.strip("/") for ln in lines if ln.startswith("/") and ln.endswith("/")]


def _sources() -> List[Path]:
    files = [p for p in ROOT.rglob("*") if p.is_file() and p.suffix in SUFFIXES
             and not SKIP.intersection(p.relative_to(ROOT).parts)]
    return files + [ROOT / "Makefile", ROOT / "README.md"]


def test_cited_paths_exist():
    generated = _generated()
    missing: Dict[str, List[str]] = {}
    for f in _sources():
        for m in CITED.finditer(f.read_text(errors="replace")):
            path = m.group(1).rstrip(".,;:)'\"`").rstrip("/")
            if "*" in path or (ROOT / path).exists() or any(path == g or path.startswith(g + "/") for g in generated):
                continue
            missing.setdefault(path, []).append(str(f.relative_to(ROOT)))
    assert not missing, "cited paths that do not exist: " + "; ".join(
        f"{p} (in {', '.join(sorted(set(v)))})" for p, v in sorted(missing.items()))


def test_the_check_finds_a_missing_path(tmp_path):
    """The pattern picks a cited path out of prose and code (so the check
    above can fail)."""
    gone = "docs" + "/nowhere.md"  # (not written whole: this file is scanned too)
    text = f"see `{gone}`, and src_ext/kernel/unsat_bond.h (the bond) or inputs/grading/*.csv."
    assert [m.group(1).rstrip(".,;:)'\"`") for m in CITED.finditer(text)] == [
        gone, "src_ext/kernel/unsat_bond.h", "inputs/grading/*.csv"]
    assert not (ROOT / gone).exists()
