//! One filter channel per radar station: `impl Channel<N> for RadarChannel`.
//!
//! Components: 0 range (m), 1 azimuth (rad), 2 elevation (rad), 3
//! range-rate (m/s); a row is
//! formed for each component present in the observation and measured by
//! the station. R is diagonal: the station's σ², or the observation's own
//! σ where it gives one. The azimuth innovation is wrapped to (−π, π].

use crate::geometry::wrap_pi;
use crate::measurement::{RadarMeasurement, AZIMUTH, COMPONENTS};
use crate::model::{ModelOptions, RadarModel};
use crate::station::Station;
use ascent_fusion::channel::{Channel, ChannelError, Context, Linearization, Observation};
use nalgebra::SVector;

/// A radar station as a filter channel.
#[derive(Debug, Clone, PartialEq)]
pub struct RadarChannel {
    name: String,
    station: Station,
    model: RadarModel,
}

impl RadarChannel {
    /// The channel of `station`, named `radar:<station name>`.
    pub fn new(station: &Station, options: ModelOptions) -> Self {
        Self {
            name: format!("radar:{}", station.name),
            station: station.clone(),
            model: RadarModel::new(station, options),
        }
    }

    /// One channel per station, in order.
    pub fn for_stations(stations: &[Station], options: ModelOptions) -> Vec<Self> {
        stations.iter().map(|s| Self::new(s, options)).collect()
    }

    /// The station.
    pub fn station(&self) -> &Station {
        &self.station
    }

    /// The measurement model.
    pub fn model(&self) -> &RadarModel {
        &self.model
    }

    /// The observation this channel uses from a measurement (only the
    /// components the station measures).
    pub fn observation(&self, m: &RadarMeasurement) -> Observation {
        m.to_observation(self.station.measures.mask())
    }

    fn sigma(&self, obs: &Observation, k: usize) -> f64 {
        obs.sigma
            .map(|s| s[k])
            .filter(|s| s.is_finite() && *s > 0.0)
            .unwrap_or_else(|| self.station.sigma(k))
    }
}

impl<const N: usize> Channel<N> for RadarChannel {
    fn name(&self) -> &str {
        &self.name
    }

    fn linearize(
        &self,
        obs: &Observation,
        ctx: &Context<'_>,
        x: &SVector<f64, N>,
        out: &mut Linearization<N>,
    ) -> Result<(), ChannelError> {
        let mask = self.station.measures.mask();
        if !(0..COMPONENTS).any(|k| obs.has(k) && mask & (1 << k) != 0) {
            return Err(ChannelError::Empty);
        }
        let nominal = ctx.nominal()?;
        let t_s = nominal.t_s(obs.epoch);
        let p = self.model.predict(nominal, ctx.layout, t_s, x)?;
        let v = p.value;
        let predicted = [v.range_m, v.az_rad, v.el_rad, p.range_rate_mps];
        *out = Linearization::default();
        let mut row = 0;
        for (k, &h_k) in predicted.iter().enumerate() {
            if !obs.has(k) || mask & (1 << k) == 0 {
                continue;
            }
            let nu = obs.value[k] - h_k;
            out.component[row] = k as u8;
            out.innovation[row] = if k == AZIMUTH { wrap_pi(nu) } else { nu };
            out.h.set_row(row, &p.h.row(k));
            let s = self.sigma(obs, k);
            out.r[(row, row)] = s * s;
            row += 1;
        }
        out.dim = row;
        Ok(())
    }
}
