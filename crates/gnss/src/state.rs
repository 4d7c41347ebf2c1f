//! The state of a satellite at an instant, whatever computed it.

use nalgebra::Vector3;

/// Satellite position, velocity and clock at one instant, Earth-fixed in
/// the broadcast's own frame (WGS-84 for GPS, PZ-90.11 for GLONASS; Ascent
/// applies no shift between them, see `docs/gnss.md`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SatState {
    /// ECEF position, m.
    pub pos_m: Vector3<f64>,
    /// ECEF velocity (rate of the ECEF coordinates), m/s.
    pub vel_mps: Vector3<f64>,
    /// Satellite clock offset from system time, s (GPS: with the
    /// relativistic term, without TGD).
    pub clock_s: f64,
    /// Rate of the clock offset, s/s.
    pub clock_rate: f64,
    /// Group delay a single-frequency L1 user subtracts from the clock, s
    /// (GPS TGD; 0 for GLONASS).
    pub group_delay_s: f64,
}
