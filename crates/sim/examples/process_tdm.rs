//! Processes a radar CCSDS TDM against a nominal trajectory table, as a
//! user does with their own files, from the library's pieces: read the
//! nominal, the stations and the TDM, track radar only, and print the
//! deviation from the nominal every 60 s, every measurement's disposition
//! and the first orbit.
//!
//! With no arguments it first simulates one launch of the default
//! scenario and writes its nominal, stations and TDM into a temporary
//! directory (what `ascent simulate` writes); with arguments it processes
//! your files (`ascent process` does the same from the command line):
//!
//! ```text
//! cargo run --release -p ascent-sim --example process_tdm
//! cargo run --release -p ascent-sim --example process_tdm -- NOMINAL.csv STATIONS.csv RADAR.tdm...
//! ```

use ascent_core::nominal::Nominal;
use ascent_radar::station::read_stations_csv;
use ascent_radar::tdm::read_tdm;
use ascent_sim::export::write_simulation;
use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_track::{merge_by_time, track, Measurement, Mode, Payload, Setup, TrackConfig};
use std::collections::BTreeMap;
use std::path::PathBuf;

fn read(path: &PathBuf) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<PathBuf> = std::env::args().skip(1).map(PathBuf::from).collect();
    let (nominal_path, stations_path, tdm_paths) = if args.len() >= 3 {
        (args[0].clone(), args[1].clone(), args[2..].to_vec())
    } else {
        // Stand-in for one's own data: one simulated launch written as files.
        let dir = std::env::temp_dir().join(format!("ascent-process-tdm-{}", std::process::id()));
        let prepared = Prepared::new(&Scenario::default())?;
        let launch = prepared.simulate(7)?;
        write_simulation(&prepared, &launch, &dir)?;
        println!("simulated launch (seed 7) written to {}", dir.display());
        (
            dir.join("nominal.csv"),
            dir.join("stations.csv"),
            vec![dir.join("radar.tdm")],
        )
    };

    // The nominal (its `# epoch:` line gives lift-off and the time scale)
    // and the stations (geodetic WGS-84, with their noise).
    let nominal = Nominal::from_csv(
        &read(&nominal_path)?,
        &nominal_path.display().to_string(),
        None,
    )?;
    let stations = read_stations_csv(&read(&stations_path)?, &stations_path.display().to_string())?;

    // The TDMs: the file's metadata gives its conventions (two-way range,
    // angle type, time system, light-time reference). A TDM holds a
    // segment per station, each in time order; one source per station,
    // merged by time tag, makes one stream for the filter.
    let mut per_station: BTreeMap<String, Vec<Measurement>> = BTreeMap::new();
    for path in &tdm_paths {
        let name = path.display().to_string();
        let data = read_tdm(&read(path)?, &name)?.radar_measurements(&name);
        for s in &data.skipped {
            println!(
                "{name}:{}: {} skipped: {}",
                s.line,
                s.keyword,
                s.reason.code()
            );
        }
        for m in data.measurements {
            per_station
                .entry(m.station.clone())
                .or_default()
                .push(Measurement {
                    epoch: m.epoch,
                    origin: format!("{}:{}", m.origin.source_name, m.origin.line),
                    payload: Payload::Radar(m),
                    fault: None,
                });
        }
    }
    for (station, ms) in &per_station {
        println!("{station}: {} measurements", ms.len());
    }
    let measurements = merge_by_time(per_station.into_values().collect());

    // Radar only, with the default tuning (a scenario TOML's [filter]).
    let config = TrackConfig::default();
    let setup = Setup::new(&nominal, &stations, &config);
    let out = track(Mode::Radar, setup, &measurements)?;

    println!("\n  t, s   ΔX, km (σ)         ΔY, km (σ)         ΔZ, km (σ)       NSSK, estimate − nominal");
    for r in out
        .deviations
        .iter()
        .filter(|r| (r.t_s % 60.0).abs() < 1e-6)
    {
        println!(
            "{:6.0}  {:7.3} ({:5.3})    {:7.3} ({:5.3})    {:7.3} ({:5.3})",
            r.t_s,
            r.dx_m / 1e3,
            r.sx_m / 1e3,
            r.dy_m / 1e3,
            r.sy_m / 1e3,
            r.dz_m / 1e3,
            r.sz_m / 1e3
        );
    }
    // Every measurement ends with a disposition: used, or rejected and why.
    let mut reasons: BTreeMap<String, usize> = BTreeMap::new();
    for r in &out.measurements {
        let key = format!("{} {}", r.disposition.as_str(), r.reason);
        *reasons.entry(key).or_default() += 1;
    }
    println!("\n{} measurements received:", out.counts.received);
    for (what, n) in reasons {
        println!("  {n:6}  {what}");
    }
    println!(
        "at cutoff (t = {:.1} s): position σ {:.0} m, velocity σ {:.2} m/s",
        out.cutoff.t_s, out.cutoff.position_sigma_m, out.cutoff.velocity_sigma_mps
    );
    if let Some(o) = &out.orbit {
        let (e, s) = (&o.estimated, &o.sigma);
        println!(
            "first orbit: H_min {:.1} ± {:.1} km, H_max {:.1} ± {:.1} km, T {:.3} ± {:.3} min, I {:.4} ± {:.4}°",
            e.hmin_km, s.hmin_km, e.hmax_km, s.hmax_km, e.period_min, s.period_min, e.incl_deg, s.incl_deg
        );
    }
    Ok(())
}
