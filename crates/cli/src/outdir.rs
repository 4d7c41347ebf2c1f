//! `--out` folders of every command: begun before the work (so a folder
//! that cannot be written, is locked or holds someone's files is refused
//! at once) and committed with the command line in the manifest.

use ascent_io::{OutputDir, Overwrite};
use std::path::Path;

/// Starts writing `out`; `inputs` must not lie inside it.
pub fn begin(out: &Path, force: bool, inputs: &[&Path]) -> Result<OutputDir, String> {
    let policy = if force {
        Overwrite::Force
    } else {
        Overwrite::Refuse
    };
    OutputDir::begin(out, policy, inputs).map_err(|e| e.to_string())
}

/// Moves the finished folder into place, its manifest naming this command.
pub fn commit(dir: OutputDir) -> Result<(), String> {
    let command: Vec<String> = std::env::args().collect();
    dir.commit(&command.join(" "))
        .map(|_| ())
        .map_err(|e| e.to_string())
}
