//! The multiple-model bank on a manoeuvre it was not told about: a truth
//! that follows the nominal for 60 s, then accelerates at 1 m/s² for 40 s
//! (far beyond the quiet model's 0.01 m/s²), measured by 3-D position
//! fixes (σ 2 m, 1 Hz). The answers are independent of the filter: the
//! truth is closed-form kinematics, consistency is the χ² of the errors.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;

use ascent_fusion::state::StateLayout;
use ascent_fusion::{
    Context, Filter, GateConfig, Kinematics, ModelVariant, MultipleModel, ProcessModel, QuietChain,
};
use common::{at, liftoff, toy_nominal, two_member_bank, LinearChannel};
use nalgebra::{SMatrix, SVector};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const N: usize = 9;
const MANOEUVRE_S: (f64, f64) = (60.0, 100.0);
const ACCELERATION_MPS2: f64 = 1.0;

/// The truth's deviation at `t`: x accelerates at 1 m/s² over the
/// manoeuvre, then coasts at the velocity it reached.
fn truth(t: f64) -> SVector<f64, N> {
    let (t0, t1) = MANOEUVRE_S;
    let a = ACCELERATION_MPS2;
    let mut x = SVector::<f64, N>::zeros();
    let burn = (t.min(t1) - t0).max(0.0);
    x[0] = 0.5 * a * burn * burn + a * (t1 - t0) * (t - t1).max(0.0);
    x[3] = a * burn;
    x[6] = if (t0..t1).contains(&t) { a } else { 0.0 };
    x
}

fn filter(bank: bool) -> Filter<N> {
    let model = ProcessModel::new(Kinematics::GaussMarkovAcceleration {
        tau_s: 600.0,
        sigma_mps2: 0.01,
    });
    let p0 = SMatrix::<f64, N, N>::from_diagonal(&SVector::from_column_slice(&[
        4.0, 4.0, 4.0, 0.01, 0.01, 0.01, 1e-4, 1e-4, 1e-4,
    ]));
    let mut f = Filter::new(StateLayout::PVA, model, liftoff(), SVector::zeros(), p0).unwrap();
    f.set_guard(None);
    if bank {
        f.set_models(two_member_bank(100.0, 10.0)).unwrap();
    }
    f
}

/// Per second: (t, position NEES, used, manoeuvre probability, quiet
/// chain's probability).
type Row = (f64, f64, bool, f64, f64);

fn run(mut f: Filter<N>, seed: u64) -> Vec<Row> {
    let nominal = toy_nominal();
    let layout = StateLayout::PVA;
    let ctx = Context {
        nominal: Some(&nominal),
        layout: &layout,
    };
    let sensor = LinearChannel::<N>::position(2.0);
    let id = f
        .add_channel(
            Box::new(LinearChannel::<N>::position(2.0)),
            GateConfig::default(),
        )
        .unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (1..=140)
        .map(|k| {
            let t = k as f64;
            let obs = sensor.observe(at(liftoff(), t), &truth(t), &mut rng);
            let used = f.process(id, &obs, &ctx).is_used();
            let e = f.state().fixed_rows::<3>(0) - truth(t).fixed_rows::<3>(0);
            let p = f.covariance().fixed_view::<3, 3>(0, 0).into_owned();
            let nees = e.dot(&(p.try_inverse().unwrap() * e));
            let mu = f.model_probabilities().map_or(0.0, |m| m[1]);
            (
                t,
                nees,
                used,
                mu,
                f.quiet_chain_probability().unwrap_or(0.0),
            )
        })
        .collect()
}

fn in_window(rows: &[Row], a: f64, b: f64) -> impl Iterator<Item = &Row> {
    rows.iter().filter(move |r| r.0 >= a && r.0 < b)
}

/// The quiet model alone loses the manoeuvre: its gate rejects most fixes
/// and the position error leaves its covariance by orders of magnitude.
#[test]
fn a_single_quiet_model_loses_the_manoeuvre() {
    let rows = run(filter(false), 1);
    let rejected = in_window(&rows, 70.0, 140.0).filter(|r| !r.2).count();
    let worst = in_window(&rows, 60.0, 140.0)
        .map(|r| r.1)
        .fold(0.0, f64::max);
    assert!(rejected > 35, "{rejected} of 70 rejected");
    assert!(worst > 1e3, "worst NEES {worst}");
}

/// The bank follows it: the manoeuvring mode takes over within seconds of
/// the onset, hardly a fix is lost, and the position NEES stays near its χ²(3) mean
/// of 3 over 20 runs (band for 20 × 80 samples, correlated: 2–4.5).
#[test]
fn the_bank_follows_the_manoeuvre_and_stays_consistent() {
    let (mut nees, mut n, mut rejected, mut quiet_mu, mut burn_mu) = (0.0, 0, 0, 0.0, 0.0);
    for seed in 1..=20 {
        let rows = run(filter(true), seed);
        rejected += in_window(&rows, 60.0, 140.0).filter(|r| !r.2).count();
        for r in in_window(&rows, 60.0, 140.0) {
            nees += r.1;
            n += 1;
        }
        quiet_mu += in_window(&rows, 20.0, 60.0).map(|r| r.3).sum::<f64>() / 40.0;
        // Once the acceleration is estimated the quiet member predicts well
        // again, so the manoeuvring mode peaks at the onset.
        burn_mu += in_window(&rows, 60.0, 75.0)
            .map(|r| r.3)
            .fold(0.0, f64::max);
    }
    let nees = nees / n as f64;
    let (quiet_mu, burn_mu) = (quiet_mu / 20.0, burn_mu / 20.0);
    eprintln!(
        "bank: NEES {nees:.2}, {rejected} of 1600 rejected, μ manoeuvre quiet {quiet_mu:.3}, peak at the onset {burn_mu:.3}"
    );
    assert!((2.0..4.5).contains(&nees), "NEES {nees}");
    assert!(rejected <= 40, "{rejected} rejected");
    assert!(quiet_mu < 0.2 && burn_mu > 0.8, "{quiet_mu} {burn_mu}");
}

/// The bank's bookkeeping against the plain filter: two identical
/// members (noise scale 1) must mix, predict, gate, update and re-weigh to
/// the plain filter's numbers (to rounding), whatever the probabilities;
/// a bank of one member is no bank.
#[test]
fn a_bank_of_identical_members_is_the_plain_filter() {
    let mut twins = filter(false);
    twins.set_models(two_member_bank(1.0, 600.0)).unwrap();
    let plain = run(filter(false), 3);
    let banked = run(twins, 3);
    for (p, b) in plain.iter().zip(&banked) {
        assert_eq!(p.2, b.2, "same disposition at {} s", p.0);
        assert!(
            (p.1 - b.1).abs() <= 1e-6 * p.1.max(1.0),
            "NEES at {} s: {} vs {}",
            p.0,
            p.1,
            b.1
        );
        assert!((0.0..=1.0).contains(&b.3));
    }
    let mut one = filter(false);
    one.set_models(MultipleModel::new(vec![ModelVariant::base(60.0, 1.0)]))
        .unwrap();
    assert!(one.model_probabilities().is_none());
}

/// The quiet chain (a flight that stays with the model as set) gains
/// while the truth follows the nominal and loses at the onset, where its
/// bank predicted the manoeuvring mode far less often; the bank follows
/// the manoeuvre as well as without it (the band and bound of
/// `the_bank_follows_the_manoeuvre_and_stays_consistent`).
#[test]
fn the_quiet_chain_gains_while_quiet_and_yields_to_the_manoeuvre() {
    let (mut nees, mut n, mut rejected) = (0.0, 0, 0);
    let (mut before, mut after) = (0.0, 0.0);
    for seed in 1..=20 {
        let mut f = filter(false);
        let mut bank = two_member_bank(100.0, 10.0);
        bank.quiet = Some(QuietChain {
            nominal_sojourn_s: 3000.0,
            prior: 0.5,
            floor: 1e-3,
        });
        f.set_models(bank).unwrap();
        let rows = run(f, seed);
        rejected += in_window(&rows, 60.0, 140.0).filter(|r| !r.2).count();
        for r in in_window(&rows, 60.0, 140.0) {
            nees += r.1;
            n += 1;
        }
        before += rows[58].4 / 20.0;
        after += in_window(&rows, 60.0, 75.0)
            .map(|r| r.4)
            .fold(1.0, f64::min)
            / 20.0;
    }
    let nees = nees / n as f64;
    eprintln!("quiet chain: NEES {nees:.2}, {rejected} of 1600 rejected, p(quiet) {before:.3} at 59 s, lowest after the onset {after:.3}");
    assert!((2.0..4.5).contains(&nees), "NEES {nees}");
    assert!(rejected <= 40, "{rejected} rejected");
    assert!(before > 0.6 && after < 0.1, "{before} {after}");
}
