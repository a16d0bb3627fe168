"""`classify`, `sensor_noise`, `ekf_measurement_noise`, `longest_interval` against their defining
relations (docs/theory.md §7, §10) and the library's documented examples."""

import math

import numpy as np
import pytest

import pseudonoise as pn


def incommensurate_std(c, mode):
    """docs/theory.md §2 (as in test_predict.py)."""
    d = 2 * math.pi * c
    if mode == "interpolate":
        v = 5 / 6 + math.cos(d) / 6 - 2 * (1 - math.cos(d)) / d**2
    else:
        v = 11 / 6 - 5 * math.cos(d) / 6 - 2 * (1 - math.cos(d)) * (math.sin(d) / d + math.cos(d) / d**2)
    return math.sqrt(v)


def test_classify_nearest_ratio_and_beat_period():
    # 1.501 is 0.001 from 3/2: near; beat period interval/(q·|δ|) = 1 s/(2·0.001) = 500 s.
    r = pn.classify(1.501)
    assert (r["kind"], r["p"], r["q"]) == ("near", 3, 2)
    assert abs(r["detuning"] - 0.001) < 1e-12
    assert abs(r["beat_period"] - 500.0) < 1e-6
    # 2.4 → nearest 5/2 (n = round(2c)), 0.1 away: no resonance.
    r = pn.classify(2.4)
    assert (r["kind"], r["p"], r["q"]) == ("none", 5, 2)
    # Exactly at 2/1: exact, and the phase never drifts.
    r = pn.classify(2.0, 0.5)
    assert r["kind"] == "exact" and r["detuning"] == 0.0 and math.isinf(r["beat_period"])


def test_classify_window_decides_near_or_exact():
    # The library's example: a 2·10⁻⁵ detuning from 1/2 with 0.25 s samples (a 2 Hz vibration)
    # drifts visibly over 3 hours, not over 10 seconds.
    assert pn.classify(0.5 + 2e-5, 0.25, duration=3 * 3600.0)["kind"] == "near"
    assert pn.classify(0.5 + 2e-5, 0.25, duration=10.0)["kind"] == "exact"


def test_classify_agrees_with_predict():
    for c in (0.5, 1.0, 1.501, 2.004, 0.37, 3.3):
        assert pn.classify(c)["kind"] == str(pn.predict(c, mode="interpolate")["rate_kind"])


@pytest.mark.parametrize("bad", [dict(cadence=-1.0), dict(cadence=math.nan), dict(cadence=1.0, interval=0.0)])
def test_classify_bad_input(bad):
    with pytest.raises(pn.PseudonoiseError):
        pn.classify(**bad)


def test_sensor_noise_is_the_quadrature_difference():
    # docs/theory.md §10: observed² = sensor² + pseudonoise²; a 3-4-5 triangle is exact in f64.
    assert pn.sensor_noise(5.0, 3.0) == 4.0
    assert pn.sensor_noise(2.0, 0.0) == 2.0
    assert pn.sensor_noise(0.0, 0.0) == 0.0
    # Near equality keeps its digits: sqrt(1 − (1 − 1e-9)²) ≈ sqrt(2e-9).
    assert abs(pn.sensor_noise(1.0, 1.0 - 1e-9) / math.sqrt(2e-9) - 1) < 1e-6


@pytest.mark.parametrize("args", [(1.0, 2.0), (-1.0, 0.0), (1.0, math.nan), (math.inf, 1.0)])
def test_sensor_noise_bad_input(args):
    with pytest.raises(pn.PseudonoiseError):
        pn.sensor_noise(*args)


def test_ekf_measurement_noise_is_the_quadrature_sum():
    assert pn.ekf_measurement_noise(3.0, 4.0) == 5.0
    assert pn.ekf_measurement_noise(0.0, 0.0) == 0.0
    # No overflow for large inputs (the library scales by the larger one).
    assert abs(pn.ekf_measurement_noise(3e200, 4e200) / 5e200 - 1) < 1e-15
    with pytest.raises(pn.PseudonoiseError):
        pn.ekf_measurement_noise(-1.0, 1.0)


@pytest.mark.parametrize("mode", ["interpolate", "extrapolate"])
def test_longest_interval_meets_the_budget(mode):
    # 10 µrad at 2 Hz, a 1 µrad budget: the interval dt whose cadence 2·dt has std exactly
    # budget/amplitude (the root on the first rise of the closed form).
    amp, f, budget = 10e-6, 2.0, 1e-6
    dt = pn.longest_interval(amp, f, budget, mode=mode)
    assert 0 < dt < 1 / f
    assert abs(amp * incommensurate_std(f * dt, mode) - budget) < 1e-14
    # A slightly longer interval exceeds the budget.
    assert amp * incommensurate_std(f * dt * 1.001, mode) > budget


def test_longest_interval_unlimited_and_bad_input():
    # Interpolated std never exceeds the amplitude (1 at c = 1), so a budget ≥ amplitude allows any interval.
    assert math.isinf(pn.longest_interval(10e-6, 2.0, 10e-6, mode="interpolate"))
    with pytest.raises(pn.PseudonoiseError, match="budget"):
        pn.longest_interval(10e-6, 2.0, 0.0, mode="interpolate")
    with pytest.raises(pn.PseudonoiseError, match="mode"):
        pn.longest_interval(10e-6, 2.0, 1e-6, mode="nope")
    with pytest.raises(pn.PseudonoiseError):
        pn.longest_interval(10e-6, -2.0, 1e-6, mode="interpolate")
