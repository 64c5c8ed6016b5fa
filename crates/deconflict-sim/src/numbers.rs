//! Numbers as configuration files may hold them: each type rejects, at parse time, the
//! values its field cannot take (NaN, ±∞, negatives, zero counts), with a message naming
//! the value. TOML accepts `nan` and `inf`; these types are where they stop.

use serde::Deserialize;

/// A finite number (rejects NaN and ±∞ at parse time).
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(try_from = "f64")]
pub struct Finite(pub f64);

impl TryFrom<f64> for Finite {
    type Error = String;
    fn try_from(v: f64) -> Result<Self, String> {
        if v.is_finite() {
            Ok(Finite(v))
        } else {
            Err(format!("{v} is not a finite number"))
        }
    }
}

/// A finite number > 0.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(try_from = "f64")]
pub struct Positive(pub f64);

impl TryFrom<f64> for Positive {
    type Error = String;
    fn try_from(v: f64) -> Result<Self, String> {
        if v.is_finite() && v > 0.0 {
            Ok(Positive(v))
        } else {
            Err(format!("{v} must be a finite number > 0"))
        }
    }
}

/// A finite number ≥ 0.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(try_from = "f64")]
pub struct NonNegative(pub f64);

impl TryFrom<f64> for NonNegative {
    type Error = String;
    fn try_from(v: f64) -> Result<Self, String> {
        if v.is_finite() && v >= 0.0 {
            Ok(NonNegative(v))
        } else {
            Err(format!("{v} must be a finite number >= 0"))
        }
    }
}

/// A vehicle count, 1 ..= 10^7.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(try_from = "i64")]
pub struct Count(pub usize);

impl TryFrom<i64> for Count {
    type Error = String;
    fn try_from(v: i64) -> Result<Self, String> {
        if (1..=10_000_000).contains(&v) {
            Ok(Count(v as usize))
        } else {
            Err(format!("{v} must be a count between 1 and 10000000"))
        }
    }
}
