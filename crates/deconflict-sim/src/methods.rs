//! A registry of avoidance methods by name: what `policy = "…"` in a scenario file and
//! `--policy` on the command line choose from.
//!
//! The engine registers the laws it owns — the paper's law, its `deconflict-live` extension
//! and no avoidance ([`Registry::laws`]); other crates add theirs ([`Registry::with`]), so
//! that the engine never names a baseline.

use deconflict::{Live, Params};

use crate::error::SimError;
use crate::policy::{Avoidance, Deconflict, DeconflictLive, NoAvoidance};

/// What a method's policy is built from: the world's parameters and, for
/// `deconflict-live`, the options of a scenario's `[live]` table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MethodOptions {
    /// The world's parameters.
    pub params: Params,
    /// The extension's options, if a scenario chose them (otherwise the method's
    /// recommended ones).
    pub live: Option<Live>,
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
            make,
        }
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
    /// The laws the engine owns: the paper's law, `deconflict-live` and no avoidance.
    pub fn laws() -> Self {
        Registry {
            methods: vec![PAPER_LAW, LIVE_LAW, NO_AVOIDANCE],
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
