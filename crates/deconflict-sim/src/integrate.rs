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

#[cfg(test)]
mod tests {
    use super::*;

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
