//! One simulated launch from a scenario: the targeted nominal, a dispersed
//! truth, the sensors' measurements, and the tracking of it in every mode.

use crate::ascent::{Ascent, AscentError, Event, Flight, SteeringOffsets};
use crate::dispersion::DispersionFamily;
use crate::gnss_data::{GnssTruth, GnssTruthError};
use crate::observed::ObservedLaunch;
use crate::scenario::Scenario;
use crate::sensors::gnss::{observe_gnss, Constellation};
use crate::sensors::radar::simulate_radar;
use crate::targeting::{target, TargetingError};
use ascent_core::frames::LaunchSite;
use ascent_core::geodetic::Geodetic;
use ascent_core::nominal::{Nominal, NominalBuildError};
use ascent_gnss::{Broadcast, SatId, SatelliteSource, SatelliteTable, Sp3Source};
use ascent_track::{track, GnssSetup, Measurement, Mode, Setup, TrackError, TrackOutput};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::sync::Arc;
use thiserror::Error;

/// Extra free flight of the truth beyond the nominal's coast, s: covers a
/// cutoff up to this much earlier than the nominal's.
const TRUTH_EXTRA_COAST_S: f64 = 60.0;
/// The same for the flight-to-flight family, whose cutoffs spread by
/// minutes, s.
const FLIGHT_TO_FLIGHT_EXTRA_COAST_S: f64 = 300.0;
/// Draws of a flight-to-flight truth before its failure to reach orbit is
/// the scenario's, not the draw's.
pub const FLIGHT_DRAWS: usize = 20;

/// Why a launch could not be simulated or tracked.
#[derive(Debug, Error)]
pub enum LaunchError {
    /// A scenario value is wrong.
    #[error("scenario: {0}")]
    Scenario(#[from] crate::scenario::ScenarioValueError),
    /// The nominal could not be targeted.
    #[error("targeting the nominal: {0}")]
    Targeting(#[from] TargetingError),
    /// A flight failed.
    #[error("flight: {0}")]
    Flight(#[from] AscentError),
    /// A trajectory table was refused.
    #[error("trajectory table: {0}")]
    Table(#[from] NominalBuildError),
    /// The GNSS data could not be loaded.
    #[error("GNSS data: {0}")]
    Gnss(#[from] GnssTruthError),
    /// Tracking failed.
    #[error("tracking: {0}")]
    Track(#[from] TrackError),
}

/// What stays the same over every launch of one scenario: the targeted
/// nominal and the GNSS data.
pub struct Prepared {
    /// The scenario.
    pub scenario: Scenario,
    /// The targeted nominal ascent (its guidance solved).
    pub ascent: Ascent,
    /// The nominal trajectory table.
    pub nominal: Nominal,
    /// The nominal's events.
    pub events: Vec<Event>,
    /// With a `[contingency]`: the nominal flight with it, the table an
    /// operator swaps in (`ascent process --swap`).
    pub contingency_nominal: Option<Nominal>,
    /// True and broadcast GNSS orbits.
    pub gnss: GnssTruth,
    /// The true orbits tabulated over the flight (for speed; µm-exact).
    pub truth_sats: Arc<SatelliteTable<Sp3Source>>,
    /// The broadcast orbits tabulated over the flight.
    pub broadcast_sats: Arc<SatelliteTable<Broadcast>>,
    /// The filter's receiver set-up (on `broadcast_sats`).
    pub receiver: GnssSetup,
}

/// One simulated launch: its truth and every measurement.
pub struct Launch {
    /// The seed it was drawn with.
    pub seed: u64,
    /// The dispersed flight.
    pub ascent: Ascent,
    /// The true trajectory.
    pub truth: Nominal,
    /// The true events (staging and cutoff as flown).
    pub events: Vec<Event>,
    /// Every measurement, radar and GNSS, in time order.
    pub measurements: Vec<Measurement>,
}

/// The scenario's nominal ascent with its steering solved for the target
/// orbit (deterministic).
pub fn targeted_ascent(scenario: &Scenario) -> Result<Ascent, LaunchError> {
    scenario.validate()?;
    let liftoff = ascent_core::time::parse_epoch(&scenario.liftoff)
        .map_err(|e| crate::scenario::ScenarioValueError::Liftoff(e.to_string()))?;
    let site = LaunchSite {
        geodetic: Geodetic::from_degrees(
            scenario.site.lat_deg,
            scenario.site.lon_deg,
            scenario.site.alt_m,
        ),
        azimuth_rad: scenario.guidance.azimuth_deg.to_radians(),
        liftoff,
    };
    let base = Ascent {
        vehicle: scenario.vehicle,
        guidance: scenario.guidance,
        offsets: SteeringOffsets::default(),
        variation: crate::variation::Variation::default(),
        cutoff_semi_major_axis_m: scenario.target.semi_major_axis_m(),
        site,
        coast_s: scenario.coast_s,
        contingency: None,
    };
    Ok(target(&base, &scenario.target)?)
}

/// The targeted ascent, its flight and nominal table, and the table of its
/// contingency if the scenario has one.
fn plan(scenario: &Scenario) -> Result<(Ascent, Flight, Nominal, Option<Nominal>), LaunchError> {
    let ascent = targeted_ascent(scenario)?;
    let flight = ascent.fly()?;
    let nominal = flight.to_nominal(ascent.launch_site())?;
    let contingency_nominal = match scenario.contingency {
        Some(c) => {
            let struck = Ascent {
                contingency: Some(c),
                ..ascent
            };
            Some(struck.fly()?.to_nominal(struck.launch_site())?)
        }
        None => None,
    };
    Ok((ascent, flight, nominal, contingency_nominal))
}

/// `source` tabulated for `sats` over the flight `(start, end)`.
fn table<S: SatelliteSource>(
    source: Arc<S>,
    sats: &[SatId],
    (start, end): (hifitime::Epoch, hifitime::Epoch),
) -> Arc<SatelliteTable<S>> {
    Arc::new(SatelliteTable::over_flight(
        source,
        sats.iter().copied(),
        start,
        end,
    ))
}

impl Prepared {
    /// Targets the nominal and loads the GNSS data of a scenario.
    pub fn new(scenario: &Scenario) -> Result<Self, LaunchError> {
        // The nominal and the GNSS data do not depend on each other: prepared
        // side by side (the nominal's error first when both fail).
        let (planned, gnss) =
            rayon::join(|| plan(scenario), || GnssTruth::load(&scenario.gnss_data));
        let (ascent, flight, nominal, contingency_nominal) = planned?;
        let gnss = gnss?;
        let (start, mut end) = nominal.span_epochs();
        if let Some(table) = &contingency_nominal {
            end = end.max(table.span_epochs().1);
        }
        let systems = scenario.gnss.system_list();
        let sats: Vec<_> = (gnss.broadcast.sats())
            .filter(|s| systems.contains(&s.system))
            .collect();
        let (truth_sats, broadcast_sats) = rayon::join(
            || table(gnss.precise.clone(), &sats, (start, end)),
            || table(gnss.broadcast.clone(), &sats, (start, end)),
        );
        let receiver = GnssSetup {
            systems,
            ..(scenario.receiver_model).setup(broadcast_sats.clone(), gnss.broadcast.klobuchar())
        };
        let prepared = Self {
            scenario: scenario.clone(),
            ascent,
            nominal,
            events: flight.events,
            contingency_nominal,
            gnss,
            truth_sats,
            broadcast_sats,
            receiver,
        };
        prepared.check_filter()?;
        Ok(prepared)
    }

    /// Sets up a tracker in every mode, with no measurement: a filter
    /// value the scenario's TOML types allow but the filter refuses (a gate
    /// width of 0, a bank's negative sojourn) is refused here, once, not by
    /// every launch (a Monte Carlo counted each as a failed seed, with no
    /// reason given).
    fn check_filter(&self) -> Result<(), LaunchError> {
        for mode in Mode::ALL {
            ascent_track::any::AnyTracker::new(mode, self.setup(None, false))?;
        }
        Ok(())
    }

    /// The dispersed truth and its flight. In the flight-to-flight family
    /// a draw whose third stage runs dry short of orbit is drawn again (up
    /// to [`FLIGHT_DRAWS`] times): a tracker sees the flights that flew.
    fn fly_truth(&self, rng: &mut ChaCha8Rng) -> Result<(Ascent, Flight), LaunchError> {
        let dispersion = &self.scenario.dispersion;
        let redraw = dispersion.family == DispersionFamily::FlightToFlight;
        let mut draws = 0;
        loop {
            let mut ascent = dispersion.apply(&self.ascent, rng);
            ascent.contingency = self.scenario.contingency;
            // The truth flies on past the nominal's end, whenever its cutoff
            // came (a flight-to-flight third stage may cut off a minute or
            // more early).
            ascent.coast_s += if redraw {
                FLIGHT_TO_FLIGHT_EXTRA_COAST_S
            } else {
                TRUTH_EXTRA_COAST_S
            };
            draws += 1;
            match ascent.fly() {
                Err(AscentError::Underburn { .. } | AscentError::Crashed(_))
                    if redraw && draws < FLIGHT_DRAWS =>
                {
                    continue
                }
                other => return Ok((ascent, other?)),
            }
        }
    }

    /// Draws one launch: dispersed truth, radar and GNSS measurements.
    pub fn simulate(&self, seed: u64) -> Result<Launch, LaunchError> {
        self.simulate_sensors(seed, true)
    }

    /// Draws one launch, its GNSS measurements only if `with_gnss` (a
    /// radar-only study needs none). The truth and the radar measurements
    /// are the same either way: GNSS draws come last from the seed's stream.
    pub fn simulate_sensors(&self, seed: u64, with_gnss: bool) -> Result<Launch, LaunchError> {
        Ok(self.observe(seed, with_gnss)?.complete(self))
    }

    /// [`Prepared::simulate_sensors`] up to the receiver's own solutions,
    /// which [`ObservedLaunch::complete`] adds.
    pub fn observe(&self, seed: u64, with_gnss: bool) -> Result<ObservedLaunch, LaunchError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let (ascent, flight) = self.fly_truth(&mut rng)?;
        let truth = flight.to_nominal(ascent.launch_site())?;
        let radar = simulate_radar(
            &truth,
            &self.scenario.stations,
            &self.scenario.radar,
            &mut rng,
        );
        // The receiver loses lock at each stage separation (the shock).
        let staging_s: Vec<f64> = flight
            .events
            .iter()
            .filter(|e| e.name.contains("separation"))
            .map(|e| e.t_s)
            .collect();
        // Sensors are simulated over the span of the table the flight
        // follows: the truth flies on only so that it can be compared at
        // that table's end.
        let end_s = self.flown_nominal().span_s().1;
        let gnss = with_gnss.then(|| {
            let cfg = &self.scenario.gnss;
            observe_gnss(&truth, &self.sky(), cfg, &staging_s, end_s, &mut rng)
        });
        let end = self.nominal.liftoff() + hifitime::Duration::from_seconds(end_s);
        Ok(ObservedLaunch {
            launch: Launch {
                seed,
                ascent,
                truth,
                events: flight.events,
                measurements: radar,
            },
            gnss,
            end,
        })
    }

    /// The true satellites, the broadcast file and the receiver's
    /// (tabulated) ephemeris of this scenario.
    pub(crate) fn sky(&self) -> Constellation<'_> {
        Constellation {
            truth: self.truth_sats.as_ref(),
            broadcast: &self.gnss.broadcast,
            receiver: self.broadcast_sats.as_ref(),
        }
    }

    /// The table the flights follow: the contingency's when the scenario
    /// has one, else the nominal.
    pub fn flown_nominal(&self) -> &Nominal {
        self.contingency_nominal.as_ref().unwrap_or(&self.nominal)
    }

    /// Tracks a launch in one mode.
    pub fn track(
        &self,
        launch: &Launch,
        mode: Mode,
        keep_records: bool,
    ) -> Result<TrackOutput, LaunchError> {
        let setup = self.setup(Some(&launch.truth), keep_records);
        Ok(track(mode, setup, &launch.measurements)?)
    }

    /// The pipeline's set-up for this scenario: its nominal, stations,
    /// receiver model and filter tuning; `truth` when it is known.
    pub fn setup<'a>(&'a self, truth: Option<&'a Nominal>, keep_records: bool) -> Setup<'a> {
        let setup = Setup::new(
            &self.nominal,
            &self.scenario.stations,
            &self.scenario.filter,
        )
        .with_gnss(&self.receiver);
        let setup = match truth {
            Some(truth) => setup.with_truth(truth),
            None => setup,
        };
        if keep_records {
            setup
        } else {
            setup.without_records()
        }
    }
}

/// Simulates one launch of a scenario and tracks it in each mode.
pub fn simulate_and_track(
    scenario: &Scenario,
    seed: u64,
    modes: &[Mode],
) -> Result<(Prepared, Launch, Vec<TrackOutput>), LaunchError> {
    let (prepared, launch, done) = simulate_and_track_each(scenario, seed, modes, |_| ())?;
    Ok((
        prepared,
        launch,
        done.into_iter().map(|(out, ())| out).collect(),
    ))
}

/// What [`simulate_and_track_each`] returns: the prepared scenario, the
/// launch, and each mode's output with what `each` made of it.
pub type TrackedEach<R> = (Prepared, Launch, Vec<(TrackOutput, R)>);

/// As [`simulate_and_track`], calling `each` on each mode's output as soon
/// as its run ends (on the thread that ran it, while the other modes may
/// still run): e.g. to write that mode's part of a report. Returns each
/// output with what `each` made of it, in the order of `modes`.
pub fn simulate_and_track_each<R: Send>(
    scenario: &Scenario,
    seed: u64,
    modes: &[Mode],
    each: impl Fn(&TrackOutput) -> R + Sync,
) -> Result<TrackedEach<R>, LaunchError> {
    let prepared = Prepared::new(scenario)?;
    let observed = prepared.observe(seed, true)?;
    let track = |launch: &Launch, mode| {
        let out = prepared.track(launch, mode, true)?;
        let made = each(&out);
        Ok::<_, LaunchError>((out, made))
    };
    // The modes that do not fuse the receiver's solutions start on the
    // launch without them, while the solutions are computed: the costliest
    // mode (tight) need not wait for them.
    let (early, late): (Vec<Mode>, Vec<Mode>) =
        modes.iter().partition(|m| !m.fuses_receiver_fixes());
    let partial = observed.without_fixes();
    let (early_out, late_out) = rayon::join(
        || track_side_by_side(&early, |m| track(&partial, m)),
        || {
            let launch = observed.complete(&prepared);
            let out = track_side_by_side(&late, |m| track(&launch, m));
            out.map(|out| (launch, out))
        },
    );
    let (launch, late_out) = late_out?;
    let (mut early_out, mut late_out) = (early_out?.into_iter(), late_out.into_iter());
    let outputs = modes
        .iter()
        .filter_map(|m| {
            if m.fuses_receiver_fixes() {
                late_out.next()
            } else {
                early_out.next()
            }
        })
        .collect();
    Ok((prepared, launch, outputs))
}

/// `track` of each mode, side by side, returned in the order of `modes`.
/// The modes are independent; the costliest (most states: tight, then
/// loose) is started first, so that on two cores the others share the
/// second one instead of the costliest starting last.
fn track_side_by_side<T, E: Send>(
    modes: &[Mode],
    track: impl Fn(Mode) -> Result<T, E> + Sync,
) -> Result<Vec<T>, E>
where
    T: Send,
{
    let mut order: Vec<usize> = (0..modes.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(modes[i]));
    let mut done: Vec<(usize, T)> = order
        .par_iter()
        .map(|&i| track(modes[i]).map(|out| (i, out)))
        .collect::<Result<_, _>>()?;
    done.sort_by_key(|(i, _)| *i);
    Ok(done.into_iter().map(|(_, out)| out).collect())
}
