//! # ascent-radar
//!
//! Ground tracking radar for Ascent (paper sections 3, 4 and 6):
//!
//! - [`station`]: tracking stations from the contract's CSV or a TOML table,
//!   with what each measures, its noise, elevation mask, maximum range and rate.
//! - [`geometry`], [`light_time`], [`refraction`], [`model`]: the measurement
//!   model (paper eq. 7) of slant range, azimuth and elevation, predicted from
//!   the deviation state through SSK → ECEF → SKIP, with light time and Earth
//!   rotation, an optional refraction correction and analytic partials.
//! - [`edit`]: the paper's stage-1 editing, a disposition for every measurement.
//! - [`measurement`], [`csv`], [`tdm`]: measurements as read from the
//!   contract's radar CSV and from CCSDS TDM (KVN and XML), and a TDM writer.
//! - [`channel`]: [`channel::RadarChannel`], one filter channel per station.
//! - [`inspect`]: what a radar-related file holds, for `ascent inspect`.
//!
//! ```
//! use ascent_radar::station::read_stations_csv;
//! let text = "name,lat_deg,lon_deg,alt_m\nBaikonur,45.92,63.34,90\n";
//! let stations = read_stations_csv(text, "stations.csv").unwrap();
//! assert_eq!(stations[0].name, "Baikonur");
//! ```
#![forbid(unsafe_code)]

pub mod calibration;
pub mod channel;
pub mod csv;
pub mod edit;
pub mod geometry;
pub mod inspect;
pub mod light_time;
pub mod measurement;
pub mod model;
pub mod refraction;
pub mod sensor;
pub mod station;
mod station_csv;
mod station_toml;
pub mod tdm;
mod text;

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
