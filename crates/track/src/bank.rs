//! A bank of nominal tables: the planned flight and its contingency
//! tables tracked side by side, the data choosing the table the vehicle
//! flies (the automatic form of [`crate::swap`]).
//!
//! Each table has its own tracker, all fed the same measurements; none
//! is told of the others, so each stays the filter of its own hypothesis
//! (a multiple-model bank without interaction, Magill 1965). Every
//! measurement that each tracker took to its filter multiplies each
//! table's probability by that tracker's predictive likelihood of it
//! (`Disposition::log_likelihood`: its IMM's ε-contaminated mixture, so a
//! gross error weighs little against any table, while the innovations a
//! wrong table keeps making add up). A floor keeps a discarded table able
//! to come back. The table in use changes when another one's probability
//! passes [`BankConfig::switch_probability`]; before a contingency its
//! table equals the nominal, the likelihoods are equal, and the prior
//! keeps the nominal in use.

use crate::any::AnyTracker;
use crate::config::Mode;
use crate::input::Measurement;
use crate::output::TrackOutput;
use crate::records::MeasurementRecord;
use crate::setup::Setup;
use crate::TrackError;
use ascent_core::nominal::Nominal;
use serde::{Deserialize, Serialize};

/// How the bank weighs its tables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BankConfig {
    /// Prior probability of each table but the first (the nominal) at
    /// lift-off; `None`: all tables equally probable.
    pub prior_alternative: Option<f64>,
    /// No table's probability falls below this, so that one discarded can
    /// still be chosen later.
    pub probability_floor: f64,
    /// A table becomes the one in use once its probability has stayed
    /// above this for `confirm_s`.
    pub switch_probability: f64,
    /// How long, s of flight time, a table must stay above
    /// `switch_probability` before it is taken: a decision to change
    /// tables is not made on one second's misprediction of one tracker.
    pub confirm_s: f64,
}

impl Default for BankConfig {
    /// Equal priors (the bank holds the tables the user thinks possible;
    /// the nominal is in use until the data say otherwise), floor 10⁻⁶
    /// (ln 10⁶ ≈ 14 nats to come back: a few σ of innovations for some
    /// seconds), switch at 95 % (19:1 from the data alone) held for 5 s.
    fn default() -> Self {
        Self {
            prior_alternative: None,
            probability_floor: 1e-6,
            switch_probability: 0.95,
            confirm_s: 5.0,
        }
    }
}

/// The bank at one report time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BankRow {
    /// s from lift-off: the first measurement at or after a report time.
    pub t_s: f64,
    /// Each table's probability, in the bank's order.
    pub probabilities: Vec<f64>,
    /// The table in use, by index.
    pub in_use: usize,
}

/// A change of the table in use.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TableSwitch {
    /// When (the measurement that decided it), s from lift-off.
    pub t_s: f64,
    /// The table left.
    pub from: String,
    /// The table taken.
    pub to: String,
}

/// The bank's account of a run: `summary.json` `modes.<mode>.bank`,
/// `bank_<mode>.csv`, the report's table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BankRecord {
    /// The tables' names, in the bank's order (the nominal first).
    pub tables: Vec<String>,
    /// The probabilities at each report time.
    pub rows: Vec<BankRow>,
    /// Every change of the table in use.
    pub switches: Vec<TableSwitch>,
    /// The table in use at the end, by index.
    pub in_use: usize,
}

/// What a bank run gives.
#[derive(Debug)]
pub struct BankOutput {
    /// Tables, probabilities, switches.
    pub record: BankRecord,
    /// Each table's own run, in the bank's order.
    pub outputs: Vec<TrackOutput>,
}

impl BankOutput {
    /// The run of the table in use at the end, carrying the bank's record.
    pub fn into_chosen(self) -> Option<TrackOutput> {
        let BankOutput { record, outputs } = self;
        let mut chosen = outputs.into_iter().nth(record.in_use)?;
        chosen.bank = Some(record);
        Some(chosen)
    }
}

/// The probabilities and the table in use, measurement by measurement.
#[derive(Debug, Clone)]
pub struct TableBank {
    config: BankConfig,
    ln_p: Vec<f64>,
    in_use: usize,
    /// A table above the switch probability, and since when (s).
    candidate: Option<(usize, f64)>,
}

impl TableBank {
    /// A bank of `k` tables at lift-off, the first (the nominal) in use.
    pub fn new(k: usize, config: BankConfig) -> Self {
        let uniform = 1.0 / k.max(1) as f64;
        let alternative = config
            .prior_alternative
            .unwrap_or(uniform)
            .clamp(0.0, uniform);
        let first = 1.0 - alternative * k.saturating_sub(1) as f64;
        let ln_p = (0..k)
            .map(|i| {
                if i == 0 { first } else { alternative }
                    .max(config.probability_floor)
                    .ln()
            })
            .collect();
        let mut bank = Self {
            config,
            ln_p,
            in_use: 0,
            candidate: None,
        };
        bank.normalize();
        bank
    }

    /// Weighs the tables by each one's ln-likelihood of one measurement at
    /// `t_s`; returns the new table in use when it changed. A measurement
    /// some table's tracker did not evaluate (NaN) weighs none.
    pub fn weigh(&mut self, t_s: f64, ln_likelihood: &[f64]) -> Option<usize> {
        if ln_likelihood.len() != self.ln_p.len() || ln_likelihood.iter().any(|l| !l.is_finite()) {
            return None;
        }
        for (p, l) in self.ln_p.iter_mut().zip(ln_likelihood) {
            *p += l;
        }
        self.normalize();
        let best = self.most_probable();
        let above =
            best != self.in_use && self.probabilities()[best] > self.config.switch_probability;
        self.candidate = match self.candidate {
            Some((k, since)) if above && k == best => Some((k, since)),
            _ if above => Some((best, t_s)),
            _ => None,
        };
        let (k, since) = self.candidate?;
        (t_s - since >= self.config.confirm_s).then(|| {
            self.in_use = k;
            self.candidate = None;
            k
        })
    }

    /// Each table's probability.
    pub fn probabilities(&self) -> Vec<f64> {
        self.ln_p.iter().map(|l| l.exp()).collect()
    }

    /// The table in use, by index.
    pub fn in_use(&self) -> usize {
        self.in_use
    }

    fn most_probable(&self) -> usize {
        (0..self.ln_p.len())
            .max_by(|&a, &b| self.ln_p[a].total_cmp(&self.ln_p[b]))
            .unwrap_or(0)
    }

    /// Normalizes to a sum of 1 (in ln, from the largest) with the floor.
    fn normalize(&mut self) {
        for _ in 0..2 {
            let top = self.ln_p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let sum: f64 = self.ln_p.iter().map(|l| (l - top).exp()).sum();
            let ln_sum = top + sum.ln();
            let floor = self.config.probability_floor.ln();
            for l in &mut self.ln_p {
                *l = (*l - ln_sum).max(floor);
            }
        }
    }
}

/// The bank's trackers, fed one measurement at a time (batch and stream).
pub struct TrackerBank<'a> {
    names: Vec<String>,
    trackers: Vec<AnyTracker<'a>>,
    bank: TableBank,
    rows: Vec<BankRow>,
    switches: Vec<TableSwitch>,
    liftoff: hifitime::Epoch,
    step_s: f64,
    next_row_s: f64,
    ln_l: Vec<f64>,
}

impl<'a> TrackerBank<'a> {
    /// A tracker in `mode` for each of `tables` (name and table, the
    /// nominal first); `setup` gives the rest (its own nominal is not
    /// used).
    pub fn new(
        mode: Mode,
        setup: Setup<'a>,
        tables: &[(&str, &'a Nominal)],
        config: BankConfig,
    ) -> Result<Self, TrackError> {
        let Some((_, first)) = tables.first() else {
            return Err(TrackError::EmptyBank);
        };
        let mut trackers = tables
            .iter()
            .map(|(_, nominal)| AnyTracker::new(mode, Setup { nominal, ..setup }))
            .collect::<Result<Vec<_>, _>>()?;
        // A contingency table's branch is its hypothesis of when the
        // contingency struck: taken at that time, not spread over a window.
        for (tracker, (_, table)) in trackers.iter_mut().zip(tables).skip(1) {
            if let Some(t_s) = branch_s(first, table) {
                tracker.take_event_exactly(t_s);
            }
        }
        Ok(Self {
            names: tables.iter().map(|(n, _)| n.to_string()).collect(),
            trackers,
            bank: TableBank::new(tables.len(), config),
            rows: Vec::new(),
            switches: Vec::new(),
            liftoff: first.liftoff(),
            step_s: setup.config.report_interval_s,
            next_row_s: 0.0,
            ln_l: vec![f64::NAN; tables.len()],
        })
    }

    /// Shows every tracker the measurements of one time tag before they
    /// are pushed ([`crate::tracker::Tracker::screen_epoch`]).
    pub fn screen_epoch<T: std::borrow::Borrow<Measurement>>(&mut self, group: &[T]) {
        for tracker in &mut self.trackers {
            tracker.screen_epoch(group);
        }
    }

    /// Gives `m` to every tracker and weighs the tables by it; returns the
    /// record of the tracker in use (after a switch it makes, the new
    /// one's), `None` if this mode does not take its kind.
    pub fn push(&mut self, m: &Measurement) -> Option<MeasurementRecord> {
        let mut records: Vec<Option<MeasurementRecord>> = Vec::with_capacity(self.trackers.len());
        for (tracker, l) in self.trackers.iter_mut().zip(&mut self.ln_l) {
            records.push(tracker.push(m));
            *l = tracker.last_log_likelihood();
        }
        if records.iter().all(Option::is_none) {
            return None;
        }
        let t_s = (m.epoch - self.liftoff).to_seconds();
        // Inside an event window a tracker's prediction carries that
        // event's timing uncertainty: the tables are compared outside them.
        if !self.trackers.iter().any(AnyTracker::in_event_window) {
            let was = self.bank.in_use();
            if let Some(now) = self.bank.weigh(t_s, &self.ln_l) {
                let name = |i: usize| self.names.get(i).cloned().unwrap_or_default();
                self.switches.push(TableSwitch {
                    t_s,
                    from: name(was),
                    to: name(now),
                });
            }
        }
        if t_s >= self.next_row_s {
            self.rows.push(BankRow {
                t_s,
                probabilities: self.bank.probabilities(),
                in_use: self.bank.in_use(),
            });
            while self.next_row_s <= t_s {
                self.next_row_s += self.step_s;
            }
        }
        records.into_iter().nth(self.bank.in_use()).flatten()
    }

    /// Sends each table's rows to its own sink (`sinks` in the bank's
    /// order) instead of keeping them.
    pub fn set_sinks(&mut self, sinks: Vec<&'a mut (dyn crate::RowSink + Send)>) {
        for (tracker, sink) in self.trackers.iter_mut().zip(sinks) {
            tracker.set_sink(sink);
        }
    }

    /// Whether any table's sink has failed ([`Self::finish`] returns its
    /// error).
    pub fn rows_failed(&self) -> bool {
        self.trackers.iter().any(AnyTracker::rows_failed)
    }

    /// The tracker of the table in use.
    pub fn in_use(&self) -> Option<&AnyTracker<'a>> {
        self.trackers.get(self.bank.in_use())
    }

    /// The switches so far.
    pub fn switches(&self) -> &[TableSwitch] {
        &self.switches
    }

    /// Ends every tracker's run.
    pub fn finish(self) -> Result<BankOutput, TrackError> {
        let outputs = self
            .trackers
            .into_iter()
            .map(AnyTracker::finish)
            .collect::<Result<Vec<_>, _>>()?;
        Ok(BankOutput {
            record: BankRecord {
                tables: self.names,
                rows: self.rows,
                switches: self.switches,
                in_use: self.bank.in_use(),
            },
            outputs,
        })
    }
}

/// Tracks `measurements` in `mode` against each of `tables` (name and
/// table, the nominal first), with the bank choosing among them; `setup`
/// gives the rest (its own nominal is not used). As [`crate::track`] does,
/// measurements out of tag order by up to [`crate::run::REORDER_WINDOW_S`]
/// are put back in order first.
pub fn track_bank(
    mode: Mode,
    setup: Setup<'_>,
    tables: &[(&str, &Nominal)],
    measurements: &[Measurement],
    config: BankConfig,
) -> Result<BankOutput, TrackError> {
    let mut lane = crate::run::Lane::new(TrackerBank::new(mode, setup, tables, config)?);
    for m in measurements {
        lane.push(m);
    }
    lane.drain().finish()
}

/// Position agreement of two tables before a branch, m.
const BRANCH_POSITION_M: f64 = 1.0;
/// Acceleration difference that makes a branch, m/s².
const BRANCH_ACCELERATION_MPS2: f64 = 1e-3;

/// Where `table` branches from `nominal`: its first discontinuity before
/// which the two agree in position and after which they differ in
/// acceleration.
pub fn branch_s(nominal: &Nominal, table: &Nominal) -> Option<f64> {
    table.discontinuities_s().into_iter().find(|&t_s| {
        let before = |n: &Nominal| n.state_ssk(t_s - 1e-3).ok().map(|s| s.0);
        let after = |n: &Nominal| n.state_ssk(t_s).ok().map(|s| s.2);
        let agree = before(nominal)
            .zip(before(table))
            .is_some_and(|(a, b)| (a - b).norm() < BRANCH_POSITION_M);
        let differ = after(nominal)
            .zip(after(table))
            .is_some_and(|(a, b)| (a - b).norm() > BRANCH_ACCELERATION_MPS2);
        agree && differ
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Equal likelihoods keep the prior; measurements 2 nats a second
    /// better for the alternative take it over once its probability has
    /// stayed above 95 % for 5 s (from a 1 % prior ln(0.99/0.01) +
    /// ln(0.95/0.05) ≈ 7.5 nats: above from the fourth second, taken at
    /// the ninth); a blip above for less is not taken; the floor keeps
    /// the loser within reach.
    #[test]
    fn the_bank_switches_on_lasting_evidence_not_before() {
        let config = BankConfig {
            prior_alternative: Some(0.01),
            ..BankConfig::default()
        };
        let mut bank = TableBank::new(2, config);
        for t in 0..100 {
            assert_eq!(bank.weigh(f64::from(t), &[-3.0, -3.0]), None);
        }
        assert!((bank.probabilities()[1] - 0.01).abs() < 1e-12);
        let uniform = TableBank::new(3, BankConfig::default()).probabilities();
        assert!(uniform.iter().all(|p| (p - 1.0 / 3.0).abs() < 1e-12));
        let mut blip = bank.clone();
        let mut taken = Vec::new();
        for t in 1..=12 {
            let l = if t <= 5 { [-5.0, -3.0] } else { [-30.0, -33.0] };
            taken.push(blip.weigh(100.0 + f64::from(t), &l));
        }
        assert!(taken.iter().all(Option::is_none), "{taken:?}");
        let switched: Vec<_> = (1..=10)
            .map(|t| bank.weigh(100.0 + f64::from(t), &[-5.0, -3.0]))
            .collect();
        let at = switched.iter().position(Option::is_some);
        assert_eq!(at, Some(8), "{switched:?}");
        for t in 0..100 {
            bank.weigh(200.0 + f64::from(t), &[-50.0, 0.0]);
        }
        assert!((bank.probabilities()[0] - 1e-6).abs() < 1e-9);
        assert_eq!(bank.weigh(400.0, &[f64::NAN, 0.0]), None);
    }
}
