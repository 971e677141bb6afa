"""A wet bond row longer than one chunk of the rows' communication.

Each particle's row of wet bonds (the bonds it owns: partner, half-filling
angles, neck, volume) goes to its ghost copies in chunks of
``FixUnsatBonds::kRowChunk`` (16) entries per forward communication, so that
the communication buffers are sized by the chunk and not by
``unsatMaxBondsPerParticle``.  tests/decks/crowded_sphere.in puts 18
pairs of small spheres (1 mm) around one large sphere (4 mm, tag 1, the
owner of all 36 of its bonds, a row of 3 chunks) near the subdomain corner
of 2 and 4 ranks.  The bond within a pair, owned by the pair's smaller tag,
often on another rank than the large sphere, is bulk water only if the
large sphere's half-filling angles, read from its ghost row there, overlap
the pair's (the triangle of the pair and the large sphere is its only
one), so a chunk lost or misplaced turns it into meniscus water with
another force.  References: the 1-rank run, which sends no rows (counts
exactly, forces to 1e-10 of the largest, the rank-independence tolerance
of tests/test_packing.py), and the geometry itself (at N 0.8 the water of
each pair and the large sphere overlaps at all three corners)."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import ROOT, run_lmp
from unsatpost.readers import read_dump_custom, read_thermo

DECK = ROOT / "tests" / "decks" / "crowded_sphere.in"
RB, RS = 2.0e-3, 0.5e-3     # radii of the large and the small spheres [m]
GAP = 1.0e-5                # gap of every bond at the start [m] (below the formation gap 5e-5)
CENTRE = np.array([1e-4, 1.2e-4, 1.4e-4])  # off the 2- and 4-rank subdomain planes


def pairs(n: int = 18) -> np.ndarray:
    """Centres of n pairs of small spheres on the shell around the large
    one: the two of a pair GAP apart and each GAP off the large one.  With
    18 the pairs stay 0.25 mm apart, beyond the formation gap."""
    shell = RB + RS + GAP
    a = np.arcsin((2 * RS + GAP) / (2 * shell))  # half the angle between a pair's centres
    out = []
    golden = np.pi * (3 - np.sqrt(5))
    for k in range(n):
        z = 1 - 2 * (k + 0.5) / n
        r = np.sqrt(1 - z * z)
        nrm = np.array([r * np.cos(golden * k), r * np.sin(golden * k), z])
        u = np.cross(nrm, [0.0, 0.0, 1.0] if abs(nrm[2]) < 0.9 else [1.0, 0.0, 0.0])
        u /= np.linalg.norm(u)
        for sgn in (1.0, -1.0):
            out.append(CENTRE + shell * (np.cos(a) * nrm + sgn * np.sin(a) * u))
    return np.array(out)


def write_atoms(path) -> int:
    small = pairs()
    lines = [f"create_atoms 1 single {CENTRE[0]:.17g} {CENTRE[1]:.17g} {CENTRE[2]:.17g} units box"]
    lines += [f"create_atoms 1 single {p[0]:.17g} {p[1]:.17g} {p[2]:.17g} units box" for p in small]
    lines += ["set atom 1 diameter 4.0e-3 density 2650",
              f"set atom 2*{len(small) + 1} diameter 1.0e-3 density 2650"]
    path.write_text("\n".join(lines) + "\n")
    return len(small)


@pytest.fixture(scope="module")
def runs(tmp_path_factory, built):
    out = {}
    for np_ranks in (1, 2, 4):
        work = tmp_path_factory.mktemp(f"crowd{np_ranks}")
        write_atoms(work / "crowd_atoms.in")
        run_lmp(DECK, work, np_ranks, dict(out=work, nsteps=200, every=100))
        (block,) = read_thermo(work / "log.liggghts")
        step, last = read_dump_custom(work / "forces.dump")[-1]
        assert step == 200
        f = np.column_stack([last[c] for c in ("id", "x", "y", "z", "fx", "fy", "fz")])
        out[np_ranks] = (block, f[np.argsort(f[:, 0])])
    return out


def test_every_pair_and_the_large_sphere_hold_bulk_water(runs):
    block, _ = runs[1]
    n = len(pairs()) // 2
    # per pair: two bonds to the large sphere and one between the two, all
    # wet; at N 0.8 their water overlaps at the three corners of the
    # triangle, the pair's only one: all bulk water
    assert list(block["water[1]"]) == [3 * n] * 3
    assert list(block["water[14"]) == [3 * n] * 3   # bulk bonds (LIGGGHTS cuts the header)
    assert list(block["water[13"]) == [0] * 3       # meniscus bonds
    assert list(block["water[17"]) == [n] * 3       # bulk triangles


@pytest.mark.parametrize("np_ranks", [2, 4])
def test_same_as_one_rank(runs, np_ranks):
    ref, fref = runs[1]
    other, f = runs[np_ranks]
    for col in ("water[1]", "water[13", "water[14", "water[17", "water[4]"):
        np.testing.assert_array_equal(other[col], ref[col], err_msg=f"{col} on {np_ranks} ranks")
    scale = np.max(np.abs(fref[:, 4:7]))
    assert scale > 0
    np.testing.assert_allclose(f[:, 4:7], fref[:, 4:7], rtol=0, atol=1e-10 * scale)
