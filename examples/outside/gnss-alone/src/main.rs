//! GNSS alone: broadcast orbits of GPS, GLONASS and Galileo against a
//! precise orbit, with nothing of Ascent but `ascent-gnss`.
//!
//! `cargo run -p gnss-alone [NAV SP3]` (default: Ascent's 2020-06-25 files).

use ascent_gnss::hifitime::Epoch;
use ascent_gnss::nav::read_nav;
use ascent_gnss::sp3::read_sp3;
use ascent_gnss::{Broadcast, SatelliteSource, System};
use std::collections::BTreeMap;
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let data = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../testdata/gnss");
    let mut args = std::env::args().skip(1).map(PathBuf::from);
    let nav_path = args
        .next()
        .unwrap_or_else(|| data.join("ESBC00DNK_R_20201770000_01D_MN.rnx.gz"));
    let sp3_path = args
        .next()
        .unwrap_or_else(|| data.join("GRG0MGXFIN_20201770000_01D_15M_ORB.SP3.gz"));
    let broadcast = Broadcast::new(&read_nav(&nav_path)?);
    let precise = read_sp3(&sp3_path)?;

    // 3-D error of the broadcast orbit at every SP3 epoch, per system.
    let mut errors: BTreeMap<System, Vec<f64>> = BTreeMap::new();
    for epoch in &precise.epochs {
        for p in &epoch.positions {
            if let Ok(s) = broadcast.sat_state(p.sat, epoch.epoch) {
                let e = (s.pos_m - p.pos_m).norm();
                errors.entry(p.sat.system).or_default().push(e);
            }
        }
    }
    let span = |e: Option<Epoch>| e.map_or("-".to_string(), |e| e.to_string());
    println!(
        "{} against {} ({} .. {})",
        nav_path.display(),
        sp3_path.display(),
        span(precise.epochs.first().map(|e| e.epoch)),
        span(precise.epochs.last().map(|e| e.epoch))
    );
    for (system, e) in &errors {
        let rms = (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt();
        let max = e.iter().copied().fold(0.0, f64::max);
        println!(
            "{system:?}: {} samples, RMS {rms:.2} m, max {max:.2} m",
            e.len()
        );
    }
    let galileo = errors
        .get(&System::Galileo)
        .ok_or("no Galileo in the files")?;
    assert!(!galileo.is_empty());
    Ok(())
}
