//! The filter's process model over the flight.
//!
//! - The deviation acceleration is a Gauss–Markov process whose covariance
//!   follows the nominal specific force f: thrust, Isp and mass errors
//!   scale the acceleration (σ along f), steering errors turn it (σ normal
//!   to f in the trajectory plane, and across it), each a fraction of |f|
//!   (`acceleration_sigma_rel`), with a floor for coast. The state belongs
//!   to the thrust: it turns with f, and within a stage grows as |f|^p
//!   along f (`acceleration_scale_exponent`) and as |f| across it; its τ is
//!   shorter in the atmosphere (`acceleration_tau_atmosphere_s`).
//! - A drag-coefficient error (`aero_sigma_rel_per_kpa`) changes the
//!   acceleration as the q·|f| profile does: a jerk density along the
//!   velocity.
//! - At each discontinuity of the nominal (staging, cutoff) the real event
//!   comes δt earlier or later (σ `event_time_sigma_s`): until it has come
//!   the deviation acceleration along the nominal's jump J is 0 or ±J, a
//!   velocity kick J·δt at an unknown instant. Over the ±w window it is
//!   white velocity noise along J of total variance J·Jᵀ·σ_t², with a jerk
//!   density on every axis on top where the engines change (across a mass
//!   step their deviation carries over). At the nominal's instant the
//!   acceleration deviation of the next stage starts afresh, so that the
//!   window's data teach the filter the next stage (a final cutoff's step
//!   waits for the window's end, where its watch times the real engine).
//! - Model (c)'s gravity-gradient and Earth-rotation terms.

use crate::config::{Mode, MotionModel, TrackConfig};
use crate::cutoff::{CutoffState, CutoffWatch};
use crate::forces::{aero_rate, aero_total_change, dynamic_pressure_pa, specific_force_ssk};
use crate::TrackError;
use ascent_core::atmosphere::air;
use ascent_core::earth::WGS84;
use ascent_core::geodetic::Geodetic;
use ascent_core::gravity::gradient_j2;
use ascent_core::nominal::Nominal;
use ascent_fusion::{
    ClockModel, Dynamics, Filter, Kinematics, ModelVariant, MultipleModel, ProcessModel,
    QuietChain, StateLayout,
};
use ascent_gnss::{blocks, System};
use hifitime::Duration;
use nalgebra::{Matrix3, Rotation3, SMatrix, SVector, Vector3};

#[path = "tuning_cutoff.rs"]
mod cutoff_watch;

/// The acceleration covariance is re-set when f has moved this much
/// (relative to |f|) since it was last set: a few dozen changes per flight.
const SHAPE_UPDATE_REL: f64 = 0.02;
/// Coast drag below this is none, m/s² (a tenth of the default floor).
const DRAG_FLOOR_MPS2: f64 = 1e-7;
/// The model is re-set when the coast drag σ has changed by this factor
/// (ln 2: a doubling).
const DRAG_UPDATE_LN: f64 = std::f64::consts::LN_2;
/// Neither of the bank's chains falls below this probability: a flight
/// that has followed one for minutes may still turn out the other's.
const QUIET_CHAIN_FLOOR: f64 = 1e-3;
/// Offset either side of a discontinuity to read the two arcs, s.
const EVENT_SIDE_S: f64 = 1e-6;

/// A discontinuity whose jump is at least this share of the larger |f| on
/// either side changes the engines (a staging, a cutoff, an ignition);
/// below it only the mass steps (a fairing jettisoned), and the thrust's
/// deviation carries over.
const STAGING_JUMP_REL: f64 = 0.2;
/// Most a staging's window may widen by ([`Tuning::arm_event`]), × the
/// configured one.
const MAX_WINDOW_WIDENING: f64 = 3.0;

/// One discontinuity of the nominal.
#[derive(Debug, Clone, Copy)]
struct Event {
    t_s: f64,
    /// Acceleration after − before, SSK, m/s².
    jump_ssk_mps2: Vector3<f64>,
    /// σ of the real event's instant, s.
    sigma_t_s: f64,
    /// Half-width of its window, s.
    window_s: f64,
    /// σ_t and half-width before the estimate widened them.
    base_sigma_t_s: f64,
    base_window_s: f64,
    /// Whether σ_t and the window are set from the estimate.
    armed: bool,
    /// Whether the engines change here ([`STAGING_JUMP_REL`]).
    staging: bool,
}

/// The process-model schedule of a run.
#[derive(Debug, Clone)]
pub struct Tuning {
    config: TrackConfig,
    /// ∫ |d/dt σ_aero| dt over the nominal, m/s²: how far a drag error can
    /// move the acceleration, there and back, through the atmosphere.
    aero_jerk_mps2: f64,
    events: Vec<Event>,
    next_event: usize,
    /// (the event whose window it is in, in the atmosphere, f in SSK) of
    /// the model last set.
    current: Option<(Option<usize>, bool, Vector3<f64>)>,
    /// The step end last looked at: measurements of one epoch share it, so
    /// the specific force is evaluated once per epoch, not per measurement.
    checked_s: Option<f64>,
    /// The watch on the real engine cutoff (the nominal's last event).
    cutoff: Option<CutoffWatch>,
    /// σ of the drag at the estimate's height on a coast, m/s², as last
    /// set in the model.
    coast_drag_mps2: f64,
    /// Whether a staging's timing is armed from this schedule's own filter
    /// (off for the posterior bound's, which takes the tracker's).
    arms_itself: bool,
}

impl Tuning {
    /// The schedule for a nominal's discontinuities.
    pub fn new(config: &TrackConfig, nominal: &Nominal) -> Self {
        let mut events = nominal
            .discontinuities_s()
            .into_iter()
            .filter_map(|t_s| {
                let before = nominal.state_ssk(t_s - EVENT_SIDE_S).ok()?.2;
                let after = nominal.state_ssk(t_s).ok()?.2;
                let f_before = specific_force_ssk(nominal, t_s - EVENT_SIDE_S)?.norm();
                let f_after = specific_force_ssk(nominal, t_s)?.norm();
                Some(Event {
                    t_s,
                    staging: (after - before).norm() >= STAGING_JUMP_REL * f_before.max(f_after),
                    jump_ssk_mps2: after - before,
                    sigma_t_s: config.event_time_sigma_s,
                    window_s: config.event_window_s.max(0.0),
                    base_sigma_t_s: config.event_time_sigma_s,
                    base_window_s: config.event_window_s.max(0.0),
                    armed: false,
                })
            })
            .collect::<Vec<_>>();
        let cutoff = events.last().and_then(|e: &Event| {
            let before = specific_force_ssk(nominal, e.t_s - EVENT_SIDE_S)?;
            CutoffWatch::new(nominal, e.t_s, before)
        });
        let unwatched = events.len() - usize::from(cutoff.is_some());
        for e in events.iter_mut().take(unwatched) {
            e.base_sigma_t_s = config.staging_time_sigma_s;
            e.sigma_t_s = config.staging_time_sigma_s;
            if config.event_time_sigma_s > 0.0 {
                e.window_s *= config.staging_time_sigma_s / config.event_time_sigma_s;
            }
            e.base_window_s = e.window_s;
        }
        Self {
            aero_jerk_mps2: aero_total_change(nominal, config.aero_sigma_rel_per_kpa),
            config: *config,
            events,
            next_event: 0,
            current: None,
            checked_s: None,
            cutoff,
            coast_drag_mps2: 0.0,
            arms_itself: true,
        }
    }

    /// The schedule of a table swapped in at `t_s`
    /// ([`crate::swap`]): its events up to then count as passed (the swap
    /// says the vehicle is on this table now) and its cutoff watch starts
    /// afresh; the coast's drag level carries over.
    pub fn swapped(&self, nominal: &Nominal, t_s: f64) -> Self {
        let mut next = Self::new(&self.config, nominal);
        next.next_event = next.events.iter().take_while(|e| e.t_s <= t_s).count();
        next.coast_drag_mps2 = self.coast_drag_mps2;
        next.arms_itself = self.arms_itself;
        next
    }

    /// This schedule, timing its stagings only as another schedule of the
    /// same table armed them ([`Tuning::adopt_event_timing`]), never from
    /// its own filter.
    pub(crate) fn following(mut self) -> Self {
        self.arms_itself = false;
        self
    }

    /// Whether event `i` is the nominal's cutoff taken exactly at its time.
    fn exact(&self, i: usize) -> bool {
        i + 1 == self.events.len() && self.cutoff.is_some_and(|c| c.exact())
    }

    /// The specific force the deviation acceleration scales with: the
    /// nominal's, or its last powered one while the real engine burns on
    /// past the nominal's cutoff.
    fn force_ssk(&self, nominal: &Nominal, t_s: f64) -> Option<Vector3<f64>> {
        match self.cutoff {
            Some(c) if c.state == CutoffState::BurningLate => Some(c.burning_on_ssk(t_s)),
            _ => specific_force_ssk(nominal, t_s),
        }
    }

    /// Steady-state covariance of the deviation acceleration at `t_s`, SSK.
    fn acceleration_cov(&self, nominal: &Nominal, t_s: f64) -> Matrix3<f64> {
        let floor = self.floor_mps2().powi(2) * Matrix3::identity();
        let Some(f) = self.force_ssk(nominal, t_s) else {
            return floor;
        };
        let along = f.try_normalize(1e-9).unwrap_or_else(Vector3::y);
        let across = Vector3::z();
        let normal = across
            .cross(&along)
            .try_normalize(1e-9)
            .unwrap_or_else(Vector3::x);
        let [k_along, k_normal, k_across] = self.config.acceleration_sigma_rel;
        let f2 = f.norm_squared();
        let part = |k: f64, u: &Vector3<f64>| u * u.transpose() * (k * k * f2);
        floor + part(k_along, &along) + part(k_normal, &normal) + part(k_across, &across)
    }

    fn model(
        &self,
        nominal: &Nominal,
        t_s: f64,
        near: Option<usize>,
        in_air: bool,
    ) -> ProcessModel {
        // In the atmosphere drag and back-pressure errors, which follow the
        // dynamic pressure and not the thrust, make the deviation change
        // faster.
        let tau_s = if in_air {
            self.config.acceleration_tau_atmosphere_s
        } else {
            self.config.acceleration_tau_s
        };
        let mut shape = self.acceleration_cov(nominal, t_s);
        let mut velocity_noise = Matrix3::zeros();
        // The event's acceleration noise in a model without acceleration
        // states: white, of the density that leaves the velocity the spread
        // a jerk density d gives over the window T, d·T³/3 (σ_e² T²/3 in
        // all), added to the velocity noise.
        let white = self.config.motion_model == MotionModel::WhiteAcceleration;
        let horizon_s = tau_s.min(self.config.white_acceleration_horizon_s.max(0.0));
        if let Some(e) = near.and_then(|i| self.events.get(i)) {
            let two_w = 2.0 * e.window_s;
            // A jerk density that lets the acceleration uncertainty grow by
            // σ_e² over the window, whatever τ (Q_c = 2·shape/τ). Only where
            // the engines change: across a mass step their deviation
            // carries over (`follow_force`), and nothing new begins.
            let sigma_e = if e.staging {
                self.config.event_acceleration_sigma_mps2
            } else {
                0.0
            };
            let density = sigma_e.powi(2) / two_w;
            if white {
                velocity_noise += density * two_w * two_w / 3.0 * Matrix3::identity();
            } else {
                shape += density * tau_s / 2.0 * Matrix3::identity();
            }
            // Until the real event has come, the deviation acceleration along
            // the jump J is 0 or ±J: a velocity kick J·δt at an unknown
            // instant in the window, taken as white velocity noise along J
            // whose variance over the window is J·Jᵀ·σ_t².
            let j = e.jump_ssk_mps2;
            velocity_noise += j * j.transpose() * (e.sigma_t_s.powi(2) / two_w);
        }
        // A drag-coefficient error is a random constant b times the known
        // profile g = k·q·|f|: its acceleration changes as b·ġ. Taken as a
        // jerk density along the velocity, |ġ|·∫|ġ|dt (the variance of the
        // change it has built up by the end of the atmosphere is then
        // (∫|ġ|dt)², a constant b's).
        // Without acceleration states the jerk acts over the horizon H:
        // white acceleration of density d·H²/3 (d·H³/3 of velocity variance
        // by H, as the jerk gives).
        if let Some((rate, back)) = aero_rate(nominal, t_s, self.config.aero_sigma_rel_per_kpa) {
            let density = rate.abs() * self.aero_jerk_mps2;
            let jerk = back * back.transpose() * density;
            if white {
                velocity_noise += jerk * (horizon_s * horizon_s / 3.0);
            } else {
                shape += jerk * (tau_s / 2.0);
            }
        }
        // Unit σ: the shape carries the covariance (m²/s⁴); a white
        // acceleration takes the density 2σ²H.
        let mut model = ProcessModel::new(match self.config.motion_model {
            MotionModel::ThrustFollowing => Kinematics::GaussMarkovAcceleration {
                tau_s,
                sigma_mps2: 1.0,
            },
            MotionModel::RandomWalkAcceleration => Kinematics::RandomWalkAcceleration {
                q_m2ps5: 2.0 / tau_s,
            },
            MotionModel::WhiteAcceleration => Kinematics::WhiteAcceleration {
                q_m2ps3: 2.0 * horizon_s,
            },
        });
        model.velocity_noise_ssk_m2ps3 = rows(&velocity_noise);
        model.acceleration_shape_ssk = rows(&shape);
        model.acceleration_floor_mps2 = self.floor_mps2();
        model
    }

    /// The acceleration σ every axis keeps whatever the thrust: the
    /// gravity model's, and on a coast the drag at the estimate's height.
    fn floor_mps2(&self) -> f64 {
        self.config
            .acceleration_sigma_mps2
            .hypot(self.coast_drag_mps2)
    }

    /// The drag σ q/B at the estimate's height and speed while the nominal
    /// coasts (`f`, the force the model follows, below coasting level; 0
    /// under thrust, where the aerodynamic terms hold).
    fn coast_drag<const N: usize>(
        &self,
        filter: &Filter<N>,
        nominal: &Nominal,
        t_s: f64,
        f: &Vector3<f64>,
    ) -> f64 {
        let b = self.config.coast_ballistic_kgpm2;
        if b <= 0.0 || f.norm() >= crate::cutoff::COAST_MPS2 {
            return 0.0;
        }
        crate::report::ecef_estimate(filter, nominal, t_s).map_or(0.0, |(r, v, _)| {
            let alt_m = Geodetic::altitude_m(&r, &WGS84);
            0.5 * air(alt_m).density_kgpm3 * v.norm_squared() / b
        })
    }

    /// Leaving the air on a coast the drag's part of the deviation
    /// acceleration fades with q: x_a and its covariance are scaled by
    /// `ratio` (< 1) of the floors after and before.
    fn fade_drag<const N: usize>(&self, filter: &mut Filter<N>, ratio: f64) {
        let Some(a) = filter.layout().acc() else {
            return;
        };
        if !(ratio < 1.0 && ratio > 0.0) {
            return;
        }
        let mut phi = SMatrix::<f64, N, N>::identity();
        set_block(&mut phi, a, ratio);
        let _ = filter.apply_step(&phi, &SMatrix::zeros());
    }

    /// Whether the nominal is in the atmosphere at `t_s` (dynamic pressure
    /// above `atmosphere_q_pa`).
    fn in_air(&self, nominal: &Nominal, t_s: f64) -> bool {
        dynamic_pressure_pa(nominal, t_s).is_some_and(|q| q > self.config.atmosphere_q_pa)
    }

    /// The event whose window holds `t_s`, by index.
    fn event_near(&self, t_s: f64) -> Option<usize> {
        if self.config.event_window_s <= 0.0 {
            return None;
        }
        self.events.iter().enumerate().position(|(i, e)| {
            !self.exact(i) && e.window_s > 0.0 && (t_s - e.t_s).abs() <= e.window_s
        })
    }

    /// Whether `t_s` lies in an event's window, where the model carries
    /// the event's timing uncertainty.
    pub fn in_window(&self, t_s: f64) -> bool {
        self.event_near(t_s).is_some()
    }

    /// Takes the event at `t_s` (within 1 ms) at exactly that time, with no
    /// window: a hypothesis that says when it happens (a contingency
    /// table's branch in a bank of tables). Returns whether there was one.
    pub fn take_exactly(&mut self, t_s: f64) -> bool {
        let Some(e) = self.events.iter_mut().find(|e| (e.t_s - t_s).abs() < 1e-3) else {
            return false;
        };
        e.window_s = 0.0;
        e.sigma_t_s = 0.0;
        e.armed = true;
        true
    }

    /// Takes the event timing `other` (the same table's schedule) has
    /// armed from its estimate: the posterior bound's schedule times the
    /// events as the tracker's filter does, not from the truth (whose
    /// acceleration across a staging off the nominal's would widen every
    /// window to its limit).
    pub(crate) fn adopt_event_timing(&mut self, other: &Tuning) {
        for (mine, theirs) in self.events.iter_mut().zip(&other.events) {
            if theirs.armed && !mine.armed && (mine.t_s - theirs.t_s).abs() < 1e-9 {
                mine.sigma_t_s = theirs.sigma_t_s;
                mine.window_s = theirs.window_s;
                mine.armed = true;
            }
        }
    }

    /// Prepares the filter for a step that ends at `t_s`: crosses the
    /// events before it (predicting to each and applying its jump) and sets
    /// the model for the step.
    pub fn apply<const N: usize>(&mut self, filter: &mut Filter<N>, nominal: &Nominal, t_s: f64) {
        self.watch_cutoff(filter, nominal);
        self.arm_event(filter, nominal);
        while let Some(e) = self.events.get(self.next_event).copied() {
            // The step is taken at the nominal's instant: from there the
            // model follows the next stage, and the window keeps the
            // uncertainty open over the spread of real event times around
            // it (taken at the window's end instead, the step threw away
            // what the window's data had taught the filter of the next
            // stage: on two real Falcon 9 flights with the same SES, a
            // 4.4 m/s velocity error 16 s after it). The final cutoff
            // keeps the step at its window's end (its watch times the real
            // engine against it), or at its exact time once known to be
            // off the window.
            let exact = self.exact(self.next_event);
            let watched = self.cutoff.is_some() && self.next_event + 1 == self.events.len();
            let settled_s = e.t_s + if watched && !exact { e.window_s } else { 0.0 };
            if settled_s > t_s {
                break;
            }
            self.next_event += 1;
            let at = nominal.liftoff() + Duration::from_seconds(settled_s);
            if at < filter.epoch() {
                continue;
            }
            self.set_model(filter, nominal, settled_s - EVENT_SIDE_S);
            let predicted = match self.dynamics_of(filter, nominal, settled_s) {
                Some(d) => filter.predict_to_with(at, &d),
                None => filter.predict_to(at),
            };
            if predicted.is_ok() {
                if exact {
                    self.nominal_cutoff(filter);
                } else {
                    self.jump(filter, nominal, &e, settled_s);
                }
            }
        }
        self.set_model(filter, nominal, t_s);
    }

    fn set_model<const N: usize>(&mut self, filter: &mut Filter<N>, nominal: &Nominal, t_s: f64) {
        if self.current.is_some() && self.checked_s == Some(t_s) {
            return;
        }
        self.checked_s = Some(t_s);
        let near = self.event_near(t_s);
        let in_air = self.in_air(nominal, t_s);
        // While the real engine burns on past the nominal's cutoff, its
        // growing force is what the deviation acceleration follows.
        let f = self.force_ssk(nominal, t_s).unwrap_or_else(Vector3::zeros);
        let drag = self.coast_drag(filter, nominal, t_s, &f);
        let drag_moved = (drag.max(DRAG_FLOOR_MPS2) / self.coast_drag_mps2.max(DRAG_FLOOR_MPS2))
            .ln()
            .abs()
            > DRAG_UPDATE_LN;
        if drag_moved {
            let before = self.floor_mps2();
            self.coast_drag_mps2 = drag;
            self.fade_drag(filter, self.floor_mps2() / before);
        }
        let stale = drag_moved
            || match self.current {
                Some((was_near, was_in_air, was_f)) => {
                    was_near != near
                        || was_in_air != in_air
                        || (f - was_f).norm() > SHAPE_UPDATE_REL * was_f.norm().max(1e-9)
                }
                None => true,
            };
        if !stale {
            return;
        }
        // Within an event window the acceleration is the event's, not a
        // fraction of f: no rescaling there.
        if let Some((None, _, was_f)) = self.current {
            if near.is_none() {
                self.follow_force(filter, &was_f, &f);
            }
        }
        // The model always fits the layout it was built for.
        if filter
            .set_model(self.model(nominal, t_s, near, in_air))
            .is_ok()
        {
            self.current = Some((near, in_air, f));
        }
    }

    /// Sets the next staging's timing σ from the estimate, before its
    /// widest window would open. A stage burns out when its propellant is
    /// gone, so a thrust δF/F off the nominal's moves the burnout by about
    /// δF/F of the burn: σ_t = max(configured, r·t_e), r the estimated
    /// deviation acceleration along f over |f| (its value and σ in
    /// quadrature), t_e the event's time from lift-off. The window keeps
    /// its configured ratio to σ_t (at most [`MAX_WINDOW_WIDENING`] ×, and
    /// never past the next event's window). The last event, the cutoff,
    /// comes on energy: the cutoff watch has it.
    fn arm_event<const N: usize>(&mut self, filter: &Filter<N>, nominal: &Nominal) {
        let last = self.events.len().saturating_sub(1);
        let i = self.next_event;
        let (Some(e), Some(acc)) = (self.events.get(i).copied(), filter.layout().acc()) else {
            return;
        };
        let widest_s = e.base_window_s * MAX_WINDOW_WIDENING;
        let t = nominal.t_s(filter.epoch());
        let off =
            !self.arms_itself || e.armed || !e.staging || i >= last || e.base_sigma_t_s <= 0.0;
        if off || t < e.t_s - widest_s {
            return;
        }
        let Some(f) = specific_force_ssk(nominal, t).filter(|f| f.norm() > 0.0) else {
            return;
        };
        let along = f / f.norm();
        let x = filter.state();
        let p = filter.covariance();
        let x_along: f64 = (0..3).map(|k| x[acc + k] * along[k]).sum();
        let var_along: f64 = (0..3)
            .flat_map(|a| (0..3).map(move |b| (a, b)))
            .map(|(a, b)| along[a] * p[(acc + a, acc + b)] * along[b])
            .sum();
        let rel = (x_along * x_along + var_along.max(0.0)).sqrt() / f.norm();
        let sigma_t_s = (rel * e.t_s).max(e.base_sigma_t_s);
        let mut widen = (sigma_t_s / e.base_sigma_t_s).min(MAX_WINDOW_WIDENING);
        let w = e.base_window_s;
        // An event that follows within this one's window is the same
        // sequence (MECO and the ignition a short coast later, on the
        // flight computer's timer): it shifts with it, so it takes the
        // same widening (CRS-14's MECO and SES came 21 s after CRS-9's).
        if let Some(next) = self.events.get_mut(i + 1) {
            if !next.armed && next.t_s - e.t_s <= w * widen {
                next.sigma_t_s = next.sigma_t_s.max(next.base_sigma_t_s * widen);
                next.window_s = next.window_s.max(next.base_window_s * widen);
                next.armed = true;
            }
        }
        // Events are crossed in order: a window may not outlast the next
        // event's.
        if let Some(next) = self.events.get(i + 1).filter(|_| w > 0.0) {
            widen = widen.min((next.t_s + next.window_s - e.t_s) / w).max(1.0);
        }
        if let Some(ev) = self.events.get_mut(i) {
            ev.sigma_t_s = e.base_sigma_t_s * widen;
            ev.window_s = w * widen;
            ev.armed = true;
        }
    }

    /// The event's discrete step at `settled_s` (see [`Self::apply`]): the acceleration
    /// deviation of the next stage starts afresh (x_a ← 0, its covariance
    /// the next stage's). Across a mass step the engines' deviation goes
    /// on, scaled as f is.
    fn jump<const N: usize>(
        &mut self,
        filter: &mut Filter<N>,
        nominal: &Nominal,
        e: &Event,
        settled_s: f64,
    ) {
        if !e.staging {
            let side = |t: f64| specific_force_ssk(nominal, t).unwrap_or_else(Vector3::zeros);
            self.follow_force(filter, &side(e.t_s - EVENT_SIDE_S), &side(e.t_s));
            self.current = None;
            return;
        }
        let mut phi = SMatrix::<f64, N, N>::identity();
        let mut q = SMatrix::<f64, N, N>::zeros();
        if let Some(a) = filter.layout().acc() {
            set_block(&mut phi, a, 0.0);
            add_block(&mut q, a, &self.acceleration_cov(nominal, settled_s));
        }
        // A jump that would not keep P positive definite is not taken.
        let _ = filter.apply_step(&phi, &q);
        self.current = None;
    }

    /// The acceleration deviation belongs to the thrust: a thrust error
    /// scales it with |f|, a mass error δm with |f|² (δa/a = −δm/m, and
    /// m ∝ 1/|f| at constant thrust), and it turns with f as the vehicle
    /// pitches over. When f moves from `from` to `to` within a stage the
    /// acceleration state and its covariance are turned with f and scaled
    /// by (|to|/|from|)^p.
    fn follow_force<const N: usize>(
        &self,
        filter: &mut Filter<N>,
        from: &Vector3<f64>,
        to: &Vector3<f64>,
    ) {
        let Some(a) = filter.layout().acc() else {
            return;
        };
        let (f0, f1) = (from.norm(), to.norm());
        if !(f0 > 0.0 && f1 > 0.0) {
            return;
        }
        let turn =
            Rotation3::rotation_between(from, to).map_or_else(Matrix3::identity, |r| *r.matrix());
        // Along f the deviation grows as |f|^p; across it (a steering
        // error, a fixed angle) as |f|.
        let ratio = f1 / f0;
        let along = from / f0;
        let keep_along = along * along.transpose();
        let exponent = if self.follows_force_itself() {
            1.0
        } else {
            self.config.acceleration_scale_exponent
        };
        let grow = keep_along * ratio.powf(exponent) + (Matrix3::identity() - keep_along) * ratio;
        let m = turn * grow;
        let mut phi = SMatrix::<f64, N, N>::identity();
        for i in 0..3 {
            for j in 0..3 {
                if let Some(e) = phi.get_mut((a + i, a + j)) {
                    *e = m[(i, j)];
                }
            }
        }
        let _ = filter.apply_step(&phi, &SMatrix::zeros());
    }

    /// Predicts `filter` to `t_s` of `nominal` under this schedule: the
    /// events before it crossed ([`Tuning::apply`]), then the step with
    /// model (c) when enabled.
    pub fn predict<const N: usize>(
        &mut self,
        filter: &mut Filter<N>,
        nominal: &Nominal,
        t_s: f64,
    ) -> Result<(), ascent_fusion::FusionError> {
        self.apply(filter, nominal, t_s);
        let epoch = nominal.liftoff() + Duration::from_seconds(t_s);
        match self.dynamics_of(filter, nominal, t_s) {
            Some(dynamics) => filter.predict_to_with(epoch, &dynamics),
            None => filter.predict_to(epoch),
        }
    }

    /// Model (c)'s terms at `t_s` for a vehicle `deviation_ssk_m` off the
    /// nominal, when enabled. The gradient (point mass and J2) is taken
    /// halfway along the deviation, where G δr equals the gravity difference
    /// g(r + δr) − g(r) to second order in δr: at the nominal itself a
    /// coasting deviation of kilometres would leave 1e-5 m/s² unmodelled.
    pub fn dynamics(
        &self,
        nominal: &Nominal,
        t_s: f64,
        deviation_ssk_m: &Vector3<f64>,
    ) -> Option<Dynamics> {
        if !self.config.gravity_gradient {
            return None;
        }
        let state = nominal.state_at_s(t_s).ok()?;
        let c = nominal.ssk().local_from_ecef();
        let midpoint_ecef_m = state.r_ecef_m + c.transpose() * deviation_ssk_m * 0.5;
        Some(Dynamics {
            gravity_gradient_ssk: c * gradient_j2(&midpoint_ecef_m, &WGS84) * c.transpose(),
            omega_ssk_radps: nominal.ssk().vector_from_ecef(&WGS84.omega_ecef_radps()),
        })
    }

    /// [`Self::dynamics`] for `filter`'s estimated deviation.
    pub fn dynamics_of<const N: usize>(
        &self,
        filter: &Filter<N>,
        nominal: &Nominal,
        t_s: f64,
    ) -> Option<Dynamics> {
        let deviation_ssk_m = filter.state().fixed_rows::<3>(0).into_owned();
        self.dynamics(nominal, t_s, &deviation_ssk_m)
    }

    /// The filter at lift-off: zero deviation, the configured initial σ.
    pub fn initial_filter<const N: usize>(
        &self,
        layout: StateLayout,
        nominal: &Nominal,
    ) -> Result<Filter<N>, TrackError> {
        let liftoff = nominal.liftoff();
        let c = &self.config;
        let acc0 = self.acceleration_cov(nominal, 0.0);
        let mut p0 = SMatrix::<f64, N, N>::zeros();
        for k in 0..3 {
            p0[(k, k)] = c.initial_sigma_pos_m.powi(2);
            p0[(k + 3, k + 3)] = c.initial_sigma_vel_mps.powi(2);
            if let Some(a) = layout.acc() {
                for j in 0..3 {
                    p0[(a + k, a + j)] = acc0[(k, j)];
                }
            }
        }
        let mut set = |index: Option<usize>, sigma: f64| {
            if let Some(i) = index.filter(|&i| i < N) {
                p0[(i, i)] = sigma * sigma;
            }
        };
        let clock = layout.block(blocks::CLOCK);
        set(clock, c.initial_sigma_clock_bias_m);
        set(clock.map(|i| i + 1), c.initial_sigma_clock_drift_mps);
        // Every inter-system offset starts from the one prior σ the
        // configuration has (named for GLONASS, the first of them).
        for system in [System::Glonass, System::Galileo] {
            let offset = blocks::offset_name(system).and_then(|n| layout.block(n));
            set(offset, c.initial_sigma_glonass_offset_m);
        }
        // The bias starts at its steady σ per axis, from the same processes
        // the layout's block runs.
        let bias = layout.block(blocks::POSITION_BIAS);
        for (k, axis) in c.gnss_bias(c.gnss_bias_axis_ratio).iter().enumerate() {
            set(bias.map(|b| b + k), axis.sigma);
        }
        let model = self.model(
            nominal,
            0.0,
            self.event_near(0.0),
            self.in_air(nominal, 0.0),
        );
        let mut filter = Filter::new(layout, model, liftoff, SVector::zeros(), p0)?;
        filter.set_guard(self.config.lockout_guard.then_some(self.config.guard));
        if let Some(models) = self.bank() {
            filter.set_models(models)?;
        }
        filter.set_noise_adaptation(
            self.config
                .adapt_measurement_noise
                .then(ascent_fusion::NoiseAdaptation::default),
        );
        Ok(filter)
    }

    /// The multiple-model bank: the process model, the dispersed flight and
    /// the manoeuvring mode (none when the manoeuvre's noise scale is 0; no
    /// dispersed member when its scale is 0, no quiet chain when its
    /// sojourn is 0). Only 0 turns a part off: a negative or NaN value
    /// builds it, for the bank's check to refuse.
    fn bank(&self) -> Option<MultipleModel> {
        let m = &self.config.manoeuvre;
        let d = &self.config.dispersed;
        (m.noise_scale != 0.0).then(|| {
            let dispersed = (d.noise_scale != 0.0).then_some(ModelVariant {
                noise_scale: d.noise_scale,
                tau_s: Some(d.tau_s),
                sojourn_s: d.sojourn_s,
                initial_probability: d.initial_probability,
            });
            let p0 = m.initial_probability + dispersed.map_or(0.0, |v| v.initial_probability);
            let mut members = vec![
                ModelVariant::base(m.nominal_sojourn_s, 1.0 - p0),
                ModelVariant {
                    noise_scale: m.noise_scale,
                    tau_s: Some(m.tau_s),
                    sojourn_s: m.sojourn_s,
                    initial_probability: m.initial_probability,
                },
            ];
            members.extend(dispersed);
            let mut bank = MultipleModel::new(members);
            let quiet = &self.config.quiet;
            bank.quiet = (quiet.nominal_sojourn_s != 0.0).then_some(QuietChain {
                nominal_sojourn_s: quiet.nominal_sojourn_s,
                prior: quiet.prior,
                floor: QUIET_CHAIN_FLOOR,
            });
            bank
        })
    }
}

/// A 3×3 matrix as the rows the process model takes.
fn rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

/// Sets the diagonal of the 3×3 block at (`at`, `at`) to `v`.
fn set_block<const N: usize>(m: &mut SMatrix<f64, N, N>, at: usize, v: f64) {
    for i in at..at + 3 {
        if let Some(e) = m.get_mut((i, i)) {
            *e = v;
        }
    }
}

/// Adds a 3×3 block at (`at`, `at`) when it fits.
fn add_block<const N: usize>(p: &mut SMatrix<f64, N, N>, at: usize, block: &Matrix3<f64>) {
    for i in 0..3 {
        for j in 0..3 {
            if let Some(v) = p.get_mut((at + i, at + j)) {
                *v += block[(i, j)];
            }
        }
    }
}

/// The state layout of `mode`: radar carries position, velocity and
/// acceleration (9 states; 6 without acceleration under
/// [`MotionModel::WhiteAcceleration`]); loose adds the GNSS position bias
/// (12); tight the receiver clock, the GLONASS − GPS offset, a Galileo −
/// GPS offset when `systems` has Galileo, and the bias (15 or 16).
pub fn state_layout(mode: Mode, config: &TrackConfig, systems: &[System]) -> StateLayout {
    let bias = blocks::position_bias(config.gnss_bias(config.gnss_bias_axis_ratio));
    let kinematic = match config.motion_model {
        MotionModel::WhiteAcceleration => StateLayout::PV,
        _ => StateLayout::PVA,
    };
    match mode {
        Mode::Radar => kinematic,
        Mode::Loose => blocks::loose(kinematic, bias),
        Mode::Tight => blocks::tight(
            kinematic,
            ClockModel::tcxo(),
            &tight_systems(systems),
            blocks::OFFSET_Q_M2PS,
            bias,
        ),
    }
}

/// The systems tight mode carries offsets for: GLONASS always (a filter
/// told GPS only keeps it unobserved, as before Galileo), Galileo when
/// tracked.
fn tight_systems(systems: &[System]) -> Vec<System> {
    let mut out = vec![System::Gps, System::Glonass];
    if systems.contains(&System::Galileo) {
        out.push(System::Galileo);
    }
    out
}
