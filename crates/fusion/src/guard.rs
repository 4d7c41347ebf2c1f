//! The lock-out guard: a filter that has drifted away from the truth
//! (an unmodelled manoeuvre, a too-optimistic Q) rejects every measurement
//! by its own too-small covariance and would never recover. The guard
//! detects that and re-opens the gates.
//!
//! # The rule
//!
//! First, a channel's rejections since its last use that one step of the
//! acceleration explains (a staging off the nominal's time) are taken as
//! that step: the estimate moves, P grows by the fit's covariance, and the
//! rejected measurement is gated again (`acceleration_step`; the step
//! test in `crate::filter`, rule [`RecoveryRule::Step`]).
//!
//! Otherwise gate rejections (not channel failures) are counted since the
//! last used measurement. The filter is judged to have drifted, rather
//! than a sensor to have failed, when either
//!
//! 1. **stall**: no measurement of any channel has been used for
//!    `stall_s` seconds while at least `min_rejections` were rejected by the
//!    gate (every channel disagrees with the filter); or
//! 2. **agreement**: at least `quorum` distinct channels are each in a run
//!    of at least `consecutive` gate rejections (independent sensors that
//!    agree with each other and not with the filter), unless the channels
//!    not in runs refute them: the correction their last rejections ask
//!    for together would have made the others' last used measurements fit
//!    worse (Σ ((ε − H δx)² − ε²) / σ², ε the residual each update left)
//!    by more than the runs disagree with the filter (Σ (ν / σ)²) and more
//!    than `refute_sigma`²; or
//! 3. **unrefuted**: one channel is in a run of `consecutive` rejections
//!    that agree among themselves (successive innovations within 3σ of
//!    each other), and other channels were used within `stall_s` but they
//!    could not have seen the correction it asks for: that shift of the
//!    state would make their last measurements fit worse by no more than
//!    `refute_sigma`², in σ of each and together (Σ ((ε − H δx)² − ε²) /
//!    σ²; a shift towards what they measured counts against none). A
//!    precise receiver rejected by a filter that radar alone cannot check
//!    is believed; a channel whose bias the others would have seen is not.
//!
//! A single channel in a long run of rejections that the others refute is
//! the channel's fault: the guard does not act (the run is visible in its
//! [`crate::stats::ChannelStats::consecutive_rejections`]).
//!
//! When the rule fires, P is multiplied by `inflation` (a fading reset that
//! keeps the correlations and the estimate), the event is counted, the runs
//! and the stall window restart, and the measurement that tripped the rule
//! is gated again against the inflated covariance and used if it passes.
//! If the filter is still off, the rule fires again after another window,
//! so P grows geometrically until the measurements are re-admitted: the
//! filter cannot stay locked out.

use crate::gate::ChannelId;
use hifitime::Epoch;
use serde::{Deserialize, Serialize};

/// Parameters of the lock-out guard.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LockoutGuard {
    /// Stall rule: seconds without a used measurement.
    pub stall_s: f64,
    /// Stall rule: gate rejections needed within that time.
    pub min_rejections: u32,
    /// Agreement rule: run length of consecutive rejections per channel.
    pub consecutive: u32,
    /// Agreement rule: channels that must be in such a run at once.
    pub quorum: usize,
    /// Factor applied to P when the guard fires (> 1).
    pub inflation: f64,
    /// Unrefuted and agreement rules: how far, in σ of the other channels'
    /// last used measurements taken together (√Σ (H δx / σ)²), the
    /// correction must move them to refute the rejected channels (0: the
    /// unrefuted rule is off and the agreement rule is never refuted).
    #[serde(default = "default_refute_sigma")]
    pub refute_sigma: f64,
    /// Before the rules above: a run of rejections that one step of the
    /// acceleration explains is taken as that step (the state shifted, P
    /// grown by the fit's covariance; `crate::filter` step test).
    #[serde(default = "default_acceleration_step")]
    pub acceleration_step: bool,
}

/// On: a staging off the nominal's time is a step, not a lock-out.
fn default_acceleration_step() -> bool {
    true
}

/// A shift beyond 3σ of a used measurement is one its channel would have
/// rejected.
fn default_refute_sigma() -> f64 {
    3.0
}

impl Default for LockoutGuard {
    /// 10 s (the paper's output latency), 5 rejections; 5 in a row on 2
    /// channels, or 5 unrefuted ones on one (3σ); P × 100 (σ × 10).
    fn default() -> Self {
        Self {
            stall_s: 10.0,
            min_rejections: 5,
            consecutive: 5,
            quorum: 2,
            inflation: 100.0,
            refute_sigma: default_refute_sigma(),
            acceleration_step: default_acceleration_step(),
        }
    }
}

/// One firing of the guard.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Recovery {
    /// When it fired.
    pub epoch: Epoch,
    /// Which rule fired.
    pub rule: RecoveryRule,
    /// The channel whose rejection tripped it.
    pub channel: ChannelId,
}

/// The rule that fired.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RecoveryRule {
    /// No measurement used for `stall_s`.
    Stall,
    /// `quorum` channels in runs of `consecutive` rejections.
    Agreement,
    /// One channel's agreeing rejections that no other channel refutes.
    Unrefuted,
    /// A run of rejections that one step of the acceleration explains:
    /// the filter took the step.
    Step,
}

impl RecoveryRule {
    /// The rule's name in files: `stall`, `agreement`, `unrefuted`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Stall => "stall",
            Self::Agreement => "agreement",
            Self::Unrefuted => "unrefuted",
            Self::Step => "step",
        }
    }
}

/// Most guard firings a filter keeps in [`crate::Filter::recoveries`]
/// (4 MB of them): past it they are counted, not kept, so a run that
/// locks out again and again does not grow without bound. Each channel's
/// statistics and each measurement's record count every one.
pub const MAX_RECOVERY_EVENTS: usize = 100_000;

/// The guard's running state inside a filter.
#[derive(Debug, Clone)]
pub(crate) struct GuardState {
    /// Start of the stall window: the last use, or the last recovery.
    window_start: Epoch,
    rejections_in_window: u32,
    /// Per channel: current run of gate rejections since the last recovery.
    runs: Vec<u32>,
    /// Every firing, in order (allocates only when the guard fires), up
    /// to [`MAX_RECOVERY_EVENTS`].
    pub(crate) events: Vec<Recovery>,
    /// Firings past [`MAX_RECOVERY_EVENTS`], counted only.
    pub(crate) events_dropped: u64,
}

impl GuardState {
    pub(crate) fn new(epoch: Epoch) -> Self {
        Self {
            window_start: epoch,
            rejections_in_window: 0,
            runs: Vec::new(),
            events: Vec::new(),
            events_dropped: 0,
        }
    }

    pub(crate) fn add_channel(&mut self) {
        self.runs.push(0);
    }

    /// Restarts the windows and runs (after a reset of the estimate).
    pub(crate) fn restart(&mut self, epoch: Epoch) {
        self.window_start = epoch;
        self.rejections_in_window = 0;
        self.runs.iter_mut().for_each(|r| *r = 0);
    }

    /// Records a used measurement.
    pub(crate) fn used(&mut self, channel: usize, epoch: Epoch) {
        self.window_start = epoch;
        self.rejections_in_window = 0;
        if let Some(r) = self.runs.get_mut(channel) {
            *r = 0;
        }
    }

    /// The channels in a run of `consecutive` gate rejections once one more
    /// of `channel` is counted: the agreement rule's quorum.
    pub(crate) fn in_runs<'a>(
        &'a self,
        cfg: &'a LockoutGuard,
        channel: usize,
    ) -> impl Iterator<Item = usize> + Clone + 'a {
        self.runs
            .iter()
            .enumerate()
            .filter(move |(j, r)| **r + u32::from(*j == channel) >= cfg.consecutive)
            .map(|(j, _)| j)
    }

    /// Records a gate rejection and says whether the guard fires
    /// (`unrefuted`: the third rule's condition holds for this channel;
    /// `agreement_refuted`: the channels not in runs refute the quorum).
    pub(crate) fn rejected(
        &mut self,
        cfg: &LockoutGuard,
        channel: usize,
        epoch: Epoch,
        unrefuted: bool,
        agreement_refuted: bool,
    ) -> Option<RecoveryRule> {
        self.rejections_in_window += 1;
        if let Some(r) = self.runs.get_mut(channel) {
            *r += 1;
        }
        let stalled = (epoch - self.window_start).to_seconds() >= cfg.stall_s
            && self.rejections_in_window >= cfg.min_rejections;
        let agreeing = self.runs.iter().filter(|&&r| r >= cfg.consecutive).count();
        let rule = if stalled {
            RecoveryRule::Stall
        } else if cfg.quorum > 0 && agreeing >= cfg.quorum && !agreement_refuted {
            RecoveryRule::Agreement
        } else if unrefuted {
            RecoveryRule::Unrefuted
        } else {
            return None;
        };
        self.fired(rule, channel, epoch);
        Some(rule)
    }

    /// Records a firing of `rule` tripped by `channel` at `epoch`; the
    /// windows and runs restart.
    pub(crate) fn fired(&mut self, rule: RecoveryRule, channel: usize, epoch: Epoch) {
        self.window_start = epoch;
        self.rejections_in_window = 0;
        self.runs.iter_mut().for_each(|r| *r = 0);
        if self.events.len() < MAX_RECOVERY_EVENTS {
            self.events.push(Recovery {
                epoch,
                rule,
                channel: ChannelId(channel),
            });
        } else {
            self.events_dropped += 1;
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn firings_past_the_limit_are_counted_not_kept() {
        let t0 = Epoch::from_gregorian_utc_at_midnight(2020, 6, 25);
        let mut g = GuardState::new(t0);
        g.add_channel();
        let cfg = LockoutGuard::default();
        let extra = 5;
        for k in 0..MAX_RECOVERY_EVENTS + extra {
            let t = t0 + hifitime::Duration::from_seconds(k as f64);
            assert!(g.rejected(&cfg, 0, t, true, false).is_some());
        }
        assert_eq!(g.events.len(), MAX_RECOVERY_EVENTS);
        assert_eq!(g.events_dropped, extra as u64);
    }
}
