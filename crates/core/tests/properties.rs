//! Properties (issue #10): frame round trips — geodetic ↔ ECEF, ECEF ↔
//! SSK/SKIP, ECEF ↔ lift-off inertial, SSK → NSSK against its inverse
//! written out by hand — and Hermite interpolation of the nominal exact at
//! its nodes, cubic and quintic, across a staging discontinuity too.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_core::earth::WGS84;
use ascent_core::frames::{LaunchSite, LiftoffInertial, LocalFrame};
use ascent_core::geodetic::Geodetic;
use ascent_core::hermite::{interpolate, Node};
use ascent_core::nominal::Nominal;
use hifitime::{Duration, Epoch};
use nalgebra::Vector3;
use proptest::prelude::*;

fn liftoff() -> Epoch {
    Epoch::from_gregorian_utc_at_midnight(2020, 6, 25)
}

fn vec3(scale: f64) -> impl Strategy<Value = Vector3<f64>> {
    prop::array::uniform3(-scale..scale).prop_map(Vector3::from)
}

/// Any place from 1 km below the ellipsoid to beyond GNSS orbits.
fn geodetic() -> impl Strategy<Value = Geodetic> {
    (-90.0..=90.0f64, -180.0..180.0f64, -1000.0..4.0e7f64)
        .prop_map(|(lat, lon, alt)| Geodetic::from_degrees(lat, lon, alt))
}

/// A position anywhere from the ground to 50,000 km out.
fn ecef_position() -> impl Strategy<Value = Vector3<f64>> {
    (geodetic(), vec3(1.0e4)).prop_map(|(g, d)| g.to_ecef(&WGS84) + d)
}

fn close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64) -> bool {
    (a - b).norm() <= tol
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    /// ECEF → geodetic → ECEF within 1 mm (Vermeille's closed form), and
    /// geodetic → ECEF → geodetic back to the same height within 1 mm and
    /// latitude within 1e-10 rad (longitude too, away from the poles).
    #[test]
    fn geodetic_round_trips(g in geodetic()) {
        let r = g.to_ecef(&WGS84);
        let back = Geodetic::from_ecef(&r, &WGS84);
        prop_assert!(close(&back.to_ecef(&WGS84), &r, 1e-3), "{g:?} → {back:?}");
        prop_assert!((back.alt_m - g.alt_m).abs() < 1e-3, "{g:?} → {back:?}");
        prop_assert!((back.lat_rad - g.lat_rad).abs() < 1e-10, "{g:?} → {back:?}");
        if g.lat_rad.abs() < 89.9f64.to_radians() {
            let dlon = (back.lon_rad - g.lon_rad).rem_euclid(std::f64::consts::TAU);
            prop_assert!(dlon.min(std::f64::consts::TAU - dlon) < 1e-10, "{g:?} → {back:?}");
        }
    }

    /// ECEF ↔ local frame (SSK at any azimuth, SKIP) for positions and
    /// vectors within 1e-6 m, and the frame is a proper rotation.
    #[test]
    fn local_frame_round_trips(
        site in geodetic(),
        azimuth in 0.0..std::f64::consts::TAU,
        r in ecef_position(),
        v in vec3(1.0e4),
    ) {
        for frame in [LocalFrame::launch(&site, azimuth, &WGS84), LocalFrame::station(&site, &WGS84)] {
            let local = frame.position_from_ecef(&r);
            prop_assert!(close(&frame.position_to_ecef(&local), &r, 1e-6));
            prop_assert!(close(&frame.vector_to_ecef(&frame.vector_from_ecef(&v)), &v, 1e-9));
            let m = frame.local_from_ecef();
            prop_assert!((m * m.transpose() - nalgebra::Matrix3::identity()).abs().max() < 1e-14);
            prop_assert!((m.determinant() - 1.0).abs() < 1e-14);
        }
    }

    /// ECEF ↔ lift-off inertial, states (r, v) at any time of a flight
    /// (and days after), within 1e-6 m and 1e-9 m/s.
    #[test]
    fn inertial_round_trips(
        t_s in -1.0e3..3.0e5f64,
        r in ecef_position(),
        v in vec3(1.0e4),
    ) {
        let frame = LiftoffInertial::new(liftoff(), &WGS84);
        let epoch = liftoff() + Duration::from_seconds(t_s);
        let (ri, vi) = frame.state_from_ecef(epoch, &r, &v);
        let (rb, vb) = frame.state_to_ecef(epoch, &ri, &vi);
        prop_assert!(close(&rb, &r, 1e-6));
        prop_assert!(close(&vb, &v, 1e-9));
    }

    /// SSK → NSSK, undone by the inverse written out: r_ssk = Mᵀ r_n,
    /// v_ssk = Mᵀ v_n − ω × r_ssk (ω the Earth's rotation in SSK); the
    /// Jacobian has unit determinant; NSSK = SSK at lift-off.
    #[test]
    fn nssk_round_trips(
        site in geodetic(),
        azimuth in 0.0..std::f64::consts::TAU,
        t_s in 0.0..1.0e4f64,
        r in vec3(5.0e6),
        v in vec3(1.0e4),
    ) {
        let launch = LaunchSite { geodetic: site, azimuth_rad: azimuth, liftoff: liftoff() };
        let nssk = launch.nssk(&WGS84);
        let epoch = liftoff() + Duration::from_seconds(t_s);
        let (rn, vn) = nssk.from_ssk(epoch, &r, &v);
        let m = nssk.nssk_from_ssk(epoch);
        let omega = nssk.ssk().vector_from_ecef(&WGS84.omega_ecef_radps());
        let rb = m.transpose() * rn;
        let vb = m.transpose() * vn - omega.cross(&rb);
        prop_assert!(close(&rb, &r, 1e-6), "{rb} vs {r}");
        prop_assert!(close(&vb, &v, 1e-9), "{vb} vs {v}");
        prop_assert!((nssk.jacobian_from_ssk(epoch).determinant() - 1.0).abs() < 1e-12);
        let (r0, v0) = nssk.from_ssk(liftoff(), &r, &v);
        prop_assert!(close(&r0, &r, 1e-6));
        prop_assert!(close(&v0, &(v + omega.cross(&r)), 1e-9));
    }
}

/// A random table: 2–30 nodes, steps of 0.01–50 s, one time repeated
/// (staging) when `stage`, positions up to 10⁷ m, velocities up to 10⁴ m/s,
/// accelerations up to 100 m/s² on every row or none.
fn table() -> impl Strategy<Value = Vec<Node>> {
    (
        prop::collection::vec(
            (0.01..50.0f64, vec3(1.0e7), vec3(1.0e4), vec3(100.0)),
            2..30,
        ),
        any::<bool>(),
        any::<bool>(),
        -100.0..100.0f64,
    )
        .prop_map(|(rows, with_acc, stage, t0)| {
            let mut t = t0;
            let mut nodes: Vec<Node> = rows
                .into_iter()
                .map(|(dt, r, v, a)| {
                    let n = Node {
                        t_s: t,
                        r_m: r,
                        v_mps: v,
                        a_mps2: with_acc.then_some(a),
                    };
                    t += dt;
                    n
                })
                .collect();
            // A staging: an interior node's time repeated with a new state.
            if stage && nodes.len() >= 3 {
                let i = nodes.len() / 2;
                let mut second = nodes[i];
                second.v_mps += Vector3::new(50.0, -20.0, 3.0);
                second.a_mps2 = second.a_mps2.map(|a| a * 0.3);
                nodes.insert(i + 1, second);
                for n in &mut nodes[i + 2..] {
                    n.t_s += 1.0;
                }
            }
            nodes
        })
}

fn ulps_close(a: &Vector3<f64>, b: &Vector3<f64>, rel: f64) -> bool {
    (a - b)
        .iter()
        .zip(b.iter())
        .all(|(d, x)| d.abs() <= rel * x.abs())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    /// At every node the nominal gives the node's position exactly and its
    /// velocity (and acceleration, quintic) to 2–4 ulps (v·h/h rounds);
    /// at a repeated time the later node applies.
    #[test]
    fn nominal_interpolation_is_exact_at_the_nodes(nodes in table(), azimuth in 0.0..std::f64::consts::TAU) {
        let site = LaunchSite {
            geodetic: Geodetic::from_degrees(45.92, 63.34, 90.0),
            azimuth_rad: azimuth,
            liftoff: liftoff(),
        };
        let nominal = Nominal::from_ssk_nodes(site, nodes.clone()).unwrap();
        for (i, n) in nodes.iter().enumerate() {
            let later_twin = nodes.get(i + 1).is_some_and(|m| m.t_s == n.t_s);
            if later_twin {
                continue;
            }
            let (r, v, a) = nominal.state_ssk(n.t_s).unwrap();
            prop_assert_eq!(r, n.r_m, "node {} of {}", i, nodes.len());
            prop_assert!(ulps_close(&v, &n.v_mps, 1e-15), "node {i}: {v} vs {}", n.v_mps);
            if let Some(an) = n.a_mps2 {
                prop_assert!(ulps_close(&a, &an, 2e-15), "node {i}: {a} vs {an}");
            }
        }
    }

    /// The interpolation formula itself at both ends of an interval.
    #[test]
    fn hermite_is_exact_at_both_ends(
        t0 in -1.0e3..1.0e3f64,
        h in 1e-3..1.0e3f64,
        r in prop::array::uniform2(vec3(1.0e7)),
        v in prop::array::uniform2(vec3(1.0e4)),
        a in prop::option::of(prop::array::uniform2(vec3(100.0))),
    ) {
        let n0 = Node { t_s: t0, r_m: r[0], v_mps: v[0], a_mps2: a.map(|a| a[0]) };
        let n1 = Node { t_s: t0 + h, r_m: r[1], v_mps: v[1], a_mps2: a.map(|a| a[1]) };
        for n in [&n0, &n1] {
            let (ri, vi, ai) = interpolate(&n0, &n1, n.t_s);
            prop_assert_eq!(ri, n.r_m);
            prop_assert!(ulps_close(&vi, &n.v_mps, 1e-15), "{vi} vs {}", n.v_mps);
            if let Some(an) = n.a_mps2 {
                prop_assert!(ulps_close(&ai, &an, 2e-15), "{ai} vs {an}");
            }
        }
    }
}
