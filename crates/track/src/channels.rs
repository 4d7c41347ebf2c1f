//! The sensors of a run and the filter channels they make: one per radar
//! station (made at the start), one per satellite for pseudorange and
//! pseudorange-rate and one for the receiver solution (made when their
//! first measurement arrives). Each sensor crate decides its measurements'
//! keys, checks and observations (`ascent_fusion::Sensor`); this is the
//! one place that finds a measurement's sensor.

use crate::config::{GateChoice, TrackConfig};
use crate::input::Payload;
use crate::setup::{ReceiverModel, Setup};
use crate::TrackError;
use ascent_fusion::{
    Channel, ChannelId, ChannelKey, Filter, GateConfig, Observation, Refusal, Sensor,
};
use ascent_gnss::GnssSensor;
use ascent_radar::sensor::RadarSensor;
use hifitime::Epoch;
use std::collections::HashMap;

/// The sensors of a run.
#[derive(Clone)]
pub struct Sensors<'a> {
    /// The radar stations.
    pub radar: RadarSensor<'a>,
    /// The receiver.
    pub gnss: GnssSensor<'a>,
}

impl<'a> Sensors<'a> {
    /// The stations and receiver of `setup`.
    pub fn of(setup: &Setup<'a>) -> Self {
        let rm = ReceiverModel::default();
        Self {
            radar: RadarSensor::new(setup.stations, setup.radar_options),
            gnss: GnssSensor::new(setup.gnss, (rm.pvt_sigma_pos_m, rm.pvt_sigma_vel_mps)),
        }
    }

    /// The channel a measurement belongs to, or why it has none.
    pub fn key(&self, p: &Payload) -> Result<ChannelKey, Refusal> {
        match p {
            Payload::Radar(r) => self.radar.key(r),
            Payload::Gnss(g) => self.gnss.key(g),
        }
    }

    /// The sensor's checks of a measurement tagged `epoch`.
    pub fn check(&self, key: ChannelKey, p: &Payload, epoch: Epoch) -> Result<(), Refusal> {
        match p {
            Payload::Radar(r) => self.radar.check(key, r, epoch),
            Payload::Gnss(g) => self.gnss.check(key, g, epoch),
        }
    }

    /// The filter's observation of a measurement.
    pub fn observation(&self, key: ChannelKey, p: &Payload, epoch: Epoch) -> Observation {
        match p {
            Payload::Radar(r) => self.radar.observation(key, r, epoch),
            Payload::Gnss(g) => self.gnss.observation(key, g, epoch),
        }
    }

    /// The channel name for a measurement that never reached a channel.
    pub fn channel_name(&self, p: &Payload) -> String {
        match p {
            Payload::Radar(r) => self.radar.channel_name(r),
            Payload::Gnss(g) => self.gnss.channel_name(g),
        }
    }

    fn channel<const N: usize>(
        &self,
        key: ChannelKey,
        p: &Payload,
    ) -> Result<Box<dyn Channel<N>>, Refusal> {
        match p {
            Payload::Radar(_) => self.radar.channel(key),
            Payload::Gnss(_) => self.gnss.channel(key),
        }
    }
}

/// The registry of channels and their filter ids.
#[derive(Default)]
pub struct Channels {
    ids: HashMap<ChannelKey, ChannelId>,
}

/// The filter's gate for the configured rule.
pub fn gate_of(config: &TrackConfig) -> GateConfig {
    match config.gate {
        GateChoice::Component { k } => GateConfig::component(k),
        GateChoice::ChiSquare { false_alarm } => GateConfig::chi_square(false_alarm),
    }
}

impl Channels {
    /// Registers the channels the sensors make at the start (one per
    /// station, in the station list's order).
    pub fn add_initial<const N: usize>(
        &mut self,
        filter: &mut Filter<N>,
        sensors: &Sensors<'_>,
        config: &TrackConfig,
    ) -> Result<(), TrackError> {
        for key in sensors.radar.initial_keys() {
            let channel: Box<dyn Channel<N>> = sensors.radar.channel(key)?;
            let id = filter.add_channel(channel, gate_of(config))?;
            self.ids.insert(key, id);
        }
        Ok(())
    }

    /// The filter id of a measurement's channel, made by its sensor on
    /// first use.
    pub fn id<const N: usize>(
        &mut self,
        key: ChannelKey,
        p: &Payload,
        sensors: &Sensors<'_>,
        filter: &mut Filter<N>,
        config: &TrackConfig,
    ) -> Result<ChannelId, Refusal> {
        if let Some(id) = self.ids.get(&key) {
            return Ok(*id);
        }
        let channel = sensors.channel::<N>(key, p)?;
        let id = filter
            .add_channel(channel, gate_of(config))
            .map_err(|e| Refusal::new("no_channel", e.to_string()))?;
        self.ids.insert(key, id);
        Ok(id)
    }
}
