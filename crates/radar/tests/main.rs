//! The ascent-radar integration tests as one binary: each file below is a
//! module, so the suite links once (CI time and disk), not once per file.

mod channel;
mod common;
mod fuzz_readers;
mod fuzz_regressions;
mod hostile;
mod inspect;
mod light_time;
mod model_fd;
mod orekit;
mod radar_csv;
mod tdm_files;
mod tdm_writer;
mod tdm_xml_stream;
