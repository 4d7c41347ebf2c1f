//! # ascent-core
//!
//! The ground Ascent stands on: time scales ([`time`]), Earth models
//! ([`earth`], [`geodetic`]), the frames of the launch problem ([`frames`])
//! and the nominal trajectory table ([`nominal`]).
//!
//! ```
//! use ascent_core::{earth::WGS84, geodetic::Geodetic, frames::LocalFrame};
//! // Baikonur, aiming at 62°: where is a point 10 km up, in the launch frame?
//! let site = Geodetic::from_degrees(45.92, 63.34, 90.0);
//! let ssk = LocalFrame::launch(&site, 62f64.to_radians(), &WGS84);
//! let up = Geodetic { alt_m: 10_090.0, ..site }.to_ecef(&WGS84);
//! let r_ssk_m = ssk.position_from_ecef(&up);
//! assert!((r_ssk_m.y - 10_000.0).abs() < 1e-6);
//! ```
#![forbid(unsafe_code)]

pub mod atmosphere;
pub mod earth;
pub mod frames;
pub mod geodetic;
pub mod gravity;
pub mod hermite;
pub mod nominal;
mod nominal_csv;
pub mod place;
pub mod time;

// The crates this one's public types are made of, so that a user of this
// crate needs no version of them of their own (docs/guide.md, "From another
// workspace").
#[doc(no_inline)]
pub use hifitime;
#[doc(no_inline)]
pub use nalgebra;
