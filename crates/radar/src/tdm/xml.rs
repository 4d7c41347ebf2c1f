//! The XML form of a TDM (CCSDS 505.0-B NDM/XML): `<tdm>` with `<header>`
//! and `<body>`, each `<segment>` with `<metadata>` and `<data>`, each
//! `<observation>` with `<EPOCH>` and one data element.

use super::build::{Builder, Event};
use super::{Tdm, TdmFormat};
use crate::measurement::{ReadError, ReadErrorKind};
use crate::text::excerpt;
use roxmltree::{Document, Node};

/// Reads a TDM in XML; `source` names the file in errors.
pub fn read_tdm_xml(text: &str, source: &str) -> Result<Tdm, ReadError> {
    let doc = Document::parse(text).map_err(|e| {
        ReadError::new(
            source,
            e.pos().row as usize,
            ReadErrorKind::Xml(e.to_string()),
        )
    })?;
    let mut r = XmlReader {
        doc: &doc,
        source,
        builder: Builder::new(source, TdmFormat::Xml),
    };
    let root = doc.root_element();
    if root.tag_name().name() != "tdm" {
        return Err(r.err(
            root,
            ReadErrorKind::Structure("root element is not <tdm>".into()),
        ));
    }
    let version = root.attribute("version").unwrap_or("").to_string();
    r.builder.push(r.line(root), Event::Version(version))?;
    for child in elements(root) {
        match child.tag_name().name() {
            "header" => r.header(child)?,
            "body" => r.body(child)?,
            other => return Err(r.unknown(child, other)),
        }
    }
    r.builder.finish()
}

fn elements<'a, 'i>(node: Node<'a, 'i>) -> impl Iterator<Item = Node<'a, 'i>> {
    node.children().filter(|c| c.is_element())
}

struct XmlReader<'d, 'i, 's> {
    doc: &'d Document<'i>,
    source: &'s str,
    builder: Builder<'s>,
}

impl XmlReader<'_, '_, '_> {
    fn line(&self, node: Node) -> usize {
        self.doc.text_pos_at(node.range().start).row as usize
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
