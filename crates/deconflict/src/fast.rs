//! The hot path of one control step: cones, union and γ± without per-pair trigonometry.
//!
//! ```text
//! u± = r̂ cos α ± r̂⊥ sin α,  cos α = √(‖r‖² − d²)/‖r‖, sin α = d/‖r‖   edge rays of Fig. 1
//! edge of eq. (21) valid  ⇔  u± · e(ψ_j) < 0              (eq. (22), corrected: see cone.rs)
//! e(ψ±) = −(u±)² · conj(e(ψ_j))                            eq. (21) in complex numbers:
//!                                                          e(π − ψ_j + 2θ) = −e(θ)² e(−ψ_j)
//! e(ψ±) = e(ψ_j)                                           eq. (23), edge invalid
//! ```
//! Headings are kept as unit vectors relative to the own heading (multiplied by
//! conj(e(ψ_i))) and ordered by a *pseudo-angle* P: [0, 2π) → [0, 4) — monotone in the angle,
//! exact at the quarter turns, computed with one division. The union runs on pseudo-angles;
//! only the two edges that set γ± are turned into radians (two `atan2` per vehicle instead of
//! an `atan2`, an `asin` and a `sin_cos` per pair). The radian implementation
//! ([`heading_cone`](crate::heading_cone), [`united_gammas`](crate::united_gammas)) stays the
//! reference; the property tests hold both to Definition 2.
//!
//! Each arc is also classified *large* (width ≥ π) or small from its geometry, not from its
//! pseudo-angles, so that rounding can never turn a sliver into a near-full circle or back:
//! the pseudo-width of a small arc is < 2 and of a large one ≥ 2 (P(θ + π) = P(θ) + 2), and
//! the classification only matters far from width π (see `FastArc::new`).

use core::f64::consts::{PI, TAU};

use crate::cone::heading_cone;
use crate::geometry::{HeadingArc, Vec2};
use crate::state::VehicleState;
use crate::union::{Gammas, Situation, TaggedArc, Turn, UnitedArc, MERGE_TOLERANCE, TIE_TOLERANCE};

/// A sensed vehicle as the hot path wants it: velocity precomputed (`speed · e(heading)`),
/// so that a simulator computes each vehicle's `sin_cos` once per step, not once per pair.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Neighbour {
    /// Position r_j, units.
    pub position: Vec2,
    /// Velocity v_j = v e(ψ_j) (eq. (4)); must agree with `speed` and `heading`.
    pub velocity: Vec2,
    /// Speed v_j ≥ 0, units/s.
    pub speed: f64,
    /// Heading ψ_j, rad.
    pub heading: f64,
    /// Separation to keep from it, > 0.
    pub d_sep: f64,
}

impl Neighbour {
    /// From a state (computes the velocity).
    pub fn from_state(state: &VehicleState, d_sep: f64) -> Self {
        Neighbour {
            position: state.position,
            velocity: state.velocity(),
            speed: state.speed,
            heading: state.heading,
            d_sep,
        }
    }

    /// The state it describes.
    pub fn state(&self) -> VehicleState {
        VehicleState {
            position: self.position,
            heading: self.heading,
            speed: self.speed,
        }
    }
}

/// Pseudo-angle of a non-zero vector: monotone in its angle, [0, 4), P = k at k quarter
/// turns (P(θ + π) = P(θ) + 2). Zero maps to 1.
///
/// `1 − x/(|x|+|y|)` on the upper half plane and `3 + x/(|x|+|y|)` on the lower one: one
/// division and one select, no unpredictable branches.
#[inline]
pub(crate) fn pseudo_angle(v: Vec2) -> f64 {
    let s = v.x.abs() + v.y.abs();
    let t = if s > 0.0 { v.x / s } else { 0.0 };
    if v.y >= 0.0 {
        1.0 - t
    } else {
        3.0 + t
    }
}

/// Counter-clockwise angle of `v` from +x, in [0, 2π).
#[inline]
fn ccw(v: Vec2) -> f64 {
    let a = v.y.atan2(v.x);
    if a < 0.0 {
        a + TAU
    } else {
        a.abs() // folds −0.0 to 0.0
    }
}

/// Clockwise angle from +x to `v`, in [0, 2π).
#[inline]
fn cw(v: Vec2) -> f64 {
    let a = -v.y.atan2(v.x);
    if a < 0.0 {
        a + TAU
    } else {
        a.abs()
    }
}

/// Complex product a·b.
#[inline]
fn mul(a: Vec2, b: Vec2) -> Vec2 {
    Vec2::new(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x)
}

/// Complex product a·conj(b).
#[inline]
fn mul_conj(a: Vec2, b: Vec2) -> Vec2 {
    Vec2::new(a.x * b.x + a.y * b.y, a.y * b.x - a.x * b.y)
}

/// One arc of one cone, relative to the own heading: pseudo-angles `start` ∈ [0, 4) and
/// `end` > `start` (end > 4: the arc contains the own heading), edge vectors, source.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FastArc {
    pub start: f64,
    pub end: f64,
    pub lo: Vec2,
    pub hi: Vec2,
    pub start_source: usize,
    pub end_source: usize,
}

impl FastArc {
    /// From relative edge vectors and the geometric size class.
    #[inline]
    fn new(lo: Vec2, hi: Vec2, large: bool, neighbour: usize) -> Option<Self> {
        let start = pseudo_angle(lo);
        let mut end = pseudo_angle(hi);
        if large {
            if end <= start {
                end += 4.0;
            }
        } else if end < start {
            // A small arc that wraps has start − end = 4 − (pseudo-width < 2) > 2; one that
            // rounding inverted has start − end ≈ 0. The threshold 1 sits far from both, and
            // from arcs of width ≈ π, whose size class rounding may get wrong.
            if start - end > 1.0 {
                end += 4.0;
            } else {
                // A sliver whose edges rounding put in the wrong order: no conflicting heading.
                return None;
            }
        } else if end == start {
            return None;
        }
        Some(FastArc {
            start,
            end,
            lo,
            hi,
            start_source: neighbour,
            end_source: neighbour,
        })
    }

    /// The arc in absolute radians (diagnostics).
    pub fn absolute(&self, own_heading: f64) -> HeadingArc {
        let lo = crate::geometry::wrap_to_tau(own_heading + ccw(self.lo));
        let width = if self.end - self.start >= 4.0 - MERGE_TOLERANCE {
            TAU
        } else {
            let w = ccw(self.hi) - ccw(self.lo);
            let w = if w <= 0.0 { w + TAU } else { w };
            if self.end - self.start < 2.0 && w > PI {
                // Small arc whose edges round to the same direction.
                0.0
            } else {
                w
            }
        };
        HeadingArc { lo, width }
    }

    /// The arc as radian offsets from the own heading (diagnostics).
    pub fn united(&self) -> UnitedArc {
        let start = ccw(self.lo);
        let width = self.absolute(0.0).width;
        UnitedArc {
            start,
            end: start + width,
            start_source: self.start_source,
            end_source: self.end_source,
        }
    }
}

/// Pushes the cone arcs of `other` seen from `own` (unit heading vector `own_dir`).
///
/// Equal speeds outside d_sep take the trigonometry-free path; every other case (unequal
/// speeds, static obstacles, inside d_sep, a stopped own vehicle) goes through the radian
/// reference [`heading_cone`] and converts its arcs.
#[inline]
pub(crate) fn push_cone(
    own: &VehicleState,
    own_dir: Vec2,
    other: &Neighbour,
    index: usize,
    arcs: &mut Vec<FastArc>,
) -> bool {
    let r = other.position - own.position;
    let d = other.d_sep;
    let dist_sq = r.length_squared();
    let d_sq = d * d;
    // Equal speeds: the trigonometry-free path. Edge vectors are left unnormalised (only
    // directions matter): u± = r·L ± r⊥·d has length ‖r‖², and the bounds on ‖r‖ and v keep
    // every product far from overflow and underflow.
    if own.speed == other.speed
        && own.speed >= 1e-100
        && dist_sq >= d_sq
        && dist_sq <= 1e60
        && d >= 1e-60
    {
        let tangent = ((dist_sq - d_sq).max(0.0)).sqrt();
        let r_perp = Vec2::new(-r.y, r.x);
        let up = r * tangent + r_perp * d;
        let um = r * tangent - r_perp * d;
        let e_j = other.velocity;
        let valid_up = up.dot(e_j) < 0.0;
        let valid_um = um.dot(e_j) < 0.0;
        if !valid_up && !valid_um {
            return false;
        }
        let edge = |u: Vec2| -mul_conj(mul(u, u), e_j);
        let hi = if valid_up { edge(up) } else { e_j };
        let lo = if valid_um { edge(um) } else { e_j };
        // Width ≥ π? Both edges valid: 4α ≥ π ⇔ sin α ≥ cos α ⇔ d ≥ L. One edge at ψ_j:
        // compare the valid ray with the centre −e_j of the reachable half circle.
        let large = match (valid_up, valid_um) {
            (true, true) => d >= tangent,
            (true, false) => (-e_j).cross(up) >= 0.0,
            _ => (-e_j).cross(um) <= 0.0,
        };
        let rel_lo = mul_conj(lo, own_dir);
        let rel_hi = mul_conj(hi, own_dir);
        if let Some(arc) = FastArc::new(rel_lo, rel_hi, large, index) {
            arcs.push(arc);
        }
        return dist_sq < d_sq;
    }
    let cone = heading_cone(own, &other.state(), d);
    for a in cone.arcs() {
        if a.width >= TAU {
            arcs.push(FastArc {
                start: 0.0,
                end: 4.0,
                lo: Vec2::new(1.0, 0.0),
                hi: Vec2::new(1.0, 0.0),
                start_source: index,
                end_source: index,
            });
            continue;
        }
        let rel = crate::geometry::wrap_to_tau(a.lo - own.heading);
        let lo = Vec2::from_angle(rel);
        let hi = Vec2::from_angle(rel + a.width);
        if let Some(arc) = FastArc::new(lo, hi, a.width >= PI, index) {
            arcs.push(arc);
        }
    }
    cone.inside_separation
}

/// Computes γ± of `cones` by the rules of [`united_gammas`](crate::united_gammas).
///
/// When no arc contains the own heading, the free gap around it is bounded by the smallest
/// start and the largest end, whatever the union looks like: γ± cost O(k) and no sort. The
/// union is built (into `arcs`, with `keys` as scratch) only in conflict, and on the rare
/// boundary cases where the merge tolerance or a full-circle arc could change the answer.
pub(crate) fn fast_gammas(
    cones: &[FastArc],
    keys: &mut Vec<u128>,
    arcs: &mut Vec<FastArc>,
) -> Gammas {
    arcs.clear();
    if cones.is_empty() {
        return Gammas {
            gamma_plus: PI,
            gamma_minus: PI,
            situation: Situation::Clear,
            plus_source: None,
            minus_source: None,
        };
    }
    let (mut first, mut last) = (&cones[0], &cones[0]);
    let mut simple = true;
    for a in cones {
        // Containing the heading, or (nearly) the whole circle: needs the union.
        simple &= a.end <= 4.0 && a.end - a.start < 4.0 - MERGE_TOLERANCE;
        if a.start < first.start {
            first = a;
        }
        if a.end > last.end {
            last = a;
        }
    }
    // A gap around the heading narrower than the merge tolerance is united away.
    if simple && first.start + 4.0 > last.end + MERGE_TOLERANCE {
        return Gammas {
            gamma_plus: cw(last.hi),
            gamma_minus: ccw(first.lo),
            situation: Situation::Free,
            plus_source: Some(last.end_source),
            minus_source: Some(first.start_source),
        };
    }
    unite(cones, keys, arcs);
    gammas_of_united(arcs)
}

/// Unites `cones` into disjoint `arcs` in increasing start (the one containing the own
/// heading, if any, last). `keys` is scratch space.
///
/// The arcs are ordered by sorting integer keys (start's bits, then position in `cones`):
/// starts are non-negative, so their IEEE bits order like the values, and integer keys sort
/// several times faster than the 56-byte arcs with a float comparator. Ties in start keep
/// the input order, i.e. sensed-vehicle order, as the reference's tie-break by source does.
pub(crate) fn unite(cones: &[FastArc], keys: &mut Vec<u128>, arcs: &mut Vec<FastArc>) {
    arcs.clear();
    keys.clear();
    keys.extend(
        cones
            .iter()
            .enumerate()
            .map(|(i, a)| (u128::from(a.start.to_bits()) << 64) | i as u128),
    );
    keys.sort_unstable();
    for &key in keys.iter() {
        let arc = cones[key as u64 as usize];
        match arcs.last_mut() {
            Some(last) if arc.start <= last.end + MERGE_TOLERANCE => {
                if arc.end > last.end {
                    last.end = arc.end;
                    last.hi = arc.hi;
                    last.end_source = arc.end_source;
                }
            }
            _ => arcs.push(arc),
        }
    }
    let mut swallowed = 0;
    while swallowed + 1 < arcs.len() {
        let first = arcs[swallowed];
        let last = arcs.len() - 1;
        if first.start + 4.0 > arcs[last].end + MERGE_TOLERANCE {
            break;
        }
        if first.end + 4.0 > arcs[last].end {
            arcs[last].end = first.end + 4.0;
            arcs[last].hi = first.hi;
            arcs[last].end_source = first.end_source;
        }
        swallowed += 1;
    }
    arcs.drain(..swallowed);
}

/// γ± from united arcs (non-empty), by the rules of [`united_gammas`](crate::united_gammas).
fn gammas_of_united(arcs: &[FastArc]) -> Gammas {
    let last = arcs[arcs.len() - 1];
    if last.end - last.start >= 4.0 - MERGE_TOLERANCE {
        return Gammas {
            gamma_plus: -PI,
            gamma_minus: PI,
            situation: Situation::Surrounded,
            plus_source: Some(last.end_source),
            minus_source: Some(last.start_source),
        };
    }
    let first = arcs[0];
    if last.end <= 4.0 {
        return Gammas {
            gamma_plus: cw(last.hi),
            gamma_minus: ccw(first.lo),
            situation: Situation::Free,
            plus_source: Some(last.end_source),
            minus_source: Some(first.start_source),
        };
    }
    let exit_left = ccw(last.hi);
    let exit_right = cw(last.lo);
    let single = arcs.len() == 1;
    if exit_left <= exit_right + TIE_TOLERANCE {
        let (gap_end, source) = if single {
            (ccw(last.lo), last.start_source)
        } else {
            (ccw(first.lo), first.start_source)
        };
        Gammas {
            gamma_plus: -exit_left,
            gamma_minus: gap_end,
            situation: Situation::Conflict { exit: Turn::Left },
            plus_source: Some(last.end_source),
            minus_source: Some(source),
        }
    } else {
        let previous = if single { last } else { arcs[arcs.len() - 2] };
        Gammas {
            gamma_plus: cw(previous.hi),
            gamma_minus: -exit_right,
            situation: Situation::Conflict { exit: Turn::Right },
            plus_source: Some(previous.end_source),
            minus_source: Some(last.start_source),
        }
    }
}

/// Tags a fast arc in absolute radians (diagnostics).
pub(crate) fn tagged(arc: &FastArc, own_heading: f64) -> TaggedArc {
    TaggedArc {
        arc: arc.absolute(own_heading),
        neighbour: arc.start_source,
    }
}
