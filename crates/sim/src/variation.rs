//! Slow changes within a real flight: throttle and steering that vary
//! during a stage, as they do between real flights of one vehicle (a
//! Falcon 9 flight differs from another of the same mission by 3–8 % of
//! thrust in stage 1, 12–36 % in stage 2, and 1–13° of thrust direction,
//! changing within the stage: testdata/realascent/README.md). Zero on the
//! nominal.
//!
//! Each is two harmonics: the throttle over each stage's burn, zero-mean
//! over it (the mass flow follows the throttle, so the stage still burns
//! out at its nominal time); the steering over the planned flight.

use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Which stage burns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Burner {
    /// The strap-on boosters (first stage).
    Boosters,
    /// The core (second stage).
    Core,
    /// The third stage.
    Upper,
}

/// The variations of one flight.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Variation {
    /// Per stage (boosters, core, upper): amplitudes of the throttle's
    /// first and second harmonic over the burn, relative.
    pub throttle_rel: [[f64; 2]; 3],
    /// Pitch and yaw: amplitudes of the first and second harmonic over
    /// `period_s`, deg.
    pub steering_deg: [[f64; 2]; 2],
    /// Period of the steering harmonics, s (the planned burn).
    pub period_s: f64,
}

/// a₀ sin(2πs) + a₁ sin(4πs).
fn harmonics(a: &[f64; 2], s: f64) -> f64 {
    a[0] * (TAU * s).sin() + a[1] * (2.0 * TAU * s).sin()
}

impl Variation {
    /// The throttle factor of `burner` at `t_s`, for a burn that starts at
    /// `start_s` and lasts `burn_s` (1 outside it).
    pub fn throttle(&self, burner: Burner, t_s: f64, start_s: f64, burn_s: f64) -> f64 {
        let a = &self.throttle_rel[burner as usize];
        if burn_s <= 0.0 || !(start_s..=start_s + burn_s).contains(&t_s) {
            return 1.0;
        }
        1.0 + harmonics(a, (t_s - start_s) / burn_s)
    }

    /// The (pitch, yaw) offsets at `t_s`, rad.
    pub fn steering_rad(&self, t_s: f64) -> (f64, f64) {
        if self.period_s <= 0.0 {
            return (0.0, 0.0);
        }
        let s = t_s / self.period_s;
        let [pitch, yaw] = &self.steering_deg;
        (
            harmonics(pitch, s).to_radians(),
            harmonics(yaw, s).to_radians(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The throttle's mean over the burn is 1 (the stage burns out on
    /// time): midpoint rule over 10,000 steps against the closed form.
    #[test]
    fn the_throttle_averages_to_one_over_the_burn() {
        let v = Variation {
            throttle_rel: [[0.05, -0.03], [0.0, 0.0], [0.1, 0.02]],
            ..Variation::default()
        };
        let (start, burn, n) = (287.0, 240.0, 10_000);
        let mean: f64 = (0..n)
            .map(|k| {
                v.throttle(
                    Burner::Upper,
                    start + burn * (k as f64 + 0.5) / n as f64,
                    start,
                    burn,
                )
            })
            .sum::<f64>()
            / n as f64;
        assert!((mean - 1.0).abs() < 1e-9, "{mean}");
        // A quarter into the burn: 1 + a₀ sin(π/2) + a₁ sin(π) = 1.1.
        assert!((v.throttle(Burner::Upper, start + burn / 4.0, start, burn) - 1.1).abs() < 1e-12);
        assert_eq!(v.throttle(Burner::Upper, start - 1.0, start, burn), 1.0);
        assert_eq!(v.throttle(Burner::Core, start + 10.0, start, burn), 1.0);
        assert_eq!(Variation::default().steering_rad(100.0), (0.0, 0.0));
    }
}
