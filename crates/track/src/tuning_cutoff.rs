//! The tuning's side of the cutoff watch ([`crate::cutoff`]): when the
//! estimate says the real engine is off (or on) while the nominal's is on
//! (or off), the deviation acceleration takes the difference of the two
//! specific forces.

use super::Tuning;
use crate::cutoff::{
    detection_sigma_s, energy, time_since_crossing_s, CutoffState, EnergyEstimate,
};
use ascent_core::nominal::Nominal;
use ascent_fusion::Filter;
use nalgebra::{SMatrix, SVector, Vector3};

/// How many σ of its timing a predicted cutoff must lie beyond the window
/// before the window is given up for it.
const LATE_MARGIN_SIGMA: f64 = 3.0;

impl Tuning {
    /// Looks at the estimate at the filter's epoch: has the real engine
    /// cut off before the window, or will it burn past it? Called for every
    /// measurement, not once per epoch: each update of the epoch moves the
    /// estimate (looking once per epoch took the flight-to-flight radar
    /// NEES from 6.51 to 7.20).
    pub(super) fn watch_cutoff<const N: usize>(
        &mut self,
        filter: &mut Filter<N>,
        nominal: &Nominal,
    ) {
        let (Some(mut c), Some(acc)) = (self.cutoff, filter.layout().acc()) else {
            return;
        };
        let t = nominal.t_s(filter.epoch());
        let w = self.config.event_window_s.max(0.0);
        // The last stage's deviation is settled from the previous event's
        // window's end.
        let last_stage_from_s = self
            .events
            .len()
            .checked_sub(2)
            .and_then(|i| self.events.get(i))
            .map_or(f64::NEG_INFINITY, |e| e.t_s + w);
        let x_a = acceleration(filter.state(), acc);
        let burning = match c.state {
            CutoffState::Burning => t > last_stage_from_s && t < c.t_s,
            CutoffState::BurningLate => true,
            _ => false,
        };
        let Some(e) = burning.then(|| energy(filter, nominal, t, &x_a)).flatten() else {
            return;
        };
        let in_window = t >= c.t_s - w;
        match c.state {
            // In the window: will the estimate reach the target only after
            // it (the energy it lacks against the nominal's, gained at the
            // nominal's final rate)?
            CutoffState::Burning if in_window => {
                let late_s = c.predicted_delay_s(nominal, t, &e).unwrap_or(0.0);
                if late_s - LATE_MARGIN_SIGMA * e.sigma_m / c.rate_mps > w {
                    c.state = CutoffState::LatePending;
                }
            }
            // Reached before the window, or after the nominal's cutoff by an
            // engine that burned on: the real engine is off.
            CutoffState::Burning | CutoffState::BurningLate if e.a_m >= c.target_a_m => {
                let ago_s = time_since_crossing_s(c.last_look, t, e.a_m, c.target_a_m);
                self.real_cutoff(filter, nominal, t, &e, ago_s);
                c.state = match c.state {
                    CutoffState::Burning => CutoffState::CutEarly,
                    _ => CutoffState::Done,
                };
            }
            _ => {}
        }
        c.last_look = Some((t, e.a_m));
        self.cutoff = Some(c);
    }

    /// The real engine stopped `ago_s` before `t_s` (where the estimate
    /// crossed the target): the deviation acceleration becomes −f_nom(t)
    /// (what the nominal still has); the thrust the model kept on since is
    /// taken back from velocity and position, and the detection's timing
    /// σ is a velocity kick along the real thrust.
    fn real_cutoff<const N: usize>(
        &mut self,
        filter: &mut Filter<N>,
        nominal: &Nominal,
        t_s: f64,
        e: &EnergyEstimate,
        ago_s: f64,
    ) {
        let Some(acc) = filter.layout().acc() else {
            return;
        };
        let f_real = nominal.ssk().vector_from_ecef(&e.f_real_ecef_mps2);
        let kick = f_real * f_real.transpose() * detection_sigma_s(e).powi(2);
        let floor = self.config.acceleration_sigma_mps2.powi(2);
        let mut phi = SMatrix::<f64, N, N>::identity();
        let mut q = SMatrix::<f64, N, N>::zeros();
        for i in 0..3 {
            phi[(acc + i, acc + i)] = 0.0;
            q[(acc + i, acc + i)] = floor;
            for j in 0..3 {
                q[(3 + i, 3 + j)] = kick[(i, j)];
            }
        }
        if filter.apply_step(&phi, &q).is_ok() {
            let f_nom = self.nominal_force(nominal, t_s);
            let mut dx = block(-f_nom, acc);
            for i in 0..3 {
                dx[i] -= 0.5 * f_real[i] * ago_s * ago_s;
                dx[3 + i] -= f_real[i] * ago_s;
            }
            filter.shift_state(&dx);
        }
        self.current = None;
    }

    /// The nominal's own cutoff, at its exact time: it loses f_before.
    pub(super) fn nominal_cutoff<const N: usize>(&mut self, filter: &mut Filter<N>) {
        let (Some(c), Some(acc)) = (self.cutoff.as_mut(), filter.layout().acc()) else {
            return;
        };
        filter.shift_state(&block(c.f_before_ssk, acc));
        c.state = match c.state {
            CutoffState::LatePending => {
                c.f_burning_ssk = acceleration(filter.state(), acc);
                CutoffState::BurningLate
            }
            _ => CutoffState::Done,
        };
        self.current = None;
    }

    /// The nominal's own specific force at `t_s` (none after its cutoff).
    fn nominal_force(&self, nominal: &Nominal, t_s: f64) -> Vector3<f64> {
        match self.cutoff {
            Some(c) if t_s >= c.t_s => Vector3::zeros(),
            _ => crate::forces::specific_force_ssk(nominal, t_s).unwrap_or_else(Vector3::zeros),
        }
    }

    /// Whether the deviation acceleration is, in the main, a whole specific
    /// force (minus the nominal's while the real engine is off before it,
    /// the real one while it burns on after it): it then scales with |f|
    /// itself, not as a thrust error does.
    pub(super) fn follows_force_itself(&self) -> bool {
        self.cutoff
            .is_some_and(|c| matches!(c.state, CutoffState::CutEarly | CutoffState::BurningLate))
    }
}

fn acceleration<const N: usize>(x: &SVector<f64, N>, at: usize) -> Vector3<f64> {
    Vector3::from_fn(|i, _| x.get(at + i).copied().unwrap_or(0.0))
}

fn block<const N: usize>(v: Vector3<f64>, at: usize) -> SVector<f64, N> {
    let mut dx = SVector::<f64, N>::zeros();
    for (i, value) in v.iter().enumerate() {
        if let Some(e) = dx.get_mut(at + i) {
            *e = *value;
        }
    }
    dx
}
