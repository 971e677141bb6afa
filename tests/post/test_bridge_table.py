"""Tables of exact bridges (unsatpost.bridge_table, unsatpost bridge-table)
and their interpolation by the C++ kernel (unsat_bridge_table.h, through
``unsat-bridge --table``) against the solver (unsatpost.young_laplace).

For separated spheres the comparison is made at the same place relative to
rupture (the same table coordinate w, yl.gap_at): near rupture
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
                       bt.Axis("w", 0.0, 1.0, 5), bt.Axis("u", 0.0, 1.0, 4), 0.1, 0.05, 0.25, np.arange(16.0).reshape(1, 4, 4),
                       np.arange(720.0).reshape(1, 4, 4, 9, 5))
    assert t.p.lo == 0.0 and t.p.hi == pytest.approx(math.sqrt(0.5))
    assert t.q_nodes() == pytest.approx([1.0, 1 - 0.5 / 9, 1 - 2.0 / 9, 0.5])
    p = bt.write(t, tmp_path / "t.table", comments=["a test"])
    back = bt.read(p)
    assert back.p == t.p and back.w == t.w and back.u == t.u and back.comments == ("a test",) and back.kappa == 0.25
    assert np.array_equal(back.h_r, t.h_r) and np.array_equal(back.values, t.values)
    raw = p.read_bytes()
    (tmp_path / "short.table").write_bytes(raw[:-8])
    with pytest.raises(MalformedFileError, match="short.table.*data holds 735 numbers"):
        bt.read(tmp_path / "short.table")
    (tmp_path / "bad.table").write_bytes(raw.replace(b"h_min", b"hmin!"))
    with pytest.raises(MalformedFileError, match=r"bad.table:8.*unexpected header line"):
        bt.read(tmp_path / "bad.table")
    (tmp_path / "nomap.table").write_bytes(raw.replace(b"w_map 0.25\n", b""))
    with pytest.raises(MalformedFileError, match=r"nomap.table.*header lacks w_map"):
        bt.read(tmp_path / "nomap.table")
    for old in (b"1", b"2"):
        (tmp_path / "old.table").write_bytes(raw.replace(b"unsat-bridge-table 3", b"unsat-bridge-table " + old))
        with pytest.raises(MalformedFileError, match=r"old.table:1.*version " + old.decode() + " bridge table.*make it again"):
            bt.read(tmp_path / "old.table")


def test_listed_volume_nodes_round_trip_and_bad_lines(tmp_path):
    """A volume axis at listed nodes ('nodes lnV ...') is written and read
    back; a nodes line that does not rise, or for a gap axis, names the
    file and line."""
    lnv = bt.Axis.listed("lnV", [-7.0, -5.0, -1.0, -0.5, 0.0])
    t = bt.BridgeTable(bt.Axis("theta", 0.0, 0.0, 1), bt.p_axis(0.5, 1.0, 4), lnv, bt.Axis("w", 0.0, 1.0, 5),
                       bt.Axis("u", 0.0, 1.0, 4), 0.1, 0.05, 0.25, np.arange(20.0).reshape(1, 4, 5),
                       np.arange(900.0).reshape(1, 4, 5, 9, 5))
    back = bt.read(bt.write(t, tmp_path / "t.table"))
    assert back.lnv == lnv and back.lnv.nodes().tolist() == [-7.0, -5.0, -1.0, -0.5, 0.0]
    assert np.array_equal(back.values, t.values)
    raw = (tmp_path / "t.table").read_bytes()
    for bad in (b"nodes lnV -7.0 -5.0 -5.0 -0.5 0.0", b"nodes w -7.0 -5.0 -1.0 -0.5 0.0"):
        (tmp_path / "bad.table").write_bytes(raw.replace(b"nodes lnV -7.0 -5.0 -1.0 -0.5 0.0", bad))
        with pytest.raises(MalformedFileError, match=r"bad.table:4.*(nodes expects|unexpected header line)"):
            bt.read(tmp_path / "bad.table")
    with pytest.raises(ValueError, match="at least 2 rising values"):
        bt.Axis.listed("lnV", [0.0, -1.0])


def test_extend_keeps_the_old_bridges_and_solves_the_new_volumes():
    """bridge_table.extend on a small table (equal spheres, V/R2^3 1e-4 to
    1e-2 in 4 nodes, 4 w and 4 u nodes) with one more volume, 3e-3: the
    old nodes' bridges are kept as they are, the new node's are those the
    solver gives for that volume alone (yl.branch from the toroidal bridge),
    within 1e-12 but at w = 0, the fold, where a bridge varies as the square
    root of the gap's distance to it and so is fixed only to about the root
    of the fold search's tolerance (3e-7 measured: 1e-6)."""
    th, p, w, u = bt.Axis("theta", 0.0, 0.0, 1), bt.p_axis(1.0, 1.0, 1), bt.Axis("w", 0.0, 1.0, 4), bt.Axis("u", 0.0, 1.0, 4)
    reg = bt.Axis("lnV", math.log(1e-4), math.log(1e-2), 4)
    old = bt.make(th, p, reg, w, u, progress=None)
    lv = math.log(3e-3)
    ext = bt.extend(old, bt.Axis.listed("lnV", sorted(reg.nodes().tolist() + [lv])), progress=None)
    assert ext.lnv.n == 5 and ext.lnv.nodes()[3] == lv and ext.w == w and ext.kappa == old.kappa
    assert np.array_equal(ext.values[:, :, [0, 1, 2, 4]], old.values) and np.array_equal(ext.h_r[:, :, [0, 1, 2, 4]], old.h_r)
    V = math.exp(lv)
    h_r, ref_w, ref_u, _ = yl.branch(1.0, V, 0.0, w.nodes(), u.nodes(), bt.h_min(V, 0.1, 0.05), bt.KAPPA)
    assert ext.h_r[0, 0, 3] == pytest.approx(h_r, rel=1e-12)
    err = np.abs(ext.values[0, 0, 3] / np.vstack([ref_w, ref_u]) - 1)
    assert err[0].max() < 1e-6 and err[1:].max() < 1e-12, err
    with pytest.raises(ValueError, match=r"must hold every volume \(ln V\) node of the old table"):
        bt.extend(old, bt.Axis("lnV", math.log(1e-4), math.log(1e-2), 5))


def table_bridge(table: Path, q: float, V: float, h: float) -> dict:
    """The kernel's interpolated bridge (R2 = 1, gamma = 1)."""
    out = subprocess.run([str(executable("unsat-bridge")), "--r1", repr(1.0 / float(q)), "--r2", "1", "--gap", repr(float(h)),
                          "--volume", repr(float(V)), "--theta", "0", "--gamma", "1", "--table", str(table)],
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out)["young_laplace"]


# (p, ln V) cells of the shipped table (18 p nodes, q 1 to 0.15; 50 volumes,
# 1e-8 to 1.5) the test samples: from the smallest volumes to the largest,
# next to equal spheres (p cell 0, where the stencil is mirrored) and at the
# smallest radius ratio (cell 16); in the last volume interval (1.02 to 1.5)
# the cells of its worst errors over every p cell (docs/model.md Sec. 9)
CELLS = [(0, 1), (3, 7), (8, 13), (13, 19), (16, 25), (5, 31), (0, 37), (2, 41), (16, 43), (1, 44), (10, 46),
         (0, 47), (0, 48), (2, 48), (8, 48)]
# Issue 22's target, 1e-4, holds for every quantity up to V/R2^3 = 1.02 (the
# suction in the kernel's measure; over 1/Y alone, which for small bridges is
# about 1/100 of the suction, the error is the suction's relative one times
# s Y); not in the last volume interval, where large bridges change fastest
# as their contact lines near the equator.  The bounds: the target, or the
# worst errors measured on the shipped table (docs/model.md Sec. 9) rounded
# up, which the test holds it to.
TARGET = 1e-4
BOUNDS = {
    "V <= 1.02": {"rupture_gap": TARGET, "force": TARGET, "suction": TARGET, "suction_of_1/Y": 7e-3,
                  "alpha": TARGET, "neck": TARGET},
    "V > 1.02": {"rupture_gap": TARGET, "force": 2e-4, "suction": TARGET, "suction_of_1/Y": TARGET,
                 "alpha": 2e-4, "neck": 3e-4},
}
KEYS = ("rupture_gap", "force", "suction", "suction_of_1/Y", "alpha", "neck")


def cell_errors(cell: tuple) -> tuple:
    """The worst errors of the kernel's interpolation against the solver in
    one (p, ln V) cell, at its centre: every third w interval's midpoint
    (rupture to contact) and two u midpoints (overlap)."""
    ip, iv = cell
    t = bt.read(DEFAULT)
    pn, vn, wn, un = t.p.nodes(), t.lnv.nodes(), t.w.nodes(), t.u.nodes()
    q, V = 1.0 - (0.5 * (pn[ip] + pn[ip + 1])) ** 2, math.exp(0.5 * (vn[iv] + vn[iv + 1]))
    ws = 0.5 * (wn[:-1] + wn[1:])[::3]
    us = np.array([0.5 * (un[k] + un[k + 1]) for k in (0, len(un) - 2)])
    h_min = t.h_min(V)
    h_r, ref_w, ref_u, _ = yl.branch(1.0 / q, V, 0.0, ws, us, h_min, t.kappa)
    tab_hr = table_bridge(DEFAULT, q, V, 0.0)["rupture_gap"]
    e = dict.fromkeys(KEYS, 0.0)
    e["rupture_gap"] = abs(tab_hr / h_r - 1)
    gaps = [t.gap_at(tab_hr, float(w), V) for w in ws] + [yl.overlap_at(h_min, float(u)) for u in us]
    for h, (F, s, a1, a2, neck) in zip(gaps, np.vstack([ref_w, ref_u])):
        b = table_bridge(DEFAULT, q, V, h)
        assert b["exists"]
        e["force"] = max(e["force"], abs(b["force"] / F - 1))
        e["suction"] = max(e["suction"], abs(b["suction"] - s) / (abs(s + 1.0 / neck) + 1.0 / neck))
        e["suction_of_1/Y"] = max(e["suction_of_1/Y"], abs(b["suction"] - s) * neck)
        e["alpha"] = max(e["alpha"], abs(math.radians(b["filling_angle_1"]) / a1 - 1),
                         abs(math.radians(b["filling_angle_2"]) / a2 - 1))
        e["neck"] = max(e["neck"], abs(b["neck_radius"] / neck - 1))
    return V, e


def test_default_table_interpolates_the_solver_between_its_nodes():
    """Points halfway between the nodes of p, ln V, w and u at once (the
    worst place for cubic interpolation), against the solver, in CELLS (two
    processes).  Suction errors are taken over gamma (1/R_a + 1/Y) with
    1/R_a = |s/gamma + 1/Y| (the exact meridian's curvature at the neck):
    the scale of unsat::bridge_error, as for the toroid; and over 1/Y
    alone.  docs/model.md Sec. 9 has the figures."""
    from concurrent.futures import ProcessPoolExecutor

    worst = {region: dict.fromkeys(KEYS, 0.0) for region in BOUNDS}
    with ProcessPoolExecutor(max_workers=2) as pool:
        for V, e in pool.map(cell_errors, CELLS):
            w_ = worst["V <= 1.02" if V <= 1.02 else "V > 1.02"]
            for k in KEYS:
                w_[k] = max(w_[k], e[k])
            print(f"V {V:.3g}: " + ", ".join(f"{k} {v:.2e}" for k, v in e.items()))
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
                       bt.Axis("w", 0.0, 1.0, 5), bt.Axis("u", 0.0, 1.0, 4), 0.1, 0.05, 0.25, np.ones((1, 4, 4)),
                       np.ones((1, 4, 4, 9, 5)))
    p = bt.write(t, tmp_path / "small.table")
    cases = [(["--r1", "3", "--volume", "0.01", "--table", str(p)], "does not cover the radius ratio R2/R1 = 0.333333"),
             (["--r1", "1", "--volume", "2", "--table", str(p)], "does not cover the volume V/R2^3 = 2"),
             (["--r1", "1", "--volume", "0.01", "--theta", "10", "--table", str(p)], "does not cover the contact angle 10"),
             (["--r1", "1", "--volume", "0.01", "--table", str(tmp_path / "none.table")], "none.table: cannot open")]
    for args, msg in cases:
        proc = subprocess.run(base + args, capture_output=True, text=True, check=False)
        assert proc.returncode == 2 and msg in proc.stderr and proc.stdout == "", (args, proc.stderr)


def test_bridge_table_cli_refuses_bad_axes(tmp_path, capsys):
    """unsatpost bridge-table: a radius-ratio range outside (0, 1], a w map
    crowding scale <= 0 or a fractional node count stop before any solve,
    naming the option."""
    from unsatpost.cli import main

    out = str(tmp_path / "t.table")
    with pytest.raises(SystemExit):
        main(["bridge-table", "--out", out, "--q", "0", "1", "4"])
    assert "--q: q = R2/R1 must lie in (0, 1], got 0.0..1.0" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["bridge-table", "--out", out, "--q", "0.5", "1", "4.5"])
    assert "--q N must be a whole number >= 1, got 4.5" in capsys.readouterr().err
    assert main(["bridge-table", "--out", out, "--w-map", "-1"]) == 2
    assert "kappa must be > 0, got 0.1, 0.05, -1.0" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["bridge-table", "--out", out, "--volume", "1e-8", "1.5", "50", "--volume-extra", "2"])
    assert "--volume-extra: each volume must lie between --volume's LO and HI (1e-08, 1.5)" in capsys.readouterr().err
    with pytest.raises(SystemExit):  # --extend takes the old table's axes
        main(["bridge-table", "--out", out, "--extend", str(DEFAULT), "--q", "0.5", "1", "4"])
    assert "--extend takes the table's own axes: --q cannot be given with it" in capsys.readouterr().err
    with pytest.raises(SystemExit):  # a volume axis without the old table's nodes
        main(["bridge-table", "--out", out, "--extend", str(DEFAULT), "--volume", "1e-8", "1.5", "40"])
    assert "must hold every volume (ln V) node of the old table" in capsys.readouterr().err
    assert not (tmp_path / "t.table").exists()
