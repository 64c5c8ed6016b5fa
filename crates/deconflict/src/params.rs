//! Controller parameters (Sec. V's values are the defaults).

use crate::error::{check, Error};
use crate::live::Live;

/// How the desired turn rate u_d is limited before it enters the control function F.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Saturation {
    /// eq. (28): −u_max ≤ u_d ≤ u_max.
    Symmetric,
    /// eq. (42) with its ratio as a parameter: −`right_fraction`·u_max ≤ u_d ≤ u_max.
    ///
    /// The paper prints `right_fraction = 1/2`. Favouring left turns breaks the parallel-flight
    /// deadlock of Sec. IV-C, at the cost of right-turn authority outside conflict.
    /// Range: 0 ≤ `right_fraction` ≤ 1 (1 is the symmetric law).
    Asymmetric {
        /// Fraction of u_max allowed for desired right (clockwise) turns.
        right_fraction: f64,
    },
}

impl Saturation {
    /// The paper's asymmetric variant, eq. (42): ratio 1/2.
    pub const PAPER_ASYMMETRIC: Saturation = Saturation::Asymmetric {
        right_fraction: 0.5,
    };
}

/// Parameters of the avoidance law. Start from [`Params::default`] (the paper's values), set
/// fields by name and call [`Params::validated`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Params {
    /// d_sep: minimum allowed distance between centres (Definition 1), length units.
    /// Default 2 (Sec. V). Range: > 0. Per-pair values may override it in a control call.
    pub d_sep: f64,
    /// u_max: turn-rate limit of eq. (2), rad/s. Default 1. Range: ≥ 0 (Theorem 1 holds for
    /// any u_max ≥ 0; with 0 the vehicle cannot turn at all).
    pub u_max: f64,
    /// ε: width of the transition band of F, eq. (27), rad. Default 0.1. Range: > 0 (and in
    /// practice well below π). Larger ε lowers the coupling gain (Sec. IV-C).
    pub epsilon: f64,
    /// Saturation of u_d: eq. (28) (default) or eq. (42).
    pub saturation: Saturation,
    /// Options beyond the paper (`deconflict-live`); the default, [`Live::PAPER`], is the
    /// paper's law bit for bit.
    #[cfg_attr(feature = "serde", serde(default))]
    pub live: Live,
}

impl Default for Params {
    /// The paper's values (Sec. V): d_sep = 2, u_max = 1 rad/s, ε = 0.1 rad, eq. (28).
    fn default() -> Self {
        Params {
            d_sep: 2.0,
            u_max: 1.0,
            epsilon: 0.1,
            saturation: Saturation::Symmetric,
            live: Live::PAPER,
        }
    }
}

impl Params {
    /// The parameters if they are valid ([`Params::validate`]), for construction by field:
    ///
    /// ```
    /// # use deconflict::Params;
    /// let params = Params { d_sep: 3.0, u_max: 0.5, ..Params::default() }.validated()?;
    /// assert!(Params { epsilon: -1.0, ..params }.validated().is_err());
    /// # Ok::<(), deconflict::Error>(())
    /// ```
    pub fn validated(self) -> Result<Self, Error> {
        self.validate()?;
        Ok(self)
    }

    /// The same parameters with the recommended options of `deconflict-live` for their u_max
    /// and ε ([`Live::recommended`]): the extension in one call,
    /// `Controller::new(Params::default().deconflict_live())`.
    pub fn deconflict_live(self) -> Self {
        Params {
            live: Live::recommended(self.u_max, self.epsilon),
            ..self
        }
    }

    /// The same parameters with the extension's options `live` (validated).
    pub fn with_live(self, live: Live) -> Result<Self, Error> {
        let params = Params { live, ..self };
        params.validate()?;
        Ok(params)
    }

    /// Checks every field: finite, 0 < d_sep ≤ 1e30, 0 ≤ u_max ≤ 1e30, ε > 0, 0 ≤ right_fraction ≤ 1, and
    /// the extension's options ([`Live::validate`]).
    pub fn validate(&self) -> Result<(), Error> {
        self.live.validate()?;
        let max = crate::state::MAX_MAGNITUDE;
        check(
            "d_sep",
            self.d_sep,
            |d| d > 0.0 && d <= max,
            "0 < d_sep <= 1e30",
        )?;
        check(
            "u_max",
            self.u_max,
            |u| (0.0..=max).contains(&u),
            "0 <= u_max <= 1e30",
        )?;
        check("epsilon", self.epsilon, |e| e > 0.0, "epsilon > 0")?;
        if let Saturation::Asymmetric { right_fraction } = self.saturation {
            check(
                "right_fraction",
                right_fraction,
                |f| (0.0..=1.0).contains(&f),
                "0 <= right_fraction <= 1",
            )?;
        }
        Ok(())
    }

    /// Lower and upper limits of the saturated u_d: eq. (28) or eq. (42).
    pub fn desired_limits(&self) -> (f64, f64) {
        match self.saturation {
            Saturation::Symmetric => (-self.u_max, self.u_max),
            Saturation::Asymmetric { right_fraction } => (-right_fraction * self.u_max, self.u_max),
        }
    }

    /// Saturates a desired turn rate by eq. (28) or eq. (42). The returned flag says whether
    /// the limit was active. NaN or ∞ is an error, not a limit.
    #[doc(alias = "saturate")]
    pub fn saturate_desired(&self, u_desired: f64) -> Result<(f64, bool), Error> {
        check("u_desired", u_desired, |_| true, "finite")?;
        let (lo, hi) = self.desired_limits();
        // max/min rather than clamp: unvalidated Params (lo > hi) must not panic.
        let clamped = u_desired.max(lo).min(hi);
        Ok((clamped, clamped != u_desired))
    }
}
