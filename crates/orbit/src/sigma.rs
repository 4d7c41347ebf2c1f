//! σ of the first orbit, propagated from the covariance of the cutoff state.

use crate::first_orbit::{FirstOrbit, OrbitError};
use ascent_core::earth::Ellipsoid;
use nalgebra::{Matrix6, SMatrix, Vector3, Vector6};

/// 1σ of each first-orbit parameter, in the same units and keys.
pub type OrbitSigma = FirstOrbit;

/// Central-difference steps for position (m) and velocity (m/s): small
/// against the σ of a launch state (tens of metres, tenths of m/s) and
/// large against the propagation's numerical noise.
const STEP_POS_M: f64 = 1.0;
const STEP_VEL_MPS: f64 = 1e-3;

/// ∂(H_min, H_max, T, T_osc, I)/∂(r, v)_ECEF by central differences.
pub fn orbit_jacobian(
    r_ecef_m: &Vector3<f64>,
    v_ecef_mps: &Vector3<f64>,
    ell: &Ellipsoid,
) -> Result<SMatrix<f64, 5, 6>, OrbitError> {
    let x0 = Vector6::new(
        r_ecef_m.x,
        r_ecef_m.y,
        r_ecef_m.z,
        v_ecef_mps.x,
        v_ecef_mps.y,
        v_ecef_mps.z,
    );
    let eval = |x: &Vector6<f64>| -> Result<[f64; 5], OrbitError> {
        let orbit = FirstOrbit::from_ecef(
            &x.fixed_rows::<3>(0).into(),
            &x.fixed_rows::<3>(3).into(),
            ell,
        )?;
        Ok(orbit.to_array())
    };
    let mut j = SMatrix::<f64, 5, 6>::zeros();
    for k in 0..6 {
        let step = if k < 3 { STEP_POS_M } else { STEP_VEL_MPS };
        let mut dx = Vector6::zeros();
        dx[k] = step;
        let (plus, minus) = (eval(&(x0 + dx))?, eval(&(x0 - dx))?);
        for row in 0..5 {
            j[(row, k)] = (plus[row] - minus[row]) / (2.0 * step);
        }
    }
    Ok(j)
}

/// 1σ of the first orbit for a cutoff state with ECEF covariance `cov`
/// (position m², velocity (m/s)², order x y z vx vy vz): √diag(J P Jᵀ).
pub fn orbit_sigma(
    r_ecef_m: &Vector3<f64>,
    v_ecef_mps: &Vector3<f64>,
    cov_ecef: &Matrix6<f64>,
    ell: &Ellipsoid,
) -> Result<OrbitSigma, OrbitError> {
    let j = orbit_jacobian(r_ecef_m, v_ecef_mps, ell)?;
    let p = j * cov_ecef * j.transpose();
    Ok(FirstOrbit::from_array(std::array::from_fn(|k| {
        p[(k, k)].max(0.0).sqrt()
    })))
}

#[cfg(test)]
mod tests {
    use super::*;
    use ascent_core::earth::WGS84;
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};

    #[test]
    fn linear_sigma_matches_sampling_the_covariance() {
        // A cutoff-like state: 51.6°, ~220 km, slightly elliptic.
        let r0 = WGS84.a_m + 220e3;
        let (s, c) = 51.6f64.to_radians().sin_cos();
        let r = Vector3::new(r0 * 0.8, r0 * 0.6, 0.0);
        let v_circ = (WGS84.gm_m3ps2 / r0).sqrt() * 1.004;
        let v_inertial = Vector3::new(-0.6 * c, 0.8 * c, s) * v_circ + Vector3::new(0.0, 0.0, 30.0);
        let v = v_inertial - WGS84.omega_ecef_radps().cross(&r);
        // Radar-like accuracy with a position–velocity correlation.
        let mut l = Matrix6::zeros();
        for k in 0..3 {
            l[(k, k)] = 300.0;
            l[(k + 3, k + 3)] = 0.5;
            l[(k + 3, k)] = 0.4 * 0.5;
        }
        let cov = l * l.transpose();
        let sigma = orbit_sigma(&r, &v, &cov, &WGS84).unwrap().to_array();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let n = 1500;
        let mut sum = [0.0; 5];
        let mut sum2 = [0.0; 5];
        for _ in 0..n {
            let z = Vector6::from_fn(|_, _| StandardNormal.sample(&mut rng));
            let dx = l * z;
            let o = FirstOrbit::from_ecef(
                &(r + dx.fixed_rows::<3>(0)),
                &(v + dx.fixed_rows::<3>(3)),
                &WGS84,
            )
            .unwrap()
            .to_array();
            for k in 0..5 {
                sum[k] += o[k];
                sum2[k] += o[k] * o[k];
            }
        }
        for k in 0..5 {
            let mean = sum[k] / n as f64;
            let sampled = (sum2[k] / n as f64 - mean * mean).sqrt();
            // Sampling error of a std from 1500 draws is 1.8 % (1σ).
            assert!(
                (sampled / sigma[k] - 1.0).abs() < 0.08,
                "param {k}: sampled {sampled} linear {}",
                sigma[k]
            );
        }
    }
}
