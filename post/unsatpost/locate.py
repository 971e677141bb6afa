"""Where unsatpost finds what it runs: the LIGGGHTS decks and the
project's executables, in a source checkout or installed elsewhere.

- Decks (``inputs/``: the Mr, specimen and SWCC decks, the contact-law
  include, the gradings) are package data of an installed ``unsatpost``
  (``post/setup.py`` copies the repository's ``inputs/`` into the wheel);
  an editable install or a run from the checkout reads ``inputs/`` itself.
- Executables (``lmp_unsat``, ``unsat-bridge``): the path given (``--lmp``),
  else the environment variable (``UNSAT_LMP`` for lmp_unsat,
  ``UNSAT_BRIDGE`` for unsat-bridge), else ``$UNSAT_BUILD/name``, else the
  checkout's ``build/``, else ``PATH``.  Absent everywhere, the error names
  every place looked in.
"""
from __future__ import annotations

import os
import shutil
from pathlib import Path
from typing import List, Optional

_PACKAGE = Path(__file__).resolve().parent
ENV_OF = {"lmp_unsat": "UNSAT_LMP", "unsat-bridge": "UNSAT_BRIDGE"}


def source_tree() -> Optional[Path]:
    """The repository root when this package runs from its checkout
    (``post/unsatpost`` beside ``inputs/`` and ``src_ext/``), else None."""
    root = _PACKAGE.parents[1]
    return root if (root / "inputs").is_dir() and (root / "src_ext").is_dir() else None


def inputs_dir() -> Path:
    """The directory of the LIGGGHTS decks: the package's own copy when
    installed, the checkout's ``inputs/`` otherwise.

    Raises
    ------
    FileNotFoundError
        Neither exists (a broken installation).
    """
    own = _PACKAGE / "inputs"
    if (own / "mr_test.in").is_file():
        return own
    root = source_tree()
    if root is not None:
        return root / "inputs"
    raise FileNotFoundError(f"the LIGGGHTS decks are missing: neither {own} (installed package data) nor a "
                            "source checkout's inputs/; reinstall unsatpost from the repository ('pip install ./post')")


def executable(name: str, given: Optional[Path] = None) -> Path:
    """Locate a project executable (``lmp_unsat``, ``unsat-bridge``).

    Parameters
    ----------
    name : str
        The executable's name.
    given : Path, optional
        A path the user gave (``--lmp``); it must exist.

    Raises
    ------
    FileNotFoundError
        With every place searched and how to provide it.
    """
    tried: List[str] = []
    candidates: List[Path] = []
    if given is not None:
        candidates.append(Path(given))
    else:
        var = ENV_OF.get(name)
        if var and os.environ.get(var):
            candidates.append(Path(os.environ[var]))
        if os.environ.get("UNSAT_BUILD"):
            candidates.append(Path(os.environ["UNSAT_BUILD"]) / name)
        root = source_tree()
        if root is not None:
            candidates.append(root / "build" / name)
    for c in candidates:
        if c.is_file() and os.access(c, os.X_OK):
            return c.resolve()
        tried.append(str(c))
    if given is None:
        found = shutil.which(name)
        if found:
            return Path(found)
        tried.append("PATH")
    var = ENV_OF.get(name, "UNSAT_BUILD")
    raise FileNotFoundError(f"{name} not found (looked in {', '.join(tried)}); build it with 'make' in the "
                            f"LIGGGHTS-Unsat checkout and put it on PATH, or give its path with --lmp or ${var}")
