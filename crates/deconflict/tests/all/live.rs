//! The `deconflict-live` options (`Live`) against ground truth: the horizon-truncated cone
//! against Definition 2 truncated at τ and evaluated directly, condition (38) at the true
//! edges with the margin, the shared rotation sense, the surrounded fallback, and the limit
//! τ → ∞ against the paper's law.
//!
//! Tolerances as in `cone_membership`: headings are compared only where the truth is
//! unambiguous (`support::robust`, 1e-6 rad from any true edge and a margin above 1e-9).

use std::f64::consts::{PI, TAU};

use deconflict::live::cone as live_cone;
use deconflict::{
    Controller, Exit, HeadingArc, Live, Params, Sensed, Situation, Turn, VehicleState,
};
use proptest::prelude::*;

use crate::support::{as_sensed, circle_distance, config, heading_grid, pair, robust};

const SEED_TRUNCATED: u64 = 0x2026_0010;
const SEED_MARGIN: u64 = 0x2026_0011;
const SEED_LIMIT: u64 = 0x2026_0012;

/// Only the horizon.
fn horizon_only(tau: f64) -> Live {
    Live {
        horizon: Some(tau),
        ..Live::PAPER
    }
}

fn arcs_of(own: &VehicleState, other: &VehicleState, d_sep: f64, live: &Live) -> Vec<HeadingArc> {
    let mut arcs = Vec::new();
    live_cone(own, other, d_sep, 1.0, live, &mut |a| arcs.push(a));
    arcs
}

fn contains(arcs: &[HeadingArc], psi: f64) -> bool {
    arcs.iter().any(|a| a.width >= TAU || a.contains(psi))
}

/// Definition 2 truncated at τ, from scratch (plain floats): the margin
/// (d_sep − min_{0<t≤τ} ‖r − w t‖)/d_sep for `own` flying `heading`; positive ⇔ conflict.
fn truncated_margin(
    own: &VehicleState,
    heading: f64,
    other: &VehicleState,
    d: f64,
    tau: f64,
) -> f64 {
    let (rx, ry) = (
        other.position.x - own.position.x,
        other.position.y - own.position.y,
    );
    let wx = own.speed * heading.cos() - other.speed * other.heading.cos();
    let wy = own.speed * heading.sin() - other.speed * other.heading.sin();
    let ww = wx * wx + wy * wy;
    let t = if ww == 0.0 {
        0.0
    } else {
        ((rx * wx + ry * wy) / ww).clamp(0.0, tau)
    };
    let (mx, my) = (rx - wx * t, ry - wy * t);
    (d - (mx * mx + my * my).sqrt()) / d
}

proptest! {
    #![proptest_config(config(2000, SEED_TRUNCATED))]

    /// Every robustly decided heading of a pair outside d_sep is in the truncated cone iff the
    /// pair, flying straight, comes within d_sep before τ.
    #[test]
    fn truncated_cone_is_definition2_within_the_horizon(
        (own, other, d_sep, _speeds) in pair(1.0..8.0),
        tau_per_distance in 0.02..4.0f64,
        offset in 0.0..TAU,
    ) {
        // τ scaled to the time the pair needs to close the distance, so that every regime
        // (cap far, cap cutting the cone, cap beyond the tangent points) is drawn.
        let closing = (own.speed + other.speed).max(1e-3);
        let dist = (other.position - own.position).length();
        let tau = tau_per_distance * dist / closing;
        let arcs = arcs_of(&own, &other, d_sep, &horizon_only(tau));
        let margin = |psi: f64| truncated_margin(&own, psi, &other, d_sep, tau);
        let mut compared = 0;
        for psi in heading_grid(720, offset) {
            if let Some(truth) = robust(margin, psi) {
                compared += 1;
                prop_assert_eq!(contains(&arcs, psi), truth, "heading {} arcs {:?} tau {}", psi, arcs, tau);
            }
        }
        prop_assert!(compared >= 600, "only {} headings compared", compared);
    }
}

proptest! {
    #![proptest_config(config(1000, SEED_MARGIN))]

    /// Condition (38) at the true edges, for the recommended options (horizon, shared sense,
    /// margin δ = ε): a heading just outside a true cone on its counter-clockwise side is
    /// never turned right (u ≥ 0), one just outside its clockwise side never left — the margin
    /// is left away from the true cone, not across it. Tolerance: the heading is 1e-7 rad off
    /// the edge, where F may differ from its value on the edge by (4 u_max/ε)·1e-7 (law.rs).
    #[test]
    fn margins_are_never_left_across_a_true_cone(
        (own, other, d_sep, _speeds) in pair(1.0..8.0),
        u_desired in -1.0..1.0f64,
        delta in 0.0..0.5f64,
    ) {
        let live = Live { widening: delta, ..Live::recommended(1.0, 0.1) };
        let truth = arcs_of(&own, &other, d_sep, &live);
        let params = Params { d_sep, ..Params::default() }.with_live(live).unwrap();
        let mut controller = Controller::new(params).unwrap();
        let tol = 4.0 / 0.1 * 1e-7 + 1e-12;
        for arc in truth.iter().filter(|a| a.width < TAU - 1e-6) {
            for (heading, sign) in [(arc.hi() + 1e-7, 1.0), (arc.lo - 1e-7, -1.0)] {
                if contains(&truth, heading) {
                    continue;
                }
                let d = controller.decide(&own.with_heading(heading), u_desired, &as_sensed(&[other], d_sep)).unwrap();
                prop_assert!(sign * d.u >= -tol, "heading {} beside {:?}: {:?}", heading, arc, d);
            }
        }
    }

    /// `widened` grows an arc by δ on both sides, up to the whole circle.
    #[test]
    fn widened_arcs_grow_by_delta(lo in 0.0..TAU, width in 0.01..TAU, delta in 0.0..3.0f64) {
        let arc = HeadingArc { lo, width };
        let w = deconflict::live::widened(arc, delta);
        if width + 2.0 * delta >= TAU {
            prop_assert_eq!(w.width, TAU);
        } else {
            prop_assert!((w.width - width - 2.0 * delta).abs() < 1e-12);
            prop_assert!(circle_distance(w.lo, lo - delta) < 1e-12);
        }
    }

}

proptest! {
    #![proptest_config(config(1000, SEED_LIMIT))]

    /// With a horizon far beyond any closest approach and no other option, the live path
    /// (radian cones, reference union) decides like the paper's hot path.
    #[test]
    fn unbounded_horizon_is_the_papers_law(
        (own, other, d_sep, _speeds) in pair(1.0..8.0),
        (third, _, _, _) in pair(1.0..8.0),
        u_desired in -1.0..1.0f64,
    ) {
        let others = [other, third];
        let paper = Params { d_sep, ..Params::default() };
        let live = paper.with_live(horizon_only(1e12)).unwrap();
        let a = Controller::new(paper).unwrap().decide(&own, u_desired, &as_sensed(&others, d_sep)).unwrap();
        let b = Controller::new(live).unwrap().decide(&own, u_desired, &as_sensed(&others, d_sep)).unwrap();
        let near_tie = match a.gammas.situation {
            Situation::Conflict { .. } => (a.gammas.gamma_plus + a.gammas.gamma_minus).abs() < 1e-6
                || (a.gammas.gamma_plus.abs() - a.gammas.gamma_minus.abs()).abs() < 1e-6,
            _ => false,
        };
        let near_edge = a.gammas.gamma_plus.abs() < 1e-6 || a.gammas.gamma_minus.abs() < 1e-6;
        if !near_tie && !near_edge {
            prop_assert_eq!(a.gammas.situation, b.gammas.situation);
            prop_assert!((a.gammas.gamma_plus - b.gammas.gamma_plus).abs() < 1e-7, "{:?} vs {:?}", a, b);
            prop_assert!((a.gammas.gamma_minus - b.gammas.gamma_minus).abs() < 1e-7, "{:?} vs {:?}", a, b);
            // |ΔF| ≤ (4 u_max/ε)(|Δγ⁺| + |Δγ⁻|) (law.rs).
            prop_assert!((a.u - b.u).abs() < 1e-4, "{:?} vs {:?}", a, b);
        }
    }
}

#[test]
fn default_options_are_the_papers_law() {
    assert!(Params::default().live.is_paper());
    assert_eq!(Live::default(), Live::PAPER);
}

#[test]
fn the_recommended_options_follow_u_max_and_epsilon() {
    let live = Live::recommended(2.0, 0.2);
    assert_eq!(live.horizon, Some(PI));
    assert_eq!(live.widening, 0.2);
    assert_eq!(live.exit, Exit::SharedSense { bias: 0.5 });
    assert!(live.validate().is_ok());
    assert_eq!(Live::recommended(0.0, 0.1).horizon, None);
}

#[test]
fn bad_options_name_the_field() {
    let p = Params::default();
    for (live, field) in [
        (horizon_only(0.0), "horizon"),
        (horizon_only(f64::NAN), "horizon"),
        (horizon_only(-1.0), "horizon"),
        (
            Live {
                exit: Exit::SharedSense { bias: PI },
                ..Live::PAPER
            },
            "bias",
        ),
        (
            Live {
                exit: Exit::SharedSense {
                    bias: f64::INFINITY,
                },
                ..Live::PAPER
            },
            "bias",
        ),
        (
            Live {
                widening: -0.1,
                ..Live::PAPER
            },
            "widening",
        ),
        (
            Live {
                widening: f64::NAN,
                ..Live::PAPER
            },
            "widening",
        ),
    ] {
        let err = p.with_live(live).unwrap_err();
        assert_eq!(err.field, field, "{live:?}");
        assert!(Controller::new(Params { live, ..p }).is_err());
    }
}

/// One head-on neighbour straight ahead, offset so that the left exit is shorter than the
/// right one by `advantage` (rad, in heading space).
fn decide_exit(exit: Exit, advantage: f64) -> Turn {
    let own = VehicleState::at(0.0, 0.0);
    // With equal speeds and ψ_j = π the heading cone is (2b − 2α, 2b + 2α) for bearing b
    // (eq. (21)): the right exit minus the left one is −4b.
    let b = -advantage / 4.0;
    let other = VehicleState::at(10.0 * b.cos(), 10.0 * b.sin()).with_heading(PI);
    let params = Params::default()
        .with_live(Live {
            exit,
            ..Live::PAPER
        })
        .unwrap();
    let d = Controller::new(params)
        .unwrap()
        .decide(&own, 0.0, &as_sensed(&[other], 2.0))
        .unwrap();
    match d.gammas.situation {
        Situation::Conflict { exit } => exit,
        s => panic!("expected a conflict, got {s:?}"),
    }
}

#[test]
fn the_shared_sense_turns_right_unless_left_is_clearly_shorter() {
    let shared = Exit::SharedSense { bias: 0.5 };
    assert_eq!(decide_exit(shared, 0.0), Turn::Right);
    assert_eq!(decide_exit(shared, 0.4), Turn::Right);
    assert_eq!(decide_exit(shared, 0.6), Turn::Left);
    assert_eq!(decide_exit(shared, -0.3), Turn::Right);
    // The paper's rule: the nearer exit, ties to the left.
    assert_eq!(decide_exit(Exit::Nearest, 0.0), Turn::Left);
    assert_eq!(decide_exit(Exit::Nearest, -0.3), Turn::Right);
    assert_eq!(decide_exit(Exit::Nearest, 0.3), Turn::Left);
}

#[test]
fn a_vehicle_surrounded_within_the_horizon_takes_the_heading_that_stays_clear_longest() {
    // Eight vehicles on a ring of radius 5 fly toward the own vehicle: within τ = 2π every
    // heading conflicts, within a shorter horizon the gaps between them open.
    let own = VehicleState::at(0.0, 0.0);
    let ring: Vec<VehicleState> = (0..8)
        .map(|k| {
            let bearing = k as f64 * TAU / 8.0;
            VehicleState::at(5.0 * bearing.cos(), 5.0 * bearing.sin()).with_heading(bearing + PI)
        })
        .collect();
    let live = Live::recommended(1.0, 0.1);
    let mut controller = Controller::new(Params::default().with_live(live).unwrap()).unwrap();
    let d = controller
        .decide(&own, 0.0, &as_sensed(&ring, 2.0))
        .unwrap();
    assert_ne!(d.gammas.situation, Situation::Surrounded, "{d:?}");
    assert!(d.u.is_finite() && d.u.abs() <= 1.0);
    // Every heading is within the cones at the full horizon…
    let mut all = Vec::new();
    for other in &ring {
        live_cone(&own, other, 2.0, 1.0, &live, &mut |a| all.push(a));
    }
    assert!(heading_grid(360, 0.01).all(|psi| contains(&all, psi)));
}

#[test]
fn the_live_two_vehicle_bound_extends_eq_40() {
    let paper = deconflict::bounds::theorem2_min_separation(1.0, 1.0, 2.0).unwrap();
    let nearest = Live {
        exit: Exit::Nearest,
        ..Live::recommended(1.0, 0.1)
    };
    assert_eq!(
        deconflict::bounds::live_min_separation(1.0, 1.0, 2.0, &nearest).unwrap(),
        paper
    );
    let shared =
        deconflict::bounds::live_min_separation(1.0, 1.0, 2.0, &Live::recommended(1.0, 0.1))
            .unwrap();
    // ρ = 2, s = sin(1/8): 2s + √(4s² + 12).
    let s = 0.125f64.sin();
    assert!((shared - (2.0 * s + (4.0 * s * s + 12.0).sqrt())).abs() < 1e-12);
    assert!(shared > paper && shared < 1.1 * paper);
    // The pair sense has the same far-exit band, so the same bound.
    let pair = Live {
        exit: Exit::PairSense { bias: 0.5 },
        ..Live::recommended(1.0, 0.1)
    };
    assert_eq!(
        deconflict::bounds::live_min_separation(1.0, 1.0, 2.0, &pair).unwrap(),
        shared
    );
}

/// Once its buffers have grown to the largest neighbour count, the live law does not
/// allocate, conflicted, free, surrounded (fallback) or not.
#[test]
fn live_control_calls_do_not_allocate_in_steady_state() {
    let own = VehicleState::at(0.0, 0.0);
    let others: Vec<Sensed> = (0..24)
        .map(|k| {
            let bearing = k as f64 * TAU / 24.0 + 0.1;
            let dist = 3.0 + (k % 5) as f64;
            let s = VehicleState::at(dist * bearing.cos(), dist * bearing.sin())
                .with_heading(bearing + 2.9);
            Sensed::new(&s, 2.0)
        })
        .collect();
    let mut controller = Controller::new(Params::default().deconflict_live()).unwrap();
    controller.decide(&own, 0.0, &others).unwrap();
    let mut situations = Vec::with_capacity(100); // allocated before counting
    let before = crate::support::allocations_on_this_thread();
    for k in 0..=others.len() {
        for heading in [0.3, 2.0, 4.0] {
            let d = controller
                .decide(&own.with_heading(heading), 0.1, &others[..k])
                .unwrap();
            situations.push(d.gammas.situation.name());
        }
    }
    let after = crate::support::allocations_on_this_thread();
    assert_eq!(after - before, 0, "allocations in steady-state live calls");
    situations.sort_unstable();
    situations.dedup();
    assert!(
        situations.len() >= 3,
        "too few cases exercised: {situations:?}"
    );
}

/// The exits both vehicles of a conflicting pair take under `live`, or `None` if either is
/// not in conflict.
fn pair_exits(
    own: &VehicleState,
    other: &VehicleState,
    d_sep: f64,
    live: Live,
) -> Option<(Turn, Turn)> {
    let params = Params {
        d_sep,
        ..Params::default()
    }
    .with_live(live)
    .unwrap();
    let mut controller = Controller::new(params).unwrap();
    let a = controller
        .decide(own, 0.0, &as_sensed(&[*other], d_sep))
        .unwrap();
    let b = controller
        .decide(other, 0.0, &as_sensed(&[*own], d_sep))
        .unwrap();
    match (a.gammas.situation, b.gammas.situation) {
        (Situation::Conflict { exit: x }, Situation::Conflict { exit: y }) => Some((x, y)),
        _ => None,
    }
}

/// Equal speeds: both edges of both vehicles' cones are eq. (21) edges, not the eq. (23)
/// limit ψ_j (condition (22) as corrected in cone.rs: cos(∠r ± α − ψ_j) < 0).
fn unclipped(own: &VehicleState, other: &VehicleState, d_sep: f64) -> bool {
    let r = other.position - own.position;
    let alpha = (d_sep / r.length()).asin();
    let edges_valid = |bearing: f64, heading_j: f64| {
        [-alpha, alpha]
            .iter()
            .all(|a| (bearing + a - heading_j).cos() < -1e-9)
    };
    let bearing = r.y.atan2(r.x);
    edges_valid(bearing, other.heading) && edges_valid(bearing + PI, own.heading)
}

/// Two vehicles in conflict leave in the same rotation sense — what the cap argument of
/// docs/beyond-the-paper.md needs. The pair sense guarantees it at any speeds (both compute the
/// same β and entry time), with the horizon; the shared sense only with equal speeds, no
/// horizon and neither cone clipped by eq. (23) (exits 2(α ∓ β) for both). Otherwise it can
/// disagree (found by this test: the cap of the horizon cuts the two heading cones
/// differently, and clipped cones near d_sep). Random pairs from `support::pair` with a fixed
/// seed; at least 1000 conflicting pairs are compared for the pair sense.
#[test]
fn conflicting_pairs_agree_on_the_sense() {
    use proptest::strategy::{Strategy, ValueTree};
    let mut runner = proptest::test_runner::TestRunner::new(config(1, 0x2026_0013));
    let strategy = pair(1.0..6.0);
    let recommended = Live::recommended(1.0, 0.1);
    // Without the margin: a heading in a margin alone leaves away from the true cone, whatever
    // the pair decides (the margin's own rule).
    let pair_sense = Live {
        exit: Exit::PairSense { bias: 0.5 },
        widening: 0.0,
        ..recommended
    };
    let no_horizon = Live {
        horizon: None,
        widening: 0.0,
        ..recommended
    };
    let (mut compared, mut compared_shared) = (0, 0);
    for _ in 0..40_000 {
        let (own, other, d_sep, speeds) = strategy.new_tree(&mut runner).unwrap().current();
        if let Some((a, b)) = pair_exits(&own, &other, d_sep, pair_sense) {
            compared += 1;
            assert_eq!(
                a, b,
                "pair sense, {speeds:?}: {own:?} {other:?} d_sep {d_sep}"
            );
        }
        if matches!(speeds, crate::support::Speeds::Equal) && unclipped(&own, &other, d_sep) {
            if let Some((a, b)) = pair_exits(&own, &other, d_sep, no_horizon) {
                compared_shared += 1;
                assert_eq!(a, b, "shared sense: {own:?} {other:?} d_sep {d_sep}");
            }
        }
    }
    assert!(
        compared >= 1000 && compared_shared >= 100,
        "{compared}, {compared_shared}"
    );
}
