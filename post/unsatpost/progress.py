"""Progress of a LIGGGHTS run, read from its screen output as it comes.

:class:`RunProgress` follows the lines LIGGGHTS prints: a thermo block
(header ``Step ...``, one row per ``thermo`` steps) tells how far the run
in progress is, and each ``Loop time of T on P procs for N steps`` line
ends a run of N steps.  It prints a progress line

    label: run 3/23, 41,600 steps, 212 steps/s, 196 s in this case, 612 s elapsed, ~1,450 s remaining

when a run ends and, inside a long run, every ``every`` seconds.  The rate
is the steps done over the wall time since the first one was seen (the
measured rate, set-up included); the remaining time comes from the
caller's estimator (:func:`unsatpost.pipeline.remaining_seconds`, from
the measured seconds per run) and is left out until there is a rate to
base it on.  ``make run``, ``make study`` and ``make bench`` use it.
"""
from __future__ import annotations

import re
import time
from typing import Callable, Optional

_LOOP = re.compile(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps")
_ROW = re.compile(r"^\s*(\d+)\s")

Estimate = Callable[[int, float], Optional[float]]


class RunProgress:
    """Follow one LIGGGHTS process's screen output and report progress.

    Parameters
    ----------
    label : str
        Start of every progress line (``case 2/8 mr_Sr05``).
    runs : int, optional
        Expected number of runs (``Loop time`` lines); 0 if unknown.
    estimate : callable, optional
        ``estimate(runs done, seconds in this case) -> seconds remaining or
        None``.
    every : float, optional
        Seconds between progress lines inside a run, and at least between
        two lines when the run count is unknown (a deck of many short runs).
    t_start : float, optional
        Wall-clock start of the whole list of cases, for "elapsed" (default:
        now).
    clock : callable, optional
        Wall clock [s] (tests pass a fake one).
    echo : callable, optional
        Where lines go (default ``print(..., flush=True)``).
    """

    def __init__(self, label: str, runs: int = 0, estimate: Optional[Estimate] = None, every: float = 30.0,
                 t_start: Optional[float] = None, clock: Callable[[], float] = time.time,
                 echo: Optional[Callable[[str], None]] = None) -> None:
        self.label, self.runs_expected, self.estimate, self.every = label, runs, estimate, every
        self.clock = clock
        self.echo = echo or (lambda s: print(s, flush=True))
        self.t0 = clock()
        self.t_start = self.t0 if t_start is None else t_start
        self.runs = 0          # runs finished
        self.steps = 0         # steps of the finished runs
        self.in_run = 0        # steps of the run in progress (from its thermo rows)
        self._first: Optional[int] = None  # first step of the thermo block in progress
        self._block = False
        self._t_rate: Optional[float] = None  # wall time the first step was seen
        self._last = self.t0

    @property
    def steps_done(self) -> int:
        """Steps of the finished runs plus those of the run in progress."""
        return self.steps + self.in_run

    def rate(self) -> Optional[float]:
        """Measured steps per second, None before a step has been timed."""
        if self._t_rate is None or self.steps_done <= 0:
            return None
        dt = self.clock() - self._t_rate
        return self.steps_done / dt if dt > 0 else None

    def feed(self, line: str) -> None:
        """Take one line of the run's screen output."""
        m = _LOOP.match(line)
        if m:
            self.steps += int(m.group(3))
            self.in_run, self._first, self._block = 0, None, False
            self.runs += 1
            if self._t_rate is None:  # a run timed before any thermo row: LIGGGHTS' own loop time
                self._t_rate = self.clock() - float(m.group(1))
            if self.runs_expected or self.clock() - self._last >= self.every:
                self._report()
            return
        if line.startswith("Step"):
            self._block, self._first = True, None
            return
        if self._block:
            r = _ROW.match(line)
            if not r:
                return
            step = int(r.group(1))
            if self._first is None:
                self._first = step
                if self._t_rate is None:
                    self._t_rate = self.clock()
            self.in_run = step - self._first
            if self.clock() - self._last >= self.every:
                self._report(running=True)

    def line(self, running: bool = False) -> str:
        """The progress line as it stands."""
        now = self.clock()
        tot = f"/{self.runs_expected}" if self.runs_expected else ""
        run = f"run {self.runs + 1}{tot} running" if running else f"run {self.runs}{tot}"
        r = self.rate()
        speed = f", {r:,.0f} steps/s" if r is not None else ""
        rem = self.estimate(self.runs, now - self.t0) if (self.estimate and r is not None) else None
        rest = f", ~{rem:,.0f} s remaining" if rem is not None else ""
        return (f"  {self.label}: {run}, {self.steps_done:,} steps{speed}, {now - self.t0:,.0f} s in this case, "
                f"{now - self.t_start:,.0f} s elapsed{rest}")

    def _report(self, running: bool = False) -> None:
        self._last = self.clock()
        self.echo(self.line(running))
