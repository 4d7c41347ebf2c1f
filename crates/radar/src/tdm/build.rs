//! Builds a [`Tdm`] from the keyword events that the KVN and XML readers
//! produce, so that both forms share one set of checks.

use super::epoch::{parse_tdm_epoch, TimeSystem};
use super::keywords::{is_data, is_metadata, split_index, HEADER};
use super::{DataLine, Header, Metadata, Segment, Tdm, TdmFormat};
use crate::measurement::{ReadError, ReadErrorKind};
use crate::text::excerpt;

/// One syntactic item of a TDM.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Event {
    /// `CCSDS_TDM_VERS` and its value.
    Version(String),
    /// A COMMENT in whatever section is open.
    Comment(String),
    /// Start of a metadata block.
    MetaStart,
    /// `KEY = value` in the header or a metadata block.
    KeyValue(String, String),
    /// End of a metadata block.
    MetaStop,
    /// Start of a data block.
    DataStart,
    /// A data line: keyword, epoch text, value text.
    Data(String, String, String),
    /// End of a data block.
    DataStop,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    Start,
    Header,
    Meta,
    AfterMeta,
    Data,
    AfterData,
}

/// The `CCSDS_TDM_VERS` values this reader knows the keywords of.
const SUPPORTED_VERSIONS: [&str; 2] = ["1.0", "2.0"];

/// Metadata keywords whose values must be numbers.
const NUMERIC: [&str; 16] = [
    "INTEGRATION_INTERVAL",
    "FREQ_OFFSET",
    "RANGE_MODULUS",
    "TURNAROUND_NUMERATOR",
    "TURNAROUND_DENOMINATOR",
    "INTERPOLATION_DEGREE",
    "DOPPLER_COUNT_BIAS",
    "DOPPLER_COUNT_SCALE",
    "CORRECTION_ANGLE_1",
    "CORRECTION_ANGLE_2",
    "CORRECTION_DOPPLER",
    "CORRECTION_MAG",
    "CORRECTION_RANGE",
    "CORRECTION_RCS",
    "CORRECTION_RECEIVE",
    "CORRECTION_TRANSMIT",
];

#[derive(Debug)]
pub(crate) struct Builder {
    source: String,
    format: TdmFormat,
    state: State,
    version: String,
    header: Header,
    segments: Vec<Segment>,
    meta: Vec<(String, String, usize)>,
    meta_comments: Vec<String>,
    last_line: usize,
    /// Segments closed and taken out by [`Builder::take_closed`].
    closed: usize,
}

impl Builder {
    pub(crate) fn new(source: &str, format: TdmFormat) -> Self {
        Self {
            source: source.to_string(),
            format,
            state: State::Start,
            version: String::new(),
            header: Header::default(),
            segments: Vec::new(),
            meta: Vec::new(),
            meta_comments: Vec::new(),
            last_line: 0,
            closed: 0,
        }
    }

    /// The file's name, as errors give it.
    pub(crate) fn source(&self) -> &str {
        &self.source
    }

    fn err(&self, line: usize, kind: ReadErrorKind) -> ReadError {
        ReadError::new(&self.source, line, kind)
    }

    fn structure(&self, line: usize, what: &str) -> ReadError {
        self.err(line, ReadErrorKind::Structure(what.to_string()))
    }

    /// Takes one event found at `line`.
    pub(crate) fn push(&mut self, line: usize, event: Event) -> Result<(), ReadError> {
        use State::*;
        self.last_line = line;
        match (self.state, event) {
            (Start, Event::Version(v)) => {
                // Versions 1 and 2 of CCSDS 503.0 (Blue Books B-1, B-2):
                // a later one may change what a keyword means.
                if !SUPPORTED_VERSIONS.contains(&v.trim()) {
                    let reason = "versions 1.0 and 2.0 of CCSDS 503.0 are read";
                    return Err(self.bad_value(line, "CCSDS_TDM_VERS", reason));
                }
                self.version = v;
                self.state = Header;
            }
            (Start, _) => return Err(self.structure(line, "a TDM must start with CCSDS_TDM_VERS")),
            (Header, Event::Comment(c)) => self.header.comments.push(c),
            (Header, Event::KeyValue(k, v)) => self.header_key(line, k, v)?,
            (Header | AfterData, Event::MetaStart) => {
                self.check_header(line)?;
                self.state = Meta;
            }
            (Meta, Event::Comment(c)) => self.meta_comments.push(c),
            (Meta, Event::KeyValue(k, v)) => self.meta_key(line, k, v)?,
            (Meta, Event::MetaStop) => {
                let metadata = self.finish_metadata(line)?;
                self.segments.push(Segment {
                    line,
                    metadata,
                    data_comments: Vec::new(),
                    data: Vec::new(),
                });
                self.state = AfterMeta;
            }
            (AfterMeta, Event::DataStart) => self.state = Data,
            (Data, Event::Comment(c)) => {
                if let Some(s) = self.segments.last_mut() {
                    s.data_comments.push(c);
                }
            }
            (Data, Event::Data(k, e, v)) => self.data_line(line, k, &e, &v)?,
            (Data, Event::KeyValue(k, _)) => return Err(self.unknown(line, &k)),
            (Data, Event::DataStop) => self.state = AfterData,
            (state, event) => {
                let what = format!("{} not allowed {}", describe(&event), where_(state));
                return Err(self.structure(line, &what));
            }
        }
        Ok(())
    }

    fn unknown(&self, line: usize, keyword: &str) -> ReadError {
        self.err(line, ReadErrorKind::UnknownKeyword(excerpt(keyword, 40)))
    }

    fn header_key(&mut self, line: usize, k: String, v: String) -> Result<(), ReadError> {
        match k.as_str() {
            "CREATION_DATE" => self.header.creation_date = v,
            "ORIGINATOR" => self.header.originator = v,
            _ if HEADER.contains(&k.as_str()) => self.header.other.push((k, v)),
            _ => return Err(self.unknown(line, &k)),
        }
        Ok(())
    }

    fn check_header(&self, line: usize) -> Result<(), ReadError> {
        if self.segments.is_empty() && self.closed == 0 {
            for (k, v) in [
                ("CREATION_DATE", &self.header.creation_date),
                ("ORIGINATOR", &self.header.originator),
            ] {
                if v.is_empty() {
                    return Err(
                        self.err(line, ReadErrorKind::Missing(format!("header keyword {k}")))
                    );
                }
            }
        }
        Ok(())
    }

    fn meta_key(&mut self, line: usize, k: String, v: String) -> Result<(), ReadError> {
        if !is_metadata(&k) {
            return Err(self.unknown(line, &k));
        }
        if self.meta.iter().any(|(key, _, _)| *key == k) {
            return Err(self.structure(line, &format!("{k} given twice in one metadata block")));
        }
        let numeric = NUMERIC.contains(&k.as_str())
            || k.starts_with("TRANSMIT_DELAY_")
            || k.starts_with("RECEIVE_DELAY_");
        if numeric && v.trim().parse::<f64>().is_err() {
            let kind = ReadErrorKind::BadNumber {
                field: k,
                text: excerpt(&v, 40),
            };
            return Err(self.err(line, kind));
        }
        self.meta.push((k, v, line));
        Ok(())
    }

    fn finish_metadata(&mut self, stop_line: usize) -> Result<Metadata, ReadError> {
        let entries = std::mem::take(&mut self.meta);
        let find = |k: &str| entries.iter().find(|(key, _, _)| key == k);
        let Some((_, ts, ts_line)) = find("TIME_SYSTEM") else {
            return Err(self.err(
                stop_line,
                ReadErrorKind::Missing("metadata keyword TIME_SYSTEM".into()),
            ));
        };
        let time_system = TimeSystem::parse(ts)
            .ok_or_else(|| self.err(*ts_line, ReadErrorKind::TimeSystem(excerpt(ts, 20))))?;
        let mut participants = Vec::new();
        let mut path = None;
        let mut other = Vec::new();
        for (k, v, line) in &entries {
            let v = v.trim();
            match k.as_str() {
                "TIME_SYSTEM" => {}
                "PATH" => {
                    path = Some(
                        parse_path(v)
                            .ok_or_else(|| self.bad_value(*line, k, "not a list like 1,2,1"))?,
                    )
                }
                "START_TIME" | "STOP_TIME" => {
                    parse_tdm_epoch(v, time_system).map_err(|e| {
                        self.err(
                            *line,
                            ReadErrorKind::BadEpoch {
                                text: excerpt(v, 40),
                                reason: e.to_string(),
                            },
                        )
                    })?;
                    other.push((k.clone(), v.to_string()));
                }
                "CORRECTIONS_APPLIED" if v != "YES" && v != "NO" => {
                    return Err(self.bad_value(*line, k, "must be YES or NO"));
                }
                // A single difference is between two paths, not a range:
                // it had been read as a two-way range.
                "MODE" if v != "SEQUENTIAL" => {
                    let reason = "only SEQUENTIAL is read (SINGLE_DIFF data are differences)";
                    return Err(self.bad_value(*line, k, reason));
                }
                _ => match split_index(k) {
                    Some(("PARTICIPANT", n)) => participants.push((n, v.to_string())),
                    _ => other.push((k.clone(), v.to_string())),
                },
            }
        }
        participants.sort();
        if !participants.iter().any(|(n, _)| *n == 1) {
            return Err(self.err(
                stop_line,
                ReadErrorKind::Missing("metadata keyword PARTICIPANT_1".into()),
            ));
        }
        for (k, v, line) in entries.iter().filter(|(k, _, _)| k.starts_with("PATH")) {
            let ok = parse_path(v.trim())
                .is_some_and(|p| p.iter().all(|n| participants.iter().any(|(i, _)| i == n)));
            if !ok {
                return Err(self.bad_value(*line, k, "refers to a participant not defined"));
            }
        }
        Ok(Metadata {
            comments: std::mem::take(&mut self.meta_comments),
            time_system,
            participants,
            path,
            other,
        })
    }

    fn bad_value(&self, line: usize, field: &str, reason: &str) -> ReadError {
        self.err(
            line,
            ReadErrorKind::BadValue {
                field: field.to_string(),
                reason: reason.to_string(),
            },
        )
    }

    fn data_line(
        &mut self,
        line: usize,
        k: String,
        epoch: &str,
        value: &str,
    ) -> Result<(), ReadError> {
        if !is_data(&k) {
            return Err(self.unknown(line, &k));
        }
        let Some(segment) = self.segments.last() else {
            return Err(self.structure(line, "data before any metadata"));
        };
        let epoch = parse_tdm_epoch(epoch, segment.metadata.time_system).map_err(|e| {
            self.err(
                line,
                ReadErrorKind::BadEpoch {
                    text: excerpt(epoch, 40),
                    reason: e.to_string(),
                },
            )
        })?;
        let value: f64 = value.trim().parse().map_err(|_| {
            self.err(
                line,
                ReadErrorKind::BadNumber {
                    field: k.clone(),
                    text: excerpt(value, 40),
                },
            )
        })?;
        if let Some(s) = self.segments.last_mut() {
            s.data.push(DataLine {
                keyword: k,
                epoch,
                value,
                line,
            });
        }
        Ok(())
    }

    /// The segment a `DataStop` just closed, taken out (a reader that
    /// streams keeps one segment at a time).
    pub(crate) fn take_closed(&mut self) -> Option<Segment> {
        if self.state == State::AfterData {
            self.closed += 1;
            self.segments.pop()
        } else {
            None
        }
    }

    /// Ends the message; every block must be closed.
    pub(crate) fn finish(self) -> Result<Tdm, ReadError> {
        match self.state {
            State::AfterData => Ok(Tdm {
                version: self.version,
                header: self.header,
                segments: self.segments,
                format: self.format,
            }),
            State::Start => Err(self.structure(self.last_line, "empty: no CCSDS_TDM_VERS")),
            State::Header => Err(self.structure(self.last_line, "no segment (META_START)")),
            s => Err(self.structure(self.last_line, &format!("message ends {}", where_(s)))),
        }
    }
}

fn parse_path(v: &str) -> Option<Vec<u8>> {
    let p: Option<Vec<u8>> = v
        .split(',')
        .map(|n| n.trim().parse().ok().filter(|n| (1..=5).contains(n)))
        .collect();
    p.filter(|p| p.len() >= 2)
}

fn describe(e: &Event) -> String {
    match e {
        Event::Version(_) => "CCSDS_TDM_VERS".into(),
        Event::Comment(_) => "COMMENT".into(),
        Event::MetaStart => "META_START".into(),
        Event::KeyValue(k, _) | Event::Data(k, _, _) => excerpt(k, 40),
        Event::MetaStop => "META_STOP".into(),
        Event::DataStart => "DATA_START".into(),
        Event::DataStop => "DATA_STOP".into(),
    }
}

fn where_(s: State) -> &'static str {
    match s {
        State::Start => "before CCSDS_TDM_VERS",
        State::Header => "in the header",
        State::Meta => "inside a metadata block (no META_STOP)",
        State::AfterMeta => "between META_STOP and DATA_START",
        State::Data => "inside a data block (no DATA_STOP)",
        State::AfterData => "after DATA_STOP",
    }
}
