//! How the pipeline is set up: the mode, the filter's tuning and the gates.

use crate::TrackError;
use ascent_fusion::{GaussMarkov, LockoutGuard};
use ascent_radar::model::ModelOptions;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Which measurements a run fuses (CONTRACT, "Modes").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// Radar only.
    Radar,
    /// Radar plus the receiver's own position-velocity solutions.
    Loose,
    /// Radar plus pseudoranges and pseudorange-rates.
    Tight,
}

impl Mode {
    /// All modes, in report order.
    pub const ALL: [Mode; 3] = [Mode::Radar, Mode::Loose, Mode::Tight];

    /// The contract's name of the mode.
    pub fn as_str(&self) -> &'static str {
        match self {
            Mode::Radar => "radar",
            Mode::Loose => "loose",
            Mode::Tight => "tight",
        }
    }

    /// Whether the mode fuses the receiver's own solutions (`pvt`
    /// measurements); the others pass them by without a record.
    pub fn fuses_receiver_fixes(&self) -> bool {
        matches!(self, Mode::Loose)
    }
}

impl fmt::Display for Mode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Mode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim() {
            "radar" => Ok(Mode::Radar),
            "loose" => Ok(Mode::Loose),
            "tight" => Ok(Mode::Tight),
            other => Err(format!(
                "unknown mode {other:?} (expected radar, loose or tight)"
            )),
        }
    }
}

/// Where the loose mode's GNSS bias gets its per-axis shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BiasAxes {
    /// From the receiver's first fix: the SSK diagonal of its reported
    /// covariance (isotropic when it gives one σ, or none), RMS 1. The slow
    /// errors (orbits, clocks, ionosphere) reach the fix through the same
    /// geometry as its noise; a receiver that reports one σ per axis gets an
    /// isotropic bias.
    #[default]
    Receiver,
    /// `gnss_bias_axis_ratio` as given.
    Configured,
}

/// How the deviation's kinematics are modelled (docs/fusion.md, "Process
/// models"): the paper's (a) and (b); each is (c) as well when
/// `gravity_gradient` adds the gravity gradient and Earth-rotation terms.
/// Every choice keeps the schedule of the acceleration's covariance (it
/// follows the nominal specific force, the event windows).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MotionModel {
    /// The default: the deviation acceleration a state, a Gauss–Markov
    /// process of correlation time `acceleration_tau_s` that belongs to
    /// the thrust (turns and scales with the specific force, starts afresh
    /// at a staging, follows the real engine past the nominal's cutoff).
    #[default]
    ThrustFollowing,
    /// (b): the acceleration a state driven by white jerk, a random walk
    /// with the Gauss–Markov's driving noise 2σ²/τ and no decay.
    RandomWalkAcceleration,
    /// (a): position and velocity only (paper eq. 5), the deviation
    /// acceleration white noise of density 2σ²H (H the horizon
    /// `white_acceleration_horizon_s`, at most τ): the velocity spread of
    /// an acceleration error σ held constant, σ²t², is reached at t = 2H
    /// and exceeded before. The aerodynamic jerk acts over H, an event's
    /// over its window, both as velocity noise.
    WhiteAcceleration,
}

/// Default horizon of the white-acceleration model, s (see
/// [`TrackConfig::white_acceleration_horizon_s`]).
pub const DEFAULT_WHITE_ACCELERATION_HORIZON_S: f64 = 60.0;

/// The stage-2 test applied to every channel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "rule", deny_unknown_fields)]
pub enum GateChoice {
    /// The paper's rule: every component within k σ.
    Component {
        /// Width in σ (the paper: 3).
        k: f64,
    },
    /// χ² on the whole innovation vector at a false-alarm rate.
    ChiSquare {
        /// Probability of rejecting a good measurement.
        false_alarm: f64,
    },
}

/// Default floor of the deviation-acceleration σ, m/s²: what remains when
/// the nominal coasts (|f| ≈ 0), where the prediction's gravity gradient
/// (point mass and J2, taken halfway along the deviation) leaves about
/// 1e-9 m/s² over a few km of deviation (at the nominal, the point mass alone
/// left up to 3.5e-5 m/s² on the arc below). On Orekit's
/// coasting arc (testdata/peer-ballistic) 0.02 gave 8.8 m / 0.74 m/s RMS,
/// 1e-5 gave 1.24 m / 0.0086 m/s, 1e-6 1.27 m / 0.0063 m/s (docs/fusion.md);
/// in powered flight the thrust-scaled part is 1e5 times larger.
pub const DEFAULT_ACCELERATION_FLOOR_MPS2: f64 = 1e-6;
/// Default relative σ of the deviation acceleration (along the thrust, in
/// plane normal, across), from 80 dispersed launches of the default
/// scenario: along 0.8–4.4 %, normal 0.4–1.3 %, across 0.3 % of |f|
/// (docs/scenario.md).
pub const DEFAULT_ACCELERATION_SIGMA_REL: [f64; 3] = [0.025, 0.007, 0.003];
/// Default correlation time of the deviation acceleration, s: the
/// deviation is a random constant of each stage in the thrust frame (grown
/// with |f|² along it, |f| across), so τ is long.
pub const DEFAULT_ACCELERATION_TAU_S: f64 = 3600.0;
/// Default growth exponent of the deviation acceleration with |f|: in the
/// default scenario's dispersed launches the relative deviation grows with
/// |f| through each stage (stage 3: |f| 9.0 → 28.0 m/s², along-thrust σ
/// 1.5 → 4.4 %; p = 1.9, stage 2 1.8, stage 1 1.9): mass errors dominate.
pub const DEFAULT_ACCELERATION_SCALE_EXPONENT: f64 = 2.0;
/// Default correlation time of the deviation acceleration in the
/// atmosphere, s: drag and nozzle back-pressure errors follow the dynamic
/// pressure, not the thrust. 100-launch NEES at 1800 / 2400 / 3600 s: radar
/// 5.5 / 5.9 / 6.6, loose 5.9 / 5.9 / 6.5, tight 5.8 / 5.8 / 5.9.
pub const DEFAULT_ACCELERATION_TAU_ATMOSPHERE_S: f64 = 2400.0;
/// Default dynamic pressure that bounds "in the atmosphere", Pa: 1 kPa, a
/// fortieth of the default flight's maximum (40.7 kPa at 65 s).
pub const DEFAULT_ATMOSPHERE_Q_PA: f64 = 1e3;
/// Default aerodynamic error per kPa of dynamic pressure, relative to |f|:
/// the default vehicle with its drag coefficient 10 % high decelerates by
/// 0.232 m/s² more at 40.7 kPa (65 s, |f| ≈ 23 m/s²) and by 0.119 m/s² at
/// 10.0 kPa (100 s, |f| 34.4 m/s²): 2.5e-4 to 3.5e-4 of |f| per kPa.
pub const DEFAULT_AERO_SIGMA_REL_PER_KPA: f64 = 3e-4;
/// Default half-width of the inflation window around each discontinuity,
/// s: a receiver may measure between the nominal and the real event (σ up
/// to 3.8 s), so the uncertainty stays open over the whole spread of event
/// times around the event's step (taken at the nominal's instant; a final
/// cutoff's at the window's end, where its watch times the real engine).
pub const DEFAULT_EVENT_WINDOW_S: f64 = 12.0;
/// Default least ballistic coefficient of a coasting upper stage with its
/// payload, kg/m²: a light, draggy one (the default vehicle's third stage
/// with its payload is about 650 kg/m²: 9.4 t over C_D 2.2 × 6.6 m²).
pub const DEFAULT_COAST_BALLISTIC_KGPM2: f64 = 200.0;

/// Default σ of the staging and cutoff instants, s: the largest spread of
/// the default scenario's events (1.3 s strap-on separation, 3.1 s core
/// separation, 3.8 s cutoff; docs/scenario.md).
pub const DEFAULT_EVENT_TIME_SIGMA_S: f64 = 3.8;
/// Default σ by which the window's jerk density lets the acceleration
/// uncertainty grow on every axis, m/s²: about the steady σ of the next
/// stage's deviation (2.5 % of |f| ≈ 0.75 m/s² at upper-stage ignition),
/// which begins at the real event, not at the nominal's. Without it the
/// loose NEES was 26 (100 launches, the step then at the window's end).
pub const DEFAULT_EVENT_ACCELERATION_SIGMA_MPS2: f64 = 1.0;
/// Default RMS over the three axes of the GNSS position bias, m. The slow
/// part (30-s means, constant over a flight) of the simulated receiver's
/// fix errors is 1.61 m, from the broadcast − precise orbit and clock
/// differences of 2020-06-25; the bias each filter sees is that error
/// through its own estimator (tight mode carries the clock from epoch to
/// epoch, which holds the vertical). 1.4 m serves both: 200-launch NEES
/// in docs/scenario.md.
pub const DEFAULT_GNSS_BIAS_SIGMA_M: f64 = 1.4;
/// Default correlation times of the GNSS position bias per SSK axis (x
/// downrange, y up, z across), s: what the real broadcast − precise orbit
/// and clock errors of 2020-06-25 do through a receiver's geometry with an
/// ionosphere residual of ±50 % of Klobuchar's (`benches/gnss_bias/
/// derive.py`; docs/fusion.md, "Session 25" and the session-19 table it
/// cites): 10–20 min
/// horizontally, about an hour vertically, where the ionosphere's residual
/// dominates, and across the plane between the two.
pub const DEFAULT_GNSS_BIAS_TAU_S: [f64; 3] = [900.0, 3600.0, 1800.0];
/// Default per-axis factor of the GNSS bias σ: the same fixes' slow error
/// is 0.86 / 2.20 / 1.48 m on SSK x / y / z (RMS 1.61).
pub const DEFAULT_GNSS_BIAS_AXIS_RATIO: [f64; 3] = [0.53, 1.37, 0.92];

/// The second member of the filter's multiple-model bank
/// ([`ascent_fusion::imm`]): a manoeuvring mode whose deviation
/// acceleration is `noise_scale` times larger and decorrelates in `tau_s`,
/// for flights that depart from the nominal more than the dispersions the
/// process model was built from (docs/fusion.md).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ManoeuvreConfig {
    /// Factor on the σ of the deviation acceleration in the manoeuvring
    /// mode (0: no bank, the process model alone).
    pub noise_scale: f64,
    /// Correlation time of the deviation acceleration in that mode, s.
    pub tau_s: f64,
    /// Mean time spent in the manoeuvring mode before switching back, s.
    pub sojourn_s: f64,
    /// Mean time spent following the nominal before switching, s.
    pub nominal_sojourn_s: f64,
    /// Probability of the manoeuvring mode at lift-off.
    pub initial_probability: f64,
}

impl Default for ManoeuvreConfig {
    fn default() -> Self {
        Self {
            noise_scale: 10.0,
            tau_s: 20.0,
            sojourn_s: 30.0,
            nominal_sojourn_s: 60.0,
            initial_probability: 0.1,
        }
    }
}

/// The third member of the bank: a flight dispersed more than the process
/// model says (another vehicle of the same type: thrust 4–15 %, throttle
/// and steering that change within a stage), at a level between the model
/// as set and the manoeuvring member, and for minutes, not seconds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DispersedConfig {
    /// Factor on the σ of the deviation acceleration (0: no such member).
    pub noise_scale: f64,
    /// Correlation time of the deviation acceleration in this mode, s.
    pub tau_s: f64,
    /// Mean time spent in this mode before switching, s.
    pub sojourn_s: f64,
    /// Probability of this mode at lift-off.
    pub initial_probability: f64,
}

impl Default for DispersedConfig {
    fn default() -> Self {
        Self {
            noise_scale: 3.0,
            tau_s: 200.0,
            sojourn_s: 120.0,
            initial_probability: 0.1,
        }
    }
}

/// The bank's quiet chain ([`ascent_fusion::imm::QuietChain`]): the
/// hypothesis that the flight stays with the process model as set,
/// weighed against the bank's own chain by the measurements
/// (docs/fusion.md, "Session 27").
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct QuietConfig {
    /// Mean time with the model as set in the quiet chain, s (0: no quiet
    /// chain).
    pub nominal_sojourn_s: f64,
    /// Prior probability of the quiet chain at lift-off.
    pub prior: f64,
}

/// The quiet chain's sojourn with the model as set: one departure in five
/// flights of ten minutes (the bank's own chain: one a minute).
pub const QUIET_NOMINAL_SOJOURN_S: f64 = 3000.0;
/// The quiet chain's prior. Measured at 0.1 and 0.5, each with and without
/// a restart at stagings (docs/fusion.md, "Session 27"): at 0.5 radar on
/// real flights of another vehicle trusts the quiet chain too early (mean
/// NEES up to 10 on CRS-10 pairs).
pub const QUIET_PRIOR: f64 = 0.1;

impl Default for QuietConfig {
    fn default() -> Self {
        Self {
            nominal_sojourn_s: QUIET_NOMINAL_SOJOURN_S,
            prior: QUIET_PRIOR,
        }
    }
}

/// Filter tuning. Defaults are the ones the default scenario is validated with
/// (docs/scenario.md says why).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrackConfig {
    /// Report interval of the deviation, s (the paper: 10 s).
    pub report_interval_s: f64,
    /// Correlation time of the deviation acceleration, s.
    pub acceleration_tau_s: f64,
    /// Floor of the steady-state σ of the deviation acceleration on every
    /// axis, m/s² (added in quadrature to the thrust-scaled part; what
    /// remains in coast).
    pub acceleration_sigma_mps2: f64,
    /// σ of the deviation acceleration relative to the nominal specific
    /// force |f|, along the thrust, normal to it in the trajectory plane,
    /// and across the plane: thrust, Isp and mass errors scale the
    /// acceleration; steering errors turn it (docs/scenario.md).
    #[serde(deserialize_with = "exactly")]
    pub acceleration_sigma_rel: [f64; 3],
    /// Correlation time of the deviation acceleration in the atmosphere
    /// (dynamic pressure above `atmosphere_q_pa`), s.
    pub acceleration_tau_atmosphere_s: f64,
    /// Dynamic pressure above which the flight counts as in the
    /// atmosphere, Pa.
    pub atmosphere_q_pa: f64,
    /// σ of the aerodynamic acceleration error per kPa of dynamic pressure,
    /// relative to |f| (a drag-coefficient error).
    pub aero_sigma_rel_per_kpa: f64,
    /// Exponent p of the growth with |f| of the deviation acceleration along
    /// the thrust within a stage (1: thrust errors, 2: mass errors); across
    /// the thrust it grows as |f| (steering errors).
    pub acceleration_scale_exponent: f64,
    /// σ of the instant of each staging and of cutoff, s: the nominal's
    /// acceleration jump J, met δt earlier or later, is a velocity kick
    /// J·δt somewhere in the event's window.
    pub event_time_sigma_s: f64,
    /// σ of the instant of a staging the cutoff watch does not time (all
    /// but a final cutoff), s; its window keeps `event_window_s`'s ratio to
    /// `event_time_sigma_s`. The default is `event_time_sigma_s`'s; real
    /// flights of one vehicle and mission spread more (Falcon 9's MECO at
    /// 143, 155 and 164 s: σ 10.5 s), and 10.5 s made 58 of 70 real pairs'
    /// loose runs meet every goal of issue 16 against 40, but radar
    /// slower to see a contingency (docs/fusion.md, "Session 21").
    pub staging_time_sigma_s: f64,
    /// Within `event_window_s` of a discontinuity where the engines change
    /// (not a mass step alone), a jerk density that lets the acceleration
    /// uncertainty grow by this σ over the window (2w), m/s², whatever τ.
    pub event_acceleration_sigma_mps2: f64,
    /// Half-width of the window around each nominal discontinuity, s.
    pub event_window_s: f64,
    /// Initial σ of the position deviation, m (at lift-off it is known).
    pub initial_sigma_pos_m: f64,
    /// Initial σ of the velocity deviation, m/s.
    pub initial_sigma_vel_mps: f64,
    /// Initial σ of the receiver clock bias, m.
    pub initial_sigma_clock_bias_m: f64,
    /// Initial σ of the receiver clock drift, m/s.
    pub initial_sigma_clock_drift_mps: f64,
    /// Initial σ of the GLONASS − GPS receiver offset, m.
    pub initial_sigma_glonass_offset_m: f64,
    /// Steady-state σ per axis of the GNSS position bias, m (broadcast
    /// orbit and clock errors seen through the geometry).
    pub gnss_bias_sigma_m: f64,
    /// Factor on `gnss_bias_sigma_m` per SSK axis (x downrange, y up, z
    /// across): the fix errors that the bias carries are larger vertically.
    #[serde(deserialize_with = "exactly")]
    pub gnss_bias_axis_ratio: [f64; 3],
    /// Correlation time of the GNSS position bias per SSK axis, s. A
    /// scenario may give one number for all three.
    #[serde(deserialize_with = "one_or_three")]
    pub gnss_bias_tau_s: [f64; 3],
    /// Loose mode: the bias's per-axis shape from the receiver's first fix
    /// (`"receiver"`, the default) or `gnss_bias_axis_ratio`
    /// (`"configured"`, which tight mode always uses: it has no fixes).
    pub gnss_bias_axes: BiasAxes,
    /// The stage-2 test.
    pub gate: GateChoice,
    /// The kinematics of the deviation: `"thrust_following"` (the
    /// default), `"random_walk_acceleration"` (the paper's (b)) or
    /// `"white_acceleration"` ((a): 6 kinematic states).
    pub motion_model: MotionModel,
    /// Under `"white_acceleration"`, the horizon H of the white density
    /// 2σ²H, s (capped at the correlation time τ): how long an
    /// acceleration error is taken to act as one (docs/fusion.md, "Motion
    /// models from the scenario").
    pub white_acceleration_horizon_s: f64,
    /// Model (c): gravity gradient and Earth-rotation terms in the prediction.
    pub gravity_gradient: bool,
    /// Least ballistic coefficient m/(C_D·A) of the coasting vehicle,
    /// kg/m²: on a coast the drag at the *estimate's* height, q/B, is
    /// allowed as acceleration noise (a flight whose coast starts far below
    /// the nominal's meets air the nominal never did). 0: none.
    pub coast_ballistic_kgpm2: f64,
    /// Ballistic coefficient m/(C_D·A) of the impact points' ballistic
    /// flight, kg/m² (`impact_<mode>.csv`, [`ascent_orbit::impact`]): 0 is
    /// vacuum, the IIP of the intact vehicle as range safety computes it
    /// in real time; a value gives the drag of a body that light.
    pub impact_ballistic_kgpm2: f64,
    /// The manoeuvring member of the multiple-model bank.
    pub manoeuvre: ManoeuvreConfig,
    /// The dispersed-flight member of the bank.
    pub dispersed: DispersedConfig,
    /// The bank's quiet chain.
    pub quiet: QuietConfig,
    /// Estimate each channel's measurement noise from its innovations and
    /// scale R where its σ was given more than 3.2× too small
    /// ([`ascent_fusion::noise`]).
    pub adapt_measurement_noise: bool,
    /// How the filter models a radar measurement: `light_time` =
    /// `"two_way"` (the contract's convention, as the simulator measures)
    /// or `"instantaneous"` (the paper's eq. 7); `refraction` = `"none"`
    /// or `"bennett"` (docs/radar.md).
    pub radar_model: ModelOptions,
    /// The lock-out guard on (docs/fusion.md): a precise channel rejected
    /// run after run while it agrees with itself widens P.
    pub lockout_guard: bool,
    /// The guard's rules and inflation.
    pub guard: LockoutGuard,
    /// Test the measurements of one time tag jointly when the prior
    /// dominates them (acquisition, reacquisition after a loss of lock),
    /// excluding the one the others convict ([`ascent_fusion::epoch_test`],
    /// docs/fusion.md); off, each is gated alone, as in the paper.
    pub epoch_test: bool,
    /// Where a truth is known (simulation, `--truth`), also compute the
    /// posterior Cramér–Rao bound of this model along it (docs/fusion.md):
    /// a second covariance recursion: twice the filter's work (a Monte
    /// Carlo, where simulation is most of it, takes 30 % longer).
    pub posterior_bound: bool,
}

impl Default for TrackConfig {
    fn default() -> Self {
        Self {
            report_interval_s: 10.0,
            acceleration_tau_s: DEFAULT_ACCELERATION_TAU_S,
            acceleration_sigma_mps2: DEFAULT_ACCELERATION_FLOOR_MPS2,
            acceleration_sigma_rel: DEFAULT_ACCELERATION_SIGMA_REL,
            acceleration_scale_exponent: DEFAULT_ACCELERATION_SCALE_EXPONENT,
            aero_sigma_rel_per_kpa: DEFAULT_AERO_SIGMA_REL_PER_KPA,
            acceleration_tau_atmosphere_s: DEFAULT_ACCELERATION_TAU_ATMOSPHERE_S,
            atmosphere_q_pa: DEFAULT_ATMOSPHERE_Q_PA,
            event_time_sigma_s: DEFAULT_EVENT_TIME_SIGMA_S,
            staging_time_sigma_s: DEFAULT_EVENT_TIME_SIGMA_S,
            event_acceleration_sigma_mps2: DEFAULT_EVENT_ACCELERATION_SIGMA_MPS2,
            event_window_s: DEFAULT_EVENT_WINDOW_S,
            initial_sigma_pos_m: 5.0,
            initial_sigma_vel_mps: 0.5,
            initial_sigma_clock_bias_m: 3.0e5,
            initial_sigma_clock_drift_mps: 100.0,
            initial_sigma_glonass_offset_m: 50.0,
            gnss_bias_sigma_m: DEFAULT_GNSS_BIAS_SIGMA_M,
            gnss_bias_axis_ratio: DEFAULT_GNSS_BIAS_AXIS_RATIO,
            gnss_bias_tau_s: DEFAULT_GNSS_BIAS_TAU_S,
            gnss_bias_axes: BiasAxes::Receiver,
            gate: GateChoice::Component { k: 3.0 },
            motion_model: MotionModel::default(),
            white_acceleration_horizon_s: DEFAULT_WHITE_ACCELERATION_HORIZON_S,
            gravity_gradient: true,
            coast_ballistic_kgpm2: DEFAULT_COAST_BALLISTIC_KGPM2,
            impact_ballistic_kgpm2: 0.0,
            manoeuvre: ManoeuvreConfig::default(),
            dispersed: DispersedConfig::default(),
            quiet: QuietConfig::default(),
            adapt_measurement_noise: true,
            radar_model: ModelOptions::default(),
            lockout_guard: true,
            guard: LockoutGuard::default(),
            epoch_test: true,
            posterior_bound: false,
        }
    }
}

impl TrackConfig {
    /// The GNSS position bias's three processes, σ on SSK axis k
    /// `gnss_bias_sigma_m · ratio[k]` and τ `gnss_bias_tau_s[k]`.
    pub fn gnss_bias(&self, ratio: [f64; 3]) -> [GaussMarkov; 3] {
        GaussMarkov::axes(self.gnss_bias_sigma_m, ratio, self.gnss_bias_tau_s)
    }

    /// Refuses values their types allow but no run can use: a report
    /// interval below [`crate::tracker::MIN_REPORT_INTERVAL_S`] (1e-9 s
    /// had filled 24 GB), an initial σ that is not positive (a negative
    /// one had been squared), a lock-out guard that cannot fire or fires
    /// on nothing.
    pub fn check(&self) -> Result<(), TrackError> {
        let g = &self.guard;
        let least_s = crate::tracker::MIN_REPORT_INTERVAL_S;
        let positive = [
            ("initial_sigma_pos_m", self.initial_sigma_pos_m),
            ("initial_sigma_vel_mps", self.initial_sigma_vel_mps),
            (
                "initial_sigma_clock_bias_m",
                self.initial_sigma_clock_bias_m,
            ),
            (
                "initial_sigma_clock_drift_mps",
                self.initial_sigma_clock_drift_mps,
            ),
            (
                "initial_sigma_glonass_offset_m",
                self.initial_sigma_glonass_offset_m,
            ),
            ("guard.stall_s", g.stall_s),
        ]
        .map(|(key, v)| (key, v, v > 0.0, "> 0"));
        let counts = [
            ("guard.min_rejections", g.min_rejections as usize),
            ("guard.consecutive", g.consecutive as usize),
            ("guard.quorum", g.quorum),
        ]
        .map(|(key, n)| (key, n as f64, n >= 1, "≥ 1"));
        let others = [
            (
                "report_interval_s",
                self.report_interval_s,
                self.report_interval_s >= least_s,
                "≥ 0.001 s",
            ),
            ("guard.inflation", g.inflation, g.inflation > 1.0, "> 1"),
            (
                "guard.refute_sigma",
                g.refute_sigma,
                g.refute_sigma >= 0.0,
                "≥ 0",
            ),
        ];
        let mut all = others.into_iter().chain(positive).chain(counts);
        match all.find(|(_, v, ok, _)| !(*ok && v.is_finite())) {
            Some((key, value, _, allowed)) => Err(TrackError::Value {
                key,
                value,
                allowed,
            }),
            None => Ok(()),
        }
    }
}

/// An array of exactly `N` numbers: serde's own arrays take the first `N`
/// of a TOML array and leave the rest unread (four values for three had
/// been taken, the last dropped).
fn exactly<'de, D: serde::Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
    let values = Vec::<f64>::deserialize(d)?;
    let found = values.len();
    values
        .try_into()
        .map_err(|_| serde::de::Error::invalid_length(found, &format!("{N} numbers").as_str()))
}

/// One number for all three axes, or three.
fn one_or_three<'de, D: serde::Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum OneOrThree {
        One(f64),
        Three([f64; 3]),
    }
    let value = OneOrThree::deserialize(d).map_err(|_| {
        serde::de::Error::custom("want one time in seconds or three, [x, y, z] on the SSK axes")
    })?;
    Ok(match value {
        OneOrThree::One(v) => [v; 3],
        OneOrThree::Three(v) => v,
    })
}
