"""Build hook of the unsatpost package (the metadata is in pyproject.toml):
a wheel carries the LIGGGHTS decks of the repository's ``inputs/`` (the Mr,
specimen and SWCC decks, the contact-law include, the gradings; not the
shipped specimens) as package data ``unsatpost/inputs``, so that an
installed unsatpost runs the main job outside the checkout
(``unsatpost.locate.inputs_dir``).  An editable install reads ``inputs/``
in place."""
import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

INPUTS = Path(__file__).resolve().parent.parent / "inputs"


class BuildPyWithDecks(build_py):
    def run(self) -> None:
        super().run()
        if not (INPUTS / "mr_test.in").is_file():
            raise SystemExit(f"unsatpost: the decks are missing ({INPUTS}); build from a LIGGGHTS-Unsat checkout")
        shutil.copytree(INPUTS, Path(self.build_lib) / "unsatpost" / "inputs", dirs_exist_ok=True,
                        ignore=shutil.ignore_patterns("specimens"))


setup(cmdclass={"build_py": BuildPyWithDecks})
