"""unsatpost.grading: reading, discretisation (exact answers), the LIGGGHTS
include file, and the shipped include files are current."""
from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import ROOT
from unsatpost.grading import Grading, read_grading, representative_diameter, write_liggghts_include
from unsatpost.readers import MalformedFileError



def test_representative_diameter_keeps_mass_and_count():
    # mass uniform in ln d on [a, b]: number per unit mass = int d^-3 dln d / int dln d
    # (up to pi/6); compare with a direct numerical integral
    a, b = 0.3, 0.6
    x = np.linspace(math.log(a), math.log(b), 200001)
    mean_inv_d3 = np.trapezoid(np.exp(-3 * x), x) / (x[-1] - x[0])
    assert representative_diameter(a, b) == pytest.approx(mean_inv_d3 ** (-1 / 3), rel=1e-9)
    assert a < representative_diameter(a, b) < b


def test_single_class_count_is_exact():
    g = Grading([1.0, 1.0 + 1e-9], [0.0, 100.0])  # (nearly) one size: 1 mm
    n = g.expected_count(1e-6)  # 1 cm^3 of solids in 1 mm spheres
    assert n == pytest.approx(1e-6 / (math.pi / 6 * 1e-9), rel=1e-6)


def test_paper_grading_gives_the_papers_particle_count():
    g = read_grading(ROOT / "inputs" / "grading" / "paper.csv")
    assert g.sizes_mm[0] == 0.3031 and g.sizes_mm[-1] == 2.0
    solids = math.pi * 5e-3 ** 2 * 20e-3 / 1.36  # 10 mm x 20 mm at e = 0.36
    assert g.expected_count(solids) == pytest.approx(20000, rel=0.01)
    s = read_grading(ROOT / "inputs" / "grading" / "scaled.csv")
    np.testing.assert_allclose(s.sizes_mm, [2 * d for d in g.sizes_mm], rtol=1e-3)
    assert s.expected_count(solids) == pytest.approx(g.expected_count(solids) / 8, rel=0.01)


@pytest.mark.parametrize("name", ["paper", "scaled", "paper_gap"])
def test_shipped_include_is_current(tmp_path, name):
    src = ROOT / "inputs" / "grading" / f"{name}.csv"
    out = write_liggghts_include(read_grading(src), tmp_path / "g.in", source=src.name)
    assert out.read_text() == (ROOT / "inputs" / "grading" / f"{name}.in").read_text()


def test_gap_grading_keeps_the_papers_range_and_count():
    """The gap-graded stand-in: two classes (the empty interval is left out),
    30 % / 70 % by mass, about 20,000 particles at e = 0.36 in 10 x 20 mm."""
    g = read_grading(ROOT / "inputs" / "grading" / "paper_gap.csv")
    assert g.sizes_mm[0] == 0.3031 and g.sizes_mm[-1] == 2.0
    cls = g.classes()
    assert len(cls) == 2 and [f for _, f in cls] == pytest.approx([0.3, 0.7])
    solids = math.pi * 5e-3 ** 2 * 20e-3 / 1.36
    assert g.expected_count(solids) == pytest.approx(19539, rel=1e-3)


def test_include_has_mass_fractions_summing_to_one(tmp_path):
    out = write_liggghts_include(read_grading(ROOT / "inputs" / "grading" / "paper.csv"), tmp_path / "g.in")
    line = next(l for l in out.read_text().splitlines() if "particledistribution/discrete" in l)
    words = line.strip().strip('"').split()
    k = words.index("particledistribution/discrete")
    n = int(words[k + 2])
    fractions = [float(w) for w in words[k + 4::2]]
    assert len(fractions) == n and sum(fractions) == pytest.approx(1.0, abs=1e-9)


@pytest.mark.parametrize("text,line", [
    ("sieve_mm,percent_passing\n0.3,0\n0.2,100\n", 3),      # sizes not increasing
    ("0.3,0\n0.6,50\n1.0,40\n", 3),                          # passing decreasing
    ("0.3,0\n0.6,abc\n", 2),                                 # not a number
    ("0.3,0\n0.6\n", 2),                                     # one column
    ("0.3,5\n0.6,100\n", 1),                                 # smallest not 0 %
    ("0.3,0\n0.6,120\n", 2),                                 # out of range
    ("0.3,0\n0.6,90\n", 0),                                  # largest not 100 %
    ("", 0),                                                 # empty
])
def test_malformed_grading_names_file_and_line(tmp_path, text, line):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    with pytest.raises(MalformedFileError) as e:
        read_grading(p)
    assert e.value.line == line and "bad.csv" in str(e.value)
