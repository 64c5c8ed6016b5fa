//! The crate's one error type: which field of which input held which bad value.

use core::fmt;

/// What was wrong with a value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ErrorKind {
    /// NaN or ±∞.
    NotFinite,
    /// Finite but outside the documented range; the string states the range.
    OutOfRange(&'static str),
}

/// A rejected input: names the field, the offending value and, for sensed vehicles, which one.
///
/// Every constructor and every control call validates its inputs and returns this instead of
/// producing a NaN or panicking.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Error {
    /// Field name as spelled in this crate's API (`"d_sep"`, `"speed"`, `"u_desired"`, …).
    pub field: &'static str,
    /// The value that was rejected.
    pub value: f64,
    /// Why it was rejected.
    pub kind: ErrorKind,
    /// Index of the sensed vehicle in the slice passed to the control call, when the bad
    /// value came from one; `None` for the vehicle's own state and for parameters.
    pub neighbour: Option<usize>,
}

impl Error {
    pub(crate) fn not_finite(field: &'static str, value: f64) -> Self {
        Error {
            field,
            value,
            kind: ErrorKind::NotFinite,
            neighbour: None,
        }
    }

    pub(crate) fn out_of_range(field: &'static str, value: f64, range: &'static str) -> Self {
        Error {
            field,
            value,
            kind: ErrorKind::OutOfRange(range),
            neighbour: None,
        }
    }

    pub(crate) fn for_neighbour(mut self, index: usize) -> Self {
        self.neighbour = Some(index);
        self
    }
}

/// Checks that `value` is finite and satisfies `ok`, else names `field` and `range`.
pub(crate) fn check(
    field: &'static str,
    value: f64,
    ok: impl FnOnce(f64) -> bool,
    range: &'static str,
) -> Result<f64, Error> {
    if !value.is_finite() {
        Err(Error::not_finite(field, value))
    } else if !ok(value) {
        Err(Error::out_of_range(field, value, range))
    } else {
        Ok(value)
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(i) = self.neighbour {
            write!(f, "sensed vehicle {i}: ")?;
        }
        match self.kind {
            ErrorKind::NotFinite => write!(f, "{} = {} is not finite", self.field, self.value),
            ErrorKind::OutOfRange(range) => {
                write!(
                    f,
                    "{} = {} is out of range (expected {range})",
                    self.field, self.value
                )
            }
        }
    }
}

impl std::error::Error for Error {}
