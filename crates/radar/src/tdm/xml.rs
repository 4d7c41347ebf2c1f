//! The XML form of a TDM (CCSDS 505.0-B NDM/XML): `<tdm>` with `<header>`
//! and `<body>`, each `<segment>` with `<metadata>` and `<data>`, each
//! `<observation>` with `<EPOCH>` and one data element.

use super::build::{Builder, Event};
use super::{Tdm, TdmFormat};
use crate::measurement::{ReadError, ReadErrorKind};
use crate::text::excerpt;
use roxmltree::{Document, Node, ParsingOptions};

/// Deepest element nesting accepted. A TDM needs 6 (`tdm` › `body` ›
/// `segment` › `data` › `observation` › `EPOCH`); the XML parser recurses
/// once per level, so a hostile file 20 000 levels deep would overflow the
/// stack: it is refused before parsing (issue #18).
pub const MAX_XML_DEPTH: usize = 64;

/// Most XML nodes accepted: a day of 10-Hz triples is ≈ 5 M nodes.
pub const MAX_XML_NODES: u32 = 50_000_000;

/// Reads a TDM in XML; `source` names the file in errors.
pub fn read_tdm_xml(text: &str, source: &str) -> Result<Tdm, ReadError> {
    let mut builder = Builder::new(source, TdmFormat::Xml);
    parse_into(&mut builder, text, Part::Whole)?;
    builder.finish()
}

/// Which part of a TDM a text given to [`parse_into`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Part {
    /// The whole message, or its start (up to the end of the first
    /// segment, with the root and body closed after it).
    Whole,
    /// A later piece, wrapped in the root's and the body's own start tags
    /// on its first row, that row being line `1 + line_offset` of the file.
    Continuation { line_offset: usize },
}

/// Parses `text` (a whole TDM, or a piece of one as [`Part`] says) and
/// gives its events to `builder`.
pub(super) fn parse_into(builder: &mut Builder, text: &str, part: Part) -> Result<(), ReadError> {
    let line_offset = match part {
        Part::Whole => 0,
        Part::Continuation { line_offset } => line_offset,
    };
    let source = builder.source().to_string();
    check_depth(text, &source)?;
    let options = ParsingOptions {
        nodes_limit: MAX_XML_NODES,
        ..ParsingOptions::default()
    };
    let doc = Document::parse_with_options(text, options).map_err(|e| {
        ReadError::new(
            &source,
            e.pos().row as usize + line_offset,
            ReadErrorKind::Xml(e.to_string()),
        )
    })?;
    let mut r = XmlReader {
        source: &source,
        builder,
        newlines: line_ends(text),
        line_offset,
    };
    let root = doc.root_element();
    if root.tag_name().name() != "tdm" {
        return Err(r.err(
            root,
            ReadErrorKind::Structure("root element is not <tdm>".into()),
        ));
    }
    if part == Part::Whole {
        let version = root.attribute("version").unwrap_or("").to_string();
        r.builder.push(r.line(root), Event::Version(version))?;
    }
    for child in elements(root) {
        match child.tag_name().name() {
            "header" => r.header(child)?,
            "body" => r.body(child)?,
            other => return Err(r.unknown(child, other)),
        }
    }
    Ok(())
}

/// Refuses nesting deeper than [`MAX_XML_DEPTH`], naming the line where it
/// is reached. A lexical scan: comments, CDATA, processing instructions and
/// declarations are skipped whole, `<x/>` does not nest, `</x>` closes.
fn check_depth(text: &str, source: &str) -> Result<(), ReadError> {
    let bytes = text.as_bytes();
    let (mut depth, mut i, mut line) = (0usize, 0usize, 1usize);
    while let Some(off) = bytes
        .get(i..)
        .and_then(|b| b.iter().position(|&c| c == b'<'))
    {
        let start = i + off;
        line += count_newlines(bytes.get(i..start));
        let rest = bytes.get(start..).unwrap_or_default();
        let (closer, delta): (&[u8], isize) = if rest.starts_with(b"<!--") {
            (b"-->", 0)
        } else if rest.starts_with(b"<![CDATA[") {
            (b"]]>", 0)
        } else if rest.starts_with(b"<?") {
            (b"?>", 0)
        } else if rest.starts_with(b"<!") || rest.starts_with(b"</") {
            (b">", if rest.starts_with(b"</") { -1 } else { 0 })
        } else {
            (b">", 1)
        };
        let Some(len) = find(rest, closer) else { break };
        let tag = rest.get(..len + closer.len()).unwrap_or_default();
        let self_closing = delta == 1 && tag.ends_with(b"/>");
        if delta == 1 && !self_closing {
            depth += 1;
            if depth > MAX_XML_DEPTH {
                let kind = ReadErrorKind::Structure(format!(
                    "elements nested deeper than {MAX_XML_DEPTH} levels"
                ));
                return Err(ReadError::new(source, line, kind));
            }
        } else if delta == -1 {
            depth = depth.saturating_sub(1);
        }
        line += count_newlines(Some(tag));
        i = start + tag.len();
    }
    Ok(())
}

fn count_newlines(bytes: Option<&[u8]>) -> usize {
    bytes.map_or(0, |b| b.iter().filter(|&&c| c == b'\n').count())
}

/// Where `needle` first occurs in `haystack`.
pub(super) fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
}

fn elements<'a, 'i>(node: Node<'a, 'i>) -> impl Iterator<Item = Node<'a, 'i>> {
    node.children().filter(|c| c.is_element())
}

struct XmlReader<'s, 'b> {
    source: &'s str,
    builder: &'b mut Builder,
    /// Byte offsets of the text's line ends.
    newlines: Vec<usize>,
    /// File lines before the text's first row.
    line_offset: usize,
}

/// The byte offsets of the line ends of `text`.
fn line_ends(text: &str) -> Vec<usize> {
    text.bytes()
        .enumerate()
        .filter_map(|(i, b)| (b == b'\n').then_some(i))
        .collect()
}

impl XmlReader<'_, '_> {
    /// The 1-based file line of `node`: a binary search of the line ends
    /// (`Document::text_pos_at` counts from the start of the text at every
    /// call, which made a 14-MB file take 99 s).
    fn line(&self, node: Node) -> usize {
        let start = node.range().start;
        self.newlines.partition_point(|&i| i < start) + 1 + self.line_offset
    }

    fn err(&self, node: Node, kind: ReadErrorKind) -> ReadError {
        ReadError::new(self.source, self.line(node), kind)
    }

    fn unknown(&self, node: Node, name: &str) -> ReadError {
        self.err(node, ReadErrorKind::UnknownKeyword(excerpt(name, 40)))
    }

    fn text(node: Node) -> String {
        node.text().unwrap_or("").trim().to_string()
    }

    /// Header and metadata: every child is COMMENT or `KEY`value`</KEY>`.
    fn key_values(&mut self, parent: Node) -> Result<(), ReadError> {
        for child in elements(parent) {
            let name = child.tag_name().name();
            let event = match name {
                "COMMENT" => Event::Comment(Self::text(child)),
                _ => Event::KeyValue(name.to_string(), Self::text(child)),
            };
            self.builder.push(self.line(child), event)?;
        }
        Ok(())
    }

    fn header(&mut self, node: Node) -> Result<(), ReadError> {
        self.key_values(node)
    }

    fn body(&mut self, node: Node) -> Result<(), ReadError> {
        for segment in elements(node) {
            if segment.tag_name().name() != "segment" {
                return Err(self.unknown(segment, segment.tag_name().name()));
            }
            for part in elements(segment) {
                match part.tag_name().name() {
                    "metadata" => {
                        self.builder.push(self.line(part), Event::MetaStart)?;
                        self.key_values(part)?;
                        self.builder.push(self.line(part), Event::MetaStop)?;
                    }
                    "data" => self.data(part)?,
                    other => return Err(self.unknown(part, other)),
                }
            }
        }
        Ok(())
    }

    fn data(&mut self, node: Node) -> Result<(), ReadError> {
        self.builder.push(self.line(node), Event::DataStart)?;
        for obs in elements(node) {
            match obs.tag_name().name() {
                "COMMENT" => self
                    .builder
                    .push(self.line(obs), Event::Comment(Self::text(obs)))?,
                "observation" => self.observation(obs)?,
                other => return Err(self.unknown(obs, other)),
            }
        }
        self.builder.push(self.line(node), Event::DataStop)
    }

    fn observation(&mut self, obs: Node) -> Result<(), ReadError> {
        let children: Vec<Node> = elements(obs).collect();
        let (epoch, item) = match children.as_slice() {
            [e, v] if e.tag_name().name() == "EPOCH" => (*e, *v),
            _ => {
                let kind = ReadErrorKind::Structure(
                    "<observation> needs <EPOCH> then one data element".into(),
                );
                return Err(self.err(obs, kind));
            }
        };
        let event = Event::Data(
            item.tag_name().name().to_string(),
            Self::text(epoch),
            Self::text(item),
        );
        self.builder.push(self.line(item), event)
    }
}
