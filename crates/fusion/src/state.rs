//! The layout of the deviation state vector.
//!
//! The state is the deviation of the real trajectory from the nominal one
//! (paper eq. 5–6): position and velocity in SSK, optionally the deviation
//! acceleration (the paper's "uniformly accelerated" deviation), and for
//! tight GNSS coupling the receiver clock bias, clock drift and the
//! GLONASS−GPS inter-system time offset, all in metres (c·Δt) so that the
//! covariance is well scaled.

use serde::{Deserialize, Serialize};

/// Index of the first position component (SSK x, y, z; m).
pub const POS: usize = 0;
/// Index of the first velocity component (SSK vx, vy, vz; m/s).
pub const VEL: usize = 3;

/// Which optional blocks the state carries and where they sit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct StateLayout {
    /// Deviation acceleration (SSK ax, ay, az; m/s²) as states.
    pub acceleration: bool,
    /// Receiver clock bias (m) and drift (m/s).
    pub clock: bool,
    /// GLONASS − GPS receiver time offset (m); needs `clock`.
    pub glonass_offset: bool,
    /// Position bias of everything GNSS-derived (SSK x, y, z; m): the
    /// broadcast orbit and clock errors, which stay nearly constant over a
    /// launch and so cannot be treated as white noise.
    #[serde(default)]
    pub gnss_bias: bool,
}

impl StateLayout {
    /// Position and velocity only (6 states).
    pub const PV: Self = Self {
        acceleration: false,
        clock: false,
        glonass_offset: false,
        gnss_bias: false,
    };
    /// Position, velocity and acceleration (9 states): radar and loose modes.
    pub const PVA: Self = Self {
        acceleration: true,
        clock: false,
        glonass_offset: false,
        gnss_bias: false,
    };
    /// PVA plus the GNSS position bias (12 states): loose mode.
    pub const PVA_BIAS: Self = Self {
        acceleration: true,
        clock: false,
        glonass_offset: false,
        gnss_bias: true,
    };
    /// PVA plus clock bias, drift and GLONASS offset (12 states): tight mode.
    pub const PVA_CLOCK: Self = Self {
        acceleration: true,
        clock: true,
        glonass_offset: true,
        gnss_bias: false,
    };
    /// PVA_CLOCK plus the GNSS position bias (15 states): tight mode.
    pub const PVA_CLOCK_BIAS: Self = Self {
        acceleration: true,
        clock: true,
        glonass_offset: true,
        gnss_bias: true,
    };

    /// Number of states.
    pub const fn dim(&self) -> usize {
        self.receiver_end() + 3 * self.gnss_bias as usize
    }

    /// One past the last clock / GLONASS-offset state.
    const fn receiver_end(&self) -> usize {
        6 + 3 * self.acceleration as usize
            + 2 * self.clock as usize
            + (self.clock && self.glonass_offset) as usize
    }

    /// Index of the first GNSS position-bias component, if carried.
    pub const fn gnss_bias(&self) -> Option<usize> {
        if self.gnss_bias {
            Some(self.receiver_end())
        } else {
            None
        }
    }

    /// Index of the first acceleration component, if carried.
    pub const fn acc(&self) -> Option<usize> {
        if self.acceleration {
            Some(6)
        } else {
            None
        }
    }

    /// Index of the receiver clock bias (m), if carried; drift follows it.
    pub const fn clock_bias(&self) -> Option<usize> {
        if self.clock {
            Some(6 + 3 * self.acceleration as usize)
        } else {
            None
        }
    }

    /// Index of the receiver clock drift (m/s), if carried.
    pub const fn clock_drift(&self) -> Option<usize> {
        match self.clock_bias() {
            Some(i) => Some(i + 1),
            None => None,
        }
    }

    /// Index of the GLONASS − GPS time offset (m), if carried.
    pub const fn glonass_offset(&self) -> Option<usize> {
        match self.clock_bias() {
            Some(i) if self.glonass_offset => Some(i + 2),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_are_contiguous_and_distinct() {
        let l = StateLayout::PVA_CLOCK;
        assert_eq!(l.dim(), 12);
        assert_eq!(
            (l.acc(), l.clock_bias(), l.clock_drift(), l.glonass_offset()),
            (Some(6), Some(9), Some(10), Some(11))
        );
        let l = StateLayout {
            acceleration: false,
            clock: true,
            glonass_offset: false,
            gnss_bias: false,
        };
        assert_eq!(
            (l.dim(), l.clock_bias(), l.glonass_offset()),
            (8, Some(6), None)
        );
        assert_eq!(StateLayout::PVA.dim(), 9);
        assert_eq!(
            (
                StateLayout::PVA_BIAS.dim(),
                StateLayout::PVA_BIAS.gnss_bias()
            ),
            (12, Some(9))
        );
        let l = StateLayout::PVA_CLOCK_BIAS;
        assert_eq!(
            (l.dim(), l.glonass_offset(), l.gnss_bias()),
            (15, Some(11), Some(12))
        );
    }
}
