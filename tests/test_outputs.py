"""fix unsat/water's global vector is listed once, in the source
(``FixUnsatWater::kOutputs``), and printed at init; the doc page's table and
the Python readers' column names are checked against that printed list, so
an output added without its documentation, or a reader that picks the wrong
entry, fails here.
"""
from __future__ import annotations

import re
from typing import List, Tuple

import pytest

from conftest import INPUTS, ROOT, run_lmp

OUTPUTS_LINE = re.compile(r"fix unsat/water: outputs f_(\S+)\[k\], k = (.*)$", re.M)
ENTRY = re.compile(r"(\d+):([A-Za-z0-9_]+)\[([^\]]+)\]")


@pytest.fixture(scope="module")
def printed(tmp_path_factory, built) -> List[Tuple[int, str, str]]:
    """(index, name, unit) of every entry, as lmp_unsat prints them at init
    (inputs/wet_packing.in, 27 particles, no step)."""
    wd = tmp_path_factory.mktemp("outputs")
    proc = run_lmp(INPUTS / "wet_packing.in", wd, 1, dict(out=wd, n=3, nsteps=0))
    m = OUTPUTS_LINE.findall(proc.stdout)
    assert len(m) == 1 and m[0][0] == "water", m  # printed once, by rank 0
    entries = [(int(k), n, u) for k, n, u in ENTRY.findall(m[0][1])]
    assert [k for k, _, _ in entries] == list(range(1, len(entries) + 1))
    return entries


def test_doc_table_is_the_source_table(printed):
    """docs/fix_unsat_water.md lists the same entries (index, name, unit), no
    more and no fewer."""
    text = (ROOT / "docs" / "fix_unsat_water.md").read_text()
    rows = re.findall(r"^\| (\d+) \| `([A-Za-z0-9_]+)` \| .* \| (\S+) \|$", text, re.M)
    assert [(int(k), n, u) for k, n, u in rows] == printed
    assert f"global vector of {len(printed)} values" in text


def test_series_reader_names_the_decks_columns(printed):
    """unsatpost.swcc.SERIES_COLUMNS are the names of the f_water[k] entries
    that inputs/swcc_series.in's thermo_style prints, in its order."""
    from unsatpost.swcc import SERIES_COLUMNS

    name = {k: n for k, n, _ in printed}
    deck = (INPUTS / "swcc_series.in").read_text()
    line = next(ln for ln in deck.splitlines() if ln.startswith("thermo_style") and "f_water[" in ln)
    cols = [name[int(k)] for k in re.findall(r"f_water\[(\d+)\]", line)]
    assert cols == SERIES_COLUMNS
