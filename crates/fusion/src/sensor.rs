//! The one interface through which a sensor crate plugs its measurements
//! into a tracking pipeline: which channel each belongs to, the checks that
//! need no estimate (stage 1 of the paper's section 6), the filter's
//! [`Observation`] and the [`Channel`] itself.
//!
//! A pipeline keeps one [`Sensor`] per sensor crate (radar stations, a
//! GNSS receiver, …) and does the rest the same way for all of them: the
//! flight window, time order per channel, the filter, the records. A new
//! observable (a radar Doppler, another satellite system) is then a change
//! inside its sensor crate.

use crate::channel::{Channel, Observation};
use hifitime::Epoch;
use std::fmt;

/// Which channel a measurement belongs to: its kind and a number the
/// sensor chooses within the kind (a station's index, a satellite).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ChannelKey {
    /// The measurement's kind (`radar`, `pseudorange`, …).
    pub kind: &'static str,
    /// The channel's number within its kind.
    pub id: u32,
}

/// A measurement refused before the filter: a stable snake_case code and
/// the offending value in words.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Refusal {
    /// Snake-case reason code (a public interface: never renamed).
    pub code: &'static str,
    /// The offending value, in words.
    pub detail: String,
}

impl Refusal {
    /// A refusal with `code` and `detail`.
    pub fn new(code: &'static str, detail: impl Into<String>) -> Self {
        Self {
            code,
            detail: detail.into(),
        }
    }
}

impl fmt::Display for Refusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.code, self.detail)
    }
}

impl std::error::Error for Refusal {}

/// What a sensor gives a pipeline for its measurements. Implementations
/// hold what the sensor's channels need (station list, orbits, noise);
/// `key`, `check` and `observation` run once per measurement and must not
/// allocate unless they refuse it.
pub trait Sensor {
    /// The sensor's measurement.
    type Measurement;

    /// The channel `m` belongs to, or why it has none.
    fn key(&self, m: &Self::Measurement) -> Result<ChannelKey, Refusal>;

    /// The checks of `m` that need no estimate (values against their
    /// documented ranges and the sensor's limits); `epoch` is its time tag.
    /// The flight window and time order are the pipeline's.
    fn check(&self, key: ChannelKey, m: &Self::Measurement, epoch: Epoch) -> Result<(), Refusal>;

    /// The filter's observation of `m` at `epoch` on channel `key`.
    fn observation(&self, key: ChannelKey, m: &Self::Measurement, epoch: Epoch) -> Observation;

    /// A new channel for `key`: called once, at the key's first measurement
    /// (or at the start for [`Sensor::initial_keys`]).
    fn channel<const N: usize>(&self, key: ChannelKey) -> Result<Box<dyn Channel<N>>, Refusal>;

    /// The channels to register before any measurement (a station list's),
    /// in the order their ids are to be given.
    fn initial_keys(&self) -> Vec<ChannelKey> {
        Vec::new()
    }

    /// The name of the channel `m` would use, for a record of a measurement
    /// that reached none (the channel's own [`Channel::name`] otherwise).
    fn channel_name(&self, m: &Self::Measurement) -> String;
}
