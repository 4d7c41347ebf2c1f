//! Optional elevation refraction correction: Bennett's formula.
//!
//! G. G. Bennett, "The calculation of astronomical refraction in marine
//! navigation", J. Navigation 35 (1982) 255–259; as given by J. Meeus,
//! *Astronomical Algorithms* (2nd ed., 1998), eq. 16.4:
//! R = cot(h₀ + 7.31 / (h₀ + 4.4)) arc-minutes for the apparent altitude h₀
//! in degrees, at 1010 mbar and 10 °C, good to 0.07′ over 0°–90°.
//!
//! It is an optical formula; radio refraction is some 15–25 % larger in a
//! humid atmosphere, so for a radar it is a first-order correction only. It
//! is off by default ([`Refraction::None`]). Bennett's formula diverges at
//! h₀ = −4.4°; below [`BENNETT_LOWEST_APPARENT_DEG`] the refraction is held
//! at its value there.

use serde::{Deserialize, Serialize};

/// Coefficient of Bennett's formula, degrees (Meeus eq. 16.4).
pub const BENNETT_A_DEG: f64 = 7.31;
/// Offset of Bennett's formula, degrees (Meeus eq. 16.4).
pub const BENNETT_B_DEG: f64 = 4.4;
/// Lowest apparent elevation at which the formula is evaluated, degrees
/// (Bennett fitted 0°–90°; the formula stays smooth down to about −1°).
pub const BENNETT_LOWEST_APPARENT_DEG: f64 = -1.0;

/// Which elevation refraction correction a radar model applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Refraction {
    /// Geometric elevation (the contract's default).
    #[default]
    None,
    /// Bennett's formula at standard conditions: measured = geometric + R.
    Bennett,
}

/// Bennett's refraction R (rad) and dR/dh₀ at apparent elevation `h0_rad`.
pub fn bennett_rad(h0_rad: f64) -> (f64, f64) {
    let h = h0_rad.to_degrees().max(BENNETT_LOWEST_APPARENT_DEG);
    let clamped = h0_rad.to_degrees() < BENNETT_LOWEST_APPARENT_DEG;
    let arg_deg = h + BENNETT_A_DEG / (h + BENNETT_B_DEG);
    let arg = arg_deg.to_radians();
    let r_arcmin = arg.cos() / arg.sin();
    let r_rad = (r_arcmin / 60.0).to_radians();
    if clamped {
        return (r_rad, 0.0);
    }
    // d(cot u)/du = −1/sin²u; du/dh = 1 − A/(h + B)²; arc-minutes per
    // radian of u is 1, so dR[arcmin]/dh[deg] = −(π/180)(du/dh)/sin²u and
    // the ratio of two angles in the same unit is dR/dh in rad/rad.
    let du_dh = 1.0 - BENNETT_A_DEG / ((h + BENNETT_B_DEG) * (h + BENNETT_B_DEG));
    let dr_arcmin_per_deg = -(du_dh / (arg.sin() * arg.sin())).to_radians();
    (r_rad, dr_arcmin_per_deg / 60.0)
}

/// The apparent elevation (rad) a refracting atmosphere shows for the
/// geometric elevation `el_rad`, and its derivative d(apparent)/d(geometric):
/// solves h₀ − R(h₀) = el by Newton's method.
pub fn apparent_from_geometric(el_rad: f64) -> (f64, f64) {
    let mut h0 = el_rad;
    for _ in 0..20 {
        let (r, dr) = bennett_rad(h0);
        let step = (h0 - r - el_rad) / (1.0 - dr);
        h0 -= step;
        if step.abs() < 1e-15 {
            break;
        }
    }
    let (_, dr) = bennett_rad(h0);
    (h0, 1.0 / (1.0 - dr))
}

impl Refraction {
    /// Measured elevation for a geometric one, and d(measured)/d(geometric).
    pub fn apply(&self, el_rad: f64) -> (f64, f64) {
        match self {
            Self::None => (el_rad, 1.0),
            Self::Bennett => apparent_from_geometric(el_rad),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arcmin(rad: f64) -> f64 {
        rad.to_degrees() * 60.0
    }

    #[test]
    fn meeus_published_values() {
        // Meeus, Astronomical Algorithms, example 16.a: h₀ = 0.5° → R = 28.754′.
        let (r, _) = bennett_rad(0.5f64.to_radians());
        assert!((arcmin(r) - 28.754).abs() < 0.0005, "{}", arcmin(r));
        // Meeus p. 106: at the zenith Bennett's formula gives −0.08″.
        let (r, _) = bennett_rad(90f64.to_radians());
        assert!((arcmin(r) * 60.0 + 0.08).abs() < 0.01);
    }

    /// Sæmundsson (1986), Meeus eq. 16.6: R from the *true* altitude h,
    /// R = 1.02 cot(h + 10.3 / (h + 5.11)) arc-minutes; Meeus: consistent
    /// with Bennett's to within 0.1′ (a published, independent formula).
    fn saemundsson_arcmin(h_deg: f64) -> f64 {
        1.02 / (h_deg + 10.3 / (h_deg + 5.11)).to_radians().tan()
    }

    #[test]
    fn inverse_agrees_with_saemundsson() {
        for i in 0..=90 {
            let el = (i as f64).to_radians();
            let (h0, _) = apparent_from_geometric(el);
            let r = arcmin(h0 - el);
            let s = saemundsson_arcmin(i as f64);
            assert!((r - s).abs() < 0.1, "{i}° {r} {s}");
        }
    }

    #[test]
    fn derivative_by_finite_differences() {
        for deg in [-3.0, -0.5, 0.0, 2.0, 10.0, 45.0, 89.0] {
            let el: f64 = f64::to_radians(deg);
            let h = 1e-6;
            let fd =
                (apparent_from_geometric(el + h).0 - apparent_from_geometric(el - h).0) / (2.0 * h);
            let (_, d) = apparent_from_geometric(el);
            assert!((fd - d).abs() < 1e-7, "{deg}: {fd} {d}");
        }
        assert_eq!(Refraction::None.apply(0.3), (0.3, 1.0));
        assert_eq!(Refraction::default(), Refraction::None);
    }
}
