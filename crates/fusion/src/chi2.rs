//! χ² distribution: the regularized incomplete gamma function and its
//! inverse, for the gate's thresholds and the NEES/NIS consistency bands.
//!
//! `P(a, x)` by its power series for `x < a + 1` and `Q(a, x)` by Lentz's
//! continued fraction otherwise (Numerical Recipes §6.2); `ln Γ` by the
//! Lanczos approximation (g = 7, 9 terms, ~1e-15). The quantile starts from
//! the Wilson–Hilferty cube-root approximation and is polished by
//! safeguarded Newton steps on whichever tail is smaller, so upper-tail
//! probabilities such as 1 − 0.9973 keep their relative accuracy.

use std::f64::consts::PI;

const LANCZOS: [f64; 9] = [
    0.999_999_999_999_809_9,
    676.520_368_121_885_1,
    -1_259.139_216_722_402_8,
    771.323_428_777_653_1,
    -176.615_029_162_140_6,
    12.507_343_278_686_905,
    -0.138_571_095_265_720_12,
    9.984_369_578_019_572e-6,
    1.505_632_735_149_311_6e-7,
];

/// ln Γ(a) for a > 0.
pub fn ln_gamma(a: f64) -> f64 {
    if a < 0.5 {
        // Reflection: Γ(a)Γ(1−a) = π / sin(πa).
        return (PI / (PI * a).sin()).ln() - ln_gamma(1.0 - a);
    }
    let z = a - 1.0;
    let t = z + 7.5;
    let sum = LANCZOS[1..]
        .iter()
        .enumerate()
        .fold(LANCZOS[0], |s, (i, c)| s + c / (z + i as f64 + 1.0));
    0.5 * (2.0 * PI).ln() + (z + 0.5) * t.ln() - t + sum.ln()
}

/// The regularized lower incomplete gamma function P(a, x) and its
/// complement Q(a, x) = 1 − P(a, x), each accurate in its own right.
pub fn regularized_gamma(a: f64, x: f64) -> (f64, f64) {
    if x <= 0.0 {
        return (0.0, 1.0);
    }
    if x < a + 1.0 {
        let p = gamma_series(a, x);
        (p, 1.0 - p)
    } else {
        let q = gamma_continued_fraction(a, x);
        (1.0 - q, q)
    }
}

/// ln of the common prefactor x^a e^{−x} / Γ(a).
fn ln_prefactor(a: f64, x: f64) -> f64 {
    a * x.ln() - x - ln_gamma(a)
}

fn gamma_series(a: f64, x: f64) -> f64 {
    let mut term = 1.0 / a;
    let mut sum = term;
    let mut ap = a;
    for _ in 0..100_000 {
        ap += 1.0;
        term *= x / ap;
        sum += term;
        if term.abs() < sum.abs() * 1e-17 {
            break;
        }
    }
    (sum.ln() + ln_prefactor(a, x)).exp()
}

fn gamma_continued_fraction(a: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let mut b = x + 1.0 - a;
    let mut c = 1.0 / TINY;
    let mut d = 1.0 / b;
    let mut h = d;
    for i in 1..100_000 {
        let an = -(i as f64) * (i as f64 - a);
        b += 2.0;
        d = an * d + b;
        if d.abs() < TINY {
            d = TINY;
        }
        c = b + an / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let delta = d * c;
        h *= delta;
        if (delta - 1.0).abs() < 1e-16 {
            break;
        }
    }
    (h.ln() + ln_prefactor(a, x)).exp()
}

/// χ² cumulative distribution with `dof` degrees of freedom, as (P, Q).
pub fn chi2_cdf(x: f64, dof: f64) -> (f64, f64) {
    regularized_gamma(0.5 * dof, 0.5 * x)
}

/// χ² probability density with `dof` degrees of freedom.
fn chi2_pdf(x: f64, dof: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    let a = 0.5 * dof;
    ((a - 1.0) * x.ln() - 0.5 * x - a * 2f64.ln() - ln_gamma(a)).exp()
}

/// Standard normal quantile Φ⁻¹(p), Acklam's rational approximation
/// (relative error < 1.2e-9; good enough as a starting value).
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    let tail = |q: f64| {
        let q = (-2.0 * q.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    if p < 0.02425 {
        tail(p)
    } else if p > 1.0 - 0.02425 {
        -tail(1.0 - p)
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

/// The χ² quantile: the x with P(χ²_dof ≤ x) = `p`, for 0 < p < 1 and
/// dof > 0. Returns NaN outside that domain.
pub fn chi2_quantile(p: f64, dof: f64) -> f64 {
    if !(p > 0.0 && p < 1.0 && dof > 0.0) {
        return f64::NAN;
    }
    let upper = p > 0.5;
    let target = if upper { 1.0 - p } else { p };
    let tail = |x: f64| {
        let (lo, hi) = chi2_cdf(x, dof);
        if upper {
            hi
        } else {
            lo
        }
    };
    // Wilson–Hilferty: (χ²/k)^{1/3} ≈ N(1 − 2/(9k), 2/(9k)).
    let s = 2.0 / (9.0 * dof);
    let z = normal_quantile(p);
    let mut x = (dof * (1.0 - s + z * s.sqrt()).powi(3)).max(1e-3 * dof.min(1.0));
    // Bracket [lo, hi] kept for the safeguard: tail(x) decreases with x for
    // the upper tail and increases for the lower one.
    let (mut lo, mut hi) = (0.0, f64::INFINITY);
    for _ in 0..200 {
        let f = tail(x) - target;
        let too_small = if upper { f > 0.0 } else { f < 0.0 };
        if too_small {
            lo = x;
        } else {
            hi = x;
        }
        let slope = if upper {
            -chi2_pdf(x, dof)
        } else {
            chi2_pdf(x, dof)
        };
        let mut next = x - f / slope;
        if !(next > lo && next < hi && next.is_finite()) {
            next = if hi.is_finite() {
                0.5 * (lo + hi)
            } else {
                2.0 * x
            };
        }
        if (next - x).abs() <= 1e-14 * x {
            return next;
        }
        x = next;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ln_gamma_matches_factorials_and_half_integers() {
        assert!((ln_gamma(1.0)).abs() < 1e-14);
        assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-13);
        assert!((ln_gamma(0.5) - PI.sqrt().ln()).abs() < 1e-13);
        assert!((ln_gamma(101.0) - 363.739_375_555_563_5).abs() < 1e-10);
    }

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
