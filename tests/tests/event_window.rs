//! The process model around a staging or cutoff: until the real event has
//! come, the deviation acceleration along the nominal's jump J is 0 or ±J,
//! a velocity kick J·δt. Over the event's window, with nothing measured,
//! the velocity variance along J must grow by |J|²·σ_t² (pro rata of the
//! window covered), and across J by nothing.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_fusion::{Filter, StateLayout};
use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_track::tuning::Tuning;
use ascent_track::TrackConfig;
use hifitime::Duration;
use nalgebra::Matrix3;

#[test]
fn an_event_window_opens_the_velocity_along_the_jump_by_the_timing_sigma() {
    let p = Prepared::new(&Scenario::default()).unwrap();
    let nominal = &p.nominal;
    let cutoff_s = *nominal.discontinuities_s().last().unwrap();
    // Only the timing kick: no other acceleration noise (the air's at
    // 200 km included), no gravity terms.
    let config = TrackConfig {
        event_acceleration_sigma_mps2: 0.0,
        acceleration_sigma_mps2: 1e-9,
        acceleration_sigma_rel: [1e-9; 3],
        aero_sigma_rel_per_kpa: 0.0,
        gravity_gradient: false,
        ..TrackConfig::default()
    };
    let mut tuning = Tuning::new(&config, nominal);
    let mut filter: Filter<9> = tuning.initial_filter(StateLayout::PVA, nominal).unwrap();
    let p_vv =
        |f: &Filter<9>| -> Matrix3<f64> { f.covariance().fixed_view::<3, 3>(3, 3).into_owned() };
    let mut step_to = |f: &mut Filter<9>, t_s: f64| {
        tuning.apply(f, nominal, t_s);
        f.predict_to(nominal.liftoff() + Duration::from_seconds(t_s))
            .unwrap();
    };
    let w = config.event_window_s;
    step_to(&mut filter, cutoff_s - w - 1.0);
    let before = p_vv(&filter);
    // A step takes the model of the instant it ends at: steps ending in
    // the window carry the kick for their whole length.
    let (mut t_s, mut covered_s) = (cutoff_s - w - 1.0, 0.0);
    while t_s < cutoff_s + w - 1.0 {
        let end = (t_s + 0.7).min(cutoff_s + w - 0.5);
        step_to(&mut filter, end);
        if (end - cutoff_s).abs() <= w {
            covered_s += end - t_s;
        }
        t_s = end;
    }
    let grown = p_vv(&filter) - before;
    let jump =
        nominal.state_ssk(cutoff_s).unwrap().2 - nominal.state_ssk(cutoff_s - 1e-6).unwrap().2;
    let u = jump.normalize();
    let along = (u.transpose() * grown * u)[0];
    let expected = jump.norm_squared() * config.event_time_sigma_s.powi(2) * covered_s / (2.0 * w);
    eprintln!(
        "|J| {:.2} m/s², σ_t {} s: velocity variance along J grew {along:.1} m²/s², expected {expected:.1}",
        jump.norm(),
        config.event_time_sigma_s
    );
    assert!(
        (along / expected - 1.0).abs() < 1e-6,
        "{along} vs {expected}"
    );
    let across = grown - u * u.transpose() * along;
    assert!(across.norm() < 1e-6 * expected, "{}", across.norm());
}

/// `staging_time_sigma_s` widens the windows of the stagings the cutoff
/// watch does not time, in proportion, and leaves the final cutoff's.
#[test]
fn a_staging_sigma_widens_the_stagings_windows_not_the_cutoffs() {
    let p = Prepared::new(&Scenario::default()).unwrap();
    let nominal = &p.nominal;
    let events = nominal.discontinuities_s();
    let (first_s, cutoff_s) = (events[0], *events.last().unwrap());
    let default = TrackConfig::default();
    let wide = TrackConfig {
        staging_time_sigma_s: 2.0 * default.event_time_sigma_s,
        ..default
    };
    let w = default.event_window_s;
    let (narrow, widened) = (Tuning::new(&default, nominal), Tuning::new(&wide, nominal));
    let lead = 1.5 * w; // inside twice the window, outside the window
    assert!(!narrow.in_window(first_s - lead) && widened.in_window(first_s - lead));
    assert!(!widened.in_window(first_s - 2.0 * w - 1.0));
    assert!(!narrow.in_window(cutoff_s - lead) && !widened.in_window(cutoff_s - lead));
    assert!(narrow.in_window(cutoff_s - 0.5 * w) && widened.in_window(cutoff_s - 0.5 * w));
}

/// The window's jerk density (`event_acceleration_sigma_mps2`) is the next
/// stage's deviation beginning at the real event: it opens where the
/// engines change, and not across a mass step (the fairing), where the
/// engines' deviation carries over.
#[test]
fn a_mass_step_opens_no_new_acceleration_a_staging_does() {
    let mut scenario = Scenario::default();
    // Far from the stagings' windows, and above the atmosphere (one τ
    // throughout the window).
    scenario.vehicle.fairing_jettison_s = 200.0;
    let p = Prepared::new(&scenario).unwrap();
    let nominal = &p.nominal;
    let event_s = |name: &str| p.events.iter().find(|e| e.name.contains(name)).unwrap().t_s;
    let (staging_s, fairing_s) = (event_s("strap-on"), event_s("fairing"));
    let with = TrackConfig::default();
    let without = TrackConfig {
        event_acceleration_sigma_mps2: 0.0,
        ..with
    };
    // The acceleration shape each schedule sets for a step ending at t_s,
    // driven from lift-off on its own filter.
    let shapes_at = |t_s: f64| {
        [with, without].map(|config| {
            let mut tuning = Tuning::new(&config, nominal);
            let mut filter: Filter<9> = tuning.initial_filter(StateLayout::PVA, nominal).unwrap();
            let mut now_s = 0.0;
            while now_s < t_s {
                now_s = (now_s + 1.0).min(t_s);
                tuning.apply(&mut filter, nominal, now_s);
                filter
                    .predict_to(nominal.liftoff() + Duration::from_seconds(now_s))
                    .unwrap();
            }
            Matrix3::from_fn(|i, j| filter.model().acceleration_shape_ssk[i][j])
        })
    };
    let [open, shut] = shapes_at(fairing_s + 0.5 * with.event_window_s);
    assert!(
        (open - shut).norm() <= 1e-12 * shut.norm(),
        "across the fairing: {open} vs {shut}"
    );
    let [open, shut] = shapes_at(staging_s + 0.5 * with.event_window_s);
    let added = open - shut;
    let least = added.symmetric_eigenvalues().min();
    eprintln!("at the strap-ons' separation the window adds {least:.3e}·I and more");
    assert!(least > 0.0, "{added}");
}
