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

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::measurement::Origin;
    use crate::station::Measures;
    use hifitime::Duration;

    fn stations() -> Vec<Station> {
        let mut ranging = Station::new("B", 46.0, 63.0, 100.0);
        ranging.measures = Measures::parse("range").unwrap();
        // A name listed twice keeps its first entry.
        vec![
            Station::new("A", 45.0, 63.0, 100.0),
            ranging,
            Station::new("A", 0.0, 0.0, 0.0),
        ]
    }

    fn m(station: &str, epoch: Epoch) -> RadarMeasurement {
        let origin = Origin {
            source_name: "t".into(),
            line: 1,
        };
        RadarMeasurement::new(epoch, station, origin)
            .with_range_m(5.0e5)
            .with_az_rad(1.0)
            .with_el_rad(0.3)
    }

    #[test]
    fn keys_checks_and_observations_by_station() {
        let t = Epoch::from_gregorian_utc_at_midnight(2020, 6, 25);
        let list = stations();
        let radar = RadarSensor::new(&list, ModelOptions::default());
        assert_eq!(Sensor::initial_keys(&radar).len(), 3);
        let a = radar.key(&m("A", t)).unwrap();
        assert_eq!((a.kind, a.id), (KIND, 0));
        assert_eq!(radar.key(&m("B", t)).unwrap().id, 1);
        assert_eq!(radar.key(&m("C", t)).unwrap_err().code, "unknown_station");
        // The measurement's own epoch must be the pipeline's.
        let later = t + Duration::from_seconds(2.0);
        assert_eq!(
            radar.check(a, &m("A", t), later).unwrap_err().code,
            "epoch_mismatch"
        );
        assert!(radar.check(a, &m("A", t), t).is_ok());
        // B measures range only: its observation has that component alone,
        // and angles alone are nothing it measures.
        let b = radar.key(&m("B", t)).unwrap();
        assert_eq!(radar.observation(b, &m("B", t), t).present, 0b001);
        assert_eq!(radar.observation(a, &m("A", t), t).present, 0b111);
        let mut angles = m("B", t);
        angles.range_m = None;
        assert_eq!(radar.check(b, &angles, t).unwrap_err().code, "no_value");
        assert_eq!(radar.channel_name(&m("B", t)), "radar:B");
        assert!(radar.channel::<9>(b).is_ok());
        let stray = ChannelKey { kind: KIND, id: 7 };
        assert!(radar.channel::<9>(stray).is_err());
    }
}
