//! The filter's process model over the flight: the deviation acceleration
//! is a Gauss–Markov process whose σ is raised near every discontinuity of
//! the nominal (staging, cutoff), where the real vehicle's event comes a
//! little earlier or later than the table's; and the gravity-gradient and
//! Earth-rotation terms of model (c).

use crate::config::TrackConfig;
use crate::TrackError;
use ascent_core::earth::WGS84;
use ascent_core::gravity::gradient_point_mass;
use ascent_core::nominal::Nominal;
use ascent_fusion::{Dynamics, Filter, GaussMarkov, Kinematics, ProcessModel, StateLayout};
use hifitime::Epoch;
use nalgebra::{SMatrix, SVector};

/// The process-model schedule of a run.
#[derive(Debug, Clone)]
pub struct Tuning {
    config: TrackConfig,
    events_s: Vec<f64>,
    in_event: Option<bool>,
}

impl Tuning {
    /// The schedule for a nominal's discontinuities.
    pub fn new(config: &TrackConfig, nominal: &Nominal) -> Self {
        Self {
            config: *config,
            events_s: nominal.discontinuities_s(),
            in_event: None,
        }
    }

    fn model(&self, near_event: bool) -> ProcessModel {
        let sigma = if near_event {
            self.config.event_acceleration_sigma_mps2
        } else {
            self.config.acceleration_sigma_mps2
        };
        let mut model = ProcessModel::new(Kinematics::GaussMarkovAcceleration {
            tau_s: self.config.acceleration_tau_s,
            sigma_mps2: sigma,
        });
        model.gnss_bias = GaussMarkov {
            tau_s: self.config.gnss_bias_tau_s,
            sigma: self.config.gnss_bias_sigma_m,
        };
        model
    }

    fn near_event(&self, t_s: f64) -> bool {
        self.events_s
            .iter()
            .any(|e| (t_s - e).abs() <= self.config.event_window_s)
    }

    /// Sets the model for the step that ends at `t_s`.
    pub fn apply<const N: usize>(&mut self, filter: &mut Filter<N>, t_s: f64) {
        let near = self.near_event(t_s);
        if self.in_event != Some(near) {
            // The model always fits the layout it was built for.
            if filter.set_model(self.model(near)).is_ok() {
                self.in_event = Some(near);
            }
        }
    }

    /// Model (c)'s terms at the nominal position at `t_s`, when enabled.
    pub fn dynamics(&self, nominal: &Nominal, t_s: f64) -> Option<Dynamics> {
        if !self.config.gravity_gradient {
            return None;
        }
        let state = nominal.state_at_s(t_s).ok()?;
        let c = nominal.ssk().local_from_ecef();
        Some(Dynamics {
            gravity_gradient_ssk: c * gradient_point_mass(&state.r_ecef_m, &WGS84) * c.transpose(),
            omega_ssk_radps: nominal.ssk().vector_from_ecef(&WGS84.omega_ecef_radps()),
        })
    }

    /// The filter at lift-off: zero deviation, the configured initial σ.
    pub fn initial_filter<const N: usize>(
        &self,
        layout: StateLayout,
        liftoff: Epoch,
    ) -> Result<Filter<N>, TrackError> {
        let c = &self.config;
        let mut p0 = SMatrix::<f64, N, N>::zeros();
        for k in 0..3 {
            p0[(k, k)] = c.initial_sigma_pos_m.powi(2);
            p0[(k + 3, k + 3)] = c.initial_sigma_vel_mps.powi(2);
            if let Some(a) = layout.acc() {
                p0[(a + k, a + k)] = c.acceleration_sigma_mps2.powi(2);
            }
        }
        let mut set = |index: Option<usize>, sigma: f64| {
            if let Some(i) = index.filter(|&i| i < N) {
                p0[(i, i)] = sigma * sigma;
            }
        };
        set(layout.clock_bias(), c.initial_sigma_clock_bias_m);
        set(layout.clock_drift(), c.initial_sigma_clock_drift_mps);
        set(layout.glonass_offset(), c.initial_sigma_glonass_offset_m);
        for k in 0..3 {
            set(layout.gnss_bias().map(|b| b + k), c.gnss_bias_sigma_m);
        }
        let mut filter = Filter::new(layout, self.model(false), liftoff, SVector::zeros(), p0)?;
        filter.set_guard(Some(ascent_fusion::LockoutGuard::default()));
        Ok(filter)
    }
}
