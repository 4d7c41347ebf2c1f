//! The ascent-gnss integration tests as one binary: each file below is a
//! module, so the suite links once (CI time and disk), not once per file.

mod bad_input;
mod channels;
mod common;
mod crinex;
mod model;
mod nav;
mod obs;
mod orbits;
mod precise;
mod rinex2;
mod rinex2_nav;
mod spp;
mod tools;
