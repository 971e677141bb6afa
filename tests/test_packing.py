"""A wet packing of 1000 particles (issue 2, section 5).

- Shaken for 10,000 steps on 2 ranks: bridges rupture and form, and the
  total water (bridges + particles) stays constant to 1e-12 relative.
- Bridge counts and water totals are the same on 1, 2 and 4 ranks after
  'run 0' and after 100 steps (later, a chaotic packing's trajectories part
  by round-off).  Totals are exact sums, so they agree to the last bit.
"""
from __future__ import annotations

import numpy as np
import pytest

from conftest import INPUTS, run_lmp
from unsatpost.readers import read_table, read_thermo


@pytest.fixture(scope="module")
def shaken(tmp_path_factory, built):
    work = tmp_path_factory.mktemp("shaken")
    run_lmp(INPUTS / "wet_packing.in", work, 2, dict(n=10, nsteps=10000, every=50, out=work))
    return read_table(work / "water.txt")


def test_bridges_rupture_and_form(shaken):
    assert shaken["bridges"][0] > 900  # about one bond per particle and a half
    assert shaken["ruptured"][-1] > 20
    assert shaken["formed"][-1] > 20
    assert np.max(shaken["particle_water_m3"]) > 0


def test_water_conserved_throughout(shaken):
    w0 = shaken["total_water_m3"][0]
    assert np.max(np.abs(shaken["drift"])) < 1e-12
    assert np.max(np.abs(shaken["total_water_m3"] / w0 - 1)) < 1e-12
    # the parts add up to the total (columns printed to 15 digits)
    parts = shaken["bridge_water_m3"] + shaken["particle_water_m3"]
    assert np.max(np.abs(parts / shaken["total_water_m3"] - 1)) < 1e-13


@pytest.fixture(scope="module")
def by_ranks(tmp_path_factory, built):
    out = {}
    for np_ranks in (1, 2, 4):
        work = tmp_path_factory.mktemp(f"np{np_ranks}")
        run_lmp(INPUTS / "wet_packing.in", work, np_ranks,
                dict(n=10, nsteps=100, every=100, thermo=100, tfmt="%.17g", out=work))
        (block,) = read_thermo(work / "log.liggghts")
        out[np_ranks] = block
    return out


@pytest.mark.parametrize("column", ["water[1]", "water[2]", "water[3]", "water[4]",
                                    "water[8]", "water[9]"])
def test_same_on_1_2_4_ranks(by_ranks, column):
    ref = by_ranks[1]
    assert list(ref["Step"]) == [0, 100]
    for np_ranks in (2, 4):
        other = by_ranks[np_ranks]
        np.testing.assert_array_equal(other[column], ref[column], err_msg=f"{column} on {np_ranks} ranks")


def test_same_when_atoms_are_sorted_often(by_ranks, tmp_path):
    """LIGGGHTS sorts the atoms in memory (default every 1000 steps): the
    bonds' store follows each atom through the permutation (fix unsat/bonds'
    copy_arrays, remade in local order at the reneighbouring after it).
    Sorted every 3 steps, the 2-rank run's bridge counts and water totals
    are those of the run sorted at step 0 only, to the last bit (the same
    exact sums as across rank counts above)."""
    deck = tmp_path / "wet_packing_sorted.in"
    text = (INPUTS / "wet_packing.in").read_text()
    assert "atom_modify     map array\n" in text
    deck.write_text(text.replace("atom_modify     map array\n", "atom_modify     map array sort 3 0.0\n"))
    run_lmp(deck, tmp_path, 2, dict(n=10, nsteps=100, every=100, thermo=100, tfmt="%.17g", out=tmp_path))
    (block,) = read_thermo(tmp_path / "log.liggghts")
    for column in ("water[1]", "water[2]", "water[3]", "water[4]", "water[8]", "water[9]"):
        np.testing.assert_array_equal(block[column], by_ranks[2][column], err_msg=column)


def test_dump_local_per_bond(shaken):
    """Per-bond output (fix unsat/water bonds N, dump local f_water[...]):
    the bridges' volumes add up to fix unsat/water's bridge water, each bond
    listed once."""
    from unsatpost.readers import read_dump_local

    snaps = read_dump_local(shaken.source.replace("water.txt", "bonds.local"))
    step, bonds = snaps[-1]
    assert step == 10000
    volume, neck, suction, force, state = (bonds[f"f_water[{k}]"] for k in range(10, 15))
    wet = (state == 1) | (state == 3)
    pairs = {tuple(sorted(p)) for p in zip(bonds["f_water[1]"][wet], bonds["f_water[2]"][wet])}
    assert len(pairs) == wet.sum() == shaken["bridges"][-1]
    assert volume[wet].sum() == pytest.approx(shaken["bridge_water_m3"][-1], rel=1e-12)
    assert np.all(neck[wet] > 0) and np.all(force[wet] > 0)
    assert np.all(volume[~wet] == 0)
    # volume-weighted mean suction, recomputed from the per-bond values
    mean_s = (volume[wet] * suction[wet]).sum() / volume[wet].sum()
    assert shaken["mean_suction_Pa"][-1] == pytest.approx(mean_s, rel=1e-12)


def test_saturation_for_given_void_volume(tmp_path, built):
    """f_water[6] = total water / void_volume."""
    vvoid = 1.25e-8
    run_lmp(INPUTS / "wet_packing.in", tmp_path, 1, dict(n=3, nsteps=200, every=100, vvoid=vvoid, out=tmp_path))
    t = read_table(tmp_path / "water.txt")
    np.testing.assert_allclose(t["Sr"], t["total_water_m3"] / vvoid, rtol=1e-14)
    assert 0 < t["Sr"][0] < 1
