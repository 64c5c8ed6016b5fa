//! The `deconflict-live` options as written in scenario files (`[live]`) and campaign
//! variants (`policy = "deconflict-live"`), resolved once into [`deconflict::Live`].

use deconflict::{Exit, Live, Params};
use serde::Deserialize;

use crate::error::SimError;
use crate::numbers::NonNegative;

/// Look-ahead as written: seconds (> 0) or the word `"infinite"` (the paper's Definition 2).
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(try_from = "HorizonText")]
pub enum HorizonSpec {
    /// τ in seconds.
    Seconds(f64),
    /// No horizon.
    Infinite,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum HorizonText {
    Number(f64),
    Word(String),
}

impl TryFrom<HorizonText> for HorizonSpec {
    type Error = String;
    fn try_from(v: HorizonText) -> Result<Self, String> {
        match v {
            HorizonText::Number(t) if t.is_finite() && t > 0.0 => Ok(HorizonSpec::Seconds(t)),
            HorizonText::Number(t) => Err(format!(
                "{t} must be a finite number of seconds > 0 or \"infinite\""
            )),
            HorizonText::Word(w) if w == "infinite" => Ok(HorizonSpec::Infinite),
            HorizonText::Word(w) => Err(format!(
                "{w:?} must be a number of seconds > 0 or \"infinite\""
            )),
        }
    }
}

/// Exit rule names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ExitSpec {
    /// The paper's nearer exit.
    Nearest,
    /// The shared rotation sense (see [`Exit::SharedSense`]).
    SharedSense,
    /// The sense of the most urgent pair (see [`Exit::PairSense`]).
    PairSense,
}

/// The options of `deconflict-live` as written; every key optional, defaults from
/// [`Live::recommended`] for the run's u_max and ε.
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LiveSpec {
    /// τ, s, or "infinite" (default 2π/u_max).
    pub horizon: Option<HorizonSpec>,
    /// Keep full cones within turning reach (default false).
    pub near_field: Option<bool>,
    /// "shared-sense" (default), "pair-sense" or "nearest".
    pub exit: Option<ExitSpec>,
    /// Bias of the shared sense, rad, in [0, π) (default 0.5).
    pub bias: Option<NonNegative>,
    /// Cone widening δ, rad, in [0, π) (default ε).
    pub widening: Option<NonNegative>,
}

impl LiveSpec {
    /// The options for `params`, validated; `field` prefixes error names (e.g. "live").
    pub fn resolve(&self, params: &Params, field: &str) -> Result<Live, SimError> {
        let mut live = Live::recommended(params.u_max, params.epsilon);
        match self.horizon {
            Some(HorizonSpec::Seconds(t)) => live.horizon = Some(t),
            Some(HorizonSpec::Infinite) => live.horizon = None,
            None => {}
        }
        if let Some(near) = self.near_field {
            live.near_field = near;
        }
        let recommended_bias = match live.exit {
            Exit::SharedSense { bias } | Exit::PairSense { bias } => bias,
            _ => 0.5,
        };
        let bias = self.bias.map_or(recommended_bias, |b| b.0);
        live.exit = match self.exit {
            Some(ExitSpec::Nearest) if self.bias.is_some() => {
                return Err(SimError::invalid(
                    format!("{field}.bias"),
                    "bias does not apply to exit = \"nearest\"",
                ))
            }
            Some(ExitSpec::Nearest) => Exit::Nearest,
            Some(ExitSpec::PairSense) => Exit::PairSense { bias },
            Some(ExitSpec::SharedSense) => Exit::SharedSense { bias },
            None => match live.exit {
                Exit::PairSense { .. } => Exit::PairSense { bias },
                Exit::SharedSense { .. } => Exit::SharedSense { bias },
                recommended => recommended,
            },
        };
        if let Some(w) = self.widening {
            live.widening = w.0;
        }
        live.validate()
            .map_err(|e| SimError::invalid(format!("{field}.{}", e.field), e.to_string()))?;
        Ok(live)
    }
}
