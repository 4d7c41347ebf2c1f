//! The epoch's joint test: a gross range among the first measurements of
//! an epoch under a wide prior (a reacquisition) passes its gate alone and
//! throws the estimate off; tested with its epoch it is excluded.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common::{at, liftoff, LinearChannel};
use ascent_fusion::epoch_test::PRIOR_DOMINANCE;
use ascent_fusion::state::{StateLayout, POS};
use ascent_fusion::{
    ChannelId, Context, Filter, GateConfig, Kinematics, Observation, ProcessModel, RejectReason,
};
use nalgebra::{SMatrix, SVector, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const N: usize = 6;
/// A pseudorange's σ, m (the filter's on simulated ones: 1 m of noise and the
/// broadcast error, docs/scenario.md).
const SIGMA_M: f64 = 1.3;
/// The prior's position σ after a 20-s loss of lock, m (docs/fusion.md).
const PRIOR_POS_SIGMA_M: f64 = 60.0;
/// The gross error on the first range, m: 77 σ of the range, 1.3 σ of its
/// predicted spread, so the gate alone passes it.
const GROSS_M: f64 = 100.0;

/// Unit lines of sight (azimuth, elevation in degrees) of eight satellites.
const SIGHTS_DEG: [(f64, f64); 8] = [
    (0.0, 60.0),
    (45.0, 20.0),
    (120.0, 35.0),
    (170.0, 75.0),
    (210.0, 15.0),
    (260.0, 40.0),
    (300.0, 25.0),
    (340.0, 50.0),
];

/// A range along `sight` (position only), σ [`SIGMA_M`].
fn range_channel((az_deg, el_deg): (f64, f64), k: usize) -> LinearChannel<N> {
    let (az, el) = (az_deg.to_radians(), el_deg.to_radians());
    let u = Vector3::new(el.cos() * az.sin(), el.cos() * az.cos(), el.sin());
    let mut h = SMatrix::<f64, 6, N>::zeros();
    for i in 0..3 {
        h[(0, POS + i)] = u[i];
    }
    LinearChannel {
        name: format!("range{k}"),
        dim: 1,
        h,
        sigma: [SIGMA_M; 6],
    }
}

/// A filter at the truth (deviation 0) with the wide prior, the eight
/// range channels, and one epoch of their observations, the first gross.
fn setup() -> (Filter<N>, Vec<(ChannelId, Observation)>) {
    let mut p0 = SMatrix::<f64, N, N>::identity() * 0.01;
    for i in 0..3 {
        p0[(POS + i, POS + i)] = PRIOR_POS_SIGMA_M * PRIOR_POS_SIGMA_M;
    }
    let model = ProcessModel::new(Kinematics::WhiteAcceleration { q_m2ps3: 1e-4 });
    let mut filter =
        Filter::<N>::new(StateLayout::PV, model, liftoff(), SVector::zeros(), p0).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let epoch = at(liftoff(), 1.0);
    let mut items = Vec::new();
    for (k, sight) in SIGHTS_DEG.iter().enumerate() {
        let channel = range_channel(*sight, k);
        let mut obs = channel.observe(epoch, &SVector::zeros(), &mut rng);
        if k == 0 {
            obs.value[0] += GROSS_M;
        }
        let id = filter
            .add_channel(Box::new(channel), GateConfig::default())
            .unwrap();
        items.push((id, obs));
    }
    (filter, items)
}

fn position_error_m(filter: &Filter<N>) -> f64 {
    filter.state().fixed_rows::<3>(POS).norm()
}

#[test]
fn one_at_a_time_the_gross_range_is_used_and_the_good_ones_rejected() {
    let (mut filter, items) = setup();
    let layout = *filter.layout();
    let ctx = Context::new(&layout);
    let used: Vec<bool> = items
        .iter()
        .map(|(id, obs)| filter.process(*id, obs, &ctx).is_used())
        .collect();
    assert!(used[0], "the gross range passes its gate alone");
    let rejected = used.iter().filter(|u| !**u).count();
    assert!(rejected >= 3, "{used:?}");
    assert!(
        position_error_m(&filter) > 20.0,
        "{}",
        position_error_m(&filter)
    );
}

#[test]
fn screened_with_its_epoch_the_gross_range_is_excluded() {
    let (mut filter, items) = setup();
    let layout = *filter.layout();
    let ctx = Context::new(&layout);
    let dominance = filter
        .prior_dominance(items[0].0, &items[0].1, &ctx, None)
        .unwrap();
    assert!(dominance > PRIOR_DOMINANCE, "{dominance}");
    let verdict = filter.screen_epoch(&items, &ctx, None).unwrap();
    assert_eq!(verdict.excluded.len(), 1, "{verdict:?}");
    assert_eq!(verdict.excluded[0].index, 0);
    let dispositions: Vec<_> = items
        .iter()
        .map(|(id, obs)| filter.process(*id, obs, &ctx))
        .collect();
    assert!(matches!(
        dispositions[0].outcome,
        Err(RejectReason::EpochTest { .. })
    ));
    assert_eq!(
        dispositions[0].outcome.as_ref().unwrap_err().code(),
        "epoch_test"
    );
    assert!(dispositions[1..].iter().all(|d| d.is_used()));
    // Seven ranges of σ 1.3 m in a spread geometry: within a few metres.
    assert!(
        position_error_m(&filter) < 5.0,
        "{}",
        position_error_m(&filter)
    );
    assert_eq!(filter.stats(items[0].0).unwrap().rejected, 1);
    assert!(filter.recoveries().is_empty(), "the guard is not told");
    // The exclusion holds for its epoch only: the channel's next
    // measurement is gated as any other, and the prior no longer dominates.
    let next = Observation::full(at(liftoff(), 2.0), &[0.0]);
    assert!(
        filter
            .prior_dominance(items[0].0, &next, &ctx, None)
            .unwrap()
            < 10.0
    );
    assert!(filter.process(items[0].0, &next, &ctx).is_used());
}
