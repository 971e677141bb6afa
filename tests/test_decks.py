"""The specimen-preparation and Mr decks end to end on a tiny specimen
(issue 4, sections 1 and 4): a scaled-grading specimen in an 8 mm mould
(about 600 particles, 3 vibration cycles, 1 rank because LIGGGHTS'
insertion depends on the decomposition; the tiny main job's specimen case,
prepared once for the session in tests/conftest.py), then a dry Mr test on
2 ranks (sequence 6, three cycles, then sequence 8 to the permanent-strain
stop) and the wet path on the main job's two Mr cases.

References: the grading's expected particle count (unsatpost.grading,
independent of LIGGGHTS), the void-ratio definition e = pi R^2 H / V_s - 1,
and the Mr of each cycle recomputed from the per-step history.
"""
from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

from conftest import INPUTS, read_specimen_atoms, run_lmp
from unsatpost.grading import read_grading
from unsatpost.mr import cycle_loops, read_cycles, read_history
from unsatpost.readers import read_dump_custom, read_titled

D, H, RHO = 8e-3, 8e-3, 2690.0


def test_specimen_preparation(tiny_specimen):
    s = json.loads((tiny_specimen / "specimen.json").read_text())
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
    c = compaction(tiny_specimen)
    assert list(c["cycle"]) == [0, 1, 2, 3] and np.all((c["void_ratio"] > 0.3) & (c["void_ratio"] < s["e_max"] + 0.05))
    assert (tiny_specimen / "specimen.data").is_file() and (tiny_specimen / "specimen.restart").is_file()


def test_specimen_layers_continue(tiny_specimen, tmp_path):
    """An interrupted layered generation continues (from_layers) from the
    restart file written after every settled layer: here the tiny
    specimen's last one, continued towards a 10 % taller specimen, so the
    continued run settles what the file holds and then inserts more layers
    above it until the solids for the new height are in (same rule as the
    first run: within 2 % of the target mass, test_specimen_preparation).
    The 10 % more solids are less than one layer holds (a layer's share is
    about 15 % of the target here), so exactly one layer is added."""
    first = json.loads((tiny_specimen / "specimen.json").read_text())
    h2 = 1.1 * H
    proc = run_lmp(INPUTS / "prepare_specimen.in", tmp_path, np_ranks=2, timeout=900,
                   variables={"grading": INPUTS / "grading" / "scaled.in", "D": D, "H": h2, "vib_max": 1,
                              "from_layers": 1, "layers_file": tiny_specimen / "layers.restart", "out": tmp_path})
    assert f"continuing the layers from {tiny_specimen / 'layers.restart'}: {first['particles']} particles" in proc.stdout
    # layer 1: what the file held, re-settled; layer 2: the one new layer, which held the rest
    assert re.search(r"^layer 2: \d+ particles", proc.stdout, re.M) and not re.search(r"^layer 3: ", proc.stdout, re.M)
    s = json.loads((tmp_path / "specimen.json").read_text())
    target_vs = math.pi * (D / 2) ** 2 * h2 / (1 + 0.36)
    assert s["solid_volume_m3"] == pytest.approx(target_vs, rel=0.02)
    assert s["particles"] > first["particles"]
    assert (tmp_path / "layers.restart").is_file()


MAX_STRAIN = 0.008  # a T307-style stop inside this short run (the standard's is 0.05)


def test_specimen_to_a_target_void_ratio(tiny_specimen, tmp_path):
    """From the same loose packing (from_loose: no new layers), vibration
    stops at the first settled reading at or below a target void ratio
    between e_max and the 3-cycle e, and the final specimen (re-seated by
    the servo at 13.8 kPa) is at the target or below it by less than one
    vibration cycle's compaction (0.05 here).  The target (e = 0.58) is
    given as the relative density that means it with e_max = 0.65, e_min =
    0.50 (Dr = (0.65 - 0.58) / 0.15): the deck turns a dr_target into
    e_target = e_max - Dr (e_max - e_min) before the vibration loop, which
    then runs as for an e_target given directly (a run with e_target 0.58
    was the same trajectory; one run tests both)."""
    first = json.loads((tiny_specimen / "specimen.json").read_text())
    target = 0.58
    assert first["e_max"] > target > first["e"]  # the target is between the loose state and 3 cycles
    goal = {"dr_target": (0.65 - target) / 0.15, "emax": 0.65, "emin": 0.50}
    run_lmp(INPUTS / "prepare_specimen.in", tmp_path, np_ranks=1, timeout=900,
            variables={"grading": INPUTS / "grading" / "scaled.in", "D": D, "H": H, "vib_max": 10, "from_loose": 1,
                       "loose_file": tiny_specimen / "loose.restart", "out": tmp_path, **goal})
    s = json.loads((tmp_path / "specimen.json").read_text())
    assert s["e_target"] == pytest.approx(target, rel=1e-12)
    assert s["stopped_by"] == 1 and s["e_max"] == pytest.approx(first["e_max"], rel=1e-9)
    assert target - 0.05 < s["e"] <= target
    c = compaction(tmp_path)
    e = c["void_ratio"]
    assert e[-1] <= target and np.all(e[:-1] > target) and c["cycle"][-1] == s["vibration_cycles"]


def test_specimen_target_read_during_the_cycle(tiny_specimen, tmp_path):
    """``e_step`` > 0 reads e every e_step periods during a vibration cycle
    and its rests, and the first reading at or below the target ends the
    vibration at once (friction back to mu).  From the same loose packing
    with the friction off during the vibration (``mu_vib 0``, the lever of
    the dense 20,000-grain specimen, docs/rig.md Sec. 8), target 0.52,
    e_step 0.1: the reading falls below the target within the first cycle,
    at a chunk boundary (a multiple of ceil(0.1 nper) steps), and the
    re-seated specimen springs back to just below it.  Measured
    (2026-12-16, twice, identical): hit at 0.5101 after 6,640 of the
    cycle's 8,296 steps (8 chunks of 830), final 0.5172; the same run
    without e_step read 0.536 after the first cycle's rest and 0.504 after
    the second (final 0.512).  Bounds: the target from above (the deck
    vibrates on if the settled e is above it) and 0.01 below it (the
    measured final e is 0.003 below)."""
    target = 0.52
    proc = run_lmp(INPUTS / "prepare_specimen.in", tmp_path, np_ranks=1, timeout=900,
                   variables={"grading": INPUTS / "grading" / "scaled.in", "D": D, "H": H, "vib_max": 4, "from_loose": 1,
                              "loose_file": tiny_specimen / "loose.restart", "mu_vib": 0, "e_target": target,
                              "e_step": 0.1, "out": tmp_path})
    m = re.search(r"^e (\S+) <= target (\S+) in vibration cycle 1 after (\d+) of its (\d+) steps: vibration stopped",
                  proc.stdout, re.M)
    assert m, proc.stdout[-3000:]
    hit, done, nper = float(m.group(1)), int(m.group(3)), int(m.group(4))
    assert hit <= target and 0 < done < nper and done % math.ceil(0.1 * nper) == 0
    s = json.loads((tmp_path / "specimen.json").read_text())
    assert s["stopped_by"] == 1 and s["vibration_cycles"] == 1
    assert target - 0.01 < s["e"] <= target
    c = compaction(tmp_path)
    assert c["cycle"][-1] == 1 and c["void_ratio"][-1] == pytest.approx(hit, rel=1e-9)


def test_specimen_bad_e_step(tmp_path, built):
    """A negative e_step stops the deck at once, naming the variable."""
    proc = run_lmp(INPUTS / "prepare_specimen.in", tmp_path, np_ranks=0, variables={"e_step": -1, "out": tmp_path},
                   check=False, timeout=60)
    assert proc.returncode != 0 and "ERROR: e_step must be >= 0" in proc.stdout


@pytest.fixture(scope="module")
def mr_run(tiny_specimen, tmp_path_factory):
    """Sequence 6 (13.8 kPa deviator, nearly elastic here) three cycles, then
    sequence 8 (41.4 kPa: this loose specimen yields, about 0.3-0.6 % permanent
    strain per cycle) until the permanent-strain stop ends the test.

    The rest after each pulse is 0.4 s instead of T307's 0.9 s (before the
    time scale; the main job's runs keep 0.9): half the steps.  Measured on
    this specimen (2026-12-16): sequence 6's Mr 3.51 / 3.45 / 3.50 MPa
    against 3.53 / 3.46 / 3.50 with the 0.9 s rest, peak errors of cycles 2
    and 3 +0.01 / -0.48 % against +0.10 / -0.39 %; the stop in sequence 8's
    first cycle in both."""
    wd = tmp_path_factory.mktemp("mr")
    proc = run_lmp(INPUTS / "mr_test.in", wd, np_ranks=2, timeout=900,
                   variables={"specimen": tiny_specimen / "specimen.data", "D": D, "Sr": 0, "seqs": "6 8", "cycles": 3,
                              "cond": 0, "ts": 0.1, "t_rest": 0.4, "hist": 20, "max_strain": MAX_STRAIN, "out": wd})
    return wd, proc.stdout


def compaction(wd):
    """prepare_specimen.in's compaction.txt, by its title's names."""
    return read_titled(wd / "compaction.txt", ["cycle", "void_ratio"])


def sequence(c, seq):
    """The rows of cycle table ``c`` of sequence ``seq``, as a dict of columns."""
    sel = c["seq"] == seq
    return {n: c[n][sel] for n in c.columns}


def test_mr_deck(mr_run):
    wd, stdout = mr_run
    assert (wd / "final.dump").is_file()
    s6 = sequence(read_cycles(wd / "cycles.txt"), 6)
    assert list(s6["cycle"]) == [1, 2, 3]
    loops = {(s, c): (eps, q) for s, c, eps, q in cycle_loops(read_history(wd / "history.txt"))}
    for cyc, mr in zip(s6["cycle"], s6["Mr_Pa"]):
        eps, q = loops[(6, cyc)]
        mr_hist = (q.max() - q.min()) / (eps.max() - eps[-1])
        assert mr == pytest.approx(mr_hist, rel=0.03)  # Mr of the fix = the history's (sampled every 20 steps)
    h = read_history(wd / "history.txt")
    assert h["q_Pa"][h["cycle"] > 0].min() > 0  # the platen never loses contact
    # no grain got through the membrane, even in the yielding cycles (the
    # link stop): each specimen centre is nearer the axis than the nearest ball
    a = read_dump_custom(wd / "final.dump")[-1][1]
    spec, mem = a["type"] == 1, a["type"] == 4
    p = np.c_[a["x"], a["y"], a["z"]]
    nearest = ((p[spec][:, None, :] - p[mem][None, :, :]) ** 2).sum(axis=2).argmin(axis=1)
    r = np.hypot(a["x"], a["y"])
    assert np.all(r[spec] < r[mem][nearest])
    # rest phases: the membrane holds the confining stress (27.6 kPa) within
    # 5 % (membrane tension T/R and D/d = 11 here)
    in6 = h["seq"] == 6
    rest = in6 & (h["cycle"] > 0) & (h["q_target_Pa"] == h["q_target_Pa"][in6].min())
    assert np.all(np.abs(h["carried_confining_Pa"][rest] / 27.6e3 - 1) < 0.05)


def test_servo_tracking_on_a_specimen(mr_run):
    """Issue 4's tracking criteria on a granular specimen (sequence 6): in
    every cycle after the first the peak is within 2 % of the target and the
    RMS error below 5 % of the cyclic amplitude (both measured by the fix
    against the T307 target, 12.42 kPa cyclic on 1.38 kPa contact); the run
    is quasi-static (inertial number below 1e-3)."""
    wd, _ = mr_run
    s6 = sequence(read_cycles(wd / "cycles.txt"), 6)
    assert np.all(np.abs(s6["peak_err"][1:]) < 0.02), s6["peak_err"]
    assert np.all(s6["rms_err"][1:] < 0.05), s6["rms_err"]
    assert np.all(s6["inertial_max"] < 1e-3)
    # the peak really is the T307 maximum axial stress (13.8 kPa), from the history
    for s, cyc, _, q in cycle_loops(read_history(wd / "history.txt")):
        if s == 6 and cyc > 1:
            assert q.max() == pytest.approx(13.8e3, rel=0.02)


def test_t307_permanent_strain_stop(mr_run):
    """The test ends after the first cycle whose total permanent strain
    (since the first cycle) passes max_strain, with MR_TEST_TERMINATED; the
    total is the cycle's permanent strain minus the strain when the first
    cycle began, recomputed here from the history."""
    wd, stdout = mr_run
    assert "MR_TEST_TERMINATED" in stdout and "MR_TEST_DONE" not in stdout
    assert "# terminated" in (wd / "cycles.txt").read_text()
    c = read_cycles(wd / "cycles.txt")
    over = np.nonzero(c["perm_total"] > MAX_STRAIN)[0]
    assert len(over) == 1 and over[0] == len(c) - 1  # the stop comes right after the first one over
    assert len(c) < 6  # sequence 8 did not run its three cycles
    h = read_history(wd / "history.txt")
    eps0 = h["strain"][h["cycle"] > 0][0]  # strain at the first sample of the first cycle (every 20 steps)
    assert c["perm_total"][-1] == pytest.approx(c["strain_perm"][-1] - eps0, abs=2e-5)


def sphere_in_cylinder(r, rho, zc, R, z0, z1, n=400):
    """Volume of a sphere (radius r, centre at distance rho from the axis,
    height zc) inside the cylinder of radius R between z0 and z1: slices
    through the sphere are discs whose part inside the circle of radius R
    is the disc-circle lens (closed form), integrated over z by
    Gauss-Legendre with n nodes.  Independent of the C++ region code."""
    lo, hi = max(zc - r, z0), min(zc + r, z1)
    if hi <= lo:
        return 0.0
    if rho + r <= R and lo == zc - r and hi == zc + r:
        return 4.0 / 3.0 * math.pi * r ** 3
    t, w = np.polynomial.legendre.leggauss(n)
    zz = 0.5 * (hi - lo) * t + 0.5 * (hi + lo)
    a = np.sqrt(np.maximum(r * r - (zz - zc) ** 2, 0.0))
    area = np.pi * a * a
    cut = rho + a > R
    if np.any(cut):
        ac = np.maximum(a[cut], 1e-300)
        c1 = np.clip((rho ** 2 + ac ** 2 - R ** 2) / (2 * rho * ac), -1, 1)
        c2 = np.clip((rho ** 2 + R ** 2 - ac ** 2) / (2 * rho * R), -1, 1)
        k = (-rho + ac + R) * (rho + ac - R) * (rho - ac + R) * (rho + ac + R)
        lens = ac ** 2 * np.arccos(c1) + R ** 2 * np.arccos(c2) - 0.5 * np.sqrt(np.maximum(k, 0.0))
        area[cut] = np.where(rho >= R + ac, 0.0, lens)
    return float(0.5 * (hi - lo) * np.sum(w * area))


def test_sphere_in_cylinder_reference():
    """The reference itself: a whole sphere, a hemisphere (cut by a plane
    through its centre), and half a sphere centred on the cylinder surface
    of a large cylinder (a plane cut in the limit)."""
    v = 4.0 / 3.0 * math.pi
    assert sphere_in_cylinder(1.0, 0.0, 0.0, 5.0, -2, 2) == pytest.approx(v, rel=1e-12)
    assert sphere_in_cylinder(1.0, 0.0, 0.0, 5.0, 0, 2) == pytest.approx(v / 2, rel=1e-9)
    assert sphere_in_cylinder(1.0, 1e4, 0.0, 1e4, -2, 2, n=2000) == pytest.approx(v / 2, rel=1e-4)


def test_swcc_series_on_a_specimen(tiny_specimen, tmp_path):
    """The wetting series on a prepared specimen (issue 3, Sec. 4): grains
    wet, platens dry, Sr over the cylinder between the platens.  The void
    volume is checked against an independent count (cylinder minus the
    grains inside it, grains cut by the platen planes and by the cylinder --
    they press up to 16 um into the mould wall -- by their share, integrated
    in sphere_in_cylinder); Sr rises
    with N, bulk water appears once triangles close, water counted once is
    never more than the bridges hold and Sr_once stays below 100 %; Sr
    (summed) reaches 100 % before N = 0.98 (the paper's Sr 99 % is reachable)."""
    from unsatpost.swcc import read_series
    run_lmp(INPUTS / "swcc_series.in", tmp_path, np_ranks=2,
            variables={"fromspecimen": 1, "specimen": tiny_specimen / "specimen.data", "D": D, "overlap": 64,
                       "out": tmp_path})
    s = read_series(tmp_path / "log.liggghts")
    a = read_specimen_atoms(tiny_specimen / "specimen.data")
    typ, dia, z = a[:, 0], a[:, 1], a[:, 4]
    dp = dia[typ == 3].max()
    z0 = z[typ == 2].mean() + 0.5 * dp
    z1 = z[typ == 3].mean() - 0.5 * dp
    g = typ == 1
    solids = sum(sphere_in_cylinder(0.5 * d, math.hypot(x, y), zc, 0.5 * D, z0, z1)
                 for d, x, y, zc in zip(dia[g], a[g, 2], a[g, 3], z[g]))
    void = math.pi * (0.5 * D) ** 2 * (z1 - z0) - solids
    assert np.all(s["void_volume_m3"] == pytest.approx(void, rel=1e-6))
    sr, once = s["Sr"], s["Sr_once"]
    assert len(sr) >= 12 and np.all(np.diff(sr) > 0) and sr[0] < 0.02 and sr[-1] > 1.0
    assert np.all(np.diff(once) > 0) and once[-1] < 1.0 and np.all(once <= sr * (1 + 1e-12))
    assert np.all(s["water_once_m3"] <= s["bridge_water_m3"] * (1 + 1e-12))
    # the region holds the grains' halves of their bridges (a grain cut by the
    # cylinder or a platen plane keeps its half): Sr is not the total water
    # over the void, but counted once where nothing overlaps (small N)
    alone = s["bulk_bonds"] == 0
    np.testing.assert_allclose(once[alone], sr[alone], rtol=1e-10)
    bulk = s["bulk_water_m3"] > 0
    assert np.all(bulk == (s["triangles"] > 0)) and bulk[-1] and not bulk[0]
    assert np.all(np.diff(s.bulk_fraction[bulk]) >= -1e-12)  # bulk water takes over as N grows


@pytest.mark.parametrize("case, sr", [("mr_Sr05", 0.05), ("mr_Sr40", 0.40)])
def test_wet_mr_deck(main_job_run, case, sr):
    """The Mr deck's wet path (issue 4, Sec. 4) on the tiny specimen: the
    main job's two Mr cases (tests/conftest.py: this module's specimen,
    sequences 6 and 8, one cycle each, ts 0.005: t_load 0.5 ms, not
    quasi-static -- this test is about water).  The specimen is wetted to
    the target Sr within 0.5 percentage points (over the cylinder between
    the platens), then loaded with the membrane on; the total water
    (bridges + particle films, f_water[4]) does not change through the
    loading -- relative drift below 1e-12 at every history line, whatever
    bridges rupture or form -- and at Sr 5 % the suction is that of wet
    bridges (positive; at 40 % it is negative, the toroidal bridges' convex
    menisci, docs/model.md Sec. 5, so its sign is not asserted there)."""
    wd = main_job_run[0] / case
    stdout = (wd / "screen.txt").read_text()
    assert "MR_TEST_DONE" in stdout
    m = re.search(r"wetted to Sr ([0-9.eE+-]+) \(target ([0-9.eE+-]+)\)", stdout)
    assert m and abs(float(m.group(1)) - sr) < 0.005
    h = read_history(wd / "history.txt")
    water, drift = h["total_water_m3"], h["water_drift"]
    assert water[0] > 0 and np.all(np.abs(water / water[0] - 1) < 1e-12) and np.all(np.abs(drift) < 1e-12)
    if sr < 0.1:
        assert np.all(h["suction_Pa"] > 0)
    c = read_cycles(wd / "cycles.txt")
    assert list(c["seq"]) == [6, 8] and np.all(c["Mr_Pa"] > 0)


def test_swcc_series_voxel_sr(tiny_specimen, tmp_path):
    """Sr on voxels (fix unsat/water sr_voxel, issue 3 Sec. 3: Sr may never
    exceed 100 %): on the prepared specimen up to N = 0.98, with voxels of
    0.1 d_min.  References: the voxel void volume against the exact void
    volume of the same region (f_ID[20], exact sphere-cylinder integrals;
    midpoint-rule voxels, 1 %), Sr = wet / void voxels <= 1 at every N,
    the union count's water where both are exact, and the integer voxel counts
    identical on 1 and 2 ranks (every voxel owned by one rank)."""
    from unsatpost.swcc import read_series
    runs = {}
    for nr in (1, 2):
        wd = tmp_path / f"np{nr}"
        wd.mkdir()
        run_lmp(INPUTS / "swcc_series.in", wd, np_ranks=nr,
                variables={"fromspecimen": 1, "specimen": tiny_specimen / "specimen.data", "D": D, "overlap": 64,
                           "voxel": 0.1, "Nlist": "0.1 0.6 0.9 0.98", "out": wd})
        runs[nr] = read_series(wd / "log.liggghts")
    s = runs[2]
    sr = s["Sr_once"]
    assert np.all(sr <= 1.0) and np.all(np.diff(sr) > 0) and sr[-1] > 0.5
    np.testing.assert_allclose(s["voxel_void_m3"], s["void_volume_m3"], rtol=0.01)
    np.testing.assert_allclose(sr, s["voxel_water_m3"] / s["voxel_void_m3"], rtol=1e-10)
    # against the union count (independent: Halton points per bond): equal
    # where the bridges are resolved by the voxels and barely overlap (N 0.6:
    # 1 %; at N 0.1 the bridges are a few voxels wide), and below it where the
    # union count misses overlaps without a common particle (N 0.9, 0.98)
    vw, once = s["voxel_water_m3"], s["water_once_m3"]
    assert vw[1] == pytest.approx(once[1], rel=0.01)
    assert np.all(vw[2:] < once[2:])
    for col in ("Sr_once", "voxel_water_m3", "voxel_void_m3"):
        np.testing.assert_array_equal(runs[1][col], runs[2][col])
