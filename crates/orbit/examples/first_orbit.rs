//! The first orbit of a cutoff state and its σ, as table 6 reports them.
//!
//! `cargo run -p ascent-orbit --example first_orbit`

use ascent_core::earth::WGS84;
use ascent_orbit::{orbit_sigma, FirstOrbit, OrbitError};
use nalgebra::{Matrix6, Vector3};

fn main() -> Result<(), OrbitError> {
    // A Soyuz-like cutoff: 51.6°, about 200 × 240 km, in ECEF.
    let r0 = WGS84.a_m + 205e3;
    let (s, c) = 51.6f64.to_radians().sin_cos();
    let r = Vector3::new(r0, 0.0, 0.0);
    let v_inertial = Vector3::new(0.0, c, s) * (WGS84.gm_m3ps2 / r0).sqrt() * 1.0028;
    let v = v_inertial - WGS84.omega_ecef_radps().cross(&r);
    let orbit = FirstOrbit::from_ecef(&r, &v, &WGS84)?;
    // Radar-only accuracy at cutoff: 300 m and 0.5 m/s per axis.
    let cov = Matrix6::from_diagonal(&nalgebra::Vector6::new(9e4, 9e4, 9e4, 0.25, 0.25, 0.25));
    let sigma = orbit_sigma(&r, &v, &cov, &WGS84)?;
    println!("             H_min km  H_max km  T min    I deg");
    println!(
        "orbit      {:9.3} {:9.3} {:8.4} {:8.4}",
        orbit.hmin_km, orbit.hmax_km, orbit.period_min, orbit.incl_deg
    );
    println!(
        "1 sigma    {:9.3} {:9.3} {:8.4} {:8.4}",
        sigma.hmin_km, sigma.hmax_km, sigma.period_min, sigma.incl_deg
    );
    Ok(())
}
