//! `report.html` of a Monte Carlo: the paper's table 6 per mode with the
//! paper's own figures beside, the accuracy at cutoff, consistency (NEES
//! against its 95 % band), the gross errors, and the envelope figures.

use crate::html::{esc, inline_svg, num, STYLE};
use std::fmt::Write as _;

/// Table 6 of the paper (Soyuz/Progress launches 1988–1998, radar only):
/// mean of the first-orbit error H_min (km), H_max (km), T (min; BRIEF.md
/// explains why minutes) and I (deg).
pub const PAPER_TABLE6_MEAN: [f64; 4] = [-0.661, 3.620, 0.038, -0.000231];
/// Table 6 of the paper: the standard deviations, same order and units.
pub const PAPER_TABLE6_STD: [f64; 4] = [3.474, 11.335, 0.118, 0.011126];

/// One mode's statistics over the launches (from `stats.json`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModeStats {
    /// `radar`, `loose` or `tight`.
    pub mode: String,
    /// Launches tracked.
    pub runs: u64,
    /// Mean orbit error: H_min km, H_max km, T min, I deg.
    pub table6_mean: [Option<f64>; 4],
    /// Standard deviation of the orbit error, same order.
    pub table6_std: [Option<f64>; 4],
    /// RMS position error at cutoff, m.
    pub cutoff_position_rms_m: Option<f64>,
    /// RMS velocity error at cutoff, m/s.
    pub cutoff_velocity_rms_mps: Option<f64>,
    /// Mean NEES and its 95 % band.
    pub nees: [Option<f64>; 3],
    /// Mean (error/σ)² per NSSK axis: x, y, z, vx, vy, vz.
    pub nees_axes: [Option<f64>; 6],
    /// Gross errors injected and rejected.
    pub gross: [u64; 2],
    /// Fraction of good measurements rejected.
    pub good_rejected_fraction: Option<f64>,
    /// Per channel group: name, NIS per degree of freedom over every run,
    /// and its 95 % band.
    pub channel_nis: Vec<(String, [Option<f64>; 3])>,
}

fn table6_row(page: &mut String, label: &str, cells: [Option<f64>; 4]) {
    let _ = write!(page, "<td class=l>{}</td>", esc(label));
    for (v, d) in cells.iter().zip([3, 3, 4, 6]) {
        let _ = write!(page, "<td>{}</td>", num(*v, d));
    }
}

fn table6(page: &mut String, modes: &[ModeStats]) {
    page.push_str(
        "<table><caption>Orbit from the cutoff state minus the reference orbit \
         (the paper's table 6)</caption>\n<tr><th class=l>mode</th><th class=l>runs</th>\
         <th class=l></th><th>H<sub>min</sub>, km</th><th>H<sub>max</sub>, km</th>\
         <th>T, min</th><th>I, deg</th></tr>\n",
    );
    let paper = ModeStats {
        mode: "paper, radar 1988–1998".into(),
        table6_mean: PAPER_TABLE6_MEAN.map(Some),
        table6_std: PAPER_TABLE6_STD.map(Some),
        ..ModeStats::default()
    };
    for m in modes.iter().chain(std::iter::once(&paper)) {
        let runs = if m.runs > 0 {
            m.runs.to_string()
        } else {
            "—".into()
        };
        let _ = write!(
            page,
            "<tr><th class=l rowspan=2>{}</th><td class=l rowspan=2>{runs}</td>",
            esc(&m.mode)
        );
        table6_row(page, "mean", m.table6_mean);
        page.push_str("</tr>\n<tr>");
        table6_row(page, "σ", m.table6_std);
        page.push_str("</tr>\n");
    }
    page.push_str("</table>\n");
}

/// The mean over axes, when every axis has one: 1 when consistent; a
/// filter whose process noise is well above the flight's sits near 0.84
/// in position and 0.50 in velocity (docs/fusion.md, "Session 28").
fn axes_mean(axes: &[Option<f64>]) -> Option<f64> {
    let sum = axes.iter().copied().sum::<Option<f64>>()?;
    Some(sum / axes.len() as f64)
}

fn accuracy(page: &mut String, modes: &[ModeStats]) {
    page.push_str(
        "<table><caption>Accuracy, consistency and editing</caption>\n<tr><th class=l>mode</th>\
         <th>position RMS at cutoff, m</th><th>velocity RMS at cutoff, m/s</th>\
         <th>mean NEES</th><th>95 % band</th><th>(error/σ)², position / velocity axes</th>\
         <th>gross injected</th><th>gross rejected</th><th>good rejected</th></tr>\n",
    );
    for m in modes {
        let [mean, lo, hi] = m.nees;
        let inside = match (mean, lo, hi) {
            (Some(x), Some(l), Some(h)) if x >= l && x <= h => "",
            (Some(_), Some(_), Some(_)) => " (outside)",
            _ => "",
        };
        let _ = writeln!(
            page,
            "<tr><th class=l>{}</th><td>{}</td><td>{}</td><td>{}{inside}</td><td>{} – {}</td>\
             <td>{} / {}</td><td>{}</td><td>{}</td><td>{} %</td></tr>",
            esc(&m.mode),
            num(m.cutoff_position_rms_m, 2),
            num(m.cutoff_velocity_rms_mps, 3),
            num(mean, 2),
            num(lo, 2),
            num(hi, 2),
            num(axes_mean(&m.nees_axes[..3]), 2),
            num(axes_mean(&m.nees_axes[3..]), 2),
            m.gross[0],
            m.gross[1],
            num(m.good_rejected_fraction.map(|f| 100.0 * f), 2),
        );
    }
    page.push_str("</table>\n");
}

/// NIS per channel group with its band, every mode.
fn channel_nis(page: &mut String, modes: &[ModeStats]) {
    if modes.iter().all(|m| m.channel_nis.is_empty()) {
        return;
    }
    page.push_str(
        "<table><caption>NIS per channel over every run (per degree of freedom; 1 when the \
         measurement model is right, a few per cent less for the gate's cut tail)</caption>\n\
         <tr><th class=l>mode</th><th class=l>channel</th><th>NIS</th><th>95 % band</th></tr>\n",
    );
    for m in modes {
        for (group, [nis, lo, hi]) in &m.channel_nis {
            let flag = match (nis, lo, hi) {
                (Some(x), Some(l), _) if x < l => " (below)",
                (Some(x), _, Some(h)) if x > h => " (above)",
                _ => "",
            };
            let _ = writeln!(
                page,
                "<tr><th class=l>{}</th><td class=l>{}</td><td>{}{flag}</td><td>{} – {}</td></tr>",
                esc(&m.mode),
                esc(group),
                num(*nis, 3),
                num(*lo, 3),
                num(*hi, 3),
            );
        }
    }
    page.push_str("</table>\n");
}

/// The page, self-contained like the run's `report.html`: `title`, the
/// tables, and `figures` (SVG documents with their captions) inline.
pub fn montecarlo_page(title: &str, modes: &[ModeStats], figures: &[(String, String)]) -> String {
    let mut page = format!(
        "<!DOCTYPE html>\n<html lang=en><head><meta charset=utf-8><title>{t}</title>\
         <style>{STYLE}</style></head><body>\n<h1>{t}</h1>\n",
        t = esc(title)
    );
    table6(&mut page, modes);
    page.push_str(
        "<p class=note>The paper's row is radar tracking of real Soyuz/Progress launches; \
         the simulated rows are this scenario's dispersions and sensors.</p>\n",
    );
    accuracy(&mut page, modes);
    channel_nis(&mut page, modes);
    page.push_str("<h2>Envelopes (the paper's figures 2–6)</h2>\n");
    for (svg, caption) in figures {
        let _ = writeln!(
            page,
            "<figure>{}<figcaption>{}</figcaption></figure>",
            inline_svg(svg, caption),
            esc(caption)
        );
    }
    page.push_str("</body></html>\n");
    page
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn page_has_table6_beside_the_paper_and_flags_nees_outside_its_band() {
        let radar = ModeStats {
            mode: "radar".into(),
            runs: 200,
            table6_mean: [Some(-1.0), Some(4.0), Some(0.04), Some(0.0)],
            table6_std: [Some(3.0), Some(28.8), None, Some(0.01)],
            nees: [Some(4.6), Some(5.53), Some(6.49)],
            nees_axes: [
                Some(0.8),
                Some(0.9),
                Some(1.0),
                Some(0.5),
                Some(0.4),
                Some(0.6),
            ],
            channel_nis: vec![
                (
                    "radar:Baikonur".into(),
                    [Some(0.97), Some(0.95), Some(1.05)],
                ),
                ("pvt".into(), [Some(0.71), Some(0.97), Some(1.03)]),
            ],
            ..ModeStats::default()
        };
        let tight = ModeStats {
            mode: "tight".into(),
            nees: [Some(6.0), Some(5.53), Some(6.49)],
            nees_axes: [None; 6],
            ..radar.clone()
        };
        let svg = "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"></svg>";
        let figs = [(svg.to_string(), "radar X".to_string())];
        let page = montecarlo_page("MC <default>", &[radar, tight], &figs);
        assert!(page.contains("<h1>MC &lt;default&gt;</h1>"));
        assert!(page.contains("<td>28.800</td>"));
        assert!(page.contains("<td>11.335</td>") && page.contains("<td>-0.661</td>"));
        assert!(page.contains("<td>—</td>"));
        assert_eq!(page.matches("(outside)").count(), 1);
        assert!(page.contains("<td>0.90 / 0.50</td>"), "radar's axes");
        assert!(page.contains("<td>— / —</td>"), "tight's, none");
        assert!(page.contains("<td class=l>radar:Baikonur</td><td>0.970</td>"));
        assert_eq!(page.matches("(below)").count(), 2, "pvt, in both modes");
        assert!(
            page.contains("<figure><svg role=\"img\" aria-label=\"radar X\"></svg>"),
            "{page}"
        );
        assert!(!page.contains("<?xml"));
    }
}
