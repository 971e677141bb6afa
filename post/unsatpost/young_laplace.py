"""The exact (Young-Laplace) liquid bridge between two spheres.

The toroidal bridge of the paper (``src_ext/kernel/unsat_bridge.h``) is an
approximation: its meridian is a circle.  This module solves the meniscus
exactly: the axisymmetric Young-Laplace equation between two spheres of
radii ``R1 >= R2`` at surface gap ``h`` (``h < 0``: overlap), contact angle
``theta``, for a given water volume ``V``, without gravity (the grains are
far below the capillary length).  It is the offline solver behind the
tables of the ``young-laplace`` bridge model (``unsatpost bridge-table``);
the equations and the checks are in ``docs/model.md``, Sec. "Exact bridge".

Everything here is dimensionless: lengths in units of ``R2`` (the smaller
sphere), pressures in ``gamma / R2``, forces in ``gamma R2``, volumes in
``R2^3``; angles in radians.

The meridian is followed by arc length ``s`` from the contact line on the
smaller sphere (sphere 2, centre at ``x = -1``, its surface nearest to
sphere 1 at ``x = 0``) towards sphere 1 (centre at ``x = h + r``,
``r = R1/R2``) [O75, L93]::

    dx/ds = cos(phi),  dy/ds = sin(phi),
    dphi/ds = cos(phi) / y + s_c                      (Young-Laplace)

with ``phi`` the meridian's angle to the axis, ``y`` its distance from the
axis and ``s_c = (p_gas - p_liquid) R2 / gamma`` the dimensionless suction
(> 0: the water is in tension).  At the contact line on sphere i at
half-filling angle ``alpha_i`` the meridian meets the sphere at the contact
angle: ``phi = alpha_2 + theta - pi/2`` on sphere 2 and
``phi = pi/2 - alpha_1 - theta`` on sphere 1.  The axial force the bridge
pulls the spheres together with,

    F = 2 pi y cos(phi) + pi y^2 s_c,

is the same at every section of an exact bridge (it is a first integral of
the equation); at the neck (``phi = 0``) it is the gorge force, at a
contact line the boundary force of the paper.  References: [O75] Orr,
Scriven & Rivas (1975) J. Fluid Mech. 67:723; [L93] Lian, Thornton & Adams
(1993) J. Colloid Interface Sci. 161:138; [W00] Willett et al. (2000)
Langmuir 16:9396.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Dict, List, Optional, Tuple

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, minimize_scalar

# integration tolerances: the bridge's force identity (neck = contact lines)
# and its volume hold to ~1e-11 relative with these (tests/post/test_young_laplace.py)
RTOL = 1e-12
ATOL = 1e-14


class NoExactBridge(ValueError):
    """No stable exact bridge holds this volume at this gap (past rupture,
    or outside the pendular range)."""


@dataclass(frozen=True)
class ExactBridge:
    """One exact bridge, dimensionless (module docstring).

    Attributes
    ----------
    r, h, theta : float
        Radius ratio R1/R2 >= 1, gap h/R2, contact angle [rad].
    volume : float
        Water volume V/R2^3.
    suction : float
        s_c = (p_gas - p_liquid) R2 / gamma (> 0 for water in tension).
    alpha1, alpha2 : float
        Half-filling angles on sphere 1 (R1) and sphere 2 (R2) [rad].
    neck : float
        The meridian's smallest distance from the axis between the contact
        lines, divided by R2: the neck radius, or for a convex bridge
        (no neck) the smaller contact-line radius.
    force_neck, force_1, force_2 : float
        The attractive axial force F/(gamma R2) at that narrowest section
        and at the contact lines on sphere 1 and 2 (all equal for an exact
        bridge; their spread measures the integration error).
    """

    r: float
    h: float
    theta: float
    volume: float
    suction: float
    alpha1: float
    alpha2: float
    neck: float
    force_neck: float
    force_1: float
    force_2: float

    @property
    def force(self) -> float:
        """The bridge's force F/(gamma R2) (at the contact line on sphere 1)."""
        return self.force_1

    def as_dict(self) -> Dict[str, float]:
        """The fields and the force, for JSON."""
        d = asdict(self)
        d["force"] = self.force
        return d


def _force(y: float, phi: float, sc: float) -> float:
    """Axial force across the section at (y, phi) [O75; L93 eq. 7]: surface
    tension along the meridian plus the pressure deficit on the section."""
    return 2.0 * math.pi * y * math.cos(phi) + math.pi * y * y * sc


def _cap(a: float, radius: float) -> float:
    """Volume of a spherical cap of height a on a sphere of this radius."""
    return math.pi * a * a * (3.0 * radius - a) / 3.0


def _lens(r: float, h: float) -> float:
    """Volume of the intersection of spheres of radii 1 and r whose surfaces
    overlap by -h (0 for h >= 0)."""
    if h >= 0.0:
        return 0.0
    d = 1.0 + r + h
    return math.pi * (1.0 + r - d) ** 2 * (d * d + 2.0 * d * (1.0 + r) - 3.0 * (1.0 - r) ** 2) / (12.0 * d)


@dataclass(frozen=True)
class _Shot:
    h: float
    volume: float
    alpha1: float
    neck: float
    force_neck: float
    force_1: float
    force_2: float


def shoot(r: float, theta: float, alpha2: float, suction: float) -> Optional[_Shot]:
    """Follow the meridian from the contact line on sphere 2 at half-filling
    angle alpha2 with this suction until it meets a sphere of radius r at the
    contact angle theta (the first such point with 0 < alpha1 < pi/2).

    Returns the gap that sphere must be at, the volume and the forces, or
    None when the meridian pinches off or turns away first.
    """
    sc = suction
    x0 = -1.0 + math.cos(alpha2)
    y0 = math.sin(alpha2)
    phi0 = alpha2 + theta - 0.5 * math.pi

    def rhs(_s: float, u: np.ndarray) -> Tuple[float, float, float, float]:
        _x, y, phi, _v = u
        return (math.cos(phi), math.sin(phi), math.cos(phi) / y + sc, math.pi * y * y * math.cos(phi))

    def meets_sphere1(_s: float, u: np.ndarray) -> float:
        # r sin(alpha1) - y with alpha1 = pi/2 - theta - phi, while alpha1 < pi/2
        _x, y, phi, _v = u
        return r * math.cos(theta + phi) - y if theta + phi > 0.0 else r - y

    meets_sphere1.terminal = True  # type: ignore[attr-defined]
    meets_sphere1.direction = -1  # type: ignore[attr-defined]

    def pinches(_s: float, u: np.ndarray) -> float:
        return u[1] - 1e-6

    pinches.terminal = True  # type: ignore[attr-defined]

    def turns_back(_s: float, u: np.ndarray) -> float:  # alpha1 would pass pi/2 + a margin: no pendular bridge
        return math.pi - (u[2] + theta)

    turns_back.terminal = True  # type: ignore[attr-defined]

    def loops(_s: float, u: np.ndarray) -> float:  # heads straight back to sphere 2: a nodoid's loop, no pendular bridge
        return u[2] + math.pi

    loops.terminal = True  # type: ignore[attr-defined]
    loops.direction = -1  # type: ignore[attr-defined]

    def neck(_s: float, u: np.ndarray) -> float:
        return u[2]

    neck.direction = 1  # type: ignore[attr-defined]

    # a pendular meridian meets sphere 1 within a few radii of sphere 2; one
    # that has not by then winds on (an unduloid) and is no bridge
    s_max = 3.0 * (1.0 + y0)
    sol = solve_ivp(rhs, (0.0, s_max), [x0, y0, phi0, 0.0], method="DOP853", rtol=RTOL, atol=ATOL,
                    events=(meets_sphere1, pinches, turns_back, neck, loops))
    if sol.status != 1 or len(sol.t_events[0]) == 0:
        return None
    x, y, phi, vint = sol.y_events[0][0]
    alpha1 = 0.5 * math.pi - theta - phi
    if not 0.0 < alpha1 < 0.5 * math.pi:
        return None
    x1 = x + r * math.cos(alpha1)  # sphere 1's centre
    h = x1 - r
    if h <= -1.0:  # sphere 1 would swallow half of sphere 2: no bridge geometry
        return None
    volume = vint - _cap(1.0 - math.cos(alpha2), 1.0) - _cap(r * (1.0 - math.cos(alpha1)), r) + _lens(r, h)
    if len(sol.t_events[3]):  # a neck (phi = 0) between the contact lines
        yn = float(sol.y_events[3][0][1])
        fn = _force(yn, 0.0, sc)
    else:  # a convex bridge: its narrowest section is a contact line
        yn, fn = (y0, _force(y0, phi0, sc)) if y0 < y else (y, _force(y, phi, sc))
    return _Shot(h=h, volume=volume, alpha1=alpha1, neck=yn, force_neck=fn, force_1=_force(y, phi, sc),
                 force_2=_force(y0, phi0, sc))


def _check(r: float, theta: float) -> None:
    if not (math.isfinite(r) and r >= 1.0):
        raise ValueError(f"radius ratio R1/R2 must be >= 1, got {r}")
    if not (0.0 <= theta < 0.5 * math.pi):
        raise ValueError(f"contact angle must be in [0, pi/2) rad, got {theta}")


def _initial_guess(r: float, h: float, volume: float, theta: float) -> Tuple[float, float]:
    """(alpha2, suction) of the toroidal bridge, from the project's kernel."""
    from .bridge import bridge  # the C++ kernel through unsat-bridge

    b = bridge(r, 1.0, h, volume=volume, theta_deg=math.degrees(theta), gamma=1.0)
    if not b.get("exists"):
        raise NoExactBridge(f"no toroidal bridge to start from at h = {h}, V = {volume}")
    return math.radians(b["filling_angle_2"]), b["suction"]


def solve(r: float, h: float, volume: float, theta: float = 0.0,
          guess: Optional[Tuple[float, float]] = None, tol: float = 1e-12) -> ExactBridge:
    """The exact bridge holding ``volume`` at gap ``h``.

    Newton's method on (alpha2, suction) for the two conditions "the meridian
    meets sphere 1 at gap h" and "it holds the volume", with a
    finite-difference Jacobian.  Without ``guess`` the stable bridge is
    followed from contact (where it starts from the toroidal bridge of the
    project's kernel) out to h in steps of 0.05 V^(1/3): the unstable
    partner (a thinner neck) also solves the two conditions at large gaps.

    Parameters
    ----------
    r : float
        R1/R2 >= 1.
    h : float
        Gap h/R2 (negative: overlap).
    volume : float
        V/R2^3 > 0.
    theta : float
        Contact angle [rad], 0 <= theta < pi/2.
    guess : (float, float), optional
        (alpha2, suction) to start from (for example a neighbouring table node).
    tol : float
        Relative tolerance on gap and volume.

    Raises
    ------
    NoExactBridge
        When Newton's method does not converge to a bridge (past rupture).
    """
    _check(r, theta)
    if not volume > 0.0:
        raise ValueError(f"volume must be > 0, got {volume}")
    if guess is None:  # follow the stable branch from contact (the toroidal bridge there) to h
        h0 = min(h, 0.0)
        b = _newton(r, h0, volume, theta, _initial_guess(r, h0, volume, theta), tol)
        n = int(math.ceil((h - h0) / (0.05 * volume ** (1.0 / 3.0))))
        for k in range(1, n + 1):
            hk = h if k == n else h0 + (h - h0) * k / n
            try:
                b = _newton(r, hk, volume, theta, (b.alpha2, b.suction), tol)
            except NoExactBridge as exc:
                raise NoExactBridge(f"no exact bridge of volume V/R2^3 = {volume:.6g} at gap h/R2 = {h:.6g}: "
                                    f"the stable bridge ruptures before h/R2 = {hk:.6g} ({exc})") from None
        return b
    return _newton(r, h, volume, theta, guess, tol)


def _newton(r: float, h: float, volume: float, theta: float, guess: Tuple[float, float], tol: float) -> ExactBridge:
    a, sc = guess
    hs = max(abs(h), 0.01 * volume ** (1.0 / 3.0))  # gap residual scale

    def residual(a_: float, sc_: float) -> Optional[np.ndarray]:
        shot = shoot(r, theta, a_, sc_)
        if shot is None:
            return None
        return np.array([(shot.h - h) / hs, shot.volume / volume - 1.0])

    stalled = False
    for _ in range(60):
        f = residual(a, sc)
        if f is None:
            raise NoExactBridge(f"the meridian does not reach sphere 1 (h = {h}, V = {volume})")
        if max(abs(f)) < tol or (stalled and max(abs(f)) < 1e-10):  # converged, or at the round-off floor
            shot = shoot(r, theta, a, sc)
            assert shot is not None
            return ExactBridge(r=r, h=h, theta=theta, volume=float(shot.volume), suction=float(sc),
                               alpha1=float(shot.alpha1), alpha2=float(a), neck=float(shot.neck),
                               force_neck=float(shot.force_neck), force_1=float(shot.force_1),
                               force_2=float(shot.force_2))
        da, dsc = 1e-7 * max(a, 1e-3), 1e-7 * max(abs(sc), 1.0)
        fa, fs = residual(a + da, sc), residual(a, sc + dsc)
        if fa is None or fs is None:
            raise NoExactBridge(f"no bridge near alpha2 = {a}, suction = {sc} (h = {h}, V = {volume})")
        jac = np.column_stack([(fa - f) / da, (fs - f) / dsc])
        try:
            step = np.linalg.solve(jac, -f)
        except np.linalg.LinAlgError:
            raise NoExactBridge(f"singular Jacobian at h = {h}, V = {volume} (at rupture)") from None
        lam = 1.0  # damped: keep 0 < alpha2 < pi/2 and a reachable meridian
        while lam > 1e-4:
            an, sn = a + lam * step[0], sc + lam * step[1]
            if 0.0 < an < 0.5 * math.pi:
                fn = residual(an, sn)
                if fn is not None and max(abs(fn)) < max(abs(f)):
                    break
            lam *= 0.5
        else:
            if max(abs(f)) < 1e-10:
                stalled = True
                continue
            raise NoExactBridge(f"Newton's method stalled at h = {h}, V = {volume} (past rupture?)")
        a, sc = an, sn
    raise NoExactBridge(f"Newton's method did not converge at h = {h}, V = {volume}")


def _alpha_at(r: float, theta: float, volume: float, sc: float, near: Optional[float] = None) -> float:
    """The half-filling angle alpha2 on sphere 2 of the bridge with this
    suction that holds ``volume``: the first crossing as alpha2 grows, on a
    bracket found by stepping alpha2 up from ``near`` (3 % steps) or from
    0.01 rad (25 % steps), then Brent's root.  Steps whose meridian does not
    meet sphere 1 at the contact angle (it can at larger alpha2) are passed
    over."""

    def dv(a: float) -> Optional[float]:
        shot = shoot(r, theta, a, sc)
        return None if shot is None else float(shot.volume) - volume

    top = 0.5 * math.pi - theta
    a = 1e-2 if near is None else 0.97 * near
    factor = 1.25 if near is None else 1.03
    lo: Optional[float] = None
    while True:
        v = dv(a)
        if v is not None and v > 0.0:
            if lo is not None:
                break
            if near is None:
                raise NoExactBridge(f"volume {volume} below the smallest bridge at suction {sc}")
            return _alpha_at(r, theta, volume, sc)
        if v is not None:
            lo = a
        if a >= top:
            raise NoExactBridge(f"no pendular bridge holds {volume} at suction {sc}")
        a = min(a * factor, top)

    def dv_strict(x: float) -> float:
        v = dv(x)
        if v is None:
            raise NoExactBridge(f"no meridian at alpha2 = {x}, suction = {sc}")
        return v

    return brentq(dv_strict, lo, a, xtol=1e-15, rtol=1e-15)


FOLD_CHECK = 1e-7  # _is_fold's reach beyond a fold, relative to its gap


def _is_fold(r: float, volume: float, theta: float, top: ExactBridge) -> bool:
    """No bridge of this volume a little beyond ``top``'s gap (FOLD_CHECK
    relative): ``top`` is the end of the branch, not a point short of it.
    Near rupture a bridge varies as sqrt(h_r - h), so a fold found short by
    delta h_r errs by about sqrt(delta) there: the check must reach far
    less than the tables' 1e-4 (a search that stopped 9e-5 short, which a
    check at 1e-4 let pass, erred by 1e-2 in the force)."""
    try:
        _newton(r, top.h * (1.0 + FOLD_CHECK), volume, theta, (top.alpha2, top.suction), 1e-12)
    except NoExactBridge:
        return True
    return False


def _near_fold(r: float, volume: float, theta: float, start: ExactBridge) -> Tuple[ExactBridge, ExactBridge]:
    """The stable branch through ``start`` followed by natural continuation
    in the gap (Newton from the last bridge, steps of 0.02 V^(1/3), a
    quarter of the step where Newton fails) until a step of 1e-3 V^(1/3)
    fails: the last two bridges, the last within that of the fold.  The
    gap is the one parameter monotone along the whole stable branch (its
    suction and half-filling angles need not be: for V/R2^3 of order 0.1
    and above the suction first rises as the spheres separate)."""
    prev, b, dh = start, start, 0.02 * volume ** (1.0 / 3.0)
    while dh >= 1e-3 * volume ** (1.0 / 3.0):
        try:
            prev, b = b, _newton(r, b.h + dh, volume, theta, (b.alpha2, b.suction), 1e-12)
        except NoExactBridge:
            dh *= 0.25
    return prev, b


def fold(r: float, volume: float, theta: float, start: ExactBridge) -> ExactBridge:
    """The bridge at rupture: where the stable branch through ``start``
    (a bridge of this volume) folds onto the unstable one, i.e. the largest
    gap at which a bridge holds the volume [L93 Sec. 4].

    Along the bridges of one volume, parameterised by the suction, the gap
    rises to a maximum and falls again where the suction falls
    monotonically through the fold: the maximum is bracketed by stepping the
    suction down and found by Brent's bounded search, from ``start``.  Where
    that search does not end at the fold (no bridge may exist FOLD_CHECK
    beyond it: the suction of large bridges first rises along the branch), the
    branch is followed in the gap to next to the fold first
    (:func:`_near_fold`) and the search made from there.

    Raises
    ------
    NoExactBridge
        If neither search ends at the fold.
    """
    try:
        top = _fold_by_suction(r, volume, theta, start)
        if _is_fold(r, volume, theta, top):
            return top
    except NoExactBridge:
        pass
    prev, last = _near_fold(r, volume, theta, start)
    if not last.suction < prev.suction:
        raise NoExactBridge(f"the suction does not fall next to the fold (V = {volume}, r = {r}, h = {last.h})")
    # the first suction step: that of the last step in the gap, so that it
    # stays on the stable side of the fold
    top = _fold_by_suction(r, volume, theta, last, prev.suction - last.suction)
    if not _is_fold(r, volume, theta, top):
        raise NoExactBridge(f"the rupture search stopped short of the fold (h_r = {top.h}, V = {volume}, r = {r})")
    return top


def _fold_by_suction(r: float, volume: float, theta: float, start: ExactBridge,
                     step: Optional[float] = None) -> ExactBridge:
    """:func:`fold`'s search along the suction from ``start``, the first
    step ``step`` (default 5 % of the suction, at least 0.05)."""
    near = {"a": start.alpha2}
    best: Dict[str, object] = {"h": -math.inf}
    failed: List[float] = []

    def gap(sc: float) -> float:
        try:
            a = _alpha_at(r, theta, volume, sc, near["a"])
        except NoExactBridge:
            failed.append(sc)
            return -1e3
        shot = shoot(r, theta, a, sc)
        if shot is None:
            failed.append(sc)
            return -1e3
        near["a"] = a
        if shot.h > best["h"]:
            best.update(h=shot.h, a=a, sc=sc, shot=shot)
        return float(shot.h)

    s_prev = start.suction
    h_prev = start.h if step is None else gap(s_prev)
    d = 0.05 * max(abs(start.suction), 1.0) if step is None else step
    s_cur, h_cur = s_prev - d, gap(s_prev - d)
    if h_cur < h_prev:
        if step is None:
            raise NoExactBridge(f"the gap does not grow as the suction falls from {start.suction} (not a stable bridge)")
        # a start next to the fold, its first step already past it: the two bracket it
        s_next, s_cur, h_cur = s_cur, s_prev, h_prev
    else:
        while True:
            d *= 1.6
            s_next = s_cur - d
            h_next = gap(s_next)
            if h_next < h_cur:
                break
            s_prev, h_prev, s_cur, h_cur = s_cur, h_cur, s_next, h_next
    near["a"] = start.alpha2
    res = minimize_scalar(lambda sc: -gap(sc), bounds=(s_next, s_prev), method="bounded",
                          options={"xatol": 1e-10 * max(1.0, abs(s_cur)), "maxiter": 200})
    del res
    below = [f for f in failed if f < float(best["sc"])]  # type: ignore[arg-type]
    if below and float(best["sc"]) - max(below) < 1e-6 * max(1.0, abs(s_cur)):  # type: ignore[arg-type]
        # the family ends there (the meridian stops meeting sphere 1 at the
        # contact angle) before it folds: bisect on existence to the end
        lo, hi = max(below), float(best["sc"])  # type: ignore[arg-type]
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            if gap(mid) > -1e3:
                hi = mid
            else:
                lo = mid
    if not float(best["h"]) >= h_cur:  # type: ignore[arg-type]
        raise NoExactBridge(f"rupture search failed for V = {volume} (r = {r}, theta = {theta})")
    sc, a, shot = float(best["sc"]), float(best["a"]), best["shot"]  # type: ignore[arg-type]
    assert isinstance(shot, _Shot)
    return ExactBridge(r=r, h=float(shot.h), theta=theta, volume=float(shot.volume), suction=sc,
                       alpha1=float(shot.alpha1), alpha2=float(a), neck=float(shot.neck),
                       force_neck=float(shot.force_neck), force_1=float(shot.force_1), force_2=float(shot.force_2))


def _on_branch(r: float, volume: float, theta: float, h: float, below: ExactBridge, top: ExactBridge) -> ExactBridge:
    """The bridge of this volume at gap h between ``below`` (a bridge of the
    branch at a smaller gap) and the fold ``top``: a root of the gap in the
    suction, which falls monotonically from ``below`` to ``top`` (Brent)."""
    near = {"a": below.alpha2}

    def dh(sc: float) -> float:
        a = _alpha_at(r, theta, volume, sc, near["a"])
        near["a"] = a
        shot = shoot(r, theta, a, sc)
        assert shot is not None
        return float(shot.h) - h

    sc = brentq(dh, top.suction, below.suction, xtol=1e-14, rtol=1e-15)
    a = _alpha_at(r, theta, volume, sc, near["a"])
    shot = shoot(r, theta, a, sc)
    assert shot is not None
    return ExactBridge(r=r, h=h, theta=theta, volume=float(shot.volume), suction=float(sc), alpha1=float(shot.alpha1),
                       alpha2=float(a), neck=float(shot.neck), force_neck=float(shot.force_neck),
                       force_1=float(shot.force_1), force_2=float(shot.force_2))


def rupture_gap(r: float, volume: float, theta: float = 0.0) -> Tuple[float, ExactBridge]:
    """The largest gap with an exact bridge of this volume, and the bridge
    there (:func:`fold`, from the bridge at contact)."""
    _check(r, theta)
    b = fold(r, volume, theta, solve(r, 0.0, volume, theta))
    return b.h, b


def bridge_si(r1: float, r2: float, gap: float, volume: float, theta_deg: float = 0.0,
              gamma: float = 0.0728) -> Dict[str, float]:
    """The exact bridge in SI units, keyed like ``unsat-bridge``'s JSON.

    Parameters
    ----------
    r1, r2 : float
        Sphere radii [m] (either order).
    gap : float
        Surface gap [m], negative for overlap.
    volume : float
        Water volume [m^3].
    theta_deg : float
        Contact angle [degrees] (converted here, the one place on this side).
    gamma : float
        Surface tension [N/m].

    Returns
    -------
    dict
        ``volume`` [m^3], ``neck_radius`` [m] (the narrowest section's radius),
        ``suction`` [Pa], ``force`` [N] (the same at the neck and at the
        contact lines), ``force_neck``, ``force_boundary_1``,
        ``force_boundary_2`` [N], ``filling_angle_1``, ``filling_angle_2``
        [deg] (1: the larger sphere) and ``rupture_gap`` [m].
    """
    big, small = max(r1, r2), min(r1, r2)
    if not small > 0.0:
        raise ValueError(f"radii must be > 0, got {r1}, {r2}")
    theta = math.radians(theta_deg)
    b = solve(big / small, gap / small, volume / small ** 3, theta)
    h_r, _ = rupture_gap(big / small, volume / small ** 3, theta)
    f = gamma * small
    return {"volume": b.volume * small ** 3, "neck_radius": b.neck * small, "suction": b.suction * gamma / small,
            "force": b.force * f, "force_neck": b.force_neck * f, "force_boundary_1": b.force_1 * f,
            "force_boundary_2": b.force_2 * f, "filling_angle_1": math.degrees(b.alpha1),
            "filling_angle_2": math.degrees(b.alpha2), "rupture_gap": h_r * small}


FIELDS = ("force", "suction", "alpha1", "alpha2", "neck")  # the values a table holds at each node


def _crowding(h_r: float, volume: float, kappa: float) -> float:
    """The w map's crowding scale eps = kappa sqrt(V) / h_r (:func:`gap_at`)."""
    return kappa * math.sqrt(volume) / h_r


def gap_at(h_r: float, w: float, volume: float, kappa: float) -> float:
    """The gap of table coordinate w in [0, 1] on the side of separated
    spheres (docs/model.md Sec. 9): with x = h / h_r and the crowding scale
    eps = kappa sqrt(V) / h_r,

        x = eps ((1 + 1/eps)^(1 - w^2) - 1)

    (w = 0 at rupture, 1 at contact).  Nodes regular in w are regular in
    ln(1 + x / eps) away from rupture: the force of a small bridge falls
    from contact over gaps of the order of sqrt(V) [W00], far less than
    h_r ~ V^(1/3) [L93 eq. 24], roughly as a power of 1 + h / sqrt(V), so
    the nodes crowd on the scale eps h_r at contact and spread
    logarithmically beyond; next to contact x is linear in 1 - w, so a
    bridge smooth in h is smooth in w.  At rupture 1 - x ~ w^2: every
    quantity varies as sqrt(h_r - h), so linearly in w."""
    eps = _crowding(h_r, volume, kappa)
    return h_r * eps * math.expm1((1.0 - w * w) * math.log1p(1.0 / eps))


def w_of_gap(h_r: float, h: float, volume: float, kappa: float) -> float:
    """The inverse of :func:`gap_at`: w of a gap 0 <= h <= h_r."""
    eps = _crowding(h_r, volume, kappa)
    return math.sqrt(max(0.0, 1.0 - math.log1p(max(0.0, h / h_r) / eps) / math.log1p(1.0 / eps)))


def overlap_at(h_min: float, u: float) -> float:
    """The gap of table coordinate u in [0, 1] on the side of overlapping
    spheres: h = u h_min (u = 0 at contact).  The two sides meet at contact,
    where the lens of the overlap starts: its volume grows as h^2, so the
    bridges' second derivatives in h jump there and each side is
    interpolated apart."""
    return u * h_min


def branch(r: float, volume: float, theta: float, ws: np.ndarray, us: np.ndarray, h_min: float, kappa: float,
           guess: Optional[Tuple[float, float]] = None) -> Tuple[float, np.ndarray, np.ndarray, ExactBridge]:
    """The stable bridges of one volume at the table's gaps: the rupture
    gap h_r; the FIELDS of the bridges at gap_at(h_r, w, volume, kappa) for each w of
    ``ws`` and at overlap_at(h_min, u) for each u of ``us``; and the bridge
    at h_min (the next volume's ``guess``: (alpha2, suction) to start from;
    without one, the toroidal bridge).

    Raises
    ------
    NoExactBridge
        If no bridge holds the volume at h_min (the lens of the overlap
        swallows it) or a solve fails.
    """
    start = solve(r, h_min, volume, theta, guess=guess)
    top = fold(r, volume, theta, start)  # checked: no bridge of this volume a little farther out
    out_w = np.empty((len(ws), len(FIELDS)))
    out_u = np.empty((len(us), len(FIELDS)))
    # from h_min towards rupture, each solve from the last
    targets = [(overlap_at(h_min, float(u)), out_u, j) for j, u in enumerate(us)]
    targets += [(gap_at(top.h, float(w), volume, kappa), out_w, j) if w > 0.0 else (top.h, out_w, j) for j, w in enumerate(ws)]
    b = start
    for h, out, j in sorted(targets, key=lambda t: t[0]):
        if h == top.h:
            b = top
        else:
            try:
                b = _newton(r, h, volume, theta, (b.alpha2, b.suction), 1e-12)
            except NoExactBridge:  # next to the fold Newton's Jacobian is near-singular
                try:
                    b = _on_branch(r, volume, theta, h, b, top)
                except NoExactBridge:  # a target far from the last (sparse gaps): followed out from contact
                    b = solve(r, h, volume, theta)
        out[j] = [b.force, b.suction, b.alpha1, b.alpha2, b.neck]
    return top.h, out_w, out_u, start
