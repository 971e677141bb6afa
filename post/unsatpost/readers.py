"""Readers for LIGGGHTS output files.

Nothing read is ever evaluated as code: numbers are parsed with ``float``.
Malformed input raises :class:`MalformedFileError` naming the file and line.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, Iterator, List, Sequence, Tuple, Union

import numpy as np

PathLike = Union[str, Path]


class MalformedFileError(ValueError):
    """A LIGGGHTS output file that cannot be read as expected.

    Parameters
    ----------
    path : path-like
        The file.
    line : int
        1-based line number of the problem (0 when the file as a whole is wrong).
    message : str
        What is wrong.
    """

    def __init__(self, path: PathLike, line: int, message: str) -> None:
        self.path = str(path)
        self.line = line
        where = f"{self.path}:{line}" if line else self.path
        super().__init__(f"{where}: {message}")


@dataclass
class Table:
    """Named numeric columns of equal length.

    Attributes
    ----------
    columns : list of str
        Column names, in file order.
    data : numpy.ndarray
        Shape ``(nrows, ncolumns)``, float64.
    source : str
        Where the table was read from.
    """

    columns: List[str]
    data: np.ndarray
    source: str = ""
    meta: Dict[str, str] = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.data[:, self.columns.index(name)]
        except ValueError:
            raise KeyError(f"{self.source}: no column {name!r}; columns are {self.columns}") from None

    def __len__(self) -> int:
        return self.data.shape[0]

    def __contains__(self, name: object) -> bool:
        return name in self.columns

    def to_csv(self, path: PathLike) -> None:
        """Write the table as CSV with a header row."""
        np.savetxt(path, self.data, delimiter=",", header=",".join(self.columns), comments="", fmt="%.17g")


def _lines(path: Path) -> List[str]:
    """The file's lines; a file that cannot be read is a MalformedFileError."""
    try:
        return path.read_text().splitlines()
    except OSError as exc:
        raise MalformedFileError(path, 0, f"cannot read: {exc.strerror}") from None


def _parse_row(path: PathLike, lineno: int, text: str, ncol: int) -> List[float]:
    parts = text.split()
    if len(parts) != ncol:
        raise MalformedFileError(path, lineno, f"expected {ncol} columns, found {len(parts)}")
    try:
        return [float(p) for p in parts]
    except ValueError:
        bad = next(p for p in parts if not _is_float(p))
        raise MalformedFileError(path, lineno, f"not a number: {bad!r}") from None


def _is_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def read_table(path: PathLike, columns: Sequence[str] | None = None) -> Table:
    """Read a ``fix print`` (or any whitespace-separated) table.

    The first non-empty line is the title with the column names (a leading
    ``#`` is allowed) unless ``columns`` is given.  Every following line must
    have one number per column.

    Parameters
    ----------
    path : path-like
        The file written by ``fix print ... file PATH title "..."``.
    columns : sequence of str, optional
        Column names, when the file has no title line.

    Returns
    -------
    Table

    Raises
    ------
    MalformedFileError
        Empty file, a row with the wrong number of columns, or a non-number.
    """
    path = Path(path)
    lines = _lines(path)
    rows: List[List[float]] = []
    names = list(columns) if columns is not None else None
    for lineno, raw in enumerate(lines, start=1):
        text = raw.strip()
        if not text:
            continue
        if names is None:
            names = text.lstrip("#").split()
            if not names or all(_is_float(n) for n in names):
                raise MalformedFileError(path, lineno, "expected a title line with column names")
            continue
        if text.startswith("#"):
            continue
        rows.append(_parse_row(path, lineno, text, len(names)))
    if names is None:
        raise MalformedFileError(path, 0, "empty file")
    if not rows:
        raise MalformedFileError(path, 0, "no data rows")
    return Table(names, np.asarray(rows, dtype=float), str(path))


def read_titled(path: PathLike, required: Sequence[str], optional: Sequence[str] = ()) -> Table:
    """Read a whitespace table whose column names are its title line.

    The project's files (``fix print ... title``, the cycle file of ``fix
    servo/haversine``, ``compaction.txt``) start with comment lines; the
    title is the last one before the first data row, ``# name name ...``.
    Columns are picked by name, so a file with more columns, or in another
    order, reads the same.  Later comment lines (a continued run's title, a
    ``# terminated`` line) are skipped; every data row must have one number
    per title name.

    Parameters
    ----------
    path : path-like
        The file.
    required : sequence of str
        Names the title must have.
    optional : sequence of str, optional
        Names read when present; a column of NaN when the title lacks them
        (files written before that column existed).

    Returns
    -------
    Table
        Columns ``required + optional``, in that order, one row per data row.

    Raises
    ------
    MalformedFileError
        No title line, a required name missing from it, a row with the wrong
        number of values, or a non-number (file and line).
    """
    path = Path(path)
    names = list(required) + list(optional)
    title: List[str] = []
    title_line = 0
    rows: List[List[float]] = []
    pick: List[int] = []

    def columns() -> List[int]:
        """Where each name is in the title (-1: an optional one it lacks)."""
        if not title_line:
            raise MalformedFileError(path, 0, f"no title line (# {' '.join(names)})")
        for n in required:
            if n not in title:
                raise MalformedFileError(path, title_line, f"no column {n!r} in the title {title}")
        return [title.index(n) if n in title else -1 for n in names]

    for lineno, raw in enumerate(_lines(path), start=1):
        t = raw.strip()
        if not t:
            continue
        if t.startswith("#"):
            if not pick:
                title, title_line = t.lstrip("#").split(), lineno
            continue
        if not pick:
            if not title_line:
                raise MalformedFileError(path, lineno, f"a data row before any title line (# {' '.join(names)})")
            pick = columns()
        vals = _parse_row(path, lineno, t, len(title))
        rows.append([vals[k] if k >= 0 else float("nan") for k in pick])
    if not pick:
        columns()  # no data rows: the title is still checked
    return Table(names, np.asarray(rows, dtype=float).reshape(-1, len(names)), str(path))


def iter_thermo_blocks(path: PathLike) -> Iterator[Table]:
    """Yield one :class:`Table` per thermo block of a LIGGGHTS log file.

    A block starts at a header line beginning with ``Step`` and ends at the
    ``Loop time`` line (or at the end of a truncated log).  Warning lines
    inside a block are skipped.
    """
    path = Path(path)
    lines = _lines(path)
    names: List[str] | None = None
    rows: List[List[float]] = []
    for lineno, raw in enumerate(lines, start=1):
        text = raw.strip()
        if names is None:
            if text.startswith("Step ") or text == "Step":
                names = text.split()
                rows = []
            continue
        if text.startswith("Loop time") or text.startswith("ERROR"):
            if rows:
                yield Table(names, np.asarray(rows, dtype=float), str(path))
            names = None
            continue
        if not text or text.startswith("WARNING") or text.startswith("Setting up"):
            continue
        rows.append(_parse_row(path, lineno, text, len(names)))
    if names is not None and rows:
        yield Table(names, np.asarray(rows, dtype=float), str(path), {"truncated": "yes"})


def read_thermo(path: PathLike) -> List[Table]:
    """All thermo blocks of a LIGGGHTS log file.

    Raises
    ------
    MalformedFileError
        No thermo block at all, or a malformed row.
    """
    blocks = list(iter_thermo_blocks(path))
    if not blocks:
        raise MalformedFileError(path, 0, "no thermo block (no line starting with 'Step')")
    return blocks


def read_dump_local(path: PathLike) -> List[Tuple[int, Table]]:
    """Read a text ``dump local`` file: one ``(timestep, Table)`` per snapshot.

    Column names are those of the ``ITEM: ENTRIES`` line.

    Raises
    ------
    MalformedFileError
        Missing ITEM lines, a wrong entry count, or malformed rows.
    """
    return _read_dump(path, "ENTRIES")


def read_dump_custom(path: PathLike) -> List[Tuple[int, Table]]:
    """Read a text ``dump custom`` file: one ``(timestep, Table)`` per snapshot.

    Column names are those of the ``ITEM: ATOMS`` line (``id``, ``x``, ...).

    Raises
    ------
    MalformedFileError
        Missing ITEM lines, a wrong atom count, or malformed rows.
    """
    return _read_dump(path, "ATOMS")


def _read_dump(path: PathLike, item: str) -> List[Tuple[int, Table]]:
    """Snapshots of a LIGGGHTS text dump whose rows follow ``ITEM: <item>``
    and whose row count follows ``ITEM: NUMBER OF <item>``."""
    path = Path(path)
    lines = _lines(path)
    out: List[Tuple[int, Table]] = []
    k, n = 0, len(lines)

    def expect(prefix: str) -> None:
        if k >= n or not lines[k].startswith(prefix):
            raise MalformedFileError(path, k + 1, f"expected '{prefix}'")

    def number(idx: int, kind: type) -> int:
        if idx >= n:
            raise MalformedFileError(path, idx + 1, "file ends early")
        try:
            return kind(lines[idx].split()[0])
        except (ValueError, IndexError):
            raise MalformedFileError(path, idx + 1, f"expected a number, got {lines[idx]!r}") from None

    while k < n:
        if not lines[k].strip():
            k += 1
            continue
        expect("ITEM: TIMESTEP")
        step = number(k + 1, int)
        k += 2
        expect(f"ITEM: NUMBER OF {item}")
        count = number(k + 1, int)
        k += 2
        expect("ITEM: BOX BOUNDS")
        k += 4
        expect(f"ITEM: {item}")
        names = lines[k].split()[2:]
        k += 1
        if k + count > n:
            raise MalformedFileError(path, n, f"snapshot at step {step} announces {count} rows, file ends after {n - k}")
        rows = [_parse_row(path, k + 1 + r, lines[k + r], len(names)) for r in range(count)]
        k += count
        data = np.asarray(rows, dtype=float).reshape(count, len(names))
        out.append((step, Table(names, data, f"{path}@{step}")))
    if not out:
        raise MalformedFileError(path, 0, "empty file")
    return out


def read_vtk(path: PathLike) -> Table:
    """Read a particle VTK file (LIGGGHTS ``dump custom/vtk`` or ``dump
    atom/vtk``, legacy ``.vtk`` or XML ``.vtu``/``.vtp``) through meshio.

    Returns
    -------
    Table
        Columns ``x``, ``y``, ``z`` (the points), then every point-data field:
        scalars under their name, vectors as ``name_0``, ``name_1``, ...
        ``meta["cells"]`` holds the cell block count.

    Raises
    ------
    MalformedFileError
        A file meshio cannot read (truncated, not VTK), or point data whose
        length is not the number of points.
    """
    import meshio

    path = Path(path)
    try:
        mesh = meshio.read(path)
    except FileNotFoundError:
        raise
    except (Exception, SystemExit) as exc:  # meshio raises many kinds (and calls sys.exit on unknown content)
        raise MalformedFileError(path, 0, f"not a readable VTK file ({type(exc).__name__}: {exc})") from None
    pts = np.asarray(mesh.points, float)
    if pts.ndim != 2 or pts.shape[1] not in (2, 3):
        raise MalformedFileError(path, 0, f"points of shape {pts.shape}, expected (n, 3)")
    n = pts.shape[0]
    cols = ["x", "y", "z"][: pts.shape[1]]
    data = [pts[:, k] for k in range(pts.shape[1])]
    for name, arr in mesh.point_data.items():
        a = np.asarray(arr, float)
        if a.shape[0] != n:
            raise MalformedFileError(path, 0, f"point data {name!r} has {a.shape[0]} values for {n} points")
        if a.ndim == 1:
            cols.append(name)
            data.append(a)
        else:
            for k in range(a.reshape(n, -1).shape[1]):
                cols.append(f"{name}_{k}")
                data.append(a.reshape(n, -1)[:, k])
    return Table(cols, np.column_stack(data) if data else np.zeros((n, 0)), str(path),
                 meta={"cells": str(len(mesh.cells))})
