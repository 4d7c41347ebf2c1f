//! The layout of the state vector: blocks as data.
//!
//! The state starts with position and velocity (SSK deviations from the
//! nominal, or absolute when there is none; paper eq. 5–6), then
//! optionally the deviation acceleration (the paper's "uniformly
//! accelerated" deviation), then any number of named [`Block`]s, each with
//! its own process model: a receiver clock, an inter-system time offset, a
//! sensor's position bias. The filter knows the blocks only by their
//! models; the sensor that defines a block names it and finds it again by
//! that name ([`StateLayout::block`]).

use crate::error::FusionError;
use crate::process::{ClockModel, GaussMarkov};
use serde::Serialize;

/// Index of the first position component (SSK x, y, z; m).
pub const POS: usize = 0;
/// Index of the first velocity component (SSK vx, vy, vz; m/s).
pub const VEL: usize = 3;
/// Index of the first acceleration component, when the layout has one.
const ACC: usize = 6;
/// Most blocks a layout holds.
pub const MAX_BLOCKS: usize = 8;

/// How a block's states evolve between measurements.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum BlockModel {
    /// Two states, bias b and drift d: ḃ = d + w_b, ḋ = w_d (a clock, in
    /// metres and m/s so that the covariance is well scaled).
    Clock(ClockModel),
    /// One state, a random walk of spectral density `q_per_s` (its unit
    /// squared per second).
    RandomWalk {
        /// Spectral density of the driving noise.
        q_per_s: f64,
    },
    /// Three states, each a first-order Gauss–Markov process with its own
    /// correlation time and steady σ (a bias that stays nearly constant
    /// over a pass and so is not white noise).
    GaussMarkov3 {
        /// The process of each state.
        axes: [GaussMarkov; 3],
    },
}

impl BlockModel {
    /// Number of states of the block.
    pub const fn states(&self) -> usize {
        match self {
            Self::Clock(_) => 2,
            Self::RandomWalk { .. } => 1,
            Self::GaussMarkov3 { .. } => 3,
        }
    }

    /// Whether every parameter is finite and non-negative.
    fn check(&self) -> Result<(), FusionError> {
        let ok = |what: &'static str, value: f64| {
            if value.is_finite() && value >= 0.0 {
                Ok(())
            } else {
                Err(FusionError::Config { what, value })
            }
        };
        match self {
            Self::Clock(c) => {
                ok("clock bias noise density", c.q_bias_m2ps)?;
                ok("clock drift noise density", c.q_drift_m2ps3)
            }
            Self::RandomWalk { q_per_s } => ok("random-walk noise density", *q_per_s),
            Self::GaussMarkov3 { axes } => axes.iter().try_for_each(|process| {
                ok("Gauss–Markov σ", process.sigma)?;
                // τ = ∞ is a random constant (Φ = 1, Q = 0); NaN fails too.
                if process.tau_s > 0.0 {
                    Ok(())
                } else {
                    Err(FusionError::Config {
                        what: "Gauss–Markov τ, s (> 0; inf for a constant)",
                        value: process.tau_s,
                    })
                }
            }),
        }
    }
}

/// A named block of states after the kinematic ones.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Block {
    /// The name its sensor finds it by, e.g. `clock` or `offset:R`.
    pub name: &'static str,
    /// How it evolves.
    pub model: BlockModel,
}

/// Which states the filter carries and where they sit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StateLayout {
    /// Deviation acceleration (SSK ax, ay, az; m/s²) as states.
    pub acceleration: bool,
    blocks: [Option<Block>; MAX_BLOCKS],
    /// A block was offered beyond the last slot ([`Self::check`] refuses).
    overflow: bool,
}

impl StateLayout {
    /// Position and velocity only (6 states).
    pub const PV: Self = Self::kinematic(false);
    /// Position, velocity and acceleration (9 states): radar mode.
    pub const PVA: Self = Self::kinematic(true);

    /// Position, velocity and, if `acceleration`, acceleration; no block.
    pub const fn kinematic(acceleration: bool) -> Self {
        Self {
            acceleration,
            blocks: [None; MAX_BLOCKS],
            overflow: false,
        }
    }

    /// The layout with `block` appended after the existing states. Beyond
    /// [`MAX_BLOCKS`] the block is dropped, and a name used twice is kept;
    /// [`Self::check`] (run by `Filter::new`) refuses both.
    pub const fn with(mut self, block: Block) -> Self {
        let mut k = 0;
        while k < MAX_BLOCKS {
            if self.blocks[k].is_none() {
                self.blocks[k] = Some(block);
                return self;
            }
            k += 1;
        }
        self.overflow = true;
        self
    }

    /// Number of states.
    pub const fn dim(&self) -> usize {
        let mut n = ACC + 3 * self.acceleration as usize;
        let mut k = 0;
        while k < MAX_BLOCKS {
            if let Some(b) = &self.blocks[k] {
                n += b.model.states();
            }
            k += 1;
        }
        n
    }

    /// Index of the first acceleration component, if carried.
    pub const fn acc(&self) -> Option<usize> {
        if self.acceleration {
            Some(ACC)
        } else {
            None
        }
    }

    /// The blocks in state order, each with the index of its first state.
    pub fn blocks(&self) -> impl Iterator<Item = (usize, &Block)> + '_ {
        let mut start = ACC + 3 * self.acceleration as usize;
        self.blocks.iter().flatten().map(move |b| {
            let at = start;
            start += b.model.states();
            (at, b)
        })
    }

    /// Index of the first state of the block named `name`, if carried.
    pub fn block(&self, name: &str) -> Option<usize> {
        self.blocks()
            .find(|(_, b)| b.name == name)
            .map(|(at, _)| at)
    }

    /// The layout with the block `name` driven by `model` instead (same
    /// number of states); `None` if there is no such block or the sizes
    /// differ.
    pub fn with_block_model(mut self, name: &str, model: BlockModel) -> Option<Self> {
        let b = self.blocks.iter_mut().flatten().find(|b| b.name == name)?;
        if b.model.states() != model.states() {
            return None;
        }
        b.model = model;
        Some(self)
    }

    /// The steady variance of every state that is a stationary process
    /// (a Gauss–Markov block's): (index, σ²).
    pub fn steady_variances(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.blocks().flat_map(|(at, b)| {
            let steady = match b.model {
                BlockModel::GaussMarkov3 { axes } => Some(axes.map(|a| a.sigma * a.sigma)),
                _ => None,
            };
            steady
                .into_iter()
                .flat_map(move |v| (0..3).map(move |k| (at + k, v[k])))
        })
    }

    /// Checks the blocks: distinct names, all appended, valid parameters.
    pub fn check(&self) -> Result<(), FusionError> {
        if self.overflow {
            return Err(FusionError::ModelLayout(
                "more state blocks than MAX_BLOCKS",
            ));
        }
        for (k, (_, b)) in self.blocks().enumerate() {
            if self.blocks().skip(k + 1).any(|(_, o)| o.name == b.name) {
                return Err(FusionError::ModelLayout("two state blocks share a name"));
            }
            b.model.check()?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CLOCK: Block = Block {
        name: "clock",
        model: BlockModel::Clock(ClockModel {
            q_bias_m2ps: 1.0,
            q_drift_m2ps3: 1.0,
        }),
    };
    const OFFSET: Block = Block {
        name: "offset",
        model: BlockModel::RandomWalk { q_per_s: 1e-4 },
    };
    const BIAS: Block = Block {
        name: "bias",
        model: BlockModel::GaussMarkov3 {
            axes: [GaussMarkov {
                tau_s: 3600.0,
                sigma: 1.0,
            }; 3],
        },
    };

    #[test]
    fn blocks_follow_the_kinematic_states_in_order() {
        let l = StateLayout::PVA.with(CLOCK).with(OFFSET).with(BIAS);
        assert_eq!(l.dim(), 15);
        assert_eq!(
            (
                l.acc(),
                l.block("clock"),
                l.block("offset"),
                l.block("bias")
            ),
            (Some(6), Some(9), Some(10 + 1), Some(12))
        );
        let l = StateLayout::PV.with(BIAS).with(CLOCK);
        assert_eq!(
            (l.dim(), l.block("bias"), l.block("clock")),
            (11, Some(6), Some(9))
        );
        assert_eq!(l.block("offset"), None);
        assert_eq!(StateLayout::PVA.dim(), 9);
        assert!(l.check().is_ok());
    }

    #[test]
    fn a_repeated_name_or_a_negative_density_is_refused() {
        assert!(StateLayout::PV.with(CLOCK).with(CLOCK).check().is_err());
        let bad = Block {
            name: "offset",
            model: BlockModel::RandomWalk { q_per_s: -1.0 },
        };
        assert!(StateLayout::PV.with(bad).check().is_err());
        let mut full = StateLayout::PV;
        for name in ["a", "b", "c", "d", "e", "f", "g", "h"] {
            full = full.with(Block { name, ..OFFSET });
        }
        assert!(full.check().is_ok());
        assert!(full
            .with(Block {
                name: "i",
                ..OFFSET
            })
            .check()
            .is_err());
    }

    /// Each axis of a bias is checked: τ = 0 or NaN is refused with its
    /// value, τ = ∞ (a random constant) is a valid process.
    #[test]
    fn a_bias_axis_needs_a_positive_correlation_time() {
        let with_tau = |tau_s: f64| {
            let mut axes = [GaussMarkov {
                tau_s: 3600.0,
                sigma: 1.0,
            }; 3];
            axes[1].tau_s = tau_s;
            StateLayout::PV.with(Block {
                name: "bias",
                model: BlockModel::GaussMarkov3 { axes },
            })
        };
        assert!(with_tau(f64::INFINITY).check().is_ok());
        for tau_s in [0.0, -5.0, f64::NAN] {
            let e = with_tau(tau_s).check().unwrap_err().to_string();
            assert!(e.contains("τ"), "{e}");
        }
    }
}
