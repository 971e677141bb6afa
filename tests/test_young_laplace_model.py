"""cohesion capillary/unsat young_laplace on: exact bridges in LIGGGHTS.

Two wet spheres pulled apart (inputs/two_particles.in, yl on) with the
shipped table (inputs/bridge_tables/exact_theta0.table).  Reference
numbers: the kernel's table interpolation through ``unsat-bridge --table``
(a separate program: the force LIGGGHTS applies must be the table's for the
bridge's volume at that gap, 1e-9 relative when it reads the table every
step, resolve_tol 1e-5 on the line between reads), the exact solver
unsatpost.young_laplace (the table's accuracy, 1e-4), and the table's
rupture gap (within one step's travel).
"""
from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest

from conftest import INPUTS, run_lmp
from unsatpost import young_laplace as yl
from unsatpost.locate import executable
from unsatpost.readers import read_table
from unsatpost.swcc import read_series

TABLE = INPUTS / "bridge_tables" / "exact_theta0.table"
R, SPEED, DT, GAMMA = 1.0e-3, 0.02, 1.0e-6, 0.0728


def exact_from_table(h: float, V: float) -> dict:
    out = subprocess.run([str(executable("unsat-bridge")), "--r1", repr(R), "--r2", repr(R), "--gap", repr(float(h)),
                          "--volume", repr(float(V)), "--gamma", repr(GAMMA), "--table", str(TABLE)],
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out)


@pytest.fixture(scope="module")
def runs(tmp_path_factory, built):
    tmp = tmp_path_factory.mktemp("yl")
    out = {}
    # 1, 2: the default (the line between table reads); "read": a table read every step (resolve_gap 0)
    for key, np_ranks, extra in ((1, 1, {}), (2, 2, {}), ("read", 1, dict(rg=0, rt=0))):
        work = tmp / f"run{key}"
        run_lmp(INPUTS / "two_particles.in", work, np_ranks,
                dict(yl=1, table=TABLE, speed=SPEED, nsteps=14000, dt=DT, every=1, out=work, **extra))
        out[key] = (read_table(work / "two_particles.txt"), (work / "log.liggghts").read_text())
    return out


def worst_against_table(t) -> float:
    """Largest relative difference of the applied force from the table's at
    the printed gap, over 40-odd rows and the last three before rupture."""
    V = t["bridge_water_m3"][0]
    rows = np.flatnonzero(t["bridges"] == 1)
    worst = 0.0
    for k in np.unique(np.concatenate([rows[:: max(1, len(rows) // 40)], rows[-3:]])):
        ex = exact_from_table(t["gap_m"][k], V)["young_laplace"]
        assert ex["exists"]
        worst = max(worst, abs(t["force_on_1_N"][k] / ex["force"] - 1.0))
    return worst


def test_force_is_the_tables_and_the_solvers(runs):
    t, log = runs[1]
    assert "rupture exact (Young-Laplace table)" in log
    V = t["bridge_water_m3"][0]
    rows = np.flatnonzero(t["bridges"] == 1)
    # read every step: the table's force (the gap is printed to 15 digits and
    # computed two ways, test_two_particles.py: a few ulp)
    assert worst_against_table(runs["read"][0]) < 1e-9
    # the default follows the line between reads within resolve_tol (1e-5, the
    # kernel test Bond.ExactBridgesFollowTheirLineBetweenTableReads)
    assert worst_against_table(t) < 1e-5
    # against the solver itself, at three gaps: the table's accuracy (tests/post/test_bridge_table.py)
    for k in rows[[0, len(rows) // 2, int(0.9 * len(rows))]]:
        b = yl.solve(1.0, t["gap_m"][k] / R, V / R ** 3, 0.0)
        assert t["force_on_1_N"][k] == pytest.approx(b.force * GAMMA * R, rel=1e-4)
    # the toroidal bridge of the same water pulls 2-6 % less (docs/model.md Sec. 9)
    tor = exact_from_table(t["gap_m"][rows[0]], V)["force_gorge"]
    assert 0.01 < t["force_on_1_N"][rows[0]] / tor - 1 < 0.07


def test_rupture_at_the_tables_gap(runs):
    t, _ = runs[1]
    V = t["bridge_water_m3"][0]
    k = int(np.flatnonzero(t["bridges"] == 0)[0])
    assert np.all(t["bridges"][k:] == 0) and np.all(t["force_on_1_N"][k:] == 0.0)
    h_r = exact_from_table(0.0, V)["young_laplace"]["rupture_gap"]
    assert t["gap_m"][k - 1] <= h_r * (1 + 1e-12) <= t["gap_m"][k] * (1 + 1e-12)
    h_exact, _ = yl.rupture_gap(1.0, V / R ** 3, 0.0)
    assert h_r == pytest.approx(h_exact * R, rel=1e-4)


def test_water_conserved_and_two_ranks_match_one(runs):
    (a, _), (b, _) = runs[1], runs[2]
    V = a["bridge_water_m3"][0]
    assert np.max(np.abs((a["bridge_water_m3"] + a["particle_water_m3"]) / V - 1.0)) < 1e-12
    assert a["particle_water_m3"][-1] == pytest.approx(V, rel=1e-12)
    np.testing.assert_array_equal(a["bridges"], b["bridges"])
    np.testing.assert_allclose(b["force_on_1_N"], a["force_on_1_N"], rtol=1e-13, atol=0)


@pytest.mark.parametrize("variables,needle", [
    (dict(yl=1, table="/nonexistent/x.table"), "/nonexistent/x.table: cannot open the bridge table"),
    (dict(yl=1, theta=10), "does not cover the contact angle 10 deg"),
])
def test_bad_table_or_angle_stops_with_the_file(tmp_path, built, variables, needle):
    v = dict(table=TABLE, nsteps=10, out=tmp_path)
    v.update(variables)
    proc = run_lmp(INPUTS / "two_particles.in", tmp_path, 0, v, check=False)
    assert proc.returncode != 0
    assert "ERROR" in proc.stdout and needle in proc.stdout, proc.stdout[-2000:]


def test_young_laplace_without_the_table_fix_stops(tmp_path, built):
    deck = (INPUTS / "two_particles.in").read_text().replace('"fix ytab all unsat/bridge_table ${table}" ', '')
    (tmp_path / "in.noyl").write_text(deck)
    proc = run_lmp(tmp_path / "in.noyl", tmp_path, 0, dict(yl=1, nsteps=10, out=tmp_path), check=False)
    assert proc.returncode != 0 and "young_laplace on needs 'fix ID all unsat/bridge_table FILE'" in proc.stdout


@pytest.fixture(scope="module")
def series(tmp_path_factory, built):
    """inputs/swcc_series.in (fcc packing of 500 spheres, 0.9-1.0 mm) wetted
    at N 0.1, 0.3, 0.5, 0.7 (meniscus water only, then bulk), with toroidal
    and exact bridges (yl 1 on 1 and 4 ranks)."""
    out = {}
    for key, np_ranks, yl_on in (("toroidal", 1, 0), ("exact", 1, 1), ("exact4", 4, 1)):
        work = tmp_path_factory.mktemp(key)
        run_lmp(INPUTS / "swcc_series.in", work, np_ranks,
                dict(out=work, n=5, yl=yl_on, table=TABLE, Nmax=0.7, Nlist="0.1 0.3 0.5 0.7"))
        out[key] = read_series(work / "log.liggghts")
    return out


def test_series_with_exact_bridges(series):
    """Same water (the toroidal bridge of neck N R2 defines it), same bonds;
    the exact suction is higher than the toroidal one at every N (the
    toroid's suction is 3.8-17.5 % low, docs/model.md Sec. 9), by less than
    a quarter where it is positive (at N 0.7 both are negative: convex
    meridians); the result does not depend on the number of ranks (the
    log's 12 digits)."""
    tor, ex, ex4 = series["toroidal"], series["exact"], series["exact4"]
    np.testing.assert_array_equal(ex["N"], [0.1, 0.3, 0.5, 0.7])
    np.testing.assert_allclose(ex["bridge_water_m3"], tor["bridge_water_m3"], rtol=1e-12)
    np.testing.assert_array_equal(ex["bridges"], tor["bridges"])
    print("suction exact / toroidal [Pa]:", ex["suction_Pa"], tor["suction_Pa"], "bulk bonds:", ex["bulk_bonds"],
          tor["bulk_bonds"])
    assert np.all(ex["suction_Pa"] > tor["suction_Pa"])
    pos = tor["suction_Pa"] > 0.0
    assert pos.sum() == 3 and np.all(ex["suction_Pa"][pos] / tor["suction_Pa"][pos] < 1.25)
    for col in ("Sr", "bridges", "bulk_bonds", "suction_Pa", "bridge_water_m3"):
        np.testing.assert_allclose(ex4[col], ex[col], rtol=1e-11, err_msg=col)
