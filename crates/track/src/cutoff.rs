//! The real engine cutoff, from the estimate. Guidance cuts the last stage
//! off when the vehicle reaches the target energy, not at the nominal's
//! time: a third stage that burns 15 % harder cuts off half a minute
//! early, one that burns weaker as much later (the flight-to-flight
//! family: ±34 s). Within the event window (`event_window_s`) the window's
//! timing model covers that; beyond it the deviation acceleration is the
//! full specific force of one engine, which no noise level of the process
//! model allows. So the filter watches the estimated semi-major axis:
//!
//! - reached before the window opens: the real engine is off while the
//!   nominal's still burns, x_a = −f_nom (exact, but for the detection's
//!   timing, σ_a / ȧ, a velocity kick along the real thrust);
//! - not going to be reached before the window closes (predicted inside
//!   the window from the energy the estimate lacks against the nominal's,
//!   at the nominal's final rate ȧ): at the nominal's cutoff the nominal
//!   loses its f and the real vehicle does not, x_a += f_before, and the
//!   real engine speeds up as its mass falls; when the estimate reaches
//!   the target the real engine stops: x_a = 0.
//!
//! In both cases the nominal's own cutoff is exact (x_a += f_before at its
//! time), with no window. A flight whose cutoff falls inside the window is
//! left to the window.

use crate::report::ecef_estimate;
use ascent_core::earth::WGS84;
use ascent_core::nominal::Nominal;
use nalgebra::{Matrix6, Vector3, Vector6};

/// Below this |f| the nominal coasts, m/s².
pub(crate) const COAST_MPS2: f64 = 1.0;
/// Base of the difference that gives the nominal's |ḟ| before cutoff, s.
const GROWTH_BASE_S: f64 = 2.0;
/// The mass a burning-on stage can fall to, as a fraction of its mass at
/// the nominal's cutoff (a bound, never reached in a real flight).
const MIN_MASS_FRACTION: f64 = 0.3;
/// Bounds (k and 1/k) of the real vehicle's energy rate against the
/// nominal's that a cutoff prediction believes (a diverged estimate must
/// not predict a cutoff hours away).
const MIN_RATE_RATIO: f64 = 0.25;
/// Shortest timing σ of a detected cutoff, s: one measurement interval.
const MIN_DETECTION_SIGMA_S: f64 = 0.5;

/// Where the real cutoff stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CutoffState {
    /// Not decided: the real engine burns, as the nominal's does.
    Burning,
    /// The real engine cut off before the window; the nominal's burns on.
    CutEarly,
    /// The real engine will burn past the window: waiting for the
    /// nominal's cutoff.
    LatePending,
    /// The nominal has cut off, the real engine burns on.
    BurningLate,
    /// Both engines are off.
    Done,
}

/// The nominal's cutoff and the watch on the real one.
#[derive(Debug, Clone, Copy)]
pub struct CutoffWatch {
    /// The nominal's cutoff, s.
    pub t_s: f64,
    /// The nominal specific force just before it, SSK, m/s².
    pub f_before_ssk: Vector3<f64>,
    /// The nominal's semi-major axis at cutoff, m: the target.
    pub target_a_m: f64,
    /// The nominal's ȧ just before cutoff, m/s.
    pub rate_mps: f64,
    /// The last stage's exhaust speed, m/s, from the growth of the
    /// nominal's |f| before cutoff (|ḟ| = |f|²/c at constant thrust): how
    /// a real engine burning on past the nominal's cutoff speeds up.
    pub exhaust_mps: f64,
    /// The real specific force at the nominal's cutoff, SSK, m/s²: the
    /// estimate's (f_before + x_a) once the real engine burns on past it.
    pub f_burning_ssk: Vector3<f64>,
    /// Where the real cutoff stands.
    pub state: CutoffState,
    /// The last look at the estimate: (t, semi-major axis), s and m.
    pub last_look: Option<(f64, f64)>,
}

/// The estimated real cutoff's semi-major axis, its σ and its rate.
#[derive(Debug, Clone, Copy)]
pub struct EnergyEstimate {
    /// Semi-major axis of the estimate, m.
    pub a_m: f64,
    /// Its σ from the covariance, m.
    pub sigma_m: f64,
    /// ȧ under the real thrust (f_nom + x_a), m/s.
    pub rate_mps: f64,
    /// The estimated real specific force, ECEF, m/s².
    pub f_real_ecef_mps2: Vector3<f64>,
}

impl CutoffWatch {
    /// The watch for `nominal`'s last discontinuity, if the nominal coasts
    /// after it (a cutoff, not a staging).
    pub fn new(nominal: &Nominal, t_s: f64, f_before_ssk: Vector3<f64>) -> Option<Self> {
        let after = crate::forces::specific_force_ssk(nominal, t_s + 1.0)?;
        if after.norm() > COAST_MPS2 || f_before_ssk.norm() <= COAST_MPS2 {
            return None;
        }
        let s = nominal.state_at_s(t_s).ok()?;
        let a = semi_major_axis_m(&s.r_ecef_m, &s.v_ecef_mps)?;
        let f = nominal.ssk().vector_to_ecef(&f_before_ssk);
        let rate_mps = rate_mps(&s.r_ecef_m, &s.v_ecef_mps, a, &f);
        let earlier = crate::forces::specific_force_ssk(nominal, t_s - GROWTH_BASE_S)?.norm();
        let growth_mps3 = (f_before_ssk.norm() - earlier) / GROWTH_BASE_S;
        let exhaust_mps = if growth_mps3 > 0.0 {
            f_before_ssk.norm_squared() / growth_mps3
        } else {
            f64::INFINITY
        };
        (rate_mps > 0.0).then_some(Self {
            t_s,
            f_before_ssk,
            f_burning_ssk: f_before_ssk,
            target_a_m: a,
            rate_mps,
            exhaust_mps,
            state: CutoffState::Burning,
            last_look: None,
        })
    }

    /// How much later than the nominal's the real cutoff comes, s, from
    /// the estimate `e` at `t_s`. The real vehicle gains energy k times
    /// as fast as the nominal (k = ȧ_est/ȧ_nom now: its thrust against the
    /// nominal's), so by the nominal's cutoff it has gained k·(a_c − a_nom(t))
    /// and what it still lacks comes at k·ȧ_c. With k = 1 this is the
    /// energy the estimate lacks against the nominal's, gained at the
    /// nominal's final rate.
    pub fn predicted_delay_s(
        &self,
        nominal: &Nominal,
        t_s: f64,
        e: &EnergyEstimate,
    ) -> Option<f64> {
        let s = nominal.state_at_s(t_s).ok()?;
        let a_nom = semi_major_axis_m(&s.r_ecef_m, &s.v_ecef_mps)?;
        let f_nom = crate::forces::specific_force_ssk(nominal, t_s)?;
        let rate_nom = rate_mps(
            &s.r_ecef_m,
            &s.v_ecef_mps,
            a_nom,
            &nominal.ssk().vector_to_ecef(&f_nom),
        );
        let k = (e.rate_mps / rate_nom).clamp(MIN_RATE_RATIO, 1.0 / MIN_RATE_RATIO);
        let lacking_m = (self.target_a_m - e.a_m) - k * (self.target_a_m - a_nom);
        Some(lacking_m / (k * self.rate_mps))
    }

    /// The real specific force at `t_s` of an engine that burns on past
    /// the nominal's cutoff: f_c / (1 − |f_c|·(t − t_c)/c), the rocket
    /// equation at constant thrust from its force f_c at the nominal's
    /// cutoff (a weaker engine than the nominal's also speeds up slower).
    pub fn burning_on_ssk(&self, t_s: f64) -> Vector3<f64> {
        let f_c = self.f_burning_ssk;
        let k = 1.0 - f_c.norm() * (t_s - self.t_s).max(0.0) / self.exhaust_mps;
        f_c / k.max(MIN_MASS_FRACTION)
    }

    /// Whether the nominal's cutoff is taken exactly at its time (the real
    /// one is off its window), not through the window.
    pub fn exact(&self) -> bool {
        !matches!(self.state, CutoffState::Burning)
    }
}

/// a = 1 / (2/r − v²/μ) of an ECEF state (inertial velocity), m; `None`
/// for an escape or degenerate state.
pub fn semi_major_axis_m(r: &Vector3<f64>, v_ecef: &Vector3<f64>) -> Option<f64> {
    let v = v_ecef + WGS84.omega_ecef_radps().cross(r);
    let inv = 2.0 / r.norm() - v.norm_squared() / WGS84.gm_m3ps2;
    (inv > 0.0).then(|| 1.0 / inv)
}

/// ȧ = 2a²(v·f)/μ under the specific force `f_ecef` (inertial velocity), m/s.
fn rate_mps(r: &Vector3<f64>, v_ecef: &Vector3<f64>, a: f64, f_ecef: &Vector3<f64>) -> f64 {
    let v_i = v_ecef + WGS84.omega_ecef_radps().cross(r);
    2.0 * a * a * v_i.dot(f_ecef) / WGS84.gm_m3ps2
}

/// ∂a/∂(r, v_ecef): ∂a/∂v = 2a²v/μ, ∂a/∂r = 2a² r/r³ + (∂a/∂v)·[ω×].
fn gradient(r: &Vector3<f64>, v_ecef: &Vector3<f64>, a: f64) -> Vector6<f64> {
    let w = WGS84.omega_ecef_radps();
    let v = v_ecef + w.cross(r);
    let da_dv = v * (2.0 * a * a / WGS84.gm_m3ps2);
    // v_i = v + ω×r: the chain rule adds [ω×]ᵀ ∂a/∂v = −ω × ∂a/∂v.
    let da_dr = r * (2.0 * a * a / r.norm().powi(3)) - w.cross(&da_dv);
    Vector6::new(da_dr.x, da_dr.y, da_dr.z, da_dv.x, da_dv.y, da_dv.z)
}

/// The estimate's semi-major axis, σ and rate at `t_s` (the filter's
/// epoch), with the deviation acceleration `x_a_ssk`.
pub fn energy<const N: usize>(
    filter: &ascent_fusion::Filter<N>,
    nominal: &Nominal,
    t_s: f64,
    x_a_ssk: &Vector3<f64>,
) -> Option<EnergyEstimate> {
    let (r, v, p): (Vector3<f64>, Vector3<f64>, Matrix6<f64>) =
        ecef_estimate(filter, nominal, t_s).ok()?;
    let a = semi_major_axis_m(&r, &v)?;
    let g = gradient(&r, &v, a);
    let f_nom = crate::forces::specific_force_ssk(nominal, t_s)?;
    let f_real = nominal.ssk().vector_to_ecef(&(f_nom + x_a_ssk));
    Some(EnergyEstimate {
        a_m: a,
        sigma_m: (g.transpose() * p * g)[(0, 0)].max(0.0).sqrt(),
        rate_mps: rate_mps(&r, &v, a, &f_real),
        f_real_ecef_mps2: f_real,
    })
}

/// How long before `t_s` the estimate crossed `target_m`, s: linear
/// between the last look (`before`: t, a) and `a_now`; 0 without one.
pub fn time_since_crossing_s(
    before: Option<(f64, f64)>,
    t_s: f64,
    a_now: f64,
    target_m: f64,
) -> f64 {
    match before {
        Some((t0, a0)) if a_now > a0 && t_s > t0 && a0 < target_m => {
            ((a_now - target_m) / (a_now - a0) * (t_s - t0)).clamp(0.0, t_s - t0)
        }
        _ => 0.0,
    }
}

/// The timing σ of a cutoff detected from `e`, s.
pub fn detection_sigma_s(e: &EnergyEstimate) -> f64 {
    if e.rate_mps > 0.0 {
        (e.sigma_m / e.rate_mps).max(MIN_DETECTION_SIGMA_S)
    } else {
        MIN_DETECTION_SIGMA_S
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The gradient of a against central differences of a itself, in
    /// every component (a circular LEO-like state with an ECEF velocity).
    #[test]
    fn the_semi_major_axis_gradient_matches_finite_differences() {
        let r = Vector3::new(4.1e6, 3.3e6, 4.0e6);
        let v = Vector3::new(-5.2e3, 1.9e3, 3.9e3);
        let a = semi_major_axis_m(&r, &v).unwrap();
        let g = gradient(&r, &v, a);
        for k in 0..6 {
            let h = if k < 3 { 1.0 } else { 1e-3 };
            let (mut rp, mut vp, mut rm, mut vm) = (r, v, r, v);
            if k < 3 {
                rp[k] += h;
                rm[k] -= h;
            } else {
                vp[k - 3] += h;
                vm[k - 3] -= h;
            }
            let fd = (semi_major_axis_m(&rp, &vp).unwrap() - semi_major_axis_m(&rm, &vm).unwrap())
                / (2.0 * h);
            assert!(
                (fd - g[k]).abs() < 1e-6 * g[k].abs().max(1.0),
                "{k}: {fd} vs {}",
                g[k]
            );
        }
    }
}
