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
