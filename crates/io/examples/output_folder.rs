//! Writes a small output folder the way Ascent's commands do, and prints
//! its manifest: `cargo run -p ascent-io --example output_folder -- DIR`.

use ascent_io::{OutputDir, Overwrite};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let target: PathBuf = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("ascent-io-example"));
    let dir = OutputDir::begin(&target, Overwrite::Refuse, &[])?;
    std::fs::write(dir.path().join("summary.json"), "{\"ok\": true}\n")?;
    let manifest = dir.commit("output_folder example")?;
    println!("{}", serde_json::to_string_pretty(&manifest)?);
    Ok(())
}
