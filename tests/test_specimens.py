"""The specimens shipped in inputs/specimens/ are what their records say.

``paper_gap_20k``: the issue's ~20,000-grain specimen (the paper's 10 mm x
20 mm at its particle count), prepared by inputs/prepare_specimen.in at 3
times its size with the paper_gap grading and scaled back (docs/rig.md
Sec. 8).  Its void ratio is recomputed here from the data file alone, as
inputs/mr_test.in sees it: the cylinder of the mould's diameter between the
platens' ball layers (their centres +- half a ball), less the type-1
spheres' volume.
"""
from __future__ import annotations

import json
import math

import numpy as np

from conftest import INPUTS, read_specimen_atoms

SPECIMENS = INPUTS / "specimens"


def test_paper_gap_20k_is_its_record():
    rec = json.loads((SPECIMENS / "paper_gap_20k.json").read_text())
    a = read_specimen_atoms(SPECIMENS / "paper_gap_20k.data.gz")  # type, diameter, x, y, z
    grains = a[a[:, 0] == 1]
    assert len(grains) == rec["particles"] == 19674
    # two classes: the paper_gap grading x 3 (0.974 mm, 5.60 mm) scaled by 1/3
    d = np.unique(np.round(grains[:, 1], 9))
    assert len(d) == 2 and np.allclose(d, [9.745998e-4 / 3, 5.600007e-3 / 3], rtol=1e-6)
    vs = math.pi / 6 * (grains[:, 1] ** 3).sum()
    assert abs(vs / rec["solid_volume_m3"] - 1) < 1e-9  # the record's digits: 15 (LIGGGHTS' print)
    bottom, top = a[a[:, 0] == 2], a[a[:, 0] == 3]
    dp = bottom[:, 1].max()
    h = (top[:, 4].mean() - 0.5 * dp) - (bottom[:, 4].mean() + 0.5 * dp)
    assert abs(h / rec["height_m"] - 1) < 1e-9
    e = math.pi * (0.5 * rec["diameter_m"]) ** 2 * h / vs - 1
    assert abs(e - rec["e"]) < 1e-6
    assert abs(rec["diameter_m"] / 10e-3 - 1) < 1e-9  # 30 mm x 0.333333333333
    # brought to the paper's e = 0.36 (prepare_specimen.in with e_step 0.02:
    # the first reading at or below it ended the vibration, docs/rig.md Sec. 8)
    assert rec["e_target"] == 0.36 and rec["stopped_by"] == 1 and 0.35 < e <= 0.36
