//! The ascent-track integration tests as one binary: each file below is a
//! module, so the suite links once (CI time and disk), not once per file.

mod ballistic_arc;
mod feed;
mod files;
mod serde_form;
