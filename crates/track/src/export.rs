//! Writing measurements back out: receiver solutions as the contract's
//! CSV, and every measurement as the time-ordered NDJSON stream that
//! `ascent stream` reads (CONTRACT, "Stream records").

use crate::input::{GnssMeasurement, Measurement, Payload};
use crate::pvt_csv::{upper_triangle, PVT_COVARIANCE};
use ascent_radar::measurement::COMPONENT_KEYS;
use hifitime::Epoch;
use serde_json::{json, Value};

/// Receiver solutions as `time_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,sigma_pos_m,sigma_vel_mps`
/// and the twelve covariance columns ([`PVT_COVARIANCE`], empty for a fix
/// without one), with times in s from `epoch` (written as `# epoch:`).
pub fn pvt_csv(measurements: &[Measurement], epoch: Epoch) -> String {
    let mut out = format!("# epoch: {}\n", ascent_core::time::format_gpst(epoch));
    out += "time_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,sigma_pos_m,sigma_vel_mps,";
    out += &PVT_COVARIANCE.join(",");
    out.push('\n');
    let opt = |v: &Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
    for m in measurements {
        if let Payload::Gnss(GnssMeasurement::Pvt {
            r_ecef_m: r,
            v_ecef_mps: v,
            sigma_pos_m,
            sigma_vel_mps,
            covariance,
        }) = &m.payload
        {
            let t = (m.epoch - epoch).to_seconds();
            let cov: Vec<String> = match covariance {
                Some(c) => upper_triangle(&c.pos_m2)
                    .iter()
                    .chain(&upper_triangle(&c.vel_m2ps2))
                    .map(f64::to_string)
                    .collect(),
                None => vec![String::new(); PVT_COVARIANCE.len()],
            };
            out += &format!(
                "{t},{},{},{},{},{},{},{},{},{}\n",
                r.x,
                r.y,
                r.z,
                v.x,
                v.y,
                v.z,
                opt(sigma_pos_m),
                opt(sigma_vel_mps),
                cov.join(",")
            );
        }
    }
    out
}

/// One measurement as a stream record; `t_s` from lift-off.
pub fn stream_record(m: &Measurement, liftoff: Epoch) -> Value {
    let t_s = (m.epoch - liftoff).to_seconds();
    match &m.payload {
        Payload::Radar(r) => {
            let mut v = json!({ "kind": "radar", "t_s": t_s, "station": r.station });
            for (key, value) in COMPONENT_KEYS.iter().zip(r.values()) {
                if let Some(x) = value {
                    v[*key] = json!(x);
                }
            }
            v
        }
        Payload::Gnss(GnssMeasurement::Pseudorange { sat, pr_m }) => {
            json!({ "kind": "pseudorange", "t_s": t_s, "sat": sat.to_string(), "pr_m": pr_m })
        }
        Payload::Gnss(GnssMeasurement::PseudorangeRate { sat, prr_mps }) => {
            json!({ "kind": "pseudorange_rate", "t_s": t_s, "sat": sat.to_string(), "prr_mps": prr_mps })
        }
        Payload::Gnss(GnssMeasurement::Pvt {
            r_ecef_m: r,
            v_ecef_mps: v,
            sigma_pos_m,
            sigma_vel_mps,
            covariance,
        }) => {
            let mut out = json!({
                "kind": "pvt", "t_s": t_s,
                "x_m": r.x, "y_m": r.y, "z_m": r.z, "vx_mps": v.x, "vy_mps": v.y, "vz_mps": v.z,
            });
            if let Value::Object(obj) = &mut out {
                for (key, value) in [
                    ("sigma_pos_m", sigma_pos_m),
                    ("sigma_vel_mps", sigma_vel_mps),
                ] {
                    if let Some(x) = value {
                        obj.insert(key.into(), json!(x));
                    }
                }
                if let Some(c) = covariance {
                    let values = upper_triangle(&c.pos_m2)
                        .into_iter()
                        .chain(upper_triangle(&c.vel_m2ps2));
                    for (key, x) in PVT_COVARIANCE.iter().zip(values) {
                        obj.insert((*key).into(), json!(x));
                    }
                }
            }
            out
        }
    }
}

/// Every measurement as NDJSON, one record a line, in the given order.
pub fn stream_ndjson(measurements: &[Measurement], liftoff: Epoch) -> String {
    let mut out = String::new();
    for m in measurements {
        out += &stream_record(m, liftoff).to_string();
        out.push('\n');
    }
    out
}
