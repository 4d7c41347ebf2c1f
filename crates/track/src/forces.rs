//! What the nominal says about the forces on the vehicle: the specific
//! force (thrust and drag per mass) and the dynamic pressure, from which
//! the process model scales its noise.

use ascent_core::atmosphere::air;
use ascent_core::earth::WGS84;
use ascent_core::geodetic::Geodetic;
use ascent_core::gravity::acceleration_j2;
use ascent_core::nominal::Nominal;
use nalgebra::Vector3;

/// The nominal specific force (thrust and drag per mass) at `t_s`, SSK,
/// m/s²: f = a + 2ω×v + ω×(ω×r) − g, from the table's Earth-relative
/// acceleration and J2 gravity.
pub fn specific_force_ssk(nominal: &Nominal, t_s: f64) -> Option<Vector3<f64>> {
    let s = nominal.state_at_s(t_s).ok()?;
    let w = WGS84.omega_ecef_radps();
    let f = s.a_ecef_mps2 + 2.0 * w.cross(&s.v_ecef_mps) + w.cross(&w.cross(&s.r_ecef_m))
        - acceleration_j2(&s.r_ecef_m, &WGS84);
    Some(nominal.ssk().vector_from_ecef(&f))
}

/// The nominal's dynamic pressure ½ρv² at `t_s`, Pa: US 1976 air at its
/// height, its Earth-relative speed.
pub fn dynamic_pressure_pa(nominal: &Nominal, t_s: f64) -> Option<f64> {
    let s = nominal.state_at_s(t_s).ok()?;
    let alt_m = Geodetic::from_ecef(&s.r_ecef_m, &WGS84).alt_m;
    Some(0.5 * air(alt_m).density_kgpm3 * s.v_ecef_mps.norm_squared())
}
