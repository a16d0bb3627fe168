/*
 * pseudonoise.h: the C interface to the Rust crate `pseudonoise` (crate `pseudonoise-ffi`).
 *
 * Build, link, ownership, thread safety and the error model: docs/c-api.md.
 *
 * Every function returns a pn_status (PN_OK on success) and writes its results through
 * caller-owned pointers; on failure it writes nothing and leaves a message for pn_last_error.
 * Angles are in radians unless a name says otherwise (_arcsec, _deg); times in seconds.
 *
 * This header is written by hand. `cargo test -p pseudonoise-ffi` (tests/header.rs) fails when a
 * prototype, struct or constant here differs from the Rust sources.
 */
#ifndef PSEUDONOISE_H
#define PSEUDONOISE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Status codes returned by every function (as int32_t). */
typedef enum pn_status {
    PN_OK = 0,
    PN_ERR_NULL = 1,       /* a required pointer argument was null */
    PN_ERR_NON_FINITE = 2, /* a number argument was NaN or infinite */
    PN_ERR_INVALID = 3,    /* an argument is outside its domain */
    PN_ERR_BUFFER = 4,     /* a caller-owned array is too short */
    PN_ERR_FAILED = 5,     /* valid arguments, but no result (an estimator failed, ...) */
    PN_ERR_PANIC = 6       /* a library bug, caught at the boundary */
} pn_status;

/* Propagation between gyro samples. */
typedef enum pn_mode {
    PN_MODE_INTERPOLATE = 0, /* post-processing, batch estimators */
    PN_MODE_EXTRAPOLATE = 1  /* real time, Kalman filters */
} pn_mode;

/* Resonance verdicts. */
typedef enum pn_verdict {
    PN_VERDICT_NONE = 0,
    PN_VERDICT_NEAR = 1,
    PN_VERDICT_EXACT = 2
} pn_verdict;

/* How a prediction was obtained. */
typedef enum pn_method {
    PN_METHOD_INCOMMENSURATE = 0,
    PN_METHOD_RATE_RESONANCE = 1,
    PN_METHOD_SENSOR_RESONANCE = 2,
    PN_METHOD_GYRO_SENSOR_LOCK = 3, /* method_count = positions */
    PN_METHOD_ENUMERATION = 4,      /* method_count = measurements */
    PN_METHOD_SIMULATION = 5,       /* method_count = measurements */
    PN_METHOD_MULTI_TONE = 6,       /* method_count = tones */
    PN_METHOD_OTHER = 99
} pn_method;

/* Attitude the 3-axis residuals are taken against. */
typedef enum pn_estimator {
    PN_ESTIMATOR_NONE = 0, /* gyro-propagated from the truth at the first gyro sample */
    PN_ESTIMATOR_BLS = 1,  /* batch least squares, post-fit residuals */
    PN_ESTIMATOR_EKF = 2   /* multiplicative EKF, pre-update residuals from t = 200 s */
} pn_estimator;

/* theta(t) = amplitude * sin(2 pi frequency_hz t + phase_rad); amplitude >= 0 rad, frequency > 0. */
typedef struct pn_tone {
    double amplitude;
    double frequency_hz;
    double phase_rad;
} pn_tone;

/* Samples at start_s + k * interval_s. */
typedef struct pn_schedule {
    double start_s;
    double interval_s;
} pn_schedule;

/* The errors a sensor declares: delay (s, >= 0), bias (rad), drift (rad/s), noise (rad, >= 0). */
typedef struct pn_declared {
    double delay_s;
    double bias;
    double rate_bias;
    double noise;
} pn_declared;

/* A cadence's classification; present = 0 (all fields 0) when there is nothing to classify.
 * detuning = c - p/q; drift_per_sample = 2 pi (c - p/q) rad; beat_period_s is +infinity exactly
 * at the resonance. */
typedef struct pn_resonance {
    int32_t present;
    int32_t verdict;
    uint64_t p;
    uint64_t q;
    double detuning;
    double drift_per_sample;
    double beat_period_s;
} pn_resonance;

/* An analytic prediction (rad) and the classification of both cadences. */
typedef struct pn_prediction {
    double mean;
    double std;
    int32_t method;
    uint64_t method_count;
    pn_resonance rate_resonance;
    pn_resonance sensor_resonance;
} pn_prediction;

/* Statistics of a residual series: std about the mean with n - 1, rms about zero. */
typedef struct pn_statistics {
    uint64_t count;
    double mean;
    double std;
    double rms;
    double min;
    double max;
} pn_statistics;

/* The three_axis example's configuration (flags of the same names). */
typedef struct pn_three_axis_config {
    double amplitude_arcsec;
    double frequency_hz;
    double rate_cadence;
    double rate_phase_deg;
    double star_interval_s;
    double hours;
    int32_t mode;
    int32_t estimator;
} pn_three_axis_config;

/* One tracker's focal-plane residual statistics, arcsec. */
typedef struct pn_tracker_summary {
    double std_arcsec[2];
    double mean_arcsec[2];
    uint64_t count;
} pn_tracker_summary;

/* The three_axis example's printed object. */
typedef struct pn_three_axis_summary {
    pn_tracker_summary trackers[2];
    double perturbed_std_over_amplitude;
    double offaxis_ratio;
} pn_three_axis_summary;

/* Streaming MEKF ------------------------------------------------------------------------------ */

/* A unit quaternion w + x i + y j + z k, scalar first (passive GCI -> body, docs/conventions.md).
 * Inputs must have a norm within 1.5e-8 of 1 (sqrt of the double epsilon, the library's
 * tolerance) and are used as given. */
typedef struct pn_quaternion {
    double w;
    double x;
    double y;
    double z;
} pn_quaternion;

/* The MEKF's tuning (pn_mekf_default_tuning gives the library's): ARW rad/sqrt(s), RRW
 * rad/s^1.5, initial sigmas rad and rad/s (all > 0), update passes per exposure (0 counts as 1). */
typedef struct pn_mekf_tuning {
    double angle_random_walk;
    double rate_random_walk;
    double initial_attitude_sigma_rad;
    double initial_bias_sigma;
    uint32_t update_iterations;
} pn_mekf_tuning;

/* A tracker: alignment body -> tracker, assumed noise on focal-plane angles x and y (arcsec). */
typedef struct pn_tracker_frame {
    pn_quaternion alignment;
    double sigma_arcsec[2];
} pn_tracker_frame;

/* Starting estimates (at creation and reset), holding at the next update's time; covariance of
 * (dtheta, dbias) row-major, used when use_covariance = 1 (0: the tuning's initial one). */
typedef struct pn_mekf_start {
    pn_quaternion attitude;
    double bias[3];
    int32_t use_covariance;
    double covariance[36];
} pn_mekf_start;

/* An integrating-gyro sample: accumulated rotation body(t_ref) -> body(t_k). */
typedef struct pn_gyro_sample {
    int64_t index;
    double time_s;
    pn_quaternion rotation;
} pn_gyro_sample;

/* A star observation: measured direction in the tracker frame (unit to 1.5e-8, z > 0), reference
 * direction in GCI (unit to 1.5e-8); tracker indexes the frames given at creation. */
typedef struct pn_star_observation {
    double time_s;
    uint32_t tracker;
    uint32_t star;
    double measured[3];
    double reference[3];
} pn_star_observation;

/* A residual: measured minus predicted focal-plane angles (arcsec), the predicted direction. */
typedef struct pn_star_residual {
    double residual_arcsec[2];
    double predicted[3];
} pn_star_residual;

/* A filter state; has_time = 0 before the first update and after a reset (time_s is then 0 and
 * the estimates are the starting ones). */
typedef struct pn_mekf_state {
    int32_t has_time;
    double time_s;
    pn_quaternion attitude;
    double bias[3];
    double covariance[36];
    uint64_t updates;
} pn_mekf_state;

/* The filter: an opaque handle, created by pn_mekf_create, freed by pn_mekf_destroy. */
typedef struct pn_mekf pn_mekf;

/* Errors ------------------------------------------------------------------------------------ */

/* Copies the calling thread's last error message (empty after a successful call) into buf,
 * NUL-terminated, at most len - 1 bytes; returns the message's full length (no NUL). buf may be
 * NULL when len is 0. */
size_t pn_last_error(char *buf, size_t len);

/* The name of a status code ("PN_OK", ...); a static string, never NULL, not to be freed. */
const char *pn_status_name(int32_t status);

/* Analytic prediction and classifier ---------------------------------------------------------- */

/* A tone sampled by an ideal gyro on *gyro and an exact sensor on *sensor (NULL: a sensor
 * incommensurate with the vibration), over window_s seconds of data (0: unbounded). */
int32_t pn_predict(const pn_tone *tone, const pn_schedule *gyro, const pn_schedule *sensor,
                   int32_t mode, double window_s, pn_prediction *out);

/* As pn_predict without a sensor schedule, for a sensor declaring the errors *sensor. */
int32_t pn_predict_unsampled(const pn_tone *tone, const pn_schedule *gyro, const pn_declared *sensor,
                             int32_t mode, double window_s, pn_prediction *out);

/* Classifies a cadence (interval / vibration period) sampled every interval_s seconds. */
int32_t pn_classify(double cadence, double interval_s, double window_s, pn_resonance *out);

/* Simulation ---------------------------------------------------------------------------------- */

/* Statistics of the pseudonoise of count measurements (indices 0 .. count - 1) of an exact
 * sensor on *sensor, against the attitude propagated from an ideal gyro on *gyro. */
int32_t pn_residual_statistics(const pn_tone *tone, const pn_schedule *gyro, const pn_schedule *sensor,
                               int32_t mode, uint64_t count, pn_statistics *out);

/* The paper's 3-axis two-tracker run, summarised as the three_axis example prints it. */
int32_t pn_three_axis_run(const pn_three_axis_config *config, pn_three_axis_summary *out);

/* Streaming MEKF (pseudonoise::estimation::StreamingMekf). A handle is used by one thread at a
 * time. On failure a call leaves the filter unchanged. */

/* The library's default tuning. */
int32_t pn_mekf_default_tuning(pn_mekf_tuning *out);

/* A new filter in *out (free with pn_mekf_destroy); trackers: tracker_count frames, copied. */
int32_t pn_mekf_create(const pn_mekf_tuning *tuning, int32_t mode, double gyro_epoch_s,
                       const pn_mekf_start *start, const pn_tracker_frame *trackers,
                       size_t tracker_count, pn_mekf **out);

/* Frees a filter; NULL is ignored. */
void pn_mekf_destroy(pn_mekf *filter);

/* Feeds the next gyro sample (time tags strictly increasing). */
int32_t pn_mekf_propagate(pn_mekf *filter, const pn_gyro_sample *sample);

/* Processes the count observations of one exposure: residuals before (pre) and after (post) the
 * update into caller arrays of capacity elements (either may be NULL), the new state into
 * *state (may be NULL). */
int32_t pn_mekf_update(pn_mekf *filter, const pn_star_observation *observations, size_t count,
                       pn_star_residual *pre, pn_star_residual *post, size_t capacity,
                       pn_mekf_state *state);

/* The state after the last update, or the starting estimates (has_time = 0). */
int32_t pn_mekf_get_state(const pn_mekf *filter, pn_mekf_state *out);

/* The estimate carried by the gyro to time_s (not before the last update); no change. */
int32_t pn_mekf_predict(const pn_mekf *filter, double time_s, pn_mekf_state *out);

/* Starts over from *start; the gyro samples held are kept. */
int32_t pn_mekf_reset(pn_mekf *filter, const pn_mekf_start *start);

#ifdef __cplusplus
}
#endif

#endif /* PSEUDONOISE_H */
