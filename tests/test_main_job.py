"""The main job end to end on a tiny case (issue 5, Sec. 4): ``unsatpost
run`` through the CLI (wetting series, Mr tests at two saturations,
report; its specimen case, the same pipeline case, is prepared once for the
session by tests/conftest.py and also tested in tests/test_decks.py), the
``summary.json`` contract, the figures and tables, the notebook executed on
the output, and resume after a kill.

References: the contract's keys (issue 5), the wetting targets (Sr within
0.5 percentage points, from the deck's own report), water conservation
(1e-12), and for the resume the uninterrupted run's Mr (1 %; the same
decomposition gives the same numbers, so in practice they are equal)."""
from __future__ import annotations

import json
import os
import signal
import time
from pathlib import Path

import pytest

from conftest import ROOT, start_main_job


def test_summary_contract(main_job_run):
    out, text = main_job_run
    s = json.loads((out / "summary.json").read_text())
    for k in ("swcc", "mr", "suction_stress", "water_conservation_rel_error", "particles", "mpi_ranks",
              "wall_seconds"):
        assert k in s, k
    assert s["mpi_ranks"] == 2 and s["particles"] > 300 and s["wall_seconds"] > 0
    assert len(s["swcc"]) >= 12
    for r in s["swcc"]:
        assert set(r) >= {"N", "Sr", "suction_kPa", "meniscus_fraction", "bulk_fraction"}
        assert r["meniscus_fraction"] + r["bulk_fraction"] == pytest.approx(1.0)
    # two saturations x two deviator stresses, Sr in per cent within 0.5 points of the targets
    assert len(s["mr"]) == 4
    for r in s["mr"]:
        assert set(r) >= {"Sr", "sigma_c_kPa", "sigma_d_kPa", "cycle", "Mr_MPa"}
        assert min(abs(r["Sr"] - 5), abs(r["Sr"] - 40)) < 0.5
        assert r["sigma_c_kPa"] == pytest.approx(27.6) and r["Mr_MPa"] > 0
    assert sorted({r["sigma_d_kPa"] for r in s["mr"]}) == pytest.approx([13.8, 41.4], rel=0.02)
    assert all(set(r) >= {"Sr", "p_s_kPa"} for r in s["suction_stress"])
    assert s["water_conservation_rel_error"] < 1e-12
    # progress lines: case k of n, elapsed, remaining
    assert "case 3/6" in text and "remaining" in text
    # the exact-bridge runs beside the toroidal ones: the same water (both
    # give a bridge the toroidal volume of neck N R2 at its gap:
    # docs/model.md Sec. 9), so Sr within 1 %; the exact suction above the
    # toroidal one where the bridges are concave (the toroid's suction is
    # 3.8-17.5 % low for single bridges, docs/model.md Sec. 9's table)
    bm = s["bridge_models"]
    assert [r["N"] for r in bm["swcc"]] == pytest.approx([0.4, 0.6, 0.8])
    for r in bm["swcc"]:
        assert r["Sr_exact"] == pytest.approx(r["Sr_toroidal"], rel=0.01)
    for r in bm["swcc"][:2]:
        assert r["suction_toroidal_kPa"] > 0 and 1.0 < r["suction_exact_over_toroidal"] < 1.3
    assert [r["sigma_d_kPa"] for r in bm["mr"]] == pytest.approx([13.8, 41.4], rel=0.02)
    assert all(r["Mr_exact_MPa"] > 0 and r["Mr_toroidal_MPa"] > 0 for r in bm["mr"])


def test_report_files(main_job_run):
    out, _ = main_job_run
    for f in ("report.md", "swcc.csv", "mr.csv", "mr_cycles.csv", "table2.csv", "suction_stress.csv",
              "capillary_stress.csv", "fig_swcc.png", "fig_loops.png", "fig_mr.png", "fig_displacement.png",
              "fig_suction_stress.png", "fig_bridges.png", "bridge_models.csv", "bridge_models_mr.csv"):
        assert (out / f).stat().st_size > 0, f
    md = (out / "report.md").read_text()
    assert "## Toroidal and exact bridges" in md
    for f in ("fig_swcc.png", "fig_loops.png", "fig_mr.png", "fig_displacement.png", "fig_suction_stress.png",
              "fig_bridges.png"):
        assert f"]({f})" in md
    s = json.loads((out / "summary.json").read_text())
    assert len(s["capillary_stress"]) == len(s["swcc"]) and all(r["p_cap_kPa"] > 0 for r in s["capillary_stress"])
    assert (out / "fig_mr.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # 'unsatpost report' of the directory alone reads the job the run recorded
    # (job.json): the same job in the summary, the same contact-law line
    from unsatpost.cli import main

    law = [l for l in md.splitlines() if l.startswith("Contact law:")]
    assert json.loads((out / "job.json").read_text()) == s["job"] and len(law) == 1
    assert main(["report", str(out)]) == 0
    assert json.loads((out / "summary.json").read_text())["job"] == s["job"]
    assert [l for l in (out / "report.md").read_text().splitlines() if l.startswith("Contact law:")] == law


def test_notebook_executes(main_job_run):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    out, _ = main_job_run
    nb = nbformat.read(ROOT / "post" / "notebooks" / "explore_run.ipynb", as_version=4)
    old = os.environ.get("UNSAT_RESULTS")
    os.environ["UNSAT_RESULTS"] = str(out)
    try:
        nbclient.NotebookClient(nb, timeout=300, kernel_name="python3").execute()
    finally:
        if old is None:
            del os.environ["UNSAT_RESULTS"]
        else:
            os.environ["UNSAT_RESULTS"] = old
    printed = "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []))
    assert "particles" in printed and "Mr" in printed


def _running(text: str) -> bool:
    """Whether a process runs whose command line contains ``text`` (/proc)."""
    for d in Path("/proc").iterdir():
        if d.name.isdigit() and d.name != str(os.getpid()):
            try:
                if text.encode() in (d / "cmdline").read_bytes():
                    return True
            except OSError:
                continue
    return False


def test_resume_after_kill(main_job_run, tiny_job_file, tmp_path):
    """Kill the job while the second Mr case runs (once it has written a
    restart file), run it again: the finished cases are skipped (their
    done.json untouched), the killed one continues from its newest restart
    file, and the summary agrees with the uninterrupted run's (Mr to 1 %:
    trajectories part by round-off after a restart)."""
    import shutil

    ref_out, _ = main_job_run
    out = tmp_path / "results"
    finished = ("specimen", "swcc", "mr_Sr05", "swcc_exact", "mr_Sr40_exact")
    for c in finished:  # finished cases of an earlier start (saves their time)
        shutil.copytree(ref_out / c, out / c)
    p = start_main_job(out, tiny_job_file)
    deadline = time.time() + 1200
    rdir = out / "mr_Sr40" / "restart"
    while time.time() < deadline and not (rdir.exists() and list(rdir.glob("mr.2.*"))):
        if p.poll() is not None:
            pytest.fail("the job ended before it could be killed:\n" + p.stdout.read()[-2000:])
        time.sleep(0.5)
    os.killpg(p.pid, signal.SIGKILL)
    p.wait()
    # the MPI ranks are not in the job's process group: wait until none of
    # them runs (one still flushing its history rows into the continued
    # run's file cut a row in two, measured)
    while time.time() < deadline and _running(str(out)):
        time.sleep(0.2)
    done = {c: (out / c / "done.json").stat().st_mtime for c in finished}
    assert not (out / "mr_Sr40" / "done.json").exists()
    p = start_main_job(out, tiny_job_file)
    text, _ = p.communicate(timeout=1500)
    assert p.returncode == 0, text[-3000:]
    assert text.count("finished before, skipped") == len(finished)
    assert "mr_Sr40: continuing from mr.2." in text
    # it did continue: LIGGGHTS read the restart file and did not wet the
    # specimen again (a fresh start wets it; until 2026-12-16 every continued
    # run failed on the deck and the pipeline silently started it again)
    screen = (out / "mr_Sr40" / "screen.txt").read_text()
    assert "Reading restart file" in screen and "wetted to Sr" not in screen
    assert "cannot be read" not in text
    assert {c: (out / c / "done.json").stat().st_mtime for c in done} == done
    a = json.loads((ref_out / "summary.json").read_text())
    b = json.loads((out / "summary.json").read_text())
    for ra, rb in zip(a["mr"], b["mr"]):
        assert rb["Mr_MPa"] == pytest.approx(ra["Mr_MPa"], rel=0.01)
    assert [r["Sr"] for r in b["swcc"]] == [r["Sr"] for r in a["swcc"]]
