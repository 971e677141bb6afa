"""Water across several 'run' commands (the guide: water is never lost).

LIGGGHTS 3.8 recreates its neighbour lists at every run's init once
'neigh_modify one/page' was used (Neighbor::init compares the sizes with
old_pgsize/old_oneatom, which only neigh_modify sets), and drops the pair
history in them.  The wet bonds live with their atoms (fix unsat/bonds),
not in that history, so the water survives; fix unsat/water still stops a
run whose water changed between two runs.
"""
from __future__ import annotations

import numpy as np
import pytest

from conftest import ROOT, run_lmp
from unsatpost.readers import read_thermo

DECK = ROOT / "tests" / "decks" / "water_runs.in"


def blocks(wd):
    return [b.data for b in read_thermo(wd / "log.liggghts")]


@pytest.mark.parametrize("page,np_ranks", [(1, 2), (2, 0)])
def test_water_kept_across_runs(tmp_path, page, np_ranks):
    """page = 1: one/page set before the wetting; page = 2: changed after
    it, so LIGGGHTS rebuilds its neighbour lists and drops the pair history
    between the runs.  The bonds are not in it (fix unsat/bonds keeps them
    with their atoms): in both cases the bridges and the total water after
    both later runs equal those of the wetting run 0 (bridge count exactly,
    water to 1e-15: the packing sits still), drift 0."""
    proc = run_lmp(DECK, tmp_path, np_ranks=np_ranks, variables={"page": page})
    assert "WATER_RUNS_DONE" in proc.stdout
    b = blocks(tmp_path)
    wet = b[0][-1]
    assert wet[1] > 100 and wet[2] > 0
    for blk in b[1:]:
        np.testing.assert_array_equal(blk[:, 1], wet[1])  # bridges
        assert np.all(np.abs(blk[:, 2] / wet[2] - 1) < 1e-15) and np.all(np.abs(blk[:, 3]) < 1e-15)
