//! Pseudorange and pseudorange-rate of one satellite and their partials.
//!
//! With t the receiver time tag, b the receiver clock bias (m), the true
//! reception instant is t_r = t − b/c and the antenna is then at
//! r_r = r − v·b/c (r, v at the tag). The transmission instant
//! t_s = t_r − τ solves τ = |R₃(ω τ) r_s(t_r − τ) − r_r| / c, the rotation
//! taking the transmit-time ECEF to the reception-time ECEF (Sagnac). Then
//!
//!   pr  = g + b − c (δt_s − TGD) + I + T (+ b_GLO for GLONASS)
//!   prr = k û·(R₃ v_s − v) + d − c δṫ_s,   k = 1 / (1 − û·∂f/∂τ / c)
//!
//! where f(τ) = R₃(ωτ) r_s(t_r − τ) and k is the light-time factor of the
//! implicit differentiation (the exact ∂g/∂r_r is −k û).

use super::delay::{Corrections, DelayKind, Path};
use super::iono;
use crate::ephemeris::SatelliteSource;
use crate::error::EphemerisError;
use crate::glonass::glonass_l1_hz;
use crate::sat::{SatId, System};
use crate::state::SatState;
use ascent_core::earth::{SPEED_OF_LIGHT_MPS as C, WGS84};
use ascent_core::geodetic::Geodetic;
use hifitime::{Duration, Epoch};
use nalgebra::{Matrix3, Vector3};

/// Earth rotation rate used for the Sagnac rotation, rad/s (IS-GPS-200N,
/// Table 20-IV, Ω̇e; the same for GLONASS to 1e-14 rad/s).
const OMEGA_E_RADPS: f64 = crate::gps::GPS_OMEGA_E_RADPS;

/// The receiver at its time tag: what the models depend on.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Receiver {
    /// Antenna ECEF position at the time tag, m.
    pub pos_m: Vector3<f64>,
    /// Antenna ECEF velocity, m/s.
    pub vel_mps: Vector3<f64>,
    /// Receiver clock bias c·δt_r, m.
    pub clock_bias_m: f64,
    /// Receiver clock drift c·δṫ_r, m/s.
    pub clock_drift_mps: f64,
    /// GLONASS − GPS receiver time offset, m (added to GLONASS pseudoranges).
    pub glonass_offset_m: f64,
    /// Galileo − GPS receiver time offset, m (added to Galileo pseudoranges):
    /// the GGTO and the receiver's inter-system bias.
    pub galileo_offset_m: f64,
}

impl Receiver {
    /// The time offset of `system` against GPS time that its
    /// pseudoranges carry, m; `None` for GPS, the reference.
    pub fn offset_m(&self, system: System) -> Option<f64> {
        match system {
            System::Glonass => Some(self.glonass_offset_m),
            System::Galileo => Some(self.galileo_offset_m),
            _ => None,
        }
    }
}

/// A predicted measurement pair with its partial derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prediction {
    /// Predicted pseudorange, m.
    pub pr_m: f64,
    /// Predicted pseudorange rate, m/s.
    pub prr_mps: f64,
    /// ∂pr/∂r (ECEF), 1.
    pub dpr_dpos: Vector3<f64>,
    /// ∂pr/∂v (ECEF), s.
    pub dpr_dvel: Vector3<f64>,
    /// ∂pr/∂b.
    pub dpr_dbias: f64,
    /// ∂pr/∂(the satellite's system offset): 1 for GLONASS and Galileo,
    /// 0 for GPS.
    pub dpr_doffset: f64,
    /// ∂prr/∂r (ECEF), 1/s.
    pub dprr_dpos: Vector3<f64>,
    /// ∂prr/∂v (ECEF), 1.
    pub dprr_dvel: Vector3<f64>,
    /// ∂prr/∂d.
    pub dprr_ddrift: f64,
    /// ∂prr/∂b (through the reception instant t − b/c), 1/s.
    pub dprr_dbias: f64,
    /// Elevation of the satellite above the receiver's horizon, rad.
    pub elevation_rad: f64,
    /// Azimuth from north towards east, rad.
    pub azimuth_rad: f64,
    /// Ionospheric delay applied, m.
    pub iono_m: f64,
    /// Tropospheric delay applied, m.
    pub tropo_m: f64,
    /// Transmission instant (GPST, to the nanosecond).
    pub transmit: Epoch,
    /// Signal flight time t_r − t_s, s (unrounded).
    pub light_time_s: f64,
    /// Satellite state at transmission (transmit-time ECEF).
    pub sat: SatState,
}

/// L1 wavelength of a satellite, m (GPS L1 C/A; Galileo E1, the same
/// 1575.42 MHz carrier (OS SIS ICD 2.0, §2.1); GLONASS L1 by channel).
pub fn wavelength_m(sat: SatId, glonass_channel: Option<i8>) -> Option<f64> {
    match sat.system {
        System::Gps | System::Galileo => Some(C / iono::GPS_L1_HZ),
        System::Glonass => glonass_channel.map(|k| C / glonass_l1_hz(k)),
        _ => None,
    }
}

fn rot_z(angle_rad: f64) -> Matrix3<f64> {
    let (s, c) = angle_rad.sin_cos();
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Light-time solution: (τ, satellite state at t_r − τ, R₃(ωτ)).
///
/// Newton's method on h(τ) = |R₃(ωτ) r_s(t_r − τ) − r_r| / c − τ, with
/// h'(τ) = û·f'(τ)/c − 1 from the satellite's velocity: from the 75-ms
/// start it meets the 1e-12-s tolerance in two or three satellite
/// evaluations (the plain fixed-point iteration needs four or five).
fn light_time(
    src: &dyn SatelliteSource,
    sat: SatId,
    t_r: Epoch,
    r_r: &Vector3<f64>,
) -> Result<(f64, SatState, Matrix3<f64>), EphemerisError> {
    const MAX_ITERATIONS: usize = 10;
    const TOLERANCE_S: f64 = 1e-12;
    let mut tau = 0.075;
    for _ in 0..MAX_ITERATIONS {
        let s = src.sat_state(sat, t_r - Duration::from_seconds(tau))?;
        let rot = rot_z(OMEGA_E_RADPS * tau);
        let los = rot * s.pos_m - r_r;
        let g = los.norm();
        let df_dtau = d_rot_z(&rot) * s.pos_m * OMEGA_E_RADPS - rot * s.vel_mps;
        let slope = los.dot(&df_dtau) / (g * C) - 1.0;
        let step = (g / C - tau) / slope;
        if step.abs() < TOLERANCE_S {
            // τ solves the equation to 1e-12 s: keep the state evaluated
            // there, and report the light time of its range (they differ by
            // less than the tolerance).
            return Ok((g / C, s, rot));
        }
        tau -= step;
    }
    Err(EphemerisError::Numerical(format!(
        "{sat}: light time did not converge"
    )))
}

/// dR₃(θ)/dθ, from R₃(θ).
fn d_rot_z(rot: &Matrix3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0) * rot
}

fn north_up_east(g: &Geodetic) -> [Vector3<f64>; 3] {
    let (sl, cl) = g.lat_rad.sin_cos();
    let (so, co) = g.lon_rad.sin_cos();
    [
        Vector3::new(-sl * co, -sl * so, cl),
        Vector3::new(cl * co, cl * so, sl),
        Vector3::new(-so, co, 0.0),
    ]
}

/// The receiver's side of every signal path of one epoch, computed once
/// for all its satellites: the reception instant, the antenna there, its
/// geodetic position and local axes.
#[derive(Debug, Clone, Copy)]
pub struct Antenna {
    /// The receiver time tag (GPST).
    t: Epoch,
    /// The receiver state at the tag.
    rx: Receiver,
    /// The true reception instant t − b/c.
    t_r: Epoch,
    /// The antenna at t_r, ECEF, m.
    r_r: Vector3<f64>,
    /// The antenna, geodetic (WGS 84).
    geo: Geodetic,
    /// North, up, east at the antenna.
    axes: [Vector3<f64>; 3],
}

impl Antenna {
    /// The antenna of receiver `rx` at time tag `t` (GPST); refused when
    /// the receiver state is not finite.
    pub fn new(t: Epoch, rx: &Receiver) -> Result<Self, EphemerisError> {
        let finite = rx
            .pos_m
            .iter()
            .chain(rx.vel_mps.iter())
            .all(|v| v.is_finite())
            && rx.clock_bias_m.is_finite()
            && rx.clock_drift_mps.is_finite()
            && rx.glonass_offset_m.is_finite()
            && rx.galileo_offset_m.is_finite();
        if !finite {
            return Err(EphemerisError::Numerical(
                "receiver state is not finite".to_string(),
            ));
        }
        let b = rx.clock_bias_m;
        let r_r = rx.pos_m - rx.vel_mps * (b / C);
        let geo = Geodetic::from_ecef(&r_r, &WGS84);
        Ok(Self {
            t,
            rx: *rx,
            t_r: t - Duration::from_seconds(b / C),
            r_r,
            geo,
            axes: north_up_east(&geo),
        })
    }
}

/// Predicts pseudorange and pseudorange-rate of `sat` for a receiver time
/// tag `t` (GPST) and receiver state `rx`, with partials.
pub fn predict(
    src: &dyn SatelliteSource,
    sat: SatId,
    t: Epoch,
    rx: &Receiver,
    corr: &Corrections,
) -> Result<Prediction, EphemerisError> {
    predict_at(src, sat, &Antenna::new(t, rx)?, corr)
}

/// As [`predict`], from an [`Antenna`] shared by the satellites of an
/// epoch: the same values to the bit.
pub fn predict_at(
    src: &dyn SatelliteSource,
    sat: SatId,
    antenna: &Antenna,
    corr: &Corrections,
) -> Result<Prediction, EphemerisError> {
    predict_with(src, sat, antenna, corr, true)
}

/// As [`predict`], the values to the bit the same, every partial NaN: for
/// a simulator, which needs no partials (they are most of the cost: two
/// more Klobuchar evaluations, the light-time factor's derivatives).
pub fn predict_observables(
    src: &dyn SatelliteSource,
    sat: SatId,
    t: Epoch,
    rx: &Receiver,
    corr: &Corrections,
) -> Result<Prediction, EphemerisError> {
    predict_observables_at(src, sat, &Antenna::new(t, rx)?, corr)
}

/// As [`predict_observables`], from an [`Antenna`] shared by the
/// satellites of an epoch.
pub fn predict_observables_at(
    src: &dyn SatelliteSource,
    sat: SatId,
    antenna: &Antenna,
    corr: &Corrections,
) -> Result<Prediction, EphemerisError> {
    predict_with(src, sat, antenna, corr, false)
}

/// [`predict`]; without `partials` every partial is NaN.
fn predict_with(
    src: &dyn SatelliteSource,
    sat: SatId,
    antenna: &Antenna,
    corr: &Corrections,
    partials: bool,
) -> Result<Prediction, EphemerisError> {
    let Antenna {
        t,
        rx,
        t_r,
        r_r,
        geo,
        axes: [north, up, east],
    } = *antenna;
    let b = rx.clock_bias_m;
    let (tau, s, rot) = light_time(src, sat, t_r, &r_r)?;
    let f = rot * s.pos_m;
    let los = f - r_r;
    let g = los.norm();
    if g < 1.0 {
        return Err(EphemerisError::Numerical(format!("{sat}: zero range")));
    }
    let u = los / g;
    // ∂f/∂τ = ω R₃'(ωτ) r_s − R₃ v_s, with R₃' = dR₃/dθ.
    let df_dtau = d_rot_z(&rot) * s.pos_m * OMEGA_E_RADPS - rot * s.vel_mps;
    let k = 1.0 / (1.0 - u.dot(&df_dtau) / C);
    let v_s = rot * s.vel_mps;
    let dg_dr = -u * k;
    let dg_db = -k * u.dot(&(v_s - rx.vel_mps)) / C;

    let elevation_rad = u.dot(&up).clamp(-1.0, 1.0).asin();
    let azimuth_rad = u
        .dot(&east)
        .atan2(u.dot(&north))
        .rem_euclid(std::f64::consts::TAU);
    let path = Path {
        sat,
        source: src,
        antenna: &geo,
        elevation_rad,
        azimuth_rad,
        t,
    };
    let delays = corr.delays();
    // Summed in the list's order: each correction is its own type.
    let mut pr_m = g + b - C * (s.clock_s - s.group_delay_s);
    let (mut iono_m, mut tropo_m) = (0.0, 0.0);
    let (mut d_height, mut d_elevation) = (0.0, 0.0);
    for (kind, delay) in delays.iter() {
        let d = delay.delay(&path, partials);
        pr_m += d.m;
        match kind {
            DelayKind::Ionosphere => iono_m += d.m,
            DelayKind::Troposphere => tropo_m += d.m,
        }
        d_height += d.d_height;
        d_elevation += d.d_elevation;
    }
    let offset = rx.offset_m(sat.system);
    let pr_m = pr_m + offset.unwrap_or(0.0);
    let prr_mps = k * u.dot(&(v_s - rx.vel_mps)) + rx.clock_drift_mps - C * s.clock_rate;
    let transmit = t_r - Duration::from_seconds(tau);
    if !partials {
        let nan = Vector3::repeat(f64::NAN);
        return Ok(Prediction {
            pr_m,
            prr_mps,
            dpr_dpos: nan,
            dpr_dvel: nan,
            dpr_dbias: f64::NAN,
            dpr_doffset: f64::NAN,
            dprr_dpos: nan,
            dprr_dvel: nan,
            dprr_ddrift: f64::NAN,
            dprr_dbias: f64::NAN,
            elevation_rad,
            azimuth_rad,
            iono_m,
            tropo_m,
            transmit,
            light_time_s: tau,
            sat: s,
        });
    }
    let datmo_dr = if delays.is_empty() {
        Vector3::zeros()
    } else {
        up * d_height + d_elevation_d_r(&u, &up, g, &geo) * d_elevation
    };
    let cr = 1.0 + s.clock_rate;
    let dpr_dpos = dg_dr * cr + datmo_dr;
    let proj = Matrix3::identity() - u * u.transpose();
    let a_s = sat_accel(&f, &v_s);
    // R₃ v_s changes with τ, and τ with the antenna: dτ/dr = −k û / c.
    let m_rot = Matrix3::new(0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let drv_dtau = m_rot * v_s * OMEGA_E_RADPS - a_s;
    // ... and k = 1/(1 − û·f'/c) turns with û: ∂k/∂r = −k² (I − ûûᵀ) f' / (g c).
    let dk_dr = -(proj * df_dtau) * (k * k / (g * C));
    let dprr_dpos = -(proj * (v_s - rx.vel_mps)) * (k / g) - u * (k * k * u.dot(&drv_dtau) / C)
        + dk_dr * u.dot(&(v_s - rx.vel_mps))
        // ... and û turns with f(τ): ∂û/∂r = −(I − ûûᵀ)(I + k f' ûᵀ / c) / g.
        - u * (k * k * (proj * df_dtau).dot(&(v_s - rx.vel_mps)) / (g * C));
    Ok(Prediction {
        pr_m,
        prr_mps,
        dpr_dpos,
        dpr_dvel: -dpr_dpos * (b / C),
        dpr_dbias: cr * (1.0 + dg_db),
        dpr_doffset: if offset.is_some() { 1.0 } else { 0.0 },
        dprr_dpos,
        // v enters through the antenna position at t_r too: r − v·b/c.
        dprr_dvel: -u * k - dprr_dpos * (b / C),
        dprr_ddrift: 1.0,
        dprr_dbias: dprr_dbias(&u, &proj, &(v_s - rx.vel_mps), &a_s, &v_s, g, k)
            - dprr_dpos.dot(&rx.vel_mps) / C,
        elevation_rad,
        azimuth_rad,
        iono_m,
        tropo_m,
        transmit,
        light_time_s: tau,
        sat: s,
    })
}

/// The satellite's ECEF acceleration from central gravity and the rotation
/// terms, a = −μ r/r³ − 2 ω×v − ω×(ω×r) (J2 changes it by 1e-3, which the
/// partials cannot see).
fn sat_accel(r_s: &Vector3<f64>, v_s: &Vector3<f64>) -> Vector3<f64> {
    let w = Vector3::new(0.0, 0.0, OMEGA_E_RADPS);
    let rn = r_s.norm();
    -r_s * (crate::gps::GPS_MU_M3PS2 / (rn * rn * rn)) - w.cross(v_s) * 2.0 - w.cross(&w.cross(r_s))
}

/// The part of ∂prr/∂b from moving the reception instant: −(1/c) times the
/// range acceleration at a fixed antenna.
fn dprr_dbias(
    u: &Vector3<f64>,
    proj: &Matrix3<f64>,
    dv: &Vector3<f64>,
    a_s: &Vector3<f64>,
    v_s: &Vector3<f64>,
    g: f64,
    k: f64,
) -> f64 {
    // At a fixed antenna only the satellite moves: u̇ = (I − uuᵀ) v_s / g.
    let range_acc = k * (u.dot(a_s) + (proj * v_s).dot(dv) / g);
    -range_acc / C
}

/// ∂E/∂r_r: the line of sight turns (−(I − uuᵀ)·up / g) and the local
/// vertical turns ((I − up upᵀ)·u / (N + h), exact along the prime vertical,
/// within 1 % along the meridian).
fn d_elevation_d_r(u: &Vector3<f64>, up: &Vector3<f64>, g: f64, geo: &Geodetic) -> Vector3<f64> {
    let sin_e = u.dot(up);
    let cos_e = (1.0 - sin_e * sin_e).max(1e-12).sqrt();
    let radius = WGS84.prime_vertical_radius_m(geo.lat_rad) + geo.alt_m;
    let d_sin = -(up - u * sin_e) / g + (u - up * sin_e) / radius;
    d_sin / cos_e
}
