//! `ascent simulate`: a simulated launch written as the files Ascent reads,
//! so that `ascent process` (or another tool) can take them up.

use crate::launch::{Launch, Prepared};
use ascent_gnss::model::wavelength_m;
use ascent_gnss::obs_writer::{write_obs, ObsRecord};
use ascent_gnss::{SatId, SatelliteSource};
use ascent_radar::csv::write_radar_csv;
use ascent_radar::measurement::RadarMeasurement;
use ascent_radar::station::write_stations_csv;
use ascent_radar::tdm::{radar_tdm, write_tdm_kvn, TdmWriteOptions, TimeSystem};
use ascent_track::export::{pvt_csv, stream_ndjson};
use ascent_track::{GnssMeasurement, Measurement, Payload};
use hifitime::Epoch;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The files `simulate` writes, in this order.
pub const FILES: [&str; 10] = [
    "scenario.toml",
    "nominal.csv",
    "truth.csv",
    "stations.csv",
    "radar.csv",
    "radar.tdm",
    "gnss_obs.rnx",
    "pvt.csv",
    "stream.ndjson",
    "reference.opm",
];

/// Why the simulation's files could not be written.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ExportError {
    /// A directory or file could not be created or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The directory or file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The scenario could not be written as TOML.
    #[error("scenario.toml: {0}")]
    Scenario(#[from] toml::ser::Error),
    /// The truth does not reach the nominal's end, where the reference
    /// state is taken.
    #[error("reference.opm: {0}")]
    Reference(#[from] ascent_core::nominal::OutsideNominal),
}

/// The contingency table `simulate` writes beside [`FILES`] when the
/// scenario has a `[contingency]`.
pub const CONTINGENCY_FILE: &str = "nominal_contingency.csv";

/// Writes a simulated launch into `dir`; returns the paths written.
pub fn write_simulation(
    prepared: &Prepared,
    launch: &Launch,
    dir: &Path,
) -> Result<Vec<PathBuf>, ExportError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| ExportError::Io { path, source }
    };
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let liftoff = prepared.nominal.liftoff();
    let radar: Vec<RadarMeasurement> = launch
        .measurements
        .iter()
        .filter_map(|m| match &m.payload {
            Payload::Radar(r) => Some(r.clone()),
            _ => None,
        })
        .collect();
    let scenario = prepared.scenario.to_toml()?;
    let options = TdmWriteOptions {
        originator: "ASCENT".into(),
        vehicle: "LAUNCHER".into(),
        time_system: TimeSystem::Utc,
        // A fixed creation date keeps the files reproducible per seed.
        creation_date: liftoff,
    };
    let tdm = write_tdm_kvn(&radar_tdm(&radar, &options));
    let contents = [
        scenario,
        prepared.nominal.to_csv(),
        launch.truth.to_csv(),
        write_stations_csv(&prepared.scenario.stations),
        write_radar_csv(&radar, liftoff),
        tdm,
        observations(&launch.measurements, prepared.gnss.broadcast.as_ref()),
        pvt_csv(&launch.measurements, liftoff),
        stream_ndjson(&launch.measurements, liftoff),
        reference_opm(prepared, launch)?,
    ];
    let mut written = Vec::new();
    for (name, text) in FILES.iter().zip(contents) {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(io(&path))?;
        written.push(path);
    }
    if let Some(table) = &prepared.contingency_nominal {
        let path = dir.join(CONTINGENCY_FILE);
        std::fs::write(&path, table.to_csv()).map_err(io(&path))?;
        written.push(path);
    }
    Ok(written)
}

/// Pseudoranges and rates as RINEX observations (rate → Doppler −ṗ/λ).
fn observations(measurements: &[Measurement], source: &dyn SatelliteSource) -> String {
    let mut epochs: BTreeMap<Epoch, BTreeMap<SatId, ObsRecord>> = BTreeMap::new();
    let mut channels = BTreeMap::new();
    for m in measurements {
        let (sat, pr, prr) = match &m.payload {
            Payload::Gnss(GnssMeasurement::Pseudorange { sat, pr_m }) => (*sat, Some(*pr_m), None),
            Payload::Gnss(GnssMeasurement::PseudorangeRate { sat, prr_mps }) => {
                (*sat, None, Some(*prr_mps))
            }
            _ => continue,
        };
        let channel = source.glonass_channel(sat);
        if let Some(k) = channel {
            channels.insert(sat, k);
        }
        let record = epochs
            .entry(m.epoch)
            .or_default()
            .entry(sat)
            .or_insert(ObsRecord {
                sat,
                c1c_m: None,
                d1c_hz: None,
            });
        if pr.is_some() {
            record.c1c_m = pr;
        }
        if let (Some(rate), Some(lambda)) = (prr, wavelength_m(sat, channel)) {
            record.d1c_hz = Some(-rate / lambda);
        }
    }
    let epochs: Vec<(Epoch, Vec<ObsRecord>)> = epochs
        .into_iter()
        .map(|(t, r)| (t, r.into_values().collect()))
        .collect();
    write_obs("ASCENT-SIM", &epochs, &channels)
}

/// The true state at the end of the table the flight follows (the orbit
/// epoch) as an OPM: the reference a later orbit determination would give.
fn reference_opm(prepared: &Prepared, launch: &Launch) -> Result<String, ExportError> {
    let end_s = prepared.flown_nominal().span_s().1;
    let truth = launch.truth.state_at_s(end_s)?;
    let epoch = prepared.nominal.liftoff() + hifitime::Duration::from_seconds(end_s);
    Ok(ascent_orbit::opm::write_opm(
        "LAUNCHER",
        epoch,
        &truth.r_ecef_m,
        &truth.v_ecef_mps,
    ))
}
