//! What the comparison figures show, computed from a [`Summary`]: plain data (figures of panels
//! of series of points), free of any drawing library, for `deconflict compare` to render.
//!
//! ```text
//! min_separation     one panel per family, one step line per method with runs: the empirical
//!                    distribution of the runs' minimum separations, from (0, 0) through
//!                    (x_k, k/N) for the sorted values (x clamped to 2.5 d_sep) to (2.5 d_sep, 1)
//! collisions_vs_n    one panel per family with more than one size, one line per method:
//!                    failures / runs at each size with runs, Wilson 95 % error bars
//! extra_path_vs_n    the same panels: median over runs of the run-mean extra path
//! chattering_vs_n    the same panels: median over runs of the run-mean sign changes of u / s
//! ```
//!
//! A panel's x axis is logarithmic when its family's largest size is at least 20 times its
//! smallest (its ticks are decades).

use crate::summary::{SizeSummary, Summary};

/// The upper end of the minimum-separation axis, in units of d_sep.
const ECDF_SPAN: f64 = 2.5;

/// A family's sizes get a log axis when the largest is at least this many times the smallest.
const LOG_SPAN: usize = 20;

/// One point of a [`SeriesData`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointData {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// Error bar `(lo, hi)` of y, if any.
    pub y_err: Option<(f64, f64)>,
}

/// How a series is meant to be drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SeriesKind {
    /// Straight segments through the points.
    #[default]
    Lines,
    /// A staircase: y holds from each point to the next x (an empirical distribution function).
    Steps,
}

/// One line of a panel: one method.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SeriesData {
    /// The method: an index into [`FigureData::series_labels`] (the campaign's method order),
    /// so that a method keeps its colour across panels even where other methods have no line.
    pub method: usize,
    /// How to draw it.
    pub kind: SeriesKind,
    /// Points in drawing order (by increasing x).
    pub points: Vec<PointData>,
}

/// One chart of a [`FigureData`]: one family.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PanelData {
    /// Title (the family's name).
    pub title: String,
    /// x-axis description.
    pub x_label: String,
    /// y-axis description.
    pub y_label: String,
    /// Logarithmic x axis.
    pub x_log: bool,
    /// x range; `None` fits the data.
    pub x_range: Option<(f64, f64)>,
    /// y range; `None` fits the data.
    pub y_range: Option<(f64, f64)>,
    /// A vertical reference line at this x (d_sep), if any.
    pub reference_x: Option<f64>,
    /// The lines.
    pub series: Vec<SeriesData>,
}

/// One comparison figure: a grid of panels sharing one legend.
#[derive(Clone, Debug, PartialEq)]
pub struct FigureData {
    /// File stem (`min_separation`, `collisions_vs_n`, ...).
    pub stem: &'static str,
    /// Title above the grid.
    pub title: String,
    /// Legend text of each series index: the campaign's method names.
    pub series_labels: Vec<String>,
    /// The panels, at least one.
    pub panels: Vec<PanelData>,
    /// Legend text of the error bars (empty without error bars).
    pub error_bar_label: String,
    /// Legend text of the reference line (empty without one).
    pub reference_label: String,
}

/// The comparison figures of `summary`, in the order `min_separation`, `collisions_vs_n`,
/// `extra_path_vs_n`, `chattering_vs_n`; a figure that would have no panel (no family, or no
/// family with more than one size) is left out.
pub fn comparison_figures(summary: &Summary) -> Vec<FigureData> {
    let campaign = &summary.campaign;
    let mut figures = vec![figure(
        summary,
        "min_separation",
        format!("Minimum separation per run ({campaign}): distribution"),
        min_separation_panels(summary),
        "",
        "d_sep",
    )];
    figures.push(figure(
        summary,
        "collisions_vs_n",
        format!("Runs with a collision ({campaign})"),
        by_size(
            summary,
            &|z| {
                Some((
                    z.failures as f64 / z.runs as f64,
                    Some((z.failure_ci.0, z.failure_ci.1)),
                ))
            },
            "fraction of runs",
            Some((0.0, 1.02)),
        ),
        "Wilson 95 % CI",
        "",
    ));
    figures.push(figure(
        summary,
        "extra_path_vs_n",
        format!("Extra path per vehicle, median over runs ({campaign})"),
        by_size(
            summary,
            &|z| z.extra_path.median.map(|m| (m, None)),
            "extra path (units)",
            None,
        ),
        "",
        "",
    ));
    figures.push(figure(
        summary,
        "chattering_vs_n",
        format!("Sign changes of u per second, median over runs ({campaign})"),
        by_size(
            summary,
            &|z| z.chattering.median.map(|m| (m, None)),
            "sign changes / s",
            None,
        ),
        "",
        "",
    ));
    figures.retain(|f| !f.panels.is_empty());
    figures
}

/// The empirical distribution function of `values` as step points on [0, hi]: (0, 0), then
/// (min(x_k, hi), k/N) for the values sorted ascending (k = 1..N), then (hi, 1).
pub fn ecdf_points(values: &[f64], hi: f64) -> Vec<PointData> {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len() as f64;
    let mut points = vec![point(0.0, 0.0, None)];
    points.extend(
        v.iter()
            .enumerate()
            .map(|(k, &x)| point(x.min(hi), (k + 1) as f64 / n, None)),
    );
    points.push(point(hi, 1.0, None));
    points
}

/// A y value (and optional error bar) of one (method, family, n), `None` to leave it out.
type SizeValue = dyn Fn(&SizeSummary) -> Option<(f64, Option<(f64, f64)>)>;

/// A figure of `summary`'s methods.
fn figure(
    summary: &Summary,
    stem: &'static str,
    title: String,
    panels: Vec<PanelData>,
    error_bar_label: &str,
    reference_label: &str,
) -> FigureData {
    FigureData {
        stem,
        title,
        series_labels: summary.methods.clone(),
        panels,
        error_bar_label: error_bar_label.to_string(),
        reference_label: reference_label.to_string(),
    }
}

/// One ECDF panel per family; methods without runs there get no line.
fn min_separation_panels(summary: &Summary) -> Vec<PanelData> {
    let d_sep = summary.d_sep;
    let hi = ECDF_SPAN * d_sep;
    summary
        .families
        .iter()
        .zip(&summary.min_separations)
        .map(|((name, _, _), per_method)| PanelData {
            title: name.clone(),
            x_label: "min separation".into(),
            y_label: "fraction of runs ≤ x".into(),
            x_range: Some((0.0, hi)),
            y_range: Some((0.0, 1.02)),
            reference_x: Some(d_sep),
            series: per_method
                .iter()
                .enumerate()
                .filter(|(_, v)| !v.is_empty())
                .map(|(method, v)| SeriesData {
                    method,
                    kind: SeriesKind::Steps,
                    points: ecdf_points(v, hi),
                })
                .collect(),
            ..PanelData::default()
        })
        .collect()
}

/// One panel per family with more than one size, one line per method (every method, even one
/// without points): `value` at each size with runs.
fn by_size(
    summary: &Summary,
    value: &SizeValue,
    y_label: &str,
    y_range: Option<(f64, f64)>,
) -> Vec<PanelData> {
    summary
        .families
        .iter()
        .filter(|(_, _, sizes)| sizes.len() > 1)
        .map(|(name, _, sizes)| PanelData {
            title: name.clone(),
            x_label: "vehicles n".into(),
            y_label: y_label.into(),
            x_log: sizes.iter().max().copied().unwrap_or(1)
                >= LOG_SPAN * sizes.iter().min().copied().unwrap_or(1),
            y_range,
            series: summary
                .methods
                .iter()
                .enumerate()
                .map(|(method, m)| SeriesData {
                    method,
                    kind: SeriesKind::Lines,
                    points: summary
                        .sizes
                        .iter()
                        .filter(|z| z.family == *name && z.method == *m && z.runs > 0)
                        .filter_map(|z| value(z).map(|(y, y_err)| point(z.n as f64, y, y_err)))
                        .collect(),
                })
                .collect(),
            ..PanelData::default()
        })
        .collect()
}

fn point(x: f64, y: f64, y_err: Option<(f64, f64)>) -> PointData {
    PointData { x, y, y_err }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::summary::Spread;

    fn size(method: &str, family: &str, n: usize, runs: usize, failures: usize) -> SizeSummary {
        SizeSummary {
            method: method.into(),
            family: family.into(),
            n,
            runs,
            failures,
            failure_ci: (n as f64 / 10.0, n as f64 / 5.0),
            extra_path: Spread {
                median: (runs > 0).then_some(n as f64 + 0.5),
                tail: None,
            },
            chattering: Spread {
                median: (method == "a").then_some(3.0),
                tail: None,
            },
            stalled_runs: 0,
        }
    }

    /// Methods a, b; family "wide" (sizes 2, 40), family "one" (size 5).
    fn summary() -> Summary {
        Summary {
            campaign: "tiny".into(),
            expected_runs: 9,
            present_runs: 9,
            methods: vec!["a".into(), "b".into()],
            families: vec![
                ("wide".into(), String::new(), vec![2, 40]),
                ("one".into(), String::new(), vec![5]),
            ],
            d_sep: 2.0,
            overall: Vec::new(),
            groups: Vec::new(),
            sizes: vec![
                size("a", "wide", 2, 4, 1),
                size("a", "wide", 40, 2, 2),
                size("b", "wide", 2, 0, 0), // no runs: no point
                size("b", "wide", 40, 3, 0),
                size("a", "one", 5, 1, 0),
                size("b", "one", 5, 1, 1),
            ],
            min_separations: vec![
                vec![vec![3.0, 1.0, 6.0], vec![]],
                vec![vec![2.5], vec![0.5]],
            ],
        }
    }

    /// (x, y, error bar) of a point, for comparing with literals.
    type Xy = (f64, f64, Option<(f64, f64)>);

    fn xy(points: &[PointData]) -> Vec<Xy> {
        points.iter().map(|p| (p.x, p.y, p.y_err)).collect()
    }

    #[test]
    fn ecdf_steps_through_the_sorted_values_clamped_to_the_axis() {
        // Sorted 1, 3, 6; hi = 5 clamps 6.
        assert_eq!(
            xy(&ecdf_points(&[3.0, 1.0, 6.0], 5.0)),
            [
                (0.0, 0.0, None),
                (1.0, 1.0 / 3.0, None),
                (3.0, 2.0 / 3.0, None),
                (5.0, 1.0, None),
                (5.0, 1.0, None)
            ]
        );
        assert_eq!(
            xy(&ecdf_points(&[], 5.0)),
            [(0.0, 0.0, None), (5.0, 1.0, None)]
        );
    }

    #[test]
    fn min_separation_has_a_panel_per_family_and_a_line_per_method_with_runs() {
        let figures = comparison_figures(&summary());
        let f = &figures[0];
        assert_eq!(f.stem, "min_separation");
        assert_eq!(f.title, "Minimum separation per run (tiny): distribution");
        assert_eq!(f.series_labels, ["a", "b"]);
        assert_eq!(
            (f.error_bar_label.as_str(), f.reference_label.as_str()),
            ("", "d_sep")
        );
        let titles: Vec<&str> = f.panels.iter().map(|p| p.title.as_str()).collect();
        assert_eq!(titles, ["wide", "one"]);
        let wide = &f.panels[0];
        assert_eq!(wide.x_range, Some((0.0, 5.0)));
        assert_eq!(wide.y_range, Some((0.0, 1.02)));
        assert_eq!(wide.reference_x, Some(2.0));
        assert!(!wide.x_log);
        // Method b has no runs on "wide": only a's line, a staircase.
        assert_eq!(wide.series.len(), 1);
        assert_eq!(
            (wide.series[0].method, wide.series[0].kind),
            (0, SeriesKind::Steps)
        );
        assert_eq!(wide.series[0].points[2], point(3.0, 2.0 / 3.0, None));
        let one = &f.panels[1];
        let methods: Vec<usize> = one.series.iter().map(|s| s.method).collect();
        assert_eq!(methods, [0, 1]);
        assert_eq!(
            xy(&one.series[1].points),
            [(0.0, 0.0, None), (0.5, 1.0, None), (5.0, 1.0, None)]
        );
    }

    #[test]
    fn series_against_n_cover_families_with_several_sizes_and_sizes_with_runs() {
        let figures = comparison_figures(&summary());
        let stems: Vec<&str> = figures.iter().map(|f| f.stem).collect();
        assert_eq!(
            stems,
            [
                "min_separation",
                "collisions_vs_n",
                "extra_path_vs_n",
                "chattering_vs_n"
            ]
        );
        let collisions = &figures[1];
        assert_eq!(collisions.title, "Runs with a collision (tiny)");
        assert_eq!(collisions.error_bar_label, "Wilson 95 % CI");
        // Only "wide" has more than one size; 40 ≥ 20 · 2 gives a log axis.
        assert_eq!(collisions.panels.len(), 1);
        let wide = &collisions.panels[0];
        assert_eq!(wide.title, "wide");
        assert_eq!(wide.x_label, "vehicles n");
        assert!(wide.x_log);
        assert_eq!(wide.y_range, Some((0.0, 1.02)));
        assert_eq!(wide.reference_x, None);
        assert_eq!(wide.series.len(), 2);
        assert_eq!(wide.series[0].kind, SeriesKind::Lines);
        // a: 1 of 4 at n = 2, 2 of 2 at n = 40, with the summary's intervals.
        assert_eq!(
            xy(&wide.series[0].points),
            [(2.0, 0.25, Some((0.2, 0.4))), (40.0, 1.0, Some((4.0, 8.0)))]
        );
        // b: no runs at n = 2, so only n = 40 (0 of 3).
        assert_eq!(xy(&wide.series[1].points), [(40.0, 0.0, Some((4.0, 8.0)))]);
        let extra = &figures[2].panels[0];
        assert_eq!(extra.y_range, None);
        assert_eq!(
            xy(&extra.series[0].points),
            [(2.0, 2.5, None), (40.0, 40.5, None)]
        );
        // Chattering: b has no median anywhere, so an empty line that keeps its index.
        let chatter = &figures[3].panels[0];
        assert_eq!(
            xy(&chatter.series[0].points),
            [(2.0, 3.0, None), (40.0, 3.0, None)]
        );
        assert_eq!(
            (chatter.series[1].method, chatter.series[1].points.len()),
            (1, 0)
        );
    }

    #[test]
    fn figures_without_panels_are_left_out() {
        let mut s = summary();
        s.families[0].2 = vec![2, 6];
        assert!(!comparison_figures(&s)[1].panels[0].x_log);
        s.families[0].2 = vec![2];
        let stems: Vec<&str> = comparison_figures(&s).iter().map(|f| f.stem).collect();
        assert_eq!(stems, ["min_separation"]);
    }
}
