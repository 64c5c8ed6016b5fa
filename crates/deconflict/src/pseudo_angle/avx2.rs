//! The cone pass four neighbours at a time, with AVX2 (x86-64 only; chosen at run time).
//!
//! The same floating-point operations as the scalar pass (`may_have_cone`,
//! `equal_speed_arc`, `pseudo_angle`), in the same order, on four lanes: IEEE 754 addition,
//! multiplication, division and square root are correctly rounded in either form, and no
//! fused multiply-add is used (LLVM never contracts `a * b + c` without fast-math flags, and
//! this module asks only for `avx2`, not `fma`), so every arc, pseudo-angle and running
//! extreme has the same bits as on the scalar path. The proptest
//! `every_cone_pass_kernel_gives_the_same_bits` (in `pseudo_angle.rs`) holds the two to that,
//! and `hot_path_agrees_with_the_radian_reference` holds whole decisions to it.
//!
//! The arithmetic runs in lanes for every chunk of four plausible neighbours. The
//! equal-speed case (see `equal_speed_case`) is the common one, and its arcs come from the
//! lanes. A chunk that also holds a candidate outside it (a pair inside d_sep, unequal
//! speeds, a stopped own vehicle) is then taken lane by lane in list order: the
//! equal-speed lanes' arcs from the lanes, the others through the radian reference, as
//! `Cones::push_candidates` takes them. A chunk holding a value that `Controller::decide`
//! must name in an error goes to the scalar pass whole, which checks it in the same order.
//! Either way, arcs and extremes come out as one scalar pass over the whole list would
//! give them. The last chunk of a list is padded with copies of its last neighbour, masked out.
//!
//! # Safety
//! The one `unsafe` operation is the call of [`cone_pass_avx2`], a `#[target_feature(enable
//! = "avx2")]` function, from [`cone_pass`], which makes it only after
//! `is_x86_feature_detected!("avx2")` has returned `true` (std caches the detection). Inside,
//! every intrinsic is a safe, register-only one: no pointer loads or stores, no indexing
//! that is not bounds-checked.

use core::arch::x86_64::{
    __m256d, _mm256_add_pd, _mm256_and_pd, _mm256_andnot_pd, _mm256_blendv_pd,
    _mm256_castpd256_pd128, _mm256_cmp_pd, _mm256_div_pd, _mm256_extractf128_pd, _mm256_max_pd,
    _mm256_min_pd, _mm256_movemask_pd, _mm256_mul_pd, _mm256_or_pd, _mm256_permute2f128_pd,
    _mm256_permute_pd, _mm256_set1_pd, _mm256_set_m128d, _mm256_set_pd, _mm256_setzero_pd,
    _mm256_sqrt_pd, _mm256_sub_pd, _mm256_unpackhi_pd, _mm256_unpacklo_pd, _mm256_xor_pd,
    _mm_cvtsd_f64, _mm_cvttsd_si64, _mm_set_pd, _mm_unpackhi_pd, _CMP_EQ_OQ, _CMP_GE_OQ,
    _CMP_GT_OQ, _CMP_LE_OQ, _CMP_LT_OQ,
};

use super::{cone_pass_scalar, push_reference_cone, Cones, Extreme, PseudoArc, Run, Running};
use crate::geometry::Vec2;
use crate::sensing::Sensed;
use crate::state::MAX_MAGNITUDE;
use crate::union::MERGE_TOLERANCE;

/// Lanes per chunk.
const LANES: usize = 4;

/// Whether this CPU runs the AVX2 pass.
#[inline]
pub(crate) fn available() -> bool {
    std::is_x86_feature_detected!("avx2")
}

/// [`cone_pass_scalar`] with AVX2 where the CPU has it (else the scalar pass itself): the
/// same arcs, extremes, separation count and errors, bit for bit.
#[inline]
pub(crate) fn cone_pass<E>(
    cones: &mut Cones,
    candidates: &mut Vec<usize>,
    run: Run<'_>,
    check: &mut dyn FnMut(usize) -> Result<(), E>,
) -> Result<usize, E> {
    if !available() {
        return cone_pass_scalar(cones, candidates, run, check);
    }
    // SAFETY: the CPU supports AVX2 (checked just above), the only requirement of a
    // `#[target_feature(enable = "avx2")]` function.
    #[allow(unsafe_code)]
    unsafe {
        cone_pass_avx2(cones, candidates, run, check)
    }
}

/// Four f64 lanes of a vector, lane 0 first.
#[target_feature(enable = "avx2")]
#[inline]
fn lanes(v: __m256d) -> [f64; LANES] {
    let low = _mm256_castpd256_pd128(v);
    let high = _mm256_extractf128_pd::<1>(v);
    [
        _mm_cvtsd_f64(low),
        _mm_cvtsd_f64(_mm_unpackhi_pd(low, low)),
        _mm_cvtsd_f64(high),
        _mm_cvtsd_f64(_mm_unpackhi_pd(high, high)),
    ]
}

/// One field of four sensed vehicles, lane l from `chunk[l]`.
#[target_feature(enable = "avx2")]
#[inline]
fn gather(chunk: &[&Sensed; LANES], field: impl Fn(&Sensed) -> f64) -> __m256d {
    _mm256_set_pd(
        field(chunk[3]),
        field(chunk[2]),
        field(chunk[1]),
        field(chunk[0]),
    )
}

/// Two neighbouring fields of four sensed vehicles, as (x lanes, y lanes): one 16-byte load
/// per vehicle and a transpose, where [`gather`] would load each field alone.
#[target_feature(enable = "avx2")]
#[inline]
fn gather_pair(chunk: &[&Sensed; LANES], field: impl Fn(&Sensed) -> Vec2) -> (__m256d, __m256d) {
    let pair = |l: usize| {
        let v = field(chunk[l]);
        _mm_set_pd(v.y, v.x)
    };
    let even = _mm256_set_m128d(pair(2), pair(0)); // x0 y0 x2 y2
    let odd = _mm256_set_m128d(pair(3), pair(1)); // x1 y1 x3 y3
    (_mm256_unpacklo_pd(even, odd), _mm256_unpackhi_pd(even, odd))
}

/// The lanes set in every mask.
#[target_feature(enable = "avx2")]
#[inline]
fn all<const N: usize>(masks: [__m256d; N]) -> __m256d {
    let mut all = masks[0];
    for &m in &masks[1..] {
        all = _mm256_and_pd(all, m);
    }
    all
}

/// `if mask { a } else { b }` per lane.
#[target_feature(enable = "avx2")]
#[inline]
fn select(mask: __m256d, a: __m256d, b: __m256d) -> __m256d {
    _mm256_blendv_pd(b, a, mask)
}

/// |x| per lane (clears the sign bit, as `f64::abs`).
#[target_feature(enable = "avx2")]
#[inline]
fn abs(x: __m256d) -> __m256d {
    _mm256_andnot_pd(_mm256_set1_pd(-0.0), x)
}

/// `pseudo_angle` per lane: the same division and selects.
#[target_feature(enable = "avx2")]
#[inline]
fn pseudo_angles(x: __m256d, y: __m256d) -> __m256d {
    let zero = _mm256_setzero_pd();
    let s = _mm256_add_pd(abs(x), abs(y));
    let t = _mm256_and_pd(_mm256_cmp_pd::<_CMP_GT_OQ>(s, zero), _mm256_div_pd(x, s));
    select(
        _mm256_cmp_pd::<_CMP_GE_OQ>(y, zero),
        _mm256_sub_pd(_mm256_set1_pd(1.0), t),
        _mm256_add_pd(_mm256_set1_pd(3.0), t),
    )
}

/// The AVX2 cone pass; see the module documentation.
#[target_feature(enable = "avx2")]
fn cone_pass_avx2<E>(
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
    let Some(last) = sensed.last() else {
        return Ok(0);
    };
    let splat = _mm256_set1_pd;
    let zero = _mm256_setzero_pd();
    let (ox, oy) = (splat(own.position.x), splat(own.position.y));
    let (ux, uy) = (splat(own_dir.x), splat(own_dir.y));
    let own_speed = splat(own.speed);
    let own_moving = own.speed >= 1e-100;
    let max = splat(MAX_MAGNITUDE);
    let sign = splat(-0.0);
    let mut inside = 0;
    // One arc per neighbour at most on the lane path, plus room for the four lanes'
    // writes beyond the last arc (every lane is written; see below).
    cones.reserve(sensed.len() + LANES);
    let mut acc = Running::of(cones);
    let mut extremes = LaneExtremes::empty();
    // A chunk as a run of its own, for the two slow paths (built only there).
    let chunk_run = |base: usize, count: usize| Run {
        sensed: &sensed[base..base + count],
        first_index: first_index + base,
        ..run
    };
    for base in (0..sensed.len()).step_by(LANES) {
        let count = (sensed.len() - base).min(LANES);
        let chunk: [&Sensed; LANES] =
            core::array::from_fn(|l| sensed.get(base + l).unwrap_or(last));
        let (px, py) = gather_pair(&chunk, |n| n.position);
        let (heading, speed) = gather_pair(&chunk, |n| Vec2::new(n.heading, n.speed));
        let (dx, dy) = gather_pair(&chunk, |n| n.direction);
        let d = gather(&chunk, |n| n.d_sep);
        let ex = _mm256_mul_pd(dx, speed);
        let ey = _mm256_mul_pd(dy, speed);
        // The scalar pass's plausibility test (`cone_pass_scalar`), lane by lane.
        let sum = _mm256_add_pd(
            _mm256_add_pd(_mm256_add_pd(px, py), _mm256_add_pd(heading, speed)),
            d,
        );
        let plausible = all([
            _mm256_cmp_pd::<_CMP_EQ_OQ>(_mm256_mul_pd(sum, zero), zero),
            _mm256_cmp_pd::<_CMP_GE_OQ>(speed, zero),
            _mm256_cmp_pd::<_CMP_GT_OQ>(d, zero),
            _mm256_cmp_pd::<_CMP_LE_OQ>(abs(px), max),
            _mm256_cmp_pd::<_CMP_LE_OQ>(abs(py), max),
            _mm256_cmp_pd::<_CMP_LE_OQ>(speed, max),
            _mm256_cmp_pd::<_CMP_LE_OQ>(d, max),
        ]);
        // `may_have_cone` and `equal_speed_case`.
        let rx = _mm256_sub_pd(px, ox);
        let ry = _mm256_sub_pd(py, oy);
        let dist_sq = _mm256_add_pd(_mm256_mul_pd(rx, rx), _mm256_mul_pd(ry, ry));
        let d_sq = _mm256_mul_pd(d, d);
        let qx = _mm256_add_pd(_mm256_mul_pd(rx, ex), _mm256_mul_pd(ry, ey));
        let qy = _mm256_sub_pd(_mm256_mul_pd(ry, ex), _mm256_mul_pd(rx, ey));
        let tangent_sq = _mm256_max_pd(_mm256_sub_pd(dist_sq, d_sq), zero);
        let rejected = _mm256_and_pd(
            _mm256_cmp_pd::<_CMP_GE_OQ>(qx, zero),
            _mm256_cmp_pd::<_CMP_GE_OQ>(
                _mm256_mul_pd(_mm256_mul_pd(qx, qx), tangent_sq),
                _mm256_mul_pd(_mm256_mul_pd(qy, qy), d_sq),
            ),
        );
        let equal_speed = all([
            _mm256_cmp_pd::<_CMP_EQ_OQ>(own_speed, speed),
            _mm256_cmp_pd::<_CMP_GE_OQ>(dist_sq, d_sq),
            _mm256_cmp_pd::<_CMP_LE_OQ>(dist_sq, splat(1e60)),
            _mm256_cmp_pd::<_CMP_GE_OQ>(d, splat(1e-60)),
        ]);
        let used = (1 << count) - 1;
        let plausible_bits = _mm256_movemask_pd(plausible) & used;
        // A stopped own vehicle: no lane takes the equal-speed path.
        let equal_bits = if own_moving {
            _mm256_movemask_pd(equal_speed) & used
        } else {
            0
        };
        let candidate_bits = !(equal_bits & _mm256_movemask_pd(rejected)) & used;
        if plausible_bits != used {
            // A value that may need a named error: the chunk goes to the scalar pass, in
            // order, which checks it where `cone_pass_scalar` would.
            extremes.reduce_into(&mut acc);
            acc.store(cones);
            let chunk = chunk_run(base, count);
            inside += cone_pass_scalar(cones, candidates, chunk, &mut |k| check(base + k))?;
            cones.reserve(sensed.len() - base + LANES);
            acc = Running::of(cones);
            extremes = LaneExtremes::empty();
            continue;
        }
        // `equal_speed_arc`, every lane computed, the candidates kept.
        let tangent = _mm256_sqrt_pd(tangent_sq);
        let along = _mm256_mul_pd(qx, tangent);
        let across = _mm256_mul_pd(qy, d);
        let valid_up = _mm256_cmp_pd::<_CMP_LT_OQ>(_mm256_sub_pd(along, across), zero);
        let valid_um = _mm256_cmp_pd::<_CMP_LT_OQ>(_mm256_add_pd(along, across), zero);
        let mx = _mm256_sub_pd(_mm256_mul_pd(rx, qx), _mm256_mul_pd(ry, qy));
        let my = _mm256_add_pd(_mm256_mul_pd(rx, qy), _mm256_mul_pd(ry, qx));
        let wx = _mm256_xor_pd(
            _mm256_add_pd(_mm256_mul_pd(mx, ux), _mm256_mul_pd(my, uy)),
            sign,
        );
        let wy = _mm256_xor_pd(
            _mm256_sub_pd(_mm256_mul_pd(my, ux), _mm256_mul_pd(mx, uy)),
            sign,
        );
        let a = _mm256_sub_pd(dist_sq, _mm256_mul_pd(splat(2.0), d_sq));
        let b = _mm256_mul_pd(_mm256_mul_pd(splat(2.0), tangent), d);
        let (wax, way) = (_mm256_mul_pd(wx, a), _mm256_mul_pd(wy, a));
        let (wbx, wby) = (_mm256_mul_pd(wx, b), _mm256_mul_pd(wy, b));
        let at_x = _mm256_add_pd(_mm256_mul_pd(ex, ux), _mm256_mul_pd(ey, uy));
        let at_y = _mm256_sub_pd(_mm256_mul_pd(ey, ux), _mm256_mul_pd(ex, uy));
        let hi_x = select(valid_up, _mm256_sub_pd(wax, wby), at_x);
        let hi_y = select(valid_up, _mm256_add_pd(way, wbx), at_y);
        let lo_x = select(valid_um, _mm256_add_pd(wax, wby), at_x);
        let lo_y = select(valid_um, _mm256_sub_pd(way, wbx), at_y);
        let large_both = _mm256_cmp_pd::<_CMP_GE_OQ>(d, tangent);
        let qy_t = _mm256_mul_pd(qy, tangent);
        let qx_d = _mm256_mul_pd(qx, d);
        let large_up = _mm256_cmp_pd::<_CMP_LE_OQ>(_mm256_add_pd(qy_t, qx_d), zero);
        let large_um = _mm256_cmp_pd::<_CMP_GE_OQ>(_mm256_sub_pd(qy_t, qx_d), zero);
        let large = _mm256_or_pd(
            _mm256_or_pd(
                _mm256_and_pd(_mm256_and_pd(valid_up, valid_um), large_both),
                _mm256_and_pd(_mm256_andnot_pd(valid_um, valid_up), large_up),
            ),
            _mm256_andnot_pd(valid_up, large_um),
        );
        // `PseudoArc::new_branch_free`.
        let start = pseudo_angles(lo_x, lo_y);
        let end = pseudo_angles(hi_x, hi_y);
        let wraps_far = _mm256_cmp_pd::<_CMP_GT_OQ>(_mm256_sub_pd(start, end), splat(1.0));
        let wrap = _mm256_or_pd(
            _mm256_and_pd(large, _mm256_cmp_pd::<_CMP_LE_OQ>(end, start)),
            _mm256_andnot_pd(large, wraps_far),
        );
        let exists = _mm256_or_pd(
            _mm256_or_pd(large, _mm256_cmp_pd::<_CMP_GT_OQ>(end, start)),
            wraps_far,
        );
        // end + 4 or end + 0, as the scalar `end + 4.0 * f64::from(u8::from(wrap))`.
        let end = _mm256_add_pd(end, _mm256_and_pd(wrap, splat(4.0)));
        // The lanes in use that may have a cone (all in the equal-speed case here).
        let lane = _mm256_set_pd(3.0, 2.0, 1.0, 0.0);
        let used_lanes = _mm256_cmp_pd::<_CMP_LT_OQ>(lane, splat(count as f64));
        let candidate = _mm256_andnot_pd(_mm256_and_pd(equal_speed, rejected), used_lanes);
        let exists = _mm256_and_pd(exists, candidate);
        let exists_bits = _mm256_movemask_pd(exists);
        let reference_bits = candidate_bits & !equal_bits;
        if reference_bits != 0 {
            // A candidate outside the equal-speed case (inside d_sep, unequal speeds, a
            // stopped own vehicle): see `mixed_chunk`.
            extremes.reduce_into(&mut acc);
            let arcs = chunk_arcs([start, end, lo_x, lo_y, hi_x, hi_y], first_index + base);
            inside += mixed_chunk(
                cones,
                &mut acc,
                chunk_run(base, count),
                &arcs,
                exists_bits,
                reference_bits,
            );
            // `reserve` counts from the stored length: store the arcs taken since.
            acc.store(cones);
            cones.reserve(sensed.len() - base + LANES);
            extremes = LaneExtremes::empty();
            continue;
        }
        extremes.take(start, end, exists, exists_bits, acc.len);
        let arcs = chunk_arcs([start, end, lo_x, lo_y, hi_x, hi_y], first_index + base);
        // Every lane's arc is written at the end of the list, which advances only past the
        // arcs that exist (a store, not a branch, per lane; padding lanes never exist). All
        // four writes land in the four entries from the chunk's first (lane l writes at
        // most l entries on), so one bounds check covers them, and `& (LANES - 1)`, which
        // never changes the offset, lets the compiler see it.
        let slots = &mut cones.buf[acc.len..acc.len + LANES];
        let mut held = 0;
        for (l, arc) in arcs.iter().enumerate() {
            slots[held & (LANES - 1)] = *arc;
            held += (exists_bits >> l) as usize & 1;
        }
        acc.len += held;
    }
    extremes.reduce_into(&mut acc);
    acc.store(cones);
    Ok(inside)
}

/// The four lanes' arcs, lane l the arc of neighbour `first_source + l`, from the vectors of
/// start, end and the edges' x and y (`[start, end, lo_x, lo_y, hi_x, hi_y]`).
#[target_feature(enable = "avx2")]
#[inline]
fn chunk_arcs(vectors: [__m256d; 6], first_source: usize) -> [PseudoArc; LANES] {
    let [start, end, lo_x, lo_y, hi_x, hi_y] = vectors;
    let (start, end, lo_x, lo_y) = (lanes(start), lanes(end), lanes(lo_x), lanes(lo_y));
    let (hi_x, hi_y) = (lanes(hi_x), lanes(hi_y));
    core::array::from_fn(|l| PseudoArc {
        start: start[l],
        end: end[l],
        lo: Vec2::new(lo_x[l], lo_y[l]),
        hi: Vec2::new(hi_x[l], hi_y[l]),
        start_source: first_source + l,
        end_source: first_source + l,
    })
}

/// A chunk of plausible neighbours whose candidates include some outside the equal-speed
/// case (`reference_bits`: inside d_sep, unequal speeds, a stopped own vehicle), taken lane
/// by lane in list order as `Cones::push_candidates` takes them: an equal-speed lane's arc
/// from the lanes (`arcs`, the same bits as `equal_speed_arc`; it exists if its bit of
/// `exists_bits` is set), any other candidate through the radian reference. `acc` holds
/// the extremes of every arc before the chunk, and of every arc after it on return; the
/// return is how many of the chunk are inside their d_sep. Out of line: worlds without
/// such pairs never call it, and the common chunk keeps its registers.
#[inline(never)]
fn mixed_chunk(
    cones: &mut Cones,
    acc: &mut Running,
    run: Run<'_>,
    arcs: &[PseudoArc; LANES],
    exists_bits: i32,
    reference_bits: i32,
) -> usize {
    let mut inside = 0;
    for (l, other) in run.sensed.iter().enumerate() {
        if reference_bits >> l & 1 == 1 {
            acc.store(cones);
            let index = run.first_index + l;
            inside += usize::from(push_reference_cone(run.own, other, index, cones));
            cones.reserve(LANES);
            *acc = Running::of(cones);
        } else {
            // A rejected lane does not exist: its write is a spare entry, as in the lanes.
            let i = acc.len;
            acc.take(arcs[l], exists_bits >> l & 1 == 1);
            cones.buf[i] = arcs[l];
        }
    }
    inside
}

/// Arc index offsets of the four lanes by which lanes hold an arc: entry `m`, lane `l` is
/// the number of set bits of `m` below bit `l` (as f64: indices are far below 2^53).
const PREFIX: [[f64; LANES]; 16] = {
    let mut table = [[0.0; LANES]; 16];
    let mut m = 0;
    while m < 16 {
        let mut l = 1;
        while l < LANES {
            table[m][l] = table[m][l - 1] + ((m >> (l - 1)) & 1) as f64;
            l += 1;
        }
        m += 1;
    }
    table
};

/// The running extremes of [`Running`] (`Running::take`), one per lane: lane l holds the
/// extreme of the arcs that lane l of the chunks took, with its arc index (as f64), first
/// in list order among equals; [`LaneExtremes::reduce_into`] combines the lanes into the
/// extreme over all arcs with the same rule, so the result is the scalar pass's.
#[derive(Clone, Copy)]
struct LaneExtremes {
    first: (__m256d, __m256d),
    last: (__m256d, __m256d),
    inner_lo: (__m256d, __m256d),
    inner_hi: (__m256d, __m256d),
    near_full: __m256d,
}

impl LaneExtremes {
    /// Nothing taken in any lane: the extremes of the arcs before the pass stay in the
    /// `Running` they came from, and [`LaneExtremes::reduce_into`] weighs them against the
    /// lanes' (no index conversion on the way in).
    #[target_feature(enable = "avx2")]
    #[inline]
    fn empty() -> Self {
        let none = |empty: f64| (_mm256_set1_pd(empty), _mm256_setzero_pd());
        LaneExtremes {
            first: none(f64::INFINITY),
            last: none(f64::NEG_INFINITY),
            inner_lo: none(f64::INFINITY),
            inner_hi: none(f64::NEG_INFINITY),
            near_full: _mm256_setzero_pd(),
        }
    }

    /// `Running::take` for the four lanes' arcs (`exists`, a mask, and `exists_bits`, its
    /// bits: which exist), the first of which would be pushed at index `len`.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn take(
        &mut self,
        start: __m256d,
        end: __m256d,
        exists: __m256d,
        exists_bits: i32,
        len: usize,
    ) {
        let row = PREFIX[(exists_bits & 15) as usize];
        let len = len as f64;
        let index = _mm256_add_pd(
            _mm256_set1_pd(len),
            _mm256_set_pd(row[3], row[2], row[1], row[0]),
        );
        let near_full = _mm256_cmp_pd::<_CMP_GE_OQ>(
            _mm256_sub_pd(end, start),
            _mm256_set1_pd(4.0 - MERGE_TOLERANCE),
        );
        self.near_full = _mm256_or_pd(self.near_full, _mm256_and_pd(exists, near_full));
        let contains = _mm256_and_pd(
            exists,
            _mm256_cmp_pd::<_CMP_GT_OQ>(end, _mm256_set1_pd(4.0)),
        );
        take_lower(&mut self.first, start, index, exists);
        take_higher(&mut self.last, end, index, exists);
        take_lower(&mut self.inner_lo, start, index, contains);
        take_higher(&mut self.inner_hi, end, index, contains);
    }

    /// The lanes combined into `acc`: per extreme the best value, the lowest index among
    /// equals (the first pushed, as the scalar pass keeps it); `acc`'s own extremes come
    /// from arcs pushed before any lane's, so they win ties. In registers and conditional
    /// moves, without branches: which lane wins is a coin flip.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn reduce_into(&self, acc: &mut Running) {
        let (first, last) = (reduce::<true>(self.first), reduce::<false>(self.last));
        let (inner_lo, inner_hi) = (
            reduce::<true>(self.inner_lo),
            reduce::<false>(self.inner_hi),
        );
        acc.first.take_lower(first.value, first.index, true);
        acc.last.take_higher(last.value, last.index, true);
        acc.inner_lo
            .take_lower(inner_lo.value, inner_lo.index, true);
        acc.inner_hi
            .take_higher(inner_hi.value, inner_hi.index, true);
        acc.near_full |= _mm256_movemask_pd(self.near_full) != 0;
    }
}

/// The lowest (`LOWER`) or highest value of four lanes' (value, index) and, among the lanes
/// holding it, the lowest index. `_mm256_min_pd` and `_mm256_max_pd` are exact on the
/// values held here (finite or ±∞, never NaN).
#[target_feature(enable = "avx2")]
#[inline]
fn reduce<const LOWER: bool>((values, indices): (__m256d, __m256d)) -> Extreme {
    let value = fold_lanes::<LOWER>(values);
    let holders = _mm256_cmp_pd::<_CMP_EQ_OQ>(values, value);
    let index = fold_lanes::<true>(select(holders, indices, _mm256_set1_pd(f64::INFINITY)));
    Extreme {
        value: _mm_cvtsd_f64(_mm256_castpd256_pd128(value)),
        // Indices are whole numbers in [0, 2^53): the truncating conversion is exact, in
        // one instruction where `as usize` would add the saturation checks.
        index: _mm_cvttsd_si64(_mm256_castpd256_pd128(index)) as usize,
    }
}

/// The minimum (`LOWER`) or maximum over the four lanes, in every lane.
#[target_feature(enable = "avx2")]
#[inline]
fn fold_lanes<const LOWER: bool>(v: __m256d) -> __m256d {
    let pick = |a, b| {
        if LOWER {
            _mm256_min_pd(a, b)
        } else {
            _mm256_max_pd(a, b)
        }
    };
    let v = pick(v, _mm256_permute2f128_pd::<1>(v, v));
    pick(v, _mm256_permute_pd::<0b0101>(v))
}

/// `Extreme::take_lower` per lane.
#[target_feature(enable = "avx2")]
#[inline]
fn take_lower(extreme: &mut (__m256d, __m256d), value: __m256d, index: __m256d, eligible: __m256d) {
    let take = _mm256_and_pd(eligible, _mm256_cmp_pd::<_CMP_LT_OQ>(value, extreme.0));
    *extreme = (
        select(take, value, extreme.0),
        select(take, index, extreme.1),
    );
}

/// `Extreme::take_higher` per lane.
#[target_feature(enable = "avx2")]
#[inline]
fn take_higher(
    extreme: &mut (__m256d, __m256d),
    value: __m256d,
    index: __m256d,
    eligible: __m256d,
) {
    let take = _mm256_and_pd(eligible, _mm256_cmp_pd::<_CMP_GT_OQ>(value, extreme.0));
    *extreme = (
        select(take, value, extreme.0),
        select(take, index, extreme.1),
    );
}
