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
    /// A vehicle at (x, y) heading along +x (ψ = 0) at the paper's speed v = 1; set the rest
    /// with [`VehicleState::with_heading`] and [`VehicleState::with_speed`]:
    ///
    /// ```
    /// # use deconflict::VehicleState;
    /// let state = VehicleState::at(10.0, 0.0).with_heading(std::f64::consts::PI).with_speed(0.5);
    /// assert!(state.validate().is_ok());
    /// ```
    /// Values are checked by [`VehicleState::validate`], which every controller call runs.
    pub const fn at(x: f64, y: f64) -> Self {
        VehicleState {
            position: Vec2::new(x, y),
            heading: 0.0,
            speed: 1.0,
        }
    }

    /// Checks a state: every value finite, `speed ≥ 0`; the error names the field.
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

    /// The same vehicle flying heading `heading` (rad) instead.
    #[inline]
    pub const fn with_heading(self, heading: f64) -> Self {
        VehicleState { heading, ..self }
    }

    /// The same vehicle at speed `speed` (≥ 0; 0 is a static obstacle) instead.
    #[inline]
    pub const fn with_speed(self, speed: f64) -> Self {
        VehicleState { speed, ..self }
    }
}
