"""``make study SLURM=1``'s job array on a real, single-node Slurm.

The test installs Slurm and munge from Debian when they are missing
(``tools/ensure-apt.sh``, as the Makefile installs LIGGGHTS), writes a
one-node ``slurm.conf`` for this host in a temporary directory (its own
ports, state, spool and log directories; root as the Slurm user; no
cgroups: ``proctrack/linuxproc``, ``task/none``), starts ``munged``,
``slurmctld`` and ``slurmd`` on it, and stops them by their pids at the
end.  On it, a tiny study (the tiny main job's specimen, copied finished,
its wetting series and one Mr case, 1 rank per task):

1. ``unsatpost study --slurm`` writes ``study.sbatch`` and ``submit.sh``;
   ``submit.sh`` submits task 0 (the specimen: finished, skipped) and the
   array of the other tasks after it;
2. the Mr task is cancelled (``scancel``) once it has written a restart
   file, half-way through its loading;
3. ``submit.sh`` again: the finished cases are skipped (their ``done.json``
   untouched) and the Mr case continues from its restart file;
4. every case has its results: ``done.json``, the wetting series' rows, the
   Mr case's cycles of sequences 6 and 8 with a positive Mr, and its water
   conserved to 1e-12 through the interruption.
"""
from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path
from typing import Dict, Iterator, List

import pytest

from conftest import LMP, ROOT, TINY_JOB, mpi_env

PACKAGES = ["munge", "slurmctld", "slurmd", "slurm-client"]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


def _wait_for(what: str, cond, timeout: float, poll: float = 0.5) -> None:
    t0 = time.time()
    while not cond():
        if time.time() - t0 > timeout:
            raise AssertionError(f"timed out after {timeout:.0f} s waiting for {what}")
        time.sleep(poll)


@pytest.fixture(scope="module")
def slurm(tmp_path_factory) -> Iterator[Dict[str, str]]:
    """A running one-node Slurm; yields the environment its clients need."""
    subprocess.run([str(ROOT / "tools" / "ensure-apt.sh")] + PACKAGES, check=True)
    d = tmp_path_factory.mktemp("slurm")
    d.chmod(0o755)  # munged wants its socket's directory readable
    for sub in ("state", "spool", "log"):
        (d / sub).mkdir()
    key = d / "munge.key"
    key.write_bytes(os.urandom(1024))
    key.chmod(0o600)
    host = socket.gethostname().split(".")[0]
    conf = d / "slurm.conf"
    conf.write_text(f"""ClusterName=unsattest
SlurmctldHost={host}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket={d}/munge.socket
CredType=cred/munge
SlurmctldPort={_free_port()}
SlurmdPort={_free_port()}
StateSaveLocation={d}/state
SlurmdSpoolDir={d}/spool
SlurmctldPidFile={d}/slurmctld.pid
SlurmdPidFile={d}/slurmd.pid
SlurmctldLogFile={d}/log/slurmctld.log
SlurmdLogFile={d}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName={host} CPUs={os.cpu_count()} State=UNKNOWN
PartitionName=test Nodes={host} Default=YES MaxTime=INFINITE State=UP
""")
    env = {**mpi_env(), "SLURM_CONF": str(conf)}
    pids: List[Path] = []
    try:
        subprocess.run(["munged", "--force", f"--socket={d}/munge.socket", f"--key-file={key}",
                        f"--log-file={d}/log/munged.log", f"--pid-file={d}/munged.pid",
                        f"--seed-file={d}/munged.seed"], check=True, env=env)
        pids.append(d / "munged.pid")
        for daemon in ("slurmctld", "slurmd"):
            subprocess.run([daemon, "-f", str(conf)], check=True, env=env)
            pids.append(d / f"{daemon}.pid")
        _wait_for("the node to be idle", lambda: "idle" in subprocess.run(
            ["sinfo", "-h", "-o", "%T"], env=env, capture_output=True, text=True).stdout, 60)
        yield env
    finally:
        for f in reversed(pids):  # the daemons this fixture started, by their pids
            _wait_for(f"{f.name}", f.exists, 10)
            pid = int(f.read_text().split()[0])
            os.kill(pid, signal.SIGTERM)
            _wait_for(f"pid {pid} to stop", lambda pid=pid: not _alive(pid), 30)


def _queue_empty(env: Dict[str, str]) -> bool:
    return subprocess.run(["squeue", "-h"], env=env, capture_output=True, text=True).stdout.strip() == ""


def test_study_array_on_slurm(slurm, tiny_specimen, tmp_path):
    env = slurm
    out = tmp_path / "study"
    shutil.copytree(tiny_specimen, out / "specimen")
    job = tmp_path / "job.json"
    job.write_text(json.dumps({**TINY_JOB, "saturations": [0.05], "exact_saturations": None}))  # no exact Mr case
    cli = [sys.executable, "-m", "unsatpost.cli"]
    p = subprocess.run(cli + ["study", "--slurm", "--np", "1", "--out", str(out), "--job", str(job), "--lmp", str(LMP)],
                       env=env, capture_output=True, text=True, cwd=tmp_path)
    assert p.returncode == 0, p.stdout + p.stderr
    assert (out / "study.sbatch").is_file() and os.access(out / "submit.sh", os.X_OK)
    cases = ["specimen", "swcc", "mr_Sr05"]

    # 1. submit; 2. cancel the Mr task once it wrote a restart file
    p = subprocess.run([str(out / "submit.sh")], env=env, capture_output=True, text=True, cwd=tmp_path)
    assert p.returncode == 0, p.stdout + p.stderr
    array = p.stdout.split()[-1]  # "Submitted batch job N"
    mr = out / "mr_Sr05"
    _wait_for("the Mr case's first restart file", lambda: any((mr / "restart").glob("mr.*.*")), 900, 1.0)
    subprocess.run(["scancel", f"{array}_2"], env=env, check=True)
    _wait_for("the queue to empty", lambda: _queue_empty(env), 300)
    assert not (mr / "done.json").exists()  # it was stopped before its end
    finished = {c: (out / c / "done.json").read_text() for c in ("specimen", "swcc")}
    mtimes = {c: (out / c / "done.json").stat().st_mtime_ns for c in finished}
    swcc_log = (out / "swcc" / "log.liggghts").stat().st_mtime_ns

    # 3. resubmit: finished cases skipped, the Mr case continues
    p = subprocess.run([str(out / "submit.sh")], env=env, capture_output=True, text=True, cwd=tmp_path)
    assert p.returncode == 0, p.stdout + p.stderr
    array2 = p.stdout.split()[-1]
    _wait_for("the resubmitted study", lambda: _queue_empty(env), 900, 1.0)
    for c in finished:
        assert (out / c / "done.json").read_text() == finished[c]
        assert (out / c / "done.json").stat().st_mtime_ns == mtimes[c]
    assert (out / "swcc" / "log.liggghts").stat().st_mtime_ns == swcc_log  # not run again
    logs = {k: (out / f"slurm-{array2}_{k}.out").read_text() for k in (1, 2)}
    assert "finished before, skipped" in logs[1]
    assert "continuing from mr." in logs[2], logs[2][-2000:]
    screen = (mr / "screen.txt").read_text()  # the continued run's LIGGGHTS output
    assert "Reading restart file" in screen and "wetted to Sr" not in screen  # not wetted (nor loaded) again

    # 4. every case's results
    from unsatpost.mr import read_cycles, read_history
    from unsatpost.swcc import read_series

    for c in cases:
        assert json.loads((out / c / "done.json").read_text())["case"] == c
    assert len(read_series(out / "swcc" / "log.liggghts")["Sr"]) >= 10
    cyc = read_cycles(mr / "cycles.txt")
    assert list(cyc["seq"]) == [6, 8] and list(cyc["cycle"]) == [1, 1] and all(cyc["Mr_Pa"] > 0)
    w = read_history(mr / "history.txt")["total_water_m3"]
    assert w[0] > 0 and max(abs(w / w[0] - 1)) < 1e-12
