//! Exact integration of the unicycle, eq. (1), under a zero-order-hold turn rate.
//!
//! ```text
//! ψ(t+Δt) = ψ + u Δt
//! r(t+Δt) = r + v Δt · sinc(u Δt / 2) · e(ψ + u Δt / 2)      (chord of the circular arc)
//! ```
//! The chord form is exact for every u (no v/u blow-up as u → 0) and needs one `sin_cos`.

use deconflict::{Vec2, VehicleState};

/// Advances `state` by `dt` seconds flying constant turn rate `u` (exact circular arc).
#[inline]
pub fn advance(state: &VehicleState, u: f64, dt: f64) -> VehicleState {
    let half = 0.5 * u * dt;
    // sin(h)/h, with its Taylor series where the quotient would lose digits.
    let sinc = if half.abs() < 1e-4 {
        1.0 - half * half / 6.0
    } else {
        half.sin() / half
    };
    let chord = state.speed * dt * sinc;
    let mid = Vec2::from_angle(state.heading + half);
    VehicleState {
        position: state.position + mid * chord,
        heading: state.heading + u * dt,
        speed: state.speed,
    }
}

/// Relative accuracy of [`closest_approach_within_step`] on steps that turn each vehicle by
/// less than a radian: the distance it returns is reached, and the true minimum is at most
/// this much (relative) below it.
pub const SWEEP_TOLERANCE: f64 = 1e-12;

/// Newton iterations [`closest_approach_within_step`] may take (it converges quadratically
/// from the chord's closest point; 3–4 suffice on a simulation step).
const SWEEP_ITERATIONS: usize = 12;

/// Evenly spaced instants [`closest_approach_within_step`] compares with the chord's closest
/// point before its Newton search, on curved arcs.
const SWEEP_STARTS: usize = 8;

/// A closest approach strictly inside a step (see [`closest_approach_within_step`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepApproach {
    /// The distance between centres there, units (an exact evaluation of both arcs).
    pub distance: f64,
    /// When, s after the start of the step (0 < `offset` < Δt).
    pub offset: f64,
}

/// Relative position, velocity and acceleration of `b` seen from `a` after `tau` seconds on
/// their arcs (position as [`advance`] computes it).
fn relative_motion(
    a: &VehicleState,
    u_a: f64,
    b: &VehicleState,
    u_b: f64,
    tau: f64,
) -> (Vec2, Vec2, Vec2) {
    let position = advance(b, u_b, tau).position - advance(a, u_a, tau).position;
    let (ea, eb) = (
        Vec2::from_angle(a.heading + u_a * tau),
        Vec2::from_angle(b.heading + u_b * tau),
    );
    let velocity = eb * b.speed - ea * a.speed;
    let normal = |e: Vec2| Vec2::new(-e.y, e.x);
    let acceleration = normal(eb) * (b.speed * u_b) - normal(ea) * (a.speed * u_a);
    (position, velocity, acceleration)
}

/// The closest approach of two vehicles over one step, strictly between its ends: `a` and
/// `b` fly constant turn rates `u_a`, `u_b` for `dt` seconds on the exact arcs of
/// [`advance`]. `None` when no instant inside the step is closer than both ends (the
/// sampled instants then hold the minimum).
///
/// Continuous-time collision detection: a pair can pass through each other between two
/// samples (a head-on pair 10 apart at speed 350 and Δt = 0.01 never samples closer than
/// 3). First a rigorous filter: between the ends the relative position leaves its chord by
/// at most `M Δt² / 8`, M = v_a |u_a| + v_b |u_b| bounding the relative acceleration (each
/// vehicle's centripetal v |u|), so a pair whose chord minus that stays above both ends has
/// no interior approach, and one whose chord is closest at an end has none closer than the
/// ends by more than `M Δt² / 8` (2.5·10⁻⁵ units at v = u = 1, Δt = 0.01; `None`). Otherwise
/// a root search: Newton's method on d/dτ |r|² = 2 r·ṙ with
/// the exact derivatives of the arcs (ṙ and r̈ in closed form), started at the chord's closest
/// point or the closest of 7 evenly spaced instants. Straight flight (M = 0) is exact after
/// one step. On steps that turn each vehicle by
/// less than a radian the distance has one interior minimum and the result is accurate to
/// [`SWEEP_TOLERANCE`]; on longer ones it is the local minimum nearest the chord's.
///
/// # Runtime
/// O(1): at most 12 Newton steps, 2–4 on a simulation step.
pub fn closest_approach_within_step(
    a: &VehicleState,
    u_a: f64,
    b: &VehicleState,
    u_b: f64,
    dt: f64,
) -> Option<StepApproach> {
    if dt.is_nan() || dt <= 0.0 {
        return None;
    }
    let start = b.position - a.position;
    let end = advance(b, u_b, dt).position - advance(a, u_a, dt).position;
    let ends = start.length().min(end.length());
    if !ends.is_finite() || ends == 0.0 {
        return None;
    }
    let chord = end - start;
    let c2 = chord.length_squared();
    let s = if c2 > 0.0 {
        (-start.dot(chord) / c2).clamp(0.0, 1.0)
    } else {
        0.5
    };
    let curvature = a.speed * u_a.abs() + b.speed * u_b.abs();
    let bound = (start + chord * s).length() - curvature * dt * dt / 8.0;
    if bound >= ends * (1.0 - SWEEP_TOLERANCE) || s <= 0.0 || s >= 1.0 {
        // No instant is closer than the ends, or (the chord closest at an end) none is
        // closer than the ends by more than M Δt² / 8.
        return None;
    }
    // Start from the closest of the chord's closest point and a few evenly spaced instants
    // (long steps on curved arcs can put the minimum far from the chord's), then Newton on
    // g(τ) = r·ṙ (g' = |ṙ|² + r·r̈), kept inside the step.
    let distance_at =
        |tau: f64| (advance(b, u_b, tau).position - advance(a, u_a, tau).position).length();
    let mut tau = dt * s;
    if curvature > 0.0 {
        let mut closest = distance_at(tau);
        for k in 1..SWEEP_STARTS {
            let t = dt * k as f64 / SWEEP_STARTS as f64;
            let d = distance_at(t);
            if d < closest {
                (closest, tau) = (d, t);
            }
        }
    }
    for _ in 0..SWEEP_ITERATIONS {
        let (r, v, acc) = relative_motion(a, u_a, b, u_b, tau);
        let g = r.dot(v);
        let slope = v.length_squared() + r.dot(acc);
        if slope.is_nan() || slope <= 0.0 {
            break; // not convex here: keep the best point so far
        }
        let next = (tau - g / slope).clamp(0.0, dt);
        let done = (next - tau).abs() <= SWEEP_TOLERANCE * dt;
        tau = next;
        if done {
            break;
        }
    }
    if tau <= 0.0 || tau >= dt {
        return None;
    }
    let distance = distance_at(tau);
    (distance < ends).then_some(StepApproach {
        distance,
        offset: tau,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force: the minimum over `samples` evenly spaced instants inside the step.
    fn sampled_minimum(a: &VehicleState, u_a: f64, b: &VehicleState, u_b: f64, dt: f64) -> f64 {
        let samples = 20_000;
        (1..samples)
            .map(|k| {
                let tau = dt * k as f64 / samples as f64;
                (advance(b, u_b, tau).position - advance(a, u_a, tau).position).length()
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Regression (issue 11, defect 1): a head-on pair 10 apart at speed 350 passes through
    /// each other inside one step of 0.01 s; both samples are 3.5 apart.
    #[test]
    fn a_pair_passing_through_each_other_inside_a_step_is_seen() {
        let a = VehicleState::at(-1.75, 0.0).with_speed(350.0);
        let b = VehicleState::at(1.75, 0.0)
            .with_heading(core::f64::consts::PI)
            .with_speed(350.0);
        let hit = closest_approach_within_step(&a, 0.0, &b, 0.0, 0.01).unwrap();
        assert!(hit.distance < 1e-9, "{hit:?}");
        assert!((hit.offset - 0.005).abs() < 1e-9, "{hit:?}");
    }

    /// Random arcs: the swept minimum is never above a dense sampling by more than the
    /// tolerance (the sampled values are distances reached, and the search finds the minimum
    /// to `SWEEP_TOLERANCE`), and never below it by more than a sampling of spacing h can
    /// miss: the distance d(τ) has |d''| ≤ |ṙ|²/d + |r̈| ≤ (v_a + v_b)²/d + M, so a sample
    /// within h/2 of the true minimum is at most that times h²/8 above it.
    #[test]
    fn swept_minimum_brackets_dense_sampling_on_random_arcs() {
        let mut rng = crate::rng::SplitMix64::new(11);
        let mut inside = 0;
        for _ in 0..300 {
            let a = VehicleState::at(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0))
                .with_heading(rng.range(-3.2, 3.2))
                .with_speed(rng.range(0.0, 5.0));
            let b = VehicleState::at(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0))
                .with_heading(rng.range(-3.2, 3.2))
                .with_speed(rng.range(0.0, 5.0));
            let (u_a, u_b, dt) = (
                rng.range(-3.0, 3.0),
                rng.range(-3.0, 3.0),
                rng.range(0.01, 2.0),
            );
            let brute = sampled_minimum(&a, u_a, &b, u_b, dt);
            let ends = (b.position - a.position)
                .length()
                .min((advance(&b, u_b, dt).position - advance(&a, u_a, dt).position).length());
            let h = dt / 20_000.0;
            let curvature = a.speed * u_a.abs() + b.speed * u_b.abs();
            let speed = a.speed + b.speed;
            let miss = (speed * speed / brute.max(1e-6) + curvature) * h * h / 8.0;
            let slack = 1e-12 + SWEEP_TOLERANCE * brute;
            match closest_approach_within_step(&a, u_a, &b, u_b, dt) {
                Some(hit) => {
                    inside += 1;
                    assert!(hit.distance <= brute + slack, "{hit:?} vs {brute}");
                    assert!(hit.distance >= brute - miss - slack, "{hit:?} vs {brute}");
                    assert!(hit.offset > 0.0 && hit.offset < dt);
                }
                // No interior approach: dense sampling finds nothing below the ends by more
                // than the stated accuracy M Δt² / 8.
                None => {
                    let stated = curvature * dt * dt / 8.0;
                    assert!(
                        brute >= ends - stated - slack,
                        "missed: {brute} < ends {ends}"
                    );
                }
            }
        }
        assert!(inside > 50, "{inside}");
    }

    #[test]
    fn separating_or_parallel_pairs_have_no_interior_approach() {
        let a = VehicleState::at(0.0, 0.0);
        let b = VehicleState::at(3.0, 0.0); // same heading and speed: constant distance
        assert_eq!(closest_approach_within_step(&a, 0.0, &b, 0.0, 0.5), None);
        let away = VehicleState::at(3.0, 0.0).with_speed(2.0);
        assert_eq!(closest_approach_within_step(&a, 0.0, &away, 0.0, 0.5), None);
        assert_eq!(closest_approach_within_step(&a, 0.0, &away, 0.0, 0.0), None);
    }

    #[test]
    fn quarter_circle_ends_where_geometry_says() {
        let s = VehicleState::at(0.0, 0.0);
        let end = advance(&s, 1.0, core::f64::consts::FRAC_PI_2);
        assert!((end.position.x - 1.0).abs() < 1e-12);
        assert!((end.position.y - 1.0).abs() < 1e-12);
    }

    #[test]
    fn many_small_steps_equal_one_large_step() {
        let s = VehicleState::at(1.0, -2.0)
            .with_heading(0.3)
            .with_speed(1.5);
        let mut t = s;
        for _ in 0..1000 {
            t = advance(&t, -0.7, 0.001);
        }
        let one = advance(&s, -0.7, 1.0);
        assert!((t.position - one.position).length() < 1e-9);
    }

    #[test]
    fn straight_flight_is_exact() {
        let s = VehicleState::at(0.0, 0.0).with_speed(2.0);
        let end = advance(&s, 0.0, 0.5);
        assert_eq!(end.position, Vec2::new(1.0, 0.0));
    }
}
