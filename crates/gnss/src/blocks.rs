//! The state blocks GNSS adds to the filter's state, and the names its
//! channels find them by. The filter knows them only as data
//! ([`ascent_fusion::state::Block`]); this module is their one definition.

use crate::sat::System;
use ascent_fusion::state::{Block, BlockModel, StateLayout};
use ascent_fusion::{ClockModel, GaussMarkov};

/// The receiver clock: bias (m, c·Δt) and drift (m/s).
pub const CLOCK: &str = "clock";
/// The position bias of everything GNSS-derived (SSK x, y, z; m): the
/// broadcast orbit and clock errors, nearly constant over a launch.
pub const POSITION_BIAS: &str = "gnss_bias";
/// Random-walk density of an inter-system time offset, m²/s: a receiver's
/// inter-system bias is hardware delay, constant to centimetres over an
/// hour (1e-4 m²/s lets it move 0.6 m in an hour).
pub const OFFSET_Q_M2PS: f64 = 1e-4;

/// The name of `system`'s receiver time offset against GPS time, `None`
/// for GPS (the clock's reference) and for systems Ascent does not track.
pub const fn offset_name(system: System) -> Option<&'static str> {
    match system {
        System::Glonass => Some("offset:R"),
        System::Galileo => Some("offset:E"),
        _ => None,
    }
}

/// The clock block.
pub const fn clock(model: ClockModel) -> Block {
    Block {
        name: CLOCK,
        model: BlockModel::Clock(model),
    }
}

/// `system`'s time offset against GPS, a random walk of `q_m2ps`.
pub const fn offset(system: System, q_m2ps: f64) -> Option<Block> {
    match offset_name(system) {
        Some(name) => Some(Block {
            name,
            model: BlockModel::RandomWalk { q_per_s: q_m2ps },
        }),
        None => None,
    }
}

/// The GNSS position bias, one Gauss–Markov process per SSK axis.
pub const fn position_bias(axes: [GaussMarkov; 3]) -> Block {
    Block {
        name: POSITION_BIAS,
        model: BlockModel::GaussMarkov3 { axes },
    }
}

/// Loose coupling: the kinematic states and the position bias.
pub fn loose(kinematic: StateLayout, bias: Block) -> StateLayout {
    kinematic.with(bias)
}

/// Tight coupling: the kinematic states, the clock, one time offset per
/// system of `systems` other than GPS, and the position bias, in that
/// order.
pub fn tight(
    kinematic: StateLayout,
    clock_model: ClockModel,
    systems: &[System],
    offset_q_m2ps: f64,
    bias: Block,
) -> StateLayout {
    let with_offsets = (systems.iter())
        .filter_map(|&s| offset(s, offset_q_m2ps))
        .fold(kinematic.with(clock(clock_model)), StateLayout::with);
    with_offsets.with(bias)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tight_puts_the_clock_then_the_offsets_then_the_bias() {
        let bias = position_bias(GaussMarkov::axes(1.0, [1.0; 3], [3600.0; 3]));
        let systems = [System::Gps, System::Glonass, System::Galileo];
        let l = tight(StateLayout::PVA, ClockModel::tcxo(), &systems, 1e-4, bias);
        assert_eq!(l.dim(), 16);
        assert_eq!(l.block(CLOCK), Some(9));
        assert_eq!(l.block("offset:R"), Some(11));
        assert_eq!(l.block("offset:E"), Some(12));
        assert_eq!(l.block(POSITION_BIAS), Some(13));
        assert!(l.check().is_ok());
        assert_eq!(loose(StateLayout::PVA, bias).block(POSITION_BIAS), Some(9));
    }
}
