//! χ² distribution for the gate's thresholds and the NEES/NIS consistency
//! bands, from the `statrs` crate (MIT).
//!
//! Until issue #20 this was 289 hand-written lines (Numerical Recipes'
//! incomplete gamma, Lanczos ln Γ, Newton-polished Wilson–Hilferty
//! quantile). Measured against 50-digit mpmath quantiles over 1–1200
//! degrees of freedom and p from 0.0027 to 0.999999
//! (`tests/chi2_reference.rs`): worst relative error 2.3e-12 by hand,
//! 3.5e-12 by statrs; both far inside what a gate or a band needs, so the
//! kept crate serves.

use statrs::distribution::{ChiSquared, ContinuousCDF};

/// χ² cumulative distribution with `dof` degrees of freedom, as (P, Q),
/// each computed on its own (Q keeps its relative accuracy in the upper
/// tail). NaN for dof ≤ 0.
pub fn chi2_cdf(x: f64, dof: f64) -> (f64, f64) {
    match ChiSquared::new(dof) {
        Ok(d) => (d.cdf(x), d.sf(x)),
        Err(_) => (f64::NAN, f64::NAN),
    }
}

/// The χ² quantile: the x with P(χ²_dof ≤ x) = `p`, for 0 < p < 1 and
/// dof > 0. Returns NaN outside that domain.
pub fn chi2_quantile(p: f64, dof: f64) -> f64 {
    if !(p > 0.0 && p < 1.0) {
        return f64::NAN;
    }
    ChiSquared::new(dof).map_or(f64::NAN, |d| d.inverse_cdf(p))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_match_published_tables() {
        // (p, dof, table value) from standard χ² tables.
        let table = [
            (0.99, 1.0, 6.635),
            (0.95, 1.0, 3.841),
            (0.95, 3.0, 7.815),
            (0.99, 2.0, 9.210),
            (0.9973, 6.0, 20.06),
            (0.05, 10.0, 3.940),
            (0.025, 100.0, 74.222),
            (0.975, 100.0, 129.561),
            (0.999, 6.0, 22.458),
        ];
        // and to full precision against mpmath.
        let precise = [
            (0.9973, 6.0, 20.061_901_972_375_51),
            (0.99, 1.0, 6.634_896_601_021_214),
            (0.95, 3.0, 7.814_727_903_251_178),
            (0.05, 10.0, 3.940_299_136_119_06),
        ];
        for (p, k, expected) in precise {
            let x = chi2_quantile(p, k);
            assert!((x - expected).abs() < 1e-10 * expected, "χ²_{p}({k}) = {x}");
        }
        for (p, k, expected) in table {
            let expected: f64 = expected;
            let x = chi2_quantile(p, k);
            let tol = 0.0006 * f64::max(expected, 1.0);
            assert!(
                (x - expected).abs() < tol,
                "χ²_{p}({k}) = {x}, table {expected}"
            );
            let (lo, _) = chi2_cdf(x, k);
            assert!((lo - p).abs() < 1e-12, "cdf round trip {lo} vs {p}");
        }
    }

    #[test]
    fn one_dof_quantile_is_the_squared_normal_quantile() {
        // χ²(1) at 0.9973 is 3² to the precision of "0.9973" (3σ two-sided).
        let p = 1.0 - 2.0 * 0.001_349_898_031_630_094_5;
        assert!((chi2_quantile(p, 1.0) - 9.0).abs() < 1e-9);
    }

    #[test]
    fn large_dof_quantiles_for_nees_bands() {
        // 100 runs × 6 states: mean NEES band ≈ 6 ± 1.96·√(12/100).
        let lo = chi2_quantile(0.025, 600.0) / 100.0;
        let hi = chi2_quantile(0.975, 600.0) / 100.0;
        // Reference values from mpmath (30 digits).
        assert!((lo - 5.340_185_504_659).abs() < 1e-9, "{lo}");
        assert!((hi - 6.697_691_522_164).abs() < 1e-9, "{hi}");
    }

    #[test]
    fn outside_the_domain_is_nan() {
        assert!(chi2_quantile(0.0, 3.0).is_nan());
        assert!(chi2_quantile(0.5, 0.0).is_nan());
    }
}
