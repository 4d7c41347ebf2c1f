//! Text plumbing shared by the readers: loading (plain or gzip), a line
//! cursor that knows the file name, and fixed-column field parsing.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::error::{ErrorKind, GnssError};
use hifitime::{Epoch, TimeScale};
use std::path::Path;

/// Reads a file whole (plain or gzip) as ASCII text, within the limits
/// of [`ascent_io::text`]: RINEX and SP3 are ASCII by their standards.
pub fn read_path(path: &Path) -> Result<String, GnssError> {
    let name = path.display().to_string();
    ascent_io::text::read_ascii(path).map_err(|e| GnssError::file(&name, e.into()))
}

/// Turns raw bytes (plain or gzip) into ASCII text. Bytes outside ASCII
/// become `?`, so column slicing can never split a character; a `?` in a
/// numeric field is then reported as a bad number at its line.
pub fn decode_bytes(name: &str, bytes: &[u8]) -> Result<String, GnssError> {
    ascent_io::text::ascii(bytes).map_err(|e| GnssError::file(name, e.into()))
}

/// A cursor over the lines of one file, numbering them from 1.
pub struct Lines<'a> {
    file: &'a str,
    lines: std::iter::Peekable<std::iter::Enumerate<std::str::Lines<'a>>>,
    last: usize,
}

impl<'a> Lines<'a> {
    /// A cursor at the start of `text`, which came from `file`.
    pub fn new(file: &'a str, text: &'a str) -> Self {
        Self {
            file,
            lines: text.lines().enumerate().peekable(),
            last: 0,
        }
    }

    /// The next line with its 1-based number.
    pub fn next_line(&mut self) -> Option<(usize, &'a str)> {
        let (i, l) = self.lines.next()?;
        self.last = i + 1;
        Some((i + 1, l.trim_end_matches('\r')))
    }

    /// The next line without consuming it.
    pub fn peek(&mut self) -> Option<&'a str> {
        self.lines.peek().map(|(_, l)| *l)
    }

    /// The next line, or a truncation error naming what was being read.
    pub fn require(&mut self, what: &str) -> Result<(usize, &'a str), GnssError> {
        let last = self.last;
        self.next_line().ok_or_else(|| {
            self.error(
                last,
                ErrorKind::Truncated(format!("file ends inside {what}")),
            )
        })
    }

    /// An error at `line` of this file.
    pub fn error(&self, line: usize, kind: ErrorKind) -> GnssError {
        GnssError::at(self.file, line, kind)
    }

    /// The number of the last line read (0 before the first).
    pub fn line(&self) -> usize {
        self.last
    }

    /// The file name.
    pub fn file(&self) -> &'a str {
        self.file
    }
}

/// Columns `start..end` of a line (shorter lines give what there is).
pub fn col(line: &str, start: usize, end: usize) -> &str {
    let end = end.min(line.len());
    line.get(start.min(end)..end).unwrap_or("")
}

/// Several columns of a line at once: the fields of a format's layout.
pub fn columns<const K: usize>(line: &str, spans: [(usize, usize); K]) -> [&str; K] {
    spans.map(|(start, end)| col(line, start, end))
}

/// Parses a Fortran-style real: blank is `None`; `D` exponents and a
/// missing leading zero (`.999e+09`) are accepted; NaN and infinities are not.
pub fn real(text: &str, field: &'static str) -> Result<Option<f64>, ErrorKind> {
    let t = text.trim();
    if t.is_empty() {
        return Ok(None);
    }
    let bad = || ErrorKind::Number {
        field,
        text: t.to_string(),
    };
    if !t
        .bytes()
        .all(|b| b.is_ascii_digit() || b"+-.eEdD".contains(&b))
    {
        return Err(bad());
    }
    let v: f64 = t.replace(['D', 'd'], "E").parse().map_err(|_| bad())?;
    if v.is_finite() {
        Ok(Some(v))
    } else {
        Err(bad())
    }
}

/// A required real field.
pub fn req(text: &str, field: &'static str) -> Result<f64, ErrorKind> {
    real(text, field)?.ok_or(ErrorKind::Missing(field))
}

/// Parses a non-negative integer field.
pub fn int(text: &str, field: &'static str) -> Result<i64, ErrorKind> {
    let t = text.trim();
    t.parse::<i64>().map_err(|_| ErrorKind::Number {
        field,
        text: t.to_string(),
    })
}

/// Builds an epoch from calendar fields read as text (`year month day hour
/// minute second`, seconds possibly fractional) in `scale`.
pub fn calendar(fields: [&str; 6], scale: TimeScale) -> Result<Epoch, ErrorKind> {
    let bad = || ErrorKind::Epoch(fields.join(" "));
    let mut v = [0i64; 5];
    for (slot, f) in v.iter_mut().zip(fields.iter()) {
        *slot = f.trim().parse().map_err(|_| bad())?;
    }
    let sec: f64 = fields[5].trim().parse().map_err(|_| bad())?;
    if !(0.0..61.0).contains(&sec) || !(1900..=2200).contains(&v[0]) {
        return Err(bad());
    }
    let whole = sec.floor();
    let nanos = ((sec - whole) * 1e9).round().min(999_999_999.0) as u32;
    let small = |x: i64| u8::try_from(x).map_err(|_| bad());
    Epoch::maybe_from_gregorian(
        v[0] as i32,
        small(v[1])?,
        small(v[2])?,
        small(v[3])?,
        small(v[4])?,
        whole as u8,
        nanos,
        scale,
    )
    .map_err(|_| bad())
}

/// The label of a RINEX header line (columns 61–80).
pub fn label(line: &str) -> &str {
    col(line, 60, 80).trim()
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn fortran_reals() {
        assert_eq!(real(" .999999999999e+09", "x"), Ok(Some(0.999999999999e9)));
        assert_eq!(real("-1.5D-03", "x"), Ok(Some(-1.5e-3)));
        assert_eq!(real("   ", "x"), Ok(None));
        for bad in ["NaN", "inf", "1.0e+999", "1.2.3", "--1", "12?4"] {
            assert!(real(bad, "x").is_err(), "{bad}");
        }
    }

    #[test]
    fn columns_never_panic() {
        assert_eq!(col("abc", 1, 10), "bc");
        assert_eq!(col("abc", 5, 10), "");
        assert_eq!(col("abc", 2, 1), "");
    }

    #[test]
    fn calendar_rejects_impossible_dates() {
        let ok = calendar(["2020", "06", "25", "00", "00", "30.5"], TimeScale::GPST);
        assert!(ok.is_ok());
        for bad in [
            ["2020", "02", "30", "00", "00", "00"],
            ["2020", "13", "01", "00", "00", "00"],
            ["2020", "01", "01", "25", "00", "00"],
            ["99999", "01", "01", "00", "00", "00"],
            ["2020", "01", "01", "00", "00", "-1"],
        ] {
            assert!(calendar(bad, TimeScale::GPST).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn gzip_and_non_ascii() {
        let text = decode_bytes("t", "ab\u{e9}c".as_bytes()).unwrap_or_default();
        assert_eq!(text, "ab??c");
        assert!(decode_bytes("t", &[0x1f, 0x8b, 1, 2, 3]).is_err());
    }

    #[test]
    fn the_real_navigation_file_reads_through_the_limits() {
        let nav = read_path(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../testdata/gnss/ESBC00DNK_R_20201770000_01D_MN.rnx.gz"
        )))
        .unwrap();
        assert!(nav.len() > 1 << 20);
    }
}
