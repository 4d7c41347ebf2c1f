//! `ascent inspect`: hand each file to the readers and print what they found.

use crate::say::say;
use ascent_core::nominal::Nominal;
use std::path::Path;

/// Inspects every file; the first that cannot be read ends the run.
pub fn run(files: &[impl AsRef<Path>]) -> Result<(), String> {
    for path in files {
        let path = path.as_ref();
        let name = path.display().to_string();
        let bytes = ascent_io::text::read_bounded(path).map_err(|e| format!("{name}: {e}"))?;
        let description = describe(ascent_io::text::without_bom(&bytes), &name)?;
        say!("{name}:\n{description}");
    }
    Ok(())
}

/// Recognises a file by its content and describes it.
fn describe(bytes: &[u8], name: &str) -> Result<String, String> {
    if bytes.iter().all(u8::is_ascii_whitespace) {
        return Err(format!("{name}: the file is empty"));
    }
    if let Ok(text) = std::str::from_utf8(bytes) {
        if looks_like_nominal(text) {
            return Nominal::from_csv(text, name, None)
                .map(|n| n.to_string())
                .map_err(|e| e.to_string());
        }
    }
    if let Some(text) = std::str::from_utf8(bytes)
        .ok()
        .filter(|t| looks_like_pvt(t))
    {
        return describe_pvt(text, name);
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
    if let Some(text) = std::str::from_utf8(bytes)
        .ok()
        .filter(|t| looks_like_scenario(t))
    {
        return describe_scenario(text, name);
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
         receiver solutions CSV, CCSDS TDM, CCSDS OPM, RINEX 2/3 NAV/OBS, Compact RINEX, SP3, scenario TOML)"
    ))
}

/// Gzip or `.Z` (RINEX and SP3 travel compressed), a RINEX or Compact
/// RINEX header label, or an SP3 version line.
fn looks_like_gnss(bytes: &[u8]) -> bool {
    let first_line = bytes.split(|b| *b == b'\n').next().unwrap_or(&[]);
    bytes.starts_with(&[0x1f, 0x8b])
        || bytes.starts_with(&ascent_io::lzw::MAGIC)
        || first_line.windows(20).any(|w| w == b"RINEX VERSION / TYPE")
        || first_line.windows(20).any(|w| w == b"CRINEX VERS   / TYPE")
        || matches!(first_line, [b'#', b'c' | b'd', _, ..])
}

/// Receiver solutions: a `time_s,x_m,...` header after the leading comments.
fn looks_like_pvt(text: &str) -> bool {
    text.lines()
        .map(str::trim)
        .find(|l| !l.starts_with('#') && !l.is_empty())
        .is_some_and(|l| l.starts_with("time_s,x_m,y_m,z_m,vx_mps"))
}

/// How many fixes, over what span, with what σ or covariance.
fn describe_pvt(text: &str, name: &str) -> Result<String, String> {
    use ascent_track::{GnssMeasurement, Payload};
    let loaded = ascent_track::files::load_pvt(text, name, None).map_err(|e| e.to_string())?;
    let fixes = &loaded.measurements;
    let (Some(first), Some(last)) = (fixes.first(), fixes.last()) else {
        return Ok("receiver solutions (CSV): no fix".into());
    };
    let with_cov = fixes
        .iter()
        .filter(|m| {
            matches!(
                &m.payload,
                Payload::Gnss(GnssMeasurement::Pvt {
                    covariance: Some(_),
                    ..
                })
            )
        })
        .count();
    let with_sigma = fixes
        .iter()
        .filter(|m| {
            matches!(
                &m.payload,
                Payload::Gnss(GnssMeasurement::Pvt {
                    sigma_pos_m: Some(_),
                    ..
                })
            )
        })
        .count();
    Ok(format!(
        "receiver solutions (CSV, ECEF): {} fixes from {} to {} ({:.0} s); {with_sigma} with σ, \
         {with_cov} with a full covariance",
        fixes.len(),
        ascent_core::time::format_gpst(first.epoch),
        ascent_core::time::format_gpst(last.epoch),
        (last.epoch - first.epoch).to_seconds(),
    ))
}

/// A scenario TOML: a top-level `liftoff = ` key before any table.
fn looks_like_scenario(text: &str) -> bool {
    text.lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with('['))
        .any(|l| l.starts_with("liftoff") && l.contains('='))
}

/// A scenario, read and validated as `simulate` would, in a few lines.
fn describe_scenario(text: &str, name: &str) -> Result<String, String> {
    let s = ascent_sim::scenario::Scenario::from_toml(text, name).map_err(|e| e.to_string())?;
    let stations: Vec<&str> = s.stations.iter().map(|st| st.name.as_str()).collect();
    Ok(format!(
        "scenario {:?}: lift-off {} from {:.2}° N {:.2}° E, target {:.0} × {:.0} km at {:.1}°; \
         {} stations ({}); dispersion family {}",
        s.name,
        s.liftoff,
        s.site.lat_deg,
        s.site.lon_deg,
        s.target.perigee_km,
        s.target.apogee_km,
        s.target.incl_deg,
        stations.len(),
        stations.join(", "),
        // As the scenario's own key spells it.
        serde_json::to_value(s.dispersion.family).unwrap_or_default(),
    ))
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
    fn receiver_solutions_are_recognised_and_counted() {
        let text = "# epoch: 2020-06-25T06:00:00 GPST\ntime_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,sigma_pos_m\n\
                    1,6.5e6,0,0,0,7500,0,3\n2,6.5e6,7500,0,0,7500,0,\n";
        assert!(looks_like_pvt(text) && !looks_like_nominal(text));
        let d = describe(text.as_bytes(), "pvt.csv").unwrap();
        assert!(
            d.contains("2 fixes") && d.contains("1 with σ, 0 with a full covariance"),
            "{d}"
        );
        let bad = "time_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps\n1,a,0,0,0,0,0\n";
        assert!(describe(bad.as_bytes(), "pvt.csv")
            .unwrap_err()
            .starts_with("pvt.csv:2:"));
    }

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
