//! `heading_cone` (eqs. (21)–(23), any speeds) against Definition 2 evaluated directly.
//!
//! Tolerance: a heading is compared only where the truth is unambiguous (`support::robust`:
//! no true cone edge within `EDGE_TOL` = 1e-6 rad, margin above rounding). Each claimed arc
//! edge must be a true edge to within `EDGE_TOL` (`support::flips_at`).

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use deconflict::angle::wrap_to_pi;
use deconflict::reference::{heading_cone, Cone};
use deconflict::VehicleState;
use proptest::prelude::*;

use crate::support::{
    circle_distance, cone_margin, config, definition2, flips_at, heading_grid, in_cone, pair,
    pair_with, robust, Speeds,
};

const SEED_OUTSIDE: u64 = 0x2008_0021;
const SEED_INSIDE: u64 = 0x2008_0009;
const SEED_NEAR_BOUNDARY: u64 = 0x2008_0013;
const SEED_EQUAL_CLOSED_FORM: u64 = 0x2008_0022;
const SEED_STATIC_OBSTACLE: u64 = 0x2008_0020;
const SEED_STOPPED_OWN: u64 = 0x2008_0000;

/// Headings sampled per pair: 720 on a random offset grid plus 720 on the exact grid k·2π/720
/// (which includes heading 0 and the axis directions, where wrap-around bugs hide).
const HEADINGS: usize = 720;

/// Checks every sampled heading and every arc edge of `cone` against the truth `truth_margin`.
fn check_cone(
    cone: &Cone,
    offset: f64,
    truth_margin: impl Fn(f64) -> f64,
) -> Result<(), TestCaseError> {
    let truth = |psi: f64| truth_margin(psi) > 0.0;
    let mut compared = 0;
    for psi in heading_grid(HEADINGS, offset).chain(heading_grid(HEADINGS, 0.0)) {
        if let Some(t) = robust(&truth_margin, psi) {
            compared += 1;
            prop_assert_eq!(
                cone.contains(psi),
                t,
                "heading {} (margin {:e}); cone {:?}",
                psi,
                truth_margin(psi),
                cone
            );
        }
    }
    // Almost every heading is unambiguous; a test that compared nothing would pass vacuously.
    prop_assert!(compared >= HEADINGS, "only {} headings compared", compared);

    let arcs = cone.arcs();
    prop_assert!(arcs.len() <= 2, "more than two arcs: {:?}", cone);
    for (k, arc) in arcs.iter().enumerate() {
        prop_assert!((0.0..TAU).contains(&arc.lo), "lo out of range: {:?}", cone);
        prop_assert!(arc.width > 0.0 && arc.width <= TAU, "bad width: {:?}", cone);
        if k > 0 {
            prop_assert!(
                arcs[k - 1].hi() < arc.lo,
                "arcs overlap or unsorted: {:?}",
                cone
            );
        }
        if arc.width >= TAU - 1e-12 {
            continue; // the whole circle: no edge to probe
        }
        prop_assert!(
            flips_at(truth, arc.lo, 1.0, false, true),
            "right edge ψ⁻ = {} is not a true edge; cone {:?}",
            arc.lo,
            cone
        );
        prop_assert!(
            flips_at(truth, arc.hi(), 1.0, true, false),
            "left edge ψ⁺ = {} is not a true edge; cone {:?}",
            arc.hi(),
            cone
        );
    }
    if let (Some(first), Some(last)) = (arcs.first(), arcs.last()) {
        prop_assert!(
            last.hi() < first.lo + TAU || arcs.len() == 1,
            "wrapping overlap: {:?}",
            cone
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(1024, SEED_OUTSIDE))]

    /// Pairs not in collision, all four speed relations: cone == Definition 2.
    #[test]
    fn cone_matches_definition2_outside_separation(
        (own, other, d_sep, _speeds) in pair(1.001..40.0),
        offset in 0.0..TAU,
    ) {
        let cone = heading_cone(&own, &other, d_sep);
        prop_assert!(!cone.inside_separation);
        check_cone(&cone, offset, |psi| {
            let m = cone_margin(&own, psi, &other, d_sep);
            // definition2 and cone_margin agree outside d_sep; assert it so the margin used
            // for the tolerance is the margin of Definition 2 itself.
            assert_eq!(m > 0.0, definition2(&own, psi, &other, d_sep));
            m
        })?;
    }
}

proptest! {
    #![proptest_config(config(256, SEED_NEAR_BOUNDARY))]

    /// Just outside d_sep, where α → π/2 and the cone is nearly the closing half-plane.
    #[test]
    fn cone_matches_definition2_just_outside_separation(
        (own, other, d_sep, _speeds) in pair(1.000_001..1.01),
        offset in 0.0..TAU,
    ) {
        let cone = heading_cone(&own, &other, d_sep);
        check_cone(&cone, offset, |psi| cone_margin(&own, psi, &other, d_sep))?;
    }
}

proptest! {
    #![proptest_config(config(512, SEED_INSIDE))]

    /// Inside d_sep (cone.rs): every closing heading (r · (v_i − v_j) > 0) is in the cone.
    #[test]
    fn cone_inside_separation_is_closing_headings(
        (own, other, d_sep, _speeds) in pair(0.001..0.999),
        offset in 0.0..TAU,
    ) {
        let cone = heading_cone(&own, &other, d_sep);
        prop_assert!(cone.inside_separation);
        check_cone(&cone, offset, |psi| cone_margin(&own, psi, &other, d_sep))?;
        // Definition 2 itself: a collision is never a conflict.
        for psi in heading_grid(36, offset) {
            prop_assert!(!definition2(&own, psi, &other, d_sep));
        }
    }
}

/// The paper's eqs. (21)–(23) for equal speeds with the inequality of (22) reversed (cone.rs):
/// edge ψ± = π − ψ_j + 2(∠r ± α) where |∠r ± α − ψ_j| > π/2, else ψ± = ψ_j; no cone when both
/// edges fall back to ψ_j.
pub fn paper_cone_equal_speeds(
    own: &VehicleState,
    other: &VehicleState,
    d_sep: f64,
) -> Option<(f64, f64)> {
    let dx = other.position.x - own.position.x;
    let dy = other.position.y - own.position.y;
    let angle_r = dy.atan2(dx);
    let alpha = (d_sep / dx.hypot(dy)).asin();
    let edge = |sign: f64| {
        let theta = angle_r + sign * alpha;
        if wrap_to_pi(theta - other.heading).abs() > FRAC_PI_2 {
            (PI - other.heading + 2.0 * theta, true)
        } else {
            (other.heading, false)
        }
    };
    let (minus, minus_ok) = edge(-1.0);
    let (plus, plus_ok) = edge(1.0);
    (minus_ok || plus_ok).then_some((minus, plus))
}

proptest! {
    #![proptest_config(config(512, SEED_EQUAL_CLOSED_FORM))]

    /// Equal speeds: the arc is exactly eqs. (21)–(23) with (22) reversed, and the printed
    /// (22) would give the wrong cone (checked against Definition 2 at the arc's middle).
    #[test]
    fn equal_speed_cone_is_eq21_with_eq22_reversed(
        (own, other, d_sep, _s) in pair_with(1.001..40.0, Just(Speeds::Equal)),
    ) {
        let cone = heading_cone(&own, &other, d_sep);
        match paper_cone_equal_speeds(&own, &other, d_sep) {
            None => prop_assert!(cone.is_empty(), "paper: no cone; crate {:?}", cone),
            Some((minus, plus)) => {
                // The paper's cone may be degenerate (both edges ψ_j): then width 0, no arc.
                let width = (plus - minus).rem_euclid(TAU);
                if width < 1e-9 {
                    prop_assert!(cone.is_empty() || cone.arcs()[0].width < 1e-9);
                } else {
                    prop_assert_eq!(cone.arcs().len(), 1, "{:?}", cone);
                    let arc = cone.arcs()[0];
                    prop_assert!(circle_distance(arc.lo, minus) < 1e-9, "ψ⁻ {} vs {}", arc.lo, minus);
                    prop_assert!(circle_distance(arc.hi(), plus) < 1e-9, "ψ⁺ {} vs {}", arc.hi(), plus);
                    prop_assert!((arc.width - width).abs() < 1e-9);
                    // Middle of the arc is in conflict by Definition 2.
                    prop_assert!(definition2(&own, arc.lo + arc.width / 2.0, &other, d_sep));
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(config(256, SEED_STATIC_OBSTACLE))]

    /// v_j = 0 (static obstacle): the cone is exactly (∠r − α, ∠r + α), eq. (13)'s α.
    #[test]
    fn static_obstacle_cone_is_velocity_cone(
        (own, other, d_sep, _s) in pair_with(1.001..40.0, Just(Speeds::OtherStopped)),
    ) {
        let cone = heading_cone(&own, &other, d_sep);
        let dx = other.position.x - own.position.x;
        let dy = other.position.y - own.position.y;
        let alpha = (d_sep / dx.hypot(dy)).asin();
        prop_assert_eq!(cone.arcs().len(), 1);
        let arc = cone.arcs()[0];
        prop_assert!(circle_distance(arc.lo, dy.atan2(dx) - alpha) < 1e-9, "{:?}", cone);
        prop_assert!((arc.width - 2.0 * alpha).abs() < 1e-9, "{:?}", cone);
    }
}

proptest! {
    #![proptest_config(config(128, SEED_STOPPED_OWN))]

    /// v_i = 0: turning changes nothing, so the cone is every heading or none, and `contains`
    /// must say so for every heading (including heading 0 exactly).
    #[test]
    fn stopped_own_vehicle_cone_is_all_or_nothing(
        (own, other, d_sep, _s) in pair(1.001..40.0),
    ) {
        let own = VehicleState { speed: 0.0, ..own };
        let cone = heading_cone(&own, &other, d_sep);
        let truth = in_cone(&own, 0.0, &other, d_sep);
        for psi in heading_grid(HEADINGS, 0.0) {
            prop_assert_eq!(cone.contains(psi), truth, "heading {}; cone {:?}", psi, cone);
        }
    }
}

#[test]
fn coincident_vehicles_have_an_empty_cone() {
    for (vi, vj) in [
        (1.0, 1.0),
        (1.0, 0.5),
        (0.5, 1.0),
        (0.0, 1.0),
        (1.0, 0.0),
        (0.0, 0.0),
    ] {
        let own = VehicleState::at(3.0, -4.0).with_heading(0.3).with_speed(vi);
        let other = VehicleState::at(3.0, -4.0).with_heading(2.0).with_speed(vj);
        let cone = heading_cone(&own, &other, 2.0);
        assert!(cone.is_empty(), "{vi} {vj}: {cone:?}");
        assert!(cone.inside_separation);
        for psi in heading_grid(72, 0.0) {
            assert!(!cone.contains(psi));
        }
    }
}

#[test]
fn both_stopped_have_an_empty_cone() {
    for dist in [0.5, 2.0, 5.0] {
        let own = VehicleState::at(0.0, 0.0).with_speed(0.0);
        let other = VehicleState::at(dist, 0.0).with_heading(PI).with_speed(0.0);
        assert!(heading_cone(&own, &other, 2.0).is_empty());
    }
}

/// A faster vehicle bearing straight down on a slower one: every heading of the slow one
/// conflicts (Definition 2), including heading 0 exactly.
#[test]
fn surrounded_by_a_faster_vehicle_contains_every_heading() {
    let own = VehicleState::at(0.0, 0.0).with_speed(0.1);
    let other = VehicleState::at(10.0, 0.0).with_heading(PI);
    let cone = heading_cone(&own, &other, 2.0);
    for psi in heading_grid(HEADINGS, 0.0).chain([0.0, -0.0, TAU, -TAU, 1e-300]) {
        assert!(in_cone(&own, psi, &other, 2.0), "truth at {psi}");
        assert!(cone.contains(psi), "heading {psi}: {cone:?}");
    }
}

/// Degenerate geometry never yields NaN edges.
#[test]
fn degenerate_cones_are_finite() {
    let speeds = [0.0, 1e-300, 1e-12, 1.0, 1.0 + 1e-15, 1e6];
    let distances = [0.0, 1e-300, 1e-9, 1.999_999_999, 2.0, 2.000_000_001, 1e6];
    for &vi in &speeds {
        for &vj in &speeds {
            for &dist in &distances {
                for heading in [0.0, FRAC_PI_2, PI, 3.0] {
                    let own = VehicleState::at(0.0, 0.0).with_speed(vi);
                    let other = VehicleState::at(dist, 0.0)
                        .with_heading(heading)
                        .with_speed(vj);
                    let cone = heading_cone(&own, &other, 2.0);
                    for arc in cone.arcs() {
                        assert!(arc.lo.is_finite() && arc.width.is_finite(), "{cone:?}");
                        assert!(arc.width > 0.0 && arc.width <= TAU, "{cone:?}");
                    }
                }
            }
        }
    }
}
