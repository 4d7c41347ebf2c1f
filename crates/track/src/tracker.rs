//! The tracking pipeline for one mode: measurements in, one at a time, in
//! time order; dispositions, reports and the final state out.

mod epoch;

use crate::acquisition::Acquisition;
use crate::bias_shape;
use crate::bound::Bound;
use crate::channels::{Channels, Sensors};
use crate::config::{BiasAxes, Mode};
use crate::impact::{impact_row, ImpactRow};
use crate::input::{Measurement, Payload};
use crate::output::{ChannelNis, Consistency, GuardRecovery, Timing, TrackOutput};
use crate::records::{
    DeviationRow, DispositionKind, MeasurementCounts, MeasurementRecord, TrajectoryRow,
};
use crate::report::{cutoff_and_orbit, deviation_row, RowSnapshot};
use crate::setup::Setup;
use crate::sink::RowSink;
use crate::stage1::{check_order, check_window, Refusal};
use crate::swap::{carry_across, check_swap, NominalSwap, SwapError, SwapRecord, TablesInForce};
use crate::tuning::Tuning;
use crate::TrackError;
use ascent_fusion::{ChannelKey, Context, Disposition, Filter, StateLayout};
use ascent_radar::edit::FlightWindow;
use hifitime::{Duration, Epoch};
use std::cell::OnceCell;
use std::collections::HashMap;
use std::time::Instant;

/// Steps of the smoother's history reserved per report interval: a report
/// and the epochs of a few measurements; a denser run grows the store.
const HISTORY_STEPS_PER_REPORT: usize = 16;
/// At most this many steps reserved up front (≈ 23 MB in tight mode),
/// whatever the report interval.
const HISTORY_RESERVE_MAX: usize = 4096;

/// A running track in one mode with an `N`-state filter.
pub struct Tracker<'a, const N: usize> {
    mode: Mode,
    setup: Setup<'a>,
    layout: StateLayout,
    filter: Filter<N>,
    channels: Channels,
    /// The sensors that make the channels and judge their measurements.
    sensors: Sensors<'a>,
    last_epoch: HashMap<ChannelKey, Epoch>,
    window: FlightWindow,
    tuning: Tuning,
    acquisition: Acquisition,
    next_report_s: f64,
    deviations: Vec<DeviationRow>,
    impacts: Vec<ImpactRow>,
    /// The rows in memory, or the sink they go to.
    rows: Rows<'a>,
    /// The estimate after the latest measurement epoch, until a later
    /// epoch's replaces it.
    latest: Option<Latest<'a>>,
    counts: MeasurementCounts,
    nees: (f64, usize),
    scored: ScoredReports,
    nis: (f64, usize),
    /// Time spent tracking: stage 1 and 2 of each push, the epochs'
    /// screening and the finish (reported as `timing.process_s`).
    busy_s: f64,
    /// Swaps still to come, in time order.
    pending_swaps: Vec<NominalSwap<'a>>,
    swaps: Vec<SwapRecord>,
    tables: TablesInForce<'a>,
    /// ln p(z | data before it) of the last measurement, NaN when it
    /// did not reach stage 2.
    last_log_likelihood: f64,
    /// The posterior Cramér–Rao bound along the truth, when asked for.
    bound: Option<Bound<N>>,
    /// Whether the GNSS bias has taken the first fix's shape (or never will).
    bias_shaped: bool,
    /// The epoch last screened, reused ([`Tracker::screen_epoch`]).
    screened: Vec<(ascent_fusion::ChannelId, ascent_fusion::Observation)>,
}

/// Shortest report interval a run takes, s: 1 kHz, above any measurement
/// rate a tracker is given (radars 1–20 Hz, receivers up to 10 Hz);
/// shorter would only fill memory with reports (1e-9 s: 6e11 of them).
pub const MIN_REPORT_INTERVAL_S: f64 = 1e-3;

impl<'a, const N: usize> Tracker<'a, N> {
    /// A tracker at lift-off with the deviation known to the initial σ.
    pub fn new(mode: Mode, setup: Setup<'a>, layout: StateLayout) -> Result<Self, TrackError> {
        setup.config.check()?;
        let tuning = Tuning::new(setup.config, setup.nominal);
        let filter = tuning.initial_filter::<N>(layout, setup.nominal)?;
        let bound = Bound::new(&setup, layout)?;
        let mut tracker = Self {
            mode,
            setup,
            layout,
            filter,
            channels: Channels::default(),
            sensors: Sensors::of(&setup),
            last_epoch: HashMap::new(),
            window: FlightWindow::of_nominal(setup.nominal),
            tuning,
            acquisition: Acquisition::default(),
            next_report_s: 0.0,
            deviations: Vec::new(),
            impacts: Vec::new(),
            rows: Rows::Kept(Vec::new(), Vec::new()),
            latest: None,
            counts: MeasurementCounts::default(),
            nees: (0.0, 0),
            scored: ScoredReports::default(),
            nis: (0.0, 0),
            busy_s: 0.0,
            pending_swaps: Vec::new(),
            swaps: Vec::new(),
            tables: TablesInForce::new(setup.nominal),
            last_log_likelihood: f64::NAN,
            bound,
            bias_shaped: mode != Mode::Loose || setup.config.gnss_bias_axes != BiasAxes::Receiver,
            screened: Vec::new(),
        };
        for swap in setup.swaps {
            tracker.schedule_swap(*swap)?;
        }
        if setup.smooth {
            let reports = setup.nominal.span_s().1 / setup.config.report_interval_s;
            let steps = HISTORY_STEPS_PER_REPORT.saturating_mul(reports as usize);
            tracker
                .filter
                .record_history(steps.min(HISTORY_RESERVE_MAX));
        }
        tracker
            .channels
            .add_initial(&mut tracker.filter, &tracker.sensors, setup.config)?;
        Ok(tracker)
    }

    /// Whether this mode fuses measurements of this kind.
    pub fn takes(&self, payload: &Payload) -> bool {
        match payload {
            Payload::Radar(_) => true,
            Payload::Gnss(g) => match self.mode {
                Mode::Radar => false,
                Mode::Loose => g.is_fix(),
                Mode::Tight => !g.is_fix(),
            },
        }
    }

    /// Whether `epoch` lies in the flight window (the nominal's span): a
    /// measurement outside it is rejected by stage 1 without waiting in a
    /// reordering window, where a wild tag would move the clock.
    pub fn in_window(&self, epoch: Epoch) -> bool {
        (self.window.start..=self.window.end).contains(&epoch)
    }

    /// Processes one measurement; `None` if this mode does not take its kind.
    /// Reports falling before it are emitted first.
    pub fn push(&mut self, m: &Measurement) -> Option<MeasurementRecord> {
        let outcome = self.handle(m)?;
        let record = self.record(m, &outcome);
        if self.setup.keep_records {
            self.rows.measurement(&record);
        }
        Some(record)
    }

    /// As [`Self::push`], but forms the record only when the run keeps
    /// records: a batch run without them (Monte Carlo) allocates nothing
    /// per measurement here. Returns the disposition.
    pub fn push_counted(&mut self, m: &Measurement) -> Option<DispositionKind> {
        let outcome = self.handle(m)?;
        if self.setup.keep_records {
            let record = self.record(m, &outcome);
            self.rows.measurement_owned(record);
        }
        Some(outcome.kind)
    }

    /// Stage 1, then stage 2; counts the disposition.
    fn handle(&mut self, m: &Measurement) -> Option<Outcome> {
        if !self.takes(&m.payload) {
            return None;
        }
        let started = Instant::now();
        self.last_log_likelihood = f64::NAN;
        // Only a measurement that passed stage 1 moves time on: a bad time
        // tag must not push the reports, or the filter, into the future.
        let outcome = match self.stage1(m) {
            Err(rej) => Outcome::refused(rej.code, rej.detail),
            Ok(key) => {
                self.advance_to(self.setup.nominal.t_s(m.epoch), false);
                self.stage2(m, key)
            }
        };
        self.busy_s += started.elapsed().as_secs_f64();
        self.counts.add_kind(outcome.kind, m.fault);
        self.counts.add_reason(outcome.reason);
        Some(outcome)
    }

    fn stage1(&mut self, m: &Measurement) -> Result<ChannelKey, Refusal> {
        check_window(m.epoch, &self.window)?;
        let key = self.sensors.key(&m.payload)?;
        self.sensors.check(key, &m.payload, m.epoch)?;
        check_order(m.epoch, self.last_epoch.get(&key).copied())?;
        if m.epoch < self.filter.epoch() {
            return Err(Refusal::new(
                "time_reversed",
                format!("{} before the filter's epoch", m.epoch),
            ));
        }
        self.last_epoch.insert(key, m.epoch);
        Ok(key)
    }

    fn stage2(&mut self, m: &Measurement, key: ChannelKey) -> Outcome {
        let id = match self.channels.id(
            key,
            &m.payload,
            &self.sensors,
            &mut self.filter,
            self.setup.config,
        ) {
            Ok(id) => id,
            Err(e) => return Outcome::refused(e.code, e.detail),
        };
        self.shape_bias(&m.payload);
        let obs = self.sensors.observation(key, &m.payload, m.epoch);
        let t_s = self.setup.nominal.t_s(m.epoch);
        self.tuning.apply(&mut self.filter, self.setup.nominal, t_s);
        let ctx = Context {
            nominal: Some(self.setup.nominal),
            layout: &self.layout,
        };
        let mut d = match self
            .tuning
            .dynamics_of(&self.filter, self.setup.nominal, t_s)
        {
            Some(dynamics) => self.filter.process_with(id, &obs, &ctx, &dynamics),
            None => self.filter.process(id, &obs, &ctx),
        };
        let mut hedged = None;
        if let Some(prior) = self.acquisition.widen(&mut self.filter, &d) {
            // The prior was contradicted: the same measurement again, at
            // the same epoch, against the widened covariance; once used,
            // the estimate covers the prior too (a gross measurement).
            d = self.filter.process(id, &obs, &ctx);
            if d.is_used() && prior.hedge(&mut self.filter) {
                hedged = Some(prior.worst_sigma);
            }
        }
        self.acquisition.count(&d);
        // The bound takes every measurement offered but the injected faults.
        if let (Some(bound), false) = (&mut self.bound, m.fault == Some(true)) {
            bound.update(&self.setup, &self.tuning, &self.sensors, key, m, t_s);
        }
        self.last_log_likelihood = d.log_likelihood;
        self.after_update(t_s);
        let (kind, reason, detail) = match (&d.outcome, hedged) {
            (Ok(()), None) => (DispositionKind::Used, "", String::new()),
            (Ok(()), Some(worst)) => (DispositionKind::Used, "", hedge_detail(worst)),
            (Err(r), _) => (DispositionKind::RejectedStage2, r.code(), r.to_string()),
        };
        if d.is_used() && d.nis.is_finite() {
            self.nis.0 += d.nis;
            self.nis.1 += d.dim;
        }
        Outcome {
            kind,
            reason,
            detail,
            channel: Some(id),
            disposition: Some(d),
        }
    }

    /// At the first fix, before it is used: the GNSS bias takes the shape
    /// of its covariance ([`BiasAxes::Receiver`]).
    fn shape_bias(&mut self, payload: &Payload) {
        if self.bias_shaped {
            return;
        }
        if let Some(ratio) = bias_shape::fix_axis_ratio(payload, self.setup.nominal.ssk()) {
            bias_shape::shape(&mut self.filter, self.setup.config, ratio);
            self.layout = *self.filter.layout();
            if let Some(bound) = &mut self.bound {
                bound.shape_bias(ratio);
            }
            self.bias_shaped = true;
        }
    }

    fn after_update(&mut self, t_s: f64) {
        let snapshot = RowSnapshot::of(&self.filter, self.setup.nominal, t_s);
        let latest = Latest {
            snapshot,
            row: OnceCell::new(),
        };
        if let Some(done) = self
            .latest
            .replace(latest)
            .filter(|last| last.snapshot.t_s() != t_s)
        {
            self.rows.trajectory(done.into_row());
        }
    }

    fn record(&self, m: &Measurement, o: &Outcome) -> MeasurementRecord {
        let d = o.disposition.as_ref();
        let dim = d.map_or(0, |d| d.dim);
        let channel = o
            .channel
            .and_then(|id| self.filter.channel_name(id))
            .map_or_else(|| self.sensors.channel_name(&m.payload), str::to_string);
        MeasurementRecord {
            t_s: self.setup.nominal.t_s(m.epoch),
            channel,
            kind: m.payload.kind().to_string(),
            disposition: o.kind,
            reason: o.reason.to_string(),
            detail: o.detail.clone(),
            origin: m.origin.clone(),
            innovation: d
                .map(|d| d.innovation.as_slice()[..dim].to_vec())
                .unwrap_or_default(),
            innovation_sigma: d
                .map(|d| d.sigma.as_slice()[..dim].to_vec())
                .unwrap_or_default(),
            nis: d.map(|d| d.nis).filter(|n| n.is_finite()),
            gross: m.fault,
            recovery: d
                .filter(|d| d.recovered)
                .and_then(|_| self.filter.recoveries().last())
                .map(|r| r.rule),
        }
    }

    /// Schedules a table to take over at `swap.t_s` (a stream's
    /// `swap_nominal` record; `Setup::swaps` are scheduled at the start).
    /// Refused when the filter is past that time or the tables do not fit
    /// ([`check_swap`]).
    pub fn schedule_swap(&mut self, swap: NominalSwap<'a>) -> Result<(), SwapError> {
        let at = self.pending_swaps.partition_point(|s| s.t_s <= swap.t_s);
        let current = at
            .checked_sub(1)
            .and_then(|i| self.pending_swaps.get(i))
            .map_or(self.setup.nominal, |s| s.nominal);
        check_swap(current, &swap)?;
        let filter_t_s = self.setup.nominal.t_s(self.filter.epoch());
        if swap.t_s < filter_t_s {
            return Err(SwapError::Late {
                table: swap.name.to_string(),
                t_s: swap.t_s,
                filter_t_s,
            });
        }
        self.pending_swaps.insert(at, swap);
        Ok(())
    }

    /// ln p(z | the data before it) of the last measurement pushed, up to
    /// −(dim/2)·ln 2π (`Disposition::log_likelihood`); NaN when it did not
    /// reach the filter. A bank of tables compares trackers by it.
    pub fn last_log_likelihood(&self) -> f64 {
        self.last_log_likelihood
    }

    /// Whether the filter's epoch lies in an event's window of the table in
    /// force (the model then carries the event's timing uncertainty).
    pub fn in_event_window(&self) -> bool {
        self.tuning
            .in_window(self.setup.nominal.t_s(self.filter.epoch()))
    }

    /// Takes the table's event at `t_s` at exactly that time, without a
    /// window ([`Tuning::take_exactly`]).
    pub fn take_event_exactly(&mut self, t_s: f64) -> bool {
        self.tuning.take_exactly(t_s)
    }

    /// The swaps taken (or refused at their time) so far.
    pub fn swaps(&self) -> &[SwapRecord] {
        &self.swaps
    }

    /// Moves the run on to `t_s`: the reports before each swap due by
    /// then, the swap, and the reports after it.
    fn advance_to(&mut self, t_s: f64, inclusive: bool) {
        while let Some(swap) = self.pending_swaps.first().copied() {
            if swap.t_s > t_s.min(self.setup.nominal.span_s().1) {
                break;
            }
            self.pending_swaps.remove(0);
            self.report_until(swap.t_s, false);
            let record = self.swap_now(&swap);
            self.swaps.push(record);
        }
        self.report_until(t_s, inclusive);
    }

    /// Swaps scheduled after the end of the table the run ended on.
    fn drop_swaps_past_the_end(&mut self) {
        let end_s = self.setup.nominal.span_s().1;
        for swap in std::mem::take(&mut self.pending_swaps) {
            let mut record = refused_swap(&swap, "after the end of the table in force".into());
            record.reason = format!("{} ({end_s:.3} s)", record.reason);
            self.swaps.push(record);
        }
    }

    /// Takes `swap` now: the filter predicted to its time, the deviation
    /// carried to the new table ([`crate::swap`]), the schedule rebuilt.
    fn swap_now(&mut self, swap: &NominalSwap<'a>) -> SwapRecord {
        let old = self.setup.nominal;
        let t_s = swap.t_s;
        // Predicted to T on the old table first, so that the bound can follow
        // on that schedule as the tracker ran it, up to T (a swap is rare:
        // the copy is no per-measurement cost).
        if old.liftoff() + Duration::from_seconds(t_s) > self.filter.epoch() {
            if let Err(e) = self.tuning.predict(&mut self.filter, old, t_s) {
                return refused_swap(swap, e.to_string());
            }
        }
        let schedule = self.bound.as_ref().map(|_| self.tuning.clone());
        let offset = match carry_across(&mut self.filter, &mut self.tuning, old, swap.nominal, t_s)
        {
            Ok(offset) => offset,
            Err(reason) => return refused_swap(swap, reason),
        };
        // A bound that cannot follow the swap ends (its rows go empty), and
        // the swap's record says so.
        let mut reason = String::new();
        if let (Some(bound), Some(schedule)) = (&mut self.bound, &schedule) {
            if let Err(e) = bound.swap(old, swap.nominal, schedule, t_s) {
                reason = format!("the posterior bound ends here: {e}");
            }
        }
        self.setup.nominal = swap.nominal;
        self.window = FlightWindow::of_nominal(swap.nominal);
        self.tables.push(t_s, swap.nominal);
        SwapRecord {
            t_s,
            table: swap.name.to_string(),
            applied: true,
            reason,
            table_offset_pos_m: offset[0].norm(),
            table_offset_vel_mps: offset[1].norm(),
            table_offset_acc_mps2: offset[2].norm(),
        }
    }

    /// Emits the reports at every interval up to `t_s` (inclusive when
    /// `inclusive`), predicting the filter to each.
    fn report_until(&mut self, t_s: f64, inclusive: bool) {
        let step = self.setup.config.report_interval_s;
        // Never past the table: a measurement after it is rejected at stage 1
        // and must not move the filter.
        let t_s = t_s.min(self.setup.nominal.span_s().1);
        while self.next_report_s < t_s || (inclusive && self.next_report_s <= t_s) {
            let t = self.next_report_s;
            let epoch = self.setup.nominal.liftoff() + Duration::from_seconds(t);
            if epoch >= self.filter.epoch() {
                let nominal = self.setup.nominal;
                if self.tuning.predict(&mut self.filter, nominal, t).is_ok() {
                    self.emit_report(t);
                }
            }
            self.next_report_s += step;
        }
    }

    fn emit_report(&mut self, t_s: f64) {
        let Ok(mut row) = deviation_row(&self.filter, self.setup.nominal, self.setup.truth, t_s)
        else {
            return;
        };
        if let Some(bound) = &mut self.bound {
            row.bound_sigma = bound.sigma_at(self.setup.nominal, &self.tuning, t_s);
        }
        if let Some(nees) = row.nees {
            self.nees.0 += nees;
            self.nees.1 += 1;
        }
        if let Some(z) = row.error_over_sigma() {
            self.scored.add(&z);
        }
        self.deviations.push(row);
        if self.setup.impact_points {
            let (nominal, truth) = (self.setup.nominal, self.setup.truth);
            let flight = crate::impact::ballistic(self.setup.config.impact_ballistic_kgpm2);
            self.impacts
                .push(impact_row(&self.filter, nominal, truth, t_s, &flight));
        }
    }

    /// The deviation reports emitted so far.
    pub fn deviations(&self) -> &[DeviationRow] {
        &self.deviations
    }

    /// The impact point of each report so far (empty when the set-up
    /// computes none), one per report.
    pub fn impacts(&self) -> &[ImpactRow] {
        &self.impacts
    }

    /// The ECEF estimate after the latest measurement epoch, if any.
    pub fn latest_state(&self) -> Option<&TrajectoryRow> {
        self.latest.as_ref().map(Latest::row)
    }

    /// Sends this run's rows (measurement records, trajectory) to `sink` as
    /// they are made instead of keeping them in its output, whose
    /// `measurements` and `trajectory` then stay empty. Rows kept before
    /// this call go to the sink first.
    pub fn set_sink(&mut self, sink: &'a mut (dyn RowSink + Send)) {
        let kept = std::mem::replace(&mut self.rows, Rows::Sink { sink, error: None });
        if let Rows::Kept(records, trajectory) = kept {
            records
                .into_iter()
                .for_each(|r| self.rows.measurement_owned(r));
            trajectory.into_iter().for_each(|r| self.rows.trajectory(r));
        }
    }

    /// Whether the sink has failed (the run's rows are no longer written;
    /// [`Self::finish`] returns the error).
    pub fn rows_failed(&self) -> bool {
        matches!(self.rows, Rows::Sink { error: Some(_), .. })
    }

    /// Health of every channel so far: name and its filter statistics.
    pub fn channel_health(&self) -> Vec<(String, ascent_fusion::ChannelStats)> {
        (0..self.filter.channel_count())
            .map(ascent_fusion::ChannelId)
            .filter_map(|id| {
                Some((
                    self.filter.channel_name(id)?.to_string(),
                    *self.filter.stats(id)?,
                ))
            })
            .collect()
    }

    /// The mode this tracker runs.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Ends the run at the end of the nominal table: the last reports, the
    /// state there and the first orbit.
    pub fn finish(mut self) -> Result<TrackOutput, TrackError> {
        let started = Instant::now();
        if let Some(last) = self.latest.take() {
            self.rows.trajectory(last.into_row());
        }
        let (records, trajectory) = self.rows.take()?;
        // A swap may move the end: on to the end of the table in force.
        loop {
            let end_s = self.setup.nominal.span_s().1;
            self.advance_to(end_s, true);
            if self.setup.nominal.span_s().1 == end_s {
                break;
            }
        }
        self.drop_swaps_past_the_end();
        let (_, end_s) = self.setup.nominal.span_s();
        let end = self.setup.nominal.liftoff() + Duration::from_seconds(end_s);
        if self.filter.epoch() < end {
            self.tuning
                .predict(&mut self.filter, self.setup.nominal, end_s)?;
        }
        let (mut cutoff, orbit) = cutoff_and_orbit(
            &self.filter,
            self.setup.nominal,
            self.setup.truth,
            self.setup.reference_orbit,
            end_s,
        )?;
        if let Some(bound) = &mut self.bound {
            (cutoff.position_bound_m, cutoff.velocity_bound_mps) =
                bound.cutoff_sigma(self.setup.nominal, &self.tuning, end_s);
        }
        let (mut smoothed, mut smoothing_skipped) = (None, None);
        match self.filter.take_history() {
            Some(history) if history.overflowed() => {
                smoothing_skipped = Some(format!(
                    "not smoothed: the run has more than {} filter epochs, the most a history \
                     of {} MiB holds; smooth a shorter span",
                    history.max_steps(),
                    ascent_fusion::history::MAX_HISTORY_BYTES >> 20
                ));
            }
            Some(history) => {
                smoothed = Some(crate::smoothing::smooth(
                    history,
                    &self.deviations,
                    &self.tables,
                    self.setup.truth,
                )?)
            }
            None => {}
        }
        self.busy_s += started.elapsed().as_secs_f64();
        let recoveries = self
            .filter
            .recoveries()
            .iter()
            .map(|r| GuardRecovery {
                t_s: self.setup.nominal.t_s(r.epoch),
                rule: r.rule,
                channel: self
                    .filter
                    .channel_name(r.channel)
                    .unwrap_or("")
                    .to_string(),
            })
            .collect();
        let health = self.channel_health();
        let channel_nis = ChannelNis::of(health.iter().map(|(n, st)| (n.as_str(), st)));
        Ok(TrackOutput {
            mode: self.mode,
            channel_nis,
            deviations: self.deviations,
            impacts: self.impacts,
            trajectory,
            measurements: records,
            counts: self.counts,
            cutoff,
            orbit,
            consistency: Consistency {
                nees_mean: (self.nees.1 > 0).then(|| self.nees.0 / self.nees.1 as f64),
                nis_mean: (self.nis.1 > 0).then(|| self.nis.0 / self.nis.1 as f64),
                beyond_3sigma_share: self.scored.beyond_share(),
                axis_z2_mean: self.scored.axis_mean(),
                bound_skipped: self.bound.as_ref().map(Bound::skipped),
            },
            recoveries,
            recoveries_dropped: self.filter.recoveries_dropped(),
            smoothed,
            smoothing_skipped,
            swaps: self.swaps,
            bank: None,
            timing: Timing {
                process_s: self.busy_s,
                measurements_per_s: self.counts.received as f64 / self.busy_s.max(1e-9),
            },
        })
    }
}

/// Where a run's rows go: kept for its output, or sent to a sink (the first
/// error the sink gave is kept, and nothing more is sent).
enum Rows<'a> {
    Kept(Vec<MeasurementRecord>, Vec<TrajectoryRow>),
    Sink {
        sink: &'a mut (dyn RowSink + Send),
        error: Option<std::io::Error>,
    },
}

impl Rows<'_> {
    fn measurement(&mut self, record: &MeasurementRecord) {
        match self {
            Self::Kept(records, _) => records.push(record.clone()),
            Self::Sink { sink, error } => send(error, |s| sink.measurement(s), record),
        }
    }

    fn measurement_owned(&mut self, record: MeasurementRecord) {
        match self {
            Self::Kept(records, _) => records.push(record),
            Self::Sink { sink, error } => send(error, |s| sink.measurement(s), &record),
        }
    }

    fn trajectory(&mut self, row: TrajectoryRow) {
        match self {
            Self::Kept(_, rows) => rows.push(row),
            Self::Sink { sink, error } => send(error, |s| sink.trajectory(s), &row),
        }
    }

    /// The rows kept (none with a sink), or the sink's error.
    fn take(&mut self) -> Result<(Vec<MeasurementRecord>, Vec<TrajectoryRow>), TrackError> {
        match self {
            Self::Kept(records, rows) => Ok((std::mem::take(records), std::mem::take(rows))),
            Self::Sink { error, .. } => match error.take() {
                Some(e) => Err(TrackError::Rows(e)),
                None => Ok((Vec::new(), Vec::new())),
            },
        }
    }
}

/// Sends one row unless the sink has failed before; keeps its first error.
fn send<T>(
    error: &mut Option<std::io::Error>,
    write: impl FnOnce(&T) -> std::io::Result<()>,
    row: &T,
) {
    if error.is_none() {
        *error = write(row).err();
    }
}

/// The record's words for a first measurement that contradicted the prior.
fn hedge_detail(worst_sigma: f64) -> String {
    format!(
        "acquisition: the prior was contradicted at |ν|/σ = {worst_sigma:.2}; \
         the estimate is the mixture of the prior and the prior corrected by this measurement"
    )
}

/// What became of one measurement, before it is written up as a record.
struct Outcome {
    kind: DispositionKind,
    /// The reason code of a rejection (empty when used).
    reason: &'static str,
    /// The values concerned, in words (for a used measurement, empty or
    /// what acquisition made of it).
    detail: String,
    /// The filter channel, once stage 1 has passed it.
    channel: Option<ascent_fusion::ChannelId>,
    /// The filter's disposition, from stage 2.
    disposition: Option<Disposition>,
}

impl Outcome {
    /// Refused before the filter (stage 1, or no channel for it).
    fn refused(reason: &'static str, detail: String) -> Self {
        Self {
            kind: DispositionKind::RejectedStage1,
            reason,
            detail,
            channel: None,
            disposition: None,
        }
    }
}

/// Reports scored against a truth: (error/σ)² sums per axis, and how many
/// had an axis beyond 3σ.
#[derive(Debug, Clone, Copy, Default)]
struct ScoredReports {
    z2: [f64; 6],
    beyond: usize,
    count: usize,
}

impl ScoredReports {
    fn add(&mut self, z: &[f64; 6]) {
        for (sum, v) in self.z2.iter_mut().zip(z) {
            *sum += v * v;
        }
        self.beyond += z.iter().any(|v| v.abs() > 3.0) as usize;
        self.count += 1;
    }

    fn beyond_share(&self) -> Option<f64> {
        (self.count > 0).then(|| self.beyond as f64 / self.count as f64)
    }

    fn axis_mean(&self) -> Option<[f64; 6]> {
        (self.count > 0).then(|| self.z2.map(|s| s / self.count as f64))
    }
}

/// A swap that could not be taken: the table in force stays.
fn refused_swap(swap: &NominalSwap<'_>, reason: String) -> SwapRecord {
    SwapRecord {
        t_s: swap.t_s,
        table: swap.name.to_string(),
        applied: false,
        reason,
        table_offset_pos_m: f64::NAN,
        table_offset_vel_mps: f64::NAN,
        table_offset_acc_mps2: f64::NAN,
    }
}

/// The estimate after the latest update: made into its trajectory row
/// once, when its epoch is done or when asked for.
struct Latest<'a> {
    snapshot: RowSnapshot<'a>,
    row: OnceCell<TrajectoryRow>,
}

impl Latest<'_> {
    fn row(&self) -> &TrajectoryRow {
        self.row.get_or_init(|| self.snapshot.row())
    }

    fn into_row(self) -> TrajectoryRow {
        match self.row.into_inner() {
            Some(row) => row,
            None => self.snapshot.row(),
        }
    }
}
