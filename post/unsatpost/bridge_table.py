"""Tables of exact (Young-Laplace) bridges for the ``young-laplace`` bridge model.

A table holds, on a regular grid, the exact bridges of
:mod:`unsatpost.young_laplace` in dimensionless form (lengths in ``R2``,
the smaller radius; forces in ``gamma R2``; suction in ``gamma / R2``;
angles in radians):

- axes: contact angle ``theta``; ``p = sqrt(1 - q)`` with ``q = R2/R1`` in
  ``(0, 1]`` (nodes regular in p crowd towards equal spheres, where large
  bridges change fastest with q -- the rupture gap of V/R2^3 = 1 bends over
  Delta q ~ 0.05 next to q = 1 -- and every quantity is even in p, so the
  interpolation mirrors the nodes at p = 0 instead of clamping its
  stencil there); ``ln(V/R2^3)``;
  two gap coordinates, one for each side of contact (the lens of an
  overlap makes the bridges' second derivatives in h jump there): ``w``
  in ``[0, 1]`` for separated spheres, ``h = h_r x(w)`` with
  ``x = eps ((1 + 1/eps)^(1 - w^2) - 1)``, ``eps = kappa sqrt(V) / h_r``
  (:func:`unsatpost.young_laplace.gap_at`: ``w = 0`` at rupture, where
  every quantity varies as ``sqrt(h_r - h)``, so linearly in ``w``;
  ``w = 1`` at contact; nodes regular in ``ln(1 + x/eps)`` between, because
  the force falls from contact over gaps of about ``sqrt(V)``, far less
  than ``h_r`` for small bridges), and ``u`` in ``[0, 1]`` for overlapping
  ones, ``h = u h_min(V)`` with ``h_min(V) = -a sqrt(V) / sqrt(1 + (a/b)^2 V)``
  (the overlap the table reaches scales with the bridge's own size,
  ``sqrt(V)`` for the radius of its wetted caps, and tends to ``b`` for
  large bridges, smoothly in ``V``; a deeper overlap is read at ``h_min``);
- for each (theta, p, V): the rupture gap ``h_r``;
- for each (theta, p, V) and each w node, then each u node: the FIELDS
  force, suction, alpha1 (on the larger sphere), alpha2, neck (the
  narrowest section's radius).

File format (``docs/model.md`` Sec. 9): an ASCII header, then the data as
little-endian float64::

    unsat-bridge-table 3
    # comment lines
    axis theta LO HI N        (nodes LO + k (HI - LO) / (N - 1); one node: LO = HI)
    axis p LO HI N            (p = sqrt(1 - R2/R1), 0 <= LO, HI < 1)
    axis lnV LO HI N          (or, for theta, p and lnV: nodes NAME X0 X1 ..., rising)
    axis w 0 1 N
    axis u 0 1 N
    h_min A B
    w_map KAPPA
    fields force suction alpha1 alpha2 neck
    end_header
    <h_r: N_theta x N_p x N_lnV> <values: N_theta x N_p x N_lnV x (N_w + N_u) x 5>   (C order)

(Versions 1, with an axis regular in q, and 2, with ``h = h_r (1 - w^2)^2``
and ``h_min = -min(a sqrt(V), b)``, are no longer read.)

The C++ model reads it with ``unsat::BridgeTable``
(``src_ext/kernel/unsat_bridge_table.h``), which also interpolates; this
module makes and reads tables, it does not interpolate them.
"""
from __future__ import annotations

import json
import math
import subprocess
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterable, List, Optional, Tuple, Union

import numpy as np

from . import young_laplace as yl
from .readers import MalformedFileError

MAGIC = "unsat-bridge-table 3"
KAPPA = 0.25  # the default crowding scale of the w axis, eps = KAPPA sqrt(V) / h_r (docs/model.md Sec. 9)
AXES = ("theta", "p", "lnV", "w", "u")
PathLike = Union[str, Path]


@dataclass(frozen=True)
class Axis:
    """An axis: ``n`` nodes from ``lo`` to ``hi``, regular (one node: lo =
    hi), or at the rising ``values`` (:meth:`listed`; theta, p and lnV)."""

    name: str
    lo: float
    hi: float
    n: int
    values: Optional[Tuple[float, ...]] = None

    @classmethod
    def listed(cls, name: str, values: Iterable[float]) -> "Axis":
        """An axis at the given nodes (at least 2, rising).

        Raises
        ------
        ValueError
            For fewer than 2 values or values that do not rise.
        """
        v = tuple(float(x) for x in values)
        if len(v) < 2 or any(b <= a for a, b in zip(v, v[1:])):
            raise ValueError(f"axis {name}: listed nodes must be at least 2 rising values, got {list(v)}")
        return cls(name, v[0], v[-1], len(v), v)

    def nodes(self) -> np.ndarray:
        """The node values, as the C++ reader computes them."""
        if self.values is not None:
            return np.array(self.values)
        if self.n == 1:
            return np.array([self.lo])
        return np.array([self.lo + k * (self.hi - self.lo) / (self.n - 1) for k in range(self.n)])

    def header_line(self) -> str:
        """The axis' line in a table's header."""
        if self.values is not None:
            return f"nodes {self.name} " + " ".join(repr(x) for x in self.values)
        return f"axis {self.name} {self.lo!r} {self.hi!r} {self.n}"


@dataclass
class BridgeTable:
    """A table of exact bridges (module docstring)."""

    theta: Axis
    p: Axis  # p = sqrt(1 - q)
    lnv: Axis
    w: Axis
    u: Axis
    hmin_a: float
    hmin_b: float
    kappa: float  # the w axis' crowding scale (module docstring)
    h_r: np.ndarray  # (n_theta, n_p, n_lnV)
    values: np.ndarray  # (n_theta, n_p, n_lnV, n_w + n_u, 5)
    comments: Tuple[str, ...] = ()

    def q_nodes(self) -> np.ndarray:
        """The radius ratios q = R2/R1 of the p nodes (falling: p = 0 is q = 1)."""
        return q_of_p(self.p.nodes())

    def h_min(self, volume: float) -> float:
        """The smallest gap the table holds for this volume (V/R2^3)."""
        return h_min(volume, self.hmin_a, self.hmin_b)

    def gap_at(self, h_r: float, w: float, volume: float) -> float:
        """The gap of w node coordinate w for a bridge of this volume whose rupture gap is h_r."""
        return yl.gap_at(h_r, w, volume, self.kappa)


def p_axis(q_lo: float, q_hi: float, n: int) -> Axis:
    """The p axis (p = sqrt(1 - q)) holding radius ratios q_lo..q_hi in n nodes."""
    if not 0.0 < q_lo <= q_hi <= 1.0:
        raise ValueError(f"q = R2/R1 must lie in (0, 1], got {q_lo}..{q_hi}")
    return Axis("p", math.sqrt(1.0 - q_hi), math.sqrt(1.0 - q_lo), n)


def with_nodes(axis: Axis, extra: Iterable[float]) -> Axis:
    """The axis with more nodes (listed; the axis itself when there are none)."""
    extra = [float(x) for x in extra]
    if not extra:
        return axis
    return Axis.listed(axis.name, sorted(set(axis.nodes().tolist()) | set(extra)))


def q_of_p(p: np.ndarray) -> np.ndarray:
    """q = 1 - p^2."""
    return 1.0 - np.asarray(p) ** 2


def h_min(volume: float, a: float, b: float) -> float:
    """h_min(V) = -a sqrt(V) / sqrt(1 + (a/b)^2 V) [R2] (module docstring):
    -a sqrt(V) for small bridges, -b for large ones."""
    return -a * math.sqrt(volume) / math.sqrt(1.0 + (a / b) ** 2 * volume)


_Known = Optional[Tuple[np.ndarray, np.ndarray]]  # a slab's bridges already solved: h_r, values (NaN where not)


def _slab(args: Tuple[float, float, np.ndarray, np.ndarray, np.ndarray, float, float, float, _Known]) -> Tuple[np.ndarray, np.ndarray]:
    """One (theta, q) slab (q = 1 - p^2 of a p node): every volume, from
    the smallest up (each starts from the last one's bridge at h_min, the
    last u row); volumes whose bridges are known are taken as they are."""
    theta, q, lnvs, ws, us, a, b, kappa, known = args
    r = 1.0 / q
    h_r = np.empty(len(lnvs))
    vals = np.empty((len(lnvs), len(ws) + len(us), len(yl.FIELDS)))
    guess = None
    for i, lv in enumerate(lnvs):
        volume = math.exp(lv)
        if known is not None and not math.isnan(known[0][i]):
            h_r[i], vals[i] = known[0][i], known[1][i]
            guess = (vals[i, -1, yl.FIELDS.index("alpha2")], vals[i, -1, yl.FIELDS.index("suction")])
            continue
        try:
            h_r[i], vals[i, :len(ws)], vals[i, len(ws):], start = yl.branch(r, volume, theta, ws, us, h_min(volume, a, b),
                                                                            kappa, guess=guess)
        except (yl.NoExactBridge, ValueError) as exc:
            raise yl.NoExactBridge(f"theta = {math.degrees(theta):g} deg, R1/R2 = {r:g}, V/R2^3 = {volume:g}: {exc}") from None
        guess = (start.alpha2, start.suction)
    return h_r, vals


def _say(line: str) -> None:
    print(line, flush=True)


def make(theta: Axis, p: Axis, lnv: Axis, w: Axis, u: Axis, hmin_a: float = 0.1, hmin_b: float = 0.05,
         kappa: float = KAPPA, jobs: int = 1, progress: Optional[Callable[[str], None]] = _say) -> BridgeTable:
    """Solve every node of a table (one process per (theta, p) slab); ``p``
    from :func:`p_axis`.

    Raises
    ------
    ValueError
        For axes outside the model's range.
    NoExactBridge
        Naming the node, when the solver finds no bridge there.
    """
    if not (0.0 <= theta.lo <= theta.hi < 0.5 * math.pi):
        raise ValueError(f"theta must lie in [0, pi/2) rad, got {theta.lo}..{theta.hi}")
    if not (0.0 <= p.lo <= p.hi < 1.0):
        raise ValueError(f"p = sqrt(1 - R2/R1) must lie in [0, 1), got {p.lo}..{p.hi}")
    if not (w.values is None and u.values is None and w.lo == 0.0 and w.hi == 1.0 and w.n >= 4 and u.lo == 0.0
            and u.hi == 1.0 and u.n >= 4):
        raise ValueError("the w and u axes are regular from 0 to 1 with at least 4 nodes")
    if not (hmin_a > 0.0 and hmin_b > 0.0 and kappa > 0.0):
        raise ValueError(f"h_min's A, B and the w axis' kappa must be > 0, got {hmin_a}, {hmin_b}, {kappa}")
    if lnv.n < 4 or (p.n not in (1,) and p.n < 4) or (theta.n not in (1,) and theta.n < 4):
        raise ValueError("each axis needs 1 node (theta, p only) or at least 4 (cubic interpolation)")
    return _solve(theta, p, lnv, w, u, hmin_a, hmin_b, kappa, None, jobs, progress)


def _solve(theta: Axis, p: Axis, lnv: Axis, w: Axis, u: Axis, hmin_a: float, hmin_b: float, kappa: float,
           known: Optional[Tuple[np.ndarray, np.ndarray]], jobs: int,
           progress: Optional[Callable[[str], None]]) -> BridgeTable:
    """make() and extend(): every slab, taking the ``known`` bridges (h_r
    and values on the table's axes, NaN where unknown) as they are."""
    slabs = [(t, float(qq), lnv.nodes(), w.nodes(), u.nodes(), hmin_a, hmin_b, kappa,
              None if known is None else (known[0][i, j], known[1][i, j]))
             for i, t in enumerate(theta.nodes()) for j, qq in enumerate(q_of_p(p.nodes()))]
    h_r = np.empty((theta.n, p.n, lnv.n))
    vals = np.empty((theta.n, p.n, lnv.n, w.n + u.n, len(yl.FIELDS)))
    t0 = time.monotonic()
    with ProcessPoolExecutor(max_workers=max(1, jobs)) as pool:
        for k, (hr, v) in enumerate(pool.map(_slab, slabs)):
            h_r[k // p.n, k % p.n] = hr
            vals[k // p.n, k % p.n] = v
            if progress:
                done = k + 1
                rate = (time.monotonic() - t0) / done
                progress(f"bridge-table: slab {done}/{len(slabs)} (theta {math.degrees(slabs[k][0]):g} deg, "
                         f"q {slabs[k][1]:g}) done, {rate * (len(slabs) - done):.0f} s to go")
    return BridgeTable(theta, p, lnv, w, u, hmin_a, hmin_b, kappa, h_r, vals)


def _merge(name: str, new: Axis, old: Axis) -> List[int]:
    """The indices on ``new`` of every node of ``old`` (which it must hold, within 1e-12)."""
    nn, have = new.nodes(), old.nodes()
    where = [int(np.argmin(np.abs(nn - x))) for x in have]
    if any(abs(nn[k] - x) > 1e-12 * max(1.0, abs(x)) for k, x in zip(where, have)):
        raise ValueError(f"the new {name} axis must hold every {name} node of the old table ({', '.join(f'{x:.6g}' for x in have)})")
    return where


def extend(old: BridgeTable, lnv: Optional[Axis] = None, p: Optional[Axis] = None, jobs: int = 1,
           progress: Optional[Callable[[str], None]] = _say) -> BridgeTable:
    """The table ``old`` on a volume axis ``lnv`` and a p axis ``p`` (None:
    old's), each holding every node of old's (within 1e-12): old's bridges
    are kept, those of the new nodes solved as make() solves them (each
    volume from the bridge at h_min of the volume node below it; a new p
    node is a whole new slab).  Theta, w, u, h_min and the w map are old's.

    Raises
    ------
    ValueError
        If an axis lacks a node of old's, or has fewer than 4.
    NoExactBridge
        Naming the node, when the solver finds no bridge there.
    """
    lnv = old.lnv if lnv is None else lnv
    p = old.p if p is None else p
    if lnv.n < 4 or (p.n != 1 and p.n < 4) or not (0.0 <= p.lo and p.hi < 1.0):
        raise ValueError("the volume axis needs at least 4 nodes, the p axis 1 or at least 4, p = sqrt(1 - R2/R1) in [0, 1)")
    iv, ip = _merge("volume (ln V)", lnv, old.lnv), _merge("p", p, old.p)
    h_r = np.full((old.theta.n, p.n, lnv.n), np.nan)
    vals = np.full((old.theta.n, p.n, lnv.n) + old.values.shape[3:], np.nan)
    h_r[np.ix_(range(old.theta.n), ip, iv)] = old.h_r
    vals[np.ix_(range(old.theta.n), ip, iv)] = old.values
    t = _solve(old.theta, p, lnv, old.w, old.u, old.hmin_a, old.hmin_b, old.kappa, (h_r, vals), jobs, progress)
    t.comments = old.comments
    return t


def write(table: BridgeTable, path: PathLike, comments: Iterable[str] = ()) -> Path:
    """Write a table (module docstring's format)."""
    path = Path(path)
    lines = [MAGIC] + [f"# {c}" for c in list(table.comments) + list(comments)]
    lines += [ax.header_line() for ax in (table.theta, table.p, table.lnv, table.w, table.u)]
    lines += [f"h_min {table.hmin_a!r} {table.hmin_b!r}", f"w_map {table.kappa!r}", "fields " + " ".join(yl.FIELDS), "end_header"]
    with open(path, "wb") as fh:
        fh.write(("\n".join(lines) + "\n").encode("ascii"))
        fh.write(np.ascontiguousarray(table.h_r, dtype="<f8").tobytes())
        fh.write(np.ascontiguousarray(table.values, dtype="<f8").tobytes())
    return path


def read(path: PathLike) -> BridgeTable:
    """Read a table.

    Raises
    ------
    MalformedFileError
        With the file and line of the first problem (or line 0 for the data).
    """
    path = Path(path)
    raw = path.read_bytes()
    end = raw.find(b"end_header\n")
    for old, what in ((b"1", "nodes regular in q"), (b"2", "the gap map h = h_r (1 - w^2)^2")):
        if raw.startswith(b"unsat-bridge-table " + old + b"\n"):
            raise MalformedFileError(path, 1, f"a version {old.decode()} bridge table ({what}): make it again with "
                                              f"'unsatpost bridge-table' ({MAGIC})")
    if not raw.startswith(MAGIC.encode()) or end < 0:
        raise MalformedFileError(path, 1, f"not a bridge table (expected a first line '{MAGIC}' and an 'end_header' line)")
    head = raw[:end].decode("ascii", errors="replace").splitlines()
    axes: dict = {}
    hmin: Optional[Tuple[float, float]] = None
    kappa: Optional[float] = None
    comments: List[str] = []
    for lineno, line in enumerate(head[1:], 2):
        parts = line.split()
        if not parts:
            continue
        if parts[0] == "#" or line.startswith("#"):
            comments.append(line[1:].strip())
        elif parts[0] == "axis" and len(parts) == 5 and parts[1] in AXES:
            try:
                axes[parts[1]] = Axis(parts[1], float(parts[2]), float(parts[3]), int(parts[4]))
            except ValueError:
                raise MalformedFileError(path, lineno, f"axis expects 'axis NAME LO HI N', got {line!r}") from None
        elif parts[0] == "nodes" and len(parts) >= 3 and parts[1] in AXES[:3]:
            try:
                axes[parts[1]] = Axis.listed(parts[1], (float(x) for x in parts[2:]))
            except ValueError:
                raise MalformedFileError(path, lineno, f"nodes expects 'nodes NAME X0 X1 ...' with rising values, "
                                                       f"got {line!r}") from None
        elif parts[0] == "h_min" and len(parts) == 3:
            try:
                hmin = (float(parts[1]), float(parts[2]))
            except ValueError:
                raise MalformedFileError(path, lineno, f"h_min expects 'h_min A B', got {line!r}") from None
        elif parts[0] == "w_map" and len(parts) == 2:
            try:
                kappa = float(parts[1])
            except ValueError:
                raise MalformedFileError(path, lineno, f"w_map expects 'w_map KAPPA', got {line!r}") from None
        elif parts[0] == "fields":
            if tuple(parts[1:]) != yl.FIELDS:
                raise MalformedFileError(path, lineno, f"fields must be {' '.join(yl.FIELDS)}, got {line!r}")
        else:
            raise MalformedFileError(path, lineno, f"unexpected header line {line!r}")
    missing = [a for a in AXES if a not in axes]
    missing += [] if hmin else ["h_min"]
    missing += [] if kappa is not None else ["w_map"]
    if missing:
        raise MalformedFileError(path, len(head), f"header lacks {', '.join(missing)}")
    shape = (axes["theta"].n, axes["p"].n, axes["lnV"].n)
    data = np.frombuffer(raw[end + len(b"end_header\n"):], dtype="<f8")
    nwu = axes["w"].n + axes["u"].n
    want = int(np.prod(shape)) * (1 + nwu * len(yl.FIELDS))
    if data.size != want:
        raise MalformedFileError(path, 0, f"data holds {data.size} numbers, the header's axes need {want}")
    n_hr = int(np.prod(shape))
    return BridgeTable(axes["theta"], axes["p"], axes["lnV"], axes["w"], axes["u"], hmin[0], hmin[1], kappa,
                       data[:n_hr].reshape(shape).copy(),
                       data[n_hr:].reshape(shape + (nwu, len(yl.FIELDS))).copy(), tuple(comments))


ERROR_KEYS = ("rupture_gap", "force", "suction", "suction_of_1/Y", "alpha", "neck")


def kernel_bridge(path: PathLike, q: float, volume: float, h: float, calculator: Optional[Path] = None) -> dict:
    """The C++ kernel's bridge read from table ``path`` (``unsat-bridge
    --table``; R2 = 1, gamma = 1, theta = 0): its ``young_laplace`` object."""
    from .locate import executable

    out = subprocess.run([str(executable("unsat-bridge", calculator)), "--r1", repr(1.0 / float(q)), "--r2", "1",
                          "--gap", repr(float(h)), "--volume", repr(float(volume)), "--theta", "0", "--gamma", "1",
                          "--table", str(path)], capture_output=True, text=True, check=True).stdout
    return json.loads(out)["young_laplace"]


def interpolation_errors(path: PathLike, p_cell: int, v_cell: int, w_every: int = 1,
                         calculator: Optional[Path] = None) -> Tuple[float, dict]:
    """The worst errors of the kernel's interpolation of table ``path``
    (theta = 0) against the solver in one (p, ln V) cell, at its centre
    (halfway between the p and ln V nodes): at the midpoint of every
    ``w_every``-th w interval (rupture to contact, compared at the same w
    of the table's rupture gap) and of the first and last u intervals.

    Returns the cell's V/R2^3 and the relative errors (ERROR_KEYS): the
    rupture gap, force, half-filling angles (the worse of the two), neck;
    the suction over gamma (1/R_a + 1/Y), 1/R_a = |s/gamma + 1/Y| (the
    exact meridian's curvature at the neck), and over gamma/Y alone
    (docs/model.md Sec. 9).
    """
    t = read(path)
    pn, vn, wn, un = t.p.nodes(), t.lnv.nodes(), t.w.nodes(), t.u.nodes()
    q, volume = 1.0 - (0.5 * (pn[p_cell] + pn[p_cell + 1])) ** 2, math.exp(0.5 * (vn[v_cell] + vn[v_cell + 1]))
    ws = 0.5 * (wn[:-1] + wn[1:])[::w_every]
    us = np.array([0.5 * (un[k] + un[k + 1]) for k in (0, len(un) - 2)])
    hm = t.h_min(volume)
    h_r, ref_w, ref_u, _ = yl.branch(1.0 / q, volume, 0.0, ws, us, hm, t.kappa)
    tab_hr = kernel_bridge(path, q, volume, 0.0, calculator)["rupture_gap"]
    e = dict.fromkeys(ERROR_KEYS, 0.0)
    e["rupture_gap"] = abs(tab_hr / h_r - 1)
    gaps = [t.gap_at(tab_hr, float(w), volume) for w in ws] + [yl.overlap_at(hm, float(u)) for u in us]
    for h, (F, s, a1, a2, neck) in zip(gaps, np.vstack([ref_w, ref_u])):
        b = kernel_bridge(path, q, volume, h, calculator)
        if not b["exists"]:
            raise RuntimeError(f"{path}: no bridge read at q {q:.6g}, V {volume:.6g}, h {h:.6g}, inside the table")
        e["force"] = max(e["force"], abs(b["force"] / F - 1))
        e["suction"] = max(e["suction"], abs(b["suction"] - s) / (abs(s + 1.0 / neck) + 1.0 / neck))
        e["suction_of_1/Y"] = max(e["suction_of_1/Y"], abs(b["suction"] - s) * neck)
        e["alpha"] = max(e["alpha"], abs(math.radians(b["filling_angle_1"]) / a1 - 1),
                         abs(math.radians(b["filling_angle_2"]) / a2 - 1))
        e["neck"] = max(e["neck"], abs(b["neck_radius"] / neck - 1))
    return volume, e
