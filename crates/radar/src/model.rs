//! The radar measurement model: range, azimuth and elevation predicted
//! from the deviation state, with analytic partials (paper eq. 7), and the
//! range-rate (Doppler).
//!
//! The state x is the deviation real − nominal in the launch frame SSK
//! (`ascent_fusion::state`): δr, δv and, when carried, δa. The vehicle's
//! ECEF position τ seconds before the time tag t is
//! P(τ) = r_nom(t − τ) + M (δr − τ δv + τ²/2 δa), M = SSK → ECEF, the
//! deviation moved back under the paper's uniformly-accelerated model.
//! The light time is solved as in [`crate::light_time`]; its dependence on
//! x enters the partials through the implicit-function theorem.
//!
//! The range-rate is the two-way Doppler's, the rate of the two-way range
//! over the reception time. Differentiating the light-time equations
//! gives it as ρ̇/(1 + ρ̇/c) to first order in 1/c, ρ̇ = d|P − S|/dt the
//! vehicle's range-rate at reflection in ECEF (the station's motion in
//! inertial space drops out: u·(ω × ρ) = 0); the terms left out are of
//! order ρ̇·ωτ·|S|/ρ, 1e-5 m/s. Without light time it is ρ̇. Its partials
//! leave out the light time's own dependence on x (∂τ/∂x ≈ 1/c, times
//! the acceleration: 1e-7 m/s per m).

use crate::geometry::{gradients, range_az_el, range_rate, RangeAzEl};
use crate::light_time::{
    omega_cross, rot_z, solve_two_way, two_way_rate, LightTimeModel, VehicleState,
};
use crate::measurement::{COMPONENTS, RANGE_RATE};
use crate::refraction::Refraction;
use crate::station::Station;
use ascent_core::earth::{SPEED_OF_LIGHT_MPS, WGS84};
use ascent_core::nominal::Nominal;
use ascent_fusion::channel::ChannelError;
use ascent_fusion::state::{StateLayout, POS, VEL};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use serde::{Deserialize, Serialize};

/// How predictions are formed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelOptions {
    /// Light-time model (default: the contract's two-way light time).
    #[serde(default)]
    pub light_time: LightTimeModel,
    /// Elevation refraction correction (default: none).
    #[serde(default)]
    pub refraction: Refraction,
}

/// A predicted measurement and its partials with respect to the state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prediction<const N: usize> {
    /// Predicted range, azimuth and elevation (the station's known biases
    /// included; elevation refracted if configured).
    pub value: RangeAzEl,
    /// Predicted range-rate, m/s.
    pub range_rate_mps: f64,
    /// Rows ∂(range, azimuth, elevation, range-rate)/∂x.
    pub h: SMatrix<f64, COMPONENTS, N>,
    /// Downlink and uplink light times, s (zero for the instantaneous model).
    pub light_time_s: (f64, f64),
}

/// One station's measurement model.
#[derive(Debug, Clone, PartialEq)]
pub struct RadarModel {
    station_ecef_m: Vector3<f64>,
    skip_from_ecef: Matrix3<f64>,
    range_bias_m: f64,
    az_bias_rad: f64,
    el_bias_rad: f64,
    time_bias_s: f64,
    omega_radps: f64,
    options: ModelOptions,
}

/// ∂(deviation moved back by τ)/∂x: [I, −τ I, τ²/2 I] in the state's columns.
fn move_back_jacobian<const N: usize>(layout: &StateLayout, tau_s: f64) -> SMatrix<f64, 3, N> {
    let mut j = SMatrix::<f64, 3, N>::zeros();
    let blocks = [
        Some((POS, 1.0)),
        Some((VEL, -tau_s)),
        layout.acc().map(|a| (a, 0.5 * tau_s * tau_s)),
    ];
    for (col, w) in blocks.into_iter().flatten() {
        for k in 0..3 {
            if col + k < N {
                j[(k, col + k)] = w;
            }
        }
    }
    j
}

/// ∂(vehicle velocity moved back by τ)/∂x: [0, I, −τ I].
fn velocity_jacobian<const N: usize>(layout: &StateLayout, tau_s: f64) -> SMatrix<f64, 3, N> {
    let mut j = SMatrix::<f64, 3, N>::zeros();
    let blocks = [Some((VEL, 1.0)), layout.acc().map(|a| (a, -tau_s))];
    for (col, w) in blocks.into_iter().flatten() {
        for k in 0..3 {
            if col + k < N {
                j[(k, col + k)] = w;
            }
        }
    }
    j
}

fn block3<const N: usize>(x: &SVector<f64, N>, start: Option<usize>) -> Vector3<f64> {
    match start {
        Some(i) if i + 3 <= N => Vector3::new(x[i], x[i + 1], x[i + 2]),
        _ => Vector3::zeros(),
    }
}

impl RadarModel {
    /// The model of a station with the given options.
    pub fn new(station: &Station, options: ModelOptions) -> Self {
        Self {
            station_ecef_m: station.ecef_m(),
            skip_from_ecef: station.frame().local_from_ecef(),
            range_bias_m: station.range_bias_m.unwrap_or(0.0),
            az_bias_rad: station.az_bias_rad.unwrap_or(0.0),
            el_bias_rad: station.el_bias_rad.unwrap_or(0.0),
            time_bias_s: station.time_bias_s.unwrap_or(0.0),
            omega_radps: WGS84.omega_radps,
            options,
        }
    }

    /// The options in force.
    pub fn options(&self) -> ModelOptions {
        self.options
    }

    /// Predicts range, azimuth, elevation and range-rate for a measurement time-tagged
    /// `t_s` seconds from lift-off, at deviation state `x` laid out as `layout`.
    pub fn predict<const N: usize>(
        &self,
        nominal: &Nominal,
        layout: &StateLayout,
        t_s: f64,
        x: &SVector<f64, N>,
    ) -> Result<Prediction<N>, ChannelError> {
        if N < 6 || layout.dim() != N {
            return Err(ChannelError::MissingState("position-velocity"));
        }
        // A tag running ahead of the true reception time by the known bias.
        let t_s = t_s - self.time_bias_s;
        let m = nominal.ssk().ecef_from_local();
        let (dr, dv, da) = (
            block3(x, Some(POS)),
            block3(x, Some(VEL)),
            block3(x, layout.acc()),
        );
        let outside = std::cell::Cell::new(None);
        let vehicle = |tau: f64| -> Option<VehicleState> {
            match nominal.state_at_s_extended(t_s - tau) {
                Ok(n) => Some(VehicleState {
                    r_ecef_m: n.r_ecef_m + m * (dr - dv * tau + da * (0.5 * tau * tau)),
                    v_ecef_mps: n.v_ecef_mps + m * (dv - da * tau),
                }),
                Err(e) => {
                    outside.set(Some(e));
                    None
                }
            }
        };
        let fail = |what| match outside.get() {
            Some(e) => ChannelError::OutsideNominal(e.to_string()),
            None => ChannelError::Degenerate(what),
        };
        let (los_m, dlos_dx, range_m, drange_dx, light_time_s, reflected) =
            match self.options.light_time {
                LightTimeModel::Instantaneous => {
                    let v = vehicle(0.0).ok_or_else(|| fail("vehicle state"))?;
                    let los = v.r_ecef_m - self.station_ecef_m;
                    let dlos = m * move_back_jacobian::<N>(layout, 0.0);
                    let grad = los.transpose() / los.norm();
                    (los, dlos, los.norm(), grad * dlos, (0.0, 0.0), v)
                }
                LightTimeModel::TwoWay => {
                    let sol = solve_two_way(&self.station_ecef_m, self.omega_radps, vehicle)
                        .ok_or_else(|| fail("light time"))?;
                    let (dlos, drange) = self.two_way_partials(&sol, &m, layout);
                    let lt = (sol.down_s, sol.up_s);
                    (sol.los_m, dlos, sol.range_m(), drange, lt, sol.vehicle)
                }
            };
        let (rate_mps, drate_dx) = self.range_rate(&reflected, &m, layout, light_time_s)?;
        let q = self.skip_from_ecef * los_m;
        let geo = range_az_el(&q).ok_or(ChannelError::Degenerate(
            "vehicle at the station or at its zenith",
        ))?;
        let g = gradients(&q) * self.skip_from_ecef * dlos_dx;
        let (el_rad, del) = self.options.refraction.apply(geo.el_rad);
        let mut h = SMatrix::<f64, COMPONENTS, N>::zeros();
        h.set_row(0, &drange_dx);
        h.set_row(1, &g.row(1));
        h.set_row(2, &(g.row(2) * del));
        h.set_row(RANGE_RATE, &drate_dx);
        Ok(Prediction {
            value: RangeAzEl {
                range_m: range_m + self.range_bias_m,
                az_rad: geo.az_rad + self.az_bias_rad,
                el_rad: el_rad + self.el_bias_rad,
            },
            range_rate_mps: rate_mps,
            h,
            light_time_s,
        })
    }

    /// The two-way range-rate of the vehicle at reflection, `light_time_s`
    /// (down, up) before the (corrected) tag, and its partials with respect
    /// to x.
    fn range_rate<const N: usize>(
        &self,
        vehicle: &VehicleState,
        m: &Matrix3<f64>,
        layout: &StateLayout,
        light_time_s: (f64, f64),
    ) -> Result<(f64, SMatrix<f64, 1, N>), ChannelError> {
        let los = vehicle.r_ecef_m - self.station_ecef_m;
        let (rate_mps, d_los, d_v) = range_rate(&los, &vehicle.v_ecef_mps)
            .ok_or(ChannelError::Degenerate("vehicle at the station"))?;
        let tau_s = light_time_s.0;
        let d_x = d_los * m * move_back_jacobian::<N>(layout, tau_s)
            + d_v * m * velocity_jacobian::<N>(layout, tau_s);
        if light_time_s == (0.0, 0.0) {
            return Ok((rate_mps, d_x));
        }
        // The two-way Doppler: ρ̇ / (1 + ρ̇/c), d/dρ̇ = 1 / (1 + ρ̇/c)².
        let k = 1.0 / (1.0 + rate_mps / SPEED_OF_LIGHT_MPS);
        Ok((two_way_rate(rate_mps), d_x * (k * k)))
    }

    /// Partials of the line of sight (ECEF at reception) and of the two-way
    /// range with respect to x, light-time dependence included.
    fn two_way_partials<const N: usize>(
        &self,
        sol: &crate::light_time::TwoWay,
        m: &Matrix3<f64>,
        layout: &StateLayout,
    ) -> (SMatrix<f64, 3, N>, SMatrix<f64, 1, N>) {
        let c = SPEED_OF_LIGHT_MPS;
        let w = self.omega_radps;
        let p = sol.vehicle.r_ecef_m;
        let v = sol.vehicle.v_ecef_mps;
        // Downlink: ρ_d = Rz(−ωτ_d) P(τ_d) − s; f = |ρ_d| − cτ_d.
        let rot_d = rot_z(-w * sol.down_s);
        let u_d = sol.los_m / sol.los_m.norm();
        let drho_dtau = rot_d * (-omega_cross(w, &p) - v);
        let dp_dx = m * move_back_jacobian::<N>(layout, sol.down_s);
        let drho_dx_fixed = rot_d * dp_dx;
        let dtau_d_dx = -(u_d.transpose() * drho_dx_fixed) / (u_d.dot(&drho_dtau) - c);
        let dlos_dx = drho_dx_fixed + drho_dtau * dtau_d_dx;
        // Uplink: ρ_u = P − Rz(−ωτ_u) s; g = |ρ_u| − cτ_u; P moves with τ_d.
        let s_t = rot_z(-w * sol.up_s) * self.station_ecef_m;
        let rho_u = p - s_t;
        let u_u = rho_u / rho_u.norm();
        let dp_total = dp_dx - v * dtau_d_dx;
        let dtau_u_dx = -(u_u.transpose() * dp_total) / (u_u.dot(&omega_cross(w, &s_t)) - c);
        (dlos_dx, (dtau_u_dx + dtau_d_dx) * (0.5 * c))
    }
}
