//! Small text helpers shared by the readers.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

/// 1-based line number of a byte offset in `text` (offsets past the end give
/// the last line).
pub(crate) fn line_of_offset(text: &str, offset: usize) -> usize {
    1 + text.bytes().take(offset).filter(|&b| b == b'\n').count()
}

/// Splits one CSV line on commas, trimming each cell (the contract's CSV
/// files have no quoting).
pub(crate) fn cells(line: &str) -> Vec<&str> {
    line.split(',').map(str::trim).collect()
}

/// A `# key: value` comment line, if the line is one.
pub(crate) fn comment_key_value(line: &str) -> Option<(&str, &str)> {
    let body = line.trim_start().strip_prefix('#')?;
    let (key, value) = body.split_once(':')?;
    let key = key.trim();
    if key.is_empty() || key.contains(char::is_whitespace) {
        return None;
    }
    Some((key, value.trim()))
}

/// Text shortened to at most `max` characters for an error message.
pub(crate) fn excerpt(text: &str, max: usize) -> String {
    let mut out: String = text.chars().take(max).collect();
    if text.chars().count() > max {
        out.push('…');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_and_comments() {
        let t = "a\nb\nc";
        assert_eq!(line_of_offset(t, 0), 1);
        assert_eq!(line_of_offset(t, 2), 2);
        assert_eq!(line_of_offset(t, 99), 3);
        assert_eq!(
            comment_key_value("# epoch: 2020-01-01T00:00:00 UTC"),
            Some(("epoch", "2020-01-01T00:00:00 UTC"))
        );
        assert_eq!(comment_key_value("# just a remark"), None);
        assert_eq!(cells(" a , b,,c "), vec!["a", "b", "", "c"]);
        assert_eq!(excerpt("abcdef", 3), "abc…");
    }
}
