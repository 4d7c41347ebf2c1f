//! Reference frames of the launch problem (BRIEF, "Frames"; paper section 3).
//!
//! - ECEF: Earth-centred, Earth-fixed (WGS-84 axes).
//! - SKIP (station frame): origin at an antenna; X north, Y up along the
//!   ellipsoid normal, Z east. Built with [`LocalFrame::station`].
//! - SSK (launch frame): Earth-fixed, origin at the launch point; Y up along
//!   the ellipsoid normal, X horizontal along the aiming azimuth, Z = X × Y.
//!   Built with [`LocalFrame::launch`]. The filter's deviation state lives here.
//! - NSSK (inertial launch frame): origin at the launch point at every
//!   instant, axes frozen as SSK's were at lift-off. Deviations are reported
//!   here. See [`Nssk`].
//! - Lift-off inertial: ECEF's axes frozen at lift-off, origin at the Earth's
//!   centre; for orbit work. See [`LiftoffInertial`].
//!
//! "Up" is the ellipsoid normal: the paper's plumb line less the deflection
//! of the vertical (a few arc-seconds), which Ascent neglects.

use crate::earth::Ellipsoid;
use crate::geodetic::Geodetic;
use hifitime::Epoch;
use nalgebra::{Matrix3, Matrix6, Vector3};
use serde::{Deserialize, Serialize};

/// An Earth-fixed Cartesian frame: an origin and three axes, both in ECEF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalFrame {
    origin_ecef_m: Vector3<f64>,
    /// Rows are the frame's unit axes expressed in ECEF.
    local_from_ecef: Matrix3<f64>,
}

/// Unit vectors north, up and east at a geodetic point, in ECEF.
fn north_up_east(site: &Geodetic) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let (sl, cl) = site.lat_rad.sin_cos();
    let (so, co) = site.lon_rad.sin_cos();
    let north = Vector3::new(-sl * co, -sl * so, cl);
    let up = Vector3::new(cl * co, cl * so, sl);
    let east = Vector3::new(-so, co, 0.0);
    (north, up, east)
}

impl LocalFrame {
    /// The station frame SKIP at a site: X north, Y up, Z east.
    pub fn station(site: &Geodetic, ell: &Ellipsoid) -> Self {
        Self::launch(site, 0.0, ell)
    }

    /// The launch frame SSK at a site for an aiming azimuth (rad, from north
    /// towards east): X along the azimuth, Y up, Z = X × Y.
    pub fn launch(site: &Geodetic, azimuth_rad: f64, ell: &Ellipsoid) -> Self {
        let (north, up, east) = north_up_east(site);
        let (sa, ca) = azimuth_rad.sin_cos();
        let x = north * ca + east * sa;
        let z = x.cross(&up);
        Self {
            origin_ecef_m: site.to_ecef(ell),
            local_from_ecef: Matrix3::from_rows(&[x.transpose(), up.transpose(), z.transpose()]),
        }
    }

    /// The frame's origin in ECEF, m.
    pub fn origin_ecef_m(&self) -> Vector3<f64> {
        self.origin_ecef_m
    }

    /// The rotation taking ECEF components to this frame's components.
    pub fn local_from_ecef(&self) -> Matrix3<f64> {
        self.local_from_ecef
    }

    /// The rotation taking this frame's components to ECEF components; it is
    /// also ∂r_ecef/∂r_local, the Jacobian the measurement models need.
    pub fn ecef_from_local(&self) -> Matrix3<f64> {
        self.local_from_ecef.transpose()
    }

    /// A position given in ECEF, expressed in this frame, m.
    pub fn position_from_ecef(&self, r_ecef_m: &Vector3<f64>) -> Vector3<f64> {
        self.local_from_ecef * (r_ecef_m - self.origin_ecef_m)
    }

    /// A position given in this frame, expressed in ECEF, m.
    pub fn position_to_ecef(&self, r_local_m: &Vector3<f64>) -> Vector3<f64> {
        self.origin_ecef_m + self.local_from_ecef.tr_mul(r_local_m)
    }

    /// A free vector (velocity, acceleration, displacement) from ECEF to this
    /// frame. Both frames are Earth-fixed, so velocities need no extra term.
    pub fn vector_from_ecef(&self, v_ecef: &Vector3<f64>) -> Vector3<f64> {
        self.local_from_ecef * v_ecef
    }

    /// A free vector from this frame to ECEF.
    pub fn vector_to_ecef(&self, v_local: &Vector3<f64>) -> Vector3<f64> {
        self.local_from_ecef.tr_mul(v_local)
    }
}

/// Where and when a flight starts: the data that fix SSK, NSSK and the
/// lift-off inertial frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LaunchSite {
    /// Launch point, geodetic.
    pub geodetic: Geodetic,
    /// Aiming azimuth of SSK's X axis, rad from north towards east.
    pub azimuth_rad: f64,
    /// Lift-off epoch (t = 0 of the nominal table).
    pub liftoff: Epoch,
}

impl LaunchSite {
    /// The launch frame SSK.
    pub fn ssk(&self, ell: &Ellipsoid) -> LocalFrame {
        LocalFrame::launch(&self.geodetic, self.azimuth_rad, ell)
    }

    /// The inertial launch frame NSSK.
    pub fn nssk(&self, ell: &Ellipsoid) -> Nssk {
        Nssk {
            ssk: self.ssk(ell),
            inertial: LiftoffInertial::new(self.liftoff, ell),
        }
    }
}

/// Active rotation about Z by `angle_rad`.
fn rot_z(angle_rad: f64) -> Matrix3<f64> {
    let (s, c) = angle_rad.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// The inertial frame whose axes are ECEF's at lift-off, origin at the
/// Earth's centre. Over a launch (minutes) precession, nutation and polar
/// motion are below 1e-7 rad and neglected, so Z is the rotation axis and
/// inclinations computed here are relative to the true equator of date.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiftoffInertial {
    liftoff: Epoch,
    omega_radps: f64,
}

impl LiftoffInertial {
    /// The frame for a lift-off epoch and an Earth model's rotation rate.
    pub fn new(liftoff: Epoch, ell: &Ellipsoid) -> Self {
        Self {
            liftoff,
            omega_radps: ell.omega_radps,
        }
    }

    /// Angle the Earth has turned since lift-off, rad.
    pub fn earth_angle_rad(&self, epoch: Epoch) -> f64 {
        self.omega_radps * (epoch - self.liftoff).to_seconds()
    }

    /// Rotation taking ECEF components at `epoch` to inertial components.
    pub fn inertial_from_ecef(&self, epoch: Epoch) -> Matrix3<f64> {
        rot_z(self.earth_angle_rad(epoch))
    }

    /// Inertial position and velocity of an ECEF state.
    pub fn state_from_ecef(
        &self,
        epoch: Epoch,
        r_ecef_m: &Vector3<f64>,
        v_ecef_mps: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let rot = self.inertial_from_ecef(epoch);
        let omega = Vector3::new(0.0, 0.0, self.omega_radps);
        (rot * r_ecef_m, rot * (v_ecef_mps + omega.cross(r_ecef_m)))
    }

    /// ECEF position and velocity of an inertial state.
    pub fn state_to_ecef(
        &self,
        epoch: Epoch,
        r_inertial_m: &Vector3<f64>,
        v_inertial_mps: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let rot = self.inertial_from_ecef(epoch);
        let r = rot.tr_mul(r_inertial_m);
        let omega = Vector3::new(0.0, 0.0, self.omega_radps);
        (r, rot.tr_mul(v_inertial_mps) - omega.cross(&r))
    }

    /// ∂(r, v)_inertial / ∂(r, v)_ecef at `epoch`.
    pub fn jacobian_from_ecef(&self, epoch: Epoch) -> Matrix6<f64> {
        let rot = self.inertial_from_ecef(epoch);
        let omega = Vector3::new(0.0, 0.0, self.omega_radps);
        let mut j = Matrix6::zeros();
        j.fixed_view_mut::<3, 3>(0, 0).copy_from(&rot);
        j.fixed_view_mut::<3, 3>(3, 3).copy_from(&rot);
        j.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(rot * omega.cross_matrix()));
        j
    }
}

/// The inertial launch frame NSSK: origin at the (rotating) launch point,
/// axes frozen as SSK's were at lift-off.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nssk {
    ssk: LocalFrame,
    inertial: LiftoffInertial,
}

impl Nssk {
    /// Rotation taking SSK components at `epoch` to NSSK components: SSK
    /// has turned with the Earth since lift-off.
    pub fn nssk_from_ssk(&self, epoch: Epoch) -> Matrix3<f64> {
        let c0 = self.ssk.local_from_ecef();
        c0 * self.inertial.inertial_from_ecef(epoch) * c0.transpose()
    }

    /// Position and velocity of an ECEF state in NSSK. The velocity is the
    /// rate of change of the NSSK position (origin moving with the Earth).
    pub fn state_from_ecef(
        &self,
        epoch: Epoch,
        r_ecef_m: &Vector3<f64>,
        v_ecef_mps: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let r_ssk = self.ssk.position_from_ecef(r_ecef_m);
        let v_ssk = self.ssk.vector_from_ecef(v_ecef_mps);
        self.from_ssk(epoch, &r_ssk, &v_ssk)
    }

    /// A deviation (real − nominal at the same instant) given in SSK,
    /// expressed in NSSK. The map is linear, so it serves for positions
    /// relative to the site as well as for deviations.
    pub fn from_ssk(
        &self,
        epoch: Epoch,
        r_ssk_m: &Vector3<f64>,
        v_ssk_mps: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let j = self.jacobian_from_ssk(epoch);
        let x = j * nalgebra::Vector6::new(
            r_ssk_m.x,
            r_ssk_m.y,
            r_ssk_m.z,
            v_ssk_mps.x,
            v_ssk_mps.y,
            v_ssk_mps.z,
        );
        (x.fixed_rows::<3>(0).into(), x.fixed_rows::<3>(3).into())
    }

    /// ∂(r, v)_NSSK / ∂(r, v)_SSK at `epoch`: [[M, 0], [M [ω×], M]] with
    /// M = [`Self::nssk_from_ssk`] and ω the Earth's rotation in SSK.
    pub fn jacobian_from_ssk(&self, epoch: Epoch) -> Matrix6<f64> {
        let m = self.nssk_from_ssk(epoch);
        let omega_ssk =
            self.ssk
                .vector_from_ecef(&Vector3::new(0.0, 0.0, self.inertial.omega_radps));
        let mut j = Matrix6::zeros();
        j.fixed_view_mut::<3, 3>(0, 0).copy_from(&m);
        j.fixed_view_mut::<3, 3>(3, 3).copy_from(&m);
        j.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(m * omega_ssk.cross_matrix()));
        j
    }

    /// The launch frame this NSSK was frozen from.
    pub fn ssk(&self) -> &LocalFrame {
        &self.ssk
    }
}

#[cfg(test)]
#[path = "frames_tests.rs"]
mod tests;
