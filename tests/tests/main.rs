//! The workspace integration tests as one binary: each file below is a
//! module, so the suite links once (CI time and disk), not once per file.

mod aero;
mod architecture;
mod bound;
mod calibration;
mod coast_gravity;
mod contingency;
mod cutoff_watch;
mod default_scenario;
mod doppler;
mod ephemeris_hours;
mod event_window;
mod faults;
mod filter_options;
mod galileo;
mod one_pass;
mod reacquisition;
mod real_flights;
mod serde_gnss;
mod smoothing;
mod staging_window;
mod stream;
mod wild_tags;
