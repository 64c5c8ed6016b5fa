//! `deconflict-live`: options that extend the paper's law so that dense traffic gets home.
//! Every option's default is the paper's law ([`Live::PAPER`]); `docs/beyond-the-paper.md`
//! derives each one and states which of the paper's results survive it.
//!
//! ```text
//! Definition 2 with a horizon τ:  min_{0<t≤τ} ‖r − v t‖ < d_sep            (10), truncated
//!   ⇔ v = v_i − v_j ∈ ⋃_{0<t≤τ} disc(r/t, d_sep/t)  (the cone of Fig. 1 cut by the cap disc)
//! horizon for a conflict first seen at the cap to be resolved (both turning at u_max the
//! same way, any speeds; derivation in docs/beyond-the-paper.md):   τ ≥ 1/u_max
//! near field (full cone kept):  ‖r‖ < d_sep + 2 (v_i + v_j)/u_max
//! shared rotation sense: leave clockwise unless the anticlockwise exit is shorter by > b
//! margin: cones widened by δ on both sides, never left across a true cone
//! ```
//!
//! This module computes the cones; [`Controller`](crate::Controller) unites them and picks the
//! exit when [`Params::live`](crate::Params::live) is not [`Live::PAPER`].

use core::f64::consts::{PI, TAU};

use crate::cone::heading_cone;
use crate::error::{check, Error};
use crate::geometry::{wrap_to_tau, HeadingArc, Vec2};
use crate::sensing::Sensed;
use crate::state::VehicleState;
use crate::union::{UnitedArc, TIE_TOLERANCE};

/// How a vehicle in conflict chooses the side by which it leaves its united cone.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Exit {
    /// The paper's rule: the nearer edge, ties to the left (Sec. IV; see `gammas_of_arcs`).
    Nearest,
    /// A rotation sense shared by every vehicle, like the maritime rule that both vessels
    /// alter course to starboard: leave clockwise (turn right) unless the anticlockwise exit
    /// is shorter by more than `bias` rad. Two vehicles of a pair that leave in the same sense
    /// rotate their relative velocity at the sum of their turn rates (eq. (36): like signs of
    /// u_i and u_j maximise dγ/dt); opposite senses cancel and they turn into each other.
    /// Range: 0 ≤ `bias` < π.
    SharedSense {
        /// How much longer (rad) the clockwise exit may be before the vehicle goes left.
        bias: f64,
    },
    /// The sense of the most urgent conflict, which both vehicles of that pair compute alike
    /// (any speeds): the pair's β = ∠(v_i − v_j) − ∠r_ij (eq. (12)) is the same seen from
    /// either vehicle, and so is its time to entry. Leave anticlockwise (left) if β > b/4 —
    /// the side eq. (25) assigns to β ≥ 0, rotating the relative velocity away from r —
    /// else clockwise, the shared convention near a tie. With equal speeds and one neighbour
    /// this is [`Exit::SharedSense`] with the same `bias` (the heading cone is the velocity
    /// cone doubled, so its exits differ by 4β). Range: 0 ≤ `bias` < π.
    PairSense {
        /// The tie band, rad in heading space: |β| ≤ bias/4 goes right.
        bias: f64,
    },
}

impl Exit {
    /// Its name in scenario and campaign files and in `metrics.json`: "nearest",
    /// "shared-sense" or "pair-sense".
    pub fn name(&self) -> &'static str {
        match self {
            Exit::Nearest => "nearest",
            Exit::SharedSense { .. } => "shared-sense",
            Exit::PairSense { .. } => "pair-sense",
        }
    }

    /// The tie bias b of the shared or pair sense, rad; `None` for the nearest exit.
    pub fn bias(&self) -> Option<f64> {
        match *self {
            Exit::Nearest => None,
            Exit::SharedSense { bias } | Exit::PairSense { bias } => Some(bias),
        }
    }
}

/// The extension's options. [`Live::PAPER`] (the `Default`) is the paper's law exactly, bit
/// for bit; [`Live::recommended`] is the `deconflict-live` method.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Live {
    /// τ: look-ahead of Definition 2, s. A heading conflicts only if the pair, flying straight,
    /// comes closer than d_sep within τ. `None` (default): the paper's infinite horizon.
    /// Range: > 0; at least 1/u_max for the two-vehicle guarantee.
    pub horizon: Option<f64>,
    /// Keep the full (infinite-horizon) cone of neighbours within turning reach,
    /// ‖r‖ < d_sep + 2(v_i + v_j)/u_max, when a horizon is set. Default `false`.
    pub near_field: bool,
    /// How a vehicle in conflict picks its exit. Default [`Exit::Nearest`] (the paper's).
    pub exit: Exit,
    /// δ: margin, rad. The controller works on the cones widened by δ on both sides: F's band
    /// starts δ before a true edge, a vehicle in conflict overshoots the edge by δ, and free
    /// gaps narrower than 2δ, in which a vehicle can be pinned, count as cones. A heading in
    /// a margin but in no true cone leaves by the side away from the true cone — never across
    /// one; between true cones on both sides it keeps the paper's F on the true cones.
    /// Default 0. Range: 0 ≤ δ < π.
    pub widening: f64,
}

impl Default for Live {
    fn default() -> Self {
        Live::PAPER
    }
}

impl Live {
    /// No extension: the paper's law.
    pub const PAPER: Live = Live {
        horizon: None,
        near_field: false,
        exit: Exit::Nearest,
        widening: 0.0,
    };

    /// The `deconflict-live` method for a turn-rate limit `u_max` and band width `epsilon`
    /// (see `docs/beyond-the-paper.md`): horizon τ = 2π/u_max (the time of a full turn, twice
    /// the time it takes to reverse the heading, well above the 1/u_max the two-vehicle
    /// argument needs), no near field, the shared sense with bias ½ rad, widening δ = ε.
    /// With u_max = 0 no horizon is set (no turn can resolve anything in finite time).
    pub fn recommended(u_max: f64, epsilon: f64) -> Live {
        Live {
            horizon: (u_max > 0.0).then(|| TAU / u_max),
            near_field: false,
            exit: Exit::SharedSense { bias: 0.5 },
            widening: epsilon,
        }
    }

    /// `true` when these options are the paper's law.
    pub fn is_paper(&self) -> bool {
        *self == Live::PAPER
    }

    /// Checks every field: horizon finite and > 0, 0 ≤ bias < π, 0 ≤ widening < π.
    pub fn validate(&self) -> Result<(), Error> {
        if let Some(tau) = self.horizon {
            check("horizon", tau, |t| t > 0.0, "horizon > 0")?;
        }
        if let Some(bias) = self.exit.bias() {
            check("bias", bias, |b| (0.0..PI).contains(&b), "0 <= bias < pi")?;
        }
        check(
            "widening",
            self.widening,
            |w| (0.0..PI).contains(&w),
            "0 <= widening < pi",
        )?;
        Ok(())
    }
}

/// `true` when `r(t) = r − v t` comes closer than `d_sep` for some 0 < t ≤ `horizon`, with
/// ‖r‖ ≥ d_sep (Definition 2 truncated at τ). Boundary: v = 0 or an opening pair is no
/// conflict; the closest approach is taken at t = clamp(r·v/‖v‖², 0, τ).
pub fn conflict_within(r: Vec2, v: Vec2, d_sep: f64, horizon: f64) -> bool {
    let vv = v.length_squared();
    if vv == 0.0 {
        return false;
    }
    let t = (r.dot(v) / vv).min(horizon);
    if t <= 0.0 {
        return false;
    }
    (r - v * t).length_squared() < d_sep * d_sep
}

/// Most boundary candidates of one truncated cone: the edges of up to four arcs of the
/// infinite cone, two crossings of the cap circle, and the wrap-around repeat.
const MAX_CANDIDATES: usize = 12;

/// The arcs of `other`'s cone as the options `live` see it, pushed into `out` (absolute
/// headings): the paper's cone ([`heading_cone`]), truncated at the horizon unless the pair
/// is inside d_sep or in the near field. The margin is not applied here: the controller
/// widens these true arcs itself ([`widened`]) and keeps both, because a heading in a margin
/// alone must leave away from the true cone (see [`Live::widening`]).
///
/// The truncated cone is exact: its boundary headings are among the infinite cone's edges
/// and the headings at which the relative velocity crosses the cap circle
/// ‖r − v τ‖ = d_sep; each interval between consecutive candidates is classified by
/// [`conflict_within`] at its midpoint (as `heading_cone` does for unequal speeds).
///
/// # Runtime
/// O(1): a pair that cannot come within d_sep in τ whatever the headings
/// (‖r‖ − d_sep ≥ (v_i + v_j) τ) costs a square root; others up to about a dozen
/// trigonometric calls.
pub fn cone(
    own: &VehicleState,
    other: &VehicleState,
    d_sep: f64,
    u_max: f64,
    live: &Live,
    out: &mut impl FnMut(HeadingArc),
) {
    let r = other.position - own.position;
    let dist = r.length();
    let reach = own.speed + other.speed;
    let truncate_at = live.horizon.filter(|_| dist >= d_sep).filter(|_| {
        // The near field keeps the paper's cone: within d_sep + 2(v_i + v_j)/u_max both
        // vehicles can reach each other within half a turn.
        !(live.near_field && (u_max <= 0.0 || dist < d_sep + 2.0 * reach / u_max))
    });
    if let Some(tau) = truncate_at {
        if dist - d_sep >= reach * tau {
            return;
        }
    }
    let cone = heading_cone(own, other, d_sep);
    if cone.is_empty() {
        return;
    }
    let Some(tau) = truncate_at else {
        for &arc in cone.arcs() {
            out(arc);
        }
        return;
    };

    let mut candidates = [0.0; MAX_CANDIDATES];
    let mut len = 0;
    for arc in cone.arcs() {
        for edge in [arc.lo, arc.hi()] {
            candidates[len] = wrap_to_tau(edge);
            len += 1;
        }
    }
    // Cap crossings: ‖v_i τ e(ψ) − (r + v_j τ)‖ = d_sep, a circle–circle intersection.
    let centre = r + other.velocity() * tau;
    let radius = own.speed * tau;
    let c = centre.length();
    if radius > 0.0 && c > 0.0 {
        let cos_phi = (radius * radius + c * c - d_sep * d_sep) / (2.0 * radius * c);
        if cos_phi.abs() <= 1.0 {
            let phi = cos_phi.acos();
            let base = centre.angle();
            for psi in [base - phi, base + phi] {
                candidates[len] = wrap_to_tau(psi);
                len += 1;
            }
        }
    }
    let candidates = &mut candidates[..len];
    candidates.sort_unstable_by(f64::total_cmp);
    let other_velocity = other.velocity();
    let conflicting = |psi: f64| {
        let v = Vec2::from_angle(psi) * own.speed - other_velocity;
        conflict_within(r, v, d_sep, tau)
    };
    // Walk the intervals between consecutive candidates (the last wraps to the first),
    // joining consecutive conflicting ones into arcs.
    let n = candidates.len();
    let mut open: Option<(f64, f64)> = None; // (lo, hi) of the arc being grown
    let mut first_arc: Option<(f64, f64)> = None;
    for k in 0..n {
        let lo = candidates[k];
        let hi = if k + 1 < n {
            candidates[k + 1]
        } else {
            candidates[0] + TAU
        };
        if hi <= lo {
            continue;
        }
        if conflicting(0.5 * (lo + hi)) {
            open = Some(match open {
                Some((start, _)) => (start, hi),
                None => (lo, hi),
            });
        } else if let Some(arc) = open.take() {
            if first_arc.is_none() && arc.0 == candidates[0] {
                first_arc = Some(arc);
            } else {
                out(arc_of(arc));
            }
        }
    }
    match (open, first_arc) {
        // The arc open at the end continues into the one that started at the first candidate.
        (Some((start, _)), Some((_, end))) => out(arc_of((start, end + TAU))),
        (Some(arc), None) => out(arc_of(arc)),
        (None, Some(arc)) => out(arc_of(arc)),
        (None, None) => {}
    }
}

/// `arc` grown by `delta` rad on both sides (the whole circle once it covers it).
pub fn widened(arc: HeadingArc, delta: f64) -> HeadingArc {
    let width = arc.width + 2.0 * delta;
    if width >= TAU {
        HeadingArc {
            lo: 0.0,
            width: TAU,
        }
    } else {
        HeadingArc {
            lo: wrap_to_tau(arc.lo - delta),
            width,
        }
    }
}

fn arc_of((lo, hi): (f64, f64)) -> HeadingArc {
    let width = (hi - lo).min(TAU);
    HeadingArc {
        lo: wrap_to_tau(lo),
        width,
    }
}

/// Whether a vehicle inside the last of `united` (the arc that contains the own heading,
/// offset 2π, as `gammas_of_arcs` leaves it) leaves it to the left under `exit`.
pub(crate) fn exits_left(united: &[UnitedArc], exit: Exit) -> bool {
    let last = united[united.len() - 1];
    let exit_left = last.end - TAU;
    let exit_right = TAU - last.start;
    match exit {
        Exit::Nearest => exit_left <= exit_right + TIE_TOLERANCE,
        // For the pair sense the caller decides from the most urgent pair (`pair_sense_left`);
        // a vehicle with no entering pair (only possible through rounding) takes the shared
        // convention.
        Exit::SharedSense { bias } | Exit::PairSense { bias } => exit_right > exit_left + bias,
    }
}

/// Time until `r(t) = r − v t` enters the d_sep disc (0 if already inside and closing), or
/// `None` if it never does.
fn entry_time(r: Vec2, v: Vec2, d_sep: f64) -> Option<f64> {
    let rv = r.dot(v);
    if rv <= 0.0 {
        return None;
    }
    let rr = r.length_squared();
    if rr < d_sep * d_sep {
        return Some(0.0);
    }
    let vv = v.length_squared();
    let disc = rv * rv - vv * (rr - d_sep * d_sep);
    (disc > 0.0).then(|| (rv - disc.sqrt()) / vv)
}

/// [`Exit::PairSense`]: whether `own` leaves to the left, from the pair among `sensed` whose
/// straight-line entry into d_sep comes first (ties: the lower index). `None` if no pair is
/// entering.
pub(crate) fn pair_sense_left(
    own: &VehicleState,
    sensed: &[(Sensed, usize)],
    bias: f64,
) -> Option<bool> {
    let own_velocity = own.velocity();
    let mut best: Option<(f64, Vec2, Vec2)> = None;
    for (other, _) in sensed {
        let r = other.position - own.position;
        let v = own_velocity - other.velocity();
        if let Some(t) = entry_time(r, v, other.d_sep) {
            if best.is_none_or(|(b, _, _)| t < b) {
                best = Some((t, r, v));
            }
        }
    }
    let (_, r, v) = best?;
    // β = ∠v − ∠r, from the cross and dot products (no wrap needed).
    let beta = r.cross(v).atan2(r.dot(v));
    Some(beta > 0.25 * bias)
}
