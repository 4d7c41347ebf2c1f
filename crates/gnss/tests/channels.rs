//! The fusion channels: H against central finite differences of the full
//! model with respect to the deviation state, R from σ, and refusals.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;
use ascent_core::earth::WGS84;
use ascent_core::frames::LaunchSite;
use ascent_core::geodetic::Geodetic;
use ascent_core::hermite::Node;
use ascent_core::nominal::Nominal;
use ascent_fusion::state::StateLayout;
use ascent_fusion::ClockModel;
use ascent_fusion::{Channel, ChannelError, Context, Linearization, Observation};
use ascent_gnss::blocks;
use ascent_gnss::channels::{PseudorangeChannel, PseudorangeRateChannel, PvtChannel};
use ascent_gnss::model::Corrections;
use ascent_gnss::nav::read_nav;
use ascent_gnss::{Broadcast, SatId, SatelliteSource, System};
use common::*;
use hifitime::{Duration, Epoch};
use nalgebra::{SVector, Vector3};
use std::sync::Arc;

fn liftoff() -> Epoch {
    ascent_core::time::parse_epoch("2020-06-25T00:05:00 GPST").unwrap()
}

/// A straight ECEF track 200 km above Esbjerg at 7.1 km/s, 600 s long.
fn nominal() -> Nominal {
    let site = LaunchSite {
        geodetic: Geodetic::from_degrees(55.5, 8.5, 10.0),
        azimuth_rad: 0.7,
        liftoff: liftoff(),
    };
    let r0 = Geodetic::from_degrees(55.5, 8.5, 200e3).to_ecef(&WGS84);
    let v = Vector3::new(-1500.0, 6500.0, 2000.0);
    let nodes = (0..=6)
        .map(|i| {
            let t = 100.0 * i as f64;
            Node {
                t_s: t,
                r_m: r0 + v * t,
                v_mps: v,
                a_mps2: None,
            }
        })
        .collect();
    Nominal::from_ecef_nodes(site, nodes).unwrap()
}

fn broadcast() -> Arc<Broadcast> {
    Arc::new(Broadcast::new(&read_nav(&data(NAV)).unwrap()))
}

const N: usize = 15;

/// Innovations at x ± h e_j give −H[:, j] by central differences.
fn check_h<C: Channel<N>>(
    ch: &C,
    obs: &Observation,
    layout: &StateLayout,
    x: &SVector<f64, N>,
    steps: &[f64; N],
    tol: &[f64; N],
) {
    let nom = nominal();
    let ctx = Context {
        nominal: Some(&nom),
        layout,
    };
    let mut lin = Linearization::<N>::default();
    ch.linearize(obs, &ctx, x, &mut lin).unwrap();
    for j in 0..N {
        let mut lp = Linearization::<N>::default();
        let mut lm = Linearization::<N>::default();
        let mut xp = *x;
        let mut xm = *x;
        xp[j] += steps[j];
        xm[j] -= steps[j];
        ch.linearize(obs, &ctx, &xp, &mut lp).unwrap();
        ch.linearize(obs, &ctx, &xm, &mut lm).unwrap();
        for i in 0..lin.dim {
            let fd = -(lp.innovation[i] - lm.innovation[i]) / (2.0 * steps[j]);
            assert!(
                (lin.h[(i, j)] - fd).abs() < tol[j],
                "{} row {i} col {j}: {} vs {fd}",
                ch.name(),
                lin.h[(i, j)]
            );
        }
    }
}

fn state() -> SVector<f64, N> {
    let mut x = SVector::<f64, N>::zeros();
    x.as_mut_slice()[..6].copy_from_slice(&[120.0, -80.0, 40.0, 3.0, -2.0, 1.0]);
    x[9] = 3.0e4;
    x[10] = 40.0;
    x[11] = 7.0;
    // GNSS position bias (SSK), m.
    x[12] = 1.5;
    x[13] = -2.0;
    x[14] = 0.7;
    x
}

#[test]
fn tight_channels_h_matches_finite_differences() {
    let b = broadcast();
    let t = liftoff() + Duration::from_seconds(300.0);
    let layout = tight_layout();
    let corr = Corrections {
        klobuchar: b.klobuchar(),
        troposphere: true,
    };
    // The tight channels model GPS and GLONASS.
    let sats: Vec<SatId> = (b.sats())
        .filter(|s| matches!(s.system, System::Gps | System::Glonass) && b.sat_state(*s, t).is_ok())
        .collect();
    assert!(sats.len() > 15);
    let steps = [
        100.0, 100.0, 100.0, 1000.0, 1000.0, 1000.0, 1.0, 1.0, 1.0, 100.0, 1.0, 1.0, 100.0, 100.0,
        100.0,
    ];
    let mut tol = [1e-7; N];
    tol[3..6].copy_from_slice(&[1e-9; 3]);
    for sat in sats {
        let src: Arc<dyn SatelliteSource> = b.clone();
        let pr = PseudorangeChannel::new(sat, src.clone(), corr, 3.0);
        check_h(
            &pr,
            &Observation::full(t, &[2.2e7]),
            &layout,
            &state(),
            &steps,
            &tol,
        );
        let prr = PseudorangeRateChannel::new(sat, src, corr, 0.1);
        check_h(
            &prr,
            &Observation::full(t, &[100.0]),
            &layout,
            &state(),
            &steps,
            &[1e-11; N],
        );
    }
}

#[test]
fn pvt_channel_h_r_and_sigma_override() {
    let layout = tight_layout();
    let t = liftoff() + Duration::from_seconds(250.0);
    let nom = nominal();
    let ns = nom.state_at(t).unwrap();
    let z = [
        ns.r_ecef_m.x + 5.0,
        ns.r_ecef_m.y,
        ns.r_ecef_m.z,
        ns.v_ecef_mps.x,
        ns.v_ecef_mps.y,
        ns.v_ecef_mps.z - 0.5,
    ];
    let ch = PvtChannel::new("pvt", 10.0, 0.2);
    let obs = Observation::full(t, &z);
    check_h(&ch, &obs, &layout, &state(), &[1.0; N], &[1e-6; N]);
    let ctx = Context {
        nominal: Some(&nom),
        layout: &layout,
    };
    let mut lin = Linearization::<N>::default();
    ch.linearize(&obs, &ctx, &SVector::zeros(), &mut lin)
        .unwrap();
    assert_eq!(lin.dim, 6);
    assert!((lin.innovation[0] - 5.0).abs() < 1e-6 && (lin.innovation[5] + 0.5).abs() < 1e-9);
    assert_eq!(
        (lin.r[(0, 0)], lin.r[(4, 4)], lin.r[(0, 1)]),
        (100.0, 0.2 * 0.2, 0.0)
    );
    // Per-observation σ wins; absent components leave rows out.
    let mut partial = Observation::full(t, &z);
    partial.present = 0b101001;
    partial.sigma = Some(SVector::from([2.0, 2.0, 2.0, 0.05, 0.05, 0.05]));
    ch.linearize(&partial, &ctx, &SVector::zeros(), &mut lin)
        .unwrap();
    assert_eq!((lin.dim, &lin.component[..3]), (3, &[0u8, 3, 5][..]));
    assert_eq!((lin.r[(0, 0)], lin.r[(1, 1)]), (4.0, 0.05 * 0.05));
    // A full covariance with the observation wins over both: R is its
    // rows and columns of the components present, in their order.
    // Symmetric, every entry distinct.
    let c = nalgebra::Matrix6::from_fn(|i, j| {
        if i == j {
            (i + 1) as f64
        } else {
            0.01 * (i * j + i + j) as f64
        }
    });
    partial.covariance = Some(c);
    ch.linearize(&partial, &ctx, &SVector::zeros(), &mut lin)
        .unwrap();
    for (a, ka) in [0usize, 3, 5].iter().enumerate() {
        for (b, kb) in [0usize, 3, 5].iter().enumerate() {
            assert_eq!(lin.r[(a, b)], c[(*ka, *kb)], "({a}, {b})");
        }
    }
}

#[test]
fn refusals() {
    let b = broadcast();
    let src: Arc<dyn SatelliteSource> = b;
    let nom = nominal();
    let pr = PseudorangeChannel::new(SatId::gps(5), src.clone(), Corrections::default(), 3.0);
    let mut lin = Linearization::<9>::default();
    let t = liftoff() + Duration::from_seconds(100.0);
    let ctx = Context {
        nominal: Some(&nom),
        layout: &StateLayout::PVA,
    };
    let e = pr.linearize(
        &Observation::full(t, &[2.2e7]),
        &ctx,
        &SVector::zeros(),
        &mut lin,
    );
    assert_eq!(e, Err(ChannelError::MissingState("clock")));
    let ctx = Context {
        nominal: Some(&nom),
        layout: &tight_layout_without_bias(),
    };
    let mut lin = Linearization::<12>::default();
    let late = liftoff() + Duration::from_seconds(5000.0);
    let e = pr.linearize(
        &Observation::full(late, &[2.2e7]),
        &ctx,
        &SVector::zeros(),
        &mut lin,
    );
    assert!(matches!(e, Err(ChannelError::OutsideNominal(_))));
    let e = pr.linearize(
        &Observation::full(t, &[f64::NAN]),
        &ctx,
        &SVector::zeros(),
        &mut lin,
    );
    assert_eq!(e, Err(ChannelError::Empty));
    let g23 = PseudorangeChannel::new(SatId::gps(23), src, Corrections::default(), 3.0);
    assert!(g23
        .linearize(
            &Observation::full(t, &[2.2e7]),
            &ctx,
            &SVector::zeros(),
            &mut lin
        )
        .is_err());
}

/// The tight layout the pipeline uses: clock, GLONASS offset, position bias.
fn tight_layout() -> StateLayout {
    let bias = blocks::position_bias(ascent_fusion::GaussMarkov::axes(2.0, [1.0; 3], [3600.0; 3]));
    let systems = [System::Gps, System::Glonass];
    blocks::tight(
        StateLayout::PVA,
        ClockModel::tcxo(),
        &systems,
        blocks::OFFSET_Q_M2PS,
        bias,
    )
}

fn tight_layout_without_bias() -> StateLayout {
    let offset = blocks::offset(System::Glonass, blocks::OFFSET_Q_M2PS);
    let layout = StateLayout::PVA.with(blocks::clock(ClockModel::tcxo()));
    offset.map_or(layout, |o| layout.with(o))
}
