"""SWCC analyses on synthetic data with known answers (issue 5):
van Genuchten parameters recovered from an exact curve, the air-entry and
residual suctions of the graphical construction against a direct numerical
construction, and Eq. (1)'s suction stress by hand."""
from __future__ import annotations

import numpy as np
import pytest

from unsatpost.swcc import air_entry_and_residual, fit_van_genuchten, suction_stress, van_genuchten

TRUE = dict(alpha=0.8, n=2.6, sr_res=0.04)  # 1/kPa, -, - (a sand-like SWCC, air entry near 1 kPa)


def test_van_genuchten_fit_recovers_exact_curve():
    s = np.logspace(-1.5, 1.5, 15)  # 0.03-30 kPa, like the paper's Fig. 9 range
    sr = van_genuchten(s, **TRUE)
    fit = fit_van_genuchten(s, sr)
    assert fit["alpha_per_kPa"] == pytest.approx(TRUE["alpha"], rel=1e-6)
    assert fit["n"] == pytest.approx(TRUE["n"], rel=1e-6)
    assert fit["sr_res"] == pytest.approx(TRUE["sr_res"], abs=1e-7)
    assert fit["rmse"] < 1e-8 and fit["r2"] > 1 - 1e-12 and fit["points"] == 15


def test_van_genuchten_fit_with_noise_and_nonpositive_suction():
    rng = np.random.default_rng(7)
    s = np.logspace(-1.5, 1.5, 40)
    noise = rng.normal(0, 0.005, s.size)
    sr = van_genuchten(s, **TRUE) + noise
    fit = fit_van_genuchten(np.r_[s, -0.1, 0.0], np.r_[sr, 0.99, 1.0])  # s <= 0 points are left out
    assert fit["points"] == 40
    assert fit["alpha_per_kPa"] == pytest.approx(TRUE["alpha"], rel=0.05)
    assert fit["n"] == pytest.approx(TRUE["n"], rel=0.05)
    # least squares does at least as well as the true parameters (the noise's own RMS)
    rms = float(np.sqrt(np.mean(noise ** 2)))
    assert 0.8 * rms < fit["rmse"] <= rms
    with pytest.raises(ValueError, match="at least 4 points"):
        fit_van_genuchten([1, 2, 3], [0.5, 0.4, 0.3])


def test_air_entry_and_residual_against_numerical_construction():
    fit = {"alpha_per_kPa": TRUE["alpha"], "n": TRUE["n"], "m": 1 - 1 / TRUE["n"], "sr_res": TRUE["sr_res"],
           "sr_sat": 1.0}
    r = air_entry_and_residual(fit)
    # independent: the inflection of Sr(log10 s) and its tangent, numerically
    x = np.linspace(-3, 3, 600001)
    y = van_genuchten(10 ** x, TRUE["alpha"], TRUE["n"], TRUE["sr_res"])
    d1 = np.gradient(y, x)
    k = np.argmin(d1)  # steepest descent = inflection
    assert 10 ** x[k] == pytest.approx(r["inflection_kPa"], rel=1e-4)
    assert d1[k] == pytest.approx(r["slope_per_decade"], rel=1e-6)
    aev = 10 ** (x[k] + (1.0 - y[k]) / d1[k])
    res = 10 ** (x[k] + (TRUE["sr_res"] - y[k]) / d1[k])
    assert r["air_entry_kPa"] == pytest.approx(aev, rel=1e-4)
    assert r["residual_suction_kPa"] == pytest.approx(res, rel=1e-4)
    assert r["air_entry_kPa"] < r["inflection_kPa"] < r["residual_suction_kPa"] and r["sr0"] == TRUE["sr_res"]


def test_suction_stress_eq1_by_hand():
    # Sr 50 %, Sr0 10 %, s = 4 kPa: (50 - 10) / (100 - 10) x 4 = 1.7778 kPa
    assert suction_stress(0.5, 4.0, 0.1) == pytest.approx(40 / 90 * 4, rel=1e-15)
    # saturated: p_s = s; at or below Sr0: 0
    np.testing.assert_allclose(suction_stress([1.0, 0.1, 0.05], [2.0, 5.0, 9.0], 0.1), [2.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="Sr0"):
        suction_stress(0.5, 1.0, 1.0)
