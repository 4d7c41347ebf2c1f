//! The posterior Cramér–Rao bound (Tichavský, Muravchik and Nehorai 1998)
//! along the true flight, where a truth is known (`[filter]
//! posterior_bound`).
//!
//! The bound is that of the filter's own stochastic model: its process
//! model (the nominal-following member alone, without the
//! multiple-model bank), its event schedule and its measurement σ. A
//! second filter runs beside the tracker's and takes every measurement
//! the tracker's filter was offered, except the injected gross errors:
//! no gate, no lock-out guard, no noise adaptation, each channel
//! linearized at the true state ([`ascent_fusion::Filter::bound_update`]).
//! Its stagings are timed as the tracker's filter armed them (from the
//! truth, a staging off the nominal's time reads as tens of m/s² and would
//! widen every window to its limit); the coast drag and the cutoff watch
//! read the truth. A measurement whose channel cannot be formed at the
//! truth is left out and counted (`Consistency::bound_skipped`); a bound
//! whose covariance fails ends, its report rows empty from then on.
//!
//! What it says: the filter's σ above the bound is what gating, the bank
//! and linearizing at the estimate cost; its RMS error above its σ is
//! inconsistency. The truth does not follow this model (the simulator's
//! dispersions are its own, a real flight's are not modelled at all), so
//! an error below the bound means the model allows more motion than the
//! flight had, not a broken bound. Over a Monte Carlo the mean of the
//! per-flight bounds is the bound with E[Hᵀ R⁻¹ H] taken per flight; the
//! flights' geometries differ by kilometres over hundreds, so this is the
//! bound of the whole ensemble to well within the spread of the runs.

use crate::channels::{Channels, Sensors};
use crate::config::{ManoeuvreConfig, TrackConfig};
use crate::input::Measurement;
use crate::report::deviation_row_of;
use crate::setup::Setup;
use crate::swap::carry_across;
use crate::tuning::Tuning;
use crate::TrackError;
use ascent_core::nominal::Nominal;
use ascent_fusion::ChannelKey;
use ascent_fusion::{Context, Filter, RejectReason, StateLayout};
use hifitime::Duration;
use nalgebra::{SVector, Vector3};

/// The bound's own filter, channels and schedule.
pub(crate) struct Bound<const N: usize> {
    filter: Filter<N>,
    channels: Channels,
    tuning: Tuning,
    config: TrackConfig,
    layout: StateLayout,
    /// Measurements left out: their channel could not form them at the truth.
    skipped: usize,
    /// The recursion failed (a covariance not positive definite): no more
    /// bound from then on.
    ended: bool,
}

/// The tracker's configuration as one model: no bank, no guard, no noise
/// adaptation (each would make the recursion depend on the innovations).
fn one_model(config: &TrackConfig) -> TrackConfig {
    TrackConfig {
        manoeuvre: ManoeuvreConfig {
            noise_scale: 0.0,
            ..config.manoeuvre
        },
        adapt_measurement_noise: false,
        lockout_guard: false,
        ..*config
    }
}

impl<const N: usize> Bound<N> {
    /// The bound for a run, when the set-up asks for it and has a truth.
    pub(crate) fn new(setup: &Setup<'_>, layout: StateLayout) -> Result<Option<Self>, TrackError> {
        if !setup.config.posterior_bound || setup.truth.is_none() {
            return Ok(None);
        }
        let config = one_model(setup.config);
        let tuning = Tuning::new(&config, setup.nominal).following();
        let mut filter = tuning.initial_filter::<N>(layout, setup.nominal)?;
        let mut channels = Channels::default();
        channels.add_initial(&mut filter, &Sensors::of(setup), &config)?;
        Ok(Some(Self {
            filter,
            channels,
            tuning,
            config,
            layout,
            skipped: 0,
            ended: false,
        }))
    }

    /// Measurements the bound left out so far.
    pub(crate) fn skipped(&self) -> usize {
        self.skipped
    }

    /// The tracker's GNSS bias took the shape `ratio`: the bound's takes it too.
    pub(crate) fn shape_bias(&mut self, ratio: [f64; 3]) {
        if crate::bias_shape::shape(&mut self.filter, &self.config, ratio) {
            self.layout = *self.filter.layout();
        }
    }

    /// Adds measurement `m` (channel `key`, at `t_s` of `setup.nominal`),
    /// linearized at the truth. One the model cannot form at the truth is
    /// left out (the tracker's filter, at nearly the same state, records
    /// why it could not use it either).
    pub(crate) fn update(
        &mut self,
        setup: &Setup<'_>,
        schedule: &Tuning,
        sensors: &Sensors<'_>,
        key: ChannelKey,
        m: &Measurement,
        t_s: f64,
    ) {
        let (Some(truth), nominal) = (setup.truth, setup.nominal) else {
            return;
        };
        if self.ended {
            return;
        }
        let made = (self.channels).id(key, &m.payload, sensors, &mut self.filter, &self.config);
        let Ok(id) = made else {
            self.skipped += 1;
            return;
        };
        let obs = sensors.observation(key, &m.payload, m.epoch);
        self.tuning.adopt_event_timing(schedule);
        self.tuning.apply(&mut self.filter, nominal, t_s);
        let Some((x_true, dynamics)) = self.true_state(nominal, truth, t_s) else {
            self.skipped += 1;
            return;
        };
        let ctx = Context {
            nominal: Some(nominal),
            layout: &self.layout,
        };
        match self
            .filter
            .bound_update(id, &obs, &ctx, dynamics.as_ref(), &x_true)
        {
            Ok(()) => {}
            Err(RejectReason::CovarianceNotSpd | RejectReason::TimeReversed { .. }) => {
                self.ended = true;
            }
            Err(_) => self.skipped += 1,
        }
    }

    /// The filter's state with the deviation part (position, velocity,
    /// acceleration) replaced by the truth's at `t_s`, and model (c)'s
    /// terms about the true deviation. The acceleration state is what the
    /// model does not explain: with model (c), (G − [ω×]²)δr − 2[ω×]δv is
    /// the model's, not the state's.
    fn true_state(
        &self,
        nominal: &Nominal,
        truth: &Nominal,
        t_s: f64,
    ) -> Option<(SVector<f64, N>, Option<ascent_fusion::Dynamics>)> {
        let (n, t) = (nominal.state_at_s(t_s).ok()?, truth.state_at_s(t_s).ok()?);
        let ssk = nominal.ssk();
        let dr = ssk.vector_from_ecef(&(t.r_ecef_m - n.r_ecef_m));
        let dv = ssk.vector_from_ecef(&(t.v_ecef_mps - n.v_ecef_mps));
        let dynamics = self.tuning.dynamics(nominal, t_s, &dr);
        let explained = dynamics.as_ref().map_or_else(Vector3::zeros, |d| {
            let w = d.omega_ssk_radps;
            d.gravity_gradient_ssk * dr - w.cross(&w.cross(&dr)) - 2.0 * w.cross(&dv)
        });
        let da = ssk.vector_from_ecef(&(t.a_ecef_mps2 - n.a_ecef_mps2)) - explained;
        let mut x = *self.filter.state();
        let mut put = |at: usize, v: &Vector3<f64>| {
            for k in 0..3 {
                if let Some(e) = x.get_mut(at + k) {
                    *e = v[k];
                }
            }
        };
        put(0, &dr);
        put(3, &dv);
        if let Some(acc) = self.layout.acc() {
            put(acc, &da);
        }
        Some((x, dynamics))
    }

    /// Moves the bound on to `t_s` (never back) on the tracker's
    /// `schedule`; false once the bound has ended.
    fn reach(&mut self, nominal: &Nominal, schedule: &Tuning, t_s: f64) -> bool {
        let epoch = nominal.liftoff() + Duration::from_seconds(t_s);
        if !self.ended && epoch > self.filter.epoch() {
            self.tuning.adopt_event_timing(schedule);
            self.ended = self.tuning.predict(&mut self.filter, nominal, t_s).is_err();
        }
        !self.ended
    }

    /// √ of the bound per NSSK axis at report time `t_s`: (x, y, z) m,
    /// (vx, vy, vz) m/s.
    pub(crate) fn sigma_at(
        &mut self,
        nominal: &Nominal,
        schedule: &Tuning,
        t_s: f64,
    ) -> Option<[f64; 6]> {
        if !self.reach(nominal, schedule, t_s) {
            return None;
        }
        let x = self.filter.state().fixed_rows::<6>(0).into_owned();
        let p = self
            .filter
            .covariance()
            .fixed_view::<6, 6>(0, 0)
            .into_owned();
        let r = deviation_row_of(&x, &p, nominal, None, t_s).ok()?;
        Some([r.sx_m, r.sy_m, r.sz_m, r.svx_mps, r.svy_mps, r.svz_mps])
    }

    /// √trace of the bound's position (m) and velocity (m/s) blocks at the
    /// orbit epoch `t_s`.
    pub(crate) fn cutoff_sigma(
        &mut self,
        nominal: &Nominal,
        schedule: &Tuning,
        t_s: f64,
    ) -> (Option<f64>, Option<f64>) {
        if !self.reach(nominal, schedule, t_s) {
            return (None, None);
        }
        let p = self.filter.covariance();
        let trace = |at: usize| {
            (0..3)
                .map(|k| p[(at + k, at + k)])
                .sum::<f64>()
                .max(0.0)
                .sqrt()
        };
        (Some(trace(0)), Some(trace(3)))
    }

    /// Carries the bound across a swap of tables, as the tracker's filter
    /// (`schedule`: the tracker's on the old table); on an error it ends.
    pub(crate) fn swap(
        &mut self,
        old: &Nominal,
        new: &Nominal,
        schedule: &Tuning,
        t_s: f64,
    ) -> Result<(), String> {
        if self.ended {
            return Err("it had ended before".into());
        }
        self.tuning.adopt_event_timing(schedule);
        let carried = carry_across(&mut self.filter, &mut self.tuning, old, new, t_s);
        self.ended = carried.is_err();
        carried.map(|_| ())
    }
}
