"""A specimen compacted at a larger scale and scaled back (``MainJob.prep_scale``,
the recipe of docs/rig.md Sec. 8 that ``make study`` uses).

The specimen case is run through the pipeline with a stand-in for
LIGGGHTS (a script that records its ``-var`` values and writes a two-grain
specimen from them), so the plumbing is checked exactly and in a second:
the deck gets D, H and a grading include at the preparation scale, and the
later cases get the packing scaled back.  Expected numbers are built by
hand here: the shipped include ``inputs/grading/paper_gap.in`` (written
separately by ``unsatpost grading``) times 3 for the preparation grading,
and the stand-in's own positions over 3 for the scaled specimen."""
from __future__ import annotations

import json
import math
import stat
import sys
from pathlib import Path

import pytest

from conftest import ROOT
from unsatpost.pipeline import run_case
from unsatpost.run import PREP_GRADING, MainJob, study_job

# Stand-in for lmp_unsat: the -var values to vars.json; a write_data file of
# two grains of the include's smallest size at x = D/4 and z = H/2; json and
# restart files like prepare_specimen.in's.
FAKE = """#!{python}
import json, re, sys
a = sys.argv[1:]
v = {{a[k + 1]: a[k + 2] for k in range(len(a)) if a[k] == "-var"}}
out = v["out"]
json.dump(v, open(out + "/vars.json", "w"))
dmin = float(re.search(r"grading_dmin equal (\\S+)", open(v["grading"]).read()).group(1))
D, H = float(v["D"]), float(v["H"])
atoms = [f"{{k}} 1 {{dmin!r}} 2690.0 {{(0.25 * D)!r}} 0.0 {{(0.5 * H + k * dmin)!r}} 0 0 0" for k in (1, 2)]
open(out + "/specimen.data", "w").write("\\n".join(
    ["LAMMPS data file via write_data", "", "2 atoms", "1 atom types", "",
     f"{{-D!r}} {{D!r}} xlo xhi", f"{{-D!r}} {{D!r}} ylo yhi", f"0.0 {{(2 * H)!r}} zlo zhi", "", "Atoms", ""]
    + atoms + ["", "Velocities", "", "1 0.0 0.0 0.3 0.0 0.0 0.0", "2 0.0 0.0 0.0 0.0 0.0 0.0"]) + "\\n")
json.dump({{"e": 0.355, "particles": 2, "diameter_m": D, "height_m": H, "d_min_m": dmin,
           "solid_volume_m3": 2 * 3.14159 / 6 * dmin ** 3, "time_step_s": 3e-6, "seating_Pa": 13800.0}},
          open(out + "/specimen.json", "w"))
open(out + "/specimen.restart", "w").write("restart at the preparation scale")
print("Loop time of 1.0 on 1 procs for 10 steps with 2 atoms")
"""


@pytest.fixture
def fake_lmp(tmp_path):
    f = tmp_path / "fake_lmp.py"
    f.write_text(FAKE.format(python=sys.executable))
    f.chmod(f.stat().st_mode | stat.S_IXUSR)
    return f


def _dmin(include: Path) -> float:
    for line in include.read_text().splitlines():
        if line.startswith("variable grading_dmin equal"):
            return float(line.split()[-1])
    raise AssertionError(f"no grading_dmin in {include}")


def test_specimen_prepared_at_three_times_and_scaled_back(tmp_path, fake_lmp):
    job = MainJob(D=8e-3, H=10e-3, grading="paper_gap.in", prep_scale=3.0)
    case = job.cases()[0]
    out = tmp_path / "job"
    run_case(fake_lmp, case, out, 1)
    wd = out / "specimen"
    v = json.loads((wd / "vars.json").read_text())
    # the deck ran at the preparation scale
    assert float(v["D"]) == pytest.approx(24e-3, rel=1e-12)
    assert float(v["H"]) == pytest.approx(30e-3, rel=1e-12)
    assert v["grading"] == PREP_GRADING
    d_paper = _dmin(ROOT / "inputs" / "grading" / "paper_gap.in")
    assert _dmin(wd / PREP_GRADING) == pytest.approx(3 * d_paper, rel=1e-8)  # include prints 10 digits
    # what later cases read: the packing at the job's size
    scaled = (wd / "specimen.data").read_text().split("\n")
    atoms = [l.split() for l in scaled[scaled.index("Atoms") + 2:scaled.index("Velocities") - 1]]
    d_prep = _dmin(wd / PREP_GRADING)
    for k, a in zip((1, 2), atoms):
        assert float(a[2]) == pytest.approx(d_prep / 3, rel=1e-14)                   # diameter
        assert float(a[4]) == pytest.approx(0.25 * 24e-3 / 3, rel=1e-14)             # x = D/4
        assert float(a[6]) == pytest.approx((0.5 * 30e-3 + k * d_prep) / 3, rel=1e-14)
        assert float(a[3]) == 2690.0                                                  # density kept
    lo, hi, *names = scaled[5].split()
    assert names == ["xlo", "xhi"] and float(lo) == pytest.approx(-8e-3, rel=1e-14)
    assert float(hi) == pytest.approx(8e-3, rel=1e-14)
    spec = json.loads((wd / "specimen.json").read_text())
    assert spec["diameter_m"] == pytest.approx(8e-3, rel=1e-14)
    assert spec["height_m"] == pytest.approx(10e-3, rel=1e-14)
    assert spec["e"] == 0.355 and spec["particles"] == 2 and spec["seating_Pa"] == 13800.0
    assert spec["scaled_by"] == pytest.approx(1 / 3, rel=1e-14)
    assert spec["time_step_s"] == pytest.approx(1e-6, rel=1e-14)
    # the packing at the preparation scale is kept, and no restart of the
    # wrong size is left where a reader would take it for the specimen
    prep = json.loads((wd / "specimen_prep.json").read_text())
    assert prep["diameter_m"] == pytest.approx(24e-3, rel=1e-14)
    assert (wd / "specimen_prep.data").exists() and (wd / "specimen_prep.restart").exists()
    assert not (wd / "specimen.restart").exists()
    assert json.loads((wd / "done.json").read_text())["runs"] == 1


def test_prep_scale_one_runs_the_shipped_include(tmp_path, fake_lmp):
    case = MainJob(D=8e-3, H=8e-3).cases()[0]
    assert case.before is None and case.after is None
    run_case(fake_lmp, case, tmp_path, 1)
    v = json.loads((tmp_path / "specimen" / "vars.json").read_text())
    assert v["grading"] == str(ROOT / "inputs" / "grading" / "scaled.in") and float(v["D"]) == 8e-3
    assert not (tmp_path / "specimen" / "specimen_prep.data").exists()


def test_failed_deck_is_not_scaled_or_recorded(tmp_path):
    bad = tmp_path / "bad_lmp.py"
    bad.write_text(f"#!{sys.executable}\nimport sys\nprint('ERROR: stand-in failure')\nsys.exit(1)\n")
    bad.chmod(bad.stat().st_mode | stat.S_IXUSR)
    with pytest.raises(RuntimeError, match="stand-in failure"):
        run_case(bad, MainJob(grading="paper_gap.in", prep_scale=2.0).cases()[0], tmp_path, 1)
    assert not (tmp_path / "specimen" / "done.json").exists()
    assert not (tmp_path / "specimen" / "specimen_prep.data").exists()


def test_study_compacts_at_three_times():
    job = study_job()
    spec = job.cases()[0]
    assert job.prep_scale == 3.0
    assert math.isclose(float(spec.variables["D"]), 30e-3) and math.isclose(float(spec.variables["H"]), 60e-3)
    assert spec.variables["amp"] == "0.5e-3" and spec.variables["mu_vib"] == "0" and spec.variables["e_step"] == "0.02"
    # its coarse grains hold more wet bonds than the decks' default 96 (docs/rig.md Sec. 8)
    for case in job.cases()[1:]:
        assert int(case.variables["maxbonds"]) >= 160, case.name


def test_prep_scale_must_be_positive():
    with pytest.raises(ValueError, match="prep_scale"):
        MainJob(prep_scale=0.0).cases()
