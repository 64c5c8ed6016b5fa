//! A registry of avoidance methods by name: what `policy = "…"` in a scenario file and
//! `--policy` on the command line choose from.
//!
//! The engine registers the laws it owns — the paper's law, its `deconflict-live` extension
//! and no avoidance ([`Registry::laws`]); other crates add theirs ([`Registry::with`]), so
//! that the engine never names a baseline.
//!
//! A method may take numeric options ([`MethodOption`]: ORCA's time horizon, the margin of
//! `orca-margin`, eq. (42)'s ratio, …), set in a scenario's `[options]` table and checked by
//! [`Method::options`] against the keys the method declares.

use deconflict::{Live, Params};

use crate::error::SimError;
use crate::policy::{AsymmetricDeconflict, Avoidance, Deconflict, DeconflictLive, NoAvoidance};

/// What a method's policy is built from: the world's parameters, for `deconflict-live` the
/// options of a scenario's `[live]` table, and the method's numeric options.
#[derive(Clone, Debug, PartialEq)]
pub struct MethodOptions {
    /// The world's parameters.
    pub params: Params,
    /// The extension's options, if a scenario chose them (otherwise the method's
    /// recommended ones).
    pub live: Option<Live>,
    /// The method's options that were set (the others take their defaults).
    pub values: OptionValues,
}

impl MethodOptions {
    /// `params` with no `[live]` table and every option at its default.
    pub fn new(params: Params) -> Self {
        MethodOptions {
            params,
            live: None,
            values: OptionValues::default(),
        }
    }

    /// The value of `option`: the one set, else its default.
    pub fn value(&self, option: &MethodOption) -> f64 {
        self.values.get(option.key).unwrap_or(option.default)
    }
}

/// Which numbers an option accepts (every one finite).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OptionRange {
    /// > 0.
    Positive,
    /// ≥ 0.
    NonNegative,
    /// In [0, 1].
    Fraction,
    /// In (0, 1].
    Share,
}

impl OptionRange {
    fn accepts(self, v: f64) -> bool {
        v.is_finite()
            && match self {
                OptionRange::Positive => v > 0.0,
                OptionRange::NonNegative => v >= 0.0,
                OptionRange::Fraction => (0.0..=1.0).contains(&v),
                OptionRange::Share => v > 0.0 && v <= 1.0,
            }
    }

    fn describe(self) -> &'static str {
        match self {
            OptionRange::Positive => "a finite number > 0",
            OptionRange::NonNegative => "a finite number >= 0",
            OptionRange::Fraction => "a number in [0, 1]",
            OptionRange::Share => "a number in (0, 1]",
        }
    }
}

/// One numeric option of a method: a key of a scenario's `[options]` table (the same key as
/// in a campaign's `[[variant]]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MethodOption {
    /// Key, e.g. `"time_horizon"`.
    pub key: &'static str,
    /// Unit and meaning, for help texts.
    pub summary: &'static str,
    /// Value when the key is not set.
    pub default: f64,
    /// Accepted values.
    pub range: OptionRange,
}

/// Option values by key, in the order they were set (checked by [`Method::options`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OptionValues(Vec<(String, f64)>);

impl OptionValues {
    /// The value set for `key`, if any.
    pub fn get(&self, key: &str) -> Option<f64> {
        self.0.iter().find(|(k, _)| k == key).map(|&(_, v)| v)
    }

    /// Every key and value set, in order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, f64)> + '_ {
        self.0.iter().map(|(k, v)| (k.as_str(), *v))
    }

    /// No value set.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// Builds a method's policy.
pub type MakePolicy = fn(&MethodOptions) -> Box<dyn Avoidance>;

/// One avoidance method: its name, what it is, and how to build its policy.
#[derive(Clone, Copy, Debug)]
pub struct Method {
    /// Name in scenario files, campaigns and results, e.g. `"orca"`.
    pub name: &'static str,
    /// One line for help texts.
    pub summary: &'static str,
    /// The numeric options it takes (`[options]` in a scenario file).
    pub options: &'static [MethodOption],
    make: MakePolicy,
}

impl PartialEq for Method {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
    }
}

impl Method {
    /// A method named `name` whose policies `make` builds.
    pub const fn new(name: &'static str, summary: &'static str, make: MakePolicy) -> Self {
        Method {
            name,
            summary,
            options: &[],
            make,
        }
    }

    /// The method taking `options`.
    pub const fn with_options(self, options: &'static [MethodOption]) -> Self {
        Method { options, ..self }
    }

    /// `values` (key, number) checked against the method's options: every key known, every
    /// number in range. `field` names the table in errors (e.g. `"options"`).
    pub fn options<'a>(
        &self,
        values: impl IntoIterator<Item = (&'a str, f64)>,
        field: &str,
    ) -> Result<OptionValues, SimError> {
        let mut out = OptionValues::default();
        for (key, v) in values {
            let Some(option) = self.options.iter().find(|o| o.key == key) else {
                let known: Vec<String> = self
                    .options
                    .iter()
                    .map(|o| format!("{:?}", o.key))
                    .collect();
                return Err(SimError::invalid(
                    format!("{field}.{key}"),
                    if known.is_empty() {
                        format!("policy {:?} takes no options", self.name)
                    } else {
                        format!(
                            "unknown option of policy {:?} (expected one of {})",
                            self.name,
                            known.join(", ")
                        )
                    },
                ));
            };
            if !option.range.accepts(v) {
                return Err(SimError::invalid(
                    format!("{field}.{key}"),
                    format!("{v} must be {}", option.range.describe()),
                ));
            }
            if out.get(key).is_none() {
                out.0.push((key.to_string(), v));
            }
        }
        Ok(out)
    }

    /// A fresh instance of the method's policy.
    pub fn policy(&self, options: &MethodOptions) -> Box<dyn Avoidance> {
        (self.make)(options)
    }
}

/// The paper's law.
pub const PAPER_LAW: Method = Method::new("deconflict", "the paper's law, eqs. (21)-(29)", |_| {
    Box::new(Deconflict)
});

/// The `deconflict-live` extension, with a scenario's options or the recommended ones.
pub const LIVE_LAW: Method = Method::new(
    "deconflict-live",
    "the paper's law with a horizon, a shared rotation sense and a margin (docs/beyond-the-paper.md)",
    |o| {
        Box::new(match o.live {
            Some(live) => DeconflictLive { live },
            None => DeconflictLive::recommended(&o.params),
        })
    },
);

/// eq. (42)'s ratio: the fraction of u_max allowed for desired right turns.
pub const RIGHT_FRACTION: MethodOption = MethodOption {
    key: "right_fraction",
    summary: "fraction of u_max allowed for desired right turns, eq. (42)",
    default: 0.5,
    range: OptionRange::Fraction,
};

/// The paper's law with the asymmetric saturation of eq. (42) (Sec. IV-C), option
/// `right_fraction` (default ½, the paper's).
pub const ASYMMETRIC_LAW: Method = Method::new(
    "deconflict-asym",
    "the paper's law with u_d limited to [-right_fraction u_max, u_max] first, eq. (42)",
    |o| {
        Box::new(AsymmetricDeconflict {
            right_fraction: o.value(&RIGHT_FRACTION),
        })
    },
)
.with_options(&[RIGHT_FRACTION]);

/// No avoidance: every vehicle flies its desired control.
pub const NO_AVOIDANCE: Method = Method::new(
    "none",
    "no avoidance: the desired control, limited to u_max",
    |_| Box::new(NoAvoidance),
);

/// Methods by name, in the order they were added.
#[derive(Clone, Debug)]
pub struct Registry {
    methods: Vec<Method>,
}

impl Registry {
    /// The laws the engine owns: the paper's law, `deconflict-live`, no avoidance and the
    /// paper's eq. (42) variant (`deconflict-asym`).
    pub fn laws() -> Self {
        Registry {
            methods: vec![PAPER_LAW, LIVE_LAW, NO_AVOIDANCE, ASYMMETRIC_LAW],
        }
    }

    /// The registry with `method` added (replacing one of the same name).
    pub fn with(mut self, method: Method) -> Self {
        match self.methods.iter_mut().find(|m| m.name == method.name) {
            Some(slot) => *slot = method,
            None => self.methods.push(method),
        }
        self
    }

    /// The method named `name`; the error (field `field`) lists the known names.
    pub fn get(&self, name: &str, field: &str) -> Result<Method, SimError> {
        self.methods
            .iter()
            .find(|m| m.name == name)
            .copied()
            .ok_or_else(|| {
                let known: Vec<String> = self.names().map(|n| format!("{n:?}")).collect();
                SimError::invalid(
                    field,
                    format!(
                        "unknown policy {name:?} (expected one of {})",
                        known.join(", ")
                    ),
                )
            })
    }

    /// The names, in registration order.
    pub fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.methods.iter().map(|m| m.name)
    }

    /// Every method, in registration order.
    pub fn methods(&self) -> &[Method] {
        &self.methods
    }
}
