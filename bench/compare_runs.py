#!/usr/bin/env python3
"""Two main-job runs side by side: what a model option changes.

    python bench/compare_runs.py results_a results_b [--labels A B]

Reads each run's ``summary.json`` (``unsatpost report``) and prints a
Markdown table: Mr per saturation and deviator stress, the SWCC's air entry
and residual suction, where bulk water overtakes meniscus water, the Sr of
each neck ratio of the wetting series, and the wall time.  Used for the
sensitivity tables of docs/model.md (e.g. the rupture rule).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Dict, List, Optional


def _load(d: Path) -> Dict[str, object]:
    f = d / "summary.json"
    if not f.exists():
        raise SystemExit(f"{f}: missing (run the main job and its report first)")
    return json.loads(f.read_text())


def _fmt(v: Optional[float], nd: int = 3) -> str:
    return "-" if v is None else f"{v:.{nd}g}"


def _rel(a: Optional[float], b: Optional[float]) -> str:
    if a is None or b is None or a == 0:
        return "-"
    return f"{100.0 * (b - a) / abs(a):+.1f} %"


def rows(a: Dict[str, object], b: Dict[str, object]) -> List[List[str]]:
    out: List[List[str]] = []
    mr_a = {(round(r["Sr"]), r["sigma_d_kPa"]): r["Mr_MPa"] for r in a["mr"]}
    mr_b = {(round(r["Sr"]), r["sigma_d_kPa"]): r["Mr_MPa"] for r in b["mr"]}
    for key in sorted(set(mr_a) | set(mr_b)):
        va, vb = mr_a.get(key), mr_b.get(key)
        out.append([f"Mr at Sr {key[0]} %, sigma_d {key[1]:g} kPa [MPa]", _fmt(va), _fmt(vb), _rel(va, vb)])
    for k, label in (("air_entry_kPa", "SWCC air entry [kPa]"), ("residual_suction_kPa", "SWCC residual suction [kPa]")):
        va = ((a.get("swcc_fit") or {}).get("air_entry_and_residual") or {}).get(k)
        vb = ((b.get("swcc_fit") or {}).get("air_entry_and_residual") or {}).get(k)
        out.append([label, _fmt(va), _fmt(vb), _rel(va, vb)])
    va, vb = a.get("bulk_overtakes_meniscus_Sr"), b.get("bulk_overtakes_meniscus_Sr")
    out.append(["bulk overtakes meniscus water at Sr [%]", _fmt(va), _fmt(vb), _rel(va, vb)])
    sa = {r["N"]: r for r in a["swcc"]}
    sb = {r["N"]: r for r in b["swcc"]}
    for n in sorted(set(sa) & set(sb)):
        out.append([f"SWCC at N = {n:g}: Sr [%] / suction [kPa]",
                    f"{_fmt(sa[n].get('Sr'))} / {_fmt(sa[n].get('suction_kPa'))}",
                    f"{_fmt(sb[n].get('Sr'))} / {_fmt(sb[n].get('suction_kPa'))}", ""])
    va, vb = a.get("wall_seconds"), b.get("wall_seconds")
    out.append(["wall time [s]", _fmt(va, 4), _fmt(vb, 4), _rel(va, vb)])
    return out


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a", type=Path)
    ap.add_argument("b", type=Path)
    ap.add_argument("--labels", nargs=2, default=None)
    ns = ap.parse_args(argv)
    la, lb = ns.labels or (str(ns.a), str(ns.b))
    table = rows(_load(ns.a), _load(ns.b))
    print(f"| quantity | {la} | {lb} | change |")
    print("|---|---|---|---|")
    for r in table:
        print("| " + " | ".join(r) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
