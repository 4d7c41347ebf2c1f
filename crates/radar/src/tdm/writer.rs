//! TDM KVN writer: any [`Tdm`] ([`write_tdm_kvn`]), and the radar TDM the
//! simulator writes ([`radar_tdm`]: one segment per station, PATH = 1,2,1,
//! RANGE in km, ANGLE_TYPE = AZEL in degrees, DOPPLER_INSTANTANEOUS (the
//! range-rate) in km/s, time tags at reception).

use super::epoch::{format_tdm_epoch, TimeSystem};
use super::{DataLine, Header, Metadata, Segment, Tdm, TdmFormat};
use crate::measurement::RadarMeasurement;
use hifitime::Epoch;

/// What a radar TDM says about itself.
#[derive(Debug, Clone, PartialEq)]
pub struct TdmWriteOptions {
    /// ORIGINATOR.
    pub originator: String,
    /// PARTICIPANT_2: the vehicle's name.
    pub vehicle: String,
    /// TIME_SYSTEM of every epoch written.
    pub time_system: TimeSystem,
    /// CREATION_DATE.
    pub creation_date: Epoch,
}

/// The TDM holding `measurements`: one segment per station in order of
/// first appearance, measurements in input order within each.
pub fn radar_tdm(measurements: &[RadarMeasurement], options: &TdmWriteOptions) -> Tdm {
    let mut stations: Vec<&str> = Vec::new();
    for m in measurements {
        if !stations.contains(&m.station.as_str()) {
            stations.push(&m.station);
        }
    }
    let segments = stations
        .iter()
        .map(|&name| {
            let mine: Vec<&RadarMeasurement> =
                measurements.iter().filter(|m| m.station == name).collect();
            let kv = |k: &str, v: String| (k.to_string(), v);
            let ts = options.time_system;
            let mut other = vec![kv("MODE", "SEQUENTIAL".into())];
            if let (Some(a), Some(b)) = (mine.first(), mine.last()) {
                other.insert(0, kv("START_TIME", format_tdm_epoch(a.epoch, ts)));
                other.insert(1, kv("STOP_TIME", format_tdm_epoch(b.epoch, ts)));
            }
            other.extend([
                kv("TIMETAG_REF", "RECEIVE".into()),
                kv("RANGE_MODE", "CONSTANT".into()),
                kv("RANGE_MODULUS", "0".into()),
                kv("RANGE_UNITS", "km".into()),
                kv("ANGLE_TYPE", "AZEL".into()),
                kv("CORRECTIONS_APPLIED", "NO".into()),
            ]);
            let data = mine.iter().flat_map(|m| data_lines(m)).collect();
            Segment {
                line: 0,
                metadata: Metadata {
                    comments: vec!["two-way range (up + down)/2, tagged at reception".into()],
                    time_system: ts,
                    participants: vec![(1, name.to_string()), (2, options.vehicle.clone())],
                    path: Some(vec![1, 2, 1]),
                    other,
                },
                data_comments: Vec::new(),
                data,
            }
        })
        .collect();
    Tdm {
        version: "1.0".into(),
        header: Header {
            comments: vec!["written by ascent-radar".into()],
            creation_date: format_tdm_epoch(options.creation_date, TimeSystem::Utc),
            originator: options.originator.clone(),
            other: Vec::new(),
        },
        segments,
        format: TdmFormat::Kvn,
    }
}

fn data_lines(m: &RadarMeasurement) -> Vec<DataLine> {
    let line = |keyword: &str, value: f64| DataLine {
        keyword: keyword.into(),
        epoch: m.epoch,
        value,
        line: 0,
    };
    let mut out = Vec::new();
    if let Some(r) = m.range_m {
        out.push(line("RANGE", r / 1000.0));
    }
    if let Some(a) = m.az_rad {
        out.push(line("ANGLE_1", a.to_degrees()));
    }
    if let Some(e) = m.el_rad {
        out.push(line("ANGLE_2", e.to_degrees()));
    }
    if let Some(rr) = m.range_rate_mps {
        out.push(line("DOPPLER_INSTANTANEOUS", rr / 1000.0));
    }
    out
}

/// Writes a TDM as KVN. Numbers are written in Rust's shortest exact form,
/// so reading the text back gives the same `f64`s; epochs to the nanosecond.
pub fn write_tdm_kvn(tdm: &Tdm) -> String {
    let mut out = format!("CCSDS_TDM_VERS = {}\n", tdm.version);
    let comments = |out: &mut String, cs: &[String]| {
        for c in cs {
            out.push_str(&format!("COMMENT {c}\n"));
        }
    };
    comments(&mut out, &tdm.header.comments);
    out.push_str(&format!("CREATION_DATE = {}\n", tdm.header.creation_date));
    out.push_str(&format!("ORIGINATOR = {}\n", tdm.header.originator));
    for (k, v) in &tdm.header.other {
        out.push_str(&format!("{k} = {v}\n"));
    }
    for s in &tdm.segments {
        let m = &s.metadata;
        out.push_str("\nMETA_START\n");
        comments(&mut out, &m.comments);
        out.push_str(&format!("TIME_SYSTEM = {}\n", m.time_system.name()));
        for (n, name) in &m.participants {
            out.push_str(&format!("PARTICIPANT_{n} = {name}\n"));
        }
        if let Some(p) = &m.path {
            let p: Vec<String> = p.iter().map(u8::to_string).collect();
            out.push_str(&format!("PATH = {}\n", p.join(",")));
        }
        for (k, v) in &m.other {
            out.push_str(&format!("{k} = {v}\n"));
        }
        out.push_str("META_STOP\n\nDATA_START\n");
        comments(&mut out, &s.data_comments);
        for d in &s.data {
            let e = format_tdm_epoch(d.epoch, m.time_system);
            out.push_str(&format!("{} = {e} {:?}\n", d.keyword, d.value));
        }
        out.push_str("DATA_STOP\n");
    }
    out
}
