//! No NaN, no panic: `Controller::decide` on any finite input returns a finite u within
//! [−u_max, u_max] (eq. (2)); any non-finite input is an `Err` naming the field and, for a
//! sensed vehicle, its index.

use std::f64::consts::PI;

use deconflict::{
    Controller, ErrorKind, Params, Saturation, Sensed, Situation, Vec2, VehicleState, MAX_MAGNITUDE,
};
use proptest::prelude::*;

use crate::support::{as_sensed, config};

const SEED_FINITE_INPUTS: u64 = 0x2008_0005;
const SEED_NON_FINITE_INPUTS: u64 = 0x2008_0006;

/// Coordinates up to ±1e6, sometimes exactly on a shared point (coincident vehicles).
fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -1e6..1e6f64,
        3 => -10.0..10.0f64,
        1 => Just(0.0),
        1 => -1e-9..1e-9f64,
    ]
}

/// Speeds: zero, subnormal-small, ordinary, large, and 1 (equal to other 1s).
fn speed() -> impl Strategy<Value = f64> {
    prop_oneof![
        2 => Just(0.0),
        1 => Just(5e-324),
        1 => 1e-300..1e-200f64,
        3 => Just(1.0),
        3 => 0.0..10.0f64,
        1 => 10.0..1e3f64,
    ]
}

fn heading() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -10.0..10.0f64,
        1 => -1e6..1e6f64,
        1 => prop::sample::select(vec![0.0, -0.0, PI, -PI, 2.0 * PI, PI / 2.0]),
    ]
}

fn state() -> impl Strategy<Value = VehicleState> {
    (coordinate(), coordinate(), heading(), speed()).prop_map(|(x, y, h, v)| VehicleState {
        position: Vec2::new(x, y),
        heading: h,
        speed: v,
    })
}

fn params() -> impl Strategy<Value = Params> {
    (
        prop_oneof![1e-6..1e6f64, 0.1..10.0f64],
        prop_oneof![Just(0.0), 0.0..10.0f64],
        prop_oneof![1e-9..1e-3f64, 1e-3..10.0f64],
        prop_oneof![
            Just(Saturation::Symmetric),
            (0.0..=1.0f64).prop_map(|right_fraction| Saturation::Asymmetric { right_fraction }),
        ],
    )
        .prop_map(|(d, u, e, s)| {
            Params {
                d_sep: d,
                u_max: u,
                epsilon: e,
                saturation: s,
                ..Params::default()
            }
            .validated()
            .unwrap()
        })
}

proptest! {
    #![proptest_config(config(1024, SEED_FINITE_INPUTS))]

    #[test]
    fn decide_is_finite_for_any_finite_input(
        p in params(),
        own in state(),
        sensed in prop::collection::vec((state(), any::<bool>(), prop_oneof![1e-6..1e6f64, 0.1..10.0f64]), 0..8),
        u_desired in prop_oneof![-1e6..1e6f64, -2.0..2.0f64],
    ) {
        // Some sensed vehicles sit exactly on the own vehicle.
        let sensed: Vec<Sensed> = sensed
            .into_iter()
            .map(|(s, coincide, d_sep)| {
                let state = if coincide { VehicleState { position: own.position, ..s } } else { s };
                Sensed::new(&state, d_sep)
            })
            .collect();
        let mut controller = Controller::new(p).unwrap();
        let decisions = [controller.decide(&own, u_desired, &sensed).unwrap()];
        for d in decisions {
            prop_assert!(d.u.is_finite() && d.u.abs() <= p.u_max, "u = {} ({:?})", d.u, d);
            prop_assert!(d.u_desired.is_finite());
            let (g_plus, g_minus) = (d.gammas.gamma_plus, d.gammas.gamma_minus);
            prop_assert!(g_plus.is_finite() && g_minus.is_finite(), "{:?}", d);
            prop_assert!(g_plus + g_minus >= 0.0, "eq. (29): {:?}", d);
            if sensed.is_empty() {
                prop_assert_eq!(d.gammas.situation, Situation::Clear);
            }
            for arc in controller.cones() {
                prop_assert!(arc.arc.lo.is_finite() && arc.arc.width.is_finite());
            }
        }
    }
}

/// Replaces one field of a state by `bad`.
fn with_bad(s: VehicleState, field: &str, bad: f64) -> VehicleState {
    let mut s = s;
    match field {
        "x" => s.position.x = bad,
        "y" => s.position.y = bad,
        "heading" => s.heading = bad,
        "speed" => s.speed = bad,
        _ => unreachable!(),
    }
    s
}

const STATE_FIELDS: [&str; 4] = ["x", "y", "heading", "speed"];
const NON_FINITE: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

proptest! {
    #![proptest_config(config(256, SEED_NON_FINITE_INPUTS))]

    /// A non-finite value anywhere: Err naming the field; for a sensed vehicle also its index.
    #[test]
    fn non_finite_inputs_are_named_errors(
        own in state(),
        sensed in prop::collection::vec(state(), 1..6),
        field in prop::sample::select(STATE_FIELDS.to_vec()),
        bad in prop::sample::select(NON_FINITE.to_vec()),
        pick in any::<prop::sample::Index>(),
    ) {
        let mut controller = Controller::new(Params::default()).unwrap();

        let err = controller.decide(&with_bad(own, field, bad), 0.0, &as_sensed(&sensed, 2.0)).unwrap_err();
        prop_assert_eq!((err.field, err.neighbour, err.kind), (field, None, ErrorKind::NotFinite));

        let k = pick.index(sensed.len());
        let mut bad_sensed = sensed.clone();
        bad_sensed[k] = with_bad(sensed[k], field, bad);
        let err = controller.decide(&own, 0.0, &as_sensed(&bad_sensed, 2.0)).unwrap_err();
        prop_assert_eq!((err.field, err.neighbour, err.kind), (field, Some(k), ErrorKind::NotFinite));
        prop_assert!(err.to_string().contains(field), "{}", err);
        prop_assert!(err.to_string().contains(&format!("sensed vehicle {k}")), "{}", err);

        let err = controller.decide(&own, bad, &as_sensed(&sensed, 2.0)).unwrap_err();
        prop_assert_eq!((err.field, err.neighbour), ("u_desired", None));

        // Per-pair separation: non-finite or non-positive d_sep of sensed vehicle k.
        for d_sep in [bad, 0.0, -1.0] {
            let per_pair: Vec<Sensed> = sensed
                .iter()
                .enumerate()
                .map(|(i, s)| Sensed::new(s, if i == k { d_sep } else { 2.0 }))
                .collect();
            let err = controller.decide(&own, 0.0, &per_pair).unwrap_err();
            prop_assert_eq!((err.field, err.neighbour), ("d_sep", Some(k)));
        }

        // A negative speed is out of range, not a NaN downstream.
        bad_sensed[k] = with_bad(sensed[k], "speed", -1.0);
        let err = controller.decide(&own, 0.0, &as_sensed(&bad_sensed, 2.0)).unwrap_err();
        prop_assert_eq!((err.field, err.neighbour), ("speed", Some(k)));
        prop_assert!(matches!(err.kind, ErrorKind::OutOfRange(_)));
    }
}

/// The first bad value wins: the own state is checked before u_d and the sensed vehicles.
#[test]
fn own_state_is_checked_first() {
    let mut controller = Controller::new(Params::default()).unwrap();
    let own = with_bad(VehicleState::at(0.0, 0.0), "heading", f64::NAN);
    let other = with_bad(VehicleState::at(5.0, 0.0), "x", f64::NAN);
    let err = controller
        .decide(&own, f64::NAN, &as_sensed(&[other], 2.0))
        .unwrap_err();
    assert_eq!((err.field, err.neighbour), ("heading", None));
}

/// Far beyond ±1e6, to the edges of the working range (`MAX_MAGNITUDE` = 1e30, subnormal
/// d_sep and ε): Ok with a finite u in [−u_max, u_max] and finite γ± with γ⁺ + γ⁻ ≥ 0.
/// Beyond it (issue 11, defect 3: a head-on pair at speed 1e305 was reported conflict-free,
/// and speeds from ~7e214 gave NaN γ±) every call is an error naming the field.
#[test]
fn extreme_finite_values_never_give_nan() {
    let coordinates = [
        0.0,
        5e-324,
        1e-300,
        1.0,
        1e10,
        1e25,
        MAX_MAGNITUDE / 2.0,
        1e300,
    ];
    let speeds = [0.0, 5e-324, 1.0, 1e20, MAX_MAGNITUDE, 7e214, f64::MAX];
    let headings = [0.0, 1.0, 1e300, f64::MAX];
    let separations = [5e-324, 1.0, 1e20, MAX_MAGNITUDE, 1e300];
    let limits = [
        (0.0, 0.1),
        (1.0, 5e-324),
        (1.0, 0.1),
        (MAX_MAGNITUDE, f64::MAX),
    ];
    for &x in &coordinates {
        for &v in &speeds {
            for &h in &headings {
                for &d_sep in &separations {
                    for &(u_max, epsilon) in &limits {
                        let p = Params {
                            d_sep,
                            u_max,
                            epsilon,
                            saturation: Saturation::Symmetric,
                            ..Params::default()
                        }
                        .validated();
                        if d_sep > MAX_MAGNITUDE {
                            assert_eq!(p.unwrap_err().field, "d_sep");
                            continue;
                        }
                        let p = p.unwrap();
                        let own = VehicleState::at(-x, 0.5 * x).with_heading(h);
                        let other = VehicleState::at(x, -x).with_heading(2.0).with_speed(v);
                        let d = Controller::new(p).unwrap().decide(
                            &own,
                            0.5,
                            &as_sensed(&[other, own], d_sep),
                        );
                        // 0.5 x and −x: within range exactly when x ≤ MAX_MAGNITUDE.
                        if x > MAX_MAGNITUDE || v > MAX_MAGNITUDE {
                            let e = d.unwrap_err();
                            assert!(["x", "y", "speed"].contains(&e.field), "{e}");
                            continue;
                        }
                        let d = d.unwrap();
                        let ok = d.u.is_finite()
                            && d.u.abs() <= u_max
                            && d.gammas.gamma_plus.is_finite()
                            && d.gammas.gamma_minus.is_finite()
                            && d.gammas.gamma_plus + d.gammas.gamma_minus >= 0.0;
                        assert!(ok, "x {x} v {v} h {h} d_sep {d_sep} u_max {u_max}: {d:?}");
                    }
                }
            }
        }
    }
}

/// At the edge of the working range the geometry is still right: a head-on pair 10·s apart
/// at speed s with d_sep = s is in conflict, and a pair passing 3 s apart is not, for every
/// scale s up to 1e30 (the reviewer's 1e305 is rejected above).
#[test]
fn head_on_conflicts_are_seen_at_every_scale() {
    for s in [1e-30, 1e-10, 1.0, 1e10, 1e20, 1e29, MAX_MAGNITUDE / 10.0] {
        let params = Params {
            d_sep: s,
            ..Params::default()
        }
        .validated()
        .unwrap();
        let mut c = Controller::new(params).unwrap();
        let own = VehicleState::at(0.0, 0.0).with_speed(s);
        let head_on = Sensed::new(
            &VehicleState::at(10.0 * s, 0.0)
                .with_heading(PI)
                .with_speed(s),
            s,
        );
        let passing = Sensed::new(
            &VehicleState::at(10.0 * s, 3.0 * s)
                .with_heading(PI)
                .with_speed(s),
            s,
        );
        assert!(
            c.decide(&own, 0.0, &[head_on]).unwrap().in_conflict(),
            "scale {s}"
        );
        assert!(
            !c.decide(&own, 0.0, &[passing]).unwrap().in_conflict(),
            "scale {s}"
        );
    }
}
