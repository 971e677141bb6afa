"""A job on an existing specimen (``MainJob.specimen_file``): the specimen
case copies the data file and its ``.json`` instead of running
``inputs/prepare_specimen.in`` (the paper-scale wet test of
``inputs/jobs/paper_scale_sr10.json`` runs on the shipped 20,000-grain
specimen this way).  The copies are compared byte for byte with the
source (gzipped and plain); LIGGGHTS is never started (the executable
passed does not exist)."""
from __future__ import annotations

import gzip
import json
from pathlib import Path

import pytest

from conftest import ROOT
from unsatpost.pipeline import run_cases
from unsatpost.run import MainJob, load_job

DATA = "LAMMPS data file via write_data\n\n2 atoms\n1 atom types\n"
META = {"e": 0.358, "particles": 2}


def _specimen(d: Path, gz: bool) -> Path:
    (d / "spec.json").write_text(json.dumps(META))
    if gz:
        with gzip.open(d / "spec.data.gz", "wt") as f:
            f.write(DATA)
        return d / "spec.data.gz"
    (d / "spec.data").write_text(DATA)
    return d / "spec.data"


@pytest.mark.parametrize("gz", [False, True])
def test_specimen_case_copies_the_file(tmp_path, gz):
    src = _specimen(tmp_path, gz)
    job = MainJob(specimen_file=str(src), saturations=(0.1,), exact_swcc="", exact_saturations=())
    cases = job.cases()
    assert cases[0].name == "specimen" and cases[0].deck is None
    # the later cases read the copy, as they read a prepared specimen
    assert cases[1].variables["specimen"] == "../specimen/specimen.data"
    out = tmp_path / "job"
    walls = run_cases(tmp_path / "no_such_lmp", cases[:1], out, 2)
    wd = out / "specimen"
    assert (wd / "specimen.data").read_text() == DATA
    assert json.loads((wd / "specimen.json").read_text()) == META
    done = json.loads((wd / "done.json").read_text())
    assert done["runs"] == 0 and walls == {"specimen": 0.0}


def test_specimen_file_missing_json_names_it(tmp_path):
    (tmp_path / "spec.data").write_text(DATA)
    job = MainJob(specimen_file=str(tmp_path / "spec.data"))
    with pytest.raises(FileNotFoundError, match="spec.json"):
        run_cases(tmp_path / "no_such_lmp", job.cases()[:1], tmp_path / "job", 1)


def test_specimen_file_must_be_a_data_file(tmp_path):
    (tmp_path / "spec.txt").write_text(DATA)
    job = MainJob(specimen_file=str(tmp_path / "spec.txt"))
    with pytest.raises(ValueError, match=r"\.data or \.data\.gz"):
        run_cases(tmp_path / "no_such_lmp", job.cases()[:1], tmp_path / "job", 1)


def test_job_file_specimen_relative_to_the_job_file(tmp_path):
    sub = tmp_path / "jobs"
    sub.mkdir()
    _specimen(tmp_path, gz=False)
    (sub / "job.json").write_text(json.dumps({"specimen_file": "../spec.data", "saturations": [0.1]}))
    assert Path(load_job(sub / "job.json").specimen_file) == (tmp_path / "spec.data").resolve()


def test_shipped_paper_scale_job_reads_the_shipped_specimen():
    job = load_job(ROOT / "inputs" / "jobs" / "paper_scale_sr10.json")
    assert Path(job.specimen_file) == (ROOT / "inputs" / "specimens" / "paper_gap_20k.data.gz").resolve()
    assert Path(job.specimen_file).is_file()
    assert job.saturations == (0.1,) and job.contact == "pfc" and job.cycles == 5
    names = [c.name for c in job.cases()]
    assert names == ["specimen", "swcc", "mr_Sr10"]
