//! The contract's radar CSV read by Ascent's reader against the `csv`
//! crate (issue 20: "hand-written where a kept crate serves"), on the same
//! 100 000-row text in memory: `read_radar_csv` (header checks, epoch,
//! per-row validation, `RadarMeasurement`s with their origin) against
//! `csv::ReaderBuilder` with `#` comments and cells trimmed (as the
//! contract's reader trims them), each record's five cells parsed
//! and turned into the same `RadarMeasurement`s (no validation beyond the
//! number parse). The throughput column is rows per second.
//!
//! `cargo bench -p ascent-radar --bench radar_csv`

#![allow(clippy::expect_used)]

use ascent_radar::csv::read_radar_csv;
use ascent_radar::measurement::{Origin, RadarMeasurement};
use divan::{black_box, counter::ItemsCount, Bencher};
use hifitime::{Duration, Epoch};
use std::sync::Arc;

const ROWS: usize = 100_000;

fn main() {
    divan::main();
}

fn text() -> String {
    let mut t =
        String::from("# epoch: 2024-03-20T12:00:00 UTC\ntime_s,station,range_m,az_rad,el_rad\n");
    for i in 0..ROWS {
        let az = if i % 7 == 0 {
            String::new()
        } else {
            format!("{:.9}", 1.0 + i as f64 * 1e-6)
        };
        t.push_str(&format!(
            "{:.3},Station{},{:.3},{az},{:.9}\n",
            i as f64 * 0.1,
            i % 8,
            100_000.0 + i as f64 * 3.7,
            0.2 + i as f64 * 1e-7
        ));
    }
    t
}

#[divan::bench]
fn ascent_reader(bencher: Bencher) {
    let t = text();
    bencher
        .counter(ItemsCount::new(ROWS))
        .bench(|| read_radar_csv(black_box(&t), "radar.csv", None).expect("reads"));
}

#[divan::bench]
fn csv_crate(bencher: Bencher) {
    let t = text();
    let epoch = ascent_core::time::parse_epoch("2024-03-20T12:00:00 UTC").expect("epoch");
    bencher
        .counter(ItemsCount::new(ROWS))
        .bench(|| read_with_csv_crate(black_box(&t), epoch));
}

fn read_with_csv_crate(text: &str, epoch: Epoch) -> Vec<RadarMeasurement> {
    let source: Arc<str> = Arc::from("radar.csv");
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let number = |cell: Option<&str>| cell.filter(|c| !c.is_empty()).and_then(|c| c.parse().ok());
    let mut out = Vec::with_capacity(ROWS);
    for record in reader.records() {
        let r = record.expect("a record");
        let line = r.position().map_or(0, |p| p.line() as usize);
        let t_s: f64 = number(r.get(0)).expect("time");
        let tag = epoch + Duration::from_seconds(t_s);
        let origin = Origin {
            source_name: Arc::clone(&source),
            line,
        };
        let mut m = RadarMeasurement::new(tag, r.get(1).unwrap_or(""), origin);
        for k in 0..3 {
            m.set(k, number(r.get(2 + k)));
        }
        out.push(m);
    }
    out
}
