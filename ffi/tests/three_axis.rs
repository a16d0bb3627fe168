//! `pn_three_axis_run` against the numbers the `three_axis` example documents in its header
//! comment (examples/three_axis.rs: release runs of the example printing its JSON, given there to
//! five decimals, so the tolerance is 5e-6 on r, half a unit of the last printed digit plus
//! rounding; q = 7.17e-4 to three digits; counts exact).

use pseudonoise_ffi::{
    PN_ERR_INVALID, PN_ESTIMATOR_BLS, PN_ESTIMATOR_EKF, PN_ESTIMATOR_NONE, PN_MODE_EXTRAPOLATE,
    PN_MODE_INTERPOLATE, PN_OK, PnThreeAxisConfig, PnThreeAxisSummary, pn_three_axis_run,
};

fn run(rate_cadence: f64, mode: i32, estimator: i32) -> Result<PnThreeAxisSummary, i32> {
    let cfg = PnThreeAxisConfig {
        amplitude_arcsec: 15.0,
        frequency_hz: std::f64::consts::PI / 3.0,
        rate_cadence,
        rate_phase_deg: 0.0,
        star_interval_s: 2.0,
        hours: 3.0,
        mode,
        estimator,
    };
    let mut out = std::mem::MaybeUninit::uninit();
    // SAFETY: both pointers are valid for the call.
    let status = unsafe { pn_three_axis_run(&cfg, out.as_mut_ptr()) };
    // SAFETY: PN_OK means `*out` was written.
    if status == PN_OK { Ok(unsafe { out.assume_init() }) } else { Err(status) }
}

#[test]
fn gyro_propagated_table_of_the_example() {
    // | C | interpolate r | extrapolate r | (the example's table, defaults, 3 h)
    for (c, ri, re) in [
        (0.1, 0.02527, 0.13797),
        (0.37, 0.30960, 1.33288),
        (0.57, 0.62083, 1.81877),
        (1.53, 0.79166, 1.66440),
        (3.3, 0.88056, 1.40342),
    ] {
        for (mode, r) in [(PN_MODE_INTERPOLATE, ri), (PN_MODE_EXTRAPOLATE, re)] {
            let s = run(c, mode, PN_ESTIMATOR_NONE).expect("runs");
            assert!(
                (s.perturbed_std_over_amplitude - r).abs() < 5e-6,
                "C = {c}: r = {}",
                s.perturbed_std_over_amplitude
            );
            assert!((s.offaxis_ratio - 7.17e-4).abs() < 5e-7, "q = {}", s.offaxis_ratio);
            assert_eq!([s.trackers[0].count, s.trackers[1].count], [27_000, 27_000]);
        }
    }
}

#[test]
fn estimators_of_the_example() {
    // r for `bls` equals `none` (0.30960, 0.79166, 0.88056), `ekf` 0.32975, 0.84254, 0.94008.
    for (c, bls, ekf) in [(0.37, 0.30960, 0.32975), (1.53, 0.79166, 0.84254), (3.3, 0.88056, 0.94008)] {
        let b = run(c, PN_MODE_INTERPOLATE, PN_ESTIMATOR_BLS).expect("bls runs");
        assert!(
            (b.perturbed_std_over_amplitude - bls).abs() < 5e-6,
            "bls C = {c}: {}",
            b.perturbed_std_over_amplitude
        );
        assert_eq!(b.trackers[0].count, 27_000);
        let e = run(c, PN_MODE_INTERPOLATE, PN_ESTIMATOR_EKF).expect("ekf runs");
        assert!(
            (e.perturbed_std_over_amplitude - ekf).abs() < 5e-6,
            "ekf C = {c}: {}",
            e.perturbed_std_over_amplitude
        );
        assert_eq!([e.trackers[0].count, e.trackers[1].count], [26_500, 26_500]);
        for s in [b, e] {
            assert!((s.offaxis_ratio - 7.17e-4).abs() < 5e-7, "q = {}", s.offaxis_ratio);
        }
    }
}

#[test]
fn refusals() {
    assert_eq!(run(0.0, PN_MODE_INTERPOLATE, PN_ESTIMATOR_NONE).err(), Some(PN_ERR_INVALID));
    assert_eq!(run(0.37, 2, PN_ESTIMATOR_NONE).err(), Some(PN_ERR_INVALID));
    // An estimator run beyond the in-memory limit (5·10⁶ gyro samples) is refused, not attempted.
    assert_eq!(run(1e-4, PN_MODE_INTERPOLATE, PN_ESTIMATOR_BLS).err(), Some(PN_ERR_INVALID));
}
