//! # ascent-orbit
//!
//! The first orbit from the state vector at engine cutoff, as the paper's
//! table 6 gives it: perigee and apogee heights, period and inclination,
//! with their σ propagated from the state covariance.
//!
//! ```
//! use ascent_core::earth::WGS84;
//! use ascent_orbit::FirstOrbit;
//! use nalgebra::Vector3;
//! // A 51.6° orbit 220 km up, at its ascending node.
//! let r0 = WGS84.a_m + 220e3;
//! let v = (WGS84.gm_m3ps2 / r0).sqrt();
//! let (s, c) = 51.6f64.to_radians().sin_cos();
//! let orbit = FirstOrbit::from_inertial(&Vector3::new(r0, 0.0, 0.0), &Vector3::new(0.0, v * c, v * s), &WGS84)?;
//! assert!((orbit.incl_deg - 51.6).abs() < 1e-9);
//! assert!((orbit.period_min - 88.8).abs() < 0.3);
//! # Ok::<(), ascent_orbit::OrbitError>(())
//! ```
#![forbid(unsafe_code)]

pub mod elements;
mod first_orbit;
pub mod impact;
pub mod oem;
pub mod opm;
pub mod propagate;
mod sigma;

// The crates this one's public types are made of, so that a user of this
// crate needs no version of them of their own (docs/guide.md, "From another
// workspace").
#[doc(no_inline)]
pub use ascent_core;
#[doc(no_inline)]
pub use hifitime;
#[doc(no_inline)]
pub use nalgebra;

pub use first_orbit::{FirstOrbit, OrbitError};
pub use sigma::{orbit_sigma, OrbitSigma};
