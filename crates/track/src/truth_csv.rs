//! The true trajectory of a recorded flight (`ascent process --truth`), to
//! score the estimate against as the paper scored it against reference
//! vectors. Either the contract's nominal CSV (it has a `# frame:` line),
//! or a trajectory CSV: `t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps` in ECEF,
//! seconds from the nominal's lift-off, further columns ignored (so
//! Ascent's own `trajectory_<mode>.csv` reads back).

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::files::FileError;
use ascent_core::hermite::Node;
use ascent_core::nominal::check_physical;
use ascent_core::nominal::Nominal;
use nalgebra::Vector3;

/// Columns a trajectory CSV must have, in the order they are read.
const COLUMNS: [&str; 7] = ["t_s", "x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps"];
/// Lift-off epochs closer than this are the same, s.
const SAME_EPOCH_S: f64 = 1e-3;

/// Reads the truth in `text` (named `source`) against `nominal`.
pub fn read_truth(text: &str, source: &str, nominal: &Nominal) -> Result<Nominal, FileError> {
    let has_frame = text
        .lines()
        .take_while(|l| l.starts_with('#'))
        .any(|l| l.trim_start_matches('#').trim_start().starts_with("frame:"));
    if has_frame {
        let truth = Nominal::from_csv(text, source, None)?;
        let skew_s = (truth.liftoff() - nominal.liftoff()).to_seconds();
        if skew_s.abs() > SAME_EPOCH_S {
            return Err(FileError::file(
                source,
                format!(
                    "its epoch is {skew_s:+.3} s from the nominal's ({})",
                    nominal.liftoff()
                ),
            ));
        }
        return Ok(truth);
    }
    let nodes = trajectory_nodes(text, source)?;
    Nominal::from_ecef_nodes(*nominal.site(), nodes)
        .map_err(|e| FileError::file(source, e.to_string()))
}

/// How much of `nominal`'s flight `truth` covers: an error when none of it
/// (every score would be empty, silently), a note when part of it.
pub fn coverage(
    truth: &Nominal,
    nominal: &Nominal,
    source: &str,
) -> Result<Option<String>, FileError> {
    let ((t0, t1), (n0, n1)) = (truth.span_s(), nominal.span_s());
    let span = format!("it covers {t0}–{t1} s, the nominal {n0}–{n1} s");
    if t1 < n0 || t0 > n1 {
        return Err(FileError::file(source, format!("{span}: nothing to score")));
    }
    Ok(
        (t0 > n0 || t1 < n1)
            .then(|| format!("{source}: {span}; reports outside it are not scored")),
    )
}

/// The rows of a trajectory CSV as ECEF nodes.
fn trajectory_nodes(text: &str, source: &str) -> Result<Vec<Node>, FileError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (header_line, header) = lines
        .next()
        .ok_or_else(|| FileError::file(source, "no header line"))?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let index: Vec<usize> = COLUMNS
        .iter()
        .map(|want| {
            names.iter().position(|n| n == want).ok_or_else(|| {
                FileError::line(source, header_line, format!(
                    "no column {want} (a truth is a nominal CSV with `# frame:`, or t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps in ECEF)"
                ))
            })
        })
        .collect::<Result<_, _>>()?;
    // The last time, and whether it came twice.
    let mut last_t_s = (f64::NEG_INFINITY, false);
    lines
        .map(|(line, text)| {
            let fields: Vec<&str> = text.split(',').map(str::trim).collect();
            if fields.len() != names.len() {
                let found = fields.len();
                let expected = names.len();
                return Err(FileError::line(
                    source,
                    line,
                    format!("expected {expected} fields, found {found}"),
                ));
            }
            let mut v = [0.0; 7];
            for (slot, (&col, name)) in v.iter_mut().zip(index.iter().zip(COLUMNS)) {
                let cell = fields.get(col).copied().unwrap_or("");
                *slot = cell
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        FileError::line(
                            source,
                            line,
                            format!("{name} is not a finite number: {cell:?}"),
                        )
                    })?;
            }
            let [t_s, x, y, z, vx, vy, vz] = v;
            let node = Node {
                t_s,
                r_m: Vector3::new(x, y, z),
                v_mps: Vector3::new(vx, vy, vz),
                a_mps2: None,
            };
            check_physical(&node).map_err(|e| FileError::line(source, line, e.to_string()))?;
            // A time may repeat once, at a discontinuity (as in a nominal).
            let repeats = t_s == last_t_s.0 && last_t_s.1;
            if t_s < last_t_s.0 || repeats {
                return Err(FileError::line(
                    source,
                    line,
                    format!("t_s {t_s} does not increase (after {})", last_t_s.0),
                ));
            }
            last_t_s = (t_s, t_s == last_t_s.0);
            Ok(node)
        })
        .collect()
}
