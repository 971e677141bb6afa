"""The paper's contact law in LIGGGHTS (model hooke/pfc, docs/contact_law.md).

tests/decks/hooke_pfc.in puts three contacts at a set overlap with set
velocities and takes one step without an integrator; the forces LIGGGHTS
reports are compared with PFC's linear law worked out here from the radii,
densities and velocities of the deck (kn = E* pi min(R1,R2)^2 / (R1+R2),
E* pi R at a wall; ks = kn / (kn/ks); dashpots 2 beta sqrt(m_c k), normal
and shear; one shear increment w dt), to 1e-12 relative (round-off of a handful of operations).
Bad values stop the run with an ERROR naming the property.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from conftest import GRANULAR_PROLOGUE, ROOT, run_lmp

DECK = ROOT / "tests" / "decks" / "hooke_pfc.in"
DELTA, U, W, DT = 1e-5, 0.01, 0.02, 1e-7  # the deck's defaults


def mass(radius: float, rho: float) -> float:
    return 4.0 / 3.0 * math.pi * radius**3 * rho


def linear(E: float, kratio: float, beta: float, r1: float, r2: float | None, m1: float, m2: float | None,
           beta_s: float = 0.7):
    """(normal, tangential) force magnitudes of one contact after one step:
    r2 None is a wall.  PFC 5.0 linear model, deformability method."""
    if r2 is None:
        kn, mc = E * math.pi * r1, m1
    else:
        kn, mc = E * math.pi * min(r1, r2) ** 2 / (r1 + r2), m1 * m2 / (m1 + m2)
    ks = kn / kratio if kratio > 0 else 0.0
    fn = kn * DELTA + 2 * beta * math.sqrt(mc * kn) * U
    ft = ks * W * DT + 2 * beta_s * math.sqrt(mc * ks) * W
    return fn, ft


def expected(beta_s: float = 0.7) -> np.ndarray:
    fa = linear(6e6, 1.2, 0.7, 1e-3, 0.5e-3, mass(1e-3, 2690), mass(0.5e-3, 2690), beta_s)
    fb = linear(6e6, 0.0, 0.7, 0.5e-3, 0.5e-3, mass(0.5e-3, 2690), mass(0.5e-3, 1000), beta_s)
    fc = linear(6e6, 1.2, 0.7, 1e-3, None, mass(1e-3, 2690), None, beta_s)
    # atom 2 is pushed along +x and resists its sliding along +y; atom 4 along
    # +y, no shear force (kn/ks 0, no friction); atom 5 up, resisting +x
    return np.array([fa[0], -fa[1], 0.0, 0.0, fb[0], 0.0, -fc[1], 0.0, fc[0]])


@pytest.mark.parametrize("ranks", [0, 2])
def test_forces_match_the_linear_law(tmp_path: Path, built, ranks: int) -> None:
    run_lmp(DECK, tmp_path, np_ranks=ranks, variables={"out": tmp_path})
    got = np.loadtxt(tmp_path / "forces.txt")
    ref = expected()
    scale = np.abs(ref).max()
    np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12 * scale)
    # the membrane-like contact carries no shear force at all
    assert got[3] == 0.0 and got[5] == 0.0


def test_no_shear_damping_table_means_no_shear_dashpot(tmp_path: Path, built) -> None:
    deck = tmp_path / "in.noshear"
    deck.write_text("\n".join(l for l in DECK.read_text().splitlines() if "shearDampingRatio" not in l) + "\n")
    run_lmp(deck, tmp_path, np_ranks=0, variables={"out": tmp_path})
    got = np.loadtxt(tmp_path / "forces.txt")
    ref = expected(beta_s=0.0)
    np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())


def test_stiffness_does_not_grow_with_overlap(tmp_path: Path, built) -> None:
    """Linear, not Hertzian: twice the overlap, twice the elastic force
    (the dashpot part is the same at both overlaps)."""
    f = []
    for d in (1e-5, 2e-5):
        run_lmp(DECK, tmp_path / str(d), np_ranks=0, variables={"out": tmp_path / str(d), "delta": d, "u": 0, "w": 0})
        f.append(np.loadtxt(tmp_path / str(d) / "forces.txt"))
    np.testing.assert_allclose(f[1][[0, 4, 8]], 2 * f[0][[0, 4, 8]], rtol=1e-12)


BAD = [
    ("negative_modulus", {"E11": "-6e6"}, None, "effectiveModulus (types 1 1) expects"),
    ("zero_modulus", {"E22": "0"}, None, "effectiveModulus (types 2 2) expects"),
    ("asymmetric", {}, ("effectiveModulus peratomtypepair 2 ${E11} ${E12} ${E12} ${E22}",
                        "effectiveModulus peratomtypepair 2 ${E11} ${E12} 5e6 ${E22}"), "must be symmetric"),
    ("negative_ratio", {}, ("stiffnessRatio peratomtypepair 2 1.2 0 0 0", "stiffnessRatio peratomtypepair 2 -1 0 0 0"),
     "stiffnessRatio (types 1 1) expects"),
    ("negative_damping", {}, ("dampingRatio peratomtypepair 2 0.7 0.7 0.7 0.7",
                              "dampingRatio peratomtypepair 2 0.7 -0.7 -0.7 0.7"), "dampingRatio (types 1 2) expects"),
    ("negative_shear_damping", {}, ("shearDampingRatio peratomtypepair 2 0.7 0.7 0.7 0.7",
                                    "shearDampingRatio peratomtypepair 2 -1 0.7 0.7 0.7"), "shearDampingRatio (types 1 1)"),
    ("no_damping_table", {}, ("fix m3 all property/global dampingRatio peratomtypepair 2 0.7 0.7 0.7 0.7", ""),
     "needs 'fix ID all property/global dampingRatio peratomtypepair 2"),
    ("table_of_the_wrong_size", {}, ("effectiveModulus peratomtypepair 2 ${E11} ${E12} ${E12} ${E22}",
                                     "effectiveModulus peratomtypepair 1 ${E11}"),
     "needs 'fix ID all property/global effectiveModulus peratomtypepair 2"),
    ("no_modulus_table", {}, ("fix m1 all property/global effectiveModulus", "#"),
     "needs 'fix ID all property/global effectiveModulus peratomtypepair 2"),
    ("unknown_setting", {}, ("pair_style      gran model ${model} tangential history",
                             "pair_style      gran model ${model} tangential history limitForce maybe"), "limitForce"),
]


@pytest.mark.parametrize("name,variables,edit,needle", BAD, ids=[b[0] for b in BAD])
def test_bad_input_names_the_property(tmp_path: Path, built, name, variables, edit, needle) -> None:
    text = DECK.read_text()
    if edit:
        assert edit[0] in text
        text = text.replace(edit[0], edit[1])
    deck = tmp_path / "in.bad"
    deck.write_text(text)
    proc = run_lmp(deck, tmp_path, np_ranks=0, variables={"out": tmp_path, **variables}, check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0, out[-2000:]
    assert "ERROR" in out and needle in out, out[-2000:]
    assert "Segmentation" not in out and "signal" not in out.lower()


INCLUDE_DECK = GRANULAR_PROLOGUE + """region box block -1e-3 1e-3 -1e-3 1e-3 -1e-3 1e-3 units box
create_box 4 box
create_atoms 1 single -0.7e-3 -0.7e-3 0 units box
create_atoms 2 single 0.7e-3 -0.7e-3 0 units box
create_atoms 3 single -0.7e-3 0.7e-3 0 units box
create_atoms 4 single 0.7e-3 0.7e-3 0 units box
set group all diameter 0.2e-3 density 2690
variable Estar index 6e6
variable Estar_mem index 0.6e6
variable kratio index 1.2
variable beta index 0.7
variable beta_s index 0
variable E index 1e8
variable nu index 0.3
variable rest index 0.3
variable mu index 0.5
include ${contact_law}
pair_style gran model ${cmodel} tangential history
pair_coeff * *
run 0
print "LAW ${cmodel} ${pfc}"
"""


@pytest.mark.parametrize("contact,law", [("pfc", "LAW hooke/pfc 1"), ("hertz", "LAW hertz 0"), ("foo", None)])
def test_rig_decks_contact_law_include(tmp_path: Path, built, contact: str, law: str | None) -> None:
    """inputs/contact_law.in, which both rig decks include: each law sets a
    complete table for the four types (the pair style runs), a bad name
    stops the run after a line that names it and the choices."""
    deck = tmp_path / "in.law"
    deck.write_text(INCLUDE_DECK)
    proc = run_lmp(deck, tmp_path, np_ranks=0, variables={"contact": contact}, check=law is not None)
    out = proc.stdout + proc.stderr
    if law:
        assert law in out
    else:
        assert proc.returncode != 0 and "contact law: foo (expected pfc or hertz)" in out and "ERROR" in out
