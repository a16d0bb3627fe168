"""`pseudonoise.predict`: the fixed contract (shapes, dtypes, keys), the numbers against the
`predict` example binary and against the closed forms of docs/theory.md, bad input, the GIL."""

import json
import os
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import pseudonoise as pn

REPO = Path(__file__).resolve().parents[2]


# --- the `predict` example, the reference the contract names -------------------------------------


@pytest.fixture(scope="session")
def predict_example():
    """Path of the `predict` example binary, built with cargo in the repository (the target
    directory is $CARGO_TARGET_DIR or ./target, as cargo itself decides)."""
    if not (REPO / "examples" / "predict.rs").exists():
        pytest.fail(f"the tests need the repository around them; {REPO} has no examples/predict.rs")
    subprocess.run(["cargo", "build", "--quiet", "--example", "predict"], cwd=REPO, check=True)
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    if not target.is_absolute():
        target = REPO / target
    exe = target / "debug" / "examples" / "predict"
    assert exe.exists(), exe
    return exe


def run_example(exe, cadence, mode, rate_phase=0.0, sensor_cadence=None, sensor_phase=0.0):
    # repr() of a float is its shortest round-trip decimal: the example parses the same f64.
    args = [str(exe), "--rate-cadence", repr(cadence), "--mode", mode, "--rate-phase", repr(rate_phase)]
    if sensor_cadence is not None:
        args += ["--sensor-cadence", repr(sensor_cadence), "--sensor-phase", repr(sensor_phase)]
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


# (cadence, mode, rate phase °, sensor cadence, sensor phase °): incommensurate closed form, the
# small-cadence series, both rate resonances and a near one, the higher-order schemes, and with a
# sensor cadence the enumeration and closed-form paths.
EXAMPLE_CASES = [
    (0.37, "interpolate", 0.0, None, 0.0),
    (0.003, "extrapolate", 0.0, None, 0.0),
    (0.5, "interpolate", 90.0, None, 0.0),
    (2.0, "extrapolate", 40.0, None, 0.0),
    (1.501, "extrapolate", 10.0, None, 0.0),
    (0.4, "cubic-interpolate", 0.0, None, 0.0),
    (0.7, "quadratic-extrapolate", 20.0, None, 0.0),
    (0.37, "extrapolate", 30.0, 0.3, 0.0),
    (0.5, "interpolate", 60.0, 0.25, 15.0),
    (0.123456789, "interpolate", 0.0, 0.31830988618379, 45.0),
]


@pytest.mark.parametrize("cadence,mode,rate_phase,sensor_cadence,sensor_phase", EXAMPLE_CASES)
def test_scalar_matches_the_example(predict_example, cadence, mode, rate_phase, sensor_cadence, sensor_phase):
    ref = run_example(predict_example, cadence, mode, rate_phase, sensor_cadence, sensor_phase)
    got = pn.predict(
        cadence, mode=mode, rate_phase_deg=rate_phase, sensor_cadence=sensor_cadence, sensor_phase_deg=sensor_phase
    )
    # The same library code on the same f64 inputs (Rust does not reassociate or contract float
    # arithmetic across optimisation levels): the numbers agree to the last bit; the JSON prints
    # the shortest round-trip decimal, so float() of it is the example's f64 exactly.
    assert float(got["std"]) == ref["std"]
    assert float(got["mean"]) == ref["mean"]
    assert str(got["rate_kind"]) == ref["rate_resonance"]["kind"]
    assert str(got["sensor_kind"]) == ref["sensor_resonance"]["kind"]
    assert str(got["method"]) == ref["method"]
    if ref["rate_resonance"]["kind"] == "none":
        assert np.isnan(got["rate_p"]) and np.isnan(got["rate_q"])
    else:
        assert (float(got["rate_p"]), float(got["rate_q"])) == (ref["rate_resonance"]["p"], ref["rate_resonance"]["q"])


def test_array_matches_the_example_elementwise(predict_example):
    cadences = np.array([0.25, 0.5, 0.9, 1.0, 3.2])
    got = pn.predict(cadences, mode="extrapolate", rate_phase_deg=25.0)
    for i, c in enumerate(cadences):
        ref = run_example(predict_example, float(c), "extrapolate", 25.0)
        assert got["std"][i] == ref["std"] and got["mean"][i] == ref["mean"]
        assert got["rate_kind"][i] == ref["rate_resonance"]["kind"]


# --- the contract: shapes, dtypes, keys ------------------------------------------------------------


def test_scalar_input_gives_zero_dimensional_arrays():
    r = pn.predict(0.37, mode="interpolate")
    for key in ("std", "mean", "rate_p", "rate_q", "rate_beat_period"):
        assert isinstance(r[key], np.ndarray) and r[key].shape == () and r[key].dtype == np.float64, key
    assert r["rate_kind"].shape == () and str(r["rate_kind"]) in pn.KINDS


@pytest.mark.parametrize("dtype", [np.float64, np.float32, np.int64])
def test_array_input_keeps_its_shape(dtype):
    c = np.arange(1, 8, dtype=dtype)
    r = pn.predict(c, mode="interpolate")
    for key in ("std", "mean", "rate_p", "rate_q", "rate_beat_period"):
        assert r[key].shape == (7,) and r[key].dtype == np.float64, key
    for key in ("rate_kind", "sensor_kind", "method"):
        assert r[key].shape == (7,), key
    # Integer cadences are exact q = 1 resonances (docs/theory.md §3).
    assert list(r["rate_kind"]) == ["exact"] * 7
    assert list(r["rate_p"]) == list(range(1, 8)) and list(r["rate_q"]) == [1.0] * 7


def test_non_contiguous_and_list_input():
    base = np.linspace(0.1, 3.0, 40)
    strided = base[::3]
    a = pn.predict(strided, mode="extrapolate")
    b = pn.predict(list(strided), mode="extrapolate")
    c = pn.predict(np.ascontiguousarray(strided), mode="extrapolate")
    assert np.array_equal(a["std"], c["std"]) and np.array_equal(b["std"], c["std"])


def test_empty_array():
    r = pn.predict(np.array([], dtype=np.float64), mode="interpolate")
    assert r["std"].shape == (0,) and r["rate_kind"].shape == (0,)


def test_long_array_split_across_threads_is_elementwise():
    # Long inputs are split across cores; each element must still be the scalar prediction.
    c = np.linspace(0.01, 5.0, 20_001)
    r = pn.predict(c, mode="extrapolate", rate_phase_deg=12.0)
    for i in (0, 1, 4095, 4096, 10_000, 12_345, 20_000):
        s = pn.predict(float(c[i]), mode="extrapolate", rate_phase_deg=12.0)
        assert r["std"][i] == s["std"] and r["mean"][i] == s["mean"] and r["rate_kind"][i] == s["rate_kind"]


# --- the closed forms (docs/theory.md §2, §3) -----------------------------------------------------


def incommensurate_std(c, mode):
    """docs/theory.md §2: var = 5/6 + cos Δ/6 − 2(1 − cos Δ)/Δ² (interpolation),
    11/6 − 5 cos Δ/6 − 2(1 − cos Δ)(sin Δ/Δ + cos Δ/Δ²) (extrapolation), Δ = 2πc."""
    d = 2 * np.pi * np.asarray(c, dtype=np.float64)
    if mode == "interpolate":
        v = 5 / 6 + np.cos(d) / 6 - 2 * (1 - np.cos(d)) / d**2
    else:
        v = 11 / 6 - 5 * np.cos(d) / 6 - 2 * (1 - np.cos(d)) * (np.sin(d) / d + np.cos(d) / d**2)
    return np.sqrt(v)


@pytest.mark.parametrize("mode", ["interpolate", "extrapolate"])
def test_incommensurate_cadences_follow_the_closed_form(mode):
    # Cadences away from p/q with q ≤ 2 by more than the near band (q·|c − p/q| > 0.01).
    c = np.array([0.1, 0.23, 0.37, 0.57, 0.8, 1.3, 2.7, 7.3, 19.9])
    r = pn.predict(c, mode=mode)
    assert list(r["rate_kind"]) == ["none"] * len(c)
    # The direct closed form loses digits to cancellation in 1 − cos Δ at small Δ: at c = 0.1 the
    # variance is ≈ Δ⁴/240 ≈ 1.6e-3 against O(1) terms, so a few 1e-16 absolute errors become
    # ~1e-13 relative; 1e-11 leaves margin while any model error would be far larger.
    np.testing.assert_allclose(r["std"], incommensurate_std(c, mode), rtol=1e-11, atol=0)
    assert np.all(r["mean"] == 0.0)


def test_paper_extrapolation_peak():
    # The paper's Figure 5: extrapolation std ≈ 1.82 at c ≈ 0.57 (1.81918 at its maximum).
    r = pn.predict(0.57305, mode="extrapolate")
    assert abs(float(r["std"]) - 1.81918) < 1e-5


@pytest.mark.parametrize("mode", ["interpolate", "extrapolate"])
@pytest.mark.parametrize("phase", [0.0, 30.0, 137.0])
def test_integer_cadence_law(mode, phase):
    # docs/theory.md §3, q = 1: mean −sin φ_g, std 1/√2 for every phase and both modes.
    r = pn.predict(np.array([1.0, 2.0, 5.0]), mode=mode, rate_phase_deg=phase)
    np.testing.assert_allclose(r["mean"], -np.sin(np.radians(phase)), rtol=0, atol=1e-12)
    np.testing.assert_allclose(r["std"], 1 / np.sqrt(2), rtol=1e-12)
    assert np.all(np.isinf(r["rate_beat_period"]))


@pytest.mark.parametrize("phase", [0.0, 45.0, 90.0])
def test_half_integer_cadence_law(phase):
    # docs/theory.md §3, q = 2: mean 0; E[p²] = ½ + sin²φ_g (1/3 − 8/Δ²) (interpolation),
    # ½ + sin²φ_g (13/3 + 8/Δ²) − 8 sin φ_g cos φ_g/Δ (extrapolation), Δ = 2πc = pπ.
    c = np.array([0.5, 1.5, 2.5])
    d = 2 * np.pi * c
    s, co = np.sin(np.radians(phase)), np.cos(np.radians(phase))
    interp = np.sqrt(0.5 + s**2 * (1 / 3 - 8 / d**2))
    extrap = np.sqrt(0.5 + s**2 * (13 / 3 + 8 / d**2) - 8 * s * co / d)
    ri = pn.predict(c, mode="interpolate", rate_phase_deg=phase)
    re = pn.predict(c, mode="extrapolate", rate_phase_deg=phase)
    np.testing.assert_allclose(ri["std"], interp, rtol=1e-12)
    np.testing.assert_allclose(re["std"], extrap, rtol=1e-12)
    np.testing.assert_allclose(ri["mean"], 0.0, atol=1e-12)
    assert list(ri["rate_p"]) == [1.0, 3.0, 5.0] and list(ri["rate_q"]) == [2.0, 2.0, 2.0]


def test_near_resonance_verdict_and_beat_period():
    # q·|c − p/q| ≤ 0.01 is near (the example's documentation); the beat period is
    # c / (q·|c − p/q|) vibration periods: 1.501 → 1.501/(2·0.001) = 750.5.
    r = pn.predict(np.array([1.501, 1.52, 2.004]), mode="interpolate")
    assert list(r["rate_kind"]) == ["near", "none", "near"]
    np.testing.assert_allclose(r["rate_beat_period"][[0, 2]], [1.501 / 0.002, 2.004 / 0.004], rtol=1e-9)
    # The long-run numbers at a near resonance are the incommensurate ones.
    np.testing.assert_allclose(r["std"][0], incommensurate_std(1.501, "interpolate"), rtol=1e-11)


def test_mode_spellings():
    a = pn.predict(0.4, mode="cubic-interpolate")
    b = pn.predict(0.4, mode="cubic_interpolate")
    assert a["std"] == b["std"]
    # A different scheme gives a different number (the mode is not ignored).
    assert a["std"] != pn.predict(0.4, mode="interpolate")["std"]


# --- bad input --------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs,match",
    [
        (dict(rate_cadence=-1.0, mode="interpolate"), "rate_cadence"),
        (dict(rate_cadence=0.0, mode="interpolate"), "rate_cadence"),
        (dict(rate_cadence=np.nan, mode="extrapolate"), "rate_cadence"),
        (dict(rate_cadence=np.array([0.5, 0.3, -2.0]), mode="interpolate"), r"rate_cadence\[2\]"),
        (dict(rate_cadence=0.5, mode="sideways"), "mode"),
        (dict(rate_cadence=0.5, mode=3), "mode"),
        (dict(rate_cadence=0.5, mode="interpolate", sensor_cadence=-0.2), "sensor_cadence"),
        (dict(rate_cadence=0.5, mode="interpolate", rate_phase_deg=np.inf), "rate_phase_deg"),
        (dict(rate_cadence=0.5, mode="interpolate", sensor_phase_deg=np.nan), "sensor_phase_deg"),
        (dict(rate_cadence="0.5", mode="interpolate"), "rate_cadence"),
        (dict(rate_cadence=np.array([1 + 1j]), mode="interpolate"), "rate_cadence"),
    ],
)
def test_bad_input_raises_pseudonoise_error(kwargs, match):
    with pytest.raises(pn.PseudonoiseError, match=match):
        pn.predict(**kwargs)


def test_error_is_a_value_error_with_the_rust_message():
    assert issubclass(pn.PseudonoiseError, ValueError)
    with pytest.raises(ValueError) as e:
        pn.predict(-1.0, mode="interpolate")
    # The Rust library's own wording (pseudonoise::Error::NonPositive).
    assert "must be positive, got -1" in str(e.value)


def test_missing_mode_is_a_type_error():
    # `mode` is keyword-only and required, as in the contract.
    with pytest.raises(TypeError):
        pn.predict(0.5)  # type: ignore[call-arg]
    with pytest.raises(TypeError):
        pn.predict(0.5, "interpolate")  # type: ignore[misc]


# --- the GIL ----------------------------------------------------------------------------------------


def test_gil_is_released_during_a_long_call():
    # The native call alone (what `predict` spends its time in, after converting the array): its
    # whole span is the loop that must run without the GIL.
    from pseudonoise import _native

    # Long enough that the call lasts well beyond the interpreter's 5 ms switch interval on an
    # idle machine (about 25 ns per cadence on two cores).
    data = np.linspace(0.01, 10.0, 5_000_000)
    span = {}

    def work():
        span["t0"] = time.perf_counter()
        _native.predict_raw(data, False, "extrapolate", 0.0, None, 0.0)
        span["t1"] = time.perf_counter()

    worker = threading.Thread(target=work)
    ticks = []
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
    worker.join()
    duration = span["t1"] - span["t0"]
    inside = np.array([t for t in ticks if span["t0"] <= t <= span["t1"]])
    # With the GIL held for the native loop this thread could not run for its whole length: the
    # longest gap between its ticks would be about `duration` (checked: a build without the
    # release fails here). Released, it keeps ticking; the gaps left are the interpreter's switch
    # interval (5 ms) around the call.
    assert duration > 0.05, duration
    assert len(inside) > 100
    longest_gap = np.max(np.diff(np.concatenate([[span["t0"]], inside, [span["t1"]]])))
    assert longest_gap < 0.5 * duration, (longest_gap, duration)


def test_an_error_in_a_later_thread_names_its_element():
    # Long inputs are split across threads; the index in the message is the element's in the
    # whole input, and the first bad element (in input order) is the one reported.
    c = np.linspace(0.01, 5.0, 20_001)
    c[15_000] = -1.0
    with pytest.raises(pn.PseudonoiseError, match=r"rate_cadence\[15000\]"):
        pn.predict(c, mode="interpolate")
    c[3_000] = np.inf
    with pytest.raises(pn.PseudonoiseError, match=r"rate_cadence\[3000\]"):
        pn.predict(c, mode="interpolate")


def test_string_columns():
    c = np.array([0.3, 1.0, 1.501, 2.5])
    r = pn.predict(c, mode="interpolate")
    assert r["rate_kind"].dtype == np.dtype("U5")
    assert list(r["rate_kind"]) == ["none", "exact", "near", "exact"]
    assert list(r["rate_kind"] == "exact") == [False, True, False, True]
    # Without a sensor cadence these two are the same for every element: read-only views.
    assert list(r["sensor_kind"]) == ["none"] * 4 and list(r["method"]) == ["closed_form"] * 4
    assert not r["method"].flags.writeable and r["method"].shape == (4,)
    # With one they vary per element (the enumeration where both cadences are rational).
    s = pn.predict(np.array([0.5, 0.5 * np.sqrt(2)]), mode="interpolate", sensor_cadence=0.0731)
    assert list(s["method"]) == ["enumeration", "closed_form"]
    assert list(s["sensor_kind"]) == ["none", "none"]
    assert list(pn.predict(1.0, mode="interpolate", sensor_cadence=0.5)["sensor_kind"].reshape(-1)) == ["exact"]


def test_result_arrays_are_writable_and_independent():
    a = pn.predict(np.array([0.3, 0.4]), mode="interpolate")
    b = pn.predict(np.array([0.3, 0.4]), mode="interpolate")
    a["std"][0] = -1.0
    assert b["std"][0] > 0
