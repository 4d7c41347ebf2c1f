//! # ascent-gnss
//!
//! GPS, GLONASS and Galileo for Ascent: readers for RINEX navigation
//! ([`nav`]) and observation ([`obs`]) files and SP3-c/d precise orbits
//! ([`sp3`]); broadcast orbits and clocks ([`gps`] by IS-GPS-200,
//! [`galileo`] by the Galileo OS SIS ICD, both on [`kepler`], [`glonass`]
//! by the GLONASS ICD, chosen per instant by [`ephemeris`]).
//!
//! Every reader returns a [`GnssError`] naming `file:line` for bad input;
//! none panics. Receiver models are in [`model`], single-point positioning
//! in [`spp`], the fusion-filter channels in [`channels`], the receiver's
//! measurements with their stage-1 checks in [`measurement`] and the
//! receiver as a pipeline's [`ascent_fusion::Sensor`] in [`sensor`]; the
//! library side of `ascent ephemeris` / `ascent inspect` is in [`tools`].
//!
//! ```
//! use ascent_gnss::{nav::read_nav, Broadcast, SatId, SatelliteSource};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
//!     .join("../../testdata/gnss/ESBC00DNK_R_20201770000_01D_MN.rnx.gz");
//! let eph = Broadcast::new(&read_nav(&path)?);
//! let t = ascent_core::time::parse_epoch("2020-06-25T06:00:00 GPST")?;
//! let g05 = eph.sat_state(SatId::gps(5), t)?;
//! assert!((g05.pos_m.norm() - 26.56e6).abs() < 0.2e6); // a GPS orbit radius
//! # Ok(())
//! # }
//! ```
#![forbid(unsafe_code)]

pub mod blocks;
pub mod channels;
pub mod crinex;
pub mod ephemeris;
pub mod error;
pub mod galileo;
pub mod glonass;
pub mod gps;
mod inspect;
pub mod kepler;
pub mod measurement;
pub mod model;
pub mod nav;
pub mod nav2;
pub mod obs;
pub mod obs2;
mod obs_header;
pub mod obs_writer;
pub mod sat;
pub mod sensor;
pub mod sp3;
pub mod sp3_source;
pub mod spp;
pub mod state;
pub mod table;
pub mod text;
pub mod tools;

// The crates this one's public types are made of, so that a user of this
// crate needs no version of them of their own (docs/guide.md, "From another
// workspace").
#[doc(no_inline)]
pub use ascent_core;
#[doc(no_inline)]
pub use ascent_fusion;
#[doc(no_inline)]
pub use hifitime;
#[doc(no_inline)]
pub use nalgebra;

pub use ephemeris::{Broadcast, SatelliteSource};
pub use error::{EphemerisError, ErrorKind, GnssError};
pub use measurement::{FixCovariance, GnssMeasurement};
pub use sat::{SatId, System};
pub use sensor::{GnssSensor, GnssSetup};
pub use sp3_source::Sp3Source;
pub use state::SatState;
pub use table::SatelliteTable;
