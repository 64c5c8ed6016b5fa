//! Degradation curves: how each method's safety falls off as sensing gets worse, from the
//! rows of a campaign whose families differ only in their `sensing` table
//! (`campaigns/robustness.toml`, `docs/robustness.md`).
//!
//! ```text
//! axis               the one [sensing] key in which a family differs from perfect sensing
//!                    (own_noise_correlation_time is a modifier, not an axis); a perfect family
//!                    is the level-0 point of every axis (level 1 of period_steps)
//! point              (axis, level, method): every run of every family at that level, pooled
//!                    over the campaign's scenarios, sizes and seeds
//! collision rate     runs with a collision / runs, Wilson 95 % interval (as summary.md)
//! deep rate          runs whose minimum separation fell below 0.9 d_sep (summary.md's deep
//!                    failures: not a graze of d_sep) / runs, Wilson 95 % interval
//! min separation     median over the runs of the run's minimum separation, bars p5 … p95
//!                    (nearest rank)
//! ```
//! Families that change two or more keys at once belong to no axis and are left out.
//! A campaign without a family with imperfect sensing has no degradation curves, so every
//! existing campaign's outputs are unchanged.

use std::fmt::Write as _;

use deconflict_sim::SensorModel;

use crate::campaign::Campaign;
use crate::figure_data::{FigureData, PanelData, PointData, SeriesData, SeriesKind};
use crate::results::ResultRow;
use crate::summary::{quantile, wilson_interval, DEEP};

/// The tables of the degradation curves in a campaign's directory (written only for a
/// campaign with imperfect sensing).
pub const ROBUSTNESS_FILE: &str = "robustness.md";

/// One sensing key the curves sweep.
#[derive(Clone, Copy, Debug)]
struct Axis {
    key: &'static str,
    label: &'static str,
    value: fn(&SensorModel) -> f64,
}

const AXES: [Axis; 8] = [
    Axis {
        key: "position_noise",
        label: "position noise σ (units)",
        value: |m| m.position_noise,
    },
    Axis {
        key: "heading_noise",
        label: "heading noise σ (rad)",
        value: |m| m.heading_noise,
    },
    Axis {
        key: "speed_noise",
        label: "speed noise σ (units/s)",
        value: |m| m.speed_noise,
    },
    Axis {
        key: "latency_steps",
        label: "latency (steps)",
        value: |m| f64::from(m.latency_steps),
    },
    Axis {
        key: "dropout",
        label: "dropout probability",
        value: |m| m.dropout,
    },
    Axis {
        key: "period_steps",
        label: "sensing period (steps)",
        value: |m| f64::from(m.period_steps),
    },
    Axis {
        key: "own_position_noise",
        label: "own position error σ (units)",
        value: |m| m.own_position_noise,
    },
    Axis {
        key: "own_heading_noise",
        label: "own heading error σ (rad)",
        value: |m| m.own_heading_noise,
    },
];

/// The axis of `model`: `Some(None)` for perfect sensing (every axis's base point),
/// `Some(Some(k))` when only key k differs, `None` when several do.
fn axis_of(model: &SensorModel) -> Option<Option<usize>> {
    let perfect = SensorModel::PERFECT;
    let mut differing = AXES
        .iter()
        .enumerate()
        .filter(|(_, a)| (a.value)(model) != (a.value)(&perfect))
        .map(|(k, _)| k);
    match (differing.next(), differing.next()) {
        (None, _) => Some(None),
        (Some(k), None) => Some(Some(k)),
        _ => None,
    }
}

/// One (axis, level, method) of the curves.
#[derive(Clone, Debug, PartialEq)]
pub struct DegradationPoint {
    /// The `[sensing]` key swept.
    pub axis: &'static str,
    /// Its value.
    pub level: f64,
    /// Index into [`Degradation::methods`].
    pub method: usize,
    /// Runs.
    pub runs: usize,
    /// Runs with at least one collision.
    pub failures: usize,
    /// Wilson 95 % interval of failures / runs.
    pub failure_ci: (f64, f64),
    /// Runs whose minimum separation is below [`DEEP`] · d_sep.
    pub deep_failures: usize,
    /// Wilson 95 % interval of deep_failures / runs.
    pub deep_ci: (f64, f64),
    /// Median, p5 and p95 of the runs' minimum separations (runs where no pair ever sensed
    /// each other are left out).
    pub min_separation: Option<(f64, f64, f64)>,
}

/// The degradation curves of a campaign.
#[derive(Clone, Debug, PartialEq)]
pub struct Degradation {
    /// Campaign name.
    pub campaign: String,
    /// Method names, in campaign order.
    pub methods: Vec<String>,
    /// d_sep.
    pub d_sep: f64,
    /// Points by axis (the order of the keys in `docs/formats/scenario.md`), level, method.
    pub points: Vec<DegradationPoint>,
}

impl Degradation {
    /// The curves of `rows` of `campaign`; `None` when no family of the campaign has
    /// imperfect sensing.
    pub fn new(campaign: &Campaign, rows: &[ResultRow]) -> Option<Self> {
        if campaign.families.iter().all(|f| f.sensing.is_perfect()) {
            return None;
        }
        let axis_of_family: Vec<(&str, Option<Option<usize>>)> = campaign
            .families
            .iter()
            .map(|f| (f.name.as_str(), axis_of(&f.sensing)))
            .collect();
        let family = |name: &str| {
            campaign
                .families
                .iter()
                .position(|f| f.name == name)
                .map(|k| (&campaign.families[k], axis_of_family[k].1))
        };
        let mut points = Vec::new();
        for (k, axis) in AXES.iter().enumerate() {
            // The levels of this axis: its families' values, and the perfect one.
            let mut levels: Vec<f64> = Vec::new();
            for f in &campaign.families {
                match axis_of(&f.sensing) {
                    Some(Some(a)) if a == k => levels.push((axis.value)(&f.sensing)),
                    _ => {}
                }
            }
            if levels.is_empty() {
                continue;
            }
            levels.push((axis.value)(&SensorModel::PERFECT));
            levels.sort_by(f64::total_cmp);
            levels.dedup();
            for &level in &levels {
                for (m, method) in campaign.methods.iter().enumerate() {
                    let mine: Vec<&ResultRow> = rows
                        .iter()
                        .filter(|r| r.method == method.name)
                        .filter(|r| match family(&r.family) {
                            Some((f, Some(None))) => (axis.value)(&f.sensing) == level,
                            Some((f, Some(Some(a)))) => a == k && (axis.value)(&f.sensing) == level,
                            _ => false,
                        })
                        .collect();
                    if mine.is_empty() {
                        continue;
                    }
                    let failures = mine.iter().filter(|r| r.collision_pairs > 0).count();
                    let deep = DEEP * campaign.params.d_sep;
                    let deep_failures = mine
                        .iter()
                        .filter(|r| r.min_separation.is_some_and(|d| d < deep))
                        .count();
                    let seps: Vec<f64> = mine.iter().filter_map(|r| r.min_separation).collect();
                    let min_separation = quantile(&seps, 0.5).and_then(|median| {
                        Some((median, quantile(&seps, 0.05)?, quantile(&seps, 0.95)?))
                    });
                    points.push(DegradationPoint {
                        axis: axis.key,
                        level,
                        method: m,
                        runs: mine.len(),
                        failures,
                        failure_ci: wilson_interval(failures, mine.len()),
                        deep_failures,
                        deep_ci: wilson_interval(deep_failures, mine.len()),
                        min_separation,
                    });
                }
            }
        }
        Some(Degradation {
            campaign: campaign.name.clone(),
            methods: campaign.methods.iter().map(|m| m.name.clone()).collect(),
            d_sep: campaign.params.d_sep,
            points,
        })
    }

    /// The axes with points, in order.
    fn axes(&self) -> Vec<&'static Axis> {
        AXES.iter()
            .filter(|a| self.points.iter().any(|p| p.axis == a.key))
            .collect()
    }

    /// `robustness_collisions` (runs with a collision against each axis, Wilson bars),
    /// `robustness_deep_collisions` (runs below 0.9 d_sep) and `robustness_min_separation` (median minimum separation, p5–p95 bars, d_sep marked by
    /// the panel's title): one panel per axis, one line per method.
    pub fn figures(&self) -> Vec<FigureData> {
        let panels = |value: &dyn Fn(&DegradationPoint) -> Option<PointData>,
                      y_label: &str,
                      y_range: Option<(f64, f64)>| {
            self.axes()
                .into_iter()
                .map(|axis| PanelData {
                    title: axis.key.to_string(),
                    x_label: axis.label.to_string(),
                    y_label: y_label.to_string(),
                    y_range,
                    series: (0..self.methods.len())
                        .map(|method| SeriesData {
                            method,
                            kind: SeriesKind::Lines,
                            points: self
                                .points
                                .iter()
                                .filter(|p| p.axis == axis.key && p.method == method)
                                .filter_map(value)
                                .collect(),
                        })
                        .collect(),
                    ..PanelData::default()
                })
                .collect::<Vec<_>>()
        };
        let collisions = panels(
            &|p| {
                Some(PointData {
                    x: p.level,
                    y: p.failures as f64 / p.runs as f64,
                    y_err: Some(p.failure_ci),
                })
            },
            "fraction of runs with a collision",
            Some((0.0, 1.02)),
        );
        let deep = panels(
            &|p| {
                Some(PointData {
                    x: p.level,
                    y: p.deep_failures as f64 / p.runs as f64,
                    y_err: Some(p.deep_ci),
                })
            },
            "fraction of runs below 0.9 d_sep",
            Some((0.0, 1.02)),
        );
        let separation = panels(
            &|p| {
                p.min_separation.map(|(median, lo, hi)| PointData {
                    x: p.level,
                    y: median,
                    y_err: Some((lo, hi)),
                })
            },
            "min separation (units)",
            None,
        );
        let figure = |stem, title: String, panels, bars: &str| FigureData {
            stem,
            title,
            series_labels: self.methods.clone(),
            panels,
            error_bar_label: bars.to_string(),
            reference_label: String::new(),
        };
        vec![
            figure(
                "robustness_collisions",
                format!(
                    "Runs with a collision against sensing quality ({})",
                    self.campaign
                ),
                collisions,
                "Wilson 95 % CI",
            ),
            figure(
                "robustness_deep_collisions",
                format!(
                    "Runs closer than {DEEP} d_sep against sensing quality ({})",
                    self.campaign
                ),
                deep,
                "Wilson 95 % CI",
            ),
            figure(
                "robustness_min_separation",
                format!(
                    "Minimum separation per run, median ({}; d_sep = {})",
                    self.campaign, self.d_sep
                ),
                separation,
                "p5 … p95",
            ),
        ]
    }

    /// One table per axis: for each level, each method's runs with a collision (k/N) and
    /// the median (p5) minimum separation.
    pub fn markdown(&self) -> String {
        let mut t = String::new();
        let _ = writeln!(t, "# Degradation curves: {}\n", self.campaign);
        let _ = writeln!(
            t,
            "Each cell: runs with a collision / runs, runs below {DEEP} d_sep in brackets; \
             median minimum separation (p5 in brackets), units; d_sep = {}.\n",
            self.d_sep
        );
        for axis in self.axes() {
            let _ = writeln!(t, "## {} ({})\n", axis.key, axis.label);
            let mut header = String::from("| level |");
            let mut rule = String::from("|---|");
            for m in &self.methods {
                let _ = write!(header, " {m} |");
                rule.push_str("---|");
            }
            let _ = writeln!(t, "{header}\n{rule}");
            let mut levels: Vec<f64> = self
                .points
                .iter()
                .filter(|p| p.axis == axis.key)
                .map(|p| p.level)
                .collect();
            levels.dedup();
            for level in levels {
                let mut line = format!("| {level} |");
                for m in 0..self.methods.len() {
                    let p = self
                        .points
                        .iter()
                        .find(|p| p.axis == axis.key && p.level == level && p.method == m);
                    let cell = match p {
                        None => " – |".to_string(),
                        Some(p) => match p.min_separation {
                            Some((median, p5, _)) => format!(
                                " {}/{} ({}); {median:.3} ({p5:.3}) |",
                                p.failures, p.runs, p.deep_failures
                            ),
                            None => {
                                format!(" {}/{} ({}); – |", p.failures, p.runs, p.deep_failures)
                            }
                        },
                    };
                    line.push_str(&cell);
                }
                let _ = writeln!(t, "{line}");
            }
            t.push('\n');
        }
        t
    }
}
