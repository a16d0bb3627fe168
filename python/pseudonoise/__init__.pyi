"""Type stubs of ``pseudonoise`` (Python bindings of the Rust crate).

Units in the 1-D functions: cadences are gyro (or sensor) sample intervals in vibration periods
(interval × vibration frequency, dimensionless); phases in degrees; statistics in units of the
vibration amplitude unless a function says otherwise. The 3-axis run, the estimators and the file
functions: times in seconds, angles in radians or arcseconds as each argument says, quaternions
as (w, x, y, z) (scalar first, nalgebra's convention), attitudes GCI → body (v_body = A · v_gci).
"""

import os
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

Estimator = Literal["none", "bls", "ekf"]

MODES: Final[tuple[str, str, str, str]]
ESTIMATORS: Final[tuple[str, str, str]]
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

class SimulatedData(TypedDict):
    """The estimator inputs of a 3-axis run, as a user with telemetry holds them (the keyword
    arguments of :func:`bls` and :func:`mekf` of the same names), and the truth."""
    gyro_index: npt.NDArray[np.int64]
    """Gyro sample index k in the gyro schedule, (G,)."""
    gyro_time: npt.NDArray[np.float64]
    """Gyro time tags, s, (G,): from two samples before the first exposure to two after the last."""
    gyro_rotation: npt.NDArray[np.float64]
    """Accumulated rotation R_k, body(t_ref) → body(t_k), quaternions (w, x, y, z), (G, 4)."""
    gyro_epoch: float
    """t_ref, s: the instant the rotations accumulate from (the first gyro sample at or after 0
    whose vibration phase is rate_phase_deg)."""
    star_time: npt.NDArray[np.float64]
    """Exposure time tags, s, (N,)."""
    tracker: npt.NDArray[np.int64]
    """Tracker id (0: boresight body y, 1: body z), (N,)."""
    star: npt.NDArray[np.int64]
    """Star id within the tracker's catalogue (0 … 4), (N,)."""
    measured: npt.NDArray[np.float64]
    """Measured unit vectors in the tracker frame (boresight +z), (N, 3)."""
    reference: npt.NDArray[np.float64]
    """Catalogue unit vectors in GCI, (N, 3)."""
    alignments: npt.NDArray[np.float64]
    """Body → tracker rotations (v_tracker = S · v_body), quaternions (w, x, y, z), (2, 4)."""
    truth_time: npt.NDArray[np.float64]
    """Exposure times, s, (E,)."""
    truth_attitude: npt.NDArray[np.float64]
    """True attitude M(t) (GCI → body) at each exposure, quaternions (w, x, y, z), (E, 4)."""

class ThreeAxisRun(TypedDict, total=False):
    std_arcsec: npt.NDArray[np.float64]
    """Residual std about the mean (n − 1), arcsec, (tracker, focal-plane axis) = (2, 2); the
    axes are the focal-plane angles atan2(x, z) and atan2(y, z)."""
    mean_arcsec: npt.NDArray[np.float64]
    """Residual mean, arcsec, (2, 2)."""
    rms_arcsec: npt.NDArray[np.float64]
    """Residual root mean square about zero, arcsec, (2, 2)."""
    count: npt.NDArray[np.int64]
    """Number of star residuals per tracker, (2,) (for "ekf" those from t = 200 s on)."""
    perturbed_axis: npt.NDArray[np.int64]
    """Per tracker, the focal-plane axis (0 = x, 1 = y) the vibration about body x moves."""
    predicted_std_arcsec: npt.NDArray[np.float64]
    """Analytic prediction of the gyro-only residual std per tracker and axis, arcsec, (2, 2)
    (``three_axis::predict_star_tracker`` over the run's span; the star noise included)."""
    predicted_mean_arcsec: npt.NDArray[np.float64]
    """Analytic prediction of the residual mean, arcsec, (2, 2)."""
    rotation_std_arcsec: float
    """The 1-D prediction of the rotation angle's pseudonoise std, arcsec (the closed form of
    docs/theory.md times the amplitude away from resonances)."""
    rotation_mean_arcsec: float
    """The 1-D prediction of its mean, arcsec."""
    rate_kind: Kind
    """Resonance verdict of the rate cadence over the run's span."""
    perturbed_std_over_amplitude: float
    """r: the mean over trackers of the perturbed axis's std divided by the amplitude."""
    offaxis_ratio: float
    """q: the largest ratio over trackers of the other axis's std to the perturbed one's."""
    time: npt.NDArray[np.float64]
    """Residual time tags, s, (N,) (only with residuals=True)."""
    tracker: npt.NDArray[np.int64]
    """Residual tracker ids, (N,) (only with residuals=True)."""
    star: npt.NDArray[np.int64]
    """Residual star ids, (N,) (only with residuals=True)."""
    residual_arcsec: npt.NDArray[np.float64]
    """Measured minus predicted focal-plane angles (x, y), arcsec, (N, 2) (only with
    residuals=True)."""
    data: SimulatedData
    """The estimator inputs and the truth (only with data=True)."""

def three_axis(
    rate_cadence: float,
    *,
    mode: Literal["interpolate", "extrapolate"],
    estimator: Estimator = "none",
    hours: float = 3.0,
    star_interval_s: float = 2.0,
    amplitude_arcsec: float = 15.0,
    frequency_hz: float = ...,
    rate_phase_deg: float = 0.0,
    star_noise_arcsec: float = 0.0,
    seed: int = 0,
    residuals: bool = False,
    data: bool = False,
) -> ThreeAxisRun:
    """The paper's 3-axis two-tracker simulation ("Simulations", Figures 9 and 10), the numbers
    of ``cargo run --release --example three_axis -- --rate-cadence C --mode MODE --estimator E
    ...``: θ(t) = A sin(2πFt) about body x, an exact 3-axis gyro and two star trackers
    (boresights body y and z, five stars within 3° each) exposing every ``star_interval_s``.

    Args:
        rate_cadence: gyro sample interval, vibration periods (> 0).
        mode: "interpolate" or "extrapolate" (the paper's linear schemes).
        estimator: the attitude the residuals are taken against: "none" (the gyro-propagated
            attitude from the truth at the first gyro sample), "bls" (batch least squares for
            the attitude and a constant gyro bias: post-fit residuals) or "ekf" (the
            multiplicative EKF, library default tuning: pre-update residuals from t = 200 s on).
            Both estimators start 100 arcsec off the truth with a zero bias; their measurement
            noise is star_noise_arcsec when positive, else 1 arcsec.
        hours: length of the run, hours (> 0); exposures at t = 0, Δ, 2Δ, … below it.
        star_interval_s: exposure interval Δ, s (> 0).
        amplitude_arcsec: vibration amplitude A, arcsec (≥ 1e-6, < 324000).
        frequency_hz: vibration frequency F, Hz (> 0; default π/3).
        rate_phase_deg: vibration phase at the first gyro sample, degrees.
        star_noise_arcsec: white tracker noise per focal-plane axis, 1σ, arcsec (≥ 0).
        seed: seed of the tracker noise (an integer ≥ 0).
        residuals: also return the residual arrays time, tracker, star, residual_arcsec (at most
            10⁶ exposures).
        data: also return the simulated estimator inputs and the truth (key "data").

    Runs with an estimator, or with data=True, hold their data in memory: at most 500 000
    exposures and 5·10⁶ gyro samples. Runs without the GIL.

    Raises:
        PseudonoiseError: a non-finite or out-of-range argument, an unknown mode or estimator,
            a run too long for the estimators, an EKF run shorter than its 200 s window.
    """

class BlsSolution(TypedDict):
    epoch: float
    """The epoch t_e of the attitude, s (the first observation unless ``epoch`` was given)."""
    attitude: npt.NDArray[np.float64]
    """Attitude at the epoch, GCI → body (v_body = A · v_gci), quaternion (w, x, y, z), (4,)."""
    bias: npt.NDArray[np.float64]
    """Gyro bias estimate, rad/s, body axes, (3,) (the initial value when not estimated)."""
    covariance: npt.NDArray[np.float64]
    """Covariance of (φ, b), (6, 6): rad², rad²/s, rad²/s², for the stated measurement noise;
    φ is the body-frame error angle at the epoch (A_true = exp(φ) · A)."""
    iterations: int
    """Gauss–Newton iterations performed."""
    condition: float
    """Condition number of the Jacobi-scaled normal matrix at the last iteration."""
    parameters: int
    """Parameters estimated: 3 (attitude) or 6 (and the bias)."""
    time: npt.NDArray[np.float64]
    """Post-fit residual time tags, s, (N,), in time order."""
    tracker: npt.NDArray[np.int64]
    star: npt.NDArray[np.int64]
    residual_arcsec: npt.NDArray[np.float64]
    """Measured minus predicted focal-plane angles (atan2(x, z), atan2(y, z)), arcsec, (N, 2)."""
    std_arcsec: npt.NDArray[np.float64]
    """Per tracker and focal-plane axis, (K, 2): std about the mean (n − 1), arcsec (NaN for a
    tracker without residual)."""
    mean_arcsec: npt.NDArray[np.float64]
    rms_arcsec: npt.NDArray[np.float64]
    count: npt.NDArray[np.int64]
    """Residuals per tracker, (K,)."""

def bls(
    *,
    gyro_time: npt.ArrayLike,
    star_time: npt.ArrayLike,
    tracker: npt.ArrayLike,
    star: npt.ArrayLike,
    measured: npt.ArrayLike,
    reference: npt.ArrayLike,
    alignments: npt.ArrayLike,
    mode: Literal["interpolate", "extrapolate"],
    initial_attitude: npt.ArrayLike,
    gyro_rotation: Union[npt.ArrayLike, None] = None,
    gyro_increment: Union[npt.ArrayLike, None] = None,
    gyro_index: Union[npt.ArrayLike, None] = None,
    gyro_epoch: Union[float, None] = None,
    gyro_time_lo: Union[npt.ArrayLike, None] = None,
    star_time_lo: Union[npt.ArrayLike, None] = None,
    initial_bias: npt.ArrayLike = (0.0, 0.0, 0.0),
    noise_arcsec: float = 1.0,
    estimate_bias: bool = True,
    epoch: Union[float, None] = None,
    max_iterations: Union[int, None] = None,
) -> BlsSolution:
    """Batch least squares (``estimation::Bls``) for the attitude at one epoch and a constant gyro
    bias, on the user's gyro samples and star observations (the sensor-evaluation case). The
    keyword names are those of :class:`SimulatedData`, so a 3-axis run's ``data`` (without the
    ``truth_*`` keys) can be passed as ``**data``.

    Gyro samples (G of them, strictly increasing in time), as in the gyro CSV (docs/formats.md):
        gyro_time: time tags, s, (G,).
        gyro_rotation: accumulated rotation R_k, body(t_ref) → body(t_k), quaternions
            (w, x, y, z) of unit norm (to 1.5e-8, then renormalised), (G, 4); or
        gyro_increment: the body rotation vector since the previous sample, rad, (G, 3)
            (R_0 = I, R_k = exp(−φ_k) · R_{k−1}; the first row is not used). Exactly one of the two.
        gyro_index: sample indices, strictly increasing integers, (G,) (default 0 … G − 1).
        gyro_epoch: t_ref, s: the instant the rotations accumulate from, used by the bias model
            (default the first sample's time).
        gyro_time_lo, star_time_lo: remainders of compensated time tags, s (default 0; what
            the CSV readers return, so their dicts can be passed as ``**kwargs``).
    Star observations (N, time tags non-decreasing):
        star_time: time tags, s, (N,).
        tracker: tracker ids, integers in 0 … K − 1, (N,).
        star: star ids (any integers ≥ 0; one star per tracker and time at most once), (N,).
        measured: measured unit vectors in the tracker frame (boresight +z, z > 0), (N, 3).
        reference: catalogue unit vectors in GCI, (N, 3).
    alignments: body → tracker rotations (v_tracker = S_j · v_body), quaternions (w, x, y, z) of
        unit norm (to 1e-6), (K, 4).
    mode: how the attitude between gyro samples is formed.
    initial_attitude: starting attitude GCI → body at the epoch, quaternion (w, x, y, z), (4,).
    initial_bias: starting gyro bias, rad/s, (3,).
    noise_arcsec: measurement noise σ per focal-plane angle, arcsec (> 0).
    estimate_bias: estimate the bias (6 parameters) or hold it at initial_bias (3).
    epoch: the epoch of the attitude, s (default the first observation's time).
    max_iterations: limit of Gauss–Newton iterations (≥ 1; default the library's).

    Raises:
        PseudonoiseError: an array of the wrong shape or dtype; data failing the telemetry
            checks ("gyro samples: record 3, field `time_s`: must be finite", "star
            observations: record 5, field `u_x`: must be a unit vector, ..." — the fields are
            named as the CSV columns: u_* measured, ref_* reference, q_* rotation); observations
            the gyro does not cover ("estimation problem: ..."); a solution that does not
            converge ("bls: ...").

    Runs without the GIL.
    """

class MekfRun(TypedDict):
    time: npt.NDArray[np.float64]
    """Time of each epoch (distinct observation time), s, (E,)."""
    attitude: npt.NDArray[np.float64]
    """Post-update attitude GCI → body at each epoch, quaternions (w, x, y, z), (E, 4)."""
    bias: npt.NDArray[np.float64]
    """Post-update bias estimate, rad/s, (E, 3)."""
    covariance: npt.NDArray[np.float64]
    """Post-update covariance of (δθ, δb), (E, 6, 6): rad², rad²/s, rad²/s²."""
    window_start: float
    """First observation time plus the convergence window, s: the statistics start here."""
    pre_time: npt.NDArray[np.float64]
    """Pre-update (innovation) residuals, all of them: time s, (N,)."""
    pre_tracker: npt.NDArray[np.int64]
    pre_star: npt.NDArray[np.int64]
    pre_residual_arcsec: npt.NDArray[np.float64]
    """Measured minus predicted focal-plane angles before each update, arcsec, (N, 2)."""
    post_time: npt.NDArray[np.float64]
    post_tracker: npt.NDArray[np.int64]
    post_star: npt.NDArray[np.int64]
    post_residual_arcsec: npt.NDArray[np.float64]
    """The same after each update, arcsec, (N, 2)."""
    pre_std_arcsec: npt.NDArray[np.float64]
    """Statistics of the pre-update residuals from window_start on, per tracker and axis, (K, 2),
    arcsec (std about the mean with n − 1)."""
    pre_mean_arcsec: npt.NDArray[np.float64]
    pre_rms_arcsec: npt.NDArray[np.float64]
    pre_count: npt.NDArray[np.int64]
    post_std_arcsec: npt.NDArray[np.float64]
    post_mean_arcsec: npt.NDArray[np.float64]
    post_rms_arcsec: npt.NDArray[np.float64]
    post_count: npt.NDArray[np.int64]

def mekf(
    *,
    gyro_time: npt.ArrayLike,
    star_time: npt.ArrayLike,
    tracker: npt.ArrayLike,
    star: npt.ArrayLike,
    measured: npt.ArrayLike,
    reference: npt.ArrayLike,
    alignments: npt.ArrayLike,
    mode: Literal["interpolate", "extrapolate"],
    initial_attitude: npt.ArrayLike,
    gyro_rotation: Union[npt.ArrayLike, None] = None,
    gyro_increment: Union[npt.ArrayLike, None] = None,
    gyro_index: Union[npt.ArrayLike, None] = None,
    gyro_epoch: Union[float, None] = None,
    gyro_time_lo: Union[npt.ArrayLike, None] = None,
    star_time_lo: Union[npt.ArrayLike, None] = None,
    initial_bias: npt.ArrayLike = (0.0, 0.0, 0.0),
    noise_arcsec: Union[float, npt.ArrayLike] = 1.0,
    arw: Union[float, None] = None,
    rrw: Union[float, None] = None,
    initial_sigma_arcsec: Union[float, None] = None,
    initial_bias_sigma: Union[float, None] = None,
    window_s: Union[float, None] = None,
    update_iterations: Union[int, None] = None,
) -> MekfRun:
    """The multiplicative EKF (``estimation::Mekf::run_with_axis_noise``) on the user's arrays:
    the data arguments, mode, initial_attitude (at the first observation) and initial_bias as
    for :func:`bls`. With interpolation each observation is processed once the gyro sample after
    it has arrived.

    Args:
        noise_arcsec: measurement σ per focal-plane angle, arcsec (> 0): one number, or a (K, 2)
            table per tracker and axis (x, y) (docs/estimation.md, "Pseudonoise-aware tuning").
        arw: angle random walk, rad/√s (≥ 0; default 3e-7).
        rrw: rate random walk, rad/s^1.5 (≥ 0; default 3e-10).
        initial_sigma_arcsec: initial attitude σ per axis, arcsec (> 0; default 1e-3 rad).
        initial_bias_sigma: initial bias σ per axis, rad/s (> 0; default 1e-6).
        window_s: seconds after the first observation left out of the pre/post statistics
            (≥ 0; default 200).
        update_iterations: measurement-update passes per epoch (≥ 1; default 1).

    Raises:
        PseudonoiseError: as for :func:`bls` ("ekf: ..." for a failure of the filter).

    Runs without the GIL.
    """

PathLike = Union[str, "os.PathLike[str]"]

class GyroFile(TypedDict):
    gyro_index: npt.NDArray[np.int64]
    """Sample indices, (G,)."""
    gyro_time: npt.NDArray[np.float64]
    """Time tags, s, (G,): the nearest float64 of each compensated tag (column time_s)."""
    gyro_time_lo: npt.NDArray[np.float64]
    """The tags' remainders, s, (G,) (column time_lo_s; 0 for plain tags)."""
    gyro_rotation: npt.NDArray[np.float64]
    """Accumulated rotation R_k, body(t_ref) → body(t_k), quaternions (w, x, y, z), (G, 4)."""
    gyro_increment: npt.NDArray[np.float64]
    """Body rotation vector since the previous sample, rad, (G, 3): φ with R_k = exp(−φ) R_{k−1},
    computed from the quaternions; NaN on the first row. (Drop this key before passing the
    dict to :func:`bls` or :func:`mekf` as ``**kwargs``: they take one of the two.)"""

def read_gyro_csv(path: PathLike) -> GyroFile:
    """Reads a gyro CSV (``io::read_gyro_csv``; docs/formats.md, "gyro.csv"): every row checked
    (ten fields, finite numbers, unit quaternions, strictly increasing index and time, increment
    columns consistent with the quaternions to 1e-10 rad).

    Raises:
        PseudonoiseError: the file cannot be opened, or the first problem found, with its line
            and column ("`gyro.csv`: line 7, field `q_w`: must be a unit quaternion, ...").
    """

def write_gyro_csv(
    path: PathLike,
    *,
    gyro_time: npt.ArrayLike,
    gyro_rotation: Union[npt.ArrayLike, None] = None,
    gyro_increment: Union[npt.ArrayLike, None] = None,
    gyro_index: Union[npt.ArrayLike, None] = None,
    gyro_time_lo: Union[npt.ArrayLike, None] = None,
) -> None:
    """Writes gyro samples as a gyro CSV (``io::write_gyro_csv``), in shortest round-trip form:
    :func:`read_gyro_csv` returns the same float64s. The arrays as for :func:`bls` (exactly one
    of gyro_rotation, gyro_increment); gyro_time_lo: the time tags' remainders, s (default 0).
    The file is written only once every sample has passed the checks."""

class StarFile(TypedDict):
    star_time: npt.NDArray[np.float64]
    """Time tags, s, (N,)."""
    star_time_lo: npt.NDArray[np.float64]
    """Their remainders, s, (N,)."""
    tracker: npt.NDArray[np.int64]
    star: npt.NDArray[np.int64]
    measured: npt.NDArray[np.float64]
    """Measured unit vectors, tracker frame, (N, 3) (from the focal-plane angles when the file
    gives only those)."""
    reference: npt.NDArray[np.float64]
    """Catalogue unit vectors, GCI, (N, 3)."""

def read_stars_csv(path: PathLike, *, trackers: int) -> StarFile:
    """Reads a star-observation CSV (``io::read_stars_csv``; docs/formats.md, "stars.csv") for
    ``trackers`` trackers (ids 0 … trackers − 1).

    Raises:
        PseudonoiseError: as for :func:`read_gyro_csv` (unknown tracker, non-unit vector, a
            direction behind the tracker, times out of order, a duplicate star, ...).
    """

def write_stars_csv(
    path: PathLike,
    *,
    trackers: int,
    star_time: npt.ArrayLike,
    tracker: npt.ArrayLike,
    star: npt.ArrayLike,
    measured: npt.ArrayLike,
    reference: npt.ArrayLike,
    star_time_lo: Union[npt.ArrayLike, None] = None,
) -> None:
    """Writes star observations as a star CSV (``io::write_stars_csv``), with the focal-plane
    angle columns atan2(u_x, u_z), atan2(u_y, u_z) (rad); the arrays as for :func:`bls`."""

class AttitudeFile(TypedDict):
    time: npt.NDArray[np.float64]
    """Time tags, s, (N,)."""
    time_lo: npt.NDArray[np.float64]
    """Their remainders, s, (N,)."""
    attitude: npt.NDArray[np.float64]
    """Attitude M(t), GCI → body, quaternions (w, x, y, z), (N, 4)."""

def read_attitude_csv(path: PathLike) -> AttitudeFile:
    """Reads an attitude CSV (``io::read_attitude_csv``; docs/formats.md, "Attitude CSV")."""

def write_attitude_csv(
    path: PathLike,
    *,
    time: npt.ArrayLike,
    attitude: npt.ArrayLike,
    time_lo: Union[npt.ArrayLike, None] = None,
) -> None:
    """Writes an attitude history (time tags s, non-decreasing; attitudes GCI → body, unit
    quaternions (w, x, y, z), (N, 4)) as an attitude CSV (``io::write_attitude_csv``)."""

class AemSegment(TypedDict):
    version: Literal[1, 2]
    """The file's CCSDS_AEM_VERS (1: 504.0-B-1, 2: 504.0-B-2)."""
    metadata: dict[str, str]
    """Every metadata keyword of the segment and its value."""
    comments: list[str]
    """The segment's COMMENT lines (metadata and data sections)."""
    zero: str
    """The epoch the times count from, in the segment's TIME_SYSTEM."""
    epoch: npt.NDArray[np.str_]
    """Each record's epoch as written by the crate (nanoseconds), in the segment's TIME_SYSTEM."""
    time: npt.NDArray[np.float64]
    """Seconds since zero (UTC leap seconds counted), (N,)."""
    time_lo: npt.NDArray[np.float64]
    """Their remainders, s, (N,)."""
    attitude: npt.NDArray[np.float64]
    """Attitude GCI → body, quaternions (w, x, y, z) in the crate's convention, (N, 4),
    converted from the file's ATTITUDE_DIR and QUATERNION_TYPE."""

def read_aem(path: PathLike, *, zero: Union[str, None] = None) -> list[AemSegment]:
    """Reads every segment of a CCSDS AEM, version 1.0 or 2.0 (``io::read_aem``).

    Args:
        zero: the epoch times count from, YYYY-MM-DDThh:mm:ss[.f] or YYYY-DDDThh:mm:ss[.f] in
            each segment's TIME_SYSTEM (default: the segment's first record).
    """

def write_aem(
    path: PathLike,
    *,
    time: npt.ArrayLike,
    attitude: npt.ArrayLike,
    time_lo: Union[npt.ArrayLike, None] = None,
    epoch: str = "2000-01-01T12:00:00",
    time_system: Literal["UTC", "TAI", "TT", "GPS", "TDB"] = "UTC",
    version: Literal[1, 2] = 1,
    object_name: str = "SPACECRAFT",
    object_id: str = "0000-000A",
    creation_date: Union[str, None] = None,
    originator: str = "PSEUDONOISE",
    center_name: str = "EARTH",
    ref_frame_a: str = "EME2000",
    ref_frame_b: str = "SC_BODY_1",
    quaternion_type: Literal["last", "first"] = "last",
    comments: "list[str] | tuple[str, ...]" = (),
) -> None:
    """Writes a one-segment CCSDS AEM (``io::write_aem``): the attitudes (GCI → body, unit
    quaternions (w, x, y, z), (N, 4)) at epochs ``epoch`` + ``time`` (s, non-decreasing).

    Args:
        epoch: the instant of t = 0, in ``time_system`` (UTC: leap seconds counted).
        time_system: TIME_SYSTEM of the epochs.
        version: CCSDS_AEM_VERS 1 (504.0-B-1, with ATTITUDE_DIR = A2B) or 2 (504.0-B-2).
        creation_date: CREATION_DATE, UTC (default: ``epoch``, so the file is reproducible).
        quaternion_type: "last" (Q1 Q2 Q3 QC) or "first" (version 1 only).
        comments: COMMENT lines after CCSDS_AEM_VERS (printable ASCII).

    The file is written only once every record has passed the checks.
    """
