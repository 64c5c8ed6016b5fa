//! The control function F of eq. (27): its nine triples, continuity (a Lipschitz bound),
//! condition (38), the bound |u| ≤ u_max (eq. (2)) and left/right antisymmetry.

use std::f64::consts::TAU;

use deconflict::{control_function, Params, Piece, Saturation};
use proptest::prelude::*;

use crate::support::config;

const SEED_CONTINUITY: u64 = 0x2008_0027;
const SEED_CONDITION_38: u64 = 0x2008_0038;
const SEED_BOUNDED: u64 = 0x2008_0002;
const SEED_ANTISYMMETRY: u64 = 0x2008_0026;
const SEED_TRIPLES: u64 = 0x2008_0003;

fn params(u_max: f64, epsilon: f64, saturation: Saturation) -> Params {
    Params {
        d_sep: 2.0,
        u_max,
        epsilon,
        saturation,
        ..Params::default()
    }
    .validated()
    .unwrap()
}

/// The nine triples (γ⁺, γ⁻, u) of eq. (27).
fn triples(u_d: f64, u_max: f64, e: f64) -> [(f64, f64, f64); 9] {
    [
        (e, e, u_d),
        (TAU, e, u_d),
        (e, TAU, u_d),
        (0.0, e, u_max),
        (0.0, TAU, u_max),
        (-e / 2.0, e / 2.0, u_max),
        (e, 0.0, -u_max),
        (TAU, 0.0, -u_max),
        (e / 2.0, -e / 2.0, -u_max),
    ]
}

fn assert_triples(u_d: f64, u_max: f64, e: f64) {
    let p = params(u_max, e, Saturation::Symmetric);
    for (gp, gm, u) in triples(u_d, u_max, e) {
        assert_eq!(
            control_function(gp, gm, u_d, &p).0,
            u,
            "F({gp}, {gm}; u_d = {u_d}, u_max = {u_max}, ε = {e})"
        );
    }
}

/// Fig. 3's parameters and a spread of u_d, u_max, ε.
#[test]
fn nine_triples_exactly() {
    for (u_max, e) in [(1.0, 0.1), (0.3, 0.01), (2.5, 0.5), (1.0, 1e-4), (0.0, 0.1)] {
        for k in [-1.0, -0.5, -0.1, 0.0, 0.5, 0.999, 1.0] {
            assert_triples(k * u_max, u_max, e);
        }
    }
}

proptest! {
    #![proptest_config(config(256, SEED_TRIPLES))]

    #[test]
    fn nine_triples_exactly_random(u_max in 0.0..10.0f64, e in 1e-4..1.5f64, k in -1.0..=1.0f64) {
        assert_triples(k * u_max, u_max, e);
    }
}

/// The pieces of F between the triples are the straight blends the triples imply.
#[test]
fn bands_blend_linearly() {
    let p = params(1.0, 0.1, Saturation::Symmetric);
    let u_d = 0.5; // Fig. 3
    for t in [0.25, 0.5, 0.75] {
        let g = 0.1 * t;
        let right_band = control_function(g, 1.0, u_d, &p);
        assert!((right_band.0 - (1.0 + (u_d - 1.0) * t)).abs() < 1e-15);
        assert_eq!(right_band.1, Piece::RightBand);
        let left_band = control_function(1.0, g, u_d, &p);
        assert!((left_band.0 - (-1.0 + (u_d + 1.0) * t)).abs() < 1e-15);
        assert_eq!(left_band.1, Piece::LeftBand);
    }
    assert_eq!(control_function(0.2, 0.2, u_d, &p), (u_d, Piece::Desired));
    assert_eq!(control_function(-0.5, 3.0, u_d, &p), (1.0, Piece::FullLeft));
    assert_eq!(
        control_function(3.0, -0.5, u_d, &p),
        (-1.0, Piece::FullRight)
    );
    assert_eq!(control_function(0.05, 0.05, u_d, &p).1, Piece::Corner);
    // Beyond 2π F keeps its value (extension by constant neighbours).
    assert_eq!(control_function(9.0, 9.0, u_d, &p).0, u_d);
    assert_eq!(
        control_function(0.05, 9.0, u_d, &p).0,
        control_function(0.05, TAU, u_d, &p).0
    );
}

/// Lipschitz constant claimed in law.rs: |ΔF| ≤ (4 u_max / ε)(|Δγ⁺| + |Δγ⁻|). The 1e-12 absorbs
/// rounding of the blends (values are O(u_max) ≤ 10, so a few ulps are ≪ 1e-12).
fn lipschitz_ok(a: (f64, f64), b: (f64, f64), u_d: f64, p: &Params) -> bool {
    let fa = control_function(a.0, a.1, u_d, p).0;
    let fb = control_function(b.0, b.1, u_d, p).0;
    let bound = 4.0 * p.u_max / p.epsilon * ((a.0 - b.0).abs() + (a.1 - b.1).abs()) + 1e-12;
    (fa - fb).abs() <= bound
}

fn in_domain(g: (f64, f64)) -> bool {
    g.0 + g.1 >= 0.0 && g.0 <= TAU && g.1 <= TAU
}

/// Continuity on a grid over the domain γ⁺ + γ⁻ ≥ 0, γ± ≤ 2π: a coarse grid over all of it and
/// a fine grid over the corner [−ε, 2ε]², comparing each point with its right, upper and
/// diagonal neighbours.
#[test]
fn continuous_on_grid() {
    for (u_max, e) in [(1.0, 0.1), (2.0, 0.02), (0.5, 1.0)] {
        let p = params(u_max, e, Saturation::Symmetric);
        for u_d in [-u_max, -0.3 * u_max, 0.0, 0.5 * u_max, u_max] {
            let grids = [(-TAU, TAU, 600usize), (-e, 2.0 * e, 600usize)];
            for (lo, hi, n) in grids {
                let h = (hi - lo) / n as f64;
                for i in 0..=n {
                    for j in 0..=n {
                        let a = (lo + i as f64 * h, lo + j as f64 * h);
                        for b in [
                            (a.0 + h, a.1),
                            (a.0, a.1 + h),
                            (a.0 + h, a.1 + h),
                            (a.0 + h, a.1 - h),
                        ] {
                            if in_domain(a) && in_domain(b) {
                                assert!(
                                    lipschitz_ok(a, b, u_d, &p),
                                    "jump between {a:?} and {b:?} (u_d {u_d}, u_max {u_max}, ε {e})"
                                );
                            }
                        }
                    }
                }
            }
        }
    }
}

/// Raw material for a point of the domain: per coordinate, wide ([−2π, 2π]) or near the corner.
fn raw_point() -> impl Strategy<Value = [(bool, f64); 2]> {
    [
        (any::<bool>(), -1.0..=1.0f64),
        (any::<bool>(), -1.0..=1.0f64),
    ]
}

/// A point of the domain γ⁺ + γ⁻ ≥ 0 from `raw_point`: each coordinate in [−2π, 2π] or in
/// [−1.5ε, 2.5ε]; mirrored through the origin when below the diagonal γ⁺ + γ⁻ = 0.
fn domain_point(raw: [(bool, f64); 2], e: f64) -> (f64, f64) {
    let c = |(wide, x): (bool, f64)| if wide { x * TAU } else { 0.5 * e + 2.0 * e * x };
    let (a, b) = (c(raw[0]), c(raw[1]));
    if a + b >= 0.0 {
        (a, b)
    } else {
        (-a, -b)
    }
}

proptest! {
    #![proptest_config(config(2048, SEED_CONTINUITY))]

    /// Random nearby pairs in the domain, any saturated u_d.
    #[test]
    fn continuous_random_pairs(
        u_max in 0.0..5.0f64,
        e in 1e-3..1.0f64,
        k in -1.0..=1.0f64,
        raw in raw_point(),
        dir in 0.0..TAU,
        len in 0.0..0.05f64,
    ) {
        let p = params(u_max, e, Saturation::Symmetric);
        let a = domain_point(raw, e);
        let b = (a.0 + len * e * dir.cos(), a.1 + len * e * dir.sin());
        prop_assume!(in_domain(a) && in_domain(b));
        prop_assert!(lipschitz_ok(a, b, k * u_max, &p));
    }
}

fn saturation() -> impl Strategy<Value = Saturation> {
    prop_oneof![
        Just(Saturation::Symmetric),
        Just(Saturation::PAPER_ASYMMETRIC),
        (0.0..=1.0f64).prop_map(|right_fraction| Saturation::Asymmetric { right_fraction }),
    ]
}

proptest! {
    #![proptest_config(config(2048, SEED_CONDITION_38))]

    /// Condition (38): γ⁺ = 0 ⇒ u ≥ 0 and γ⁻ = 0 ⇒ u ≤ 0, for u_d saturated by eq. (28) or
    /// eq. (42) with a random ratio, over the whole admissible range of the other γ (≥ 0 by
    /// eq. (29)).
    #[test]
    fn condition_38(
        u_max in 0.0..5.0f64,
        e in 1e-3..1.0f64,
        sat in saturation(),
        raw in -15.0..15.0f64,
        other in prop_oneof![0.0..TAU, 0.0..2.0f64, Just(0.0)],
    ) {
        let p = params(u_max, e, sat);
        let (u_d, _) = p.saturate_desired(raw).unwrap();
        let (lo, hi) = p.desired_limits();
        prop_assert!(lo <= u_d && u_d <= hi);
        let other = other * e; // scale so the corner is well sampled
        prop_assert!(control_function(0.0, other, u_d, &p).0 >= 0.0, "γ⁺ = 0, γ⁻ = {}", other);
        prop_assert!(control_function(other, 0.0, u_d, &p).0 <= 0.0, "γ⁻ = 0, γ⁺ = {}", other);
    }
}

proptest! {
    #![proptest_config(config(2048, SEED_BOUNDED))]

    /// eq. (2): |u| ≤ u_max for every finite input, on the domain and off it.
    #[test]
    fn bounded_by_u_max(
        u_max in 0.0..5.0f64,
        e in 1e-6..10.0f64,
        sat in saturation(),
        raw in -1e3..1e3f64,
        gp in prop_oneof![-1e6..1e6f64, -1.0..1.0f64],
        gm in prop_oneof![-1e6..1e6f64, -1.0..1.0f64],
    ) {
        let p = params(u_max, e, sat);
        let (u_d, _) = p.saturate_desired(raw).unwrap();
        let u = control_function(gp, gm, u_d, &p).0;
        prop_assert!(u.is_finite() && u.abs() <= u_max, "F({}, {}) = {}", gp, gm, u);
    }
}

proptest! {
    #![proptest_config(config(2048, SEED_ANTISYMMETRY))]

    /// Left and right are treated alike: F(a, b; u_d) = −F(b, a; −u_d) (symmetric saturation).
    /// Exact: the corner triangulation is symmetric and each blend's mirror rounds identically.
    #[test]
    fn antisymmetric(
        u_max in 0.0..5.0f64,
        e in 1e-3..1.0f64,
        k in -1.0..=1.0f64,
        raw in raw_point(),
    ) {
        let p = params(u_max, e, Saturation::Symmetric);
        let (a, b) = domain_point(raw, e);
        let u_d = k * u_max;
        prop_assert_eq!(control_function(a, b, u_d, &p).0, -control_function(b, a, -u_d, &p).0);
    }
}
