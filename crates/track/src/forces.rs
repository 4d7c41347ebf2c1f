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
    let alt_m = Geodetic::altitude_m(&s.r_ecef_m, &WGS84);
    Some(0.5 * air(alt_m).density_kgpm3 * s.v_ecef_mps.norm_squared())
}

/// Step of the numerical derivative and integral of the drag profile, s.
const AERO_STEP_S: f64 = 1.0;
/// Pa per kPa.
const PA_PER_KPA: f64 = 1e3;

/// The σ of the aerodynamic acceleration error, m/s²: `k_per_kpa` of |f|
/// per kPa of dynamic pressure. A drag-coefficient error δC_D gives
/// δa = δC_D·A·q/m, and 1/m ≈ |f|/T.
pub fn aero_sigma_mps2(nominal: &Nominal, t_s: f64, k_per_kpa: f64) -> Option<f64> {
    let q_kpa = dynamic_pressure_pa(nominal, t_s)? / PA_PER_KPA;
    Some(k_per_kpa * q_kpa * specific_force_ssk(nominal, t_s)?.norm())
}

/// The rate of change of that σ at `t_s`, m/s³ (central difference within
/// the table), and the direction the drag acts in (against the
/// Earth-relative velocity, SSK).
pub fn aero_rate(nominal: &Nominal, t_s: f64, k_per_kpa: f64) -> Option<(f64, Vector3<f64>)> {
    let (t0, t1) = nominal.span_s();
    let (a, b) = (
        (t_s - AERO_STEP_S / 2.0).max(t0),
        (t_s + AERO_STEP_S / 2.0).min(t1),
    );
    let rate = (aero_sigma_mps2(nominal, b, k_per_kpa)? - aero_sigma_mps2(nominal, a, k_per_kpa)?)
        / (b - a).max(1e-9);
    let s = nominal.state_at_s(t_s).ok()?;
    let back = -nominal
        .ssk()
        .vector_from_ecef(&s.v_ecef_mps)
        .try_normalize(1e-9)?;
    Some((rate, back))
}

/// ∫ |d/dt σ_aero| dt over the nominal's span, m/s².
pub fn aero_total_change(nominal: &Nominal, k_per_kpa: f64) -> f64 {
    let (t0, t1) = nominal.span_s();
    let steps = ((t1 - t0) / AERO_STEP_S).floor().max(0.0) as usize;
    let sigma = |i: usize| aero_sigma_mps2(nominal, t0 + i as f64 * AERO_STEP_S, k_per_kpa);
    (0..steps)
        .filter_map(|i| Some((sigma(i + 1)? - sigma(i)?).abs()))
        .sum()
}
