//! `closest_approach` (eqs. (14)–(18), t ≥ 0) against a sampled minimum of ‖r − w t‖, and
//! Lemma 1 (eqs. (11)–(13)) against Definition 2.

use deconflict::pair::Relative;
use deconflict::{Vec2, VehicleState};
use proptest::prelude::*;

use crate::support::{config, definition2, pair};

const SEED_CLOSEST: u64 = 0x2008_0015;
const SEED_LEMMA1: u64 = 0x2008_0011;

/// Samples per grid pass of the brute-force minimum.
const SAMPLES: usize = 2000;

/// Brute-force min over t ∈ [0, T] of ‖r − w t‖: a grid, then the grid cell around the best
/// sample re-gridded until it is 1e-12·T wide. T = 2‖r‖/‖w‖ + 1 bounds the true minimiser
/// (the projection time r·w/‖w‖² is at most ‖r‖/‖w‖), without using the formula under test.
fn sampled_min(r: (f64, f64), w: (f64, f64)) -> f64 {
    let dist = |t: f64| (r.0 - w.0 * t).hypot(r.1 - w.1 * t);
    let speed = w.0.hypot(w.1);
    let (mut lo, mut hi) = (
        0.0,
        if speed > 0.0 {
            2.0 * r.0.hypot(r.1) / speed + 1.0
        } else {
            1.0
        },
    );
    let mut best = dist(0.0);
    let width = hi - lo;
    while hi - lo > 1e-12 * width {
        let h = (hi - lo) / SAMPLES as f64;
        let mut arg = lo;
        for k in 0..=SAMPLES {
            let t = lo + k as f64 * h;
            let d = dist(t);
            if d < best {
                best = d;
                arg = t;
            }
        }
        (lo, hi) = ((arg - h).max(0.0), arg + h);
    }
    best
}

fn state(p: (f64, f64), heading: f64, speed: f64) -> VehicleState {
    VehicleState::at(p.0, p.1)
        .with_heading(heading)
        .with_speed(speed)
}

proptest! {
    #![proptest_config(config(512, SEED_CLOSEST))]

    /// Distance within 1e-9 relative of the sampled minimum (the grid refinement reaches ~1e-12;
    /// 1e-9 leaves room for flat minima where ‖r − w t‖ varies quadratically); time ≥ 0 and
    /// consistent with the distance; eqs. (15) and (18) when closing.
    #[test]
    fn closest_approach_matches_sampled_minimum(
        a in (-100.0..100.0f64, -100.0..100.0f64), b in (-100.0..100.0f64, -100.0..100.0f64),
        ha in -10.0..10.0f64, hb in -10.0..10.0f64,
        va in prop_oneof![Just(0.0), Just(1.0), 0.0..5.0f64],
        vb in prop_oneof![Just(0.0), Just(1.0), 0.0..5.0f64],
        coincide in prop::bool::weighted(0.05),
    ) {
        let b = if coincide { a } else { b };
        let own = state(a, ha, va);
        let other = state(b, hb, vb);
        let r = (b.0 - a.0, b.1 - a.1);
        let w = (va * ha.cos() - vb * hb.cos(), va * ha.sin() - vb * hb.sin());
        let ca = Relative::between(&own, &other).closest_approach();
        let truth = sampled_min(r, w);
        let scale = r.0.hypot(r.1).max(1e-300);
        prop_assert!(ca.time >= 0.0 && ca.time.is_finite());
        prop_assert!((ca.distance - truth).abs() <= 1e-9 * scale, "{:?} vs sampled {}", ca, truth);
        let at_time = (r.0 - w.0 * ca.time).hypot(r.1 - w.1 * ca.time);
        prop_assert!((at_time - ca.distance).abs() <= 1e-9 * scale);

        let (rr, ww) = (Vec2::new(r.0, r.1), Vec2::new(w.0, w.1));
        let closing = rr.dot(ww) > 0.0;
        if !closing {
            prop_assert_eq!(ca.time, 0.0);
        } else {
            // eqs. (15), (18) in the paper's angle form.
            let beta = ww.angle() - rr.angle();
            let t_c = rr.length() * beta.cos() / ww.length();
            prop_assert!((ca.time - t_c).abs() <= 1e-9 * t_c.max(1.0), "t_c {} vs {}", ca.time, t_c);
            let d_c = rr.length() * beta.sin().abs();
            prop_assert!((ca.distance - d_c).abs() <= 1e-9 * scale);
        }
    }
}

proptest! {
    #![proptest_config(config(1024, SEED_LEMMA1))]

    /// Lemma 1: outside d_sep and with w ≠ 0, no conflict ⇔ |β| ≥ α, with β = ∠v − ∠r wrapped
    /// to (−π, π] (eq. (12)) and α = arcsin(d_sep/‖r‖) (eq. (13)); is_conflict agrees with
    /// Definition 2. Cases with ||β| − α| < 1e-9 (tangent) are skipped.
    #[test]
    fn lemma1(
        (own, other, d_sep, _speeds) in pair(1.001..40.0),
    ) {
        let truth = definition2(&own, own.heading, &other, d_sep);
        prop_assert_eq!(Relative::between(&own, &other).is_conflict(d_sep), truth);
        match Relative::between(&own, &other).cone_angles(d_sep) {
            Some(a) => {
                prop_assert!(a.beta > -std::f64::consts::PI && a.beta <= std::f64::consts::PI);
                prop_assert!(a.alpha > 0.0 && a.alpha <= std::f64::consts::FRAC_PI_2);
                if (a.beta.abs() - a.alpha).abs() > 1e-9 {
                    prop_assert_eq!(a.beta.abs() >= a.alpha, !truth, "{:?}", a);
                }
            }
            None => {
                // Only when the relative velocity is zero (equal speeds, same heading).
                prop_assert!(own.speed == other.speed);
                prop_assert!(!truth);
            }
        }
    }
}

#[test]
fn cone_angles_undefined_inside_or_without_relative_motion() {
    let own = VehicleState::at(0.0, 0.0);
    let inside = VehicleState::at(1.0, 0.0).with_heading(1.0);
    assert_eq!(Relative::between(&own, &inside).cone_angles(2.0), None);
    let coincident = VehicleState::at(0.0, 0.0).with_heading(1.0);
    assert_eq!(Relative::between(&own, &coincident).cone_angles(2.0), None);
    let escort = VehicleState::at(5.0, 0.0);
    assert_eq!(Relative::between(&own, &escort).cone_angles(2.0), None);
    assert!(!Relative::between(&own, &escort).is_conflict(2.0));
    assert!(
        !Relative::between(&own, &inside).is_conflict(2.0),
        "a collision is not a conflict (Definition 2)"
    );
}
