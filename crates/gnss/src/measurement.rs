//! The receiver's measurements as a pipeline takes them (pseudorange,
//! pseudorange-rate, the receiver's own fix), with the checks that need no
//! estimate and the filter's observation of each.
//!
//! With the `serde` feature they serialize tagged by the contract's `kind`
//! (`pseudorange`, `pseudorange_rate`, `pvt`), vectors as `[x, y, z]` and
//! matrices as rows.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::SatId;
use ascent_core::earth::WGS84;
use ascent_fusion::channel::Observation;
use ascent_fusion::sensor::Refusal;
use hifitime::Epoch;
use nalgebra::{Matrix3, Matrix6, SVector, Vector3};

/// Shortest pseudorange accepted, m: a GNSS satellite (≥ 19,100 km up)
/// seen from low Earth orbit, less a generous clock bias.
pub const PR_MIN_M: f64 = 1.5e7;
/// Longest pseudorange accepted, m: to a satellite beyond the limb from
/// 1000 km up (≈ 30,000 km), plus a 10 ms receiver clock bias.
pub const PR_MAX_M: f64 = 3.0e7 + 3.0e6;
/// Largest pseudorange-rate magnitude accepted, m/s: LEO speed plus
/// GNSS satellite speed plus a drift of a few hundred m/s.
pub const PRR_MAX_MPS: f64 = 15_000.0;
/// Receiver solutions must lie between 10 km below the ellipsoid's
/// semi-minor axis and 3000 km above its semi-major axis, m.
pub const PVT_RADIUS_RANGE_M: (f64, f64) = (
    WGS84.a_m * (1.0 - WGS84.flattening) - 1e4,
    WGS84.a_m + 3.0e6,
);
/// Largest receiver-solution speed accepted, m/s (escape speed at LEO).
pub const PVT_SPEED_MAX_MPS: f64 = 11_500.0;
/// A fix's position σ per axis must lie in this range, m: from a
/// millimetre (below any code or carrier fix; 1e-300 had made the update's
/// covariance indefinite and the whole run meaningless) to 100 km.
pub const PVT_SIGMA_POS_RANGE_M: (f64, f64) = (1e-3, 1e5);
/// A fix's velocity σ per axis must lie in this range, m/s.
pub const PVT_SIGMA_VEL_RANGE_MPS: (f64, f64) = (1e-4, 1e3);

/// What the receiver measured.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(tag = "kind", rename_all = "snake_case")
)]
pub enum GnssMeasurement {
    /// A pseudorange (C1C), m.
    Pseudorange {
        /// Satellite.
        sat: SatId,
        /// Pseudorange, m.
        pr_m: f64,
    },
    /// A pseudorange-rate (−λ·D1C), m/s.
    PseudorangeRate {
        /// Satellite.
        sat: SatId,
        /// Pseudorange-rate, m/s.
        prr_mps: f64,
    },
    /// The receiver's own position-velocity solution, ECEF.
    Pvt {
        /// Position, m.
        #[cfg_attr(feature = "serde", serde(with = "vector3"))]
        r_ecef_m: Vector3<f64>,
        /// Velocity, m/s.
        #[cfg_attr(feature = "serde", serde(with = "vector3"))]
        v_ecef_mps: Vector3<f64>,
        /// 1σ per position axis, m, if the receiver gives it.
        sigma_pos_m: Option<f64>,
        /// 1σ per velocity axis, m/s, if the receiver gives it.
        sigma_vel_mps: Option<f64>,
        /// The fix's full covariance, if the receiver gives it (it then
        /// replaces the σ above: a fix's vertical error is larger than its
        /// horizontal, and its ECEF axes are correlated).
        covariance: Option<Box<FixCovariance>>,
    },
}

/// A receiver fix's covariance, ECEF, as receivers report it (e.g. u-blox
/// UBX-NAV-COV, there in NED): position and velocity blocks, their cross
/// terms taken as zero.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FixCovariance {
    /// Position covariance, m².
    #[cfg_attr(feature = "serde", serde(with = "matrix3"))]
    pub pos_m2: Matrix3<f64>,
    /// Velocity covariance, m²/s².
    #[cfg_attr(feature = "serde", serde(with = "matrix3"))]
    pub vel_m2ps2: Matrix3<f64>,
}

impl FixCovariance {
    /// The 6×6 covariance of (position, velocity).
    pub fn matrix(&self) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.pos_m2);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.vel_m2ps2);
        m
    }

    /// Whether both blocks are finite, symmetric and positive definite.
    pub fn is_valid(&self) -> bool {
        let ok = |m: &Matrix3<f64>| {
            m.iter().all(|v| v.is_finite())
                && (m - m.transpose()).abs().max() <= 1e-9 * m.abs().max()
                && m.cholesky().is_some()
        };
        ok(&self.pos_m2) && ok(&self.vel_m2ps2)
    }
}

impl GnssMeasurement {
    /// The contract's `kind` of the measurement.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Pseudorange { .. } => "pseudorange",
            Self::PseudorangeRate { .. } => "pseudorange_rate",
            Self::Pvt { .. } => "pvt",
        }
    }

    /// Whether it is the receiver's own solution (loose coupling) rather
    /// than a raw observable of one satellite (tight coupling).
    pub fn is_fix(&self) -> bool {
        matches!(self, Self::Pvt { .. })
    }

    /// The satellite of a raw observable.
    pub fn sat(&self) -> Option<SatId> {
        match self {
            Self::Pseudorange { sat, .. } | Self::PseudorangeRate { sat, .. } => Some(*sat),
            Self::Pvt { .. } => None,
        }
    }

    /// A receiver fix with no σ of its own.
    pub fn fix(r_ecef_m: Vector3<f64>, v_ecef_mps: Vector3<f64>) -> Self {
        Self::Pvt {
            r_ecef_m,
            v_ecef_mps,
            sigma_pos_m: None,
            sigma_vel_mps: None,
            covariance: None,
        }
    }

    /// The checks that need no estimate: finite values within their
    /// documented ranges, a fix's covariance positive definite.
    pub fn check(&self) -> Result<(), Refusal> {
        match self {
            Self::Pseudorange { pr_m, .. } => in_range("pr_m", *pr_m, PR_MIN_M, PR_MAX_M),
            Self::PseudorangeRate { prr_mps, .. } => {
                in_range("prr_mps", *prr_mps, -PRR_MAX_MPS, PRR_MAX_MPS)
            }
            Self::Pvt {
                r_ecef_m,
                v_ecef_mps,
                sigma_pos_m,
                sigma_vel_mps,
                covariance,
            } => {
                let all_finite = r_ecef_m
                    .iter()
                    .chain(v_ecef_mps.iter())
                    .all(|v| v.is_finite());
                if !all_finite {
                    return Err(Refusal::new(
                        "not_finite",
                        "a position or velocity is not a finite number",
                    ));
                }
                let (pos, vel) = (PVT_SIGMA_POS_RANGE_M, PVT_SIGMA_VEL_RANGE_MPS);
                for (name, sigma, (lo, hi)) in [
                    ("sigma_pos_m", sigma_pos_m, pos),
                    ("sigma_vel_mps", sigma_vel_mps, vel),
                ] {
                    sigma.map_or(Ok(()), |s| in_range(name, s, lo, hi))?;
                }
                if let Some(c) = covariance {
                    if !c.is_valid() {
                        return Err(Refusal::new(
                            "bad_covariance",
                            "the fix covariance is not finite, symmetric and positive definite",
                        ));
                    }
                    let diagonal = |m: &Matrix3<f64>| m.diagonal().map(f64::sqrt);
                    for s in diagonal(&c.pos_m2).iter() {
                        in_range("covariance σ (position)", *s, pos.0, pos.1)?;
                    }
                    for s in diagonal(&c.vel_m2ps2).iter() {
                        in_range("covariance σ (velocity)", *s, vel.0, vel.1)?;
                    }
                }
                let (lo, hi) = PVT_RADIUS_RANGE_M;
                in_range("radius_m", r_ecef_m.norm(), lo, hi)?;
                in_range("speed_mps", v_ecef_mps.norm(), 0.0, PVT_SPEED_MAX_MPS)
            }
        }
    }

    /// The filter's observation at `epoch`: one component for a raw
    /// observable, six (position, velocity) for a fix, with the fix's own
    /// σ or covariance where it gives them.
    pub fn to_observation(&self, epoch: Epoch) -> Observation {
        match self {
            Self::Pseudorange { pr_m: v, .. } | Self::PseudorangeRate { prr_mps: v, .. } => {
                Observation::full(epoch, &[*v])
            }
            Self::Pvt {
                r_ecef_m: r,
                v_ecef_mps: v,
                sigma_pos_m,
                sigma_vel_mps,
                covariance,
            } => {
                let mut obs = Observation::full(epoch, &[r.x, r.y, r.z, v.x, v.y, v.z]);
                obs.covariance = covariance.as_ref().map(|c| c.matrix());
                if let (Some(sp), Some(sv)) = (sigma_pos_m, sigma_vel_mps) {
                    obs.sigma = Some(SVector::<f64, 6>::from_column_slice(&[
                        *sp, *sp, *sp, *sv, *sv, *sv,
                    ]));
                }
                obs
            }
        }
    }
}

fn in_range(name: &str, v: f64, lo: f64, hi: f64) -> Result<(), Refusal> {
    if !v.is_finite() {
        return Err(Refusal::new("not_finite", format!("{name} = {v}")));
    }
    if !(lo..=hi).contains(&v) {
        let detail = format!("{name} = {v} outside [{lo}, {hi}]");
        return Err(Refusal::new("out_of_range", detail));
    }
    Ok(())
}

/// A 3-vector as `[x, y, z]` (nalgebra's own serde is a feature Ascent
/// does not turn on).
#[cfg(feature = "serde")]
mod vector3 {
    use nalgebra::Vector3;
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &Vector3<f64>, serializer: S) -> Result<S::Ok, S::Error> {
        serde::Serialize::serialize(&[v.x, v.y, v.z], serializer)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(
        deserializer: D,
    ) -> Result<Vector3<f64>, D::Error> {
        <[f64; 3]>::deserialize(deserializer).map(Vector3::from)
    }
}

/// A 3 × 3 matrix as its rows.
#[cfg(feature = "serde")]
mod matrix3 {
    use nalgebra::Matrix3;
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(m: &Matrix3<f64>, serializer: S) -> Result<S::Ok, S::Error> {
        // nalgebra's arrays are columns: the transpose's are the rows.
        let rows: [[f64; 3]; 3] = m.transpose().into();
        serde::Serialize::serialize(&rows, serializer)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(
        deserializer: D,
    ) -> Result<Matrix3<f64>, D::Error> {
        let rows = <[[f64; 3]; 3]>::deserialize(deserializer)?;
        Ok(Matrix3::from(rows).transpose())
    }
}

#[cfg(test)]
#[allow(clippy::indexing_slicing, clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn pvt_limits_admit_a_launch_and_refuse_nonsense() {
        let (lo, hi) = PVT_RADIUS_RANGE_M;
        assert!(in_range("r", WGS84.a_m + 200e3, lo, hi).is_ok());
        assert!(in_range("r", 1.0, lo, hi).is_err());
        assert_eq!(
            in_range("r", f64::NAN, 0.0, 1.0).unwrap_err().code,
            "not_finite"
        );
    }

    #[test]
    fn a_fix_covariance_that_is_not_positive_definite_is_refused() {
        let fix = |pos_m2: Matrix3<f64>| GnssMeasurement::Pvt {
            r_ecef_m: Vector3::new(WGS84.a_m + 10e3, 0.0, 0.0),
            v_ecef_mps: Vector3::new(0.0, 500.0, 0.0),
            sigma_pos_m: None,
            sigma_vel_mps: None,
            covariance: Some(Box::new(FixCovariance {
                pos_m2,
                vel_m2ps2: Matrix3::identity() * 1e-3,
            })),
        };
        assert!(fix(Matrix3::identity()).check().is_ok());
        // Correlation 2 between x and y; an asymmetric one; a NaN.
        let mut bad = [Matrix3::identity(); 3];
        bad[0][(0, 1)] = 2.0;
        bad[0][(1, 0)] = 2.0;
        bad[1][(0, 1)] = 0.5;
        bad[2][(2, 2)] = f64::NAN;
        for m in bad {
            let e = fix(m).check().unwrap_err();
            assert_eq!(e.code, "bad_covariance", "{m}");
        }
    }

    /// A fix's σ is used or refused at stage 1 by its documented range:
    /// 1e-300 m had made the update's covariance indefinite and the whole
    /// run meaningless; a zero or negative one was "not finite"; one of
    /// 1e308 hid behind a covariance.
    #[test]
    fn a_fix_sigma_outside_its_range_is_refused_with_its_reason() {
        let fix = |sigma_pos_m: Option<f64>, pos_m2: Option<Matrix3<f64>>| GnssMeasurement::Pvt {
            r_ecef_m: Vector3::new(WGS84.a_m + 10e3, 0.0, 0.0),
            v_ecef_mps: Vector3::new(0.0, 500.0, 0.0),
            sigma_pos_m,
            sigma_vel_mps: Some(0.05),
            covariance: pos_m2.map(|pos_m2| {
                Box::new(FixCovariance {
                    pos_m2,
                    vel_m2ps2: Matrix3::identity() * 1e-3,
                })
            }),
        };
        assert!(fix(Some(2.5), None).check().is_ok());
        for bad in [1e-300, 0.0, -1.0, 1e308] {
            assert_eq!(
                fix(Some(bad), None).check().unwrap_err().code,
                "out_of_range"
            );
        }
        let e = fix(Some(1e308), Some(Matrix3::identity()))
            .check()
            .unwrap_err();
        assert_eq!(e.code, "out_of_range");
        let e = fix(None, Some(Matrix3::identity() * 1e-12))
            .check()
            .unwrap_err();
        assert!(e.detail.contains("covariance σ"), "{e:?}");
    }

    #[test]
    fn raw_observables_outside_their_ranges_are_refused() {
        let g05 = SatId::gps(5);
        let pr = |pr_m| GnssMeasurement::Pseudorange { sat: g05, pr_m };
        assert!(pr(2.2e7).check().is_ok());
        assert_eq!(pr(1.0e7).check().unwrap_err().code, "out_of_range");
        assert_eq!(pr(f64::INFINITY).check().unwrap_err().code, "not_finite");
        let prr = |prr_mps| GnssMeasurement::PseudorangeRate { sat: g05, prr_mps };
        assert!(prr(-800.0).check().is_ok());
        assert_eq!(prr(2e4).check().unwrap_err().code, "out_of_range");
    }
}
