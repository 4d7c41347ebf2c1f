//! Model (c)'s gravity term against the gravity model itself: G δr must be
//! the difference g(r + δr) − g(r) of point mass and J2 for deviations of
//! kilometres, or a coast of minutes drifts by decimetres (Orekit's arc in
//! testdata/peer-ballistic is 0.5–5.6 km off its nominal).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_core::earth::WGS84;
use ascent_core::gravity::acceleration_j2;
use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_track::tuning::Tuning;
use ascent_track::TrackConfig;
use nalgebra::Vector3;

/// Largest gravity difference left unexplained for |δr| = 5 km, m/s²: the
/// third-order remainder, μ δr³ / r⁵ ≈ 1e-9; the point mass at the nominal
/// leaves 1e-5 (second order and J2), which this bound catches.
const LEFT_MPS2: f64 = 1e-8;

#[test]
fn the_gravity_gradient_reproduces_the_gravity_difference_over_kilometres() {
    let p = Prepared::new(&Scenario::default()).unwrap();
    let nominal = &p.nominal;
    let tuning = Tuning::new(&TrackConfig::default(), nominal);
    let c = nominal.ssk().local_from_ecef();
    for t_s in [50.0, 300.0, 550.0] {
        let r_ecef_m = nominal.state_at_s(t_s).unwrap().r_ecef_m;
        for dr_ssk_m in [
            Vector3::new(5e3, 0.0, 0.0),
            Vector3::new(0.0, -5e3, 0.0),
            Vector3::new(2e3, 3e3, -3.5e3),
        ] {
            let d = tuning.dynamics(nominal, t_s, &dr_ssk_m).unwrap();
            let dr_ecef_m = c.transpose() * dr_ssk_m;
            let difference = c
                * (acceleration_j2(&(r_ecef_m + dr_ecef_m), &WGS84)
                    - acceleration_j2(&r_ecef_m, &WGS84));
            let left = (d.gravity_gradient_ssk * dr_ssk_m - difference).norm();
            assert!(
                left < LEFT_MPS2,
                "t {t_s} s, δr {dr_ssk_m}: {left:.2e} m/s² left"
            );
        }
    }
}
