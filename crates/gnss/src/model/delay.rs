//! Propagation corrections as modifiers (in the manner of Orekit's
//! measurement modifiers): each a small type that gives its delay of one
//! signal path with the delay's own partials, with respect to the
//! antenna's height and the satellite's elevation. The range model
//! ([`super::predict`]) knows none of them by name: it sums the delays
//! [`Corrections::delays`] lists and chains their partials to the state
//! through the height's and the elevation's gradients.
//!
//! A new correction (a mapping function, a second ionosphere) is a new
//! type here and a field of [`Corrections`]; the range model is untouched.

use super::{iono, tropo};
use crate::ephemeris::SatelliteSource;
use crate::glonass::glonass_l1_hz;
use crate::nav::Klobuchar;
use crate::sat::{SatId, System};
use ascent_core::earth::SPEED_OF_LIGHT_MPS as C;
use ascent_core::geodetic::Geodetic;
use hifitime::Epoch;

/// Which propagation corrections the model applies.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Corrections {
    /// Klobuchar coefficients; `None` = no ionosphere.
    pub klobuchar: Option<Klobuchar>,
    /// Apply the troposphere.
    pub troposphere: bool,
}

impl Corrections {
    /// The delays these corrections apply, in the order they are summed
    /// (the ionosphere, then the troposphere).
    pub fn delays(&self) -> Delays {
        Delays {
            ionosphere: self.klobuchar.map(|klobuchar| Ionosphere { klobuchar }),
            troposphere: self.troposphere.then_some(Troposphere),
        }
    }
}

/// The delays of a [`Corrections`], owned, to iterate over.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Delays {
    ionosphere: Option<Ionosphere>,
    troposphere: Option<Troposphere>,
}

impl Delays {
    /// Each active delay with what it is, in summation order.
    pub fn iter(&self) -> impl Iterator<Item = (DelayKind, &dyn PathDelay)> {
        let iono = self
            .ionosphere
            .as_ref()
            .map(|d| (DelayKind::Ionosphere, d as &dyn PathDelay));
        let tropo = self
            .troposphere
            .as_ref()
            .map(|d| (DelayKind::Troposphere, d as &dyn PathDelay));
        iono.into_iter().chain(tropo)
    }

    /// Whether no delay is applied.
    pub fn is_empty(&self) -> bool {
        self.ionosphere.is_none() && self.troposphere.is_none()
    }
}

/// What a delay stands for, so that a prediction can report each part.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DelayKind {
    /// Dispersive: the ionosphere.
    Ionosphere,
    /// Non-dispersive: the neutral atmosphere.
    Troposphere,
}

/// One signal path, where a delay is evaluated.
#[derive(Clone, Copy)]
pub struct Path<'a> {
    /// The transmitting satellite.
    pub sat: SatId,
    /// Its ephemerides (a GLONASS satellite's frequency channel).
    pub source: &'a dyn SatelliteSource,
    /// The antenna, geodetic.
    pub antenna: &'a Geodetic,
    /// The satellite's elevation above the antenna's horizon, rad.
    pub elevation_rad: f64,
    /// Its azimuth, from north towards east, rad.
    pub azimuth_rad: f64,
    /// The receiver's time tag (GPST).
    pub t: Epoch,
}

/// A delay of one path with its partials.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Delay {
    /// Delay, m (added to the pseudorange).
    pub m: f64,
    /// ∂delay/∂(antenna height), m/m.
    pub d_height: f64,
    /// ∂delay/∂(elevation), m/rad.
    pub d_elevation: f64,
}

/// A propagation correction: its delay of a path, and with `partials` the
/// delay's partials (NaN without them, for a simulator, which needs only
/// the value).
pub trait PathDelay {
    /// The delay of `path`.
    fn delay(&self, path: &Path<'_>, partials: bool) -> Delay;
}

/// The GPS broadcast ionosphere (Klobuchar, [`iono::klobuchar_delay_s`])
/// faded with the antenna's height by a Chapman layer
/// ([`iono::fraction_above`]), scaled to a GLONASS satellite's frequency
/// by 1/f². The elevation partial is a central difference of the
/// Klobuchar formula (its piecewise clamps have no closed derivative).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ionosphere {
    /// The broadcast coefficients.
    pub klobuchar: Klobuchar,
}

/// Step of the elevation central difference, rad: far above rounding,
/// far below the formula's curvature scale (a degree).
const ELEVATION_STEP_RAD: f64 = 1e-6;
/// A GLONASS L1 carrier for a satellite whose channel is unknown, Hz
/// (ICD GLONASS 5.1, 1602 MHz at channel 0).
const GLONASS_L1_DEFAULT_HZ: f64 = 1602.0e6;

impl PathDelay for Ionosphere {
    fn delay(&self, path: &Path<'_>, partials: bool) -> Delay {
        let geo = path.antenna;
        let sow = path.t.to_gpst_seconds().rem_euclid(86_400.0);
        let az = path.azimuth_rad;
        let l1 = |e: f64| {
            iono::klobuchar_delay_s(&self.klobuchar, geo.lat_rad, geo.lon_rad, e, az, sow) * C
        };
        let el = path.elevation_rad;
        let at_l1 = l1(el);
        let dl1_de = if partials {
            (l1(el + ELEVATION_STEP_RAD) - l1(el - ELEVATION_STEP_RAD)) / (2.0 * ELEVATION_STEP_RAD)
        } else {
            f64::NAN
        };
        let scale = match path.sat.system {
            System::Glonass => {
                let f = path
                    .source
                    .glonass_channel(path.sat)
                    .map_or(GLONASS_L1_DEFAULT_HZ, glonass_l1_hz);
                (iono::GPS_L1_HZ / f).powi(2)
            }
            _ => 1.0,
        };
        let (frac, dfrac) = iono::fraction_above(geo.alt_m);
        Delay {
            m: at_l1 * scale * frac,
            d_height: at_l1 * scale * dfrac,
            d_elevation: dl1_de * scale * frac,
        }
    }
}

/// The neutral atmosphere that vanishes as the vehicle climbs
/// ([`tropo::slant_delay_m`]: Saastamoinen's hydrostatic zenith delay and a
/// wet one, each decaying with its scale height, mapped by RTCA DO-229D).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Troposphere;

impl PathDelay for Troposphere {
    fn delay(&self, path: &Path<'_>, _partials: bool) -> Delay {
        let (m, [d_height, d_elevation]) =
            tropo::slant_delay_m(path.antenna.alt_m, path.elevation_rad);
        Delay {
            m,
            d_height,
            d_elevation,
        }
    }
}
