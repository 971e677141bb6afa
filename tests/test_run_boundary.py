"""Caches of local indices across a 'run' whose atoms moved without a
neighbour build.

The wet bonds keep their partners' local indices (and the bond graph) from
pass to pass, and fix membrane/flexible its balls' neighbours, while the
atoms are not exchanged, sorted or re-imaged.  LIGGGHTS does that at every
run's setup and resets Neighbor::ncalls to 0 there, so a cache keyed on
ncalls survives a run that built no lists although its atoms were moved
(tests/decks/run_boundary.in moves them by half the periodic box between two
runs): the bonds then measured their gaps to the wrong atoms and 358 of the
648 bridges ruptured at once.  The fixes count the reneighbourings
themselves (setup_pre_neighbor, pre_neighbor).  Reference: the same deck
with the neighbour lists rebuilt at every step, which caches nothing for
longer than a step.
"""
from __future__ import annotations

import numpy as np
import pytest

from conftest import ROOT, run_lmp
from unsatpost.readers import read_dump_custom, read_thermo

DECK = ROOT / "tests" / "decks" / "run_boundary.in"
# thermo columns of the deck: step, f_water[1] bridges, [4] total water,
# [7] drift, [8] ruptures, [14] bulk bonds, ke
BRIDGES, WATER, DRIFT, RUPTURES, BULK = 1, 2, 3, 4, 5

MEMBRANE_DECK = ROOT / "tests" / "decks" / "membrane_run_boundary.in"
# thermo columns: step, f_mem[2] carried confining stress, [3] volume, [6] mean radius, ke
CARRIED, VOLUME, RADIUS = 1, 2, 3


def run(deck, done, tmp_path, every, np_ranks):
    """One run of deck (every = 1: lists rebuilt every step): its log text,
    thermo blocks and final per-atom forces (columns fx, fy, fz by id)."""
    wd = tmp_path / f"every{every}_np{np_ranks}"
    proc = run_lmp(deck, wd, np_ranks=np_ranks, variables={"every": every})
    assert done in proc.stdout
    log = (wd / "log.liggghts").read_text()
    blocks = [b.data for b in read_thermo(wd / "log.liggghts")]
    dump = read_dump_custom(wd / "final.dump")[-1][1]
    return log, blocks, dump["id"], np.column_stack([dump[c] for c in ("fx", "fy", "fz")])


def assert_same_forces(ids, f, ref_ids, fr):
    np.testing.assert_array_equal(ids, ref_ids)
    assert np.max(np.abs(f - fr)) <= 1e-12 * np.max(np.abs(fr))


@pytest.mark.parametrize("np_ranks", [0, 2, 4])
def test_bonds_survive_a_run_without_neighbour_builds(tmp_path, np_ranks):
    """Bridge count, ruptures, bulk bonds and total water at every thermo
    row, and the final forces, against the every-step-lists reference:
    counts exactly, water and forces to 1e-12 (they differ only in the
    order of force sums); the water's drift from the wetting below 1e-15
    (fix unsat/water's own W against W0: none is lost)."""
    log, blocks, ids, f = run(DECK, "RUN_BOUNDARY_DONE", tmp_path, 0, np_ranks)
    _, ref_blocks, ref_ids, fr = run(DECK, "RUN_BOUNDARY_DONE", tmp_path, 1, np_ranks)
    # the case is exercised: the first timed run built no neighbour lists
    assert log.count("Neighbor list builds = 0") >= 2
    assert len(blocks) == len(ref_blocks) == 3
    for b, r in zip(blocks, ref_blocks):
        np.testing.assert_array_equal(b[:, BRIDGES], r[:, BRIDGES])
        np.testing.assert_array_equal(b[:, RUPTURES], 0.0)
        np.testing.assert_array_equal(b[:, BULK], r[:, BULK])
        np.testing.assert_allclose(b[:, WATER], r[:, WATER], rtol=1e-12, atol=0)
        assert np.all(np.abs(b[:, DRIFT]) < 1e-15)
    assert blocks[-1][-1, BRIDGES] > 600
    assert_same_forces(ids, f, ref_ids, fr)


def test_membrane_survives_a_run_without_neighbour_builds(tmp_path):
    """The membrane's balls and their neighbours' local indices across a
    run boundary at which the atoms were turned about the axis (sorted
    anew): stress carried, volume and mean radius at every thermo row and
    the final forces against the every-step-lists reference, to 1e-12.
    With the cache keyed on Neighbor::ncalls the carried stress came out
    2.4e5 Pa against 924 Pa.  One rank: there the atom counts, which the
    cache also compares, stay the same across the turn (on several ranks
    the turn moves atoms between ranks, and the deck's turn of 30 degrees
    snaps the clamped end rings hard enough to tear the net across ranks)."""
    log, blocks, ids, f = run(MEMBRANE_DECK, "MEMBRANE_RUN_BOUNDARY_DONE", tmp_path, 0, 0)
    _, ref_blocks, ref_ids, fr = run(MEMBRANE_DECK, "MEMBRANE_RUN_BOUNDARY_DONE", tmp_path, 1, 0)
    assert "Neighbor list builds = 0" in log  # the first run built no lists
    assert len(blocks) == len(ref_blocks) == 2
    for b, r in zip(blocks, ref_blocks):
        for c in (CARRIED, VOLUME, RADIUS):
            np.testing.assert_allclose(b[:, c], r[:, c], rtol=1e-12, atol=1e-9 if c == CARRIED else 0)
    assert blocks[-1][-1, CARRIED] > 0  # the membrane presses on the column by the end
    assert_same_forces(ids, f, ref_ids, fr)
