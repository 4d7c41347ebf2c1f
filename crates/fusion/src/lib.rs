//! # ascent-fusion
//!
//! One Kalman filter for every measurement channel (paper eq. 8–13), with
//! the paper's two-stage rejection applied per channel. The filter knows no
//! sensor: sensors plug in through [`channel::Channel`].
#![forbid(unsafe_code)]

pub mod channel;
pub mod state;
