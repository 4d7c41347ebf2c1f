//! The short text summary `ascent demo` prints: one line per mode with the
//! cutoff accuracy and the first-orbit error, in table 6's units.

use crate::ReportSet;
use std::fmt::Write;

fn cell(v: Option<f64>, width: usize, decimals: usize) -> String {
    match v {
        Some(v) if v.is_finite() => format!("{v:>width$.decimals$}"),
        _ => format!("{:>width$}", "—"),
    }
}

/// A plain-text table of every mode: position/velocity error and σ at the
/// orbit epoch, first-orbit error (H_min, H_max km, T min, I deg), and how
/// many measurements were used or rejected.
pub fn summary_table(set: &ReportSet) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}{}",
        set.scenario,
        set.seed.map(|k| format!(", seed {k}")).unwrap_or_default()
    );
    let _ = writeln!(
        s,
        "mode    pos err m  pos σ m  vel err m/s  vel σ m/s  ΔH_min km  ΔH_max km  ΔT min    ΔI deg     used  rej1  rej2"
    );
    for o in &set.outputs {
        let err = o.orbit.as_ref().and_then(|orbit| orbit.error);
        let c = &o.cutoff;
        let _ = writeln!(
            s,
            "{:<6} {} {} {} {} {} {} {} {} {:>8} {:>5} {:>5}",
            o.mode.as_str(),
            cell(c.position_error_m, 10, 1),
            cell(Some(c.position_sigma_m), 8, 1),
            cell(c.velocity_error_mps, 12, 3),
            cell(Some(c.velocity_sigma_mps), 10, 3),
            cell(err.map(|e| e.hmin_km), 10, 3),
            cell(err.map(|e| e.hmax_km), 10, 3),
            cell(err.map(|e| e.period_min), 8, 4),
            cell(err.map(|e| e.incl_deg), 9, 5),
            o.counts.used,
            o.counts.rejected_stage1,
            o.counts.rejected_stage2,
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_line_per_mode_with_its_name() {
        let set = crate::synthetic::report_set(true);
        let table = summary_table(&set);
        assert_eq!(table.lines().count(), 2 + set.outputs.len());
        for o in &set.outputs {
            assert!(
                table.lines().any(|l| l.starts_with(o.mode.as_str())),
                "{table}"
            );
        }
    }
}
