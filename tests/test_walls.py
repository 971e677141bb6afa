"""fix wall/gran with cohesion capillary/unsat: walls are dry (no bridge, no
capillary force with the wall), the particle-particle bridge is unaffected,
and nothing crashes."""
from __future__ import annotations

import numpy as np

from conftest import GRANULAR_PROLOGUE, ROOT, run_lmp
from unsatpost.readers import read_thermo


def test_wall_is_dry(tmp_path, built):
    run_lmp(ROOT / "tests" / "decks" / "wall_dry.in", tmp_path, 1)
    (block,) = read_thermo(tmp_path / "log.liggghts")
    # one bridge (between the two spheres, not with the floor), water conserved
    assert np.all(block["water[1]"] == 1)
    assert np.all(block["water[4]"] == block["water[4]"][0])
    assert np.all(block["water[7]"] == 0)


DRY_TYPES = GRANULAR_PROLOGUE + """region box block -4e-3 4e-3 -2e-3 2e-3 -2e-3 2e-3 units box
create_box 2 box
neighbor 1e-4 bin
fix m1 all property/global youngsModulus peratomtype 5.0e7 5.0e7
fix m2 all property/global poissonsRatio peratomtype 0.3 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.5 0.5 0.5 0.5
fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.5 0.5 0.5
fix w1 all property/global unsatSurfaceTension scalar 0.0728
fix w2 all property/global unsatContactAngle scalar 0
fix w3 all property/global unsatNeckRatio scalar 0.3
fix w5 all property/global unsatWettable peratomtype {wet}
pair_style gran model hertz tangential history cohesion capillary/unsat
pair_coeff * *
# a chain 1-1-2: the first pair is wettable, the second has a dry type
create_atoms 1 single -2.0e-3 0 0 units box
create_atoms 1 single 0 0 0 units box
create_atoms 2 single 2.0e-3 0 0 units box
set group all diameter 2.0005e-3 density 2650
timestep 1e-6
fix integr all nve/sphere
fix water all unsat/water wet yes
thermo_style custom step f_water[1]
thermo 1
run 0
"""


def test_dry_atom_types(tmp_path, built):
    """unsatWettable 1 0: pairs with a type-2 particle (a platen or membrane
    ball) are never wetted; with 1 1 both pairs hold a bridge."""
    for wet, bridges in (("1 0", 1), ("1 1", 2)):
        wd = tmp_path / wet.replace(" ", "_")
        wd.mkdir()
        (wd / "in.dry").write_text(DRY_TYPES.format(wet=wet))
        run_lmp(wd / "in.dry", wd, 0)
        (block,) = read_thermo(wd / "log.liggghts")
        assert block["water[1]"][-1] == bridges
