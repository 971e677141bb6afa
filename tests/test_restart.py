"""A run split by write_restart/read_restart equals the uninterrupted run
(issue 3, section 5): bond counts and water totals over the 200 steps after
the split, to 1e-12 (trajectories part by round-off only)."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import INPUTS, run_lmp
from unsatpost.readers import read_table

CASES = {
    # shaken simple-cubic packing: ruptures, films and pending contacts at the split
    "sc_shaken": dict(run=dict(n=10, N=0.3), split=2000),
    # fcc packing with bulk water
    "fcc_bulk": dict(run=dict(n=8, lat="fcc", alat=1.4142135623730951e-3, N=0.6, v0=0.05), split=100),
}


@pytest.mark.parametrize("name", list(CASES))
def test_restart_split(tmp_path, built, name):
    c = CASES[name]
    split, after = c["split"], 200
    full = tmp_path / "full"
    run_lmp(INPUTS / "wet_packing.in", full, 2,
            dict(out=full, nsteps=split + after, every=10, rsave=split, **c["run"]))
    cont = tmp_path / "cont"
    run_lmp(INPUTS / "wet_packing_continue.in", cont, 2,
            dict(out=cont, restart=full / f"wet.{split}", nsteps=after, every=10, N=c["run"]["N"]))
    a = read_table(full / "water.txt")
    b = read_table(cont / "water_continued.txt")
    rows = a["step"] > split
    np.testing.assert_array_equal(b["step"], a["step"][rows])
    for col in ("bridges", "meniscus", "bulk", "pending"):
        np.testing.assert_array_equal(b[col], a[col][rows], err_msg=col)
    for col in ("bridge_water_m3", "particle_water_m3", "total_water_m3"):
        np.testing.assert_allclose(b[col], a[col][rows], rtol=1e-12, atol=0, err_msg=col)
    assert np.max(np.abs(b["drift"])) < 1e-12  # the wetting reference came back from the file
    if name == "sc_shaken":
        assert a["particle_water_m3"][rows][0] > 0  # films existed at the split
    else:
        assert a["bulk"][rows][0] > 1000
