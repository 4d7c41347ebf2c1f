//! Monte Carlo envelope figures on synthetic statistics.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_report::{envelope_figure, EnvelopeSeries, ReportError};

fn series(n: usize) -> EnvelopeSeries {
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 10.0).collect();
    let u: Vec<f64> = t.iter().map(|t| t / 530.0).collect();
    EnvelopeSeries {
        axis: "Y".into(),
        mean_m: u.iter().map(|u| -1500.0 * u * u).collect(),
        min_m: u.iter().map(|u| -6000.0 * u * u).collect(),
        max_m: u.iter().map(|u| 2500.0 * u * u).collect(),
        std_m: u.iter().map(|u| 1800.0 * u * u).collect(),
        sigma_mean_m: u.iter().map(|u| 90.0 + 250.0 * u).collect(),
        error_rms_m: None,
        bound_m: None,
        t_s: t,
    }
}

#[test]
fn envelope_svg_and_png_are_written() {
    let dir = std::env::temp_dir().join(format!("ascent-envelope-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let svg_path = dir.join("figures/envelope_radar_y.svg");
    envelope_figure(&svg_path, "Radar mode, 100 runs — Y", &series(54)).unwrap();
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    assert!(svg.starts_with("<svg") || svg.starts_with("<?xml"));
    assert!(svg.trim_end().ends_with("</svg>"));
    for text in [
        "min / max",
        "mean ± σ",
        "mean filter σ",
        "ΔY, km",
        "σ, m",
        "t, s from lift-off",
    ] {
        assert!(svg.contains(text), "svg lacks {text:?}");
    }
    assert!(!svg.contains("Cramér–Rao"), "no bound, no bound line");
    let mut s = series(54);
    s.error_rms_m = Some(s.sigma_mean_m.iter().map(|x| 1.1 * x).collect());
    // A bound at most times (NaN where no run had it: the line breaks).
    let mut bound: Vec<f64> = s.sigma_mean_m.iter().map(|x| 0.8 * x).collect();
    bound[3] = f64::NAN;
    s.bound_m = Some(bound);
    let bound_path = dir.join("figures/envelope_radar_y_bound.svg");
    envelope_figure(&bound_path, "Radar mode, 100 runs — Y", &s).unwrap();
    let svg = std::fs::read_to_string(&bound_path).unwrap();
    assert!(svg.contains("posterior Cramér–Rao bound"));
    assert!(!svg.contains("NaN"));
    let png_path = dir.join("figures/envelope_radar_y.png");
    envelope_figure(&png_path, "Radar mode, 100 runs — Y", &s).unwrap();
    let png = std::fs::read(&png_path).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn unequal_series_are_refused_with_the_path() {
    let mut s = series(10);
    s.std_m.pop();
    let path = std::env::temp_dir().join("never-written-envelope.svg");
    let err = envelope_figure(&path, "bad", &s).unwrap_err();
    assert!(matches!(err, ReportError::BadSeries { .. }));
    assert!(err.to_string().contains("never-written-envelope.svg"));
    assert!(err.to_string().contains("std_m"));
    let mut s = series(10);
    s.bound_m = Some(vec![1.0; 9]);
    let err = envelope_figure(&path, "bad", &s).unwrap_err();
    assert!(err.to_string().contains("bound_m has 9 points"));
    assert!(!path.exists());
    let err = envelope_figure(&path, "empty", &EnvelopeSeries::default()).unwrap_err();
    assert!(err.to_string().contains("no time point"));
}
