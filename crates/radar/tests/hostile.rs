//! Hostile input (issue #18): a reader meets limits with an error at the
//! file and line, never a stack overflow or unbounded memory.

#![allow(clippy::unwrap_used)]

use ascent_radar::measurement::ReadErrorKind;
use ascent_radar::tdm::{read_tdm, MAX_XML_DEPTH};

fn example6_xml() -> String {
    let path = format!(
        "{}/../../testdata/ccsds/TDMExample6.xml",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(path).unwrap()
}

/// Example 6 with `levels` nested `<a>` elements before its `<body>`.
fn nested(levels: usize) -> (String, usize) {
    let text = example6_xml();
    let at = text.find("<body>").unwrap();
    let line = 1 + text[..at].matches('\n').count();
    let mut out = text[..at].to_string();
    out.push_str(&"<a>\n".repeat(levels));
    out.push_str(&"</a>".repeat(levels));
    out.push_str(&text[at..]);
    (out, line)
}

#[test]
fn xml_nested_20000_deep_is_refused_at_its_line() {
    // Before the limit, the XML parser's recursion overflowed the stack.
    let (text, first_a) = nested(20_000);
    let err = read_tdm(&text, "deep.xml").unwrap_err();
    assert!(matches!(err.kind, ReadErrorKind::Structure(_)), "{err}");
    // <tdm> is level 1, so the first <a> past the limit is level 65.
    let expected = first_a + MAX_XML_DEPTH - 1;
    assert_eq!(err.line, expected, "{err}");
    assert!(err.to_string().contains("deep.xml"), "{err}");
}

#[test]
fn xml_within_the_depth_limit_still_reads_up_to_the_unknown_element() {
    // 10 levels are allowed; <a> itself is then an unknown element.
    let (text, first_a) = nested(10);
    let err = read_tdm(&text, "shallow.xml").unwrap_err();
    assert!(
        matches!(err.kind, ReadErrorKind::UnknownKeyword(_)),
        "{err}"
    );
    assert_eq!(err.line, first_a);
    // Comments, CDATA and self-closing tags do not nest.
    let text = example6_xml();
    let at = text.find("<body>").unwrap();
    let noise = "<!-- <x><x><x> -->".repeat(100) + &"<![CDATA[<y>]]>".repeat(100);
    let tdm = read_tdm(&format!("{}{noise}{}", &text[..at], &text[at..]), "ok.xml").unwrap();
    assert_eq!(tdm.data_count(), 20);
}
