//! The instantaneous impact point: one ballistic flight, and the IIP with
//! its σ ellipse (13 flights), from a state 100 km up at 3 km/s (a
//! flight of 333 s) and from one near orbit (7.5 km/s at 200 km, nearly a
//! revolution).
//!
//! Run: `cargo bench -p ascent-orbit --bench impact`.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_core::earth::WGS84;
use ascent_core::frames::LocalFrame;
use ascent_core::geodetic::Geodetic;
use ascent_orbit::impact::{impact_point, impact_with_sigma};
use divan::black_box;
use nalgebra::{Matrix6, Vector3, Vector6};

fn main() {
    divan::main();
}

/// An ECEF state `alt_m` above Baikonur, `speed` m/s climbing at `gamma_deg`.
fn state(alt_m: f64, speed: f64, gamma_deg: f64) -> (Vector3<f64>, Vector3<f64>) {
    let site = Geodetic::from_degrees(45.9, 63.3, alt_m);
    let frame = LocalFrame::launch(&site, 50f64.to_radians(), &WGS84);
    let (s, c) = gamma_deg.to_radians().sin_cos();
    (
        site.to_ecef(&WGS84),
        frame.vector_to_ecef(&Vector3::new(speed * c, speed * s, 0.0)),
    )
}

fn covariance() -> Matrix6<f64> {
    Matrix6::from_diagonal(&Vector6::new(1e4, 1e4, 1e4, 1.0, 1.0, 1.0))
}

#[divan::bench(args = [3000.0, 7500.0])]
fn one_flight(speed: f64) {
    let (r, v) = state(
        if speed > 5000.0 { 200e3 } else { 100e3 },
        speed,
        if speed > 5000.0 { 0.0 } else { 20.0 },
    );
    black_box(impact_point(black_box(&r), black_box(&v), &WGS84));
}

#[divan::bench(args = [3000.0, 7500.0])]
fn with_sigma(speed: f64) {
    let (r, v) = state(
        if speed > 5000.0 { 200e3 } else { 100e3 },
        speed,
        if speed > 5000.0 { 0.0 } else { 20.0 },
    );
    black_box(impact_with_sigma(
        black_box(&r),
        black_box(&v),
        &covariance(),
        &WGS84,
    ));
}
