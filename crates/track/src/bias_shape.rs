//! The loose mode's GNSS bias, shaped as the receiver reports its fixes
//! ([`crate::BiasAxes::Receiver`]): the slow errors of a fix (orbits,
//! clocks, ionosphere) reach it through the same satellite geometry as its
//! noise, so the bias takes the shape of the first fix's covariance in SSK,
//! at the configured RMS and correlation time.

use crate::config::TrackConfig;
use crate::input::{GnssMeasurement, Payload};
use ascent_core::frames::LocalFrame;
use ascent_fusion::state::BlockModel;
use ascent_fusion::Filter;
use ascent_gnss::blocks::POSITION_BIAS;
use nalgebra::Vector3;

/// The SSK per-axis factors (RMS 1) of a fix's reported position
/// covariance: isotropic when it gives one σ or none; `None` for anything
/// but a fix, or a covariance with no positive variance.
pub fn fix_axis_ratio(payload: &Payload, ssk: &LocalFrame) -> Option<[f64; 3]> {
    let Payload::Gnss(GnssMeasurement::Pvt { covariance, .. }) = payload else {
        return None;
    };
    let Some(cov) = covariance.as_ref().map(|c| c.pos_m2) else {
        return Some([1.0; 3]);
    };
    let var: [f64; 3] = std::array::from_fn(|k| {
        let axis = ssk.vector_to_ecef(&Vector3::ith(k, 1.0));
        (axis.transpose() * cov * axis)[(0, 0)]
    });
    let mean = var.iter().sum::<f64>() / 3.0;
    (mean > 0.0 && var.iter().all(|v| v.is_finite() && *v >= 0.0))
        .then(|| var.map(|v| (v / mean).sqrt()))
}

/// Restarts the filter's GNSS bias with the shape of `ratio` (before any
/// fix has been used: the bias is then unobserved, at its steady
/// covariance). Whether the filter has such a block.
pub fn shape<const N: usize>(
    filter: &mut Filter<N>,
    config: &TrackConfig,
    ratio: [f64; 3],
) -> bool {
    let model = BlockModel::GaussMarkov3 {
        axes: config.gnss_bias(ratio),
    };
    filter.restart_block(POSITION_BIAS, model).is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::FixCovariance;
    use ascent_core::earth::WGS84;
    use ascent_core::geodetic::Geodetic;
    use nalgebra::Matrix3;

    /// SSK at Baikonur's latitude, aimed 61° from north.
    fn ssk() -> LocalFrame {
        LocalFrame::launch(
            &Geodetic::from_degrees(45.92, 63.34, 90.0),
            61f64.to_radians(),
            &WGS84,
        )
    }

    fn fix(covariance: Option<Matrix3<f64>>) -> Payload {
        Payload::Gnss(GnssMeasurement::Pvt {
            r_ecef_m: Vector3::zeros(),
            v_ecef_mps: Vector3::zeros(),
            sigma_pos_m: Some(2.0),
            sigma_vel_mps: None,
            covariance: covariance.map(|pos_m2| {
                Box::new(FixCovariance {
                    pos_m2,
                    vel_m2ps2: Matrix3::identity(),
                })
            }),
        })
    }

    #[test]
    fn one_sigma_is_an_isotropic_bias() {
        assert_eq!(fix_axis_ratio(&fix(None), &ssk()), Some([1.0; 3]));
        let iso = Some(Matrix3::identity() * 4.0);
        let r = fix_axis_ratio(&fix(iso), &ssk()).unwrap();
        assert!(r.iter().all(|v| (v - 1.0).abs() < 1e-12), "{r:?}");
    }

    #[test]
    fn a_fix_worse_vertically_gives_a_taller_bias() {
        // 3 m vertically, 1 m horizontally: SSK variances 1, 9, 1, mean 11/3.
        let frame = ssk();
        let up = frame.vector_to_ecef(&Vector3::y());
        let cov = Matrix3::identity() + up * up.transpose() * 8.0;
        let r = fix_axis_ratio(&fix(Some(cov)), &frame).unwrap();
        let want = [
            (3.0f64 / 11.0).sqrt(),
            (27.0f64 / 11.0).sqrt(),
            (3.0f64 / 11.0).sqrt(),
        ];
        for (got, want) in r.iter().zip(want) {
            assert!((got - want).abs() < 1e-12, "{r:?}");
        }
        let rms = (r.iter().map(|v| v * v).sum::<f64>() / 3.0).sqrt();
        assert!((rms - 1.0).abs() < 1e-12);
    }

    #[test]
    fn no_degenerate_covariance_shapes_it() {
        assert_eq!(fix_axis_ratio(&fix(Some(Matrix3::zeros())), &ssk()), None);
        let nan = Matrix3::identity() * f64::NAN;
        assert_eq!(fix_axis_ratio(&fix(Some(nan)), &ssk()), None);
    }
}
