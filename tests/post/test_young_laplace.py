"""The exact (Young-Laplace) bridge solver, unsatpost.young_laplace.

Reference numbers and where they come from:
- the force identity (neck = either contact line) is exact for a solution
  of the Young-Laplace equation [O75]: any spread is integration error;
- Lian et al.'s rupture gap (1 + theta/2) V^(1/3) [L93 eq. 24] and
  Willett et al.'s force fit [W00, appendix: ln F* as a function of ln S+,
  ln V* and theta] are fits to numerical Young-Laplace solutions; the
  tolerances are stated at each test (docs/model.md, Sec. "Exact bridge");
- the toroidal numbers are the project's kernel (physics.md's table, R = 1,
  V = 0.01): the exact bridge's force is 2.5 % (gap 0) to 5.6 % (gap 0.1)
  above it and its suction 4-17 % above it (issue 22's figures, measured
  here by an independent solver).
"""
from __future__ import annotations

import math
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

from unsatpost import young_laplace as yl

DEG = math.pi / 180.0
CASES = [  # r = R1/R2, h/R2, V/R2^3, theta [rad]
    (1.0, 0.0, 0.01, 0.0),
    (1.0, 0.1, 0.01, 20 * DEG),
    (1.0, -0.01, 0.001, 0.0),
    (2.5, -0.01, 0.02, 30 * DEG),
    (4.0, 0.05, 0.05, 10 * DEG),
    (1.5, 0.02, 1e-4, 40 * DEG),
]


@pytest.mark.parametrize("r,h,V,theta", CASES)
def test_force_is_the_same_at_the_neck_and_both_contact_lines(r, h, V, theta):
    """An exact bridge pulls with one force at every section; the toroidal
    one misses this by a few per cent.  Tolerance 1e-6 relative (issue 22);
    the integration (DOP853, rtol 1e-12) gives ~1e-13."""
    b = yl.solve(r, h, V, theta)
    assert b.force_2 == pytest.approx(b.force_1, rel=1e-6)
    assert b.force_neck == pytest.approx(b.force_1, rel=1e-6)
    assert b.volume == pytest.approx(V, rel=1e-9)  # the requested volume (issue 22: 1e-9)
    assert b.h == h
    assert 0 < b.alpha1 < b.alpha2 < math.pi / 2 or r == 1.0  # the larger sphere is wetted over a smaller angle


def test_equal_spheres_give_a_symmetric_bridge():
    b = yl.solve(1.0, 0.05, 0.01, 20 * DEG)
    assert b.alpha1 == pytest.approx(b.alpha2, rel=1e-8)


def test_exact_bridge_against_the_toroidal_kernel():
    """physics.md's toroidal table (R = 1, gamma = 1, V = 0.01, theta = 0):
    F_gorge 5.4208 (h = 0) and 1.4917 (h = 0.1), s 15.615 and 6.9073.  The
    exact bridge's force is 2.5 % and 5.6 % above these, its suction 3.9 %
    and 21 % above them (issue 22: "2.5 % (gap 0) to 5.6 % (gap 0.1) low and
    its suction 4-17 % low", low relative to the exact value)."""
    e0, e1 = yl.solve(1.0, 0.0, 0.01, 0.0), yl.solve(1.0, 0.1, 0.01, 0.0)
    assert 1 - 5.42084 / e0.force == pytest.approx(0.0245, abs=0.001)
    assert 1 - 1.49171 / e1.force == pytest.approx(0.0557, abs=0.001)
    assert 1 - 15.6148 / e0.suction == pytest.approx(0.0376, abs=0.001)
    assert 1 - 6.90728 / e1.suction == pytest.approx(0.175, abs=0.002)


@pytest.mark.parametrize("r,V,theta", [(1.0, 0.01, 0.0), (1.0, 0.01, 20 * DEG), (1.0, 0.001, 0.0), (2.0, 0.001, 0.0)])
def test_rupture_gap_agrees_with_lian(r, V, theta):
    """L93 eq. 24, h_r = (1 + theta/2) V^(1/3), is their fit to the rupture
    of numerical Young-Laplace bridges; it agrees here within 1.7 %
    (docs/model.md has the table).  Tolerance 3 %."""
    h_r, b = yl.rupture_gap(r, V, theta)
    assert h_r == pytest.approx((1 + 0.5 * theta) * V ** (1 / 3), rel=0.03)
    assert b.volume == pytest.approx(V, rel=1e-9)
    with pytest.raises(yl.NoExactBridge):  # past the rupture gap no bridge holds V
        yl.solve(r, h_r * 1.01, V, theta, guess=(b.alpha2, b.suction))


@pytest.mark.parametrize("r,V", [(1.0, 0.5), (1.0, 1.5), (3.0, 0.5)])
def test_rupture_of_large_bridges(r, V):
    """For V/R2^3 of order 0.1 and above the suction first rises as the
    spheres separate, so the search along the suction alone stops short of
    the fold (docs/model.md Sec. 9); the fold then comes from following the
    branch in the gap first.  Checked against an independent path to the
    same fold: natural continuation in the gap from contact, Newton at each
    step, to the last gap a step of 1e-6 V^(1/3) still reaches (below the
    fold by at most four such steps); no bridge 1e-4 beyond the fold, from
    either path's last bridge."""
    with ProcessPoolExecutor(max_workers=1) as pool:  # the module's search in a second process, beside the path
        search = pool.submit(yl.rupture_gap, r, V, 0.0)
        c, h, dh = yl.solve(r, 0.0, V, 0.0), 0.0, 0.02 * V ** (1 / 3)
        while dh >= 1e-6 * V ** (1 / 3):
            try:
                c = yl.solve(r, h + dh, V, 0.0, guess=(c.alpha2, c.suction))
                h += dh
            except yl.NoExactBridge:
                dh *= 0.25
        h_r, b = search.result()
    assert b.volume == pytest.approx(V, rel=1e-9)
    assert 0.0 <= h_r - h <= 4e-6 * V ** (1 / 3), (h_r, h)
    for guess in (b, c):
        with pytest.raises(yl.NoExactBridge):
            yl.solve(r, h_r * (1 + 1e-4), V, 0.0, guess=(guess.alpha2, guess.suction))


def willett_force(V: float, h: float, theta: float) -> float:
    """W00's appendix fit: F/(gamma R) between equal spheres (lengths in R, theta
    in rad), with S+ = (h/2) / sqrt(V/R) and the coefficients f1..f4 of
    their appendix (polynomials in ln V* and theta)."""
    lv, t1, t2 = math.log(V), theta, theta * theta
    f1 = ((-0.44507 + 0.050832 * t1 - 1.1466 * t2) + (-0.1119 - 0.000411 * t1 - 0.1490 * t2) * lv
          + (-0.012101 - 0.0036456 * t1 - 0.01255 * t2) * lv ** 2
          + (-0.0005 - 0.0003505 * t1 - 0.00029076 * t2) * lv ** 3)
    f2 = ((1.9222 - 0.57473 * t1 - 1.2918 * t2) + (-0.0668 - 0.1201 * t1 - 0.22574 * t2) * lv
          + (-0.0013375 - 0.0068988 * t1 - 0.01137 * t2) * lv ** 2)
    f3 = ((1.268 - 0.01396 * t1 - 0.23566 * t2) + (0.198 + 0.092 * t1 - 0.06418 * t2) * lv
          + (0.02232 + 0.02238 * t1 - 0.009853 * t2) * lv ** 2
          + (0.0008585 + 0.001318 * t1 - 0.00053 * t2) * lv ** 3)
    f4 = ((-0.010703 + 0.073776 * t1 - 0.34742 * t2) + (0.03345 + 0.04543 * t1 - 0.09056 * t2) * lv
          + (0.0018574 + 0.004456 * t1 - 0.006257 * t2) * lv ** 2)
    ls = math.log(0.5 * h / math.sqrt(V))
    return 2 * math.pi * math.exp(f1 - f2 * math.exp(f3 * ls + f4 * ls * ls))


@pytest.mark.parametrize("theta_deg", [0, 20, 40])
@pytest.mark.parametrize("V", [1e-4, 1e-2, 0.05])
def test_force_agrees_with_willetts_fit(V, theta_deg):
    """W00's fit against the exact force between equal spheres, from 2 % to
    60 % of Lian's rupture gap: within 3.7 % measured (largest at the
    smallest gap and volume).  Tolerance 4 %.  Nearer rupture the fit
    leaves the exact force (up to 12 % at 90 % of the gap; docs/model.md)."""
    theta = theta_deg * DEG
    h_r = (1 + 0.5 * theta) * V ** (1 / 3)
    guess = None
    for f in (0.02, 0.1, 0.3, 0.6):
        b = yl.solve(1.0, f * h_r, V, theta, guess=guess) if guess else yl.solve(1.0, f * h_r, V, theta)
        guess = (b.alpha2, b.suction)
        assert willett_force(V, f * h_r, theta) == pytest.approx(b.force, rel=0.04)


def test_small_volume_limit_is_the_derjaguin_force():
    """As V -> 0 at contact the force tends to 2 pi R* gamma cos(theta),
    R* = 2 R1 R2 / (R1 + R2) (the Derjaguin limit [W00]): the
    deficit falls with V (2.0 % at 1e-5, 1.1 % at 1e-6 for equal spheres)."""
    for r in (1.0, 3.0):
        limit = 2 * math.pi * 2 * r / (1 + r)
        d5 = 1 - yl.solve(r, 0.0, 1e-5, 0.0).force / limit
        d6 = 1 - yl.solve(r, 0.0, 1e-6, 0.0).force / limit
        assert 0 < d6 < d5 < 0.025
        assert d6 < 0.012


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="radius ratio"):
        yl.solve(0.5, 0.0, 0.01)
    with pytest.raises(ValueError, match="contact angle"):
        yl.solve(1.0, 0.0, 0.01, math.pi / 2)
    with pytest.raises(ValueError, match="volume"):
        yl.solve(1.0, 0.0, -1.0)


def test_cli_gives_the_exact_bridge_beside_the_toroidal_one(capsys):
    """unsatpost bridge --exact: SI units, R = 1 mm, V = 1e-11 m^3 (V* = 0.01):
    the dimensionless bridge of the first case scaled by R2, gamma."""
    import json

    from unsatpost.cli import main

    assert main(["bridge", "--r1", "1e-3", "--r2", "1e-3", "--gap", "0", "--volume", "1e-11",
                 "--theta", "0", "--gamma", "0.0728", "--exact"]) == 0
    out = json.loads(capsys.readouterr().out)
    b = yl.solve(1.0, 0.0, 0.01, 0.0)
    ex = out["exact"]
    assert ex["force"] == pytest.approx(b.force * 0.0728 * 1e-3, rel=1e-9)
    assert ex["suction"] == pytest.approx(b.suction * 0.0728 / 1e-3, rel=1e-9)
    assert ex["filling_angle_1"] == pytest.approx(math.degrees(b.alpha1), rel=1e-9)
    assert ex["force"] > out["force_gorge"]  # the toroidal force is low (2.4 % here)
    assert ex["rupture_gap"] < out["rupture_gap"]  # and its bridge lives 2.6 times as far
    with pytest.raises(SystemExit) as stop:  # argparse's usage error
        main(["bridge", "--r1", "1e-3", "--r2", "1e-3", "--gap", "0", "--neck-ratio", "0.3", "--exact"])
    assert stop.value.code == 2 and "--exact needs --volume" in capsys.readouterr().err
    assert main(["bridge", "--r1", "1e-3", "--r2", "1e-3", "--gap", "0.5e-3", "--volume", "1e-11", "--exact"]) == 2
    assert "the stable bridge ruptures before h/R2 = 0.2" in capsys.readouterr().err  # exact rupture: 0.219


def test_branch_at_sparse_gaps_is_the_branch_at_dense_ones():
    """A tiny bridge (V = 2.02e-7 between nearly equal spheres, a point of
    tests/post/test_bridge_table.py's checks) asked only at gaps far out
    from contact: the jump from the overlap is too long for Newton's method
    and for the search along the suction, so the bridge is followed out
    from contact (solve); the same bridges as with every gap of a 36-node
    axis in between (to the solver's 1e-12)."""

    r, V, kappa = 1.0 / 0.9990555555555556, 2.0200661230623784e-07, 0.25
    h_min = -0.1 * math.sqrt(V)
    # the gaps h_r (1 - w^2)^2 of 36 nodes regular in w, where this was
    # found, in the w coordinate of gap_at
    h_r0, _ = yl.rupture_gap(r, V)
    w = np.array([yl.w_of_gap(h_r0, h_r0 * (1.0 - x * x) ** 2, V, kappa) for x in np.linspace(0.0, 1.0, 36)])
    far = [20, 22, 24, 26, 28]
    with ProcessPoolExecutor(max_workers=2) as pool:  # the two branches are independent solves
        fs = pool.submit(yl.branch, r, V, 0.0, w[far], np.array([]), h_min, kappa)
        fd = pool.submit(yl.branch, r, V, 0.0, w, np.array([]), h_min, kappa)
        (h_r, sparse, _, _), (h_r2, dense, _, _) = fs.result(), fd.result()
    assert h_r == h_r2
    np.testing.assert_allclose(sparse, dense[far], rtol=1e-10)


def test_the_w_map_runs_from_rupture_to_contact_and_inverts():
    """gap_at: w = 0 at rupture (h = h_r), w = 1 at contact; steps of w^2 are
    equal steps of ln(1 + h / (kappa sqrt(V))) (docs/model.md Sec. 9);
    w_of_gap inverts it (to 1e-7, the square root at rupture)."""
    h_r, V, kappa = 0.02, 1e-5, 0.25
    eps_h = kappa * math.sqrt(V)  # the crowding scale eps h_r
    assert yl.gap_at(h_r, 0.0, V, kappa) == pytest.approx(h_r, rel=1e-14)
    assert yl.gap_at(h_r, 1.0, V, kappa) == 0.0
    steps = [math.log1p(yl.gap_at(h_r, math.sqrt(k / 4), V, kappa) / eps_h) for k in range(5)]
    assert np.diff(steps) == pytest.approx([-0.25 * math.log1p(h_r / eps_h)] * 4, rel=1e-12)
    for w in (0.0, 0.2, 0.7, 0.99, 1.0):
        assert yl.w_of_gap(h_r, yl.gap_at(h_r, w, V, kappa), V, kappa) == pytest.approx(w, abs=1e-7)


def test_the_fold_check_refuses_a_search_that_stopped_short():
    """A rupture search's result is taken only if no bridge of its volume
    exists FOLD_CHECK (1e-7) beyond it.  Near rupture a bridge varies as
    sqrt(h_r - h), so a bridge 1e-5 h_r short of the fold (V = 0.01, equal
    spheres) has a force 0.3 % off the fold's, and the check must refuse it
    (at the 1e-4 it had before, it let through searches 9e-5 short); the
    fold itself passes."""
    V = 0.01
    h_r, top = yl.rupture_gap(1.0, V)
    assert yl._is_fold(1.0, V, 0.0, top)
    short = yl.solve(1.0, h_r * (1.0 - 1e-5), V, 0.0)
    assert abs(short.force_neck / top.force_neck - 1.0) > 1e-3
    assert not yl._is_fold(1.0, V, 0.0, short)
