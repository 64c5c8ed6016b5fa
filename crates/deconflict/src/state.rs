//! Vehicle state of the unicycle model, eq. (1):
//!
//! ```text
//! d/dt [x, y, ψ]ᵀ = [v cos ψ, v sin ψ, u]ᵀ,    −u_max ≤ u ≤ u_max     (1), (2)
//! ```
//! The paper takes one speed v for all vehicles; here each vehicle carries its own (v ≥ 0;
//! v = 0 is a static obstacle).

use crate::error::{check, Error};
use crate::geometry::Vec2;

/// The working range of lengths and speeds: positions, speeds and separations larger than
/// this in magnitude are rejected by [`VehicleState::validate`], [`crate::Params::validate`]
/// and every control call, with an error naming the field.
///
/// The cone geometry multiplies squared lengths and speeds (|r|² |v|² and the like); within
/// 1e30 those products stay below 1e120, far from f64's overflow at 1.8e308, so every
/// decision is finite (the robustness property tests draw magnitudes up to this bound). A
/// head-on pair at speed 1e305 would overflow and be reported conflict-free. Units are the
/// caller's: scale metres to kilometres, or the reverse, to stay within it.
pub const MAX_MAGNITUDE: f64 = 1e30;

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

    /// Checks a state: every value finite, `|x|, |y| ≤` [`MAX_MAGNITUDE`] and
    /// `0 ≤ speed ≤` [`MAX_MAGNITUDE`]; the error names the field.
    pub fn validate(&self) -> Result<(), Error> {
        let within = |v: f64| v.abs() <= MAX_MAGNITUDE;
        check("x", self.position.x, within, "|x| <= 1e30")?;
        check("y", self.position.y, within, "|y| <= 1e30")?;
        check("heading", self.heading, |_| true, "finite")?;
        check(
            "speed",
            self.speed,
            |v| (0.0..=MAX_MAGNITUDE).contains(&v),
            "0 <= speed <= 1e30",
        )?;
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
