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

/// Relative accuracy of [`closest_approach_within_step`]: when it returns a distance d, no
/// instant of the step is closer than d·(1 − `SWEEP_TOLERANCE`) (unless its evaluation
/// budget ran out, which it reports).
pub const SWEEP_TOLERANCE: f64 = 1e-12;

/// Evaluations [`closest_approach_within_step`] may spend on one pair. A step much longer
/// than a turn (u Δt of several radians) has several local minima to settle; a simulation
/// step (u Δt ≤ 0.01 by default) needs 1–5.
const SWEEP_BUDGET: usize = 512;

/// Pieces [`closest_approach_within_step`] keeps pending at once (depth-first).
const SWEEP_DEPTH: usize = 64;

/// A closest approach strictly inside a step (see [`closest_approach_within_step`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepApproach {
    /// The distance between centres there, units (an exact evaluation of both arcs).
    pub distance: f64,
    /// When, s after the start of the step (0 < `offset` < Δt).
    pub offset: f64,
    /// The search proved its bound: no instant of the step is closer than
    /// `distance · (1 − SWEEP_TOLERANCE)`. `false` only if the evaluation budget ran out
    /// first (`distance` is then still a distance the pair reached).
    pub proven: bool,
}

/// The closest approach of two vehicles over one step, strictly between its ends: `a` and
/// `b` fly constant turn rates `u_a`, `u_b` for `dt` seconds on the exact arcs of
/// [`advance`]. `None` when no instant inside the step is closer than both ends (the
/// sampled instants then hold the minimum).
///
/// Continuous-time collision detection: a pair can pass through each other between two
/// samples (a head-on pair 10 apart at speed 350 and Δt = 0.01 never samples closer than
/// 3.5). The search is branch and bound on chords: between two evaluated instants h apart
/// the relative position leaves its chord by at most `M h² / 8`, M = v_a |u_a| + v_b |u_b|
/// bounding the relative acceleration (each vehicle's centripetal v |u|); a piece whose
/// chord minus that bound cannot beat the best distance found (less [`SWEEP_TOLERANCE`]) is
/// dropped, the others are split at the chord's closest point. Straight flight (M = 0) is
/// settled by one evaluation.
///
/// # Runtime
/// O(1): at most 512 evaluations of both arcs; 1–5 for steps short against a turn.
pub fn closest_approach_within_step(
    a: &VehicleState,
    u_a: f64,
    b: &VehicleState,
    u_b: f64,
    dt: f64,
) -> Option<StepApproach> {
    if !(dt > 0.0) {
        return None;
    }
    let relative = |tau: f64| advance(b, u_b, tau).position - advance(a, u_a, tau).position;
    let start = b.position - a.position;
    let end = relative(dt);
    let mut upper = start.length().min(end.length());
    if !upper.is_finite() || upper == 0.0 {
        return None;
    }
    let curvature = a.speed * u_a.abs() + b.speed * u_b.abs();
    let mut best = None;
    let mut proven = true;
    let mut evaluations = 0;
    // Depth-first over pieces (t0, t1, r(t0), r(t1)): the stack holds one piece per level
    // plus one; a search deeper than it has no proven bound.
    let mut stack = [(0.0, 0.0, start, start); SWEEP_DEPTH];
    stack[0] = (0.0, dt, start, end);
    let mut len = 1;
    while len > 0 {
        len -= 1;
        let (t0, t1, p0, p1) = stack[len];
        let h = t1 - t0;
        let chord = p1 - p0;
        let c2 = chord.length_squared();
        let s = if c2 > 0.0 {
            (-p0.dot(chord) / c2).clamp(0.0, 1.0)
        } else {
            0.5
        };
        let bound = (p0 + chord * s).length() - curvature * h * h / 8.0;
        if bound >= upper * (1.0 - SWEEP_TOLERANCE) {
            continue;
        }
        if evaluations == SWEEP_BUDGET || len + 2 > SWEEP_DEPTH {
            proven = false;
            break;
        }
        // Split at the chord's closest point, kept off the ends so that pieces shrink.
        let tm = t0 + h * s.clamp(0.125, 0.875);
        if !(tm > t0 && tm < t1) {
            continue; // the piece is below the resolution of f64 time
        }
        let pm = relative(tm);
        evaluations += 1;
        let dm = pm.length();
        if dm < upper {
            upper = dm;
            best = Some((dm, tm));
        }
        stack[len] = (t0, tm, p0, pm);
        stack[len + 1] = (tm, t1, pm, p1);
        len += 2;
    }
    best.map(|(distance, offset)| StepApproach {
        distance,
        offset,
        proven,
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
        assert!(hit.distance < 1e-9 && hit.proven, "{hit:?}");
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
                    assert!(hit.proven);
                    assert!(hit.distance <= brute + slack, "{hit:?} vs {brute}");
                    assert!(hit.distance >= brute - miss - slack, "{hit:?} vs {brute}");
                    assert!(hit.offset > 0.0 && hit.offset < dt);
                }
                // No interior approach: dense sampling finds nothing below the ends either.
                None => assert!(brute >= ends - slack, "missed: {brute} < ends {ends}"),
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
