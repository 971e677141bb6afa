"""The resilient-modulus rig (issue 4): fix membrane/flexible and fix
servo/haversine on small specimens, on 1 and 2 ranks.

References:
- membrane volume: the ideal staggered membrane's enclosed volume in closed
  form (each band between two rings is a prismatoid, V = h/6 (A1 + A2 + 4 Am),
  computed here independently of the fix);
- isotropic test: the confining stress the specimen carries must equal the
  applied pressure P (equilibrium of every membrane ball; the membrane's
  own tension is small);
- servo: a simple cubic stack of frictionless linear springs k_n, each column
  N + 1 springs over H0 = (N + 1) d, stress over d^2 per column, has the axial
  modulus k_n / d exactly; the per-step history gives an independent slope.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT, run_lmp
from unsatpost.mr import read_cycles
from unsatpost.readers import read_dump_custom

DECKS = ROOT / "tests" / "decks"
P_CONF = 27.6e3


def history(path: Path) -> np.ndarray:
    return np.loadtxt(path, comments="#", ndmin=2)


def last_dump(path: Path) -> np.ndarray:
    """The last snapshot of a text dump as an array (columns in file order)."""
    return read_dump_custom(path)[-1][1].data


def staggered_membrane_volume(r: float, z0: float, z1: float, d: float) -> float:
    """Closed form for fix membrane/flexible's ideal net (ring count and
    spacing as documented in docs/rig.md)."""
    nt = max(6, round(2 * math.pi * r / d))
    nz = max(2, round((z1 - z0) / (d * math.sqrt(3) / 2))) + 1
    delta = 2 * math.pi / nt
    h = (z1 - z0) / (nz - 1)
    a_ring = 0.5 * nt * r * r * math.sin(delta)
    a_mid = nt * (r * math.cos(delta / 4)) ** 2 * math.sin(delta / 2)
    return (nz - 1) * h / 6 * (2 * a_ring + 4 * a_mid)


@pytest.fixture(scope="module")
def membrane_runs(tmp_path_factory, built):
    out = {}
    made = tmp_path_factory.mktemp("membrane_specimen")
    run_lmp(DECKS / "membrane_iso.in", made, np_ranks=1, variables={"out": made, "make": 1})
    for np_ranks in (1, 2, 4):
        wd = tmp_path_factory.mktemp(f"membrane_np{np_ranks}")
        proc = run_lmp(DECKS / "membrane_iso.in", wd, np_ranks=np_ranks,
                       variables={"out": wd, "data": made / "settled.data"})
        out[np_ranks] = (wd, proc.stdout)
    out["specimen"] = made / "settled.data"
    return out


def membrane_rows(tag: np.ndarray, mem: np.ndarray) -> np.ndarray:
    """Ring of each membrane ball of the test deck (0.4 mm balls on the
    2.7 mm cylinder): ball k = tag - tag0 - 1 sits in ring k // nt
    (docs/rig.md), tag0 the largest tag of the other atoms."""
    nt = round(2 * math.pi * 2.7e-3 / 0.4e-3)
    return ((tag[mem] - tag[~mem].max() - 1) // nt).astype(int)


def printed(stdout: str, key: str) -> float:
    return float(next(line.split()[1] for line in stdout.splitlines() if line.startswith(key + " ")))


def test_membrane_volume_on_perfect_cylinder(membrane_runs):
    # before any motion the balls sit on the ideal cylinder R + d/2 = 2.7 mm
    # from the bottom platen's surface (z = 0) to the top platen's
    _, stdout = membrane_runs[1]
    ref = staggered_membrane_volume(2.5e-3 + 0.2e-3, 0.0, printed(stdout, "MEMBRANE"), 0.4e-3)
    assert printed(stdout, "V0") == pytest.approx(ref, rel=1e-6)


@pytest.mark.parametrize("np_ranks", [1, 2])
def test_membrane_holds_isotropic_pressure(membrane_runs, np_ranks):
    wd, _ = membrane_runs[np_ranks]
    h = history(wd / "history.txt")
    # columns: step applied carried axial volume eps_v mean_radius net_rel ke
    assert np.all(h[h[:, 0] >= 2000, 1] == P_CONF)  # the pressure ramp is over
    steady = h[h[:, 0] >= 16000]
    assert len(steady) >= 5
    # steady state: kinetic energy negligible against the work P dV done
    work = P_CONF * (h[0, 4] - h[-1, 4])
    assert work > 0 and steady[:, 8].max() < 1e-4 * work
    carried = steady[:, 2]
    assert np.all(np.abs(carried / P_CONF - 1) < 0.02), carried
    assert np.all(np.abs(steady[:, 3] / P_CONF - 1) < 0.02), steady[:, 3]  # axial stress held by the servo
    assert np.all(steady[:, 7] < 1e-12)  # net pressure force on the closed membrane
    # no specimen particle leaves the membrane: every particle's centre is
    # inside the smallest ring radius of the membrane row nearest to it
    a = last_dump(wd / "final.dump")  # id type x y z radius
    tag, typ, x, y, z = a[:, 0], a[:, 1], a[:, 2], a[:, 3], a[:, 4]
    spec, mem = typ == 1, typ == 4
    r = np.hypot(x, y)
    nt = round(2 * math.pi * 2.7e-3 / 0.4e-3)
    row_of = membrane_rows(tag, mem)
    nrow = row_of.max() + 1
    assert mem.sum() == nt * nrow
    # inside: each particle is nearer the axis than the membrane ball nearest to it
    pm = np.c_[x[mem], y[mem], z[mem]]
    ps = np.c_[x[spec], y[spec], z[spec]]
    nearest = ((ps[:, None, :] - pm[None, :, :]) ** 2).sum(axis=2).argmin(axis=1)
    assert np.all(r[spec] < r[mem][nearest])
    assert np.all((z[spec] > 0) & (z[spec] < z[mem].max()))
    assert spec.sum() > 900  # nothing lost


@pytest.mark.parametrize("np_ranks", [2, 4])
def test_membrane_same_on_1_2_and_4_ranks(membrane_runs, np_ranks):
    h1 = history(membrane_runs[1][0] / "history.txt")
    hn = history(membrane_runs[np_ranks][0] / "history.txt")
    # trajectories part by round-off (pair forces summed in another order);
    # the state they reach agrees
    assert hn[-1, 4] == pytest.approx(h1[-1, 4], rel=5e-3)  # enclosed volume
    assert hn[-1, 2] == pytest.approx(h1[-1, 2], rel=5e-3)  # carried stress


@pytest.mark.parametrize("law,np_ranks", [("hertz", 1), ("pfc", 1), ("hertz", 2), ("pfc", 4)])
def test_membrane_contacts_in_the_fix_match_the_pair_style(membrane_runs, tmp_path, law, np_ranks):
    """fix membrane/flexible contacts membrane (the fix computes the
    grain-ball contacts, docs/rig.md Sec. 3) against contacts pair (the
    pair style does), same law, same ranks, 1,000 steps of the isotropic
    deck (the pressure ramp: balls and grains in motion, so the dashpots
    count).  The two sum each atom's forces in another order, so they part
    by round-off only: measured 2026-12-23, every history entry within 2e-12
    relative at step 1,000 (1e-9 asserted: a contact computed differently,
    e.g. a missed pair or another damping, moves them by 1e-5 or more)."""
    rows = {}
    for contacts in ("pair", "membrane"):
        wd = tmp_path / contacts
        run_lmp(DECKS / "membrane_iso.in", wd, np_ranks=np_ranks,
                variables={"out": wd, "data": membrane_runs["specimen"], "law": law, "contacts": contacts,
                           "nsteps": 1000})
        rows[contacts] = history(wd / "history.txt")
    a, b = rows["pair"], rows["membrane"]
    assert a.shape == b.shape and a[-1, 0] == 1000
    assert a[-1, 2] > 0.3 * P_CONF  # the balls carry the ramped pressure through contacts
    for col in (1, 2, 3, 4, 5, 6, 8):  # net_rel (7) is round-off itself
        np.testing.assert_allclose(b[:, col], a[:, col], rtol=1e-9, atol=0)


@pytest.mark.parametrize("edit,needle", [
    (("neigh_modify    exclude type 1 4\n", ""), "needs 'neigh_modify exclude type 1 4'"),
    (("0.5 0 0 0  0 0 0 0  0 0 0 0  0 0 0 0", "0.5 0 0 0.3  0 0 0 0  0 0 0 0  0.3 0 0 0"),
     "coefficientFriction of types 1 4 expects 0"),
    (("1.2 0 0 0  0 0 0 0  0 0 0 0  0 0 0 0", "1.2 0 0 1.2  0 0 0 0  0 0 0 0  1.2 0 0 0"),
     "stiffnessRatio of types 1 4 expects 0"),
])
def test_membrane_contacts_bad_deck(membrane_runs, tmp_path, edit, needle):
    """contacts membrane on a deck the fix cannot serve stops at init with an
    ERROR saying what is expected: the grain-membrane pairs still in the
    pair style's lists (they would be counted twice), a shear force the fix
    would drop (friction, with hooke/pfc a shear stiffness)."""
    text = (DECKS / "membrane_iso.in").read_text()
    assert edit[0] in text
    deck = tmp_path / "in.bad"
    deck.write_text(text.replace(edit[0], edit[1]))
    proc = run_lmp(deck, tmp_path, np_ranks=0, check=False, timeout=120,
                   variables={"out": tmp_path, "data": membrane_runs["specimen"], "contacts": "membrane",
                              "law": "pfc" if "stiffnessRatio" in needle else "hertz", "nsteps": 10})
    errors = [l for l in proc.stdout.splitlines() if l.startswith("ERROR")]
    assert proc.returncode != 0 and errors and needle in errors[0], proc.stdout[-2000:]


@pytest.fixture(scope="module")
def shortened_runs(tmp_path_factory, membrane_runs):
    """The isotropic test's specimen with the servo holding a deviator
    q = P / 2 on top of P: the specimen shortens by about 15 % (mostly the
    loose packing's collapse under the membrane), the membrane between the
    clamped end rings is compressed axially and its rings next to the ends
    are pushed against the platens' faces."""
    made = membrane_runs["specimen"]
    out = {}
    for np_ranks in (1, 2):
        wd = tmp_path_factory.mktemp(f"membrane_q_np{np_ranks}")
        run_lmp(DECKS / "membrane_iso.in", wd, np_ranks=np_ranks,
                variables={"out": wd, "data": made, "q": 0.5 * P_CONF})
        out[np_ranks] = wd
    return out


@pytest.mark.parametrize("np_ranks", [1, 2])
def test_membrane_stays_between_platens(shortened_runs, np_ranks):
    """The platens' faces are walls for the membrane's free balls (fix
    membrane/flexible end_walls, docs/rig.md Sec. 3, end walls).  Without them
    (end_walls no) this same run ends with free balls past both faces: the
    face check below finds 56 above the top limit and 38 below the bottom
    one (measured 2026-12-16; 55 of them lie over the top platen), and on
    the 20,000-grain specimen the membrane folded over the platen and the
    carried stress rose 13 % (docs/rig.md Sec. 8)."""
    wd = shortened_runs[np_ranks]
    h = history(wd / "history.txt")  # step applied carried axial volume eps_v mean_radius net_rel ke on_walls
    steady = h[h[:, 0] >= 18000]  # the servo has settled (20,000 steps; at 16,000 still 2 % above on 2 ranks)
    assert len(steady) >= 5
    assert steady[:, 9].min() > 0  # the walls are in action
    assert np.all(np.abs(steady[:, 3] / (1.5 * P_CONF) - 1) < 0.02)  # axial stress P + q held
    assert np.all(np.abs(steady[:, 2] / P_CONF - 1) < 0.02), steady[:, 2]  # confining stress carried
    a = last_dump(wd / "final.dump")  # id type x y z radius
    tag, typ, z = a[:, 0], a[:, 1], a[:, 4]
    dm = 0.4e-3
    z_bot = z[typ == 2].mean() + 0.5 * dm  # platen faces from the platen balls
    z_top = z[typ == 3].mean() - 0.5 * dm
    mem = typ == 4
    ring = membrane_rows(tag, mem)
    free = (ring > 0) & (ring < ring.max())  # all but the two clamped end rings
    zf = z[mem][free]
    tol = 1e-8  # the dump's 6 significant digits
    assert np.all(zf >= z_bot + 0.5 * dm - tol) and np.all(zf <= z_top - 0.5 * dm + tol)
    assert np.all(np.abs(z[mem][ring == 0] - z_bot) < tol) and np.all(np.abs(z[mem][ring == ring.max()] - z_top) < tol)
    assert z_top < 0.9 * 5.6e-3  # it did shorten (the platen started at 5.6 mm)


@pytest.mark.parametrize("np_ranks", [2])
def test_membrane_shortened_same_on_1_and_2_ranks(shortened_runs, np_ranks):
    # a 15 % shortening of a loose packing: the trajectories part by
    # round-off sooner than in the isotropic run (measured: 0.6 % apart in
    # the carried stress), while each holds P within 2 % (test above)
    h1 = history(shortened_runs[1] / "history.txt")
    hn = history(shortened_runs[np_ranks] / "history.txt")
    assert hn[-1, 4] == pytest.approx(h1[-1, 4], rel=1e-2)  # enclosed volume
    assert hn[-1, 2] == pytest.approx(h1[-1, 2], rel=1e-2)  # carried stress


@pytest.fixture(scope="module")
def servo_runs(tmp_path_factory, built):
    out = {}
    for np_ranks in (1, 2, 4):
        wd = tmp_path_factory.mktemp(f"servo_np{np_ranks}")
        proc = run_lmp(DECKS / "rig_sc.in", wd, np_ranks=np_ranks, variables={"out": wd, "ncyc": 3})
        out[np_ranks] = (wd, proc.stdout)
    return out


def cycles(wd: Path) -> np.ndarray:
    """The cycle file as an array, its columns those of unsatpost.mr.read_cycles
    (picked by name from the file's title): seq cycle time_s q_max_Pa q_min_Pa
    strain_max strain_perm strain_rec Mr_Pa peak_err rms_err inertial_max
    peak_gain perm_total q_target_max_Pa."""
    return read_cycles(wd / "cycles.txt").data


SEQ, CYC, TIME, QMAX, QMIN, EMAX, EPERM, EREC, MR, PEAK_ERR, RMS_ERR = range(11)


@pytest.mark.parametrize("np_ranks", [1, 2])
def test_servo_tracks_haversine(servo_runs, np_ranks):
    wd, _ = servo_runs[np_ranks]
    c = cycles(wd)
    assert len(c) == 3
    later = c[1:]
    assert np.all(np.abs(later[:, PEAK_ERR]) < 0.02)  # peak within 2 % of target
    assert np.all(later[:, RMS_ERR] < 0.05)  # RMS error below 5 % of the cyclic stress
    # independently from the history: peak and RMS error per cycle
    h = history(wd / "history1.txt")  # time cycle q_target q strain
    for k in (2, 3):
        sel = h[:, 1] == k
        q, qt = h[sel, 3], h[sel, 2]
        assert abs(q.max() / qt.max() - 1) < 0.02
        assert math.sqrt(np.mean((q - qt) ** 2)) < 0.05 * 62010
    # the contact stress floor: the platen never loses contact in any cycle
    assert h[h[:, 1] > 0, 3].min() > 0.5 * 6890


@pytest.mark.parametrize("np_ranks", [1, 2])
def test_servo_mr_known_stiffness(servo_runs, np_ranks):
    wd, _ = servo_runs[np_ranks]
    c = cycles(wd)
    kn, d = 1.0e4, 1.0e-3
    assert np.all(np.abs(c[1:, MR] / (kn / d) - 1) < 0.02)  # closed form k_n / d
    # independent slope: least squares of q against strain on each cycle's loading half
    h = history(wd / "history1.txt")
    for k, mr in zip((2, 3), c[1:, MR]):
        sel = h[:, 1] == k
        t, q, e = h[sel, 0], h[sel, 3], h[sel, 4]
        load = t < t[0] + 0.5 * 0.1 * 0.05
        slope = np.polyfit(e[load], q[load], 1)[0]
        assert mr == pytest.approx(slope, rel=0.02)


@pytest.mark.parametrize("np_ranks", [2, 4])
def test_servo_same_on_1_2_and_4_ranks(servo_runs, np_ranks):
    c1, cn = cycles(servo_runs[1][0]), cycles(servo_runs[np_ranks][0])
    np.testing.assert_allclose(cn[:, QMAX:MR + 1], c1[:, QMAX:MR + 1], rtol=1e-6)


def test_servo_restart_split(servo_runs, tmp_path):
    """A run split by write_restart / clear / read_restart in the middle of the
    second cycle's loading pulse (step 11,200 of 25,003: hold 2,500 steps,
    cycles of 7,500 with a 2,500-step pulse; the cycle file is appended to)
    gives the uninterrupted run's cycles and history: the servo's state
    (programme time, integral, peak-control gain, recorder, stiffness
    estimates) travels in the restart file, so the target is the same to the
    last bit.  The response is not bitwise equal, for a reason outside the
    fix: velocity Verlet evaluates the damping forces (gamman) with half-step
    velocities during a run but with the full-step velocities stored in the
    restart file at the first force evaluation after it; that one-step jump
    is 5e-7 of the stress and decays (without damping the split run is
    bitwise equal: test_servo_restart_split_undamped).  Tolerances:
    stresses 1e-6 relative, strains 1e-9 absolute (0.006 peak)."""
    whole = servo_runs[2][0]
    proc = run_lmp(DECKS / "rig_sc.in", tmp_path, np_ranks=2, variables={"out": tmp_path, "ncyc": 3, "split": 11200})
    assert "AREA" in proc.stdout
    c_whole, c_split = cycles(whole), cycles(tmp_path)
    assert c_split.shape == c_whole.shape == (3, 15)
    np.testing.assert_array_equal(c_split[:, :3], c_whole[:, :3])  # seq, cycle, programme time
    np.testing.assert_allclose(c_split[:, 3:5], c_whole[:, 3:5], rtol=1e-6)  # q max, q min
    np.testing.assert_allclose(c_split[:, 5:8], c_whole[:, 5:8], rtol=0, atol=1e-9)  # strains
    np.testing.assert_allclose(c_split[:, 8], c_whole[:, 8], rtol=1e-6)  # Mr
    np.testing.assert_allclose(c_split[:, 9:11], c_whole[:, 9:11], rtol=0, atol=1e-6)  # peak, RMS error
    np.testing.assert_array_equal(c_split[:, 12], c_whole[:, 12])  # peak-control gain
    # history (every 10 steps): time cycle q_target q strain; part 1 is the
    # uninterrupted run's first 1,120 lines bit for bit, part 2 the rest
    h_whole = history(whole / "history1.txt")
    h1, h2 = history(tmp_path / "history1.txt"), history(tmp_path / "history2.txt")
    assert len(h1) == 1120 and len(h1) + len(h2) == len(h_whole)
    np.testing.assert_array_equal(h1, h_whole[:1120])
    rest = h_whole[1120:]
    np.testing.assert_array_equal(h2[:, 1:3], rest[:, 1:3])  # cycle and target: exact
    assert np.abs(h2[:, 3] - rest[:, 3]).max() < 1e-6 * 62010
    assert np.abs(h2[:, 4] - rest[:, 4]).max() < 1e-9


def test_servo_restart_split_undamped(tmp_path):
    """Without velocity-dependent forces (gamman = 0) a run split by a
    restart file is bitwise the uninterrupted one: cycles and history."""
    runs = {}
    for name, split in (("whole", 0), ("split", 11200)):
        wd = tmp_path / name
        wd.mkdir()
        run_lmp(DECKS / "rig_sc.in", wd, np_ranks=2, variables={"out": wd, "ncyc": 3, "gn": 0, "split": split})
        runs[name] = wd
    np.testing.assert_array_equal(cycles(runs["split"]), cycles(runs["whole"]))
    h_split = np.vstack([history(runs["split"] / "history1.txt"), history(runs["split"] / "history2.txt")])
    h_whole = history(runs["whole"] / "history1.txt")
    np.testing.assert_array_equal(h_split[:, 1:], h_whole[:, 1:])  # (LIGGGHTS' time restarts at 0)
