"""Type stubs of ``pseudonoise`` (Python bindings of the Rust crate).

Units throughout: cadences are gyro (or sensor) sample intervals in vibration periods (interval ×
vibration frequency, dimensionless); phases in degrees; statistics in units of the vibration
amplitude unless a function says otherwise.
"""

from typing import Final, Literal, TypedDict, Union

import numpy as np
import numpy.typing as npt

Mode = Literal[
    "interpolate",
    "extrapolate",
    "cubic-interpolate",
    "quadratic-extrapolate",
    "cubic_interpolate",
    "quadratic_extrapolate",
]
Kind = Literal["none", "exact", "near"]

MODES: Final[tuple[str, str, str, str]]
KINDS: Final[tuple[str, str, str]]
METHODS: Final[tuple[str, str, str]]

class PseudonoiseError(ValueError):
    """Bad input to a pseudonoise function; the message is the Rust library's (it names the
    argument, and for an array the element)."""

class Prediction(TypedDict):
    std: npt.NDArray[np.float64]
    """Long-run standard deviation of the pseudonoise, amplitudes (the limit of a simulation's
    std as the number of measurements grows)."""
    mean: npt.NDArray[np.float64]
    """Long-run mean, amplitudes (non-zero only at integer rate cadences)."""
    rate_kind: npt.NDArray[np.str_]
    """Resonance verdict of the rate cadence (dtype ``<U5``): "none", "exact" (c = p/q, q ∈ {1, 2}, to 8 ulps)
    or "near" (q·|c − p/q| ≤ 0.01: a beat period of at least 100 samples)."""
    rate_p: npt.NDArray[np.float64]
    """p of the nearest resonance p/q (NaN where rate_kind is "none")."""
    rate_q: npt.NDArray[np.float64]
    """q of the nearest resonance, 1 or 2 (NaN where rate_kind is "none")."""
    rate_beat_period: npt.NDArray[np.float64]
    """Beat period of the rate resonance, vibration periods: c / (q·|c − p/q|); inf at an exact
    resonance, NaN where rate_kind is "none"."""
    sensor_kind: npt.NDArray[np.str_]
    """Resonance verdict of sensor_cadence ("none" without one: then a read-only broadcast view,
    the same for every element)."""
    method: npt.NDArray[np.str_]
    """How the numbers were obtained: "closed_form", "enumeration" (both cadences rational: exact
    enumeration over one joint period) or "simulation" (without sensor_cadence always
    "closed_form", a read-only broadcast view)."""

def predict(
    rate_cadence: Union[float, npt.ArrayLike],
    *,
    mode: Mode,
    rate_phase_deg: float = 0.0,
    sensor_cadence: Union[float, None] = None,
    sensor_phase_deg: float = 0.0,
) -> Prediction:
    """Long-run pseudonoise statistics of the 1-D model θ = sin φ, one per rate cadence: the
    numbers of ``cargo run --example predict -- --rate-cadence C --mode MODE --rate-phase DEG
    [--sensor-cadence S --sensor-phase DEG]``.

    Args:
        rate_cadence: gyro sample interval, vibration periods (> 0, finite); a float or an array
            of any shape (the results have its shape; a float gives 0-d arrays).
        mode: how the attitude between gyro samples is formed: "interpolate" or "extrapolate"
            (the paper's straight lines), "cubic-interpolate" or "quadratic-extrapolate".
        rate_phase_deg: vibration phase at gyro sample 0, degrees (finite).
        sensor_cadence: measurement interval, vibration periods (> 0); None for measurements at
            uniformly distributed phases (a sensor incommensurate with the vibration).
        sensor_phase_deg: vibration phase at measurement 0, degrees (finite; used only with
            sensor_cadence).

    Raises:
        PseudonoiseError: a non-positive or non-finite cadence (naming the element), an unknown
            mode, a non-finite phase, a non-numeric input.

    The loop runs in Rust (``analytic::Batch``) without the GIL, split across the machine's cores
    for long arrays; the float columns and ``rate_kind`` are views of one buffer it fills.
    """

class Simulation(TypedDict, total=False):
    count: int
    """Number of measurements simulated."""
    mean: float
    """Mean of the residuals, amplitudes."""
    std: float
    """Standard deviation about the mean (n − 1), amplitudes (NaN for one measurement)."""
    rms: float
    """Root mean square about zero, amplitudes."""
    min: float
    max: float
    time: npt.NDArray[np.float64]
    """Measurement times, vibration periods (only with residuals=True)."""
    pseudonoise: npt.NDArray[np.float64]
    """Residuals p = θ_measured − θ_expected (the paper's eq. 2), amplitudes (only with
    residuals=True)."""
    measured: npt.NDArray[np.float64]
    """The measured angle θ at each measurement, amplitudes (only with residuals=True)."""

def simulate(
    rate_cadence: float,
    *,
    sensor_cadence: float,
    count: int,
    mode: Mode,
    rate_phase_deg: float = 0.0,
    sensor_phase_deg: float = 0.0,
    residuals: bool = False,
) -> Simulation:
    """The 1-D time-domain simulation (``pseudonoise::residuals(...).summary()``): the unit
    vibration θ = sin φ, an ideal gyro every ``rate_cadence`` and an exact sensor every
    ``sensor_cadence`` vibration periods, the attitude propagated by ``mode``; the statistics of
    the first ``count`` measurements. Time is in vibration periods as plain floats (the
    ``simulate`` example uses exact integer time units for short decimals, so its numbers may
    differ in the last digits).

    Args:
        rate_cadence: gyro sample interval, vibration periods (> 0).
        sensor_cadence: measurement interval, vibration periods (> 0).
        count: number of measurements (≥ 1; at most 10⁸ with residuals=True).
        mode: the propagation mode, as for :func:`predict`.
        rate_phase_deg: vibration phase at gyro sample 0, degrees.
        sensor_phase_deg: vibration phase at measurement 0, degrees.
        residuals: also return the arrays ``time``, ``pseudonoise`` and ``measured``.

    Runs without the GIL.
    """

class Classification(TypedDict):
    kind: Kind
    p: int
    q: int
    detuning: float
    beat_period: float

def classify(cadence: float, interval: float = 1.0, *, duration: Union[float, None] = None) -> Classification:
    """Classify a cadence against the resonances p/q, q ∈ {1, 2} (``analytic::classify``).

    Args:
        cadence: sample interval × vibration frequency, dimensionless (> 0).
        interval: the sample interval, seconds (> 0); sets the unit of ``beat_period`` and, with
            ``duration``, how many samples the span holds.
        duration: span of the data, seconds; None for an unbounded span. A detuned cadence
            whose phase barely drifts over a short span is reported "exact" for it.

    Returns:
        kind ("none", "exact", "near"), the nearest p and q, the detuning c − p/q
        (dimensionless) and the beat period interval / (q·|c − p/q|) in seconds (inf when the
        detuning is exactly 0).
    """

def sensor_noise(observed: float, predicted: float) -> float:
    """The sensor's own noise from an observed residual std and the predicted pseudonoise std:
    sqrt(observed² − predicted²), in the unit of the inputs (e.g. rad).

    Raises:
        PseudonoiseError: a negative or non-finite input, or observed < predicted.
    """

def ekf_measurement_noise(sensor_sigma: float, pseudonoise_std: float) -> float:
    """Measurement noise standard deviation for an EKF that should absorb the pseudonoise:
    sqrt(sensor_sigma² + pseudonoise_std²), in the unit of the inputs (e.g. rad).

    Raises:
        PseudonoiseError: a negative or non-finite input.
    """

def longest_interval(amplitude: float, frequency_hz: float, budget: float, *, mode: Mode) -> float:
    """The longest gyro interval, seconds, that keeps the incommensurate pseudonoise std of a
    tone at or below ``budget`` for every shorter interval (inf when any interval does).

    Args:
        amplitude: vibration amplitude, rad (≥ 0).
        frequency_hz: vibration frequency, Hz (> 0).
        budget: the largest acceptable pseudonoise std, rad (> 0).
        mode: the propagation mode, as for :func:`predict`.
    """
