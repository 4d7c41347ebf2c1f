//! The epoch's joint test from the tracker's side: a caller holding the
//! measurements of one time tag (a lane's reordering window releases them
//! together) shows them to the tracker before pushing them. When the prior
//! dominates the first measurement of some kind, the filter tests them all
//! jointly ([`ascent_fusion::epoch_test`]) and those it excludes are
//! rejected as they are pushed, with reason `epoch_test`. Everything else
//! about the push is as before; an epoch the prior does not dominate costs
//! a stage-1 peek and a quadratic form per kind (docs/performance.md).

use super::Tracker;
use crate::config::Mode;
use crate::input::{Measurement, Payload};
use crate::stage1::{check_order, check_window};
use ascent_fusion::epoch_test::PRIOR_DOMINANCE;
use ascent_fusion::{ChannelId, Context, Observation};
use std::borrow::Borrow;

/// Fewer measurements than this cannot single one out: two that disagree
/// under a wide prior are equally suspect.
pub const MIN_SCREENED: usize = 3;

/// Kinds of measurement looked at for the prior's dominance (radar,
/// pseudorange, pseudorange rate, fix).
const MAX_KINDS: usize = 4;

impl<const N: usize> Tracker<'_, N> {
    /// Shows the tracker the measurements of one epoch (one time tag, in
    /// the order they will be pushed) before they are pushed; see the
    /// module docs. Measurements at another tag than the first's, of a
    /// kind this mode does not take, or that stage 1 will refuse, are left
    /// out. A caller that pushes without screening gets the paper's
    /// one-at-a-time processing.
    pub fn screen_epoch<T: Borrow<Measurement>>(&mut self, group: &[T]) {
        if !self.setup.config.epoch_test || group.len() < MIN_SCREENED {
            return;
        }
        // The screening predicts the filter to the epoch: its time is
        // tracking's, counted in `timing.process_s` like a push's.
        let started = std::time::Instant::now();
        self.screen_group(group);
        self.busy_s += started.elapsed().as_secs_f64();
    }

    /// The screening itself, once the epoch is worth looking at.
    fn screen_group<T: Borrow<Measurement>>(&mut self, group: &[T]) {
        if !self.any_dominated(group) {
            return;
        }
        let epoch = group[0].borrow().epoch;
        let mut items = std::mem::take(&mut self.screened);
        items.clear();
        items.extend(group.iter().filter_map(|m| self.peek(m.borrow(), epoch)));
        if items.len() >= MIN_SCREENED {
            let t_s = self.setup.nominal.t_s(epoch);
            let ctx = Context {
                nominal: Some(self.setup.nominal),
                layout: &self.layout,
            };
            let dynamics = self
                .tuning
                .dynamics_of(&self.filter, self.setup.nominal, t_s);
            // A filter that cannot predict rejects each measurement itself
            // when it is pushed, with the reason.
            let _ = self.filter.screen_epoch(&items, &ctx, dynamics.as_ref());
        }
        self.screened = items;
    }

    /// Whether the prior dominates the first measurement of some kind in
    /// `group`: measurements of one kind have noises alike, so one of each
    /// kind (radar, pseudorange, rate, fix) tells.
    fn any_dominated<T: Borrow<Measurement>>(&mut self, group: &[T]) -> bool {
        let epoch = group[0].borrow().epoch;
        let mut seen: [&str; MAX_KINDS] = [""; MAX_KINDS];
        let mut n = 0;
        for m in group.iter().map(Borrow::borrow) {
            let kind = m.payload.kind();
            if n == MAX_KINDS {
                break;
            }
            if seen[..n].contains(&kind) {
                continue;
            }
            seen[n] = kind;
            n += 1;
            if self
                .peek(m, epoch)
                .is_some_and(|item| self.dominated(&item))
            {
                return true;
            }
        }
        false
    }

    /// Whether the prior dominates the measurement (the filter predicted
    /// to its epoch, as pushing it would).
    fn dominated(&mut self, (id, obs): &(ChannelId, Observation)) -> bool {
        let t_s = self.setup.nominal.t_s(obs.epoch);
        self.advance_to(t_s, false);
        self.tuning.apply(&mut self.filter, self.setup.nominal, t_s);
        let ctx = Context {
            nominal: Some(self.setup.nominal),
            layout: &self.layout,
        };
        let dynamics = self
            .tuning
            .dynamics_of(&self.filter, self.setup.nominal, t_s);
        self.filter
            .prior_dominance(*id, obs, &ctx, dynamics.as_ref())
            .is_ok_and(|d| d >= PRIOR_DOMINANCE)
    }

    /// The channel and observation `m` will be processed with, if it is at
    /// `epoch`, of a kind this mode takes, and passes stage 1 (checked
    /// without recording anything but a new channel, which pushing it
    /// would make too). A loose-mode fix before the receiver bias took its
    /// shape is left out: its first use reshapes the state.
    fn peek(
        &mut self,
        m: &Measurement,
        epoch: hifitime::Epoch,
    ) -> Option<(ChannelId, Observation)> {
        if m.epoch != epoch || !self.takes(&m.payload) || m.epoch < self.filter.epoch() {
            return None;
        }
        let fix = matches!(&m.payload, Payload::Gnss(g) if g.is_fix());
        if self.mode == Mode::Loose && !self.bias_shaped && fix {
            return None;
        }
        check_window(m.epoch, &self.window).ok()?;
        let key = self.sensors.key(&m.payload).ok()?;
        self.sensors.check(key, &m.payload, m.epoch).ok()?;
        check_order(m.epoch, self.last_epoch.get(&key).copied()).ok()?;
        let id = self
            .channels
            .id(
                key,
                &m.payload,
                &self.sensors,
                &mut self.filter,
                self.setup.config,
            )
            .ok()?;
        Some((id, self.sensors.observation(key, &m.payload, m.epoch)))
    }
}
