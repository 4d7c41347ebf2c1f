//! The crate's one error type.

use hifitime::Epoch;
use thiserror::Error;

/// Why a filter operation could not be carried out.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum FusionError {
    /// The const state size `N` differs from the layout's `dim()`.
    #[error("state size mismatch: the filter is built for {const_n} states, the layout has {layout_dim}")]
    StateSize {
        /// The filter's const generic `N`.
        const_n: usize,
        /// `StateLayout::dim()`.
        layout_dim: usize,
    },
    /// The process model does not fit the layout (e.g. an acceleration model
    /// without acceleration states).
    #[error("process model does not fit the state layout: {0}")]
    ModelLayout(&'static str),
    /// A configuration value out of its range.
    #[error("invalid configuration: {what} = {value}")]
    Config {
        /// Which parameter.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// Asked to go back in time.
    #[error("time goes backwards: filter at {filter}, asked for {asked}")]
    TimeReversed {
        /// The filter's current epoch.
        filter: Epoch,
        /// The epoch asked for.
        asked: Epoch,
    },
    /// A covariance lost symmetric positive definiteness, or a value is not finite.
    #[error("covariance is not symmetric positive definite ({0})")]
    NotSpd(&'static str),
    /// The nominal trajectory does not cover the filter epoch.
    #[error("nominal swap at t = {t_s:.3} s: {reason}")]
    Nominal {
        /// Seconds from lift-off.
        t_s: f64,
        /// What went wrong.
        reason: String,
    },
    /// A channel id that this filter did not issue.
    #[error("unknown channel id {0}")]
    UnknownChannel(usize),
    /// The smoother was given no history, or inconsistent history.
    #[error("smoother: {0}")]
    Smoother(&'static str),
}
