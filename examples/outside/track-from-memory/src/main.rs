//! The tracking pipeline fed from memory, no file read or written: a
//! nominal built from nodes, two stations, and radar measurements made
//! here from a "true" flight that pulls away from the nominal at a small
//! constant acceleration. Prints the deviation the pipeline reports
//! against the truth.
//!
//! `cargo run -p track-from-memory`

use ascent_track::ascent_core::frames::LaunchSite;
use ascent_track::ascent_core::geodetic::Geodetic;
use ascent_track::ascent_core::hermite::Node;
use ascent_track::ascent_core::nominal::Nominal;
use ascent_track::ascent_fusion::StateLayout;
use ascent_track::ascent_radar::measurement::{Origin, RadarMeasurement};
use ascent_track::ascent_radar::model::{ModelOptions, RadarModel};
use ascent_track::ascent_radar::station::Station;
use ascent_track::hifitime::{Duration, Epoch};
use ascent_track::nalgebra::{SVector, Vector3};
use ascent_track::{merge_by_time, track, Measurement, Mode, Setup, TrackConfig};
use std::sync::Arc;

/// The nominal's acceleration in the launch frame (x downrange, y up), m/s².
const NOMINAL_ACC_MPS2: [f64; 3] = [6.0, 12.0, 0.0];
/// The true flight's departure from it, m/s².
const DEVIATION_ACC_MPS2: [f64; 3] = [0.08, -0.05, 0.03];
const FLIGHT_S: u32 = 300;

/// A flight at constant acceleration from rest at the pad, in nodes 10 s apart.
fn flight(site: LaunchSite, acc: Vector3<f64>) -> Result<Nominal, Box<dyn std::error::Error>> {
    let nodes = (0..=FLIGHT_S / 10)
        .map(|k| {
            let t_s = f64::from(k * 10);
            Node {
                t_s,
                r_m: acc * (0.5 * t_s * t_s),
                v_mps: acc * t_s,
                a_mps2: Some(acc),
            }
        })
        .collect();
    Ok(Nominal::from_ssk_nodes(site, nodes)?)
}

/// Measurements of one station at 1 Hz, above 3° elevation, with the
/// station's own noise (a small xorshift + Box–Muller generator).
fn observe(station: &Station, truth: &Nominal, seed: u64) -> Vec<Measurement> {
    let model = RadarModel::new(station, ModelOptions::default());
    let source: Arc<str> = Arc::from(format!("memory:{}", station.name));
    let mut state = seed;
    let mut gauss = move || {
        let mut uniform = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (u1, u2) = (uniform().max(1e-300), uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    };
    let at_truth = SVector::<f64, 9>::zeros();
    let mut out = Vec::new();
    for k in 1..=FLIGHT_S {
        let t_s = f64::from(k);
        let Ok(p) = model.predict(truth, &StateLayout::PVA, t_s, &at_truth) else {
            continue;
        };
        if p.value.el_rad < 3f64.to_radians() {
            continue;
        }
        let epoch = truth.liftoff() + Duration::from_seconds(t_s);
        let origin = Origin {
            source_name: source.clone(),
            line: k as usize,
        };
        let m = RadarMeasurement::new(epoch, station.name.clone(), origin)
            .with_range_m(p.value.range_m + station.sigma_range_m * gauss())
            .with_az_rad(p.value.az_rad + station.sigma_az_rad * gauss())
            .with_el_rad(p.value.el_rad + station.sigma_el_rad * gauss());
        out.push(Measurement::radar(m));
    }
    out
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let site = LaunchSite {
        geodetic: Geodetic::from_degrees(45.92, 63.34, 90.0),
        azimuth_rad: 62f64.to_radians(),
        liftoff: Epoch::from_gregorian_utc(2026, 3, 1, 6, 0, 0, 0),
    };
    let nominal_acc = Vector3::from(NOMINAL_ACC_MPS2);
    let nominal = flight(site, nominal_acc)?;
    let truth = flight(site, nominal_acc + Vector3::from(DEVIATION_ACC_MPS2))?;
    let stations = vec![
        Station::new("Pad", 45.96, 63.31, 100.0),
        Station::new("Downrange", 46.60, 66.00, 150.0),
    ];
    let per_station = (stations.iter().zip(1u64..))
        .map(|(s, seed)| observe(s, &truth, 0x5eed ^ seed))
        .collect();
    let measurements = merge_by_time(per_station);

    let config = TrackConfig::default();
    let setup = Setup::new(&nominal, &stations, &config).with_truth(&truth);
    let out = track(Mode::Radar, setup, &measurements)?;
    let c = out.counts;
    println!(
        "{} measurements: {} used, {} rejected at stage 1, {} by the gate",
        c.received, c.used, c.rejected_stage1, c.rejected_stage2
    );
    println!("  t_s   deviation x, y, z (m)     ± 1σ (m)");
    for d in out.deviations.iter().filter(|d| d.t_s % 60.0 == 0.0) {
        println!(
            "{:5.0}   {:7.1} {:7.1} {:7.1}   {:5.1} {:5.1} {:5.1}",
            d.t_s, d.dx_m, d.dy_m, d.dz_m, d.sx_m, d.sy_m, d.sz_m
        );
    }
    let error_m = out
        .cutoff
        .position_error_m
        .ok_or("no truth in the output")?;
    println!(
        "at {:.0} s: position error {error_m:.1} m against σ {:.1} m; mean NEES {:.2}",
        out.cutoff.t_s,
        out.cutoff.position_sigma_m,
        out.consistency.nees_mean.unwrap_or(f64::NAN)
    );
    assert!(c.used > 0 && error_m < 5.0 * out.cutoff.position_sigma_m);
    Ok(())
}
