//! Symmetry of conflict (Sec. IV-A: "the vehicles always agree on whether a conflict exists
//! between them"), which the proof of Theorem 1 relies on.

use std::f64::consts::TAU;

use deconflict::pair::Relative;
use deconflict::reference::heading_cone;
use deconflict::VehicleState;
use proptest::prelude::*;

use crate::support::{circle_distance, cone_margin, config, heading_grid, pair, robust};

const SEED_SYMMETRY: u64 = 0x2008_4001;

proptest! {
    #![proptest_config(config(1024, SEED_SYMMETRY))]

    /// For random pairs with any speeds (either stopped, equal, unequal), at any distance
    /// (inside d_sep too, where the cone is the closing headings, also a symmetric relation):
    /// * is_conflict(i, j) == is_conflict(j, i), exactly;
    /// * ψ_i ∈ cone_i(j) ⇔ ψ_j ∈ cone_j(i), for ψ_i round the circle, except where either
    ///   heading is within EDGE_TOL of its cone's edge (there rounding decides);
    /// * outside d_sep, cone membership is Definition 2 (is_conflict);
    /// * β and α of Lemma 1 are the same for both (proof of Theorem 2).
    #[test]
    fn conflict_is_symmetric(
        (own, other, d_sep, _speeds) in pair(0.0..30.0),
        own_stopped in prop::bool::weighted(0.1),
        offset in 0.0..TAU,
    ) {
        let own = if own_stopped { VehicleState { speed: 0.0, ..own } } else { own };
        for psi_i in heading_grid(36, offset) {
            let i = own.with_heading(psi_i);
            let j = other;
            prop_assert_eq!(Relative::between(&i, &j).is_conflict(d_sep), Relative::between(&j, &i).is_conflict(d_sep));
            prop_assert_eq!(Relative::between(&i, &j).is_collision(d_sep), Relative::between(&j, &i).is_collision(d_sep));

            let in_i = heading_cone(&i, &j, d_sep).contains(i.heading);
            let in_j = heading_cone(&j, &i, d_sep).contains(j.heading);
            let robust_i = robust(|p| cone_margin(&i, p, &j, d_sep), i.heading);
            let robust_j = robust(|p| cone_margin(&j, p, &i, d_sep), j.heading);
            if robust_i.is_some() && robust_j.is_some() {
                prop_assert_eq!(in_i, in_j, "ψ_i {} ψ_j {}", i.heading, j.heading);
                if !Relative::between(&i, &j).is_collision(d_sep) {
                    prop_assert_eq!(in_i, Relative::between(&i, &j).is_conflict(d_sep));
                }
            }

            match (Relative::between(&i, &j).cone_angles(d_sep), Relative::between(&j, &i).cone_angles(d_sep)) {
                (Some(a), Some(b)) => {
                    prop_assert!(circle_distance(a.beta, b.beta) < 1e-12, "{:?} {:?}", a, b);
                    prop_assert_eq!(a.alpha, b.alpha);
                }
                (None, None) => {}
                (a, b) => prop_assert!(false, "cone_angles defined one way only: {:?} {:?}", a, b),
            }
        }
    }
}
