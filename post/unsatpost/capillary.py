"""The micromechanical capillary stress tensor (physics.md Sec. 2; as YADE
reports it): ``sigma_cap = (1/V) sum_b F_b (l_b x l_b) / |l_b|``, F_b the
attractive capillary force of bridge b [N] (positive: pulling the grains
together), l_b its branch vector [m] (centre to centre), V the volume [m^3].

Sign: compression positive, like the suction stress of the paper's Eq. (1):
attraction between grains acts on the skeleton as an all-round
confinement, so ``p_cap = tr(sigma_cap) / 3 >= 0`` is the quantity to set
beside ``p_s``.
"""
from __future__ import annotations

from typing import Dict, Optional, Sequence

import numpy as np

# the columns of fix unsat/water's per-bond output, in order
# (FixUnsatWater::kBondColumns, printed at init; tests/test_outputs.py checks it)
BOND_FIELDS = ["id1", "id2", "x1", "y1", "z1", "x2", "y2", "z2", "gap", "volume", "neck", "suction", "force", "state",
               "type", "cluster", "alpha1", "alpha2", "f_gorge", "f_boundary"]


def bond_column(name: str, fix_id: str = "water") -> str:
    """The ``dump local`` column name of a per-bond field (``f_water[13]`` for
    ``force``), fix ID ``fix_id`` (the decks' is ``water``).

    Raises
    ------
    ValueError
        An unknown field name.
    """
    if name not in BOND_FIELDS:
        raise ValueError(f"no per-bond field {name!r}; fields are {BOND_FIELDS}")
    return f"f_{fix_id}[{BOND_FIELDS.index(name) + 1}]"


def capillary_stress_tensor(xi: np.ndarray, xj: np.ndarray, force: Sequence[float], volume: float,
                            box: Optional[Sequence[float]] = None) -> np.ndarray:
    """Capillary stress tensor [Pa], compression positive.

    Parameters
    ----------
    xi, xj : array_like, shape (nbonds, 3)
        Centres of each bridge's two grains [m].
    force : array_like, shape (nbonds,)
        Attractive capillary force of each bridge [N].
    volume : float
        Volume the stress is averaged over [m^3] (> 0).
    box : sequence of 3 floats, optional
        Periodic box lengths [m] (0 or None for a non-periodic direction):
        branch vectors are taken by the minimum image.
    """
    xi = np.atleast_2d(np.asarray(xi, float))
    xj = np.atleast_2d(np.asarray(xj, float))
    f = np.asarray(force, float)
    if not volume > 0:
        raise ValueError(f"the averaging volume must be > 0, got {volume}")
    if xi.shape != xj.shape or xi.shape[1] != 3 or f.shape != (xi.shape[0],):
        raise ValueError("xi and xj must be (n, 3) and force (n,)")
    l = xj - xi
    if box is not None:
        for k, L in enumerate(box):
            if L:
                l[:, k] -= L * np.round(l[:, k] / L)
    norm = np.linalg.norm(l, axis=1)
    if np.any(norm <= 0):
        raise ValueError("a bridge with coincident grain centres")
    return np.einsum("b,bi,bj->ij", f / norm, l, l) / volume


def capillary_pressure(sigma: np.ndarray) -> float:
    """Mean capillary stress ``tr(sigma) / 3`` [Pa] (compression positive)."""
    return float(np.trace(sigma) / 3.0)


def bonds_to_tensor(bond_ids: np.ndarray, force: np.ndarray, atom_ids: np.ndarray, x: np.ndarray, volume: float,
                    box: Optional[Sequence[float]] = None) -> Dict[str, object]:
    """The tensor from a ``dump local`` of bonds (ids i, j and force per
    bond) and a ``dump custom`` of the same step (id and position).

    Raises
    ------
    KeyError
        A bond names an atom that is not in the position dump.
    """
    index = {int(a): k for k, a in enumerate(np.asarray(atom_ids).astype(int))}
    try:
        ii = np.array([index[int(a)] for a in bond_ids[:, 0]], int)
        jj = np.array([index[int(b)] for b in bond_ids[:, 1]], int)
    except KeyError as exc:
        raise KeyError(f"bond atom {exc.args[0]} is not in the position dump") from None
    s = capillary_stress_tensor(x[ii], x[jj], force, volume, box)
    return {"tensor_Pa": s, "p_cap_Pa": capillary_pressure(s), "bonds": int(len(force))}


def bond_dump_pressure(path, volume: float,
                       pos_columns: Sequence[str] = tuple(bond_column(n) for n in ("x1", "y1", "z1", "x2", "y2", "z2")),
                       force_column: str = bond_column("force")) -> Dict[str, object]:
    """Capillary stress tensor of one ``dump local`` snapshot of bonds
    (fix unsat/water's per-bond output, ``bonds N``: both centres and the
    applied capillary force, by name through :data:`BOND_FIELDS`;
    docs/fix_unsat_water.md), as ``inputs/swcc_series.in -var bonds 1``
    writes it.

    Returns ``tensor_Pa``, ``p_cap_Pa`` and ``bonds`` (bonds with a force).

    Raises
    ------
    MalformedFileError
        The file cannot be read as a dump local, or lacks the columns.
    """
    from .readers import MalformedFileError, read_dump_local

    snaps = read_dump_local(path)
    if not snaps:
        raise MalformedFileError(path, 0, "no snapshot")
    t = snaps[-1][1]
    for c in list(pos_columns) + [force_column]:
        if c not in t.columns:
            raise MalformedFileError(path, 0, f"no column {c!r} (columns {t.columns})")
    f = t[force_column]
    wet = f != 0
    if not np.any(wet):
        return {"tensor_Pa": np.zeros((3, 3)), "p_cap_Pa": 0.0, "bonds": 0}
    xi = np.c_[t[pos_columns[0]], t[pos_columns[1]], t[pos_columns[2]]][wet]
    xj = np.c_[t[pos_columns[3]], t[pos_columns[4]], t[pos_columns[5]]][wet]
    s = capillary_stress_tensor(xi, xj, f[wet], volume)
    return {"tensor_Pa": s, "p_cap_Pa": capillary_pressure(s), "bonds": int(wet.sum())}
