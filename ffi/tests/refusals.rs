//! Every number field and argument of the entry points is refused with `PN_ERR_NON_FINITE` when
//! NaN or infinite, every required pointer with `PN_ERR_NULL`, and a refused call leaves its
//! output untouched (a sentinel written before the call survives it).

use pseudonoise_ffi::*;

const BAD: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

fn tone() -> PnTone {
    PnTone { amplitude: 1.0, frequency_hz: 1.0, phase_rad: 0.0 }
}
fn gyro() -> PnSchedule {
    PnSchedule { start_s: 0.0, interval_s: 0.3 }
}
fn sentinel_prediction() -> PnPrediction {
    let r = PnResonance {
        present: 7,
        verdict: 7,
        p: 7,
        q: 7,
        detuning: 7.0,
        drift_per_sample: 7.0,
        beat_period_s: 7.0,
    };
    PnPrediction { mean: 7.0, std: 7.0, method: 7, method_count: 7, rate_resonance: r, sensor_resonance: r }
}

/// Calls `pn_predict` and checks the status and that `out` kept the sentinel on failure.
fn predict(t: &PnTone, g: &PnSchedule, s: Option<&PnSchedule>, mode: i32, w: f64) -> i32 {
    let mut out = sentinel_prediction();
    let s = s.map_or(std::ptr::null(), |s| s as *const PnSchedule);
    // SAFETY: every pointer is valid or null.
    let status = unsafe { pn_predict(t, g, s, mode, w, &mut out) };
    if status != PN_OK {
        assert_eq!(out, sentinel_prediction(), "a refused call wrote its output");
    }
    status
}

#[test]
fn predict_refuses_non_finite_fields() {
    assert_eq!(predict(&tone(), &gyro(), None, PN_MODE_INTERPOLATE, 0.0), PN_OK);
    for bad in BAD {
        for i in 0..3 {
            let mut t = tone();
            *[&mut t.amplitude, &mut t.frequency_hz, &mut t.phase_rad][i] = bad;
            assert_eq!(
                predict(&t, &gyro(), None, PN_MODE_INTERPOLATE, 0.0),
                PN_ERR_NON_FINITE,
                "tone field {i}"
            );
        }
        for i in 0..2 {
            let mut g = gyro();
            *[&mut g.start_s, &mut g.interval_s][i] = bad;
            assert_eq!(
                predict(&tone(), &g, None, PN_MODE_INTERPOLATE, 0.0),
                PN_ERR_NON_FINITE,
                "gyro field {i}"
            );
            assert_eq!(predict(&tone(), &gyro(), Some(&g), PN_MODE_INTERPOLATE, 0.0), PN_ERR_NON_FINITE);
        }
        assert_eq!(predict(&tone(), &gyro(), None, PN_MODE_INTERPOLATE, bad), PN_ERR_NON_FINITE, "window");
    }
    // Domain errors: a negative amplitude, a non-positive frequency or interval, a bad mode or window.
    for t in [PnTone { amplitude: -1.0, ..tone() }, PnTone { frequency_hz: -1.0, ..tone() }] {
        assert_eq!(predict(&t, &gyro(), None, PN_MODE_INTERPOLATE, 0.0), PN_ERR_INVALID);
    }
    assert_eq!(predict(&tone(), &PnSchedule { interval_s: 0.0, ..gyro() }, None, 0, 0.0), PN_ERR_INVALID);
    assert_eq!(predict(&tone(), &gyro(), None, -1, 0.0), PN_ERR_INVALID);
    assert_eq!(predict(&tone(), &gyro(), None, PN_MODE_INTERPOLATE, -5.0), PN_ERR_INVALID);
}

#[test]
fn null_pointers_are_refused() {
    let mut out = sentinel_prediction();
    let null_tone: *const PnTone = std::ptr::null();
    let null_schedule: *const PnSchedule = std::ptr::null();
    let declared = PnDeclared { delay_s: 0.0, bias: 0.0, rate_bias: 0.0, noise: 0.0 };
    // SAFETY: every pointer is valid or null.
    unsafe {
        assert_eq!(pn_predict(null_tone, &gyro(), null_schedule, 0, 0.0, &mut out), PN_ERR_NULL);
        assert_eq!(pn_predict(&tone(), null_schedule, null_schedule, 0, 0.0, &mut out), PN_ERR_NULL);
        assert_eq!(pn_predict(&tone(), &gyro(), null_schedule, 0, 0.0, std::ptr::null_mut()), PN_ERR_NULL);
        assert_eq!(pn_predict_unsampled(&tone(), &gyro(), std::ptr::null(), 0, 0.0, &mut out), PN_ERR_NULL);
        assert_eq!(pn_predict_unsampled(null_tone, &gyro(), &declared, 0, 0.0, &mut out), PN_ERR_NULL);
        assert_eq!(pn_classify(0.3, 1.0, 0.0, std::ptr::null_mut()), PN_ERR_NULL);
        let mut stats = std::mem::MaybeUninit::uninit();
        assert_eq!(
            pn_residual_statistics(&tone(), &gyro(), null_schedule, 0, 10, stats.as_mut_ptr()),
            PN_ERR_NULL
        );
        assert_eq!(
            pn_residual_statistics(&tone(), &gyro(), &gyro(), 0, 10, std::ptr::null_mut()),
            PN_ERR_NULL
        );
        let mut summary = std::mem::MaybeUninit::uninit();
        assert_eq!(pn_three_axis_run(std::ptr::null(), summary.as_mut_ptr()), PN_ERR_NULL);
    }
    assert_eq!(out, sentinel_prediction());
}

#[test]
fn declared_errors_are_validated() {
    let ok = PnDeclared { delay_s: 0.0, bias: 0.0, rate_bias: 0.0, noise: 0.0 };
    let call = |d: PnDeclared| {
        let mut out = sentinel_prediction();
        // SAFETY: valid pointers.
        let status =
            unsafe { pn_predict_unsampled(&tone(), &gyro(), &d, PN_MODE_INTERPOLATE, 0.0, &mut out) };
        if status != PN_OK {
            assert_eq!(out, sentinel_prediction());
        }
        status
    };
    assert_eq!(call(ok), PN_OK);
    for bad in BAD {
        for i in 0..4 {
            let mut d = ok;
            *[&mut d.delay_s, &mut d.bias, &mut d.rate_bias, &mut d.noise][i] = bad;
            assert_eq!(call(d), PN_ERR_NON_FINITE, "declared field {i}");
        }
    }
    assert_eq!(call(PnDeclared { delay_s: -1.0, ..ok }), PN_ERR_INVALID);
    assert_eq!(call(PnDeclared { noise: -1.0, ..ok }), PN_ERR_INVALID);
}

#[test]
fn three_axis_config_fields_are_validated() {
    let ok = PnThreeAxisConfig {
        amplitude_arcsec: 15.0,
        frequency_hz: 1.0,
        rate_cadence: 0.37,
        rate_phase_deg: 0.0,
        star_interval_s: 2.0,
        hours: 0.1,
        mode: PN_MODE_INTERPOLATE,
        estimator: PN_ESTIMATOR_NONE,
    };
    let call = |c: PnThreeAxisConfig| {
        let mut out = std::mem::MaybeUninit::<PnThreeAxisSummary>::uninit();
        // SAFETY: valid pointers.
        unsafe { pn_three_axis_run(&c, out.as_mut_ptr()) }
    };
    assert_eq!(call(ok), PN_OK);
    for bad in BAD {
        for i in 0..6 {
            let mut c = ok;
            *[
                &mut c.amplitude_arcsec,
                &mut c.frequency_hz,
                &mut c.rate_cadence,
                &mut c.rate_phase_deg,
                &mut c.star_interval_s,
                &mut c.hours,
            ][i] = bad;
            assert_eq!(call(c), PN_ERR_NON_FINITE, "config field {i}");
        }
    }
    for c in [
        PnThreeAxisConfig { amplitude_arcsec: 1e-7, ..ok },
        PnThreeAxisConfig { amplitude_arcsec: 324_000.0, ..ok },
        PnThreeAxisConfig { hours: 0.0, ..ok },
        PnThreeAxisConfig { star_interval_s: -2.0, ..ok },
        PnThreeAxisConfig { mode: 3, ..ok },
    ] {
        assert_eq!(call(c), PN_ERR_INVALID, "{c:?}");
    }
}
