//! Recorded measurements from files, as the pipeline's [`Measurement`]s:
//! radar (CSV or CCSDS TDM), RINEX 3 observations (C1C, D1C) and receiver
//! solutions (CSV). Lines a reader cannot use are returned as notes with
//! their place and reason, never dropped silently.

use crate::input::{Measurement, Payload};
use ascent_gnss::model::wavelength_m;
use ascent_gnss::{SatelliteSource, System};
use ascent_radar::measurement::RadarMeasurement;
use hifitime::{Duration, Epoch};
use nalgebra::Vector3;
use thiserror::Error;

/// A file that could not be read, with where.
#[derive(Debug, Error)]
#[error("{0}")]
pub struct FileError(pub String);

/// Measurements read from a file, and what was left out of it and why.
#[derive(Debug, Default)]
pub struct Loaded {
    /// The measurements, in file order.
    pub measurements: Vec<Measurement>,
    /// `file:line: reason` of each data line not turned into a measurement.
    pub notes: Vec<String>,
}

fn from_radar(m: RadarMeasurement) -> Measurement {
    let origin = format!("{}:{}", m.origin.source_name, m.origin.line);
    Measurement {
        epoch: m.epoch,
        payload: Payload::Radar(m),
        origin,
        fault: None,
    }
}

/// Reads a radar file: CCSDS TDM (KVN or XML) or the contract's CSV.
pub fn load_radar(text: &str, source: &str, epoch: Option<Epoch>) -> Result<Loaded, FileError> {
    let first = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .unwrap_or("");
    let is_tdm = first.starts_with("CCSDS_TDM_VERS") || first.starts_with('<');
    if is_tdm {
        let tdm =
            ascent_radar::tdm::read_tdm(text, source).map_err(|e| FileError(e.to_string()))?;
        let data = tdm.radar_measurements(source);
        let notes = data
            .skipped
            .iter()
            .map(|s| {
                format!(
                    "{source}:{}: {} skipped: {}",
                    s.line,
                    s.keyword,
                    s.reason.code()
                )
            })
            .collect();
        return Ok(Loaded {
            measurements: by_station_in_time(data.measurements),
            notes,
        });
    }
    let csv = ascent_radar::csv::read_radar_csv(text, source, epoch)
        .map_err(|e| FileError(e.to_string()))?;
    Ok(Loaded {
        measurements: by_station_in_time(csv.measurements),
        notes: Vec::new(),
    })
}

/// One file may hold several stations one after another (a TDM writes a
/// segment per station): each station's measurements, in the file's own
/// order, merged into one stream by time, so that a station's later
/// segment is not refused as going back in time while a station whose own
/// tags go backwards still is.
fn by_station_in_time(measurements: Vec<RadarMeasurement>) -> Vec<Measurement> {
    let mut stations: Vec<(String, Vec<Measurement>)> = Vec::new();
    for m in measurements {
        match stations.iter_mut().find(|(name, _)| *name == m.station) {
            Some((_, list)) => list.push(from_radar(m)),
            None => stations.push((m.station.clone(), vec![from_radar(m)])),
        }
    }
    crate::run::merge_by_time(stations.into_iter().map(|(_, list)| list).collect())
}

/// Reads a RINEX 3 observation file: C1C as pseudoranges and −λ·D1C as
/// pseudorange-rates, for GPS and GLONASS. `source` gives the GLONASS
/// frequency channels when the file's header lacks them.
pub fn load_obs(
    text: &str,
    name: &str,
    satellites: Option<&dyn SatelliteSource>,
) -> Result<Loaded, FileError> {
    let obs = ascent_gnss::obs::parse_obs(name, text).map_err(|e| FileError(e.to_string()))?;
    let mut out = Loaded::default();
    for (k, e) in obs.epochs.iter().enumerate() {
        let origin = format!("{name}:epoch {}", k + 1);
        for s in e
            .sats
            .iter()
            .filter(|s| matches!(s.sat.system, System::Gps | System::Glonass))
        {
            if let Some(pr_m) = s.c1c_m {
                let payload = Payload::Pseudorange { sat: s.sat, pr_m };
                out.measurements.push(Measurement {
                    epoch: e.epoch,
                    payload,
                    origin: origin.clone(),
                    fault: None,
                });
            }
            let Some(d_hz) = s.d1c_hz else { continue };
            let channel = obs
                .header
                .glonass_channels
                .get(&s.sat)
                .copied()
                .or_else(|| satellites.and_then(|src| src.glonass_channel(s.sat)));
            match wavelength_m(s.sat, channel) {
                Some(lambda_m) => {
                    let payload = Payload::PseudorangeRate {
                        sat: s.sat,
                        prr_mps: -lambda_m * d_hz,
                    };
                    out.measurements.push(Measurement {
                        epoch: e.epoch,
                        payload,
                        origin: origin.clone(),
                        fault: None,
                    });
                }
                None => out.notes.push(format!(
                    "{origin}: {} D1C skipped: no GLONASS frequency channel",
                    s.sat
                )),
            }
        }
    }
    Ok(out)
}

/// Reads receiver solutions: CSV `time_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps`
/// (ECEF) with optional `sigma_pos_m,sigma_vel_mps`, times from `# epoch:`
/// or `epoch`.
pub fn load_pvt(text: &str, source: &str, epoch: Option<Epoch>) -> Result<Loaded, FileError> {
    let err = |line: usize, what: String| FileError(format!("{source}:{line}: {what}"));
    let mut file_epoch = None;
    let mut columns: Option<Vec<String>> = None;
    let mut out = Loaded::default();
    for (i, raw) in text.lines().enumerate() {
        let (line, t) = (i + 1, raw.trim());
        if t.is_empty() {
            continue;
        }
        if let Some(c) = t.strip_prefix('#') {
            if let Some(v) = c.trim().strip_prefix("epoch:") {
                file_epoch =
                    Some(ascent_core::time::parse_epoch(v).map_err(|e| err(line, e.to_string()))?);
            }
            continue;
        }
        let Some(cols) = &columns else {
            columns = Some(pvt_columns(t).map_err(|w| err(line, w))?);
            continue;
        };
        let t0 = epoch
            .or(file_epoch)
            .ok_or_else(|| err(line, "no `# epoch:` line and no --epoch".into()))?;
        out.measurements
            .push(pvt_row(t, cols, t0, source, line).map_err(|w| err(line, w))?);
    }
    if columns.is_none() {
        return Err(err(
            0,
            "no column header (time_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps)".into(),
        ));
    }
    Ok(out)
}

const PVT_REQUIRED: [&str; 7] = ["time_s", "x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps"];
const PVT_OPTIONAL: [&str; 2] = ["sigma_pos_m", "sigma_vel_mps"];

fn pvt_columns(header: &str) -> Result<Vec<String>, String> {
    let cols: Vec<String> = header.split(',').map(|c| c.trim().to_string()).collect();
    if let Some(bad) = cols
        .iter()
        .find(|c| !PVT_REQUIRED.contains(&c.as_str()) && !PVT_OPTIONAL.contains(&c.as_str()))
    {
        return Err(format!("unknown column `{bad}`"));
    }
    if let Some(missing) = PVT_REQUIRED
        .iter()
        .find(|r| cols.iter().filter(|c| c == r).count() != 1)
    {
        return Err(format!("column `{missing}` missing or duplicated"));
    }
    Ok(cols)
}

fn pvt_row(
    text: &str,
    cols: &[String],
    t0: Epoch,
    source: &str,
    line: usize,
) -> Result<Measurement, String> {
    let fields: Vec<&str> = text.split(',').map(str::trim).collect();
    if fields.len() != cols.len() {
        return Err(format!(
            "expected {} fields, found {}",
            cols.len(),
            fields.len()
        ));
    }
    let get = |name: &str| -> Result<Option<f64>, String> {
        match cols.iter().position(|c| c == name) {
            None => Ok(None),
            Some(i) if fields[i].is_empty() && PVT_OPTIONAL.contains(&name) => Ok(None),
            Some(i) => fields[i]
                .parse::<f64>()
                .map(Some)
                .map_err(|_| format!("column `{name}`: {:?} is not a number", fields[i])),
        }
    };
    let req = |name: &str| get(name)?.ok_or_else(|| format!("column `{name}` is empty"));
    let payload = Payload::Pvt {
        r_ecef_m: Vector3::new(req("x_m")?, req("y_m")?, req("z_m")?),
        v_ecef_mps: Vector3::new(req("vx_mps")?, req("vy_mps")?, req("vz_mps")?),
        sigma_pos_m: get("sigma_pos_m")?,
        sigma_vel_mps: get("sigma_vel_mps")?,
        covariance: None,
    };
    let t_s = req("time_s")?;
    if !t_s.is_finite() {
        return Err(format!("time_s = {t_s} is not finite"));
    }
    Ok(Measurement {
        epoch: t0 + Duration::from_seconds(t_s),
        payload,
        origin: format!("{source}:{line}"),
        fault: None,
    })
}
