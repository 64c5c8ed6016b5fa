//! Collisions, conflicts and closest approach: Definitions 1–2, Lemma 1, eqs. (5)–(20).
//!
//! ```text
//! r = r_j − r_i                         relative position, i to j           (5)
//! v = v_i − v_j                         relative velocity, opposite sense   (6)
//! r(t) = r − v t                        both flying straight                (8)
//! collision:  ‖r‖ < d_sep                                                    (9)
//! conflict:   not a collision, and min_{t>0} ‖r(t)‖ < d_sep                 (10)
//! t_c = ‖r‖ cos β / ‖v‖                 time of closest approach            (15)
//! ‖r(t_c)‖ = ‖r‖ |sin β|                distance of closest approach         (18)
//! no conflict ⇔ |β| ≥ α,  β = ∠v − ∠r,  α = arcsin(d_sep / ‖r‖)       (11)–(13)
//! ```
//! eq. (15) gives a negative t_c when the vehicles are separating (|β| > π/2); eq. (10) takes
//! the minimum over t > 0 only, so [`Relative::closest_approach`] clamps t_c at 0. This is what makes
//! Lemma 1's "|β| ≥ α" right for |β| > π/2, where ‖r‖|sin β| alone could be small.

use crate::geometry::Vec2;
use crate::state::VehicleState;

/// Time and distance of closest approach with both vehicles flying straight (eqs. (14)–(18)).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ClosestApproach {
    /// t_c of eq. (15), clamped to ≥ 0: 0 when the vehicles are not closing (or v = 0).
    pub time: f64,
    /// ‖r(t_c)‖, eq. (18): the infimum of ‖r(t)‖ over t ≥ 0.
    pub distance: f64,
}

/// A pair seen from the own vehicle i: relative position r = r_j − r_i (eq. (5)) and
/// relative velocity v = v_i − v_j (eq. (6)), the two quantities every pair test is made of.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Relative {
    /// r = r_j − r_i, eq. (5).
    pub position: Vec2,
    /// v = v_i − v_j, eq. (6) (opposite sense to r's rate: r(t) = r − v t, eq. (8)).
    pub velocity: Vec2,
}

impl Relative {
    /// `other` seen from `own`.
    #[inline]
    pub fn between(own: &VehicleState, other: &VehicleState) -> Self {
        Relative {
            position: other.position - own.position,
            velocity: own.velocity() - other.velocity(),
        }
    }

    /// Closest approach with both flying straight, eqs. (14)–(18), for t ≥ 0.
    ///
    /// Computed by projection (t_c = r·v / ‖v‖², eq. (15) without the angle), which stays
    /// exact for coincident vehicles and zero relative velocity (t_c = 0, distance ‖r‖).
    pub fn closest_approach(&self) -> ClosestApproach {
        let (r, v) = (self.position, self.velocity);
        let vv = v.length_squared();
        let closing = r.dot(v);
        if vv == 0.0 || closing <= 0.0 {
            return ClosestApproach {
                time: 0.0,
                distance: r.length(),
            };
        }
        let time = closing / vv;
        ClosestApproach {
            time,
            distance: (r - v * time).length(),
        }
    }

    /// Definition 1, eq. (9): ‖r‖ < d_sep.
    #[inline]
    pub fn is_collision(&self, d_sep: f64) -> bool {
        self.position.length_squared() < d_sep * d_sep
    }

    /// Definition 2, eq. (10): not a collision now, and flying straight they would come
    /// closer than `d_sep` at some t > 0 — written without angles: closing (r·v > 0) and
    /// ‖r × v‖² < d_sep² ‖v‖² (the miss distance ‖r‖|sin β| of eq. (18) below d_sep).
    ///
    /// Symmetric in the two vehicles (Sec. IV-A): swapping them negates both r and v.
    #[inline]
    pub fn is_conflict(&self, d_sep: f64) -> bool {
        let (r, v) = (self.position, self.velocity);
        if self.is_collision(d_sep) {
            return false;
        }
        let closing = r.dot(v);
        if closing <= 0.0 {
            return false;
        }
        let miss = r.cross(v);
        miss * miss < d_sep * d_sep * v.length_squared()
    }

    /// β and α of Lemma 1. `None` when they are undefined: inside d_sep (α would need
    /// arcsin of a value > 1) or for zero relative velocity (∠v undefined).
    pub fn cone_angles(&self, d_sep: f64) -> Option<ConeAngles> {
        let (r, v) = (self.position, self.velocity);
        let dist = r.length();
        if dist < d_sep || dist == 0.0 || v.length_squared() == 0.0 {
            return None;
        }
        let beta = crate::geometry::wrap_to_pi(v.angle() - r.angle());
        Some(ConeAngles {
            beta,
            alpha: (d_sep / dist).min(1.0).asin(),
        })
    }
}

/// Angles of Lemma 1: β = ∠v − ∠r wrapped to (−π, π] (eq. (12)) and the cone half-width
/// α = arcsin(d_sep/‖r‖) (eqs. (13), (20)).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ConeAngles {
    /// β of eq. (12), rad, in (−π, π]. Positive when v is counter-clockwise of r.
    pub beta: f64,
    /// α of eq. (13), rad, in (0, π/2].
    pub alpha: f64,
}
