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
use crate::setup::Setup;
use crate::TrackError;
use ascent_core::nominal::Nominal;
use serde::{Deserialize, Serialize};

/// How the bank weighs its tables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BankConfig {
    /// Prior probability of each table but the first (the nominal) at
    /// lift-off.
    pub prior_alternative: f64,
    /// No table's probability falls below this, so that one discarded can
    /// still be chosen later.
    pub probability_floor: f64,
    /// A table becomes the one in use once its probability passes this.
    pub switch_probability: f64,
}

impl Default for BankConfig {
    /// 1 % prior for a contingency (contingencies are rare), floor 10⁻⁶
    /// (ln 10⁶ ≈ 14 nats to come back: a few σ of innovations for some
    /// seconds), switch at 95 %.
    fn default() -> Self {
        Self {
            prior_alternative: 0.01,
            probability_floor: 1e-6,
            switch_probability: 0.95,
        }
    }
}

/// The bank at one report time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BankRow {
    /// s from lift-off (the last measurement at or before the report time).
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
}

impl TableBank {
    /// A bank of `k` tables at lift-off, the first (the nominal) in use.
    pub fn new(k: usize, config: BankConfig) -> Self {
        let alternative = config.prior_alternative.clamp(0.0, 1.0 / k.max(1) as f64);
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
        };
        bank.normalize();
        bank
    }

    /// Weighs the tables by each one's ln-likelihood of one measurement;
    /// returns the new table in use when it changed. A measurement some
    /// table's tracker did not evaluate (NaN) weighs none.
    pub fn weigh(&mut self, ln_likelihood: &[f64]) -> Option<usize> {
        if ln_likelihood.len() != self.ln_p.len() || ln_likelihood.iter().any(|l| !l.is_finite()) {
            return None;
        }
        for (p, l) in self.ln_p.iter_mut().zip(ln_likelihood) {
            *p += l;
        }
        self.normalize();
        let best = self.most_probable();
        let take =
            best != self.in_use && self.probabilities()[best] > self.config.switch_probability;
        take.then(|| {
            self.in_use = best;
            best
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

/// Tracks `measurements` (time-ordered) in `mode` against each of
/// `tables` (name and table, the nominal first), with the bank choosing
/// among them; `setup` gives the rest (its own nominal is not used).
pub fn track_bank(
    mode: Mode,
    setup: Setup<'_>,
    tables: &[(&str, &Nominal)],
    measurements: &[Measurement],
    config: BankConfig,
) -> Result<BankOutput, TrackError> {
    let mut trackers = tables
        .iter()
        .map(|(_, nominal)| AnyTracker::new(mode, Setup { nominal, ..setup }))
        .collect::<Result<Vec<_>, _>>()?;
    let mut bank = TableBank::new(tables.len(), config);
    let name = |i: usize| tables.get(i).map_or("", |(n, _)| *n).to_string();
    let (mut rows, mut switches) = (Vec::new(), Vec::new());
    let step_s = setup.config.report_interval_s;
    let mut next_row_s = 0.0;
    let mut ln_l = vec![f64::NAN; tables.len()];
    for m in measurements {
        let mut taken = false;
        for (tracker, l) in trackers.iter_mut().zip(&mut ln_l) {
            taken |= tracker.push(m).is_some();
            *l = tracker.last_log_likelihood();
        }
        if !taken {
            continue;
        }
        let t_s = setup.nominal.t_s(m.epoch);
        let was = bank.in_use();
        if let Some(now) = bank.weigh(&ln_l) {
            switches.push(TableSwitch {
                t_s,
                from: name(was),
                to: name(now),
            });
        }
        if t_s >= next_row_s {
            rows.push(BankRow {
                t_s,
                probabilities: bank.probabilities(),
                in_use: bank.in_use(),
            });
            while next_row_s <= t_s {
                next_row_s += step_s;
            }
        }
    }
    let outputs = trackers
        .into_iter()
        .map(AnyTracker::finish)
        .collect::<Result<Vec<_>, _>>()?;
    Ok(BankOutput {
        record: BankRecord {
            tables: tables.iter().map(|(n, _)| n.to_string()).collect(),
            rows,
            switches,
            in_use: bank.in_use(),
        },
        outputs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Equal likelihoods keep the prior; a run of measurements 2 nats
    /// better for the alternative takes it over once its probability
    /// passes 95 % (ln(0.99/0.01) + ln(0.95/0.05) ≈ 7.5 nats: the fourth);
    /// the floor keeps the loser within reach.
    #[test]
    fn the_bank_switches_on_evidence_not_before() {
        let mut bank = TableBank::new(2, BankConfig::default());
        for _ in 0..100 {
            assert_eq!(bank.weigh(&[-3.0, -3.0]), None);
        }
        assert!((bank.probabilities()[1] - 0.01).abs() < 1e-12);
        let switched: Vec<_> = (0..6).map(|_| bank.weigh(&[-5.0, -3.0])).collect();
        assert_eq!(switched, [None, None, None, Some(1), None, None]);
        for _ in 0..100 {
            bank.weigh(&[-50.0, 0.0]);
        }
        assert!((bank.probabilities()[0] - 1e-6).abs() < 1e-9);
        assert_eq!(bank.weigh(&[f64::NAN, 0.0]), None);
    }
}
