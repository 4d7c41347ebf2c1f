//! The posterior Cramér–Rao bound of the filter's own model (Tichavský,
//! Muravchik and Nehorai 1998, the recursive information form), along a
//! known true trajectory.
//!
//! For a process x' = Φx + w, w ~ N(0, Q), observed through z = h(x) + v,
//! v ~ N(0, R), the bound's information J follows
//! J' = (Φ J⁻¹ Φᵀ + Q)⁻¹ + E[Hᵀ R⁻¹ H], H = ∂h/∂x at the true state. Along
//! one true trajectory the expectation is H at that trajectory: the
//! covariance form of the same recursion is the Kalman filter's own
//! predict and update with H taken at the truth and every measurement
//! used. [`Filter::bound_update`] is that step on a filter built for it.

use super::Filter;
use crate::channel::{Context, Linearization, Observation};
use crate::dynamics::Dynamics;
use crate::error::FusionError;
use crate::gate::{ChannelId, RejectReason};
use crate::update::prepare;
use nalgebra::SVector;

impl<const N: usize> Filter<N> {
    /// One step of the posterior Cramér–Rao bound: predicts to the
    /// observation's epoch with the filter's process model (`dynamics`:
    /// model (c), else the closed form), linearizes channel `id` at
    /// `x_true` (the true deviation) and adds the measurement's
    /// information to P, with no gate: the bound is what an estimator
    /// given every measurement could reach. The state is left at
    /// `x_true`, where a process model that reads the estimate (event
    /// timing, coast drag) then looks.
    ///
    /// The bound is of one process model, given every measurement as
    /// the channel states it: a multiple-model bank
    /// ([`Filter::set_models`]) is dropped at the first step, and the
    /// gate, the lock-out guard and the noise adaptation are never asked.
    /// Use a filter built for the bound: its covariance is then the bound.
    pub fn bound_update(
        &mut self,
        id: ChannelId,
        obs: &Observation,
        ctx: &Context<'_>,
        dynamics: Option<&Dynamics>,
        x_true: &SVector<f64, N>,
    ) -> Result<(), RejectReason> {
        let i = id.0;
        if i >= self.slots.len() {
            return Err(RejectReason::UnknownChannel);
        }
        self.bank = None;
        self.advance(obs.epoch, dynamics).map_err(|e| match e {
            FusionError::TimeReversed { filter, .. } => RejectReason::TimeReversed {
                filter_epoch: filter,
            },
            _ => RejectReason::CovarianceNotSpd,
        })?;
        self.x = *x_true;
        let mut lin = Linearization::default();
        self.slots[i]
            .channel
            .linearize(obs, ctx, &self.x, &mut lin)
            .map_err(RejectReason::Channel)?;
        if !super::linearization_is_finite(&lin) {
            return Err(RejectReason::NotFinite);
        }
        let mut x = self.x;
        match lin.dim {
            1 => prepare::<N, 1>(&self.p, &lin)?.apply(&mut x, &mut self.p),
            2 => prepare::<N, 2>(&self.p, &lin)?.apply(&mut x, &mut self.p),
            3 => prepare::<N, 3>(&self.p, &lin)?.apply(&mut x, &mut self.p),
            4..=6 => prepare::<N, 6>(&self.p, &lin)?.apply(&mut x, &mut self.p),
            d => Err(RejectReason::BadDimension(d)),
        }
    }
}
