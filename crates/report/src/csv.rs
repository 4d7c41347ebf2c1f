//! The three CSV tables of the report set, with the contract's columns.
//!
//! Numbers are written with Rust's shortest round-trip form, so a reader
//! gets back the very same `f64`; a missing value is an empty cell.

use crate::error::ReportError;
use ascent_track::bank::BankRecord;
use ascent_track::impact::ImpactRow;
use ascent_track::records::{DeviationRow, MeasurementRecord, TrajectoryRow};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Columns of `deviations_<mode>.csv` always present, in order.
pub const DEVIATION_COLUMNS: [&str; 13] = [
    "t_s", "dx_m", "dy_m", "dz_m", "sx_m", "sy_m", "sz_m", "dvx_mps", "dvy_mps", "dvz_mps",
    "svx_mps", "svy_mps", "svz_mps",
];

/// Columns appended to `deviations_<mode>.csv` when a truth exists.
pub const TRUTH_COLUMNS: [&str; 7] = [
    "true_dx_m",
    "true_dy_m",
    "true_dz_m",
    "true_dvx_mps",
    "true_dvy_mps",
    "true_dvz_mps",
    "nees",
];

/// Columns appended to `deviations_<mode>.csv` when the posterior
/// Cramér–Rao bound was computed (`[filter] posterior_bound`): √ of the
/// bound per NSSK axis.
pub const BOUND_COLUMNS: [&str; 6] = [
    "bound_sx_m",
    "bound_sy_m",
    "bound_sz_m",
    "bound_svx_mps",
    "bound_svy_mps",
    "bound_svz_mps",
];

/// Columns of `trajectory_<mode>.csv`, in order.
pub const TRAJECTORY_COLUMNS: [&str; 11] = [
    "t_s",
    "x_m",
    "y_m",
    "z_m",
    "vx_mps",
    "vy_mps",
    "vz_mps",
    "sigma_pos_m",
    "sigma_vel_mps",
    "p_manoeuvre",
    "p_quiet",
];

/// Innovation components a row of `measurements_<mode>.csv` holds
/// (`nu1..nu6`, `sigma1..sigma6`): enough for a 6-component PVT.
pub const MAX_COMPONENTS: usize = 6;

/// Appends `x` in shortest round-trip form, as core's `Display` writes it
/// (plain decimal, no exponent), from Ryū's digits: the tables hold some
/// hundred thousand numbers, and Ryū takes a third of core's time. Where
/// two shortest forms are equally near (a tie in the last digit) Ryū
/// rounds to even, core away from zero; both read back to `x` (the tests
/// below).
fn num(line: &mut String, x: f64) {
    if !x.is_finite() {
        let _ = write!(line, "{x}");
        return;
    }
    let mut buffer = ryu::Buffer::new();
    let shortest = buffer.format_finite(x);
    // Ryū writes plain decimals from 1e-5 to 1e16, integers with ".0".
    if !shortest.contains('e') {
        line.push_str(shortest.strip_suffix(".0").unwrap_or(shortest));
        return;
    }
    let (negative, unsigned) = match shortest.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, shortest),
    };
    if negative {
        line.push('-');
    }
    from_scientific(line, unsigned);
}

/// Writes Ryū's `d.ddde±k` (no sign) as a plain decimal.
fn from_scientific(line: &mut String, text: &str) {
    let (mantissa, exponent) = match text.split_once('e') {
        Some((m, e)) => (m, e.parse::<i32>().unwrap_or(0)),
        None => (text, 0),
    };
    let (whole, fraction) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    // The significant digits d₁…dₙ and the point p: value = 0.d₁…dₙ × 10^p.
    let mut digits = [0u8; 32];
    let mut n = 0;
    let mut point = whole.len() as i32 + exponent;
    for &d in whole.as_bytes().iter().chain(fraction.as_bytes()) {
        if n == 0 && d == b'0' {
            point -= 1;
        } else if let Some(slot) = digits.get_mut(n) {
            *slot = d;
            n += 1;
        }
    }
    while n > 0 && digits[n - 1] == b'0' {
        n -= 1;
    }
    plain_decimal(line, digits.get(..n).unwrap_or_default(), point);
}

/// Writes 0.`digits` × 10^`point` as core's `Display` does: "0" for no
/// digits, zeros padded before or after, a point only inside the digits.
fn plain_decimal(line: &mut String, digits: &[u8], point: i32) {
    // Ryū's ASCII digits: always UTF-8.
    let push =
        |line: &mut String, ds: &[u8]| line.push_str(std::str::from_utf8(ds).unwrap_or_default());
    if digits.is_empty() {
        line.push('0');
    } else if point <= 0 {
        line.push_str("0.");
        line.extend(std::iter::repeat_n('0', point.unsigned_abs() as usize));
        push(line, digits);
    } else if (point as usize) < digits.len() {
        let (int, frac) = digits.split_at(point as usize);
        push(line, int);
        line.push('.');
        push(line, frac);
    } else {
        push(line, digits);
        line.extend(std::iter::repeat_n('0', point as usize - digits.len()));
    }
}

/// Appends `x`, or nothing for `None`.
fn opt(line: &mut String, x: Option<f64>) {
    if let Some(x) = x {
        num(line, x);
    }
}

/// A CSV field, quoted when it holds a comma, a quote or a line break.
fn field(line: &mut String, s: &str) {
    if s.contains([',', '"', '\n', '\r']) {
        line.push('"');
        line.push_str(&s.replace('"', "\"\""));
        line.push('"');
    } else {
        line.push_str(s);
    }
}

/// The text of `deviations_<mode>.csv`; with `truth`, the truth columns
/// too (empty cells where a row has none), and the bound's columns when
/// a row has the bound.
pub fn deviations_csv(rows: &[DeviationRow], truth: bool) -> String {
    let mut out = DEVIATION_COLUMNS.join(",");
    if truth {
        out.push(',');
        out.push_str(&TRUTH_COLUMNS.join(","));
    }
    let bound = rows.iter().any(|r| r.bound_sigma.is_some());
    if bound {
        out.push(',');
        out.push_str(&BOUND_COLUMNS.join(","));
    }
    out.push('\n');
    for r in rows {
        let values = [
            r.t_s, r.dx_m, r.dy_m, r.dz_m, r.sx_m, r.sy_m, r.sz_m, r.dvx_mps, r.dvy_mps, r.dvz_mps,
            r.svx_mps, r.svy_mps, r.svz_mps,
        ];
        for (i, v) in values.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            num(&mut out, *v);
        }
        if truth {
            let truths = [
                r.true_dx_m,
                r.true_dy_m,
                r.true_dz_m,
                r.true_dvx_mps,
                r.true_dvy_mps,
                r.true_dvz_mps,
                r.nees,
            ];
            for v in truths {
                out.push(',');
                opt(&mut out, v);
            }
        }
        if bound {
            for k in 0..BOUND_COLUMNS.len() {
                out.push(',');
                opt(&mut out, r.bound_sigma.map(|b| b[k]));
            }
        }
        out.push('\n');
    }
    out
}

/// The text of `trajectory_<mode>.csv`.
pub fn trajectory_csv(rows: &[TrajectoryRow]) -> String {
    let mut out = TRAJECTORY_COLUMNS.join(",");
    out.push('\n');
    for r in rows {
        trajectory_line(&mut out, r);
    }
    out
}

/// One row of `trajectory_<mode>.csv`, with its newline.
pub fn trajectory_line(out: &mut String, r: &TrajectoryRow) {
    let values = [
        r.t_s,
        r.x_m,
        r.y_m,
        r.z_m,
        r.vx_mps,
        r.vy_mps,
        r.vz_mps,
        r.sigma_pos_m,
        r.sigma_vel_mps,
        r.p_manoeuvre,
        r.p_quiet,
    ];
    for (i, v) in values.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        num(out, *v);
    }
    out.push('\n');
}

/// The columns of `impact_<mode>.csv`: the instantaneous impact point of
/// each report ([`ascent_track::impact::ImpactRow`]).
pub const IMPACT_COLUMNS: [&str; 11] = [
    "t_s",
    "lat_deg",
    "lon_deg",
    "flight_s",
    "sigma_major_m",
    "sigma_minor_m",
    "major_azimuth_deg",
    "true_lat_deg",
    "true_lon_deg",
    "miss_m",
    "in_orbit",
];

/// The text of `impact_<mode>.csv`; `None` when the run computed no
/// impact points. `in_orbit` is `true` where the estimate does not come
/// down within a revolution (the impact columns are then empty).
pub fn impact_csv(rows: &[ImpactRow]) -> Option<String> {
    if rows.is_empty() {
        return None;
    }
    let mut out = IMPACT_COLUMNS.join(",");
    out.push('\n');
    for r in rows {
        num(&mut out, r.t_s);
        let values = [
            r.lat_deg,
            r.lon_deg,
            r.flight_s,
            r.sigma_major_m,
            r.sigma_minor_m,
            r.major_azimuth_deg,
            r.true_lat_deg,
            r.true_lon_deg,
            r.miss_m,
        ];
        for v in values {
            out.push(',');
            opt(&mut out, v);
        }
        let _ = writeln!(out, ",{}", r.lat_deg.is_none());
    }
    Some(out)
}

/// The text of `bank_<mode>.csv` for a bank of tables: a `# table K:`
/// comment line per table, then `t_s,in_use,p_1,…,p_K` (tables counted
/// from 1, the nominal first) at each report time.
pub fn bank_csv(bank: &BankRecord) -> String {
    let mut out = String::new();
    for (k, name) in bank.tables.iter().enumerate() {
        let _ = writeln!(out, "# table {}: {name}", k + 1);
    }
    out.push_str("t_s,in_use");
    for k in 1..=bank.tables.len() {
        let _ = write!(out, ",p_{k}");
    }
    out.push('\n');
    for r in &bank.rows {
        num(&mut out, r.t_s);
        let _ = write!(out, ",{}", r.in_use + 1);
        for p in &r.probabilities {
            out.push(',');
            num(&mut out, *p);
        }
        out.push('\n');
    }
    out
}

/// The columns of `clock_<mode>.csv`.
pub const CLOCK_COLUMNS: [&str; 9] = [
    "t_s",
    "clock_bias_m",
    "sigma_clock_bias_m",
    "clock_drift_mps",
    "sigma_clock_drift_mps",
    "glonass_offset_m",
    "sigma_glonass_offset_m",
    "galileo_offset_m",
    "sigma_galileo_offset_m",
];

/// The text of `clock_<mode>.csv`: the receiver clock estimate of every
/// trajectory row that has one (tight mode), or `None` when none has.
pub fn clock_csv(rows: &[TrajectoryRow]) -> Option<String> {
    let mut out = CLOCK_COLUMNS.join(",");
    out.push('\n');
    let mut any = false;
    for r in rows {
        any |= clock_line(&mut out, r);
    }
    any.then_some(out)
}

/// The row of `clock_<mode>.csv` of a trajectory row with a clock
/// estimate, with its newline; false (nothing written) for one without.
pub fn clock_line(out: &mut String, r: &TrajectoryRow) -> bool {
    let Some(c) = r.clock else {
        return false;
    };
    num(out, r.t_s);
    for v in [c.bias_m.0, c.bias_m.1, c.drift_mps.0, c.drift_mps.1] {
        out.push(',');
        num(out, v);
    }
    for v in [
        c.glonass_offset_m.map(|g| g.0),
        c.glonass_offset_m.map(|g| g.1),
        c.galileo_offset_m.map(|g| g.0),
        c.galileo_offset_m.map(|g| g.1),
    ] {
        out.push(',');
        opt(out, v);
    }
    out.push('\n');
    true
}

/// The header of `measurements_<mode>.csv`: `t_s,channel,kind,disposition,
/// reason,origin,nu1..nu6,sigma1..sigma6,nis,gross,recovery,detail`.
pub fn measurements_header() -> String {
    let mut cols: Vec<String> = ["t_s", "channel", "kind", "disposition", "reason", "origin"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    cols.extend((1..=MAX_COMPONENTS).map(|i| format!("nu{i}")));
    cols.extend((1..=MAX_COMPONENTS).map(|i| format!("sigma{i}")));
    cols.push("nis".into());
    cols.push("gross".into());
    cols.push("recovery".into());
    cols.push("detail".into());
    cols.join(",")
}

/// The text of `measurements_<mode>.csv`, one row per measurement received.
///
/// Unused component cells are empty; `gross` is `true`, `false` or empty
/// (not simulated); `recovery` names the lock-out guard's rule where it
/// fired (`stall`, `agreement`, `unrefuted`, `step`), empty elsewhere; `detail`
/// gives a rejection's values in words. A record with more than
/// [`MAX_COMPONENTS`] innovation
/// components is an error rather than a silently cut row.
pub fn measurements_csv(records: &[MeasurementRecord]) -> Result<String, ReportError> {
    let mut out = measurements_header();
    out.push('\n');
    for r in records {
        measurement_line(&mut out, r)?;
    }
    Ok(out)
}

/// One row of `measurements_<mode>.csv`, with its newline (see
/// [`measurements_csv`]).
pub fn measurement_line(out: &mut String, r: &MeasurementRecord) -> Result<(), ReportError> {
    let count = r.innovation.len().max(r.innovation_sigma.len());
    if count > MAX_COMPONENTS {
        return Err(ReportError::TooManyComponents {
            path: PathBuf::new(),
            t_s: r.t_s,
            channel: r.channel.clone(),
            count,
            max: MAX_COMPONENTS,
        });
    }
    num(out, r.t_s);
    for s in [
        r.channel.as_str(),
        r.kind.as_str(),
        r.disposition.as_str(),
        r.reason.as_str(),
        r.origin.as_str(),
    ] {
        out.push(',');
        field(out, s);
    }
    for values in [&r.innovation, &r.innovation_sigma] {
        for i in 0..MAX_COMPONENTS {
            out.push(',');
            opt(out, values.get(i).copied());
        }
    }
    out.push(',');
    opt(out, r.nis);
    out.push(',');
    if let Some(g) = r.gross {
        out.push_str(if g { "true" } else { "false" });
    }
    out.push(',');
    out.push_str(r.recovery.map_or("", |rule| rule.as_str()));
    out.push(',');
    field(out, &r.detail);
    out.push('\n');
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `num` writes what `format!("{x}")` writes, but for ties in the last
    /// digit, and always reads back to `x`: special values, powers of ten
    /// around the formatters' thresholds, and a million random bit patterns
    /// (every exponent, subnormals included).
    #[test]
    fn numbers_are_written_as_display_writes_them() {
        let mut xs = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            1e-7,
            123456.789,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        xs.extend((-30..=30).flat_map(|k| [10f64.powi(k), 1.5 * 10f64.powi(k)]));
        let mut state = 0x9E37_79B9_7F4A_7C15_u64;
        for _ in 0..1_000_000 {
            // xorshift64*: every exponent and sign alike
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            xs.push(f64::from_bits(state.wrapping_mul(0x2545_F491_4F6C_DD1D)));
        }
        let (mut line, mut ties) = (String::new(), 0);
        for x in xs {
            line.clear();
            num(&mut line, x);
            let display = format!("{x}");
            if line != display {
                // Only the last digit, by one: the other of two nearest.
                let (a, b) = (line.as_bytes(), display.as_bytes());
                let last = a.len().saturating_sub(1);
                assert!(
                    a.len() == b.len() && a[..last] == b[..last] && a[last].abs_diff(b[last]) == 1,
                    "{line} against {display}"
                );
                ties += 1;
            }
            let back: f64 = line.parse().unwrap();
            assert!(back.to_bits() == x.to_bits() || x.is_nan(), "{line}");
        }
        assert!(ties < 1000, "{ties} ties");
    }

    #[test]
    fn quotes_only_when_needed() {
        let mut s = String::new();
        field(&mut s, "plain");
        s.push('|');
        field(&mut s, "a,b");
        s.push('|');
        field(&mut s, "say \"hi\"");
        assert_eq!(s, "plain|\"a,b\"|\"say \"\"hi\"\"\"");
    }

    #[test]
    fn header_has_all_component_columns() {
        let h = measurements_header();
        assert!(h.starts_with("t_s,channel,kind,disposition,reason,origin,nu1,"));
        assert!(h.ends_with("sigma6,nis,gross,recovery,detail"));
    }
}
