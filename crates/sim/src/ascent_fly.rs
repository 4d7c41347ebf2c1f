//! The event loop of a flight: steps that end on every event, mass drops at
//! separations, cutoff found by bisection inside its step.

use super::{Ascent, AscentError, Event, Flight, Model, Phase, State, CUTOFF_BISECTIONS, STEP_S};
use crate::variation::Burner;
use ascent_core::earth::WGS84;

/// The name of a contingency's event.
pub const CONTINGENCY_EVENT: &str = "contingency";

/// A fixed event: its time, name, the mass dropped there, and whether the
/// force jumps there (a drop or a contingency: two nodes at its time).
type Scheduled = (f64, &'static str, f64, bool);

/// The fixed events, in time order.
fn schedule(a: &Ascent) -> Vec<Scheduled> {
    let v = &a.vehicle;
    let drop = |t_s: f64, name: &'static str, kg: f64| (t_s, name, kg, kg > 0.0);
    let mut events = vec![
        drop(a.guidance.vertical_s, "pitch-over start", 0.0),
        drop(
            a.burnout_s(Burner::Boosters),
            "strap-on separation",
            v.boosters.dry_kg,
        ),
        drop(v.fairing_jettison_s, "fairing jettison", v.fairing_kg),
        drop(
            a.burnout_s(Burner::Core),
            "core cutoff and separation",
            v.core.dry_kg,
        ),
    ];
    // Only while its stage burns does a contingency change the force.
    if let Some(c) = a.contingency {
        let start_s = match c.stage {
            Burner::Upper => a.burnout_s(Burner::Core),
            Burner::Boosters | Burner::Core => 0.0,
        };
        if start_s < c.at_s && c.at_s < a.burnout_s(c.stage) {
            events.push((c.at_s, CONTINGENCY_EVENT, 0.0, true));
        }
    }
    events.sort_by(|x, y| x.0.total_cmp(&y.0));
    events
}

/// Stages burning just after `t_s` (before cutoff).
fn phase_at(a: &Ascent, t_s: f64, cut_off: bool) -> Phase {
    let v = &a.vehicle;
    let core_out_s = a.burnout_s(Burner::Core);
    let burning = |b: Burner, stage| (b, a.stage_at(b, stage, t_s));
    let boosters =
        (t_s < a.burnout_s(Burner::Boosters)).then(|| burning(Burner::Boosters, v.boosters));
    let core = (t_s < core_out_s).then(|| burning(Burner::Core, v.core));
    let upper = (!cut_off && t_s >= core_out_s).then(|| burning(Burner::Upper, v.upper));
    Phase {
        burning: if core.is_some() {
            [boosters, core]
        } else {
            [upper, None]
        },
    }
}

fn check(a: &Ascent) -> Result<(), AscentError> {
    let v = &a.vehicle;
    let positive = [
        v.boosters.thrust_vac_n,
        v.core.thrust_vac_n,
        v.upper.thrust_vac_n,
        v.boosters.isp_vac_s,
        v.core.isp_vac_s,
        v.upper.isp_vac_s,
        v.boosters.propellant_kg,
        v.core.propellant_kg,
        v.upper.propellant_kg,
        v.payload_kg,
        a.cutoff_semi_major_axis_m,
    ];
    if positive.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
        return Err(AscentError::Invalid(
            "thrusts, Isp, propellant, payload and target must be positive".into(),
        ));
    }
    let boosters_out_s = a.burnout_s(Burner::Boosters);
    if !(boosters_out_s < a.burnout_s(Burner::Core) && a.guidance.vertical_s < boosters_out_s) {
        return Err(AscentError::Invalid(
            "need vertical rise < strap-on burnout < core burnout".into(),
        ));
    }
    Ok(())
}

/// Flies from lift-off through cutoff and the coast.
pub(super) fn fly(a: &Ascent) -> Result<Flight, AscentError> {
    check(a)?;
    let m = a.model();
    let site = a.launch_site();
    let r0 = site.geodetic.to_ecef(&WGS84);
    let v0 = WGS84.omega_ecef_radps().cross(&r0);
    let mut x: State = (r0, v0, a.vehicle.liftoff_mass_kg());
    let mut t = 0.0;
    let mut nodes = vec![m.node(t, &x, &phase_at(a, t, false))];
    let mut events = Vec::new();
    let mut pending = schedule(a).into_iter().peekable();
    let upper_burnout_s = a.burnout_s(Burner::Upper);
    let core_burnout_s = a.burnout_s(Burner::Core);
    let mut cutoff: Option<f64> = None;
    loop {
        let end_s = cutoff.map(|c| c + a.coast_s);
        let next_event = pending.peek().map(|e| e.0).unwrap_or(f64::INFINITY);
        // Steps end on events, at the end of the coast, and at upper-stage
        // burnout while it still burns.
        let burnout_limit = if cutoff.is_none() && t < upper_burnout_s {
            upper_burnout_s
        } else {
            f64::INFINITY
        };
        let limit = next_event
            .min(end_s.unwrap_or(f64::INFINITY))
            .min(burnout_limit);
        let h = STEP_S.min(limit - t);
        let phase = phase_at(a, t, cutoff.is_some());
        let mut next = m.rk4(t, &x, h, &phase);
        let mut h_taken = h;
        let burning_upper = cutoff.is_none() && t >= core_burnout_s;
        let cut_now = burning_upper && m.semi_major_axis_m(&next) >= a.cutoff_semi_major_axis_m;
        if cut_now {
            h_taken = cutoff_within(&m, t, &x, h, &phase, a.cutoff_semi_major_axis_m);
            next = m.rk4(t, &x, h_taken, &phase);
        }
        t += h_taken;
        x = next;
        if m.altitude_m(t, &x.0) < -100.0 {
            return Err(AscentError::Crashed(t));
        }
        nodes.push(m.node(t, &x, &phase));
        if cut_now {
            cutoff = Some(t);
            events.push(Event {
                name: "third-stage cutoff".into(),
                t_s: t,
            });
            nodes.push(m.node(t, &x, &phase_at(a, t, true)));
        } else if burning_upper && t >= upper_burnout_s {
            return Err(AscentError::Underburn {
                t_s: t,
                alt_km: m.altitude_m(t, &x.0) / 1e3,
                semi_major_axis_km: m.semi_major_axis_m(&x) / 1e3,
            });
        }
        if pending.peek().is_some_and(|e| e.0 <= t) {
            if let Some((_, name, drop_kg, force_jumps)) = pending.next() {
                x.2 -= drop_kg;
                events.push(Event {
                    name: name.into(),
                    t_s: t,
                });
                if force_jumps {
                    nodes.push(m.node(t, &x, &phase_at(a, t, cutoff.is_some())));
                }
            }
        }
        if end_s.is_some_and(|e| t >= e) {
            break;
        }
    }
    let cutoff_s = cutoff.unwrap_or(t);
    let at_cutoff = nodes
        .iter()
        .find(|n| n.t_s == cutoff_s)
        .copied()
        .unwrap_or(nodes[nodes.len() - 1]);
    let epoch = site.liftoff + hifitime::Duration::from_seconds(cutoff_s);
    let cutoff_inertial = m
        .inertial
        .state_from_ecef(epoch, &at_cutoff.r_m, &at_cutoff.v_mps);
    Ok(Flight {
        nodes_ecef: nodes,
        events,
        cutoff_s,
        cutoff_inertial,
    })
}

/// The step length at which the semi-major axis reaches the target.
fn cutoff_within(m: &Model, t: f64, x: &State, h: f64, phase: &Phase, target_m: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, h);
    for _ in 0..CUTOFF_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if m.semi_major_axis_m(&m.rk4(t, x, mid, phase)) < target_m {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}
