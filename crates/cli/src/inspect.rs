//! `ascent inspect`: hand each file to the readers and print what they found.

use ascent_core::nominal::Nominal;
use std::path::Path;

/// Inspects every file; the first that cannot be read ends the run.
pub fn run(files: &[impl AsRef<Path>]) -> Result<(), String> {
    for path in files {
        let path = path.as_ref();
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| format!("{name}: {e}"))?;
        let description = describe(&bytes, &name)?;
        println!("{name}:\n{description}");
    }
    Ok(())
}

/// Recognises a file by its content and describes it.
fn describe(bytes: &[u8], name: &str) -> Result<String, String> {
    if let Ok(text) = std::str::from_utf8(bytes) {
        if looks_like_nominal(text) {
            return Nominal::from_csv(text, name, None)
                .map(|n| n.to_string())
                .map_err(|e| e.to_string());
        }
    }
    if let Some(d) = ascent_radar::inspect::inspect(bytes, name, None).map_err(|e| e.to_string())? {
        return Ok(d.to_string());
    }
    Err(format!(
        "{name}:1: not a file kind Ascent recognises (nominal trajectory CSV, stations CSV, radar CSV, CCSDS TDM)"
    ))
}

/// A nominal CSV has `# frame:` among its leading comments or a `t_s,x_m` header.
fn looks_like_nominal(text: &str) -> bool {
    text.lines()
        .map(str::trim)
        .take_while(|l| l.starts_with('#') || l.is_empty() || l.starts_with("t_s"))
        .any(|l| l.starts_with("# frame:") || l.starts_with("t_s,x_m"))
}
