//! Cone union and the γ± metrics, eqs. (24), (25) and (29).
//!
//! ```text
//! γ_ij^± ≡ ±ψ_i ∓ ψ^±                                                        (24)
//! γ_i^+ = min_j { γ_ij^+ | β_ij ≥ 0 },   γ_i^- = min_j { γ_ij^- | β_ij < 0 }  (25)
//! γ_i^+ + γ_i^- ≥ 0                      after uniting overlapping cones     (29)
//! ```
//! What is implemented, and why it departs from the letter of eq. (25):
//! * All cones are first united into disjoint arcs (Sec. IV, "all overlapping cones must be
//!   united"), for every call — not only in conflict — so that one rule covers both cases.
//! * **Conflict-free:** γ⁺ is the most the vehicle can turn right (clockwise) and γ⁻ the most
//!   it can turn left before entering *any* cone (Fig. 2's caption), i.e. the two ends of the
//!   free gap containing ψ_i. Eq. (25)'s β-sign selection would keep only one side of each
//!   neighbour's cone; with equal speeds a cone's near edge can be ψ_j itself (eq. (23)), and
//!   that selection would then let the vehicle turn into the cone. Taking the gap instead is
//!   what the proof of Theorem 1 needs (every edge adjacent to ψ_i is guarded by (38)).
//! * **In conflict** (ψ_i inside a united arc) the vehicle leaves by the nearer edge, "the
//!   nearest conflict-free heading in a global sense" (Sec. IV). That side's γ is minus the
//!   turn to that edge; the other side's γ is the turn to the far end of the free gap beyond
//!   it, so γ⁺ + γ⁻ is that gap's width ≥ 0 — eq. (29) holds by construction.
//! * **Ties** between the two exits (|left − right| ≤ [`TIE_TOLERANCE`]) go left, as eq. (25)
//!   sends β = 0 to γ⁺ and as eq. (42) favours left: the paper's symmetric scenario then
//!   stays symmetric despite rounding differences between vehicles.
//! * **No cones:** γ± = π (Sec. IV: "any γ which does not exist can be replaced by π").
//! * **Every heading in a cone** (surrounded; possible with unequal speeds, or inside d_sep):
//!   no conflict-free heading exists; γ⁺ = −π, γ⁻ = π, so F turns left at u_max (the same
//!   deterministic tie-break) until a gap opens.

use core::f64::consts::{PI, TAU};

use crate::cone::heading_cone;
use crate::geometry::{wrap_to_tau, HeadingArc};
use crate::sensing::Sensed;
use crate::state::VehicleState;

/// Exits whose turning angles differ by at most this (rad) count as a tie and go left.
/// Far above the ~1e−15 rad rounding of the cone edges, far below any physical turn.
pub const TIE_TOLERANCE: f64 = 1e-9;

/// Arcs closer than this (rad) are united: a free gap narrower than rounding is no gap.
pub const MERGE_TOLERANCE: f64 = 1e-12;

/// One arc of one sensed vehicle's cone (absolute headings), tagged with that vehicle.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TaggedArc {
    /// The conflicting headings.
    pub arc: HeadingArc,
    /// Position of the sensed vehicle in the control call's input.
    pub neighbour: usize,
}

/// A united cone, in offsets counter-clockwise from the own heading: (start, end) with
/// start in [0, 2π) and end > start (end > 2π means the own heading is inside it).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct UnitedArc {
    /// Left turn from the own heading to the arc's clockwise edge (its ψ⁻), rad.
    pub start: f64,
    /// Left turn to the arc's counter-clockwise edge (its ψ⁺), rad.
    pub end: f64,
    /// Sensed vehicle whose cone supplies the clockwise edge.
    pub start_source: usize,
    /// Sensed vehicle whose cone supplies the counter-clockwise edge.
    pub end_source: usize,
}

/// Which way a vehicle in conflict leaves its united cone.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Turn {
    /// Counter-clockwise, through the cone's ψ⁺ edge (γ⁺ < 0).
    Left,
    /// Clockwise, through the cone's ψ⁻ edge (γ⁻ < 0).
    Right,
}

/// Where the vehicle's heading stands relative to the united cones.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Situation {
    /// No sensed vehicle has a cone: γ± = π.
    Clear,
    /// Conflict-free, between cones.
    Free,
    /// Inside a united cone, leaving by the nearer edge.
    Conflict {
        /// The chosen exit.
        exit: Turn,
    },
    /// Every heading is in some cone.
    Surrounded,
}

impl Situation {
    /// Short lower-case name for logs and files: clear, free, conflict-left, conflict-right,
    /// surrounded.
    pub fn name(&self) -> &'static str {
        match self {
            Situation::Clear => "clear",
            Situation::Free => "free",
            Situation::Conflict { exit: Turn::Left } => "conflict-left",
            Situation::Conflict { exit: Turn::Right } => "conflict-right",
            Situation::Surrounded => "surrounded",
        }
    }
}

/// The γ± metrics of one vehicle and where they came from.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Gammas {
    /// γ⁺ (rad): free right turn, or minus the left turn out of the cone.
    #[doc(alias = "gamma_i_plus")]
    pub gamma_plus: f64,
    /// γ⁻ (rad): free left turn, or minus the right turn out of the cone.
    #[doc(alias = "gamma_i_minus")]
    pub gamma_minus: f64,
    /// Case of the rule that set them.
    pub situation: Situation,
    /// Sensed vehicle whose cone edge set γ⁺, if any.
    pub plus_source: Option<usize>,
    /// Sensed vehicle whose cone edge set γ⁻, if any.
    pub minus_source: Option<usize>,
}

impl Default for Gammas {
    /// [`Gammas::CLEAR`].
    fn default() -> Self {
        Gammas::CLEAR
    }
}

impl Gammas {
    /// No sensed vehicle has a cone: γ± = π (Sec. IV: "any γ which does not exist can be
    /// replaced by π").
    pub const CLEAR: Gammas = Gammas {
        gamma_plus: PI,
        gamma_minus: PI,
        situation: Situation::Clear,
        plus_source: None,
        minus_source: None,
    };

    /// `true` when the heading is inside a united cone (Conflict or Surrounded).
    pub fn in_conflict(&self) -> bool {
        matches!(
            self.situation,
            Situation::Conflict { .. } | Situation::Surrounded
        )
    }
}

/// The reference γ± of `own` against `sensed`, all in radians: each vehicle's
/// [`heading_cone`], then [`gammas_of_arcs`]. The same γ± as
/// [`Controller::decide`](crate::Controller::decide) within the tolerances the property
/// tests state; allocates, so prefer a [`Controller`](crate::Controller) in loops.
pub fn gammas(own: &VehicleState, sensed: &[Sensed]) -> Gammas {
    let mut cones = Vec::new();
    for (index, s) in sensed.iter().enumerate() {
        let cone = heading_cone(own, &s.state(), s.d_sep);
        cones.extend(cone.arcs().iter().map(|&arc| TaggedArc {
            arc,
            neighbour: index,
        }));
    }
    gammas_of_arcs(own.heading, &cones, &mut Vec::new())
}

/// Unites `arcs` around `heading` into `united` (cleared first; no allocation once it has
/// grown to the neighbour count) and returns γ± by the rules in the module docs.
///
/// After the call `united` holds the disjoint united cones in increasing `start`.
///
/// # Runtime
/// O(k log k) for k arcs (one sort).
#[doc(alias = "gamma_plus")]
#[doc(alias = "gamma_minus")]
pub fn gammas_of_arcs(heading: f64, arcs: &[TaggedArc], united: &mut Vec<UnitedArc>) -> Gammas {
    united.clear();
    united.extend(arcs.iter().map(|t| {
        let start = wrap_to_tau(t.arc.lo - heading);
        UnitedArc {
            start,
            end: start + t.arc.width,
            start_source: t.neighbour,
            end_source: t.neighbour,
        }
    }));
    if united.is_empty() {
        return Gammas {
            gamma_plus: PI,
            gamma_minus: PI,
            situation: Situation::Clear,
            plus_source: None,
            minus_source: None,
        };
    }
    united.sort_unstable_by(|a, b| {
        a.start
            .total_cmp(&b.start)
            .then(a.end.total_cmp(&b.end))
            .then(a.start_source.cmp(&b.start_source))
    });

    // Linear sweep: overlapping (or touching within MERGE_TOLERANCE) arcs join.
    let mut len = 0;
    for i in 0..united.len() {
        let arc = united[i];
        if len > 0 && arc.start <= united[len - 1].end + MERGE_TOLERANCE {
            let last = &mut united[len - 1];
            if arc.end > last.end {
                last.end = arc.end;
                last.end_source = arc.end_source;
            }
        } else {
            united[len] = arc;
            len += 1;
        }
    }
    united.truncate(len);

    // Only the last arc can pass 2π; it may swallow arcs at the start of the circle.
    let mut swallowed = 0;
    while swallowed + 1 < united.len() {
        let first = united[swallowed];
        let last = united.len() - 1;
        if first.start + TAU > united[last].end + MERGE_TOLERANCE {
            break;
        }
        if first.end + TAU > united[last].end {
            united[last].end = first.end + TAU;
            united[last].end_source = first.end_source;
        }
        swallowed += 1;
    }
    united.drain(..swallowed);

    let last = united[united.len() - 1];
    if last.end - last.start >= TAU - MERGE_TOLERANCE {
        return Gammas {
            gamma_plus: -PI,
            gamma_minus: PI,
            situation: Situation::Surrounded,
            plus_source: Some(last.end_source),
            minus_source: Some(last.start_source),
        };
    }
    let first = united[0];
    if last.end <= TAU {
        return Gammas {
            gamma_plus: TAU - last.end,
            gamma_minus: first.start,
            situation: Situation::Free,
            plus_source: Some(last.end_source),
            minus_source: Some(first.start_source),
        };
    }
    // In conflict: `last` contains the heading (offset 2π).
    let exit_left = last.end - TAU;
    let exit_right = TAU - last.start;
    exit_gammas(united, exit_left <= exit_right + TIE_TOLERANCE)
}

/// γ± of a heading inside the last of `united` (the arc that contains it, offset 2π, as
/// [`gammas_of_arcs`] leaves it) leaving to the left or to the right: that side's γ is minus
/// the turn to the edge, the other's the turn to the far end of the free gap beyond it (so
/// γ⁺ + γ⁻ ≥ 0, eq. (29)).
pub(crate) fn exit_gammas(united: &[UnitedArc], go_left: bool) -> Gammas {
    let last = united[united.len() - 1];
    let exit_left = last.end - TAU;
    let exit_right = TAU - last.start;
    let single = united.len() == 1;
    if go_left {
        // The free gap beyond the ψ⁺ edge ends at the next cone's ψ⁻ (itself if alone).
        let (gap_end, source) = if single {
            (last.start, last.start_source)
        } else {
            (united[0].start, united[0].start_source)
        };
        Gammas {
            gamma_plus: -exit_left,
            gamma_minus: gap_end,
            situation: Situation::Conflict { exit: Turn::Left },
            plus_source: Some(last.end_source),
            minus_source: Some(source),
        }
    } else {
        let previous = if single {
            last
        } else {
            united[united.len() - 2]
        };
        let previous_end = if single { last.end - TAU } else { previous.end };
        Gammas {
            gamma_plus: TAU - previous_end,
            gamma_minus: -exit_right,
            situation: Situation::Conflict { exit: Turn::Right },
            plus_source: Some(previous.end_source),
            minus_source: Some(last.start_source),
        }
    }
}
