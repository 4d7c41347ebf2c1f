//! A TDM in XML read a line at a time (`TdmXmlSegments`) gives what the
//! whole-message reader gives: the same segments, lines included, and an
//! error for every file that reader refuses.

#![allow(clippy::unwrap_used)]

use ascent_radar::measurement::ReadError;
use ascent_radar::tdm::{read_tdm_xml, Segment, TdmXmlSegments};

fn example6() -> String {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../testdata/ccsds/TDMExample6.xml"
    );
    std::fs::read_to_string(path).unwrap()
}

/// The segments of `text` fed a line at a time (only those in `only`, if
/// given), or the first error.
fn streamed(text: &str, only: Option<&[usize]>) -> Result<Vec<(usize, Segment)>, ReadError> {
    let mut reader = TdmXmlSegments::new("s.xml");
    if let Some(only) = only {
        reader = reader.only(only.iter().copied());
    }
    let mut segments = Vec::new();
    for (i, line) in text.lines().enumerate() {
        segments.extend(reader.line(i + 1, line)?);
    }
    if only.is_none() {
        let rest = reader.finish()?;
        assert!(rest.is_empty(), "every segment cut out: {rest:?}");
    }
    Ok(segments)
}

/// Streamed and whole agree on `text`: the same segments, or both refuse
/// it (at the same line when the refusal is TDM's, not the XML syntax's).
fn agree(text: &str) {
    let whole = read_tdm_xml(text, "s.xml");
    let stream = streamed(text, None);
    match (&whole, &stream) {
        (Ok(tdm), Ok(segments)) => {
            let numbered: Vec<_> = tdm.segments.iter().cloned().enumerate().collect();
            assert_eq!(&numbered, segments);
        }
        (Err(w), Err(s)) if !w.to_string().contains("XML") => {
            assert_eq!(w.line, s.line, "{w} / {s}");
        }
        (Err(_), Err(_)) => {}
        _ => panic!("whole {whole:?}\nstream {stream:?}\n{text}"),
    }
}

/// Example 6 with its one segment three times, each of another station,
/// and the hard cases between and inside them.
fn three_stations() -> String {
    let text = example6();
    let start = text.find("    <segment>").unwrap();
    let end = text.find("</segment>").unwrap() + "</segment>".len();
    let segment = &text[start..end];
    let second = segment.replace("NORTH", "SOUTH").replace(
        "<COMMENT>This is a data comment</COMMENT>",
        "<COMMENT><![CDATA[</segment> <a>]]></COMMENT>",
    );
    let third = segment.replace("NORTH", "WEST").replace('\n', " ");
    format!(
        "{}\n<!-- a </segment> in a comment\n</body> -->\n{second}{}<?pi </segment>?>\n{}",
        &text[..end],
        third.trim_start(),
        &text[end..]
    )
}

#[test]
fn a_tdm_in_xml_streams_as_it_reads_whole() {
    let text = three_stations();
    let tdm = read_tdm_xml(&text, "s.xml").unwrap();
    assert_eq!(tdm.segments.len(), 3);
    let stations: Vec<_> = (tdm.segments.iter())
        .map(|s| s.metadata.participant(1).unwrap_or_default().to_string())
        .collect();
    assert_eq!(stations, ["NORTH", "SOUTH", "WEST"]);
    agree(&example6());
    agree(&text);
    // Only the third (and the first, which carries the header) parsed.
    let only = streamed(&text, Some(&[2])).unwrap();
    let numbers: Vec<_> = only.iter().map(|(i, _)| *i).collect();
    assert_eq!(numbers, [0, 2]);
    assert_eq!(only[1].1, tdm.segments[2]);
    // Prefixed names: the pieces are wrapped in the file's own tags.
    let prefixed = text
        .replace("<tdm ", "<ndm:tdm xmlns:ndm=\"urn:ccsds:ndm\" ")
        .replace("</tdm>", "</ndm:tdm>")
        .replace("<body>", "<ndm:body>")
        .replace("</body>", "</ndm:body>")
        .replace("<segment>", "<ndm:segment>")
        .replace("</segment>", "</ndm:segment>");
    assert_eq!(read_tdm_xml(&prefixed, "s.xml").unwrap().segments.len(), 3);
    agree(&prefixed);
}

#[test]
fn a_tdm_in_xml_streamed_refuses_what_the_whole_read_refuses() {
    let text = three_stations();
    let lines: Vec<&str> = text.lines().collect();
    // Cut after every line: both refuse each cut file but the whole one.
    for n in 1..lines.len() {
        agree(&lines[..n].join("\n"));
    }
    let cases = [
        text.replace("<RANGE>80452.7542</RANGE>", "<RANGE>8O452</RANGE>"),
        text.replacen("</segment>", "</segmen>", 2),
        text.replace("<data>", "<data><extra/>"),
        text.replacen("    <segment>", "    <junk/><segment>", 2),
        text.replace("</body>", "</body><after/>"),
        text.replace("</tdm>", "</tdm><second/>"),
        format!("{}{}", "<a>".repeat(70), text),
        // A CR of the text's own before a line end, and a lone CR: XML
        // makes each a line end of its own.
        text.replacen("This is a data comment", "a\r\r\nb\rc", 1),
        // A `>` and a `/>` inside attribute values, as a tag's end would be.
        text.replace("<tdm ", "<tdm a=\"1/>2\" b='>' "),
        std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../testdata/ccsds/TDM-data-number-format-error.xml"
        ))
        .unwrap(),
    ];
    for case in &cases {
        agree(case);
    }
    // A DOCTYPE (entities declared for the whole file, which a piece
    // would not know) is refused by both.
    let entity = text
        .replace(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>",
            "<!DOCTYPE tdm [<!ENTITY n \"NORTH\">]>",
        )
        .replace("WEST", "&n;");
    assert!(read_tdm_xml(&entity, "s.xml").is_err());
    agree(&entity);
    let number = streamed(&cases[0], None).unwrap_err();
    assert_eq!(
        number.line,
        read_tdm_xml(&cases[0], "s.xml").unwrap_err().line
    );
}
