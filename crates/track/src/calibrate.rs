//! `ascent calibrate`: radar station biases over recorded flights, each a
//! folder as `ascent simulate` writes it (or as a user assembles one):
//! `nominal.csv`, `stations.csv`, `radar.csv` (or `radar.tdm`) and a
//! reference trajectory — the truth of a simulated flight, or a real
//! flight's GNSS-aided estimate (`trajectory_loose.csv` of `process`,
//! metres where radar has tens). The method is
//! [`ascent_radar::calibration`]; this module reads the folders.

use crate::files::load_radar;
use crate::process::{read, ProcessError};
use crate::truth_csv::read_truth;
use crate::Payload;
use ascent_core::nominal::Nominal;
use ascent_radar::calibration::{
    self, rows_for_flight, BiasRow, Calibration, CalibrationOptions, SkippedMeasurement,
};
use ascent_radar::measurement::RadarMeasurement;
use ascent_radar::station::{read_stations_csv, Station};
use std::path::{Path, PathBuf};

/// Stations of two flights closer than this are the same antenna, m.
const SAME_STATION_M: f64 = 1.0;

/// The files of one flight.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightFiles {
    /// Nominal trajectory (for the launch site and epoch).
    pub nominal: PathBuf,
    /// Stations, with any biases already known.
    pub stations: PathBuf,
    /// Radar measurements (CSV or TDM).
    pub radar: PathBuf,
    /// Reference trajectory (contract nominal CSV or `t_s,x_m,…` ECEF).
    pub reference: PathBuf,
}

impl FlightFiles {
    /// The files of a run folder: `radar.csv` (else `radar.tdm`) and the
    /// reference named `reference` (e.g. `truth.csv`).
    pub fn in_folder(dir: &Path, reference: &str) -> Self {
        let csv = dir.join("radar.csv");
        let radar = if csv.exists() {
            csv
        } else {
            dir.join("radar.tdm")
        };
        Self {
            nominal: dir.join("nominal.csv"),
            stations: dir.join("stations.csv"),
            radar,
            reference: dir.join(reference),
        }
    }
}

/// What a calibration over files gives.
#[derive(Debug, Clone)]
pub struct FilesCalibration {
    /// The stations of every flight, by name (first definition).
    pub stations: Vec<Station>,
    /// The estimate.
    pub calibration: Calibration,
    /// The stations with the estimated biases added: the file to process with.
    pub calibrated: Vec<Station>,
    /// Measurements (and lines) that gave no row, per flight, with why.
    pub skipped: Vec<Vec<SkippedMeasurement>>,
    /// Rows per flight.
    pub rows_per_flight: Vec<usize>,
}

/// Reads every flight and calibrates their stations together.
pub fn calibrate_files(
    flights: &[FlightFiles],
    options: &CalibrationOptions,
) -> Result<FilesCalibration, ProcessError> {
    let mut stations: Vec<Station> = Vec::new();
    let mut rows: Vec<BiasRow> = Vec::new();
    let mut skipped = Vec::new();
    let mut rows_per_flight = Vec::new();
    for (flight, files) in flights.iter().enumerate() {
        let Flight {
            stations: own,
            reference,
            radar,
            notes,
        } = read_flight(files)?;
        let (mut r, mut s) = rows_for_flight(&own, Default::default(), &reference, &radar, flight);
        let index = merge_stations(&mut stations, own, &files.stations)?;
        for row in &mut r {
            row.station = index.get(row.station).copied().unwrap_or(row.station);
        }
        rows_per_flight.push(r.len());
        rows.extend(r);
        // Lines the reader could not use, with its reason.
        s.extend(notes.into_iter().map(|n| SkippedMeasurement {
            origin: n,
            reason: "not a measurement".into(),
        }));
        skipped.push(s);
    }
    let names: Vec<String> = stations.iter().map(|s| s.name.clone()).collect();
    let calibration = calibration::calibrate(&rows, &names, options)?;
    let calibrated = calibration::apply(&stations, &calibration);
    Ok(FilesCalibration {
        stations,
        calibration,
        calibrated,
        skipped,
        rows_per_flight,
    })
}

/// One flight as read: its stations, reference, radar measurements and
/// the lines its radar file could not use.
struct Flight {
    stations: Vec<Station>,
    reference: Nominal,
    radar: Vec<RadarMeasurement>,
    notes: Vec<String>,
}

fn read_flight(files: &FlightFiles) -> Result<Flight, ProcessError> {
    let nominal = Nominal::from_csv(&read(&files.nominal)?, &name(&files.nominal), None)?;
    let stations = read_stations_csv(&read(&files.stations)?, &name(&files.stations))?;
    let reference = read_truth(&read(&files.reference)?, &name(&files.reference), &nominal)?;
    let loaded = load_radar(&read(&files.radar)?, &name(&files.radar), None)?;
    let notes = loaded.notes;
    let radar = loaded
        .measurements
        .into_iter()
        .filter_map(|m| match m.payload {
            Payload::Radar(r) => Some(r),
            _ => None,
        })
        .collect();
    Ok(Flight {
        stations,
        reference,
        radar,
        notes,
    })
}

/// Adds a flight's stations to the list and returns where each went; one
/// name must be one antenna with one set of known biases.
fn merge_stations(
    all: &mut Vec<Station>,
    own: Vec<Station>,
    source: &Path,
) -> Result<Vec<usize>, ProcessError> {
    let mut index = Vec::with_capacity(own.len());
    for s in own {
        let Some(i) = all.iter().position(|a| a.name == s.name) else {
            index.push(all.len());
            all.push(s);
            continue;
        };
        let a = &all[i];
        let apart_m = (a.ecef_m() - s.ecef_m()).norm();
        let known = |x: &Station| [x.range_bias_m, x.az_bias_rad, x.el_bias_rad, x.time_bias_s];
        if apart_m > SAME_STATION_M || known(a) != known(&s) {
            return Err(ProcessError::StationMismatch {
                path: source.to_path_buf(),
                name: s.name,
                apart_m,
            });
        }
        index.push(i);
    }
    Ok(index)
}

fn name(p: &Path) -> String {
    p.display().to_string()
}
