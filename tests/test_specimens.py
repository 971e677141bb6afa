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

import gzip
import json
import math

import numpy as np

from conftest import INPUTS

SPECIMENS = INPUTS / "specimens"


def _atoms(path):
    """id, type, diameter, z of the Atoms section of a (gzipped) write_data file."""
    with gzip.open(path, "rt") as f:
        lines = f.read().splitlines()
    start = lines.index("Atoms") + 2
    rows = []
    for line in lines[start:]:
        if not line.strip():
            break
        v = line.split()
        rows.append((int(v[0]), int(v[1]), float(v[2]), float(v[6])))
    return np.array(rows)


def test_paper_gap_20k_is_its_record():
    rec = json.loads((SPECIMENS / "paper_gap_20k.json").read_text())
    a = _atoms(SPECIMENS / "paper_gap_20k.data.gz")
    grains = a[a[:, 1] == 1]
    assert len(grains) == rec["particles"] == 19674
    # two classes: the paper_gap grading x 3 (0.974 mm, 5.60 mm) scaled by 1/3
    d = np.unique(np.round(grains[:, 2], 9))
    assert len(d) == 2 and np.allclose(d, [9.745998e-4 / 3, 5.600007e-3 / 3], rtol=1e-6)
    vs = math.pi / 6 * (grains[:, 2] ** 3).sum()
    assert abs(vs / rec["solid_volume_m3"] - 1) < 1e-9  # the record's digits: 15 (LIGGGHTS' print)
    bottom, top = a[a[:, 1] == 2], a[a[:, 1] == 3]
    dp = bottom[:, 2].max()
    h = (top[:, 3].mean() - 0.5 * dp) - (bottom[:, 3].mean() + 0.5 * dp)
    assert abs(h / rec["height_m"] - 1) < 1e-9
    e = math.pi * (0.5 * rec["diameter_m"]) ** 2 * h / vs - 1
    assert abs(e - rec["e"]) < 1e-6
    assert abs(rec["diameter_m"] / 10e-3 - 1) < 1e-9  # 30 mm x 0.333333333333
    # brought to the paper's e = 0.36 (prepare_specimen.in with e_step 0.02:
    # the first reading at or below it ended the vibration, docs/rig.md Sec. 8)
    assert rec["e_target"] == 0.36 and rec["stopped_by"] == 1 and 0.35 < e <= 0.36
