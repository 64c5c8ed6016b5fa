//! The control function F, eq. (26)–(27).
//!
//! ```text
//! u_i = F(γ⁺, γ⁻)                                                        (26)
//! F is the continuous piecewise-linear function through the triples (γ⁺, γ⁻, u):
//!   (ε, ε, u_d)   (2π, ε, u_d)   (ε, 2π, u_d)
//!   (0, ε, u_max) (0, 2π, u_max) (−ε/2, ε/2, u_max)
//!   (ε, 0, −u_max) (2π, 0, −u_max) (ε/2, −ε/2, −u_max)                   (27)
//! on the domain γ⁺ + γ⁻ ≥ 0                                              (29)
//! ```
//! The nine triples leave two choices open, and this module makes them explicitly:
//! * **Triangulation of the corner** γ⁺, γ⁻ < ε. The pentagon G(−ε/2, ε/2), D(0, ε),
//!   A(ε, ε), H(ε, 0), J(ε/2, −ε/2) is cut into the triangles GJA, GAD and JHA: the only
//!   triangulation from these vertices that is symmetric under swapping γ⁺ and γ⁻ (A is the
//!   only vertex on the diagonal), which keeps F(γ⁺, γ⁻; u_d) = −F(γ⁻, γ⁺; −u_d) so that
//!   left and right are treated alike.
//! * **Outside the convex hull** of the triples (e.g. γ⁺ < −ε/2, or γ± > 2π) F is extended
//!   by its constant neighbours: u_max for γ⁺ ≤ 0 with γ⁻ ≥ ε, −u_max mirrored, u_d beyond 2π.
//!
//! The resulting F satisfies condition (38) — γ⁺ = 0 ⇒ u ≥ 0 and γ⁻ = 0 ⇒ u ≤ 0 — for every
//! saturated u_d, and is Lipschitz: |ΔF| ≤ (4 u_max / ε)(|Δγ⁺| + |Δγ⁻|).

use crate::params::Params;

/// Which piece of F produced the control, for diagnostics ("why did it turn?").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Piece {
    /// γ⁺ ≥ ε and γ⁻ ≥ ε: the desired control u_d is flown.
    Desired,
    /// 0 < γ⁺ < ε, γ⁻ ≥ ε: blending from u_d toward u_max (pushed left by a cone on the right).
    RightBand,
    /// γ⁺ ≤ 0, γ⁻ ≥ ε: full left turn (in conflict, or touching a cone on the right).
    FullLeft,
    /// 0 < γ⁻ < ε, γ⁺ ≥ ε: blending from u_d toward −u_max.
    LeftBand,
    /// γ⁻ ≤ 0, γ⁺ ≥ ε: full right turn.
    FullRight,
    /// Both γ± < ε: one of the corner triangles GAD, GJA, JHA.
    Corner,
}

/// Evaluates F(γ⁺, γ⁻), eq. (27), for an already saturated u_d (eq. (28) or (42)), and
/// names the [`Piece`] that fired.
///
/// Defined and finite for every finite input. On the domain (29) the result is in
/// [−u_max, u_max] by construction; off the domain (γ⁺ + γ⁻ < 0, which the γ computation of
/// this crate never produces) the corner plane is extended and the result limited to
/// [−u_max, u_max]. The final limit also absorbs one-ulp rounding of the blends.
#[doc(alias = "F")]
pub fn control_function(
    gamma_plus: f64,
    gamma_minus: f64,
    u_desired: f64,
    params: &Params,
) -> (f64, Piece) {
    let eps = params.epsilon;
    let u_max = params.u_max;
    let (p, m, ud) = (gamma_plus, gamma_minus, u_desired);
    let (u, piece) = if p >= eps && m >= eps {
        (ud, Piece::Desired)
    } else if m >= eps {
        // Strip between D–E (u_max at γ⁺ = 0) and A–C (u_d at γ⁺ = ε), linear in γ⁺.
        if p <= 0.0 {
            (u_max, Piece::FullLeft)
        } else {
            (u_max + (ud - u_max) * (p / eps), Piece::RightBand)
        }
    } else if p >= eps {
        if m <= 0.0 {
            (-u_max, Piece::FullRight)
        } else {
            (-u_max + (ud + u_max) * (m / eps), Piece::LeftBand)
        }
    } else {
        (corner(p, m, ud, eps, u_max), Piece::Corner)
    };
    // max/min rather than clamp: a hand-built, unvalidated Params (u_max < 0) must not panic.
    (u.max(-u_max).min(u_max), piece)
}

/// F on the corner γ⁺, γ⁻ < ε, triangulated as GAD ∪ GJA ∪ JHA (see the module docs).
fn corner(p: f64, m: f64, ud: f64, eps: f64, u_max: f64) -> f64 {
    if 3.0 * m - p > 2.0 * eps {
        // Above line G–A: triangle G, A, D (u_max, u_d, u_max). The barycentric weight of A is
        // 1 − (γ⁻ − γ⁺)/ε; beyond line G–D it is 0 (the constant extension u_max).
        let weight_a = (1.0 - (m - p) / eps).max(0.0);
        u_max + (ud - u_max) * weight_a
    } else if 3.0 * p - m > 2.0 * eps {
        // Mirror image: triangle J, H, A.
        let weight_a = (1.0 - (p - m) / eps).max(0.0);
        -u_max + (ud + u_max) * weight_a
    } else {
        // Triangle G, J, A: the plane through (−ε/2, ε/2, u_max), (ε/2, −ε/2, −u_max), (ε, ε, u_d),
        // written so that each vertex evaluates exactly: u = u_d (γ⁺+γ⁻)/(2ε) + u_max (γ⁻−γ⁺)/ε.
        ud * ((p + m) / (2.0 * eps)) + u_max * ((m - p) / eps)
    }
}
