//! Light time of a two-way radar measurement (CONTRACT, "Radar measurements").
//!
//! The range is two-way, (up + down path) / 2, time-tagged at reception t_R;
//! the vehicle reflects at t_B = t_R − τ_down; the signal left the station at
//! t_T = t_B − τ_up. Both legs are solved in the inertial frame whose axes
//! are ECEF's at t_R ("ECEF at reception"): there the station at reception
//! is its ECEF position s, the vehicle at reflection is Rz(−ω τ_down) P(t_B)
//! and the station at transmission is Rz(−ω (τ_down + τ_up)) s, with P the
//! vehicle's ECEF position and ω the Earth's rotation rate (the Sagnac
//! rotation of the Earth-fixed positions during the light time).

use ascent_core::earth::SPEED_OF_LIGHT_MPS;
use nalgebra::{Matrix3, Vector3};

/// Largest number of Newton steps per leg; two or three reach the rounding
/// floor for any Earth-orbit geometry (the contraction factor is v/c ≈ 3e-5).
pub const MAX_ITERATIONS: usize = 8;

/// Which propagation model a radar prediction uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LightTimeModel {
    /// The contract's convention: two-way light time, Earth rotation included.
    #[default]
    TwoWay,
    /// The paper's model (eq. 7): the vehicle at the time tag, no light time.
    Instantaneous,
}

/// The vehicle's Earth-fixed state at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleState {
    /// Position, ECEF, m.
    pub r_ecef_m: Vector3<f64>,
    /// Velocity relative to the Earth, ECEF, m/s.
    pub v_ecef_mps: Vector3<f64>,
}

/// A solved two-way light time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoWay {
    /// Downlink light time τ_down = t_R − t_B, s.
    pub down_s: f64,
    /// Uplink light time τ_up = t_B − t_T, s.
    pub up_s: f64,
    /// The vehicle at reflection, in ECEF at t_B.
    pub vehicle: VehicleState,
    /// Station-at-reception → vehicle-at-reflection, in ECEF axes at t_R, m.
    pub los_m: Vector3<f64>,
}

impl TwoWay {
    /// The two-way range c (τ_up + τ_down) / 2, m.
    pub fn range_m(&self) -> f64 {
        0.5 * SPEED_OF_LIGHT_MPS * (self.up_s + self.down_s)
    }
}

impl TwoWay {
    /// The two-way range-rate, the rate of [`TwoWay::range_m`] over the
    /// reception time, for a station at `station_ecef_m`, m/s
    /// ([`two_way_rate`] of the vehicle's range-rate at reflection).
    pub fn range_rate_mps(&self, station_ecef_m: &Vector3<f64>) -> Option<f64> {
        let los = self.vehicle.r_ecef_m - station_ecef_m;
        let (rate_mps, _, _) = crate::geometry::range_rate(&los, &self.vehicle.v_ecef_mps)?;
        Some(two_way_rate(rate_mps))
    }
}

/// The two-way range-rate of a vehicle whose range-rate at reflection is
/// `rate_mps`: ρ̇ / (1 + ρ̇/c), to first order in 1/c (the light-time
/// equations differentiated over the reception time; `crate::model`).
pub fn two_way_rate(rate_mps: f64) -> f64 {
    rate_mps / (1.0 + rate_mps / SPEED_OF_LIGHT_MPS)
}

/// Rotation about the Earth's axis by `angle_rad` (active).
pub fn rot_z(angle_rad: f64) -> Matrix3<f64> {
    let (s, c) = angle_rad.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// ω ẑ × v.
pub(crate) fn omega_cross(omega_radps: f64, v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(-omega_radps * v.y, omega_radps * v.x, 0.0)
}

/// Solves both legs for a station at `station_ecef_m`, given the vehicle's
/// state `vehicle(τ)` at τ seconds before reception. Returns `None` if the
/// vehicle state is unavailable or the iteration does not settle.
pub fn solve_two_way<F>(
    station_ecef_m: &Vector3<f64>,
    omega_radps: f64,
    vehicle: F,
) -> Option<TwoWay>
where
    F: Fn(f64) -> Option<VehicleState>,
{
    let c = SPEED_OF_LIGHT_MPS;
    let s = station_ecef_m;
    // Downlink: f(τ) = |Rz(−ωτ) P(t_R − τ) − s| − cτ = 0.
    let mut down_s = (vehicle(0.0)?.r_ecef_m - s).norm() / c;
    for _ in 0..MAX_ITERATIONS {
        let v = vehicle(down_s)?;
        let rot = rot_z(-omega_radps * down_s);
        let rho = rot * v.r_ecef_m - s;
        let u = rho / rho.norm();
        let w = rot * (-omega_cross(omega_radps, &v.r_ecef_m) - v.v_ecef_mps);
        let step = (rho.norm() - c * down_s) / (u.dot(&w) - c);
        down_s -= step;
        if !down_s.is_finite() {
            return None;
        }
        if step.abs() <= 1e-16 * down_s.abs().max(1e-9) {
            break;
        }
    }
    let at_b = vehicle(down_s)?;
    let los_m = rot_z(-omega_radps * down_s) * at_b.r_ecef_m - s;
    // Uplink: g(τ) = |P(t_B) − Rz(−ωτ) s| − cτ = 0 (in ECEF axes at t_B).
    let mut up_s = (at_b.r_ecef_m - s).norm() / c;
    for _ in 0..MAX_ITERATIONS {
        let s_t = rot_z(-omega_radps * up_s) * s;
        let rho = at_b.r_ecef_m - s_t;
        let u = rho / rho.norm();
        let step = (rho.norm() - c * up_s) / (u.dot(&omega_cross(omega_radps, &s_t)) - c);
        up_s -= step;
        if !up_s.is_finite() {
            return None;
        }
        if step.abs() <= 1e-16 * up_s.abs().max(1e-9) {
            break;
        }
    }
    Some(TwoWay {
        down_s,
        up_s,
        vehicle: at_b,
        los_m,
    })
}
