//! Writes a report set from synthetic outputs (all three modes, with
//! truth) and a Monte Carlo-style envelope figure.
//!
//! `cargo run -p ascent-report --example synthetic_report [DIR]`; without
//! DIR it writes under the system's temporary directory.

use ascent_report::{envelope_figure, synthetic, write_report_set, EnvelopeSeries};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("ascent-report-example"));
    let set = synthetic::report_set(true);
    let written = write_report_set(&dir, &set)?;
    for f in &written.files {
        println!("{}", f.display());
    }

    // A made-up envelope over 50 runs along X.
    let t: Vec<f64> = (0..=53).map(|i| i as f64 * 10.0).collect();
    let u: Vec<f64> = t.iter().map(|t| t / 530.0).collect();
    let series = EnvelopeSeries {
        axis: "X".into(),
        mean_m: u.iter().map(|u| 3000.0 * u * u).collect(),
        min_m: u.iter().map(|u| -2500.0 * u * u).collect(),
        max_m: u.iter().map(|u| 9000.0 * u * u).collect(),
        std_m: u.iter().map(|u| 2400.0 * u * u).collect(),
        sigma_mean_m: u.iter().map(|u| 120.0 + 300.0 * u).collect(),
        error_rms_m: Some(u.iter().map(|u| 110.0 + 320.0 * u).collect()),
        bound_m: Some(u.iter().map(|u| 80.0 + 220.0 * u).collect()),
        t_s: t,
    };
    for ext in ["svg", "png"] {
        let path = dir.join(format!("figures/envelope_radar_x.{ext}"));
        envelope_figure(
            &path,
            "Radar mode, 50 runs — envelope along X (NSSK)",
            &series,
        )?;
        println!("{}", path.display());
    }
    Ok(())
}
