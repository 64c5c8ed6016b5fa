//! The controller's implementation of cones, union and γ±: headings as unit vectors ordered
//! by pseudo-angle, without per-pair trigonometry.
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
//! ([`heading_cone`](crate::heading_cone), [`gammas_of_arcs`](crate::gammas_of_arcs)) stays the
//! reference; the property tests hold both to Definition 2.
//!
//! Each arc is also classified *large* (width ≥ π) or small from its geometry, not from its
//! pseudo-angles, so that rounding can never turn a sliver into a near-full circle or back:
//! the pseudo-width of a small arc is < 2 and of a large one ≥ 2 (P(θ + π) = P(θ) + 2), and
//! the classification only matters far from width π (see `PseudoArc::new`).

use core::f64::consts::{PI, TAU};
use core::hint::select_unpredictable;

use crate::cone::heading_cone;
use crate::geometry::{HeadingArc, Vec2};
use crate::sensing::Sensed;
use crate::state::VehicleState;
use crate::union::{Gammas, Situation, TaggedArc, Turn, UnitedArc, MERGE_TOLERANCE, TIE_TOLERANCE};

#[cfg(target_arch = "x86_64")]
mod avx2;

/// `if c { a } else { b }` for floats, as an integer conditional move on their bits: x86-64
/// has no conditional move between SSE registers, so a float select compiles to a branch,
/// mispredicted half the time on coin-flip data. The bits are passed through unchanged.
#[inline(always)]
fn select_f64(c: bool, a: f64, b: f64) -> f64 {
    f64::from_bits(select_unpredictable(c, a.to_bits(), b.to_bits()))
}

/// [`select_f64`] for both components.
#[inline(always)]
fn select_vec2(c: bool, a: Vec2, b: Vec2) -> Vec2 {
    Vec2::new(select_f64(c, a.x, b.x), select_f64(c, a.y, b.y))
}

/// Pseudo-angle of a non-zero vector: monotone in its angle, [0, 4), P = k at k quarter
/// turns (P(θ + π) = P(θ) + 2). Zero maps to 1.
///
/// `1 − x/(|x|+|y|)` on the upper half plane and `3 + x/(|x|+|y|)` on the lower one: one
/// division and one select, no unpredictable branches.
#[inline]
pub(crate) fn pseudo_angle(v: Vec2) -> f64 {
    let s = v.x.abs() + v.y.abs();
    // The division runs either way (0/0 at zero is discarded): a select, not a branch.
    let t = select_f64(s > 0.0, v.x / s, 0.0);
    select_f64(v.y >= 0.0, 1.0 - t, 3.0 + t)
}

/// Counter-clockwise angle of `v` from +x, in [0, 2π).
#[inline]
fn ccw(v: Vec2) -> f64 {
    ccw_of(v.y.atan2(v.x))
}

/// Clockwise angle from +x to `v`, in [0, 2π).
#[inline]
fn cw(v: Vec2) -> f64 {
    cw_of(v.y.atan2(v.x))
}

/// [`ccw`] from `atan2(v.y, v.x)`. A select, not a branch: the sign is a coin flip.
#[inline(always)]
fn ccw_of(a: f64) -> f64 {
    select_f64(a < 0.0, a + TAU, a.abs()) // abs folds −0.0 to 0.0
}

/// [`cw`] from `atan2(v.y, v.x)`.
#[inline(always)]
fn cw_of(a: f64) -> f64 {
    ccw_of(-a)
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
pub(crate) struct PseudoArc {
    pub start: f64,
    pub end: f64,
    pub lo: Vec2,
    pub hi: Vec2,
    pub start_source: usize,
    pub end_source: usize,
}

impl PseudoArc {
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
        Some(PseudoArc {
            start,
            end,
            lo,
            hi,
            start_source: neighbour,
            end_source: neighbour,
        })
    }

    /// [`PseudoArc::new`] without branches: the arc, and whether it exists (`false` where
    /// `new` gives `None`). The same comparisons and the same bits; for the cone pass, where
    /// which case applies is a coin flip per neighbour.
    #[inline(always)]
    fn new_branch_free(lo: Vec2, hi: Vec2, large: bool, neighbour: usize) -> (Self, bool) {
        let start = pseudo_angle(lo);
        let end = pseudo_angle(hi);
        // Large: wrap when end ≤ start. Small: wrap when start − end > 1 (then end < start),
        // drop when end ≤ start otherwise (a sliver inverted by rounding, or end = start).
        let wrap = (large & (end <= start)) | (!large & (start - end > 1.0));
        let exists = large | (end > start) | (start - end > 1.0);
        let arc = PseudoArc {
            start,
            // end + 4 or end + 0 (end ≥ 0 is never −0, so + 0 keeps its bits): a float
            // select, which LLVM would turn back into a branch, written as arithmetic.
            end: end + 4.0 * f64::from(u8::from(wrap)),
            lo,
            hi,
            start_source: neighbour,
            end_source: neighbour,
        };
        (arc, exists)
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

/// The arcs of one control call, with what the γ± scan needs of them kept up to date as
/// they are pushed: the smallest start, the largest end, the extremes among the arcs that
/// contain the own heading, and whether any arc is (nearly) a full circle. Keeping these
/// on the way in saves the union a scan over all arcs.
///
/// The arcs are the first `len` entries of `buf`, which only grows: the branch-free cone
/// pass writes every candidate's arc at `len` and advances `len` by whether it exists, so
/// `buf` keeps at least one spare entry beyond `len` (see [`Cones::reserve`]).
#[derive(Clone, Debug)]
pub(crate) struct Cones {
    buf: Vec<PseudoArc>,
    len: usize,
    first: Extreme,
    last: Extreme,
    inner_lo: Extreme,
    inner_hi: Extreme,
    near_full: bool,
}

impl Default for Cones {
    fn default() -> Self {
        Cones {
            buf: Vec::new(),
            len: 0,
            first: Extreme::lowest_start(),
            last: Extreme::highest_end(),
            inner_lo: Extreme::lowest_start(),
            inner_hi: Extreme::highest_end(),
            near_full: false,
        }
    }
}

/// Filler for the spare entries of `Cones::buf` (never read as an arc).
const SPARE: PseudoArc = PseudoArc {
    start: 0.0,
    end: 0.0,
    lo: Vec2::ZERO,
    hi: Vec2::ZERO,
    start_source: 0,
    end_source: 0,
};

impl Cones {
    pub fn clear(&mut self) {
        self.len = 0;
        self.first = Extreme::lowest_start();
        self.last = Extreme::highest_end();
        self.inner_lo = Extreme::lowest_start();
        self.inner_hi = Extreme::highest_end();
        self.near_full = false;
    }

    /// The arcs pushed since the last `clear`, in push order.
    #[inline]
    pub fn arcs(&self) -> &[PseudoArc] {
        &self.buf[..self.len]
    }

    /// Room for `additional` more arcs plus the spare entry, so that buffer sizes depend
    /// only on the largest k seen.
    #[inline]
    pub fn reserve(&mut self, additional: usize) {
        let needed = self.len + additional + 1;
        if self.buf.len() < needed {
            self.grow(needed);
        }
    }

    /// The rare half of [`Cones::reserve`], out of line so the common check inlines.
    #[cold]
    #[inline(never)]
    fn grow(&mut self, needed: usize) {
        self.buf.resize(needed, SPARE);
    }

    #[inline(always)]
    pub fn push(&mut self, a: PseudoArc) {
        self.push_if(a, true);
    }

    /// Pushes `a` if `exists`, without a branch on `exists`: the arc is written at `len`
    /// either way and `len` advances by one or zero; the running extremes take it only if
    /// it exists.
    #[inline(always)]
    pub fn push_if(&mut self, a: PseudoArc, exists: bool) {
        let i = self.len;
        if i + 1 >= self.buf.len() {
            self.buf.resize(i + 2, SPARE);
        }
        let mut acc = Running::of(self);
        acc.take(a, exists);
        acc.store(self);
        self.buf[i] = a;
    }
}

/// Pushes the cone arcs of `other` seen from `own` (unit heading vector `own_dir`).
///
/// Equal speeds outside d_sep take the trigonometry-free path; every other case (unequal
/// speeds, static obstacles, inside d_sep, a stopped own vehicle) goes through the radian
/// reference [`heading_cone`] and converts its arcs.
///
/// The controller runs this as two branch-free passes ([`may_have_cone`], then
/// [`push_candidate_cone`]); this branching form is kept as their reference, which the
/// unit tests hold them to bit for bit.
#[cfg(test)]
pub(crate) fn push_cone(
    own: &VehicleState,
    own_dir: Vec2,
    other: &Sensed,
    index: usize,
    arcs: &mut Cones,
) -> bool {
    let r = other.position - own.position;
    let d = other.d_sep;
    let dist_sq = r.length_squared();
    let d_sq = d * d;
    // Equal speeds: the trigonometry-free path. With q = r·conj(e_j) and L = √(‖r‖² − d²),
    // the edge rays are u± = r·(L ± i d) (complex numbers), so
    //   u±·e_j = Re(q·(L ± i d)) = q.x L ∓ q.y d                     (validity, eq. (22))
    //   e(ψ±)·conj(e(ψ_i)) = −u±²·conj(e_j)·conj(e(ψ_i)) = W·(a ± i b)  (eq. (21), relative)
    // with W = −r·q·conj(e(ψ_i)), a = ‖r‖² − 2d², b = 2Ld: one square root, no trigonometry.
    // Vectors are left unnormalised (only directions matter); the bounds on ‖r‖ and v keep
    // every product far from overflow and underflow.
    if own.speed == other.speed
        && own.speed >= 1e-100
        && dist_sq >= d_sq
        && dist_sq <= 1e60
        && d >= 1e-60
    {
        let e_j = other.velocity();
        let q = mul_conj(r, e_j);
        // No edge valid ⇔ q.x L ≥ |q.y| d ⇔ q.x ≥ 0 and q.x² L² ≥ q.y² d²: about half the
        // neighbours, decided before the square root so that a mispredicted branch is
        // resolved early. (At equality rounding may keep a neighbour the test below drops:
        // both its edges then fall on ψ_j and it gives no arc.)
        let tangent_sq = (dist_sq - d_sq).max(0.0);
        if q.x >= 0.0 && q.x * q.x * tangent_sq >= q.y * q.y * d_sq {
            return false;
        }
        let tangent = tangent_sq.sqrt();
        let (along, across) = (q.x * tangent, q.y * d);
        let valid_up = along - across < 0.0;
        let valid_um = along + across < 0.0;
        let w = -mul_conj(mul(r, q), own_dir);
        let (a, b) = (dist_sq - 2.0 * d_sq, 2.0 * tangent * d);
        let (wa, wb) = (w * a, w * b);
        let at_psi_j = mul_conj(e_j, own_dir);
        let hi = if valid_up {
            Vec2::new(wa.x - wb.y, wa.y + wb.x)
        } else {
            at_psi_j
        };
        let lo = if valid_um {
            Vec2::new(wa.x + wb.y, wa.y - wb.x)
        } else {
            at_psi_j
        };
        // Width ≥ π? Both edges valid: 4α ≥ π ⇔ sin α ≥ cos α ⇔ d ≥ L. One edge at ψ_j:
        // compare the valid ray with the centre −e_j of the reachable half circle,
        // (−e_j) × u± = −(q.y L ± q.x d).
        let large = match (valid_up, valid_um) {
            (true, true) => d >= tangent,
            (true, false) => q.y * tangent + q.x * d <= 0.0,
            _ => q.y * tangent - q.x * d >= 0.0,
        };
        if let Some(arc) = PseudoArc::new(lo, hi, large, index) {
            arcs.push(arc);
        }
        return dist_sq < d_sq;
    }
    push_reference_cone(own, other, index, arcs)
}

/// One run of sensed vehicles as every cone-pass kernel reads it: the own state and unit
/// heading vector, the vehicles, and the index of `sensed[0]` in the caller's list.
#[derive(Clone, Copy)]
pub(crate) struct Run<'a> {
    pub own: &'a VehicleState,
    pub own_dir: Vec2,
    pub sensed: &'a [Sensed],
    pub first_index: usize,
}

/// Which implementation of the cone pass a controller runs. All give the same arcs,
/// extremes, separation count and errors, bit for bit (see `avx2`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kernel {
    /// Four neighbours per instruction (x86-64 with AVX2).
    Avx2,
    /// The scalar pass, on every CPU.
    Scalar,
}

impl Kernel {
    /// The widest kernel this CPU runs (detected at run time).
    pub(crate) fn best() -> Self {
        #[cfg(target_arch = "x86_64")]
        if avx2::available() {
            return Kernel::Avx2;
        }
        Kernel::Scalar
    }

    /// Every kernel this CPU runs, widest first (the tests compare them all).
    #[cfg(test)]
    pub(crate) fn available() -> Vec<Kernel> {
        let best = Kernel::best();
        if best == Kernel::Scalar {
            vec![Kernel::Scalar]
        } else {
            vec![best, Kernel::Scalar]
        }
    }

    /// Its name: `"avx2"` or `"scalar"`.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Kernel::Avx2 => "avx2",
            Kernel::Scalar => "scalar",
        }
    }
}

/// The cone pass of one run of sensed vehicles by `kernel` (each vector kernel checks the
/// CPU again and falls back to the scalar pass): see [`cone_pass_scalar`].
#[inline(always)]
pub(crate) fn cone_pass<E>(
    kernel: Kernel,
    cones: &mut Cones,
    candidates: &mut Vec<usize>,
    run: Run<'_>,
    check: &mut dyn FnMut(usize) -> Result<(), E>,
) -> Result<usize, E> {
    match kernel {
        #[cfg(target_arch = "x86_64")]
        Kernel::Avx2 => avx2::cone_pass(cones, candidates, run, check),
        _ => cone_pass_scalar(cones, candidates, run, check),
    }
}

/// The whole cone pass of one run of sensed vehicles, in two passes without
/// data-dependent branches: the first checks every neighbour (`check` names the error of
/// any implausible one; see `Controller::push_all`) and packs the indices of those that
/// may have a cone into `candidates`, advancing by a flag; the second builds their arcs
/// ([`Cones::push_candidates`]). Returns how many are inside their d_sep.
#[inline(always)]
pub(crate) fn cone_pass_scalar<E>(
    cones: &mut Cones,
    candidates: &mut Vec<usize>,
    run: Run<'_>,
    check: &mut dyn FnMut(usize) -> Result<(), E>,
) -> Result<usize, E> {
    let Run {
        own,
        own_dir,
        sensed,
        first_index,
    } = run;
    if candidates.len() < sensed.len() {
        candidates.resize(sensed.len(), 0);
    }
    let mut count = 0;
    for (k, n) in sensed.iter().enumerate() {
        // One cheap test for the common case (a NaN or ∞ anywhere makes the sum NaN);
        // the named error only on the slow path.
        let sum = (n.position.x + n.position.y) + (n.heading + n.speed) + n.d_sep;
        let max = crate::state::MAX_MAGNITUDE;
        let plausible = (sum * 0.0 == 0.0)
            & (n.speed >= 0.0)
            & (n.d_sep > 0.0)
            & (n.position.x.abs() <= max)
            & (n.position.y.abs() <= max)
            & (n.speed <= max)
            & (n.d_sep <= max);
        if !plausible {
            check(k)?;
        }
        candidates[count] = k;
        count += usize::from(may_have_cone(own, n));
    }
    Ok(cones.push_candidates(own, own_dir, sensed, &candidates[..count], first_index))
}

/// Whether `other` takes the trigonometry-free equal-speed path of [`push_cone`] (equal
/// speeds, outside d_sep, magnitudes far from overflow); the same test, written with `&`.
#[inline(always)]
fn equal_speed_case(own: &VehicleState, other: &Sensed, dist_sq: f64, d_sq: f64) -> bool {
    (own.speed == other.speed)
        & (own.speed >= 1e-100)
        & (dist_sq >= d_sq)
        & (dist_sq <= 1e60)
        & (other.d_sep >= 1e-60)
}

/// First half of the branch-free cone pass: `false` exactly when [`push_cone`] would
/// return before pushing anything on the equal-speed path (no edge valid: about half the
/// neighbours on fresh geometry). Everything else — a cone to build, or a case for the
/// radian reference — is a candidate for [`push_candidate_cone`]. No branch: the caller
/// packs candidates by advancing an index by this flag.
#[inline(always)]
pub(crate) fn may_have_cone(own: &VehicleState, other: &Sensed) -> bool {
    let r = other.position - own.position;
    let d = other.d_sep;
    let dist_sq = r.length_squared();
    let d_sq = d * d;
    let q = mul_conj(r, other.velocity());
    let tangent_sq = (dist_sq - d_sq).max(0.0);
    let rejected = (q.x >= 0.0) & (q.x * q.x * tangent_sq >= q.y * q.y * d_sq);
    !(equal_speed_case(own, other, dist_sq, d_sq) & rejected)
}

/// Second half of the branch-free cone pass, for one neighbour in the equal-speed case:
/// the arc [`push_cone`] would push, with the same floating-point operations in the same
/// order (so the same bits), and whether it exists. No data-dependent branch: the edge
/// validity, the size class and the existence are selects.
#[inline(always)]
fn equal_speed_arc(
    own: &VehicleState,
    own_dir: Vec2,
    other: &Sensed,
    index: usize,
) -> (PseudoArc, bool) {
    let r = other.position - own.position;
    let d = other.d_sep;
    let dist_sq = r.length_squared();
    let d_sq = d * d;
    let e_j = other.velocity();
    let q = mul_conj(r, e_j);
    let tangent_sq = (dist_sq - d_sq).max(0.0);
    let tangent = tangent_sq.sqrt();
    let (along, across) = (q.x * tangent, q.y * d);
    let valid_up = along - across < 0.0;
    let valid_um = along + across < 0.0;
    let w = -mul_conj(mul(r, q), own_dir);
    let (a, b) = (dist_sq - 2.0 * d_sq, 2.0 * tangent * d);
    let (wa, wb) = (w * a, w * b);
    let at_psi_j = mul_conj(e_j, own_dir);
    let hi = select_vec2(valid_up, Vec2::new(wa.x - wb.y, wa.y + wb.x), at_psi_j);
    let lo = select_vec2(valid_um, Vec2::new(wa.x + wb.y, wa.y - wb.x), at_psi_j);
    // The size class of `push_cone`, each case evaluated and the right one selected.
    let large_both = d >= tangent;
    let large_up = q.y * tangent + q.x * d <= 0.0;
    let large_um = q.y * tangent - q.x * d >= 0.0;
    let large = (valid_up & valid_um & large_both)
        | (valid_up & !valid_um & large_up)
        | (!valid_up & large_um);
    PseudoArc::new_branch_free(lo, hi, large, index)
}

/// [`push_cone`] for one neighbour that [`may_have_cone`] kept, without data-dependent
/// branches on the equal-speed path (see [`Cones::push_candidates`] for the loop the
/// controller runs). Returns whether `other` is inside its d_sep.
#[cfg(test)]
pub(crate) fn push_candidate_cone(
    own: &VehicleState,
    own_dir: Vec2,
    other: &Sensed,
    index: usize,
    arcs: &mut Cones,
) -> bool {
    arcs.push_candidates(own, own_dir, core::slice::from_ref(other), &[0], index) != 0
}

impl Cones {
    /// Second half of the branch-free cone pass: pushes the arcs of `sensed[k]` for each
    /// `k` in `candidates` (the neighbours [`may_have_cone`] kept, in list order), whose
    /// index in the caller's list is `first_index + k`; returns how many are inside their
    /// d_sep. The same arcs, in the same order, as [`push_cone`] on each candidate: the
    /// equal-speed case through [`equal_speed_arc`] (no data-dependent branch), every
    /// other case through the radian reference. The running extremes stay in registers
    /// for the loop.
    #[inline(always)]
    pub fn push_candidates(
        &mut self,
        own: &VehicleState,
        own_dir: Vec2,
        sensed: &[Sensed],
        candidates: &[usize],
        first_index: usize,
    ) -> usize {
        self.reserve(candidates.len());
        let mut inside = 0;
        let mut acc = Running::of(self);
        for &k in candidates {
            let n = &sensed[k];
            let r = n.position - own.position;
            let d_sq = n.d_sep * n.d_sep;
            if equal_speed_case(own, n, r.length_squared(), d_sq) {
                let (arc, exists) = equal_speed_arc(own, own_dir, n, first_index + k);
                let i = acc.len;
                acc.take(arc, exists);
                self.buf[i] = arc;
            } else {
                acc.store(self);
                inside += usize::from(push_reference_cone(own, n, first_index + k, self));
                self.reserve(candidates.len());
                acc = Running::of(self);
            }
        }
        acc.store(self);
        inside
    }
}

/// The running extremes of [`Cones`] held in locals for a loop.
#[derive(Clone, Copy)]
struct Running {
    len: usize,
    first: Extreme,
    last: Extreme,
    inner_lo: Extreme,
    inner_hi: Extreme,
    near_full: bool,
}

impl Running {
    #[inline(always)]
    fn of(c: &Cones) -> Self {
        Running {
            len: c.len,
            first: c.first,
            last: c.last,
            inner_lo: c.inner_lo,
            inner_hi: c.inner_hi,
            near_full: c.near_full,
        }
    }

    #[inline(always)]
    fn store(self, c: &mut Cones) {
        c.len = self.len;
        c.first = self.first;
        c.last = self.last;
        c.inner_lo = self.inner_lo;
        c.inner_hi = self.inner_hi;
        c.near_full = self.near_full;
    }

    /// What [`Cones::push_if`] does to the extremes and the length.
    #[inline(always)]
    fn take(&mut self, a: PseudoArc, exists: bool) {
        let i = self.len;
        self.near_full |= exists & (a.end - a.start >= 4.0 - MERGE_TOLERANCE);
        self.first.take_lower(a.start, i, exists);
        self.last.take_higher(a.end, i, exists);
        let contains = exists & (a.end > 4.0);
        self.inner_lo.take_lower(a.start, i, contains);
        self.inner_hi.take_higher(a.end, i, contains);
        self.len = i + usize::from(exists);
    }
}

/// The cases `push_cone` leaves to the radian reference, out of line so that the common
/// case inlines into the caller's loop without this path's stack frame.
#[cold]
#[inline(never)]
fn push_reference_cone(own: &VehicleState, other: &Sensed, index: usize, arcs: &mut Cones) -> bool {
    let d = other.d_sep;
    let cone = heading_cone(own, &other.state(), d);
    for a in cone.arcs() {
        if a.width >= TAU {
            arcs.push(PseudoArc {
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
        if let Some(arc) = PseudoArc::new(lo, hi, a.width >= PI, index) {
            arcs.push(arc);
        }
    }
    cone.inside_separation
}

/// Passes of the sort-free conflict search (`exit_gammas`) before it gives up and sorts.
/// Each pass absorbs every arc touching the growing united arc; two or three passes are
/// typical, eight bounds the worst case (a long chain of barely overlapping cones) at
/// O(8k) before the O(k log k) sort.
const MAX_PASSES: usize = 8;

/// Computes γ± of `cones` by the rules of [`gammas_of_arcs`](crate::gammas_of_arcs).
///
/// γ± depend on only two things: the free gap around the own heading or, in conflict, the
/// united arc containing it and the gaps on both sides of that arc. Neither needs the whole
/// union in order:
/// * **Free:** no arc contains the heading; the gap is bounded by the smallest start and
///   the largest end, whatever the union looks like: O(k), no sort.
/// * **Conflict:** the united arc containing the heading is grown from the arcs containing
///   it by absorbing every arc that touches it (within the merge tolerance, as the sorted
///   sweep of [`unite`] merges), pass after pass until a pass adds nothing (see
///   `exit_gammas`). The gaps beside it end at the smallest start and the largest end of
///   the arcs left outside.
///
/// The union is built by sorting (into `arcs`, with `keys` as scratch) only in rare cases: a
/// (nearly) full-circle arc, a gap at the heading narrower than the merge tolerance, or a
/// chain of arcs that does not close within [`MAX_PASSES`] passes. `outside` is scratch.
///
/// Out of line (one call per control call), so that a profile of the call shows this stage
/// apart from the cone pass and the rest (`scripts/call-stages.py`).
#[inline(never)]
pub(crate) fn pseudo_angle_gammas(
    cones: &Cones,
    keys: &mut Vec<u128>,
    arcs: &mut Vec<PseudoArc>,
    outside: &mut Vec<u32>,
) -> Gammas {
    arcs.clear();
    let all = cones.arcs();
    if all.is_empty() {
        return Gammas {
            gamma_plus: PI,
            gamma_minus: PI,
            situation: Situation::Clear,
            plus_source: None,
            minus_source: None,
        };
    }
    if !cones.near_full {
        if cones.inner_hi.value <= 4.0 {
            // Free, unless the gap around the heading is narrower than the merge tolerance.
            if cones.first.value + 4.0 > cones.last.value + MERGE_TOLERANCE {
                return free_gammas(&all[cones.first.index], &all[cones.last.index]);
            }
        } else if let Some(gammas) = exit_gammas(all, cones.inner_lo, cones.inner_hi, outside) {
            return gammas;
        }
    }
    unite(all, keys, arcs);
    gammas_of_united(arcs)
}

/// A running minimum or maximum over arcs and the arc that holds it (first in input order
/// among equals).
#[derive(Clone, Copy, Debug)]
struct Extreme {
    value: f64,
    index: usize,
}

impl Extreme {
    fn lowest_start() -> Self {
        Extreme {
            value: f64::INFINITY,
            index: 0,
        }
    }

    fn highest_end() -> Self {
        Extreme {
            value: f64::NEG_INFINITY,
            index: 0,
        }
    }

    #[inline(always)]
    fn take_lower(&mut self, value: f64, index: usize, eligible: bool) {
        let take = eligible & (value < self.value);
        self.index = select_unpredictable(take, index, self.index);
        self.value = select_f64(take, value, self.value);
    }

    #[inline(always)]
    fn take_higher(&mut self, value: f64, index: usize, eligible: bool) {
        let take = eligible & (value > self.value);
        self.index = select_unpredictable(take, index, self.index);
        self.value = select_f64(take, value, self.value);
    }
}

/// An [`Extreme`] of the conflict search with its value as bits: every value there is a
/// pseudo-angle or one plus 4 or the merge tolerance, finite and ≥ +0, where IEEE 754 bits
/// ordered as integers are ordered as the numbers. Held and compared as integers, the
/// running extremes stay integer conditional moves; as floats, LLVM turns their selects back
/// into branches, mispredicted on every other arc.
#[derive(Clone, Copy)]
struct Key {
    bits: u64,
    index: usize,
}

impl Key {
    fn of(e: Extreme) -> Self {
        debug_assert!(e.value >= 0.0 && e.value.is_finite() && e.value.is_sign_positive());
        Key {
            bits: e.value.to_bits(),
            index: e.index,
        }
    }

    fn extreme(self) -> Extreme {
        Extreme {
            value: f64::from_bits(self.bits),
            index: self.index,
        }
    }

    /// [`Extreme::take_lower`] on bits (`value` finite and ≥ +0).
    #[inline(always)]
    fn take_lower(&mut self, value: f64, index: usize, eligible: bool) {
        let bits = value.to_bits();
        let take = eligible & (bits < self.bits);
        self.index = select_unpredictable(take, index, self.index);
        self.bits = select_unpredictable(take, bits, self.bits);
    }

    /// [`Extreme::take_higher`] on bits.
    #[inline(always)]
    fn take_higher(&mut self, value: f64, index: usize, eligible: bool) {
        let bits = value.to_bits();
        let take = eligible & (bits > self.bits);
        self.index = select_unpredictable(take, index, self.index);
        self.bits = select_unpredictable(take, bits, self.bits);
    }
}

/// γ± in conflict: grows the united arc [lo, hi] (pseudo-angles, lo ∈ [0, 4), hi > 4) from
/// the arcs containing the heading, then reads the exits and the gaps beside it. `None` if
/// the arc is still growing after [`MAX_PASSES`] passes (the caller sorts instead).
///
/// An arc (s, e) touches [lo, hi] within the merge tolerance as itself when lo ≤ e + tol (its
/// start s < 4 < hi always is below hi), and one turn on, (s + 4, e + 4), when
/// s + 4 ≤ hi + tol — the two cases [`unite`] handles by its sweep and by swallowing the
/// first arcs into the last. The comparisons are written as that sweep writes them. An arc
/// reaching a turn back, (s − 4, e − 4), would make [lo, hi] a full circle, which the
/// surrounded test catches through e ≤ hi.
fn exit_gammas(
    cones: &[PseudoArc],
    seed_lo: Extreme,
    seed_hi: Extreme,
    outside: &mut Vec<u32>,
) -> Option<Gammas> {
    let (mut lo, mut hi) = (Key::of(seed_lo), Key::of(seed_hi));
    // Absorbs arc i if it touches [lo, hi]; arcs once absorbed stay inside (the arc only
    // grows), so later passes scan only the arcs left `outside`, in input order.
    let absorb = |lo: &mut Key, hi: &mut Key, i: usize| {
        let a = &cones[i];
        let touches = lo.bits <= (a.end + MERGE_TOLERANCE).to_bits();
        let touches_wrapped =
            (a.start + 4.0).to_bits() <= (f64::from_bits(hi.bits) + MERGE_TOLERANCE).to_bits();
        lo.take_lower(a.start, i, touches);
        hi.take_higher(a.end, i, touches);
        hi.take_higher(a.end + 4.0, i, touches_wrapped);
        touches | touches_wrapped
    };
    // The first pass reads the arcs in order; later passes only the arcs it left outside.
    // Without branches on whether an arc touches (a coin flip): each index is written at
    // `kept`, which advances only for the arcs left outside. `outside` only grows, so a
    // call neither zeroes nor truncates it: its first `live` entries are the arcs outside.
    if outside.len() < cones.len() {
        outside.resize(cones.len(), 0);
    }
    let mut live = cones.len();
    for pass in 0..MAX_PASSES {
        let (lo_before, hi_before) = (lo.bits, hi.bits);
        let mut kept = 0;
        if pass == 0 {
            for i in 0..cones.len() {
                let out = !absorb(&mut lo, &mut hi, i);
                outside[kept] = i as u32;
                kept += usize::from(out);
            }
        } else {
            for k in 0..live {
                let i = outside[k] as usize;
                let out = !absorb(&mut lo, &mut hi, i);
                outside[kept] = i as u32;
                kept += usize::from(out);
            }
        }
        live = kept;
        let unchanged = lo.bits == lo_before && hi.bits == hi_before;
        let (lo, hi) = (lo.extreme(), hi.extreme());
        let full_circle = hi.value - lo.value >= 4.0 - MERGE_TOLERANCE;
        if full_circle || unchanged {
            // The arcs left outside, in input order: the gap beyond the left exit ends at
            // the smallest start, the gap beyond the right exit at the largest end.
            let mut beyond_left = Extreme::lowest_start();
            let mut beyond_right = Extreme::highest_end();
            for &i in &outside[..live] {
                let i = i as usize;
                beyond_left.take_lower(cones[i].start, i, true);
                beyond_right.take_higher(cones[i].end, i, true);
            }
            let (start, end) = (&cones[lo.index], &cones[hi.index]);
            // Alone: the gaps beyond its exits end at its own far edges, a turn on.
            let (next, previous) = if kept == 0 {
                (start, end)
            } else {
                (&cones[beyond_left.index], &cones[beyond_right.index])
            };
            return Some(inside_gammas(
                start, end, lo.value, hi.value, next, previous,
            ));
        }
    }
    None
}

/// γ± when no arc contains the heading: the free gap runs from `last`'s end (the most the
/// vehicle can turn right) to `first`'s start (the most it can turn left).
fn free_gammas(first: &PseudoArc, last: &PseudoArc) -> Gammas {
    Gammas {
        gamma_plus: cw(last.hi),
        gamma_minus: ccw(first.lo),
        situation: Situation::Free,
        plus_source: Some(last.end_source),
        minus_source: Some(first.start_source),
    }
}

/// γ± with the heading inside the united arc from `start`'s clockwise edge (pseudo-angle
/// `lo` ∈ [0, 4)) to `end`'s counter-clockwise edge (`hi` > 4): surrounded if that is the
/// whole circle; otherwise the nearer exit, and beyond it the gap up to `next` (after a left
/// exit) or `previous` (before a right exit).
fn inside_gammas(
    start: &PseudoArc,
    end: &PseudoArc,
    lo: f64,
    hi: f64,
    next: &PseudoArc,
    previous: &PseudoArc,
) -> Gammas {
    if hi - lo >= 4.0 - MERGE_TOLERANCE {
        return Gammas {
            gamma_plus: -PI,
            gamma_minus: PI,
            situation: Situation::Surrounded,
            plus_source: Some(end.end_source),
            minus_source: Some(start.start_source),
        };
    }
    // The nearer exit. A pseudo-angle grows at most as fast as the angle (dP/dθ ∈ [1/2, 1]),
    // so exits whose pseudo-angles differ by more than CLEAR_EXIT differ by more than
    // TIE_TOLERANCE in radians: only near-ties need both in radians.
    const CLEAR_EXIT: f64 = 1e-8;
    let left_turn = hi - 4.0;
    let right_turn = 4.0 - lo; // lo > 0 here: lo = 0 < 4 < hi is a full circle
    let clear_left = left_turn + CLEAR_EXIT < right_turn;
    let clear_right = right_turn + CLEAR_EXIT < left_turn;
    let go_left = if clear_left | clear_right {
        clear_left
    } else {
        ccw(end.hi) <= cw(start.lo) + TIE_TOLERANCE
    };
    // Which exit is a coin flip: the edges are selected, then turned into radians by the
    // same two `atan2` either way (left: γ⁺ = −ccw(end.hi), γ⁻ = ccw(next.lo); right:
    // γ⁺ = cw(previous.hi), γ⁻ = −cw(start.lo)).
    let plus_edge = select_vec2(go_left, end.hi, previous.hi);
    let minus_edge = select_vec2(go_left, next.lo, start.lo);
    let plus = plus_edge.y.atan2(plus_edge.x);
    let minus = minus_edge.y.atan2(minus_edge.x);
    Gammas {
        gamma_plus: select_f64(go_left, -ccw_of(plus), cw_of(plus)),
        gamma_minus: select_f64(go_left, ccw_of(minus), -cw_of(minus)),
        situation: Situation::Conflict {
            exit: if go_left { Turn::Left } else { Turn::Right },
        },
        plus_source: Some(select_unpredictable(
            go_left,
            end.end_source,
            previous.end_source,
        )),
        minus_source: Some(select_unpredictable(
            go_left,
            next.start_source,
            start.start_source,
        )),
    }
}

/// Unites `cones` into disjoint `arcs` in increasing start (the one containing the own
/// heading, if any, last). `keys` is scratch space.
///
/// The arcs are ordered by sorting integer keys (start's bits, then position in `cones`):
/// starts are non-negative, so their IEEE bits order like the values, and sorting 16-byte
/// integer keys moves far less memory than sorting the arcs with a float comparator. Ties in start keep
/// the input order, i.e. sensed-vehicle order, as the reference's tie-break by source does.
pub(crate) fn unite(cones: &[PseudoArc], keys: &mut Vec<u128>, arcs: &mut Vec<PseudoArc>) {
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

/// γ± from united arcs (non-empty), by the rules of [`gammas_of_arcs`](crate::gammas_of_arcs).
fn gammas_of_united(arcs: &[PseudoArc]) -> Gammas {
    let (first, last) = (&arcs[0], &arcs[arcs.len() - 1]);
    if last.end <= 4.0 && last.end - last.start < 4.0 - MERGE_TOLERANCE {
        return free_gammas(first, last);
    }
    // The arc containing the heading is last; the one before it ends the gap beyond its
    // right exit, the first starts the gap beyond its left exit (itself, if alone).
    let (next, previous) = if arcs.len() == 1 {
        (last, last)
    } else {
        (first, &arcs[arcs.len() - 2])
    };
    inside_gammas(last, last, last.start, last.end, next, previous)
}

/// Tags a fast arc in absolute radians (diagnostics).
pub(crate) fn tagged(arc: &PseudoArc, own_heading: f64) -> TaggedArc {
    TaggedArc {
        arc: arc.absolute(own_heading),
        neighbour: arc.start_source,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Controller, Params};
    use proptest::prelude::*;

    /// An arc from a start pseudo-angle and a pseudo-width, with edge vectors of those
    /// pseudo-angles (so that γ± read from the vectors match the pseudo-angles' order).
    fn arc(start: f64, width: f64, neighbour: usize) -> PseudoArc {
        let vector = |p: f64| {
            let p = p.rem_euclid(4.0);
            // Inverse of pseudo_angle on the unit-ℓ1 diamond.
            if p <= 2.0 {
                Vec2::new(1.0 - p, 1.0 - (1.0 - p).abs())
            } else {
                Vec2::new(p - 3.0, -(1.0 - (p - 3.0).abs()))
            }
        };
        PseudoArc {
            start,
            end: start + width,
            lo: vector(start),
            hi: vector(start + width),
            start_source: neighbour,
            end_source: neighbour,
        }
    }

    /// Starts and pseudo-widths; a third of the arcs start exactly where an earlier one
    /// ends (touching arcs, which the sweep merges), some are slivers, some near-full.
    fn arcs() -> impl Strategy<Value = Vec<PseudoArc>> {
        let one = (
            0.0..4.0f64,
            prop_oneof![3 => 1e-9..1.5f64, 1 => 1.5..3.9f64, 1 => 1e-15..1e-9f64],
            0..3usize,
        );
        prop::collection::vec(one, 1..40).prop_map(|raw| {
            let mut out: Vec<PseudoArc> = Vec::with_capacity(raw.len());
            for (i, (start, width, touch)) in raw.into_iter().enumerate() {
                let start = match (touch, out.last()) {
                    (0, Some(prev)) => prev.end.rem_euclid(4.0),
                    _ => start,
                };
                out.push(arc(start, width, i));
            }
            out
        })
    }

    /// A sensed neighbour: (distance, bearing, heading, speed, d_sep), weighted toward the
    /// boundaries of the cone pass's cases (tangent cones, d_sep, unequal speeds, stopped).
    fn neighbour() -> impl Strategy<Value = (f64, f64, f64, f64, f64)> {
        (
            prop_oneof![
                2 => 2.0..2.000_001f64,
                3 => 2.0..12.0f64,
                1 => 0.0..2.0f64,
                1 => Just(2.0f64),
            ],
            0.0..TAU,
            -10.0..10.0f64,
            prop_oneof![6 => Just(1.0f64), 1 => 0.0..2.0f64, 1 => Just(0.0f64)],
            prop_oneof![6 => Just(2.0f64), 1 => 0.5..4.0f64],
        )
    }

    fn sensed(raw: &[(f64, f64, f64, f64, f64)]) -> Vec<Sensed> {
        raw.iter()
            .map(|&(r, b, h, v, d)| {
                let s = VehicleState::at(r * b.cos(), r * b.sin())
                    .with_heading(h)
                    .with_speed(v);
                Sensed::new(&s, d)
            })
            .collect()
    }

    /// Everything a cone pass leaves in `cones`, as bits (so that −0.0 ≠ 0.0 and NaNs
    /// compare): each arc's pseudo-angles, edges and sources in order, the four running
    /// extremes with their indices, and the near-full flag.
    #[allow(clippy::type_complexity)]
    fn fingerprint(c: &Cones) -> (Vec<([u64; 6], usize, usize)>, [(u64, usize); 4], bool) {
        let arcs = c
            .arcs()
            .iter()
            .map(|a| {
                (
                    [a.start, a.end, a.lo.x, a.lo.y, a.hi.x, a.hi.y].map(f64::to_bits),
                    a.start_source,
                    a.end_source,
                )
            })
            .collect();
        let extremes =
            [c.first, c.last, c.inner_lo, c.inner_hi].map(|e| (e.value.to_bits(), e.index));
        (arcs, extremes, c.near_full)
    }

    /// Which cone-pass kernels this machine runs (and so what
    /// `every_cone_pass_kernel_gives_the_same_bits` compares): printed, and on x86-64 the
    /// detection agrees with `Kernel::name`.
    #[test]
    fn cone_pass_kernels_run_here() {
        let kernels = Kernel::available();
        println!("cone pass kernels here: {kernels:?}");
        // A controller runs the widest kernel the CPU has, and can be held to the scalar one.
        let controller = Controller::new(Params::default()).unwrap();
        #[cfg(target_arch = "x86_64")]
        assert_eq!(
            controller.cone_pass() == "avx2",
            std::is_x86_feature_detected!("avx2")
        );
        assert_eq!(controller.with_scalar_cone_pass().cone_pass(), "scalar");
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: 4096,
            failure_persistence: None,
            rng_algorithm: proptest::test_runner::RngAlgorithm::ChaCha,
            ..ProptestConfig::default()
        })]

        /// The branch-free two-pass cone pass (`may_have_cone`, `push_candidate_cone`)
        /// pushes the same arcs as the branching `push_cone`, bit for bit and in the same
        /// order, with the same running extremes and separation count.
        #[test]
        fn branch_free_cone_pass_equals_the_branching_one(
            heading in -10.0..10.0f64,
            own_speed in prop_oneof![6 => Just(1.0f64), 1 => 0.0..2.0f64],
            raw in prop::collection::vec(neighbour(), 0..24),
        ) {
            let own = VehicleState::at(0.0, 0.0).with_heading(heading).with_speed(own_speed);
            let own_dir = Vec2::from_angle(heading);
            let others = sensed(&raw);
            let (mut branching, mut branch_free) = (Cones::default(), Cones::default());
            branch_free.reserve(4 * others.len());
            let (mut inside_a, mut inside_b) = (0, 0);
            for (i, n) in others.iter().enumerate() {
                inside_a += usize::from(push_cone(&own, own_dir, n, i, &mut branching));
            }
            for (i, n) in others.iter().enumerate() {
                if may_have_cone(&own, n) {
                    inside_b += usize::from(push_candidate_cone(&own, own_dir, n, i, &mut branch_free));
                } else {
                    // Dropped by the first pass: `push_cone` pushes nothing for it either.
                    let mut alone = Cones::default();
                    prop_assert!(!push_cone(&own, own_dir, n, i, &mut alone));
                    prop_assert!(alone.arcs().is_empty());
                }
            }
            prop_assert_eq!(inside_a, inside_b);
            prop_assert_eq!(fingerprint(&branching), fingerprint(&branch_free));
        }

        /// Every kernel of the cone pass this CPU runs (AVX2 and the scalar pass)
        /// pushes the same arcs, bit for bit and in the same order, with the same running
        /// extremes, separation count and first error, on lists that start after arcs of an
        /// earlier run (as the controller's second run does) and that hold implausible
        /// values (NaN, ∞, a negative speed) or copies of a neighbour. On a CPU without the
        /// vector extensions only the scalar pass runs and this test checks nothing:
        /// `cone_pass_kernels_run_here` says which kernels ran.
        #[test]
        fn every_cone_pass_kernel_gives_the_same_bits(
            heading in -10.0..10.0f64,
            own_speed in prop_oneof![6 => Just(1.0f64), 1 => 0.0..2.0f64],
            earlier in prop::collection::vec(neighbour(), 0..6),
            raw in prop::collection::vec(neighbour(), 0..40),
            spoiled in prop::collection::vec((0..40usize, 0..5usize), 0..2),
            copies in prop::collection::vec((0..40usize, 0..40usize), 0..4),
        ) {
            let own = VehicleState::at(0.0, 0.0).with_heading(heading).with_speed(own_speed);
            let own_dir = Vec2::from_angle(heading);
            let (earlier, mut others) = (sensed(&earlier), sensed(&raw));
            // Copies make equal arcs, whose ties the running extremes break by list order.
            for &(from, to) in &copies {
                if let (Some(&n), true) = (others.get(from), to < others.len()) {
                    others[to] = n;
                }
            }
            for &(k, field) in &spoiled {
                if let Some(n) = others.get_mut(k) {
                    match field {
                        0 => n.position.x = f64::NAN,
                        1 => n.position.y = f64::INFINITY,
                        2 => n.speed = -1.0,
                        3 => n.d_sep = 0.0,
                        _ => n.heading = f64::NAN,
                    }
                }
            }
            let run = |kernel: Kernel| {
                let mut cones = Cones::default();
                let mut candidates = Vec::new();
                cones.reserve(4 * (earlier.len() + others.len()));
                let mut check = |k: usize| Err(k);
                let run = |sensed, first_index| Run { own: &own, own_dir, sensed, first_index };
                let first = cone_pass(kernel, &mut cones, &mut candidates, run(&earlier, 0),
                    &mut check);
                let second = cone_pass(kernel, &mut cones, &mut candidates,
                    run(&others, earlier.len()), &mut check);
                (first, second, fingerprint(&cones))
            };
            let scalar = run(Kernel::Scalar);
            for kernel in Kernel::available() {
                let vector = run(kernel);
                prop_assert_eq!(&vector.0, &scalar.0, "{:?}", kernel);
                prop_assert_eq!(&vector.1, &scalar.1, "{:?}", kernel);
                if vector.1.is_ok() {
                    prop_assert_eq!(&vector.2, &scalar.2, "{:?}", kernel);
                }
            }
        }

        /// The sort-free γ± equal those read from the sorted union, bit for bit: the same
        /// case and the same edge vectors (ties in edge pseudo-angle aside, which these
        /// inputs do not produce except by exact touching).
        #[test]
        fn sort_free_gammas_equal_the_sorted_union(cones in arcs()) {
            let (mut keys, mut united) = (Vec::new(), Vec::new());
            let mut set = Cones::default();
            for &a in &cones {
                set.push(a);
            }
            let fast = pseudo_angle_gammas(&set, &mut keys, &mut united, &mut Vec::new());
            unite(&cones, &mut keys, &mut united);
            let sorted = gammas_of_united(&united);
            prop_assert_eq!(fast.situation, sorted.situation, "{:?}\n{:?}", fast, sorted);
            prop_assert_eq!(fast.gamma_plus, sorted.gamma_plus, "{:?}\n{:?}", fast, sorted);
            prop_assert_eq!(fast.gamma_minus, sorted.gamma_minus, "{:?}\n{:?}", fast, sorted);
        }
    }
}
