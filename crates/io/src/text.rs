//! Reading input files as text, within limits: plain, gzip or Unix
//! `compress` (`.Z`, [`crate::lzw`]), a leading
//! UTF-8 byte-order mark dropped, either as UTF-8 (the contract's CSV,
//! TOML, CCSDS files: station names may be any language) or as ASCII (RINEX
//! and SP3, which are ASCII by their standards and read by column).

use std::io::Read;
use std::path::Path;
use thiserror::Error;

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

/// The UTF-8 byte-order mark some editors put first.
const BOM: &[u8] = b"\xEF\xBB\xBF";

/// Why a file could not be read as text (the caller names the file).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum TextError {
    /// The file could not be read at all.
    #[error("cannot read: {0}")]
    Io(String),
    /// A `.gz` stream that does not decompress, or decompresses too far.
    #[error("bad gzip stream: {0}")]
    Gzip(String),
    /// A `.Z` (Unix `compress`) stream that does not decompress, or
    /// decompresses too far.
    #[error("bad compress (.Z) stream: {0}")]
    Compress(String),
    /// An input beyond the size limit.
    #[error("too large: {0}")]
    TooLarge(String),
    /// A line longer than [`crate::lines::MAX_LINE_BYTES`], at this 1-based
    /// line (read no further).
    #[error("line {line}: longer than {max} bytes")]
    LineTooLong {
        /// The line.
        line: usize,
        /// The limit, bytes.
        max: usize,
    },
    /// Bytes that are not UTF-8, at this 1-based line.
    #[error("line {line}: not UTF-8 text (byte {byte:#04x})")]
    NotUtf8 {
        /// The line.
        line: usize,
        /// The first offending byte.
        byte: u8,
    },
}

/// The bytes of a file of at most [`MAX_INPUT_BYTES`].
pub fn read_bounded(path: &Path) -> Result<Vec<u8>, TextError> {
    let io = |e: std::io::Error| TextError::Io(e.to_string());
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

/// A file as UTF-8 text (see [`utf8`]).
pub fn read_utf8(path: &Path) -> Result<String, TextError> {
    utf8(&read_bounded(path)?)
}

/// A file as ASCII text (see [`ascii`]).
pub fn read_ascii(path: &Path) -> Result<String, TextError> {
    ascii(&read_bounded(path)?)
}

/// Raw bytes (plain or gzip) as UTF-8 text, without a leading BOM; bytes
/// that are not UTF-8 are an error at their line, never replaced, so two
/// station names cannot become one.
pub fn utf8(bytes: &[u8]) -> Result<String, TextError> {
    let raw = strip_bom(decompressed(bytes)?);
    String::from_utf8(raw).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        TextError::NotUtf8 {
            line: 1 + bytes.iter().take(at).filter(|&&b| b == b'\n').count(),
            byte: bytes.get(at).copied().unwrap_or(0),
        }
    })
}

/// Raw bytes (plain or gzip) as ASCII text, without a leading BOM. Other
/// bytes become `?`, so column slicing can never split a character; a `?`
/// in a numeric field is then reported as a bad number at its line.
pub fn ascii(bytes: &[u8]) -> Result<String, TextError> {
    let mut raw = strip_bom(decompressed(bytes)?);
    for b in raw.iter_mut().filter(|b| !b.is_ascii()) {
        *b = b'?';
    }
    // All ASCII now, so this cannot fail; the error arm keeps it panic-free.
    String::from_utf8(raw).map_err(|e| TextError::Io(e.to_string()))
}

/// The bytes without a leading UTF-8 byte-order mark.
pub fn without_bom(bytes: &[u8]) -> &[u8] {
    bytes.strip_prefix(BOM).unwrap_or(bytes)
}

fn strip_bom(mut raw: Vec<u8>) -> Vec<u8> {
    if raw.starts_with(BOM) {
        raw.drain(..BOM.len());
    }
    raw
}

/// The bytes, decompressed when they start with the gzip or `.Z` magic.
pub(crate) fn decompressed(bytes: &[u8]) -> Result<Vec<u8>, TextError> {
    if bytes.starts_with(&[0x1f, 0x8b]) {
        gunzip(bytes)
    } else if bytes.starts_with(&crate::lzw::MAGIC) {
        let ratio_cap = (bytes.len() as u64).saturating_mul(MAX_GZIP_RATIO);
        crate::lzw::uncompress(bytes, TextError::Compress, |size| {
            size_allowed(size as u64, ratio_cap, TextError::Compress)
        })
    } else {
        Ok(bytes.to_vec())
    }
}

/// The size and ratio limits of decompressed input.
fn size_allowed(
    size: u64,
    ratio_cap: u64,
    bomb: impl Fn(String) -> TextError,
) -> Result<(), TextError> {
    if size > MAX_INPUT_BYTES {
        return Err(too_large("decompressed input"));
    }
    if size > GZIP_RATIO_FREE_BYTES && size > ratio_cap {
        return Err(bomb(format!(
            "decompresses more than {MAX_GZIP_RATIO}× its size \
             (a compression bomb, not a data file)"
        )));
    }
    Ok(())
}

fn too_large(what: &str) -> TextError {
    TextError::TooLarge(format!("{what} larger than {} MiB", MAX_INPUT_BYTES >> 20))
}

/// Decompresses gzip (several members allowed) in chunks, refusing more
/// than [`MAX_INPUT_BYTES`] or a ratio above [`MAX_GZIP_RATIO`].
fn gunzip(bytes: &[u8]) -> Result<Vec<u8>, TextError> {
    const CHUNK: usize = 1 << 20;
    let ratio_cap = (bytes.len() as u64).saturating_mul(MAX_GZIP_RATIO);
    let mut decoder = flate2::read::MultiGzDecoder::new(bytes);
    let mut out = Vec::new();
    let mut chunk = vec![0u8; CHUNK];
    loop {
        let n = decoder
            .read(&mut chunk)
            .map_err(|e| TextError::Gzip(e.to_string()))?;
        if n == 0 {
            return Ok(out);
        }
        out.extend_from_slice(chunk.get(..n).unwrap_or_default());
        size_allowed(out.len() as u64, ratio_cap, TextError::Gzip)?;
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn gzip(data: &[u8]) -> Vec<u8> {
        use std::io::Write;
        let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
        e.write_all(data).unwrap();
        e.finish().unwrap()
    }

    #[test]
    fn a_bom_is_dropped_and_utf8_names_survive() {
        // Before: a BOM made every reader refuse the file with a message
        // about its first field, and "Байконур" became "????????".
        let text = "\u{feff}# epoch: x\nБайконур,1\nBaikonur,2\n";
        assert_eq!(utf8(text.as_bytes()).unwrap(), &text[3..]);
        assert_eq!(utf8(&gzip(text.as_bytes())).unwrap(), &text[3..]);
        assert!(ascii(text.as_bytes()).unwrap().starts_with("# epoch"));
    }

    #[test]
    fn bytes_that_are_not_utf8_are_an_error_at_their_line() {
        let err = utf8(b"a,b\nBaik\xf4nur,1\n").unwrap_err();
        assert_eq!(
            err,
            TextError::NotUtf8 {
                line: 2,
                byte: 0xf4
            }
        );
        assert_eq!(ascii(b"a\xf4b").unwrap(), "a?b");
    }

    #[test]
    fn a_gzip_bomb_is_refused_and_broken_gzip_is_an_error() {
        // 64 MiB of newlines compress to ≈ 64 kB (1000×): before the ratio
        // cap such a file decompressed in full (4.2 GB from 4.2 MB).
        let err = utf8(&gzip(&vec![b'\n'; 64 << 20])).unwrap_err();
        assert!(
            matches!(err, TextError::Gzip(ref m) if m.contains("bomb")),
            "{err}"
        );
        assert_eq!(utf8(&gzip(&vec![b' '; 1 << 20])).unwrap().len(), 1 << 20);
        assert!(matches!(
            utf8(&[0x1f, 0x8b, 1, 2, 3]),
            Err(TextError::Gzip(_))
        ));
    }
}
