"""Bulk and meniscus water on a few spheres (issue 3, section 6).

Reference numbers: the kernel through build/unsat-bridge (a separate
program) and plane geometry.  Equal spheres R = 1 mm, gap 2 um, N = 0.62
(the paper's value), theta = 0.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import ROOT, run_lmp
from unsatpost.bridge import bridge
from unsatpost.readers import read_dump_local, read_table

DECK = ROOT / "tests" / "decks" / "few_spheres.in"
R, G = 1.0e-3, 2.0e-6
L = 2 * R + G  # centre distance of touching-but-for-the-gap neighbours
# dump local columns: fix unsat/water's per-bond output (docs/fix_unsat_water.md)
COL = {"id1": 1, "id2": 2, "x1": 3, "y1": 4, "x2": 6, "y2": 7, "volume": 10, "force": 13, "type": 15,
       "cluster": 16, "f_gorge": 19, "f_boundary": 20}


def atoms(path, positions, held, mover):
    lines = [f"create_atoms 1 single {x!r} {y!r} 0 units box" for x, y in positions]
    lines.append("group held id " + " ".join(map(str, held)))
    lines.append("group mover id " + (" ".join(map(str, mover)) if mover else "0"))  # id 0: no atom
    (path / "few_atoms.in").write_text("\n".join(lines) + "\n")


def run(tmp_path, positions, held, mover, np_ranks=0, **var):
    atoms(tmp_path, positions, held, mover)
    run_lmp(DECK, tmp_path, np_ranks, dict(out=tmp_path, **var))
    return read_table(tmp_path / "water.txt"), read_dump_local(tmp_path / "bonds.local")


def col(table, name):
    return table[f"f_water[{COL[name]}]"]


def bond(table, a, b):
    ids = list(zip(col(table, "id1").astype(int), col(table, "id2").astype(int)))
    return ids.index((a, b)) if (a, b) in ids else ids.index((b, a))


TRIANGLE = [(-L / 2, 0.0), (L / 2, 0.0), (0.0, L * math.sqrt(3) / 2)]
KERNEL = bridge(R, R, G, neck_ratio=0.62)  # every bond of the triangle at wetting


def test_triangle_is_bulk(tmp_path, built):
    water, snaps = run(tmp_path, TRIANGLE, [1, 2, 3], [], nsteps=10, dumpevery=10)
    assert list(water["bulk"]) == [3] * len(water) and np.all(water["meniscus"] == 0)
    assert np.all(water["triangles"] == 1) and np.all(water["clusters"] == 1) and np.all(water["largest"] == 3)
    step, b = snaps[-1]
    assert np.all(col(b, "type") == 2) and np.all(col(b, "cluster") == 1)
    # bulk bonds carry the boundary-method force: the mean of the two contact lines
    fb = 0.5 * (KERNEL["force_boundary_1"] + KERNEL["force_boundary_2"])
    np.testing.assert_allclose(col(b, "force"), fb, rtol=1e-12)
    np.testing.assert_allclose(col(b, "f_gorge"), KERNEL["force_gorge"], rtol=1e-12)
    assert water["bulk_water"][0] == pytest.approx(3 * KERNEL["volume"], rel=1e-12)


def test_triangle_opens_to_meniscus(tmp_path, built):
    """Sphere 3 is rotated about sphere 2 (its bridge to 2 keeps its gap) until
    the wetted caps on sphere 2 stop overlapping: at the angle alpha_21 +
    alpha_23 = 2 alpha (kernel).  The triangle then holds meniscus water: all
    three bonds switch to the gorge force; no water is lost.  Rupture at the
    toroidal limit (rupture_lian off): bond 1-3, stretched by the turn, would
    pass Lian's gap, and this test is about the classification alone."""
    period = 0.24  # s per turn; dt = 1e-6 s
    water, snaps = run(tmp_path, TRIANGLE, [1, 2], [3], nsteps=30000, dumpevery=1000, rotate=1, px=L / 2,
                       period=period, lian="off")
    bulk = water["bulk"]
    k = int(np.flatnonzero(bulk == 0)[0])
    assert np.all(bulk[:k] == 3) and np.all(bulk[k:] == 0) and np.all(water["meniscus"][k:] == 3)
    assert np.all(water["bridges"] == 3)  # nothing ruptured: only the classification changed
    # angle at sphere 2 between 2->1 and 2->3 when the switch happened
    omega = 2 * math.pi / period
    angle = lambda step: math.pi / 3 + omega * step * 1e-6
    alpha_sum = 2 * math.radians(KERNEL["filling_angle_1"])
    assert angle(water["step"][k - 1]) <= alpha_sum <= angle(water["step"][k]) + 1e-12
    # bond 1-2 does not move: its force is the boundary one before, the gorge one after
    fb = 0.5 * (KERNEL["force_boundary_1"] + KERNEL["force_boundary_2"])
    before = [b for s, b in snaps if s < water["step"][k - 1]][-1]
    after = [b for s, b in snaps if s > water["step"][k]][0]
    assert col(before, "force")[bond(before, 1, 2)] == pytest.approx(fb, rel=1e-12)
    assert col(after, "force")[bond(after, 1, 2)] == pytest.approx(KERNEL["force_gorge"], rel=1e-12)
    assert np.all(col(after, "type") == 1) and np.all(col(after, "cluster") == 0)
    np.testing.assert_array_equal(water["total_water"], water["total_water"][0])


def test_stretched_bulk_bond_never_pushes(tmp_path, built):
    """Sphere 3 is pulled straight away from the held pair 1-2 (0.1 m/s along
    +y) until its two bridges are stretched to 2.06 mm, near the toroidal
    rupture gap (2.23 mm).  The caps still overlap (filling angles stay
    35-48 deg), so the triangle stays bulk.  The toroidal boundary force of
    bonds 1-3 and 2-3 turns repulsive near Lian's gap (0.67 mm) and grows
    without bound toward the pinch-off; the applied force is the boundary
    force floored at zero (unsat::bulk_water_force): equal to the kernel's
    value while positive, zero after, never repulsive.  Water is conserved.
    Reference: the kernel through build/unsat-bridge at each dumped gap, with
    the wetting volume (N = 0.62 at 2 um); tolerance 1e-6 relative, 1e-12 N
    absolute at the zero crossing, with the neck solved every step
    (resolve_gap 0: the default line keeps 1e-5 of the larger of the boundary
    and gorge forces, which is not 1e-6 of a boundary force crossing zero).
    Rupture at the toroidal limit (rupture_lian off), the regime this guards."""
    water, snaps = run(tmp_path, TRIANGLE, [1, 2], [3], nsteps=22000, dumpevery=2000, vy=0.1, lian="off", rg=0)
    assert np.all(water["bridges"] == 3) and np.all(water["bulk"] == 3)
    np.testing.assert_array_equal(water["total_water"], water["total_water"][0])
    v0 = KERNEL["volume"]
    floored = 0
    for step, b in snaps:
        for other in (1, 2):
            k = bond(b, other, 3)
            gap = math.hypot(col(b, "x1")[k] - col(b, "x2")[k], col(b, "y1")[k] - col(b, "y2")[k]) - 2 * R
            ref = bridge(R, R, gap, volume=v0)
            fb = 0.5 * (ref["force_boundary_1"] + ref["force_boundary_2"])
            assert col(b, "f_boundary")[k] == pytest.approx(fb, rel=1e-6, abs=1e-12)
            assert col(b, "force")[k] == pytest.approx(max(fb, 0.0), rel=1e-6, abs=1e-12)
            assert col(b, "force")[k] >= 0.0 and ref["force_gorge"] > 0.0
            floored += fb < 0.0
    assert floored >= 8  # the last dumps lie beyond the zero crossing (raw force < 0)
    _, last = snaps[-1]
    k = bond(last, 1, 3)
    assert col(last, "f_boundary")[k] < -1e-3  # toroidal boundary force at 2.06 mm: -1.6e-3 N


@pytest.mark.parametrize("shape", ["chain", "square"])
def test_no_triangle_no_bulk(tmp_path, built, shape):
    """Four spheres in a chain or a square (diagonals too far apart to be
    wet): wet bonds whose caps overlap pairwise on the shared spheres (N = 0.9:
    alpha > 45 deg, the square's corner angle is 90), but no wet triangle."""
    if shape == "chain":
        pos = [(k * L, 0.0) for k in range(4)]
    else:
        pos = [(0.0, 0.0), (L, 0.0), (L, L), (0.0, L)]
    water, snaps = run(tmp_path, pos, [1, 2, 3, 4], [], nsteps=10, dumpevery=10, N=0.9)
    k09 = bridge(R, R, G, neck_ratio=0.9)
    assert 2 * k09["filling_angle_1"] > 90.0  # the caps do overlap at the square's corners
    assert np.all(water["bridges"] == (3 if shape == "chain" else 4))
    assert np.all(water["bulk"] == 0) and np.all(water["triangles"] == 0) and np.all(water["clusters"] == 0)
    _, b = snaps[-1]
    assert np.all(col(b, "type") == 1)
    np.testing.assert_allclose(col(b, "force"), k09["force_gorge"], rtol=1e-12)


@pytest.mark.parametrize("zlo,solid_fraction", [(-4e-3, 1.0), (0.0, 0.5)])
def test_saturation_of_a_region(tmp_path, built, zlo, solid_fraction):
    """Sr over a block: the water of the particles whose centres are in it
    (summed: Sr; counted once: Sr_once) over the block's volume less the
    spheres' volume inside it; with the block's floor through the centres
    (z = 0) each sphere counts by half, and with it below them all the
    region holds every drop, so Sr is the total water over the void."""
    water, _ = run(tmp_path, TRIANGLE, [1, 2, 3], [], nsteps=2, dumpevery=2, srreg=1, rz0=zlo)
    v_region = 8e-3 * 8e-3 * (4e-3 - zlo)
    v_void = v_region - 3 * solid_fraction * 4.0 / 3.0 * math.pi * R**3
    assert water["void_volume"][0] == pytest.approx(v_void, rel=1e-12)
    assert water["Sr_once"][0] == pytest.approx(water["water_once"][0] / v_void, rel=1e-12)
    if solid_fraction == 1.0:
        assert water["Sr"][0] == pytest.approx(water["total_water"][0] / v_void, rel=1e-12)
    assert water["Sr"][0] > water["Sr_once"][0]
    # the triangle's bulk water overlaps: counted once it is less than the sum
    assert water["water_once"][0] < water["total_water"][0]
