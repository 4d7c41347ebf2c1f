//! The one interface through which every sensor plugs into the filter.
//!
//! A [`Channel`] is a measurement model: one radar station, one GNSS
//! satellite's pseudorange or pseudorange-rate, the receiver's own solution.
//! For an [`Observation`] and the a-priori deviation state it writes a
//! [`Linearization`]: the innovation ν = z ⊖ h(x̂⁻) (the channel wraps angles),
//! the rows of H = ∂h/∂x, and R. The filter gates, updates and keeps the
//! per-channel statistics; it never knows what the numbers mean.

use crate::state::StateLayout;
use ascent_core::nominal::Nominal;
use hifitime::Epoch;
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Largest measurement vector a channel may deliver (the receiver's
/// position-velocity solution).
pub const MAX_OBS_DIM: usize = 6;

/// A measurement vector as received: up to [`MAX_OBS_DIM`] components, each
/// present or not (a radar that measured range but not angles).
///
/// serde: the epoch as hifitime writes it, vectors as arrays, the
/// covariance as its rows, a NaN as `null` (read back as NaN).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Observation {
    /// Time tag (for radar: reception), in any scale; the filter uses GPST.
    pub epoch: Epoch,
    /// Component values, in the channel's own order and units.
    #[serde(with = "crate::serde_form::vector")]
    pub value: SVector<f64, MAX_OBS_DIM>,
    /// Bit k set when component k is present.
    pub present: u8,
    /// Per-component 1σ given with the measurement (e.g. a receiver
    /// solution's own accuracy), overriding the channel's configured σ.
    #[serde(with = "crate::serde_form::option_vector", default)]
    pub sigma: Option<SVector<f64, MAX_OBS_DIM>>,
    /// Full covariance given with the measurement, in the components'
    /// order (e.g. a receiver fix's own least-squares covariance, whose
    /// axes are correlated); takes precedence over `sigma` for channels
    /// that use it.
    #[serde(with = "crate::serde_form::option_matrix", default)]
    pub covariance: Option<SMatrix<f64, MAX_OBS_DIM, MAX_OBS_DIM>>,
}

impl Observation {
    /// An observation with every one of the first `dim` components present.
    pub fn full(epoch: Epoch, values: &[f64]) -> Self {
        let mut value = SVector::<f64, MAX_OBS_DIM>::zeros();
        let n = values.len().min(MAX_OBS_DIM);
        value.as_mut_slice()[..n].copy_from_slice(&values[..n]);
        Self {
            epoch,
            value,
            present: ((1u16 << n) - 1) as u8,
            sigma: None,
            covariance: None,
        }
    }

    /// Whether component `k` is present.
    pub fn has(&self, k: usize) -> bool {
        k < MAX_OBS_DIM && self.present & (1 << k) != 0
    }
}

/// What a channel gives the filter for one observation. Rows `0..dim` are
/// used; row i is the observation's component `component[i]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linearization<const N: usize> {
    /// Number of rows in use.
    pub dim: usize,
    /// Which observation component each row is.
    pub component: [u8; MAX_OBS_DIM],
    /// Innovation ν = z ⊖ h(x̂⁻), angles wrapped to (−π, π].
    pub innovation: SVector<f64, MAX_OBS_DIM>,
    /// Measurement partials ∂h/∂x with respect to the deviation state.
    pub h: SMatrix<f64, MAX_OBS_DIM, N>,
    /// Measurement noise covariance R.
    pub r: SMatrix<f64, MAX_OBS_DIM, MAX_OBS_DIM>,
}

impl<const N: usize> Default for Linearization<N> {
    fn default() -> Self {
        Self {
            dim: 0,
            component: [0; MAX_OBS_DIM],
            innovation: SVector::zeros(),
            h: SMatrix::zeros(),
            r: SMatrix::zeros(),
        }
    }
}

/// What a channel may consult besides the state: where each block sits in
/// the state vector and, for a state that is a deviation from a nominal
/// trajectory, that nominal.
#[derive(Debug, Clone, Copy)]
pub struct Context<'a> {
    /// The nominal trajectory in force (it may be swapped in flight);
    /// `None` when the state is absolute (a tracker of anything that flies
    /// no nominal: then position and velocity are in whatever frame the
    /// channels use).
    pub nominal: Option<&'a Nominal>,
    /// The state layout of the filter.
    pub layout: &'a StateLayout,
}

impl<'a> Context<'a> {
    /// A context for an absolute state: no nominal.
    pub fn new(layout: &'a StateLayout) -> Self {
        Self {
            nominal: None,
            layout,
        }
    }

    /// A context for a deviation from `nominal`.
    pub fn with_nominal(nominal: &'a Nominal, layout: &'a StateLayout) -> Self {
        Self {
            nominal: Some(nominal),
            layout,
        }
    }

    /// The nominal, for a channel whose model needs one.
    pub fn nominal(&self) -> Result<&'a Nominal, ChannelError> {
        self.nominal.ok_or(ChannelError::NoNominal)
    }
}

/// Why a channel could not form its prediction (serde: serialized only,
/// as `{"degenerate": "…"}`; its static details cannot be read back).
#[derive(Debug, Error, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ChannelError {
    /// The epoch (or the light-time-corrected epoch) is outside the nominal.
    #[error("outside the nominal trajectory: {0}")]
    OutsideNominal(String),
    /// The observation has no component this channel can use.
    #[error("observation has no usable component")]
    Empty,
    /// The channel models a deviation from a nominal and the context has none.
    #[error("this channel needs a nominal trajectory and the context has none")]
    NoNominal,
    /// The state lacks a block this channel needs (e.g. a clock for pseudoranges).
    #[error("the state layout has no {0} state this channel needs")]
    MissingState(&'static str),
    /// The geometry makes the model singular (e.g. zero range).
    #[error("degenerate geometry: {0}")]
    Degenerate(&'static str),
}

/// A measurement model the filter can use. Implementations must not
/// allocate: the filter calls this once per measurement on the hot path.
pub trait Channel<const N: usize>: Send + Sync {
    /// A stable name for reports, e.g. `radar:Baikonur` or `pr:G05`.
    fn name(&self) -> &str;

    /// Writes the innovation, H and R for `obs` at the a-priori state `x`.
    fn linearize(
        &self,
        obs: &Observation,
        ctx: &Context<'_>,
        x: &SVector<f64, N>,
        out: &mut Linearization<N>,
    ) -> Result<(), ChannelError>;
}
