//! Theorem 2: the initial separation that guarantees a two-vehicle encounter ends without
//! collision even from conflict.
//!
//! ```text
//! d_min = d_sep √(4v / (u_max d_sep) + 1)                                   (40)
//! d_min² + (2v/u_max)² = (2v/u_max + d_sep)²                                (41)
//! ```

use crate::error::{check, Error};
use crate::live::Live;

/// d_min of eq. (40) for two vehicles of speed `speed` turning at most `u_max`.
///
/// Errors: non-finite values, `speed < 0`, `u_max <= 0` (the bound is infinite for a vehicle
/// that cannot turn while moving), `d_sep <= 0`.
#[doc(alias = "d_min")]
pub fn theorem2_min_separation(speed: f64, u_max: f64, d_sep: f64) -> Result<f64, Error> {
    let v = check("speed", speed, |v| v >= 0.0, "speed >= 0")?;
    let u = check("u_max", u_max, |u| u > 0.0, "u_max > 0")?;
    let d = check("d_sep", d_sep, |d| d > 0.0, "d_sep > 0")?;
    Ok(d * (4.0 * v / (u * d) + 1.0).sqrt())
}

/// The two-vehicle bound of eq. (40) for the exit rule of `live` (`docs/beyond-the-paper.md`,
/// "Theorem 2 for deconflict-live"): two vehicles of speed `speed` that start at least this
/// far apart never collide. With [`Exit::Nearest`](crate::Exit::Nearest) it is eq. (40); with the shared or the pair
/// sense of bias b a vehicle may take the far exit while |β| < b/4, and the relative path (a circle of
/// radius ρ = 2v/u_max at most) then needs
///
/// ```text
/// d_min(b) = ρ s + √(ρ² s² + d_sep² + 2 d_sep ρ),   s = sin(b/4),  ρ = 2v/u_max
/// ```
/// A sufficient bound, not a tight one (it takes the largest ρ at the largest |β|).
/// Errors as [`theorem2_min_separation`], and an invalid `live`.
pub fn live_min_separation(speed: f64, u_max: f64, d_sep: f64, live: &Live) -> Result<f64, Error> {
    let paper = theorem2_min_separation(speed, u_max, d_sep)?;
    live.validate()?;
    // Both senses take the far exit only while |β| < b/4 (two vehicles of equal speed).
    let Some(bias) = live.exit.bias() else {
        return Ok(paper);
    };
    let s = (0.25 * bias).sin();
    let rho = 2.0 * speed / u_max;
    Ok(rho * s + (rho * rho * s * s + paper * paper).sqrt())
}
