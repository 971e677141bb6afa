"""A run split by write_restart/read_restart continues the uninterrupted run,
also on another number of ranks (the wet bonds travel in the restart file
with their owner atoms, fix unsat/bonds).

What a restart can reproduce exactly is the state at the split: the setup
pass after read_restart has the bonds (count, water, pending) and the films
of the uninterrupted run at that step, bitwise.  After it, the two runs are
not bitwise the same trajectory: LIGGGHTS' velocity Verlet computes a step's
forces with the half-step velocity, the restart file holds the full-step
one, so the velocity-dependent forces (Hertz damping, tangential history)
of the continuation's first step differ (measured: up to 1e-3 N, positions
1.7e-9 m apart after one step, the same before and after the 2026-12-15
force changes).  So the continuation is checked for what must hold on any
trajectory: the total water equals the uninterrupted run's (both conserve it)
to 1e-12, and the bond counts stay within a few events of it (an event may
come one step earlier or later: a pending contact at step 2110 instead of
2111 was seen)."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import INPUTS, run_lmp
from unsatpost.readers import read_table, read_thermo

CASES = {
    # shaken simple-cubic packing: ruptures, films and pending contacts at
    # the split; continued on 1 rank (the file was written on 2)
    "sc_shaken": dict(run=dict(n=10, N=0.3), split=2000, cont_np=1),
    # fcc packing with bulk water, continued on 4 ranks
    "fcc_bulk": dict(run=dict(n=8, lat="fcc", alat=1.4142135623730951e-3, N=0.6, v0=0.05), split=100, cont_np=4),
    # wetted to a target Sr: the trial wetting passes make the bonds in a
    # pass after the first, and bonds re-formed from films since are mixed
    # with them at the split.  A bond marked with the number of the pass
    # that made it (the code before 2b54891) was taken for new at that
    # pass of the continuing process, which counts its passes from 0, and
    # shifted the partner images of every later bond: 1,205 bridges 10
    # steps after the split against the uninterrupted run's 1,191, 32 more
    # after 190 steps (measured)
    "sc_target": dict(run=dict(n=10, N=0.3, target=0.004), split=2000, cont_np=1),
}


@pytest.mark.parametrize("name", list(CASES))
def test_restart_split(tmp_path, built, name):
    c = CASES[name]
    split, after = c["split"], 200
    full = tmp_path / "full"
    run_lmp(INPUTS / "wet_packing.in", full, 2,
            dict(out=full, nsteps=split + after, every=10, rsave=split, **c["run"]))
    cont = tmp_path / "cont"
    run_lmp(INPUTS / "wet_packing_continue.in", cont, c["cont_np"],
            dict(out=cont, restart=full / f"wet.{split}", nsteps=after, every=10, N=c["run"]["N"]))
    a = read_table(full / "water.txt")
    b = read_table(cont / "water_continued.txt")
    # the state at the split, bitwise: the uninterrupted run's row at the
    # split against the continuation's setup pass (its first thermo row)
    at = a["step"] == split
    setup = [t for t in read_thermo(cont / "log.liggghts") if "nb" in t.columns][0]
    assert setup["Step"][0] == split
    for mine, theirs in (("nb", "bridges"), ("np", "pending")):
        assert setup[mine][0] == a[theirs][at][0], mine
    # water: fix print writes 15 significant digits, the log 17
    for mine, theirs in (("vb", "bridge_water_m3"), ("vp", "particle_water_m3")):
        assert setup[mine][0] == pytest.approx(a[theirs][at][0], rel=1e-14, abs=0), mine
    # after it: same water, counts within a few events
    rows = a["step"] > split
    np.testing.assert_array_equal(b["step"], a["step"][rows])
    np.testing.assert_allclose(b["total_water_m3"], a["total_water_m3"][rows], rtol=1e-12, atol=0)
    for col in ("bridges", "meniscus", "bulk", "pending"):
        assert np.max(np.abs(b[col] - a[col][rows])) <= 2, col
    assert np.max(np.abs(b["drift"])) < 1e-12  # the wetting reference came back from the file
    if name in ("sc_shaken", "sc_target"):
        assert a["particle_water_m3"][rows][0] > 0  # films existed at the split
    else:
        assert a["bulk"][rows][0] > 1000
    if name == "sc_target":  # bonds re-formed from films before the split
        assert np.sum(a["formed"][a["step"] <= split]) > 1000
