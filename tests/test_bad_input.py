"""Bad input stops LIGGGHTS with an ERROR line that names the keyword
(issue 2, section 5): non-zero exit, no crash."""
from __future__ import annotations

import pytest

from conftest import GRANULAR_PROLOGUE, LMP, run_lmp

BASE = GRANULAR_PROLOGUE + """region box block -4e-3 4e-3 -2e-3 2e-3 -2e-3 2e-3 units box
create_box 1 box
neighbor 1e-4 bin
fix m1 all property/global youngsModulus peratomtype 5.0e7
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
{props}
pair_style gran model hertz tangential history{cohesion}
pair_coeff * *
create_atoms 1 single -1.001e-3 0 0 units box
create_atoms 1 single 1.001e-3 0 0 units box
set group all diameter 2e-3 density 2650
timestep 1e-6
fix integr all nve/sphere
{fix}
run 1
"""
GOOD = {
    "unsatSurfaceTension": "0.0728",
    "unsatContactAngle": "0",
    "unsatNeckRatio": "0.3",
}


def deck(tmp_path, props=None, drop=(), cohesion=" cohesion capillary/unsat", fix="fix water all unsat/water wet yes",
         nomap=False):
    p = dict(GOOD)
    p.update(props or {})
    kinds = {"unsatWettable": "peratomtype"}
    lines = [f"fix p_{k} all property/global {k} {kinds.get(k, 'scalar')} {v}" for k, v in p.items() if k not in drop]
    path = tmp_path / "in.bad"
    text = BASE.format(props="\n".join(lines), cohesion=cohesion, fix=fix)
    if nomap:
        text = text.replace("atom_modify map array\n", "")
    path.write_text(text)
    return path


CASES = [
    ("no_surface_tension", dict(drop=("unsatSurfaceTension",)), "unsatSurfaceTension"),
    ("negative_surface_tension", dict(props={"unsatSurfaceTension": "-0.07"}), "unsatSurfaceTension"),
    ("no_contact_angle", dict(drop=("unsatContactAngle",)), "unsatContactAngle"),
    ("contact_angle_90", dict(props={"unsatContactAngle": "90"}), "unsatContactAngle"),
    ("contact_angle_negative", dict(props={"unsatContactAngle": "-5"}), "unsatContactAngle"),
    ("neck_ratio_1", dict(props={"unsatNeckRatio": "1.0"}), "unsatNeckRatio"),
    ("neck_ratio_0", dict(props={"unsatNeckRatio": "0"}), "unsatNeckRatio"),
    ("no_water_amount", dict(drop=("unsatNeckRatio",)), "unsatNeckRatio"),
    ("both_water_amounts", dict(props={"unsatBridgeVolume": "1e-12"}), "unsatBridgeVolume"),
    ("negative_volume", dict(props={"unsatBridgeVolume": "-1e-12"}, drop=("unsatNeckRatio",)), "unsatBridgeVolume"),
    ("negative_formation_gap", dict(props={"unsatFormationGap": "-1e-6"}), "unsatFormationGap"),
    ("fix_unknown_keyword", dict(fix="fix water all unsat/water wet yes bogus 3"), "bogus"),
    ("fix_wet_value", dict(fix="fix water all unsat/water wet maybe"), "wet"),
    ("fix_wet_missing", dict(fix="fix water all unsat/water wet"), "wet"),
    ("fix_void_volume_negative", dict(fix="fix water all unsat/water void_volume -1"), "void_volume"),
    ("fix_void_volume_text", dict(fix="fix water all unsat/water void_volume abc"), "void_volume"),
    ("fix_void_volume_missing", dict(fix="fix water all unsat/water void_volume"), "void_volume"),
    ("fix_drift_warning_zero", dict(fix="fix water all unsat/water drift_warning 0"), "drift_warning"),
    ("fix_without_model", dict(cohesion=""), "capillary/unsat"),
    ("fix_clusters_negative", dict(fix="fix water all unsat/water clusters -1"), "clusters"),
    ("fix_clusters_fraction", dict(fix="fix water all unsat/water clusters 2.5"), "clusters"),
    ("fix_bonds_zero", dict(fix="fix water all unsat/water bonds 0"), "bonds"),
    ("fix_bonds_text", dict(fix="fix water all unsat/water bonds every"), "bonds"),
    ("max_bonds_too_small", dict(props={"unsatMaxBondsPerParticle": "2"}), "unsatMaxBondsPerParticle"),
    ("no_atom_map", dict(nomap=True), "atom_modify map"),
    ("rupture_lian_value", dict(cohesion=" cohesion capillary/unsat rupture_lian maybe"), "rupture_lian"),
    ("fix_sr_region_kind", dict(fix="fix water all unsat/water sr_region sphere 0 0 0 1"), "sr_region"),
    ("fix_sr_region_short", dict(fix="fix water all unsat/water sr_region block 0 1 0 1 0"), "sr_region"),
    ("fix_sr_region_inverted", dict(fix="fix water all unsat/water sr_region block 1 0 0 1 0 1"), "sr_region"),
    ("fix_sr_region_radius", dict(fix="fix water all unsat/water sr_region zcylinder 0 0 -1 0 1"), "sr_region"),
    ("fix_target_without_wet", dict(fix="fix water all unsat/water target_sr 0.3 void_volume 1e-6"), "target_sr"),
    ("fix_target_without_sr", dict(fix="fix water all unsat/water wet yes target_sr 0.3"), "target_sr"),
    ("fix_target_out_of_range", dict(fix="fix water all unsat/water wet yes target_sr 1.2 void_volume 1e-6"),
     "target_sr"),
    ("fix_target_unreachable", dict(fix="fix water all unsat/water wet yes target_sr 0.9 void_volume 1"),
     "target_sr"),
    ("wettable_value", dict(props={"unsatWettable": "2"}), "unsatWettable"),
    ("fix_sr_region_and_void", dict(fix="fix water all unsat/water void_volume 1 sr_region block 0 1 0 1 0 1"),
     "sr_region"),
    ("fix_sr_voxel_without_region", dict(fix="fix water all unsat/water sr_voxel 1e-5"), "sr_voxel"),
    ("fix_sr_voxel_zero", dict(fix="fix water all unsat/water sr_region block 0 1 0 1 0 1 sr_voxel 0"), "sr_voxel"),
    ("resolve_gap_negative", dict(cohesion=" cohesion capillary/unsat resolve_gap -1e-5"), "resolve_gap"),
    ("resolve_gap_large", dict(cohesion=" cohesion capillary/unsat resolve_gap 0.5"), "resolve_gap"),
    ("resolve_tol_negative", dict(cohesion=" cohesion capillary/unsat resolve_tol -1e-5"), "resolve_tol"),
    ("resolve_tol_large", dict(cohesion=" cohesion capillary/unsat resolve_tol 0.5"), "resolve_tol"),
    ("bulk_value", dict(cohesion=" cohesion capillary/unsat bulk maybe"), "bulk"),
    ("range_factor_too_small", dict(props={"unsatContactRangeFactor": "1.0", "unsatFormationGap": "1e-4"}),
     "unsatContactRangeFactor"),
]

# fix membrane/flexible and fix servo/haversine (issue 4): a good line each,
# then one keyword broken per case
MEM = ("fix mem all membrane/flexible cylinder 0 0 1e-3 -1e-3 1e-3 type 1 pressure 27.6e3 "
       "link_stiffness 300 ball_diameter 0.2e-3")
SERVO = "group top id 1\nfix servo top servo/haversine area 3e-6 height 2e-3 cycles 1 time_scale 0.001"
CASES += [
    ("membrane_missing_group", dict(fix=MEM.replace(" all ", " nosuchgroup ")), "fix group ID"),  # LIGGGHTS' own check
    ("membrane_pressure_negative", dict(fix=MEM.replace("pressure 27.6e3", "pressure -5")), "pressure"),
    ("membrane_pressure_zero", dict(fix=MEM.replace("pressure 27.6e3", "pressure 0")), "pressure"),
    ("membrane_pressure_missing", dict(fix=MEM.replace("pressure 27.6e3 ", "")), "pressure"),
    ("membrane_pressure_variable", dict(fix=MEM.replace("pressure 27.6e3", "pressure v_nosuch")), "pressure"),
    ("membrane_not_closed_box", dict(fix=MEM.replace("0 0 1e-3 -1e-3", "0 0 3e-3 -1e-3")), "membrane not closed"),
    ("membrane_not_closed_short", dict(fix=MEM.replace("-1e-3 1e-3", "0 0.1e-3")), "membrane not closed"),
    ("membrane_type", dict(fix=MEM.replace("type 1", "type 7")), "type"),
    ("membrane_cylinder", dict(fix=MEM.replace("cylinder 0 0 1e-3 -1e-3 1e-3", "cylinder 0 0 1e-3 1e-3 -1e-3")),
     "cylinder"),
    ("membrane_link_stiffness", dict(fix=MEM.replace("link_stiffness 300", "link_stiffness abc")),
     "link_stiffness"),
    ("servo_no_area", dict(fix=SERVO.replace("area 3e-6 ", "")), "area"),
    ("servo_height", dict(fix=SERVO.replace("height 2e-3", "height -1")), "height"),
    ("servo_empty_group", dict(fix=SERVO.replace("id 1", "id 99")), "empty"),
]


# one keyword appended to the good line: the error names that keyword (or the word given with it)
APPENDED = {
    "membrane": (MEM, ["attach_top nosuchgroup", "damping 1.5", "bogus 1", "link_stop 0.9", "stop_stiffness -1",
                       "stop_stiffness 1e12", "end_walls maybe", ("link_slack 0.5 link_stop 1.2", "link_stop"), "contacts maybe",
                       ("contacts membrane", "specimen GROUP"),
                       ("specimen all contacts membrane", "membrane's type")]),
    "servo": (SERVO, ["sequence 16", "custom contact 100", "vmax 1000", "t_load 0", "bogus 1", "peak_control maybe",
                      "max_strain 0", "strain_offset x", ("sequence 6 custom contact 1 cyclic 2", "custom")]),
}
CASES += [(f"{fix}_{k}_{text.split()[0]}", dict(fix=base + " " + text), needle)
          for fix, (base, items) in APPENDED.items()
          for k, (text, needle) in enumerate(i if isinstance(i, tuple) else (i, i.split()[0]) for i in items)]

@pytest.mark.parametrize("name,kw,needle", CASES, ids=[c[0] for c in CASES])
def test_bad_input_names_keyword(tmp_path, built, name, kw, needle):
    proc = run_lmp(deck(tmp_path, **kw), tmp_path, 0, check=False, timeout=60)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0, out[-2000:]
    assert 0 < proc.returncode < 128, f"crashed: exit {proc.returncode}\n{out[-2000:]}"
    errors = [l for l in out.splitlines() if l.startswith("ERROR")]
    assert errors, out[-2000:]
    assert needle in errors[0], errors[0]
    assert "Segmentation" not in out and "signal" not in out.lower()


def test_good_deck_runs(tmp_path, built):
    """The same deck with good values runs (so the cases above fail for their keyword)."""
    proc = run_lmp(deck(tmp_path), tmp_path, 0, check=False, timeout=60)
    assert proc.returncode == 0, proc.stdout[-2000:]


def test_help_lists_project_styles(built):
    import subprocess

    from conftest import mpi_env

    proc = subprocess.run([str(LMP), "-h"], capture_output=True, text=True, env=mpi_env(), timeout=60)
    assert "capillary/unsat" in proc.stdout and "unsat/water" in proc.stdout
    assert "membrane/flexible" in proc.stdout and "servo/haversine" in proc.stdout
    assert "Fix styles" in proc.stdout  # followed by the stock list
