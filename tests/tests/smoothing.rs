//! Post-flight smoothing (`Setup::with_smoothing`, `ascent process
//! --smooth`) on simulated launches of the default scenario, scored
//! against their truth: the smoothed reports are nearer the truth than
//! the filtered ones, claim no larger σ and stay consistent (NEES).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_track::smoothing::ReportScores;
use ascent_track::{track, Mode};

/// Launches scored; their reports are pooled.
const SEEDS: [u64; 2] = [11, 12];

#[test]
fn smoothed_reports_beat_the_filtered_ones_and_stay_consistent() {
    let prepared = Prepared::new(&Scenario::default()).unwrap();
    for mode in [Mode::Radar, Mode::Loose] {
        let (mut filtered, mut smoothed) = (Vec::new(), Vec::new());
        for seed in SEEDS {
            let launch = prepared.simulate(seed).unwrap();
            let setup = prepared.setup(Some(&launch.truth), false).with_smoothing();
            let out = track(mode, setup, &launch.measurements).unwrap();
            let s = out.smoothed.expect("smoothed");
            assert_eq!(s.deviations.len(), out.deviations.len(), "{mode}");
            for (f, r) in out.deviations.iter().zip(&s.deviations) {
                assert_eq!(f.t_s, r.t_s);
                let (fs, rs) = (sigmas(f), sigmas(r));
                for k in 0..6 {
                    assert!(
                        rs[k] <= fs[k] * (1.0 + 1e-9),
                        "{mode} t {}: {rs:?} > {fs:?}",
                        f.t_s
                    );
                }
            }
            filtered.extend(out.deviations);
            smoothed.extend(s.deviations);
        }
        let (f, s) = (ReportScores::of(&filtered), ReportScores::of(&smoothed));
        let (fe, se) = (
            f.position_error_rms_m.unwrap(),
            s.position_error_rms_m.unwrap(),
        );
        let (fv, sv) = (
            f.velocity_error_rms_mps.unwrap(),
            s.velocity_error_rms_mps.unwrap(),
        );
        let nees = s.nees_mean.unwrap();
        println!(
            "{mode}: position error RMS filtered {fe:.1} m, smoothed {se:.1} m; \
velocity {fv:.3} / {sv:.3} m/s; σ RMS {:.1} / {:.1} m; NEES {:.2} / {nees:.2}",
            f.position_sigma_rms_m,
            s.position_sigma_rms_m,
            f.nees_mean.unwrap(),
        );
        assert!(se < 0.8 * fe, "{mode}: position {se} vs {fe}");
        assert!(sv < 0.8 * fv, "{mode}: velocity {sv} vs {fv}");
        assert!(s.position_sigma_rms_m < f.position_sigma_rms_m);
        // 6 when consistent; smoothed errors are correlated from report to
        // report, so the mean over two flights scatters more than χ²'s.
        assert!((2.0..14.0).contains(&nees), "{mode}: smoothed NEES {nees}");
    }
}

/// The six NSSK σ of a report, position then velocity.
fn sigmas(r: &ascent_track::records::DeviationRow) -> [f64; 6] {
    [r.sx_m, r.sy_m, r.sz_m, r.svx_mps, r.svy_mps, r.svz_mps]
}
