//! Targets and flies the default Soyuz-type ascent and prints its events.
//!
//! `cargo run -p ascent-sim --example default_ascent`

use ascent_core::earth::WGS84;
use ascent_core::frames::LaunchSite;
use ascent_core::geodetic::Geodetic;
use ascent_orbit::FirstOrbit;
use ascent_sim::ascent::{Ascent, Guidance, SteeringOffsets};
use ascent_sim::targeting::{target, TargetOrbit};
use ascent_sim::vehicle::Vehicle;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let base = Ascent {
        vehicle: Vehicle::default(),
        guidance: Guidance {
            vertical_s: 10.0,
            pitch_at_staging_deg: 28.0,
            tangent_rate_per_s: 0.0015,
            azimuth_deg: 62.0,
        },
        offsets: SteeringOffsets::default(),
        cutoff_semi_major_axis_m: 0.0,
        site: LaunchSite {
            geodetic: Geodetic::from_degrees(45.92, 63.34, 90.0),
            azimuth_rad: 0.0,
            liftoff: ascent_core::time::parse_epoch("2020-06-25T06:00:00 UTC")?,
        },
        coast_s: 30.0,
    };
    let ascent = target(&base, &TargetOrbit::default())?;
    println!("guidance: {:?}", ascent.guidance);
    let flight = ascent.fly()?;
    for e in &flight.events {
        println!("{:8.2} s  {}", e.t_s, e.name);
    }
    let (r, v) = flight.cutoff_inertial;
    println!("{:?}", FirstOrbit::from_inertial(&r, &v, &WGS84)?);
    Ok(())
}
