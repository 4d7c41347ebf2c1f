//! GPS and GLONASS satellite positions and clocks from the shared RINEX 3
//! navigation file (or one given on the command line), at one instant.
//!
//! `cargo run -p ascent-gnss --example positions [NAV_FILE] [EPOCH]`

use ascent_gnss::nav::read_nav;
use ascent_gnss::{Broadcast, SatelliteSource};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args.next().map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../testdata/gnss/ESBC00DNK_R_20201770000_01D_MN.rnx.gz")
    });
    let epoch = args
        .next()
        .unwrap_or_else(|| "2020-06-25T06:00:00 GPST".into());
    let t = ascent_core::time::parse_epoch(&epoch)?;
    let nav = read_nav(&path)?;
    let b = Broadcast::new(&nav);
    println!(
        "{} GPS and {} GLONASS records; at {epoch}:",
        nav.gps.len(),
        nav.glonass.len()
    );
    println!("sat        x_m             y_m             z_m          clock_s");
    for sat in b.sats() {
        if let Ok(s) = b.sat_state(sat, t) {
            println!(
                "{sat} {:15.3} {:15.3} {:15.3} {:14.6e}",
                s.pos_m.x, s.pos_m.y, s.pos_m.z, s.clock_s
            );
        }
    }
    Ok(())
}
