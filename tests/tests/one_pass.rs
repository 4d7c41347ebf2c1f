//! Every mode tracked in one pass over a feed (`track_modes`, what
//! `ascent process` runs) gives each mode's output of its own pass
//! (`track`), rows sent to a sink or kept alike.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_track::records::{MeasurementRecord, TrajectoryRow};
use ascent_track::{track, track_modes, Mode, RowSink, TrackError, TrackOutput};

#[derive(Default)]
struct Collect(Vec<MeasurementRecord>, Vec<TrajectoryRow>);

impl RowSink for Collect {
    fn measurement(&mut self, record: &MeasurementRecord) -> std::io::Result<()> {
        self.0.push(record.clone());
        Ok(())
    }

    fn trajectory(&mut self, row: &TrajectoryRow) -> std::io::Result<()> {
        self.1.push(*row);
        Ok(())
    }
}

/// An output without its wall-clock timing.
fn untimed(mut out: TrackOutput) -> TrackOutput {
    out.timing = Default::default();
    out
}

#[test]
fn one_pass_over_all_modes_equals_a_pass_per_mode() {
    let prepared = Prepared::new(&Scenario::default()).unwrap();
    let setup = prepared.setup(None, true);
    let launch = prepared.simulate(2).unwrap();
    let modes = Mode::ALL;
    let feed = launch.measurements.iter().cloned().map(Ok::<_, TrackError>);
    let together = track_modes(&modes, setup, feed, None).unwrap();
    let mut sinks: Vec<Collect> = modes.iter().map(|_| Collect::default()).collect();
    let refs = sinks
        .iter_mut()
        .map(|s| s as &mut (dyn RowSink + Send))
        .collect();
    let feed = launch.measurements.iter().cloned().map(Ok::<_, TrackError>);
    let sunk = track_modes(&modes, setup, feed, Some(refs)).unwrap();
    for ((mode, one), (mut sunk, sink)) in
        modes.iter().zip(together).zip(sunk.into_iter().zip(sinks))
    {
        let alone = untimed(track(*mode, setup, &launch.measurements).unwrap());
        assert!(alone.counts.used > 100, "{mode}");
        assert_eq!(untimed(one), alone, "{mode}");
        assert!(sunk.measurements.is_empty() && sunk.trajectory.is_empty());
        (sunk.measurements, sunk.trajectory) = (sink.0, sink.1);
        assert_eq!(untimed(sunk), alone, "{mode} through a sink");
    }
}

/// A sink that fails at its 10th record.
struct Full(usize);

impl RowSink for Full {
    fn measurement(&mut self, _: &MeasurementRecord) -> std::io::Result<()> {
        self.0 += 1;
        match self.0 {
            10 => Err(std::io::Error::other("no space left on device")),
            _ => Ok(()),
        }
    }

    fn trajectory(&mut self, _: &TrajectoryRow) -> std::io::Result<()> {
        Ok(())
    }
}

#[test]
fn a_sink_that_fails_fails_the_run_with_its_error() {
    let prepared = Prepared::new(&Scenario::default()).unwrap();
    let setup = prepared.setup(None, true);
    let launch = prepared.simulate(2).unwrap();
    let mut full = Full(0);
    let feed = launch.measurements.iter().cloned().map(Ok::<_, TrackError>);
    let sinks = vec![&mut full as &mut (dyn RowSink + Send)];
    let err = track_modes(&[Mode::Radar], setup, feed, Some(sinks)).unwrap_err();
    assert!(matches!(err, TrackError::Rows(_)), "{err}");
    assert!(err.to_string().contains("no space left"), "{err}");
    // Nothing more was sent after the failure.
    assert_eq!(full.0, 10);
}

#[test]
fn a_covariance_that_is_not_spd_is_a_problem_without_the_records() {
    let prepared = Prepared::new(&Scenario::default()).unwrap();
    let launch = prepared.simulate(2).unwrap();
    let mut out = track(
        Mode::Radar,
        prepared.setup(None, true),
        &launch.measurements,
    )
    .unwrap();
    assert!(out.problems().is_empty(), "{:?}", out.problems());
    // Counted from the reason as the record is made, as a sink leaves the
    // records list empty.
    let mut record = out.measurements[0].clone();
    record.reason = "covariance_not_spd".into();
    let counts = ascent_track::records::MeasurementCounts::of(&[record]);
    assert_eq!(counts.covariance_not_spd, 1);
    out.measurements.clear();
    out.counts.covariance_not_spd = 2;
    let problems = out.problems();
    assert!(
        problems
            .iter()
            .any(|p| p.contains("2 measurements met a covariance")),
        "{problems:?}"
    );
}

/// A sink that forks for a bank's tables: each fork collects; the chosen
/// one's rows become the sink's.
#[derive(Default)]
struct Forking {
    rows: Collect,
    forks: usize,
}

impl RowSink for Forking {
    fn measurement(&mut self, record: &MeasurementRecord) -> std::io::Result<()> {
        self.rows.measurement(record)
    }

    fn trajectory(&mut self, row: &TrajectoryRow) -> std::io::Result<()> {
        self.rows.trajectory(row)
    }

    fn fork(&mut self) -> std::io::Result<Option<Self>> {
        self.forks += 1;
        Ok(Some(Self::default()))
    }

    fn adopt(&mut self, chosen: Self) -> std::io::Result<()> {
        self.rows = chosen.rows;
        Ok(())
    }

    fn discard(self) -> std::io::Result<()> {
        Ok(())
    }
}

/// A bank run's rows through forks of the sink (what `ascent process`
/// writes as it runs, each table to its own files) are those of the table
/// chosen, as the run that keeps every table's rows gives them; a sink
/// that does not fork gets them at the end.
#[test]
fn a_bank_run_gives_the_chosen_tables_rows_through_forks() {
    use ascent_sim::contingency::Contingency;
    use ascent_sim::variation::Burner;
    use ascent_track::process::{process_files_to, process_files_with, FileInputs};
    use ascent_track::{ReceiverModel, TrackConfig};
    let scenario = Scenario {
        contingency: Some(Contingency {
            at_s: 400.0,
            stage: Burner::Upper,
            thrust_rel: -0.2,
        }),
        ..Scenario::default()
    };
    let prepared = Prepared::new(&scenario).unwrap();
    let launch = prepared.simulate(1).unwrap();
    let dir = std::env::temp_dir().join(format!("ascent-bank-forks-{}", std::process::id()));
    ascent_sim::export::write_simulation(&prepared, &launch, &dir).unwrap();
    let inputs = FileInputs {
        nominal: dir.join("nominal.csv"),
        stations: dir.join("stations.csv"),
        radar: vec![dir.join("radar.csv")],
        bank: vec![dir.join(ascent_sim::export::CONTINGENCY_FILE)],
        ..FileInputs::default()
    };
    let (config, receiver) = (TrackConfig::default(), ReceiverModel::default());
    let modes = [Mode::Radar];
    let options = Default::default();
    let kept = process_files_with(&inputs, &modes, &config, &receiver, options).unwrap();
    let kept = &kept.outputs[0];
    let bank = kept.bank.as_ref().unwrap();
    assert_eq!(bank.in_use, 1, "the contingency table is chosen");
    let mut forking = [Forking::default()];
    let sunk = process_files_to(
        &inputs,
        &modes,
        &config,
        &receiver,
        options,
        Some(&mut forking),
    );
    let sunk = &sunk.unwrap().outputs[0];
    assert!(sunk.measurements.is_empty() && sunk.trajectory.is_empty());
    let [forking] = forking;
    assert_eq!(forking.forks, 2);
    assert_eq!(forking.rows.0, kept.measurements);
    assert_eq!(forking.rows.1, kept.trajectory);
    assert!(kept.measurements.len() > 1000);
    let mut plain = [Collect::default()];
    process_files_to(
        &inputs,
        &modes,
        &config,
        &receiver,
        options,
        Some(&mut plain),
    )
    .unwrap();
    assert_eq!(plain[0].0, kept.measurements);
    std::fs::remove_dir_all(&dir).ok();
}

/// A bank puts measurements back in tag order as one table does: a bank
/// of the nominal twice (which never switches) gives the single table's
/// run, with rows a little out of order (before, the bank had no
/// reordering window and refused them as `time_reversed`).
#[test]
fn a_bank_reorders_as_one_table_does() {
    use ascent_track::bank::{track_bank, BankConfig};
    let prepared = Prepared::new(&Scenario::default()).unwrap();
    let setup = prepared.setup(None, true);
    let mut measurements = prepared.simulate(3).unwrap().measurements;
    measurements.retain(|m| matches!(m.payload, ascent_track::Payload::Radar(_)));
    // A few rows tagged 0.3 s late, so that the next rows come before
    // them in tag order, within the window.
    let mut swapped = 0;
    for i in (100..measurements.len() - 1).step_by(37) {
        let late = measurements[i].epoch + hifitime::Duration::from_seconds(0.3);
        if measurements[i + 1].epoch < late {
            measurements[i].epoch = late;
            if let ascent_track::Payload::Radar(r) = &mut measurements[i].payload {
                r.epoch = late;
            }
            swapped += 1;
        }
    }
    assert!(swapped > 3, "{swapped}");
    let alone = untimed(track(Mode::Radar, setup, &measurements).unwrap());
    assert_eq!(alone.counts.received, measurements.len());
    let reversed = |o: &TrackOutput| {
        (o.measurements.iter())
            .filter(|r| r.reason == "time_reversed")
            .count()
    };
    assert_eq!(reversed(&alone), 0);
    let nominal = &prepared.nominal;
    let tables = [("a", nominal), ("b", nominal)];
    let bank = track_bank(
        Mode::Radar,
        setup,
        &tables,
        &measurements,
        BankConfig::default(),
    );
    let mut chosen = untimed(bank.unwrap().into_chosen().unwrap());
    assert!(chosen.bank.take().unwrap().switches.is_empty());
    assert_eq!(reversed(&chosen), 0);
    assert_eq!(chosen, alone);
}

/// A sink that forks, every fork failing at its 10th record.
struct FullForks(Full);

impl RowSink for FullForks {
    fn measurement(&mut self, record: &MeasurementRecord) -> std::io::Result<()> {
        Full::measurement(&mut self.0, record)
    }

    fn trajectory(&mut self, _: &TrajectoryRow) -> std::io::Result<()> {
        Ok(())
    }

    fn fork(&mut self) -> std::io::Result<Option<Self>> {
        Ok(Some(FullForks(Full(0))))
    }

    fn adopt(&mut self, _: Self) -> std::io::Result<()> {
        Ok(())
    }

    fn discard(self) -> std::io::Result<()> {
        Ok(())
    }
}

/// A bank run whose sink fails (a full disk) ends at once with the sink's
/// error, as one table's run does, instead of reading the rest of its
/// input first.
#[test]
fn a_bank_run_whose_sink_fails_stops_reading() {
    use ascent_track::run::track_bank_modes;
    let prepared = Prepared::new(&Scenario::default()).unwrap();
    let setup = prepared.setup(None, true);
    let launch = prepared.simulate(2).unwrap();
    let nominal = &prepared.nominal;
    let tables = [("a", nominal), ("b", nominal)];
    let read = std::cell::Cell::new(0_usize);
    let feed = || {
        read.set(0);
        launch.measurements.iter().map(|m| {
            read.set(read.get() + 1);
            Ok::<_, TrackError>(m.clone())
        })
    };
    let mut full = Full(0);
    let sinks = vec![&mut full as &mut (dyn RowSink + Send)];
    track_modes(&[Mode::Radar], setup, feed(), Some(sinks)).unwrap_err();
    let one_table = read.get();
    assert!(one_table < launch.measurements.len() / 10, "{one_table}");
    let mut sinks = [FullForks(Full(0))];
    let err = track_bank_modes(&[Mode::Radar], setup, &tables, feed(), Some(&mut sinks));
    let err = err.unwrap_err();
    assert!(err.to_string().contains("no space left"), "{err}");
    assert_eq!(read.get(), one_table, "of {}", launch.measurements.len());
}
