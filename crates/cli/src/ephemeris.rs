//! `ascent ephemeris`: broadcast satellite positions and clocks as CSV.

use ascent_gnss::tools::{parse_sat_list, write_ephemeris_csv, EphemerisRequest};
use ascent_gnss::Broadcast;
use std::path::Path;

/// Writes the CONTRACT's ephemeris CSV to stdout.
pub fn run(
    nav: &Path,
    from: &str,
    to: &str,
    step_s: f64,
    sats: Option<&str>,
) -> Result<(), String> {
    let from = ascent_core::time::parse_epoch(from).map_err(|e| format!("--from: {e}"))?;
    let to = ascent_core::time::parse_epoch(to).map_err(|e| format!("--to: {e}"))?;
    let sats = sats
        .map(parse_sat_list)
        .transpose()
        .map_err(|e| format!("--sats: {e}"))?;
    let data = ascent_gnss::nav::read_nav(nav).map_err(|e| e.to_string())?;
    let broadcast = Broadcast::new(&data);
    let request = EphemerisRequest {
        from,
        to,
        step_s,
        sats,
    };
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(crate::say::QuietPipe(stdout.lock()));
    write_ephemeris_csv(&broadcast, &request, &mut out).map_err(|e| e.to_string())?;
    Ok(())
}
