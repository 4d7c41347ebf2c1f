//! CCSDS OPM (Orbit Parameter Message, KVN) reader for a reference state:
//! the epoch and the Cartesian state vector, in an Earth-fixed ITRF frame or
//! in TOD (true of date). Both have Z along the true pole, and every
//! first-orbit parameter is invariant under a rotation about Z, so the
//! first orbit of either follows without the Earth's rotation angle.
//! Other frames (EME2000, GCRF) would need precession and nutation and are
//! refused with a message.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::first_orbit::{FirstOrbit, OrbitError};
use ascent_core::earth::Ellipsoid;
use hifitime::Epoch;
use nalgebra::Vector3;
use thiserror::Error;

/// The frame of an OPM state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OpmFrame {
    /// An ITRF realisation (Earth-fixed, ≈ WGS-84).
    Itrf,
    /// True of date (inertial, true equator and equinox of date).
    Tod,
}

/// The reference state an OPM gives.
#[derive(Debug, Clone, PartialEq)]
pub struct OpmState {
    /// OBJECT_NAME.
    pub object: String,
    /// EPOCH (GPST inside).
    pub epoch: Epoch,
    /// REF_FRAME.
    pub frame: OpmFrame,
    /// Position, m.
    pub r_m: Vector3<f64>,
    /// Velocity, m/s (Earth-relative in ITRF).
    pub v_mps: Vector3<f64>,
}

/// An OPM that cannot be used, with where.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{}: {message}", ascent_core::place::Place(source_name, *line))]
pub struct OpmError {
    /// The file.
    pub source_name: String,
    /// 1-based line (0: the file as a whole).
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

/// Keywords whose values must be numbers when present (state, Keplerian
/// elements, spacecraft parameters, covariance and manoeuvres).
const NUMERIC: [&str; 17] = [
    "X",
    "Y",
    "Z",
    "X_DOT",
    "Y_DOT",
    "Z_DOT",
    "SEMI_MAJOR_AXIS",
    "ECCENTRICITY",
    "INCLINATION",
    "RA_OF_ASC_NODE",
    "ARG_OF_PERICENTER",
    "TRUE_ANOMALY",
    "MEAN_ANOMALY",
    "GM",
    "MASS",
    "SOLAR_RAD_AREA",
    "DRAG_AREA",
];
const STATE: [&str; 6] = ["X", "Y", "Z", "X_DOT", "Y_DOT", "Z_DOT"];

/// Reads an OPM KVN; `source` names it in errors.
pub fn read_opm(text: &str, source: &str) -> Result<OpmState, OpmError> {
    let err = |line: usize, message: String| OpmError {
        source_name: source.to_string(),
        line,
        message,
    };
    let mut state = [None; 6];
    let (mut epoch, mut frame, mut scale, mut object) = (None, None, None, String::new());
    let mut saw_version = false;
    for (i, raw) in text.lines().enumerate() {
        let (line, t) = (i + 1, raw.trim());
        if t.is_empty() || t.starts_with("COMMENT") {
            continue;
        }
        let (key, value) = t
            .split_once('=')
            .ok_or_else(|| err(line, format!("expected KEY = VALUE, found {t:?}")))?;
        let (key, value) = (key.trim(), value.trim());
        let (value, unit) = match value.split_once('[') {
            Some((v, u)) => (v.trim(), Some(u.trim_end_matches(']').trim())),
            None => (value, None),
        };
        match key {
            "CCSDS_OPM_VERS" => saw_version = true,
            "OBJECT_NAME" => object = value.to_string(),
            "CENTER_NAME" if value != "EARTH" => {
                return Err(err(line, format!("CENTER_NAME {value} is not EARTH")))
            }
            "REF_FRAME" => frame = Some((value.to_string(), line)),
            "TIME_SYSTEM" => scale = Some((value.to_string(), line)),
            "EPOCH" => epoch = Some((value.to_string(), line)),
            _ if NUMERIC.contains(&key) => {
                let v = value.parse::<f64>().ok().filter(|v| v.is_finite());
                let v = v.ok_or_else(|| err(line, format!("{key}: {value:?} is not a number")))?;
                if let Some((_, slot)) = STATE.iter().zip(&mut state).find(|(s, _)| **s == key) {
                    if unit.is_some_and(|u| u != "km" && u != "km/s") {
                        return Err(err(
                            line,
                            format!("{key}: unit [{}] (expected km, km/s)", unit.unwrap_or("")),
                        ));
                    }
                    *slot = Some(v * 1e3);
                }
            }
            _ => {}
        }
    }
    if !saw_version {
        return Err(err(1, "not an OPM (no CCSDS_OPM_VERS)".into()));
    }
    let (scale_text, scale_line) = scale.ok_or_else(|| err(0, "missing TIME_SYSTEM".into()))?;
    if !matches!(scale_text.as_str(), "UTC" | "TAI" | "GPS" | "TT") {
        return Err(err(
            scale_line,
            format!("TIME_SYSTEM {scale_text} is not supported (UTC, TAI, GPS, TT)"),
        ));
    }
    let (epoch_text, epoch_line) = epoch.ok_or_else(|| err(0, "missing EPOCH".into()))?;
    let suffix = if scale_text == "GPS" {
        "GPST"
    } else {
        scale_text.as_str()
    };
    let epoch = ascent_core::time::parse_epoch(&format!("{epoch_text} {suffix}"))
        .map_err(|e| err(epoch_line, e.reason))?;
    let (frame_text, frame_line) = frame.ok_or_else(|| err(0, "missing REF_FRAME".into()))?;
    let frame = match frame_text.as_str() {
        f if f.starts_with("ITRF") => OpmFrame::Itrf,
        "TOD" => OpmFrame::Tod,
        f => {
            return Err(err(
                frame_line,
                format!("REF_FRAME {f} is not supported (an ITRF frame or TOD)"),
            ))
        }
    };
    let mut s = [0.0; 6];
    for ((slot, v), name) in s.iter_mut().zip(state).zip(STATE) {
        *slot = v.ok_or_else(|| err(0, format!("missing {name}")))?;
    }
    Ok(OpmState {
        object,
        epoch,
        frame,
        r_m: Vector3::new(s[0], s[1], s[2]),
        v_mps: Vector3::new(s[3], s[4], s[5]),
    })
}

/// The covariance keywords of an OPM (CCSDS 502.0-B-3, §3.2.4), the lower
/// triangle of (x, y, z, ẋ, ẏ, ż) row by row.
const COVARIANCE_KEYS: [&str; 6] = ["X", "Y", "Z", "X_DOT", "Y_DOT", "Z_DOT"];

/// Writes an Earth-fixed state as an OPM KVN (REF_FRAME ITRF2014,
/// TIME_SYSTEM UTC, km and km/s), e.g. the reference the simulator knows.
pub fn write_opm(
    object: &str,
    epoch: Epoch,
    r_ecef_m: &Vector3<f64>,
    v_ecef_mps: &Vector3<f64>,
) -> String {
    write_opm_with_covariance(object, epoch, r_ecef_m, v_ecef_mps, None)
}

/// As [`write_opm`], with the state's 6×6 covariance (m², m²/s, m²/s²;
/// rows and columns x, y, z, vx, vy, vz) as the OPM covariance block, in
/// the standard's km², km²/s and km²/s² (`CX_X` … `CZ_DOT_Z_DOT`).
pub fn write_opm_with_covariance(
    object: &str,
    epoch: Epoch,
    r_ecef_m: &Vector3<f64>,
    v_ecef_mps: &Vector3<f64>,
    covariance: Option<&[[f64; 6]; 6]>,
) -> String {
    let mut out = state_vector(object, epoch, r_ecef_m, v_ecef_mps);
    if let Some(c) = covariance {
        out += "COV_REF_FRAME = ITRF2014\n";
        for (i, (row, values)) in COVARIANCE_KEYS.iter().zip(c).enumerate() {
            for (col, value) in COVARIANCE_KEYS.iter().zip(values).take(i + 1) {
                // m² → km²: every element carries two length units.
                out += &format!("C{row}_{col} = {:e}\n", value / 1e6);
            }
        }
    }
    out
}

fn state_vector(
    object: &str,
    epoch: Epoch,
    r_ecef_m: &Vector3<f64>,
    v_ecef_mps: &Vector3<f64>,
) -> String {
    let when = epoch.to_gregorian_str(hifitime::TimeScale::UTC);
    let when = when.trim_end_matches(" UTC");
    let mut out = String::from("CCSDS_OPM_VERS = 3.0\n");
    out += &format!("CREATION_DATE = {when}\nORIGINATOR = ASCENT\n");
    out += &format!("OBJECT_NAME = {object}\nOBJECT_ID = {object}\nCENTER_NAME = EARTH\n");
    out += &format!("REF_FRAME = ITRF2014\nTIME_SYSTEM = UTC\nEPOCH = {when}\n");
    for (k, v) in ["X", "Y", "Z"].iter().zip(r_ecef_m.iter()) {
        out += &format!("{k} = {} [km]\n", v / 1e3);
    }
    for (k, v) in ["X_DOT", "Y_DOT", "Z_DOT"].iter().zip(v_ecef_mps.iter()) {
        out += &format!("{k} = {} [km/s]\n", v / 1e3);
    }
    out
}

impl OpmState {
    /// The first orbit of this state.
    pub fn first_orbit(&self, ell: &Ellipsoid) -> Result<FirstOrbit, OrbitError> {
        match self.frame {
            OpmFrame::Itrf => FirstOrbit::from_ecef(&self.r_m, &self.v_mps, ell),
            OpmFrame::Tod => FirstOrbit::from_inertial(&self.r_m, &self.v_mps, ell),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn testdata(name: &str) -> String {
        std::fs::read_to_string(format!(
            "{}/../../testdata/ccsds/{name}",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap()
    }

    #[test]
    fn the_covariance_block_is_the_standards_lower_triangle_in_km() {
        // C[i][j] = 1e6·(10 i + j) m²: each keyword must carry 10 i + j
        // km², in the order CCSDS 502.0-B-3 lists them (§3.2.4).
        let c: [[f64; 6]; 6] = std::array::from_fn(|i| {
            std::array::from_fn(|j| 1e6 * (10 * i.max(j) + i.min(j)) as f64)
        });
        let epoch = ascent_core::time::parse_epoch("2020-06-25T06:09:18 UTC").unwrap();
        let r = Vector3::new(93_744.3, 4_106_739.2, 5_111_277.3);
        let v = Vector3::new(-7_470.8, -573.5, 587.0);
        let text = write_opm_with_covariance("LAUNCHER", epoch, &r, &v, Some(&c));
        let block: Vec<(&str, f64)> = text
            .lines()
            .skip_while(|l| !l.starts_with("COV_REF_FRAME"))
            .skip(1)
            .map(|l| {
                let (k, v) = l.split_once(" = ").unwrap();
                (k, v.parse().unwrap())
            })
            .collect();
        let order = [
            "CX_X",
            "CY_X",
            "CY_Y",
            "CZ_X",
            "CZ_Y",
            "CZ_Z",
            "CX_DOT_X",
            "CX_DOT_Y",
            "CX_DOT_Z",
            "CX_DOT_X_DOT",
            "CY_DOT_X",
            "CY_DOT_Y",
            "CY_DOT_Z",
            "CY_DOT_X_DOT",
            "CY_DOT_Y_DOT",
            "CZ_DOT_X",
            "CZ_DOT_Y",
            "CZ_DOT_Z",
            "CZ_DOT_X_DOT",
            "CZ_DOT_Y_DOT",
            "CZ_DOT_Z_DOT",
        ];
        let expected = [0, 10, 11, 20, 21, 22, 30, 31, 32, 33, 40, 41, 42, 43, 44];
        assert_eq!(block.iter().map(|b| b.0).collect::<Vec<_>>(), order);
        for ((key, km2), want) in block
            .iter()
            .zip(expected.iter().chain(&[50, 51, 52, 53, 54, 55]))
        {
            assert_eq!(*km2, f64::from(*want), "{key}");
        }
        // The state still reads back, the covariance keywords are accepted.
        let back = read_opm(&text, "cutoff.opm").unwrap();
        assert!((back.r_m - r).norm() < 1e-6 && (back.v_mps - v).norm() < 1e-9);
    }

    #[test]
    fn reads_the_blue_book_itrf_example() {
        let s = read_opm(&testdata("OPMExample1.txt"), "OPMExample1.txt").unwrap();
        assert_eq!((s.object.as_str(), s.frame), ("GODZILLA 5", OpmFrame::Itrf));
        assert_eq!(s.r_m, Vector3::new(6_503_514.0, 1_239_647.0, -717_490.0));
        assert!((s.v_mps - Vector3::new(-873.16, 8_740.42, -4_191.076)).norm() < 1e-9);
        assert_eq!(
            s.epoch,
            ascent_core::time::parse_epoch("1998-12-18T14:28:15.1172 UTC").unwrap()
        );
        assert!(s.first_orbit(&ascent_core::earth::WGS84).is_ok());
    }

    #[test]
    fn tod_with_units_reads_and_eme2000_is_refused() {
        let text = testdata("OPMExample2.txt");
        let s = read_opm(&text, "OPMExample2.txt").unwrap();
        assert_eq!(s.frame, OpmFrame::Tod);
        // Its Keplerian block gives a = 41399.5 km, i = 0.1177°: the state agrees.
        let o = s.first_orbit(&ascent_core::earth::WGS84).unwrap();
        assert!((o.incl_deg - 0.117746).abs() < 1e-3, "{o:?}");
        let a_km = ascent_core::earth::WGS84.a_m / 1e3 + (o.hmin_km + o.hmax_km) / 2.0;
        assert!((a_km - 41_399.512_3).abs() < 0.5, "{a_km}");
        let e = read_opm(&text.replace("= TOD", "= EME2000"), "x.txt").unwrap_err();
        assert!(
            e.to_string().starts_with("x.txt:12: REF_FRAME EME2000"),
            "{e}"
        );
    }

    #[test]
    fn written_opm_reads_back() {
        let epoch = ascent_core::time::parse_epoch("2020-06-25T06:09:37.123456 UTC").unwrap();
        let (r, v) = (
            Vector3::new(1.9e6, 4.1e6, 5.1e6),
            Vector3::new(-7470.5, -569.25, 593.125),
        );
        let s = read_opm(&write_opm("SIM", epoch, &r, &v), "w.opm").unwrap();
        assert!((s.epoch - epoch).to_seconds().abs() < 1e-6);
        assert!((s.r_m - r).norm() < 1e-6 && (s.v_mps - v).norm() < 1e-9);
    }

    #[test]
    fn the_malformed_example_names_its_line() {
        let e = read_opm(&testdata("OPM-number-format-error.txt"), "bad.txt").unwrap_err();
        assert_eq!(e.line, 17, "{e}");
        assert!(e.message.contains("SEMI_MAJOR_AXIS"), "{e}");
        assert!(read_opm("hello", "h.txt").is_err());
    }
}
