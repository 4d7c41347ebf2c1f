//! The 3-degree-of-freedom powered-flight model: thrust and mass flow per
//! stage, staging, drag in the standard atmosphere, J2 gravity, the Earth's
//! rotation, a pitch programme, cutoff on reaching the target energy.
//!
//! Motion is integrated in the lift-off inertial frame (RK4, 1 s steps that
//! end exactly on every event); the result is written in ECEF.

use crate::atmosphere::air;
use crate::contingency::Contingency;
use crate::variation::{Burner, Variation};
use crate::vehicle::{Stage, Vehicle};
use ascent_core::earth::{Ellipsoid, WGS84};
use ascent_core::frames::{LaunchSite, LiftoffInertial};
use ascent_core::geodetic::Geodetic;
use ascent_core::gravity::acceleration_j2;
use ascent_core::hermite::Node;
use hifitime::Duration;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Integration step, s: accelerations change over tens of seconds.
const STEP_S: f64 = 1.0;
/// Bisection iterations for the cutoff instant (1 s / 2⁴⁰ ≈ 1 ps).
const CUTOFF_BISECTIONS: usize = 40;

/// The steering law (paper section 2's "control"): vertical rise, a linear
/// pitch-over in the launch plane to strap-on separation, then a linear
/// tangent law tan θ = tan θ₁ − k (t − t₁) in the frozen launch plane (NSSK).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Guidance {
    /// Duration of the vertical rise, s.
    pub vertical_s: f64,
    /// Pitch above the NSSK horizontal at strap-on separation, deg.
    pub pitch_at_staging_deg: f64,
    /// Linear tangent rate k after strap-on separation, 1/s.
    pub tangent_rate_per_s: f64,
    /// Launch azimuth (SSK X axis), deg from north towards east.
    pub azimuth_deg: f64,
}

/// Constant steering errors of a real flight (zero on the nominal).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SteeringOffsets {
    /// Added to the commanded pitch, deg.
    pub pitch_deg: f64,
    /// Thrust direction out of the launch plane (towards NSSK +Z), deg.
    pub yaw_deg: f64,
}

/// A flight event: its name and time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// What happened, e.g. `strap-on separation`.
    pub name: String,
    /// Seconds from lift-off.
    pub t_s: f64,
}

/// A simulated flight.
#[derive(Debug, Clone, PartialEq)]
pub struct Flight {
    /// Nodes in ECEF (m, m/s, m/s²), one per second and two at each event.
    pub nodes_ecef: Vec<Node>,
    /// Staging, jettison and cutoff events.
    pub events: Vec<Event>,
    /// Third-stage cutoff, s from lift-off.
    pub cutoff_s: f64,
    /// Inertial state at cutoff (lift-off inertial frame): r, v.
    pub cutoff_inertial: (Vector3<f64>, Vector3<f64>),
}

/// Why a flight could not be simulated.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum AscentError {
    /// The vehicle fell back to the ground.
    #[error("the vehicle hit the ground at t = {0:.1} s")]
    Crashed(f64),
    /// The third stage burned out before reaching the target energy.
    #[error("third-stage propellant exhausted at t = {t_s:.1} s, {alt_km:.1} km up, a = {semi_major_axis_km:.1} km: short of the target orbit")]
    Underburn {
        /// Burnout time, s.
        t_s: f64,
        /// Height at burnout, km.
        alt_km: f64,
        /// Semi-major axis reached, km.
        semi_major_axis_km: f64,
    },
    /// A parameter that makes no physical sense.
    #[error("invalid ascent parameter: {0}")]
    Invalid(String),
}

/// Everything a flight depends on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ascent {
    /// The vehicle (dispersed for a real flight).
    pub vehicle: Vehicle,
    /// The steering law.
    pub guidance: Guidance,
    /// Steering errors (zero for the nominal).
    pub offsets: SteeringOffsets,
    /// Throttle and steering that vary within the flight (zero for the
    /// nominal).
    pub variation: Variation,
    /// Cutoff when the osculating semi-major axis reaches this, m.
    pub cutoff_semi_major_axis_m: f64,
    /// Launch site and lift-off epoch; its azimuth is the guidance's.
    pub site: LaunchSite,
    /// Free flight kept after cutoff, s.
    pub coast_s: f64,
    /// A stage's thrust changed in flight (none on a normal flight).
    pub contingency: Option<Contingency>,
}

/// Which stages burn and what the vehicle weighs over one step.
#[derive(Debug, Clone, Copy)]
struct Phase {
    burning: [Option<(Burner, Stage)>; 2],
}

/// Pitch of the thrust above the NSSK horizontal, rad, at t (t₁ = strap-on burnout).
fn pitch_rad(g: &Guidance, t_s: f64, t1_s: f64) -> f64 {
    let theta1 = g.pitch_at_staging_deg.to_radians();
    if t_s < g.vertical_s {
        std::f64::consts::FRAC_PI_2
    } else if t_s < t1_s {
        let s = (t_s - g.vertical_s) / (t1_s - g.vertical_s);
        std::f64::consts::FRAC_PI_2 + (theta1 - std::f64::consts::FRAC_PI_2) * s
    } else {
        (theta1.tan() - g.tangent_rate_per_s * (t_s - t1_s)).atan()
    }
}

/// Position, velocity, mass.
type State = (Vector3<f64>, Vector3<f64>, f64);

struct Model<'a> {
    ascent: &'a Ascent,
    ell: Ellipsoid,
    inertial: LiftoffInertial,
    /// NSSK axes in the inertial frame (columns): SSK's at lift-off.
    inertial_from_nssk: Matrix3<f64>,
    t1_s: f64,
}

impl Model<'_> {
    fn thrust_direction(&self, t_s: f64) -> Vector3<f64> {
        let (d_pitch, d_yaw) = self.ascent.variation.steering_rad(t_s);
        let theta = pitch_rad(&self.ascent.guidance, t_s, self.t1_s)
            + self.ascent.offsets.pitch_deg.to_radians()
            + d_pitch;
        let psi = self.ascent.offsets.yaw_deg.to_radians() + d_yaw;
        let u_nssk = Vector3::new(
            theta.cos() * psi.cos(),
            theta.sin(),
            theta.cos() * psi.sin(),
        );
        self.inertial_from_nssk * u_nssk
    }

    /// The throttle factor of `burner` at `t_s` over its burn.
    fn throttle(&self, burner: Burner, t_s: f64) -> f64 {
        let v = &self.ascent.vehicle;
        let (start_s, stage) = match burner {
            Burner::Boosters => (0.0, &v.boosters),
            Burner::Core => (0.0, &v.core),
            Burner::Upper => (self.ascent.burnout_s(Burner::Core), &v.upper),
        };
        self.ascent
            .variation
            .throttle(burner, t_s, start_s, stage.burn_time_s())
    }

    fn altitude_m(&self, t_s: f64, r_i: &Vector3<f64>) -> f64 {
        let rot =
            nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), -self.ell.omega_radps * t_s);
        Geodetic::altitude_m(&(rot * r_i), &self.ell)
    }

    /// Derivative of (r, v, m) in the inertial frame.
    fn derivative(&self, t_s: f64, x: &State, phase: &Phase) -> State {
        let (r, v, m) = x;
        let air = air(self.altitude_m(t_s, r));
        let (mut thrust, mut flow) = (0.0, 0.0);
        for (burner, stage) in phase.burning.iter().flatten() {
            // The mass flow follows the throttle: the engine's Isp holds.
            let k = self.throttle(*burner, t_s);
            thrust += k * stage.thrust_n(air.pressure_pa);
            flow += k * stage.mass_flow_kgps();
        }
        let v_air = v - self.ell.omega_ecef_radps().cross(r);
        let veh = &self.ascent.vehicle;
        let drag =
            -0.5 * air.density_kgpm3 * v_air.norm() * veh.drag_cd * veh.drag_area_m2 / m * v_air;
        let a = acceleration_j2(r, &self.ell) + self.thrust_direction(t_s) * (thrust / m) + drag;
        (*v, a, -flow)
    }

    fn rk4(&self, t: f64, x: &State, h: f64, phase: &Phase) -> State {
        let add = |x: &State, k: &State, s: f64| (x.0 + k.0 * s, x.1 + k.1 * s, x.2 + k.2 * s);
        let k1 = self.derivative(t, x, phase);
        let k2 = self.derivative(t + h / 2.0, &add(x, &k1, h / 2.0), phase);
        let k3 = self.derivative(t + h / 2.0, &add(x, &k2, h / 2.0), phase);
        let k4 = self.derivative(t + h, &add(x, &k3, h), phase);
        let sum = (
            k1.0 + k2.0 * 2.0 + k3.0 * 2.0 + k4.0,
            k1.1 + k2.1 * 2.0 + k3.1 * 2.0 + k4.1,
            k1.2 + k2.2 * 2.0 + k3.2 * 2.0 + k4.2,
        );
        add(x, &sum, h / 6.0)
    }

    fn semi_major_axis_m(&self, x: &State) -> f64 {
        1.0 / (2.0 / x.0.norm() - x.1.norm_squared() / self.ell.gm_m3ps2)
    }

    /// An ECEF node of an inertial state, with its ECEF acceleration.
    fn node(&self, t_s: f64, x: &State, phase: &Phase) -> Node {
        let epoch = self.ascent.site.liftoff + Duration::from_seconds(t_s);
        let (r_e, v_e) = self.inertial.state_to_ecef(epoch, &x.0, &x.1);
        let a_i = self.derivative(t_s, x, phase).1;
        let w = self.ell.omega_ecef_radps();
        let a_e = self.inertial.inertial_from_ecef(epoch).tr_mul(&a_i)
            - 2.0 * w.cross(&v_e)
            - w.cross(&w.cross(&r_e));
        Node {
            t_s,
            r_m: r_e,
            v_mps: v_e,
            a_mps2: Some(a_e),
        }
    }
}

#[path = "ascent_fly.rs"]
mod fly;

impl Ascent {
    /// Flies the ascent from lift-off to cutoff plus the coast.
    pub fn fly(&self) -> Result<Flight, AscentError> {
        fly::fly(self)
    }

    /// When `burner` burns out: its propellant over its flow, a
    /// contingency's change of flow included (the third stage lights at
    /// the core's burnout).
    pub fn burnout_s(&self, burner: Burner) -> f64 {
        let v = &self.vehicle;
        let (start_s, stage) = match burner {
            Burner::Boosters => (0.0, &v.boosters),
            Burner::Core => (0.0, &v.core),
            Burner::Upper => (self.burnout_s(Burner::Core), &v.upper),
        };
        let end_s = start_s + stage.burn_time_s();
        self.contingency
            .map_or(end_s, |c| c.burnout_s(burner, start_s, end_s))
    }

    /// `burner`'s stage as it burns over a step from `t_s`: thrust and
    /// flow scaled once a contingency has struck it.
    fn stage_at(&self, burner: Burner, stage: Stage, t_s: f64) -> Stage {
        let k = self.contingency.map_or(1.0, |c| c.factor(burner, t_s));
        Stage {
            thrust_vac_n: stage.thrust_vac_n * k,
            thrust_sl_n: stage.thrust_sl_n * k,
            ..stage
        }
    }

    /// The site with the guidance's azimuth.
    pub fn launch_site(&self) -> LaunchSite {
        LaunchSite {
            azimuth_rad: self.guidance.azimuth_deg.to_radians(),
            ..self.site
        }
    }

    fn model(&self) -> Model<'_> {
        let site = self.launch_site();
        let c0 = site.ssk(&WGS84).local_from_ecef();
        Model {
            ascent: self,
            ell: WGS84,
            inertial: LiftoffInertial::new(site.liftoff, &WGS84),
            inertial_from_nssk: c0.transpose(),
            t1_s: self.burnout_s(Burner::Boosters),
        }
    }
}

impl Flight {
    /// The flight as a trajectory table (nominal, or truth for a dispersed
    /// flight), with a discontinuity at every event.
    pub fn to_nominal(
        &self,
        site: LaunchSite,
    ) -> Result<ascent_core::nominal::Nominal, ascent_core::nominal::NominalBuildError> {
        ascent_core::nominal::Nominal::from_ecef_nodes(site, self.nodes_ecef.clone())
    }
}
