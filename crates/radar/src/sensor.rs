//! The radar stations as one [`Sensor`] of a tracking pipeline: a channel
//! per station, found by name in one index; stage 1 is
//! [`crate::edit::check_station_values`].

use crate::channel::RadarChannel;
use crate::edit::{check_station_values, Disposition};
use crate::measurement::RadarMeasurement;
use crate::model::ModelOptions;
use crate::station::Station;
use ascent_fusion::channel::{Channel, Observation};
use ascent_fusion::sensor::{ChannelKey, Refusal, Sensor};
use hifitime::Epoch;
use std::collections::HashMap;

/// The kind of every radar measurement and channel key.
pub const KIND: &str = "radar";

/// The station list of a run, indexed by name.
#[derive(Debug, Clone)]
pub struct RadarSensor<'a> {
    stations: &'a [Station],
    index: HashMap<&'a str, u32>,
    options: ModelOptions,
}

impl<'a> RadarSensor<'a> {
    /// The stations (a name listed twice keeps its first entry) and the
    /// light-time and refraction options of their channels.
    pub fn new(stations: &'a [Station], options: ModelOptions) -> Self {
        let mut index = HashMap::with_capacity(stations.len());
        for (i, s) in (0u32..).zip(stations) {
            index.entry(s.name.as_str()).or_insert(i);
        }
        Self {
            stations,
            index,
            options,
        }
    }

    /// The station of a key.
    pub fn station(&self, key: ChannelKey) -> Option<&'a Station> {
        self.stations.get(key.id as usize)
    }

    /// The key of a station by name.
    pub fn key_of_station(&self, name: &str) -> Option<ChannelKey> {
        self.index
            .get(name)
            .map(|&id| ChannelKey { kind: KIND, id })
    }

    fn station_or_refuse(&self, key: ChannelKey) -> Result<&'a Station, Refusal> {
        self.station(key)
            .ok_or_else(|| Refusal::new("unknown_station", format!("station #{}", key.id)))
    }
}

impl Sensor for RadarSensor<'_> {
    type Measurement = RadarMeasurement;

    fn key(&self, m: &RadarMeasurement) -> Result<ChannelKey, Refusal> {
        self.key_of_station(&m.station)
            .ok_or_else(|| Refusal::new("unknown_station", format!("station {:?}", m.station)))
    }

    fn check(&self, key: ChannelKey, m: &RadarMeasurement, epoch: Epoch) -> Result<(), Refusal> {
        if m.epoch != epoch {
            let detail = format!("radar epoch {} against the measurement's {epoch}", m.epoch);
            return Err(Refusal::new("epoch_mismatch", detail));
        }
        match check_station_values(m, self.station_or_refuse(key)?) {
            Disposition::Accepted { .. } => Ok(()),
            Disposition::Rejected { reason, detail } => Err(Refusal::new(reason.code(), detail)),
        }
    }

    fn observation(&self, key: ChannelKey, m: &RadarMeasurement, _epoch: Epoch) -> Observation {
        let mask = self.station(key).map_or(0, |s| s.measures.mask());
        m.to_observation(mask)
    }

    fn channel<const N: usize>(&self, key: ChannelKey) -> Result<Box<dyn Channel<N>>, Refusal> {
        let station = self.station_or_refuse(key)?;
        Ok(Box::new(RadarChannel::new(station, self.options)))
    }

    fn initial_keys(&self) -> Vec<ChannelKey> {
        (0u32..)
            .zip(self.stations)
            .map(|(id, _)| ChannelKey { kind: KIND, id })
            .collect()
    }

    fn channel_name(&self, m: &RadarMeasurement) -> String {
        format!("radar:{}", m.station)
    }
}
