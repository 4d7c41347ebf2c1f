//! Reading the filter's estimate and statistics, and re-expressing the
//! estimate against another nominal trajectory.

use super::Filter;
use crate::error::FusionError;
use crate::gate::ChannelId;
use crate::guard::Recovery;
use crate::process::ProcessModel;
use crate::state::{BlockModel, StateLayout, POS, VEL};
use crate::stats::ChannelStats;
use ascent_core::nominal::Nominal;
use hifitime::Epoch;
use nalgebra::{SMatrix, SVector, Vector3};

impl<const N: usize> Filter<N> {
    /// The epoch of the current estimate.
    pub fn epoch(&self) -> Epoch {
        self.epoch
    }

    /// The deviation estimate x̂ (real − nominal, SSK).
    pub fn state(&self) -> &SVector<f64, N> {
        &self.x
    }

    /// Its covariance P.
    pub fn covariance(&self) -> &SMatrix<f64, N, N> {
        &self.p
    }

    /// 1σ of each state, √diag P.
    pub fn sigma(&self) -> SVector<f64, N> {
        self.p.diagonal().map(f64::sqrt)
    }

    /// The state layout.
    pub fn layout(&self) -> &StateLayout {
        &self.layout
    }

    /// The process model.
    pub fn model(&self) -> &ProcessModel {
        &self.model
    }

    /// Replaces the process model from now on (e.g. more acceleration noise
    /// around a staging event); it must fit the layout.
    pub fn set_model(&mut self, model: ProcessModel) -> Result<(), FusionError> {
        model.check(&self.layout)?;
        self.model = model;
        Ok(())
    }

    /// Replaces the model of the stationary block `name` (a Gauss–Markov
    /// one) and restarts it at the new model's steady covariance: its
    /// states 0 and uncorrelated with the others. For a sensor's error
    /// whose shape is known only once the sensor reports (a receiver's
    /// bias, shaped as its first fix's covariance); right only while no
    /// measurement has observed the block.
    pub fn restart_block(&mut self, name: &str, model: BlockModel) -> Result<(), FusionError> {
        let refused = FusionError::ModelLayout("no stationary block of that name and size");
        let at = self.layout.block(name).ok_or(refused.clone())?;
        let layout = self
            .layout
            .with_block_model(name, model)
            .ok_or(refused.clone())?;
        layout.check()?;
        self.model.check(&layout)?;
        let block = at..at + model.states();
        let steady = || {
            layout
                .steady_variances()
                .filter(|(i, _)| block.contains(i) && *i < N)
        };
        if steady().count() != model.states() {
            return Err(refused);
        }
        let restart = |x: &mut SVector<f64, N>, p: &mut SMatrix<f64, N, N>| {
            for (i, var) in steady() {
                x[i] = 0.0;
                p.row_mut(i).fill(0.0);
                p.column_mut(i).fill(0.0);
                p[(i, i)] = var;
            }
        };
        let old = self.p;
        if let Some(bank) = &mut self.bank {
            for j in 0..bank.k() {
                restart(&mut bank.x[j], &mut bank.p[j]);
            }
        }
        restart(&mut self.x, &mut self.p);
        if let Some(h) = &mut self.history {
            h.inflate_last(&(self.p - old), &self.p);
        }
        self.layout = layout;
        Ok(())
    }

    /// Number of registered channels.
    pub fn channel_count(&self) -> usize {
        self.slots.len()
    }

    /// The name of channel `id`.
    pub fn channel_name(&self, id: ChannelId) -> Option<&str> {
        self.slots.get(id.0).map(|s| s.channel.name())
    }

    /// The statistics of channel `id`.
    pub fn stats(&self, id: ChannelId) -> Option<&ChannelStats> {
        self.slots.get(id.0).map(|s| &s.stats)
    }

    /// Every firing of the lock-out guard so far, up to
    /// [`crate::guard::MAX_RECOVERY_EVENTS`].
    pub fn recoveries(&self) -> &[Recovery] {
        &self.guard_state.events
    }

    /// Firings of the lock-out guard past
    /// [`crate::guard::MAX_RECOVERY_EVENTS`], counted but not kept.
    pub fn recoveries_dropped(&self) -> u64 {
        self.guard_state.events_dropped
    }

    /// A discrete process step at the current epoch, x ← Φx and
    /// P ← ΦPΦᵀ + Q: an event the continuous model does not hold (a
    /// staging, a change of scale of a state). Unlike [`Filter::reset`] the
    /// guard's windows and the history go on. Q is taken as kinematic
    /// noise: each member of a multiple-model bank takes it times its
    /// noise scale squared. Refused, with the filter
    /// unchanged, when the result is not positive definite or not finite.
    pub fn apply_step(
        &mut self,
        phi: &SMatrix<f64, N, N>,
        q: &SMatrix<f64, N, N>,
    ) -> Result<(), FusionError> {
        let step = |x: &SVector<f64, N>, p: &SMatrix<f64, N, N>, q: &SMatrix<f64, N, N>| {
            let x = phi * x;
            let p = phi * p * phi.transpose() + q;
            let p = (p + p.transpose()) * 0.5;
            if !crate::update::is_spd(&p) || !x.iter().all(|v| v.is_finite()) {
                return Err(FusionError::NotSpd("process step covariance"));
            }
            Ok((x, p))
        };
        let (x, p) = match &mut self.bank {
            Some(bank) => {
                let (mut xs, mut ps) = (bank.x, bank.p);
                for j in 0..bank.k() {
                    let s = bank.config.variants[j].noise_scale;
                    (xs[j], ps[j]) = step(&bank.x[j], &(bank.p[j]), &(q * (s * s)))?;
                }
                (bank.x, bank.p) = (xs, ps);
                bank.combined()
            }
            None => step(&self.x, &self.p, q)?,
        };
        self.x = x;
        self.p = p;
        let epoch = self.epoch;
        if let Some(h) = &mut self.history {
            h.push_predicted(epoch, phi, &x, &p);
        }
        Ok(())
    }

    /// Restarts the estimate at `epoch` with `x` and `p` (e.g. from a first
    /// fix, or by an operator); channels, statistics and guard events stay,
    /// the guard's windows restart. A recorded history restarts too (no
    /// smoothing across a reset): take it first with
    /// [`Filter::take_history`] to keep it, or widen P with
    /// [`Filter::widen`], which keeps it.
    pub fn reset(
        &mut self,
        epoch: Epoch,
        x: SVector<f64, N>,
        p: SMatrix<f64, N, N>,
    ) -> Result<(), FusionError> {
        self.restart(epoch, x, p)?;
        if let Some(h) = &mut self.history {
            h.clear();
            h.push_predicted(epoch, &SMatrix::identity(), &self.x, &self.p);
        }
        Ok(())
    }

    /// As [`Filter::reset`] at the current epoch and state, with the
    /// covariance `p` (a prior the data contradict, widened): a recorded
    /// history goes on, `p` − P entering it as process noise at this epoch
    /// (as the guard's inflation), so the smoother runs across it.
    pub fn widen(&mut self, p: SMatrix<f64, N, N>) -> Result<(), FusionError> {
        let before = self.p;
        self.restart(self.epoch, self.x, p)?;
        if let Some(h) = &mut self.history {
            h.inflate_last(&(self.p - before), &self.p);
        }
        Ok(())
    }

    /// Replaces the estimate at the current epoch by `x` and `p` the caller
    /// formed from it (at acquisition, the mixture of two explanations of a
    /// measurement the prior contradicted); channels and statistics stay,
    /// the guard's windows restart, a bank's members restart at it with
    /// their lift-off weights (as at [`Filter::widen`]), and a recorded
    /// history takes them as this epoch's filtered estimate, so the
    /// smoother runs across it.
    /// Refused, with the filter unchanged, when `p` is not positive definite
    /// or either is not finite.
    pub fn replace_estimate(
        &mut self,
        x: SVector<f64, N>,
        p: SMatrix<f64, N, N>,
    ) -> Result<(), FusionError> {
        self.restart(self.epoch, x, p)?;
        if let Some(h) = &mut self.history {
            h.set_filtered(&self.x, &self.p);
        }
        Ok(())
    }

    /// The common part of a reset: checks, estimate, bank, guard windows.
    fn restart(
        &mut self,
        epoch: Epoch,
        x: SVector<f64, N>,
        p: SMatrix<f64, N, N>,
    ) -> Result<(), FusionError> {
        let p = (p + p.transpose()) * 0.5;
        if !crate::update::is_spd(&p) || !x.iter().all(|v| v.is_finite()) {
            return Err(FusionError::NotSpd("reset covariance"));
        }
        if epoch < self.epoch {
            return Err(FusionError::TimeReversed {
                filter: self.epoch,
                asked: epoch,
            });
        }
        self.epoch = epoch;
        self.x = x;
        self.p = p;
        if let Some(bank) = &mut self.bank {
            bank.reset(&x, &p);
        }
        self.guard_state.restart(epoch);
        for s in &mut self.slots {
            s.look = None;
            s.run.end();
        }
        Ok(())
    }

    /// Re-expresses the deviation against a new nominal table without
    /// losing the estimate: x_new = x_old + nominal_old(t) − nominal_new(t)
    /// for position, velocity and (if carried) acceleration, in SSK; P is
    /// unchanged (the tables are exact). Both tables must share the launch
    /// frame and cover the filter's epoch.
    pub fn swap_nominal(&mut self, old: &Nominal, new: &Nominal) -> Result<(), FusionError> {
        let t_s = old.t_s(self.epoch);
        if old.site().geodetic != new.site().geodetic
            || old.site().azimuth_rad != new.site().azimuth_rad
        {
            return Err(FusionError::Nominal {
                t_s,
                reason: "the two nominals have different launch frames".into(),
            });
        }
        let outside = |e: ascent_core::nominal::OutsideNominal| FusionError::Nominal {
            t_s,
            reason: e.to_string(),
        };
        let (r0, v0, a0) = old.state_ssk(t_s).map_err(outside)?;
        let (r1, v1, a1) = new.state_ssk(new.t_s(self.epoch)).map_err(outside)?;
        let mut dx = SVector::<f64, N>::zeros();
        put3(&mut dx, POS, &(r0 - r1));
        put3(&mut dx, VEL, &(v0 - v1));
        if let Some(acc) = self.layout.acc() {
            put3(&mut dx, acc, &(a0 - a1));
        }
        self.shift_state(&dx);
        Ok(())
    }

    /// Adds a known `dx` to the estimate (and to every member of a bank),
    /// P unchanged: a deterministic change the model does not hold, such as
    /// an engine cutoff the estimate says has happened. A recorded history
    /// shifts with it, as at a nominal swap.
    pub fn shift_state(&mut self, dx: &SVector<f64, N>) {
        self.x += dx;
        if let Some(bank) = &mut self.bank {
            bank.x.iter_mut().for_each(|x| *x += dx);
        }
        if let Some(h) = &mut self.history {
            h.shift_last(dx);
        }
    }
}

fn put3<const N: usize>(x: &mut SVector<f64, N>, at: usize, v: &Vector3<f64>) {
    for (k, value) in v.iter().enumerate() {
        if let Some(e) = x.get_mut(at + k) {
            *e = *value;
        }
    }
}
