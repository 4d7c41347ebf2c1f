//! The receiver as one [`Sensor`] of a tracking pipeline: a pseudorange and
//! a pseudorange-rate channel per satellite and one for the receiver's
//! fixes, each made at its first measurement.

use crate::channels::{PseudorangeChannel, PseudorangeRateChannel, PvtChannel};
use crate::measurement::GnssMeasurement;
use crate::model::Corrections;
use crate::{SatId, SatelliteSource, System};
use ascent_fusion::channel::{Channel, Observation};
use ascent_fusion::sensor::{ChannelKey, Refusal, Sensor};
use hifitime::Epoch;
use std::sync::Arc;

/// The receiver as the filter models it.
#[derive(Clone)]
pub struct GnssSetup {
    /// Satellite orbits and clocks the receiver model uses (broadcast).
    pub source: Arc<dyn SatelliteSource>,
    /// Ionosphere and troposphere corrections applied in the model.
    pub corrections: Corrections,
    /// Pseudorange 1σ, m (receiver noise plus broadcast orbit and clock error).
    pub pseudorange_sigma_m: f64,
    /// Pseudorange-rate 1σ, m/s.
    pub pseudorange_rate_sigma_mps: f64,
    /// Receiver-solution position 1σ per axis, m, when a solution gives none.
    pub pvt_sigma_pos_m: f64,
    /// Receiver-solution velocity 1σ per axis, m/s, when a solution gives none.
    pub pvt_sigma_vel_mps: f64,
    /// The systems the receiver tracks: tight mode carries a time offset
    /// for each besides GPS (GLONASS always, Galileo when listed).
    pub systems: Vec<System>,
}

/// The receiver's channels of a run. Fixes need no satellite orbits, so a
/// run without a [`GnssSetup`] still takes them, at the σ given here.
#[derive(Clone, Copy)]
pub struct GnssSensor<'a> {
    setup: Option<&'a GnssSetup>,
    fix_sigma: (f64, f64),
}

impl<'a> GnssSensor<'a> {
    /// The receiver of `setup`; fixes without σ of their own get the
    /// setup's, or `fix_sigma` (position m, velocity m/s) when there is no
    /// setup.
    pub fn new(setup: Option<&'a GnssSetup>, fix_sigma: (f64, f64)) -> Self {
        let fix_sigma = setup.map_or(fix_sigma, |g| (g.pvt_sigma_pos_m, g.pvt_sigma_vel_mps));
        Self { setup, fix_sigma }
    }
}

/// The kinds of the receiver's channel keys.
const PSEUDORANGE: &str = "pseudorange";
const PSEUDORANGE_RATE: &str = "pseudorange_rate";
const PVT: &str = "pvt";

/// A satellite as a key's number: its RINEX letter and PRN.
fn sat_code(sat: SatId) -> u32 {
    u32::from(sat.system.letter()) << 8 | u32::from(sat.prn)
}

fn sat_of(code: u32) -> Option<SatId> {
    let system = char::from_u32(code >> 8).and_then(System::from_letter)?;
    let prn = u8::try_from(code & 0xff).ok()?;
    Some(SatId { system, prn })
}

impl Sensor for GnssSensor<'_> {
    type Measurement = GnssMeasurement;

    fn key(&self, m: &GnssMeasurement) -> Result<ChannelKey, Refusal> {
        let kind = m.kind();
        let id = m.sat().map_or(0, sat_code);
        Ok(ChannelKey { kind, id })
    }

    fn check(&self, _key: ChannelKey, m: &GnssMeasurement, _epoch: Epoch) -> Result<(), Refusal> {
        m.check()
    }

    fn observation(&self, _key: ChannelKey, m: &GnssMeasurement, epoch: Epoch) -> Observation {
        m.to_observation(epoch)
    }

    fn channel<const N: usize>(&self, key: ChannelKey) -> Result<Box<dyn Channel<N>>, Refusal> {
        if key.kind == PVT {
            let (sp, sv) = self.fix_sigma;
            return Ok(Box::new(PvtChannel::new("pvt", sp, sv)));
        }
        let no_channel = |detail: &str| Refusal::new("no_channel", detail);
        let g = self
            .setup
            .ok_or_else(|| no_channel("no GNSS receiver set up (navigation data missing)"))?;
        let sat = sat_of(key.id).ok_or_else(|| no_channel("no satellite for the channel"))?;
        let source = g.source.clone();
        match key.kind {
            PSEUDORANGE => Ok(Box::new(PseudorangeChannel::new(
                sat,
                source,
                g.corrections,
                g.pseudorange_sigma_m,
            ))),
            PSEUDORANGE_RATE => Ok(Box::new(PseudorangeRateChannel::new(
                sat,
                source,
                g.corrections,
                g.pseudorange_rate_sigma_mps,
            ))),
            other => Err(no_channel(&format!(
                "no receiver channel of kind {other:?}"
            ))),
        }
    }

    fn channel_name(&self, m: &GnssMeasurement) -> String {
        match m {
            GnssMeasurement::Pseudorange { sat, .. } => format!("pr:{sat}"),
            GnssMeasurement::PseudorangeRate { sat, .. } => format!("prr:{sat}"),
            GnssMeasurement::Pvt { .. } => PVT.to_string(),
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn every_satellite_and_kind_has_its_own_key() {
        let mut seen = std::collections::HashSet::new();
        for system in [System::Gps, System::Glonass, System::Galileo] {
            for prn in [1u8, 5, 36, 99] {
                let sat = SatId { system, prn };
                assert_eq!(sat_of(sat_code(sat)), Some(sat));
                let pr = GnssMeasurement::Pseudorange { sat, pr_m: 2.2e7 };
                let prr = GnssMeasurement::PseudorangeRate { sat, prr_mps: 1.0 };
                let receiver = GnssSensor::new(None, (2.5, 0.1));
                assert!(seen.insert(receiver.key(&pr).unwrap()));
                assert!(seen.insert(receiver.key(&prr).unwrap()));
            }
        }
        assert_eq!(sat_of(0), None);
    }

    #[test]
    fn fixes_need_no_orbits_but_raw_observables_do() {
        let receiver = GnssSensor::new(None, (2.5, 0.1));
        let fix = GnssMeasurement::fix(Vector3::new(6.5e6, 0.0, 0.0), Vector3::zeros());
        let key = receiver.key(&fix).unwrap();
        assert!(receiver.channel::<12>(key).is_ok());
        assert_eq!(receiver.channel_name(&fix), "pvt");
        let pr = GnssMeasurement::Pseudorange {
            sat: SatId::gps(5),
            pr_m: 2.2e7,
        };
        let key = receiver.key(&pr).unwrap();
        let refused = receiver.channel::<15>(key).err().unwrap();
        assert_eq!(refused.code, "no_channel");
        assert!(refused.detail.contains("navigation data"), "{refused}");
    }
}
