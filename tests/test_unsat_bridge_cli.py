"""The unsat-bridge command-line contract (issue 2, section 3)."""
from __future__ import annotations

import json
import math
import subprocess

import pytest

from conftest import BRIDGE

KEYS = {"exists", "volume", "neck_radius", "meridional_radius", "suction", "force_gorge", "force_boundary_1",
        "force_boundary_2", "filling_angle_1", "filling_angle_2", "rupture_gap", "secant_iterations"}


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(BRIDGE), *args], capture_output=True, text=True, timeout=30)


def test_contract_keys_and_reference_numbers(built):
    # physics.md Sec. 1 reference row: R = 1, gamma = 1, V = 0.01, theta = 0, h = 0
    p = run("--r1", "1", "--r2", "1", "--gap", "0", "--volume", "0.01", "--gamma", "1")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert KEYS <= set(out)
    assert out["exists"] is True
    assert out["volume"] == 0.01
    # one unit of the last printed digit of physics.md's table
    assert out["filling_angle_1"] == pytest.approx(18.078, abs=1e-3)
    assert out["neck_radius"] == pytest.approx(0.27449, abs=1e-5)
    assert out["meridional_radius"] == pytest.approx(0.05193, abs=1e-5)
    assert out["suction"] == pytest.approx(15.615, abs=1e-3)
    assert out["force_gorge"] == pytest.approx(5.4208, abs=1e-4)
    assert out["force_boundary_1"] == pytest.approx(5.3286, abs=1e-4)
    assert out["force_boundary_2"] == out["force_boundary_1"]
    assert isinstance(out["secant_iterations"], int) and 1 <= out["secant_iterations"] <= 100
    # the toroidal rupture gap and Lian's criterion (physics.md: 0.2154)
    assert out["rupture_gap"] > out["rupture_gap_lian"]
    assert out["rupture_gap_lian"] == pytest.approx(0.2154, abs=1e-4)


def test_neck_ratio_round_trip(built):
    """--neck-ratio gives a volume; --volume of that volume gives the neck back."""
    a = json.loads(run("--r1", "1e-3", "--r2", "0.5e-3", "--gap", "1e-5", "--neck-ratio", "0.4",
                       "--theta", "15").stdout)
    assert a["exists"] and a["secant_iterations"] == 0
    assert a["neck_radius"] == pytest.approx(0.4 * 0.5e-3, rel=1e-15)
    b = json.loads(run("--r1", "1e-3", "--r2", "0.5e-3", "--gap", "1e-5", "--volume", repr(a["volume"]),
                       "--theta", "15").stdout)
    assert b["neck_radius"] == pytest.approx(a["neck_radius"], rel=1e-11)
    assert b["force_gorge"] == pytest.approx(a["force_gorge"], rel=1e-10)


def test_radius_order_is_the_users(built):
    """force_boundary_1/filling_angle_1 belong to --r1 whichever sphere is larger."""
    a = json.loads(run("--r1", "2", "--r2", "1", "--gap", "0.01", "--neck-ratio", "0.5", "--theta", "10").stdout)
    b = json.loads(run("--r1", "1", "--r2", "2", "--gap", "0.01", "--neck-ratio", "0.5", "--theta", "10").stdout)
    assert a["volume"] == b["volume"]
    assert a["filling_angle_1"] == b["filling_angle_2"]
    assert a["force_boundary_1"] == b["force_boundary_2"]
    assert a["filling_angle_1"] < a["filling_angle_2"]  # the larger sphere is wetted over a smaller angle


def test_no_bridge_beyond_rupture(built):
    p = run("--r1", "1", "--r2", "1", "--gap", "0.7", "--volume", "0.01", "--gamma", "1")
    assert p.returncode == 0
    out = json.loads(p.stdout)
    assert out["exists"] is False
    assert "rupture" in out["reason"]
    assert out["force_gorge"] is None
    assert out["rupture_gap"] == pytest.approx(0.5639, abs=1e-4)  # toroidal, below the gap given
    q = json.loads(run("--r1", "1", "--r2", "1", "--gap", "-0.1", "--neck-ratio", "0.2").stdout)
    assert q["exists"] is False and "chord" in q["reason"]  # paper's case (c)


@pytest.mark.parametrize("args,needle", [
    (["--r2", "1", "--gap", "0", "--volume", "1"], "--r1"),
    (["--r1", "1", "--gap", "0", "--volume", "1"], "--r2"),
    (["--r1", "1", "--r2", "1", "--volume", "1"], "--gap"),
    (["--r1", "1", "--r2", "1", "--gap", "0"], "exactly one"),
    (["--r1", "1", "--r2", "1", "--gap", "0", "--volume", "1", "--neck-ratio", "0.5"], "exactly one"),
    (["--r1", "0", "--r2", "1", "--gap", "0", "--volume", "1"], "r1"),
    (["--r1", "1", "--r2", "-1", "--gap", "0", "--volume", "1"], "r2"),
    (["--r1", "1", "--r2", "1", "--gap", "0", "--neck-ratio", "1"], "neck-ratio"),
    (["--r1", "1", "--r2", "1", "--gap", "0", "--neck-ratio", "0"], "neck-ratio"),
    (["--r1", "1", "--r2", "1", "--gap", "0", "--volume", "0"], "volume"),
    (["--r1", "1", "--r2", "1", "--gap", "0", "--volume", "1", "--theta", "90"], "theta"),
    (["--r1", "1", "--r2", "1", "--gap", "0", "--volume", "1", "--theta", "-5"], "theta"),
    (["--r1", "1", "--r2", "1", "--gap", "0", "--volume", "1", "--gamma", "0"], "gamma"),
    (["--r1", "1", "--r2", "1", "--gap", "-2.5", "--volume", "1"], "gap"),
    (["--r1", "abc", "--r2", "1", "--gap", "0", "--volume", "1"], "--r1"),
    (["--r1", "1", "--r2", "1", "--gap", "0", "--volume"], "--volume"),
    (["--r1", "1", "--r2", "1", "--gap", "0", "--volume", "1", "--bogus", "3"], "--bogus"),
])
def test_invalid_input_exit_2(built, args, needle):
    p = run(*args)
    assert p.returncode == 2
    assert p.stdout == ""
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], p.stderr


def test_help(built):
    p = run("--help")
    assert p.returncode == 0 and "--neck-ratio" in p.stdout
