//! Recorded measurements from files, as the pipeline's [`Measurement`]s:
//! radar (CSV or CCSDS TDM), RINEX 3 observations (C1C, D1C) and receiver
//! solutions (CSV). Lines a reader cannot use are returned as notes with
//! their place and reason, never dropped silently.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::input::{GnssMeasurement, Measurement, Payload};
use ascent_gnss::model::wavelength_m;
use ascent_gnss::obs::ObsEpoch;
use ascent_gnss::{SatelliteSource, System};
use ascent_radar::measurement::RadarMeasurement;
use hifitime::Epoch;
use thiserror::Error;

/// A file that could not be read, with where: the reader's own typed error,
/// or the file and line and what is wrong there.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum FileError {
    /// A radar file (CCSDS TDM or CSV) its reader refused.
    #[error(transparent)]
    Radar(#[from] ascent_radar::measurement::ReadError),
    /// A RINEX file its reader refused.
    #[error(transparent)]
    Gnss(#[from] ascent_gnss::GnssError),
    /// A file in the nominal's format (a truth) its reader refused.
    #[error(transparent)]
    Nominal(#[from] ascent_core::nominal::NominalReadError),
    /// One line of a file.
    #[error("{file}:{line}: {problem}")]
    Line {
        /// The file, as named to the reader.
        file: String,
        /// The line, from 1.
        line: usize,
        /// What is wrong there.
        problem: String,
    },
    /// A file read line by line whose text could not be read: bytes that
    /// are not UTF-8, a line over the limit, a broken gzip stream.
    #[error("{file}:{}", text_detail(source))]
    Text {
        /// The file, as named to the reader.
        file: String,
        /// What the line reader found.
        source: ascent_io::text::TextError,
    },
    /// The file as a whole.
    #[error("{file}: {problem}")]
    File {
        /// The file, as named to the reader.
        file: String,
        /// What is wrong with it.
        problem: String,
    },
}

/// A text error after `file:`, in the words of the whole-file readers
/// (`3: not UTF-8 text (byte 0xf4)`).
fn text_detail(e: &ascent_io::text::TextError) -> String {
    use ascent_io::text::TextError;
    match e {
        TextError::NotUtf8 { line, byte } => format!("{line}: not UTF-8 text (byte {byte:#04x})"),
        TextError::LineTooLong { line, max } => format!("{line}: longer than {max} bytes"),
        other => format!(" {other}"),
    }
}

impl FileError {
    /// An error at `line` of `file`.
    pub fn line(file: &str, line: usize, problem: impl Into<String>) -> Self {
        Self::Line {
            file: file.to_string(),
            line,
            problem: problem.into(),
        }
    }

    /// An error of `file` as a whole.
    pub fn file(file: &str, problem: impl Into<String>) -> Self {
        Self::File {
            file: file.to_string(),
            problem: problem.into(),
        }
    }
}

/// Measurements read from a file, and what was left out of it and why.
#[derive(Debug, Default)]
pub struct Loaded {
    /// The measurements, in file order.
    pub measurements: Vec<Measurement>,
    /// `file:line: reason` of each data line not turned into a measurement.
    pub notes: Vec<String>,
}

/// Reads a radar file: CCSDS TDM (KVN or XML) or the contract's CSV.
pub fn load_radar(text: &str, source: &str, epoch: Option<Epoch>) -> Result<Loaded, FileError> {
    let first = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .unwrap_or("");
    let is_tdm = first.starts_with("CCSDS_TDM_VERS") || first.starts_with('<');
    if is_tdm {
        let tdm = ascent_radar::tdm::read_tdm(text, source)?;
        let data = tdm.radar_measurements(source);
        let notes = data.skipped.iter().map(|s| skip_note(source, s)).collect();
        return Ok(Loaded {
            measurements: by_station_in_time(data.measurements),
            notes,
        });
    }
    let csv = ascent_radar::csv::read_radar_csv(text, source, epoch)?;
    Ok(Loaded {
        measurements: by_station_in_time(csv.measurements),
        notes: Vec::new(),
    })
}

/// The note a TDM data line not used gives.
pub(crate) fn skip_note(source: &str, s: &ascent_radar::tdm::Skipped) -> String {
    format!(
        "{source}:{}: {} skipped: {}",
        s.line,
        s.keyword,
        s.reason.code()
    )
}

/// One file may hold several stations one after another (a TDM writes a
/// segment per station): each station's measurements, in the file's own
/// order, merged into one stream by time, so that a station's later
/// segment is not refused as going back in time while a station whose own
/// tags go backwards still is.
fn by_station_in_time(measurements: Vec<RadarMeasurement>) -> Vec<Measurement> {
    let mut stations: Vec<(String, Vec<Measurement>)> = Vec::new();
    for m in measurements {
        match stations.iter_mut().find(|(name, _)| *name == m.station) {
            Some((_, list)) => list.push(Measurement::radar(m)),
            None => stations.push((m.station.clone(), vec![Measurement::radar(m)])),
        }
    }
    crate::run::merge_by_time(stations.into_iter().map(|(_, list)| list).collect())
}

/// Reads a RINEX 3 observation file: C1C as pseudoranges and −λ·D1C as
/// pseudorange-rates, for the receiver's `systems` (the others' records
/// are counted in a note). `source` gives the GLONASS frequency channels
/// when the file's header lacks them.
pub fn load_obs(
    text: &str,
    name: &str,
    satellites: Option<&dyn SatelliteSource>,
    systems: &[System],
) -> Result<Loaded, FileError> {
    let obs = ascent_gnss::obs::parse_obs(name, text)?;
    let convert = ObsEpochs {
        name,
        header: &obs.header,
        satellites,
        systems,
    };
    let mut out = Loaded::default();
    let mut notes = Vec::new();
    let mut untracked = 0;
    for (k, e) in obs.epochs.iter().enumerate() {
        untracked += convert.epoch(k, e, &mut out.measurements, &mut notes);
    }
    out.notes.extend(convert.untracked_note(untracked));
    out.notes.extend(notes);
    Ok(out)
}

/// How the observation epochs of one file become measurements.
pub(crate) struct ObsEpochs<'a> {
    /// The file's name, for origins and notes.
    pub(crate) name: &'a str,
    /// Its header (GLONASS frequency channels).
    pub(crate) header: &'a ascent_gnss::obs::ObsHeader,
    /// The orbits, for channels the header lacks.
    pub(crate) satellites: Option<&'a dyn SatelliteSource>,
    /// The systems the receiver tracks.
    pub(crate) systems: &'a [System],
}

impl ObsEpochs<'_> {
    /// Appends the measurements of epoch `k` (0-based) to `out` and a note
    /// for each Doppler without a frequency; returns how many satellite
    /// records of untracked systems it holds.
    pub(crate) fn epoch(
        &self,
        k: usize,
        e: &ObsEpoch,
        out: &mut Vec<Measurement>,
        notes: &mut Vec<String>,
    ) -> usize {
        let origin = format!("{}:epoch {}", self.name, k + 1);
        let mut untracked = 0;
        for s in &e.sats {
            if !self.systems.contains(&s.sat.system) {
                untracked += 1;
                continue;
            }
            if s.c1c_m.is_none() && s.d1c_hz.is_none() {
                notes.push(format!("{origin}: {} has no C1C or D1C value", s.sat));
                continue;
            }
            let measurement = |gnss| Measurement {
                epoch: e.epoch,
                payload: Payload::Gnss(gnss),
                origin: origin.clone(),
                fault: None,
            };
            if let Some(pr_m) = s.c1c_m {
                out.push(measurement(GnssMeasurement::Pseudorange {
                    sat: s.sat,
                    pr_m,
                }));
            }
            let Some(d_hz) = s.d1c_hz else { continue };
            let channel = (self.header.glonass_channels.get(&s.sat).copied())
                .or_else(|| self.satellites.and_then(|src| src.glonass_channel(s.sat)));
            match wavelength_m(s.sat, channel) {
                Some(lambda_m) => out.push(measurement(GnssMeasurement::PseudorangeRate {
                    sat: s.sat,
                    prr_mps: -lambda_m * d_hz,
                })),
                None => notes.push(format!(
                    "{origin}: {} D1C skipped: no GLONASS frequency channel",
                    s.sat
                )),
            }
        }
        untracked
    }

    /// The note on `count` records of systems the receiver does not track.
    pub(crate) fn untracked_note(&self, count: usize) -> Option<String> {
        let letters: String = self.systems.iter().map(|s| s.letter()).collect();
        (count > 0).then(|| {
            format!(
                "{}: {count} satellite records of systems the receiver does not track not used (it tracks {letters}; the scenario's gnss.systems lists them)",
                self.name
            )
        })
    }
}

pub use crate::pvt_csv::load_pvt;
