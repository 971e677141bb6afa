"""One liquid bridge from Python, computed by the project's C++ kernel.

This calls ``unsat-bridge``, built from the same ``src_ext/kernel/unsat_bridge.h``
that the LIGGGHTS cohesion model uses (found by
:func:`unsatpost.locate.executable`); nothing here re-derives the physics.
"""
from __future__ import annotations

import json
import subprocess
from typing import Any, Dict, Optional

from .locate import executable


class BridgeError(RuntimeError):
    """unsat-bridge rejected its input (the message names the argument)."""


def bridge(r1: float, r2: float, gap: float, *, neck_ratio: Optional[float] = None,
           volume: Optional[float] = None, theta_deg: float = 0.0, gamma: float = 0.0728) -> Dict[str, Any]:
    """Compute one bridge with ``unsat-bridge``.

    Parameters
    ----------
    r1, r2 : float
        Sphere radii [m].
    gap : float
        Surface gap [m], negative for overlap.
    neck_ratio : float, optional
        N = Y_b / min(r1, r2) at this gap (exactly one of ``neck_ratio``, ``volume``).
    volume : float, optional
        Water volume [m^3]; the neck is solved for.
    theta_deg : float
        Contact angle [degrees].
    gamma : float
        Surface tension [N/m].

    Returns
    -------
    dict
        The JSON object documented in ``docs/unsat-bridge.md``.

    Raises
    ------
    BridgeError
        If unsat-bridge rejects the input.
    """
    if (neck_ratio is None) == (volume is None):
        raise ValueError("give exactly one of neck_ratio or volume")
    args = [str(executable("unsat-bridge")), "--r1", repr(float(r1)), "--r2", repr(float(r2)),
            "--gap", repr(float(gap)), "--theta", repr(float(theta_deg)), "--gamma", repr(float(gamma))]
    args += ["--neck-ratio", repr(float(neck_ratio))] if neck_ratio is not None else ["--volume", repr(float(volume))]
    proc = subprocess.run(args, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        raise BridgeError(proc.stderr.strip())
    return json.loads(proc.stdout)
