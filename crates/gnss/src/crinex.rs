//! Hatanaka-compressed observation files: Compact RINEX 1.0 (of RINEX 2)
//! and 3.0 (of RINEX 3 and 4), decompressed line by line into the RINEX
//! text the observation readers take.
//!
//! Format: Y. Hatanaka, "A Compression Format and Tools for GNSS
//! Observation Data", Bulletin of the Geographical Survey Institute 55
//! (2008), and the CRINEX 3.0 notes of RNXCMP 4.x. In short: the epoch
//! line is a text difference against the previous one (a blank keeps the
//! old character, `&` writes a blank), the receiver clock and every
//! observable are integers in the last written digit, sent as differences
//! of up to fifth order (`n&value` starts an arc of order n), and the
//! LLI/SSI flags are a text difference per satellite. The output equals
//! that of the reference `crx2rnx` byte for byte (tests against its
//! output on files of three archives): headers and lines lose trailing
//! blanks, observables below 1 lose their leading zero (`   .123`).
//!
//! Stricter than `crx2rnx`: a corrupt epoch is an error at its line, not
//! skipped, and a value that does not fit its RINEX field is an error.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::error::{ErrorKind, GnssError};
use crate::text::Lines;
use std::fmt::Write as _;

/// Highest difference order of an arc (Hatanaka 2008; `crx2rnx` 4.x).
pub const MAX_DIFF_ORDER: usize = 5;
/// Most observation types per system, as `crx2rnx` allows.
pub const MAX_TYPES: usize = 100;
/// Most satellites in one epoch: the RINEX count field has three digits.
pub const MAX_SATS: usize = 999;

/// Decimals of the receiver clock offset: RINEX 2 writes F12.9, RINEX 3
/// F15.12.
const CLOCK_DECIMALS_V2: usize = 9;
const CLOCK_DECIMALS_V3: usize = 12;
/// An event line longer than this carries the count of its records
/// (`crx2rnx`; the count starts at column 30 in RINEX 2, 33 in RINEX 3).
const EVENT_COUNT_AFTER: usize = 29;
/// Observables are F14.3 (RINEX 2 and 3).
const VALUE_WIDTH: usize = 14;
const VALUE_DECIMALS: usize = 3;
/// RINEX 2 writes 12 satellites per epoch line, 5 observables per line.
const SATS_PER_LINE_V2: usize = 12;
const VALUES_PER_LINE_V2: usize = 5;

/// Whether `text` is a Compact RINEX file (its first line's label).
pub fn is_compact(text: &str) -> bool {
    let first = text.lines().next().unwrap_or("");
    crate::text::label(first) == "CRINEX VERS   / TYPE"
}

/// Decompresses a whole Compact RINEX text; `file` names it in errors.
pub fn decompress(file: &str, text: &str) -> Result<String, GnssError> {
    let mut lines = Lines::new(file, text);
    let mut decoder = Decoder::new(file);
    let mut out = String::with_capacity(text.len().saturating_mul(3));
    while let Some((n, line)) = lines.next_line() {
        decoder.line(n, line, &mut out)?;
        if out.len() as u64 > ascent_io::text::MAX_INPUT_BYTES {
            return Err(lines.error(
                n,
                ErrorKind::Compact(format!(
                    "decompresses beyond {} bytes",
                    ascent_io::text::MAX_INPUT_BYTES
                )),
            ));
        }
    }
    decoder.finish(lines.line())?;
    Ok(out)
}

/// What the next input line is.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Stage {
    CrxVersion,
    CrxProgram,
    RinexVersion,
    Header,
    /// An epoch line; `init` when it must start a new arc (after events).
    Epoch {
        init: bool,
    },
    /// Lines of an event record, copied as they are.
    Event {
        left: usize,
    },
    Clock,
    /// Data line of satellite `next` of the epoch.
    Data {
        next: usize,
    },
    /// After a DOS end-of-file mark.
    Ended,
}

/// One differenced quantity: the values of its difference orders.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Arc {
    /// Order of the arc; `None` while the field is blank.
    arc_order: Option<usize>,
    /// Differences known so far (the arc builds up to its order).
    order: Option<usize>,
    /// `d[0]` the highest difference read, `d[order]` the value.
    d: [i64; MAX_DIFF_ORDER + 1],
}

impl Arc {
    const BLANK: Arc = Arc {
        arc_order: None,
        order: None,
        d: [0; MAX_DIFF_ORDER + 1],
    };

    /// The arc after reading `diff` at this epoch, `prev` being the arc at
    /// the last one. Integer overflow (only hostile input) is an error.
    fn step(mut self, prev: &Arc, diff: i64) -> Option<Arc> {
        self.d[0] = diff;
        let arc_order = self.arc_order?;
        let (order, from_lower) = match self.order {
            Some(k) if k >= arc_order => (k, false),
            Some(k) => (k + 1, true),
            None => (0, true),
        };
        for k in 0..order {
            let add = prev.d.get(if from_lower { k } else { k + 1 })?;
            let next = self.d.get(k)?.checked_add(*add)?;
            *self.d.get_mut(k + 1)? = next;
        }
        self.order = Some(order);
        Some(self)
    }

    fn value(&self) -> i64 {
        self.order.and_then(|k| self.d.get(k)).copied().unwrap_or(0)
    }
}

/// A satellite's arcs and flags, kept from one epoch to the next.
#[derive(Debug, Clone, PartialEq)]
struct Sat {
    id: [u8; 3],
    fields: Vec<Arc>,
    flags: Vec<u8>,
}

/// A streaming Compact RINEX decoder: feed it the lines in order.
#[derive(Debug, Clone)]
pub struct Decoder {
    file: String,
    stage: Stage,
    crinex_v3: bool,
    rinex_v2: bool,
    types_v2: usize,
    types_by_system: [usize; 128],
    /// The epoch line as rebuilt, trailing blanks cut.
    epoch: Vec<u8>,
    ids: Vec<[u8; 3]>,
    prev: Vec<Sat>,
    cur: Vec<Sat>,
    clock: Arc,
    clock_prev: Arc,
}

impl Decoder {
    /// A decoder at the start of a file named `file`.
    pub fn new(file: &str) -> Self {
        Self {
            file: file.to_string(),
            stage: Stage::CrxVersion,
            crinex_v3: false,
            rinex_v2: true,
            types_v2: 0,
            types_by_system: [0; 128],
            epoch: Vec::new(),
            ids: Vec::new(),
            prev: Vec::new(),
            cur: Vec::new(),
            clock: Arc::BLANK,
            clock_prev: Arc::BLANK,
        }
    }

    fn error(&self, n: usize, what: impl Into<String>) -> GnssError {
        GnssError::at(&self.file, n, ErrorKind::Compact(what.into()))
    }

    /// Decodes line `n` (without its line end), appending RINEX lines to `out`.
    pub fn line(&mut self, n: usize, line: &str, out: &mut String) -> Result<(), GnssError> {
        if !line.is_ascii() {
            return Err(self.error(n, "a byte outside ASCII"));
        }
        match self.stage {
            Stage::CrxVersion => self.crx_version(n, line),
            Stage::CrxProgram => {
                self.stage = Stage::RinexVersion;
                Ok(())
            }
            Stage::RinexVersion => self.rinex_version(n, line, out),
            Stage::Header => self.header_line(n, line, out),
            Stage::Epoch { init } => self.epoch_line(n, line, init, out),
            Stage::Event { left } => self.event_line(n, line, left, out),
            Stage::Clock => self.clock_line(n, line, out),
            Stage::Data { next } => self.data_line(n, line, next, out),
            Stage::Ended if line.trim().is_empty() => Ok(()),
            Stage::Ended => Err(self.error(n, "data after the DOS end-of-file mark")),
        }
    }

    /// Checks that the input did not end inside a header or an epoch.
    pub fn finish(&self, last_line: usize) -> Result<(), GnssError> {
        let inside = match self.stage {
            Stage::Epoch { .. } | Stage::Ended => return Ok(()),
            Stage::CrxVersion | Stage::CrxProgram | Stage::RinexVersion | Stage::Header => {
                "the header"
            }
            Stage::Event { .. } => "an event record",
            Stage::Clock | Stage::Data { .. } => "an epoch",
        };
        Err(GnssError::at(
            &self.file,
            last_line,
            ErrorKind::Truncated(format!("file ends inside {inside}")),
        ))
    }

    fn crx_version(&mut self, n: usize, line: &str) -> Result<(), GnssError> {
        if crate::text::label(line) != "CRINEX VERS   / TYPE" {
            return Err(GnssError::at(
                &self.file,
                n,
                ErrorKind::WrongType {
                    expected: "Compact RINEX",
                    found: crate::text::col(line, 0, 60).trim().to_string(),
                },
            ));
        }
        self.crinex_v3 = match crate::text::col(line, 0, 3) {
            "1.0" => false,
            "3.0" => true,
            other => {
                return Err(GnssError::at(
                    &self.file,
                    n,
                    ErrorKind::Version(other.into()),
                ))
            }
        };
        self.stage = Stage::CrxProgram;
        Ok(())
    }

    fn rinex_version(&mut self, n: usize, line: &str, out: &mut String) -> Result<(), GnssError> {
        let major = line.as_bytes().get(5).copied();
        if crate::text::label(line) != "RINEX VERSION / TYPE" || !matches!(major, Some(b'2'..=b'4'))
        {
            return Err(self.error(n, "the third line is not a RINEX 2, 3 or 4 version line"));
        }
        self.rinex_v2 = major == Some(b'2');
        self.stage = Stage::Header;
        push_trimmed(out, line);
        Ok(())
    }

    fn header_line(&mut self, n: usize, line: &str, out: &mut String) -> Result<(), GnssError> {
        push_trimmed(out, line);
        if self.note_types(line).is_err() {
            return Err(self.error(n, format!("more than {MAX_TYPES} observation types")));
        }
        if crate::text::label(line).starts_with("END OF HEADER") {
            self.stage = Stage::Epoch { init: true };
        }
        Ok(())
    }

    /// Takes the observation-type counts from a header line.
    fn note_types(&mut self, line: &str) -> Result<(), ()> {
        let label = crate::text::label(line);
        let bytes = line.as_bytes();
        let count = if label.starts_with("# / TYPES OF OBSERV") && bytes.get(5) != Some(&b' ') {
            let count = leading_int(line).unwrap_or(0);
            self.types_v2 = usize::try_from(count).map_err(|_| ())?;
            self.types_v2
        } else if label.starts_with("SYS / # / OBS TYPES") && bytes.first() != Some(&b' ') {
            let count = leading_int(crate::text::col(line, 3, 6)).unwrap_or(0);
            let count = usize::try_from(count).map_err(|_| ())?;
            let letter = usize::from(bytes.first().copied().unwrap_or(0) & 0x7f);
            *self.types_by_system.get_mut(letter).ok_or(())? = count;
            count
        } else {
            0
        };
        if count > MAX_TYPES {
            return Err(());
        }
        Ok(())
    }

    /// Columns of the event flag, satellite count and list, and where the
    /// data of the epoch line end in the RINEX output.
    fn layout(&self) -> EpochLayout {
        if self.rinex_v2 {
            EpochLayout {
                top_in: b'&',
                top_out: b' ',
                flag: 28,
                count: 29,
                list: 32,
                date: 3,
            }
        } else {
            EpochLayout {
                top_in: b'>',
                top_out: b'>',
                flag: 31,
                count: 32,
                list: 41,
                date: 6,
            }
        }
    }

    fn epoch_line(
        &mut self,
        n: usize,
        line: &str,
        must_init: bool,
        out: &mut String,
    ) -> Result<(), GnssError> {
        let bytes = line.as_bytes();
        if self.crinex_v3 && bytes.first() == Some(&b'&') {
            return Ok(()); // an escape line of CRINEX 3
        }
        if bytes.first() == Some(&0x1a) {
            self.stage = Stage::Ended;
            return Ok(());
        }
        let lay = self.layout();
        let init = bytes.first() == Some(&lay.top_in);
        if must_init && !init {
            return Err(self.error(n, "the epoch after an event must start a new arc"));
        }
        let mut dline = bytes.to_vec();
        if init {
            if let Some(top) = dline.first_mut() {
                *top = lay.top_out;
            }
            match dline.get(lay.flag) {
                Some(b'0' | b'1') => {}
                Some(b'2'..=b'9') => return self.event_start(n, &dline, lay, out),
                _ => return Err(self.error(n, "an epoch line without an event flag")),
            }
            self.epoch.clear();
            std::mem::take(&mut self.prev);
        }
        repair(&mut self.epoch, &dline);
        let e = &self.epoch;
        let ok = e.first() == Some(&lay.top_out)
            && e.len() >= 26 + lay.date
            && e.get(lay.date + 23) == Some(&b' ')
            && e.get(lay.date + 24) == Some(&b' ')
            && e.get(lay.date + 25).is_some_and(u8::is_ascii_digit);
        if !ok {
            return Err(self.error(n, "not an epoch line once its differences are applied"));
        }
        while self.epoch.last() == Some(&b' ') {
            self.epoch.pop();
        }
        let text = String::from_utf8_lossy(&self.epoch);
        let count = leading_int(crate::text::col(&text, lay.count, lay.count + 3)).unwrap_or(-1);
        let count = usize::try_from(count)
            .ok()
            .filter(|c| *c <= MAX_SATS)
            .ok_or_else(|| self.error(n, "a satellite count outside 0..999"))?;
        self.ids.clear();
        for k in 0..count {
            let id = self
                .epoch
                .get(lay.list + 3 * k..lay.list + 3 * k + 3)
                .and_then(|s| <[u8; 3]>::try_from(s).ok())
                .ok_or_else(|| {
                    self.error(n, format!("the list holds fewer than {count} satellites"))
                })?;
            self.ids.push(id);
        }
        self.stage = Stage::Clock;
        Ok(())
    }

    fn event_start(
        &mut self,
        n: usize,
        dline: &[u8],
        lay: EpochLayout,
        out: &mut String,
    ) -> Result<(), GnssError> {
        let text = String::from_utf8_lossy(dline);
        push_trimmed(out, &text);
        let left = if text.trim_end().len() > EVENT_COUNT_AFTER {
            leading_int(crate::text::col(&text, lay.count, lay.count + 3)).unwrap_or(0)
        } else {
            0
        };
        let left = usize::try_from(left)
            .map_err(|_| self.error(n, "a negative count of event records"))?;
        self.stage = if left == 0 {
            Stage::Epoch { init: true }
        } else {
            Stage::Event { left }
        };
        Ok(())
    }

    fn event_line(
        &mut self,
        n: usize,
        line: &str,
        left: usize,
        out: &mut String,
    ) -> Result<(), GnssError> {
        push_trimmed(out, line);
        if self.note_types(line).is_err() {
            return Err(self.error(n, format!("more than {MAX_TYPES} observation types")));
        }
        self.stage = match left {
            0 | 1 => Stage::Epoch { init: true },
            more => Stage::Event { left: more - 1 },
        };
        Ok(())
    }

    fn clock_line(&mut self, n: usize, line: &str, out: &mut String) -> Result<(), GnssError> {
        self.clock_prev = self.clock;
        let shown = if line.is_empty() {
            self.clock.order = None;
            None
        } else {
            let (init, digits) = split_init(line).map_err(|e| self.error(n, e))?;
            if let Some(order) = init {
                self.clock.arc_order = Some(order);
                self.clock.order = None;
            }
            let diff =
                parse_int(digits).ok_or_else(|| self.error(n, "a clock that is not an integer"))?;
            let mut arc = self.clock;
            if arc.arc_order.is_none() {
                arc.arc_order = Some(0);
            }
            self.clock = arc
                .step(&self.clock_prev, diff)
                .ok_or_else(|| self.error(n, "the clock overflows"))?;
            Some(self.clock.value())
        };
        self.write_epoch(n, shown, out)?;
        self.cur.clear();
        self.stage = if self.ids.is_empty() {
            self.end_epoch();
            Stage::Epoch { init: false }
        } else {
            Stage::Data { next: 0 }
        };
        Ok(())
    }

    fn write_epoch(&self, n: usize, clock: Option<i64>, out: &mut String) -> Result<(), GnssError> {
        let text = String::from_utf8_lossy(&self.epoch);
        let (head, decimals) = if self.rinex_v2 {
            (68, CLOCK_DECIMALS_V2)
        } else {
            (41, CLOCK_DECIMALS_V3)
        };
        let first = crate::text::col(&text, 0, head);
        match clock {
            Some(v) => {
                let _ = write!(out, "{first:<head$}");
                let width = decimals + 3;
                let s = fixed(v, decimals);
                if s.len() > width {
                    return Err(self.error(n, "a clock offset too large for its RINEX field"));
                }
                let _ = writeln!(out, "{s:>width$}");
            }
            // RINEX 2 keeps the line as rebuilt, RINEX 3 cuts its blanks.
            None if self.rinex_v2 => {
                out.push_str(first);
                out.push('\n');
            }
            None => push_trimmed(out, first),
        }
        if self.rinex_v2 {
            let per_line = 3 * SATS_PER_LINE_V2;
            let mut start = head;
            let mut left = self.ids.len().saturating_sub(SATS_PER_LINE_V2);
            while left > 0 {
                let _ = writeln!(
                    out,
                    "{:32}{}",
                    "",
                    crate::text::col(&text, start, start + per_line)
                );
                start += per_line;
                left = left.saturating_sub(SATS_PER_LINE_V2);
            }
        }
        Ok(())
    }

    fn types_of(&self, id: [u8; 3]) -> Option<usize> {
        if self.rinex_v2 {
            return Some(self.types_v2);
        }
        let k = self
            .types_by_system
            .get(usize::from(id[0] & 0x7f))
            .copied()?;
        (k > 0).then_some(k)
    }

    fn data_line(
        &mut self,
        n: usize,
        line: &str,
        next: usize,
        out: &mut String,
    ) -> Result<(), GnssError> {
        let id = self.ids.get(next).copied().unwrap_or([b' '; 3]);
        let ntype = self.types_of(id).ok_or_else(|| {
            self.error(
                n,
                format!("no observation types for system {:?}", char::from(id[0])),
            )
        })?;
        let old = self.prev.iter().find(|s| s.id == id);
        let (tokens, dflag) = split_fields(line, ntype);
        let mut sat = Sat {
            id,
            fields: Vec::with_capacity(ntype),
            flags: match old {
                Some(o) => o.flags.clone(),
                None => Vec::new(),
            },
        };
        sat.flags.resize(2 * ntype, b' ');
        repair(&mut sat.flags, dflag.as_bytes());
        for (j, token) in tokens.iter().enumerate() {
            let prev = old.and_then(|o| o.fields.get(j));
            let arc = self.next_arc(n, token, prev, old.is_some())?;
            sat.fields.push(arc);
        }
        self.write_sat(n, &mut sat, out)?;
        self.cur.push(sat);
        self.stage = if next + 1 < self.ids.len() {
            Stage::Data { next: next + 1 }
        } else {
            self.end_epoch();
            Stage::Epoch { init: false }
        };
        Ok(())
    }

    fn next_arc(
        &self,
        n: usize,
        token: &str,
        prev: Option<&Arc>,
        known: bool,
    ) -> Result<Arc, GnssError> {
        if token.is_empty() {
            return Ok(Arc::BLANK);
        }
        let (init, digits) = split_init(token).map_err(|e| self.error(n, e))?;
        let diff = parse_int(digits)
            .ok_or_else(|| self.error(n, format!("{token:?} is not a differenced integer")))?;
        let blank = Arc::BLANK;
        let (arc, prev) = match (init, prev) {
            (Some(order), _) => (
                Arc {
                    arc_order: Some(order),
                    ..Arc::BLANK
                },
                &blank,
            ),
            (None, Some(p)) if p.arc_order.is_some() => (*p, p),
            (None, _) if !known => {
                return Err(self.error(n, "a new satellite whose data arc is not initialized"))
            }
            (None, _) => {
                return Err(self.error(n, "a field that was blank continues without initialization"))
            }
        };
        arc.step(prev, diff)
            .ok_or_else(|| self.error(n, "an observable overflows"))
    }

    fn write_sat(&self, n: usize, sat: &mut Sat, out: &mut String) -> Result<(), GnssError> {
        if !self.rinex_v2 {
            out.extend(sat.id.iter().map(|b| char::from(*b)));
        }
        let ntype = sat.fields.len();
        for (j, arc) in sat.fields.iter().enumerate() {
            let flags = sat.flags.get_mut(2 * j..2 * j + 2).unwrap_or_default();
            if arc.arc_order.is_some() {
                let s = fixed(arc.value(), VALUE_DECIMALS);
                if s.len() > VALUE_WIDTH {
                    return Err(self.error(n, "an observable too large for its RINEX field"));
                }
                let _ = write!(out, "{s:>VALUE_WIDTH$}");
            } else {
                let _ = write!(out, "{:VALUE_WIDTH$}", "");
                if !self.crinex_v3 {
                    // CRINEX 1 leaves the flags of a blank field blank.
                    flags.fill(b' ');
                }
            }
            out.extend(flags.iter().map(|b| char::from(*b)));
            if j + 1 == ntype || (self.rinex_v2 && (j + 1) % VALUES_PER_LINE_V2 == 0) {
                trim_end(out);
                out.push('\n');
            }
        }
        if ntype == 0 {
            out.push('\n');
        }
        Ok(())
    }

    fn end_epoch(&mut self) {
        std::mem::swap(&mut self.prev, &mut self.cur);
        self.cur.clear();
    }
}

#[derive(Debug, Clone, Copy)]
struct EpochLayout {
    top_in: u8,
    top_out: u8,
    flag: usize,
    count: usize,
    list: usize,
    date: usize,
}

/// Applies a text difference: a blank keeps the old character, `&` writes
/// a blank, anything else replaces it; a longer difference extends.
fn repair(old: &mut Vec<u8>, diff: &[u8]) {
    for (k, d) in diff.iter().enumerate() {
        let c = if *d == b'&' { b' ' } else { *d };
        match old.get_mut(k) {
            Some(slot) if *d != b' ' => *slot = c,
            Some(_) => {}
            None => old.push(c),
        }
    }
}

/// The first `ntype` space-separated fields of a data line and the flag
/// text after them (fields missing at the line's end are blank).
fn split_fields(line: &str, ntype: usize) -> (Vec<&str>, &str) {
    let mut rest = line;
    let mut fields = Vec::with_capacity(ntype);
    for _ in 0..ntype {
        match rest.split_once(' ') {
            Some((field, tail)) => {
                fields.push(field);
                rest = tail;
            }
            None => {
                fields.push(rest);
                rest = "";
            }
        }
    }
    (fields, rest)
}

/// Splits `n&digits` into the arc order and the digits.
fn split_init(token: &str) -> Result<(Option<usize>, &str), String> {
    match token.split_once('&') {
        Some((order, digits)) if order.len() == 1 => {
            let order = order
                .parse::<usize>()
                .ok()
                .filter(|k| *k <= MAX_DIFF_ORDER)
                .ok_or_else(|| format!("arc order {order:?} outside 0..{MAX_DIFF_ORDER}"))?;
            Ok((Some(order), digits))
        }
        Some(_) => Err(format!("{token:?} is not a differenced integer")),
        None => Ok((None, token)),
    }
}

/// An optionally negative decimal integer.
fn parse_int(s: &str) -> Option<i64> {
    let digits = s.strip_prefix('-').unwrap_or(s);
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    s.parse().ok()
}

/// `atoi`: leading blanks, then an optionally signed integer.
fn leading_int(s: &str) -> Option<i64> {
    let t = s.trim_start();
    let end = t
        .char_indices()
        .find(|(i, c)| !(c.is_ascii_digit() || (*i == 0 && (*c == '-' || *c == '+'))))
        .map_or(t.len(), |(i, _)| i);
    t.get(..end)?.parse().ok()
}

/// An integer in units of the last of `decimals` digits, as RINEX writes
/// it: fixed point, without the zero before the point (`-.123`).
fn fixed(v: i64, decimals: usize) -> String {
    let scale = 10u64.pow(decimals as u32);
    let a = v.unsigned_abs();
    let sign = if v < 0 { "-" } else { "" };
    let (int, frac) = (a / scale, a % scale);
    if int > 0 {
        format!("{sign}{int}.{frac:0decimals$}")
    } else {
        format!("{sign}.{frac:0decimals$}")
    }
}

fn push_trimmed(out: &mut String, line: &str) {
    out.push_str(line.trim_end_matches(' '));
    out.push('\n');
}

fn trim_end(out: &mut String) {
    while out.ends_with(' ') {
        out.pop();
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn values_are_written_as_crx2rnx_writes_them() {
        assert_eq!(fixed(22_288_985_512, 3), "22288985.512");
        assert_eq!(fixed(-5_936_986_221, 3), "-5936986.221");
        assert_eq!(fixed(12_345, 3), "12.345");
        assert_eq!(fixed(123, 3), ".123");
        assert_eq!(fixed(-123, 3), "-.123");
        assert_eq!(fixed(0, 3), ".000");
        assert_eq!(fixed(-12_345_678, 9), "-.012345678");
    }

    #[test]
    fn text_differences_keep_replace_blank_and_extend() {
        let mut old = b"abcdef".to_vec();
        repair(&mut old, b" X&  ghi");
        assert_eq!(old, b"aX deghi");
    }

    #[test]
    fn a_third_order_arc_rebuilds_a_quadratic() {
        // y = t² + 2t + 5 at t = 0, 1, 2, 3, 4: differences as rnx2crx sends them.
        let ys = [5i64, 8, 13, 20, 29];
        let mut arc = Arc {
            arc_order: Some(3),
            ..Arc::BLANK
        };
        let mut prev = Arc::BLANK;
        let sent = [5i64, 3, 2, 0, 0]; // value, 1st, 2nd, 3rd, 3rd differences
        for (y, d) in ys.iter().zip(sent) {
            let next = arc.step(&prev, d).unwrap();
            assert_eq!(next.value(), *y);
            prev = next;
            arc = next;
        }
    }

    #[test]
    fn fields_split_on_single_blanks_and_flags_follow() {
        let (f, flags) = split_fields("3&12 -4  7 ab", 4);
        assert_eq!(f, vec!["3&12", "-4", "", "7"]);
        assert_eq!(flags, "ab");
        let (f, flags) = split_fields("1", 3);
        assert_eq!(f, vec!["1", "", ""]);
        assert_eq!(flags, "");
    }
}
