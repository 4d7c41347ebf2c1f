//! A file read line by line in bounded memory: plain or gzip decompressed
//! as it is read (a `.Z` file is small by nature and decompressed whole,
//! within [`crate::text`]'s limits), a leading byte-order mark dropped,
//! each line checked as UTF-8 and held only up to [`MAX_LINE_BYTES`].
//!
//! A batch run reads its largest inputs this way, so its memory does not
//! grow with the file: the whole-file readers of [`crate::text`] hold the
//! text (up to [`crate::text::MAX_INPUT_BYTES`]).
//!
//! ```
//! use ascent_io::lines::Utf8Lines;
//! let path = std::env::temp_dir().join(format!("ascent-lines-doc-{}", std::process::id()));
//! std::fs::write(&path, "\u{feff}a,1\nБайконур,2\r\n")?;
//! let mut lines = Utf8Lines::open(&path)?;
//! assert_eq!(lines.next_line().transpose()?, Some((1, "a,1")));
//! assert_eq!(lines.next_line().transpose()?, Some((2, "Байконур,2")));
//! assert_eq!(lines.next_line().transpose()?, None);
//! # std::fs::remove_file(&path).ok();
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::text::{TextError, GZIP_RATIO_FREE_BYTES, MAX_GZIP_RATIO};
use std::io::{BufRead, BufReader, Read};
use std::path::Path;

/// Longest line held, bytes (without its newline). The contract's rows
/// are under 200 bytes; a longer line is an error at its line, read no
/// further than this.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// Read buffer, bytes.
const BUFFER_BYTES: usize = 1 << 16;

/// Read buffer of a reader at a position of a [`SharedFile`], bytes:
/// smaller, as one file may have hundreds (a reader per station).
const REGION_BUFFER_BYTES: usize = 1 << 14;

/// The UTF-8 byte-order mark some editors put first.
const BOM: &[u8] = b"\xEF\xBB\xBF";

/// A text file's lines, one at a time (a lending reader: each line is
/// borrowed until the next call).
pub struct Utf8Lines {
    reader: Box<dyn BufRead + Send>,
    line: usize,
    buffer: Vec<u8>,
    /// Decompressed bytes read so far, and the most the compressed size
    /// allows ([`MAX_GZIP_RATIO`]); `None` for a plain file.
    inflated: Option<(u64, u64)>,
    /// Bytes of the text before the next line: for a plain file, its
    /// position in the file; for a compressed one, in its decompressed
    /// text.
    consumed: u64,
    /// Whether the file is plain (not decompressed).
    plain: bool,
    done: bool,
}

/// A plain file (or a compressed file's text, [`SharedFile::text_of`])
/// that several [`Utf8Lines`] read at once, each from its own position
/// ([`Utf8Lines::at`]), through one descriptor: positioned reads, so that
/// a file read by a reader per station needs no descriptor per station.
#[derive(Debug, Clone)]
pub struct SharedFile(std::sync::Arc<std::fs::File>);

impl SharedFile {
    /// Opens `path` as it is (a compressed file's bytes, not its text: see
    /// [`SharedFile::text_of`]).
    pub fn open(path: &Path) -> Result<Self, TextError> {
        let file = std::fs::File::open(path).map_err(|e| TextError::Io(e.to_string()))?;
        Ok(Self(std::sync::Arc::new(file)))
    }

    /// The text of `path` for positioned reads: a plain file itself; a
    /// compressed one (gzip, `.Z`) decompressed, within the limits
    /// [`Utf8Lines`] reads it with, into a temporary file in
    /// [`std::env::temp_dir`] (`TMPDIR` on Unix) that no name points to
    /// (Unix; on Windows it is deleted when closed): it takes disk rather
    /// than memory (unless that folder is a tmpfs), readable by its owner
    /// only, and goes when the last reader does, even if the run is killed.
    /// The offsets of [`Utf8Lines::next_offset`] are positions in it.
    ///
    /// `Ok(None)`: the file is compressed and its text could not be
    /// written there (no such folder, not writable, full), so the caller
    /// reads it another way; an error is the input's own.
    pub fn text_of(path: &Path) -> Result<Option<Self>, TextError> {
        let mut lines = Utf8Lines::open(path)?;
        if lines.plain {
            return Self::open(path).map(Some);
        }
        let Some(mut spill) = unnamed_file() else {
            return Ok(None);
        };
        loop {
            let chunk = match lines.reader.fill_buf() {
                Ok(chunk) => chunk,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(lines.read_error(e)),
            };
            let n = chunk.len();
            if n == 0 {
                break;
            }
            if std::io::Write::write_all(&mut spill, chunk).is_err() {
                return Ok(None);
            }
            lines.reader.consume(n);
            lines.count_inflated(n as u64)?;
        }
        Ok(Some(Self(std::sync::Arc::new(spill))))
    }
}

/// A new file, read-write, its owner's only, in the temporary folder,
/// its name removed at once (Unix; on Windows it is deleted when closed);
/// `None` if none can be made there.
fn unnamed_file() -> Option<std::fs::File> {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let dir = std::env::temp_dir();
    loop {
        let k = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let path = dir.join(format!(".ascent-text-{}-{k}", std::process::id()));
        let mut options = std::fs::OpenOptions::new();
        // `create_new`: never a file or link already there.
        options.read(true).write(true).create_new(true);
        #[cfg(unix)]
        std::os::unix::fs::OpenOptionsExt::mode(&mut options, 0o600);
        #[cfg(windows)]
        std::os::windows::fs::OpenOptionsExt::custom_flags(&mut options, FILE_FLAG_DELETE_ON_CLOSE);
        match options.open(&path) {
            Ok(file) => {
                // Best effort: a name left behind is the lesser harm.
                #[cfg(unix)]
                let _ = std::fs::remove_file(&path);
                return Some(file);
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(_) => return None,
        }
    }
}

/// Windows' `FILE_FLAG_DELETE_ON_CLOSE` (winbase.h).
#[cfg(windows)]
const FILE_FLAG_DELETE_ON_CLOSE: u32 = 0x0400_0000;

/// A [`SharedFile`] read from a position on.
struct Region {
    file: SharedFile,
    position: u64,
}

impl Read for Region {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = read_at(&self.file.0, buf, self.position)?;
        self.position += n as u64;
        Ok(n)
    }
}

#[cfg(unix)]
fn read_at(file: &std::fs::File, buf: &mut [u8], at: u64) -> std::io::Result<usize> {
    std::os::unix::fs::FileExt::read_at(file, buf, at)
}

#[cfg(windows)]
fn read_at(file: &std::fs::File, buf: &mut [u8], at: u64) -> std::io::Result<usize> {
    std::os::windows::fs::FileExt::seek_read(file, buf, at)
}

impl std::fmt::Debug for Utf8Lines {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Utf8Lines")
            .field("line", &self.line)
            .finish_non_exhaustive()
    }
}

impl Utf8Lines {
    /// Opens `path`; gzip and `.Z` are recognised by their magic bytes.
    pub fn open(path: &Path) -> Result<Self, TextError> {
        let io = |e: std::io::Error| TextError::Io(e.to_string());
        let file = std::fs::File::open(path).map_err(io)?;
        let size = file.metadata().map_err(io)?.len();
        Self::from_reader(file, size)
    }

    /// The lines of any byte source of `size_bytes` (the compressed size,
    /// which the gzip ratio is judged against); gzip and `.Z` are
    /// recognised by their magic bytes in the first read (a source that
    /// gives fewer than two bytes to its first read is taken as plain).
    pub fn from_reader(
        source: impl Read + Send + 'static,
        size_bytes: u64,
    ) -> Result<Self, TextError> {
        let io = |e: std::io::Error| TextError::Io(e.to_string());
        let mut file = BufReader::with_capacity(BUFFER_BYTES, source);
        let magic = file.fill_buf().map_err(io)?;
        let plain = !(magic.starts_with(&[0x1f, 0x8b]) || magic.starts_with(&crate::lzw::MAGIC));
        let (reader, inflated): (Box<dyn BufRead + Send>, _) = if magic.starts_with(&[0x1f, 0x8b]) {
            let decoder = flate2::bufread::MultiGzDecoder::new(file);
            let cap = size_bytes.saturating_mul(MAX_GZIP_RATIO);
            (
                Box::new(BufReader::with_capacity(BUFFER_BYTES, decoder)),
                Some((0, cap)),
            )
        } else if magic.starts_with(&crate::lzw::MAGIC) {
            let mut bytes = Vec::new();
            file.take(crate::text::MAX_INPUT_BYTES + 1)
                .read_to_end(&mut bytes)
                .map_err(io)?;
            if bytes.len() as u64 > crate::text::MAX_INPUT_BYTES {
                return Err(TextError::TooLarge(
                    "file larger than the input limit".into(),
                ));
            }
            let plain = crate::text::decompressed(&bytes)?;
            (Box::new(std::io::Cursor::new(plain)), None)
        } else {
            (Box::new(file), None)
        };
        Ok(Self {
            reader,
            line: 0,
            buffer: Vec::with_capacity(256),
            inflated,
            consumed: 0,
            plain,
            done: false,
        })
    }

    /// The lines of `file` (plain, or a compressed file's text) from byte `offset` on (a line's
    /// start, [`Utf8Lines::next_offset`]), the first of them numbered
    /// `line`; nothing is decompressed.
    pub fn at(file: &SharedFile, offset: u64, line: usize) -> Self {
        let region = Region {
            file: file.clone(),
            position: offset,
        };
        Self {
            reader: Box::new(BufReader::with_capacity(REGION_BUFFER_BYTES, region)),
            line: line.saturating_sub(1),
            buffer: Vec::with_capacity(256),
            inflated: None,
            consumed: offset,
            plain: true,
            done: false,
        }
    }

    /// Where the next line starts, bytes into the text: into the file for
    /// a plain one, into the decompressed text (as [`SharedFile::text_of`]
    /// holds it) for a compressed one.
    pub fn next_offset(&self) -> u64 {
        self.consumed
    }

    /// The next line (its 1-based number and text, without the line end),
    /// or `None` at the end of the file. After an error, `None`.
    pub fn next_line(&mut self) -> Option<Result<(usize, &str), TextError>> {
        if self.done {
            return None;
        }
        match self.fill() {
            Ok(true) => {}
            Ok(false) => {
                self.done = true;
                return None;
            }
            Err(e) => {
                self.done = true;
                return Some(Err(e));
            }
        }
        let line = self.line;
        let mut bytes = self.buffer.as_slice();
        if line == 1 {
            bytes = bytes.strip_prefix(BOM).unwrap_or(bytes);
        }
        match std::str::from_utf8(bytes) {
            Ok(text) => Some(Ok((line, text))),
            Err(e) => {
                self.done = true;
                let byte = bytes.get(e.valid_up_to()).copied().unwrap_or(0);
                Some(Err(TextError::NotUtf8 { line, byte }))
            }
        }
    }

    /// Reads the next line into the buffer without its line end; false at
    /// the end of the file.
    fn fill(&mut self) -> Result<bool, TextError> {
        self.buffer.clear();
        // The limit and the line end ("\r\n"): a line of exactly
        // MAX_LINE_BYTES is read whole.
        let limit = MAX_LINE_BYTES as u64 + 2;
        let n = (&mut self.reader)
            .take(limit)
            .read_until(b'\n', &mut self.buffer)
            .map_err(|e| self.read_error(e))?;
        if n == 0 {
            return Ok(false);
        }
        self.line += 1;
        self.consumed += n as u64;
        self.count_inflated(n as u64)?;
        let ended = self.buffer.last() == Some(&b'\n');
        if ended {
            self.buffer.pop();
            if self.buffer.last() == Some(&b'\r') {
                self.buffer.pop();
            }
        }
        if self.buffer.len() > MAX_LINE_BYTES {
            return Err(TextError::LineTooLong {
                line: self.line,
                max: MAX_LINE_BYTES,
            });
        }
        Ok(true)
    }

    /// A failed read: of the decompressor, or of the file.
    fn read_error(&self, e: std::io::Error) -> TextError {
        match self.inflated {
            Some(_) => TextError::Gzip(e.to_string()),
            None => TextError::Io(e.to_string()),
        }
    }

    /// The gzip ratio limit, judged as the file decompresses.
    fn count_inflated(&mut self, n: u64) -> Result<(), TextError> {
        let Some((read, cap)) = &mut self.inflated else {
            return Ok(());
        };
        *read += n;
        if *read > GZIP_RATIO_FREE_BYTES && *read > *cap {
            return Err(TextError::Gzip(format!(
                "decompresses more than {MAX_GZIP_RATIO}× its size \
                 (a compression bomb, not a data file)"
            )));
        }
        Ok(())
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use std::io::Write;

    fn file(name: &str, bytes: &[u8]) -> std::path::PathBuf {
        let path = std::env::temp_dir().join(format!("ascent-lines-{}-{name}", std::process::id()));
        std::fs::write(&path, bytes).unwrap();
        path
    }

    fn all(path: &Path) -> Result<Vec<(usize, String)>, TextError> {
        let mut lines = Utf8Lines::open(path)?;
        let mut out = Vec::new();
        while let Some(line) = lines.next_line() {
            let (n, text) = line?;
            out.push((n, text.to_string()));
        }
        Ok(out)
    }

    #[test]
    fn lines_equal_the_whole_file_readers_text() {
        let text = "\u{feff}# epoch: x\n\nБайконур,1\r\nlast without newline";
        let path = file("plain", text.as_bytes());
        let whole = crate::text::read_utf8(&path).unwrap();
        let expected: Vec<(usize, String)> = (1..).zip(whole.lines().map(String::from)).collect();
        assert_eq!(all(&path).unwrap(), expected);
        let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
        gz.write_all(text.as_bytes()).unwrap();
        let gz_path = file("gz", &gz.finish().unwrap());
        assert_eq!(all(&gz_path).unwrap(), expected);
        std::fs::remove_file(path).ok();
        std::fs::remove_file(gz_path).ok();
    }

    /// Readers at the positions one reader gave read on from there, with
    /// the same numbers: in a plain file, and in the text of a gzip or
    /// `.Z` file (its text written to a file no name points to).
    #[test]
    fn readers_at_positions_of_a_shared_file_read_on_from_there() {
        let text = "\u{feff}a\r\nb\n\nБайконур\nlast";
        let path = file("shared", text.as_bytes());
        let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
        gz.write_all(text.as_bytes()).unwrap();
        let gz_path = file("shared_gz", &gz.finish().unwrap());
        // A real `.Z` file (testdata/gnss/README.md).
        let z_path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../testdata/gnss/york0440.first100.15o.b10.Z");
        for p in [&path, &gz_path, &z_path] {
            let expected = all(p).unwrap();
            let mut lines = Utf8Lines::open(p).unwrap();
            let mut starts = Vec::new();
            loop {
                let offset = lines.next_offset();
                let Some(line) = lines.next_line() else { break };
                starts.push((offset, line.unwrap().0));
            }
            assert_eq!(starts.len(), expected.len());
            let shared = SharedFile::text_of(p).unwrap().unwrap();
            for (k, &(offset, n)) in starts.iter().enumerate() {
                let mut at = Utf8Lines::at(&shared, offset, n);
                let mut rest = Vec::new();
                while let Some(line) = at.next_line() {
                    let (n, text) = line.unwrap();
                    rest.push((n, text.to_string()));
                }
                assert_eq!(rest, expected[k..], "{}: from line {n}", p.display());
            }
        }
        // The decompressed text is in no file of the temporary folder
        // (Unix: removed as it is made), while it is held.
        #[cfg(unix)]
        {
            let _held = SharedFile::text_of(&gz_path).unwrap().unwrap();
            let prefix = format!(".ascent-text-{}-", std::process::id());
            let names = std::fs::read_dir(std::env::temp_dir()).unwrap();
            let names = names.filter_map(|e| e.ok()?.file_name().into_string().ok());
            assert_eq!(names.filter(|n| n.starts_with(&prefix)).count(), 0);
        }
        // A gzip bomb is refused while it is decompressed, as when it is
        // read line by line (past the ratio's free 16 MiB). In this test,
        // not a test of its own: the name check above runs alone.
        let zeros = vec![0u8; 24 << 20];
        let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
        gz.write_all(&zeros).unwrap();
        let bomb = file("bomb_gz", &gz.finish().unwrap());
        let err = SharedFile::text_of(&bomb).unwrap_err();
        assert!(matches!(err, TextError::Gzip(_)), "{err}");
        for p in [path, gz_path, bomb] {
            std::fs::remove_file(p).ok();
        }
    }

    #[test]
    fn a_line_of_exactly_the_limit_is_read_whole_with_either_line_end() {
        for end in [&b"\n"[..], b"\r\n"] {
            let mut bytes = vec![b'y'; MAX_LINE_BYTES];
            bytes.extend_from_slice(end);
            bytes.extend_from_slice(b"z\n");
            let path = file("exact", &bytes);
            let lines = all(&path).unwrap();
            assert_eq!(lines.len(), 2);
            assert_eq!(lines[0].1.len(), MAX_LINE_BYTES);
            assert_eq!(lines[1], (2, "z".to_string()));
            std::fs::remove_file(path).ok();
        }
    }

    #[test]
    fn a_long_line_bad_bytes_and_a_bomb_are_errors_at_their_line() {
        let mut long = b"a\n".to_vec();
        long.extend(vec![b'x'; MAX_LINE_BYTES + 10]);
        let path = file("long", &long);
        let err = all(&path).unwrap_err();
        assert_eq!(
            err,
            TextError::LineTooLong {
                line: 2,
                max: MAX_LINE_BYTES
            }
        );
        let path2 = file("latin1", b"a\nBaik\xf4nur\n");
        assert_eq!(
            all(&path2).unwrap_err(),
            TextError::NotUtf8 {
                line: 2,
                byte: 0xf4
            }
        );
        let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
        gz.write_all(&vec![b'\n'; 64 << 20]).unwrap();
        let path3 = file("bomb", &gz.finish().unwrap());
        assert!(matches!(all(&path3), Err(TextError::Gzip(m)) if m.contains("bomb")));
        for p in [path, path2, path3] {
            std::fs::remove_file(p).ok();
        }
    }
}
