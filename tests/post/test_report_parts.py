"""Synthetic checks of the report's parts (issue 5): VTK reader through
meshio, displacement field by direction (Fig. 16), the sequence peak
targets and the water drift read from a Mr history, the specimen scaler.
Every expected value is constructed by hand in the test."""
from __future__ import annotations

import json
from pathlib import Path
import math

import meshio
import numpy as np
import pytest

from unsatpost.readers import MalformedFileError, read_vtk
from unsatpost.report import displacement_by_direction, sequence_peak_targets, water_drift
from unsatpost.specimen import DataFileError, scale_data, scale_specimen_json
from unsatpost.swcc import bulk_crossover_sr


def _dump(path, ids, types, x):
    lines = ["ITEM: TIMESTEP", "0", "ITEM: NUMBER OF ATOMS", str(len(ids)), "ITEM: BOX BOUNDS ff ff ff",
             "-1 1", "-1 1", "-1 1", "ITEM: ATOMS id type x y z radius"]
    for i, t, p in zip(ids, types, x):
        lines.append(f"{i} {t} {float(p[0])!r} {float(p[1])!r} {float(p[2])!r} 1e-4")
    path.write_text("\n".join(lines) + "\n")


def test_vtk_reader_points_and_fields(tmp_path):
    pts = np.array([[0.0, 0.0, 0.0], [1e-3, 0.0, 0.0], [0.0, 2e-3, 1e-3]])
    m = meshio.Mesh(pts, [("vertex", np.arange(3).reshape(-1, 1))],
                    point_data={"radius": np.array([1e-4, 2e-4, 3e-4]), "v": np.arange(9.0).reshape(3, 3)})
    f = tmp_path / "p.vtk"
    m.write(f)
    t = read_vtk(f)
    assert t.columns == ["x", "y", "z", "radius", "v_0", "v_1", "v_2"]
    np.testing.assert_array_equal(t["y"], pts[:, 1])
    np.testing.assert_array_equal(t["radius"], [1e-4, 2e-4, 3e-4])
    np.testing.assert_array_equal(t["v_2"], [2.0, 5.0, 8.0])


@pytest.mark.parametrize("damage", ["truncated", "empty", "garbage"])
def test_vtk_reader_broken_files(tmp_path, damage):
    pts = np.random.default_rng(1).random((50, 3))
    m = meshio.Mesh(pts, [("vertex", np.arange(50).reshape(-1, 1))], point_data={"r": np.ones(50)})
    good = tmp_path / "good.vtk"
    m.write(good, binary=False)
    bad = tmp_path / "bad.vtk"
    text = good.read_text()
    bad.write_text({"truncated": text[: len(text) // 3], "empty": "", "garbage": "not a vtk file\n1 2 3\n"}[damage])
    with pytest.raises(MalformedFileError, match="bad.vtk"):
        read_vtk(bad)


def test_displacement_by_direction_known_field(tmp_path):
    # 8 grains on a ring of radius 2 mm around (1, 1) mm; the even ones move
    # radially outwards by 3 um, the odd ones straight down by 5 um; one
    # platen particle (type 2) moves a lot and must be ignored
    n = 8
    ang = np.linspace(0, 2 * np.pi, n, endpoint=False)
    x0 = np.c_[1e-3 + 2e-3 * np.cos(ang), 1e-3 + 2e-3 * np.sin(ang), np.full(n, 5e-3)]
    u = np.zeros_like(x0)
    u[0::2, 0] = 3e-6 * np.cos(ang[0::2])
    u[0::2, 1] = 3e-6 * np.sin(ang[0::2])
    u[1::2, 2] = -5e-6
    ids = list(range(1, n + 1)) + [99]
    types = [1] * n + [2]
    _dump(tmp_path / "a.dump", ids, types, np.vstack([x0, [[0, 0, 0]]]))
    _dump(tmp_path / "b.dump", ids[::-1], types[::-1], np.vstack([x0 + u, [[1, 1, 1]]])[::-1])
    d = displacement_by_direction(tmp_path / "a.dump", tmp_path / "b.dump", nbins=4)
    # sectors of 90 degrees centred at 45, 135, 225, 315: outward (0 deg) is in
    # the first, downward (270 deg) in the fourth
    assert d["count"] == [4, 0, 0, 4]
    assert d["mean_m"][0] == pytest.approx(3e-6, rel=1e-9)
    assert d["mean_m"][3] == pytest.approx(5e-6, rel=1e-9)
    assert d["mean_radial_m"] == pytest.approx(1.5e-6, rel=1e-9)
    assert d["mean_axial_m"] == pytest.approx(-2.5e-6, rel=1e-9)


def test_displacement_needs_columns(tmp_path):
    (tmp_path / "a.dump").write_text("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n"
                                     "0 1\n0 1\n0 1\nITEM: ATOMS id x y z\n1 0 0 0\n")
    with pytest.raises(MalformedFileError, match="type"):
        displacement_by_direction(tmp_path / "a.dump", tmp_path / "a.dump")


def test_history_peak_targets_and_water_drift(tmp_path):
    from unsatpost.mr import HISTORY_COLUMNS
    rows = []
    for k in range(40):
        seq = 6 if k < 20 else 8
        qt = (1.38e3 + 12.42e3 * math.sin(math.pi * (k % 20) / 19) ** 2) if seq == 6 else \
            (4.14e3 + 37.26e3 * math.sin(math.pi * (k % 20) / 19) ** 2)
        w = 1e-9 * (1 + (2e-13 if k == 33 else 0.0))
        rows.append([k * 1e-4, seq, 1, qt, qt, 0, 0, 0, 0.4, 100, 1e-4, w, 0, 0, 0])
    f = tmp_path / "history.txt"
    np.savetxt(f, rows, header=" ".join(HISTORY_COLUMNS))
    pk = sequence_peak_targets(f)
    assert set(pk) == {6, 8}
    assert pk[6] == pytest.approx(13.8e3, rel=1e-2) and pk[8] == pytest.approx(41.4e3, rel=1e-2)
    assert water_drift(f) == pytest.approx(2e-13, rel=1e-3)
    dry = np.array(rows)
    dry[:, HISTORY_COLUMNS.index("total_water_m3")] = 0
    np.savetxt(f, dry, header=" ".join(HISTORY_COLUMNS))
    assert water_drift(f) == 0.0


def test_crossover_interpolates():
    recs = [{"Sr": 10.0, "bulk_fraction": 0.0}, {"Sr": 20.0, "bulk_fraction": 0.25}, {"Sr": 30.0, "bulk_fraction": 0.75}]
    assert bulk_crossover_sr(recs) == pytest.approx(25.0)
    assert bulk_crossover_sr(recs[:2]) is None


def test_bridge_models_pair_the_two_runs(tmp_path):
    """The toroidal and exact runs paired by neck ratio and by case and
    deviator stress (numbers made up here; crossovers by hand: linear
    between the two series points, 3 + 13 (0.5 / 0.6) and 3 + 13 (0.5 / 0.8))."""
    from unsatpost.bridge_models import compare_bridge_models, draw_bridge_models, markdown_bridge_models

    tor = [{"N": 0.4, "Sr": 3.0, "suction_kPa": 1.0, "bulk_fraction": 0.0},
           {"N": 0.6, "Sr": 16.0, "suction_kPa": 0.2, "bulk_fraction": 0.6},
           {"N": 0.9, "Sr": 80.0, "suction_kPa": -0.05, "bulk_fraction": 0.8}]
    ex = [{"N": 0.4, "Sr": 3.0, "suction_kPa": 1.1, "bulk_fraction": 0.0},
          {"N": 0.6, "Sr": 16.0, "suction_kPa": 0.25, "bulk_fraction": 0.8}]
    tor_mr = [{"case": "mr_Sr40", "Sr": 40.1, "sigma_d_kPa": 13.8, "Mr_MPa": 2.0, "cycle": 5},
              {"case": "mr_Sr40", "Sr": 40.1, "sigma_d_kPa": 41.4, "Mr_MPa": 1.8, "cycle": 5},
              {"case": "mr_Sr05", "Sr": 5.0, "sigma_d_kPa": 13.8, "Mr_MPa": 3.0, "cycle": 5}]
    ex_mr = [{"case": "mr_Sr40_exact", "Sr": 40.0, "sigma_d_kPa": 13.8, "Mr_MPa": 2.1, "cycle": 5},
             {"case": "mr_Sr40_exact", "Sr": 40.0, "sigma_d_kPa": 41.4, "Mr_MPa": 1.71, "cycle": 5}]
    m = compare_bridge_models(tor, ex, tor_mr, ex_mr)
    assert [r["N"] for r in m["swcc"]] == [0.4, 0.6]  # the exact series' points
    assert m["swcc"][1]["suction_exact_over_toroidal"] == pytest.approx(1.25)
    assert m["swcc"][1]["bulk_fraction_toroidal"] == 0.6 and m["swcc"][1]["bulk_fraction_exact"] == 0.8
    assert m["crossover_Sr"]["toroidal"] == pytest.approx(3 + 13 * 0.5 / 0.6)
    assert m["crossover_Sr"]["exact"] == pytest.approx(3 + 13 * 0.5 / 0.8)
    assert [(r["case"], r["sigma_d_kPa"]) for r in m["mr"]] == [("mr_Sr40", 13.8), ("mr_Sr40", 41.4)]
    assert [r["Mr_exact_over_toroidal"] for r in m["mr"]] == pytest.approx([1.05, 0.95])
    md = "\n".join(markdown_bridge_models(m))
    assert "| 0.6 | 16 | 16 | 0.2 | 0.25 | 1.250 | 0.600 | 0.800 |" in md
    assert "| mr_Sr40 | 41.4 | 5 | 40.1 | 40.0 | 1.800 | 1.710 | 0.950 |" in md
    (fig, _), = draw_bridge_models(tmp_path, m)
    assert (tmp_path / fig).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_scale_specimen_data(tmp_path):
    src = tmp_path / "s.data"
    src.write_text("LAMMPS data file\n\n2 atoms\n1 atom types\n\n-1e-3 1e-3 xlo xhi\n-1e-3 1e-3 ylo yhi\n"
                   "0 3e-3 zlo zhi\n\nAtoms\n\n1 1 6e-4 2650 1e-4 2e-4 3e-4 0 0 0\n"
                   "2 1 9e-4 2650 -1e-4 0 1e-3 0 0 0\n\nVelocities\n\n1 1 2 3 4 5 6\n2 0 0 0 0 0 0\n")
    out = tmp_path / "o.data"
    assert scale_data(src, out, 0.5) == 2
    text = out.read_text().split("\n")
    a1 = next(l for l in text if l.startswith("1 1 ")).split()
    assert [float(v) for v in a1[2:7]] == pytest.approx([3e-4, 2650, 5e-5, 1e-4, 1.5e-4])
    assert any(l.split()[-2:] == ["zlo", "zhi"] and float(l.split()[1]) == pytest.approx(1.5e-3) for l in text)
    v1 = [l for l in text if l.startswith("1 ")][-1].split()
    assert [float(v) for v in v1[1:]] == pytest.approx([0.5, 1, 1.5, 4, 5, 6])
    js = tmp_path / "s.json"
    js.write_text(json.dumps({"e": 0.4, "diameter_m": 0.01, "solid_volume_m3": 8.0, "particles": 2}))
    d = scale_specimen_json(js, tmp_path / "o.json", 0.5)
    assert d["e"] == 0.4 and d["diameter_m"] == pytest.approx(0.005) and d["solid_volume_m3"] == pytest.approx(1.0)
    bad = tmp_path / "bad.data"
    bad.write_text("2 atoms\n\nAtoms\n\n1 1 6e-4 2650 1e-4\n")
    with pytest.raises(DataFileError, match="bad.data:5"):
        scale_data(bad, out, 0.5)


def test_history_of_a_continued_test(tmp_path):
    """A continued test appends from the restart's time on: the interrupted
    run's rows after that time are replaced by the continued run's."""
    from unsatpost.mr import HISTORY_COLUMNS, read_history
    row = lambda t, q: " ".join(str(v) for v in [t, 6, 1, q, q, 0, 0, 0, 0, 0, 0, 1e-9, 0, 0, 0])
    title = "# " + " ".join(HISTORY_COLUMNS)
    lines = [title] + [row(t, 1.0) for t in (0.0, 1.0, 2.0, 3.0, 4.0)] + [title] + \
            [row(t, 2.0) for t in (2.0, 3.0, 5.0)]
    f = tmp_path / "history.txt"
    f.write_text("\n".join(lines) + "\n")
    h = read_history(f)
    assert h["time_s"].tolist() == [0.0, 1.0, 2.0, 3.0, 5.0]
    assert h["q_target_Pa"].tolist() == [1.0, 1.0, 2.0, 2.0, 2.0]
    f.write_text(title + "\n" + row(0, 1) + "\n1 2 3\n")
    with pytest.raises(MalformedFileError, match="history.txt:3"):
        read_history(f)


def test_capillary_pressure_from_a_bond_dump(tmp_path):
    """Two bridges by hand: 2 N along x between centres 1 mm apart, 1 N along
    z 2 mm apart, and a dry pair (force 0): sigma_xx = 2 * 1e-3 / V,
    sigma_zz = 1 * 2e-3 / V, p_cap = (2e-3 + 2e-3) / (3 V)."""
    from unsatpost.capillary import bond_dump_pressure
    rows = ["1 2 0 0 0 0.001 0 0 2.0", "1 3 0 0 0 0 0 0.002 1.0", "4 5 5 5 5 6 5 5 0"]
    f = tmp_path / "bonds_0.5.local"
    f.write_text("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ENTRIES\n3\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
                 "ITEM: ENTRIES f_water[1] f_water[2] f_water[3] f_water[4] f_water[5] f_water[6] f_water[7] f_water[8] f_water[13]\n"
                 + "\n".join(rows) + "\n")
    V = 1e-6
    r = bond_dump_pressure(f, V)
    assert r["bonds"] == 2
    np.testing.assert_allclose(np.diag(r["tensor_Pa"]), [2e-3 / V, 0.0, 2e-3 / V], rtol=1e-12)
    assert r["p_cap_Pa"] == pytest.approx(4e-3 / (3 * V), rel=1e-12)
    f.write_text("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ENTRIES\n1\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
                 "ITEM: ENTRIES f_water[1] f_water[2]\n1 2\n")
    with pytest.raises(MalformedFileError, match="f_water"):
        bond_dump_pressure(f, V)


def test_remaining_time_uses_the_rate_of_each_deck():
    """The progress estimate: the running case at its own rate (at least what a
    finished case of its deck took), later cases at the rate a finished case
    of their deck had (numbers by hand)."""
    from unsatpost.pipeline import Case, remaining_seconds
    swcc = Case("swcc", Path("inputs/swcc_series.in"), chunks=15)
    mr1 = Case("mr_Sr05", Path("inputs/mr_test.in"), chunks=14)
    mr2 = Case("mr_Sr40", Path("inputs/mr_test.in"), chunks=14)
    # swcc half done (7 runs in 0.7 s) before any Mr case ran: Mr at the swcc rate
    assert remaining_seconds(swcc, 7, 0.7, [mr1, mr2], {}) == pytest.approx(8 * 0.1 + 28 * 0.1)
    # first Mr case 4 runs in 80 s, a finished wetting series known at 0.1 s/run
    rates = {"swcc_series.in": 0.1}
    assert remaining_seconds(mr1, 4, 80.0, [mr2], rates) == pytest.approx(10 * 20.0 + 14 * 20.0)
    # a finished Mr case at 25 s/run (350 s in all) sets the rate of the next one,
    # and bounds this one's rest from below by what it took: 350 - 80 > 10 * 20
    rates["mr_test.in"] = 25.0
    assert remaining_seconds(mr1, 4, 80.0, [mr2], rates) == pytest.approx((350.0 - 80.0) + 14 * 25.0)
    # slower than the finished one (50 s/run): its own rate, 500 s > 350 - 200
    assert remaining_seconds(mr1, 4, 200.0, [], rates) == pytest.approx(10 * 50.0)
    # faster so far (12 s/run: 48 s left): the finished case's total bounds it, 350 - 120
    assert remaining_seconds(mr1, 10, 120.0, [], rates) == pytest.approx(230.0)
    # the Mr deck's first runs take a second (reading the specimen): 2 runs in 1 s
    # must not predict 6 s for the case when the last Mr case took 350 s
    assert remaining_seconds(mr2, 2, 1.0, [], rates) == pytest.approx(349.0)
    assert remaining_seconds(mr2, 0, 0.0, [], rates) == pytest.approx(350.0)
    # unknown run counts or nothing done yet (and no case of the deck finished): no estimate
    assert remaining_seconds(Case("specimen", Path("p.in")), 3, 5.0, [], {}) is None
    assert remaining_seconds(mr1, 0, 0.0, [mr2], {"swcc_series.in": 0.1}) is None
    assert remaining_seconds(mr1, 2, 10.0, [Case("x", Path("p.in"))], rates) is None


def test_mr_run_count_matches_the_deck():
    """mr_runs against the run counts the Mr deck made in make run (measured:
    14 runs for cond 1, sequences 6 8 10, 2 cycles; results/mr_*/done.json).
    With 5 cycles, the default, a test that runs to its end makes 23 (the
    default's six cases reached T307's strain limit in sequence 10 and
    ended after 20, the progress lines' estimate then being an upper
    bound)."""
    from unsatpost.run import EXACT_NECK_RATIOS, MainJob, mr_runs
    assert mr_runs(1, 3, 2) == 14
    assert mr_runs(1, 3, 5) == 23
    assert mr_runs(0, 3, 5) == 1 + 1 + 18       # 3 x (0.9 + 5) = 17.7 -> 18 chunks
    # swcc (run 0 + 14 neck ratios), six Mr cases, swcc_exact (run 0 + 6), mr_Sr40_exact
    # swcc_exact: run 0 + one per neck ratio
    assert [c.chunks for c in MainJob().cases()][1:] == [15] + [23] * 6 + [1 + len(EXACT_NECK_RATIOS.split()), 23]
    assert [c.name for c in MainJob().cases()][-2:] == ["swcc_exact", "mr_Sr40_exact"]
    exact = MainJob().cases()[-1].variables
    assert exact["yl"] == "1" and exact["Nmax"] == "0.85" and exact["Sr"] == "0.4"
    # by default the exact Mr case is Sr 40 %'s, when the job runs that saturation
    assert [c.name for c in MainJob(saturations=(0.05,)).cases()][-1] == "swcc_exact"
    with pytest.raises(ValueError, match="exact_saturations: 0.3 is not one of the saturations"):
        MainJob(exact_saturations=(0.3,)).cases()
    with pytest.raises(ValueError, match="exact_swcc: neck ratios up to 0.85"):
        MainJob(exact_swcc="0.5 0.9").cases()


def test_recorded_runs_from_done_json(tmp_path):
    """``unsatpost report DIR`` takes ranks and wall time from the cases'
    done.json (written by pipeline.run_case): hand-made records."""
    from unsatpost.pipeline import recorded_runs

    assert recorded_runs(tmp_path) == {"mpi_ranks": None, "wall_seconds": None, "case_wall_seconds": {}}
    for name, wall, ranks in (("specimen", 75.25, 2), ("mr_Sr40", 290.0, 2)):
        (tmp_path / name).mkdir()
        (tmp_path / name / "done.json").write_text(json.dumps({"case": name, "wall_seconds": wall, "ranks": ranks}))
    r = recorded_runs(tmp_path)
    assert r["mpi_ranks"] == 2 and r["wall_seconds"] == 365.2  # 365.25 rounded to 0.1 s
    assert r["case_wall_seconds"] == {"specimen": 75.25, "mr_Sr40": 290.0}
    (tmp_path / "swcc").mkdir()
    (tmp_path / "swcc" / "done.json").write_text(json.dumps({"wall_seconds": 1.0, "ranks": 4}))
    assert recorded_runs(tmp_path)["mpi_ranks"] == "2, 4"
    (tmp_path / "swcc" / "done.json").write_text('{"wall_seconds": "soon"')
    with pytest.raises(MalformedFileError, match="swcc/done.json"):
        recorded_runs(tmp_path)


def test_paper_comparison_side_by_side():
    """A hand-made summary against the paper's Table 2 and Sec. 4 numbers:
    every row's values as constructed, the trends decided by hand."""
    from unsatpost.paper import TABLE2_MPA, compare_with_paper, markdown_table

    # Mr [MPa] at Sr 5 / 40 / 70 %: falls with Sr at 13.8 and 41.4 kPa, rises at 68.9
    mr = []
    for sd, vals in ((13.8, (3.6, 3.5, 3.4)), (41.4, (4.8, 4.7, 4.6)), (68.9, (7.8, 9.0, 10.0))):
        for sr, v in zip((5.0, 40.0, 70.0), vals):
            mr.append({"Sr": sr, "sigma_c_kPa": 27.6, "sigma_d_kPa": sd, "cycle": 2, "Mr_MPa": v})
    summary = {
        "table2": [{"sigma_d_kPa": 13.8, "Mr_max_MPa": 3.6, "Mr_min_MPa": 3.4},
                   {"sigma_d_kPa": 41.4, "Mr_max_MPa": 4.8, "Mr_min_MPa": 4.6},
                   {"sigma_d_kPa": 68.9, "Mr_max_MPa": 10.0, "Mr_min_MPa": 7.8}],
        "mr": mr,
        "swcc_fit": {"air_entry_and_residual": {"air_entry_kPa": 0.35, "residual_suction_kPa": 12.0}},
        "bulk_overtakes_meniscus_Sr": 31.5,
        "particles": 583,
    }
    rows = {r["quantity"]: r for r in compare_with_paper(summary)}
    r = rows["Mr max / min over Sr at 13.8 kPa deviator (MPa)"]
    assert (r["this_run"], r["paper"], r["this_run_value"], r["paper_value"]) == ("3.60 / 3.40", "4.09 / 4.08", 3.6, 4.09)
    assert rows["Mr max / min over Sr at 68.9 kPa deviator (MPa)"]["paper"] == "3.04 / 2.99"
    assert TABLE2_MPA[41.4] == (3.99, 3.98)  # the paper's Table 2, as printed
    # max Mr 3.6 < 4.8 < 10.0 rises with the deviator: "no"; the paper's falls
    assert rows["Mr falls as the deviator stress rises (max Mr)"]["this_run"].startswith("no (3.60, 4.80, 10.00")
    assert rows["Mr rises as Sr falls (least-squares slope of Mr on Sr < 0)"]["this_run"] == "at 2 of 3 deviator stresses"
    assert rows["Sr of the largest Mr at 13.8 kPa (%)"]["this_run_value"] == 5.0
    assert rows["SWCC: air-entry suction, Sr begins to fall (kPa)"]["this_run"] == "0.35"
    assert rows["SWCC: residual suction, Sr near zero (kPa)"]["paper_value"] == 10.0
    assert rows["Bulk water overtakes meniscus water at Sr (%)"]["this_run"] == "31.5"
    assert rows["particles"]["this_run"] == "583"
    assert rows["cycle Mr is reported from"]["this_run"] == "2"
    # a run whose Mr falls with the deviator and has no crossover
    summary["table2"] = [{"sigma_d_kPa": 13.8, "Mr_max_MPa": 4.0, "Mr_min_MPa": 3.9},
                         {"sigma_d_kPa": 41.4, "Mr_max_MPa": 3.9, "Mr_min_MPa": 3.8}]
    summary["bulk_overtakes_meniscus_Sr"] = None
    rows = {r["quantity"]: r for r in compare_with_paper(summary)}
    assert rows["Mr falls as the deviator stress rises (max Mr)"]["this_run"] == "yes"
    assert rows["Mr max / min over Sr at 68.9 kPa deviator (MPa)"]["this_run"] == "not run"
    assert rows["Bulk water overtakes meniscus water at Sr (%)"]["this_run"] == "does not in this series"
    md = markdown_table(compare_with_paper(summary))
    assert md[0].startswith("| quantity | this run | the paper |") and len(md) == 2 + len(rows)
    # 68.9 kPa stopped by T307 (a failing specimen, whose last-cycle Mr of 6.28
    # MPa would have made max Mr rise): the deviator reads "failed", and the
    # trend is decided over the two that report an Mr
    summary["mr_stopped"] = [{"Sr": 10.0, "sigma_c_kPa": 27.6, "sigma_d_kPa": 68.9, "cycle": 3, "Mr_MPa": 6.28,
                              "seq": 10, "case": "mr_Sr10"}]
    rows = {r["quantity"]: r for r in compare_with_paper(summary)}
    assert rows["Mr max / min over Sr at 68.9 kPa deviator (MPa)"]["this_run"] == \
        "failed: Sr 10 % stopped by T307 after cycle 3"
    assert rows["Mr falls as the deviator stress rises (max Mr)"]["this_run"] == "yes (over 13.8, 41.4 kPa; 68.9 kPa failed)"


# Screen lines of real LIGGGHTS 3.8 runs of inputs/mr_test.in (2026-12-16):
# a restart file cut to 300 kB (a kill while it was written), and the
# deck's old 'include' inside 'if' (which failed every continued run).
_CUT_SHORT = ["LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)\n", "Reading restart file ...\n", "  184751 atoms\n",
              "ERROR: Did not assign all atoms correctly (./src/read_restart.cpp:351)\n"]
_DECK_ERROR = ["Reading restart file ...\n", "  1399 atoms\n", "583 atoms in group spec\n",
               "ERROR: Cannot use include command within an if command (./src/input.cpp:846)\n"]


def test_restart_unreadable_only_for_the_restart_reader():
    """Only a failure of LIGGGHTS' restart reader (or a crash before the first
    run was set up) marks the restart file unreadable; a deck or fix error
    after the file was read does not (the old test matched 'restart' anywhere
    in the log tail -- 'Reading restart file' -- and so discarded every good
    restart file and silently started the case again from the beginning)."""
    from unsatpost.pipeline import restart_unreadable

    assert restart_unreadable(_CUT_SHORT)
    assert restart_unreadable(["Reading restart file ...\n", "ERROR: Invalid flag in peratom section of restart file\n"])
    assert restart_unreadable(["Reading restart file ...\n", "  1399 atoms\n"])  # died without an error line
    assert not restart_unreadable(_DECK_ERROR)
    assert not restart_unreadable(["Reading restart file ...\n", "Setting up run at Wed Dec 16 19:30:15 2026\n",
                                   "ERROR: fix servo/haversine: something (./fix_servo_haversine.cpp:1)\n"])
    # a good file of another bond record (another version): kept, the run stops
    # (fix unsat/bonds' message, src_ext/liggghts/fix_unsat_bonds.cpp, init)
    assert not restart_unreadable(["Reading restart file ...\n", "  28338 atoms\n",
                                   "ERROR: fix unsat/bonds: the wet bonds read_restart gave are not records of 33 values "
                                   "(written by another version of LIGGGHTS-Unsat?): continue with that version's "
                                   "lmp_unsat, or read_data and wet again (src_ext/liggghts/fix_unsat_bonds.cpp:46)\n"])


def _stand_in_lmp(path: Path, lines_for: dict) -> Path:
    """An executable that prints the screen lines given for the restart file
    it was asked to continue from (-var restart_file F), exits 1 after an
    ERROR line, else prints the done text."""
    table = {k: "".join(v) for k, v in lines_for.items()}
    path.write_text("#!/usr/bin/env python3\nimport sys\n"
                    f"table = {table!r}\n"
                    "a = sys.argv\n"
                    "f = a[a.index('restart_file') + 1].rsplit('/', 1)[-1] if 'restart_file' in a else ''\n"
                    "text = table.get(f, '')\n"
                    "sys.stdout.write(text)\n"
                    "sys.exit(1 if 'ERROR' in text else (print('MR_TEST_DONE') or 0))\n")
    path.chmod(0o755)
    return path


def test_run_case_drops_only_an_unreadable_restart(tmp_path):
    """run_case continues from the newest restart file; one that LIGGGHTS
    cannot read is removed and the next older one used; a good file whose
    run fails for another reason is kept and the failure raised."""
    from unsatpost.pipeline import Case, CaseFailed, run_case

    case = Case("mr_x", Path("deck.in"), done_text="MR_TEST_", restarts=True)
    rdir = tmp_path / "mr_x" / "restart"
    rdir.mkdir(parents=True)
    for f in ("mr.2.100", "mr.2.200"):
        (rdir / f).write_text("x")
    lmp = _stand_in_lmp(tmp_path / "lmp", {"mr.2.200": _CUT_SHORT, "mr.2.100": ["Reading restart file ...\n"]})
    run_case(lmp, case, tmp_path, 1)
    assert sorted(p.name for p in rdir.iterdir()) == ["mr.2.100"]
    assert (tmp_path / "mr_x" / "done.json").is_file()

    (tmp_path / "mr_x" / "done.json").unlink()
    lmp = _stand_in_lmp(tmp_path / "lmp", {"mr.2.100": _DECK_ERROR})
    with pytest.raises(CaseFailed, match="include command within an if"):
        run_case(lmp, case, tmp_path, 1)
    assert sorted(p.name for p in rdir.iterdir()) == ["mr.2.100"]


def test_continued_case_cuts_a_half_written_row(tmp_path):
    """A kill in the middle of a history row leaves the file without its
    last newline; before the case continues (run_case, from a restart
    file) that half row is cut, so that the continued run's rows start on a
    line of their own and read_history reads the file (measured: the tiny
    job killed during its second Mr case left 10 of a row's 15 values)."""
    from unsatpost.mr import HISTORY_COLUMNS, read_history
    from unsatpost.pipeline import Case, run_case

    wd = tmp_path / "mr_Sr40"
    (wd / "restart").mkdir(parents=True)
    (wd / "restart" / "mr.2.100").write_text("restart")
    row = " ".join(["1"] * len(HISTORY_COLUMNS))
    (wd / "history.txt").write_text(f"# {' '.join(HISTORY_COLUMNS)}\n0 {row[2:]}\n2 1 1 1 1 1 1 1 1 1")  # half a row
    (wd / "cycles.txt").write_text("# seq cycle\n6 1\n")  # complete: untouched
    lmp = _stand_in_lmp(tmp_path / "lmp", {"mr.2.100": ["Reading restart file ...\n"]})
    run_case(lmp, Case("mr_Sr40", Path("mr_test.in"), {}, restarts=True), tmp_path, 1)
    assert (wd / "history.txt").read_text().endswith(f"0 {row[2:]}\n")
    assert (wd / "cycles.txt").read_text() == "# seq cycle\n6 1\n"
    with open(wd / "history.txt", "a") as fh:  # the continued run's title and rows
        fh.write(f"# {' '.join(HISTORY_COLUMNS)}\n1 {row[2:]}\n")
    assert read_history(wd / "history.txt")["time_s"].tolist() == [0.0, 1.0]


def test_recorded_job(tmp_path):
    """The job a results directory was run with: main_run's job.json as a
    dict; None without one; a file that is not a JSON object fails naming
    the file and the line."""
    from unsatpost.readers import MalformedFileError
    from unsatpost.run import JOB_RECORD, MainJob, recorded_job

    assert recorded_job(tmp_path) is None
    from dataclasses import asdict

    job = json.loads(json.dumps(asdict(MainJob())))  # as JSON holds it (tuples become lists)
    (tmp_path / JOB_RECORD).write_text(json.dumps(job, indent=1) + "\n")
    assert recorded_job(tmp_path) == job and job["contact"] == MainJob().contact
    (tmp_path / JOB_RECORD).write_text('{\n "contact": "pfc",\n oops\n}\n')
    with pytest.raises(MalformedFileError, match=r"job.json:3: not JSON"):
        recorded_job(tmp_path)
    (tmp_path / JOB_RECORD).write_text("[1, 2]\n")
    with pytest.raises(MalformedFileError, match=r"job.json:1: not a JSON object"):
        recorded_job(tmp_path)
