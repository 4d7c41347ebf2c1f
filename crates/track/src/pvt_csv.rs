//! Receiver solutions as CSV: `time_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps`
//! (ECEF), optional `sigma_pos_m,sigma_vel_mps`, and optionally the fix's
//! full covariance as the twelve [`PVT_COVARIANCE`] columns; times in s
//! from the `# epoch:` line.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::files::{FileError, Loaded};
use crate::input::{FixCovariance, GnssMeasurement, Measurement, Payload};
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
    let mut rows = PvtCsvRows::new(source, epoch);
    let mut out = Loaded::default();
    for (i, raw) in text.lines().enumerate() {
        out.measurements.extend(rows.line(i + 1, raw)?);
    }
    rows.finish()?;
    Ok(out)
}

/// The receiver-solution CSV read one line at a time, so that a file of
/// any length is read in bounded memory ([`load_pvt`] is this over a whole
/// text).
#[derive(Debug, Clone)]
pub struct PvtCsvRows {
    source: String,
    epoch: Option<Epoch>,
    file_epoch: Option<Epoch>,
    columns: Option<Vec<String>>,
}

impl PvtCsvRows {
    /// A reader of the file `source` (named in errors and origins); `epoch`,
    /// if given, replaces the file's `# epoch:`.
    pub fn new(source: &str, epoch: Option<Epoch>) -> Self {
        Self {
            source: source.to_string(),
            epoch,
            file_epoch: None,
            columns: None,
        }
    }

    /// Takes line `line` (1-based) of the file: a data row gives its fix;
    /// a comment, blank or header line gives none.
    pub fn line(&mut self, line: usize, raw: &str) -> Result<Option<Measurement>, FileError> {
        let err = |what: String| FileError::line(&self.source, line, what);
        let t = raw.trim();
        if t.is_empty() {
            return Ok(None);
        }
        if let Some(c) = t.strip_prefix('#') {
            if let Some(v) = c.trim().strip_prefix("epoch:") {
                let parsed = ascent_core::time::parse_epoch(v).map_err(|e| err(e.to_string()))?;
                self.file_epoch = Some(parsed);
            }
            return Ok(None);
        }
        let Some(cols) = &self.columns else {
            self.columns = Some(pvt_columns(t).map_err(err)?);
            return Ok(None);
        };
        let t0 = self
            .epoch
            .or(self.file_epoch)
            .ok_or_else(|| err("no `# epoch:` line and no --epoch".into()))?;
        pvt_row(t, cols, t0, &self.source, line)
            .map(Some)
            .map_err(err)
    }

    /// Ends the file: an error if it had no column header.
    pub fn finish(&self) -> Result<(), FileError> {
        match self.columns {
            Some(_) => Ok(()),
            None => Err(FileError::line(
                &self.source,
                0,
                "no column header (time_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps)",
            )),
        }
    }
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
        covariance_of(values).map_err(|e| e.to_string())
    }
}

/// Some of the twelve covariance fields given, not all.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("{given} of the 12 covariance fields: give all or none")]
pub struct PartialCovariance {
    /// How many were given.
    pub given: usize,
}

/// The covariance of the twelve [`PVT_COVARIANCE`] values, in that order:
/// none when none is given, an error when only some are (the CSV columns
/// and the stream's keys alike).
pub fn covariance_of(
    values: [Option<f64>; 12],
) -> Result<Option<Box<FixCovariance>>, PartialCovariance> {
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
        given => Err(PartialCovariance { given }),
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
    let payload = Payload::Gnss(GnssMeasurement::Pvt {
        r_ecef_m: Vector3::new(row.req("x_m")?, row.req("y_m")?, row.req("z_m")?),
        v_ecef_mps: Vector3::new(row.req("vx_mps")?, row.req("vy_mps")?, row.req("vz_mps")?),
        sigma_pos_m: row.get("sigma_pos_m")?,
        sigma_vel_mps: row.get("sigma_vel_mps")?,
        covariance: row.covariance()?,
    });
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
