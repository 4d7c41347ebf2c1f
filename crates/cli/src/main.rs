//! The `ascent` command.
#![forbid(unsafe_code)]
fn main() {}
