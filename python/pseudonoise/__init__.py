"""Predict attitude-sensor pseudonoise from Python (bindings of the Rust crate ``pseudonoise``).

Pseudonoise is the apparent star-tracker error caused by sampled, interpolated or extrapolated
gyro data on a vibrating spacecraft. In the 1-D functions cadences are in vibration periods (gyro
interval times the vibration frequency), phases in degrees, statistics in units of the vibration
amplitude; the 3-axis run, the estimators and the file functions use seconds, radians and
arcseconds as their arguments say, and quaternions as (w, x, y, z). Every function raises
:class:`PseudonoiseError` (a ``ValueError``) with the Rust library's message on bad input. See
``__init__.pyi`` for the signatures and units.
"""

from __future__ import annotations

import os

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
    "three_axis",
    "ESTIMATORS",
    "bls",
    "mekf",
    "read_gyro_csv",
    "write_gyro_csv",
    "read_stars_csv",
    "write_stars_csv",
    "read_attitude_csv",
    "write_attitude_csv",
    "read_aem",
    "write_aem",
]

#: The propagation modes: the paper's two, then the higher-order schemes.
MODES = ("interpolate", "extrapolate", "cubic-interpolate", "quadratic-extrapolate")
#: The attitude the 3-axis residuals are taken against: gyro-only, batch least squares, the MEKF.
ESTIMATORS = ("none", "bls", "ekf")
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


def _f64(b, shape=(-1,)):
    """A float64 array over a native bytearray (no copy, writable)."""
    return np.frombuffer(b, dtype=np.float64).reshape(shape)


def _i64(b):
    return np.frombuffer(b, dtype=np.int64)


def _count(name: str, value) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise PseudonoiseError(f"argument `{name}` must be an integer, got {type(value).__name__}")
    if value < 0:
        raise PseudonoiseError(f"argument `{name}` must not be negative, got {value}")
    return int(value)


def _residual_arrays(raw: dict, out: dict, prefix: str = "") -> None:
    for key in ("time", "tracker", "star", "residual_arcsec"):
        k = prefix + key
        if k in raw:
            b = raw[k]
            out[k] = _i64(b) if key in ("tracker", "star") else _f64(b, (-1, 2) if key == "residual_arcsec" else (-1,))


def three_axis(
    rate_cadence: float,
    *,
    mode: str,
    estimator: str = "none",
    hours: float = 3.0,
    star_interval_s: float = 2.0,
    amplitude_arcsec: float = 15.0,
    frequency_hz: float = np.pi / 3,
    rate_phase_deg: float = 0.0,
    star_noise_arcsec: float = 0.0,
    seed: int = 0,
    residuals: bool = False,
    data: bool = False,
) -> dict:
    """The paper's 3-axis two-tracker run, as ``cargo run --example three_axis``; see
    ``__init__.pyi`` for the arguments, their units and the keys of the returned dict."""
    if not isinstance(estimator, str):
        raise PseudonoiseError(f"argument `estimator` must be a string, got {type(estimator).__name__}")
    raw = _native.three_axis_raw(
        _scalar_float("rate_cadence", rate_cadence),
        _mode(mode),
        estimator,
        _scalar_float("hours", hours),
        _scalar_float("star_interval_s", star_interval_s),
        _scalar_float("amplitude_arcsec", amplitude_arcsec),
        _scalar_float("frequency_hz", frequency_hz),
        _scalar_float("rate_phase_deg", rate_phase_deg),
        _scalar_float("star_noise_arcsec", star_noise_arcsec),
        _count("seed", seed),
        bool(residuals),
        bool(data),
    )
    out = {}
    for key in ("std_arcsec", "mean_arcsec", "rms_arcsec", "predicted_std_arcsec", "predicted_mean_arcsec"):
        out[key] = np.array(raw[key], dtype=np.float64)
    out["count"] = np.array(raw["count"], dtype=np.int64)
    out["perturbed_axis"] = np.array(raw["perturbed_axis"], dtype=np.int64)
    for key in ("rotation_std_arcsec", "rotation_mean_arcsec", "rate_kind", "perturbed_std_over_amplitude", "offaxis_ratio"):
        out[key] = raw[key]
    _residual_arrays(raw, out)
    if "data" in raw:
        d = raw["data"]
        out["data"] = {
            "gyro_index": _i64(d["gyro_index"]),
            "gyro_time": _f64(d["gyro_time"]),
            "gyro_rotation": _f64(d["gyro_rotation"], (-1, 4)),
            "gyro_epoch": d["gyro_epoch"],
            "star_time": _f64(d["star_time"]),
            "tracker": _i64(d["tracker"]),
            "star": _i64(d["star"]),
            "measured": _f64(d["measured"], (-1, 3)),
            "reference": _f64(d["reference"], (-1, 3)),
            "alignments": _f64(d["alignments"], (-1, 4)),
            "truth_time": _f64(d["truth_time"]),
            "truth_attitude": _f64(d["truth_attitude"], (-1, 4)),
        }
    return out


def _array(name: str, value, dtype, columns=None):
    """A C-contiguous 1-D (or N×columns) array of `dtype` from array-like `value`, or
    PseudonoiseError naming the argument."""
    try:
        a = np.asarray(value)
    except Exception as e:
        raise PseudonoiseError(f"argument `{name}`: {e}") from None
    kinds = "iu" if dtype == np.int64 else "iuf"
    if a.dtype == np.bool_ or a.dtype.kind not in kinds:
        what = "integers" if dtype == np.int64 else "real numbers"
        raise PseudonoiseError(f"argument `{name}` must be an array of {what}, got dtype {a.dtype}")
    want = (-1,) if columns is None else (-1, columns)
    if a.ndim != len(want) or (columns is not None and a.shape[1] != columns):
        shape = "N" if columns is None else f"N×{columns}"
        raise PseudonoiseError(f"argument `{name}` must have shape {shape}, got {a.shape}")
    return np.ascontiguousarray(a, dtype=dtype)


def _vector(name: str, value, n: int) -> list:
    a = _array(name, value, np.float64)
    if a.shape != (n,):
        raise PseudonoiseError(f"argument `{name}` must have {n} components, got shape {a.shape}")
    return [float(x) for x in a]


def _optional_array(name: str, value, dtype, columns=None):
    return None if value is None else _array(name, value, dtype, columns).tobytes()


def _estimation_data(gyro_time, gyro_rotation, gyro_increment, gyro_index, gyro_epoch, star_time, tracker, star,
                     measured, reference, alignments, gyro_time_lo=None, star_time_lo=None) -> dict:
    raw = {
        "gyro_time": _array("gyro_time", gyro_time, np.float64).tobytes(),
        "gyro_time_lo": _optional_array("gyro_time_lo", gyro_time_lo, np.float64),
        "star_time_lo": _optional_array("star_time_lo", star_time_lo, np.float64),
        "gyro_index": None if gyro_index is None else _array("gyro_index", gyro_index, np.int64).tobytes(),
        "gyro_rotation": None if gyro_rotation is None else _array("gyro_rotation", gyro_rotation, np.float64, 4).tobytes(),
        "gyro_increment": None
        if gyro_increment is None
        else _array("gyro_increment", gyro_increment, np.float64, 3).tobytes(),
        "gyro_epoch": None if gyro_epoch is None else _scalar_float("gyro_epoch", gyro_epoch),
        "star_time": _array("star_time", star_time, np.float64).tobytes(),
        "tracker": _array("tracker", tracker, np.int64).tobytes(),
        "star": _array("star", star, np.int64).tobytes(),
        "measured": _array("measured", measured, np.float64, 3).tobytes(),
        "reference": _array("reference", reference, np.float64, 3).tobytes(),
        "alignments": _array("alignments", alignments, np.float64, 4).tobytes(),
    }
    return raw


def _statistics(raw: dict, out: dict, prefix: str = "") -> None:
    for key in ("std_arcsec", "mean_arcsec", "rms_arcsec"):
        out[prefix + key] = np.array(raw[prefix + key], dtype=np.float64).reshape(-1, 2)
    out[prefix + "count"] = np.array(raw[prefix + "count"], dtype=np.int64)


def bls(
    *,
    gyro_time,
    star_time,
    tracker,
    star,
    measured,
    reference,
    alignments,
    mode: str,
    initial_attitude,
    gyro_rotation=None,
    gyro_increment=None,
    gyro_index=None,
    gyro_epoch: float | None = None,
    gyro_time_lo=None,
    star_time_lo=None,
    initial_bias=(0.0, 0.0, 0.0),
    noise_arcsec: float = 1.0,
    estimate_bias: bool = True,
    epoch: float | None = None,
    max_iterations: int | None = None,
) -> dict:
    """Batch least squares for the attitude (and a constant gyro bias) on the user's arrays;
    see ``__init__.pyi`` for the arguments, their units and the keys of the returned dict."""
    raw = _estimation_data(gyro_time, gyro_rotation, gyro_increment, gyro_index, gyro_epoch, star_time, tracker,
                           star, measured, reference, alignments, gyro_time_lo, star_time_lo)
    r = _native.bls_raw(
        raw,
        _mode(mode),
        _vector("initial_attitude", initial_attitude, 4),
        _vector("initial_bias", initial_bias, 3),
        _scalar_float("noise_arcsec", noise_arcsec),
        bool(estimate_bias),
        None if epoch is None else _scalar_float("epoch", epoch),
        None if max_iterations is None else _count("max_iterations", max_iterations),
    )
    out = {
        "epoch": r["epoch"],
        "attitude": np.array(r["attitude"], dtype=np.float64),
        "bias": np.array(r["bias"], dtype=np.float64),
        "covariance": _f64(r["covariance"], (6, 6)),
        "iterations": r["iterations"],
        "condition": r["condition"],
        "parameters": r["parameters"],
    }
    _residual_arrays(r, out)
    _statistics(r, out)
    return out


def _optional(name: str, value):
    return None if value is None else _scalar_float(name, value)


def mekf(
    *,
    gyro_time,
    star_time,
    tracker,
    star,
    measured,
    reference,
    alignments,
    mode: str,
    initial_attitude,
    gyro_rotation=None,
    gyro_increment=None,
    gyro_index=None,
    gyro_epoch: float | None = None,
    gyro_time_lo=None,
    star_time_lo=None,
    initial_bias=(0.0, 0.0, 0.0),
    noise_arcsec=1.0,
    arw: float | None = None,
    rrw: float | None = None,
    initial_sigma_arcsec: float | None = None,
    initial_bias_sigma: float | None = None,
    window_s: float | None = None,
    update_iterations: int | None = None,
) -> dict:
    """The multiplicative EKF on the user's arrays; see ``__init__.pyi`` for the arguments,
    their units and the keys of the returned dict."""
    raw = _estimation_data(gyro_time, gyro_rotation, gyro_increment, gyro_index, gyro_epoch, star_time, tracker,
                           star, measured, reference, alignments, gyro_time_lo, star_time_lo)
    sig = _array("noise_arcsec", np.atleast_1d(noise_arcsec) if np.ndim(noise_arcsec) < 2 else noise_arcsec,
                 np.float64, None if np.ndim(noise_arcsec) < 2 else 2).reshape(-1)
    r = _native.mekf_raw(
        raw,
        _mode(mode),
        _vector("initial_attitude", initial_attitude, 4),
        _vector("initial_bias", initial_bias, 3),
        [float(x) for x in sig],
        _optional("arw", arw),
        _optional("rrw", rrw),
        _optional("initial_sigma_arcsec", initial_sigma_arcsec),
        _optional("initial_bias_sigma", initial_bias_sigma),
        _optional("window_s", window_s),
        None if update_iterations is None else _count("update_iterations", update_iterations),
    )
    out = {
        "time": _f64(r["time"]),
        "attitude": _f64(r["attitude"], (-1, 4)),
        "bias": _f64(r["bias"], (-1, 3)),
        "covariance": _f64(r["covariance"], (-1, 6, 6)),
        "window_start": r["window_start"],
    }
    _residual_arrays(r, out, "pre_")
    _residual_arrays(r, out, "post_")
    _statistics(r, out, "pre_")
    _statistics(r, out, "post_")
    return out


def _path(path) -> str:
    try:
        return os.fspath(path)
    except TypeError:
        raise PseudonoiseError(f"argument `path` must be a str or os.PathLike, got {type(path).__name__}") from None


def read_gyro_csv(path) -> dict:
    """Gyro samples from a gyro CSV (``io::read_gyro_csv``, docs/formats.md "gyro.csv"); see
    ``__init__.pyi`` for the keys."""
    r = _native.read_gyro_csv_raw(_path(path))
    return {
        "gyro_index": _i64(r["gyro_index"]),
        "gyro_time": _f64(r["gyro_time"]),
        "gyro_time_lo": _f64(r["gyro_time_lo"]),
        "gyro_rotation": _f64(r["gyro_rotation"], (-1, 4)),
        "gyro_increment": _f64(r["gyro_increment"], (-1, 3)),
    }


def write_gyro_csv(path, *, gyro_time, gyro_rotation=None, gyro_increment=None, gyro_index=None, gyro_time_lo=None) -> None:
    """Writes gyro samples as a gyro CSV (``io::write_gyro_csv``); the arrays as for :func:`bls`."""
    _native.write_gyro_csv_raw(
        _path(path),
        _array("gyro_time", gyro_time, np.float64).tobytes(),
        _optional_array("gyro_time_lo", gyro_time_lo, np.float64),
        _optional_array("gyro_index", gyro_index, np.int64),
        _optional_array("gyro_rotation", gyro_rotation, np.float64, 4),
        _optional_array("gyro_increment", gyro_increment, np.float64, 3),
    )


def read_stars_csv(path, *, trackers: int) -> dict:
    """Star observations from a star CSV (``io::read_stars_csv``) for ``trackers`` trackers; see
    ``__init__.pyi`` for the keys."""
    r = _native.read_stars_csv_raw(_path(path), _count("trackers", trackers))
    return {
        "star_time": _f64(r["star_time"]),
        "star_time_lo": _f64(r["star_time_lo"]),
        "tracker": _i64(r["tracker"]),
        "star": _i64(r["star"]),
        "measured": _f64(r["measured"], (-1, 3)),
        "reference": _f64(r["reference"], (-1, 3)),
    }


def write_stars_csv(path, *, trackers: int, star_time, tracker, star, measured, reference, star_time_lo=None) -> None:
    """Writes star observations as a star CSV (``io::write_stars_csv``)."""
    _native.write_stars_csv_raw(
        _path(path),
        _count("trackers", trackers),
        _array("star_time", star_time, np.float64).tobytes(),
        _optional_array("star_time_lo", star_time_lo, np.float64),
        _array("tracker", tracker, np.int64).tobytes(),
        _array("star", star, np.int64).tobytes(),
        _array("measured", measured, np.float64, 3).tobytes(),
        _array("reference", reference, np.float64, 3).tobytes(),
    )


def read_attitude_csv(path) -> dict:
    """An attitude history from an attitude CSV (``io::read_attitude_csv``): ``time``,
    ``time_lo`` (s) and ``attitude`` (N×4, GCI → body, w x y z)."""
    r = _native.read_attitude_csv_raw(_path(path))
    return {"time": _f64(r["time"]), "time_lo": _f64(r["time_lo"]), "attitude": _f64(r["attitude"], (-1, 4))}


def write_attitude_csv(path, *, time, attitude, time_lo=None) -> None:
    """Writes an attitude history as an attitude CSV (``io::write_attitude_csv``)."""
    _native.write_attitude_csv_raw(
        _path(path),
        _array("time", time, np.float64).tobytes(),
        _optional_array("time_lo", time_lo, np.float64),
        _array("attitude", attitude, np.float64, 4).tobytes(),
    )


def read_aem(path, *, zero: str | None = None) -> list:
    """The segments of a CCSDS AEM, version 1.0 or 2.0 (``io::read_aem``); see ``__init__.pyi``."""
    if zero is not None and not isinstance(zero, str):
        raise PseudonoiseError(f"argument `zero` must be an epoch string, got {type(zero).__name__}")
    out = []
    for s in _native.read_aem_raw(_path(path), zero):
        out.append(
            {
                "version": s["version"],
                "metadata": s["metadata"],
                "comments": s["comments"],
                "zero": s["zero"],
                "epoch": np.array(s["epoch"], dtype=np.str_),
                "time": _f64(s["time"]),
                "time_lo": _f64(s["time_lo"]),
                "attitude": _f64(s["attitude"], (-1, 4)),
            }
        )
    return out


def _text(name: str, value) -> str:
    if not isinstance(value, str):
        raise PseudonoiseError(f"argument `{name}` must be a string, got {type(value).__name__}")
    return value


def write_aem(
    path,
    *,
    time,
    attitude,
    time_lo=None,
    epoch: str = "2000-01-01T12:00:00",
    time_system: str = "UTC",
    version: int = 1,
    object_name: str = "SPACECRAFT",
    object_id: str = "0000-000A",
    creation_date: str | None = None,
    originator: str = "PSEUDONOISE",
    center_name: str = "EARTH",
    ref_frame_a: str = "EME2000",
    ref_frame_b: str = "SC_BODY_1",
    quaternion_type: str = "last",
    comments=(),
) -> None:
    """Writes an attitude history as a one-segment CCSDS AEM (``io::write_aem``); see
    ``__init__.pyi`` for the arguments."""
    if isinstance(comments, str):
        raise PseudonoiseError("argument `comments` must be a sequence of strings, not one string")
    settings = {
        "epoch": _text("epoch", epoch),
        "time_system": _text("time_system", time_system),
        "version": _count("version", version),
        "object_name": _text("object_name", object_name),
        "object_id": _text("object_id", object_id),
        "creation_date": None if creation_date is None else _text("creation_date", creation_date),
        "originator": _text("originator", originator),
        "center_name": _text("center_name", center_name),
        "ref_frame_a": _text("ref_frame_a", ref_frame_a),
        "ref_frame_b": _text("ref_frame_b", ref_frame_b),
        "quaternion_type": _text("quaternion_type", quaternion_type),
        "comments": [_text("comments", c) for c in comments],
    }
    _native.write_aem_raw(
        _path(path),
        _array("time", time, np.float64).tobytes(),
        _optional_array("time_lo", time_lo, np.float64),
        _array("attitude", attitude, np.float64, 4).tobytes(),
        settings,
    )
