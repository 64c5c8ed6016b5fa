//! Baseline: a decentralized control-barrier-function (CBF) safety filter for constant-speed
//! unicycles, in the style of the Robotarium's unicycle barrier certificates (Wang, Ames and
//! Egerstedt, *Safety barrier certificates for collisions-free multirobot systems*, IEEE T-RO
//! 2017), adapted to the one input our vehicles have: the turn rate u.
//!
//! # Derivation
//!
//! ```text
//! point ahead          p_i = r_i + l e(ψ_i)                              l > 0 (lookahead)
//! its velocity         ṗ_i = v_i e(ψ_i) + l u_i e(ψ_i + π/2)              (from eq. (1))
//! barrier              h_ij = ‖p_i − p_j‖² − D²,   D = d_sep + 2l
//!                      h_ij ≥ 0  ⇒  ‖r_i − r_j‖ ≥ ‖p_i − p_j‖ − 2l ≥ d_sep
//! its rate             ḣ_ij = 2 Δp · (ṗ_i − ṗ_j),   Δp = p_i − p_j
//! neighbour assumed    u_j = 0, so ṗ_j = v_j e(ψ_j)  (it keeps its current velocity)
//!                      ḣ_ij = 2 Δp·(v_i e(ψ_i) − v_j e(ψ_j)) + 2 l (Δp · e(ψ_i + π/2)) u_i
//! pair condition       ḣ_ij ≥ −γ h_ij                                    γ > 0, 1/s
//! own share            the own control term covers the fraction σ (½) of what the drift
//!                      leaves:  2 l (Δp·n_i) u_i ≥ σ (−γ h_ij − 2 Δp·(v_i e_i − v_j e_j))
//! as a u ≤ b           a_ij = −2 l Δp·n_i,   b_ij = σ (γ h_ij + 2 Δp·(v_i e_i − v_j e_j))
//! ```
//! with n_i = e(ψ_i + π/2). If both vehicles of a pair enforce their halves (σ = ½), the sum
//! of the two inequalities is exactly the pair condition with both controls in ḣ, so h_ij
//! cannot decrease faster than e^{−γt} and a pair that starts with h ≥ 0 keeps it — as long
//! as both stay feasible. Against a vehicle that does not avoid, only σ of the correction is
//! applied (the same reciprocity assumption as ORCA's half of the avoidance).
//!
//! # The 1-D QP in closed form
//!
//! ```text
//! u* = argmin (u − u_d)²   s.t.  a_k u ≤ b_k (every neighbour k),  |u| ≤ u_max
//! ```
//! Each constraint is a half-line in u: u ≤ b/a for a > 0, u ≥ b/a for a < 0, and for a = 0
//! either everything (b ≥ 0) or nothing (b < 0). Their intersection with [−u_max, u_max] is
//! an interval [lo, hi]; if it is non-empty the optimum is u_d clamped into it (the
//! projection of u_d onto an interval). No iterative solver is involved.
//!
//! **Infeasible** (lo > hi, or some a = 0 with b < 0) is counted as a *solver failure*
//! ([`Cbf::failures`]) and the vehicle flies a u ∈ [−u_max, u_max] that minimises the
//! largest violation s(u) = max_k (a_k u − b_k). A constraint with a = 0 contributes a
//! constant that no u changes, so u is chosen for the others (lexicographically: the largest
//! violation first, then the largest violation among the constraints u can affect):
//! * if the constraints with a ≠ 0 are jointly feasible, u_d is clamped into their interval
//!   (only the hopeless a = 0 ones are violated);
//! * otherwise s restricted to a ≠ 0 is convex and piecewise linear, the maximum of an
//!   increasing part (a > 0) and a decreasing part (a < 0); its minimum s* is found by
//!   bisection on the sign of (increasing − decreasing), to the resolution of f64, and u_d is
//!   clamped into the set of minimisers {u : a_k u ≤ b_k + s*}.
//!
//! # Boundary behaviour
//! * A neighbour whose point p_j coincides with p_i gives a = 0, b = σγ(−D²) < 0: infeasible,
//!   and every u is equally bad; the vehicle flies u_d limited to ±u_max.
//! * Exactly aligned encounters (head-on on one line, overtaking on one line) have
//!   Δp ∥ e(ψ_i), so a = 0 and the filter has no authority until the symmetry is broken; this
//!   is a property of the method (the turn rate moves p_i only sideways), reported, not patched.
//!
//! # Runtime
//! O(k) per vehicle for k sensed neighbours when feasible; O(k log(1/ulp)) (≈ 64 passes over
//! the binding constraints) in the rare infeasible case.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use deconflict::{Error, Sensed, Sensing, Vec2, VehicleState};
use deconflict_sim::{Avoidance, Scratch, Steer};

/// One linear constraint a u ≤ b on the turn rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TurnConstraint {
    /// Coefficient of u.
    pub a: f64,
    /// Bound.
    pub b: f64,
}

impl TurnConstraint {
    /// a u − b: ≤ 0 when satisfied, else the violation.
    #[inline]
    pub fn excess(&self, u: f64) -> f64 {
        self.a * u - self.b
    }
}

/// Result of the 1-D QP.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TurnQp {
    /// The turn rate to fly, in [−u_max, u_max].
    pub u: f64,
    /// `false`: no u satisfied every constraint; `u` minimises the largest violation.
    pub feasible: bool,
    /// Largest violation max_k (a_k u − b_k) at `u`, clamped at 0 (0 when feasible).
    pub violation: f64,
}

/// Solves min (u − u_d)² s.t. a_k u ≤ b_k, |u| ≤ u_max in closed form (module docs).
///
/// `u_d` is clamped to ±u_max first; `u_max` ≥ 0. Non-finite inputs are the caller's bug:
/// the result is then still in [−u_max, u_max] but meaningless.
pub fn solve_turn_qp(u_desired: f64, u_max: f64, constraints: &[TurnConstraint]) -> TurnQp {
    let u_d = u_desired.clamp(-u_max, u_max);
    if let Some((lo, hi)) = feasible_interval(u_max, constraints, 0.0, false) {
        return TurnQp {
            u: u_d.clamp(lo, hi),
            feasible: true,
            violation: 0.0,
        };
    }
    // A constraint with a = 0 is violated by the same amount whatever u is: the turn rate is
    // chosen for the others, feasible for them if possible, else with their least largest
    // violation. Either way the overall largest violation is the least possible.
    let u = match feasible_interval(u_max, constraints, 0.0, true) {
        Some((lo, hi)) => u_d.clamp(lo, hi),
        None => {
            let (u_star, s_star) = min_max_violation(u_max, constraints);
            // The set of minimisers: relax every constraint by s*, with a few ulps of room.
            let relax = s_star + 4.0 * f64::EPSILON * s_star.abs().max(1.0);
            match feasible_interval(u_max, constraints, relax, true) {
                Some((lo, hi)) => u_d.clamp(lo, hi),
                None => u_star,
            }
        }
    };
    let violation = constraints.iter().map(|c| c.excess(u)).fold(0.0, f64::max);
    TurnQp {
        u,
        feasible: false,
        violation,
    }
}

/// [lo, hi] = [−u_max, u_max] ∩ {u : a_k u ≤ b_k + slack ∀k}, or `None` when empty;
/// `skip_flat` ignores the constraints with a = 0.
fn feasible_interval(
    u_max: f64,
    constraints: &[TurnConstraint],
    slack: f64,
    skip_flat: bool,
) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (-u_max, u_max);
    for c in constraints {
        let b = c.b + slack;
        if c.a > 0.0 {
            hi = hi.min(b / c.a);
        } else if c.a < 0.0 {
            lo = lo.max(b / c.a);
        } else if b < 0.0 && !skip_flat {
            return None;
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// Minimiser and minimum of s(u) = max_k (a_k u − b_k) over [−u_max, u_max], the
/// constraints with a = 0 left out.
fn min_max_violation(u_max: f64, constraints: &[TurnConstraint]) -> (f64, f64) {
    let rising = |u: f64| {
        constraints
            .iter()
            .filter(|c| c.a > 0.0)
            .map(|c| c.excess(u))
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let falling = |u: f64| {
        constraints
            .iter()
            .filter(|c| c.a < 0.0)
            .map(|c| c.excess(u))
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let s = |u: f64| rising(u).max(falling(u));
    let (mut lo, mut hi) = (-u_max, u_max);
    let u_star = if rising(lo) >= falling(lo) {
        lo // the increasing part already dominates at the left end
    } else if falling(hi) >= rising(hi) {
        hi
    } else {
        // rising − falling is increasing: bisect its sign change.
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if rising(mid) >= falling(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        if s(lo) <= s(hi) {
            lo
        } else {
            hi
        }
    };
    (u_star, s(u_star))
}

/// The barrier constraint a u ≤ b of the own vehicle against one neighbour (module docs).
///
/// `share` is σ (½ in the reciprocal filter), `lookahead` l, `gamma` γ.
pub fn barrier_constraint(
    own: &VehicleState,
    own_dir: Vec2,
    n: &Sensed,
    lookahead: f64,
    gamma: f64,
    share: f64,
) -> TurnConstraint {
    let n_dir = if n.speed() > 0.0 {
        n.velocity() * (1.0 / n.speed())
    } else {
        n.direction()
    };
    let dp = (own.position + own_dir * lookahead) - (n.position() + n_dir * lookahead);
    let d = n.d_sep() + 2.0 * lookahead;
    let h = dp.length_squared() - d * d;
    let left = Vec2::new(-own_dir.y, own_dir.x);
    let drift = dp.dot(own_dir * own.speed - n.velocity());
    TurnConstraint {
        a: -2.0 * lookahead * dp.dot(left),
        b: share * (gamma * h + 2.0 * drift),
    }
}

/// Control-barrier-function safety filter on the turn rate (module docs).
///
/// Clones share the failure counter, so a caller can keep one clone and read
/// [`Cbf::failures`] after handing the other to a [`World`](deconflict_sim::World).
#[derive(Clone, Debug)]
pub struct Cbf {
    /// l: distance of the controlled point ahead of the centre, units. Default 0.5; sensible
    /// 0.1–1 for d_sep = 2 (larger l: more turning authority, larger D = d_sep + 2l).
    pub lookahead: f64,
    /// γ: class-K gain of ḣ ≥ −γ h, 1/s. Default 1; larger reacts later and harder.
    pub gamma: f64,
    /// σ: own share of the pair's correction, in (0, 1]. Default ½ (reciprocal).
    pub share: f64,
    failures: Arc<AtomicU64>,
}

impl Default for Cbf {
    /// l = 0.5, γ = 1 /s, σ = ½, and a fresh failure counter.
    fn default() -> Self {
        Cbf {
            lookahead: 0.5,
            gamma: 1.0,
            share: 0.5,
            failures: Arc::new(AtomicU64::new(0)),
        }
    }
}

/// The constraint buffer of one thread's [`Cbf`] calls.
pub type CbfConstraints = Vec<TurnConstraint>;

impl Cbf {
    /// The same filter with lookahead l (units).
    pub fn with_lookahead(self, lookahead: f64) -> Self {
        Cbf { lookahead, ..self }
    }

    /// The same filter with class-K gain γ (1/s).
    pub fn with_gamma(self, gamma: f64) -> Self {
        Cbf { gamma, ..self }
    }

    /// The same filter with own share σ.
    pub fn with_share(self, share: f64) -> Self {
        Cbf { share, ..self }
    }

    /// Control calls so far (all clones) in which the QP was infeasible. Counts every call
    /// the world makes, including those of non-cooperative vehicles whose command is then
    /// replaced by their desired control.
    pub fn failures(&self) -> u64 {
        self.failures.load(Ordering::Relaxed)
    }

    /// The filtered turn rate for `own` (the QP of the module docs), with `buffer` for the
    /// constraints.
    pub fn filter<'a>(
        &self,
        buffer: &mut CbfConstraints,
        own: &VehicleState,
        u_desired: f64,
        u_max: f64,
        sensed: impl IntoIterator<Item = &'a Sensed>,
    ) -> TurnQp {
        let own_dir = Vec2::from_angle(own.heading);
        buffer.clear();
        buffer.extend(
            sensed.into_iter().map(|n| {
                barrier_constraint(own, own_dir, n, self.lookahead, self.gamma, self.share)
            }),
        );
        // Constraints satisfied on the whole box never bind, feasible or not.
        buffer.retain(|c| c.b < c.a.abs() * u_max);
        solve_turn_qp(u_desired, u_max, buffer)
    }
}

impl Avoidance for Cbf {
    fn name(&self) -> &'static str {
        "cbf"
    }

    /// Reads a shared list in place (no copy per vehicle), as the paper's law does.
    fn steer(
        &self,
        scratch: &mut Scratch,
        own: &VehicleState,
        u_desired: f64,
        sensing: Sensing<'_>,
        _dt: f64,
    ) -> Result<Steer, Error> {
        let u_max = scratch.params().u_max;
        let buffer = scratch.buffers::<CbfConstraints>();
        let qp = self.filter(
            buffer,
            own,
            u_desired,
            u_max,
            sensing.others().map(|(_, n)| n),
        );
        if !qp.feasible {
            self.failures.fetch_add(1, Ordering::Relaxed);
        }
        let u_desired = u_desired.clamp(-u_max, u_max);
        Ok(Steer {
            u: qp.u,
            u_desired,
            follows_desired: (qp.u - u_desired).abs() <= 1e-12,
            gammas: None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unconstrained_flies_the_saturated_desire() {
        let qp = solve_turn_qp(3.0, 1.0, &[]);
        assert_eq!(qp.u, 1.0);
        assert!(qp.feasible);
    }

    #[test]
    fn a_single_upper_bound_clamps() {
        let c = [TurnConstraint { a: 2.0, b: 0.5 }]; // u ≤ 0.25
        assert_eq!(solve_turn_qp(0.8, 1.0, &c).u, 0.25);
        assert_eq!(solve_turn_qp(-0.8, 1.0, &c).u, -0.8);
    }

    #[test]
    fn infeasible_pair_meets_in_the_middle() {
        // u ≤ −0.5 and u ≥ 0.5 with equal slopes: the least violation is at u = 0.
        let c = [
            TurnConstraint { a: 1.0, b: -0.5 },
            TurnConstraint { a: -1.0, b: -0.5 },
        ];
        let qp = solve_turn_qp(0.9, 1.0, &c);
        assert!(!qp.feasible);
        assert!(qp.u.abs() < 1e-12, "{qp:?}");
        assert!((qp.violation - 0.5).abs() < 1e-12);
    }

    #[test]
    fn a_hopeless_constraint_does_not_mask_the_others() {
        // 0·u ≤ −1 holds for no u; u ≤ −0.5 is still honoured.
        let c = [
            TurnConstraint { a: 0.0, b: -1.0 },
            TurnConstraint { a: 1.0, b: -0.5 },
        ];
        let qp = solve_turn_qp(0.8, 1.0, &c);
        assert!(!qp.feasible);
        assert_eq!(qp.u, -0.5);
        assert_eq!(qp.violation, 1.0);
    }

    #[test]
    fn head_on_pair_has_no_authority() {
        let own = VehicleState::at(0.0, 0.0);
        let other = VehicleState::at(4.0, 0.0).with_heading(core::f64::consts::PI);
        let n = Sensed::new(&other, 2.0);
        let c = barrier_constraint(&own, Vec2::from_angle(0.0), &n, 0.5, 1.0, 0.5);
        assert!(c.a.abs() < 1e-12);
        assert!(c.b < 0.0);
    }
}
