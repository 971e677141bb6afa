"""Wetting series on one packing and the Sr(N) fit (issue 3, section 4)."""
from __future__ import annotations

import json

import numpy as np
import pytest

from conftest import INPUTS, run_lmp
from unsatpost.cli import main as cli
from unsatpost.swcc import PAPER_EQ2, fit_sr_polynomial, read_series


def test_fit_recovers_an_exact_polynomial():
    N = np.linspace(0.05, 0.95, 13)
    coef = [3.0, -2.0, 10.0, 40.0, 1.0, 0.5]
    fit = fit_sr_polynomial(N, np.polyval(coef, N))
    np.testing.assert_allclose(fit["coefficients"], coef, rtol=1e-8, atol=1e-8)
    assert fit["rmse"] < 1e-9


def test_paper_eq2_as_printed():
    # docs/model.md: the printed Eq. (2) gives 14.5 at N = 0.62, not the 40 % of the text
    assert np.polyval(PAPER_EQ2, 0.62) == pytest.approx(14.5, abs=0.05)


@pytest.fixture(scope="module")
def series(tmp_path_factory, built):
    work = tmp_path_factory.mktemp("swcc")
    run_lmp(INPUTS / "swcc_series.in", work, 2, dict(out=work, n=5))
    return work, read_series(work / "log.liggghts")


def test_series_covers_n_and_splits_water(series):
    work, s = series
    N, Sr = s["N"], s["Sr"]
    assert len(N) >= 12 and N.min() <= 0.05 and N.max() >= 0.9
    assert np.all(np.diff(Sr) > 0)                 # more water at every larger neck
    assert Sr[0] < 0.02                            # below 2 % at the smallest N
    # meniscus water only at small N; bulk water once the caps overlap in triangles
    assert s["bulk_bonds"][0] == 0 and s["bulk_bonds"][-1] > 0
    assert np.all(s["meniscus_bonds"] + s["bulk_bonds"] == s["bridges"])
    # the log prints 12 significant digits: the parts add up to that precision
    np.testing.assert_allclose(s["meniscus_water_m3"] + s["bulk_water_m3"], s["bridge_water_m3"], rtol=2e-11)
    crossing = N[np.argmax(s.bulk_fraction > 0.5)]
    assert 0.3 < crossing < 0.7


def test_cli_writes_table_fit_and_plot(series, tmp_path):
    work, s = series
    assert cli(["swcc", str(work / "log.liggghts"), "--out", str(tmp_path)]) == 0
    fit = json.loads((tmp_path / "swcc_fit.json").read_text())
    assert len(fit["fit_Sr_percent_of_N"]["coefficients"]) == 6
    assert fit["fit_Sr_percent_of_N"]["max_abs_residual"] < 1.0  # per cent points, 13 points, 6 coefficients
    assert len(fit["swcc"]) == len(s["N"]) and {"N", "Sr", "suction_kPa", "meniscus_fraction",
                                                 "bulk_fraction"} <= set(fit["swcc"][0])
    assert (tmp_path / "swcc.png").stat().st_size > 10000
    assert (tmp_path / "swcc.csv").read_text().startswith("N,Sr,")


@pytest.fixture(scope="module")
def overlap_runs(tmp_path_factory, built):
    out = {}
    for np_ranks in (1, 2, 4):
        work = tmp_path_factory.mktemp(f"overlap{np_ranks}")
        run_lmp(INPUTS / "swcc_series.in", work, np_ranks, dict(out=work, n=5, overlap=64))
        out[np_ranks] = read_series(work / "log.liggghts")
    return out


def test_overlapping_water_counted_once(overlap_runs):
    """overlap_samples 64 (the default): where bridges overlap (bulk water,
    N >= 0.5 here) the water counted once is less than the sum of the bridge
    volumes, much less at large N, Sr stays below 100 % up to N = 0.95, and
    nothing changes where no water overlaps; Sr (the paper's, summed) is the
    total water over the void volume and exceeds 100 % at large N."""
    s = overlap_runs[1]
    raw = s["bridge_water_m3"]
    once = s["water_once_m3"]
    alone = s["bulk_bonds"] == 0
    np.testing.assert_allclose(once[alone], raw[alone], rtol=1e-11)  # 12-digit log
    assert np.all(once[~alone] < raw[~alone]) and once[-1] < 0.6 * raw[-1]
    assert np.all(s["Sr_once"] < 1.0) and s["Sr_once"][-1] > 0.5
    np.testing.assert_allclose(s["Sr_once"], once / s["void_volume_m3"], rtol=1e-10)
    np.testing.assert_allclose(s["Sr"], raw / s["void_volume_m3"], rtol=1e-10)  # no films before wetting
    assert s["Sr"][-1] > 1.0
    np.testing.assert_allclose(s["overlap_m3"], raw - once, rtol=1e-9, atol=1e-20)


@pytest.mark.parametrize("np_ranks", [2, 4])
def test_overlap_count_rank_independent(overlap_runs, np_ranks):
    """The sample points depend on geometry only, each half of a bridge is
    estimated by the owner of its particle: the same on 1, 2 and 4 ranks
    (to the 12 digits the log prints), although create_atoms numbers the
    atoms differently on each."""
    for col in ("water_once_m3", "Sr", "Sr_once"):
        np.testing.assert_allclose(overlap_runs[np_ranks][col], overlap_runs[1][col], rtol=1e-11, atol=0)
