"""A wet packing of 2048 spheres with bulk water (issue 3, section 6).

fcc packing (nearest-neighbour distance 1 mm, radii 0.45-0.5 mm), wetted at
N = 0.6 (Sr about 40 %), shaken.  Bulk/meniscus counts, cluster counts and
water totals identical on 1, 2 and 4 ranks, and per-particle forces equal
to 1e-10 relative, after 'run 0' and after 100 steps.
"""
from __future__ import annotations

import re

import numpy as np
import pytest

from conftest import INPUTS, run_lmp
from unsatpost.readers import read_dump_custom, read_thermo

FCC = dict(n=8, lat="fcc", alat=1.4142135623730951e-3, N=0.6, vauto=1, v0=0.05, nsteps=100, every=100,
           thermo=100, tfmt="%.17g", fdump=100)


def read_forces(path):
    """{step: array (natoms, 7) of id x y z fx fy fz} from the forces dump."""
    return {step: t.data for step, t in read_dump_custom(path)}


def by_position(snaps):
    """Rows of every snapshot ordered by the particles' initial lattice
    position (create_atoms numbers atoms differently on different numbers
    of ranks)."""
    first = snaps[0]
    order = np.lexsort(np.round(first[:, 1:4] / 1e-7).T[::-1])
    ids = first[order, 0]
    out = {}
    for step, a in snaps.items():
        pos = {int(i): r for r, i in enumerate(a[:, 0])}
        out[step] = a[[pos[int(i)] for i in ids]]
    return out


def col(block, k):
    """Thermo column k of fix water (LIGGGHTS cuts long headers to 8 characters)."""
    name = f"water[{k}]"
    return block[name if name in block else name[:8]]


@pytest.fixture(scope="module")
def runs(tmp_path_factory, built):
    res = {}
    for np_ranks in (1, 2, 4):
        work = tmp_path_factory.mktemp(f"fcc{np_ranks}")
        run_lmp(INPUTS / "wet_packing.in", work, np_ranks, dict(out=work, **FCC))
        (block,) = read_thermo(work / "log.liggghts")
        res[np_ranks] = (block, by_position(read_forces(work / "forces.dump")))
    return res


def test_packing_has_both_kinds_of_water(runs):
    block, _ = runs[1]
    assert block["Atoms"][0] == 2048
    assert col(block, 13)[0] > 100 and col(block, 14)[0] > 1000  # meniscus and bulk bonds
    assert col(block, 18)[0] >= 1 and col(block, 19)[0] > 100    # clusters, largest


@pytest.mark.parametrize("k", [1, 2, 3, 4, 13, 14, 15, 16, 17, 18, 19])
def test_counts_and_totals_rank_independent(runs, k):
    ref = runs[1][0]
    assert list(ref["Step"]) == [0, 100]
    for np_ranks in (2, 4):
        np.testing.assert_array_equal(col(runs[np_ranks][0], k), col(ref, k), err_msg=f"{np_ranks} ranks")


@pytest.mark.parametrize("step", [0, 100])
def test_forces_rank_independent(runs, step):
    ref = runs[1][1][step]
    f = ref[:, 4:7]
    scale = np.max(np.abs(f))
    for np_ranks in (2, 4):
        other = runs[np_ranks][1][step]
        np.testing.assert_allclose(other[:, 1:4], ref[:, 1:4], rtol=0, atol=1e-12)  # same particle
        # 1e-10 relative per particle; components much smaller than the
        # particle's force magnitude are compared relative to that magnitude
        mag = np.linalg.norm(f, axis=1, keepdims=True)
        err = np.abs(other[:, 4:7] - f) / np.maximum(mag, 1e-12 * scale)
        assert err.max() < 1e-10, f"{np_ranks} ranks, step {step}: {err.max():.2e}"


@pytest.mark.parametrize("target", [0.01, 0.05, 0.10, 0.40, 0.70, 0.99])
def test_wetting_to_target_sr(tmp_path, built, target):
    """fix unsat/water ... target_sr at the paper's six saturations: N is
    chosen (N <= unsatNeckRatio = 0.9) so that Sr hits the target within 0.5
    percentage points (it converges to 1e-4); Sr = total water / (box volume
    - exact solid volume), the paper's summed Sr, so 99 % is reachable; the
    water counted once (Sr_once) is never more, and the log names both."""
    from unsatpost.readers import read_table

    run_lmp(INPUTS / "wet_packing.in", tmp_path, 2,
            dict(out=tmp_path, n=8, lat="fcc", alat=1.4142135623730951e-3, N=0.9, target=target, v0=0.0,
                 nsteps=1, every=1))
    t = read_table(tmp_path / "water.txt")
    assert abs(t["Sr"][0] - target) < 0.005
    assert abs(t["Sr"][0] - target) < 1e-4
    assert 0 < t["Sr_once"][0] <= t["Sr"][0] * (1 + 1e-12)
    log = (tmp_path / "log.liggghts").read_text()
    m = re.search(r"wetted to Sr ([0-9.]+) \(target ([0-9.]+)\).*Sr_once ([0-9.]+)", log)
    assert m and 0 < float(m.group(3)) <= float(m.group(1))
    # the log tells the setup pass, the row the first step: the union count
    # (64 Halton points per bond) follows the bridges' shapes, measured to
    # move by 6e-5 of itself in that step at Sr 40 %
    assert float(m.group(3)) == pytest.approx(t["Sr_once"][0], rel=1e-3)


# The bond graph (wet ends, candidate bulk triangles) is rebuilt only when a
# bond forms or ruptures somewhere or the neighbour lists are rebuilt; every
# other pass re-tests the cached candidates with that pass's angles and
# positions (docs/performance.md).  At N = 0.45 the fcc packing's triangles
# sit near the overlap threshold (half-filling angles near 30 degrees), so
# shaking turns bulk bonds into meniscus bonds and back (5250 -> 4761 -> 4784
# bulk bonds) while the graph is rebuilt only a few times.  Reference: the
# same run with the neighbour lists built every step, which rebuilds the
# graph at every pass (the full recomputation).  Counts identical at every
# output; positions within 1e-13 m at every dump (measured 1.5e-15: the
# round-off of the pair loop's summation order, which a neighbour build
# changes); forces to 1e-10 relative (the rank-independence tolerance above)
# at step 30 (measured 5.8e-12; stiff contacts amplify the positions'
# round-off to 2.8e-9 by step 300).
NEAR = dict(FCC, N=0.45, v0=0.3, nsteps=300, every=300, thermo=30, fdump=30)
# Shaken harder (v0 1.0), bridges rupture and form between the neighbour
# builds (measured: 24 refreshes of the graph in 300 steps, 10 of them for
# the neighbour builds): the graph is refreshed for the bond events alone,
# with the positions' reference of the last neighbour build, and the
# classification must still be the full recomputation's.
SHAKES = {"near": NEAR, "hard": dict(NEAR, v0=1.0)}


@pytest.fixture(scope="module", params=sorted(SHAKES))
def graph_runs(request, tmp_path_factory, built):
    res = {"shake": request.param}
    for name, np_ranks, nevery in (("cached", 1, 0), ("cached2", 2, 0), ("full", 1, 1)):
        work = tmp_path_factory.mktemp(f"{request.param}_{name}")
        run_lmp(INPUTS / "wet_packing.in", work, np_ranks, dict(out=work, nevery=nevery, **SHAKES[request.param]))
        log = (work / "log.liggghts").read_text()
        (block,) = read_thermo(work / "log.liggghts")
        builds = int(re.findall(r"Neighbor list builds = (\d+)", log)[-1])
        res[name] = (block, by_position(read_forces(work / "forces.dump")), builds)
    return res


def test_cached_graph_rebuilt_rarely(graph_runs):
    full, cached = col(graph_runs["full"][0], 27), col(graph_runs["cached"][0], 27)
    assert full[-1] == 301  # the setup pass and every step
    bulk = col(graph_runs["cached"][0], 14)
    assert bulk.max() - bulk.min() > 300  # classifications changed between rebuilds
    # refreshes: the setup pass, the neighbour builds, and (shaken hard) bond events between them
    setup_and_lists = 1 + graph_runs["cached"][2]
    if graph_runs["shake"] == "near":
        assert cached[-1] <= 10, cached
    else:
        assert setup_and_lists + 5 <= cached[-1] <= 50, (cached[-1], setup_and_lists)


@pytest.mark.parametrize("k", [1, 2, 3, 4, 13, 14, 15, 16, 17, 18, 19])
def test_cached_graph_equals_full_recomputation(graph_runs, k):
    ref = col(graph_runs["full"][0], k)
    for name in ("cached", "cached2"):
        np.testing.assert_array_equal(col(graph_runs[name][0], k), ref, err_msg=name)


def test_cached_graph_forces_equal_full_recomputation(graph_runs):
    box = NEAR["n"] * NEAR["alat"]  # periodic cube; neighbour builds wrap atoms back into it
    for name in ("cached", "cached2"):
        for step in range(0, 301, 30):
            ref, other = graph_runs["full"][1][step], graph_runs[name][1][step]
            dx = other[:, 1:4] - ref[:, 1:4]
            np.testing.assert_allclose(dx - box * np.round(dx / box), 0.0, rtol=0, atol=1e-13)
        ref, other = graph_runs["full"][1][30], graph_runs[name][1][30]
        f = ref[:, 4:7]
        mag = np.maximum(np.linalg.norm(f, axis=1, keepdims=True), 1e-12 * np.max(np.abs(f)))
        err = np.abs(other[:, 4:7] - f) / mag
        assert err.max() < 1e-10, f"{name}: {err.max():.2e}"


# Candidates keep their results by their margins between refreshes of the
# graph (docs/performance.md); shaken hard, the fcc packing at N = 0.45
# also ruptures and forms bridges (refreshes between reneighbourings) while
# its triangles cross the overlap threshold.  The same run with the
# neighbour lists built every step (a refresh at every pass: every
# candidate tested every pass) is the reference.  Counts identical at
# every output, positions within 1e-13 m and forces to 1e-10 at step 30 (as
# for the graph runs above).
# measured: 20 ruptures, 51 formations, 51 refreshes in 300 steps, bulk bonds 4425-5250
EVENT_V0, EVENT_STEPS = 2.0, 300
EVENTS = dict(FCC, N=0.45, v0=EVENT_V0, nsteps=EVENT_STEPS, every=EVENT_STEPS, thermo=30, fdump=30)


@pytest.fixture(scope="module")
def event_runs(tmp_path_factory, built):
    res = {}
    for name, np_ranks, nevery in (("cached2", 2, 0), ("full", 1, 1)):
        work = tmp_path_factory.mktemp("events_" + name)
        run_lmp(INPUTS / "wet_packing.in", work, np_ranks, dict(out=work, nevery=nevery, **EVENTS))
        (block,) = read_thermo(work / "log.liggghts")
        res[name] = (block, by_position(read_forces(work / "forces.dump")))
    return res


def test_refresh_by_bond_events_equals_full_recomputation(event_runs):
    cached, full = event_runs["cached2"][0], event_runs["full"][0]
    assert col(cached, 8)[-1] > 0 and col(cached, 9)[-1] > 0  # ruptures and formations happened
    builds = col(cached, 27)
    assert builds[-1] < EVENT_STEPS / 2 and builds[-1] > 10  # refreshed by events, far from every pass
    for k in (1, 2, 3, 4, 8, 9, 13, 14, 15, 16, 17, 18, 19):
        np.testing.assert_array_equal(col(cached, k), col(full, k), err_msg=f"f_water[{k}]")
    bulk = col(cached, 14)
    assert bulk.max() - bulk.min() > 100  # classifications changed along the way
    box = EVENTS["n"] * EVENTS["alat"]
    for step in range(0, EVENT_STEPS + 1, 30):
        ref, other = event_runs["full"][1][step], event_runs["cached2"][1][step]
        dx = other[:, 1:4] - ref[:, 1:4]
        np.testing.assert_allclose(dx - box * np.round(dx / box), 0.0, rtol=0, atol=1e-13)
