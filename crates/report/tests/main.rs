//! The ascent-report integration tests as one binary: each file below is a
//! module, so the suite links once (CI time and disk), not once per file.

mod envelope;
mod parts;
mod report_set;
