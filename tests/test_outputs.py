"""Each fix's global vector is listed once, in the source (``kOutputs`` of
fix unsat/water, fix servo/haversine and fix membrane/flexible), and printed
at init.  Checked against that printed list here: the doc pages' tables,
the Python readers' column names, and the column titles of the files the
decks write from those outputs -- so an output added without its
documentation, or a deck or reader that picks the wrong entry, fails.
"""
from __future__ import annotations

import re
from typing import Dict, List, Tuple

import pytest

from conftest import INPUTS, ROOT, run_lmp

OUTPUTS_LINE = re.compile(r"^fix (\S+): outputs f_(\S+)\[k\], k = (.*)$", re.M)
BONDS_LINE = re.compile(r"^fix unsat/water: per-bond output f_water\[k\], k = (.*)$", re.M)
ENTRY = re.compile(r"(\d+):([A-Za-z0-9_]+)\[([^\]]+)\]")
Entries = List[Tuple[int, str, str]]
# (doc page, the sentence that opens the style's table)
DOCS = {"unsat/water": (ROOT / "docs" / "fix_unsat_water.md", "The fix computes a global vector of"),
        "servo/haversine": (ROOT / "docs" / "rig.md", "(`FixServoHaversine::kOutputs`)"),
        "membrane/flexible": (ROOT / "docs" / "rig.md", "(`FixMembraneFlexible::kOutputs`)")}


def _lists(stdout: str) -> Dict[str, Entries]:
    out: Dict[str, Entries] = {}
    for style, _, body in OUTPUTS_LINE.findall(stdout):
        assert style not in out, f"fix {style} printed its list twice"  # once, by rank 0
        entries = [(int(k), n, u) for k, n, u in ENTRY.findall(body)]
        assert [k for k, _, _ in entries] == list(range(1, len(entries) + 1))
        out[style] = entries
    return out


@pytest.fixture(scope="module")
def printed(tmp_path_factory, built) -> Dict[str, Entries]:
    """(index, name, unit) of every entry of the three fixes, as lmp_unsat
    prints them at init (inputs/wet_packing.in, 27 particles, no step; and
    tests/decks/rig_outputs.in, a small rig, run 0; 2 ranks)."""
    wd = tmp_path_factory.mktemp("outputs")
    water = run_lmp(INPUTS / "wet_packing.in", wd / "water", 2, dict(out=wd / "water", n=3, nsteps=0)).stdout
    rig = run_lmp(ROOT / "tests" / "decks" / "rig_outputs.in", wd / "rig", 2).stdout
    lists = {**_lists(water), **_lists(rig)}
    assert set(lists) == set(DOCS)
    (bonds,) = BONDS_LINE.findall(water)
    lists["per-bond"] = [(int(k), n, "") for k, n in re.findall(r"(\d+):([A-Za-z0-9_]+)", bonds)]
    return lists


def _doc_table(style: str) -> Tuple[Entries, str]:
    """The rows (index, name, unit) of the table that follows the style's
    opening sentence in its doc page, and that sentence's paragraph."""
    path, opening = DOCS[style]
    text = path.read_text()
    start = text.index(opening)
    para = text[text.rindex("\n\n", 0, start):text.index("\n\n", start)]
    table = text[text.index("\n| index | name | value | unit |", start):]
    table = table[:table.index("\n\n", 1)]
    rows = re.findall(r"^\| (\d+) \| `([A-Za-z0-9_]+)` \| .* \| (\S+) \|$", table, re.M)
    return [(int(k), n, u) for k, n, u in rows], para


@pytest.mark.parametrize("style", sorted(DOCS))
def test_doc_table_is_the_source_table(printed, style):
    """The doc page lists the same entries (index, name, unit), no more and
    no fewer, and says how many."""
    rows, para = _doc_table(style)
    assert rows == printed[style]
    assert re.search(rf"global vector of\s+{len(rows)}\s+values", para), para


def test_series_reader_names_the_decks_columns(printed):
    """unsatpost.swcc.SERIES_COLUMNS are the names of the f_water[k] entries
    that inputs/swcc_series.in's thermo_style prints, in its order."""
    from unsatpost.swcc import SERIES_COLUMNS

    name = {k: n for k, n, _ in printed["unsat/water"]}
    deck = (INPUTS / "swcc_series.in").read_text()
    line = next(ln for ln in deck.splitlines() if ln.startswith("thermo_style") and "f_water[" in ln)
    cols = [name[int(k)] for k in re.findall(r"f_water\[(\d+)\]", line)]
    assert cols == SERIES_COLUMNS


def test_history_title_names_the_outputs(printed):
    """inputs/mr_test.in's history.txt: every column that comes from a
    fix's output (``variable v equal f_ID[k]``) has that output's name in
    the title, and the title has every name unsatpost.mr.read_history reads."""
    from unsatpost.mr import HISTORY_COLUMNS

    deck = (INPUTS / "mr_test.in").read_text()
    style_of = dict(re.findall(r'(?:^|")fix (\w+) \S+ (unsat/water|servo/haversine|membrane/flexible)\b', deck, re.M))
    assert set(style_of.values()) == set(DOCS)
    source: Dict[str, Tuple[str, int]] = {}
    for var, fid, k in re.findall(r"variable\s+(\w+)\s+equal\s+f_(\w+)\[(\d+)\]", deck):
        assert source.setdefault(var, (fid, int(k))) == (fid, int(k)), f"variable {var} defined twice"
    m = re.search(r'^fix hist all print \$\{hist\} "([^"]*)"', deck, re.M)
    t = re.search(r'title "# ([^"]*)"', deck[m.end():])
    values, title = re.findall(r"\$\{(\w+)\}", m.group(1)), t.group(1).split()
    assert len(values) == len(title)
    names = {s: {k: n for k, n, _ in printed[s]} for s in printed}
    checked = 0
    for var, col in zip(values, title):
        if var in source:
            fid, k = source[var]
            assert names[style_of[fid]][k] == col, f"${{{var}}} = f_{fid}[{k}] under title {col!r}"
            checked += 1
    assert checked == len(title) and set(HISTORY_COLUMNS) <= set(title)


def test_bond_reader_names_the_per_bond_columns(printed):
    """unsatpost.capillary.BOND_FIELDS is fix unsat/water's per-bond list,
    and bond_column picks the dump local column of a field by name."""
    from unsatpost.capillary import BOND_FIELDS, bond_column

    assert [(k, n) for k, n, _ in printed["per-bond"]] == list(enumerate(BOND_FIELDS, start=1))
    assert bond_column("force") == "f_water[13]" and bond_column("x2", "w") == "f_w[6]"
    with pytest.raises(ValueError, match="no per-bond field 'bogus'"):
        bond_column("bogus")
