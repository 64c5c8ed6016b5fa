//! The guarantee monitor (`premises`) against ground truth: Definition 2 by direct
//! evaluation (`support::cone_margin`), eq. (40) by hand, and the controller's own verdict.

use std::f64::consts::{PI, TAU};

use deconflict::{
    discrete_step_bound, premises, Controller, ErrorKind, Params, Sensed, Sensing, VehicleState,
};
use proptest::prelude::*;

use crate::support::{as_sensed, cone_margin, config, MARGIN_TOL};

/// The monitor counts exactly the pairs in conflict by Definition 2 and inside d_sep by
/// Definition 1 (random groups of up to 6, equal speeds; pairs within MARGIN_TOL of the
/// cone edge are skipped, where rounding decides), and it agrees with the controller:
/// conflict-free ⇔ the own heading outside every united cone.
#[test]
fn counts_conflicts_as_definition_2_and_agrees_with_the_controller() {
    let group = prop::collection::vec((-12.0..12.0f64, -12.0..12.0f64, 0.0..TAU), 2..7);
    proptest!(config(2000, 0x6d6f_6e31), |(g in group)| {
        let states: Vec<VehicleState> = g
            .iter()
            .map(|&(x, y, h)| VehicleState::at(x, y).with_heading(h))
            .collect();
        let params = Params::default();
        let sensed = as_sensed(&states, params.d_sep);
        let mut controller = Controller::new(params).unwrap();
        for (i, own) in states.iter().enumerate() {
            let (mut conflicts, mut collisions, mut ambiguous) = (0, 0, false);
            for (j, other) in states.iter().enumerate() {
                if j == i {
                    continue;
                }
                let d = (other.position - own.position).length();
                if d < params.d_sep {
                    collisions += 1;
                    continue;
                }
                let m = cone_margin(own, own.heading, other, params.d_sep);
                ambiguous |= m.abs() < MARGIN_TOL || (d - params.d_sep).abs() < 1e-9;
                conflicts += usize::from(m > 0.0);
            }
            prop_assume!(!ambiguous);
            let p = premises(own, Sensing::shared(&sensed, i), &params, None).unwrap();
            prop_assert_eq!(p.conflicts, conflicts);
            prop_assert_eq!(p.collisions, collisions);
            prop_assert!(p.equal_speeds && p.dt_within_bound);
            if collisions == 0 {
                let d = controller.decide(own, 0.0, Sensing::shared(&sensed, i)).unwrap();
                prop_assert_eq!(p.conflict_free(), !d.in_conflict());
                prop_assert_eq!(p.theorem1(), !d.in_conflict());
            }
        }
    });
}

/// Theorem 2's premise: a head-on pair in conflict holds it from d_min (eq. (40), by hand:
/// d_sep √(4v/(u_max d_sep) + 1) = 2√3 at the paper's values) on, not just inside it.
#[test]
fn theorem2_premise_starts_at_d_min() {
    let params = Params::default();
    let d_min = 2.0 * 3f64.sqrt();
    let own = VehicleState::at(0.0, 0.0);
    let at = |d: f64| {
        let other = VehicleState::at(d, 0.0).with_heading(PI);
        premises(&own, &[Sensed::new(&other, 2.0)], &params, Some(0.01)).unwrap()
    };
    for (d, holds) in [(d_min * (1.0 + 1e-9), true), (d_min * (1.0 - 1e-9), false)] {
        let p = at(d);
        assert_eq!(p.conflicts, 1);
        assert!(!p.theorem1());
        assert_eq!(p.theorem2(), holds, "at {d}");
    }
    // A third vehicle in conflict too: no longer a single conflict.
    let others = [
        Sensed::new(&VehicleState::at(10.0, 0.0).with_heading(PI), 2.0),
        Sensed::new(&VehicleState::at(10.0, 1.0).with_heading(PI), 2.0),
    ];
    let p = premises(&own, &others, &params, None).unwrap();
    assert_eq!(p.conflicts, 2);
    assert!(!p.single_conflict() && !p.theorem2());
    // Unequal speeds: outside both theorems.
    let fast = VehicleState::at(10.0, 0.0).with_heading(PI).with_speed(1.5);
    let p = premises(&own, &[Sensed::new(&fast, 2.0)], &params, None).unwrap();
    assert!(!p.equal_speeds && !p.equal_speed_conflicts && !p.theorem2());
    let away = fast.with_heading(0.0);
    let p = premises(&own, &[Sensed::new(&away, 2.0)], &params, None).unwrap();
    assert!(p.conflict_free() && !p.theorem1());
}

/// The discrete-time bound Δt ≤ ε/(4 u_max): 0.025 s at the paper's values, ∞ for u_max = 0.
#[test]
fn discrete_step_bound_is_eps_over_four_u_max() {
    let params = Params::default();
    assert_eq!(discrete_step_bound(&params).unwrap(), 0.025);
    let wide = Params {
        epsilon: 0.4,
        u_max: 2.0,
        ..params
    };
    assert_eq!(discrete_step_bound(&wide).unwrap(), 0.05);
    let frozen = Params {
        u_max: 0.0,
        ..params
    };
    assert_eq!(discrete_step_bound(&frozen).unwrap(), f64::INFINITY);
    let own = VehicleState::at(0.0, 0.0);
    let none: [Sensed; 0] = [];
    for (dt, within) in [(0.025, true), (0.0251, false), (0.01, true)] {
        let p = premises(&own, &none, &params, Some(dt)).unwrap();
        assert_eq!(p.dt_within_bound, within, "dt {dt}");
        assert_eq!(p.theorem1(), within);
    }
}

/// Bad input is a named error, never a verdict: Δt, the own state, a sensed vehicle.
#[test]
fn bad_input_is_a_named_error() {
    let params = Params::default();
    let own = VehicleState::at(0.0, 0.0);
    let ok = Sensed::new(&VehicleState::at(5.0, 0.0), 2.0);
    for dt in [0.0, -1.0, f64::NAN] {
        let e = premises(&own, &[ok], &params, Some(dt)).unwrap_err();
        assert_eq!(e.field, "dt");
    }
    let e = premises(&own.with_heading(f64::NAN), &[ok], &params, None).unwrap_err();
    assert_eq!(
        (e.field, e.kind, e.neighbour),
        ("heading", ErrorKind::NotFinite, None)
    );
    let bad = Sensed::new(&VehicleState::at(f64::INFINITY, 0.0), 2.0);
    let e = premises(&own, &[ok, bad], &params, None).unwrap_err();
    assert_eq!(e.neighbour, Some(1));
    let e = premises(&own, &[ok.with_d_sep(-1.0)], &params, None).unwrap_err();
    assert_eq!((e.field, e.neighbour), ("d_sep", Some(0)));
}
