//! Hand-made but realistic tracking outputs, for the example, the tests
//! and anyone who wants to see a report set without running a flight.
//!
//! The numbers look like a Soyuz-type ascent from Baikonur: deviations of
//! a few km growing over 530 s of powered flight, σ of hundreds of metres
//! for radar only, about ten metres loosely coupled and a few metres
//! tightly coupled.

use crate::ReportSet;
use ascent_orbit::FirstOrbit;
use ascent_track::impact::ImpactRow;
use ascent_track::records::{
    CutoffSummary, DeviationRow, DispositionKind, MeasurementCounts, MeasurementRecord,
    OrbitSummary, TrajectoryRow,
};
use ascent_track::smoothing::{ReportScores, Smoothing};
use ascent_track::{Consistency, Mode, Timing, TrackOutput};

/// Powered flight, s.
const CUTOFF_S: f64 = 530.0;

/// A deterministic noise in [-1, 1] (no random crate needed).
fn wiggle(i: usize, k: f64) -> f64 {
    ((i as f64 + 1.0) * k).sin() * ((i as f64 * 0.37 + k).cos())
}

/// Position σ scale (m) and velocity σ scale (m/s) of a mode.
fn scales(mode: Mode) -> (f64, f64) {
    match mode {
        Mode::Radar => (420.0, 3.0),
        Mode::Loose => (12.0, 0.25),
        Mode::Tight => (3.5, 0.05),
    }
}

/// True deviation from the nominal at `t`, m, along NSSK X, Y, Z.
fn true_dev(t: f64) -> [f64; 3] {
    let u = t / CUTOFF_S;
    [4200.0 * u * u, -1600.0 * u.powf(1.5), 650.0 * u * u]
}

/// Deviation rows every 10 s from lift-off to cutoff.
pub fn deviations(mode: Mode, truth: bool) -> Vec<DeviationRow> {
    let (sp, sv) = scales(mode);
    (0..=53)
        .map(|i| {
            let t = i as f64 * 10.0;
            let u = t / CUTOFF_S;
            let tr = true_dev(t);
            let s = [
                sp * (0.3 + 0.7 * u),
                sp * (0.25 + 0.5 * u),
                sp * (0.3 + 0.6 * u),
            ];
            let d: Vec<f64> = (0..3)
                .map(|k| tr[k] + 0.6 * s[k] * wiggle(i, 0.7 + k as f64))
                .collect();
            let v = [
                2.0 * 4200.0 * u / CUTOFF_S,
                -2400.0 * u.sqrt() / CUTOFF_S,
                1300.0 * u / CUTOFF_S,
            ];
            DeviationRow {
                t_s: t,
                dx_m: d[0],
                dy_m: d[1],
                dz_m: d[2],
                sx_m: s[0],
                sy_m: s[1],
                sz_m: s[2],
                dvx_mps: v[0] + 0.5 * sv * wiggle(i, 1.9),
                dvy_mps: v[1] + 0.5 * sv * wiggle(i, 2.3),
                dvz_mps: v[2] + 0.5 * sv * wiggle(i, 2.9),
                svx_mps: sv,
                svy_mps: 0.8 * sv,
                svz_mps: 0.9 * sv,
                true_dx_m: truth.then_some(tr[0]),
                true_dy_m: truth.then_some(tr[1]),
                true_dz_m: truth.then_some(tr[2]),
                true_dvx_mps: truth.then_some(v[0]),
                true_dvy_mps: truth.then_some(v[1]),
                true_dvz_mps: truth.then_some(v[2]),
                nees: truth.then_some(6.0),
                bound_sigma: None,
            }
        })
        .collect()
}

/// ECEF estimate every 2 s: a rough climb to the east-north-east of
/// Baikonur (good enough to look like a trajectory).
pub fn trajectory(mode: Mode) -> Vec<TrajectoryRow> {
    let (sp, sv) = scales(mode);
    let site = [1_917_032.0, 3_838_134.0, 4_559_166.0];
    (0..=265)
        .map(|i| {
            let t = i as f64 * 2.0;
            let up = 200_000.0 * (t / CUTOFF_S).powf(1.3);
            let down = 1_400_000.0 * (t / CUTOFF_S).powi(2);
            let vel_up = 1.3 * 200_000.0 * (t / CUTOFF_S).powf(0.3) / CUTOFF_S;
            let vel_down = 2.0 * 1_400_000.0 * t / (CUTOFF_S * CUTOFF_S);
            TrajectoryRow {
                t_s: t,
                x_m: site[0] * (1.0 + up / 6.37e6) - 0.8 * down,
                y_m: site[1] * (1.0 + up / 6.37e6) + 0.5 * down,
                z_m: site[2] * (1.0 + up / 6.37e6) + 0.3 * down,
                vx_mps: 0.3 * vel_up - 0.8 * vel_down,
                vy_mps: 0.6 * vel_up + 0.5 * vel_down,
                vz_mps: 0.7 * vel_up + 0.3 * vel_down,
                sigma_pos_m: sp * (0.5 + t / CUTOFF_S),
                sigma_vel_mps: sv * (0.5 + t / CUTOFF_S),
                p_manoeuvre: 0.0,
                p_quiet: 0.0,
                clock: None,
                covariance_ecef: std::array::from_fn(|i| {
                    std::array::from_fn(|j| match (i == j, i < 3) {
                        (true, true) => sp * sp,
                        (true, false) => sv * sv,
                        _ => 0.0,
                    })
                }),
            }
        })
        .collect()
}

/// Every measurement received: radar from three stations each second
/// (a few below the elevation mask, two gross errors caught at stage 2),
/// plus GNSS channels in the coupled modes.
pub fn measurements(mode: Mode) -> Vec<MeasurementRecord> {
    let mut out = Vec::new();
    for (n, station) in ["Baikonur", "Dzhusaly", "Karaganda"].iter().enumerate() {
        for i in 0..(CUTOFF_S as usize) {
            let t = i as f64 + 0.25 * n as f64;
            let gross = i == 200 + 50 * n;
            let low = (n == 2 && i < 40) || (n == 1 && i > 500);
            let (disposition, reason, nis) = if low {
                (
                    DispositionKind::RejectedStage1,
                    "below_mask".to_string(),
                    None,
                )
            } else if gross {
                let nis = 412.0 + 10.0 * n as f64;
                (
                    DispositionKind::RejectedStage2,
                    format!("nis {nis:.1} > 16.27, chi2(3) 99.9 %"),
                    Some(nis),
                )
            } else {
                (
                    DispositionKind::Used,
                    String::new(),
                    Some(3.0 * (1.0 + 0.8 * wiggle(i, 0.3 + n as f64))),
                )
            };
            out.push(MeasurementRecord {
                t_s: t,
                channel: format!("radar:{station}"),
                kind: "radar".into(),
                disposition,
                reason,
                detail: String::new(),
                origin: "sim".into(),
                innovation: vec![
                    12.0 * wiggle(i, 1.1),
                    2e-4 * wiggle(i, 1.3),
                    2e-4 * wiggle(i, 1.7),
                ],
                innovation_sigma: vec![15.0, 3e-4, 3e-4],
                nis,
                gross: Some(gross),
                recovery: None,
            });
        }
    }
    let sats: &[&str] = match mode {
        Mode::Radar => &[],
        Mode::Loose => &["pvt"],
        Mode::Tight => &["G05", "G12", "G25", "R07", "R12", "R21"],
    };
    for (n, sat) in sats.iter().enumerate() {
        for i in 0..(CUTOFF_S as usize) {
            let t = i as f64 + 0.5;
            let (channel, kind, nu, sig) = if *sat == "pvt" {
                (
                    "pvt".to_string(),
                    "pvt",
                    (0..6).map(|k| 5.0 * wiggle(i, k as f64)).collect(),
                    vec![10.0, 10.0, 10.0, 0.2, 0.2, 0.2],
                )
            } else {
                (
                    format!("pr:{sat}"),
                    "pseudorange",
                    vec![4.0 * wiggle(i, n as f64 + 0.5)],
                    vec![6.0],
                )
            };
            out.push(MeasurementRecord {
                t_s: t,
                channel,
                kind: kind.into(),
                disposition: DispositionKind::Used,
                reason: String::new(),
                detail: String::new(),
                origin: "sim".into(),
                nis: Some(
                    nu.iter()
                        .zip(&sig)
                        .map(|(v, s): (&f64, &f64)| (v / s).powi(2))
                        .sum(),
                ),
                innovation: nu,
                innovation_sigma: sig,
                gross: Some(false),
                recovery: None,
            });
        }
    }
    out.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    out
}

/// A first orbit of about 200 × 240 km at 51.6°.
fn orbit(dh: f64) -> FirstOrbit {
    FirstOrbit {
        hmin_km: 199.6 + dh,
        hmax_km: 241.3 + 3.0 * dh,
        period_min: 88.62 + 0.01 * dh,
        period_osc_min: 88.71 + 0.01 * dh,
        incl_deg: 51.65 + 1e-4 * dh,
    }
}

/// One mode's whole output; `truth` adds the truth columns, the errors
/// and the NEES.
pub fn output(mode: Mode, truth: bool) -> TrackOutput {
    let (sp, sv) = scales(mode);
    let measurements = measurements(mode);
    let counts = MeasurementCounts::of(&measurements);
    let k = sp / 420.0;
    let estimated = orbit(-0.7 * k.sqrt());
    let reference = orbit(0.0);
    let diff = |a: &FirstOrbit, b: &FirstOrbit| FirstOrbit {
        hmin_km: a.hmin_km - b.hmin_km,
        hmax_km: a.hmax_km - b.hmax_km,
        period_min: a.period_min - b.period_min,
        period_osc_min: a.period_osc_min - b.period_osc_min,
        incl_deg: a.incl_deg - b.incl_deg,
    };
    TrackOutput {
        mode,
        deviations: deviations(mode, truth),
        impacts: vec![],
        trajectory: trajectory(mode),
        measurements,
        counts,
        cutoff: CutoffSummary {
            t_s: CUTOFF_S,
            position_error_m: truth.then_some(0.8 * sp),
            velocity_error_mps: truth.then_some(0.9 * sv),
            position_sigma_m: sp,
            velocity_sigma_mps: sv,
            position_bound_m: None,
            velocity_bound_mps: None,
            state: None,
        },
        orbit: Some(OrbitSummary {
            estimated,
            reference: truth.then_some(reference),
            error: truth.then(|| diff(&estimated, &reference)),
            sigma: FirstOrbit {
                hmin_km: 3.4 * k,
                hmax_km: 11.0 * k,
                period_min: 0.11 * k,
                period_osc_min: 0.11 * k,
                incl_deg: 0.011 * k,
            },
        }),
        consistency: Consistency {
            nees_mean: truth.then_some(6.3),
            nis_mean: Some(1.04),
            beyond_3sigma_share: truth.then_some(0.02),
            axis_z2_mean: truth.then_some([1.1, 0.9, 1.0, 1.05, 0.95, 1.0]),
            bound_skipped: None,
        },
        recoveries: vec![],
        channel_nis: vec![],
        smoothed: None,
        smoothing_skipped: None,
        recoveries_dropped: 0,
        swaps: Vec::new(),
        bank: None,
        timing: Timing {
            process_s: 0.004 * counts.received as f64 / 100.0,
            measurements_per_s: 25_000.0,
        },
    }
}

/// `out` smoothed after the flight, as `--smooth` gives it: at each report
/// the error and σ shrink towards the truth (a third of σ at mid-flight,
/// the filter's own at the end, where both have seen every datum).
pub fn with_smoothing(mut out: TrackOutput) -> TrackOutput {
    let end = out.deviations.last().map_or(1.0, |r| r.t_s.max(1.0));
    let deviations: Vec<DeviationRow> = out
        .deviations
        .iter()
        .map(|r| {
            let k = 1.0 - (2.0 / 3.0) * (std::f64::consts::PI * r.t_s / end).sin();
            let toward = |est: f64, truth: Option<f64>| truth.map_or(est, |t| t + k * (est - t));
            DeviationRow {
                dx_m: toward(r.dx_m, r.true_dx_m),
                dy_m: toward(r.dy_m, r.true_dy_m),
                dz_m: toward(r.dz_m, r.true_dz_m),
                sx_m: k * r.sx_m,
                sy_m: k * r.sy_m,
                sz_m: k * r.sz_m,
                dvx_mps: toward(r.dvx_mps, r.true_dvx_mps),
                dvy_mps: toward(r.dvy_mps, r.true_dvy_mps),
                dvz_mps: toward(r.dvz_mps, r.true_dvz_mps),
                svx_mps: k * r.svx_mps,
                svy_mps: k * r.svy_mps,
                svz_mps: k * r.svz_mps,
                ..*r
            }
        })
        .collect();
    out.smoothed = Some(Smoothing {
        filtered: ReportScores::of(&out.deviations),
        smoothed: ReportScores::of(&deviations),
        deviations,
    });
    out
}

/// `out` with an instantaneous impact point at each report: downrange of
/// Baikonur along the flight azimuth, the ellipse growing with time, and
/// in orbit (no impact) after cutoff.
pub fn with_impacts(mut out: TrackOutput) -> TrackOutput {
    let (sp, _) = scales(out.mode);
    out.impacts = out
        .deviations
        .iter()
        .map(|r| {
            let u = r.t_s / CUTOFF_S;
            let landed = u < 0.98;
            let some = |x: f64| landed.then_some(x);
            ImpactRow {
                t_s: r.t_s,
                lat_deg: some(45.92 + 6.0 * u.powi(2)),
                lon_deg: some(63.34 + 80.0 * u.powi(3)),
                flight_s: some(600.0 * u),
                sigma_major_m: some(sp * (1.0 + 40.0 * u * u)),
                sigma_minor_m: some(0.3 * sp * (1.0 + 10.0 * u)),
                major_azimuth_deg: some(62.0),
                true_lat_deg: r
                    .true_dx_m
                    .and_then(|_| some(45.92 + 6.0 * u.powi(2) + 1e-4)),
                true_lon_deg: r.true_dx_m.and_then(|_| some(63.34 + 80.0 * u.powi(3))),
                miss_m: r.true_dx_m.and_then(|_| some(11.1)),
            }
        })
        .collect();
    out
}

/// A report set of all three modes of the default-looking scenario.
pub fn report_set(truth: bool) -> ReportSet {
    ReportSet {
        scenario: "baikonur-51.6 (synthetic)".into(),
        seed: truth.then_some(1),
        outputs: Mode::ALL.iter().map(|m| output(*m, truth)).collect(),
        truth,
    }
}
