"""`pseudonoise.three_axis`: the paper's 3-axis two-tracker run against the `three_axis` example
(its JSON, produced by the example binary built here, and the table in its module docs), against
the 1-D closed form (docs/theory.md §2: the gyro-only perturbed-axis std over the amplitude is
the 1-D pseudonoise std), and its residual arrays against their own statistics."""

import json
import math
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import pseudonoise as pn

REPO = Path(__file__).resolve().parents[2]


def incommensurate_std(c, mode):
    """docs/theory.md §2 (as in test_predict.py)."""
    d = 2 * math.pi * c
    if mode == "interpolate":
        v = 5 / 6 + math.cos(d) / 6 - 2 * (1 - math.cos(d)) / d**2
    else:
        v = 11 / 6 - 5 * math.cos(d) / 6 - 2 * (1 - math.cos(d)) * (math.sin(d) / d + math.cos(d) / d**2)
    return math.sqrt(v)


@pytest.fixture(scope="module")
def example():
    """The `three_axis` example binary, built from this repository (`cargo build --release
    --example three_axis`, the target directory of $CARGO_TARGET_DIR or `target/`)."""
    cargo = shutil.which("cargo")
    if cargo is None:
        pytest.skip("cargo is not on PATH: the example cannot be built")
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    if not target.is_absolute():
        target = REPO / target
    subprocess.run(
        [cargo, "build", "--release", "--quiet", "--example", "three_axis"],
        cwd=REPO,
        check=True,
        env={**os.environ, "CARGO_TARGET_DIR": str(target)},
    )
    binary = target / "release" / "examples" / "three_axis"

    def run(**flags):
        args = [str(binary)]
        for k, v in flags.items():
            args += [f"--{k.replace('_', '-')}", str(v)]
        out = subprocess.run(args, check=True, capture_output=True, text=True)
        return json.loads(out.stdout)

    return run


CASES = [
    dict(rate_cadence=0.37, mode="interpolate", estimator="none"),
    dict(rate_cadence=1.53, mode="extrapolate", estimator="bls"),
    dict(rate_cadence=0.37, mode="interpolate", estimator="ekf", hours=1.0),
    dict(rate_cadence=0.57, mode="extrapolate", estimator="none", star_noise_arcsec=2.0, seed=7, rate_phase_deg=30.0),
    dict(rate_cadence=2.5, mode="interpolate", estimator="bls", rate_phase_deg=90.0, star_noise_arcsec=0.5, hours=0.5),
]

# The flags of the example for the binding's keyword arguments.
FLAG = {"star_interval_s": "star_interval", "rate_phase_deg": "rate_phase"}


@pytest.mark.parametrize("case", CASES, ids=lambda c: "-".join(str(v) for v in c.values()))
def test_matches_the_example(example, case):
    ours = pn.three_axis(**case)
    theirs = example(**{FLAG.get(k, k): v for k, v in case.items()})
    # The same library code on the same inputs: equal up to compiler differences between the two
    # builds (none are expected; 1e-12 relative leaves room for a different inlining).
    for j, t in enumerate(theirs["trackers"]):
        np.testing.assert_allclose(ours["std_arcsec"][j], t["std_arcsec"], rtol=1e-12, atol=0)
        np.testing.assert_allclose(ours["mean_arcsec"][j], t["mean_arcsec"], rtol=1e-9, atol=1e-15)
        assert ours["count"][j] == t["count"]
    assert ours["perturbed_std_over_amplitude"] == pytest.approx(theirs["perturbed_std_over_amplitude"], rel=1e-12)
    assert ours["offaxis_ratio"] == pytest.approx(theirs["offaxis_ratio"], rel=1e-9)


# examples/three_axis.rs, module docs: r measured with the defaults, printed to 5 decimals.
TABLE = [
    (0.1, 0.02527, 0.13797),
    (0.37, 0.30960, 1.33288),
    (0.57, 0.62083, 1.81877),
    (1.53, 0.79166, 1.66440),
    (3.3, 0.88056, 1.40342),
]


@pytest.mark.parametrize("c,interp,extrap", TABLE)
def test_documented_table_and_closed_form(c, interp, extrap):
    for mode, r_doc in (("interpolate", interp), ("extrapolate", extrap)):
        r = pn.three_axis(c, mode=mode)
        # Rounded to 5 decimals in the table: within half a unit of the last digit.
        assert abs(r["perturbed_std_over_amplitude"] - r_doc) <= 5e-6 + 1e-12
        # The gyro-only perturbed-axis std is the 1-D pseudonoise std (docs/theory.md): the
        # table shows agreement to 8e-4 relative over the 3 h (27 000-sample) span; 2e-3 bounds it.
        closed = incommensurate_std(c, mode)
        assert abs(r["perturbed_std_over_amplitude"] / closed - 1) < 2e-3
        # The prediction returned is the 1-D closed form itself (arcsec): none of these
        # cadences is near a resonance.
        assert r["rate_kind"] == "none"
        assert r["rotation_std_arcsec"] / 15.0 == pytest.approx(closed, rel=1e-9)
        assert r["rotation_mean_arcsec"] == pytest.approx(0.0, abs=1e-12)


def test_resonance_half_period():
    # C = 1 at rate phase 0 is exactly resonant: the example's docs give r = 0.70704 (5
    # decimals) against the 1-D resonance value 1/√2 = 0.70711; the 6e-5 difference is the
    # finite span's sampling of the beat-free phase pattern, so 1e-4 bounds it.
    for mode in ("interpolate", "extrapolate"):
        r = pn.three_axis(1.0, mode=mode)
        assert r["rate_kind"] == "exact"
        assert abs(r["perturbed_std_over_amplitude"] - 0.70704) <= 5e-6 + 1e-12
        assert abs(r["perturbed_std_over_amplitude"] - 1 / math.sqrt(2)) < 1e-4


@pytest.mark.parametrize("estimator", ["none", "bls", "ekf"])
def test_residual_arrays(estimator):
    r = pn.three_axis(0.37, mode="interpolate", estimator=estimator, hours=0.25, residuals=True)
    t, k, s, res = r["time"], r["tracker"], r["star"], r["residual_arcsec"]
    n = int(r["count"].sum())
    assert t.shape == (n,) and k.shape == (n,) and s.shape == (n,) and res.shape == (n, 2)
    assert t.dtype == np.float64 and k.dtype == np.int64 and res.dtype == np.float64
    assert set(k) == {0, 1} and set(s) == set(range(5))
    # Exposures every 2 s from 0 (the EKF's from its 200 s window on), below 0.25 h.
    np.testing.assert_array_equal(t % 2.0, 0.0)
    assert t.min() == (200.0 if estimator == "ekf" else 0.0) and t.max() < 900.0
    for j in (0, 1):
        mine = res[k == j]
        assert len(mine) == r["count"][j]
        # numpy's two-pass statistics against the crate's streaming ones (n − 1 for the std).
        np.testing.assert_allclose(r["std_arcsec"][j], mine.std(axis=0, ddof=1), rtol=1e-9)
        np.testing.assert_allclose(r["rms_arcsec"][j], np.sqrt((mine**2).mean(axis=0)), rtol=1e-9)
        np.testing.assert_allclose(r["mean_arcsec"][j], mine.mean(axis=0), rtol=1e-6, atol=1e-12)
    assert "data" not in r


def test_star_noise_is_seeded():
    a = pn.three_axis(0.37, mode="interpolate", star_noise_arcsec=3.0, seed=1, hours=0.5)
    b = pn.three_axis(0.37, mode="interpolate", star_noise_arcsec=3.0, seed=1, hours=0.5)
    c = pn.three_axis(0.37, mode="interpolate", star_noise_arcsec=3.0, seed=2, hours=0.5)
    np.testing.assert_array_equal(a["std_arcsec"], b["std_arcsec"])
    assert not np.array_equal(a["std_arcsec"], c["std_arcsec"])
    # Independent white noise adds in quadrature on the unperturbed axis (pseudonoise 0.003″
    # there): about 3″ within the sampling error of 4 500 residuals (1.1%; 5% bound).
    off = [a["std_arcsec"][j][1 - a["perturbed_axis"][j]] for j in (0, 1)]
    assert all(abs(x / 3.0 - 1) < 0.05 for x in off)
    # The prediction includes the tracker noise: √(σ_p² + σ_t²) per axis, σ_p that of the
    # noise-free run's prediction.
    quiet = pn.three_axis(0.37, mode="interpolate", hours=0.5)
    np.testing.assert_allclose(a["predicted_std_arcsec"] ** 2, quiet["predicted_std_arcsec"] ** 2 + 9.0, rtol=1e-12)


@pytest.mark.parametrize(
    "kwargs,match",
    [
        (dict(estimator="kalman"), "estimator"),
        (dict(mode="cubic-interpolate"), "mode"),
        (dict(mode="sideways"), "mode"),
        (dict(hours=-1.0), "hours"),
        (dict(amplitude_arcsec=4e5), "amplitude_arcsec"),
        (dict(star_interval_s=float("nan")), "star_interval_s"),
        (dict(star_noise_arcsec=-1.0), "star_noise_arcsec"),
        (dict(seed=-3), "seed"),
        (dict(estimator="ekf", hours=0.05), "convergence window"),
        (dict(estimator="bls", hours=1000.0), "in memory"),
    ],
)
def test_bad_input(kwargs, match):
    args = dict(mode="interpolate")
    args.update(kwargs)
    with pytest.raises(pn.PseudonoiseError, match=match):
        pn.three_axis(0.37, **args)
