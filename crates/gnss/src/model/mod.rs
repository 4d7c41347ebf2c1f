//! Receiver measurement models for a vehicle in flight: pseudorange and
//! pseudorange-rate with light time solved iteratively, Earth rotation
//! during signal flight (Sagnac), satellite clock with relativity and TGD,
//! receiver clock bias and drift, a GLONASS − GPS offset, and ionosphere and
//! troposphere that fade as the vehicle climbs ([`iono`], [`tropo`]), applied
//! as modifiers with their own partials ([`delay`]).

pub mod delay;
pub mod iono;
mod range;
pub mod tropo;

pub use delay::{Corrections, Delay, DelayKind, Ionosphere, Path, PathDelay, Troposphere};
pub use range::{
    predict, predict_at, predict_observables, predict_observables_at, wavelength_m, Antenna,
    Prediction, Receiver,
};
