//! The simulator with a changed scenario: the default launch, but with a
//! noisier receiver (pseudorange σ 1 → 3 m, which the filter is told) and
//! radars half as precise in range. One launch, tracked radar-only and
//! tight, against the truth.
//!
//! `cargo run --release -p sim-changed-scenario`

use ascent_sim::ascent_track::Mode;
use ascent_sim::launch::simulate_and_track;
use ascent_sim::scenario::Scenario;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut scenario = Scenario::default();
    scenario.name = "noisier sensors".into();
    scenario.gnss.pseudorange_sigma_m = 3.0;
    scenario.receiver_model.pseudorange_sigma_m = 3.0;
    for station in &mut scenario.stations {
        station.sigma_range_m *= 2.0;
    }
    scenario.validate()?;

    let seed = 7;
    let (_, launch, outputs) = simulate_and_track(&scenario, seed, &[Mode::Radar, Mode::Tight])?;
    println!(
        "{}: seed {seed}, {} measurements simulated",
        scenario.name,
        launch.measurements.len()
    );
    for out in &outputs {
        let c = &out.cutoff;
        println!(
            "{:?}: at cutoff (t = {:.0} s) position error {:.1} m (σ {:.1} m), velocity {:.3} m/s (σ {:.3}); {} used, {} rejected",
            out.mode,
            c.t_s,
            c.position_error_m.unwrap_or(f64::NAN),
            c.position_sigma_m,
            c.velocity_error_mps.unwrap_or(f64::NAN),
            c.velocity_sigma_mps,
            out.counts.used,
            out.counts.rejected_stage1 + out.counts.rejected_stage2,
        );
    }
    let [radar, tight] = [&outputs[0], &outputs[1]];
    assert!(tight.cutoff.position_sigma_m < radar.cutoff.position_sigma_m);
    Ok(())
}
