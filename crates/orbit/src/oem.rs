//! CCSDS OEM (Orbit Ephemeris Message, KVN, CCSDS 502.0-B-2) writer: an
//! estimated trajectory as ephemeris lines with a covariance block per
//! line, in ITRF (Earth-fixed), UTC, km and km/s, as the OPM of the
//! cutoff state ([`crate::opm`]).

use hifitime::{Epoch, TimeScale};
use nalgebra::Vector3;

/// One ephemeris line: epoch, Earth-fixed position and velocity, and the
/// covariance of (x, y, z, vx, vy, vz) in m², m²/s, m²/s².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OemLine {
    /// Epoch.
    pub epoch: Epoch,
    /// Position, ECEF, m.
    pub r_m: Vector3<f64>,
    /// Velocity relative to the Earth, ECEF, m/s.
    pub v_mps: Vector3<f64>,
    /// Covariance, ECEF, SI units.
    pub covariance: [[f64; 6]; 6],
}

/// The frame every Ascent product states (≈ WGS-84).
const FRAME: &str = "ITRF2014";

fn utc(epoch: Epoch) -> String {
    let s = epoch.to_gregorian_str(TimeScale::UTC);
    s.trim_end_matches(" UTC").to_string()
}

/// Writes `lines` (in time order; non-finite or non-increasing ones are
/// left out) as one OEM segment for `object`, or `None` when no line is
/// left.
pub fn write_oem(object: &str, created: Epoch, lines: &[OemLine]) -> Option<String> {
    let mut kept: Vec<&OemLine> = Vec::with_capacity(lines.len());
    for l in lines {
        let finite = l.r_m.iter().chain(l.v_mps.iter()).all(|v| v.is_finite())
            && l.covariance.iter().flatten().all(|v| v.is_finite());
        let later = kept.last().is_none_or(|k| l.epoch > k.epoch);
        if finite && later {
            kept.push(l);
        }
    }
    let (first, last) = (kept.first()?, kept.last()?);
    let mut out = format!(
        "CCSDS_OEM_VERS = 2.0\nCREATION_DATE = {}\nORIGINATOR = ASCENT\n\nMETA_START\n\
         OBJECT_NAME = {object}\nOBJECT_ID = {object}\nCENTER_NAME = EARTH\n\
         REF_FRAME = {FRAME}\nTIME_SYSTEM = UTC\nSTART_TIME = {}\nSTOP_TIME = {}\nMETA_STOP\n\n",
        utc(created),
        utc(first.epoch),
        utc(last.epoch),
    );
    for l in &kept {
        let km = |v: &Vector3<f64>| {
            v.iter()
                .map(|x| format!("{:e}", x / 1e3))
                .collect::<Vec<_>>()
        };
        out += &format!(
            "{} {} {}\n",
            utc(l.epoch),
            km(&l.r_m).join(" "),
            km(&l.v_mps).join(" ")
        );
    }
    out += "\nCOVARIANCE_START\n";
    for l in &kept {
        out += &format!("EPOCH = {}\nCOV_REF_FRAME = {FRAME}\n", utc(l.epoch));
        for (i, row) in l.covariance.iter().enumerate() {
            // m² → km²: every element carries two length units.
            let cells: Vec<String> = row
                .iter()
                .take(i + 1)
                .map(|c| format!("{:e}", c / 1e6))
                .collect();
            out += &cells.join(" ");
            out.push('\n');
        }
    }
    out += "COVARIANCE_STOP\n";
    Some(out)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn lines_in_km_covariance_in_km2_and_bad_lines_left_out() {
        let t0 = Epoch::from_gregorian_utc_at_midnight(2020, 6, 25);
        let mut c = [[0.0; 6]; 6];
        c[0][0] = 4.0e6; // (2 km)²
        c[5][3] = 1.0;
        let line = |dt: f64, x: f64| OemLine {
            epoch: t0 + hifitime::Duration::from_seconds(dt),
            r_m: Vector3::new(x, 2000.0, 3000.0),
            v_mps: Vector3::new(1.0, 2.0, 3.0),
            covariance: c,
        };
        let text = write_oem(
            "V",
            t0,
            &[
                line(0.0, 1000.0),
                line(0.0, 5.0),
                line(1.0, f64::NAN),
                line(2.0, 7000.0),
            ],
        )
        .unwrap();
        assert!(
            text.contains("START_TIME = 2020-06-25T00:00:00\nSTOP_TIME = 2020-06-25T00:00:02\n"),
            "{text}"
        );
        assert!(
            text.contains("2020-06-25T00:00:00 1e0 2e0 3e0 1e-3 2e-3 3e-3\n"),
            "{text}"
        );
        assert_eq!(text.matches("EPOCH = ").count(), 2);
        assert!(
            text.contains("COV_REF_FRAME = ITRF2014\n4e0\n0e0 0e0\n"),
            "{text}"
        );
        assert!(text.contains("0e0 0e0 0e0 1e-6 0e0 0e0\n"), "{text}");
        assert_eq!(write_oem("V", t0, &[line(0.0, f64::NAN)]), None);
    }
}
