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

import math
import subprocess
from concurrent.futures import ProcessPoolExecutor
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
    lv = math.log(3e-3)
    V = math.exp(lv)
    with ProcessPoolExecutor(max_workers=1) as pool:  # the reference solve in a second process, beside the table's
        ref = pool.submit(yl.branch, 1.0, V, 0.0, w.nodes(), u.nodes(), bt.h_min(V, 0.1, 0.05), bt.KAPPA)
        old = bt.make(th, p, reg, w, u, progress=None)
        ext = bt.extend(old, bt.Axis.listed("lnV", sorted(reg.nodes().tolist() + [lv])), progress=None)
        h_r, ref_w, ref_u, _ = ref.result()
    assert ext.lnv.n == 5 and ext.lnv.nodes()[3] == lv and ext.w == w and ext.kappa == old.kappa
    assert np.array_equal(ext.values[:, :, [0, 1, 2, 4]], old.values) and np.array_equal(ext.h_r[:, :, [0, 1, 2, 4]], old.h_r)
    assert ext.h_r[0, 0, 3] == pytest.approx(h_r, rel=1e-12)
    err = np.abs(ext.values[0, 0, 3] / np.vstack([ref_w, ref_u]) - 1)
    assert err[0].max() < 1e-6 and err[1:].max() < 1e-12, err
    with pytest.raises(ValueError, match=r"must hold every volume \(ln V\) node of the old table"):
        bt.extend(old, bt.Axis("lnV", math.log(1e-4), math.log(1e-2), 5))


def _made_up_table(seed: int) -> "bt.BridgeTable":
    """A table of made-up values (equal spheres to q 0.5 in 4 listed p
    nodes, V/R2^3 1e-4 to 1e-2 in 4, 4 w and 4 u nodes): what extend keeps
    without reading or solving it."""
    th, w, u = bt.Axis("theta", 0.0, 0.0, 1), bt.Axis("w", 0.0, 1.0, 4), bt.Axis("u", 0.0, 1.0, 4)
    lnv = bt.Axis("lnV", math.log(1e-4), math.log(1e-2), 4)
    p_old = bt.Axis.listed("p", [math.sqrt(1.0 - q) for q in (1.0, 0.95, 0.8, 0.5)])
    rng = np.random.default_rng(seed)
    return bt.BridgeTable(th, p_old, lnv, w, u, 0.1, 0.05, bt.KAPPA, rng.uniform(0.1, 1.0, (1, 4, 4)),
                          rng.uniform(0.1, 1.0, (1, 4, 4, 8, len(yl.FIELDS))))


def test_extend_solves_a_new_radius_ratio_as_a_whole_slab():
    """bridge_table.extend with one more p node (q 0.9, between the old
    table's 1, 0.95, 0.8 and 0.5): the old slabs are kept as they are (here
    made-up numbers: extend neither reads nor re-solves them), the new one
    is solved as make() solves a slab: its first volume is exactly the
    solver's bridge from the toroidal start (the same solve), and every
    node is filled."""
    old = _made_up_table(22)
    w, u, lnv, p_old = old.w, old.u, old.lnv, old.p
    V = math.exp(lnv.lo)  # the slab's first volume, which make() solves from the toroidal bridge
    with ProcessPoolExecutor(max_workers=1) as pool:  # the reference solve in a second process, beside extend's
        ref = pool.submit(yl.branch, 1.0 / 0.9, V, 0.0, w.nodes(), u.nodes(), bt.h_min(V, 0.1, 0.05), bt.KAPPA)
        ext = bt.extend(old, p=bt.with_nodes(p_old, [math.sqrt(0.1)]), progress=None)
        h_r, ref_w, ref_u, _ = ref.result()
    assert ext.p.n == 5 and ext.p.nodes()[2] == math.sqrt(0.1) and ext.lnv == lnv
    assert np.array_equal(ext.values[:, [0, 1, 3, 4]], old.values) and np.array_equal(ext.h_r[:, [0, 1, 3, 4]], old.h_r)
    assert ext.h_r[0, 2, 0] == h_r and np.array_equal(ext.values[0, 2, 0], np.vstack([ref_w, ref_u]))
    assert np.isfinite(ext.values).all() and np.isfinite(ext.h_r).all()
    with pytest.raises(ValueError, match=r"must hold every p node of the old table"):
        bt.extend(old, p=bt.p_axis(0.5, 1.0, 4))


def test_extend_cli_keeps_the_old_tables_volume_axis(tmp_path):
    """`unsatpost bridge-table --extend OLD` without --volume takes OLD's
    own volume axis (here 1e-4 to 1e-2 in 4 nodes, not the make default
    1e-8 to 1.5 in 50, which does not hold OLD's nodes): with no new node
    nothing is solved and the table written is OLD's, node for node and
    value for value (made-up values, which a solve would change)."""
    from unsatpost.cli import main

    old = _made_up_table(23)
    lnv, p_old = old.lnv, old.p
    src = bt.write(old, tmp_path / "old.table")
    out = tmp_path / "new.table"
    assert main(["bridge-table", "--out", str(out), "--extend", str(src), "--jobs", "1"]) == 0
    new = bt.read(out)
    assert new.lnv == lnv and new.p == p_old
    assert np.array_equal(new.values, old.values) and np.array_equal(new.h_r, old.h_r)


# (p, ln V) cells of the shipped table (19 p nodes, q 1 to 0.15; 52 volumes,
# 1e-8 to 1.5) the test samples: from the smallest volumes to the largest,
# next to equal spheres (p cell 0, where the stencil is mirrored), at the
# smallest radius ratio (cell 17) and beside the added p node (cells 2, 3);
# the cells of the worst errors of a survey of every p cell in the two
# smallest volume intervals and the five largest (0.48 to 1.5, nodes added
# at 0.843 and 1.238; docs/model.md Sec. 9)
CELLS = [(17, 0), (4, 7), (9, 13), (14, 19), (17, 25), (6, 31), (0, 37), (2, 41), (17, 43), (1, 44), (11, 46),
         (17, 47), (3, 48), (0, 49), (0, 50), (5, 50)]
# Issue 22's target, 1e-4, for every quantity over the whole table (the
# suction in the kernel's measure).  Over 1/Y alone, which for small
# bridges is about 1/100 of the suction, the error is the suction's
# relative one times s Y: its bound is the worst measured on the shipped
# table's survey (docs/model.md Sec. 9) rounded up.
TARGET = 1e-4
BOUNDS = {"rupture_gap": TARGET, "force": TARGET, "suction": TARGET, "suction_of_1/Y": 7e-3, "alpha": TARGET,
          "neck": TARGET}
W_EVERY = 3  # the w intervals sampled: every third (docs/model.md Sec. 9's survey: every one)


def cell_errors(cell: tuple) -> tuple:
    """bt.interpolation_errors of the shipped table in one (p, ln V) cell."""
    return bt.interpolation_errors(DEFAULT, cell[0], cell[1], W_EVERY)


def test_default_table_interpolates_the_solver_between_its_nodes():
    """Points halfway between the nodes of p, ln V, w and u at once (the
    worst place for cubic interpolation), against the solver, in CELLS (two
    processes).  Suction errors are taken over gamma (1/R_a + 1/Y) with
    1/R_a = |s/gamma + 1/Y| (the exact meridian's curvature at the neck):
    the scale of unsat::bridge_error, as for the toroid; and over 1/Y
    alone.  docs/model.md Sec. 9 has the figures."""
    worst = dict.fromkeys(bt.ERROR_KEYS, 0.0)
    with ProcessPoolExecutor(max_workers=2) as pool:
        for V, e in pool.map(cell_errors, CELLS):
            for k in bt.ERROR_KEYS:
                worst[k] = max(worst[k], e[k])
            print(f"V {V:.3g}: " + ", ".join(f"{k} {v:.2e}" for k, v in e.items()))
    print("worst interpolation errors:", worst)
    for k, v in worst.items():
        assert v < BOUNDS[k], (k, v)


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
