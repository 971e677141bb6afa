"""fix damping/local (PFC's local damping, docs/contact_law.md): a ball
thrown up under gravity decelerates at (1 + alpha) g while it rises and
falls at (1 - alpha) g, which velocity Verlet integrates exactly (constant
accelerations); the spin is damped the same way.  Bad input stops the run."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from conftest import run_lmp

DECK = """
atom_style granular
atom_modify map array sort 0 0.0
boundary f f f
newton off
communicate single vel yes
units si
region box block -0.1 0.1 -0.1 0.1 -0.1 0.1 units box
create_box 1 box
fix m1 all property/global youngsModulus peratomtype 5e7
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hertz tangential history
pair_coeff * *
create_atoms 1 single 0 0 0 units box
set atom 1 diameter 1e-3 density 2690
velocity all set 0 0 {v0} units box
timestep {dt}
fix integr all nve/sphere
fix grav all gravity 9.81 vector 0 0 -1
{damp}
variable zp equal z[1]
variable vzp equal vz[1]
run {n}
print "RESULT ${{zp}} ${{vzp}}"
"""
G, ALPHA, DT = 9.81, 0.7, 1e-4


def run(tmp_path: Path, v0: float, n: int, damp: str) -> np.ndarray:
    tmp_path.mkdir(parents=True, exist_ok=True)
    deck = tmp_path / "in.damp"
    deck.write_text(DECK.format(v0=v0, dt=DT, n=n, damp=damp))
    out = run_lmp(deck, tmp_path, np_ranks=0).stdout
    line = [l for l in out.splitlines() if l.startswith("RESULT")][-1]
    return np.array([float(x) for x in line.split()[1:]])


def test_rising_and_falling_accelerations(tmp_path: Path, built) -> None:
    # rising for 500 steps from 1 m/s: a = -(1 + alpha) g (stays rising: 1 - 500 x 1e-4 x 16.7 > 0)
    n = 500
    z, vz = run(tmp_path / "up", 1.0, n, f"fix damp all damping/local {ALPHA}")
    t = n * DT
    a = -(1 + ALPHA) * G
    assert vz == pytest.approx(1.0 + a * t, rel=1e-12)
    assert z == pytest.approx(1.0 * t + 0.5 * a * t * t, rel=1e-12)
    # falling from rest: a = -(1 - alpha) g after the first half step
    z, vz = run(tmp_path / "down", -1e-9, n, f"fix damp all damping/local {ALPHA}")
    a = -(1 - ALPHA) * G
    assert vz == pytest.approx(-1e-9 + a * t, rel=1e-9)
    assert z == pytest.approx(-1e-9 * t + 0.5 * a * t * t, rel=1e-9)


@pytest.mark.parametrize("damp,needle", [
    ("fix damp all damping/local 1.0", "0 <= alpha < 1"),
    ("fix damp all damping/local -0.1", "0 <= alpha < 1"),
    ("fix damp all damping/local 0.7 torque maybe", "'torque' expects 'yes' or 'no'"),
    ("fix damp all damping/local 0.7 spin yes", "unknown keyword 'spin'"),
    ("fix damp all damping/local", "damping/local alpha"),
])
def test_bad_input(tmp_path: Path, built, damp: str, needle: str) -> None:
    deck = tmp_path / "in.damp"
    deck.write_text(DECK.format(v0=1.0, dt=DT, n=1, damp=damp))
    proc = run_lmp(deck, tmp_path, np_ranks=0, check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "ERROR" in out and needle in out, out[-1500:]
