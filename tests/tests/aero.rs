//! The process model's drag term against the simulator's physics: the σ
//! it gives a 10 % drag-coefficient error at max-q is what flying the
//! default vehicle with C_D × 1.1 changes the acceleration by, and the
//! profile's total change over the flight is its rise and fall.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_track::forces::{aero_sigma_mps2, aero_total_change, dynamic_pressure_pa};
use ascent_track::TrackConfig;

#[test]
fn the_drag_sigma_is_what_a_ten_percent_drag_error_does() {
    let p = Prepared::new(&Scenario::default()).unwrap();
    let nominal = &p.nominal;
    let k = TrackConfig::default().aero_sigma_rel_per_kpa;
    let mut draggy = p.ascent;
    draggy.vehicle.drag_cd *= 1.1;
    let flown = draggy
        .fly()
        .unwrap()
        .to_nominal(p.ascent.launch_site())
        .unwrap();
    // Max-q of the nominal, on a 1 s grid.
    let (t_max_q, _) = (1..200)
        .map(|t| (t as f64, dynamic_pressure_pa(nominal, t as f64).unwrap()))
        .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    let at = |t: f64| {
        let (a, b) = (nominal.state_at_s(t).unwrap(), flown.state_at_s(t).unwrap());
        (b.a_ecef_mps2 - a.a_ecef_mps2)
            .dot(&a.v_ecef_mps.normalize())
            .abs()
    };
    for t in [t_max_q - 30.0, t_max_q, t_max_q + 30.0] {
        let (model, sim) = (aero_sigma_mps2(nominal, t, k).unwrap(), at(t));
        eprintln!("t {t} s: σ_aero {model:.3} m/s², C_D + 10 % changes a by {sim:.3}");
        assert!((model / sim - 1.0).abs() < 0.2, "{model} vs {sim}");
    }
    let peak = (0..550)
        .filter_map(|t| aero_sigma_mps2(nominal, t as f64, k))
        .fold(0.0, f64::max);
    let total = aero_total_change(nominal, k);
    eprintln!("peak σ_aero {peak:.3} m/s², total change {total:.3} m/s²");
    assert!(
        (total / (2.0 * peak) - 1.0).abs() < 0.1,
        "{total} vs 2 × {peak}"
    );
}
