//! `ascent inspect`: hand each file to the readers and print what they found.

use crate::say::say;
use ascent_core::nominal::Nominal;
use std::path::Path;

/// Inspects every file; the first that cannot be read ends the run.
pub fn run(files: &[impl AsRef<Path>]) -> Result<(), String> {
    for path in files {
        let path = path.as_ref();
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| format!("{name}: {e}"))?;
        let description = describe(&bytes, &name)?;
        say!("{name}:\n{description}");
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
    if let Some(text) = std::str::from_utf8(bytes)
        .ok()
        .filter(|t| t.trim_start().starts_with("CCSDS_OPM_VERS"))
    {
        let s = ascent_orbit::opm::read_opm(text, name).map_err(|e| e.to_string())?;
        let orbit = s
            .first_orbit(&ascent_core::earth::WGS84)
            .map_err(|e| format!("{name}: {e}"))?;
        return Ok(format!(
            "CCSDS OPM: {} at {}, frame {:?}\n  first orbit {:.3} × {:.3} km, T {:.4} min, I {:.4}°",
            s.object,
            ascent_core::time::format_gpst(s.epoch),
            s.frame,
            orbit.hmin_km,
            orbit.hmax_km,
            orbit.period_min,
            orbit.incl_deg
        ));
    }
    if looks_like_gnss(bytes) {
        let text = ascent_gnss::text::decode_bytes(name, bytes).map_err(|e| e.to_string())?;
        return ascent_gnss::tools::inspect_text(name, &text)
            .map(|s| s.to_string())
            .map_err(|e| e.to_string());
    }
    if let Some(d) = ascent_radar::inspect::inspect(bytes, name, None).map_err(|e| e.to_string())? {
        return Ok(d.to_string());
    }
    Err(format!(
        "{name}:1: not a file kind Ascent recognises (nominal trajectory CSV, stations CSV, radar CSV, \
         CCSDS TDM, RINEX 3 NAV/OBS, SP3)"
    ))
}

/// Gzip (RINEX and SP3 travel compressed), a RINEX header label, or an
/// SP3 version line.
fn looks_like_gnss(bytes: &[u8]) -> bool {
    let first_line = bytes.split(|b| *b == b'\n').next().unwrap_or(&[]);
    bytes.starts_with(&[0x1f, 0x8b])
        || first_line.windows(20).any(|w| w == b"RINEX VERSION / TYPE")
        || matches!(first_line, [b'#', b'c' | b'd', _, ..])
}

/// A nominal CSV has `# frame:` among its leading comments or a `t_s,x_m` header.
fn looks_like_nominal(text: &str) -> bool {
    text.lines()
        .map(str::trim)
        .take_while(|l| l.starts_with('#') || l.is_empty() || l.starts_with("t_s"))
        .any(|l| l.starts_with("# frame:") || l.starts_with("t_s,x_m"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gnss_by_first_line() {
        assert!(looks_like_gnss(
            b"#cP2020  6 25  0  0  0.00000000      96 ORBIT"
        ));
        assert!(looks_like_gnss(b"#dP\nrest"));
        assert!(looks_like_gnss(&[0x1f, 0x8b, 8]));
        for not in [&b""[..], b"#", b"#c", b"#c\nP", b"#aP2020", b"t_s,x_m"] {
            assert!(!looks_like_gnss(not), "{not:?}");
        }
    }
}
