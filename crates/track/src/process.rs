//! `ascent process`: recorded measurements from files through the pipeline.

use crate::config::{Mode, TrackConfig};
use crate::feed::{obs_source, pvt_source, radar_sources, Feed};
use crate::files::{load_obs, load_radar, FileError};
use crate::output::TrackOutput;
use crate::run::{track_bank_modes, track_modes};
use crate::setup::{GnssSetup, ReceiverModel, Setup};
use crate::swap::NominalSwap;
use ascent_core::nominal::Nominal;
use ascent_gnss::{Broadcast, SatId, SatelliteSource, SatelliteTable, Sp3Source, System};
use ascent_radar::station::{read_stations_csv, Station};
use hifitime::Epoch;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use thiserror::Error;

/// The files of one flight.
#[derive(Debug, Clone, Default)]
pub struct FileInputs {
    /// Nominal trajectory CSV.
    pub nominal: PathBuf,
    /// Stations CSV.
    pub stations: PathBuf,
    /// Radar files (CSV or CCSDS TDM).
    pub radar: Vec<PathBuf>,
    /// RINEX 3 navigation (broadcast orbits for pseudoranges).
    pub nav: Option<PathBuf>,
    /// RINEX observations (C1C, D1C).
    pub gnss_obs: Option<PathBuf>,
    /// Precise orbits and clocks (SP3-c/d) to use instead of the broadcast
    /// ones in tight mode; `nav` still gives the GLONASS channels, the GPS
    /// group delays and the Klobuchar coefficients.
    pub sp3: Option<PathBuf>,
    /// Receiver solutions CSV.
    pub pvt: Option<PathBuf>,
    /// Overrides the files' epochs.
    pub epoch: Option<Epoch>,
    /// A reference state (CCSDS OPM) whose first orbit the estimate is compared with.
    pub reference: Option<PathBuf>,
    /// The true trajectory ([`crate::truth_csv`]): errors, error/σ and NEES
    /// in every report.
    pub truth: Option<PathBuf>,
    /// Contingency tables (nominal CSVs) taking over at their times, s from
    /// lift-off ([`crate::swap`]).
    pub swaps: Vec<(f64, PathBuf)>,
    /// Contingency tables (nominal CSVs) tracked beside `nominal` as a
    /// bank, the data choosing among them ([`crate::bank`]).
    pub bank: Vec<PathBuf>,
}

impl FileInputs {
    /// Every input file named.
    pub fn paths(&self) -> Vec<&Path> {
        let one = [
            &self.nav,
            &self.gnss_obs,
            &self.sp3,
            &self.pvt,
            &self.reference,
            &self.truth,
        ];
        [self.nominal.as_path(), self.stations.as_path()]
            .into_iter()
            .chain(self.radar.iter().map(PathBuf::as_path))
            .chain(one.into_iter().flatten().map(PathBuf::as_path))
            .chain(self.swaps.iter().map(|(_, p)| p.as_path()))
            .chain(self.bank.iter().map(PathBuf::as_path))
            .collect()
    }
}

/// A file that could not be used, or a mode that lacks its inputs: each
/// reader's typed error, with the file (and line) it names.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ProcessError {
    /// A contract file with bytes that are not UTF-8.
    #[error("{}:{line}: not UTF-8 text (byte {byte:#04x})", path.display())]
    NotUtf8 {
        /// The file.
        path: PathBuf,
        /// The line of the first such byte.
        line: usize,
        /// That byte.
        byte: u8,
    },
    /// A file that could not be opened or read.
    #[error("{}: {source}", path.display())]
    Unreadable {
        /// The file.
        path: PathBuf,
        /// Why.
        source: ascent_io::text::TextError,
    },
    /// A measurement or truth file its reader refused.
    #[error(transparent)]
    File(#[from] FileError),
    /// The nominal table.
    #[error(transparent)]
    Nominal(#[from] ascent_core::nominal::NominalReadError),
    /// The stations file.
    #[error(transparent)]
    Stations(#[from] ascent_radar::station::StationError),
    /// A RINEX or SP3 file.
    #[error(transparent)]
    Gnss(#[from] ascent_gnss::GnssError),
    /// The reference state (CCSDS OPM).
    #[error(transparent)]
    Opm(#[from] ascent_orbit::opm::OpmError),
    /// A reference state with no orbit (e.g. below the surface).
    #[error("{file}: {source}")]
    ReferenceOrbit {
        /// The OPM file.
        file: String,
        /// Why it has no orbit.
        source: ascent_orbit::OrbitError,
    },
    /// A reference state from before lift-off or days after it: another
    /// object's, or another flight's.
    #[error(
        "{file}: its epoch is {after_liftoff_s:.0} s from lift-off; a reference state \
         must come from the flight's first two days"
    )]
    ReferenceEpoch {
        /// The OPM file.
        file: String,
        /// Its epoch less the nominal's lift-off, s.
        after_liftoff_s: f64,
    },
    /// Precise orbits without the broadcast file their extras come from.
    #[error("--sp3 needs --nav too (GLONASS channels, GPS group delays, Klobuchar)")]
    Sp3WithoutNav,
    /// A bank of tables and manual swaps together: the bank chooses the
    /// table itself.
    #[error("--swap and a bank of nominals (--nominal given more than once) exclude each other")]
    SwapWithBank,
    /// Tight mode asked for without receiver observations and navigation data.
    #[error("mode tight needs --nav and --gnss-obs")]
    TightWithoutGnss,
    /// Loose mode asked for without the receiver's fixes (it had run as
    /// radar alone under loose's name).
    #[error("mode loose needs --pvt (the receiver's own fixes)")]
    LooseWithoutPvt,
    /// The tracking run itself.
    #[error(transparent)]
    Track(#[from] crate::TrackError),
    /// The calibration of station biases over several flights.
    #[error("calibration: {0}")]
    Calibration(#[from] ascent_radar::calibration::CalibrationError),
    /// Two flights name one station with different places or known biases.
    #[error("{}: station {name:?} differs from the one of that name in an earlier flight ({apart_m:.1} m apart, or other known biases)", path.display())]
    StationMismatch {
        /// The later flight's stations file.
        path: PathBuf,
        /// The station.
        name: String,
        /// How far apart the two are, m.
        apart_m: f64,
    },
}

/// The outputs per mode and the notes on lines not used.
#[derive(Debug)]
pub struct Processed {
    /// One output per mode.
    pub outputs: Vec<TrackOutput>,
    /// `file:line: reason` for every input line not turned into a measurement.
    pub notes: Vec<String>,
}

/// A contract file (CSV, CCSDS) as UTF-8 text: station names may be in
/// any script; bytes that are not UTF-8 are an error at their line.
pub(crate) fn read(path: &Path) -> Result<String, ProcessError> {
    ascent_io::text::read_utf8(path).map_err(|e| match e {
        ascent_io::text::TextError::NotUtf8 { line, byte } => ProcessError::NotUtf8 {
            path: path.to_path_buf(),
            line,
            byte,
        },
        source => ProcessError::Unreadable {
            path: path.to_path_buf(),
            source,
        },
    })
}

/// `sats` of `source` tabulated over the flight `(start, end)`
/// ([`SatelliteTable::over_flight`], within a micrometre of the source):
/// tight mode asks for each satellite's state several times per
/// measurement, and each GLONASS broadcast state is an integration of its
/// own (14 % of `process --mode tight` before).
fn over_flight<S: SatelliteSource + 'static>(
    source: S,
    sats: Vec<SatId>,
    (start, end): (Epoch, Epoch),
) -> Arc<dyn SatelliteSource> {
    Arc::new(SatelliteTable::over_flight(
        Arc::new(source),
        sats,
        start,
        end,
    ))
}

/// The first and last instants of the nominal and the `others` (the tables
/// it swaps to, or the bank's): where tracking can ask for satellites.
fn flight_span<'a>(nominal: &Nominal, others: impl Iterator<Item = &'a Nominal>) -> (Epoch, Epoch) {
    others.fold(nominal.span_epochs(), |(start, end), n| {
        let (first, last) = n.span_epochs();
        (start.min(first), end.max(last))
    })
}

/// The SP3 file's orbits and clocks, with what only the broadcast file has.
fn precise_orbits(path: &Path, broadcast: &Broadcast) -> Result<Sp3Source, ProcessError> {
    let sp3 = ascent_gnss::sp3::parse_sp3(&path.display().to_string(), &read_rinex(path)?)?;
    Ok(Sp3Source::new(&sp3).with_broadcast_extras(broadcast))
}

/// A RINEX file as ASCII text (its standard's character set).
fn read_rinex(path: &Path) -> Result<String, ProcessError> {
    Ok(ascent_gnss::text::read_path(path)?)
}

/// Longest time from lift-off to a reference state, s: the paper's reference
/// comes from tracking the first two revolutions (3 h); two days leave
/// room for a later determination, not for another object's state
/// (a 1998 geostationary satellite's had been taken for a 2020 launch).
const REFERENCE_WITHIN_S: f64 = 2.0 * 86_400.0;

/// Refuses a reference state from before lift-off or long after it.
fn check_reference_epoch(epoch: Epoch, nominal: &Nominal, file: &str) -> Result<(), ProcessError> {
    let after_s = (epoch - nominal.liftoff()).to_seconds();
    if (0.0..=REFERENCE_WITHIN_S).contains(&after_s) {
        return Ok(());
    }
    Err(ProcessError::ReferenceEpoch {
        file: file.to_string(),
        after_liftoff_s: after_s,
    })
}

/// The modes the inputs allow: radar always, loose with receiver solutions,
/// tight with observations and navigation data.
pub fn available_modes(inputs: &FileInputs) -> Vec<Mode> {
    let mut modes = vec![Mode::Radar];
    if inputs.pvt.is_some() {
        modes.push(Mode::Loose);
    }
    if inputs.gnss_obs.is_some() && inputs.nav.is_some() {
        modes.push(Mode::Tight);
    }
    modes
}

/// How to process, beyond the files and the tuning.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ProcessOptions {
    /// Smooth each mode's whole run (RTS) after filtering it
    /// ([`TrackOutput::smoothed`]).
    pub smooth: bool,
    /// The receiver tracks Galileo too (GPS and GLONASS always): its
    /// observations are used in tight mode, with a GPS–Galileo time offset.
    pub galileo: bool,
}

impl ProcessOptions {
    /// The systems the receiver tracks.
    pub fn systems(&self) -> Vec<System> {
        let mut systems = vec![System::Gps, System::Glonass];
        if self.galileo {
            systems.push(System::Galileo);
        }
        systems
    }
}

/// Reads every input and tracks it in each mode.
pub fn process_files(
    inputs: &FileInputs,
    modes: &[Mode],
    config: &TrackConfig,
    receiver: &ReceiverModel,
) -> Result<Processed, ProcessError> {
    process_files_with(inputs, modes, config, receiver, ProcessOptions::default())
}

/// As [`process_files`], with `options`.
pub fn process_files_with(
    inputs: &FileInputs,
    modes: &[Mode],
    config: &TrackConfig,
    receiver: &ReceiverModel,
    options: ProcessOptions,
) -> Result<Processed, ProcessError> {
    process_files_to::<NoSink>(inputs, modes, config, receiver, options, None)
}

/// No sink: the rows stay in the outputs.
enum NoSink {}

impl crate::RowSink for NoSink {
    fn measurement(&mut self, _: &crate::records::MeasurementRecord) -> std::io::Result<()> {
        match *self {}
    }

    fn trajectory(&mut self, _: &crate::records::TrajectoryRow) -> std::io::Result<()> {
        match *self {}
    }
}

/// As [`process_files_with`], each mode's rows (measurement records and
/// trajectory) sent to its sink in `sinks` (one per mode, in order) instead
/// of kept in its output. The inputs are then read as they are tracked
/// where they can be (radar CSV in time order, [`crate::feed`]), all modes
/// in one pass, and memory does not grow with their length. A bank of
/// tables is tracked in the same one pass; each table's rows go to a fork
/// of the sink where it forks ([`crate::RowSink::fork`]), else they are
/// held until the bank has chosen.
pub fn process_files_to<S: crate::RowSink + Send>(
    inputs: &FileInputs,
    modes: &[Mode],
    config: &TrackConfig,
    receiver: &ReceiverModel,
    options: ProcessOptions,
    sinks: Option<&mut [S]>,
) -> Result<Processed, ProcessError> {
    let name = |p: &Path| p.display().to_string();
    let nominal = Nominal::from_csv(
        &read(&inputs.nominal)?,
        &name(&inputs.nominal),
        inputs.epoch,
    )?;
    let stations: Vec<Station> =
        read_stations_csv(&read(&inputs.stations)?, &name(&inputs.stations))?;
    let tables = inputs
        .swaps
        .iter()
        .map(|(t_s, path)| {
            let table = Nominal::from_csv(&read(path)?, &name(path), inputs.epoch)?;
            Ok((*t_s, name(path), table))
        })
        .collect::<Result<Vec<_>, ProcessError>>()?;
    if !(inputs.swaps.is_empty() || inputs.bank.is_empty()) {
        return Err(ProcessError::SwapWithBank);
    }
    let bank_tables = inputs
        .bank
        .iter()
        .map(|path| {
            Ok((
                name(path),
                Nominal::from_csv(&read(path)?, &name(path), inputs.epoch)?,
            ))
        })
        .collect::<Result<Vec<_>, ProcessError>>()?;
    let swaps: Vec<NominalSwap<'_>> = tables
        .iter()
        .map(|(t_s, name, nominal)| NominalSwap {
            t_s: *t_s,
            nominal,
            name,
        })
        .collect();
    let mut notes = Vec::new();
    let load = |path: &Path| Ok(load_radar(&read(path)?, &name(path), inputs.epoch)?);
    let mut sources = radar_sources(&inputs.radar, inputs.epoch, load, &mut notes)?;
    let gnss = match &inputs.nav {
        Some(path) => {
            let nav = ascent_gnss::nav::parse_nav(&name(path), &read_rinex(path)?)?;
            let b = Broadcast::new(&nav);
            let klobuchar = b.klobuchar();
            let systems = options.systems();
            let sats: Vec<SatId> = b.sats().filter(|s| systems.contains(&s.system)).collect();
            let others =
                (tables.iter().map(|(_, _, t)| t)).chain(bank_tables.iter().map(|(_, t)| t));
            let flight = flight_span(&nominal, others);
            let source = match &inputs.sp3 {
                Some(sp3) => over_flight(precise_orbits(sp3, &b)?, sats, flight),
                None => over_flight(b, sats, flight),
            };
            let mut setup = receiver.setup(source, klobuchar);
            setup.systems = options.systems();
            Some(setup)
        }
        None if inputs.sp3.is_some() => return Err(ProcessError::Sp3WithoutNav),
        None => None,
    };
    if let Some(path) = &inputs.gnss_obs {
        let source = gnss.as_ref().map(|g: &GnssSetup| g.source.clone());
        let systems = options.systems();
        let whole = |path: &Path| {
            let source = source.as_deref();
            Ok(load_obs(&read_rinex(path)?, &name(path), source, &systems)?)
        };
        sources.push(obs_source(
            path,
            source.clone(),
            &systems,
            whole,
            &mut notes,
        )?);
    }
    if let Some(path) = &inputs.pvt {
        sources.push(pvt_source(path, inputs.epoch)?);
    }
    let feed = Feed::new(sources)?;
    let reference_orbit = match &inputs.reference {
        Some(path) => {
            let state = ascent_orbit::opm::read_opm(&read(path)?, &name(path))?;
            check_reference_epoch(state.epoch, &nominal, &name(path))?;
            let orbit = state.first_orbit(&ascent_core::earth::WGS84);
            Some(orbit.map_err(|source| ProcessError::ReferenceOrbit {
                file: name(path),
                source,
            })?)
        }
        None => None,
    };
    let truth = match &inputs.truth {
        Some(path) => {
            let truth = crate::truth_csv::read_truth(&read(path)?, &name(path), &nominal)?;
            notes.extend(crate::truth_csv::coverage(&truth, &nominal, &name(path))?);
            Some(truth)
        }
        None => None,
    };
    let setup = Setup {
        nominal: &nominal,
        stations: &stations,
        gnss: gnss.as_ref(),
        config,
        radar_options: config.radar_model,
        truth: truth.as_ref(),
        reference_orbit,
        keep_records: true,
        smooth: options.smooth,
        impact_points: true,
        swaps: &swaps,
    };
    let nominal_name = name(&inputs.nominal);
    let bank: Vec<(&str, &Nominal)> = std::iter::once((nominal_name.as_str(), &nominal))
        .chain(bank_tables.iter().map(|(n, t)| (n.as_str(), t)))
        .collect();
    if modes.contains(&Mode::Tight) && gnss.is_none() {
        return Err(ProcessError::TightWithoutGnss);
    }
    if modes.contains(&Mode::Loose) && inputs.pvt.is_none() {
        return Err(ProcessError::LooseWithoutPvt);
    }
    if bank.len() == 1 {
        let sinks = sinks.map(|s| {
            s.iter_mut()
                .map(|s| s as &mut (dyn crate::RowSink + Send))
                .collect()
        });
        let feed = feed.map(|m| m.map_err(ProcessError::from));
        let outputs = track_modes(modes, setup, feed, sinks)?;
        return Ok(Processed { outputs, notes });
    }
    let feed = feed.map(|m| m.map_err(ProcessError::from));
    let outputs = track_bank_modes(modes, setup, &bank, feed, sinks)?;
    Ok(Processed { outputs, notes })
}
