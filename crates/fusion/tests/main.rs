//! The ascent-fusion integration tests as one binary: each file below is a
//! module, so the suite links once (CI time and disk), not once per file.

mod bound;
mod chi2_reference;
mod common;
mod conservative;
mod consistency;
mod epoch_test;
mod imm;
mod lockout;
mod model_c_series;
mod nominal_swap;
mod optimality;
mod process_models;
mod process_step;
mod rejection;
mod restart_block;
mod serde_form;
mod smoother;
mod spd_property;
mod step;
