//! The nominal trajectory: a table of (time, position, velocity[, acceleration])
//! the real flight is measured against (paper section 2).
//!
//! Rows are kept in the launch frame SSK; a table given in ECEF is converted
//! on reading (SSK is Earth-fixed, so the conversion is exact and constant).
//! Between rows the state is Hermite-interpolated (cubic, or quintic when
//! accelerations are given): exact at the nodes, continuous velocity. A time
//! that appears twice marks a discontinuity such as staging; at exactly that
//! time the later segment applies. Outside the table there is no
//! extrapolation: asking is an error.

use crate::earth::{Ellipsoid, WGS84};
use crate::frames::{LaunchSite, LocalFrame, Nssk};
use crate::hermite::{self, Node, PosVelAcc};
use hifitime::Epoch;
use nalgebra::Vector3;
use thiserror::Error;

/// How far beyond either end of the table [`Nominal::state_ssk_extended`]
/// extrapolates, s: light time to a vehicle in low orbit is at most a few
/// tens of milliseconds, so 1 s covers every echo time-tagged inside the
/// table with room to spare, while the end polynomial's error over it
/// stays below the table's own (a third derivative times 1 s³/6).
pub const EDGE_EXTRAPOLATION_S: f64 = 1.0;

pub use crate::nominal_csv::{check_physical, NominalReadError, NominalReadErrorKind};

/// The nominal state at one instant, in ECEF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NominalState {
    /// Seconds from lift-off.
    pub t_s: f64,
    /// Position, ECEF, m.
    pub r_ecef_m: Vector3<f64>,
    /// Velocity, ECEF (Earth-relative), m/s.
    pub v_ecef_mps: Vector3<f64>,
    /// Acceleration, ECEF (Earth-relative), m/s².
    pub a_ecef_mps2: Vector3<f64>,
}

/// A request for the nominal outside its table.
#[derive(Debug, Error, Clone, Copy, PartialEq)]
#[error("t = {t_s:.3} s is outside the nominal table [{start_s:.3}, {end_s:.3}] s")]
pub struct OutsideNominal {
    /// The time asked for, s from lift-off.
    pub t_s: f64,
    /// First time of the table, s.
    pub start_s: f64,
    /// Last time of the table, s.
    pub end_s: f64,
}

/// Why a table cannot make a nominal trajectory.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum NominalBuildError {
    /// Fewer than two rows.
    #[error("a nominal table needs at least 2 rows, got {0}")]
    TooFewRows(usize),
    /// Times not increasing (index of the offending row).
    #[error("row {0}: time does not increase")]
    NotIncreasing(usize),
    /// A time given three or more times (index of the offending row).
    #[error("row {0}: a time may repeat once (a discontinuity), not more")]
    RepeatedTime(usize),
    /// A value that is not finite (index of the offending row).
    #[error("row {0}: value is not finite")]
    NotFinite(usize),
    /// Some rows carry accelerations and others do not.
    #[error("accelerations must be given on every row or on none")]
    MixedAcceleration,
}

/// A nominal trajectory in the launch frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Nominal {
    site: LaunchSite,
    ellipsoid: Ellipsoid,
    ssk: LocalFrame,
    nodes: Vec<Node>,
    source_frame: SourceFrame,
}

/// The frame a nominal table was given in (rows are kept in SSK either way).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SourceFrame {
    /// Given in the launch frame.
    Ssk,
    /// Given in ECEF and converted.
    Ecef,
}

impl std::fmt::Display for SourceFrame {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SourceFrame::Ssk => "SSK",
            SourceFrame::Ecef => "ECEF",
        })
    }
}

impl Nominal {
    /// Builds a nominal from nodes in SSK (times in s from lift-off).
    pub fn from_ssk_nodes(site: LaunchSite, nodes: Vec<Node>) -> Result<Self, NominalBuildError> {
        check_nodes(&nodes)?;
        Ok(Self {
            site,
            ellipsoid: WGS84,
            ssk: site.ssk(&WGS84),
            nodes,
            source_frame: SourceFrame::Ssk,
        })
    }

    /// Builds a nominal from nodes in ECEF, converting them to SSK.
    pub fn from_ecef_nodes(site: LaunchSite, nodes: Vec<Node>) -> Result<Self, NominalBuildError> {
        let ssk = site.ssk(&WGS84);
        let to_ssk = |n: Node| Node {
            t_s: n.t_s,
            r_m: ssk.position_from_ecef(&n.r_m),
            v_mps: ssk.vector_from_ecef(&n.v_mps),
            a_mps2: n.a_mps2.map(|a| ssk.vector_from_ecef(&a)),
        };
        let mut nominal = Self::from_ssk_nodes(site, nodes.into_iter().map(to_ssk).collect())?;
        nominal.source_frame = SourceFrame::Ecef;
        Ok(nominal)
    }

    /// The frame the table was given in.
    pub fn source_frame(&self) -> SourceFrame {
        self.source_frame
    }

    /// Reads the contract's nominal CSV; `source` names the file in errors,
    /// `epoch_override` replaces the file's `# epoch:`.
    pub fn from_csv(
        text: &str,
        source: &str,
        epoch_override: Option<Epoch>,
    ) -> Result<Self, NominalReadError> {
        crate::nominal_csv::read(text, source, epoch_override)
    }

    /// The table as the contract's CSV (SSK, with the site keys).
    pub fn to_csv(&self) -> String {
        crate::nominal_csv::write(self)
    }

    /// The launch site, aiming azimuth and lift-off epoch.
    pub fn site(&self) -> &LaunchSite {
        &self.site
    }

    /// Lift-off epoch (t = 0).
    pub fn liftoff(&self) -> Epoch {
        self.site.liftoff
    }

    /// The launch frame SSK.
    pub fn ssk(&self) -> &LocalFrame {
        &self.ssk
    }

    /// The inertial launch frame NSSK.
    pub fn nssk(&self) -> Nssk {
        self.site.nssk(&self.ellipsoid)
    }

    /// The table's nodes, in SSK.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// First and last time of the table, s from lift-off.
    pub fn span_s(&self) -> (f64, f64) {
        let last = self.nodes.len() - 1;
        (self.nodes[0].t_s, self.nodes[last].t_s)
    }

    /// First and last instant of the table.
    pub fn span_epochs(&self) -> (Epoch, Epoch) {
        let (first_s, last_s) = self.span_s();
        let at = |t_s: f64| self.liftoff() + hifitime::Duration::from_seconds(t_s);
        (at(first_s), at(last_s))
    }

    /// Times that appear twice (discontinuities such as staging), s.
    pub fn discontinuities_s(&self) -> Vec<f64> {
        self.nodes
            .windows(2)
            .filter(|w| w[0].t_s == w[1].t_s)
            .map(|w| w[0].t_s)
            .collect()
    }

    /// Seconds from lift-off of an epoch.
    pub fn t_s(&self, epoch: Epoch) -> f64 {
        (epoch - self.site.liftoff).to_seconds()
    }

    /// Position, velocity and acceleration in SSK at `t_s` from lift-off.
    pub fn state_ssk(&self, t_s: f64) -> Result<PosVelAcc, OutsideNominal> {
        self.state_ssk_within(t_s, 0.0)
    }

    /// As [`Self::state_ssk`], but up to [`EDGE_EXTRAPOLATION_S`] beyond
    /// either end of the table the end interval's polynomial is extrapolated: a
    /// radar echo received at the table's first instant left the vehicle a
    /// few milliseconds before it.
    pub fn state_ssk_extended(&self, t_s: f64) -> Result<PosVelAcc, OutsideNominal> {
        self.state_ssk_within(t_s, EDGE_EXTRAPOLATION_S)
    }

    /// The nominal state in ECEF at `t_s`, extrapolated as
    /// [`Self::state_ssk_extended`] just outside the table.
    pub fn state_at_s_extended(&self, t_s: f64) -> Result<NominalState, OutsideNominal> {
        let (r, v, a) = self.state_ssk_extended(t_s)?;
        Ok(self.to_ecef(t_s, r, v, a))
    }

    fn state_ssk_within(&self, t_s: f64, margin_s: f64) -> Result<PosVelAcc, OutsideNominal> {
        let (start_s, end_s) = self.span_s();
        if !(t_s >= start_s - margin_s && t_s <= end_s + margin_s) {
            return Err(OutsideNominal {
                t_s,
                start_s,
                end_s,
            });
        }
        // The last node with time ≤ t starts the interval, so at a repeated
        // time the later segment applies; at the table's end, the last one.
        let i = self
            .nodes
            .partition_point(|n| n.t_s <= t_s)
            .clamp(1, self.nodes.len() - 1);
        // Never an empty interval: a table cannot end on a repeated time.
        Ok(hermite::interpolate(
            &self.nodes[i - 1],
            &self.nodes[i],
            t_s,
        ))
    }

    /// The nominal state in ECEF at an epoch.
    pub fn state_at(&self, epoch: Epoch) -> Result<NominalState, OutsideNominal> {
        self.state_at_s(self.t_s(epoch))
    }

    /// The nominal state in ECEF at `t_s` from lift-off.
    pub fn state_at_s(&self, t_s: f64) -> Result<NominalState, OutsideNominal> {
        let (r, v, a) = self.state_ssk(t_s)?;
        Ok(self.to_ecef(t_s, r, v, a))
    }

    fn to_ecef(&self, t_s: f64, r: Vector3<f64>, v: Vector3<f64>, a: Vector3<f64>) -> NominalState {
        NominalState {
            t_s,
            r_ecef_m: self.ssk.position_to_ecef(&r),
            v_ecef_mps: self.ssk.vector_to_ecef(&v),
            a_ecef_mps2: self.ssk.vector_to_ecef(&a),
        }
    }
}

fn check_nodes(nodes: &[Node]) -> Result<(), NominalBuildError> {
    if nodes.len() < 2 {
        return Err(NominalBuildError::TooFewRows(nodes.len()));
    }
    let with_acc = nodes[0].a_mps2.is_some();
    for (i, n) in nodes.iter().enumerate() {
        let finite = n.t_s.is_finite()
            && n.r_m.iter().chain(n.v_mps.iter()).all(|x| x.is_finite())
            && n.a_mps2.is_none_or(|a| a.iter().all(|x| x.is_finite()));
        if !finite {
            return Err(NominalBuildError::NotFinite(i));
        }
        if n.a_mps2.is_some() != with_acc {
            return Err(NominalBuildError::MixedAcceleration);
        }
        if i == 0 {
            continue;
        }
        let prev = nodes[i - 1].t_s;
        if n.t_s < prev {
            return Err(NominalBuildError::NotIncreasing(i));
        }
        let repeat_of_repeat = i >= 2 && nodes[i - 2].t_s == prev;
        if n.t_s == prev && (repeat_of_repeat || i == 1 || i == nodes.len() - 1) {
            return Err(NominalBuildError::RepeatedTime(i));
        }
    }
    Ok(())
}

impl std::fmt::Display for Nominal {
    /// A one-paragraph description, as `ascent inspect` prints it.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let g = &self.site.geodetic;
        let (start_s, end_s) = self.span_s();
        writeln!(f, "nominal trajectory, given in {}", self.source_frame)?;
        writeln!(
            f,
            "  site {:.6}° {:.6}° {:.1} m, azimuth {:.4}°",
            g.lat_rad.to_degrees(),
            g.lon_rad.to_degrees(),
            g.alt_m,
            self.site.azimuth_rad.to_degrees()
        )?;
        writeln!(
            f,
            "  lift-off {}",
            crate::time::format_gpst(self.site.liftoff)
        )?;
        writeln!(
            f,
            "  span {start_s} s to {end_s} s, {} rows",
            self.nodes.len()
        )?;
        let with_acc = self.nodes[0].a_mps2.is_some();
        writeln!(
            f,
            "  accelerations given: {}",
            if with_acc {
                "yes (quintic Hermite)"
            } else {
                "no (cubic Hermite)"
            }
        )?;
        write!(f, "  discontinuities at: {:?} s", self.discontinuities_s())
    }
}

#[cfg(test)]
#[path = "nominal_tests.rs"]
mod tests;
