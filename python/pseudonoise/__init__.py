"""Predict attitude-sensor pseudonoise from Python (bindings of the Rust crate ``pseudonoise``).

Pseudonoise is the apparent star-tracker error caused by sampled, interpolated or extrapolated
gyro data on a vibrating spacecraft. Cadences are in vibration periods (gyro interval times the
vibration frequency), phases in degrees, statistics in units of the vibration amplitude. Every
function raises :class:`PseudonoiseError` (a ``ValueError``) with the Rust library's message on
bad input. See ``__init__.pyi`` for the signatures and units.
"""

from __future__ import annotations

import numpy as np

from . import _native
from ._native import PseudonoiseError

__all__ = [
    "PseudonoiseError",
    "MODES",
    "KINDS",
    "METHODS",
    "predict",
    "classify",
    "sensor_noise",
    "ekf_measurement_noise",
    "longest_interval",
    "simulate",
]

#: The propagation modes: the paper's two, then the higher-order schemes.
MODES = ("interpolate", "extrapolate", "cubic-interpolate", "quadratic-extrapolate")
#: Resonance verdicts, in the order of the native codes.
KINDS = ("none", "exact", "near")
#: How a prediction was obtained, in the order of the native codes.
METHODS = ("closed_form", "enumeration", "simulation")

_KIND_NAMES = np.array(KINDS)
_METHOD_NAMES = np.array(METHODS)
#: The native side writes the rate verdicts as this dtype (UCS-4 text, native byte order).
_KIND_DTYPE = np.dtype("U5")


def _scalar_float(name: str, value) -> float:
    """A Python float from a real number, or PseudonoiseError naming the argument."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise PseudonoiseError(f"argument `{name}` must be a real number, got {type(value).__name__}")
    return float(value)


def _mode(mode) -> str:
    if not isinstance(mode, str):
        raise PseudonoiseError(f"argument `mode` must be a string, got {type(mode).__name__}")
    return mode


def predict(
    rate_cadence,
    *,
    mode: str,
    rate_phase_deg: float = 0.0,
    sensor_cadence: float | None = None,
    sensor_phase_deg: float = 0.0,
) -> dict:
    """Long-run pseudonoise statistics of the 1-D model, per rate cadence.

    The numbers of ``cargo run --example predict -- --rate-cadence C --mode MODE
    [--rate-phase DEG] [--sensor-cadence S] [--sensor-phase DEG]`` for every element of
    ``rate_cadence``; see ``__init__.pyi`` for the keys of the returned dict.
    """
    m = _mode(mode)
    phase = _scalar_float("rate_phase_deg", rate_phase_deg)
    sensor = None if sensor_cadence is None else _scalar_float("sensor_cadence", sensor_cadence)
    sphase = _scalar_float("sensor_phase_deg", sensor_phase_deg)
    try:
        arr = np.asarray(rate_cadence)
    except Exception as e:  # an object numpy cannot make an array of
        raise PseudonoiseError(f"argument `rate_cadence`: {e}") from None
    if arr.dtype == np.bool_ or arr.dtype.kind not in "iuf":
        raise PseudonoiseError(
            f"argument `rate_cadence` must be a real number or an array of them, got dtype {arr.dtype}"
        )
    shape = arr.shape
    flat = np.ascontiguousarray(arr, dtype=np.float64).reshape(-1)
    n = flat.size
    # One uint8 array holding every column (the layout of `_native.predict_raw`); the arrays are
    # views of it, without a copy, writable.
    buf = _native.predict_raw(flat, arr.ndim == 0, m, phase, sensor, sphase)

    def column(dtype, offset, width):
        return np.frombuffer(buf, dtype=dtype, count=n, offset=offset * n).reshape(shape), offset + width

    std, at = column(np.float64, 0, 8)
    mean, at = column(np.float64, at, 8)
    p, at = column(np.float64, at, 8)
    q, at = column(np.float64, at, 8)
    beat, at = column(np.float64, at, 8)
    kind, at = column(_KIND_DTYPE, at, 20)
    if sensor is None:
        # Without a sensor schedule both are the same for every element: read-only broadcast
        # views of one string instead of n copies of it.
        skind = np.broadcast_to(_KIND_NAMES[0], shape)
        method = np.broadcast_to(_METHOD_NAMES[0], shape)
    else:
        codes, at = column(np.uint8, at, 1)
        skind = _KIND_NAMES[codes]
        codes, at = column(np.uint8, at, 1)
        method = _METHOD_NAMES[codes]
    return {
        "std": std,
        "mean": mean,
        "rate_kind": kind,
        "rate_p": p,
        "rate_q": q,
        "rate_beat_period": beat,
        "sensor_kind": skind,
        "method": method,
    }


def simulate(
    rate_cadence: float,
    *,
    sensor_cadence: float,
    count: int,
    mode: str,
    rate_phase_deg: float = 0.0,
    sensor_phase_deg: float = 0.0,
    residuals: bool = False,
) -> dict:
    """The 1-D time-domain simulation: statistics of the first ``count`` residuals (and, with
    ``residuals=True``, the arrays ``time``, ``pseudonoise``, ``measured``)."""
    if isinstance(count, (bool, np.bool_)) or not isinstance(count, (int, np.integer)):
        raise PseudonoiseError(f"argument `count` must be an integer, got {type(count).__name__}")
    if count < 1:
        raise PseudonoiseError(f"argument `count` must be at least 1, got {count}")
    stats, cols = _native.simulate_raw(
        _scalar_float("rate_cadence", rate_cadence),
        _scalar_float("sensor_cadence", sensor_cadence),
        int(count),
        _mode(mode),
        _scalar_float("rate_phase_deg", rate_phase_deg),
        _scalar_float("sensor_phase_deg", sensor_phase_deg),
        bool(residuals),
    )
    out = dict(zip(("count", "mean", "std", "rms", "min", "max"), stats))
    if cols is not None:
        for key, b in zip(("time", "pseudonoise", "measured"), cols):
            out[key] = np.frombuffer(b, dtype=np.float64)
    return out


def classify(cadence: float, interval: float = 1.0, *, duration: float | None = None) -> dict:
    """Classify a cadence against the resonances ``p/q``, ``q`` in {1, 2} (``analytic::classify``)."""
    c = _scalar_float("cadence", cadence)
    i = _scalar_float("interval", interval)
    d = None if duration is None else _scalar_float("duration", duration)
    code, p, q, detuning, beat = _native.classify_raw(c, i, d)
    return {"kind": KINDS[code], "p": p, "q": q, "detuning": detuning, "beat_period": beat}


def sensor_noise(observed: float, predicted: float) -> float:
    """The sensor's own noise, ``sqrt(observed² − predicted²)`` (``analytic::sensor_noise``)."""
    return _native.sensor_noise(_scalar_float("observed", observed), _scalar_float("predicted", predicted))


def ekf_measurement_noise(sensor_sigma: float, pseudonoise_std: float) -> float:
    """The EKF measurement noise, ``sqrt(sensor_sigma² + pseudonoise_std²)``."""
    return _native.ekf_measurement_noise(
        _scalar_float("sensor_sigma", sensor_sigma), _scalar_float("pseudonoise_std", pseudonoise_std)
    )


def longest_interval(amplitude: float, frequency_hz: float, budget: float, *, mode: str) -> float:
    """The longest gyro interval (s) keeping the incommensurate std within ``budget``."""
    return _native.longest_interval(
        _scalar_float("amplitude", amplitude),
        _scalar_float("frequency_hz", frequency_hz),
        _scalar_float("budget", budget),
        _mode(mode),
    )
