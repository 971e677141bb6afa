"""unsatpost readers on good and broken files (synthetic inputs, exact answers)."""
from __future__ import annotations

import numpy as np
import pytest

from unsatpost.readers import MalformedFileError, read_dump_custom, read_dump_local, read_table, read_thermo
from unsatpost.water import water_budget

TABLE = "step bridges bridge_water_m3 particle_water_m3 total_water_m3 drift\n" \
        "0 10 1.0e-9 0 1.0e-9 0\n" \
        "100 9 0.75e-9 0.25e-9 1.0e-9 0\n"


def test_read_table(tmp_path):
    p = tmp_path / "w.txt"
    p.write_text(TABLE)
    t = read_table(p)
    assert t.columns[0] == "step" and len(t) == 2
    np.testing.assert_array_equal(t["bridges"], [10, 9])
    s = water_budget(t)
    assert s["water_conservation_rel_error"] == 0.0
    assert s["bridges_first"] == 10 and s["bridges_last"] == 9
    assert s["bridge_water_fraction_last"] == pytest.approx(0.75)
    t.to_csv(tmp_path / "w.csv")
    assert (tmp_path / "w.csv").read_text().splitlines()[0] == ",".join(t.columns)


@pytest.mark.parametrize("text,line,what", [
    ("", 0, "empty"),
    ("a b c\n", 0, "no data"),
    ("a b c\n1 2 3\n4 5\n", 3, "expected 3 columns"),
    ("a b c\n1 2 x\n", 2, "not a number"),
    ("1 2 3\n", 1, "title"),
    ("a b\n1 __import__('os')\n", 2, "not a number"),
])
def test_read_table_broken(tmp_path, text, line, what):
    p = tmp_path / "bad.txt"
    p.write_text(text)
    with pytest.raises(MalformedFileError) as e:
        read_table(p)
    assert e.value.line == line and what in str(e.value) and str(p) in str(e.value)


def test_water_budget_missing_column(tmp_path):
    p = tmp_path / "w.txt"
    p.write_text("step bridges\n0 1\n")
    with pytest.raises(MalformedFileError, match="missing columns"):
        water_budget(read_table(p))


LOG = """LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)
Setting up run
    Step    Atoms         KinEng
       0     1000    0.5
WARNING: something (file.cpp:1)
     100     1000    0.25
Loop time of 1.0 on 2 procs for 100 steps with 1000 atoms
    Step    Atoms         KinEng
     100     1000    0.25
     200     1000    0.125
"""


def test_read_thermo(tmp_path):
    p = tmp_path / "log.liggghts"
    p.write_text(LOG)
    blocks = read_thermo(p)
    assert len(blocks) == 2
    np.testing.assert_array_equal(blocks[0]["KinEng"], [0.5, 0.25])
    assert blocks[1].meta.get("truncated") == "yes"  # no 'Loop time' after the second block


def test_read_thermo_broken(tmp_path):
    p = tmp_path / "log"
    p.write_text("nothing here\n")
    with pytest.raises(MalformedFileError, match="no thermo block"):
        read_thermo(p)
    p.write_text("Step A\n0 1\n1 x\n")
    with pytest.raises(MalformedFileError) as e:
        read_thermo(p)
    assert e.value.line == 3


DUMP = """ITEM: TIMESTEP
100
ITEM: NUMBER OF ENTRIES
2
ITEM: BOX BOUNDS pp pp pp
0 1
0 1
0 1
ITEM: ENTRIES c_b[1] c_b[2] c_b[3]
1 2 0.5
2 3 0.25
"""


def test_read_dump_local(tmp_path):
    p = tmp_path / "b.local"
    p.write_text(DUMP + DUMP.replace("100", "200", 1))
    snaps = read_dump_local(p)
    assert [s for s, _ in snaps] == [100, 200]
    assert snaps[0][1]["c_b[3]"].sum() == 0.75


@pytest.mark.parametrize("text,what", [
    ("", "empty"),
    (DUMP.replace("2 3 0.25\n", ""), "announces 2 rows"),
    (DUMP.replace("ITEM: NUMBER OF ENTRIES", "ITEM: NUMBER"), "NUMBER OF ENTRIES"),
    (DUMP.replace("1 2 0.5", "1 2"), "expected 3 columns"),
    (DUMP.replace("100", "abc", 1), "expected a number"),
])
def test_read_dump_local_broken(tmp_path, text, what):
    p = tmp_path / "b.local"
    p.write_text(text)
    with pytest.raises(MalformedFileError, match=what):
        read_dump_local(p)


def test_read_dump_custom(tmp_path):
    p = tmp_path / "f.dump"
    text = DUMP.replace("NUMBER OF ENTRIES", "NUMBER OF ATOMS").replace("ITEM: ENTRIES c_b[1] c_b[2] c_b[3]", "ITEM: ATOMS id x fx")
    p.write_text(text)
    (step, t), = read_dump_custom(p)
    assert step == 100 and t.columns == ["id", "x", "fx"]
    np.testing.assert_array_equal(t["id"], [1, 2])
    with pytest.raises(MalformedFileError, match="NUMBER OF ENTRIES"):
        read_dump_local(p)  # a custom dump is not a local one
