//! CCSDS Tracking Data Messages (CCSDS 503.0-B-1, 2007; 503.0-B-2, 2020)
//! in KVN and XML: a reader into [`Tdm`] ([`read_tdm`], which recognises the
//! form), the radar measurements it holds ([`Tdm::radar_measurements`]), and
//! a KVN writer ([`write_tdm_kvn`], [`radar_tdm`]).
//!
//! Every keyword of the standard is recognised; an unknown one, a bad
//! number or a bad date is a [`ReadError`] with file and line. Data types
//! Ascent does not use (Doppler, frequencies, …) are read, then skipped with
//! a recorded reason by [`Tdm::radar_measurements`].

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

mod build;
mod convert;
mod epoch;
mod keywords;
mod kvn;
mod writer;
mod xml;
mod xml_stream;

pub use convert::{RadarData, SkipReason, Skipped};
pub use epoch::{format_tdm_epoch, parse_tdm_epoch, TdmEpochError, TimeSystem};
pub use kvn::{read_tdm_kvn, TdmKvnSegments};
pub use writer::{radar_tdm, write_tdm_kvn, TdmWriteOptions};
pub use xml::{read_tdm_xml, MAX_XML_DEPTH, MAX_XML_NODES};
pub use xml_stream::{TdmXmlSegments, MAX_XML_PIECE_BYTES};

use crate::measurement::ReadError;
use hifitime::Epoch;

/// Which serialisation a TDM was read from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TdmFormat {
    /// Keyword = value notation.
    Kvn,
    /// XML.
    Xml,
}

/// A whole TDM.
#[derive(Debug, Clone, PartialEq)]
pub struct Tdm {
    /// `CCSDS_TDM_VERS` (e.g. `1.0`).
    pub version: String,
    /// The header.
    pub header: Header,
    /// The segments, in file order.
    pub segments: Vec<Segment>,
    /// The form it was read from.
    pub format: TdmFormat,
}

/// The TDM header.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Header {
    /// COMMENT lines.
    pub comments: Vec<String>,
    /// CREATION_DATE, as written.
    pub creation_date: String,
    /// ORIGINATOR.
    pub originator: String,
    /// MESSAGE_ID and CLASSIFICATION (TDM 2.0), when given.
    pub other: Vec<(String, String)>,
}

/// One metadata block and its data.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Line of META_START (XML: of `<segment>`).
    pub line: usize,
    /// The metadata.
    pub metadata: Metadata,
    /// Data COMMENT lines.
    pub data_comments: Vec<String>,
    /// The data lines, in file order.
    pub data: Vec<DataLine>,
}

/// The metadata of a segment: what Ascent interprets, and the rest verbatim.
#[derive(Debug, Clone, PartialEq)]
pub struct Metadata {
    /// COMMENT lines.
    pub comments: Vec<String>,
    /// TIME_SYSTEM.
    pub time_system: TimeSystem,
    /// PARTICIPANT_n, as (n, name).
    pub participants: Vec<(u8, String)>,
    /// PATH as participant indices, e.g. [1, 2, 1].
    pub path: Option<Vec<u8>>,
    /// Every other metadata keyword with its value as written, in order
    /// (TIME_SYSTEM, PARTICIPANT_n and PATH excluded).
    pub other: Vec<(String, String)>,
}

impl Metadata {
    /// The value of a keyword kept in [`Metadata::other`].
    pub fn get(&self, keyword: &str) -> Option<&str> {
        self.other
            .iter()
            .find(|(k, _)| k == keyword)
            .map(|(_, v)| v.as_str())
    }

    /// The name of participant `n`.
    pub fn participant(&self, n: u8) -> Option<&str> {
        self.participants
            .iter()
            .find(|(i, _)| *i == n)
            .map(|(_, s)| s.as_str())
    }
}

/// One data line: keyword, epoch and value.
#[derive(Debug, Clone, PartialEq)]
pub struct DataLine {
    /// The data keyword, e.g. `RANGE`, `ANGLE_1`.
    pub keyword: String,
    /// The time tag.
    pub epoch: Epoch,
    /// The value, in the units the metadata implies.
    pub value: f64,
    /// 1-based line.
    pub line: usize,
}

impl Tdm {
    /// Number of data lines in all segments.
    pub fn data_count(&self) -> usize {
        self.segments.iter().map(|s| s.data.len()).sum()
    }

    /// First and last data time tag, if any.
    pub fn span(&self) -> Option<(Epoch, Epoch)> {
        let mut epochs = self
            .segments
            .iter()
            .flat_map(|s| s.data.iter().map(|d| d.epoch));
        let first = epochs.next()?;
        Some(epochs.fold((first, first), |(a, b), e| (a.min(e), b.max(e))))
    }
}

/// Reads a TDM in either form: XML if the first non-blank character is `<`,
/// KVN otherwise. `source` names the file in errors.
pub fn read_tdm(text: &str, source: &str) -> Result<Tdm, ReadError> {
    if text.trim_start().starts_with('<') {
        read_tdm_xml(text, source)
    } else {
        read_tdm_kvn(text, source)
    }
}
