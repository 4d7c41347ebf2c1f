//! Targets and flies the default Soyuz-type ascent and prints its events.
//!
//! `cargo run -p ascent-sim --example default_ascent`

use ascent_core::earth::WGS84;
use ascent_orbit::FirstOrbit;
use ascent_sim::launch::targeted_ascent;
use ascent_sim::scenario::Scenario;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let ascent = targeted_ascent(&Scenario::default())?;
    println!("guidance: {:?}", ascent.guidance);
    let flight = ascent.fly()?;
    for e in &flight.events {
        println!("{:8.2} s  {}", e.t_s, e.name);
    }
    let (r, v) = flight.cutoff_inertial;
    println!("{:?}", FirstOrbit::from_inertial(&r, &v, &WGS84)?);
    Ok(())
}
