//! Where a problem is, as error messages print it: `file:line`, or just
//! `file` when the problem is the file as a whole (line 0: an empty file
//! has no line 0 to point at).

use std::fmt;

/// A file name and a 1-based line (0: the whole file).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Place<'a>(pub &'a str, pub usize);

impl fmt::Display for Place<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.1 {
            0 => write!(f, "{}", self.0),
            line => write!(f, "{}:{line}", self.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Place;

    #[test]
    fn line_zero_names_the_file_alone() {
        assert_eq!(Place("a.csv", 3).to_string(), "a.csv:3");
        assert_eq!(Place("empty.csv", 0).to_string(), "empty.csv");
    }
}
