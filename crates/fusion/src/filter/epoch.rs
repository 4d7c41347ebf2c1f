//! The filter's side of the epoch's joint test ([`crate::epoch_test`]):
//! the caller, which knows which measurements share an epoch, asks whether
//! the prior dominates one of them and, if so, hands the filter the whole
//! epoch; the measurements the test excludes are then rejected as the
//! caller processes them, one at a time as always.

use super::{linearization_is_finite, Filter};
use crate::channel::{Context, Linearization, Observation};
use crate::dynamics::Dynamics;
use crate::epoch_test::{joint_test, prior_dominance, EpochVerdict, MAX_EPOCH_EXCLUSIONS};
use crate::error::FusionError;
use crate::gate::{ChannelId, RejectReason};
use hifitime::Epoch;

/// The exclusions of the epoch last tested, until the filter leaves it.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Excluded {
    epoch: Option<Epoch>,
    /// (channel, its share, the threshold) for the first `len`.
    items: [(usize, f64, f64); MAX_EPOCH_EXCLUSIONS],
    len: usize,
}

impl Excluded {
    /// The reason to reject channel `i`'s measurement at `epoch`, if the
    /// test excluded it (each exclusion is used once).
    pub(super) fn take(&mut self, i: usize, epoch: Epoch) -> Option<RejectReason> {
        if self.epoch != Some(epoch) {
            return None;
        }
        let k = self.items[..self.len].iter().position(|e| e.0 == i)?;
        let (_, statistic, threshold) = self.items[k];
        self.items.copy_within(k + 1..self.len, k);
        self.len -= 1;
        Some(RejectReason::EpochTest {
            statistic,
            threshold,
        })
    }
}

impl<const N: usize> Filter<N> {
    /// Predicts to `obs.epoch` and returns how far the prior dominates
    /// the measurement: max over its rows of (H P Hᵀ)_rr / R_rr, compared
    /// by callers with [`crate::epoch_test::PRIOR_DOMINANCE`]. H and R are
    /// those of the channel's last used measurement when it has one (its
    /// geometry of a second, or of a loss of lock, ago: no model to
    /// evaluate), else the measurement's own. Nothing but the prediction
    /// (which processing the measurement would make too) changes.
    pub fn prior_dominance(
        &mut self,
        id: ChannelId,
        obs: &Observation,
        ctx: &Context<'_>,
        dynamics: Option<&Dynamics>,
    ) -> Result<f64, RejectReason> {
        self.advance_for(obs.epoch, dynamics)?;
        let slot = self.slots.get(id.0).ok_or(RejectReason::UnknownChannel)?;
        if let Some(look) = &slot.look {
            return Ok(look.prior_dominance(&self.p));
        }
        let lin = self.linearize_prior(id, obs, ctx)?;
        Ok(prior_dominance(&self.p, &lin))
    }

    /// The joint test of one epoch's measurements at the prior
    /// ([`crate::epoch_test`]); those it excludes are rejected with
    /// [`RejectReason::EpochTest`] when they are processed at this epoch.
    /// Items at another epoch than the first's, and those whose channel
    /// cannot linearize, are left out of the test (processing them will
    /// say why). Indices in the verdict are into `items`.
    pub fn screen_epoch(
        &mut self,
        items: &[(ChannelId, Observation)],
        ctx: &Context<'_>,
        dynamics: Option<&Dynamics>,
    ) -> Result<EpochVerdict, RejectReason> {
        let Some(epoch) = items.first().map(|(_, o)| o.epoch) else {
            return Ok(EpochVerdict::default());
        };
        self.advance_for(epoch, dynamics)?;
        let (mut lins, mut index) = (Vec::new(), Vec::new());
        for (k, (id, obs)) in items.iter().enumerate() {
            if obs.epoch != epoch {
                continue;
            }
            if let Ok(lin) = self.linearize_prior(*id, obs, ctx) {
                lins.push(lin);
                index.push(k);
            }
        }
        let mut verdict = joint_test(&self.p, &lins);
        self.excluded = Excluded {
            epoch: Some(epoch),
            ..Excluded::default()
        };
        for e in &mut verdict.excluded {
            e.index = index[e.index];
            let slot = &mut self.excluded.items[self.excluded.len];
            *slot = (items[e.index].0 .0, e.statistic, e.threshold);
            self.excluded.len += 1;
        }
        Ok(verdict)
    }

    /// Predicts to `epoch`, with the failure as a measurement's reason.
    pub(super) fn advance_for(
        &mut self,
        epoch: Epoch,
        dynamics: Option<&Dynamics>,
    ) -> Result<(), RejectReason> {
        self.advance(epoch, dynamics).map_err(|e| match e {
            FusionError::TimeReversed { filter, .. } => RejectReason::TimeReversed {
                filter_epoch: filter,
            },
            _ => RejectReason::CovarianceNotSpd,
        })
    }

    /// Channel `id`'s linearization at the estimate, with the noise the
    /// filter would use, recording nothing.
    fn linearize_prior(
        &self,
        id: ChannelId,
        obs: &Observation,
        ctx: &Context<'_>,
    ) -> Result<Linearization<N>, RejectReason> {
        let slot = self.slots.get(id.0).ok_or(RejectReason::UnknownChannel)?;
        let mut lin = Linearization::default();
        slot.channel
            .linearize(obs, ctx, &self.x, &mut lin)
            .map_err(RejectReason::Channel)?;
        if !(1..=crate::channel::MAX_OBS_DIM).contains(&lin.dim) {
            return Err(RejectReason::BadDimension(lin.dim));
        }
        if !linearization_is_finite(&lin) {
            return Err(RejectReason::NotFinite);
        }
        if self.noise.is_some() {
            slot.noise.apply(&mut lin);
        }
        Ok(lin)
    }
}
