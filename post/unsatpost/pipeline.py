"""Cases run one after another, each in its own directory, resumable.

A :class:`Case` is one LIGGGHTS deck run (specimen preparation, a wetting
series, one Mr test).  :func:`run_cases` runs a list of them with progress
(case k of n, run, steps, steps per second, elapsed and remaining time), skips the cases that have
finished (their directory holds ``done.json``) and records each finished
case's wall time there.  ``make run`` and ``make study`` are built on it.
"""
from __future__ import annotations

import json
import os
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Dict, List, Optional, Sequence, Tuple

from .progress import RunProgress

CONTACT_LAW_INCLUDE = "contact_law.in"
BRIDGE_TABLE = "bridge_tables/exact_theta0.table"  # the shipped exact-bridge table, beside the decks


def deck_variables(deck: Path, variables: Optional[Dict[str, object]] = None) -> Dict[str, str]:
    """The ``-var`` values of a run of ``deck``: ``variables``, and the paths
    of the contact-law include beside the deck (``contact_law``,
    inputs/contact_law.in) and of the shipped exact-bridge table (``table``,
    inputs/bridge_tables/exact_theta0.table, read with ``yl 1``) unless
    given -- LIGGGHTS resolves a file name against the working directory,
    and each case runs in its own.

    Parameters
    ----------
    deck : Path
        The input deck.
    variables : dict, optional
        Name/value pairs given by the caller (they win).

    Returns
    -------
    dict
        Name/value pairs, values as strings.
    """
    out = {k: str(v) for k, v in (variables or {}).items()}
    here = Path(deck).resolve().parent
    for name, path in (("contact_law", here / CONTACT_LAW_INCLUDE), ("table", here / BRIDGE_TABLE)):
        if name not in out and path.is_file():
            out[name] = str(path)
    return out


class CaseFailed(RuntimeError):
    """A case's LIGGGHTS run failed.

    Attributes
    ----------
    restart_unreadable : bool
        The run failed while LIGGGHTS read the restart file it was to
        continue from (see :func:`restart_unreadable`).
    """

    def __init__(self, message: str, restart_unreadable: bool = False) -> None:
        super().__init__(message)
        self.restart_unreadable = restart_unreadable


def restart_unreadable(screen: Sequence[str]) -> bool:
    """Whether a failed LIGGGHTS run failed reading its restart file.

    True when its first ``ERROR`` line comes from LIGGGHTS' restart reader
    (``read_restart.cpp``: e.g. "Did not assign all atoms correctly" for a
    file cut short by a kill while it was written, "Invalid flag in ... of
    restart file"), or when it ended without any ``ERROR`` line before its
    first run was set up (a crash while reading).  Any other failure --
    an error in the deck, in a fix, after the file was read -- is False:
    the file is good and must not be discarded.

    Parameters
    ----------
    screen : sequence of str
        The run's screen output, line by line.
    """
    for line in screen:
        if line.startswith("ERROR"):
            return "read_restart.cpp" in line or "restart file" in line.lower()
        if line.startswith("Setting up run"):
            return False
    return True


@dataclass
class Case:
    """One deck run.

    Attributes
    ----------
    name : str
        Directory under the output directory, and the label in progress lines.
    deck : Path or None
        The LIGGGHTS input deck; None for a case that only runs ``before``
        and ``after`` (a specimen copied from a file, ``MainJob.specimen_file``).
    variables : dict
        ``-var`` name/value pairs (``out`` is set to the case directory).
    chunks : int
        Expected number of ``run`` commands (LIGGGHTS "Loop time" lines), for
        the progress estimate; 0 if unknown.
    done_text : str, optional
        A line the deck prints when it finished normally (else: exit code 0).
    ranks : int, optional
        MPI ranks for this case regardless of the job's (specimen insertion
        in LIGGGHTS depends on the decomposition, so it runs on 1 rank to
        give the same specimen for every NP).
    restarts : bool
        The deck writes restart files ``restart/mr.PHASE.STEP`` and continues
        from one with ``-var resume 1 -var restart_file F -var rphase PHASE``
        (inputs/mr_test.in): an interrupted case continues from its newest.
    before, after : callable, optional
        Called with the case directory before the deck runs (to write an
        include it reads) and after it finished normally, before the case is
        recorded as finished (to turn its output into what later cases read);
        an exception from either fails the case.
    """

    name: str
    deck: Optional[Path]
    variables: Dict[str, str] = field(default_factory=dict)
    chunks: int = 0
    done_text: Optional[str] = None
    ranks: Optional[int] = None
    restarts: bool = False
    before: Optional[Callable[[Path], None]] = None
    after: Optional[Callable[[Path], None]] = None


def deck_name(case: Case) -> str:
    """The file name of the case's deck (``"(no deck)"`` for a case without one)."""
    return Path(case.deck).name if case.deck is not None else "(no deck)"


def mpirun_command(np_ranks: int) -> List[str]:
    """``mpirun`` with the options this project's machines need."""
    cmd = ["mpirun", "-np", str(np_ranks)]
    if np_ranks > (os.cpu_count() or 1):
        cmd.append("--oversubscribe")
    return cmd


def mpi_env() -> Dict[str, str]:
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    return env


def finished(case_dir: Path) -> bool:
    """Has the case in this directory finished (``done.json`` present)?"""
    return (case_dir / "done.json").exists()


def restart_files(case_dir: Path) -> List[Tuple[int, int, Path]]:
    """The restart files of an interrupted case, ``(step, phase, path)``, newest last."""
    found = []
    for f in (case_dir / "restart").glob("mr.*.*"):
        parts = f.name.split(".")
        if len(parts) == 3 and parts[1].isdigit() and parts[2].isdigit():
            found.append((int(parts[2]), int(parts[1]), f))
    return sorted(found)


def remaining_seconds(case: Case, chunks_done: int, case_elapsed: float, later: Sequence[Case],
                      rates: Dict[str, float]) -> Optional[float]:
    """Estimated wall time [s] left in a list of cases.

    The current case's rest runs at its own rate so far (seconds per chunk),
    or, when a finished case of the same deck took longer in all, at least
    until that case's total (the runs of one deck are unequal: the Mr deck's
    first runs read the specimen in a second, its cycles take minutes, so
    its own rate after two runs predicts almost nothing); each later case at
    the rate a finished case of the same deck had (``rates``: deck name ->
    seconds per chunk), else at the current rate.  A case list whose cost
    differs by deck (a wetting series of 1-second runs before Mr tests of
    20-second runs) is thus not estimated from one mean.

    Parameters
    ----------
    case : Case
        The running case; its ``chunks`` is the expected run count.
    chunks_done : int
        Runs of it finished so far.
    case_elapsed : float
        Wall time spent in it so far [s].
    later : sequence of Case
        The cases still to run after it.
    rates : dict
        Seconds per chunk of finished cases, by deck file name.

    Returns
    -------
    float or None
        None when no estimate is possible (unknown run count; nothing done
        yet and no finished case of the same deck).
    """
    same = rates.get(deck_name(case))
    if case.chunks <= 0 or (chunks_done <= 0 and same is None):
        return None
    rate = case_elapsed / chunks_done if chunks_done > 0 else same
    rest = max(case.chunks - chunks_done, 0) * rate
    if same is not None:
        rest = max(rest, case.chunks * same - case_elapsed)
    for c in later:
        if c.chunks <= 0:
            return None
        rest += c.chunks * rates.get(deck_name(c), rate)
    return rest


def trim_partial_lines(case_dir: Path) -> List[Path]:
    """Cut each text file a continued case appends to (``*.txt`` but the
    rewritten ``screen.txt``) back to its last complete line: a run killed
    while writing a row leaves it half-written, and the continued run's rows
    would follow it on the same line.  Returns the files cut."""
    cut = []
    for f in sorted(case_dir.glob("*.txt")):
        if f.name == "screen.txt":
            continue
        data = f.read_bytes()
        if data and not data.endswith(b"\n"):
            f.write_bytes(data[:data.rfind(b"\n") + 1])
            cut.append(f)
    return cut


def run_case(lmp: Path, case: Case, out: Path, np_ranks: int, label: str = "", t_start: Optional[float] = None,
             estimate: Optional[Callable[[int, float], Optional[float]]] = None) -> float:
    """Run one case (continuing it from its newest restart file if it has
    any; a restart file that LIGGGHTS cannot read -- the run was killed while
    writing it -- is removed and the next older one is used)."""
    wd = out / case.name
    while True:
        extra: Dict[str, str] = {}
        rs = restart_files(wd) if case.restarts else []
        if rs:
            step, phase, f = rs[-1]
            extra = {"resume": "1", "restart_file": str(f.resolve()), "rphase": str(phase)}
            print(f"  {label} {case.name}: continuing from {f.name} (step {step})", flush=True)
            for t in trim_partial_lines(wd):
                print(f"  {label} {case.name}: {t.name} ended in a half-written line (the kill), cut", flush=True)
        try:
            return _run_once(lmp, case, out, np_ranks, label, t_start, estimate, extra)
        except CaseFailed as exc:
            if rs and exc.restart_unreadable:
                print(f"  {label} {case.name}: {rs[-1][2].name} cannot be read (cut short?), removed", flush=True)
                rs[-1][2].unlink()
                continue
            raise


def _run_once(lmp: Path, case: Case, out: Path, np_ranks: int, label: str, t_start: Optional[float],
              estimate: Optional[Callable[[int, float], Optional[float]]], extra: Dict[str, str]) -> float:
    """Run one case in ``out/case.name``; returns its wall time [s].

    Progress lines (:class:`unsatpost.progress.RunProgress`): ``label
    name: run c/C, steps, steps/s, elapsed, remaining``; the remaining time
    of the whole list is ``estimate(runs done, seconds in this case)``
    (:func:`remaining_seconds`), shown when it is known.
    Raises :class:`CaseFailed` (a ``RuntimeError``) with the log tail if
    LIGGGHTS fails or the deck did not print ``done_text``.
    """
    wd = out / case.name
    wd.mkdir(parents=True, exist_ok=True)
    if case.before:
        case.before(wd)
    np_ranks = case.ranks or np_ranks
    if case.deck is None:
        if case.after:
            case.after(wd)
        (wd / "done.json").write_text(json.dumps({"case": case.name, "wall_seconds": 0.0, "ranks": np_ranks,
                                                  "runs": 0}, indent=1) + "\n")
        return 0.0
    cmd = mpirun_command(np_ranks) + [str(lmp), "-in", str(Path(case.deck).resolve()), "-log",
                                      str((wd / "log.liggghts").resolve())]
    for k, v in deck_variables(case.deck, {**case.variables, **extra}).items():
        cmd += ["-var", k, v]
    cmd += ["-var", "out", str(wd.resolve())]
    t0 = time.time()
    t_start = t0 if t_start is None else t_start
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, errors="replace",
                            env=mpi_env(), cwd=wd)
    tail: List[str] = []
    seen_done = False
    prog = RunProgress(f"{label} {case.name}", case.chunks, estimate, t_start=t_start)
    assert proc.stdout is not None
    with open(wd / "screen.txt", "w") as screen:
        for line in proc.stdout:
            screen.write(line)
            tail = (tail + [line])[-40:]
            if case.done_text and case.done_text in line:
                seen_done = True
            prog.feed(line)
    chunks = prog.runs
    rc = proc.wait()
    wall = time.time() - t0
    if rc != 0 or (case.done_text and not seen_done):
        raise CaseFailed(f"case {case.name}: LIGGGHTS failed (exit {rc}) -- {wd}/screen.txt:\n" + "".join(tail),
                         restart_unreadable=bool(extra) and
                         restart_unreadable((wd / "screen.txt").read_text(errors="replace").splitlines(True)))
    if case.after:
        case.after(wd)
    (wd / "done.json").write_text(json.dumps({"case": case.name, "wall_seconds": wall, "ranks": np_ranks,
                                              "runs": chunks}, indent=1) + "\n")
    return wall


def recorded_runs(out: Path) -> Dict[str, object]:
    """The run facts that the finished cases in ``out`` recorded (``*/done.json``).

    Parameters
    ----------
    out : Path
        A main-job or study directory.

    Returns
    -------
    dict
        ``mpi_ranks``: the ranks of the cases (an int when all agree, a
        string such as ``"1, 2"`` when they differ, None when no case
        finished); ``wall_seconds``: their summed wall time [s], rounded to
        0.1 s (None when no case finished); ``case_wall_seconds``: per case.

    Raises
    ------
    MalformedFileError
        If a ``done.json`` is not a JSON object with numeric ``wall_seconds``
        and ``ranks``.
    """
    from .readers import MalformedFileError

    walls: Dict[str, float] = {}
    ranks = set()
    for f in sorted(out.glob("*/done.json")):
        try:
            d = json.loads(f.read_text())
            walls[f.parent.name] = float(d["wall_seconds"])
            ranks.add(int(d["ranks"]))
        except (ValueError, KeyError, TypeError) as e:
            raise MalformedFileError(f, 0, f"not a finished-case record with wall_seconds and ranks ({e})") from None
    if not walls:
        return {"mpi_ranks": None, "wall_seconds": None, "case_wall_seconds": {}}
    r: object = ranks.pop() if len(ranks) == 1 else ", ".join(map(str, sorted(ranks)))
    return {"mpi_ranks": r, "wall_seconds": round(sum(walls.values()), 1), "case_wall_seconds": walls}


def run_cases(lmp: Path, cases: List[Case], out: Path, np_ranks: int) -> Dict[str, float]:
    """Run the cases in order, skipping finished ones; returns wall time per case
    (the recorded one for skipped cases)."""
    walls: Dict[str, float] = {}
    t_start = time.time()
    rates: Dict[str, float] = {}  # seconds per run of the cases finished now, by deck
    for k, c in enumerate(cases, start=1):
        label = f"case {k}/{len(cases)}"
        wd = out / c.name
        if finished(wd):
            walls[c.name] = float(json.loads((wd / "done.json").read_text()).get("wall_seconds", 0.0))
            print(f"  {label} {c.name}: finished before, skipped", flush=True)
            continue
        print(f"  {label} {c.name}: {deck_name(c)} " + " ".join(f"{k}={v}" for k, v in c.variables.items()),
              flush=True)
        later = [d for d in cases[k:] if not finished(out / d.name)]
        walls[c.name] = run_case(lmp, c, out, np_ranks, label, t_start,
                                 lambda n, el, c=c, later=later: remaining_seconds(c, n, el, later, rates))
        runs = json.loads((wd / "done.json").read_text()).get("runs", 0)
        if runs:
            rates[deck_name(c)] = walls[c.name] / runs
    return walls
