"""unsatpost.progress.RunProgress on a LIGGGHTS screen stream written by
hand, with a fake clock: steps from the thermo rows and Loop lines, the
rate measured from the first step seen, no remaining time before a rate."""
from __future__ import annotations

from typing import List

import pytest

from unsatpost.progress import RunProgress


class Clock:
    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t


def test_steps_rate_and_remaining_from_the_stream():
    clock, lines = Clock(), []  # type: Clock, List[str]
    asked: List[tuple] = []

    def estimate(runs: int, elapsed: float):
        asked.append((runs, elapsed))
        return 10.0 * (3 - runs) if runs > 0 else None  # the pipeline's rule: no rate, no estimate

    p = RunProgress("case 1/1 mr", runs=3, estimate=estimate, every=30.0, clock=clock, echo=lines.append)
    p.feed("LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)\n")
    clock.t = 105.0  # set-up: 5 s before the first thermo row
    p.feed("Step f_servo[1] f_servo[2]\n")
    p.feed("       0 0 0\n")
    assert lines == [] and p.rate() is None
    clock.t = 140.0  # 35 s later, 7,000 steps into the first run: a line inside the run
    p.feed("    7000 1.5 2.5\n")
    assert p.steps_done == 7000 and p.rate() == pytest.approx(200.0)
    assert lines == ["  case 1/1 mr: run 1/3 running, 7,000 steps, 200 steps/s, 40 s in this case, 40 s elapsed"]
    p.feed("WARNING: a warning inside the block\n")
    clock.t = 155.0
    p.feed("   10000 1.5 2.5\n")  # 15 s after the last line: none
    assert len(lines) == 1
    p.feed("Loop time of 49.9 on 2 procs for 10000 steps with 28338 atoms\n")
    assert p.runs == 1 and p.steps_done == 10000 and p.rate() == pytest.approx(10000 / 50.0)
    assert lines[-1] == ("  case 1/1 mr: run 1/3, 10,000 steps, 200 steps/s, 55 s in this case, 55 s elapsed, "
                         "~20 s remaining")
    assert asked[-1] == (1, 55.0)


def test_a_run_without_thermo_rows_and_an_unknown_count():
    """A run 0 / short run whose Loop line comes with no row: the rate starts
    from LIGGGHTS' loop time; with no expected count, lines at most every
    ``every`` seconds."""
    clock, lines = Clock(), []
    p = RunProgress("specimen", clock=clock, echo=lines.append, every=10.0)
    clock.t = 102.0
    p.feed("Loop time of 2.0 on 1 procs for 500 steps with 900 atoms\n")
    assert lines == [] and p.rate() == pytest.approx(250.0)
    clock.t = 111.0
    p.feed("Loop time of 1.0 on 1 procs for 500 steps with 900 atoms\n")
    assert lines == ["  specimen: run 2, 1,000 steps, 91 steps/s, 11 s in this case, 11 s elapsed"]
