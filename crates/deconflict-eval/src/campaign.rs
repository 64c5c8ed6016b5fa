//! Comparison campaigns: which avoidance methods fly which scenario families, at which sizes
//! and seeds. Data, like the scenario files: a TOML file validated at parse time (unknown
//! keys, NaN, ∞ and out-of-range numbers are errors naming the field), or a built-in preset.
//!
//! ```text
//! name = "smoke"
//! methods = ["none", "deconflict", "orca", "cbf", "bands"]   # built-ins or [[variant]] names
//! seeds = 3                                                  # seeds 0, 1, 2 unless a family overrides
//! dt = 0.01                                                  # s, default 0.01
//! [params]                                                   # d_sep, u_max, epsilon (paper defaults)
//! [[variant]]                                                # a parameterised baseline
//! name = "orca-tau10"
//! policy = "orca"
//! time_horizon = 10.0
//! [[family]]
//! kind = "circle_swap"                                       # see FamilySpec
//! sizes = [2, 8, 32]
//! seeds = 1
//! ```
//! Every run is one (method, family, n, seed); runs are numbered in the order family → size →
//! seed → method, so the same scenario is flown by every method back to back. Each scenario is
//! built as a value ([`Campaign::scenario`]: listed vehicles and generators of the engine,
//! the same types a scenario file is parsed into); [`Campaign::scenario_text`] prints it as a
//! file that `deconflict run` flies identically (tested for every family).

use core::f64::consts::{PI, TAU};
use std::fmt::Write as _;

use deconflict::{Live, Params, Vec2, VehicleState};
use serde::Deserialize;

use deconflict_baselines::{Cbf, HeadingBands, Orca, OrcaWithMargin};
use deconflict_sim::{
    bearing, sensing_toml, AsymmetricDeconflict, Avoidance, Count, Deconflict, DeconflictLive,
    DesiredPlan, ExitSpec, Generator, GoalPoint, HorizonSpec, LiveSpec, NoAvoidance, NonNegative,
    OptionValues, Positive, Scenario, SensingSpec, SensorModel, Settings, SimError, SplitMix64,
    VehiclePlan, PAPER_LAW,
};

/// The built-in smoke campaign (`campaigns/smoke.toml`): seconds on two cores.
pub const SMOKE: &str = include_str!("../../../campaigns/smoke.toml");
/// The published campaign (`campaigns/full.toml`): about a quarter of an hour on two cores.
pub const FULL: &str = include_str!("../../../campaigns/full.toml");

/// The built-in methods, in their usual order.
pub const BUILT_IN_METHODS: [&str; 6] = [
    "none",
    "deconflict",
    "deconflict-live",
    "orca",
    "cbf",
    "bands",
];

/// A campaign file as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignFile {
    /// Short name (default: the file stem or preset name).
    pub name: Option<String>,
    /// Methods to compare: built-in names or `[[variant]]` names, each once.
    pub methods: Vec<String>,
    /// Seeds per (family, size): 0, 1, …, seeds − 1 (a family may override).
    pub seeds: Count,
    /// Time step, s (default 0.01, the paper's).
    pub dt: Option<Positive>,
    /// Sensing range, units (default: everyone senses everyone, the paper's setting).
    pub sensing_range: Option<Positive>,
    /// Imperfect sensing of every run (default: perfect); a family's `sensing` table
    /// overrides keys of it. `range` in it is `sensing_range`.
    pub sensing: Option<SensingSpec>,
    /// Controller and vehicle parameters shared by every method.
    pub params: Option<CampaignParams>,
    /// Parameterised baselines.
    #[serde(default)]
    pub variant: Vec<VariantSpec>,
    /// Scenario families.
    pub family: Vec<FamilySpec>,
}

/// Parameters shared by every method (defaults: the paper's, Sec. V).
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignParams {
    /// d_sep, units (default 2).
    pub d_sep: Option<Positive>,
    /// u_max, rad/s (default 1).
    pub u_max: Option<Positive>,
    /// ε of the paper's law, rad (default 0.1).
    pub epsilon: Option<Positive>,
}

/// A named, parameterised method.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "policy", rename_all = "snake_case", deny_unknown_fields)]
pub enum VariantSpec {
    /// The paper's law with the asymmetric saturation of eq. (42): u_d limited to
    /// [−right_fraction · u_max, u_max] before the law (the paper's fix of Sec. IV-C for
    /// vehicles flying side by side, each kept from turning toward the other).
    Deconflict {
        /// Method name.
        name: String,
        /// Ratio of eq. (42), in [0, 1] (default 0.5, the paper's).
        right_fraction: Option<NonNegative>,
    },
    /// `deconflict-live` with its own options (`docs/beyond-the-paper.md`); every key
    /// optional, defaults those of the built-in `deconflict-live`. The keys are those of
    /// [`LiveSpec`], spelt out because serde cannot `flatten` into a variant that denies
    /// unknown fields.
    #[serde(rename = "deconflict-live")]
    DeconflictLive {
        /// Method name.
        name: String,
        /// τ, s, or "infinite" (default 2π/u_max).
        horizon: Option<HorizonSpec>,
        /// Keep full cones within turning reach (default false).
        near_field: Option<bool>,
        /// "shared-sense" (default), "pair-sense" or "nearest".
        exit: Option<ExitSpec>,
        /// Bias of the shared sense, rad (default 0.5).
        bias: Option<NonNegative>,
        /// Cone widening, rad (default ε).
        widening: Option<NonNegative>,
    },
    /// ORCA with its own time horizon and heading gain.
    Orca {
        /// Method name used in `methods` and in the results.
        name: String,
        /// τ, s (default 5).
        time_horizon: Option<Positive>,
        /// k_ψ, 1/s (default 2).
        heading_gain: Option<Positive>,
        /// ORCA's radii inflated by this fraction of d_sep (default 0: none), a safety margin
        /// for the unicycle's lag behind the velocity ORCA asks for.
        margin: Option<NonNegative>,
    },
    /// The CBF filter with its own parameters.
    Cbf {
        /// Method name.
        name: String,
        /// l, units (default 0.5).
        lookahead: Option<Positive>,
        /// γ, 1/s (default 1).
        gamma: Option<Positive>,
        /// σ, in (0, 1] (default 0.5).
        share: Option<Positive>,
    },
}

/// A scenario family as written. `sizes` are vehicle counts; `seeds` overrides the
/// campaign's; `duration` (s) overrides the family's default; `name` defaults to the kind.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum FamilySpec {
    /// Antipodal swap: n vehicles evenly on a circle, each seeking the opposite point.
    /// Radius max(`min_radius`, n·`spacing`/2π); `jitter` > 0 moves each start along the
    /// circle by up to ±jitter/2 of the spacing and turns its heading by up to ±jitter/2 · 0.2
    /// rad (seeded); with jitter = 0 the swap is exactly symmetric and seed-independent.
    /// Default duration 2R + 40 s.
    CircleSwap {
        /// Family name.
        name: Option<String>,
        /// Vehicle counts.
        sizes: Vec<Count>,
        /// Seeds (override).
        seeds: Option<Count>,
        /// Duration override, s.
        duration: Option<Positive>,
        /// Imperfect sensing of this family's runs: keys override the campaign's `[sensing]`.
        sensing: Option<SensingSpec>,
        /// Arc length between neighbours on the circle, units (default 3).
        spacing: Option<Positive>,
        /// Smallest radius, units (default 10).
        min_radius: Option<Positive>,
        /// Perturbation, fraction of the spacing, in [0, 1] (default 0).
        jitter: Option<NonNegative>,
    },
    /// n vehicles with random starts and goals, both uniform in a disc of radius R (starts at
    /// least `min_spacing` apart, goals too, each goal at least R from its start), headed at
    /// the goal with ±`jitter` rad, goal seeking; a seeded `non_cooperative_fraction` of them
    /// ignore the others. Default duration 2R + 60 s.
    RandomDisc {
        /// Family name.
        name: Option<String>,
        /// Vehicle counts.
        sizes: Vec<Count>,
        /// Seeds (override).
        seeds: Option<Count>,
        /// Duration override, s.
        duration: Option<Positive>,
        /// Imperfect sensing of this family's runs: keys override the campaign's `[sensing]`.
        sensing: Option<SensingSpec>,
        /// Disc radius, units (default 25).
        radius: Option<Positive>,
        /// Heading jitter around the bearing to the goal, ± rad (default 0.3).
        jitter: Option<NonNegative>,
        /// Least distance between two starts and between two goals, units (default 1.5 d_sep).
        min_spacing: Option<Positive>,
        /// Fraction of non-cooperative vehicles, [0, 1] (default 0).
        non_cooperative_fraction: Option<NonNegative>,
    },
    /// `flows` (2: perpendicular, 4: from the compass points) streams through the origin,
    /// n/flows vehicles each, `spacing` apart along the stream with a seeded ±`jitter` units,
    /// lead vehicles `distance` from the origin; path following (eq. (43)). Default duration
    /// distance + (n/flows)·spacing + 40 s.
    CrossingFlows {
        /// Family name.
        name: Option<String>,
        /// Vehicle counts (multiples of `flows`).
        sizes: Vec<Count>,
        /// Seeds (override).
        seeds: Option<Count>,
        /// Duration override, s.
        duration: Option<Positive>,
        /// Imperfect sensing of this family's runs: keys override the campaign's `[sensing]`.
        sensing: Option<SensingSpec>,
        /// 2 or 4.
        flows: Count,
        /// Spacing along a stream, units (default 5).
        spacing: Option<Positive>,
        /// Lead vehicle's distance from the origin, units (default 12).
        distance: Option<Positive>,
        /// Along-stream jitter, ± units (default 1; must leave the spacing ≥ d_sep).
        jitter: Option<NonNegative>,
    },
    /// Two vehicles head-on, `separation` apart, the second offset sideways by a seeded
    /// uniform value in ±`max_offset`; path following. Default duration separation/2 + 30 s.
    HeadOn {
        /// Family name.
        name: Option<String>,
        /// Seeds (override).
        seeds: Option<Count>,
        /// Duration override, s.
        duration: Option<Positive>,
        /// Imperfect sensing of this family's runs: keys override the campaign's `[sensing]`.
        sensing: Option<SensingSpec>,
        /// Initial distance, units (default 20).
        separation: Option<Positive>,
        /// Largest lateral offset, units (default 1.5).
        max_offset: Option<NonNegative>,
    },
    /// A fast vehicle behind a slow one on (nearly) the same line: lateral offset seeded in
    /// ±`max_offset`; path following. Default duration separation/(fast − slow) + 30 s.
    Overtaking {
        /// Family name.
        name: Option<String>,
        /// Seeds (override).
        seeds: Option<Count>,
        /// Duration override, s.
        duration: Option<Positive>,
        /// Imperfect sensing of this family's runs: keys override the campaign's `[sensing]`.
        sensing: Option<SensingSpec>,
        /// Initial distance, units (default 8).
        separation: Option<Positive>,
        /// Speed of the trailing vehicle (default 1.5).
        fast_speed: Option<Positive>,
        /// Speed of the leading vehicle (default 0.7).
        slow_speed: Option<Positive>,
        /// Largest lateral offset, units (default 1.5).
        max_offset: Option<NonNegative>,
    },
    /// n vehicles in a disc, every pair initially in conflict (the paper's Fig. 7 set-up),
    /// path following. Default duration 30 s.
    RandomConflicted {
        /// Family name.
        name: Option<String>,
        /// Vehicle counts.
        sizes: Vec<Count>,
        /// Seeds (override).
        seeds: Option<Count>,
        /// Duration override, s.
        duration: Option<Positive>,
        /// Imperfect sensing of this family's runs: keys override the campaign's `[sensing]`.
        sensing: Option<SensingSpec>,
        /// Disc radius, units (default 8).
        radius: Option<Positive>,
        /// Heading jitter around inward, ± rad (default 0.35).
        jitter: Option<NonNegative>,
    },
}

/// An avoidance method of a campaign.
#[derive(Clone, Debug)]
pub struct Method {
    /// Name in the results ("deconflict", "orca-tau10", …).
    pub name: String,
    /// What it is.
    pub kind: MethodKind,
}

/// The policy behind a [`Method`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MethodKind {
    /// No avoidance.
    None,
    /// The paper's law.
    Deconflict,
    /// The paper's law extended by these options (`deconflict-live`).
    DeconflictLive(Live),
    /// The paper's law with eq. (42)'s saturation at this ratio.
    DeconflictAsymmetric {
        /// Fraction of u_max allowed for desired right turns.
        right_fraction: f64,
    },
    /// ORCA through dodgy_2d.
    Orca(Orca),
    /// ORCA with every separation inflated by a margin.
    OrcaMargin {
        /// τ and k_ψ.
        orca: Orca,
        /// Margin, fraction of d_sep.
        margin: f64,
    },
    /// The CBF filter (l, γ, σ).
    Cbf {
        /// l, units.
        lookahead: f64,
        /// γ, 1/s.
        gamma: f64,
        /// σ.
        share: f64,
    },
    /// Heading bands.
    Bands,
}

impl Method {
    /// A fresh policy, and for the CBF filter a handle on its failure counter.
    pub fn build(&self) -> (Box<dyn Avoidance>, Option<Cbf>) {
        match self.kind {
            MethodKind::None => (Box::new(NoAvoidance), None),
            MethodKind::Deconflict => (Box::new(Deconflict), None),
            MethodKind::DeconflictLive(live) => (Box::new(DeconflictLive { live }), None),
            MethodKind::DeconflictAsymmetric { right_fraction } => {
                (Box::new(AsymmetricDeconflict { right_fraction }), None)
            }
            MethodKind::Orca(o) => (Box::new(o), None),
            MethodKind::OrcaMargin { orca, margin } => {
                (Box::new(OrcaWithMargin { orca, margin }), None)
            }
            MethodKind::Cbf {
                lookahead,
                gamma,
                share,
            } => {
                let cbf = Cbf::default()
                    .with_lookahead(lookahead)
                    .with_gamma(gamma)
                    .with_share(share);
                (Box::new(cbf.clone()), Some(cbf))
            }
            MethodKind::Bands => (Box::new(HeadingBands), None),
        }
    }
}

impl Method {
    /// What a scenario file needs to fly this method exactly as the campaign does: its
    /// `policy = "…"` line (a name of [`crate::registry`]), which goes among the top-level
    /// keys, and its `[options]` or `[live]` table (possibly empty), which goes at the end.
    fn scenario_policy(&self) -> (String, String) {
        let options = |keys: &[(&str, f64)]| {
            let mut t = String::from("[options]\n");
            for (k, v) in keys {
                let _ = writeln!(t, "{k} = {v:?}");
            }
            t
        };
        let (name, table) = match self.kind {
            MethodKind::None => ("none", String::new()),
            MethodKind::Deconflict => ("deconflict", String::new()),
            MethodKind::DeconflictLive(live) => ("deconflict-live", live_toml(&live)),
            MethodKind::DeconflictAsymmetric { right_fraction } => (
                "deconflict-asym",
                options(&[("right_fraction", right_fraction)]),
            ),
            MethodKind::Orca(o) => (
                "orca",
                options(&[
                    ("time_horizon", o.time_horizon),
                    ("heading_gain", o.heading_gain),
                ]),
            ),
            MethodKind::OrcaMargin { orca, margin } => (
                "orca-margin",
                options(&[
                    ("time_horizon", orca.time_horizon),
                    ("heading_gain", orca.heading_gain),
                    ("margin", margin),
                ]),
            ),
            MethodKind::Cbf {
                lookahead,
                gamma,
                share,
            } => (
                "cbf",
                options(&[("lookahead", lookahead), ("gamma", gamma), ("share", share)]),
            ),
            MethodKind::Bands => ("bands", String::new()),
        };
        (format!("policy = \"{name}\"\n"), table)
    }
}

/// The `[live]` table of a scenario file that flies exactly these options.
fn live_toml(live: &Live) -> String {
    let horizon = live
        .horizon
        .map_or_else(|| "\"infinite\"".to_string(), |t| format!("{t:?}"));
    let mut exit = format!("exit = \"{}\"", live.exit.name());
    if let Some(bias) = live.exit.bias() {
        exit.push_str(&format!("\nbias = {bias:?}"));
    }
    format!(
        "[live]\nhorizon = {horizon}\nnear_field = {}\n{exit}\nwidening = {:?}\n",
        live.near_field, live.widening
    )
}

/// Goal seeking as campaigns fly it: capture radius 1, gain 1.
fn goal_seeking(goal: GoalPoint) -> DesiredPlan {
    DesiredPlan::Goal {
        goal,
        radius: 1.0,
        gain: 1.0,
    }
}

/// [`goal_seeking`] as a scenario file writes it.
fn goal_toml(goal: GoalPoint) -> String {
    match goal {
        GoalPoint::At(g) => format!(
            "{{ kind = \"goal\", goal = [{:?}, {:?}], radius = 1.0, gain = 1.0 }}",
            g.x, g.y
        ),
        _ => "{ kind = \"goal\", antipode = true, radius = 1.0, gain = 1.0 }".to_string(),
    }
}

/// A validated scenario family.
#[derive(Clone, Debug)]
pub struct Family {
    /// Name in the results.
    pub name: String,
    /// Vehicle counts.
    pub sizes: Vec<usize>,
    /// Number of seeds (0 … seeds − 1).
    pub seeds: u64,
    /// Duration override, s.
    pub duration: Option<f64>,
    /// The generator and its resolved parameters.
    pub kind: FamilyKind,
    /// Imperfect sensing of its runs ([`SensorModel::PERFECT`] unless the campaign's or the
    /// family's `[sensing]` sets one).
    pub sensing: SensorModel,
}

/// A family's generator with every default filled in (see [`FamilySpec`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(missing_docs)]
pub enum FamilyKind {
    CircleSwap {
        spacing: f64,
        min_radius: f64,
        jitter: f64,
    },
    RandomDisc {
        radius: f64,
        jitter: f64,
        min_spacing: f64,
        non_cooperative_fraction: f64,
    },
    CrossingFlows {
        flows: usize,
        spacing: f64,
        distance: f64,
        jitter: f64,
    },
    HeadOn {
        separation: f64,
        max_offset: f64,
    },
    Overtaking {
        separation: f64,
        fast_speed: f64,
        slow_speed: f64,
        max_offset: f64,
    },
    RandomConflicted {
        radius: f64,
        jitter: f64,
    },
}

impl FamilySpec {
    /// The family's `sensing` table, if it has one.
    fn sensing(&self) -> Option<&SensingSpec> {
        match self {
            FamilySpec::CircleSwap { sensing, .. }
            | FamilySpec::RandomDisc { sensing, .. }
            | FamilySpec::CrossingFlows { sensing, .. }
            | FamilySpec::HeadOn { sensing, .. }
            | FamilySpec::Overtaking { sensing, .. }
            | FamilySpec::RandomConflicted { sensing, .. } => sensing.as_ref(),
        }
    }
}

impl FamilyKind {
    /// The kind's name as written in a file.
    pub fn kind_name(&self) -> &'static str {
        match self {
            FamilyKind::CircleSwap { .. } => "circle_swap",
            FamilyKind::RandomDisc { .. } => "random_disc",
            FamilyKind::CrossingFlows { .. } => "crossing_flows",
            FamilyKind::HeadOn { .. } => "head_on",
            FamilyKind::Overtaking { .. } => "overtaking",
            FamilyKind::RandomConflicted { .. } => "random_conflicted",
        }
    }

    /// `true` when the vehicles seek goals (time to goal is defined); else they follow paths.
    pub fn has_goals(&self) -> bool {
        matches!(
            self,
            FamilyKind::CircleSwap { .. } | FamilyKind::RandomDisc { .. }
        )
    }

    /// Salt mixed into the seed for this family's own perturbations.
    fn salt(&self) -> u64 {
        match self {
            FamilyKind::CircleSwap { .. } => 0x6369_7263,
            FamilyKind::RandomDisc { .. } => 0x6469_7363,
            FamilyKind::CrossingFlows { .. } => 0x666c_6f77,
            FamilyKind::HeadOn { .. } => 0x6865_6164,
            FamilyKind::Overtaking { .. } => 0x6f76_6572,
            FamilyKind::RandomConflicted { .. } => 0x636f_6e66,
        }
    }
}

impl Family {
    /// One line describing the family at size n, for reports.
    pub fn describe(&self) -> String {
        match self.kind {
            FamilyKind::CircleSwap {
                spacing,
                min_radius,
                jitter,
            } => format!(
                "antipodal swap on a circle of radius max({min_radius}, n·{spacing}/2π), goal seeking{}",
                if jitter > 0.0 {
                    format!(", starts perturbed by ±{jitter}/2 of the spacing")
                } else {
                    ", exactly symmetric".into()
                }
            ),
            FamilyKind::RandomDisc {
                radius,
                jitter,
                min_spacing,
                non_cooperative_fraction,
            } => format!(
                "random starts and goals in a disc of radius {radius} (≥ {min_spacing} apart, goal ≥ {radius} from start), headed at the goal ±{jitter} rad, goal seeking{}",
                if non_cooperative_fraction > 0.0 {
                    format!("; a fraction {non_cooperative_fraction} (seeded) is non-cooperative")
                } else {
                    String::new()
                }
            ),
            FamilyKind::CrossingFlows {
                flows,
                spacing,
                distance,
                jitter,
            } => format!(
                "{flows} streams through the origin, {spacing} apart (±{jitter}), leads {distance} out, path following"
            ),
            FamilyKind::HeadOn {
                separation,
                max_offset,
            } => format!("head-on pair {separation} apart, lateral offset uniform in ±{max_offset}, path following"),
            FamilyKind::Overtaking {
                separation,
                fast_speed,
                slow_speed,
                max_offset,
            } => format!(
                "speed {fast_speed} behind speed {slow_speed}, {separation} apart, offset ±{max_offset}, path following"
            ),
            FamilyKind::RandomConflicted { radius, jitter } => format!(
                "random in a disc of radius {radius}, every pair in conflict at t = 0, inward ±{jitter} rad, path following"
            ),
        }
    }
}

/// One run of a campaign.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct RunSpec {
    /// Position in the campaign's run order (the `run` column).
    pub index: usize,
    /// Index into [`Campaign::families`].
    pub family: usize,
    /// Vehicle count.
    pub n: usize,
    /// Seed.
    pub seed: u64,
    /// Index into [`Campaign::methods`].
    pub method: usize,
}

/// A validated campaign.
#[derive(Clone, Debug)]
pub struct Campaign {
    /// Name.
    pub name: String,
    /// The configuration text it was parsed from (compared on resume and merge).
    pub text: String,
    /// Methods, in result order.
    pub methods: Vec<Method>,
    /// Families, in result order.
    pub families: Vec<Family>,
    /// Time step, s.
    pub dt: f64,
    /// Sensing range, units (`None`: all to all).
    pub sensing_range: Option<f64>,
    /// Shared parameters.
    pub params: Params,
}

impl Campaign {
    /// A built-in campaign: "smoke" or "full".
    pub fn preset(name: &str) -> Result<Self, SimError> {
        match name {
            "smoke" => Self::parse(SMOKE, "smoke"),
            "full" => Self::parse(FULL, "full"),
            other => Err(SimError::invalid(
                "preset",
                format!("unknown preset {other:?} (expected \"smoke\" or \"full\")"),
            )),
        }
    }

    /// Reads and validates a campaign file.
    pub fn load(path: &std::path::Path) -> Result<Self, SimError> {
        deconflict_sim::load_file(path, Self::parse)
    }

    /// Parses and validates campaign text; `default_name` names it if the text does not.
    pub fn parse(text: &str, default_name: &str) -> Result<Self, SimError> {
        let file: CampaignFile = toml::from_str(text)
            .map_err(|e| SimError::file("<campaign>", e.to_string().trim_end().to_string()))?;
        let mut params = Params::default();
        if let Some(p) = file.params {
            if let Some(v) = p.d_sep {
                params.d_sep = v.0;
            }
            if let Some(v) = p.u_max {
                params.u_max = v.0;
            }
            if let Some(v) = p.epsilon {
                params.epsilon = v.0;
            }
        }
        params
            .validate()
            .map_err(|e| SimError::invalid("params", e.to_string()))?;
        let methods = resolve_methods(&file, &params)?;
        if file.family.is_empty() {
            return Err(SimError::invalid(
                "family",
                "the campaign has no [[family]]",
            ));
        }
        let spec = file.sensing.unwrap_or_default();
        let sensing = spec.resolve(SensorModel::PERFECT)?;
        let sensing_range = spec.range_beside(file.sensing_range.map(|v| v.0))?;
        let mut families: Vec<Family> = Vec::new();
        for (k, f) in file.family.iter().enumerate() {
            let family = resolve_family(f, file.seeds.0 as u64, params.d_sep, sensing)
                .map_err(|e| prefix(e, &format!("family[{k}]")))?;
            if families.iter().any(|g| g.name == family.name) {
                return Err(SimError::invalid(
                    format!("family[{k}].name"),
                    format!("{:?} is used twice", family.name),
                ));
            }
            families.push(family);
        }
        let campaign = Campaign {
            name: file
                .name
                .clone()
                .unwrap_or_else(|| default_name.to_string()),
            text: text.to_string(),
            methods,
            families,
            dt: file.dt.map_or(0.01, |v| v.0),
            sensing_range,
            params,
        };
        // Every scenario of the campaign must build: fail now, not after an hour of runs.
        for (fi, f) in campaign.families.iter().enumerate() {
            for &n in &f.sizes {
                let scenario = campaign
                    .scenario(fi, n, 0)
                    .map_err(|e| prefix(e, &format!("family {:?} at n = {n}", f.name)))?;
                // dt and the family's duration (a duration below dt is refused).
                (scenario.settings.validate()).map_err(|e| prefix(e, &format!("family[{fi}]")))?;
                scenario
                    .vehicles()
                    .map_err(|e| prefix(e, &format!("family {:?} at n = {n}", f.name)))?;
            }
        }
        Ok(campaign)
    }

    /// Every run, in order: family → size → seed → method.
    pub fn runs(&self) -> Vec<RunSpec> {
        let mut out = Vec::new();
        for (fi, f) in self.families.iter().enumerate() {
            for &n in &f.sizes {
                for seed in 0..f.seeds {
                    for method in 0..self.methods.len() {
                        out.push(RunSpec {
                            index: out.len(),
                            family: fi,
                            n,
                            seed,
                            method,
                        });
                    }
                }
            }
        }
        out
    }

    /// The scenario of family `family` at size `n` and `seed` (policy left at the default;
    /// the campaign sets it per method), built as a value: the same vehicles, settings and
    /// seed that [`Campaign::scenario_text`] prints for `deconflict run`.
    pub fn scenario(&self, family: usize, n: usize, seed: u64) -> Result<Scenario, SimError> {
        let f = &self.families[family];
        let p = &self.params;
        let (listed, generators) = self.vehicle_plans(f, n, seed)?;
        Ok(Scenario {
            name: format!("{}-n{n}-s{seed}", f.name),
            settings: Settings {
                params: Params {
                    d_sep: p.d_sep,
                    u_max: p.u_max,
                    epsilon: p.epsilon,
                    ..Params::default()
                },
                dt: self.dt,
                duration: self.duration(f, n),
                sensing_range: self.sensing_range,
            },
            seed,
            method: PAPER_LAW,
            live: Live::PAPER,
            options: OptionValues::default(),
            listed,
            generators,
            non_cooperative_fraction: match f.kind {
                FamilyKind::RandomDisc {
                    non_cooperative_fraction,
                    ..
                } => non_cooperative_fraction,
                _ => 0.0,
            },
            sensing: f.sensing,
        })
    }

    /// The listed vehicles and generators of family `f` at size `n` and `seed`.
    fn vehicle_plans(
        &self,
        f: &Family,
        n: usize,
        seed: u64,
    ) -> Result<(Vec<VehiclePlan>, Vec<Generator>), SimError> {
        let d_sep = self.params.d_sep;
        let mut rng = SplitMix64::new(seed ^ f.kind.salt());
        let mut listed = Vec::new();
        let mut vehicle = |x: f64, y: f64, heading: f64, speed: f64, goal: Option<GoalPoint>| {
            listed.push(VehiclePlan {
                start: VehicleState::at(x, y)
                    .with_heading(heading)
                    .with_speed(speed),
                radius: d_sep / 2.0,
                cooperative: true,
                desired: match goal {
                    Some(goal) => goal_seeking(goal),
                    None => DesiredPlan::default(),
                },
            });
        };
        let mut generators = Vec::new();
        match f.kind {
            FamilyKind::CircleSwap {
                spacing,
                min_radius,
                jitter,
            } => {
                let r = circle_radius(n, spacing, min_radius);
                if jitter == 0.0 {
                    generators.push(Generator::Circle {
                        n,
                        radius: r,
                        center: Vec2::ZERO,
                        phase: 0.0,
                        speed: 1.0,
                        desired: goal_seeking(GoalPoint::Antipode),
                    });
                } else {
                    let step = TAU / n as f64;
                    for k in 0..n {
                        let a = k as f64 * step + rng.range(-0.5, 0.5) * jitter * step;
                        let h = a + PI + rng.range(-0.5, 0.5) * jitter * 0.2;
                        let p = Vec2::new(r * a.cos(), r * a.sin());
                        vehicle(p.x, p.y, h, 1.0, Some(GoalPoint::Antipode));
                    }
                }
            }
            FamilyKind::RandomDisc {
                radius,
                jitter,
                min_spacing,
                ..
            } => {
                let at = |rng: &mut SplitMix64| {
                    Vec2::from_angle(rng.range(0.0, TAU)) * (radius * rng.unit().sqrt())
                };
                let starts = spaced(n, min_spacing, &mut rng, |rng, _| Some(at(rng)))?;
                let goals = spaced(n, min_spacing, &mut rng, |rng, k| {
                    let g = at(rng);
                    ((g - starts[k]).length() >= radius).then_some(g)
                })?;
                for (p, g) in starts.iter().zip(&goals) {
                    let h = bearing(*p, *g) + rng.range(-jitter, jitter);
                    vehicle(p.x, p.y, h, 1.0, Some(GoalPoint::At(*g)));
                }
            }
            FamilyKind::CrossingFlows {
                flows,
                spacing,
                distance,
                jitter,
            } => {
                let per_flow = n / flows;
                let turn = PI / 2.0; // 2 flows: from +x and +y; 4: every quarter turn
                for fl in 0..flows {
                    let from = fl as f64 * turn;
                    for k in 0..per_flow {
                        let along = distance + k as f64 * spacing + rng.range(-jitter, jitter);
                        vehicle(along * from.cos(), along * from.sin(), from + PI, 1.0, None);
                    }
                }
            }
            FamilyKind::HeadOn {
                separation,
                max_offset,
            } => {
                let off = rng.range(-max_offset, max_offset);
                vehicle(-separation / 2.0, 0.0, 0.0, 1.0, None);
                vehicle(separation / 2.0, off, PI, 1.0, None);
            }
            FamilyKind::Overtaking {
                separation,
                fast_speed,
                slow_speed,
                max_offset,
            } => {
                let off = rng.range(-max_offset, max_offset);
                vehicle(0.0, 0.0, 0.0, fast_speed, None);
                vehicle(separation, off, 0.0, slow_speed, None);
            }
            FamilyKind::RandomConflicted { radius, jitter } => {
                generators.push(Generator::RandomConflicted {
                    n,
                    radius,
                    jitter,
                    speed: 1.0,
                    desired: DesiredPlan::default(),
                });
            }
        }
        // Starts are finite by construction; `World::with_policy` checks them again.
        Ok((listed, generators))
    }

    /// The scenario file of run `run` (what `deconflict compare --print-scenario RUN`
    /// prints): [`Campaign::scenario_text`] with the run's method as `policy = "…"` and its
    /// `[options]` or `[live]` table, so that `deconflict run` flies exactly the campaign's
    /// run, every method included (tested: the same metrics).
    pub fn run_scenario_text(&self, run: usize) -> Result<String, SimError> {
        let runs = self.runs();
        let spec = runs.get(run).ok_or_else(|| {
            SimError::invalid(
                "run",
                format!(
                    "{run}: the campaign has {} runs (0 to {})",
                    runs.len(),
                    runs.len().saturating_sub(1)
                ),
            )
        })?;
        let method = &self.methods[spec.method];
        let (policy, table) = method.scenario_policy();
        let text = self.scenario_text(spec.family, spec.n, spec.seed)?;
        Ok(format!(
            "# run {run} of campaign {:?}: method {:?}\n{policy}{text}{table}",
            self.name, method.name
        ))
    }

    /// Scenario-file text (see `deconflict help scenario`) of one (family, n, seed), without a
    /// `policy` line: `deconflict run` accepts it once a policy is added, and flies exactly
    /// the scenario of [`Campaign::scenario`] (tested).
    pub fn scenario_text(&self, family: usize, n: usize, seed: u64) -> Result<String, SimError> {
        let s = self.scenario(family, n, seed)?;
        let p = &s.settings.params;
        let mut t = String::new();
        let _ = writeln!(t, "name = \"{}\"", s.name);
        let _ = writeln!(t, "duration = {:?}", s.settings.duration);
        let _ = writeln!(t, "dt = {:?}", s.settings.dt);
        let _ = writeln!(t, "seed = {seed}");
        if let Some(r) = s.settings.sensing_range {
            let _ = writeln!(t, "sensing_range = {r:?}");
        }
        if s.non_cooperative_fraction > 0.0 {
            let _ = writeln!(
                t,
                "non_cooperative_fraction = {:?}",
                s.non_cooperative_fraction
            );
        }
        let _ = writeln!(
            t,
            "[params]\nd_sep = {:?}\nu_max = {:?}\nepsilon = {:?}",
            p.d_sep, p.u_max, p.epsilon
        );
        for v in &s.listed {
            let (x, y) = (v.start.position.x, v.start.position.y);
            let _ = writeln!(
                t,
                "[[vehicles]]\nx = {x:?}\ny = {y:?}\nheading = {:?}\nspeed = {:?}",
                v.start.heading, v.start.speed
            );
            if let DesiredPlan::Goal { goal, .. } = v.desired {
                let _ = writeln!(t, "desired = {}", goal_toml(goal));
            }
        }
        for g in &s.generators {
            match g {
                Generator::Circle { n, radius, .. } => {
                    let _ = writeln!(
                        t,
                        "[[generate]]\nkind = \"circle\"\nn = {n}\nradius = {radius:?}\ndesired = {}",
                        goal_toml(GoalPoint::Antipode)
                    );
                }
                Generator::RandomConflicted {
                    n, radius, jitter, ..
                } => {
                    let _ = writeln!(
                        t,
                        "[[generate]]\nkind = \"random_conflicted\"\nn = {n}\nradius = {radius:?}\njitter = {jitter:?}"
                    );
                }
                other => {
                    return Err(SimError::invalid(
                        "family",
                        format!("no scenario text for generator {other:?}"),
                    ))
                }
            }
        }
        t.push_str(&sensing_toml(&s.sensing));
        Ok(t)
    }

    /// The run's duration, s: the family's override or its default.
    pub fn duration(&self, f: &Family, n: usize) -> f64 {
        if let Some(d) = f.duration {
            return d;
        }
        match f.kind {
            FamilyKind::CircleSwap {
                spacing,
                min_radius,
                ..
            } => 2.0 * circle_radius(n, spacing, min_radius) + 40.0,
            FamilyKind::RandomDisc { radius, .. } => 2.0 * radius + 60.0,
            FamilyKind::CrossingFlows {
                flows,
                spacing,
                distance,
                ..
            } => distance + (n / flows) as f64 * spacing + 40.0,
            FamilyKind::HeadOn { separation, .. } => separation / 2.0 + 30.0,
            FamilyKind::Overtaking {
                separation,
                fast_speed,
                slow_speed,
                ..
            } => separation / (fast_speed - slow_speed) + 30.0,
            FamilyKind::RandomConflicted { .. } => 30.0,
        }
    }
}

/// `n` points at least `spacing` apart, point k drawn by `draw(rng, k)` (`None`: reject);
/// an error after 100 000 rejections in a row.
fn spaced(
    n: usize,
    spacing: f64,
    rng: &mut SplitMix64,
    mut draw: impl FnMut(&mut SplitMix64, usize) -> Option<Vec2>,
) -> Result<Vec<Vec2>, SimError> {
    let mut pts: Vec<Vec2> = Vec::with_capacity(n);
    let mut misses = 0usize;
    while pts.len() < n {
        match draw(rng, pts.len()) {
            Some(p) if pts.iter().all(|q| (*q - p).length() >= spacing) => {
                pts.push(p);
                misses = 0;
            }
            _ => {
                misses += 1;
                if misses > 100_000 {
                    return Err(SimError::invalid(
                        "sizes",
                        format!("cannot place {n} starts and goals {spacing} apart: the disc is too small"),
                    ));
                }
            }
        }
    }
    Ok(pts)
}

/// Radius of the swap circle: n vehicles `spacing` apart along it, at least `min_radius`.
pub fn circle_radius(n: usize, spacing: f64, min_radius: f64) -> f64 {
    (n as f64 * spacing / TAU).max(min_radius)
}

fn prefix(e: SimError, at: &str) -> SimError {
    match e {
        SimError::Invalid { field, message } => SimError::invalid(format!("{at}.{field}"), message),
        SimError::File { message, .. } => SimError::invalid(at.to_string(), message),
        other => other,
    }
}

fn resolve_methods(file: &CampaignFile, params: &Params) -> Result<Vec<Method>, SimError> {
    let mut variants: Vec<Method> = Vec::new();
    for (k, v) in file.variant.iter().enumerate() {
        let m = resolve_variant(k, v, params)?;
        if !valid_name(&m.name) || BUILT_IN_METHODS.contains(&m.name.as_str()) {
            return Err(SimError::invalid(
                format!("variant[{k}].name"),
                format!(
                    "{:?} must be new (not a built-in method) and use only letters, digits, '-', '_' and '.'",
                    m.name
                ),
            ));
        }
        if variants.iter().any(|w| w.name == m.name) {
            return Err(SimError::invalid(
                format!("variant[{k}].name"),
                format!("{:?} is defined twice", m.name),
            ));
        }
        variants.push(m);
    }
    if file.methods.is_empty() {
        return Err(SimError::invalid("methods", "no method to compare"));
    }
    let mut methods: Vec<Method> = Vec::new();
    for (k, name) in file.methods.iter().enumerate() {
        let kind = method_kind(k, name, &variants, params)?;
        if methods.iter().any(|m| m.name == *name) {
            return Err(SimError::invalid(
                format!("methods[{k}]"),
                format!("{name:?} is listed twice"),
            ));
        }
        methods.push(Method {
            name: name.clone(),
            kind,
        });
    }
    Ok(methods)
}

/// `[[variant]]` entry `k` as a method, its parameters resolved and checked.
fn resolve_variant(k: usize, v: &VariantSpec, params: &Params) -> Result<Method, SimError> {
    Ok(match v {
        VariantSpec::DeconflictLive {
            name,
            horizon,
            near_field,
            exit,
            bias,
            widening,
        } => {
            let spec = LiveSpec {
                horizon: *horizon,
                near_field: *near_field,
                exit: *exit,
                bias: *bias,
                widening: *widening,
            };
            Method {
                name: name.clone(),
                kind: MethodKind::DeconflictLive(spec.resolve(params, &format!("variant[{k}]"))?),
            }
        }
        VariantSpec::Deconflict {
            name,
            right_fraction,
        } => Method {
            name: name.clone(),
            kind: MethodKind::DeconflictAsymmetric {
                right_fraction: fraction(
                    &format!("variant[{k}].right_fraction"),
                    *right_fraction,
                    0.5,
                )?,
            },
        },
        VariantSpec::Orca {
            name,
            time_horizon,
            heading_gain,
            margin,
        } => {
            let d = Orca::default();
            let orca = Orca {
                time_horizon: time_horizon.map_or(d.time_horizon, |v| v.0),
                heading_gain: heading_gain.map_or(d.heading_gain, |v| v.0),
            };
            let margin = margin.map_or(0.0, |v| v.0);
            Method {
                name: name.clone(),
                kind: if margin > 0.0 {
                    MethodKind::OrcaMargin { orca, margin }
                } else {
                    MethodKind::Orca(orca)
                },
            }
        }
        VariantSpec::Cbf {
            name,
            lookahead,
            gamma,
            share,
        } => {
            let d = Cbf::default();
            let share = share.map_or(d.share, |v| v.0);
            if share > 1.0 {
                return Err(SimError::invalid(
                    format!("variant[{k}].share"),
                    format!("{share} must be in (0, 1]"),
                ));
            }
            Method {
                name: name.clone(),
                kind: MethodKind::Cbf {
                    lookahead: lookahead.map_or(d.lookahead, |v| v.0),
                    gamma: gamma.map_or(d.gamma, |v| v.0),
                    share,
                },
            }
        }
    })
}

/// The kind of method `name` (entry `k` of `methods`): a built-in with its defaults, or one
/// of `variants`.
fn method_kind(
    k: usize,
    name: &str,
    variants: &[Method],
    params: &Params,
) -> Result<MethodKind, SimError> {
    Ok(match name {
        "none" => MethodKind::None,
        "deconflict" => MethodKind::Deconflict,
        "deconflict-live" => {
            MethodKind::DeconflictLive(LiveSpec::default().resolve(params, "deconflict-live")?)
        }
        "orca" => MethodKind::Orca(Orca::default()),
        "cbf" => {
            let d = Cbf::default();
            MethodKind::Cbf {
                lookahead: d.lookahead,
                gamma: d.gamma,
                share: d.share,
            }
        }
        "bands" => MethodKind::Bands,
        other => match variants.iter().find(|v| v.name == other) {
            Some(v) => v.kind,
            None => {
                return Err(SimError::invalid(
                    format!("methods[{k}]"),
                    format!(
                        "unknown method {other:?} (built-ins: {}; or a [[variant]] name)",
                        BUILT_IN_METHODS.join(", ")
                    ),
                ))
            }
        },
    })
}

fn valid_name(s: &str) -> bool {
    !s.is_empty()
        && s.len() <= 64
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
}

fn sizes_of(sizes: &[Count]) -> Result<Vec<usize>, SimError> {
    if sizes.is_empty() {
        return Err(SimError::invalid("sizes", "is empty"));
    }
    let v: Vec<usize> = sizes.iter().map(|c| c.0).collect();
    for (k, &n) in v.iter().enumerate() {
        if !(2..=100_000).contains(&n) {
            return Err(SimError::invalid(
                format!("sizes[{k}]"),
                format!("{n} must be between 2 and 100000"),
            ));
        }
        if v[..k].contains(&n) {
            return Err(SimError::invalid(
                format!("sizes[{k}]"),
                format!("{n} is listed twice"),
            ));
        }
    }
    Ok(v)
}

fn fraction(field: &str, v: Option<NonNegative>, default: f64) -> Result<f64, SimError> {
    let f = v.map_or(default, |v| v.0);
    if f > 1.0 {
        return Err(SimError::invalid(field, format!("{f} must be in [0, 1]")));
    }
    Ok(f)
}

fn resolve_family(
    f: &FamilySpec,
    campaign_seeds: u64,
    d_sep: f64,
    sensing: SensorModel,
) -> Result<Family, SimError> {
    let seed_count = |s: &Option<Count>| s.map_or(campaign_seeds, |c| c.0 as u64);
    let (name, sizes, seeds, duration, kind) = match f {
        FamilySpec::CircleSwap {
            name,
            sizes,
            seeds,
            duration,
            sensing: _,
            spacing,
            min_radius,
            jitter,
        } => {
            let (sizes, kind) = circle_swap(sizes, *spacing, *min_radius, *jitter, d_sep)?;
            (name, sizes, seed_count(seeds), duration, kind)
        }
        FamilySpec::RandomDisc {
            name,
            sizes,
            seeds,
            duration,
            sensing: _,
            radius,
            jitter,
            min_spacing,
            non_cooperative_fraction,
        } => {
            let kind = random_disc(
                *radius,
                *jitter,
                *min_spacing,
                *non_cooperative_fraction,
                d_sep,
            )?;
            (name, sizes_of(sizes)?, seed_count(seeds), duration, kind)
        }
        FamilySpec::CrossingFlows {
            name,
            sizes,
            seeds,
            duration,
            sensing: _,
            flows,
            spacing,
            distance,
            jitter,
        } => {
            let (sizes, kind) = crossing_flows(sizes, *flows, *spacing, *distance, *jitter, d_sep)?;
            (name, sizes, seed_count(seeds), duration, kind)
        }
        FamilySpec::HeadOn {
            name,
            seeds,
            duration,
            sensing: _,
            separation,
            max_offset,
        } => {
            let kind = FamilyKind::HeadOn {
                separation: separation.map_or(20.0, |v| v.0),
                max_offset: max_offset.map_or(1.5, |v| v.0),
            };
            (name, vec![2], seed_count(seeds), duration, kind)
        }
        FamilySpec::Overtaking {
            name,
            seeds,
            duration,
            sensing: _,
            separation,
            fast_speed,
            slow_speed,
            max_offset,
        } => {
            let kind = overtaking(*separation, *fast_speed, *slow_speed, *max_offset)?;
            (name, vec![2], seed_count(seeds), duration, kind)
        }
        FamilySpec::RandomConflicted {
            name,
            sizes,
            seeds,
            duration,
            sensing: _,
            radius,
            jitter,
        } => {
            let kind = FamilyKind::RandomConflicted {
                radius: radius.map_or(8.0, |v| v.0),
                jitter: jitter.map_or(0.35, |v| v.0),
            };
            (name, sizes_of(sizes)?, seed_count(seeds), duration, kind)
        }
    };
    let sensing = match f.sensing() {
        Some(spec) if spec.range.is_some() => {
            return Err(SimError::invalid(
                "sensing.range",
                "the sensing range is campaign-wide: set sensing_range at the top",
            ))
        }
        Some(spec) => spec.resolve(sensing)?,
        None => sensing,
    };
    // Noise and dropout draw from the seed: then every family depends on it.
    if !sensing.draws_random_numbers() {
        check_seeds(&kind, seeds)?;
    }
    let name = name.clone().unwrap_or_else(|| kind.kind_name().to_string());
    if !valid_name(&name) {
        return Err(SimError::invalid(
            "name",
            format!("{name:?}: use only letters, digits, '-', '_' and '.'"),
        ));
    }
    Ok(Family {
        name,
        sizes,
        seeds,
        duration: duration.map(|d| d.0),
        kind,
        sensing,
    })
}

/// A circle-swap family and its sizes: spacing ≥ d_sep, and a jitter that keeps neighbours
/// ≥ d_sep apart at every size (checked in the file's order of fields).
fn circle_swap(
    sizes: &[Count],
    spacing: Option<Positive>,
    min_radius: Option<Positive>,
    jitter: Option<NonNegative>,
    d_sep: f64,
) -> Result<(Vec<usize>, FamilyKind), SimError> {
    let spacing = spacing.map_or(3.0, |v| v.0);
    if spacing < d_sep {
        return Err(SimError::invalid(
            "spacing",
            format!("{spacing} must be at least d_sep = {d_sep}"),
        ));
    }
    let min_radius = min_radius.map_or(10.0, |v| v.0);
    let jitter = fraction("jitter", jitter, 0.0)?;
    let sizes = sizes_of(sizes)?;
    for &n in &sizes {
        // Neighbours start at least a chord of (1 − jitter) angular steps apart.
        let r = circle_radius(n, spacing, min_radius);
        let chord = 2.0 * r * (0.5 * (1.0 - jitter) * TAU / n as f64).sin();
        if chord < d_sep {
            return Err(SimError::invalid(
                "jitter",
                format!(
                    "{jitter} lets neighbours start {chord:.3} apart at n = {n}, closer than d_sep = {d_sep}"
                ),
            ));
        }
    }
    let kind = FamilyKind::CircleSwap {
        spacing,
        min_radius,
        jitter,
    };
    Ok((sizes, kind))
}

/// A random-disc family: starts and goals at least `min_spacing` ≥ d_sep apart.
fn random_disc(
    radius: Option<Positive>,
    jitter: Option<NonNegative>,
    min_spacing: Option<Positive>,
    non_cooperative_fraction: Option<NonNegative>,
    d_sep: f64,
) -> Result<FamilyKind, SimError> {
    let min_spacing = min_spacing.map_or(1.5 * d_sep, |v| v.0);
    if min_spacing < d_sep {
        return Err(SimError::invalid(
            "min_spacing",
            format!("{min_spacing} must be at least d_sep = {d_sep}"),
        ));
    }
    Ok(FamilyKind::RandomDisc {
        radius: radius.map_or(25.0, |v| v.0),
        jitter: jitter.map_or(0.3, |v| v.0),
        min_spacing,
        non_cooperative_fraction: fraction(
            "non_cooperative_fraction",
            non_cooperative_fraction,
            0.0,
        )?,
    })
}

/// A crossing-flows family and its sizes: 2 or 4 flows dividing every size, spaced ≥ d_sep
/// despite jitter.
fn crossing_flows(
    sizes: &[Count],
    flows: Count,
    spacing: Option<Positive>,
    distance: Option<Positive>,
    jitter: Option<NonNegative>,
    d_sep: f64,
) -> Result<(Vec<usize>, FamilyKind), SimError> {
    if flows.0 != 2 && flows.0 != 4 {
        return Err(SimError::invalid(
            "flows",
            format!("{} must be 2 or 4", flows.0),
        ));
    }
    let sizes = sizes_of(sizes)?;
    if let Some(n) = sizes.iter().find(|&&n| n % flows.0 != 0) {
        return Err(SimError::invalid(
            "sizes",
            format!("{n} is not a multiple of flows = {}", flows.0),
        ));
    }
    let spacing = spacing.map_or(5.0, |v| v.0);
    let jitter = jitter.map_or(1.0, |v| v.0);
    if spacing - 2.0 * jitter < d_sep {
        return Err(SimError::invalid(
            "jitter",
            format!(
                "spacing − 2·jitter = {} must be at least d_sep = {d_sep}",
                spacing - 2.0 * jitter
            ),
        ));
    }
    let kind = FamilyKind::CrossingFlows {
        flows: flows.0,
        spacing,
        distance: distance.map_or(12.0, |v| v.0),
        jitter,
    };
    Ok((sizes, kind))
}

/// An overtaking family: the trailing vehicle faster than the leading one.
fn overtaking(
    separation: Option<Positive>,
    fast_speed: Option<Positive>,
    slow_speed: Option<Positive>,
    max_offset: Option<NonNegative>,
) -> Result<FamilyKind, SimError> {
    let fast = fast_speed.map_or(1.5, |v| v.0);
    let slow = slow_speed.map_or(0.7, |v| v.0);
    if fast <= slow {
        return Err(SimError::invalid(
            "fast_speed",
            format!("{fast} must exceed slow_speed = {slow}"),
        ));
    }
    Ok(FamilyKind::Overtaking {
        separation: separation.map_or(8.0, |v| v.0),
        fast_speed: fast,
        slow_speed: slow,
        max_offset: max_offset.map_or(1.5, |v| v.0),
    })
}

/// More than one seed of a family that does not depend on the seed would run one scenario
/// several times: refused.
fn check_seeds(kind: &FamilyKind, seeds: u64) -> Result<(), SimError> {
    let seed_free = match *kind {
        FamilyKind::CircleSwap { jitter, .. } => jitter == 0.0,
        FamilyKind::HeadOn { max_offset, .. } | FamilyKind::Overtaking { max_offset, .. } => {
            max_offset == 0.0
        }
        _ => false,
    };
    if seed_free && seeds > 1 {
        return Err(SimError::invalid(
            "seeds",
            format!(
                "{seeds} seeds of a family that does not depend on the seed (no jitter or offset): set seeds = 1"
            ),
        ));
    }
    Ok(())
}
