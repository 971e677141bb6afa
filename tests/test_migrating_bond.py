"""A wet bond that crosses subdomain boundaries and a periodic boundary,
then ruptures (the bonds live with their owner atom: fix unsat/bonds).

tests/decks/migrating_bond.in carries two spheres along x at a prescribed
speed (fix move: the same trajectory on any number of ranks) while sphere 2
draws away, so that on 2 and 4 ranks the bond joins atoms of different
ranks, its owner (atom 1) migrates, the pair wraps through the periodic
boundary (the partner is then an image), and the bridge ruptures after all
that at Lian et al.'s gap.  References: the 1-rank run (forces to 1e-10
relative, water exactly), the kernel through build/unsat-bridge (force at
each sampled gap to resolve_tol = 1e-5, the accuracy the line between
solves keeps (unsat::kDefaultResolveTol; measured 1.1e-6); rupture
within the output interval of Lian's gap (1 + theta/2) V^(1/3))."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import ROOT, run_lmp
from unsatpost.bridge import bridge
from unsatpost.readers import read_table

DECK = ROOT / "tests" / "decks" / "migrating_bond.in"
R, H0, N = 1.0e-3, 2.0e-6, 0.3


@pytest.fixture(scope="module")
def runs(tmp_path_factory, built):
    out = {}
    for np_ranks in (1, 2, 4):
        work = tmp_path_factory.mktemp(f"mig{np_ranks}")
        proc = run_lmp(DECK, work, np_ranks, dict(out=work))
        assert "MIGRATING_BOND_DONE" in proc.stdout
        out[np_ranks] = read_table(work / "bond.txt")
    return out


def test_the_pair_travels_across_ranks_and_the_periodic_boundary(runs):
    x1 = runs[1]["x1_m"]
    assert x1[0] < 6e-3 < np.max(x1)        # atom 1 crosses the 2-rank boundary (its bond migrates)
    assert np.any(np.diff(x1) < 0)          # and wraps through x = 12 mm
    wrap = int(np.flatnonzero(np.diff(x1) < 0)[0]) + 1
    cut = int(np.flatnonzero(runs[1]["bridges"] == 0)[0])
    assert wrap < cut                        # the rupture comes after both


@pytest.mark.parametrize("np_ranks", [2, 4])
def test_same_as_one_rank(runs, np_ranks):
    ref, other = runs[1], runs[np_ranks]
    np.testing.assert_array_equal(other["step"], ref["step"])
    np.testing.assert_array_equal(other["bridges"], ref["bridges"])
    for col in ("fx1_N", "fx2_N"):
        np.testing.assert_allclose(other[col], ref[col], rtol=1e-10, atol=1e-16, err_msg=col)
    for col in ("bridge_water_m3", "particle_water_m3", "total_water_m3"):
        np.testing.assert_array_equal(other[col], ref[col], err_msg=col)


@pytest.mark.parametrize("np_ranks", [1, 2, 4])
def test_force_and_rupture_against_kernel(runs, np_ranks):
    t = runs[np_ranks]
    V = t["bridge_water_m3"][0]
    wet = bridge(R, R, H0, neck_ratio=N)
    assert V == pytest.approx(wet["volume"], rel=1e-12)  # wetted at the initial gap (step 0)
    # equal and opposite on the two atoms, whichever rank owns each
    np.testing.assert_array_equal(t["fx2_N"], -t["fx1_N"])
    alive = np.flatnonzero(t["bridges"] == 1)
    for k in alive[:: max(1, len(alive) // 12)]:
        ref = bridge(R, R, t["gap_m"][k], volume=V)
        assert t["fx1_N"][k] == pytest.approx(ref["force_gorge"], rel=1e-5)
    # ruptured between the last wet row and the next, where the gap passes Lian's
    k = int(np.flatnonzero(t["bridges"] == 0)[0])
    assert np.all(t["bridges"][:k] == 1) and np.all(t["bridges"][k:] == 0)
    h_lian = wet["rupture_gap_lian"] * (V / wet["volume"]) ** (1 / 3)
    assert t["gap_m"][k - 1] <= h_lian < t["gap_m"][k]
    assert np.all(t["fx1_N"][k:] == 0)
    # its water went to the films, none lost
    np.testing.assert_allclose(t["particle_water_m3"][k:], V, rtol=1e-15)
    np.testing.assert_allclose(t["total_water_m3"], V, rtol=1e-15)
