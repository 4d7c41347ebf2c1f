use super::*;
use crate::time::parse_epoch;

const SHIPPED: &str = include_str!("../../../testdata/nominal/two_cubic_arcs_ssk.csv");

/// The closed-form arcs the shipped file was sampled from (its README).
fn arcs(t: f64) -> (Vector3<f64>, Vector3<f64>) {
    let c: [[f64; 4]; 3] = if t < 50.0 {
        [
            [0.0, 0.0, 2.0, 0.01],
            [0.0, 0.0, 5.0, 0.02],
            [0.0, 0.0, 0.0, 0.001],
        ]
    } else {
        [
            [100.0, 50.0, 3.0, 0.005],
            [200.0, 300.0, 4.0, 0.01],
            [5.0, 1.0, 0.01, 0.0005],
        ]
    };
    let p = |a: usize| c[a][0] + c[a][1] * t + c[a][2] * t * t + c[a][3] * t.powi(3);
    let v = |a: usize| c[a][1] + 2.0 * c[a][2] * t + 3.0 * c[a][3] * t * t;
    (
        Vector3::new(p(0), p(1), p(2)),
        Vector3::new(v(0), v(1), v(2)),
    )
}

fn shipped() -> Nominal {
    Nominal::from_csv(SHIPPED, "two_cubic_arcs_ssk.csv", None).unwrap()
}

#[test]
fn reads_the_shipped_table() {
    let n = shipped();
    assert_eq!(n.nodes().len(), 12);
    assert_eq!(n.span_s(), (0.0, 100.0));
    assert_eq!(n.discontinuities_s(), vec![50.0]);
    assert_eq!(n.liftoff(), parse_epoch("1998-01-29T16:33:42 UTC").unwrap());
    assert!((n.site().azimuth_rad.to_degrees() - 62.0).abs() < 1e-12);
}

#[test]
fn interpolation_reproduces_the_cubic_arcs() {
    let n = shipped();
    for t in [0.0, 3.3, 17.5, 49.999, 50.0, 50.001, 77.7, 100.0] {
        let (r, v, _) = n.state_ssk(t).unwrap();
        let (re, ve) = arcs(t);
        assert!((r - re).norm() < 1e-7, "t={t}: {r} vs {re}");
        assert!((v - ve).norm() < 1e-9, "t={t}");
    }
}

#[test]
fn ecef_state_is_the_ssk_state_moved_to_ecef() {
    let n = shipped();
    let s = n.state_at_s(25.0).unwrap();
    let (r, v) = arcs(25.0);
    assert!((n.ssk().position_from_ecef(&s.r_ecef_m) - r).norm() < 1e-6);
    assert!((n.ssk().vector_from_ecef(&s.v_ecef_mps) - v).norm() < 1e-9);
    // At lift-off the vehicle sits on the site.
    let s0 = n.state_at(n.liftoff()).unwrap();
    assert!((s0.r_ecef_m - n.site().geodetic.to_ecef(&WGS84)).norm() < 1e-6);
}

#[test]
fn outside_the_table_is_an_error() {
    let n = shipped();
    assert!(n.state_ssk(-0.001).is_err());
    assert!(n.state_ssk(100.001).is_err());
    assert!(n.state_ssk(f64::NAN).is_err());
}

#[test]
fn ecef_table_with_site_reads_back_the_same_trajectory() {
    let n = shipped();
    let mut text = String::from("# frame: ECEF\n# epoch: 1998-01-29T16:33:42 UTC\n");
    text += "# site_lat_deg: 45.920278\n# site_lon_deg: 63.342222\n# site_alt_m: 90.0\n# azimuth_deg: 62.0\n";
    text += "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps\n";
    for t in [0.0, 10.0, 20.0, 30.0] {
        let s = n.state_at_s(t).unwrap();
        let (r, v) = (s.r_ecef_m, s.v_ecef_mps);
        text += &format!("{t},{},{},{},{},{},{}\n", r.x, r.y, r.z, v.x, v.y, v.z);
    }
    let m = Nominal::from_csv(&text, "ecef.csv", None).unwrap();
    let (r, _, _) = m.state_ssk(15.0).unwrap();
    assert!((r - arcs(15.0).0).norm() < 1e-5, "{r}");
}

#[test]
fn ecef_table_without_site_gets_a_frame_under_its_first_row() {
    let text =
        "# frame: ECEF\n# epoch: 2024-03-20T12:00:00 UTC\nt_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps\n\
                0,6478137,0,0,0,0,7000\n10,6478137,0,70000,0,0,7000\n";
    let n = Nominal::from_csv(text, "arc.csv", None).unwrap();
    // Above (0°, 0°) at 100 km, moving due north: azimuth 0, SSK Y = 100 km.
    assert!(n.site().azimuth_rad.abs() < 1e-12);
    let (r, v, _) = n.state_ssk(0.0).unwrap();
    assert!((r - Vector3::new(0.0, 100_000.0, 0.0)).norm() < 1e-6);
    assert!((v - Vector3::new(7000.0, 0.0, 0.0)).norm() < 1e-9);
}

fn err_of(text: &str) -> NominalReadError {
    Nominal::from_csv(text, "bad.csv", None).unwrap_err()
}

const HEAD: &str = "# frame: SSK\n# epoch: 1998-01-29T16:33:42 UTC\n# site_lat_deg: 45.9\n\
                    # site_lon_deg: 63.3\n# site_alt_m: 90\n# azimuth_deg: 62\n";
const COLS: &str = "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps\n";

#[test]
fn malformed_files_name_the_line() {
    let cases: Vec<(String, usize, &str)> = vec![
        (format!("{HEAD}{COLS}0,0,0,0,0,0,0\n20,1,1,1,1,1,1\n10,2,2,2,2,2,2\n"), 10, "does not increase"),
        (format!("{HEAD}{COLS}0,0,0,0,0,0,0\n10,NaN,1,1,1,1,1\n"), 9, "not a finite number"),
        (format!("{HEAD}{COLS}0,0,0,0,0,0,0\n10,1,1,1,1,1\n"), 9, "expected 7 fields"),
        (format!("{HEAD}t_s,x_m,y_m,z_m,vx_mps,vy_mps\n0,0,0,0,0,0\n"), 7, "vz_mps"),
        (format!("{HEAD}t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,q\n"), 7, "unknown column"),
        (format!("{HEAD}{COLS}0,0,0,0,0,0,0\n"), 0, "at least 2 rows"),
        (format!("{HEAD}{COLS}0,0,0,0,0,0,0\n5,1,1,1,1,1,1\n5,1,1,1,1,1,1\n5,1,1,1,1,1,1\n9,1,1,1,1,1,1\n"), 11, "repeat once"),
        (format!("# frame: SSK\n# epoch: someday\n{COLS}0,0,0,0,0,0,0\n1,1,1,1,1,1,1\n"), 2, "epoch"),
        (format!("# frame: LVLH\n# epoch: 1998-01-29T16:33:42 UTC\n{COLS}0,0,0,0,0,0,0\n1,1,1,1,1,1,1\n"), 1, "unknown frame"),
        (format!("# frame: SSK\n# epoch: 1998-01-29T16:33:42 UTC\n{COLS}0,0,0,0,0,0,0\n1,1,1,1,1,1,1\n"), 0, "site_lat_deg"),
        (format!("{HEAD}t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2\n"), 7, "acceleration"),
        (HEAD.to_string(), 0, "no column header"),
    ];
    for (text, line, needle) in cases {
        let e = err_of(&text);
        assert_eq!(e.line, line, "{e}");
        assert!(e.to_string().contains(needle), "{e} lacks {needle:?}");
        // Line 0 is the file as a whole: named without a line.
        let place = crate::place::Place("bad.csv", line);
        assert!(e.to_string().starts_with(&format!("{place}: ")), "{e}");
    }
}

#[test]
fn accelerations_select_quintic_interpolation() {
    // x = t⁵ sampled with its derivatives: the quintic reproduces it exactly.
    let mut text = format!("{HEAD}t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2\n");
    for t in [0.0f64, 2.0, 4.0] {
        text += &format!(
            "{t},{},0,0,{},0,0,{},0,0\n",
            t.powi(5),
            5.0 * t.powi(4),
            20.0 * t.powi(3)
        );
    }
    let n = Nominal::from_csv(&text, "q.csv", None).unwrap();
    let (r, v, a) = n.state_ssk(3.0).unwrap();
    assert!((r.x - 243.0).abs() < 1e-9 && (v.x - 405.0).abs() < 1e-9 && (a.x - 540.0).abs() < 1e-9);
}

/// A header key given twice is refused at the second (the last had won).
#[test]
fn a_header_key_given_twice_is_refused_at_its_line() {
    for key in ["# frame:", "# epoch:"] {
        let at = SHIPPED.find(key).unwrap();
        let line_end = at + SHIPPED[at..].find('\n').unwrap() + 1;
        let mut text = SHIPPED.to_string();
        text.insert_str(line_end, &SHIPPED[at..line_end]);
        let e = Nominal::from_csv(&text, "x.csv", None).unwrap_err();
        let first = SHIPPED[..at].matches('\n').count() + 1;
        assert_eq!(e.line, first + 1, "{e}");
        assert!(
            e.to_string()
                .contains(&format!("given twice (first at line {first})")),
            "{e}"
        );
    }
}

/// A site off the Earth is refused at its key's line (latitude 95° had
/// been taken, and the run diverged naming nothing).
#[test]
fn a_site_off_the_earth_is_refused_at_its_line() {
    for (key, bad) in [("site_lat_deg", "95"), ("azimuth_deg", "720")] {
        let at = SHIPPED.find(&format!("# {key}:")).unwrap();
        let end = at + SHIPPED[at..].find('\n').unwrap();
        let text = format!("{}# {key}: {bad}{}", &SHIPPED[..at], &SHIPPED[end..]);
        let e = Nominal::from_csv(&text, "x.csv", None).unwrap_err();
        assert_eq!(e.line, SHIPPED[..at].matches('\n').count() + 1, "{e}");
        assert!(e.to_string().contains("is outside"), "{e}");
    }
}

#[test]
fn epoch_override_replaces_the_header() {
    let e = parse_epoch("2024-03-20T12:00:00 UTC").unwrap();
    let n = Nominal::from_csv(SHIPPED, "x", Some(e)).unwrap();
    assert_eq!(n.liftoff(), e);
}

#[test]
fn written_csv_reads_back_to_the_same_table() {
    for n in [shipped(), {
        let mut text =
            format!("{HEAD}t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2\n");
        text += "0,0,0,0,0,0,0,1,2,3\n1.5,0.1,0.2,0.3,1,2,3,1,2,3\n";
        Nominal::from_csv(&text, "acc.csv", None).unwrap()
    }] {
        let back = Nominal::from_csv(&n.to_csv(), "written.csv", None).unwrap();
        assert_eq!(back.nodes(), n.nodes());
        assert_eq!(back.liftoff(), n.liftoff());
        assert!((back.site().azimuth_rad - n.site().azimuth_rad).abs() < 1e-15);
    }
}

/// Just outside the table the end arc's cubic is extrapolated: the arcs
/// are cubics, so the closed form holds there too; beyond the margin the
/// table refuses, and the plain accessor never extrapolates.
#[test]
fn extends_the_end_arcs_by_the_margin_only() {
    let n = shipped();
    for t in [-0.4, -EDGE_EXTRAPOLATION_S, 100.7] {
        let (r, v, _) = n.state_ssk_extended(t).unwrap();
        let (r_true, v_true) = arcs(t);
        assert!(
            (r - r_true).norm() < 1e-9,
            "t = {t}: {}",
            (r - r_true).norm()
        );
        assert!((v - v_true).norm() < 1e-9);
        assert!(n.state_ssk(t).is_err());
        let e = n.state_at_s_extended(t).unwrap();
        assert!((e.r_ecef_m - n.ssk().position_to_ecef(&r_true)).norm() < 1e-6);
    }
    assert!(n.state_ssk_extended(-1.01).is_err());
    assert!(n.state_ssk_extended(101.5).is_err());
}

/// The shipped table with its `k`-th data row's field `col` replaced.
fn with_field(k: usize, col: usize, value: &str) -> (String, usize) {
    let mut lines: Vec<String> = SHIPPED.lines().map(str::to_string).collect();
    let first_data = lines.iter().position(|l| l.starts_with("t_s")).unwrap() + 1;
    let mut fields: Vec<String> = lines[first_data + k]
        .split(',')
        .map(str::to_string)
        .collect();
    fields[col] = value.to_string();
    lines[first_data + k] = fields.join(",");
    (lines.join("\n"), first_data + k + 1)
}

#[test]
fn a_finite_but_unphysical_value_is_refused_at_its_line() {
    // Before (issue #18, case 11): one 1e308 was read, and the filter's σ
    // went to 6.6e13 m with exit 0.
    let (text, line) = with_field(4, 2, "1e308");
    let err = Nominal::from_csv(&text, "big.csv", None).unwrap_err();
    assert_eq!(err.line, line);
    let message = err.to_string();
    assert!(
        message.starts_with(&format!("big.csv:{line}:")),
        "{message}"
    );
    assert!(message.contains("physical limit"), "{message}");
    let (text, _) = with_field(4, 5, "3e4");
    assert!(Nominal::from_csv(&text, "fast.csv", None).is_err());
}

#[test]
fn a_huge_bad_field_is_quoted_short() {
    // Before (case 12): a 200 MB line was echoed into the message whole.
    let (text, _) = with_field(2, 1, &"9x".repeat(500_000));
    let message = Nominal::from_csv(&text, "long.csv", None)
        .unwrap_err()
        .to_string();
    assert!(message.len() < 200, "{} bytes", message.len());
    assert!(message.contains('…'), "{message}");
}
