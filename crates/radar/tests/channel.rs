//! The radar channel through the fusion crate's `Channel` trait: H against
//! finite differences of the innovation the channel itself returns, rows
//! and R as the observation and station say.

#![allow(clippy::unwrap_used)]

use crate::common;

use ascent_fusion::channel::{Channel, ChannelError, Context, Linearization, Observation};
use ascent_fusion::state::StateLayout;
use ascent_radar::channel::RadarChannel;
use ascent_radar::model::ModelOptions;
use ascent_radar::station::Measures;
use hifitime::Duration;
use nalgebra::SVector;
use std::f64::consts::TAU;

fn x0() -> SVector<f64, 9> {
    SVector::from_column_slice(&[50.0, -20.0, 10.0, 1.0, 2.0, -1.0, 0.1, 0.0, -0.1])
}

fn linearize(
    ch: &RadarChannel,
    obs: &Observation,
    x: &SVector<f64, 9>,
) -> Result<Linearization<9>, ChannelError> {
    let nominal = common::nominal();
    let layout = StateLayout::PVA;
    let ctx = Context {
        nominal: Some(&nominal),
        layout: &layout,
    };
    let mut out = Linearization::default();
    ch.linearize(obs, &ctx, x, &mut out).map(|_| out)
}

#[test]
fn h_is_minus_the_derivative_of_the_innovation() {
    let t_s = 300.0;
    let epoch = common::liftoff() + Duration::from_seconds(t_s);
    let target = common::nominal_ecef_m(t_s);
    let mut worst: f64 = 0.0;
    for (bearing, dist) in [(30.0, 8e5), (150.0, 3e5), (270.0, 1.5e6), (180.0, 1e5)] {
        let station = common::station_near("S", &target, bearing, dist);
        let ch = RadarChannel::new(&station, ModelOptions::default());
        assert_eq!(Channel::<9>::name(&ch), "radar:S");
        // Measured values near the prediction (any will do: H does not depend on z).
        let obs = Observation::full(epoch, &[1.0e6, 1.0, 0.2]);
        let lin = linearize(&ch, &obs, &x0()).unwrap();
        assert_eq!(lin.dim, 3);
        for row in 0..3 {
            for j in 0..9 {
                let step = [10.0, 10.0, 10.0, 1e3, 1e3, 1e3, 1e5, 1e5, 1e5][j];
                let nu = |k: f64| {
                    let mut x = x0();
                    x[j] += k * step;
                    linearize(&ch, &obs, &x).unwrap().innovation[row]
                };
                let fd = -(8.0 * (nu(1.0) - nu(-1.0)) - (nu(2.0) - nu(-2.0))) / (12.0 * step);
                let scale = (0..3).map(|c| lin.h[(row, c)].abs()).fold(0.0, f64::max);
                let block = match j {
                    0..=2 => scale,
                    _ => (j / 3 * 3..j / 3 * 3 + 3)
                        .map(|c| lin.h[(row, c)].abs())
                        .fold(0.0, f64::max),
                };
                let rel = (lin.h[(row, j)] - fd).abs() / block;
                worst = worst.max(rel);
                assert!(
                    rel < 1e-6,
                    "bearing {bearing} row {row} col {j}: {} vs {fd}",
                    lin.h[(row, j)]
                );
            }
        }
    }
    println!("worst relative H error through the trait: {worst:.1e}");
}

#[test]
fn rows_r_and_wrapping() {
    let t_s = 300.0;
    let epoch = common::liftoff() + Duration::from_seconds(t_s);
    let target = common::nominal_ecef_m(t_s);
    let mut station = common::station_near("Due-south", &target, 180.0, 2e5);
    station.sigma_az_rad = 2e-4;
    station.sigma_el_rad = 5e-4;
    let ch = RadarChannel::new(&station, ModelOptions::default());
    // Predicted azimuth: close to 0 or 2π. Measure it "across the wrap".
    let full = linearize(&ch, &Observation::full(epoch, &[0.0, 0.0, 0.0]), &x0()).unwrap();
    let az_pred = -full.innovation[1];
    let z_az = (az_pred + 0.001).rem_euclid(TAU);
    let mut obs = Observation::full(epoch, &[0.0, z_az, 0.3]);
    obs.present = 0b110; // angles only
    let lin = linearize(&ch, &obs, &x0()).unwrap();
    assert_eq!(lin.dim, 2);
    assert_eq!(&lin.component[..2], &[1, 2]);
    assert!(
        (lin.innovation[0] - 0.001).abs() < 1e-9,
        "{}",
        lin.innovation[0]
    );
    assert_eq!(lin.r[(0, 0)], 4e-8);
    assert_eq!(lin.r[(1, 1)], 25e-8);
    assert_eq!(lin.h.row(0), full.h.row(1));
    // The observation's own σ overrides the station's.
    obs.sigma = Some(SVector::from_column_slice(&[
        1.0,
        1e-3,
        f64::NAN,
        0.0,
        0.0,
        0.0,
    ]));
    let lin = linearize(&ch, &obs, &x0()).unwrap();
    assert_eq!((lin.r[(0, 0)], lin.r[(1, 1)]), (1e-6, 25e-8));
    // A range-only station ignores the angles; with no range: Empty.
    station.measures = Measures::parse("range").unwrap();
    let ch = RadarChannel::new(&station, ModelOptions::default());
    assert_eq!(
        linearize(&ch, &obs, &x0()).unwrap_err(),
        ChannelError::Empty
    );
    let lin = linearize(&ch, &Observation::full(epoch, &[3e5, 1.0, 1.0]), &x0()).unwrap();
    assert_eq!((lin.dim, lin.component[0]), (1, 0));
    // Outside the nominal: a typed error.
    let late = Observation::full(common::liftoff() + Duration::from_seconds(900.0), &[3e5]);
    assert!(matches!(
        linearize(&ch, &late, &x0()),
        Err(ChannelError::OutsideNominal(_))
    ));
}
