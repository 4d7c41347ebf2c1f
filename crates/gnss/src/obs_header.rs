//! The header of a RINEX 2 or 3 observation file.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::error::{ErrorKind, GnssError};
use crate::obs::ObsHeader;
use crate::sat::{SatId, System};
use crate::text::{col, int, label, real, Lines};
use hifitime::TimeScale;
use nalgebra::Vector3;

/// Reads the header up to `END OF HEADER`.
pub(crate) fn parse_header(lines: &mut Lines<'_>) -> Result<ObsHeader, GnssError> {
    let (n, first) = lines.require("the header")?;
    if label(first) != "RINEX VERSION / TYPE" || col(first, 20, 21) != "O" {
        let found = col(first, 0, 60).trim().to_string();
        return Err(lines.error(
            n,
            ErrorKind::WrongType {
                expected: "RINEX observation",
                found,
            },
        ));
    }
    let version = real(col(first, 0, 9), "version")
        .ok()
        .flatten()
        .unwrap_or(0.0);
    if !(2.0..4.0).contains(&version) {
        return Err(lines.error(n, ErrorKind::Version(col(first, 0, 9).trim().to_string())));
    }
    let mut h = ObsHeader {
        version,
        ..ObsHeader::default()
    };
    let mut current: Option<(System, usize)> = None;
    let mut declared_v2 = 0;
    let mut time_system_named = false;
    loop {
        let (n, line) = lines.require("the header (no END OF HEADER)")?;
        let result = match label(line) {
            "END OF HEADER" => break,
            "MARKER NAME" => {
                h.marker = col(line, 0, 60).trim().to_string();
                Ok(())
            }
            "APPROX POSITION XYZ" => approx(line).map(|p| h.approx_pos_m = p),
            "SYS / # / OBS TYPES" => obs_types(line, &mut h, &mut current),
            "# / TYPES OF OBSERV" if version < 3.0 => {
                crate::obs2::types_line(line, &mut h, &mut declared_v2)
            }
            "GLONASS SLOT / FRQ #" => slots(line, &mut h),
            "INTERVAL" => real(col(line, 0, 10), "interval").map(|v| h.interval_s = v),
            "TIME OF FIRST OBS" => {
                time_system_named = !col(line, 48, 51).trim().is_empty();
                h.time_scale = Some(match col(line, 48, 51).trim() {
                    "GPS" | "" => TimeScale::GPST,
                    "GLO" => TimeScale::UTC,
                    "GAL" => TimeScale::GST,
                    "BDT" => TimeScale::BDT,
                    other => {
                        return Err(
                            lines.error(n, ErrorKind::Header(format!("time system {other:?}")))
                        )
                    }
                });
                Ok(())
            }
            _ => Ok(()),
        };
        result.map_err(|k| lines.error(n, k))?;
    }
    // RINEX 2.11 §5.1: a pure GLONASS file's epochs default to GLONASS
    // time (UTC); GPS files' to GPS time.
    if version < 3.0 && col(first, 40, 41) == "R" && !time_system_named {
        h.time_scale = Some(TimeScale::UTC);
    }
    if h.rinex2_types.len() < declared_v2 {
        return Err(lines.error(
            lines.line(),
            ErrorKind::Header(format!(
                "{declared_v2} observation types declared, {} listed",
                h.rinex2_types.len()
            )),
        ));
    }
    Ok(h)
}

fn approx(line: &str) -> Result<Option<Vector3<f64>>, ErrorKind> {
    let x = real(col(line, 0, 14), "approx x")?;
    let y = real(col(line, 14, 28), "approx y")?;
    let z = real(col(line, 28, 42), "approx z")?;
    Ok(match (x, y, z) {
        (Some(x), Some(y), Some(z)) => Some(Vector3::new(x, y, z)),
        _ => None,
    })
}

fn obs_types(
    line: &str,
    h: &mut ObsHeader,
    current: &mut Option<(System, usize)>,
) -> Result<(), ErrorKind> {
    let letter = col(line, 0, 1);
    if letter != " " && !letter.is_empty() {
        let sys = letter
            .chars()
            .next()
            .and_then(System::from_letter)
            .ok_or_else(|| ErrorKind::Header(format!("unknown system {letter:?}")))?;
        let count = int(col(line, 3, 6), "number of observation types")?;
        let count = usize::try_from(count)
            .ok()
            .filter(|c| *c <= 999)
            .ok_or_else(|| ErrorKind::Header(format!("{count} observation types")))?;
        *current = Some((sys, count));
        h.types.insert(sys, Vec::with_capacity(count));
    }
    let (sys, count) = current.ok_or_else(|| {
        ErrorKind::Header("continuation of SYS / # / OBS TYPES without a system".into())
    })?;
    let list = h.types.entry(sys).or_default();
    for k in 0..13 {
        let t = col(line, 7 + 4 * k, 10 + 4 * k).trim();
        if !t.is_empty() && list.len() < count {
            list.push(t.to_string());
        }
    }
    Ok(())
}

fn slots(line: &str, h: &mut ObsHeader) -> Result<(), ErrorKind> {
    for k in 0..8 {
        let id = col(line, 4 + 7 * k, 7 + 7 * k);
        if id.trim().is_empty() {
            continue;
        }
        let sat = SatId::parse(id)
            .filter(|s| s.system == System::Glonass)
            .ok_or_else(|| ErrorKind::Satellite(id.to_string()))?;
        let k = int(col(line, 8 + 7 * k, 10 + 7 * k), "frequency number")?;
        if !(-7..=13).contains(&k) {
            return Err(ErrorKind::Range(format!(
                "frequency number {k} outside -7..13"
            )));
        }
        h.glonass_channels.insert(sat, k as i8);
    }
    Ok(())
}
