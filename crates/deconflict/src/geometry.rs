//! Planar vectors and angle arithmetic shared by every part of the law.
//!
//! ```text
//! e(ψ) = [cos ψ, sin ψ]ᵀ          unit vector of heading ψ, eq. (4) divided by v
//! a × b = a_x b_y − a_y b_x       signed area; > 0 when b is counter-clockwise of a
//! ```
//! Angles are radians, counter-clockwise from +x. Headings are stored as given and
//! wrapped only where a function says so.

use core::f64::consts::{PI, TAU};
use core::ops::{Add, Mul, Neg, Sub};

/// A planar vector (position in metres-or-units, velocity in units/s).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Vec2 {
    /// x component.
    pub x: f64,
    /// y component.
    pub y: f64,
}

impl Vec2 {
    /// The zero vector.
    pub const ZERO: Vec2 = Vec2 { x: 0.0, y: 0.0 };

    /// Builds a vector from its components.
    #[inline]
    pub const fn new(x: f64, y: f64) -> Self {
        Vec2 { x, y }
    }

    /// The unit vector e(ψ) = [cos ψ, sin ψ] of heading `psi` (eq. (4) with v = 1).
    #[inline]
    pub fn from_angle(psi: f64) -> Self {
        let (s, c) = psi.sin_cos();
        Vec2 { x: c, y: s }
    }

    /// Dot product a · b.
    #[inline]
    pub fn dot(self, other: Vec2) -> f64 {
        self.x * other.x + self.y * other.y
    }

    /// Signed cross product a × b (positive when `other` is counter-clockwise of `self`).
    #[doc(alias = "perp_dot")]
    #[inline]
    pub fn cross(self, other: Vec2) -> f64 {
        self.x * other.y - self.y * other.x
    }

    /// Squared length ‖a‖².
    #[inline]
    pub fn length_squared(self) -> f64 {
        self.dot(self)
    }

    /// Length ‖a‖.
    #[inline]
    pub fn length(self) -> f64 {
        self.x.hypot(self.y)
    }

    /// Direction ∠a in (−π, π]; 0 for the zero vector (callers decide what that means).
    #[inline]
    pub fn angle(self) -> f64 {
        self.y.atan2(self.x)
    }

    /// Rotates by the angle whose cosine and sine are given (no trigonometry).
    #[inline]
    pub fn rotate_by(self, cos: f64, sin: f64) -> Vec2 {
        Vec2::new(self.x * cos - self.y * sin, self.x * sin + self.y * cos)
    }

    /// `true` when both components are finite.
    #[inline]
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

impl Add for Vec2 {
    type Output = Vec2;
    #[inline]
    fn add(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x + o.x, self.y + o.y)
    }
}

impl Sub for Vec2 {
    type Output = Vec2;
    #[inline]
    fn sub(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}

impl Neg for Vec2 {
    type Output = Vec2;
    #[inline]
    fn neg(self) -> Vec2 {
        Vec2::new(-self.x, -self.y)
    }
}

impl Mul<f64> for Vec2 {
    type Output = Vec2;
    #[inline]
    fn mul(self, k: f64) -> Vec2 {
        Vec2::new(self.x * k, self.y * k)
    }
}

/// Wraps an angle to [0, 2π).
///
/// Exact for inputs already in range; never returns 2π (rounding of `x mod 2π` can, and is
/// folded back to 0).
#[inline]
pub fn wrap_to_tau(angle: f64) -> f64 {
    if (0.0..TAU).contains(&angle) {
        return angle;
    }
    let r = angle.rem_euclid(TAU);
    if r >= TAU {
        0.0
    } else {
        r
    }
}

/// Wraps an angle to (−π, π].
#[inline]
pub fn wrap_to_pi(angle: f64) -> f64 {
    let r = wrap_to_tau(angle);
    if r > PI {
        r - TAU
    } else {
        r
    }
}

/// A set of headings: the open arc (lo, lo + width), measured counter-clockwise.
///
/// `lo` is in [0, 2π); `width` is in (0, 2π]. So `hi()` may exceed 2π — the arc then
/// passes through heading 0. A width of exactly 2π is the whole circle except `lo` itself,
/// which only happens in the degenerate cases documented on [`heading_cone`](crate::reference::heading_cone).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HeadingArc {
    /// Clockwise-most heading of the arc (its right edge, ψ⁻ of eq. (21)), in [0, 2π).
    pub lo: f64,
    /// Angular width in (0, 2π].
    pub width: f64,
}

impl HeadingArc {
    /// Counter-clockwise-most heading (its left edge, ψ⁺ of eq. (21)): `lo + width`, possibly ≥ 2π.
    #[inline]
    pub fn hi(&self) -> f64 {
        self.lo + self.width
    }

    /// `true` when heading `psi` lies strictly inside the arc (edges are conflict-free: the
    /// inequality of eq. (10) is strict).
    pub fn contains(&self, psi: f64) -> bool {
        let offset = wrap_to_tau(psi - self.lo);
        offset > 0.0 && offset < self.width
    }
}
