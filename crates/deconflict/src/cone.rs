//! Collision cones in heading space, eqs. (21)–(23), for any speeds v_i, v_j ≥ 0.
//!
//! ```text
//! ψ± = π − ψ_j + 2(∠r ± α)                                                  (21)
//! for |∠r ± α − ψ_j| < π/2   (as printed)                                   (22)
//! ψ± = ψ_j otherwise                                                        (23)
//! ```
//! The ground truth is Definition 2: heading ψ_i is in the cone iff, both flying straight,
//! min_{t>0} ‖r(t)‖ < d_sep. Checked against it, **the printed inequality (22) is reversed**:
//! with equal speeds, v_i − v_j = 2v cos(θ − ψ_j)·e(θ + π) at ψ_i = π − ψ_j + 2θ, so the
//! velocity-space edge direction θ = ∠r ± α is reached (with the right sense, i.e. eq. (21)
//! applies) iff cos(θ − ψ_j) < 0, that is |∠r ± α − ψ_j| **>** π/2 (angle wrapped to (−π, π]).
//! Otherwise that edge of the heading cone is ψ_j itself, eq. (23), where v_i − v_j = 0.
//!
//! Equal speeds use that closed form: the relative-velocity direction sweeps the open half
//! circle (ψ_j + π/2, ψ_j + 3π/2) as ψ_i goes once round, so the heading cone is the image of
//! (∠r − α, ∠r + α) ∩ (ψ_j + π/2, ψ_j + 3π/2) under θ ↦ π − ψ_j + 2θ: one arc or none, of
//! width at most 2π.
//!
//! Unequal speeds (the paper's "heterogeneous" future work) and v_j = 0 (a static obstacle):
//! v_i − v_j traces a circle of radius v_i centred at −v_j e(ψ_j), which can cross each edge
//! ray of the velocity cone twice, so the heading cone has up to two arcs (when v_j > v_i),
//! or is every heading (a faster vehicle bearing down on a slower one). The crossings solve
//! sin(ψ_i − θ) = (v_j/v_i) sin(ψ_j − θ) for θ = ∠r ± α in closed form; each interval
//! between consecutive crossings is then classified by evaluating Definition 2 at its midpoint.
//!
//! **Inside d_sep** (‖r‖ < d_sep: a collision, so Definition 2 says "no conflict") the cone is
//! extended, not dropped: every *closing* heading (r·(v_i − v_j) > 0) counts as conflicting,
//! the limit α → π/2 of eq. (13). The vehicle is thereby pushed to open the distance. For
//! coincident vehicles (r = 0) no heading closes and the cone is empty.

use core::f64::consts::{FRAC_PI_2, PI, TAU};

use crate::geometry::{wrap_to_pi, wrap_to_tau, HeadingArc, Vec2};
use crate::pair::Relative;
use crate::state::VehicleState;

/// Most arcs one pair's cone is split into. Two is the geometric maximum; the spare room
/// absorbs splits at nearly coincident crossings under rounding.
const MAX_ARCS: usize = 4;

/// The heading-space collision cone of one sensed vehicle: the headings of the own vehicle
/// that would put it in conflict (Definition 2), as disjoint open arcs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cone {
    arcs: [HeadingArc; MAX_ARCS],
    len: usize,
    /// Every heading conflicts. The single arc (lo 0, width 2π) cannot say so by itself: an
    /// open arc of width 2π leaves out its `lo`, which here is heading 0.
    every_heading: bool,
    /// The pair is already closer than d_sep; the cone is the closing-heading extension
    /// documented in the module docs.
    pub inside_separation: bool,
}

impl Cone {
    const EMPTY_ARC: HeadingArc = HeadingArc {
        lo: 0.0,
        width: 0.0,
    };

    fn empty(inside_separation: bool) -> Self {
        Cone {
            arcs: [Self::EMPTY_ARC; MAX_ARCS],
            len: 0,
            every_heading: false,
            inside_separation,
        }
    }

    /// The whole circle: arc (0, 2π), and `contains` is `true` for heading 0 as well.
    fn push_every_heading(&mut self) {
        self.push(HeadingArc {
            lo: 0.0,
            width: TAU,
        });
        self.every_heading = true;
    }

    fn push(&mut self, arc: HeadingArc) {
        if self.len < MAX_ARCS {
            self.arcs[self.len] = arc;
            self.len += 1;
        }
    }

    /// The disjoint arcs, in increasing `lo`. Empty when no heading conflicts.
    pub fn arcs(&self) -> &[HeadingArc] {
        &self.arcs[..self.len]
    }

    /// `true` when no heading of the own vehicle conflicts with this one.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// `true` when heading `psi` is inside the cone (strictly; edges are conflict-free).
    /// When every heading conflicts, `true` for every `psi`.
    pub fn contains(&self, psi: f64) -> bool {
        self.every_heading || self.arcs().iter().any(|a| a.contains(psi))
    }
}

/// The heading cone of `other` as seen from `own`, eqs. (21)–(23) generalised to any speeds;
/// see the module docs for the cases and the correction to eq. (22).
///
/// Boundary behaviour: zero relative velocity for every heading (both speeds 0) or coincident
/// vehicles give an empty cone; `own.speed == 0` gives every heading or none (turning does not
/// change a stopped vehicle's relative velocity).
///
/// # Runtime
/// O(1): two trigonometric calls with equal speeds, up to eight otherwise.
pub fn heading_cone(own: &VehicleState, other: &VehicleState, d_sep: f64) -> Cone {
    let r = other.position - own.position;
    let dist_sq = r.length_squared();
    let inside = dist_sq < d_sep * d_sep;
    let mut cone = Cone::empty(inside);
    if dist_sq == 0.0 {
        return cone;
    }
    let other_velocity = other.velocity();
    let conflicting = |w: Vec2| {
        if inside {
            r.dot(w) > 0.0
        } else {
            Relative {
                position: r,
                velocity: w,
            }
            .is_conflict(d_sep)
        }
    };

    if own.speed == 0.0 {
        // Turning does not change a stopped vehicle's relative velocity: all headings or none.
        if conflicting(-other_velocity) {
            cone.push_every_heading();
        }
        return cone;
    }

    let dist = dist_sq.sqrt();
    let alpha = if inside {
        FRAC_PI_2
    } else {
        (d_sep / dist).min(1.0).asin()
    };

    if own.speed == other.speed {
        // Equal speeds, eqs. (21)–(23) with (22) corrected (module docs). δ is the cone axis ∠r
        // measured from the centre ψ_j + π of the reachable half circle of directions.
        let delta = wrap_to_pi(r.angle() - other.heading - PI);
        let lo = (delta - alpha).max(-FRAC_PI_2);
        let hi = (delta + alpha).min(FRAC_PI_2);
        if hi > lo {
            cone.push(HeadingArc {
                lo: wrap_to_tau(other.heading + PI + 2.0 * lo),
                width: (2.0 * (hi - lo)).min(TAU),
            });
        }
        return cone;
    }

    // Unequal speeds: crossings of the velocity circle with the two edge rays θ = ∠r ± α.
    let ratio = other.speed / own.speed;
    let other_dir = Vec2::from_angle(other.heading);
    let r_hat = r * (1.0 / dist);
    let (sin_a, cos_a) = alpha.sin_cos();
    let mut crossings = [0.0f64; 4];
    let mut count = 0;
    for edge in [
        r_hat.rotate_by(cos_a, sin_a),
        r_hat.rotate_by(cos_a, -sin_a),
    ] {
        // sin(ψ_i − θ) = (v_j / v_i) sin(ψ_j − θ): w = v_i e(ψ_i) − v_j e(ψ_j) ∥ e(θ).
        let q = ratio * edge.cross(other_dir);
        if q.abs() <= 1.0 {
            let theta = edge.angle();
            let s = q.asin();
            crossings[count] = wrap_to_tau(theta + s);
            crossings[count + 1] = wrap_to_tau(theta + PI - s);
            count += 2;
        }
    }
    let crossings = &mut crossings[..count];
    crossings.sort_unstable_by(f64::total_cmp);

    let conflicting_at = |psi: f64| conflicting(Vec2::from_angle(psi) * own.speed - other_velocity);
    if crossings.is_empty() {
        if conflicting_at(0.0) {
            cone.push_every_heading();
        }
        return cone;
    }

    // Classify each interval between consecutive crossings by its midpoint; join neighbours.
    let n = crossings.len();
    let mut inside_flags = [false; 4];
    for i in 0..n {
        let start = crossings[i];
        let end = if i + 1 < n {
            crossings[i + 1]
        } else {
            crossings[0] + TAU
        };
        inside_flags[i] = end > start && conflicting_at(0.5 * (start + end));
    }
    if inside_flags[..n].iter().all(|&f| f) {
        cone.push_every_heading();
        return cone;
    }
    // Walk once round starting after an outside interval, so that a run of inside intervals
    // never straddles the walk's start and the final (outside) interval closes the last run.
    let first_out = inside_flags[..n].iter().position(|&f| !f).unwrap_or(0);
    let mut run_start: Option<f64> = None;
    for step in 1..=n {
        let i = (first_out + step) % n;
        let start = crossings[i] + if i <= first_out { TAU } else { 0.0 };
        if inside_flags[i] {
            run_start.get_or_insert(start);
        } else if let Some(lo) = run_start.take() {
            push_span(&mut cone, lo, start);
        }
    }
    sort_arcs(&mut cone);
    cone
}

fn push_span(cone: &mut Cone, lo: f64, hi: f64) {
    if hi > lo {
        cone.push(HeadingArc {
            lo: wrap_to_tau(lo),
            width: (hi - lo).min(TAU),
        });
    }
}

fn sort_arcs(cone: &mut Cone) {
    let len = cone.len;
    cone.arcs[..len].sort_unstable_by(|a, b| a.lo.total_cmp(&b.lo));
}
