"""Geometric scaling of a specimen written by ``write_data`` (granular atoms).

A packing scaled by a factor ``f`` (every position, diameter, box bound and
velocity times ``f``) is the same packing at another size: the void ratio,
the coordination and the grading's shape are unchanged, only the sizes move.
This is how the SWCC of the paper's grading (0.3031-2.0 mm) is run on a
packing that was compacted at three times that size (docs/rig.md, Sec. 8):
the compaction is cheaper with larger grains (fewer, and a longer time step)
and the wetting series only needs the geometry.

Only ``atom_style granular`` data files are handled (``id type diameter
density x y z [ix iy iz]`` atoms, ``id vx vy vz wx wy wz`` velocities).
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import List, Union

PathLike = Union[str, Path]

_BOX = ("xlo xhi", "ylo yhi", "zlo zhi")


class DataFileError(ValueError):
    """A data file that is not a granular ``write_data`` file; names file and line."""


def _fmt(v: float) -> str:
    return repr(float(v))


def scale_data(src: PathLike, dst: PathLike, factor: float) -> int:
    """Write ``src`` scaled by ``factor`` to ``dst``; returns the atom count.

    Parameters
    ----------
    src, dst : path-like
        LIGGGHTS data file to read (``atom_style granular``) and to write.
    factor : float
        Length scale factor (> 0) [-]: positions, diameters, box bounds and
        linear velocities are multiplied by it; densities and angular
        velocities are kept.

    Raises
    ------
    DataFileError
        If a line of an Atoms or Velocities section does not have the
        granular columns, or the atom count in the header does not match.
    """
    if not factor > 0.0:
        raise ValueError(f"scale factor must be > 0, got {factor}")
    src = Path(src)
    lines = src.read_text().splitlines()
    out: List[str] = []
    section = ""
    natoms = -1
    seen = 0
    for n, line in enumerate(lines, start=1):
        s = line.split("#")[0].strip()
        words = s.split()
        if s in ("Atoms", "Velocities") or s.startswith("Atoms ") or (words and words[0] in ("Masses", "Bonds")):
            section = words[0]
            out.append(line)
            continue
        if not words:
            out.append(line)
            continue
        if section == "":
            if len(words) == 2 and words[1] == "atoms":
                natoms = int(words[0])
            for b in _BOX:
                if s.endswith(b):
                    lo, hi = (float(v) for v in words[:2])
                    line = f"{_fmt(lo * factor)} {_fmt(hi * factor)} {b}"
            out.append(line)
            continue
        try:
            if section == "Atoms":
                if len(words) not in (7, 10):
                    raise ValueError(f"{len(words)} columns, expected 7 or 10 (granular)")
                vals = words[:]
                vals[2] = _fmt(float(words[2]) * factor)
                for c in (4, 5, 6):
                    vals[c] = _fmt(float(words[c]) * factor)
                seen += 1
                out.append(" ".join(vals))
            elif section == "Velocities":
                if len(words) != 7:
                    raise ValueError(f"{len(words)} columns, expected 7 (id v w)")
                vals = words[:]
                for c in (1, 2, 3):
                    vals[c] = _fmt(float(words[c]) * factor)
                out.append(" ".join(vals))
            else:
                out.append(line)
        except ValueError as exc:
            raise DataFileError(f"{src}:{n}: {exc}") from None
    if natoms >= 0 and seen != natoms:
        raise DataFileError(f"{src}: header says {natoms} atoms, the Atoms section has {seen}")
    Path(dst).write_text("\n".join(out) + "\n")
    return seen


def scale_specimen_json(src: PathLike, dst: PathLike, factor: float) -> dict:
    """Scale the lengths of a ``specimen.json`` (prepare_specimen.in) by ``factor``.

    Keys ending in ``_m`` are lengths [m] and ``solid_volume_m3`` a volume;
    void ratios and counts are kept.  The time step is scaled by ``factor``
    (Rayleigh time is proportional to the grain size).  Adds ``scaled_by``.
    """
    d = json.loads(Path(src).read_text())
    for k in list(d):
        if k.endswith("_m"):
            d[k] = d[k] * factor
    if "solid_volume_m3" in d:
        d["solid_volume_m3"] *= factor ** 3
    if "time_step_s" in d:
        d["time_step_s"] *= factor
    d["scaled_by"] = d.get("scaled_by", 1.0) * factor
    Path(dst).write_text(json.dumps(d, indent=1) + "\n")
    return d
