"""`pseudonoise.simulate`: the 1-D time-domain residuals against an independent numpy evaluation
of the paper's model, their statistics against numpy's, and the long run against `predict`."""

import numpy as np
import pytest

import pseudonoise as pn


def numpy_residuals(t, rate_cadence, rate_phase_deg, mode):
    """θ = sin(2πt + φ_g-offset) sampled every `rate_cadence` from the gyro start; the expected
    angle is the straight line through the two gyro samples around (interpolation) or the two
    before (extrapolation) each measurement time: p = θ(t) − line(t) (the paper's eqs. 2–4)."""
    start = rate_phase_deg / 360.0
    pos = (t - start) / rate_cadence
    k = np.floor(pos)
    if mode == "extrapolate":
        k = k - 1  # the older of the last two samples at or before t
    t0 = start + k * rate_cadence
    t1 = t0 + rate_cadence
    u = (t - t0) / rate_cadence
    theta = lambda x: np.sin(2 * np.pi * x)  # noqa: E731
    return theta(t) - ((1 - u) * theta(t0) + u * theta(t1))


@pytest.mark.parametrize("mode", ["interpolate", "extrapolate"])
def test_residuals_follow_the_model(mode):
    r = pn.simulate(0.3, sensor_cadence=0.0731, count=5000, mode=mode, rate_phase_deg=20.0, residuals=True)
    t = r["time"]
    assert t.shape == (5000,) and t.dtype == np.float64
    np.testing.assert_allclose(t, 0.0731 * np.arange(5000), rtol=1e-12, atol=1e-12)
    # The measured angle is the unit vibration itself, θ = sin 2πt.
    np.testing.assert_allclose(r["measured"], np.sin(2 * np.pi * t), rtol=0, atol=1e-12)
    # Times of order 365 periods carry ~1e-13 absolute rounding in the phase; 1e-10 is far
    # below any modelling difference (a wrong stencil changes p by O(0.1)).
    np.testing.assert_allclose(r["pseudonoise"], numpy_residuals(t, 0.3, 20.0, mode), rtol=0, atol=1e-10)


def test_statistics_are_those_of_the_residuals():
    r = pn.simulate(0.41, sensor_cadence=0.113, count=20_000, mode="extrapolate", sensor_phase_deg=33.0, residuals=True)
    p = r["pseudonoise"]
    assert r["count"] == 20_000
    # numpy's two-pass statistics against the crate's streaming Summary (n − 1 for the std).
    assert abs(r["mean"] - p.mean()) < 1e-13
    assert abs(r["std"] / p.std(ddof=1) - 1) < 1e-12
    assert abs(r["rms"] / np.sqrt(np.mean(p**2)) - 1) < 1e-12
    assert (r["min"], r["max"]) == (p.min(), p.max())
    # Without the arrays, the same statistics from the stream.
    s = pn.simulate(0.41, sensor_cadence=0.113, count=20_000, mode="extrapolate", sensor_phase_deg=33.0)
    assert "pseudonoise" not in s
    assert abs(s["std"] / r["std"] - 1) < 1e-12 and s["count"] == r["count"]


@pytest.mark.parametrize("mode", ["interpolate", "extrapolate"])
def test_long_run_approaches_the_prediction(mode):
    # Rate and sensor cadences incommensurate with the vibration and with each other
    # (irrational ratios): over 2·10⁵ measurements the sample std settles on the long-run value
    # to well under 1% (the error falls like 1/N for such quasi-periodic sampling).
    c, s = 0.2 * np.sqrt(2), 0.1 * (np.sqrt(5) - 1)
    r = pn.simulate(c, sensor_cadence=s, count=200_000, mode=mode)
    pred = float(pn.predict(c, mode=mode)["std"])
    assert abs(r["std"] / pred - 1) < 5e-3, (r["std"], pred)


@pytest.mark.parametrize(
    "kwargs,match",
    [
        (dict(rate_cadence=-0.3, sensor_cadence=0.1, count=10, mode="interpolate"), "rate_cadence"),
        (dict(rate_cadence=0.3, sensor_cadence=0.0, count=10, mode="interpolate"), "sensor_cadence"),
        (dict(rate_cadence=0.3, sensor_cadence=0.1, count=0, mode="interpolate"), "count"),
        (dict(rate_cadence=0.3, sensor_cadence=0.1, count=2.5, mode="interpolate"), "count"),
        (dict(rate_cadence=0.3, sensor_cadence=0.1, count=10, mode="up"), "mode"),
        (dict(rate_cadence=0.3, sensor_cadence=0.1, count=10**9, mode="interpolate", residuals=True), "count"),
    ],
)
def test_bad_input(kwargs, match):
    with pytest.raises(pn.PseudonoiseError, match=match):
        pn.simulate(**kwargs)
