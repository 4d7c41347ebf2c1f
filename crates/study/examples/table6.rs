//! A fusion study in code: build a scenario, run a small Monte Carlo
//! radar only and tightly coupled, and print the paper's table 6 (orbit
//! from the cutoff state minus the reference orbit, mean and σ over runs)
//! beside the paper's own figures.
//!
//! ```text
//! cargo run --release -p ascent-sim --example table6 [RUNS]
//! ```

use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_study::montecarlo::{self, Moments};
use ascent_track::Mode;

/// Table 6 of the paper (Soyuz/Progress 1988–1998, radar only): mean and
/// σ of H_min (km), H_max (km), T (min, see BRIEF.md) and I (deg).
const PAPER_MEAN: [f64; 4] = [-0.661, 3.620, 0.038, -0.000231];
const PAPER_STD: [f64; 4] = [3.474, 11.335, 0.118, 0.011126];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let runs: u64 = match std::env::args().nth(1) {
        Some(n) => n.parse()?,
        None => 8,
    };
    // The default scenario, changed in code: a longer loss of lock at
    // staging and a noisier receiver.
    let mut scenario = Scenario {
        name: "default, 30 s loss of lock, 2 m pseudoranges".into(),
        ..Scenario::default()
    };
    scenario.gnss.lock_loss_s = 30.0;
    scenario.gnss.pseudorange_sigma_m = 2.0;
    scenario.validate()?;

    let prepared = Prepared::new(&scenario)?;
    let modes = [Mode::Radar, Mode::Tight];
    let acc = montecarlo::run(&prepared, 1..1 + runs, &modes, &|| ());

    println!("{}: {runs} launches", scenario.name);
    println!(
        "{:<22} {:>17} {:>17} {:>17} {:>21}",
        "", "H_min, km", "H_max, km", "T, min", "I, deg"
    );
    println!(
        "{:<22} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>10} {:>10}",
        "", "mean", "σ", "mean", "σ", "mean", "σ", "mean", "σ"
    );
    let row = |name: &str, mean: [f64; 4], std: [f64; 4]| {
        println!(
            "{name:<22} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>8.4} {:>8.4} {:>10.6} {:>10.6}",
            mean[0], std[0], mean[1], std[1], mean[2], std[2], mean[3], std[3]
        );
    };
    row("paper, 1988–1998", PAPER_MEAN, PAPER_STD);
    for m in &acc.modes {
        let o = &m.orbit_error;
        let all: [&Moments; 4] = [&o.hmin_km, &o.hmax_km, &o.period_min, &o.incl_deg];
        let mean = all.map(|x| x.mean().unwrap_or(f64::NAN));
        let std = all.map(|x| x.std().unwrap_or(f64::NAN));
        row(&format!("{} ({} runs)", m.mode, o.hmax_km.n), mean, std);
    }
    let ratio = |m: usize| acc.modes[m].orbit_error.hmax_km.std().unwrap_or(f64::NAN);
    println!(
        "\nσ(H_max): radar {:.2} km (paper {:.2} km), tight {:.3} km: {:.0}× better with pseudoranges",
        ratio(0),
        PAPER_STD[1],
        ratio(1),
        ratio(0) / ratio(1)
    );
    Ok(())
}
