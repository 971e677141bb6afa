"""Mr analyses and the capillary stress tensor on synthetic inputs with
exact answers (issue 5, Sec. 4)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from unsatpost.capillary import bonds_to_tensor, capillary_pressure, capillary_stress_tensor
from unsatpost.mr import (CYCLE_COLUMNS, mepdg_fit, mepdg_mr, normalised_mr, read_cycles, reported_mr, table2,
                          terminated)
from unsatpost.readers import MalformedFileError


def write_cycles(path, rows, terminated_line=False):
    with open(path, "w") as f:
        f.write("# fix servo/haversine servo: ...\n# " + " ".join(CYCLE_COLUMNS) + "\n")
        for r in rows:
            f.write(" ".join(str(v) for v in r) + "\n")
        if terminated_line:
            f.write("# terminated: total permanent axial strain 0.051 > 0.05\n")


def row(seq, cyc, mr):
    return [seq, cyc, 0.1 * cyc, 13.8e3, 1.38e3, 0.004, 0.001, 0.003, mr, 0.0, 0.001, 1e-4, 1.0, 0.001]


def test_reported_mr_rules(tmp_path):
    rows = [row(6, k, 1e6 * k) for k in range(1, 101)] + [row(8, k, 2e6 + k) for k in range(1, 6)] \
        + [row(10, k, 3e6 + k) for k in range(1, 3)]
    write_cycles(tmp_path / "c.txt", rows, terminated_line=True)
    t = read_cycles(tmp_path / "c.txt")
    assert len(t) == 107 and terminated(tmp_path / "c.txt")
    r = reported_mr(t)
    assert [x.seq for x in r] == [6, 8, 10]
    assert r[0].rule == "mean_last_5" and r[0].mr_pa == pytest.approx(1e6 * np.mean([96, 97, 98, 99, 100]))
    assert r[1].rule == "cycle_5" and r[1].mr_pa == 2e6 + 5
    assert r[2].rule == "short" and r[2].mr_pa == 3e6 + 2 and r[2].cycles == 2
    # the same file read as stopped by T307 (its "# terminated" line): the last
    # sequence, the one the stop cut, is flagged with its last cycle's Mr; the
    # complete sequences before it keep their rules and values
    s = reported_mr(t, stopped=True)
    assert [(x.seq, x.rule, x.mr_pa, x.cycles) for x in s] == [
        (6, "mean_last_5", r[0].mr_pa, 100), (8, "cycle_5", 2e6 + 5, 5), (10, "stopped", 3e6 + 2, 2)]


def test_read_cycles_keeps_a_repeated_cycle_once(tmp_path):
    # a restart continued the file and cycle (6, 2) was written again: the later copy counts
    write_cycles(tmp_path / "c.txt", [row(6, 1, 1.0), row(6, 2, 2.0), row(6, 2, 2.5), row(6, 3, 3.0)])
    t = read_cycles(tmp_path / "c.txt")
    np.testing.assert_array_equal(t["Mr_Pa"], [1.0, 2.5, 3.0])


@pytest.mark.parametrize("bad, msg", [("6 1 0.1 2", "found 4"), (" ".join(["x"] * 14), "not a number")])
def test_read_cycles_malformed(tmp_path, bad, msg):
    (tmp_path / "c.txt").write_text("# " + " ".join(CYCLE_COLUMNS) + "\n6 1 " + " ".join(["1"] * 12) + "\n" + bad + "\n")
    with pytest.raises(MalformedFileError, match=rf"c.txt:3.*{msg}"):
        read_cycles(tmp_path / "c.txt")


def test_read_cycles_by_name(tmp_path):
    """Columns are picked by the title's names: another order and an extra
    column read the same; a file written before the last column existed
    reads it as NaN; a title without a needed name fails at the title's
    line, naming it."""
    names = CYCLE_COLUMNS[::-1] + ["extra"]
    r = dict(zip(CYCLE_COLUMNS, row(6, 1, 7.0)))
    (tmp_path / "c.txt").write_text("# first comment\n# " + " ".join(names) + "\n"
                                    + " ".join(str(r.get(n, 99)) for n in names) + "\n")
    t = read_cycles(tmp_path / "c.txt")
    assert t["Mr_Pa"][0] == 7.0 and t["seq"][0] == 6 and t["strain_rec"][0] == 0.003
    assert np.isnan(t["q_target_max_Pa"][0])
    (tmp_path / "c.txt").write_text("# note\n# " + " ".join(CYCLE_COLUMNS[1:]) + "\n" + " ".join(["1"] * 13) + "\n")
    with pytest.raises(MalformedFileError, match=r"c.txt:2: no column 'seq'"):
        read_cycles(tmp_path / "c.txt")
    (tmp_path / "c.txt").write_text("6 1\n")
    with pytest.raises(MalformedFileError, match=r"c.txt:1: a data row before any title"):
        read_cycles(tmp_path / "c.txt")


def test_table2_and_normalisation():
    recs = [{"Sr": s, "sigma_d_kPa": d, "Mr_MPa": m} for s, d, m in
            [(1, 13.8, 4.08), (5, 13.8, 4.09), (1, 41.4, 3.99), (5, 41.4, 3.98), (1, 68.9, 3.04), (5, 68.9, 2.99)]]
    t = table2(recs)
    assert [r["sigma_d_kPa"] for r in t] == [13.8, 41.4, 68.9]
    assert (t[0]["Mr_max_MPa"], t[0]["Mr_min_MPa"]) == (4.09, 4.08) and t[2]["Mr_min_MPa"] == 2.99
    np.testing.assert_allclose(normalised_mr([3.0, 4.0, 3.5]), [0.0, 1.0, 0.5])
    np.testing.assert_array_equal(normalised_mr([2.0, 2.0]), [0.0, 0.0])


def test_mepdg_fit_recovers_known_parameters():
    k = (800.0, 0.6, -0.4)
    s3 = np.array([27.6, 27.6, 27.6, 41.4, 13.8])
    sd = np.array([13.8, 41.4, 68.9, 27.6, 55.2])
    mr = mepdg_mr(*k, s3, sd)
    f = mepdg_fit(s3, sd, mr)
    assert (f["k1"], f["k2"], f["k3"]) == pytest.approx(k, rel=1e-10)
    assert f["r2"] == pytest.approx(1.0) and f["rmse_rel"] < 1e-12
    # the paper's three states (one confining stress) still determine the model
    f3 = mepdg_fit(s3[:3], sd[:3], mr[:3])
    assert (f3["k1"], f3["k2"], f3["k3"]) == pytest.approx(k, rel=1e-8)
    with pytest.raises(ValueError, match="at least 3"):
        mepdg_fit([27.6, 27.6], [13.8, 41.4], [4e3, 3e3])


def test_capillary_tensor_two_bridges_by_hand():
    # bridge 1 along x: 1 mm, 2 mN; bridge 2 along y: 2 mm, 1 mN; V = 1e-9 m^3
    xi = [[0, 0, 0], [0, 0, 0]]
    xj = [[1e-3, 0, 0], [0, 2e-3, 0]]
    s = capillary_stress_tensor(xi, xj, [2e-3, 1e-3], 1e-9)
    np.testing.assert_allclose(s, np.diag([2e-3 * 1e-3 / 1e-9, 1e-3 * 2e-3 / 1e-9, 0.0]), rtol=1e-15)
    assert capillary_pressure(s) == pytest.approx((2.0 + 2.0) / 3 * 1e3)  # Pa
    # a bridge at 45 degrees in x-z: F l / V times [[1/2, 0, 1/2], ...]
    l = 1e-3
    s45 = capillary_stress_tensor([[0, 0, 0]], [[l / math.sqrt(2), 0, l / math.sqrt(2)]], [1e-3], 1e-9)
    np.testing.assert_allclose(s45, 1e-3 * l / 1e-9 * np.array([[0.5, 0, 0.5], [0, 0, 0], [0.5, 0, 0.5]]),
                               rtol=1e-12, atol=1e-9)


def test_capillary_tensor_periodic_and_from_dumps():
    # grains at x = 0.1 mm and 9.9 mm in a 10 mm periodic box: the branch is 0.2 mm, not 9.8 mm
    ids = np.array([[1, 2]])
    atoms = np.array([2, 1])
    x = np.array([[9.9e-3, 0, 0], [0.1e-3, 0, 0]])
    r = bonds_to_tensor(ids, np.array([1e-3]), atoms, x, 1e-6, box=(10e-3, 0, 0))
    assert r["tensor_Pa"][0, 0] == pytest.approx(1e-3 * 0.2e-3 / 1e-6, rel=1e-9) and r["bonds"] == 1
    with pytest.raises(KeyError, match="bond atom 3"):
        bonds_to_tensor(np.array([[1, 3]]), np.array([1e-3]), atoms, x, 1e-6)
    with pytest.raises(ValueError, match="volume"):
        capillary_stress_tensor([[0, 0, 0]], [[1, 0, 0]], [1.0], 0.0)


def test_cli_mr(tmp_path):
    """unsatpost mr: the reported Mr per sequence as JSON, the cycle table as
    CSV and a figure; a malformed file exits 2 naming file and line."""
    import json

    from unsatpost.cli import main

    write_cycles(tmp_path / "c.txt", [row(6, k, 3e6 + k) for k in range(1, 6)], terminated_line=True)
    assert main(["mr", str(tmp_path / "c.txt"), "--out", str(tmp_path / "o")]) == 0
    res = json.loads((tmp_path / "o" / "mr.json").read_text())
    # the file was stopped by T307 during its only sequence: that sequence reports no Mr (rule "stopped")
    assert res["reported"] == [{"seq": 6, "mr_pa": 3e6 + 5, "cycles": 5, "rule": "stopped"}] and res["terminated"]
    assert (tmp_path / "o" / "mr.png").stat().st_size > 5000
    assert (tmp_path / "o" / "mr_cycles.csv").read_text().startswith("seq,cycle,")
    (tmp_path / "bad.txt").write_text("6 1 2\n")
    assert main(["mr", str(tmp_path / "bad.txt"), "--out", str(tmp_path / "o")]) == 2
