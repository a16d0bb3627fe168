/*
 * The C interface's test program: calls every function of pseudonoise.h, checks each result
 * against an independent reference (a closed form of docs/theory.md, a documented value of the
 * library, or a second computation by another method) and prints the numbers, one
 * `key value ...` line each (%.17g), for tests/c_program.rs to compare with the Rust API.
 *
 * Exit status 0 when every check passes, 1 otherwise (each failure is reported on stderr).
 * Built and run by tests/c_program.rs (cargo test) and by .ci/run under valgrind, against the
 * static and the shared library:
 *   gcc -std=c11 -Wall -Wextra -Werror -pedantic -I ffi/include ffi/tests/c/test_pseudonoise.c \
 *       target/debug/libpseudonoise_ffi.a -lm -lpthread -ldl -o test_pseudonoise
 */
#include "pseudonoise.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int failures = 0;

#define CHECK(cond, ...)                                                                          \
    do {                                                                                          \
        if (!(cond)) {                                                                            \
            fprintf(stderr, "FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond);                       \
            fprintf(stderr, __VA_ARGS__);                                                         \
            fprintf(stderr, "\n");                                                                \
            failures++;                                                                           \
        }                                                                                         \
    } while (0)

/* Calls `call`; on failure reports the status and the last error message. */
#define OK(call)                                                                                  \
    do {                                                                                          \
        int32_t status_ = (call);                                                                 \
        if (status_ != PN_OK) {                                                                   \
            char msg_[256];                                                                       \
            pn_last_error(msg_, sizeof msg_);                                                     \
            fprintf(stderr, "FAIL %s:%d: %s returned %s: %s\n", __FILE__, __LINE__, #call,        \
                    pn_status_name(status_), msg_);                                               \
            failures++;                                                                           \
        }                                                                                         \
    } while (0)

static const double PI = 3.14159265358979323846;

static int close_to(double x, double ref, double tol) { return fabs(x - ref) <= tol; }

static void print_resonance(const char *key, const pn_resonance *r) {
    printf("%s %d %d %llu %llu %.17g %.17g %.17g\n", key, r->present, r->verdict,
           (unsigned long long)r->p, (unsigned long long)r->q, r->detuning, r->drift_per_sample,
           r->beat_period_s);
}

static void print_prediction(const char *key, const pn_prediction *p) {
    char name[64];
    printf("%s %.17g %.17g %d %llu\n", key, p->mean, p->std, p->method,
           (unsigned long long)p->method_count);
    snprintf(name, sizeof name, "%s.rate", key);
    print_resonance(name, &p->rate_resonance);
    snprintf(name, sizeof name, "%s.sensor", key);
    print_resonance(name, &p->sensor_resonance);
}

static void print_statistics(const char *key, const pn_statistics *s) {
    printf("%s %llu %.17g %.17g %.17g %.17g %.17g\n", key, (unsigned long long)s->count, s->mean,
           s->std, s->rms, s->min, s->max);
}

static void print_summary(const char *key, const pn_three_axis_summary *s) {
    int i;
    printf("%s %.17g %.17g", key, s->perturbed_std_over_amplitude, s->offaxis_ratio);
    for (i = 0; i < 2; i++) {
        const pn_tracker_summary *t = &s->trackers[i];
        printf(" %.17g %.17g %.17g %.17g %llu", t->std_arcsec[0], t->std_arcsec[1],
               t->mean_arcsec[0], t->mean_arcsec[1], (unsigned long long)t->count);
    }
    printf("\n");
}

/* Incommensurate interpolated variance, docs/theory.md: 5/6 + cos D/6 - 2(1 - cos D)/D^2, D = 2 pi c. */
static double interpolated_std(double c) {
    double d = 2.0 * PI * c;
    return sqrt(5.0 / 6.0 + cos(d) / 6.0 - 2.0 * (1.0 - cos(d)) / (d * d));
}

/* Extrapolated: 11/6 - 5 cos D/6 - 2(1 - cos D)(sin D/D + cos D/D^2). */
static double extrapolated_std(double c) {
    double d = 2.0 * PI * c;
    return sqrt(11.0 / 6.0 - 5.0 * cos(d) / 6.0 - 2.0 * (1.0 - cos(d)) * (sin(d) / d + cos(d) / (d * d)));
}

static void test_layout(void) {
    /* The sizes tests/header.rs pins on the Rust side (LP64). */
    CHECK(sizeof(pn_resonance) == 48, "%zu", sizeof(pn_resonance));
    CHECK(sizeof(pn_prediction) == 128, "%zu", sizeof(pn_prediction));
    CHECK(sizeof(pn_three_axis_config) == 56, "%zu", sizeof(pn_three_axis_config));
    CHECK(sizeof(pn_tracker_summary) == 40, "%zu", sizeof(pn_tracker_summary));
    CHECK(sizeof(pn_three_axis_summary) == 96, "%zu", sizeof(pn_three_axis_summary));
    CHECK(sizeof(pn_mekf_start) == 32 + 24 + 8 + 288, "%zu", sizeof(pn_mekf_start));
    CHECK(sizeof(pn_mekf_state) == 8 + 8 + 32 + 24 + 288 + 8, "%zu", sizeof(pn_mekf_state));
    CHECK(sizeof(pn_star_observation) == 8 + 4 + 4 + 48, "%zu", sizeof(pn_star_observation));
}

static void test_predict(void) {
    pn_prediction p;
    /* Unit tone, gyro every period from t = 1/12 (phase pi/6): exact rate resonance 1/1, the
     * computed rate is zero, so mean = -sin(pi/6) = -0.5 and std = 1/sqrt(2) (docs/theory.md). */
    pn_tone unit = {1.0, 1.0, 0.0};
    pn_schedule every_period = {1.0 / 12.0, 1.0};
    pn_schedule gyro03 = {0.0, 0.3};
    pn_schedule sensor = {0.05, 0.1};
    double s03;

    OK(pn_predict(&unit, &every_period, NULL, PN_MODE_INTERPOLATE, 0.0, &p));
    CHECK(close_to(p.mean, -0.5, 1e-12), "mean %.17g", p.mean);
    CHECK(close_to(p.std, sqrt(0.5), 1e-12), "std %.17g", p.std);
    CHECK(p.method == PN_METHOD_RATE_RESONANCE, "method %d", p.method);
    CHECK(p.rate_resonance.present == 1 && p.rate_resonance.verdict == PN_VERDICT_EXACT, "verdict");
    CHECK(p.rate_resonance.p == 1 && p.rate_resonance.q == 1, "p/q");
    CHECK(isinf(p.rate_resonance.beat_period_s), "beat %g", p.rate_resonance.beat_period_s);
    CHECK(p.sensor_resonance.present == 0, "no sensor schedule");
    print_prediction("predict.resonant", &p);

    /* c = 0.3, both modes, against the closed forms computed here. */
    OK(pn_predict(&unit, &gyro03, NULL, PN_MODE_INTERPOLATE, 0.0, &p));
    CHECK(close_to(p.std, interpolated_std(0.3), 1e-12), "%.17g vs %.17g", p.std, interpolated_std(0.3));
    CHECK(fabs(p.mean) < 1e-15 && p.method == PN_METHOD_INCOMMENSURATE, "mean %g", p.mean);
    CHECK(p.rate_resonance.verdict == PN_VERDICT_NONE, "verdict %d", p.rate_resonance.verdict);
    s03 = p.std;
    print_prediction("predict.interpolate", &p);
    OK(pn_predict(&unit, &gyro03, NULL, PN_MODE_EXTRAPOLATE, 0.0, &p));
    CHECK(close_to(p.std, extrapolated_std(0.3), 1e-12), "%.17g vs %.17g", p.std, extrapolated_std(0.3));
    print_prediction("predict.extrapolate", &p);

    /* With a sensor schedule (cadence 0.1, a resonance 1/10 with q > 2: no effect on the
     * moments) and a finite window. */
    OK(pn_predict(&unit, &gyro03, &sensor, PN_MODE_INTERPOLATE, 3600.0, &p));
    CHECK(p.sensor_resonance.present == 1, "sensor classified");
    print_prediction("predict.sensor", &p);

    /* Declared errors: bias -0.2 adds to the mean, white noise 0.1 adds its variance
     * (pseudonoise::analytic::predict_unsampled's documented example). */
    {
        pn_declared declared = {0.0, -0.2, 0.0, 0.1};
        OK(pn_predict_unsampled(&unit, &gyro03, &declared, PN_MODE_INTERPOLATE, 0.0, &p));
        CHECK(close_to(p.mean, -0.2, 1e-15), "mean %.17g", p.mean);
        CHECK(close_to(p.std, sqrt(s03 * s03 + 0.01), 1e-12), "std %.17g", p.std);
        print_prediction("predict_unsampled", &p);
    }
}

static void test_classify(void) {
    pn_resonance r;
    /* c = 1.5 + 1e-3 sampled every second: near 3/2, beat period 1 s / (2 * 1e-3) = 500 s. */
    OK(pn_classify(1.5 + 1e-3, 1.0, 0.0, &r));
    CHECK(r.present == 1 && r.verdict == PN_VERDICT_NEAR, "verdict %d", r.verdict);
    CHECK(r.p == 3 && r.q == 2, "%llu/%llu", (unsigned long long)r.p, (unsigned long long)r.q);
    CHECK(close_to(r.detuning, 1e-3, 1e-12), "detuning %.17g", r.detuning);
    CHECK(close_to(r.beat_period_s, 500.0, 1e-6), "beat %.17g", r.beat_period_s);
    print_resonance("classify.near", &r);
    /* Five seconds of data see 1% of that beat: exact. */
    OK(pn_classify(1.5 + 1e-3, 1.0, 4.0, &r));
    CHECK(r.verdict == PN_VERDICT_EXACT, "verdict %d", r.verdict);
    print_resonance("classify.window", &r);
    OK(pn_classify(0.3, 1.0, 0.0, &r));
    CHECK(r.verdict == PN_VERDICT_NONE, "verdict %d", r.verdict);
    print_resonance("classify.none", &r);
}

static void test_residual_statistics(void) {
    /* The README's example: 10 arcsec at pi/3 Hz, gyro every 0.512 s, tracker every 0.1 s, one
     * hour, extrapolated: std 18.0 arcsec (within 0.1), close to the closed form's value. */
    const double arcsec = PI / 648000.0;
    pn_tone tone = {10.0 * arcsec, PI / 3.0, 0.0};
    pn_schedule gyro = {0.0, 0.512};
    pn_schedule tracker = {0.0, 0.1};
    pn_statistics s;
    pn_prediction p;
    OK(pn_residual_statistics(&tone, &gyro, &tracker, PN_MODE_EXTRAPOLATE, 36000, &s));
    CHECK(s.count == 36000, "count %llu", (unsigned long long)s.count);
    CHECK(close_to(s.std / arcsec, 18.0, 0.1), "std %.6f arcsec", s.std / arcsec);
    CHECK(s.min <= s.mean && s.mean <= s.max && s.rms >= fabs(s.mean), "ordering");
    print_statistics("residuals.extrapolate", &s);
    /* The closed form for the same configuration, unbounded window: within 1% of the hour. */
    OK(pn_predict(&tone, &gyro, &tracker, PN_MODE_EXTRAPOLATE, 0.0, &p));
    CHECK(close_to(s.std / p.std, 1.0, 0.01), "simulated %.6g vs predicted %.6g", s.std, p.std);
    OK(pn_residual_statistics(&tone, &gyro, &tracker, PN_MODE_INTERPOLATE, 36000, &s));
    OK(pn_predict(&tone, &gyro, &tracker, PN_MODE_INTERPOLATE, 0.0, &p));
    CHECK(close_to(s.std / p.std, 1.0, 0.01), "simulated %.6g vs predicted %.6g", s.std, p.std);
    print_statistics("residuals.interpolate", &s);
}

static void test_three_axis(void) {
    /* The three_axis example's documented values (its header comment, defaults, --mode
     * interpolate, C = 0.37): r = 0.30960 for none and bls, 0.32975 for ekf; q = 7.17e-4;
     * 27 000 residuals per tracker (26 500 for the EKF after its 200 s window). */
    pn_three_axis_config cfg = {15.0, PI / 3.0, 0.37, 0.0, 2.0, 3.0, PN_MODE_INTERPOLATE, PN_ESTIMATOR_NONE};
    pn_three_axis_summary s;
    OK(pn_three_axis_run(&cfg, &s));
    CHECK(close_to(s.perturbed_std_over_amplitude, 0.30960, 5e-6), "r %.17g", s.perturbed_std_over_amplitude);
    CHECK(close_to(s.offaxis_ratio, 7.17e-4, 5e-7), "q %.17g", s.offaxis_ratio);
    CHECK(s.trackers[0].count == 27000 && s.trackers[1].count == 27000, "counts");
    print_summary("three_axis.none", &s);
    cfg.estimator = PN_ESTIMATOR_BLS;
    OK(pn_three_axis_run(&cfg, &s));
    CHECK(close_to(s.perturbed_std_over_amplitude, 0.30960, 5e-6), "r %.17g", s.perturbed_std_over_amplitude);
    print_summary("three_axis.bls", &s);
    cfg.estimator = PN_ESTIMATOR_EKF;
    OK(pn_three_axis_run(&cfg, &s));
    CHECK(close_to(s.perturbed_std_over_amplitude, 0.32975, 5e-6), "r %.17g", s.perturbed_std_over_amplitude);
    CHECK(s.trackers[0].count == 26500 && s.trackers[1].count == 26500, "counts");
    print_summary("three_axis.ekf", &s);
}


/* The unit vector along (x, y, z). */
static void unit3(double x, double y, double z, double out[3]) {
    double n = sqrt(x * x + y * y + z * z);
    out[0] = x / n;
    out[1] = y / n;
    out[2] = z / n;
}

static void print_mekf_state(const char *key, const pn_mekf_state *s) {
    int i;
    printf("%s %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %llu", key, s->has_time, s->time_s,
           s->attitude.w, s->attitude.x, s->attitude.y, s->attitude.z, s->bias[0], s->bias[1], s->bias[2],
           (unsigned long long)s->updates);
    for (i = 0; i < 36; i++) printf(" %.17g", s->covariance[i]);
    printf("\n");
}

/* Field-wise equality of two states (memcmp would also compare padding bytes). */
static int same_state(const pn_mekf_state *a, const pn_mekf_state *b) {
    int i;
    if (a->has_time != b->has_time || a->time_s != b->time_s || a->updates != b->updates) return 0;
    if (a->attitude.w != b->attitude.w || a->attitude.x != b->attitude.x || a->attitude.y != b->attitude.y ||
        a->attitude.z != b->attitude.z)
        return 0;
    for (i = 0; i < 3; i++)
        if (a->bias[i] != b->bias[i]) return 0;
    for (i = 0; i < 36; i++)
        if (a->covariance[i] != b->covariance[i]) return 0;
    return 1;
}

/* Rotation angle of a unit quaternion, rad. */
static double angle(const pn_quaternion *q) {
    return 2.0 * atan2(sqrt(q->x * q->x + q->y * q->y + q->z * q->z), fabs(q->w));
}

static void test_mekf(void) {
    /* A spacecraft at rest at the identity attitude; one body-aligned tracker (1 arcsec per axis)
     * sees three stars 0, 0.05 and 0.04 rad off its boresight every 2 s from 0 to 8 s; gyro
     * samples (identity rotations) every 1 s from 0 to 10 s; interpolation, so the exposure at
     * t - 1 is processed once the sample at t is in. The filter starts 2e-4 rad (41 arcsec) off
     * about body x: the first innovations show the error, the last ones are below 0.1 arcsec
     * (the Rust documentation example of StreamingMekf, through C). */
    const double arcsec = PI / 648000.0;
    pn_mekf_tuning tuning;
    pn_tracker_frame frame = {{1.0, 0.0, 0.0, 0.0}, {1.0, 1.0}};
    pn_mekf_start start;
    pn_mekf *filter = NULL;
    pn_star_observation obs[3];
    pn_star_residual pre[3], post[3];
    pn_mekf_state state, predicted, before;
    double first_innovation = 0.0, last_innovation = 0.0;
    int k, i, n, updates = 0;
    char key[64];

    OK(pn_mekf_default_tuning(&tuning));
    CHECK(tuning.angle_random_walk == 3e-7 && tuning.rate_random_walk == 3e-10, "default noise");
    CHECK(tuning.initial_attitude_sigma_rad == 1e-3 && tuning.initial_bias_sigma == 1e-6, "sigmas");
    CHECK(tuning.update_iterations == 1, "passes %u", tuning.update_iterations);

    memset(&start, 0, sizeof start);
    start.attitude.w = sqrt(1.0 - 1e-8); /* half-angle 1e-4: a 2e-4 rad rotation about x */
    start.attitude.x = 1e-4;
    start.use_covariance = 0;
    OK(pn_mekf_create(&tuning, PN_MODE_INTERPOLATE, 0.0, &start, &frame, 1, &filter));
    CHECK(filter != NULL, "a handle");
    if (filter == NULL) return;
    OK(pn_mekf_get_state(filter, &state));
    CHECK(state.has_time == 0 && state.updates == 0, "no update yet");
    CHECK(state.covariance[0] == tuning.initial_attitude_sigma_rad * tuning.initial_attitude_sigma_rad &&
              state.covariance[35] == tuning.initial_bias_sigma * tuning.initial_bias_sigma &&
              state.covariance[1] == 0.0,
          "the tuning's initial covariance");

    for (k = 0; k <= 10; k++) {
        pn_gyro_sample g = {k, (double)k, {1.0, 0.0, 0.0, 0.0}};
        OK(pn_mekf_propagate(filter, &g));
        if (k % 2 == 1) {
            double dirs[3][3] = {{0.0, 0.0, 1.0}, {0.05, 0.0, 1.0}, {0.0, 0.04, 1.0}};
            for (i = 0; i < 3; i++) {
                obs[i].time_s = (double)(k - 1);
                obs[i].tracker = 0;
                obs[i].star = (uint32_t)i;
                unit3(dirs[i][0], dirs[i][1], dirs[i][2], obs[i].measured);
                memcpy(obs[i].reference, obs[i].measured, sizeof obs[i].measured);
            }
            if (k == 5) {
                /* Too small a residual array: refused, and the filter is unchanged. */
                OK(pn_mekf_get_state(filter, &before));
                CHECK(pn_mekf_update(filter, obs, 3, pre, post, 2, &state) == PN_ERR_BUFFER, "buffer");
                OK(pn_mekf_get_state(filter, &state));
                CHECK(same_state(&state, &before), "unchanged by a refused update");
            }
            OK(pn_mekf_update(filter, obs, 3, pre, post, 3, &state));
            updates++;
            for (i = 0; i < 3; i++) {
                double norm = hypot(pre[i].residual_arcsec[0], pre[i].residual_arcsec[1]);
                if (updates == 1 && i == 0) first_innovation = norm;
                last_innovation = norm;
                snprintf(key, sizeof key, "mekf.residual.%d.%d", updates, i);
                printf("%s %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", key,
                       pre[i].residual_arcsec[0], pre[i].residual_arcsec[1], pre[i].predicted[0],
                       pre[i].predicted[1], pre[i].predicted[2], post[i].residual_arcsec[0],
                       post[i].residual_arcsec[1], post[i].predicted[0], post[i].predicted[1],
                       post[i].predicted[2]);
            }
        }
    }
    CHECK(updates == 5, "five exposures");
    CHECK(first_innovation > 40.0, "first innovation %.6g arcsec", first_innovation);
    CHECK(last_innovation < 0.1, "last innovation %.6g arcsec", last_innovation);
    CHECK(state.has_time == 1 && state.time_s == 8.0 && state.updates == 5, "state at 8 s");
    CHECK(angle(&state.attitude) / arcsec < 0.05, "attitude error %.6g arcsec", angle(&state.attitude) / arcsec);
    for (i = 0; i < 6; i++) {
        for (n = 0; n < 6; n++) {
            CHECK(state.covariance[6 * i + n] == state.covariance[6 * n + i], "symmetric covariance");
        }
    }
    print_mekf_state("mekf.state", &state);
    {
        pn_mekf_state again;
        OK(pn_mekf_get_state(filter, &again));
        CHECK(same_state(&again, &state), "pn_mekf_state = the update's state");
    }
    /* Between the samples held (9 s and 10 s) the estimate can be read at any time. */
    OK(pn_mekf_predict(filter, 9.5, &predicted));
    CHECK(predicted.has_time == 1 && predicted.time_s == 9.5, "predicted time");
    CHECK(angle(&predicted.attitude) / arcsec < 0.05, "predicted error");
    CHECK(predicted.covariance[0] > state.covariance[0], "the process noise grows the variance");
    print_mekf_state("mekf.predict", &predicted);
    CHECK(pn_mekf_predict(filter, 7.0, &predicted) == PN_ERR_INVALID, "before the last update");
    CHECK(pn_mekf_predict(filter, NAN, &predicted) == PN_ERR_NON_FINITE, "nan time");

    /* Refusals leave the filter unchanged. */
    {
        pn_gyro_sample late = {11, 10.0, {1.0, 0.0, 0.0, 0.0}};
        pn_gyro_sample skew = {11, 11.0, {2.0, 0.0, 0.0, 0.0}};
        pn_mekf_start bad = start;
        CHECK(pn_mekf_propagate(filter, &late) == PN_ERR_INVALID, "not later");
        CHECK(pn_mekf_propagate(filter, &skew) == PN_ERR_INVALID, "not a unit quaternion");
        CHECK(pn_mekf_propagate(filter, NULL) == PN_ERR_NULL, "null sample");
        CHECK(pn_mekf_propagate(NULL, &late) == PN_ERR_NULL, "null filter");
        obs[0].time_s = 10.0; /* mixed times */
        CHECK(pn_mekf_update(filter, obs, 3, NULL, NULL, 0, NULL) == PN_ERR_INVALID, "mixed times");
        obs[0].measured[2] = NAN;
        CHECK(pn_mekf_update(filter, obs, 1, NULL, NULL, 0, NULL) == PN_ERR_NON_FINITE, "nan direction");
        CHECK(pn_mekf_update(filter, obs, 0, NULL, NULL, 0, NULL) == PN_ERR_INVALID, "no observation");
        bad.use_covariance = 1; /* all zeros: not positive definite */
        CHECK(pn_mekf_reset(filter, &bad) == PN_ERR_INVALID, "covariance");
        OK(pn_mekf_get_state(filter, &before));
        CHECK(same_state(&before, &state), "unchanged by refusals");
    }
    /* A reset starts over from the given estimates (keeping the update count). */
    OK(pn_mekf_reset(filter, &start));
    OK(pn_mekf_get_state(filter, &state));
    CHECK(state.has_time == 0 && state.updates == 5, "reset");
    CHECK(fabs(state.attitude.x - 1e-4) < 1e-18, "the starting attitude again");
    pn_mekf_destroy(filter);
    pn_mekf_destroy(NULL);

    {
        pn_mekf *none = NULL;
        pn_tracker_frame noisy = {{1.0, 0.0, 0.0, 0.0}, {0.0, 1.0}};
        CHECK(pn_mekf_create(&tuning, PN_MODE_INTERPOLATE, 0.0, &start, &noisy, 1, &none) == PN_ERR_INVALID,
              "sigma 0");
        CHECK(pn_mekf_create(&tuning, PN_MODE_INTERPOLATE, 0.0, &start, &frame, 0, &none) == PN_ERR_INVALID,
              "no tracker");
        CHECK(pn_mekf_create(&tuning, 9, 0.0, &start, &frame, 1, &none) == PN_ERR_INVALID, "mode");
        CHECK(pn_mekf_create(NULL, PN_MODE_INTERPOLATE, 0.0, &start, &frame, 1, &none) == PN_ERR_NULL, "tuning");
        CHECK(none == NULL, "no handle on failure");
    }
}

static void test_errors(void) {
    pn_tone unit = {1.0, 1.0, 0.0};
    pn_tone bad = {1.0, NAN, 0.0};
    pn_schedule gyro = {0.0, 0.3};
    pn_schedule zero = {0.0, 0.0};
    pn_prediction p;
    pn_resonance r;
    pn_three_axis_config cfg = {15.0, PI / 3.0, 0.37, 0.0, 2.0, 3.0, PN_MODE_INTERPOLATE, 7};
    pn_three_axis_summary s;
    char msg[512];
    char tiny[8];
    size_t n;

    CHECK(pn_predict(NULL, &gyro, NULL, PN_MODE_INTERPOLATE, 0.0, &p) == PN_ERR_NULL, "null tone");
    n = pn_last_error(msg, sizeof msg);
    CHECK(n == strlen(msg) && strstr(msg, "tone") != NULL, "message `%s`", msg);
    CHECK(pn_predict(&unit, &gyro, NULL, PN_MODE_INTERPOLATE, 0.0, NULL) == PN_ERR_NULL, "null out");
    CHECK(pn_predict(&bad, &gyro, NULL, PN_MODE_INTERPOLATE, 0.0, &p) == PN_ERR_NON_FINITE, "nan");
    pn_last_error(msg, sizeof msg);
    CHECK(strstr(msg, "frequency_hz") != NULL, "message `%s`", msg);
    CHECK(pn_predict(&unit, &zero, NULL, PN_MODE_INTERPOLATE, 0.0, &p) == PN_ERR_INVALID, "interval 0");
    CHECK(pn_predict(&unit, &gyro, NULL, 5, 0.0, &p) == PN_ERR_INVALID, "mode 5");
    CHECK(pn_predict(&unit, &gyro, NULL, PN_MODE_INTERPOLATE, -1.0, &p) == PN_ERR_INVALID, "window");
    CHECK(pn_predict_unsampled(&unit, &gyro, NULL, PN_MODE_INTERPOLATE, 0.0, &p) == PN_ERR_NULL, "null");
    CHECK(pn_classify(INFINITY, 1.0, 0.0, &r) == PN_ERR_NON_FINITE, "inf cadence");
    CHECK(pn_classify(-1.0, 1.0, 0.0, &r) == PN_ERR_INVALID, "negative cadence");
    CHECK(pn_classify(1.0, 1.0, 0.0, NULL) == PN_ERR_NULL, "null out");
    CHECK(pn_residual_statistics(&unit, &gyro, &gyro, PN_MODE_INTERPOLATE, 0, NULL) == PN_ERR_NULL, "null");
    {
        pn_statistics st;
        CHECK(pn_residual_statistics(&unit, &gyro, &gyro, PN_MODE_INTERPOLATE, 0, &st) == PN_ERR_INVALID, "0");
        CHECK(pn_residual_statistics(&unit, &gyro, NULL, PN_MODE_INTERPOLATE, 1, &st) == PN_ERR_NULL, "null");
    }
    CHECK(pn_three_axis_run(&cfg, &s) == PN_ERR_INVALID, "estimator 7");
    cfg.estimator = PN_ESTIMATOR_EKF;
    cfg.hours = 0.01; /* 36 s: nothing after the 200 s window */
    CHECK(pn_three_axis_run(&cfg, &s) == PN_ERR_FAILED, "ekf window");
    cfg.hours = NAN;
    CHECK(pn_three_axis_run(&cfg, &s) == PN_ERR_NON_FINITE, "nan hours");
    CHECK(pn_three_axis_run(NULL, &s) == PN_ERR_NULL, "null config");

    /* pn_last_error: truncation at len - 1 bytes, always NUL-terminated, full length returned. */
    n = pn_last_error(NULL, 0);
    CHECK(n == strlen("argument `config` is a null pointer"), "length %zu", n);
    CHECK(pn_last_error(tiny, sizeof tiny) == n && strlen(tiny) == 7 && strncmp(tiny, "argumen", 7) == 0,
          "truncated `%s`", tiny);
    /* A successful call clears it. */
    OK(pn_classify(0.3, 1.0, 0.0, &r));
    CHECK(pn_last_error(msg, sizeof msg) == 0 && msg[0] == '\0', "cleared `%s`", msg);

    CHECK(strcmp(pn_status_name(PN_OK), "PN_OK") == 0, "name");
    CHECK(strcmp(pn_status_name(PN_ERR_NULL), "PN_ERR_NULL") == 0, "name");
    CHECK(strcmp(pn_status_name(PN_ERR_NON_FINITE), "PN_ERR_NON_FINITE") == 0, "name");
    CHECK(strcmp(pn_status_name(PN_ERR_INVALID), "PN_ERR_INVALID") == 0, "name");
    CHECK(strcmp(pn_status_name(PN_ERR_BUFFER), "PN_ERR_BUFFER") == 0, "name");
    CHECK(strcmp(pn_status_name(PN_ERR_FAILED), "PN_ERR_FAILED") == 0, "name");
    CHECK(strcmp(pn_status_name(PN_ERR_PANIC), "PN_ERR_PANIC") == 0, "name");
    CHECK(strcmp(pn_status_name(-3), "PN_UNKNOWN_STATUS") == 0, "name");
}

int main(void) {
    test_layout();
    test_predict();
    test_classify();
    test_residual_statistics();
    test_three_axis();
    test_mekf();
    test_errors();
    if (failures > 0) {
        fprintf(stderr, "%d check(s) failed\n", failures);
        return 1;
    }
    fprintf(stderr, "all checks passed\n");
    return 0;
}
