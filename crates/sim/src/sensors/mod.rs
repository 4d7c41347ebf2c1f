//! Sensor simulation: radar stations and the onboard GNSS receiver observing
//! a truth trajectory.
