#!/usr/bin/env python3
"""A bridge table's interpolation error against the exact solver, cell by cell.

    python bench/table_survey.py TABLE --cells P V [P V ...] [--w-every K] [--jobs J] [--out survey.json]

Each ``P V`` pair selects (p, ln V) cells of the table (theta = 0): a cell
index, a comma list, ``all`` or ``even`` (every second).  In each cell, at
its centre, the kernel (``build/unsat-bridge --table``) is compared with
the solver (``unsatpost.young_laplace``) at every ``K``-th w interval's
midpoint and two u midpoints (``unsatpost.bridge_table.interpolation_errors``).
Prints a line per cell and the worst of each quantity with its cell;
writes the errors of every cell as JSON.  Used for docs/model.md Sec. 9's
survey of the shipped table:

    python bench/table_survey.py inputs/bridge_tables/exact_theta0.table \\
        --cells all 0,1,46,47,48,49,50 even 4,13,25,37,43 --out survey.json
"""
from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from functools import partial
from pathlib import Path
from typing import List, Optional, Tuple

from unsatpost import bridge_table as bt


def _select(spec: str, n: int, what: str) -> List[int]:
    """Cell indices 0 .. n - 1 from 'all', 'even' or a comma list."""
    if spec == "all":
        return list(range(n))
    if spec == "even":
        return list(range(0, n, 2))
    try:
        cells = [int(x) for x in spec.split(",")]
    except ValueError:
        raise SystemExit(f"--cells: {what} cells must be 'all', 'even' or comma-separated integers, got {spec!r}")
    if not all(0 <= c < n for c in cells):
        raise SystemExit(f"--cells: {what} cells run from 0 to {n - 1}, got {spec!r}")
    return cells


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("table", type=Path)
    ap.add_argument("--cells", nargs="+", required=True, metavar="P V", help="pairs of p and ln V cell selections")
    ap.add_argument("--w-every", type=int, default=1, help="sample every K-th w interval (default 1)")
    ap.add_argument("--jobs", type=int, default=2, help="processes (default 2)")
    ap.add_argument("--out", type=Path, default=None, help="JSON file of every cell's errors")
    a = ap.parse_args(argv)
    if len(a.cells) % 2:
        ap.error("--cells takes pairs: P V [P V ...]")
    t = bt.read(a.table)
    cells: List[Tuple[int, int]] = []
    for k in range(0, len(a.cells), 2):
        cells += [(i, j) for j in _select(a.cells[k + 1], t.lnv.n - 1, "ln V") for i in _select(a.cells[k], t.p.n - 1, "p")]
    errors = partial(bt.interpolation_errors, a.table.resolve(), w_every=a.w_every)
    res = {}
    with ProcessPoolExecutor(max_workers=a.jobs) as pool:
        for (i, j), (V, e) in zip(cells, pool.map(errors, *zip(*cells))):
            res[f"{i},{j}"] = dict(p_cell=i, v_cell=j, V=V, **e)
            print(f"cell ({i}, {j}) V {V:.3g}: " + ", ".join(f"{k} {v:.1e}" for k, v in e.items()), flush=True)
    print(f"worst of {len(res)} cells:")
    for k in bt.ERROR_KEYS:
        c = max(res.values(), key=lambda r: r[k])
        print(f"  {k}: {c[k]:.2e} in cell ({c['p_cell']}, {c['v_cell']}), V {c['V']:.3g}")
    if a.out:
        a.out.write_text(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
