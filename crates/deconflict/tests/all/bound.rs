//! Theorem 2: d_min of eq. (40), its derivation eq. (41), and the worst case of its proof.

use std::f64::consts::PI;

use deconflict::bounds::theorem2_min_separation;
use deconflict::pair::Relative;
use deconflict::{Controller, Params, Situation, Turn, VehicleState};
use proptest::prelude::*;

use crate::support::{as_sensed, config};

const SEED_EQ41: u64 = 0x2008_0041;

#[test]
fn paper_values_give_two_root_three() {
    // v = 1, u_max = 1, d_sep = 2 (Sec. V): d_min = 2 √(4·1/(1·2) + 1) = 2√3.
    assert_eq!(
        theorem2_min_separation(1.0, 1.0, 2.0).unwrap(),
        2.0 * 3f64.sqrt()
    );
    // A vehicle that does not move needs only d_sep.
    assert_eq!(theorem2_min_separation(0.0, 1.0, 2.0).unwrap(), 2.0);
}

proptest! {
    #![proptest_config(config(1024, SEED_EQ41))]

    /// eq. (41): d_min² + (2v/u_max)² = (2v/u_max + d_sep)², to 1e-12 relative (a handful of
    /// roundings of O(1)-conditioned arithmetic).
    #[test]
    fn eq41_identity(v in 0.0..100.0f64, u_max in 1e-3..10.0f64, d_sep in 1e-3..100.0f64) {
        let d_min = theorem2_min_separation(v, u_max, d_sep).unwrap();
        let radius2 = 2.0 * v / u_max;
        let lhs = d_min * d_min + radius2 * radius2;
        let rhs = (radius2 + d_sep) * (radius2 + d_sep);
        prop_assert!((lhs - rhs).abs() <= 1e-12 * rhs, "{} vs {}", lhs, rhs);
        prop_assert!(d_min >= d_sep);
    }
}

/// The worst case of the proof: head-on (β = 0). β is the same for both vehicles, and both
/// turn the same way at full rate (here left, the crate's tie-break), u_1 = u_2 = u_max.
#[test]
fn head_on_worst_case_both_turn_left_at_u_max() {
    let p = Params::default();
    let d_min = theorem2_min_separation(1.0, p.u_max, p.d_sep).unwrap();
    for dist in [d_min, 5.0, 20.0] {
        let a = VehicleState::at(0.0, 0.0);
        let b = VehicleState::at(dist, 0.0).with_heading(PI);
        let (ab, ba) = (
            Relative::between(&a, &b).cone_angles(2.0).unwrap(),
            Relative::between(&b, &a).cone_angles(2.0).unwrap(),
        );
        assert_eq!(ab.beta, 0.0);
        assert_eq!(ba.beta, 0.0);
        for (own, other) in [(a, b), (b, a)] {
            let d = Controller::new(p)
                .unwrap()
                .decide(&own, -1.0, &as_sensed(&[other], p.d_sep))
                .unwrap();
            assert_eq!(d.gammas.situation, Situation::Conflict { exit: Turn::Left });
            assert!(d.gammas.gamma_plus < 0.0);
            assert_eq!(d.u, p.u_max, "{d:?}");
        }
    }
}
