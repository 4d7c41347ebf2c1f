//! Receiver solutions as CSV: `time_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps`
//! (ECEF), optional `sigma_pos_m,sigma_vel_mps`, and optionally the fix's
//! full covariance as the twelve [`PVT_COVARIANCE`] columns; times in s
//! from the `# epoch:` line.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::files::{FileError, Loaded};
use crate::input::{FixCovariance, Measurement, Payload};
use hifitime::{Duration, Epoch};
use nalgebra::{Matrix3, Vector3};

const PVT_REQUIRED: [&str; 7] = ["time_s", "x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps"];
const PVT_SIGMAS: [&str; 2] = ["sigma_pos_m", "sigma_vel_mps"];
/// The covariance columns: the upper triangles (xx, xy, xz, yy, yz, zz) of
/// the ECEF position block, m², then of the velocity block, m²/s². All
/// twelve or none; a row may leave all twelve empty.
pub const PVT_COVARIANCE: [&str; 12] = [
    "cov_xx_m2",
    "cov_xy_m2",
    "cov_xz_m2",
    "cov_yy_m2",
    "cov_yz_m2",
    "cov_zz_m2",
    "cov_vxvx_m2ps2",
    "cov_vxvy_m2ps2",
    "cov_vxvz_m2ps2",
    "cov_vyvy_m2ps2",
    "cov_vyvz_m2ps2",
    "cov_vzvz_m2ps2",
];

/// Reads receiver solutions (see the module); `epoch`, if given, replaces
/// the file's `# epoch:`.
pub fn load_pvt(text: &str, source: &str, epoch: Option<Epoch>) -> Result<Loaded, FileError> {
    let err = |line: usize, what: String| FileError::line(source, line, what);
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

fn is_optional(name: &str) -> bool {
    PVT_SIGMAS.contains(&name) || PVT_COVARIANCE.contains(&name)
}

fn pvt_columns(header: &str) -> Result<Vec<String>, String> {
    let cols: Vec<String> = header.split(',').map(|c| c.trim().to_string()).collect();
    if let Some(bad) = cols
        .iter()
        .find(|c| !PVT_REQUIRED.contains(&c.as_str()) && !is_optional(c))
    {
        return Err(format!("unknown column `{bad}`"));
    }
    let count = |name: &str| cols.iter().filter(|c| *c == name).count();
    if let Some(missing) = PVT_REQUIRED.iter().find(|r| count(r) != 1) {
        return Err(format!("column `{missing}` missing or duplicated"));
    }
    if let Some(twice) = PVT_SIGMAS
        .iter()
        .chain(&PVT_COVARIANCE)
        .find(|c| count(c) > 1)
    {
        return Err(format!("column `{twice}` duplicated"));
    }
    let with_cov = PVT_COVARIANCE.iter().filter(|c| count(c) == 1).count();
    if with_cov != 0 && with_cov != PVT_COVARIANCE.len() {
        return Err(format!(
            "{with_cov} of the {} covariance columns: give all or none",
            PVT_COVARIANCE.len()
        ));
    }
    Ok(cols)
}

/// One row's fields by column name.
struct Row<'a> {
    cols: &'a [String],
    fields: Vec<&'a str>,
}

impl Row<'_> {
    /// The number in column `name`; `None` when the column is absent, or
    /// empty in an optional column.
    fn get(&self, name: &str) -> Result<Option<f64>, String> {
        let Some(text) = self
            .cols
            .iter()
            .position(|c| c == name)
            .and_then(|i| self.fields.get(i))
        else {
            return Ok(None);
        };
        if text.is_empty() && is_optional(name) {
            return Ok(None);
        }
        text.parse::<f64>()
            .map(Some)
            .map_err(|_| format!("column `{name}`: {text:?} is not a number"))
    }

    fn req(&self, name: &str) -> Result<f64, String> {
        self.get(name)?
            .ok_or_else(|| format!("column `{name}` is empty"))
    }

    /// The covariance, if the row gives one (all twelve or none).
    fn covariance(&self) -> Result<Option<Box<FixCovariance>>, String> {
        let mut values = [None; 12];
        for (slot, name) in values.iter_mut().zip(PVT_COVARIANCE) {
            *slot = self.get(name)?;
        }
        covariance_of(values)
    }
}

/// The covariance of the twelve [`PVT_COVARIANCE`] values, in that order:
/// none when none is given, an error when only some are (the CSV columns
/// and the stream's keys alike).
pub fn covariance_of(values: [Option<f64>; 12]) -> Result<Option<Box<FixCovariance>>, String> {
    let given = values.iter().flatten().count();
    match given {
        0 => Ok(None),
        12 => {
            let v = values.map(|x| x.unwrap_or(f64::NAN));
            Ok(Some(Box::new(FixCovariance {
                pos_m2: symmetric(v.get(..6).unwrap_or(&[])),
                vel_m2ps2: symmetric(v.get(6..).unwrap_or(&[])),
            })))
        }
        n => Err(format!("{n} of the 12 covariance fields: give all or none")),
    }
}

/// The symmetric 3×3 matrix of an upper triangle (xx, xy, xz, yy, yz, zz).
fn symmetric(u: &[f64]) -> Matrix3<f64> {
    let at = |k: usize| u.get(k).copied().unwrap_or(f64::NAN);
    Matrix3::new(
        at(0),
        at(1),
        at(2),
        at(1),
        at(3),
        at(4),
        at(2),
        at(4),
        at(5),
    )
}

/// The upper triangle (xx, xy, xz, yy, yz, zz) of a 3×3 matrix.
pub fn upper_triangle(m: &Matrix3<f64>) -> [f64; 6] {
    [
        m[(0, 0)],
        m[(0, 1)],
        m[(0, 2)],
        m[(1, 1)],
        m[(1, 2)],
        m[(2, 2)],
    ]
}

fn pvt_row(
    text: &str,
    cols: &[String],
    t0: Epoch,
    source: &str,
    line: usize,
) -> Result<Measurement, String> {
    let row = Row {
        cols,
        fields: text.split(',').map(str::trim).collect(),
    };
    if row.fields.len() != cols.len() {
        return Err(format!(
            "expected {} fields, found {}",
            cols.len(),
            row.fields.len()
        ));
    }
    let payload = Payload::Pvt {
        r_ecef_m: Vector3::new(row.req("x_m")?, row.req("y_m")?, row.req("z_m")?),
        v_ecef_mps: Vector3::new(row.req("vx_mps")?, row.req("vy_mps")?, row.req("vz_mps")?),
        sigma_pos_m: row.get("sigma_pos_m")?,
        sigma_vel_mps: row.get("sigma_vel_mps")?,
        covariance: row.covariance()?,
    };
    let t_s = row.req("time_s")?;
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
