#!/usr/bin/env python3
"""Issue 4's rig criteria on the output of one ``inputs/mr_test.in`` run
(a long run, not a test: e.g. the 20,000-grain specimen, docs/rig.md Sec. 8).

Reads ``cycles.txt`` (fix servo/haversine), ``history.txt`` (the deck's
per-step history) and ``final.dump`` (id type x y z radius ...) of DIR and
writes DIR/rig_check.json with, per cycle, the servo's peak and RMS errors
and inertial number (fix servo/haversine's own measures against the T307
target), the confining stress the specimen carries against the applied one
(after the ramp, from the history), and the membrane's free balls against
the platens' faces (the end walls of fix membrane/flexible: a free ball's
centre stays d/2 inside a face; the clamped end rings sit on the faces).

Usage: rig_check.py DIR [--pconf PA] [--t-ramp S]
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "post"))
from unsatpost.mr import read_cycles, read_history, HISTORY_COLUMNS  # noqa: E402
from unsatpost.readers import read_dump_custom  # noqa: E402

PEAK_TOL, RMS_TOL, CARRIED_TOL = 0.02, 0.05, 0.02  # issue 4: peak 2 %, RMS 5 %; carried stress 2 %


def faces_check(dump: Path) -> dict:
    """Membrane balls (type 4) against the platens' faces (types 2 and 3:
    bottom and top platen balls; face = mean centre height +- their radius)."""
    a = read_dump_custom(dump)[-1][1]
    typ, z, rad = a["type"], a["z"], a["radius"]
    z_bot = z[typ == 2].mean() + rad[typ == 2].max()
    z_top = z[typ == 3].mean() - rad[typ == 3].max()
    mem = typ == 4
    zm, d = z[mem], 2.0 * rad[mem].max()
    tol = 1e-5 * max(abs(z_top), abs(z_bot), d)  # two numbers each rounded to the dump's 6 significant digits
    on_face = (np.abs(zm - z_bot) < tol) | (np.abs(zm - z_top) < tol)  # the clamped end rings
    free = ~on_face
    past = int(np.sum(zm < z_bot - tol) + np.sum(zm > z_top + tol))
    inside = (zm[free] >= z_bot + 0.5 * d - tol) & (zm[free] <= z_top - 0.5 * d + tol)
    return {"membrane_balls": int(mem.sum()), "on_faces": int(on_face.sum()), "past_a_face": past,
            "free_within_d_half_of_a_face": int((~inside).sum()), "z_bottom_face_m": float(z_bot),
            "z_top_face_m": float(z_top), "ball_diameter_m": float(d)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir", type=Path)
    ap.add_argument("--pconf", type=float, default=27.6e3, help="applied confining pressure [Pa] (T307 seq 6-10)")
    ap.add_argument("--t-ramp", type=float, default=0.01, help="the deck's pressure ramp t_ramp [s]")
    args = ap.parse_args(argv)
    c = read_cycles(args.dir / "cycles.txt")
    h = read_history(args.dir / "history.txt")
    hc = {n: h[:, k] for k, n in enumerate(HISTORY_COLUMNS)}
    cycles = []
    for k in range(len(c)):
        sel = (hc["seq"] == c["seq"][k]) & (hc["cycle"] == c["cycle"][k])
        carried = hc["carried_confining_Pa"][sel] / args.pconf - 1
        cycles.append({"seq": int(c["seq"][k]), "cycle": int(c["cycle"][k]),
                       "q_max_Pa": c["q_max_Pa"][k], "q_target_max_Pa": c["q_target_max_Pa"][k],
                       "peak_err": c["peak_err"][k], "rms_err": c["rms_err"][k],
                       "inertial_max": c["inertial_max"][k], "Mr_MPa": c["Mr_Pa"][k] / 1e6,
                       "carried_rel_min": float(carried.min()), "carried_rel_max": float(carried.max())})
    after = hc["time_s"] > args.t_ramp
    carried = hc["carried_confining_Pa"][after] / args.pconf - 1
    faces = faces_check(args.dir / "final.dump")
    later = [r for r in cycles if r["cycle"] > 1]
    verdict = {
        "peak_within_2pct_after_cycle_1": all(abs(r["peak_err"]) < PEAK_TOL for r in later),
        "rms_below_5pct_after_cycle_1": all(r["rms_err"] < RMS_TOL for r in later),
        "carried_within_2pct_after_ramp": bool(np.all(np.abs(carried) < CARRIED_TOL)),
        "no_membrane_ball_past_a_face": faces["past_a_face"] == 0 and faces["free_within_d_half_of_a_face"] == 0,
    }
    out = {"dir": str(args.dir), "pconf_Pa": args.pconf, "cycles": cycles,
           "carried_rel_after_ramp": {"min": float(carried.min()), "max": float(carried.max())},
           "faces": faces, "verdict": verdict}
    (args.dir / "rig_check.json").write_text(json.dumps(out, indent=1))
    for r in cycles:
        print("seq {seq} cycle {cycle}: q_max {q_max_Pa:.0f} Pa (target {q_target_max_Pa:.0f}), peak {peak_err:+.4f},"
              " rms {rms_err:.4f}, inertial {inertial_max:.1e}, Mr {Mr_MPa:.2f} MPa,"
              " carried {carried_rel_min:+.4f}..{carried_rel_max:+.4f}".format(**r))
    print("carried after the ramp: {min:+.4f}..{max:+.4f}".format(**out["carried_rel_after_ramp"]))
    print("faces:", faces)
    print("verdict:", verdict)
    return 0 if all(verdict.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
