//! Every row of H against central finite differences of the full nonlinear
//! model (5-point central stencil), over many geometries: low and high
//! elevations, near the zenith, across the azimuth 0/2π wrap, both
//! light-time models, with and without refraction, 6- and 9-state layouts.
//! The range-rate row leaves out the light time's dependence on the state
//! (`ascent_radar::model`), so it is held to [`RANGE_RATE_REL_TOL`].

#![allow(clippy::unwrap_used)]

use crate::common;

use ascent_fusion::state::StateLayout;
use ascent_radar::geometry::wrap_pi;
use ascent_radar::light_time::LightTimeModel;
use ascent_radar::model::{ModelOptions, RadarModel};
use ascent_radar::refraction::Refraction;
use ascent_radar::station::Station;
use nalgebra::SVector;

/// Relative tolerance of the comparison (the 1e-6).
const REL_TOL: f64 = 1e-6;
/// The range-rate row's: the light time's own partials, left out, are
/// ≈ a/c against |v⊥|/ρ, ~1e-5 of the position partials.
const RANGE_RATE_REL_TOL: f64 = 1e-4;
/// Range-rate row steps: 1 m, 0.01 m/s, 0.01 m/s² (it is linear in the
/// velocity and near linear in the rest).
const RANGE_RATE_STEPS: [f64; 3] = [1.0, 0.01, 0.01];

fn deviation<const N: usize>() -> SVector<f64, N> {
    let mut x = SVector::<f64, N>::zeros();
    let vals = [120.0, -340.0, 55.0, 3.0, -1.5, 0.7, 0.02, -0.05, 0.01];
    for (i, v) in vals.iter().enumerate().take(N) {
        x[i] = *v;
    }
    x
}

/// Value of component `row` at `x` (azimuth unwrapped around `az_ref`).
fn value<const N: usize>(
    model: &RadarModel,
    layout: &StateLayout,
    t_s: f64,
    x: &SVector<f64, N>,
    row: usize,
    az_ref: f64,
) -> f64 {
    let p = model
        .predict(&common::nominal(), layout, t_s, x)
        .unwrap()
        .value;
    match row {
        0 => p.range_m,
        1 => az_ref + wrap_pi(p.az_rad - az_ref),
        2 => p.el_rad,
        _ => {
            model
                .predict(&common::nominal(), layout, t_s, x)
                .unwrap()
                .range_rate_mps
        }
    }
}

/// Worst relative error over the rows and column blocks (position,
/// velocity, acceleration) of one geometry, as a share of its row's
/// tolerance; panics past the tolerance.
fn check<const N: usize>(station: &Station, options: ModelOptions, t_s: f64) -> f64 {
    let layout = if N == 9 {
        StateLayout::PVA
    } else {
        StateLayout::PV
    };
    let model = RadarModel::new(station, options);
    let nominal = common::nominal();
    let x = deviation::<N>();
    let p = model.predict(&nominal, &layout, t_s, &x).unwrap();
    let tau = p.light_time_s.0;
    // Each row's step moves the vehicle by a small fraction of that row's
    // length scale: the range for the range, the horizontal distance from
    // the station for the angles (the azimuth's scale near zenith), at most
    // 100 m (the refraction's curvature at low elevation).
    let horizontal_m = p.value.range_m * p.value.el_rad.cos();
    let row_scale_m = [
        p.value.range_m * 1e-5,
        (horizontal_m * 1e-2).min(100.0),
        (horizontal_m * 1e-2).min(100.0),
        f64::NAN, // the range-rate's steps are its own
    ];
    let mut worst: f64 = 0.0;
    for (row, &scale_m) in row_scale_m.iter().enumerate() {
        let az_ref = p.value.az_rad;
        let mut fd = [0.0; N];
        for (j, fdj) in fd.iter_mut().enumerate() {
            let step = match j {
                _ if row == 3 => RANGE_RATE_STEPS[(j / 3).min(2)],
                0..=2 => scale_m,
                _ if tau == 0.0 => 1.0,
                3..=5 => scale_m / tau,
                _ => scale_m / (0.5 * tau * tau),
            };
            let f = |k: f64| {
                let mut xs = x;
                xs[j] += k * step;
                value(&model, &layout, t_s, &xs, row, az_ref)
            };
            *fdj = (8.0 * (f(1.0) - f(-1.0)) - (f(2.0) - f(-2.0))) / (12.0 * step);
        }
        for block in [0..3, 3..6, 6..N] {
            let fd_max = block.clone().map(|j| fd[j].abs()).fold(0.0, f64::max);
            for j in block {
                let err = (p.h[(row, j)] - fd[j]).abs();
                let rel = err / fd_max.max(1e-300);
                let tol = if row == 3 {
                    RANGE_RATE_REL_TOL
                } else {
                    REL_TOL
                };
                worst = worst.max(rel / tol);
                assert!(
                    rel < tol,
                    "{} t={t_s} row {row} col {j}: H {:e} FD {:e} rel {rel:e} ({options:?})",
                    station.name,
                    p.h[(row, j)],
                    fd[j]
                );
            }
        }
    }
    worst
}

/// The vehicle (nominal + the test deviation) in ECEF at `t_s`, m.
fn target_ecef_m(t_s: f64) -> nalgebra::Vector3<f64> {
    let x = deviation::<6>();
    let r_ssk = common::nominal_ssk_m(t_s) + x.fixed_rows::<3>(0);
    common::nominal().ssk().position_to_ecef(&r_ssk)
}

fn geometries() -> Vec<(Station, f64)> {
    let mut out = Vec::new();
    for &t_s in &[60.0, 250.0, 480.0] {
        let target = target_ecef_m(t_s);
        for (i, &(bearing, dist_m)) in [
            (0.0, 400e3),
            (45.0, 900e3),
            (100.0, 1500e3),
            (200.0, 250e3),
            (300.0, 60e3),
            (180.0, 30e3),   // due north: azimuth ≈ 0
            (180.01, 500e3), // station west: azimuth ≈ +2e-4 rad
            (179.99, 500e3), // station east: azimuth ≈ 2π − 2e-4 rad
            (10.0, 50.0),    // 50 m off the sub-vehicle point: near zenith
            (250.0, 5.0),    // 5 m: within a few thousandths of a degree of zenith
        ]
        .iter()
        .enumerate()
        {
            let name = format!("S{i}_{t_s}");
            out.push((common::station_near(&name, &target, bearing, dist_m), t_s));
        }
    }
    out
}

#[test]
fn h_matches_finite_differences_everywhere() {
    let mut worst: f64 = 0.0;
    let mut n = 0;
    for light_time in [LightTimeModel::TwoWay, LightTimeModel::Instantaneous] {
        for refraction in [Refraction::None, Refraction::Bennett] {
            let options = ModelOptions {
                light_time,
                refraction,
            };
            for (station, t_s) in geometries() {
                worst = worst.max(check::<6>(&station, options, t_s));
                worst = worst.max(check::<9>(&station, options, t_s));
                n += 2;
            }
        }
    }
    println!("{n} geometry/option/layout cases, worst H error {worst:.2e} of its tolerance");
}

#[test]
fn geometries_cover_the_wrap_and_the_zenith() {
    let nominal = common::nominal();
    let opts = ModelOptions::default();
    let x = deviation::<6>();
    let (mut max_el, mut min_az, mut max_az) = (0.0f64, 10.0f64, 0.0f64);
    for (s, t_s) in geometries() {
        let p = RadarModel::new(&s, opts)
            .predict(&nominal, &StateLayout::PV, t_s, &x)
            .unwrap();
        max_el = max_el.max(p.value.el_rad);
        min_az = min_az.min(p.value.az_rad);
        max_az = max_az.max(p.value.az_rad);
    }
    assert!(max_el.to_degrees() > 89.99, "{}", max_el.to_degrees());
    assert!(
        min_az < 1e-3 && max_az > std::f64::consts::TAU - 1e-3,
        "{min_az} {max_az}"
    );
}
