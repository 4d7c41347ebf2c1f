//! The filter channels of a run: one per radar station (made at the start),
//! one per satellite for pseudorange and pseudorange-rate and one for the
//! receiver solution (made when their first measurement arrives).

use crate::config::{GateChoice, TrackConfig};
use crate::input::{Measurement, Payload};
use crate::setup::GnssSetup;
use crate::TrackError;
use ascent_fusion::{ChannelId, Filter, GateConfig, Observation};
use ascent_gnss::channels::{PseudorangeChannel, PseudorangeRateChannel, PvtChannel};
use ascent_gnss::SatId;
use ascent_radar::channel::RadarChannel;
use ascent_radar::model::ModelOptions;
use ascent_radar::station::Station;
use nalgebra::SVector;
use std::collections::HashMap;

/// Which channel a measurement belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ChannelKey {
    /// Radar station, by index in the station list.
    Station(usize),
    /// Pseudorange of a satellite.
    Pseudorange(SatId),
    /// Pseudorange-rate of a satellite.
    PseudorangeRate(SatId),
    /// The receiver's solution.
    Pvt,
}

/// The registry of channels and their filter ids.
#[derive(Default)]
pub struct Channels {
    ids: HashMap<ChannelKey, ChannelId>,
    /// Per station: the observation mask (what it measures).
    station_masks: Vec<u8>,
}

/// The filter's gate for the configured rule.
pub fn gate_of(config: &TrackConfig) -> GateConfig {
    match config.gate {
        GateChoice::Component { k } => GateConfig::component(k),
        GateChoice::ChiSquare { false_alarm } => GateConfig::chi_square(false_alarm),
    }
}

impl Channels {
    /// Registers one radar channel per station.
    pub fn add_stations<const N: usize>(
        &mut self,
        filter: &mut Filter<N>,
        stations: &[Station],
        options: ModelOptions,
        config: &TrackConfig,
    ) -> Result<(), TrackError> {
        for (i, s) in stations.iter().enumerate() {
            let id =
                filter.add_channel(Box::new(RadarChannel::new(s, options)), gate_of(config))?;
            self.ids.insert(ChannelKey::Station(i), id);
            self.station_masks.push(s.measures.mask());
        }
        Ok(())
    }

    /// The channel a measurement belongs to, or why it has none.
    pub fn key_of(&self, payload: &Payload, stations: &[Station]) -> Result<ChannelKey, String> {
        Ok(match payload {
            Payload::Radar(r) => ChannelKey::Station(
                stations
                    .iter()
                    .position(|s| s.name == r.station)
                    .ok_or_else(|| format!("station {:?}", r.station))?,
            ),
            Payload::Pseudorange { sat, .. } => ChannelKey::Pseudorange(*sat),
            Payload::PseudorangeRate { sat, .. } => ChannelKey::PseudorangeRate(*sat),
            Payload::Pvt { .. } => ChannelKey::Pvt,
        })
    }

    /// The filter id of a channel, registering a GNSS channel on first use.
    pub fn id<const N: usize>(
        &mut self,
        key: ChannelKey,
        filter: &mut Filter<N>,
        gnss: Option<&GnssSetup>,
        config: &TrackConfig,
    ) -> Result<ChannelId, String> {
        if let Some(id) = self.ids.get(&key) {
            return Ok(*id);
        }
        if key == ChannelKey::Pvt {
            // Receiver solutions need no satellite orbits.
            let rm = crate::setup::ReceiverModel::default();
            let (sp, sv) = gnss.map_or((rm.pvt_sigma_pos_m, rm.pvt_sigma_vel_mps), |g| {
                (g.pvt_sigma_pos_m, g.pvt_sigma_vel_mps)
            });
            let id = filter
                .add_channel(Box::new(PvtChannel::new("pvt", sp, sv)), gate_of(config))
                .map_err(|e| e.to_string())?;
            self.ids.insert(key, id);
            return Ok(id);
        }
        let g = gnss.ok_or("no GNSS receiver set up (navigation data missing)")?;
        let channel: Box<dyn ascent_fusion::Channel<N>> = match key {
            ChannelKey::Pseudorange(sat) => Box::new(PseudorangeChannel::new(
                sat,
                g.source.clone(),
                g.corrections,
                g.pseudorange_sigma_m,
            )),
            ChannelKey::PseudorangeRate(sat) => Box::new(PseudorangeRateChannel::new(
                sat,
                g.source.clone(),
                g.corrections,
                g.pseudorange_rate_sigma_mps,
            )),
            ChannelKey::Pvt => Box::new(PvtChannel::new(
                "pvt",
                g.pvt_sigma_pos_m,
                g.pvt_sigma_vel_mps,
            )),
            ChannelKey::Station(i) => return Err(format!("station {i} has no channel")),
        };
        let id = filter
            .add_channel(channel, gate_of(config))
            .map_err(|e| e.to_string())?;
        self.ids.insert(key, id);
        Ok(id)
    }

    /// The filter's observation of a measurement.
    pub fn observation(&self, key: ChannelKey, m: &Measurement) -> Observation {
        match (&m.payload, key) {
            (Payload::Radar(r), ChannelKey::Station(i)) => {
                let mask = self.station_masks.get(i).copied().unwrap_or(0);
                r.to_observation(mask)
            }
            (Payload::Pseudorange { pr_m: v, .. }, _)
            | (Payload::PseudorangeRate { prr_mps: v, .. }, _) => Observation::full(m.epoch, &[*v]),
            (
                Payload::Pvt {
                    r_ecef_m: r,
                    v_ecef_mps: v,
                    sigma_pos_m,
                    sigma_vel_mps,
                    covariance,
                },
                _,
            ) => {
                let mut obs = Observation::full(m.epoch, &[r.x, r.y, r.z, v.x, v.y, v.z]);
                obs.covariance = covariance.as_ref().map(|c| c.matrix());
                if let (Some(sp), Some(sv)) = (sigma_pos_m, sigma_vel_mps) {
                    obs.sigma = Some(SVector::<f64, 6>::from_column_slice(&[
                        *sp, *sp, *sp, *sv, *sv, *sv,
                    ]));
                }
                obs
            }
            _ => Observation::full(m.epoch, &[]),
        }
    }

    /// The channel name for a measurement that never reached a channel.
    pub fn default_name(&self, payload: &Payload) -> String {
        match payload {
            Payload::Radar(r) => format!("radar:{}", r.station),
            Payload::Pseudorange { sat, .. } => format!("pr:{sat}"),
            Payload::PseudorangeRate { sat, .. } => format!("prr:{sat}"),
            Payload::Pvt { .. } => "pvt".to_string(),
        }
    }
}
