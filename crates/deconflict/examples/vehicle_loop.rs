//! A vehicle loop on the core crate alone: each of four vehicles senses the others, decides
//! its turn rate with the paper's law, and the loop integrates the unicycle of eq. (1). This
//! is what runs on a vehicle: no simulator, no threads, no I/O.
//!
//! cargo run -p deconflict --example vehicle_loop

use deconflict::{Controller, Params, Sensed, VehicleState};
use std::f64::consts::PI;

fn main() -> Result<(), deconflict::Error> {
    let params = Params::default(); // d_sep = 2, u_max = 1 rad/s, epsilon = 0.1 rad
    let dt = 0.01;
    // Four vehicles 10 units from the origin, all heading for it.
    let mut states: Vec<VehicleState> = (0..4)
        .map(|k| {
            let a = k as f64 * PI / 2.0;
            VehicleState::at(10.0 * a.cos(), 10.0 * a.sin()).with_heading(a + PI)
        })
        .collect();
    // One controller per vehicle (it keeps scratch buffers between calls).
    let mut controllers = vec![Controller::new(params)?; states.len()];
    let mut closest = f64::INFINITY;
    for _ in 0..2000 {
        // Sense: every vehicle sees the others' states as they are now.
        let sensed: Vec<Sensed> = states
            .iter()
            .map(|s| Sensed::new(s, params.d_sep))
            .collect();
        // Decide: each from its own state and the others' only (decentralized).
        let mut turn_rates = Vec::with_capacity(states.len());
        for (i, own) in states.iter().enumerate() {
            let others: Vec<Sensed> = sensed
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, s)| *s)
                .collect();
            let u_desired = 0.0; // fly straight unless avoiding
            let decision = controllers[i].decide(own, u_desired, &others[..])?;
            turn_rates.push(decision.u);
        }
        // Integrate eq. (1) over dt at constant turn rate (an exact circular arc).
        for (s, u) in states.iter_mut().zip(&turn_rates) {
            *s = arc(s, *u, dt);
        }
        for i in 0..states.len() {
            for j in i + 1..states.len() {
                closest = closest.min((states[i].position - states[j].position).length());
            }
        }
    }
    println!(
        "closest approach over 20 s: {closest:.3} (d_sep = {})",
        params.d_sep
    );
    assert!(closest >= params.d_sep, "the law keeps d_sep");
    Ok(())
}

/// eq. (1) integrated exactly for a constant turn rate `u` over `dt`.
fn arc(s: &VehicleState, u: f64, dt: f64) -> VehicleState {
    let heading = s.heading + u * dt;
    let (dx, dy) = if u.abs() < 1e-9 {
        (
            s.heading.cos() * s.speed * dt,
            s.heading.sin() * s.speed * dt,
        )
    } else {
        let r = s.speed / u;
        (
            r * (heading.sin() - s.heading.sin()),
            -r * (heading.cos() - s.heading.cos()),
        )
    };
    let mut next = *s;
    next.position.x += dx;
    next.position.y += dy;
    next.heading = heading;
    next
}

#[test]
fn vehicle_loop_keeps_d_sep() {
    main().unwrap();
}
