//! `report.html`: one self-contained page, readable offline — plain HTML
//! and a little CSS, the figures inline as SVG, no script, no external
//! resource.

use crate::{ReportSet, Svgs};
use ascent_orbit::FirstOrbit;
use ascent_track::bank::BankRecord;
use ascent_track::impact::ImpactRow;
use ascent_track::smoothing::Smoothing;
use ascent_track::swap::SwapRecord;
use ascent_track::TrackOutput;
use std::fmt::Write as _;

pub(crate) const STYLE: &str = "body{font-family:'DejaVu Sans',Verdana,sans-serif;margin:2em auto;max-width:1250px;color:#222;padding:0 1em}\
h1{font-size:1.6em}h2{border-bottom:2px solid #1f5ab4;padding-bottom:.2em;margin-top:2em}\
table{border-collapse:collapse;margin:.6em 0 1.2em}th,td{border:1px solid #bbb;padding:.25em .7em;text-align:right}\
th{background:#eef2f8}td.l,th.l{text-align:left}caption{text-align:left;font-weight:bold;padding:.3em 0}\
figure{margin:1em 0}figure svg{width:100%;height:auto;border:1px solid #ddd}figcaption{font-size:.9em;color:#555}\
.note{font-size:.9em;color:#555}";

/// Escapes text for HTML.
pub(crate) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A number with `d` decimals, or a dash when absent or not finite.
pub(crate) fn num(x: Option<f64>, d: usize) -> String {
    match x {
        Some(x) if x.is_finite() => format!("{x:.d$}"),
        _ => "—".into(),
    }
}

/// An SVG document made fit to sit inside the page: no XML declaration,
/// no namespace URL (HTML knows `<svg>`), labelled for screen readers.
pub(crate) fn inline_svg(svg: &str, label: &str) -> String {
    let start = svg.find("<svg").unwrap_or(0);
    svg[start..]
        .replacen(" xmlns=\"http://www.w3.org/2000/svg\"", "", 1)
        .replacen(" xmlns:xlink=\"http://www.w3.org/1999/xlink\"", "", 1)
        .replacen(
            "<svg",
            &format!("<svg role=\"img\" aria-label=\"{}\"", esc(label)),
            1,
        )
}

/// Row of a table-6 style orbit table.
fn orbit_row(page: &mut String, name: &str, o: Option<&FirstOrbit>) {
    let _ = writeln!(
        page,
        "<tr><th class=l>{name}</th><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
        num(o.map(|o| o.hmin_km), 3),
        num(o.map(|o| o.hmax_km), 3),
        num(o.map(|o| o.period_min), 4),
        num(o.map(|o| o.incl_deg), 6),
    );
}

/// Table comparing the modes at cutoff and on the first orbit.
fn comparison(page: &mut String, outs: &[TrackOutput]) {
    page.push_str("<table><caption>Modes compared</caption>\n<tr><th class=l>mode</th><th>cutoff t, s</th>\
<th>position error, m</th><th>position σ, m</th><th>velocity error, m/s</th><th>velocity σ, m/s</th>\
<th>ΔH<sub>min</sub>, km</th><th>ΔH<sub>max</sub>, km</th><th>ΔT, min</th><th>ΔI, deg</th><th>NEES</th><th>NIS</th></tr>\n");
    for o in outs {
        let err = o.orbit.as_ref().and_then(|x| x.error.as_ref());
        let _ = writeln!(
            page,
            "<tr><th class=l>{}</th><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            o.mode.as_str(),
            num(Some(o.cutoff.t_s), 1),
            num(o.cutoff.position_error_m, 1),
            num(Some(o.cutoff.position_sigma_m), 1),
            num(o.cutoff.velocity_error_mps, 3),
            num(Some(o.cutoff.velocity_sigma_mps), 3),
            num(err.map(|e| e.hmin_km), 3),
            num(err.map(|e| e.hmax_km), 3),
            num(err.map(|e| e.period_min), 4),
            num(err.map(|e| e.incl_deg), 6),
            num(o.consistency.nees_mean, 2),
            num(o.consistency.nis_mean, 2),
        );
    }
    page.push_str("</table>\n");
}

/// Table of measurement counts, one row per mode.
fn counts(page: &mut String, outs: &[TrackOutput]) {
    page.push_str("<table><caption>Measurements</caption>\n<tr><th class=l>mode</th><th>received</th><th>used</th>\
<th>rejected, stage 1</th><th>rejected, stage 2</th><th>gross injected</th><th>gross rejected</th><th>good rejected</th>\
<th>guard recoveries</th><th>process, s</th><th>measurements/s</th></tr>\n");
    for o in outs {
        let c = &o.counts;
        let _ = writeln!(
            page,
            "<tr><th class=l>{}</th><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            o.mode.as_str(),
            c.received,
            c.used,
            c.rejected_stage1,
            c.rejected_stage2,
            c.gross_injected,
            c.gross_rejected,
            c.good_rejected,
            o.recoveries.len(),
            num(Some(o.timing.process_s), 3),
            num(Some(o.timing.measurements_per_s), 0),
        );
    }
    page.push_str("</table>\n");
}

/// One mode's section: cutoff accuracy, first orbit, figure.
fn mode_section(page: &mut String, o: &TrackOutput, svg: Option<&str>) {
    let m = o.mode.as_str();
    let _ = writeln!(page, "<h2 id=\"mode-{m}\">Mode {m}</h2>");
    let c = &o.cutoff;
    let _ = writeln!(
        page,
        "<table><caption>State at cutoff, t = {} s</caption>\n<tr><th></th><th>error</th><th>1σ</th></tr>\n\
<tr><th class=l>position, m</th><td>{}</td><td>{}</td></tr>\n<tr><th class=l>velocity, m/s</th><td>{}</td><td>{}</td></tr>\n</table>",
        num(Some(c.t_s), 1),
        num(c.position_error_m, 1),
        num(Some(c.position_sigma_m), 1),
        num(c.velocity_error_mps, 3),
        num(Some(c.velocity_sigma_mps), 3),
    );
    page.push_str(
        "<table><caption>First orbit (layout of the paper's table 6)</caption>\n<tr><th></th>\
<th>H<sub>min</sub>, km</th><th>H<sub>max</sub>, km</th><th>T, min</th><th>I, deg</th></tr>\n",
    );
    match &o.orbit {
        Some(orb) => {
            orbit_row(page, "estimated", Some(&orb.estimated));
            orbit_row(page, "reference", orb.reference.as_ref());
            orbit_row(page, "error", orb.error.as_ref());
            orbit_row(page, "σ", Some(&orb.sigma));
        }
        None => page.push_str(
            "<tr><td class=l colspan=5>no closed orbit from the estimated state</td></tr>\n",
        ),
    }
    page.push_str("</table>\n");
    if !o.recoveries.is_empty() {
        let events: Vec<String> = o
            .recoveries
            .iter()
            .map(|r| format!("{:.1} s ({}, {})", r.t_s, r.rule.as_str(), esc(&r.channel)))
            .collect();
        let _ = writeln!(
            page,
            "<p class=note>Lock-out guard recoveries (t, rule, channel): {}.</p>",
            events.join("; ")
        );
    }
    if let Some(svg) = svg {
        let label = format!("Deviation from nominal along X, Y, Z of NSSK, mode {m}");
        let _ = writeln!(
            page,
            "<figure>{}<figcaption>Figure 1, mode {m}: deviation of the estimated trajectory from the nominal \
along X (aiming line), Y (height), Z (out of plane) of NSSK, km, against seconds from lift-off; \
shaded ±1σ; dashed the truth and ◀ the reference value at the end, where known. \
Files figures/deviation_{m}.svg and .png.</figcaption></figure>",
            inline_svg(svg, &label)
        );
    }
}

/// The impact points of a mode: where the last one before orbit fell,
/// how far from the true ones, and the map.
fn impact_section(page: &mut String, m: &str, rows: &[ImpactRow], svg: &str) {
    let last = rows.iter().rev().find(|r| r.lat_deg.is_some());
    let rms = crate::summary::miss_rms_m(rows);
    if let Some(r) = last {
        let _ = writeln!(
            page,
            "<p class=note>Instantaneous impact point at {} s, the last report before orbit: \
{}° N, {}° E after {} s of ballistic flight, 1σ ellipse {} × {} m (major axis at {}°); \
distance to the true state's impact point, RMS over the reports: {} m.</p>",
            num(Some(r.t_s), 0),
            num(r.lat_deg, 4),
            num(r.lon_deg, 4),
            num(r.flight_s, 0),
            num(r.sigma_major_m, 0),
            num(r.sigma_minor_m, 0),
            num(r.major_azimuth_deg, 0),
            num(rms, 0),
        );
    }
    let label = format!("Instantaneous impact points, mode {m}");
    let _ = writeln!(
        page,
        "<figure>{}<figcaption>Mode {m}: the instantaneous impact point of the estimate at each report \
(ballistic flight under J2 to the WGS-84 surface, no drag), its 3σ ellipse, and the true state's \
(dashed), on longitude and latitude at equal ground scales. Files impact_{m}.csv, \
figures/impact_{m}.svg and .png.</figcaption></figure>",
        inline_svg(svg, &label)
    );
}

/// The contingency tables taken over in flight, when there were any.
fn swap_section(page: &mut String, m: &str, swaps: &[SwapRecord]) {
    if swaps.is_empty() {
        return;
    }
    let _ = writeln!(
        page,
        "<table><caption>Mode {m}: nominal tables swapped in flight (the deviation carried across; \
reports from each time on are against the new table)</caption>\n<tr><th>t, s</th><th class=l>table</th>\
<th class=l>taken</th><th>|Δr| of the tables, m</th><th>|Δv|, m/s</th><th>|Δa|, m/s²</th></tr>"
    );
    for w in swaps {
        let taken = if w.applied {
            "yes".to_string()
        } else {
            format!("no: {}", esc(&w.reason))
        };
        let _ = writeln!(
            page,
            "<tr><td>{:.1}</td><td class=l>{}</td><td class=l>{taken}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            w.t_s,
            esc(&w.table),
            fmt_opt(w.table_offset_pos_m, 1),
            fmt_opt(w.table_offset_vel_mps, 2),
            fmt_opt(w.table_offset_acc_mps2, 3),
        );
    }
    page.push_str("</table>\n");
}

/// The bank of tables: which one the data chose, and when.
fn bank_section(page: &mut String, m: &str, bank: &BankRecord) {
    let chosen = bank.tables.get(bank.in_use).map_or("", String::as_str);
    let _ = writeln!(
        page,
        "<p class=note>Mode {m}: a bank of {} tables, each tracked from lift-off; the table in use \
at the end is {} (this mode's figures and files are its run). Probabilities per report in bank_{m}.csv.</p>",
        bank.tables.len(),
        esc(chosen)
    );
    if bank.switches.is_empty() {
        return;
    }
    let _ = writeln!(
        page,
        "<table><caption>Mode {m}: switches of the table in use</caption>\n<tr><th>t, s</th>\
<th class=l>from</th><th class=l>to</th></tr>"
    );
    for w in &bank.switches {
        let _ = writeln!(
            page,
            "<tr><td>{:.1}</td><td class=l>{}</td><td class=l>{}</td></tr>",
            w.t_s,
            esc(&w.from),
            esc(&w.to)
        );
    }
    page.push_str("</table>\n");
}

/// A finite number to `digits` decimals, else a dash.
fn fmt_opt(x: f64, digits: usize) -> String {
    if x.is_finite() {
        format!("{x:.digits$}")
    } else {
        "–".into()
    }
}

/// The smoothed run beside the filtered one: scores and figure.
fn smoothing_section(page: &mut String, m: &str, s: &Smoothing, svg: &str) {
    page.push_str(
        "<table><caption>Post-flight: filtered and RTS-smoothed reports</caption>\n<tr><th></th>\
<th>position error RMS, m</th><th>velocity error RMS, m/s</th><th>position σ RMS, m</th>\
<th>velocity σ RMS, m/s</th><th>NEES mean</th></tr>\n",
    );
    for (name, r) in [("filtered", &s.filtered), ("smoothed", &s.smoothed)] {
        let _ = writeln!(
            page,
            "<tr><th class=l>{name}</th><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            num(r.position_error_rms_m, 1),
            num(r.velocity_error_rms_mps, 3),
            num(Some(r.position_sigma_rms_m), 1),
            num(Some(r.velocity_sigma_rms_mps), 3),
            num(r.nees_mean, 2),
        );
    }
    page.push_str("</table>\n");
    let label = format!("Filtered and smoothed position, mode {m}");
    let _ = writeln!(
        page,
        "<figure>{}<figcaption>Mode {m} after the flight: the filtered and the RTS-smoothed position \
on X, Y, Z of NSSK, m, with their ±1σ bands — errors against the truth where it is known, else the \
filtered estimate minus the smoothed. Files deviations_smoothed_{m}.csv, figures/smoothed_{m}.svg \
and .png.</figcaption></figure>",
        inline_svg(svg, &label)
    );
}

/// The SVG text of `mode` in a list of `(mode, svg text)`.
fn svg_of<'a>(list: &'a [(String, String)], mode: &str) -> Option<&'a str> {
    list.iter()
        .find(|(m, _)| m == mode)
        .map(|(_, s)| s.as_str())
}

/// The whole page, with each mode's figures (`svgs`).
pub(crate) fn page(set: &ReportSet, svgs: &Svgs) -> String {
    let size: usize = [&svgs.deviation, &svgs.smoothed, &svgs.impact]
        .iter()
        .flat_map(|list| list.iter().map(|s| s.1.len()))
        .sum::<usize>()
        + svgs.modes.as_ref().map_or(0, String::len);
    let mut page = String::with_capacity(64 * 1024 + size);
    let title = format!("Ascent tracking report — {}", esc(&set.scenario));
    let _ = writeln!(
        page,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{title}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{title}</h1>"
    );
    let seed = set
        .seed
        .map_or("— (recorded measurements)".to_string(), |s| s.to_string());
    let modes: Vec<&str> = set.outputs.iter().map(|o| o.mode.as_str()).collect();
    let _ = writeln!(
        page,
        "<table><tr><th class=l>scenario</th><td class=l>{}</td></tr>\n<tr><th class=l>seed</th><td class=l>{seed}</td></tr>\n\
<tr><th class=l>truth</th><td class=l>{}</td></tr>\n<tr><th class=l>modes</th><td class=l>{}</td></tr></table>",
        esc(&set.scenario),
        if set.truth { "yes (simulation): errors are estimate − truth" } else { "none: error columns are empty" },
        modes.join(", "),
    );
    page.push_str("<p class=note>Modes: radar = radar only; loose = radar + receiver position/velocity solutions; \
tight = radar + pseudoranges and pseudorange-rates. NSSK: X along the aiming line, Y height, Z out of plane. \
NEES is per 6-dimensional state (expected 6); NIS per degree of freedom (expected 1).</p>\n");
    comparison(&mut page, &set.outputs);
    if let Some(svg) = &svgs.modes {
        let what = if set.truth {
            "|error| (solid) and 3σ (dashed)"
        } else {
            "3σ"
        };
        let _ = writeln!(
            page,
            "<figure>{}<figcaption>Every mode on the same axes: {what} of the position along X, Y, Z of NSSK, m, \
log scale, against seconds from lift-off. Files figures/modes.svg and .png.</figcaption></figure>",
            inline_svg(svg, "Modes compared: position error and 3σ")
        );
    }
    counts(&mut page, &set.outputs);
    for o in &set.outputs {
        let mode = o.mode.as_str();
        mode_section(&mut page, o, svg_of(&svgs.deviation, mode));
        swap_section(&mut page, mode, &o.swaps);
        if let Some(bank) = &o.bank {
            bank_section(&mut page, mode, bank);
        }
        if let (Some(smoothing), Some(svg)) = (&o.smoothed, svg_of(&svgs.smoothed, mode)) {
            smoothing_section(&mut page, mode, smoothing, svg);
        }
        if let Some(svg) = svg_of(&svgs.impact, mode) {
            impact_section(&mut page, mode, &o.impacts, svg);
        }
    }
    page.push_str("</body>\n</html>\n");
    page
}
