"""Tables of exact bridges (unsatpost.bridge_table, unsatpost bridge-table)
and their interpolation by the C++ kernel (unsat_bridge_table.h, through
``unsat-bridge --table``) against the solver (unsatpost.young_laplace).

For separated spheres the comparison is made at the same place relative to
rupture (the same table coordinate w, h = h_r (1 - w^2)^2): near rupture
every quantity varies as sqrt(h_r - h), so at a fixed gap an error e in
the rupture gap itself becomes an error sqrt(e) in the bridge; the rupture
gap's own error is checked apart (docs/model.md Sec. 9).  Overlapping
spheres are compared at the same gap.
"""
from __future__ import annotations

import json
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

from unsatpost import bridge_table as bt
from unsatpost import young_laplace as yl
from unsatpost.locate import executable
from unsatpost.readers import MalformedFileError

ROOT = Path(__file__).resolve().parents[2]
DEFAULT = ROOT / "inputs" / "bridge_tables" / "exact_theta0.table"


def test_write_read_round_trip_and_bad_files(tmp_path):
    t = bt.BridgeTable(bt.Axis("theta", 0.0, 0.0, 1), bt.p_axis(0.5, 1.0, 4), bt.Axis("lnV", -7.0, 0.0, 4),
                       bt.Axis("w", 0.0, 1.0, 5), bt.Axis("u", 0.0, 1.0, 4), 0.1, 0.05, np.arange(16.0).reshape(1, 4, 4),
                       np.arange(720.0).reshape(1, 4, 4, 9, 5))
    assert t.p.lo == 0.0 and t.p.hi == pytest.approx(math.sqrt(0.5))
    assert t.q_nodes() == pytest.approx([1.0, 1 - 0.5 / 9, 1 - 2.0 / 9, 0.5])
    p = bt.write(t, tmp_path / "t.table", comments=["a test"])
    back = bt.read(p)
    assert back.p == t.p and back.w == t.w and back.u == t.u and back.comments == ("a test",)
    assert np.array_equal(back.h_r, t.h_r) and np.array_equal(back.values, t.values)
    raw = p.read_bytes()
    (tmp_path / "short.table").write_bytes(raw[:-8])
    with pytest.raises(MalformedFileError, match="short.table.*data holds 735 numbers"):
        bt.read(tmp_path / "short.table")
    (tmp_path / "bad.table").write_bytes(raw.replace(b"h_min", b"hmin!"))
    with pytest.raises(MalformedFileError, match=r"bad.table:8.*unexpected header line"):
        bt.read(tmp_path / "bad.table")
    (tmp_path / "v1.table").write_bytes(raw.replace(b"unsat-bridge-table 2", b"unsat-bridge-table 1"))
    with pytest.raises(MalformedFileError, match=r"v1.table:1.*version 1 bridge table.*make it again"):
        bt.read(tmp_path / "v1.table")


def table_bridge(table: Path, q: float, V: float, h: float) -> dict:
    """The kernel's interpolated bridge (R2 = 1, gamma = 1)."""
    out = subprocess.run([str(executable("unsat-bridge")), "--r1", repr(1.0 / float(q)), "--r2", "1", "--gap", repr(float(h)),
                          "--volume", repr(float(V)), "--theta", "0", "--gamma", "1", "--table", str(table)],
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out)["young_laplace"]


# (p, ln V) cells of the shipped table (16 p nodes, q 1 to 0.15; 48 volumes,
# 1e-7 to 1.5) the test samples: from the smallest volumes to the largest,
# next to equal spheres (p cell 0, where the stencil is mirrored) and at the
# smallest radius ratio (cell 14)
CELLS = [(0, 2), (3, 8), (7, 14), (12, 20), (14, 26), (5, 32), (0, 38), (2, 42), (1, 45), (9, 46)]
# the worst interpolation errors measured on the shipped table over CELLS
# (docs/model.md Sec. 9), for small bridges and for large ones; the test
# holds the table to them (rounded up)
BOUNDS = {
    "V <= 0.1": {"rupture_gap": 1e-6, "force": 8e-4, "suction": 1e-4, "suction_of_1/Y": 1e-3, "alpha": 1e-4,
                 "neck": 3e-5},
    "V > 0.1": {"rupture_gap": 2e-5, "force": 6e-4, "suction": 3e-4, "suction_of_1/Y": 6e-4, "alpha": 6e-4,
                "neck": 6e-4},
}


def test_default_table_interpolates_the_solver_between_its_nodes():
    """Points halfway between the nodes of p, ln V, w and u at once (the
    worst place for cubic interpolation), against the solver.  Suction
    errors are taken over gamma (1/R_a + 1/Y) with 1/R_a = |s/gamma + 1/Y|
    (the exact meridian's curvature at the neck): the scale of
    unsat::bridge_error, as for the toroid; and over 1/Y alone.  Issue 22's
    target, 1e-4 for all, is not met everywhere: the force of the smallest
    bridges errs by up to 7.5e-4 at mid-gap (the w axis, too coarse where
    the force falls over gaps of sqrt(V) << h_r), large bridges by up to
    5.6e-4 (the deepest overlaps of V ~ 0.3, where h_min(V) has a kink, and
    rupture next to q = 1); docs/model.md Sec. 9 has the figures."""
    t = bt.read(DEFAULT)
    pn, vn, wn, un = t.p.nodes(), t.lnv.nodes(), t.w.nodes(), t.u.nodes()
    keys = ("rupture_gap", "force", "suction", "suction_of_1/Y", "alpha", "neck")
    worst = {region: dict.fromkeys(keys, 0.0) for region in BOUNDS}
    for ip, iv in CELLS:
        q, lv = 1.0 - (0.5 * (pn[ip] + pn[ip + 1])) ** 2, 0.5 * (vn[iv] + vn[iv + 1])
        V = math.exp(lv)
        w_ = worst["V <= 0.1" if V <= 0.1 else "V > 0.1"]
        ws = np.array([0.5 * (wn[k] + wn[k + 1]) for k in (0, len(wn) // 3, 2 * len(wn) // 3, len(wn) - 2)])
        us = np.array([0.5 * (un[k] + un[k + 1]) for k in (0, len(un) - 2)])
        h_min = t.h_min(V)
        h_r, ref_w, ref_u, _ = yl.branch(1.0 / q, V, 0.0, ws, us, h_min)
        tab_hr = table_bridge(DEFAULT, q, V, 0.0)["rupture_gap"]
        w_["rupture_gap"] = max(w_["rupture_gap"], abs(tab_hr / h_r - 1))
        gaps = [yl.gap_at(tab_hr, float(w)) for w in ws] + [yl.overlap_at(h_min, float(u)) for u in us]
        for h, (F, s, a1, a2, neck) in zip(gaps, np.vstack([ref_w, ref_u])):
            b = table_bridge(DEFAULT, q, V, h)
            assert b["exists"]
            w_["force"] = max(w_["force"], abs(b["force"] / F - 1))
            w_["suction"] = max(w_["suction"], abs(b["suction"] - s) / (abs(s + 1.0 / neck) + 1.0 / neck))
            w_["suction_of_1/Y"] = max(w_["suction_of_1/Y"], abs(b["suction"] - s) * neck)
            w_["alpha"] = max(w_["alpha"], abs(math.radians(b["filling_angle_1"]) / a1 - 1),
                              abs(math.radians(b["filling_angle_2"]) / a2 - 1))
            w_["neck"] = max(w_["neck"], abs(b["neck_radius"] / neck - 1))
    print("worst interpolation errors:", worst)
    for region, bound in BOUNDS.items():
        for k, v in worst[region].items():
            assert v < bound[k], (region, k, v)


def test_uncovered_values_stop_with_the_file_and_value(tmp_path):
    """A radius ratio or volume outside the table, or a missing file, stop
    unsat-bridge with exit 2 and a message naming the file and the value."""
    exe = str(executable("unsat-bridge"))
    base = [exe, "--r2", "1", "--gap", "0", "--gamma", "1"]
    t = bt.BridgeTable(bt.Axis("theta", 0.0, 0.0, 1), bt.p_axis(0.5, 1.0, 4), bt.Axis("lnV", -7.0, 0.0, 4),
                       bt.Axis("w", 0.0, 1.0, 5), bt.Axis("u", 0.0, 1.0, 4), 0.1, 0.05, np.ones((1, 4, 4)),
                       np.ones((1, 4, 4, 9, 5)))
    p = bt.write(t, tmp_path / "small.table")
    cases = [(["--r1", "3", "--volume", "0.01", "--table", str(p)], "does not cover the radius ratio R2/R1 = 0.333333"),
             (["--r1", "1", "--volume", "2", "--table", str(p)], "does not cover the volume V/R2^3 = 2"),
             (["--r1", "1", "--volume", "0.01", "--theta", "10", "--table", str(p)], "does not cover the contact angle 10"),
             (["--r1", "1", "--volume", "0.01", "--table", str(tmp_path / "none.table")], "none.table: cannot open")]
    for args, msg in cases:
        proc = subprocess.run(base + args, capture_output=True, text=True, check=False)
        assert proc.returncode == 2 and msg in proc.stderr and proc.stdout == "", (args, proc.stderr)
