//! The serde form of what goes into the filter and what it says of each
//! measurement: an observation round-trips through JSON, a disposition
//! writes its outcome, innovation and σ as a log reads them.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;

use ascent_fusion::state::StateLayout;
use ascent_fusion::{Context, Filter, GateConfig, Kinematics, Observation, ProcessModel};
use common::{at, liftoff, toy_nominal, LinearChannel};
use nalgebra::{SMatrix, SVector};

#[test]
fn an_observation_round_trips_through_json() {
    let mut obs = Observation::full(at(liftoff(), 12.5), &[1.0, -2.5, 1e7]);
    obs.sigma = Some(SVector::from([3.0, 3.0, 4.0, 0.0, 0.0, 0.0]));
    obs.covariance = Some(SMatrix::from_fn(|i, j| (i * 10 + j) as f64));
    let text = serde_json::to_string(&obs).unwrap();
    let back: Observation = serde_json::from_str(&text).unwrap();
    assert_eq!(back, obs, "{text}");
    // The covariance is written by rows: row 1 starts with 10.
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(json["covariance"][1][0], 10.0);
    assert_eq!(json["epoch"].as_str().unwrap(), obs.epoch.to_string());
    // A NaN is written as null and read back as NaN; absent σ may be left out.
    obs.value[4] = f64::NAN;
    let text = serde_json::to_string(&obs).unwrap();
    let back: Observation = serde_json::from_str(&text).unwrap();
    assert!(back.value[4].is_nan() && back.value[2] == 1e7, "{text}");
    let minimal = format!(
        r#"{{"epoch": "{}", "value": [1, 2, 3, 0, 0, 0], "present": 7}}"#,
        obs.epoch
    );
    let read: Observation = serde_json::from_str(&minimal).unwrap();
    assert_eq!((read.sigma, read.covariance, read.present), (None, None, 7));
    assert!(serde_json::from_str::<Observation>(r#"{"epoch": "yesterday"}"#).is_err());
}

#[test]
fn a_disposition_writes_its_outcome_and_innovation() {
    const N: usize = 9;
    let nominal = toy_nominal();
    let layout = StateLayout::PVA;
    let ctx = Context::with_nominal(&nominal, &layout);
    let model = ProcessModel::new(Kinematics::RandomWalkAcceleration { q_m2ps5: 1e-4 });
    let p0 = SMatrix::<f64, N, N>::identity() * 100.0;
    let mut filter = Filter::<N>::new(layout, model, liftoff(), SVector::zeros(), p0).unwrap();
    let id = filter
        .add_channel(
            Box::new(LinearChannel::<N>::position(10.0)),
            GateConfig::component(3.0),
        )
        .unwrap();
    let good = filter.process(
        id,
        &Observation::full(at(liftoff(), 1.0), &[1.0, 2.0, 3.0]),
        &ctx,
    );
    let json = serde_json::to_value(&good).unwrap();
    assert_eq!(json["outcome"], serde_json::json!({"Ok": null}));
    assert_eq!(json["dim"], 3);
    assert_eq!(json["innovation"].as_array().unwrap().len(), 6);
    assert_eq!(json["innovation"][0], good.innovation[0]);
    let gross = Observation::full(at(liftoff(), 2.0), &[1e4, 2.0, 3.0]);
    let bad = filter.process(id, &gross, &ctx);
    let json = serde_json::to_value(&bad).unwrap();
    let gate = &json["outcome"]["Err"]["component_gate"];
    assert_eq!(gate["row"], 0, "{json}");
    assert_eq!(gate["k"], 3.0);
    assert!(gate["ratio"].as_f64().unwrap() > 3.0);
    // Earlier than the filter: the reason carries the filter's epoch.
    let late = filter.process(id, &Observation::full(liftoff(), &[0.0; 3]), &ctx);
    let json = serde_json::to_value(&late).unwrap();
    let reversed = &json["outcome"]["Err"]["time_reversed"]["filter_epoch"];
    assert_eq!(reversed.as_str().unwrap(), filter.epoch().to_string());
    assert!(json["nis"].is_null(), "NaN written as null: {json}");
}
