"""Two wet spheres pulled apart in LIGGGHTS (issue 2, section 5).

Reference numbers come from the kernel through build/unsat-bridge, a
separate program: the force LIGGGHTS applies at each printed gap must be the
kernel's gorge force for the bridge's volume at that gap (1e-10 relative,
with the neck solved every step: resolve_gap 0; within resolve_tol = 1e-5
with the default line between solves), and the bridge must rupture at the
kernel's rupture gap, within one step's travel.  Particle 1 is held (fix setforce reports the force on it before
zeroing it); particle 2 moves at constant speed.
"""
from __future__ import annotations

import numpy as np
import pytest

from conftest import INPUTS, run_lmp
from unsatpost.bridge import bridge
from unsatpost.readers import read_table

CASES = {
    # R1, R2 [m], N, theta [deg], speed [m/s]
    "equal_theta0": dict(R=1.0e-3, R2=1.0e-3, N=0.3, theta=0.0, speed=0.02, nsteps=40000),
    "unequal_theta20": dict(R=1.0e-3, R2=0.6e-3, N=0.5, theta=20.0, speed=0.03, nsteps=30000),
}
DT = 1.0e-6
GAMMA = 0.0728


def run_case(tmp_path, name, np_ranks, rg=0.0):
    c = CASES[name]
    work = tmp_path / f"{name}_np{np_ranks}_rg{rg:g}"
    run_lmp(INPUTS / "two_particles.in", work, np_ranks,
            dict(R=c["R"], R2=c["R2"], N=c["N"], theta=c["theta"], speed=c["speed"], nsteps=c["nsteps"],
                 dt=DT, every=1, rg=rg, out=work))
    return read_table(work / "two_particles.txt")


@pytest.fixture(scope="module")
def runs(tmp_path_factory, built):
    tmp = tmp_path_factory.mktemp("two")
    return {(n, np_): run_case(tmp, n, np_) for n in CASES for np_ in (1, 2)}


@pytest.mark.parametrize("name", list(CASES))
def test_line_within_resolve_tol(tmp_path, built, name):
    """The default: between exact solves the bridge follows its line, whose
    adaptive window keeps the force within resolve_tol (1e-5, relative) of
    the kernel's exact bridge at every printed gap; rupture and volume as
    with exact solves."""
    c = CASES[name]
    t = run_case(tmp_path, name, 1, rg=5e-5)
    wet = np.flatnonzero(t["bridges"] == 1)
    V = t["bridge_water_m3"][0]
    worst = 0.0
    for k in np.unique(np.concatenate([wet[:: max(1, len(wet) // 120)], wet[-5:]])):
        ref = bridge(c["R"], c["R2"], t["gap_m"][k], volume=V, theta_deg=c["theta"], gamma=GAMMA)
        worst = max(worst, abs(t["force_on_1_N"][k] / ref["force_gorge"] - 1.0))
    assert worst <= 1e-5, worst
    assert worst > 1e-10  # the line stood in (else this test would not test it)
    exact = run_case(tmp_path, name, 1)
    np.testing.assert_array_equal(t["bridges"], exact["bridges"])  # ruptures at the same step


@pytest.mark.parametrize("name", list(CASES))
def test_force_matches_kernel(runs, name):
    c = CASES[name]
    t = runs[(name, 1)]
    wet = t["bridges"] == 1
    assert wet[0], "the bridge must exist from the start"
    V = t["bridge_water_m3"][0]
    # the volume assigned at wetting is the kernel's for Y_b = N R2 at the initial gap
    ref0 = bridge(c["R"], c["R2"], t["gap_m"][0] - c["speed"] * DT, neck_ratio=c["N"], theta_deg=c["theta"], gamma=GAMMA)
    assert V == pytest.approx(ref0["volume"], rel=1e-6)  # gap at wetting is one step earlier
    rows = np.flatnonzero(wet)
    sample = np.unique(np.concatenate([rows[:: max(1, len(rows) // 120)], rows[-5:]]))
    worst = 0.0
    for k in sample:
        h = t["gap_m"][k]
        ref = bridge(c["R"], c["R2"], h, volume=V, theta_deg=c["theta"], gamma=GAMMA)
        assert ref["exists"], f"kernel has no bridge at gap {h}"
        # Tolerance: 1e-10 relative, plus what the rounding of the gap itself
        # (printed to 15 digits; computed from positions as x2 - x1 - R1 - R2
        # here and as |x2 - x1| - (R1 + R2) in LIGGGHTS: a few ulp of the
        # centre distance d) does to the force.  That second term matters only
        # in the last steps before rupture, where the neck -> 0 and dF/dh
        # diverges relative to F.
        d = h + c["R"] + c["R2"]
        dh = 4 * np.finfo(float).eps * d
        lo = bridge(c["R"], c["R2"], h - 1e-9, volume=V, theta_deg=c["theta"], gamma=GAMMA)
        dFdh = abs(ref["force_gorge"] - lo["force_gorge"]) / 1e-9 if lo["exists"] else 0.0
        tol = 1e-10 * abs(ref["force_gorge"]) + dFdh * dh
        err = abs(t["force_on_1_N"][k] - ref["force_gorge"])
        assert err <= tol, f"row {k}: gap {h}, force {t['force_on_1_N'][k]} vs kernel {ref['force_gorge']}"
        if dFdh * dh < 1e-11 * abs(ref["force_gorge"]):
            worst = max(worst, err / abs(ref["force_gorge"]))
    assert worst < 1e-10, f"worst relative force difference {worst:.2e}"


@pytest.mark.parametrize("name", list(CASES))
def test_rupture_at_kernel_gap(runs, name):
    c = CASES[name]
    t = runs[(name, 1)]
    V = t["bridge_water_m3"][0]
    broken = np.flatnonzero(t["bridges"] == 0)
    assert broken.size, "the bridge never ruptured: lengthen the run"
    k = broken[0]
    assert np.all(t["bridges"][k:] == 0)
    h_last, h_first_broken = t["gap_m"][k - 1], t["gap_m"][k]
    step_travel = c["speed"] * DT
    assert h_first_broken - h_last == pytest.approx(step_travel, rel=1e-6)
    h_r = bridge(c["R"], c["R2"], 0.0, volume=V, theta_deg=c["theta"], gamma=GAMMA)["rupture_gap"]
    assert h_last <= h_r * (1 + 1e-12) and h_r <= h_first_broken * (1 + 1e-12), (h_last, h_r, h_first_broken)
    # no force once ruptured
    assert np.all(t["force_on_1_N"][k:] == 0.0)


@pytest.mark.parametrize("name", list(CASES))
def test_water_conserved(runs, name):
    t = runs[(name, 1)]
    V = t["bridge_water_m3"][0]
    total = t["bridge_water_m3"] + t["particle_water_m3"]
    assert np.max(np.abs(total / V - 1.0)) < 1e-12
    assert np.max(np.abs(t["drift"])) < 1e-12
    # after rupture the water is on the particles, all of it
    assert t["particle_water_m3"][-1] == pytest.approx(V, rel=1e-12)


@pytest.mark.parametrize("name", list(CASES))
def test_two_ranks_match_one(runs, name):
    """With 2 ranks split at x = 0 the two particles belong to different
    ranks; the bond is then computed on both and must give the same result."""
    a, b = runs[(name, 1)], runs[(name, 2)]
    assert len(a) == len(b)
    np.testing.assert_array_equal(a["bridges"], b["bridges"])
    np.testing.assert_allclose(b["force_on_1_N"], a["force_on_1_N"], rtol=1e-13, atol=0)
    np.testing.assert_allclose(b["particle_water_m3"], a["particle_water_m3"], rtol=1e-13, atol=0)


def test_rupture_lian_option(tmp_path, built):
    """pair_style ... cohesion capillary/unsat rupture_lian on: the bridge
    ruptures at Lian et al.'s gap (1 + theta/2) V^(1/3) (unsat-bridge's
    rupture_gap_lian), within one step's travel; before that the force is
    the kernel's as without the option (neck solved every step)."""
    speed = 0.02
    run_lmp(INPUTS / "two_particles.in", tmp_path, 1,
            dict(lian="on", speed=speed, nsteps=15000, dt=DT, every=1, rg=0, out=tmp_path))
    t = read_table(tmp_path / "two_particles.txt")
    V = t["bridge_water_m3"][0]
    k = int(np.flatnonzero(t["bridges"] == 0)[0])
    ref = bridge(1e-3, 1e-3, t["gap_m"][k - 1], volume=V)
    h_l = ref["rupture_gap_lian"]
    assert t["gap_m"][k - 1] <= h_l * (1 + 1e-12) <= t["gap_m"][k] * (1 + 1e-12)
    assert h_l < 0.5 * ref["rupture_gap"]  # much earlier than the toroidal limit
    assert t["force_on_1_N"][k - 1] == pytest.approx(ref["force_gorge"], rel=1e-9)
    assert t["particle_water_m3"][-1] == pytest.approx(V, rel=1e-12)
    assert "rupture Lian et al. 1993" in (tmp_path / "log.liggghts").read_text()
