//! Statistics of a comparison campaign: per method × family tables for `summary.md` and the
//! series behind the comparison figures. Everything is computed from results.csv rows, so a
//! resumed, sharded or merged campaign summarises exactly what its file holds.
//!
//! ```text
//! failure            a run with at least one collision (a pair closer than d_sep)
//! deep failure       a run whose minimum separation is below 0.9 d_sep (not a graze)
//! collision rate     failures / runs, with the Wilson score interval at 95 %:
//!                    (p̂ + z²/2N ± z √(p̂(1−p̂)/N + z²/4N²)) / (1 + z²/N),  z = 1.959964
//! quantiles          nearest rank: q-quantile of N sorted values = value number ⌈qN⌉
//! bad tail           p95 for "larger is worse" metrics; p5 for the minimum separation
//! never              a run that never became conflict-free counts as +∞ in its quantiles
//! ```

use std::fmt::Write as _;

use crate::campaign::Campaign;
use crate::results::ResultRow;

/// A collision is *deep* when the pair came closer than this fraction of d_sep.
pub const DEEP: f64 = 0.9;

/// z of the two-sided 95 % normal interval.
pub const Z95: f64 = 1.959_963_984_540_054;

/// Wilson score interval (95 %) for `k` successes in `n` trials; (0, 1) when n = 0.
pub fn wilson_interval(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = Z95 * Z95;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = Z95 * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denom;
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// Median of `values` (sorted in place); the mean of the middle two for an even count.
pub(crate) fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if !n.is_multiple_of(2) {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// Nearest-rank quantile of `values` (sorted here; ∞ allowed), `None` if empty.
pub fn quantile(values: &[f64], q: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let rank = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len());
    Some(v[rank - 1])
}

/// Median and a tail quantile of one metric.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Spread {
    /// Median.
    pub median: Option<f64>,
    /// The bad-tail quantile (p95, or p5 for the minimum separation).
    pub tail: Option<f64>,
}

impl Spread {
    fn of(values: &[f64], tail_q: f64) -> Self {
        Spread {
            median: quantile(values, 0.5),
            tail: quantile(values, tail_q),
        }
    }
}

/// One method on one family (or on all families pooled).
#[derive(Clone, Debug, PartialEq)]
pub struct GroupSummary {
    /// Method name.
    pub method: String,
    /// Family name ("all" when pooled).
    pub family: String,
    /// Runs.
    pub runs: usize,
    /// Runs with at least one collision.
    pub failures: usize,
    /// Wilson 95 % interval of failures / runs.
    pub failure_ci: (f64, f64),
    /// Runs whose minimum separation is below [`DEEP`] · d_sep.
    pub deep_failures: usize,
    /// Runs with a collision that began after the first conflict-free instant.
    pub late_failures: usize,
    /// Minimum separation (tail: p5).
    pub min_separation: Spread,
    /// Pair-seconds in collision.
    pub time_in_collision: Spread,
    /// Time to the first conflict-free instant (never = ∞).
    pub time_conflict_free: Spread,
    /// Runs that never became conflict-free.
    pub never_free: usize,
    /// Fraction of goal vehicles that reached the goal (`None` without goals).
    pub goals_reached: Option<f64>,
    /// Run-mean time to goal.
    pub time_to_goal: Spread,
    /// Run-mean extra path.
    pub extra_path: Spread,
    /// Run-mean ∫u² dt.
    pub effort: Spread,
    /// Run-mean sign changes of u per second.
    pub chattering: Spread,
    /// Runs with at least one stalled vehicle.
    pub stalled_runs: usize,
    /// Stalled vehicles / cooperative vehicles.
    pub stalled_fraction: f64,
    /// CBF: runs with at least one infeasible QP, and infeasible calls / control calls.
    pub solver_failures: Option<(usize, f64)>,
}

/// One method on one family at one size.
#[derive(Clone, Debug, PartialEq)]
pub struct SizeSummary {
    /// Method name.
    pub method: String,
    /// Family name.
    pub family: String,
    /// Vehicle count.
    pub n: usize,
    /// Runs.
    pub runs: usize,
    /// Runs with a collision.
    pub failures: usize,
    /// Wilson 95 % interval of failures / runs.
    pub failure_ci: (f64, f64),
    /// Run-mean extra path.
    pub extra_path: Spread,
    /// Run-mean chattering.
    pub chattering: Spread,
    /// Runs with a stalled vehicle.
    pub stalled_runs: usize,
}

/// Everything summary.md and the figures show.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Campaign name.
    pub campaign: String,
    /// Runs the campaign defines.
    pub expected_runs: usize,
    /// Runs present in the rows.
    pub present_runs: usize,
    /// Method names in campaign order.
    pub methods: Vec<String>,
    /// (family name, description, sizes) in campaign order.
    pub families: Vec<(String, String, Vec<usize>)>,
    /// d_sep, units.
    pub d_sep: f64,
    /// Per method, all families pooled.
    pub overall: Vec<GroupSummary>,
    /// Per family, then method.
    pub groups: Vec<GroupSummary>,
    /// Per family, size, method.
    pub sizes: Vec<SizeSummary>,
    /// Minimum separation of every run: per family, per method (campaign order).
    pub min_separations: Vec<Vec<Vec<f64>>>,
}

fn group(method: &str, family: &str, rows: &[&ResultRow], d_sep: f64) -> GroupSummary {
    let runs = rows.len();
    let failures = rows.iter().filter(|r| r.collision_pairs > 0).count();
    let col = |f: &dyn Fn(&ResultRow) -> Option<f64>| -> Vec<f64> {
        rows.iter().filter_map(|r| f(r)).collect()
    };
    let goal_vehicles: usize = rows.iter().map(|r| r.goal_vehicles).sum();
    let reached: usize = rows.iter().map(|r| r.goals_reached).sum();
    let cooperative: usize = rows.iter().map(|r| r.cooperative).sum();
    let stalled: usize = rows.iter().map(|r| r.stalled).sum();
    let solver = rows.iter().any(|r| r.solver_failures.is_some()).then(|| {
        let runs_with = rows
            .iter()
            .filter(|r| r.solver_failures.unwrap_or(0) > 0)
            .count();
        let fails: u64 = rows.iter().filter_map(|r| r.solver_failures).sum();
        let calls: f64 = rows.iter().map(|r| (r.n * (r.steps + 1)) as f64).sum();
        (runs_with, fails as f64 / calls.max(1.0))
    });
    GroupSummary {
        method: method.to_string(),
        family: family.to_string(),
        runs,
        failures,
        failure_ci: wilson_interval(failures, runs),
        deep_failures: rows
            .iter()
            .filter(|r| r.min_separation.is_some_and(|d| d < DEEP * d_sep))
            .count(),
        late_failures: rows.iter().filter(|r| r.entries_after_free > 0).count(),
        min_separation: Spread::of(&col(&|r| r.min_separation), 0.05),
        time_in_collision: Spread::of(&col(&|r| Some(r.time_in_collision)), 0.95),
        time_conflict_free: Spread::of(
            &col(&|r| Some(r.time_conflict_free.unwrap_or(f64::INFINITY))),
            0.95,
        ),
        never_free: rows
            .iter()
            .filter(|r| r.time_conflict_free.is_none())
            .count(),
        goals_reached: (goal_vehicles > 0).then(|| reached as f64 / goal_vehicles as f64),
        time_to_goal: Spread::of(&col(&|r| r.time_to_goal_mean), 0.95),
        extra_path: Spread::of(&col(&|r| r.extra_path_mean), 0.95),
        effort: Spread::of(&col(&|r| Some(r.effort_mean)), 0.95),
        chattering: Spread::of(&col(&|r| Some(r.chattering_mean)), 0.95),
        stalled_runs: rows.iter().filter(|r| r.stalled > 0).count(),
        stalled_fraction: if cooperative > 0 {
            stalled as f64 / cooperative as f64
        } else {
            0.0
        },
        solver_failures: solver,
    }
}

impl Summary {
    /// Statistics of `rows` (any order; runs outside the campaign are the caller's bug).
    pub fn new(campaign: &Campaign, rows: &[ResultRow]) -> Self {
        let methods: Vec<String> = campaign.methods.iter().map(|m| m.name.clone()).collect();
        let d_sep = campaign.params.d_sep;
        let mut groups = Vec::new();
        let mut sizes = Vec::new();
        let mut min_separations = Vec::new();
        for f in &campaign.families {
            let mut per_method = Vec::new();
            for m in &methods {
                let sel: Vec<&ResultRow> = rows
                    .iter()
                    .filter(|r| r.family == f.name && r.method == *m)
                    .collect();
                groups.push(group(m, &f.name, &sel, d_sep));
                per_method.push(sel.iter().filter_map(|r| r.min_separation).collect());
                for &n in &f.sizes {
                    let at: Vec<&ResultRow> = sel.iter().copied().filter(|r| r.n == n).collect();
                    let failures = at.iter().filter(|r| r.collision_pairs > 0).count();
                    let extra: Vec<f64> = at.iter().filter_map(|r| r.extra_path_mean).collect();
                    let chatter: Vec<f64> = at.iter().map(|r| r.chattering_mean).collect();
                    sizes.push(SizeSummary {
                        method: m.clone(),
                        family: f.name.clone(),
                        n,
                        runs: at.len(),
                        failures,
                        failure_ci: wilson_interval(failures, at.len()),
                        extra_path: Spread::of(&extra, 0.95),
                        chattering: Spread::of(&chatter, 0.95),
                        stalled_runs: at.iter().filter(|r| r.stalled > 0).count(),
                    });
                }
            }
            min_separations.push(per_method);
        }
        let overall = methods
            .iter()
            .map(|m| {
                let sel: Vec<&ResultRow> = rows.iter().filter(|r| r.method == *m).collect();
                group(m, "all", &sel, d_sep)
            })
            .collect();
        Summary {
            campaign: campaign.name.clone(),
            expected_runs: campaign.runs().len(),
            present_runs: rows.len(),
            methods,
            families: campaign
                .families
                .iter()
                .map(|f| (f.name.clone(), f.describe(), f.sizes.clone()))
                .collect(),
            d_sep: campaign.params.d_sep,
            overall,
            groups,
            sizes,
            min_separations,
        }
    }

    /// The summary as Markdown (deterministic: same rows, same bytes).
    pub fn markdown(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "# Comparison campaign `{}`\n", self.campaign);
        let _ = writeln!(
            s,
            "{} of {} runs present{}. d_sep = {}. A *failure* is a run with at least one collision \
             (a pair closer than d_sep; pairs of two non-cooperative vehicles are not counted); \
             the interval is Wilson's at 95 %; *deep* failures came closer than {DEEP} d_sep \
             (the others are grazes); *after conflict-free* counts runs with a collision that \
             began after the first instant without any conflict (Theorem 1 says none, in \
             continuous time, for the paper's law). Quantiles are nearest-rank over runs; each run \
             contributes its mean over cooperative vehicles. \"p5\"/\"p95\" is the bad tail. \
             *Stalled* = a vehicle with an unfinished task whose progress over the last 20 s \
             was under 1 unit (deadlock or livelock).\n",
            self.present_runs,
            self.expected_runs,
            if self.present_runs < self.expected_runs {
                " (incomplete: a shard or an interrupted campaign)"
            } else {
                ""
            },
            self.d_sep
        );
        let _ = writeln!(s, "## All families pooled\n");
        self.safety_table(&mut s, &self.overall);
        self.efficiency_table(&mut s, &self.overall);
        for (name, describe, sizes) in &self.families {
            let _ = writeln!(s, "## {name}\n");
            let _ = writeln!(
                s,
                "{describe}; n = {}.\n",
                sizes
                    .iter()
                    .map(|n| n.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            let g: Vec<GroupSummary> = self
                .groups
                .iter()
                .filter(|g| g.family == *name)
                .cloned()
                .collect();
            self.safety_table(&mut s, &g);
            self.efficiency_table(&mut s, &g);
            if sizes.len() > 1 {
                self.size_table(&mut s, name);
            }
        }
        s
    }

    fn safety_table(&self, s: &mut String, groups: &[GroupSummary]) {
        let _ = writeln!(
            s,
            "| method | runs | failures | collision rate [95 % CI] | deep (< {DEEP} d_sep) | after conflict-free | min sep median (p5) | pair-s in collision median (p95) | t conflict-free median (p95) | never free |"
        );
        let _ = writeln!(s, "|---|---:|---:|---|---:|---:|---|---|---|---:|");
        for g in groups {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                g.method,
                g.runs,
                g.failures,
                rate(g.failures, g.runs, g.failure_ci),
                g.deep_failures,
                g.late_failures,
                spread(g.min_separation, 3),
                spread(g.time_in_collision, 2),
                spread(g.time_conflict_free, 2),
                g.never_free
            );
        }
        s.push('\n');
    }

    fn efficiency_table(&self, s: &mut String, groups: &[GroupSummary]) {
        let _ = writeln!(
            s,
            "| method | goals reached | time to goal median (p95) | extra path median (p95) | effort ∫u² median (p95) | chattering /s median (p95) | stalled runs | stalled vehicles | CBF infeasible (runs, calls) |"
        );
        let _ = writeln!(s, "|---|---:|---|---|---|---|---:|---:|---|");
        for g in groups {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {:.1} % | {} |",
                g.method,
                g.goals_reached
                    .map_or_else(|| "–".to_string(), |f| format!("{:.1} %", 100.0 * f)),
                spread(g.time_to_goal, 1),
                spread(g.extra_path, 2),
                spread(g.effort, 2),
                spread(g.chattering, 2),
                g.stalled_runs,
                100.0 * g.stalled_fraction,
                g.solver_failures.map_or_else(
                    || "–".to_string(),
                    |(runs, frac)| format!("{runs}, {:.3} %", 100.0 * frac)
                )
            );
        }
        s.push('\n');
    }

    fn size_table(&self, s: &mut String, family: &str) {
        let _ = writeln!(
            s,
            "Failures / runs by size (extra path median in brackets, † = a run with a stalled vehicle):\n"
        );
        let _ = write!(s, "| n |");
        for m in &self.methods {
            let _ = write!(s, " {m} |");
        }
        let _ = write!(s, "\n|---:|");
        for _ in &self.methods {
            let _ = write!(s, "---|");
        }
        s.push('\n');
        let (_, _, sizes) = self
            .families
            .iter()
            .find(|f| f.0 == family)
            .expect("family of the summary");
        for &n in sizes {
            let _ = write!(s, "| {n} |");
            for m in &self.methods {
                let z = self
                    .sizes
                    .iter()
                    .find(|z| z.family == family && z.n == n && z.method == *m);
                match z {
                    Some(z) if z.runs > 0 => {
                        let _ = write!(
                            s,
                            " {}/{} ({}){} |",
                            z.failures,
                            z.runs,
                            z.extra_path
                                .median
                                .map_or_else(|| "–".to_string(), |v| format!("{v:.1}")),
                            if z.stalled_runs > 0 { " †" } else { "" }
                        );
                    }
                    _ => {
                        let _ = write!(s, " – |");
                    }
                }
            }
            s.push('\n');
        }
        s.push('\n');
    }
}

fn number(v: f64, digits: usize) -> String {
    if v.is_infinite() {
        "never".to_string()
    } else {
        format!("{v:.digits$}")
    }
}

fn spread(sp: Spread, digits: usize) -> String {
    match (sp.median, sp.tail) {
        (Some(m), Some(t)) => format!("{} ({})", number(m, digits), number(t, digits)),
        _ => "–".to_string(),
    }
}

fn rate(k: usize, n: usize, ci: (f64, f64)) -> String {
    if n == 0 {
        return "–".to_string();
    }
    format!(
        "{:.1} % [{:.1}, {:.1}]",
        100.0 * k as f64 / n as f64,
        100.0 * ci.0,
        100.0 * ci.1
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_quantiles() {
        let v = [5.0, 1.0, 3.0, 2.0, 4.0];
        assert_eq!(quantile(&v, 0.5), Some(3.0));
        assert_eq!(quantile(&v, 0.95), Some(5.0));
        assert_eq!(quantile(&v, 0.05), Some(1.0));
        assert_eq!(quantile(&[], 0.5), None);
        assert_eq!(quantile(&[1.0, f64::INFINITY], 0.95), Some(f64::INFINITY));
    }
}
