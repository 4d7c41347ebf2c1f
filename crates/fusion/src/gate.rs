//! Rejection of bad measurements during estimation (paper section 6), per
//! channel, and the disposition every measurement ends with.
//!
//! The innovation ν = z − h(x̂⁻) has covariance V = H P⁻ Hᵀ + R (paper
//! eq. 10–11). The paper's rule accepts the vector only if every component
//! satisfies |ν_q| < k √V_qq (k = 3); the alternative χ² rule accepts it if
//! the normalized innovation squared νᵀ V⁻¹ ν is below the χ²(dim) quantile
//! at the chosen false-alarm rate.

use crate::channel::{ChannelError, MAX_OBS_DIM};
use crate::chi2::{chi2_cdf, chi2_quantile};
use crate::error::FusionError;
use hifitime::Epoch;
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// The gate a channel's innovations must pass.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Gate {
    /// The paper's rule: every component within `k` σ of its prediction.
    Component {
        /// Gate width in σ (the paper uses 3).
        k: f64,
    },
    /// The whole vector's NIS below the χ²(dim) quantile at `1 − false_alarm`.
    ChiSquare {
        /// Probability of rejecting a good measurement, e.g. 0.0027.
        false_alarm: f64,
    },
    /// Accept everything (for studies; not for flight).
    Open,
}

impl Default for Gate {
    fn default() -> Self {
        Self::Component { k: 3.0 }
    }
}

impl Gate {
    /// The probability that this gate rejects a good measurement of `dim`
    /// components (for the component rule: if V is diagonal, i.e. the
    /// components are independent).
    pub fn false_alarm_rate(&self, dim: usize) -> f64 {
        match *self {
            Self::Component { k } => {
                let inside = chi2_cdf(k * k, 1.0).0; // P(|N(0,1)| < k)
                1.0 - inside.powi(dim as i32)
            }
            Self::ChiSquare { false_alarm } => false_alarm,
            Self::Open => 0.0,
        }
    }
}

/// Per-channel configuration given to `Filter::add_channel`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct GateConfig {
    /// The gate applied to this channel's innovations.
    pub gate: Gate,
}

impl GateConfig {
    /// The paper's rule with width `k` σ.
    pub fn component(k: f64) -> Self {
        Self {
            gate: Gate::Component { k },
        }
    }

    /// The χ² rule at false-alarm rate `false_alarm`.
    pub fn chi_square(false_alarm: f64) -> Self {
        Self {
            gate: Gate::ChiSquare { false_alarm },
        }
    }
}

/// A gate with its χ² thresholds computed once, at `add_channel`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CompiledGate {
    pub(crate) gate: Gate,
    /// χ² threshold per dimension 1..=6 (index 0 unused).
    thresholds: [f64; MAX_OBS_DIM + 1],
}

impl CompiledGate {
    pub(crate) fn new(config: &GateConfig) -> Result<Self, FusionError> {
        let mut thresholds = [f64::INFINITY; MAX_OBS_DIM + 1];
        match config.gate {
            Gate::Component { k } if !(k.is_finite() && k > 0.0) => {
                return Err(FusionError::Config {
                    what: "gate width k",
                    value: k,
                })
            }
            Gate::ChiSquare { false_alarm } => {
                if !(false_alarm > 0.0 && false_alarm < 1.0) {
                    return Err(FusionError::Config {
                        what: "gate false-alarm rate",
                        value: false_alarm,
                    });
                }
                for (dim, t) in thresholds.iter_mut().enumerate().skip(1) {
                    *t = chi2_quantile(1.0 - false_alarm, dim as f64);
                }
            }
            _ => {}
        }
        Ok(Self {
            gate: config.gate,
            thresholds,
        })
    }

    /// Tests one innovation: `normalized[q] = ν_q / √V_qq`, `nis = νᵀV⁻¹ν`.
    pub(crate) fn test(
        &self,
        dim: usize,
        normalized: &SVector<f64, MAX_OBS_DIM>,
        nis: f64,
    ) -> Result<(), RejectReason> {
        match self.gate {
            Gate::Component { k } => {
                let (row, ratio) = (0..dim)
                    .map(|q| (q, normalized[q].abs()))
                    .fold((0, 0.0), |best, c| if c.1 > best.1 { c } else { best });
                if ratio >= k {
                    return Err(RejectReason::ComponentGate { row, ratio, k });
                }
            }
            Gate::ChiSquare { .. } => {
                let threshold = self.thresholds[dim.min(MAX_OBS_DIM)];
                if nis >= threshold {
                    return Err(RejectReason::ChiSquare { nis, threshold });
                }
            }
            Gate::Open => {}
        }
        Ok(())
    }
}

/// Why a measurement was not used (serde: serialized only, externally
/// tagged by the variant in snake case, e.g. `{"component_gate": {"row":
/// 0, "ratio": 4.2, "k": 3.0}}`, `"covariance_not_spd"`; [`Self::code`]
/// is the records' stable code).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RejectReason {
    /// Row `row` of the innovation exceeded the paper's gate: |ν|/σ = `ratio` ≥ `k`.
    ComponentGate {
        /// Row of the linearization (see `Disposition::component` for the
        /// observation component).
        row: usize,
        /// |ν_q| / √V_qq of the worst row.
        ratio: f64,
        /// Gate width.
        k: f64,
    },
    /// The NIS exceeded the χ² threshold.
    ChiSquare {
        /// νᵀ V⁻¹ ν.
        nis: f64,
        /// χ²(dim) quantile at 1 − false-alarm rate.
        threshold: f64,
    },
    /// The channel could not form its prediction.
    Channel(ChannelError),
    /// The observation is earlier than the filter's epoch.
    TimeReversed {
        /// The filter's epoch when the observation arrived.
        filter_epoch: Epoch,
    },
    /// The channel returned a linearization with dim outside 1..=6.
    BadDimension(usize),
    /// The linearization holds a NaN or infinity.
    NotFinite,
    /// V = H P Hᵀ + R is not positive definite (e.g. R = 0 on an exactly
    /// known direction).
    InnovationNotSpd,
    /// The updated covariance would not be positive definite; the update was
    /// discarded and the filter left as it was.
    CovarianceNotSpd,
    /// The channel id is not registered with this filter.
    UnknownChannel,
    /// The joint test of the measurement's epoch excluded it
    /// ([`crate::epoch_test`]): its share of the epoch's χ² exceeded
    /// `threshold`.
    EpochTest {
        /// Its share T_k of the epoch's statistic.
        statistic: f64,
        /// χ²_dim at 1 − [`crate::epoch_test::EPOCH_TEST_FALSE_ALARM`].
        threshold: f64,
    },
}

impl RejectReason {
    /// The stable code of the reason, as records and files write it; the
    /// values concerned are in its [`Display`](std::fmt::Display) text.
    pub fn code(&self) -> &'static str {
        match self {
            Self::ComponentGate { .. } => "innovation_gate",
            Self::ChiSquare { .. } => "chi_square_gate",
            Self::Channel(_) => "channel_error",
            Self::TimeReversed { .. } => "time_reversed",
            Self::BadDimension(_) => "bad_dimension",
            Self::NotFinite => "not_finite",
            Self::InnovationNotSpd => "innovation_not_spd",
            Self::CovarianceNotSpd => "covariance_not_spd",
            Self::UnknownChannel => "unknown_channel",
            Self::EpochTest { .. } => "epoch_test",
        }
    }

    /// Whether this is a verdict of the gate (the innovation was too large),
    /// as opposed to a failure to process the measurement at all.
    pub fn is_gate(&self) -> bool {
        matches!(self, Self::ComponentGate { .. } | Self::ChiSquare { .. })
    }
}

impl std::fmt::Display for RejectReason {
    /// The reason in words, with the values concerned.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::ComponentGate { row, ratio, k } => {
                write!(f, "row {row}: |ν|/σ = {ratio:.2} beyond the gate's {k}")
            }
            Self::ChiSquare { nis, threshold } => {
                write!(f, "NIS {nis:.2} beyond the χ² threshold {threshold:.2}")
            }
            Self::Channel(e) => write!(f, "{e}"),
            Self::TimeReversed { filter_epoch } => {
                write!(f, "earlier than the filter's epoch {filter_epoch}")
            }
            Self::BadDimension(n) => write!(f, "the channel gave {n} rows (1 to 6)"),
            Self::NotFinite => write!(f, "the linearization holds a NaN or infinity"),
            Self::InnovationNotSpd => write!(f, "HPHᵀ + R is not positive definite"),
            Self::CovarianceNotSpd => {
                write!(f, "the update would leave P not positive definite")
            }
            Self::UnknownChannel => write!(f, "no such channel in this filter"),
            Self::EpochTest {
                statistic,
                threshold,
            } => write!(
                f,
                "excluded by its epoch's joint test: its share of the epoch's χ², \
                 {statistic:.1}, beyond {threshold:.1}"
            ),
        }
    }
}

/// Handle of a channel registered with a filter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct ChannelId(pub usize);

/// What became of one measurement: used, or rejected and why, with the
/// innovation and its σ so the caller can show and log it.
///
/// serde (serialized only, for logs): `outcome` as `{"Ok": null}` or
/// `{"Err": reason}`, vectors as arrays of all [`MAX_OBS_DIM`] rows (the
/// first `dim` meaningful), a NaN as `null`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Disposition {
    /// The channel it came through.
    pub channel: ChannelId,
    /// The observation's epoch.
    pub epoch: Epoch,
    /// `Ok(())` when used, otherwise the reason it was rejected.
    pub outcome: Result<(), RejectReason>,
    /// Number of rows in `component`, `innovation`, `sigma` (0 if the
    /// channel failed before linearizing).
    pub dim: usize,
    /// Observation component of each row.
    pub component: [u8; MAX_OBS_DIM],
    /// Innovation ν = z − h(x̂⁻) per row.
    #[serde(serialize_with = "crate::serde_form::vector::serialize")]
    pub innovation: SVector<f64, MAX_OBS_DIM>,
    /// √V_qq per row, V = H P⁻ Hᵀ + R.
    #[serde(serialize_with = "crate::serde_form::vector::serialize")]
    pub sigma: SVector<f64, MAX_OBS_DIM>,
    /// Normalized innovation squared νᵀ V⁻¹ ν (NaN if not computed).
    pub nis: f64,
    /// ln p(z | the data before it) under the filter's model, up to the
    /// −(dim/2)·ln 2π every model shares (NaN if not computed): for a bank
    /// of models ln Σⱼ μⱼ Lⱼ over its members' ε-contaminated likelihoods,
    /// else −(νᵀV⁻¹ν + ln det V)/2. Rejected measurements have one too:
    /// it is how a bank of trackers on different tables compares them.
    pub log_likelihood: f64,
    /// Whether the lock-out guard inflated the covariance on this measurement.
    pub recovered: bool,
}

impl Disposition {
    /// Whether the measurement was used.
    pub fn is_used(&self) -> bool {
        self.outcome.is_ok()
    }

    /// A disposition for a measurement rejected before any innovation.
    pub(crate) fn failed(channel: ChannelId, epoch: Epoch, reason: RejectReason) -> Self {
        Self {
            channel,
            epoch,
            outcome: Err(reason),
            dim: 0,
            component: [0; MAX_OBS_DIM],
            innovation: SVector::zeros(),
            sigma: SVector::zeros(),
            nis: f64::NAN,
            log_likelihood: f64::NAN,
            recovered: false,
        }
    }
}
