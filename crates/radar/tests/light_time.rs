//! The two-way light-time model against an independent first-principles
//! solution written here: plain fixed-point iteration on the light-time
//! equations in the lift-off inertial frame (`LiftoffInertial`), with the
//! vehicle from the closed-form nominal plus the deviation evolved exactly
//! (no nominal table, no Newton step, no implicit partials).

#![allow(clippy::unwrap_used)]

use crate::common;

use ascent_core::earth::{SPEED_OF_LIGHT_MPS, WGS84};
use ascent_core::frames::LiftoffInertial;
use ascent_fusion::state::StateLayout;
use ascent_radar::light_time::LightTimeModel;
use ascent_radar::model::{ModelOptions, RadarModel};
use ascent_radar::station::Station;
use hifitime::{Duration, Epoch};
use nalgebra::{SVector, Vector3};

/// Deviation (δr m, δv m/s, δa m/s²) in SSK.
fn deviation() -> SVector<f64, 9> {
    SVector::<f64, 9>::from_column_slice(&[
        800.0, -450.0, 1200.0, 25.0, -12.0, 40.0, 0.4, -0.2, 0.3,
    ])
}

fn epoch(t_s: f64) -> Epoch {
    common::liftoff() + Duration::from_seconds(t_s)
}

/// The vehicle's inertial position at `t` s from lift-off, the measurement
/// being tagged at `t_r`: nominal + δr + δv (t − t_r) + δa (t − t_r)²/2.
fn vehicle_inertial(t: f64, t_r: f64) -> Vector3<f64> {
    let x = deviation();
    let dt = t - t_r;
    let dev =
        x.fixed_rows::<3>(0) + x.fixed_rows::<3>(3) * dt + x.fixed_rows::<3>(6) * (0.5 * dt * dt);
    let ssk = *common::nominal().ssk();
    let ecef = ssk.position_to_ecef(&(common::nominal_ssk_m(t) + dev));
    LiftoffInertial::new(common::liftoff(), &WGS84).inertial_from_ecef(epoch(t)) * ecef
}

fn station_inertial(s: &Station, t: f64) -> Vector3<f64> {
    LiftoffInertial::new(common::liftoff(), &WGS84).inertial_from_ecef(epoch(t)) * s.ecef_m()
}

/// (range m, azimuth rad, elevation rad) by first principles.
fn first_principles(s: &Station, t_r: f64) -> (f64, f64, f64) {
    let c = SPEED_OF_LIGHT_MPS;
    let s_r = station_inertial(s, t_r);
    let mut t_b = t_r;
    for _ in 0..30 {
        t_b = t_r - (vehicle_inertial(t_b, t_r) - s_r).norm() / c;
    }
    let v_b = vehicle_inertial(t_b, t_r);
    let mut t_t = t_b;
    for _ in 0..30 {
        t_t = t_b - (v_b - station_inertial(s, t_t)).norm() / c;
    }
    let range = 0.5 * c * (t_r - t_t);
    // Line of sight in ECEF axes at reception, then in the station frame.
    let to_ecef = LiftoffInertial::new(common::liftoff(), &WGS84)
        .inertial_from_ecef(epoch(t_r))
        .transpose();
    let q = s.frame().local_from_ecef() * (to_ecef * (v_b - s_r));
    let az = q.z.atan2(q.x).rem_euclid(std::f64::consts::TAU);
    let el = (q.y / q.norm()).asin();
    (range, az, el)
}

#[test]
fn two_way_light_time_agrees_with_first_principles_below_a_millimetre() {
    let nominal = common::nominal();
    let model_opts = ModelOptions::default();
    let mut worst_m: f64 = 0.0;
    let mut max_effect_m: f64 = 0.0;
    for &t_r in &[30.0, 200.0, 420.0, 590.0] {
        let target = common::nominal_ecef_m(t_r);
        for (k, &(bearing, dist)) in [
            (0.0, 2.0e5),
            (90.0, 1.2e6),
            (200.0, 6.0e5),
            (315.0, 2.0e6),
            (10.0, 2e3),
        ]
        .iter()
        .enumerate()
        {
            let s = common::station_near(&format!("S{k}"), &target, bearing, dist);
            let p = RadarModel::new(&s, model_opts)
                .predict(&nominal, &StateLayout::PVA, t_r, &deviation())
                .unwrap();
            let (range, az, el) = first_principles(&s, t_r);
            let d_az = ascent_radar::geometry::wrap_pi(p.value.az_rad - az);
            let errs = [
                (p.value.range_m - range).abs(),
                d_az.abs() * range * el.cos(),
                (p.value.el_rad - el).abs() * range,
            ];
            let err = errs.iter().copied().fold(0.0, f64::max);
            assert!(err < 1e-3, "t={t_r} {k}: errors {errs:?} m");
            worst_m = worst_m.max(err);
            // The effect being modelled is tens of metres, far above the agreement.
            let inst = RadarModel::new(
                &s,
                ModelOptions {
                    light_time: LightTimeModel::Instantaneous,
                    ..model_opts
                },
            )
            .predict(&nominal, &StateLayout::PVA, t_r, &deviation())
            .unwrap();
            max_effect_m = max_effect_m.max((inst.value.range_m - p.value.range_m).abs());
        }
    }
    println!(
        "worst disagreement {:.3} mm; largest light-time effect on range {max_effect_m:.1} m",
        worst_m * 1e3
    );
    assert!(max_effect_m > 10.0);
}
