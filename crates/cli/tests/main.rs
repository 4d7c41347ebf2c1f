//! The ascent-cli integration tests as one binary: each file below is a
//! module, so the suite links once (CI time and disk), not once per file.

mod bound;
mod calibrate;
mod cli;
mod common;
mod precise_orbits;
mod streaming;
