//! Hermite interpolation of a state on one interval: cubic on position and
//! velocity, quintic when accelerations are given too. Both are exact at the
//! nodes and reproduce polynomials of their degree exactly.

use nalgebra::Vector3;

/// Position (m), velocity (m/s) and acceleration (m/s²), in that order.
pub type PosVelAcc = (Vector3<f64>, Vector3<f64>, Vector3<f64>);

/// One node of a table: time and the kinematic state there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    /// Time, s.
    pub t_s: f64,
    /// Position, m.
    pub r_m: Vector3<f64>,
    /// Velocity, m/s.
    pub v_mps: Vector3<f64>,
    /// Acceleration, m/s², when the table gives it.
    pub a_mps2: Option<Vector3<f64>>,
}

/// Position, velocity and acceleration interpolated at `t_s` in [n0.t_s, n1.t_s].
pub fn interpolate(n0: &Node, n1: &Node, t_s: f64) -> PosVelAcc {
    let h = n1.t_s - n0.t_s;
    let s = (t_s - n0.t_s) / h;
    match (n0.a_mps2, n1.a_mps2) {
        (Some(a0), Some(a1)) => quintic(n0, n1, &a0, &a1, h, s),
        _ => cubic(n0, n1, h, s),
    }
}

/// Basis weights (value, first and second derivative in s) of p0, h·v0, p1, h·v1.
fn cubic_basis(s: f64) -> [[f64; 4]; 3] {
    let (s2, s3) = (s * s, s * s * s);
    [
        [
            2.0 * s3 - 3.0 * s2 + 1.0,
            s3 - 2.0 * s2 + s,
            -2.0 * s3 + 3.0 * s2,
            s3 - s2,
        ],
        [
            6.0 * s2 - 6.0 * s,
            3.0 * s2 - 4.0 * s + 1.0,
            -6.0 * s2 + 6.0 * s,
            3.0 * s2 - 2.0 * s,
        ],
        [
            12.0 * s - 6.0,
            6.0 * s - 4.0,
            -12.0 * s + 6.0,
            6.0 * s - 2.0,
        ],
    ]
}

fn cubic(n0: &Node, n1: &Node, h: f64, s: f64) -> PosVelAcc {
    let b = cubic_basis(s);
    let terms = [n0.r_m, n0.v_mps * h, n1.r_m, n1.v_mps * h];
    let combine = |w: &[f64; 4]| {
        terms
            .iter()
            .zip(w)
            .map(|(t, w)| t * *w)
            .sum::<Vector3<f64>>()
    };
    (combine(&b[0]), combine(&b[1]) / h, combine(&b[2]) / (h * h))
}

/// Quintic Hermite basis (value, d/ds, d²/ds²) of p0, h·v0, h²·a0, h²·a1, h·v1, p1.
fn quintic_basis(s: f64) -> [[f64; 6]; 3] {
    let (s2, s3, s4, s5) = (s * s, s.powi(3), s.powi(4), s.powi(5));
    [
        [
            1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5,
            s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5,
            0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5,
            0.5 * s3 - s4 + 0.5 * s5,
            -4.0 * s3 + 7.0 * s4 - 3.0 * s5,
            10.0 * s3 - 15.0 * s4 + 6.0 * s5,
        ],
        [
            -30.0 * s2 + 60.0 * s3 - 30.0 * s4,
            1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4,
            s - 4.5 * s2 + 6.0 * s3 - 2.5 * s4,
            1.5 * s2 - 4.0 * s3 + 2.5 * s4,
            -12.0 * s2 + 28.0 * s3 - 15.0 * s4,
            30.0 * s2 - 60.0 * s3 + 30.0 * s4,
        ],
        [
            -60.0 * s + 180.0 * s2 - 120.0 * s3,
            -36.0 * s + 96.0 * s2 - 60.0 * s3,
            1.0 - 9.0 * s + 18.0 * s2 - 10.0 * s3,
            3.0 * s - 12.0 * s2 + 10.0 * s3,
            -24.0 * s + 84.0 * s2 - 60.0 * s3,
            60.0 * s - 180.0 * s2 + 120.0 * s3,
        ],
    ]
}

fn quintic(
    n0: &Node,
    n1: &Node,
    a0: &Vector3<f64>,
    a1: &Vector3<f64>,
    h: f64,
    s: f64,
) -> PosVelAcc {
    let b = quintic_basis(s);
    let terms = [
        n0.r_m,
        n0.v_mps * h,
        a0 * h * h,
        a1 * h * h,
        n1.v_mps * h,
        n1.r_m,
    ];
    let combine = |w: &[f64; 6]| {
        terms
            .iter()
            .zip(w)
            .map(|(t, w)| t * *w)
            .sum::<Vector3<f64>>()
    };
    (combine(&b[0]), combine(&b[1]) / h, combine(&b[2]) / (h * h))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A polynomial trajectory p(t) = Σ c_k t^k with its exact derivatives.
    fn poly(c: &[Vector3<f64>], t: f64) -> [Vector3<f64>; 3] {
        let mut out = [Vector3::zeros(); 3];
        for (k, ck) in c.iter().enumerate() {
            let k = k as i32;
            out[0] += ck * t.powi(k);
            if k >= 1 {
                out[1] += ck * (k as f64) * t.powi(k - 1);
            }
            if k >= 2 {
                out[2] += ck * (k * (k - 1)) as f64 * t.powi(k - 2);
            }
        }
        out
    }

    fn node(c: &[Vector3<f64>], t: f64, with_acc: bool) -> Node {
        let [r, v, a] = poly(c, t);
        Node {
            t_s: t,
            r_m: r,
            v_mps: v,
            a_mps2: with_acc.then_some(a),
        }
    }

    fn coeffs(n: usize) -> Vec<Vector3<f64>> {
        (0..n)
            .map(|k| {
                Vector3::new(1.0 + k as f64, -2.0 * k as f64, 0.5 / (k + 1) as f64)
                    * 10f64.powi(3 - k as i32)
            })
            .collect()
    }

    #[test]
    fn cubic_reproduces_a_cubic_exactly() {
        let c = coeffs(4);
        let (n0, n1) = (node(&c, 10.0, false), node(&c, 14.0, false));
        for t in [10.0, 11.3, 12.0, 13.99, 14.0] {
            let (r, v, a) = interpolate(&n0, &n1, t);
            let [re, ve, ae] = poly(&c, t);
            assert!(
                (r - re).norm() < 1e-6 && (v - ve).norm() < 1e-8 && (a - ae).norm() < 1e-8,
                "{t}"
            );
        }
    }

    #[test]
    fn quintic_reproduces_a_quintic_exactly() {
        let c = coeffs(6);
        let (n0, n1) = (node(&c, 3.0, true), node(&c, 5.5, true));
        for t in [3.0, 3.7, 4.25, 5.5] {
            let (r, v, a) = interpolate(&n0, &n1, t);
            let [re, ve, ae] = poly(&c, t);
            assert!(
                (r - re).norm() < 1e-6 && (v - ve).norm() < 1e-7 && (a - ae).norm() < 1e-7,
                "{t}"
            );
        }
    }
}
