//! γ± of n-vehicle snapshots (eqs. (24), (25), (29) as implemented in union.rs) against a
//! brute-force walk round the circle of own headings, each judged by Definition 2 directly.
//!
//! Tolerances: the walk samples turns on a grid of 2π/8192 rad (≈ 7.7e-4); every claimed
//! edge (each γ and the far end of a gap) must in addition be a true edge to within
//! `EDGE_TOL` = 1e-6 rad (`support::flips_at`), so γ± are checked to 1e-6 rad, and a cone or
//! gap narrower than the grid that the crate reports is still verified. Grid samples within
//! `EDGE_TOL` of a true edge are skipped (`support::robust`).

use std::f64::consts::{PI, TAU};

use deconflict::reference::{gammas, TIE_TOLERANCE};
use deconflict::{Controller, Gammas, Params, Sensed, Situation, Turn, VehicleState};
use proptest::prelude::*;

use crate::support::{
    as_sensed, cone_margin, config, flips_at, in_cone, other_speed, robust, speeds, EDGE_TOL,
};

const SEED_SNAPSHOTS: u64 = 0x2008_0025;
const SEED_PER_PAIR_SEPARATION: u64 = 0x2008_0029;

/// Turn samples per full circle for the brute-force walk.
const GRID: usize = 8192;

/// A snapshot: own vehicle and 1..=12 sensed vehicles, each with its own d_sep.
#[derive(Clone, Debug)]
struct Snapshot {
    own: VehicleState,
    sensed: Vec<Sensed>,
}

fn snapshot(common_separation: bool) -> impl Strategy<Value = Snapshot> {
    let neighbour = (
        0.0..TAU,
        // ‖r‖ / d_sep: mostly outside, one in ten inside d_sep (the documented extension).
        prop_oneof![9 => 1.001..12.0f64, 1 => 0.02..0.999f64],
        -10.0..10.0f64,
        speeds(),
        0.05..0.95f64,
        0.5..4.0f64,
    );
    (
        (-20.0..20.0f64, -20.0..20.0f64, -10.0..10.0f64, 0.2..3.0f64),
        0.5..4.0f64,
        prop::collection::vec(neighbour, 1..=12),
    )
        .prop_map(move |((x, y, heading, speed), d_common, raw)| {
            let own = VehicleState::at(x, y)
                .with_heading(heading)
                .with_speed(speed);
            let sensed = raw
                .into_iter()
                .map(|(bearing, k, h, rel, factor, d_own)| {
                    let d_sep = if common_separation { d_common } else { d_own };
                    let dist = k * d_sep;
                    Sensed::new(
                        &VehicleState::at(x + dist * bearing.cos(), y + dist * bearing.sin())
                            .with_heading(h)
                            .with_speed(other_speed(speed, rel, factor)),
                        d_sep,
                    )
                })
                .collect();
            Snapshot { own, sensed }
        })
}

/// Union of the cones at own heading `psi`: the largest single-pair margin (> 0 ⇔ conflict).
fn margin(s: &Snapshot, psi: f64) -> f64 {
    s.sensed
        .iter()
        .map(|n| cone_margin(&s.own, psi, &n.state(), n.d_sep()))
        .fold(f64::NEG_INFINITY, f64::max)
}

fn conflict(s: &Snapshot, psi: f64) -> bool {
    margin(s, psi) > 0.0
}

/// Every unambiguous grid heading ψ + dir·t with `from < t < to` has conflict status `expected`.
fn walk(
    s: &Snapshot,
    dir: f64,
    from: f64,
    to: f64,
    expected: bool,
    what: &str,
) -> Result<(), TestCaseError> {
    let psi = s.own.heading;
    let step = TAU / GRID as f64;
    let first = (from / step).floor() as i64 + 1;
    let mut k = first;
    while (k as f64) * step < to {
        let t = k as f64 * step;
        if let Some(truth) = robust(|p| margin(s, p), psi + dir * t) {
            prop_assert_eq!(
                truth,
                expected,
                "{}: turn {} {} (from {} to {})",
                what,
                if dir > 0.0 { "left" } else { "right" },
                t,
                from,
                to
            );
        }
        k += 1;
    }
    Ok(())
}

/// The heading ψ + dir·turn is a true edge of the union, from `before` to `after` going `dir`,
/// and of the cone of the named source vehicle.
fn edge(
    s: &Snapshot,
    dir: f64,
    turn: f64,
    before: bool,
    after: bool,
    source: Option<usize>,
    what: &str,
) -> Result<(), TestCaseError> {
    let at = s.own.heading + dir * turn;
    prop_assert!(
        flips_at(|p| conflict(s, p), at, dir, before, after),
        "{}: turn {} is not an edge of the union",
        what,
        turn
    );
    let j = source.ok_or_else(|| TestCaseError::fail(format!("{what}: no source")))?;
    let n = &s.sensed[j];
    prop_assert!(
        flips_at(
            |p| in_cone(&s.own, p, &n.state(), n.d_sep()),
            at,
            dir,
            before,
            after
        ),
        "{}: turn {} is not an edge of source {}'s cone",
        what,
        turn,
        j
    );
    Ok(())
}

/// All checks of one snapshot's γ± against the brute force.
fn check_gammas(s: &Snapshot, g: &Gammas) -> Result<(), TestCaseError> {
    let (plus, minus) = (g.gamma_plus, g.gamma_minus);
    prop_assert!(plus.is_finite() && minus.is_finite());
    // eq. (29), and the paper's range (−2π, 2π] after wrapping.
    prop_assert!(plus + minus >= 0.0, "eq. (29) violated: {:?}", g);
    prop_assert!(
        plus + minus <= TAU + 1e-12,
        "gap wider than the circle: {:?}",
        g
    );
    prop_assert!(
        plus > -TAU && plus <= TAU && minus > -TAU && minus <= TAU,
        "{:?}",
        g
    );

    let psi = s.own.heading;
    let Some(own_conflict) = robust(|p| margin(s, p), psi) else {
        return Ok(()); // own heading within EDGE_TOL of a cone edge: its side is ambiguous
    };
    let (left, right) = (1.0, -1.0);
    match g.situation {
        Situation::Clear => {
            prop_assert_eq!((plus, minus), (PI, PI));
            prop_assert_eq!(g.plus_source, None);
            walk(s, left, 0.0, TAU, false, "clear: every heading free")?;
        }
        Situation::Free => {
            prop_assert!(!own_conflict, "Free but the own heading conflicts: {:?}", g);
            prop_assert!(plus >= 0.0 && minus >= 0.0, "{:?}", g);
            // γ⁺: largest clockwise turn that stays free; γ⁻: largest counter-clockwise one.
            walk(s, right, 0.0, plus, false, "free right of the heading")?;
            walk(s, left, 0.0, minus, false, "free left of the heading")?;
            edge(s, right, plus, false, true, g.plus_source, "γ⁺ edge")?;
            edge(s, left, minus, false, true, g.minus_source, "γ⁻ edge")?;
        }
        Situation::Conflict { exit } => {
            prop_assert!(
                own_conflict,
                "Conflict but the own heading is free: {:?}",
                g
            );
            let (dir, exit_turn, far_turn, exit_source, far_source) = match exit {
                Turn::Left => (left, -plus, minus, g.plus_source, g.minus_source),
                Turn::Right => (right, -minus, plus, g.minus_source, g.plus_source),
            };
            prop_assert!(exit_turn > 0.0 && far_turn >= exit_turn, "{:?}", g);
            // Out through the exit edge, then a free gap up to the far edge.
            walk(s, dir, 0.0, exit_turn, true, "in conflict up to the exit")?;
            walk(
                s,
                dir,
                exit_turn,
                far_turn,
                false,
                "free gap beyond the exit",
            )?;
            edge(s, dir, exit_turn, true, false, exit_source, "exit edge")?;
            edge(
                s,
                dir,
                far_turn,
                false,
                true,
                far_source,
                "far end of the gap",
            )?;
            // The exit is the nearer free heading: none on the other side closer than it.
            // (Ties within TIE_TOLERANCE go left; see `symmetric_head_on_tie_goes_left`.)
            let other_side = -dir;
            let nearer_bound = match exit {
                Turn::Left => exit_turn - TIE_TOLERANCE,
                Turn::Right => exit_turn,
            };
            walk(
                s,
                other_side,
                0.0,
                nearer_bound,
                true,
                "other side no nearer",
            )?;
            let probe = nearer_bound - 10.0 * EDGE_TOL;
            if probe > 0.0 {
                if let Some(t) = robust(|p| margin(s, p), psi + other_side * probe) {
                    prop_assert!(
                        t,
                        "free heading on the far side nearer than the exit: {:?}",
                        g
                    );
                }
            }
        }
        Situation::Surrounded => {
            prop_assert!(own_conflict);
            prop_assert_eq!((plus, minus), (-PI, PI));
            walk(
                s,
                left,
                0.0,
                TAU,
                true,
                "surrounded: every heading conflicts",
            )?;
        }
    }
    Ok(())
}

fn params(d_sep: f64) -> Params {
    Params {
        d_sep,
        ..Params::default()
    }
    .validated()
    .unwrap()
}

proptest! {
    #![proptest_config(config(1024, SEED_SNAPSHOTS))]

    /// Controller::decide with one d_sep: γ± against the brute-force walk; the reference
    /// `gammas` agrees; u is F(γ⁺, γ⁻).
    #[test]
    fn gammas_match_brute_force(s in snapshot(true), u_desired in -1.0..1.0f64) {
        let d_sep = s.sensed[0].d_sep();
        let mut controller = Controller::new(params(d_sep)).unwrap();
        let decision = controller.decide(&s.own, u_desired, &s.sensed).unwrap();
        check_gammas(&s, &decision.gammas)?;
        assert_same_gammas(&decision.gammas, &gammas(&s.own, &s.sensed))?;
        let u = deconflict::control_function(
            decision.gammas.gamma_plus, decision.gammas.gamma_minus, u_desired, controller.params());
        prop_assert_eq!((decision.u, decision.piece), u);
        prop_assert!(decision.u.abs() <= 1.0);
        let inside = s.sensed.iter()
            .filter(|n| {
                let dx = n.state().position.x - s.own.position.x;
                let dy = n.state().position.y - s.own.position.y;
                dx.hypot(dy) < n.d_sep()
            })
            .count();
        prop_assert_eq!(decision.separation_violations, inside);
    }
}

proptest! {
    #![proptest_config(config(256, SEED_PER_PAIR_SEPARATION))]

    /// `decide` and the reference `gammas` with a different d_sep per sensed vehicle.
    #[test]
    fn gammas_with_per_pair_separation_match_brute_force(s in snapshot(false)) {
        let mut controller = Controller::new(Params::default()).unwrap();
        let decision = controller.decide(&s.own, 0.0, &s.sensed).unwrap();
        check_gammas(&s, &decision.gammas)?;
        assert_same_gammas(&decision.gammas, &gammas(&s.own, &s.sensed))?;
    }
}

#[test]
fn no_cones_give_pi() {
    let own = VehicleState::at(0.0, 0.0);
    let g = gammas(&own, &[]);
    assert_eq!(
        (g.gamma_plus, g.gamma_minus, g.situation),
        (PI, PI, Situation::Clear)
    );
    // A vehicle behind and flying away faster has no cone at all.
    let away = VehicleState::at(-10.0, 0.0)
        .with_heading(PI)
        .with_speed(2.0);
    let g = gammas(&own, &[Sensed::new(&away, 2.0)]);
    assert_eq!(
        (g.gamma_plus, g.gamma_minus, g.situation),
        (PI, PI, Situation::Clear)
    );
    let mut controller = Controller::new(Params::default()).unwrap();
    let d = controller
        .decide(&own, 0.3, &as_sensed(&[away], 2.0))
        .unwrap();
    assert_eq!(d.u, 0.3);
    assert!(d.follows_desired());
}

/// Head-on with equal speeds: both exits are equally near; ties go left (union.rs), γ⁺ is minus
/// the left exit and γ⁻ the far end of the gap, which is the cone's own right edge.
#[test]
fn symmetric_head_on_tie_goes_left() {
    for dist in [3.0, 10.0, 100.0] {
        let own = VehicleState::at(0.0, 0.0);
        let other = VehicleState::at(dist, 0.0).with_heading(PI);
        let g = gammas(&own, &[Sensed::new(&other, 2.0)]);
        assert_eq!(
            g.situation,
            Situation::Conflict { exit: Turn::Left },
            "{g:?}"
        );
        // Equal speeds head-on: the cone is centred on heading 0 with half-width 2α.
        let alpha = (2.0f64 / dist).asin();
        assert!((g.gamma_plus + 2.0 * alpha).abs() < 1e-12, "{g:?}");
        assert!((g.gamma_minus - (TAU - 2.0 * alpha)).abs() < 1e-12, "{g:?}");
        // The mirror image (other vehicle's view) agrees: also left.
        let g2 = gammas(&other, &[Sensed::new(&own, 2.0)]);
        assert_eq!(
            g2.situation,
            Situation::Conflict { exit: Turn::Left },
            "{g2:?}"
        );
    }
}

/// Just off the tie (by far more than TIE_TOLERANCE) the nearer exit wins either way.
#[test]
fn nearer_exit_wins_off_the_tie() {
    let own = VehicleState::at(0.0, 0.0);
    let other = VehicleState::at(10.0, 0.0).with_heading(PI);
    for (heading, exit) in [(1e-6, Turn::Left), (-1e-6, Turn::Right)] {
        let g = gammas(&own.with_heading(heading), &[Sensed::new(&other, 2.0)]);
        assert_eq!(
            g.situation,
            Situation::Conflict { exit },
            "{heading}: {g:?}"
        );
    }
}

/// Two overlapping cones, the own heading inside one of them: the exit is the united cone's
/// edge, not the edge of the cone the heading happens to be in (Sec. IV: "all overlapping cones
/// must be united").
#[test]
fn overlapping_cones_are_united() {
    let own = VehicleState::at(0.0, 0.0);
    let a = VehicleState::at(10.0, 0.0).with_heading(PI); // cone centred on 0
    let b = VehicleState::at(10.0 * 0.3f64.cos(), 10.0 * 0.3f64.sin()).with_heading(PI + 0.3); // head-on: centred on 0.3
    let sensed = [Sensed::new(&a, 2.0), Sensed::new(&b, 2.0)];
    let g = gammas(&own.with_heading(0.05), &sensed);
    let alpha = (0.2f64).asin();
    // Left exit of the union is b's left edge at 0.3 + 2α; right exit a's at −2α.
    let left = 0.3 + 2.0 * alpha - 0.05;
    let right = 0.05 + 2.0 * alpha;
    assert!(right < left);
    assert_eq!(
        g.situation,
        Situation::Conflict { exit: Turn::Right },
        "{g:?}"
    );
    assert!((g.gamma_minus + right).abs() < 1e-12, "{g:?}");
    assert_eq!(g.minus_source, Some(0));
    assert_eq!(g.plus_source, Some(1));
    let in_cone_a = in_cone(&own, 0.05, &a, 2.0);
    assert!(in_cone_a);
}

const SEED_EQ24: u64 = 0x2008_0024;

proptest! {
    #![proptest_config(config(512, SEED_EQ24))]

    /// One equal-speed neighbour: γ± are eq. (24), γ^± = ±ψ_i ∓ ψ^±, wrapped to be positive when
    /// free, with ψ± from eqs. (21)–(23) ((22) reversed). In conflict the exit side's γ is
    /// eq. (24) wrapped negative and the other side's is the free gap's far end (union.rs).
    /// Skipped within 1e-6 rad of an edge or of a tie; compared to 1e-9 rad.
    #[test]
    fn single_equal_speed_cone_gammas_are_eq24(
        (own, other, d_sep, _s) in crate::support::pair_with(1.001..40.0, Just(crate::support::Speeds::Equal)),
    ) {
        let Some((minus, plus)) = crate::cone_membership::paper_cone_equal_speeds(&own, &other, d_sep) else {
            return Ok(());
        };
        let g = gammas(&own, &[Sensed::new(&other, d_sep)]);
        let psi = own.heading;
        let wrap = |a: f64| a.rem_euclid(TAU);
        let width = wrap(plus - minus);
        let left_exit = wrap(plus - psi);
        let right_exit = wrap(psi - minus);
        let near_edge = left_exit.min(right_exit) < 1e-6 || TAU - left_exit.max(right_exit) < 1e-6;
        prop_assume!(width > 1e-6 && !near_edge);
        let in_conflict = left_exit < width;
        let (want_plus, want_minus, want) = if !in_conflict {
            (wrap(psi - plus), wrap(minus - psi), Situation::Free)
        } else if (left_exit - right_exit).abs() < 1e-6 {
            return Ok(()); // near a tie
        } else if left_exit < right_exit {
            (-left_exit, wrap(minus - psi), Situation::Conflict { exit: Turn::Left })
        } else {
            (wrap(psi - plus), -right_exit, Situation::Conflict { exit: Turn::Right })
        };
        prop_assert_eq!(g.situation, want, "{:?}", g);
        prop_assert!((g.gamma_plus - want_plus).abs() < 1e-9, "γ⁺ {} vs eq. (24) {}", g.gamma_plus, want_plus);
        prop_assert!((g.gamma_minus - want_minus).abs() < 1e-9, "γ⁻ {} vs eq. (24) {}", g.gamma_minus, want_minus);
    }
}

/// The controller's hot path (pseudo-angles, edge vectors) against the radian reference
/// (`gammas_of`): same case, γ± equal to 1e-9 rad — both are exact formulas rounded
/// differently, a few ulps of 2π apart; 1e-9 leaves room for the sqrt amplification near
/// tangent cones without hiding a wrong edge (any real disagreement is ≥ the sampling step).
fn assert_same_gammas(fast: &Gammas, reference: &Gammas) -> Result<(), TestCaseError> {
    prop_assert_eq!(
        fast.situation,
        reference.situation,
        "{:?} vs {:?}",
        fast,
        reference
    );
    prop_assert!(
        (fast.gamma_plus - reference.gamma_plus).abs() <= 1e-9
            && (fast.gamma_minus - reference.gamma_minus).abs() <= 1e-9,
        "hot path {:?} vs reference {:?}",
        fast,
        reference
    );
    Ok(())
}
