//! The filter's options reachable from a scenario file (`[filter]`): the
//! radar model's light time and refraction, the lock-out guard. Each is
//! read from TOML and changes what the filter does on a simulated launch
//! the way its physics says (the simulator measures two-way light time
//! without refraction).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_radar::light_time::LightTimeModel;
use ascent_radar::refraction::Refraction;
use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_track::{track, Mode};

/// The radar-mode run of seed 4 under `scenario`'s filter.
fn radar_run(scenario: &Scenario) -> ascent_track::TrackOutput {
    let prepared = Prepared::new(scenario).unwrap();
    let launch = prepared.simulate(4).unwrap();
    let setup = prepared.setup(Some(&launch.truth), true);
    track(Mode::Radar, setup, &launch.measurements).unwrap()
}

#[test]
fn the_radar_model_and_the_guard_are_read_from_the_scenario() {
    let default = Scenario::default();
    assert_eq!(
        default.filter.radar_model.light_time,
        LightTimeModel::TwoWay
    );
    assert!(default.filter.lockout_guard);
    let text = default.to_toml().unwrap();
    let text = text
        .replace("light_time = \"two_way\"", "light_time = \"instantaneous\"")
        .replace("refraction = \"none\"", "refraction = \"bennett\"")
        .replace("lockout_guard = true", "lockout_guard = false")
        .replace("inflation = 100.0", "inflation = 25.0");
    let s = Scenario::from_toml(&text, "test").unwrap();
    assert_eq!(
        s.filter.radar_model.light_time,
        LightTimeModel::Instantaneous
    );
    assert_eq!(s.filter.radar_model.refraction, Refraction::Bennett);
    assert!(!s.filter.lockout_guard);
    assert_eq!(s.filter.guard.inflation, 25.0);
    let bad = text.replace("refraction = \"bennett\"", "refraction = \"saastamoinen\"");
    let err = Scenario::from_toml(&bad, "test").unwrap_err().to_string();
    assert!(err.contains("saastamoinen"), "{err}");
}

/// Told the wrong light time (the paper's instantaneous model: the
/// vehicle where it is at reception, not a few ms earlier, ṙ·τ ≈ 20 m at
/// 7 km/s and 1000 km), the range innovations move by that much; told of a
/// refraction the data do not have (Bennett: 3 mrad at 5° elevation, two
/// angle σ), the NIS rises.
#[test]
fn a_wrong_radar_model_shows_in_the_innovations() {
    let right = radar_run(&Scenario::default());
    let mut s = Scenario::default();
    s.filter.radar_model.light_time = LightTimeModel::Instantaneous;
    let instantaneous = radar_run(&s);
    let mut s = Scenario::default();
    s.filter.radar_model.refraction = Refraction::Bennett;
    let bennett = radar_run(&s);
    // The same measurement's range innovation in both runs.
    let shift = right
        .measurements
        .iter()
        .zip(&instantaneous.measurements)
        .filter_map(|(a, b)| Some((a.innovation.first()? - b.innovation.first()?).abs()))
        .fold(0.0, f64::max);
    let nis = |o: &ascent_track::TrackOutput| o.consistency.nis_mean.unwrap();
    println!(
        "largest range innovation shift {shift:.1} m; radar NIS two-way {:.2}, Bennett {:.2}",
        nis(&right),
        nis(&bennett)
    );
    assert!((5.0..100.0).contains(&shift), "{shift} m");
    assert!(nis(&bennett) > 1.1 * nis(&right));
}

/// `[filter] impact_ballistic_kgpm2`: the impact points with the drag of
/// a body that light. In the air (before 120 s) drag brings the IIP back
/// towards the pad; above it (after 300 s) it changes little.
#[test]
fn impact_points_with_drag_are_read_from_the_scenario() {
    let text = Scenario::default().to_toml().unwrap();
    assert!(
        text.contains("impact_ballistic_kgpm2 = 0.0"),
        "not in the default scenario"
    );
    let s = Scenario::from_toml(
        &text.replace(
            "impact_ballistic_kgpm2 = 0.0",
            "impact_ballistic_kgpm2 = 650.0",
        ),
        "test",
    )
    .unwrap();
    let (vacuum, drag) = (radar_run(&Scenario::default()), radar_run(&s));
    let site = ascent_sim::ascent_core::geodetic::Geodetic::from_degrees(45.92, 63.34, 0.0);
    let earth = ascent_sim::ascent_core::earth::WGS84;
    let range_km = |row: &ascent_track::impact::ImpactRow| {
        let p = ascent_sim::ascent_core::geodetic::Geodetic::from_degrees(
            row.lat_deg.unwrap(),
            row.lon_deg.unwrap(),
            0.0,
        );
        (p.to_ecef(&earth) - site.to_ecef(&earth)).norm() / 1e3
    };
    let at =
        |o: &ascent_track::TrackOutput, t: f64| *o.impacts.iter().find(|r| r.t_s == t).unwrap();
    let (v, d) = (range_km(&at(&vacuum, 60.0)), range_km(&at(&drag, 60.0)));
    assert!(
        d < 0.8 * v,
        "at 60 s: {d:.1} km with drag, {v:.1} km in vacuum"
    );
    let (v, d) = (range_km(&at(&vacuum, 300.0)), range_km(&at(&drag, 300.0)));
    assert!(
        d < v && d > 0.9 * v,
        "at 300 s: {d:.1} km with drag, {v:.1} km in vacuum"
    );
    eprintln!("IIP range from the pad at 300 s: {d:.1} km with drag, {v:.1} km in vacuum");
}

/// The motion models (`[filter] motion_model`) from the scenario: the
/// paper's (a) drops the acceleration states from every mode's layout;
/// each model tracks a launch in every mode (the 6- to 15-state filters;
/// 13 and 16 are tight with Galileo)
/// to within its σ.
#[test]
fn every_motion_model_tracks_in_every_mode() {
    use ascent_track::tuning::state_layout;
    use ascent_track::MotionModel;
    let text = Scenario::default().to_toml().unwrap();
    assert!(text.contains("motion_model = \"thrust_following\""));
    for (name, model, dims) in [
        (
            "thrust_following",
            MotionModel::ThrustFollowing,
            [9, 12, 15],
        ),
        (
            "random_walk_acceleration",
            MotionModel::RandomWalkAcceleration,
            [9, 12, 15],
        ),
        (
            "white_acceleration",
            MotionModel::WhiteAcceleration,
            [6, 9, 12],
        ),
    ] {
        let toml = text.replace(
            "motion_model = \"thrust_following\"",
            &format!("motion_model = \"{name}\""),
        );
        let s = Scenario::from_toml(&toml, "test").unwrap();
        assert_eq!(s.filter.motion_model, model);
        let systems = [ascent_gnss::System::Gps, ascent_gnss::System::Glonass];
        for (mode, dim) in Mode::ALL.iter().zip(dims) {
            assert_eq!(
                state_layout(*mode, &s.filter, &systems).dim(),
                dim,
                "{name} {mode}"
            );
        }
        let prepared = Prepared::new(&s).unwrap();
        let launch = prepared.simulate(2).unwrap();
        for mode in Mode::ALL {
            // The stream's and the bank's trackers take every size too.
            let setup = prepared.setup(None, false);
            assert!(ascent_track::any::AnyTracker::new(mode, setup).is_ok());
            let out = prepared.track(&launch, mode, false).unwrap();
            let nees = out.consistency.nees_mean.unwrap();
            assert!(
                nees.is_finite() && nees < 12.0,
                "{name} {mode}: NEES {nees}"
            );
            let (e, s3) = (
                out.cutoff.position_error_m.unwrap(),
                3.0 * out.cutoff.position_sigma_m,
            );
            assert!(e < s3, "{name} {mode}: cutoff error {e:.1} m, 3σ {s3:.1} m");
        }
    }
    let bad = text.replace(
        "motion_model = \"thrust_following\"",
        "motion_model = \"singer\"",
    );
    let err = Scenario::from_toml(&bad, "test").unwrap_err().to_string();
    assert!(err.contains("singer"), "{err}");
}

/// `[filter.quiet]`: the bank's quiet chain. A default launch flies
/// within the dispersions the process model was built from, so a quiet
/// chain at even odds takes the weight and radar's covariance comes
/// closer to its errors than without one (mean NEES 3.65 → 4.13 on this
/// seed, where χ²(6) would be 6; at the default prior 3.83 → 4.02 over 200
/// launches, docs/fusion.md, "Session 27"); a prior of 1, a negative sojourn or
/// a negative member scale is refused before any launch.
#[test]
fn the_quiet_chain_is_read_from_the_scenario_and_checked() {
    let text = Scenario::default().to_toml().unwrap();
    let default = "[filter.quiet]\nnominal_sojourn_s = 3000.0\nprior = 0.1";
    assert!(text.contains(default), "not in the default scenario");
    let with = |sojourn: &str, prior: &str| {
        let block = format!("[filter.quiet]\nnominal_sojourn_s = {sojourn}\nprior = {prior}");
        Scenario::from_toml(&text.replace(default, &block), "test").unwrap()
    };
    let (off, even) = (with("0.0", "0.1"), with("3000.0", "0.5"));
    assert_eq!(even.filter.quiet.prior, 0.5);
    let nees = |s: &Scenario| radar_run(s).consistency.nees_mean.unwrap();
    let (bank, chains) = (nees(&off), nees(&even));
    eprintln!("radar NEES on seed 4: {bank:.2} with the bank's chain, {chains:.2} with a quiet one at even odds beside it");
    assert!(chains > 1.05 * bank && chains < 6.5, "{bank} {chains}");
    let err = Prepared::new(&with("3000.0", "1.0"))
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("quiet chain's prior"), "{err}");
    // Only 0 turns a part of the bank off; a negative value is refused.
    let err = Prepared::new(&with("-3000.0", "0.1"))
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("quiet chain's sojourn"), "{err}");
    let mut negative = Scenario::default();
    negative.filter.manoeuvre.noise_scale = -10.0;
    let err = Prepared::new(&negative).err().unwrap().to_string();
    assert!(err.contains("model noise scale = -10"), "{err}");
}
