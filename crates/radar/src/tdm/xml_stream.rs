//! A TDM in XML fed one line at a time, in memory bounded by its largest
//! segment: the text is cut after each child of `<body>` (a `<segment>`)
//! and each piece is parsed by the whole-message reader
//! ([`super::xml::parse_into`]) on its own, wrapped in the root's and the
//! body's own start tags (so their namespaces hold) and closed after.
//!
//! The cut is found by a lexical scan that skips comments, CDATA,
//! processing instructions and declarations whole; a piece that does not
//! parse on its own (a cut in a wrong place, an entity the DOCTYPE
//! declared) is an error, and the caller can then read the file whole, as
//! the feed does: a file that streams gives what [`super::read_tdm_xml`]
//! gives, one that does not is read by it.

use super::build::Builder;
use super::xml::{find, parse_into, Part, MAX_XML_DEPTH};
use super::{Segment, TdmFormat};
use crate::measurement::{ReadError, ReadErrorKind};
use std::collections::BTreeSet;

/// Largest piece held, bytes: a segment, or the header before the first
/// one (the limit of a whole file's text, `ascent_io`'s `MAX_INPUT_BYTES`).
pub const MAX_XML_PIECE_BYTES: usize = 2 << 30;

/// A TDM in XML read a line at a time, handing out each segment once its
/// `</segment>` is read.
#[derive(Debug)]
pub struct TdmXmlSegments {
    builder: Builder,
    /// The text since the last cut, each line ended by `\n`.
    piece: String,
    /// The file line `piece` starts on.
    piece_line: usize,
    /// Bytes of `piece` lexed.
    pos: usize,
    /// A construct whose end is still to be read.
    open: Option<Open>,
    nesting: Nesting,
    /// Children of `<body>` cut so far.
    cut: usize,
    /// Children of `<body>` to parse (`None`: all); the first is always
    /// parsed, as it holds the header.
    only: Option<BTreeSet<usize>>,
}

impl TdmXmlSegments {
    /// A reader of the file `source` (named in errors).
    pub fn new(source: &str) -> Self {
        Self {
            builder: Builder::new(source, TdmFormat::Xml),
            piece: String::new(),
            piece_line: 1,
            pos: 0,
            open: None,
            nesting: Nesting::default(),
            cut: 0,
            only: None,
        }
    }

    /// Parses only the segments numbered `segments` (0-based, in file
    /// order) and the first; the others are scanned, not parsed, and their
    /// text is not kept. Such a reader checks only what it parses:
    /// [`TdmXmlSegments::finish`] is for a reader of every segment.
    pub fn only(mut self, segments: impl IntoIterator<Item = usize>) -> Self {
        self.only = Some(segments.into_iter().collect());
        self
    }

    /// Takes line `line` (1-based, without its line end); the segments it
    /// closes, each with its number.
    pub fn line(&mut self, line: usize, raw: &str) -> Result<Vec<(usize, Segment)>, ReadError> {
        if self.piece.len() + raw.len() >= MAX_XML_PIECE_BYTES {
            let kind = ReadErrorKind::Structure(format!(
                "an XML segment longer than {MAX_XML_PIECE_BYTES} bytes"
            ));
            return Err(ReadError::new(self.builder.source(), line, kind));
        }
        self.piece.push_str(raw);
        // A line whose text ends in a CR lost "\r\n" (its own CR, then the
        // line end): both go back, so that XML's end-of-line normalization
        // sees the file's own text (a lone "\n" would merge with the CR).
        self.piece
            .push_str(if raw.ends_with('\r') { "\r\n" } else { "\n" });
        let mut closed = Vec::new();
        while let Some(end) = self.next_cut(line)? {
            if let Some(segment) = self.cut_at(end, line)? {
                closed.push(segment);
            }
        }
        if !self.wanted(self.cut) {
            self.drop_lexed();
        }
        Ok(closed)
    }

    /// Whether piece `index` is parsed.
    fn wanted(&self, index: usize) -> bool {
        index == 0 || self.only.as_ref().is_none_or(|s| s.contains(&index))
    }

    /// Drops the lexed text of a piece that will not be parsed, so that a
    /// reader of one station holds none of the others' segments.
    fn drop_lexed(&mut self) {
        let keep_from = self.open.as_ref().map_or(self.pos, |open| open.start);
        self.piece.drain(..keep_from);
        self.pos -= keep_from;
        if let Some(open) = &mut self.open {
            open.start -= keep_from;
            open.searched -= keep_from;
        }
    }

    /// Ends the message: parses what follows the last segment cut and
    /// checks that every block is closed and there was a segment. Gives
    /// the segments found there (none in a file the scan cut right: a
    /// caller that reads some segments only, [`TdmXmlSegments::only`],
    /// would not have them).
    pub fn finish(mut self) -> Result<Vec<(usize, Segment)>, ReadError> {
        if self.only.is_some() {
            return Ok(Vec::new());
        }
        let piece = std::mem::take(&mut self.piece);
        self.parse(&piece, "")?;
        let first = self.cut;
        let tdm = self.builder.finish()?;
        Ok((first..).zip(tdm.segments).collect())
    }

    /// Lexes on to the end of the next child of `<body>` (the byte after
    /// its end tag), or to the end of the text read.
    fn next_cut(&mut self, line: usize) -> Result<Option<usize>, ReadError> {
        loop {
            let mut open = match self.open.take() {
                Some(open) => open,
                None => {
                    let Some(off) = self.piece.get(self.pos..).and_then(|t| t.find('<')) else {
                        self.pos = self.piece.len();
                        return Ok(None);
                    };
                    let start = self.pos + off;
                    let rest = self.piece.get(start..).unwrap_or_default();
                    Open::new(start, closer_of(rest))
                }
            };
            let Some(end) = open.find_end(self.piece.as_bytes()) else {
                self.open = Some(open);
                self.pos = self.piece.len();
                return Ok(None);
            };
            self.pos = end;
            let tag = self.piece.get(open.start..end).unwrap_or_default();
            let element = open.closer == ">" && !tag.starts_with("<!");
            if element && self.nesting.tag(tag, line, self.builder.source())? {
                return Ok(Some(end));
            }
        }
    }

    /// Cuts the text at `end` (on file line `line`) and parses the piece
    /// before it if wanted.
    fn cut_at(&mut self, end: usize, line: usize) -> Result<Option<(usize, Segment)>, ReadError> {
        let rest = self.piece.split_off(end);
        let piece = std::mem::replace(&mut self.piece, rest);
        let index = self.cut;
        let wanted = self.wanted(index);
        let closes = self.nesting.closes();
        let segment = if wanted {
            self.parse(&piece, &closes)?;
            self.builder.take_closed().map(|s| (index, s))
        } else {
            None
        };
        self.cut += 1;
        self.piece_line = line;
        self.pos = 0;
        Ok(segment)
    }

    /// Parses `piece` followed by `closes`, wrapped unless it is the first.
    fn parse(&mut self, piece: &str, closes: &str) -> Result<(), ReadError> {
        if self.cut == 0 {
            let text = format!("{piece}{closes}");
            return parse_into(&mut self.builder, &text, Part::Whole);
        }
        let Nesting {
            root_tag, body_tag, ..
        } = &self.nesting;
        let text = format!("{root_tag}{body_tag}{piece}{closes}");
        let part = Part::Continuation {
            line_offset: self.piece_line - 1,
        };
        parse_into(&mut self.builder, &text, part)
    }
}

/// Where the lexical scan is in the element tree.
#[derive(Debug, Default)]
struct Nesting {
    depth: usize,
    /// Local name of the element open at depth 2 (the root's child).
    parent: String,
    /// The root's start tag and its child's (the body's), line ends
    /// blanked: the wrap of every piece after the first.
    root_tag: String,
    body_tag: String,
    /// Their qualified names, the root first.
    names: Vec<String>,
}

impl Nesting {
    /// Follows one start or end tag (on line `line` of `source`); true
    /// when it ends a child of `<body>`.
    fn tag(&mut self, tag: &str, line: usize, source: &str) -> Result<bool, ReadError> {
        if tag.starts_with("</") {
            let cut = self.depth == 3 && self.parent == "body";
            self.depth = self.depth.saturating_sub(1);
            return Ok(cut);
        }
        if tag.ends_with("/>") {
            return Ok(false);
        }
        self.depth += 1;
        if self.depth > MAX_XML_DEPTH {
            let kind = ReadErrorKind::Structure(format!(
                "elements nested deeper than {MAX_XML_DEPTH} levels"
            ));
            return Err(ReadError::new(source, line, kind));
        }
        let name = qualified_name(tag);
        let blanked = || tag.replace(['\n', '\r'], " ");
        match self.depth {
            1 => {
                self.root_tag = blanked();
                self.names = vec![name.to_string()];
            }
            2 => {
                self.parent = local(name).to_string();
                self.body_tag = blanked();
                self.names.truncate(1);
                self.names.push(name.to_string());
            }
            _ => {}
        }
        Ok(false)
    }

    /// The end tags that close the root and its child, innermost first.
    fn closes(&self) -> String {
        self.names.iter().rev().map(|n| format!("</{n}>")).collect()
    }
}

/// A construct (tag, comment, CDATA, processing instruction) being lexed,
/// perhaps over several lines.
#[derive(Debug, Clone, Copy)]
struct Open {
    /// Where its `<` is.
    start: usize,
    closer: &'static str,
    /// Where the search for the closer resumes.
    searched: usize,
    /// The quote of an attribute value the search is inside (a tag's `>`
    /// may be in one).
    quote: Option<u8>,
}

impl Open {
    fn new(start: usize, closer: &'static str) -> Self {
        Self {
            start,
            closer,
            searched: start + 1,
            quote: None,
        }
    }

    /// The end (the byte after the closer) in `text`, searched from where
    /// the last search stopped; `None`: not in `text` yet.
    fn find_end(&mut self, text: &[u8]) -> Option<usize> {
        let rest = text.get(self.searched..)?;
        if self.closer != ">" {
            let Some(at) = find(rest, self.closer.as_bytes()) else {
                let keep = self.closer.len() - 1;
                self.searched = text.len().saturating_sub(keep).max(self.searched);
                return None;
            };
            return Some(self.searched + at + self.closer.len());
        }
        for (i, &b) in rest.iter().enumerate() {
            match (self.quote, b) {
                (Some(q), _) if b == q => self.quote = None,
                (Some(_), _) => {}
                (None, b'"' | b'\'') => self.quote = Some(b),
                (None, b'>') => return Some(self.searched + i + 1),
                (None, _) => {}
            }
        }
        self.searched = text.len();
        None
    }
}

/// What ends the construct that `rest` starts with (`<` first).
fn closer_of(rest: &str) -> &'static str {
    if rest.starts_with("<!--") {
        "-->"
    } else if rest.starts_with("<![CDATA[") {
        "]]>"
    } else if rest.starts_with("<?") {
        "?>"
    } else {
        ">"
    }
}

/// The element name of a start tag (`<ndm:tdm a="1">` → `ndm:tdm`).
fn qualified_name(tag: &str) -> &str {
    let name = tag.trim_start_matches('<');
    let end = name
        .find(|c: char| c.is_whitespace() || c == '>' || c == '/')
        .unwrap_or(name.len());
    name.get(..end).unwrap_or_default()
}

/// A qualified name without its prefix.
fn local(name: &str) -> &str {
    name.rsplit(':').next().unwrap_or(name)
}
