"""fix wall/gran with cohesion capillary/unsat: walls are dry (no bridge, no
capillary force with the wall), the particle-particle bridge is unaffected,
and nothing crashes."""
from __future__ import annotations

import numpy as np

from conftest import ROOT, run_lmp
from unsatpost.readers import read_thermo


def test_wall_is_dry(tmp_path, built):
    run_lmp(ROOT / "tests" / "decks" / "wall_dry.in", tmp_path, 1)
    (block,) = read_thermo(tmp_path / "log.liggghts")
    # one bridge (between the two spheres, not with the floor), water conserved
    assert np.all(block["water[1]"] == 1)
    assert np.all(block["water[4]"] == block["water[4]"][0])
    assert np.all(block["water[7]"] == 0)
