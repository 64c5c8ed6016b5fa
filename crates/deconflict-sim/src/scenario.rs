//! Scenario files (TOML) and the generators they can use.
//!
//! A scenario is data: parameters, timing, and vehicles listed one by one (`[[vehicles]]`)
//! or produced by generators (`[[generate]]`, each with a `kind`). Every number is checked
//! while parsing, so a NaN, ∞, negative count or misspelt key is reported with the file,
//! line and field (toml accepts `nan` and `inf`; we do not). See `docs/formats/scenario.md`.

use std::path::Path;

use deconflict::{Live, Params, Saturation, Vec2, VehicleState};
use serde::Deserialize;

use crate::error::SimError;
use crate::generators::{DesiredPlan, Generator, GoalPoint, HeadingRule, VehiclePlan};
use crate::live_spec::LiveSpec;
use crate::methods::{Method, MethodOptions, OptionValues, Registry, LIVE_LAW, PAPER_LAW};
use crate::policy::Avoidance;
use crate::rng::SplitMix64;
use crate::sensor::{SensingSpec, SensorModel};
use crate::world::{Settings, Vehicle, World};

use crate::numbers::{Count, Finite, NonNegative, Positive};

/// Controller parameters as written in a file; defaults are the paper's.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamsSpec {
    /// d_sep, units (default 2).
    pub d_sep: Option<Positive>,
    /// u_max, rad/s (default 1).
    pub u_max: Option<NonNegative>,
    /// ε, rad (default 0.1).
    pub epsilon: Option<Positive>,
    /// "symmetric" (eq. (28), default) or "asymmetric" (eq. (42)).
    pub saturation: Option<SaturationSpec>,
    /// Ratio of eq. (42), in [0, 1] (default 0.5); only with "asymmetric".
    pub right_fraction: Option<NonNegative>,
}

/// Saturation variant names.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum SaturationSpec {
    /// eq. (28).
    Symmetric,
    /// eq. (42).
    Asymmetric,
}

/// A desired controller as written in a file.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DesiredSpec {
    /// Path following of eq. (43) (stable form) along the initial heading line.
    Path {
        /// k1, units (default 1).
        k1: Option<Positive>,
        /// k2, 1/s (default 5).
        k2: Option<Positive>,
    },
    /// Constant desired turn rate, rad/s (default 0: fly straight).
    Constant {
        /// u_d.
        rate: Option<Finite>,
    },
    /// Seek a goal: `goal = [x, y]`, or the antipode of the start through `center` when
    /// `goal = "antipode"` is given as `antipode = true`.
    Goal {
        /// Goal point.
        goal: Option<[Finite; 2]>,
        /// Goal = start reflected through the generator's centre (circle swaps).
        antipode: Option<bool>,
        /// Capture radius, units (default 1).
        radius: Option<Positive>,
        /// Gain, 1/s (default 1).
        gain: Option<Positive>,
    },
    /// Waypoints in order.
    Waypoints {
        /// The points.
        points: Vec<[Finite; 2]>,
        /// Capture radius, units (default 1).
        radius: Option<Positive>,
        /// Gain, 1/s (default 1).
        gain: Option<Positive>,
    },
}

/// One explicitly listed vehicle.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    /// x, units.
    pub x: Finite,
    /// y, units.
    pub y: Finite,
    /// Heading, rad.
    pub heading: Finite,
    /// Speed, units/s (default 1).
    pub speed: Option<NonNegative>,
    /// Radius, units (default d_sep/2).
    pub radius: Option<Positive>,
    /// Avoids others (default true).
    pub cooperative: Option<bool>,
    /// Desired controller (default: the scenario's `[desired]`).
    pub desired: Option<DesiredSpec>,
}

/// A generator of vehicles (deserialized through `GeneratorFields`, so an error names the
/// line and field of the bad value).
#[derive(Clone, Debug)]
pub enum GeneratorSpec {
    /// n vehicles evenly on a circle (Fig. 5: n = 6, radius 8, inward).
    Circle {
        /// Number of vehicles.
        n: Count,
        /// Circle radius, units.
        radius: Positive,
        /// Centre (default origin).
        center: Option<[Finite; 2]>,
        /// Angle of the first vehicle, rad (default 0).
        phase: Option<Finite>,
        /// Speed (default 1).
        speed: Option<NonNegative>,
        /// Desired controller (default: scenario's).
        desired: Option<DesiredSpec>,
    },
    /// n vehicles uniformly in a disc, at least `min_spacing` apart.
    RandomDisc {
        /// Number of vehicles.
        n: Count,
        /// Disc radius, units.
        radius: Positive,
        /// Centre (default origin).
        center: Option<[Finite; 2]>,
        /// Minimum initial spacing (default d_sep).
        min_spacing: Option<NonNegative>,
        /// Heading rule (default inward).
        heading: Option<HeadingRule>,
        /// Heading jitter added to the rule, uniform ±, rad (default 0).
        jitter: Option<NonNegative>,
        /// Speed (default 1).
        speed: Option<NonNegative>,
        /// Desired controller.
        desired: Option<DesiredSpec>,
    },
    /// n vehicles uniformly in a box.
    RandomBox {
        /// Number of vehicles.
        n: Count,
        /// Box width, units.
        width: Positive,
        /// Box height, units.
        height: Positive,
        /// Box centre (default origin).
        center: Option<[Finite; 2]>,
        /// Minimum initial spacing (default d_sep).
        min_spacing: Option<NonNegative>,
        /// Heading rule (default random).
        heading: Option<HeadingRule>,
        /// Speed (default 1).
        speed: Option<NonNegative>,
        /// Desired controller.
        desired: Option<DesiredSpec>,
    },
    /// `count` vehicles at a given density on a square with random headings: the scale test.
    /// Density is set by `neighbours` expected within `range` (default 10 within 10 units).
    /// Starts are at least `min_spacing` apart (default d_sep: no pair starts in collision).
    Density {
        /// Number of vehicles.
        count: Count,
        /// Expected vehicles within `range` of each vehicle.
        neighbours: Option<Positive>,
        /// The range, units.
        range: Option<Positive>,
        /// Least distance between two starts, units (default d_sep; 0: independent uniform
        /// draws, pairs may start closer than d_sep).
        min_spacing: Option<NonNegative>,
        /// Speed (default 1).
        speed: Option<NonNegative>,
        /// Desired controller.
        desired: Option<DesiredSpec>,
    },
    /// `flows` streams (2 or 4) crossing at the centre, `per_flow` vehicles each.
    CrossingFlows {
        /// 2 (perpendicular) or 4 (from all sides).
        flows: Count,
        /// Vehicles per stream.
        per_flow: Count,
        /// Spacing along a stream, units.
        spacing: Positive,
        /// Distance of each stream's lead vehicle from the centre, units.
        distance: Positive,
        /// Speed (default 1).
        speed: Option<NonNegative>,
        /// Desired controller.
        desired: Option<DesiredSpec>,
    },
    /// Two vehicles head-on, `separation` apart, optionally offset laterally.
    HeadOn {
        /// Initial distance, units.
        separation: Positive,
        /// Lateral offset of the second vehicle, units (default 0).
        offset: Option<Finite>,
        /// Speed (default 1).
        speed: Option<NonNegative>,
        /// Desired controller.
        desired: Option<DesiredSpec>,
    },
    /// A fast vehicle overtaking a slow one on the same line.
    Overtaking {
        /// Initial distance, units.
        separation: Positive,
        /// Speed of the trailing vehicle.
        fast_speed: NonNegative,
        /// Speed of the leading vehicle.
        slow_speed: NonNegative,
        /// Lateral offset, units (default 0).
        offset: Option<Finite>,
        /// Desired controller.
        desired: Option<DesiredSpec>,
    },
    /// n vehicles in a disc, every pair initially in conflict (Definition 2), drawn by
    /// rejection from the seed: the paper's Fig. 7 set-up.
    RandomConflicted {
        /// Number of vehicles.
        n: Count,
        /// Disc radius, units.
        radius: Positive,
        /// Heading jitter around inward, ± rad (default 0.35).
        jitter: Option<NonNegative>,
        /// Speed (default 1).
        speed: Option<NonNegative>,
        /// Desired controller.
        desired: Option<DesiredSpec>,
    },
}

/// Every key a `[[generate]]` entry may hold, for any kind, each with its type. The
/// entry is read into this flat table by the TOML parser itself, so a bad value is reported
/// at its own line and column with its key (an internally tagged enum would buffer the
/// entry first and report every error at line 1, column 1 without the key); the kind then
/// picks and checks its keys ([`GeneratorSpec`]'s `Deserialize`).
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct GeneratorFields {
    kind: Option<String>,
    n: Option<Count>,
    count: Option<Count>,
    flows: Option<Count>,
    per_flow: Option<Count>,
    radius: Option<Positive>,
    width: Option<Positive>,
    height: Option<Positive>,
    spacing: Option<Positive>,
    distance: Option<Positive>,
    separation: Option<Positive>,
    neighbours: Option<Positive>,
    range: Option<Positive>,
    center: Option<[Finite; 2]>,
    phase: Option<Finite>,
    offset: Option<Finite>,
    min_spacing: Option<NonNegative>,
    jitter: Option<NonNegative>,
    speed: Option<NonNegative>,
    fast_speed: Option<NonNegative>,
    slow_speed: Option<NonNegative>,
    heading: Option<HeadingRule>,
    desired: Option<DesiredSpec>,
}

/// The kinds of `[[generate]]` and the keys each takes (required ones first).
const GENERATOR_KINDS: [(&str, &[&str], &[&str]); 8] = [
    (
        "circle",
        &["n", "radius"],
        &["center", "phase", "speed", "desired"],
    ),
    (
        "random_disc",
        &["n", "radius"],
        &[
            "center",
            "min_spacing",
            "heading",
            "jitter",
            "speed",
            "desired",
        ],
    ),
    (
        "random_box",
        &["n", "width", "height"],
        &["center", "min_spacing", "heading", "speed", "desired"],
    ),
    (
        "density",
        &["count"],
        &["neighbours", "range", "min_spacing", "speed", "desired"],
    ),
    (
        "crossing_flows",
        &["flows", "per_flow", "spacing", "distance"],
        &["speed", "desired"],
    ),
    ("head_on", &["separation"], &["offset", "speed", "desired"]),
    (
        "overtaking",
        &["separation", "fast_speed", "slow_speed"],
        &["offset", "desired"],
    ),
    (
        "random_conflicted",
        &["n", "radius"],
        &["jitter", "speed", "desired"],
    ),
];

impl GeneratorFields {
    /// The keys given, by name.
    fn given(&self) -> Vec<&'static str> {
        let mut keys = Vec::new();
        macro_rules! given {
            ($($f:ident),*) => {$( if self.$f.is_some() { keys.push(stringify!($f)); } )*};
        }
        given!(
            n,
            count,
            flows,
            per_flow,
            radius,
            width,
            height,
            spacing,
            distance,
            separation,
            neighbours,
            range,
            center,
            phase,
            offset,
            min_spacing,
            jitter,
            speed,
            fast_speed,
            slow_speed,
            heading,
            desired
        );
        keys
    }

    fn into_spec(self) -> Result<GeneratorSpec, String> {
        let Some(kind) = self.kind.clone() else {
            return Err("missing field `kind`".into());
        };
        let Some(&(_, required, optional)) = GENERATOR_KINDS.iter().find(|k| k.0 == kind) else {
            let names: Vec<String> = GENERATOR_KINDS
                .iter()
                .map(|k| format!("`{}`", k.0))
                .collect();
            return Err(format!(
                "unknown kind {}, expected one of {}",
                crate::error::echo(&kind),
                names.join(", ")
            ));
        };
        for key in self.given() {
            if !required.contains(&key) && !optional.contains(&key) {
                let keys: Vec<String> = (required.iter().chain(optional))
                    .map(|k| format!("`{k}`"))
                    .collect();
                return Err(format!(
                    "unknown field `{key}` for kind \"{kind}\", expected one of {}",
                    keys.join(", ")
                ));
            }
        }
        macro_rules! req {
            ($f:ident) => {{
                let Some(v) = self.$f else {
                    return Err(format!(
                        "missing field `{}` (kind \"{kind}\")",
                        stringify!($f)
                    ));
                };
                v
            }};
        }
        Ok(match kind.as_str() {
            "circle" => GeneratorSpec::Circle {
                n: req!(n),
                radius: req!(radius),
                center: self.center,
                phase: self.phase,
                speed: self.speed,
                desired: self.desired,
            },
            "random_disc" => GeneratorSpec::RandomDisc {
                n: req!(n),
                radius: req!(radius),
                center: self.center,
                min_spacing: self.min_spacing,
                heading: self.heading,
                jitter: self.jitter,
                speed: self.speed,
                desired: self.desired,
            },
            "random_box" => GeneratorSpec::RandomBox {
                n: req!(n),
                width: req!(width),
                height: req!(height),
                center: self.center,
                min_spacing: self.min_spacing,
                heading: self.heading,
                speed: self.speed,
                desired: self.desired,
            },
            "density" => GeneratorSpec::Density {
                count: req!(count),
                neighbours: self.neighbours,
                range: self.range,
                min_spacing: self.min_spacing,
                speed: self.speed,
                desired: self.desired,
            },
            "crossing_flows" => GeneratorSpec::CrossingFlows {
                flows: req!(flows),
                per_flow: req!(per_flow),
                spacing: req!(spacing),
                distance: req!(distance),
                speed: self.speed,
                desired: self.desired,
            },
            "head_on" => GeneratorSpec::HeadOn {
                separation: req!(separation),
                offset: self.offset,
                speed: self.speed,
                desired: self.desired,
            },
            "overtaking" => GeneratorSpec::Overtaking {
                separation: req!(separation),
                fast_speed: req!(fast_speed),
                slow_speed: req!(slow_speed),
                offset: self.offset,
                desired: self.desired,
            },
            _ => GeneratorSpec::RandomConflicted {
                n: req!(n),
                radius: req!(radius),
                jitter: self.jitter,
                speed: self.speed,
                desired: self.desired,
            },
        })
    }
}

impl<'de> Deserialize<'de> for GeneratorSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        GeneratorFields::deserialize(d)?
            .into_spec()
            .map_err(serde::de::Error::custom)
    }
}

/// A scenario file, as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Short name.
    pub name: Option<String>,
    /// Duration, s (default 20).
    pub duration: Option<NonNegative>,
    /// Time step, s (default 0.01).
    pub dt: Option<Positive>,
    /// Seed for randomized generators (default 0).
    pub seed: Option<u64>,
    /// Sensing range, units (default: everyone senses everyone).
    pub sensing_range: Option<Positive>,
    /// Imperfect sensing: noise, latency, dropout, refresh period, navigation error
    /// (default: perfect); `range` in it is `sensing_range`.
    pub sensing: Option<SensingSpec>,
    /// Avoidance policy, a name of the registry the file is parsed with: "deconflict"
    /// (default), "deconflict-live", "deconflict-asym", "orca", "orca-margin", "cbf",
    /// "bands" or "none" with `deconflict_eval::registry()` (see `docs/comparison.md`).
    pub policy: Option<String>,
    /// Fraction of vehicles (chosen by the seed) that are non-cooperative (default 0).
    pub non_cooperative_fraction: Option<NonNegative>,
    /// Controller parameters.
    pub params: Option<ParamsSpec>,
    /// Options of `policy = "deconflict-live"` (see `docs/beyond-the-paper.md`).
    pub live: Option<LiveSpec>,
    /// Numeric options of the policy (e.g. `margin` of `orca-margin`), checked against the
    /// keys the method declares ([`Method::options`]).
    pub options: Option<toml::Table>,
    /// Default desired controller (default: path following with k1 = 1, k2 = 5).
    pub desired: Option<DesiredSpec>,
    /// Explicit vehicles.
    #[serde(default)]
    pub vehicles: Vec<VehicleSpec>,
    /// Generators.
    #[serde(default)]
    pub generate: Vec<GeneratorSpec>,
}

/// A validated scenario, ready to build worlds: every default resolved, every value checked.
/// Parsed from a file ([`Scenario::parse`]) or built as a value (campaigns).
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Name (file stem if not given).
    pub name: String,
    /// Settings.
    pub settings: Settings,
    /// Seed.
    pub seed: u64,
    /// The avoidance method (`policy = "…"`; default the paper's law).
    pub method: Method,
    /// Options of `deconflict-live`, resolved (the paper's law for other policies).
    pub live: Live,
    /// The method's numeric options set in `[options]` (checked; the others default).
    pub options: OptionValues,
    /// The listed vehicles (`[[vehicles]]`), in file order, before the generated ones.
    pub listed: Vec<VehiclePlan>,
    /// The generators (`[[generate]]`), in file order.
    pub generators: Vec<Generator>,
    /// Fraction of all vehicles, chosen by the seed, that do not avoid (0: none).
    pub non_cooperative_fraction: f64,
    /// Imperfect sensing (`[sensing]`; default [`SensorModel::PERFECT`]), its draws keyed
    /// by `seed`.
    pub sensing: SensorModel,
}

impl Scenario {
    /// A fresh instance of the scenario's policy, with its options.
    pub fn policy(&self) -> Box<dyn Avoidance> {
        self.method.policy(&MethodOptions {
            params: self.settings.params,
            live: (self.method == LIVE_LAW).then_some(self.live),
            values: self.options.clone(),
        })
    }

    /// The scenario flown by `method` instead (`--policy`): its `[options]` must be options
    /// of `method` too.
    pub fn set_method(&mut self, method: Method) -> Result<(), SimError> {
        self.options = method.options(self.options.iter(), "options")?;
        self.method = method;
        Ok(())
    }

    /// Reads and validates a scenario file; `policy` names are looked up in `methods`.
    pub fn load(path: &Path, methods: &Registry) -> Result<Self, SimError> {
        load_file(path, |text, stem| Self::parse(text, stem, methods))
    }

    /// Parses scenario text; `default_name` names it if the text does not, and `policy`
    /// names are looked up in `methods`.
    pub fn parse(text: &str, default_name: &str, methods: &Registry) -> Result<Self, SimError> {
        let file: ScenarioFile = toml::from_str(text)
            .map_err(|e| SimError::file("<scenario>", e.to_string().trim_end().to_string()))?;
        let p = file.params.clone();
        let mut params = Params::default();
        if let Some(p) = &p {
            if let Some(v) = p.d_sep {
                params.d_sep = v.0;
            }
            if let Some(v) = p.u_max {
                params.u_max = v.0;
            }
            if let Some(v) = p.epsilon {
                params.epsilon = v.0;
            }
            match (p.saturation, p.right_fraction) {
                (Some(SaturationSpec::Asymmetric), f) => {
                    params.saturation = Saturation::Asymmetric {
                        right_fraction: f.map_or(0.5, |f| f.0),
                    }
                }
                (_, Some(_)) => {
                    return Err(SimError::invalid(
                        "params.right_fraction",
                        "only meaningful with saturation = \"asymmetric\"",
                    ))
                }
                _ => {}
            }
        }
        params.validate().map_err(|e| SimError::law("params", e))?;
        if file.vehicles.is_empty() && file.generate.is_empty() {
            return Err(SimError::invalid(
                "vehicles",
                "the scenario has no [[vehicles]] and no [[generate]]",
            ));
        }
        if let Some(f) = file.non_cooperative_fraction {
            if f.0 > 1.0 {
                return Err(SimError::invalid(
                    "non_cooperative_fraction",
                    format!("{} must be in [0, 1]", f.0),
                ));
            }
        }
        let method = match &file.policy {
            Some(name) => methods.get(name, "policy")?,
            None => PAPER_LAW,
        };
        let live = match (file.live, method.name) {
            (spec, name) if name == LIVE_LAW.name => {
                spec.unwrap_or_default().resolve(&params, "live")?
            }
            (Some(_), other) => {
                return Err(SimError::invalid(
                    "live",
                    format!("a [live] table needs policy = \"deconflict-live\", not {other:?}"),
                ))
            }
            (None, _) => Live::PAPER,
        };
        let options = match &file.options {
            None => OptionValues::default(),
            Some(table) => {
                let mut values = Vec::new();
                for (key, value) in table {
                    let v = match value {
                        toml::Value::Float(v) => *v,
                        toml::Value::Integer(i) => *i as f64,
                        other => {
                            return Err(SimError::invalid(
                                format!("options.{key}"),
                                format!("{other} is not a number"),
                            ))
                        }
                    };
                    values.push((key.as_str(), v));
                }
                method.options(values, "options")?
            }
        };
        let spec = file.sensing.unwrap_or_default();
        let sensing = spec.resolve(SensorModel::PERFECT)?;
        let sensing_range = spec.range_beside(file.sensing_range.map(|v| v.0))?;
        let settings = Settings {
            params,
            dt: file.dt.map_or(0.01, |v| v.0),
            duration: file.duration.map_or(20.0, |v| v.0),
            sensing_range,
        };
        let default_desired = file
            .desired
            .as_ref()
            .map_or_else(DesiredPlan::default, desired_plan);
        let listed = file
            .vehicles
            .iter()
            .enumerate()
            .map(|(k, v)| vehicle_plan(v, k, params.d_sep, &default_desired))
            .collect::<Result<_, _>>()?;
        let generators = file
            .generate
            .iter()
            .enumerate()
            .map(|(k, g)| generator(g, k, params.d_sep, &default_desired))
            .collect::<Result<_, _>>()?;
        Ok(Scenario {
            name: file
                .name
                .clone()
                .unwrap_or_else(|| default_name.to_string()),
            settings,
            seed: file.seed.unwrap_or(0),
            method,
            live,
            options,
            listed,
            generators,
            non_cooperative_fraction: file.non_cooperative_fraction.map_or(0.0, |f| f.0),
            sensing,
        })
    }

    /// Generates the vehicles (deterministic in the seed): the listed ones, then each
    /// generator's, then the non-cooperative ones chosen.
    pub fn vehicles(&self) -> Result<Vec<Vehicle>, SimError> {
        let d_sep = self.settings.params.d_sep;
        let mut out: Vec<Vehicle> = Vec::new();
        for v in &self.listed {
            out.push(Vehicle {
                id: out.len() as u32,
                start: v.start,
                desired: v.desired.build(&v.start, Vec2::ZERO),
                cooperative: v.cooperative,
                radius: v.radius,
            });
        }
        let mut rng = SplitMix64::new(self.seed);
        for (k, g) in self.generators.iter().enumerate() {
            let field = format!("generate[{k}]");
            g.generate(&field, d_sep, &mut rng, &mut |start, desired, center| {
                out.push(Vehicle {
                    id: out.len() as u32,
                    start,
                    desired: desired.build(&start, center),
                    cooperative: true,
                    radius: d_sep / 2.0,
                });
            })?;
        }
        let f = self.non_cooperative_fraction;
        if f > 0.0 {
            let mut picker = SplitMix64::new(self.seed ^ 0x006e_6f6e_636f_6f70);
            for v in out.iter_mut() {
                if picker.unit() < f {
                    v.cooperative = false;
                }
            }
        }
        Ok(out)
    }

    /// A world for this scenario (with its `[sensing]` model, keyed by its seed).
    pub fn world(&self) -> Result<World, SimError> {
        let world = World::with_policy(self.settings, self.vehicles()?, self.policy())?;
        if self.sensing.is_perfect() {
            return Ok(world);
        }
        world.with_sensor(self.sensing, self.seed)
    }
}

/// Reads `path` and parses it with `parse(text, file stem)`; every error is reported as the
/// file's, with the field where the parser named one (scenario and campaign files alike).
pub fn load_file<T>(
    path: &Path,
    parse: impl FnOnce(&str, &str) -> Result<T, SimError>,
) -> Result<T, SimError> {
    let text = crate::files::read_input(path)?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    parse(&text, &stem).map_err(|e| match e {
        SimError::File { message, .. } => SimError::file(path, message),
        SimError::Invalid { field, message } => SimError::file(path, format!("{field}: {message}")),
        SimError::Law { context, source } => SimError::file(path, format!("{context}: {source}")),
        other => other,
    })
}

/// A desired controller as written, with its defaults.
fn desired_plan(spec: &DesiredSpec) -> DesiredPlan {
    let radius_gain = |radius: &Option<Positive>, gain: &Option<Positive>| {
        (radius.map_or(1.0, |v| v.0), gain.map_or(1.0, |v| v.0))
    };
    match spec {
        DesiredSpec::Path { k1, k2 } => DesiredPlan::Path {
            k1: k1.map_or(1.0, |v| v.0),
            k2: k2.map_or(5.0, |v| v.0),
        },
        DesiredSpec::Constant { rate } => DesiredPlan::Constant {
            rate: rate.map_or(0.0, |v| v.0),
        },
        DesiredSpec::Goal {
            goal,
            antipode,
            radius,
            gain,
        } => {
            let (radius, gain) = radius_gain(radius, gain);
            let goal = match (goal, antipode) {
                (Some([x, y]), _) => GoalPoint::At(Vec2::new(x.0, y.0)),
                (None, Some(true)) => GoalPoint::Antipode,
                _ => GoalPoint::Ahead,
            };
            DesiredPlan::Goal { goal, radius, gain }
        }
        DesiredSpec::Waypoints {
            points,
            radius,
            gain,
        } => {
            let (radius, gain) = radius_gain(radius, gain);
            DesiredPlan::Waypoints {
                points: points.iter().map(|[x, y]| Vec2::new(x.0, y.0)).collect(),
                radius,
                gain,
            }
        }
    }
}

/// `[[vehicles]]` entry `k`, with the scenario's defaults.
fn vehicle_plan(
    v: &VehicleSpec,
    k: usize,
    d_sep: f64,
    default_desired: &DesiredPlan,
) -> Result<VehiclePlan, SimError> {
    let start = VehicleState::at(v.x.0, v.y.0)
        .with_heading(v.heading.0)
        .with_speed(v.speed.map_or(1.0, |s| s.0));
    start
        .validate()
        .map_err(|e| SimError::law(format!("vehicles[{k}]"), e))?;
    Ok(VehiclePlan {
        start,
        radius: v.radius.map_or(d_sep / 2.0, |r| r.0),
        cooperative: v.cooperative.unwrap_or(true),
        desired: v
            .desired
            .as_ref()
            .map_or_else(|| default_desired.clone(), desired_plan),
    })
}

/// `[[generate]]` entry `k`, with the scenario's defaults (speed 1, centre at the origin,
/// spacing d_sep, the scenario's desired controller, and each kind's own).
fn generator(
    g: &GeneratorSpec,
    k: usize,
    d_sep: f64,
    default_desired: &DesiredPlan,
) -> Result<Generator, SimError> {
    let plan = |d: &Option<DesiredSpec>| {
        d.as_ref()
            .map_or_else(|| default_desired.clone(), desired_plan)
    };
    let speed = |s: &Option<NonNegative>| s.map_or(1.0, |s| s.0);
    let center = |c: &Option<[Finite; 2]>| c.map_or(Vec2::ZERO, |[x, y]| Vec2::new(x.0, y.0));
    let spacing = |s: &Option<NonNegative>| s.map_or(d_sep, |s| s.0);
    Ok(match g {
        GeneratorSpec::Circle {
            n,
            radius,
            center: c,
            phase,
            speed: v,
            desired,
        } => Generator::Circle {
            n: n.0,
            radius: radius.0,
            center: center(c),
            phase: phase.map_or(0.0, |p| p.0),
            speed: speed(v),
            desired: plan(desired),
        },
        GeneratorSpec::RandomDisc {
            n,
            radius,
            center: c,
            min_spacing,
            heading,
            jitter,
            speed: v,
            desired,
        } => Generator::RandomDisc {
            n: n.0,
            radius: radius.0,
            center: center(c),
            min_spacing: spacing(min_spacing),
            heading: heading.unwrap_or_default(),
            jitter: jitter.map(|j| j.0),
            speed: speed(v),
            desired: plan(desired),
        },
        GeneratorSpec::RandomBox {
            n,
            width,
            height,
            center: c,
            min_spacing,
            heading,
            speed: v,
            desired,
        } => Generator::RandomBox {
            n: n.0,
            width: width.0,
            height: height.0,
            center: center(c),
            min_spacing: spacing(min_spacing),
            heading: heading.unwrap_or(HeadingRule::Random),
            speed: speed(v),
            desired: plan(desired),
        },
        GeneratorSpec::Density {
            count,
            neighbours,
            range,
            min_spacing,
            speed: v,
            desired,
        } => Generator::Density {
            count: count.0,
            neighbours: neighbours.map_or(10.0, |v| v.0),
            range: range.map_or(10.0, |v| v.0),
            min_spacing: min_spacing.map_or(d_sep, |v| v.0),
            speed: speed(v),
            desired: plan(desired),
        },
        GeneratorSpec::CrossingFlows {
            flows,
            per_flow,
            spacing,
            distance,
            speed: v,
            desired,
        } => {
            if flows.0 != 2 && flows.0 != 4 {
                return Err(SimError::invalid(
                    format!("generate[{k}].flows"),
                    format!("{} must be 2 or 4", flows.0),
                ));
            }
            Generator::CrossingFlows {
                flows: flows.0,
                per_flow: per_flow.0,
                spacing: spacing.0,
                distance: distance.0,
                speed: speed(v),
                desired: plan(desired),
            }
        }
        GeneratorSpec::HeadOn {
            separation,
            offset,
            speed: v,
            desired,
        } => Generator::HeadOn {
            separation: separation.0,
            offset: offset.map_or(0.0, |o| o.0),
            speed: speed(v),
            desired: plan(desired),
        },
        GeneratorSpec::Overtaking {
            separation,
            fast_speed,
            slow_speed,
            offset,
            desired,
        } => Generator::Overtaking {
            separation: separation.0,
            fast_speed: fast_speed.0,
            slow_speed: slow_speed.0,
            offset: offset.map_or(0.0, |o| o.0),
            desired: plan(desired),
        },
        GeneratorSpec::RandomConflicted {
            n,
            radius,
            jitter,
            speed: v,
            desired,
        } => Generator::RandomConflicted {
            n: n.0,
            radius: radius.0,
            jitter: jitter.map_or(0.35, |j| j.0),
            speed: speed(v),
            desired: plan(desired),
        },
    })
}
