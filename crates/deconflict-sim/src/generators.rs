//! A scenario's vehicles as validated values with every default resolved: the listed
//! vehicles, the generators that place more, and their desired controllers. A scenario file
//! is converted into these once, when it is parsed ([`crate::Scenario::parse`]); a campaign
//! builds them directly. Generating the vehicles from them is deterministic in the seed.

use core::f64::consts::{PI, TAU};

use deconflict::pair::Relative;
use deconflict::{Vec2, VehicleState};

use crate::desired::{bearing, ConstantTurn, Desired, PathFollowing, Waypoints};
use crate::error::SimError;
use crate::rng::SplitMix64;

/// Where a goal-seeking vehicle goes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GoalPoint {
    /// A fixed point.
    At(Vec2),
    /// The start reflected through the generator's centre (circle swaps).
    Antipode,
    /// No goal given: 10⁶ units ahead along the initial heading.
    Ahead,
}

/// A desired controller with its defaults resolved.
#[derive(Clone, Debug, PartialEq)]
pub enum DesiredPlan {
    /// Path following of eq. (43) along the initial heading line, gains k1 (units), k2 (1/s).
    Path {
        /// k1, units.
        k1: f64,
        /// k2, 1/s.
        k2: f64,
    },
    /// A constant desired turn rate, rad/s.
    Constant {
        /// u_d, rad/s.
        rate: f64,
    },
    /// Seek one point.
    Goal {
        /// The point.
        goal: GoalPoint,
        /// Capture radius, units.
        radius: f64,
        /// Gain, 1/s.
        gain: f64,
    },
    /// Waypoints in order.
    Waypoints {
        /// The points.
        points: Vec<Vec2>,
        /// Capture radius, units.
        radius: f64,
        /// Gain, 1/s.
        gain: f64,
    },
}

impl Default for DesiredPlan {
    /// Path following with k1 = 1, k2 = 5 (the paper's Sec. V).
    fn default() -> Self {
        DesiredPlan::Path { k1: 1.0, k2: 5.0 }
    }
}

impl DesiredPlan {
    /// The controller of a vehicle starting at `start`, placed by a generator centred at
    /// `center`.
    pub fn build(&self, start: &VehicleState, center: Vec2) -> Desired {
        match self {
            &DesiredPlan::Path { k1, k2 } => Desired::from(PathFollowing {
                origin: start.position,
                heading: start.heading,
                k1,
                k2,
            }),
            &DesiredPlan::Constant { rate } => Desired::from(ConstantTurn { rate }),
            &DesiredPlan::Goal { goal, radius, gain } => {
                let point = match goal {
                    GoalPoint::At(p) => p,
                    GoalPoint::Antipode => center * 2.0 - start.position,
                    GoalPoint::Ahead => start.position + Vec2::from_angle(start.heading) * 1e6,
                };
                Desired::from(Waypoints::new(vec![point], radius, gain))
            }
            DesiredPlan::Waypoints {
                points,
                radius,
                gain,
            } => Desired::from(Waypoints::new(points.clone(), *radius, *gain)),
        }
    }
}

/// How generated vehicles are pointed.
#[derive(Clone, Copy, Debug, serde::Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum HeadingRule {
    /// Toward the generator's centre.
    #[default]
    Inward,
    /// Uniformly random (one draw per vehicle).
    Random,
}

/// One listed vehicle.
#[derive(Clone, Debug, PartialEq)]
pub struct VehiclePlan {
    /// Its start, validated.
    pub start: VehicleState,
    /// Radius, units (a pair keeps r_i + r_j apart).
    pub radius: f64,
    /// Avoids the others.
    pub cooperative: bool,
    /// Its desired controller (centre of reference: the origin).
    pub desired: DesiredPlan,
}

/// A generator of vehicles, every field resolved (units: lengths in units, angles in rad,
/// speeds in units/s).
#[derive(Clone, Debug, PartialEq)]
pub enum Generator {
    /// `n` vehicles evenly on a circle, pointing at its centre (Fig. 5: n = 6, radius 8).
    Circle {
        /// Number of vehicles.
        n: usize,
        /// Circle radius.
        radius: f64,
        /// Centre.
        center: Vec2,
        /// Angle of the first vehicle.
        phase: f64,
        /// Speed.
        speed: f64,
        /// Desired controller.
        desired: DesiredPlan,
    },
    /// `n` vehicles uniformly in a disc, at least `min_spacing` apart.
    RandomDisc {
        /// Number of vehicles.
        n: usize,
        /// Disc radius.
        radius: f64,
        /// Centre.
        center: Vec2,
        /// Minimum initial spacing.
        min_spacing: f64,
        /// Heading rule.
        heading: HeadingRule,
        /// Heading jitter, uniform ±; `None` draws nothing (a jitter of 0 still draws).
        jitter: Option<f64>,
        /// Speed.
        speed: f64,
        /// Desired controller.
        desired: DesiredPlan,
    },
    /// `n` vehicles uniformly in a box, at least `min_spacing` apart.
    RandomBox {
        /// Number of vehicles.
        n: usize,
        /// Box width.
        width: f64,
        /// Box height.
        height: f64,
        /// Centre.
        center: Vec2,
        /// Minimum initial spacing.
        min_spacing: f64,
        /// Heading rule.
        heading: HeadingRule,
        /// Speed.
        speed: f64,
        /// Desired controller.
        desired: DesiredPlan,
    },
    /// `count` vehicles on a square at the density that puts `neighbours` within `range` of
    /// each, random headings, starts at least `min_spacing` apart: the scale test.
    Density {
        /// Number of vehicles.
        count: usize,
        /// Expected vehicles within `range`.
        neighbours: f64,
        /// The range.
        range: f64,
        /// Least distance between two starts (0: none, independent uniform draws).
        min_spacing: f64,
        /// Speed.
        speed: f64,
        /// Desired controller.
        desired: DesiredPlan,
    },
    /// `flows` streams (2 or 4) crossing at the origin, `per_flow` vehicles each.
    CrossingFlows {
        /// 2 (perpendicular) or 4 (from all sides).
        flows: usize,
        /// Vehicles per stream.
        per_flow: usize,
        /// Spacing along a stream.
        spacing: f64,
        /// Distance of each stream's lead vehicle from the origin.
        distance: f64,
        /// Speed.
        speed: f64,
        /// Desired controller.
        desired: DesiredPlan,
    },
    /// Two vehicles head-on, `separation` apart, the second offset laterally.
    HeadOn {
        /// Initial distance.
        separation: f64,
        /// Lateral offset of the second vehicle.
        offset: f64,
        /// Speed.
        speed: f64,
        /// Desired controller.
        desired: DesiredPlan,
    },
    /// A fast vehicle overtaking a slow one on the same line.
    Overtaking {
        /// Initial distance.
        separation: f64,
        /// Speed of the trailing vehicle.
        fast_speed: f64,
        /// Speed of the leading vehicle.
        slow_speed: f64,
        /// Lateral offset of the leading vehicle.
        offset: f64,
        /// Desired controller.
        desired: DesiredPlan,
    },
    /// `n` vehicles in a disc, every pair initially in conflict (Definition 2), drawn by
    /// rejection from the seed: the paper's Fig. 7 set-up.
    RandomConflicted {
        /// Number of vehicles.
        n: usize,
        /// Disc radius.
        radius: f64,
        /// Heading jitter around inward, ±.
        jitter: f64,
        /// Speed.
        speed: f64,
        /// Desired controller.
        desired: DesiredPlan,
    },
}

/// Receives each generated vehicle: its start, its desired controller and the generator's
/// centre.
pub(crate) type Place<'a> = dyn FnMut(VehicleState, &DesiredPlan, Vec2) + 'a;

impl Generator {
    /// Places the generator's vehicles through `place`, drawing from `rng`; `d_sep` is the
    /// separation Definition 2 uses for `RandomConflicted`; `field` names the generator in
    /// errors.
    pub(crate) fn generate(
        &self,
        field: &str,
        d_sep: f64,
        rng: &mut SplitMix64,
        place: &mut Place<'_>,
    ) -> Result<(), SimError> {
        match self {
            Generator::Circle {
                n,
                radius,
                center,
                phase,
                speed,
                desired,
            } => {
                for k in 0..*n {
                    let a = phase + k as f64 * TAU / *n as f64;
                    let p = *center + Vec2::from_angle(a) * *radius;
                    place(state(p, a + PI, *speed, field)?, desired, *center);
                }
            }
            Generator::RandomDisc {
                n,
                radius,
                center,
                min_spacing,
                heading,
                jitter,
                speed,
                desired,
            } => {
                let (c, r) = (*center, *radius);
                let pts = spaced_points(*n, *min_spacing, rng, field, |rng| {
                    let rad = r * rng.unit().sqrt();
                    c + Vec2::from_angle(rng.range(0.0, TAU)) * rad
                })?;
                for p in pts {
                    let h =
                        heading_by(*heading, p, c, rng) + jitter.map_or(0.0, |j| rng.range(-j, j));
                    place(state(p, h, *speed, field)?, desired, c);
                }
            }
            Generator::RandomBox {
                n,
                width,
                height,
                center,
                min_spacing,
                heading,
                speed,
                desired,
            } => {
                let (c, w, h) = (*center, *width, *height);
                let pts = spaced_points(*n, *min_spacing, rng, field, |rng| {
                    c + Vec2::new(rng.range(-w / 2.0, w / 2.0), rng.range(-h / 2.0, h / 2.0))
                })?;
                for p in pts {
                    let hd = heading_by(*heading, p, c, rng);
                    place(state(p, hd, *speed, field)?, desired, c);
                }
            }
            Generator::Density {
                count,
                neighbours,
                range,
                min_spacing,
                speed,
                desired,
            } => {
                // Expected neighbours k within range R: density ρ = k / (π R²); side² = N / ρ.
                let side = (*count as f64 * PI * range * range / neighbours).sqrt();
                let center = Vec2::new(side / 2.0, side / 2.0);
                let mut taken = SpacedGrid::new(*min_spacing);
                for _ in 0..*count {
                    let mut misses = 0usize;
                    let p = loop {
                        let p = Vec2::new(rng.range(0.0, side), rng.range(0.0, side));
                        if taken.insert_if_free(p) {
                            break p;
                        }
                        misses += 1;
                        if misses > 100_000 {
                            return Err(SimError::invalid(
                                format!("{field}.min_spacing"),
                                format!(
                                    "cannot place {count} vehicles {min_spacing} apart at this density (placed {}); lower min_spacing or neighbours",
                                    taken.len()
                                ),
                            ));
                        }
                    };
                    let h = rng.range(0.0, TAU);
                    place(state(p, h, *speed, field)?, desired, center);
                }
            }
            Generator::CrossingFlows {
                flows,
                per_flow,
                spacing,
                distance,
                speed,
                desired,
            } => {
                let step = TAU / *flows as f64 * if *flows == 2 { 0.5 } else { 1.0 };
                for f in 0..*flows {
                    let from = f as f64 * step;
                    let dir = Vec2::from_angle(from);
                    for k in 0..*per_flow {
                        let p = dir * (distance + k as f64 * spacing);
                        place(state(p, from + PI, *speed, field)?, desired, Vec2::ZERO);
                    }
                }
            }
            Generator::HeadOn {
                separation,
                offset,
                speed,
                desired,
            } => {
                let half = separation / 2.0;
                let left = state(Vec2::new(-half, 0.0), 0.0, *speed, field)?;
                place(left, desired, Vec2::ZERO);
                let right = state(Vec2::new(half, *offset), PI, *speed, field)?;
                place(right, desired, Vec2::ZERO);
            }
            Generator::Overtaking {
                separation,
                fast_speed,
                slow_speed,
                offset,
                desired,
            } => {
                let fast = state(Vec2::new(0.0, 0.0), 0.0, *fast_speed, field)?;
                place(fast, desired, Vec2::ZERO);
                let slow = state(Vec2::new(*separation, *offset), 0.0, *slow_speed, field)?;
                place(slow, desired, Vec2::ZERO);
            }
            Generator::RandomConflicted {
                n,
                radius,
                jitter,
                speed,
                desired,
            } => {
                let states = mutually_conflicted(*n, *radius, *jitter, *speed, d_sep, rng, field)?;
                for s in states {
                    place(s, desired, Vec2::ZERO);
                }
            }
        }
        Ok(())
    }
}

/// A validated state at `p`.
fn state(p: Vec2, heading: f64, speed: f64, field: &str) -> Result<VehicleState, SimError> {
    let state = VehicleState::at(p.x, p.y)
        .with_heading(heading)
        .with_speed(speed);
    state.validate().map_err(|e| SimError::law(field, e))?;
    Ok(state)
}

fn heading_by(rule: HeadingRule, p: Vec2, center: Vec2, rng: &mut SplitMix64) -> f64 {
    match rule {
        HeadingRule::Inward => bearing(p, center),
        HeadingRule::Random => rng.range(0.0, TAU),
    }
}

/// Rejection sampling of `n` points at least `spacing` apart; errors after many misses.
fn spaced_points(
    n: usize,
    spacing: f64,
    rng: &mut SplitMix64,
    field: &str,
    mut sample: impl FnMut(&mut SplitMix64) -> Vec2,
) -> Result<Vec<Vec2>, SimError> {
    let mut pts: Vec<Vec2> = Vec::with_capacity(n);
    let mut misses = 0usize;
    // O(n²) check: fine for the hundreds of vehicles these generators are for; the
    // `density` generator (a hash grid, `SpacedGrid`) serves huge n.
    while pts.len() < n {
        let p = sample(rng);
        if spacing == 0.0 || pts.iter().all(|q| (*q - p).length() >= spacing) {
            pts.push(p);
            misses = 0;
        } else {
            misses += 1;
            if misses > 100_000 {
                return Err(SimError::invalid(
                    field,
                    format!("cannot place {n} vehicles {spacing} apart: the area is too small"),
                ));
            }
        }
    }
    Ok(pts)
}

/// Points at least `spacing` apart, found through a hash grid of cells `spacing` wide (a
/// point's rivals are in its own and the 8 neighbouring cells): O(1) per point, for the
/// million-vehicle scale scenarios. A spacing of 0 accepts every point.
struct SpacedGrid {
    spacing: f64,
    cells: std::collections::HashMap<(i64, i64), Vec<Vec2>>,
    len: usize,
}

impl SpacedGrid {
    fn new(spacing: f64) -> Self {
        SpacedGrid {
            spacing,
            cells: std::collections::HashMap::new(),
            len: 0,
        }
    }

    fn len(&self) -> usize {
        self.len
    }

    /// Keeps `p` and returns true if no kept point is closer than the spacing.
    fn insert_if_free(&mut self, p: Vec2) -> bool {
        if self.spacing <= 0.0 {
            self.len += 1;
            return true;
        }
        // Finite p and spacing > 0: the cell indices are finite (saturating casts).
        let cell = (
            (p.x / self.spacing).floor() as i64,
            (p.y / self.spacing).floor() as i64,
        );
        for dx in -1..=1 {
            for dy in -1..=1 {
                let near = (cell.0.saturating_add(dx), cell.1.saturating_add(dy));
                if let Some(points) = self.cells.get(&near) {
                    if points.iter().any(|q| (*q - p).length() < self.spacing) {
                        return false;
                    }
                }
            }
        }
        self.cells.entry(cell).or_default().push(p);
        self.len += 1;
        true
    }
}

/// `n` states in a ring of radii [r/2, r], inward ± `jitter`, every pair in conflict
/// (Definition 2 at `d_sep`): the first of up to 200 000 draws that qualifies.
fn mutually_conflicted(
    n: usize,
    radius: f64,
    jitter: f64,
    speed: f64,
    d_sep: f64,
    rng: &mut SplitMix64,
    field: &str,
) -> Result<Vec<VehicleState>, SimError> {
    for _ in 0..200_000 {
        let mut states = Vec::with_capacity(n);
        for _ in 0..n {
            let rad = radius * (0.5 + 0.5 * rng.unit());
            let p = Vec2::from_angle(rng.range(0.0, TAU)) * rad;
            let h = bearing(p, Vec2::ZERO) + rng.range(-jitter, jitter);
            states.push(state(p, h, speed, field)?);
        }
        let all_conflicted = (0..n).all(|a| {
            (a + 1..n).all(|b| Relative::between(&states[a], &states[b]).is_conflict(d_sep))
        });
        if all_conflicted {
            return Ok(states);
        }
    }
    Err(SimError::invalid(
        field,
        format!("no draw put all {n} vehicles in mutual conflict; lower n or raise radius"),
    ))
}
