//! The KVN form of a TDM: `KEYWORD = value` lines, `COMMENT` lines and the
//! META_START/META_STOP, DATA_START/DATA_STOP markers; data lines are
//! `KEYWORD = epoch value`.

use super::build::{Builder, Event};
use super::{Segment, Tdm, TdmFormat};
use crate::measurement::{ReadError, ReadErrorKind};
use crate::text::excerpt;

/// Reads a TDM in KVN; `source` names the file in errors.
pub fn read_tdm_kvn(text: &str, source: &str) -> Result<Tdm, ReadError> {
    let mut builder = Builder::new(source, TdmFormat::Kvn);
    let mut in_data = false;
    for (i, raw) in text.lines().enumerate() {
        if let Some(event) = event(raw, i + 1, source, &mut in_data)? {
            builder.push(i + 1, event)?;
        }
    }
    builder.finish()
}

/// A TDM in KVN fed one line at a time, handing out each segment as its
/// `DATA_STOP` closes it: the same checks as [`read_tdm_kvn`], with one
/// segment held.
#[derive(Debug)]
pub struct TdmKvnSegments {
    builder: Builder,
    in_data: bool,
}

impl TdmKvnSegments {
    /// A reader of the file `source` (named in errors).
    pub fn new(source: &str) -> Self {
        Self {
            builder: Builder::new(source, TdmFormat::Kvn),
            in_data: false,
        }
    }

    /// Takes line `line` (1-based); the segment it closes, if it closes one.
    pub fn line(&mut self, line: usize, raw: &str) -> Result<Option<Segment>, ReadError> {
        match event(raw, line, self.builder.source(), &mut self.in_data)? {
            Some(event) => {
                self.builder.push(line, event)?;
                Ok(self.builder.take_closed())
            }
            None => Ok(None),
        }
    }

    /// Ends the message: an error if a block is left open or there was no
    /// segment.
    pub fn finish(self) -> Result<(), ReadError> {
        self.builder.finish().map(|_| ())
    }
}

/// The event of one KVN line (`None` for a blank line).
fn event(
    raw: &str,
    line: usize,
    source: &str,
    in_data: &mut bool,
) -> Result<Option<Event>, ReadError> {
    let t = raw.trim();
    if t.is_empty() {
        return Ok(None);
    }
    let event = match t {
        "META_START" => Event::MetaStart,
        "META_STOP" => Event::MetaStop,
        "DATA_START" => {
            *in_data = true;
            Event::DataStart
        }
        "DATA_STOP" => {
            *in_data = false;
            Event::DataStop
        }
        _ => match comment_text(t) {
            Some(text) => Event::Comment(text.trim().to_string()),
            None => key_value(t, *in_data).map_err(|kind| ReadError::new(source, line, kind))?,
        },
    };
    Ok(Some(event))
}

/// The text of a `COMMENT` line (`COMMENT` alone, or followed by a blank).
fn comment_text(t: &str) -> Option<&str> {
    let rest = t.strip_prefix("COMMENT")?;
    (rest.is_empty() || rest.starts_with([' ', '\t'])).then_some(rest)
}

fn key_value(t: &str, in_data: bool) -> Result<Event, ReadErrorKind> {
    let Some((key, value)) = t.split_once('=') else {
        return Err(ReadErrorKind::Structure(format!(
            "expected KEYWORD = value, got {:?}",
            excerpt(t, 40)
        )));
    };
    let (key, value) = (key.trim(), value.trim());
    if key.is_empty() || key.contains(char::is_whitespace) {
        return Err(ReadErrorKind::Structure(format!(
            "bad keyword {:?}",
            excerpt(key, 40)
        )));
    }
    if key == "CCSDS_TDM_VERS" {
        return Ok(Event::Version(value.to_string()));
    }
    if !in_data {
        return Ok(Event::KeyValue(key.to_string(), value.to_string()));
    }
    let mut tokens = value.split_whitespace();
    match (tokens.next(), tokens.next(), tokens.next()) {
        (Some(epoch), Some(v), None) => Ok(Event::Data(
            key.to_string(),
            epoch.to_string(),
            v.to_string(),
        )),
        _ => Err(ReadErrorKind::Structure(format!(
            "{}: expected `epoch value`, got {:?}",
            excerpt(key, 40),
            excerpt(value, 60)
        ))),
    }
}
