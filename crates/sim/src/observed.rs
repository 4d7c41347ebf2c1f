//! A launch drawn up to the receiver's own solutions, so that the modes
//! that do not fuse them can be tracked while they are computed.

use crate::launch::{Launch, Prepared};
use crate::sensors::gnss::Observed;
use ascent_track::{merge_by_time, Measurement};

/// A launch drawn up to the receiver's own solutions
/// ([`Prepared::observe`]): they draw no random numbers, so a mode that
/// does not fuse them can be tracked while they are computed.
pub struct ObservedLaunch {
    /// The launch with its radar measurements only.
    pub(crate) launch: Launch,
    /// The receiver's observations, when GNSS was simulated.
    pub(crate) gnss: Option<Observed>,
    /// The end of the sensors' span.
    pub(crate) end: hifitime::Epoch,
}

impl ObservedLaunch {
    /// The launch without the receiver's solutions: everything a mode that
    /// does not fuse them ([`ascent_track::Mode::fuses_receiver_fixes`]) is given, in the
    /// same order as in the completed launch.
    pub fn without_fixes(&self) -> Launch {
        let gnss = self.gnss.as_ref().map(Observed::without_fixes);
        let radar = self.launch.measurements.clone();
        Launch {
            seed: self.launch.seed,
            ascent: self.launch.ascent,
            truth: self.launch.truth.clone(),
            events: self.launch.events.clone(),
            measurements: merged(radar, gnss.unwrap_or_default(), self.end),
        }
    }

    /// The whole launch, with the receiver's solutions: what
    /// [`Prepared::simulate_sensors`] returns.
    pub fn complete(mut self, prepared: &Prepared) -> Launch {
        let cfg = &prepared.scenario.gnss;
        let truth = &self.launch.truth;
        let gnss = self.gnss.map(|g| g.with_fixes(truth, &prepared.sky(), cfg));
        let radar = std::mem::take(&mut self.launch.measurements);
        Launch {
            measurements: merged(radar, gnss.unwrap_or_default(), self.end),
            ..self.launch
        }
    }
}

/// `radar` and `gnss` merged by time tag, up to `end`.
fn merged(
    radar: Vec<Measurement>,
    gnss: Vec<Measurement>,
    end: hifitime::Epoch,
) -> Vec<Measurement> {
    let mut measurements = merge_by_time(vec![radar, gnss]);
    measurements.retain(|m| m.epoch <= end);
    measurements
}
