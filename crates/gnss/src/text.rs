//! Text plumbing shared by the readers: loading (plain or gzip), a line
//! cursor that knows the file name, and fixed-column field parsing.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::error::{ErrorKind, GnssError};
use hifitime::{Epoch, TimeScale};
use std::io::Read;
use std::path::Path;

/// Largest input accepted, bytes, plain or after decompression (a day of
/// 1 Hz mixed RINEX is a few hundred MB). A larger one is refused with an
/// error, never cut short or read until memory runs out.
pub const MAX_INPUT_BYTES: u64 = 2 << 30;

/// Largest decompressed-to-compressed size ratio accepted beyond
/// [`GZIP_RATIO_FREE_BYTES`]. RINEX, SP3 and CSV text compresses 3–10×
/// (the 2020-06-25 navigation file here: 4.4×); a run of zeros or
/// newlines, 1000×: a gzip bomb is refused long before memory fills.
pub const MAX_GZIP_RATIO: u64 = 100;

/// Decompressed size below which the ratio is not judged (small files of
/// blanks compress well and are harmless).
pub const GZIP_RATIO_FREE_BYTES: u64 = 16 << 20;

/// Reads a file whole, decompressing it when it starts with the gzip magic.
pub fn read_path(path: &Path) -> Result<String, GnssError> {
    let name = path.display().to_string();
    let bytes = read_bounded(path).map_err(|kind| GnssError::file(&name, kind))?;
    decode_bytes(&name, &bytes)
}

/// The bytes of a file of at most [`MAX_INPUT_BYTES`].
pub fn read_bounded(path: &Path) -> Result<Vec<u8>, ErrorKind> {
    let io = |e: std::io::Error| ErrorKind::Io(e.to_string());
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(too_large("file"));
    }
    Ok(bytes)
}

fn too_large(what: &str) -> ErrorKind {
    ErrorKind::TooLarge(format!("{what} larger than {} MiB", MAX_INPUT_BYTES >> 20))
}

/// Turns raw bytes (plain or gzip) into ASCII text. Bytes outside ASCII
/// become `?`, so column slicing can never split a character; a `?` in a
/// numeric field is then reported as a bad number at its line.
pub fn decode_bytes(name: &str, bytes: &[u8]) -> Result<String, GnssError> {
    let mut raw: Vec<u8> = if bytes.starts_with(&[0x1f, 0x8b]) {
        gunzip(bytes).map_err(|kind| GnssError::file(name, kind))?
    } else {
        bytes.to_vec()
    };
    for b in raw.iter_mut().filter(|b| !b.is_ascii()) {
        *b = b'?';
    }
    // All ASCII now, so this cannot fail; the error arm keeps it panic-free.
    String::from_utf8(raw).map_err(|e| GnssError::file(name, ErrorKind::Io(e.to_string())))
}

/// Decompresses gzip (several members allowed) in chunks, refusing more
/// than [`MAX_INPUT_BYTES`] or a ratio above [`MAX_GZIP_RATIO`].
fn gunzip(bytes: &[u8]) -> Result<Vec<u8>, ErrorKind> {
    const CHUNK: usize = 1 << 20;
    let ratio_cap = (bytes.len() as u64).saturating_mul(MAX_GZIP_RATIO);
    let mut decoder = flate2::read::MultiGzDecoder::new(bytes);
    let mut out = Vec::new();
    let mut chunk = vec![0u8; CHUNK];
    loop {
        let n = decoder
            .read(&mut chunk)
            .map_err(|e| ErrorKind::Gzip(e.to_string()))?;
        if n == 0 {
            return Ok(out);
        }
        out.extend_from_slice(chunk.get(..n).unwrap_or_default());
        let size = out.len() as u64;
        if size > MAX_INPUT_BYTES {
            return Err(too_large("decompressed input"));
        }
        if size > GZIP_RATIO_FREE_BYTES && size > ratio_cap {
            return Err(ErrorKind::Gzip(format!(
                "decompresses more than {MAX_GZIP_RATIO}× its size \
                 (a gzip bomb, not a data file)"
            )));
        }
    }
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

    fn gzip(data: &[u8]) -> Vec<u8> {
        use std::io::Write;
        let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
        e.write_all(data).unwrap();
        e.finish().unwrap()
    }

    #[test]
    fn gzip_bomb_is_refused_before_memory_fills() {
        // 64 MiB of newlines compress to ≈ 64 kB (1000×): before the ratio
        // cap such a file decompressed in full (4.2 GB from 4.2 MB).
        let bomb = gzip(&vec![b'\n'; 64 << 20]);
        let err = decode_bytes("bomb.gz", &bomb).unwrap_err().to_string();
        assert!(
            err.contains("bomb.gz") && err.contains("gzip bomb"),
            "{err}"
        );
        // Real text at a real ratio still reads, and so do small blank files.
        let nav = read_path(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../testdata/gnss/ESBC00DNK_R_20201770000_01D_MN.rnx.gz"
        )))
        .unwrap();
        assert!(nav.len() > 1 << 20);
        let blanks = gzip(&vec![b' '; 1 << 20]);
        assert_eq!(decode_bytes("b.gz", &blanks).unwrap().len(), 1 << 20);
    }
}
