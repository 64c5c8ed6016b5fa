//! Theorem 2: the initial separation that guarantees a two-vehicle encounter ends without
//! collision even from conflict.
//!
//! ```text
//! d_min = d_sep √(4v / (u_max d_sep) + 1)                                   (40)
//! d_min² + (2v/u_max)² = (2v/u_max + d_sep)²                                (41)
//! ```

use crate::error::{check, Error};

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
