//! Vehicle state of the unicycle model, eq. (1):
//!
//! ```text
//! d/dt [x, y, ψ]ᵀ = [v cos ψ, v sin ψ, u]ᵀ,    −u_max ≤ u ≤ u_max     (1), (2)
//! ```
//! The paper takes one speed v for all vehicles; here each vehicle carries its own (v ≥ 0;
//! v = 0 is a static obstacle).

use crate::error::{check, Error};
use crate::geometry::Vec2;

/// What a controller knows of one vehicle: position r (eq. (3)), heading ψ and speed v.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct VehicleState {
    /// Position r = [x, y] (eq. (3)), in length units (the paper's "units").
    pub position: Vec2,
    /// Heading ψ in radians, counter-clockwise from +x. Any finite value; not wrapped.
    pub heading: f64,
    /// Speed v ≥ 0 in length units per second (paper: v = 1).
    pub speed: f64,
}

impl VehicleState {
    /// Validating constructor: every value finite, `speed ≥ 0`.
    pub fn new(x: f64, y: f64, heading: f64, speed: f64) -> Result<Self, Error> {
        let state = VehicleState {
            position: Vec2::new(x, y),
            heading,
            speed,
        };
        state.validate()?;
        Ok(state)
    }

    /// Checks a state built field by field (e.g. deserialized).
    pub fn validate(&self) -> Result<(), Error> {
        check("x", self.position.x, |_| true, "finite")?;
        check("y", self.position.y, |_| true, "finite")?;
        check("heading", self.heading, |_| true, "finite")?;
        check("speed", self.speed, |v| v >= 0.0, "speed >= 0")?;
        Ok(())
    }

    /// Velocity vector v = v e(ψ), eq. (4).
    #[inline]
    pub fn velocity(&self) -> Vec2 {
        Vec2::from_angle(self.heading) * self.speed
    }

    /// The same vehicle flying heading `heading` instead.
    #[inline]
    pub fn with_heading(&self, heading: f64) -> Self {
        VehicleState { heading, ..*self }
    }
}
