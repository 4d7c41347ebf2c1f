//! The ascent-sim integration tests as one binary: each file below is a
//! module, so the suite links once (CI time and disk), not once per file.

mod ascent;
mod export;
mod flight_to_flight;
mod observed;
mod sensors_common;
mod sensors_gnss;
mod sensors_radar;
mod sensors_units;
