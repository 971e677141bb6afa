"""The specimen-preparation and Mr decks end to end on a tiny specimen
(issue 4, sections 1 and 4): a scaled-grading specimen in an 8 mm mould
(about 600 particles, 3 vibration cycles, 1 rank because LIGGGHTS'
insertion depends on the decomposition), then a dry Mr test on 2 ranks
(sequence 6, two short cycles).

References: the grading's expected particle count (unsatpost.grading,
independent of LIGGGHTS), the void-ratio definition e = pi R^2 H / V_s - 1,
and the Mr of each cycle recomputed from the per-step history.
"""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from conftest import INPUTS, run_lmp
from unsatpost.grading import read_grading

D, H, RHO = 8e-3, 8e-3, 2690.0


@pytest.fixture(scope="module")
def specimen(tmp_path_factory, built):
    wd = tmp_path_factory.mktemp("specimen")
    run_lmp(INPUTS / "prepare_specimen.in", wd, np_ranks=1, timeout=900,
            variables={"grading": INPUTS / "grading" / "scaled.in", "D": D, "H": H, "vib_max": 3, "vib_win": 3,
                       "out": wd})
    return wd


def test_specimen_preparation(specimen):
    s = json.loads((specimen / "specimen.json").read_text())
    # solids: the mass for H at the target e (0.36), to within the last layer
    target_vs = math.pi * (D / 2) ** 2 * H / (1 + 0.36)
    assert s["solid_volume_m3"] == pytest.approx(target_vs, rel=0.02)
    # particle count against the grading's own count for those solids; a few
    # grains of the largest class (4.4 % of the mass, 3.7 mm) make it coarse
    g = read_grading(INPUTS / "grading" / "scaled.csv")
    assert s["particles"] == pytest.approx(g.expected_count(s["solid_volume_m3"]), rel=0.15)
    # the void ratio reported is the definition's
    e = math.pi * (D / 2) ** 2 * s["height_m"] / s["solid_volume_m3"] - 1
    assert s["e"] == pytest.approx(e, rel=1e-6)
    # seating and vibration compact the loose state
    assert s["e_max"] > s["e"] + 0.02
    c = np.loadtxt(specimen / "compaction.txt", comments="#", ndmin=2)
    assert list(c[:, 0]) == [0, 1, 2, 3] and np.all((c[:, 1] > 0.3) & (c[:, 1] < s["e_max"] + 0.05))
    assert (specimen / "specimen.data").is_file() and (specimen / "specimen.restart").is_file()


@pytest.fixture(scope="module")
def mr_run(specimen, tmp_path_factory):
    wd = tmp_path_factory.mktemp("mr")
    proc = run_lmp(INPUTS / "mr_test.in", wd, np_ranks=2, timeout=900,
                   variables={"specimen": specimen / "specimen.data", "D": D, "Sr": 0, "seqs": 6, "cycles": 2,
                              "cond": 0, "ts": 0.02, "hist": 20, "out": wd})
    return wd, proc.stdout


def test_mr_deck(mr_run):
    wd, stdout = mr_run
    assert "MR_TEST_DONE" in stdout and (wd / "final.dump").is_file()
    c = np.loadtxt(wd / "cycles.txt", comments="#", ndmin=2)
    # seq cycle time q_max q_min strain_max strain_perm strain_rec Mr ...
    assert c.shape[0] == 2 and np.all(c[:, 0] == 6)
    h = np.loadtxt(wd / "history.txt", comments="#", ndmin=2)
    # time seq cycle q_target q strain carried eps_v Sr suction inertial
    for k, row in zip((1, 2), c):
        sel = h[:, 2] == k
        q, eps = h[sel, 4], h[sel, 5]
        mr_hist = (q.max() - q.min()) / (eps.max() - eps[-1])
        assert row[8] == pytest.approx(mr_hist, rel=0.03)  # Mr of the fix = the history's (sampled every 20 steps)
        assert q.min() > 0  # the platen never loses contact
    # rest phases: the membrane holds the confining stress (27.6 kPa) within
    # 5 % (membrane tension T/R and D/d = 11 here)
    rest = h[(h[:, 2] > 0) & (h[:, 3] == h[:, 3].min())]
    assert np.all(np.abs(rest[:, 6] / 27.6e3 - 1) < 0.05)
