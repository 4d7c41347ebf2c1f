//! Reads a CCSDS TDM (KVN or XML) and prints its radar measurements per
//! station: range, azimuth and elevation, and what was skipped and why.
//!
//! ```text
//! cargo run -p ascent-radar --example read_tdm -- testdata/ccsds/TDMExample6.txt
//! ```

use ascent_core::time::format_gpst;
use ascent_radar::tdm::read_tdm;
use std::collections::BTreeMap;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let default = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../testdata/ccsds/TDMExample6.txt"
    );
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| default.to_string());
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{path}: {e}"))?;
    let tdm = read_tdm(&text, &path)?;
    let radar = tdm.radar_measurements(&path);
    let mut by_station: BTreeMap<&str, Vec<_>> = BTreeMap::new();
    for m in &radar.measurements {
        by_station.entry(m.station.as_str()).or_default().push(m);
    }
    let show =
        |v: Option<f64>, scale: f64| v.map_or("-".to_string(), |x| format!("{:.6}", x * scale));
    for (station, ms) in by_station {
        println!("station {station}: {} measurements", ms.len());
        println!(
            "  {:<32} {:>16} {:>14} {:>14}",
            "epoch (GPST)", "range_km", "az_deg", "el_deg"
        );
        for m in ms {
            let (az, el) = (m.az_rad.map(f64::to_degrees), m.el_rad.map(f64::to_degrees));
            println!(
                "  {:<32} {:>16} {:>14} {:>14}",
                format_gpst(m.epoch),
                show(m.range_m, 1e-3),
                show(az, 1.0),
                show(el, 1.0)
            );
        }
    }
    for s in &radar.skipped {
        println!(
            "skipped {}:{} {} ({})",
            path,
            s.line,
            s.keyword,
            s.reason.code()
        );
    }
    Ok(())
}
