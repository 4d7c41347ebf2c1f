//! # ascent-gnss
//!
//! GPS and GLONASS for Ascent: readers for RINEX 3 navigation
//! ([`nav`]) and observation ([`obs`]) files and SP3-c/d precise orbits
//! ([`sp3`]); broadcast orbits and clocks ([`gps`] by IS-GPS-200,
//! [`glonass`] by the GLONASS ICD, chosen per instant by [`ephemeris`]).
//!
//! Every reader returns a [`GnssError`] naming `file:line` for bad input;
//! none panics.
#![forbid(unsafe_code)]

pub mod channels;
pub mod ephemeris;
pub mod error;
pub mod glonass;
pub mod gps;
mod inspect;
pub mod model;
pub mod nav;
pub mod obs;
mod obs_header;
pub mod sat;
pub mod sp3;
pub mod spp;
pub mod state;
pub mod text;
pub mod tools;

pub use ephemeris::{Broadcast, SatelliteSource};
pub use error::{EphemerisError, ErrorKind, GnssError};
pub use sat::{SatId, System};
pub use state::SatState;
