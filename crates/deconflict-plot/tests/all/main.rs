//! Integration tests for `deconflict-plot`.
//!
//! Each figure is rendered in memory from synthetic data resembling the paper's Section V, and
//! its content is checked in both formats: the SVG's elements (one path per track in its
//! palette colour, band rectangles where the data puts them, legend and axis text, coordinates
//! within the page) and the PNG's pixels (each palette colour inside the plot, background
//! elsewhere). A blank canvas, a missing track or wrong colours fail these tests. Bad input is
//! rejected with an error naming the field.

use std::f64::consts::{PI, TAU};
use std::sync::OnceLock;

use deconflict_plot::{
    palette, render_bands, render_controls, render_panels, render_trajectories, BandsFigure,
    ControlsFigure, Panel, PanelsFigure, PlotError, Rendered, Series, SeriesPoint, SeriesStyle,
    Track, TrajectoryFigure,
};

/// Six vehicles on a circle of radius 8 heading for the centre, as in the paper's Fig. 5. They
/// follow a made-up "avoidance" (turn right at the limit, then drift back towards the desired
/// path by law (43) with k1 = 1, k2 = 5, saturated at u_max = 1), integrated as unicycles at
/// v = 1. Not the controller: just plausible curves.
fn symmetric_tracks(n: usize, seconds: f64, dt: f64) -> Vec<Track> {
    let steps = (seconds / dt).round() as usize;
    (0..n)
        .map(|i| {
            let a = TAU * i as f64 / n as f64;
            let (x0, y0, psi0) = (8.0 * a.cos(), 8.0 * a.sin(), a + PI);
            let (mut x, mut y, mut psi) = (x0, y0, psi0);
            let mut tr = Track {
                label: format!("vehicle {}", i + 1),
                desired_path: Some([(x0, y0), (x0 + 16.0 * psi0.cos(), y0 + 16.0 * psi0.sin())]),
                ..Track::default()
            };
            for k in 0..=steps {
                let t = k as f64 * dt;
                // Signed distance to the desired path (left of it is positive).
                let d = -(x - x0) * psi0.sin() + (y - y0) * psi0.cos();
                let ud = -5.0 * (psi - psi0 + (d / 1.0).atan());
                // Vehicles give way for different times, so their curves differ.
                let give_way = 4.0 + 0.6 * i as f64;
                let u = if t < give_way {
                    -1.0 + 0.12 * t
                } else {
                    ud.clamp(-1.0, 1.0)
                };
                tr.t.push(t);
                tr.x.push(x);
                tr.y.push(y);
                tr.heading.push(psi);
                tr.u.push(u);
                tr.u_desired.push(ud);
                x += dt * psi.cos();
                y += dt * psi.sin();
                psi += dt * u;
            }
            tr
        })
        .collect()
}

/// A vehicle with a single sample (parked), and a label longer than the legend shows.
fn parked() -> Track {
    Track {
        label: "a parked vehicle with a very long label indeed".into(),
        t: vec![1.0],
        x: vec![0.0],
        y: vec![0.0],
        heading: vec![0.5],
        u: vec![0.0],
        u_desired: vec![0.0],
        desired_path: None,
        waypoints: Vec::new(),
        colour: None,
    }
}

/// Synthetic input of a bands figure.
struct BandsData {
    t: Vec<f64>,
    heading: Vec<f64>,
    bands: Vec<Vec<(f64, f64)>>,
}

impl BandsData {
    fn fig<'a>(&'a self, title: &'a str) -> BandsFigure<'a> {
        BandsFigure {
            title,
            t: &self.t,
            heading: &self.heading,
            bands: &self.bands,
        }
    }
}

/// A heading that turns from 5 rad through 2π (once, at t ≈ 3.67) and two conflict arcs, one of
/// them crossing 2π.
fn bands_data(n: usize) -> BandsData {
    let t: Vec<f64> = (0..n)
        .map(|k| k as f64 * 20.0 / (n.max(2) - 1) as f64)
        .collect();
    let heading: Vec<f64> = t.iter().map(|&s| 5.0 + 0.35 * s).collect();
    let bands = t
        .iter()
        .map(|&s| {
            let mut arcs = Vec::new();
            if s < 14.0 {
                let lo = (5.6 + 0.25 * s) % TAU;
                arcs.push((lo, lo + 1.2 * (1.0 - s / 14.0) + 0.1));
            }
            if (3.0..9.0).contains(&s) {
                arcs.push((1.0, 1.6 + 0.1 * s));
            }
            arcs
        })
        .collect();
    BandsData { t, heading, bands }
}

/// Five samples whose shading is easy to work out by hand (t in s, angles in rad):
///
/// ```text
/// samples 0, 1   t in [0, 1.5]    one arc (1, 2), the same twice: one rectangle
/// sample 2       t in [1.5, 2.5]  nothing
/// sample 3       t in [2.5, 3.5]  (3, 3.5) and (6, 7): 7 - 2π wraps to the bottom, three pieces
/// sample 4       t in [3.5, 4]    an arc wider than 2π: the whole column
/// ```
///
/// The heading goes 5.5, 6.0, then past 2π to 0.2, 0.5, 0.8: the line breaks once.
fn hand_bands() -> BandsData {
    BandsData {
        t: vec![0.0, 1.0, 2.0, 3.0, 4.0],
        heading: vec![5.5, 6.0, TAU + 0.2, 0.5, 0.8],
        bands: vec![
            vec![(1.0, 2.0)],
            vec![(1.0, 2.0)],
            vec![],
            vec![(3.0, 3.5), (6.0, 7.0)],
            vec![(0.0, 7.0)],
        ],
    }
}

/// Renders once per test binary (the figures are shared by several tests).
fn cached(
    cell: &'static OnceLock<Rendered>,
    render: impl FnOnce() -> Rendered,
) -> &'static Rendered {
    cell.get_or_init(render)
}

/// The six-vehicle trajectories figure: circles of radius 1 every 2 s over 20 s.
fn six() -> &'static [Track] {
    static TRACKS: OnceLock<Vec<Track>> = OnceLock::new();
    TRACKS.get_or_init(|| symmetric_tracks(6, 20.0, 0.05))
}

/// Page size (pixels and SVG user units).
const W: usize = 1000;
const H: usize = 800;
/// The legend column is the page right of this x.
const LEGEND_X: f64 = 785.0;
/// Fill of the conflicting-heading bands.
const BAND: (u8, u8, u8) = (246, 180, 170);
/// Reference lines (`±u_max`, `reference_x`).
const REFERENCE: (u8, u8, u8) = (120, 120, 120);
const WHITE: (u8, u8, u8) = (255, 255, 255);
const BLACK: (u8, u8, u8) = (0, 0, 0);

/// `c` as the SVG writes it, e.g. `#005AC8`.
fn hex(c: (u8, u8, u8)) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// The colour of vehicle `i`'s circles: its palette colour 45 % of the way to white.
fn light(i: usize) -> (u8, u8, u8) {
    let m = |v: u8| (f64::from(v) + (255.0 - f64::from(v)) * 0.45).round() as u8;
    let (r, g, b) = palette(i);
    (m(r), m(g), m(b))
}

/// An axis-aligned pixel rectangle, bounds included.
#[derive(Debug, Clone, Copy)]
struct Rect {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

impl Rect {
    fn grown(self, d: f64) -> Rect {
        Rect {
            x0: self.x0 - d,
            x1: self.x1 + d,
            y0: self.y0 - d,
            y1: self.y1 + d,
        }
    }

    fn contains(&self, (x, y): (f64, f64)) -> bool {
        (self.x0..=self.x1).contains(&x) && (self.y0..=self.y1).contains(&y)
    }

    fn contains_all(&self, pts: &[(f64, f64)]) -> bool {
        !pts.is_empty() && pts.iter().all(|&p| self.contains(p))
    }

    /// Pixel x of `v` on a linear axis from `a` (left edge) to `b` (right edge).
    fn x_of(&self, v: f64, (a, b): (f64, f64)) -> f64 {
        self.x0 + (v - a) / (b - a) * (self.x1 - self.x0)
    }

    /// Pixel y of `v` on a linear axis from `a` (bottom edge) to `b` (top edge).
    fn y_of(&self, v: f64, (a, b): (f64, f64)) -> f64 {
        self.y1 - (v - a) / (b - a) * (self.y1 - self.y0)
    }
}

/// The whole legend column.
const LEGEND: Rect = Rect {
    x0: LEGEND_X,
    x1: W as f64,
    y0: 0.0,
    y1: H as f64,
};

fn near(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// Just enough of an SVG reader for the documents plotters writes: one element per tag, flat.
mod svg {
    use super::Rect;

    /// One element: tag name, attribute text and (for `<text>`) its content.
    #[derive(Debug)]
    pub struct El<'a> {
        pub tag: &'a str,
        attrs: &'a str,
        pub text: &'a str,
    }

    impl El<'_> {
        pub fn attr(&self, name: &str) -> Option<&str> {
            let key = format!(" {name}=\"");
            let start = self.attrs.find(&key)? + key.len();
            let len = self.attrs[start..].find('"')?;
            Some(&self.attrs[start..start + len])
        }

        pub fn is(&self, name: &str, value: &str) -> bool {
            self.attr(name) == Some(value)
        }

        pub fn num(&self, name: &str) -> f64 {
            let v = self
                .attr(name)
                .unwrap_or_else(|| panic!("no {name} in {self:?}"));
            v.parse()
                .unwrap_or_else(|_| panic!("{name}={v:?} is not a number"))
        }

        pub fn points(&self) -> Vec<(f64, f64)> {
            let Some(p) = self.attr("points") else {
                return Vec::new();
            };
            p.split_whitespace()
                .map(|xy| {
                    let (x, y) = xy.split_once(',').expect("x,y");
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect()
        }

        /// A rectangle's pixel bounds.
        pub fn rect(&self) -> Rect {
            let (x, y) = (self.num("x"), self.num("y"));
            Rect {
                x0: x,
                x1: x + self.num("width"),
                y0: y,
                y1: y + self.num("height"),
            }
        }

        /// Every coordinate the element places on the page.
        pub fn coordinates(&self) -> Vec<(f64, f64)> {
            let mut out = self.points();
            for (x, y) in [("x", "y"), ("x1", "y1"), ("x2", "y2"), ("cx", "cy")] {
                if let (Some(_), Some(_)) = (self.attr(x), self.attr(y)) {
                    out.push((self.num(x), self.num(y)));
                }
            }
            if self.tag == "rect" {
                let r = self.rect();
                out.push((r.x1, r.y1));
            }
            out
        }
    }

    /// All opening tags of `doc`, in document order.
    pub fn elements(doc: &str) -> Vec<El<'_>> {
        let mut out = Vec::new();
        let mut rest = doc;
        while let Some(k) = rest.find('<') {
            rest = &rest[k + 1..];
            if rest.starts_with('/') {
                continue;
            }
            let end = rest.find('>').expect("tag closed");
            let head = rest[..end].trim_end_matches('/');
            let (tag, attrs) = head.split_at(head.find(' ').unwrap_or(head.len()));
            let after = &rest[end + 1..];
            let text = after[..after.find('<').unwrap_or(after.len())].trim();
            out.push(El { tag, attrs, text });
            rest = after;
        }
        out
    }
}

use svg::El;

/// A rendered SVG, parsed.
struct Svg<'a> {
    els: Vec<El<'a>>,
}

impl<'a> Svg<'a> {
    fn new(r: &'a Rendered) -> Self {
        let els = svg::elements(&r.svg);
        assert!(r.svg.trim_end().ends_with("</svg>"), "SVG not complete");
        let root = &els[0];
        assert_eq!(root.tag, "svg");
        assert!(root.is("viewBox", "0 0 1000 800"), "{root:?}");
        assert!(root.is("width", "1000") && root.is("height", "800"));
        Svg { els }
    }

    fn tagged(&self, tag: &'static str) -> impl Iterator<Item = &El<'a>> {
        self.els.iter().filter(move |e| e.tag == tag)
    }

    /// Polylines stroked in `colour`, `width` pixels wide (any width for `None`).
    fn polylines(&self, colour: (u8, u8, u8), width: Option<&str>) -> Vec<&El<'a>> {
        let c = hex(colour);
        self.tagged("polyline")
            .filter(|e| e.is("stroke", &c) && width.is_none_or(|w| e.is("stroke-width", w)))
            .collect()
    }

    /// Elements of `tag` filled with `colour`.
    fn filled(&self, tag: &'static str, colour: (u8, u8, u8)) -> Vec<&El<'a>> {
        let c = hex(colour);
        self.tagged(tag).filter(|e| e.is("fill", &c)).collect()
    }

    fn texts(&self) -> Vec<&'a str> {
        self.tagged("text").map(|e| e.text).collect()
    }

    fn assert_texts(&self, wanted: &[&str]) {
        let texts = self.texts();
        for w in wanted {
            assert!(texts.contains(w), "no text {w:?} in {texts:?}");
        }
    }

    /// The plotting area of a single-chart figure: the extent of its bold grid lines.
    fn plot(&self) -> Rect {
        let mut r = Rect {
            x0: f64::INFINITY,
            x1: f64::NEG_INFINITY,
            y0: f64::INFINITY,
            y1: f64::NEG_INFINITY,
        };
        for e in self.tagged("line").filter(|e| e.is("stroke", "#DADADA")) {
            for (x, y) in e.coordinates() {
                r.x0 = r.x0.min(x);
                r.x1 = r.x1.max(x);
                r.y0 = r.y0.min(y);
                r.y1 = r.y1.max(y);
            }
        }
        assert!(
            r.x1 - r.x0 > 500.0 && r.y1 - r.y0 > 500.0 && r.x1 < LEGEND_X,
            "no plotting area: {r:?}"
        );
        r
    }

    /// Every coordinate in the document lies on the page.
    fn assert_on_page(&self) {
        let page = Rect {
            x0: 0.0,
            x1: W as f64,
            y0: 0.0,
            y1: H as f64,
        };
        for e in &self.els[1..] {
            for p in e.coordinates() {
                assert!(page.contains(p), "{p:?} off the page in {e:?}");
            }
        }
    }
}

/// A decoded PNG.
struct Image {
    rgb: Vec<u8>,
}

impl Image {
    fn new(r: &Rendered) -> Self {
        assert_eq!(&r.png[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
        let mut reader = png::Decoder::new(std::io::Cursor::new(&r.png))
            .read_info()
            .expect("PNG decodes");
        let mut rgb = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut rgb).expect("PNG frame");
        assert_eq!((info.width, info.height), (W as u32, H as u32));
        assert_eq!(info.color_type, png::ColorType::Rgb);
        rgb.truncate(info.buffer_size());
        Image { rgb }
    }

    fn at(&self, x: usize, y: usize) -> (u8, u8, u8) {
        let k = 3 * (y * W + x);
        (self.rgb[k], self.rgb[k + 1], self.rgb[k + 2])
    }

    /// The pixels inside `r` (clamped to the page), as `(x, y, colour)`.
    fn within(&self, r: Rect) -> impl Iterator<Item = (usize, usize, (u8, u8, u8))> + '_ {
        let xs = r.x0.max(0.0).ceil() as usize..=(r.x1.min(W as f64 - 1.0).floor() as usize);
        let ys = r.y0.max(0.0).ceil() as usize..=(r.y1.min(H as f64 - 1.0).floor() as usize);
        ys.flat_map(move |y| xs.clone().map(move |x| (x, y, self.at(x, y))))
    }

    fn count(&self, c: (u8, u8, u8), r: Rect) -> usize {
        self.within(r).filter(|p| p.2 == c).count()
    }

    /// Pixels of colour `c` outside all of `allowed`.
    fn strays(&self, c: (u8, u8, u8), allowed: &[Rect]) -> Vec<(usize, usize)> {
        let all = Rect {
            x0: 0.0,
            x1: W as f64,
            y0: 0.0,
            y1: H as f64,
        };
        self.within(all)
            .filter(|&(x, y, p)| {
                p == c && !allowed.iter().any(|r| r.contains((x as f64, y as f64)))
            })
            .map(|(x, y, _)| (x, y))
            .take(5)
            .collect()
    }

    /// Everything in `r` is white.
    fn assert_white(&self, r: Rect, what: &str) {
        if let Some((x, y, p)) = self.within(r).find(|p| p.2 != WHITE) {
            panic!("{what}: pixel ({x}, {y}) is {p:?}, not background");
        }
    }
}

/// Background where a single-chart figure draws nothing: the top margin above the title, the
/// right margin of the chart (between the plot and the legend column) and the legend column
/// below its last entry (at `legend_end` pixels); and the plot is not empty.
fn assert_background(img: &Image, plot: Rect, legend_end: f64) {
    img.assert_white(
        Rect {
            x0: 0.0,
            x1: W as f64,
            y0: 0.0,
            y1: 9.0,
        },
        "top margin",
    );
    img.assert_white(
        Rect {
            x0: plot.x1 + 3.0,
            x1: LEGEND_X - 1.0,
            y0: plot.y0,
            y1: plot.y1,
        },
        "right margin of the chart",
    );
    img.assert_white(
        Rect {
            y0: legend_end,
            ..LEGEND
        },
        "legend column below the entries",
    );
    let inked = img.within(plot).filter(|p| p.2 != WHITE).count();
    assert!(inked > 5_000, "plot almost empty: {inked} non-white pixels");
}

/// Each palette colour `0..n` appears inside the plot (at least `min_plot` pixels) and in the
/// legend (at least 60: a 38 x 3 key line), and nowhere else.
fn assert_track_colours(img: &Image, plot: Rect, n: usize, min_plot: usize) {
    for i in 0..n {
        let c = palette(i);
        let in_plot = img.count(c, plot.grown(3.0));
        assert!(
            in_plot >= min_plot,
            "colour {i}: {in_plot} pixels in the plot"
        );
        let in_legend = img.count(c, LEGEND);
        assert!(
            in_legend >= 60,
            "colour {i}: {in_legend} pixels in the legend"
        );
        let strays = img.strays(c, &[plot.grown(3.0), LEGEND]);
        assert!(
            strays.is_empty(),
            "colour {i} outside plot and legend: {strays:?}"
        );
    }
}

/// Centroid of a polygon's vertices.
fn centroid(pts: &[(f64, f64)]) -> (f64, f64) {
    let n = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    (sx / n, sy / n)
}

fn extent(pts: &[(f64, f64)]) -> Rect {
    pts.iter().fold(
        Rect {
            x0: f64::INFINITY,
            x1: f64::NEG_INFINITY,
            y0: f64::INFINITY,
            y1: f64::NEG_INFINITY,
        },
        |r, &(x, y)| Rect {
            x0: r.x0.min(x),
            x1: r.x1.max(x),
            y0: r.y0.min(y),
            y1: r.y1.max(y),
        },
    )
}

mod trajectories {
    use super::*;

    fn fig() -> &'static Rendered {
        static R: OnceLock<Rendered> = OnceLock::new();
        cached(&R, || {
            render_trajectories(&TrajectoryFigure {
                title: "Symmetric 6-vehicle collision avoidance",
                tracks: six(),
                circle_radius: 1.0,
                circle_every: 2.0,
            })
            .unwrap()
        })
    }

    /// Track `i`'s start marker: the triangle filled in its colour inside the plot.
    fn start_marker(svg: &Svg, plot: Rect, i: usize) -> Vec<(f64, f64)> {
        let tri: Vec<_> = svg
            .filled("polygon", palette(i))
            .into_iter()
            .filter(|e| plot.contains_all(&e.points()))
            .collect();
        assert_eq!(tri.len(), 1, "start markers of track {i}");
        tri[0].points()
    }

    #[test]
    fn each_track_is_one_path_in_its_colour_from_its_start_marker() {
        let svg = Svg::new(fig());
        let plot = svg.plot();
        for i in 0..6 {
            let lines = svg.polylines(palette(i), Some("3"));
            let in_plot: Vec<_> = lines
                .iter()
                .filter(|e| plot.contains_all(&e.points()))
                .collect();
            assert_eq!(in_plot.len(), 1, "paths of track {i}");
            let pts = in_plot[0].points();
            assert!(pts.len() > 100, "track {i} path has {} points", pts.len());
            let legend = lines
                .iter()
                .filter(|e| LEGEND.contains_all(&e.points()))
                .count();
            assert_eq!(legend, 1, "legend keys of track {i}");
            let c = centroid(&start_marker(&svg, plot, i));
            assert!(
                near(pts[0].0, c.0, 2.0) && near(pts[0].1, c.1, 2.0),
                "track {i} starts at {:?}, its marker at {c:?}",
                pts[0]
            );
        }
        // Nothing else is drawn with a track's line width in the plot.
        let thick = svg
            .tagged("polyline")
            .filter(|e| e.is("stroke-width", "3") && plot.contains_all(&e.points()))
            .count();
        assert_eq!(thick, 6);
    }

    #[test]
    fn start_markers_sit_at_each_start_and_point_along_its_heading() {
        let svg = Svg::new(fig());
        let plot = svg.plot();
        let starts: Vec<_> = (0..6)
            .map(|i| centroid(&start_marker(&svg, plot, i)))
            .collect();
        let centre = centroid(&starts);
        for (i, track) in six().iter().enumerate() {
            let tri = start_marker(&svg, plot, i);
            let c = centroid(&tri);
            let tip = tri
                .iter()
                .copied()
                .max_by(|p, q| {
                    let d = |a: (f64, f64)| (a.0 - c.0).hypot(a.1 - c.1);
                    d(*p).total_cmp(&d(*q))
                })
                .unwrap();
            // Vehicle i starts at angle 2π i / 6 on a circle around the centre of all starts
            // (so track i is drawn in colour i).
            let at = (-(c.1 - centre.1)).atan2(c.0 - centre.0);
            let want = TAU * i as f64 / 6.0;
            let err = (at - want + PI).rem_euclid(TAU) - PI;
            assert!(
                err.abs() < 0.05,
                "track {i}: marker at {at} rad around the centre"
            );
            // Pixel y grows downwards.
            let drawn = (-(tip.1 - c.1)).atan2(tip.0 - c.0);
            let want = track.heading[0];
            let err = (drawn - want + PI).rem_euclid(TAU) - PI;
            assert!(
                err.abs() < 0.2,
                "track {i}: marker at {drawn} rad, heading {want}"
            );
        }
    }

    #[test]
    fn vehicle_circles_every_two_seconds_are_round_and_equal() {
        let svg = Svg::new(fig());
        let plot = svg.plot();
        let mut sizes = Vec::new();
        for i in 0..6 {
            let circles = svg.polylines(light(i), Some("2"));
            // t = 0, 2, ..., 20.
            assert_eq!(circles.len(), 11, "circles of track {i}");
            for (k, e) in circles.iter().enumerate() {
                let pts = e.points();
                assert!(
                    plot.contains_all(&pts),
                    "circle {k} of track {i} off the plot"
                );
                assert_eq!(
                    pts.first(),
                    pts.last(),
                    "circle {k} of track {i} not closed"
                );
                let r = extent(&pts);
                let (w, h) = (r.x1 - r.x0, r.y1 - r.y0);
                assert!(near(w, h, 2.0), "circle {k} of track {i} is {w} x {h}");
                sizes.push(w);
            }
            // The first circle is the vehicle at its start.
            let c = centroid(&start_marker(&svg, plot, i));
            let r = extent(&circles[0].points());
            let centre = ((r.x0 + r.x1) / 2.0, (r.y0 + r.y1) / 2.0);
            assert!(near(centre.0, c.0, 2.0) && near(centre.1, c.1, 2.0));
        }
        let (lo, hi) = sizes
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |a, &s| (a.0.min(s), a.1.max(s)));
        assert!(hi - lo <= 2.0 && lo > 20.0, "circle sizes {lo}..{hi}");
    }

    #[test]
    fn desired_paths_are_dotted_along_the_initial_heading() {
        let svg = Svg::new(fig());
        let plot = svg.plot();
        for (i, track) in six().iter().enumerate() {
            let c = palette(i);
            let dots: Vec<(f64, f64)> = svg
                .filled("circle", c)
                .iter()
                .filter(|e| e.is("opacity", "0.85"))
                .map(|e| (e.num("cx"), e.num("cy")))
                .collect();
            assert!(dots.len() >= 20, "track {i}: {} dots", dots.len());
            assert!(plot.contains_all(&dots));
            // On the line through the start along the initial heading (pixel y down).
            let s = centroid(&start_marker(&svg, plot, i));
            let (dx, dy) = (track.heading[0].cos(), -track.heading[0].sin());
            for d in &dots {
                let off = ((d.0 - s.0) * dy - (d.1 - s.1) * dx).abs();
                assert!(off < 3.0, "track {i}: dot {d:?} is {off} px off its path");
            }
        }
    }

    #[test]
    fn legend_and_axis_text_is_present() {
        let svg = Svg::new(fig());
        svg.assert_texts(&[
            "Symmetric 6-vehicle collision avoidance",
            "x (units)",
            "y (units)",
            "vehicle 1",
            "vehicle 6",
            "desired path",
            "start, heading",
            "vehicle, r = 1",
            "every 2 s",
        ]);
        svg.assert_on_page();
    }

    #[test]
    fn png_has_each_track_colour_in_the_plot_and_background_elsewhere() {
        let r = fig();
        let (svg, img) = (Svg::new(r), Image::new(r));
        let plot = svg.plot();
        assert_track_colours(&img, plot, 6, 500);
        assert_background(&img, plot, 320.0);
    }

    #[test]
    fn png_paths_lie_where_the_svg_puts_them() {
        let r = fig();
        let (svg, img) = (Svg::new(r), Image::new(r));
        let plot = svg.plot();
        for i in 0..6 {
            let path = svg
                .polylines(palette(i), Some("3"))
                .into_iter()
                .find(|e| plot.contains_all(&e.points()))
                .unwrap()
                .points();
            let hit = path
                .iter()
                .filter(|p| img.at(p.0 as usize, p.1 as usize) == palette(i))
                .count();
            // Tracks cross and later ones are drawn on top, so not every point.
            assert!(
                hit * 10 >= path.len() * 8,
                "track {i}: {hit} of {} path points in its colour",
                path.len()
            );
        }
    }

    #[test]
    fn single_sample_track_is_a_marker_at_the_centre_without_a_path() {
        let tracks = [parked()];
        let r = render_trajectories(&TrajectoryFigure {
            title: "one point",
            tracks: &tracks,
            circle_radius: 0.0,
            circle_every: 1.0,
        })
        .unwrap();
        let svg = Svg::new(&r);
        let plot = svg.plot();
        let paths = svg
            .polylines(palette(0), Some("3"))
            .into_iter()
            .filter(|e| plot.contains_all(&e.points()))
            .count();
        assert_eq!(paths, 0);
        assert_eq!(
            svg.polylines(light(0), None).len(),
            0,
            "radius 0 draws no circles"
        );
        let tri = svg.filled("polygon", palette(0));
        assert_eq!(tri.len(), 1);
        let c = centroid(&tri[0].points());
        let mid = ((plot.x0 + plot.x1) / 2.0, (plot.y0 + plot.y1) / 2.0);
        assert!(
            near(c.0, mid.0, 3.0) && near(c.1, mid.1, 3.0),
            "{c:?} vs {mid:?}"
        );
        // The label is cut to 19 characters.
        svg.assert_texts(&["a parked vehicle w…", "start, heading"]);
        assert!(!svg.texts().contains(&"vehicle, r = 0"));
        let img = Image::new(&r);
        assert!(img.count(palette(0), plot) >= 30, "marker not in the PNG");
        assert_background(&img, plot, 150.0);
    }

    #[test]
    fn many_tracks_draw_every_path_and_cut_the_legend_with_a_count() {
        let mut tracks = symmetric_tracks(30, 3.0, 0.1);
        tracks.push(parked());
        let r = render_trajectories(&TrajectoryFigure {
            title: "31 tracks",
            tracks: &tracks,
            circle_radius: 1.0,
            circle_every: f64::INFINITY,
        })
        .unwrap();
        let svg = Svg::new(&r);
        let plot = svg.plot();
        let paths = svg
            .tagged("polyline")
            .filter(|e| e.is("stroke-width", "3") && plot.contains_all(&e.points()))
            .count();
        assert_eq!(paths, 30, "the parked vehicle has no path");
        let markers = svg
            .tagged("polygon")
            .filter(|e| plot.contains_all(&e.points()))
            .count();
        assert_eq!(markers, 31);
        // Start and end circles of the 30 moving tracks, one circle for the parked one.
        let circles = svg
            .tagged("polyline")
            .filter(|e| e.is("stroke-width", "2") && plot.contains_all(&e.points()))
            .count();
        assert_eq!(circles, 61);
        let texts = svg.texts();
        let shown = texts.iter().filter(|t| t.starts_with("vehicle ")).count();
        let more: usize = texts
            .iter()
            .find_map(|t| t.strip_prefix("… and ")?.strip_suffix(" more"))
            .expect("legend says how many are left out")
            .parse()
            .unwrap();
        assert_eq!(shown + more, 31, "{texts:?}");
        svg.assert_texts(&["at start and end"]);
        svg.assert_on_page();
        // Colour 7 (grey) is also a shade of the anti-aliased black text: check the other seven.
        assert_track_colours(&Image::new(&r), plot, 7, 200);
    }
}

mod controls {
    use super::*;

    fn fig() -> &'static Rendered {
        static R: OnceLock<Rendered> = OnceLock::new();
        cached(&R, || {
            render_controls(&ControlsFigure {
                title: "Control input u and desired control u_d",
                tracks: six(),
                u_max: 1.0,
            })
            .unwrap()
        })
    }

    /// The y axis: `[-1.1, 1.1]` for `u_max = 1`.
    const Y: (f64, f64) = (-1.1, 1.1);

    #[test]
    fn flown_control_is_a_solid_line_per_track_across_the_time_axis() {
        let svg = Svg::new(fig());
        let plot = svg.plot();
        for i in 0..6 {
            let runs: Vec<_> = svg
                .polylines(palette(i), Some("2"))
                .into_iter()
                .filter(|e| e.is("opacity", "1"))
                .map(|e| e.points())
                .collect();
            assert!(!runs.is_empty(), "no flown control for track {i}");
            let all: Vec<_> = runs.concat();
            assert!(plot.contains_all(&all), "track {i} leaves the frame");
            let r = extent(&all);
            assert!(
                near(r.x0, plot.x0, 1.0) && near(r.x1, plot.x1, 1.0),
                "{r:?}"
            );
            // The flown u stays within ±u_max: one run, a point per sample, where the data
            // says (so track i is drawn in colour i).
            let track = &six()[i];
            assert_eq!(runs.len(), 1, "track {i}");
            assert_eq!(runs[0].len(), track.t.len());
            let t = (track.t[0], track.t[track.t.len() - 1]);
            for (k, p) in runs[0].iter().enumerate() {
                let want = (plot.x_of(track.t[k], t), plot.y_of(track.u[k], Y));
                assert!(
                    near(p.0, want.0, 1.5) && near(p.1, want.1, 1.5),
                    "track {i}, sample {k}: drawn at {p:?}, data at {want:?}"
                );
            }
            let legend = svg
                .polylines(palette(i), Some("3"))
                .iter()
                .filter(|e| LEGEND.contains_all(&e.points()))
                .count();
            assert_eq!(legend, 1, "legend key of track {i}");
        }
    }

    #[test]
    fn desired_control_is_dashed_and_cut_at_the_frame() {
        let svg = Svg::new(fig());
        let plot = svg.plot();
        for i in 0..6 {
            let dashes: Vec<_> = svg
                .polylines(palette(i), Some("2"))
                .into_iter()
                .filter(|e| e.is("opacity", "0.9"))
                .collect();
            assert!(dashes.len() >= 20, "track {i}: {} dashes", dashes.len());
            for d in dashes {
                let pts = d.points();
                assert!(plot.contains_all(&pts), "dash off the frame: {d:?}");
                // Cut, not flattened onto the frame (plotters would clamp it there).
                for w in pts.windows(2) {
                    let along = |y: f64| near(w[0].1, y, 0.5) && near(w[1].1, y, 0.5);
                    assert!(
                        !(along(plot.y0) || along(plot.y1)),
                        "track {i}: dash along the frame: {w:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn reference_lines_mark_plus_and_minus_u_max() {
        let svg = Svg::new(fig());
        let plot = svg.plot();
        let (hi, lo) = (plot.y_of(1.0, Y), plot.y_of(-1.0, Y));
        let dashes = svg.polylines(REFERENCE, Some("1"));
        let (mut at_hi, mut at_lo) = (0, 0);
        for d in dashes.iter().filter(|e| plot.contains_all(&e.points())) {
            for p in d.points() {
                match p.1 {
                    y if near(y, hi, 1.0) => at_hi += 1,
                    y if near(y, lo, 1.0) => at_lo += 1,
                    y => panic!("reference dash at y = {y}, not at ±u_max ({hi}, {lo})"),
                }
            }
        }
        assert!(at_hi >= 40 && at_lo >= 40, "{at_hi} / {at_lo} dash ends");
    }

    #[test]
    fn legend_and_axis_text_is_present() {
        let svg = Svg::new(fig());
        svg.assert_texts(&[
            "Control input u and desired control u_d",
            "t (s)",
            "u (rad/s)",
            "vehicle 1",
            "vehicle 6",
            "u (flown)",
            "u_d (desired)",
            "±u_max",
        ]);
        svg.assert_on_page();
    }

    #[test]
    fn png_has_each_track_colour_in_the_plot_and_background_elsewhere() {
        let r = fig();
        let (svg, img) = (Svg::new(r), Image::new(r));
        let plot = svg.plot();
        assert_track_colours(&img, plot, 6, 500);
        assert_background(&img, plot, 320.0);
    }

    #[test]
    fn single_sample_is_a_dot() {
        let tracks = [parked()];
        let r = render_controls(&ControlsFigure {
            title: "one point",
            tracks: &tracks,
            u_max: 1.0,
        })
        .unwrap();
        let svg = Svg::new(&r);
        let plot = svg.plot();
        let dots = svg.filled("circle", palette(0));
        assert_eq!(dots.len(), 1);
        let d = (dots[0].num("cx"), dots[0].num("cy"));
        // u = 0 at the centre of the time axis (t0 ± 0.5).
        let mid = ((plot.x0 + plot.x1) / 2.0, plot.y_of(0.0, Y));
        assert!(
            near(d.0, mid.0, 2.0) && near(d.1, mid.1, 2.0),
            "{d:?} vs {mid:?}"
        );
        // Anti-aliased, a radius-2 dot centred on a pixel corner covers 4 pixels fully.
        assert!(Image::new(&r).count(palette(0), plot) >= 4);
    }
}

mod bands {
    use super::*;

    /// The heading axis, bottom to top.
    const A: (f64, f64) = (0.0, TAU);

    fn hand() -> &'static Rendered {
        static R: OnceLock<Rendered> = OnceLock::new();
        static DATA: OnceLock<BandsData> = OnceLock::new();
        let data = DATA.get_or_init(hand_bands);
        cached(&R, || render_bands(&data.fig("Collision cones")).unwrap())
    }

    fn dense() -> &'static Rendered {
        static R: OnceLock<Rendered> = OnceLock::new();
        static DATA: OnceLock<BandsData> = OnceLock::new();
        let data = DATA.get_or_init(|| bands_data(2001));
        cached(&R, || render_bands(&data.fig("dense")).unwrap())
    }

    #[test]
    fn bands_are_rectangles_at_their_times_and_headings() {
        let svg = Svg::new(hand());
        let plot = svg.plot();
        let t = (0.0, 4.0);
        // (t0, t1, lo, hi) of each expected rectangle (see `hand_bands`).
        let want = [
            (0.0, 1.5, 1.0, 2.0),
            (2.5, 3.5, 0.0, 7.0 - TAU),
            (2.5, 3.5, 3.0, 3.5),
            (2.5, 3.5, 6.0, TAU),
            (3.5, 4.0, 0.0, TAU),
        ];
        let mut got: Vec<Rect> = svg
            .filled("rect", BAND)
            .iter()
            .map(|e| e.rect())
            .filter(|r| plot.grown(1.0).contains_all(&[(r.x0, r.y0), (r.x1, r.y1)]))
            .collect();
        assert_eq!(got.len(), want.len(), "band rectangles: {got:?}");
        for (t0, t1, lo, hi) in want {
            let w = Rect {
                x0: plot.x_of(t0, t),
                x1: plot.x_of(t1, t),
                y0: plot.y_of(hi, A),
                y1: plot.y_of(lo, A),
            };
            let k = got
                .iter()
                .position(|g| {
                    near(g.x0, w.x0, 2.0)
                        && near(g.x1, w.x1, 2.0)
                        && near(g.y0, w.y0, 2.0)
                        && near(g.y1, w.y1, 2.0)
                })
                .unwrap_or_else(|| panic!("no band at {w:?} among {got:?}"));
            got.remove(k);
        }
        let swatch = svg
            .filled("rect", BAND)
            .iter()
            .filter(|e| LEGEND.contains_all(&e.coordinates()))
            .count();
        assert_eq!(swatch, 1, "legend swatch");
    }

    #[test]
    fn heading_line_breaks_where_it_wraps() {
        let svg = Svg::new(hand());
        let plot = svg.plot();
        let runs: Vec<_> = svg
            .polylines(BLACK, Some("2"))
            .iter()
            .map(|e| e.points())
            .filter(|p| plot.contains_all(p))
            .collect();
        assert_eq!(runs.len(), 2, "{runs:?}");
        let (end, start) = (*runs[0].last().unwrap(), runs[1][0]);
        assert!(
            near(end.1, plot.y0, 1.0),
            "first piece ends at the top: {end:?}"
        );
        assert!(
            near(start.1, plot.y1, 1.0),
            "second starts at the bottom: {start:?}"
        );
        assert!(near(end.0, start.0, 1.0));
        // 6.0 -> 2π + 0.2 crosses 2π at 0.283 / 0.483 of the way from t = 1 to t = 2.
        let tc = 1.0 + (TAU - 6.0) / (0.2 + TAU - 6.0);
        assert!(near(end.0, plot.x_of(tc, (0.0, 4.0)), 2.0));
    }

    #[test]
    fn png_shades_exactly_the_conflicting_headings() {
        let r = hand();
        let (svg, img) = (Svg::new(r), Image::new(r));
        let plot = svg.plot();
        let column = |t: f64| {
            let x = plot.x_of(t, (0.0, 4.0)).round();
            Rect {
                x0: x,
                x1: x,
                ..plot
            }
        };
        let height = plot.y1 - plot.y0;
        let rows = |lo: f64, hi: f64| (hi - lo) / TAU * height;
        // Sample 2: nothing.
        assert_eq!(img.count(BAND, column(2.0)), 0);
        // Samples 0 and 1: (1, 2) only, less where the heading line crosses (not there).
        let n = img.count(BAND, column(0.75)) as f64;
        assert!(near(n, rows(1.0, 2.0), 3.0), "{n} shaded rows at t = 0.75");
        let top = plot.y_of(2.0, A).ceil() as usize;
        let x = column(0.75).x0 as usize;
        assert_eq!(img.at(x, top + 2), BAND);
        assert_eq!(img.at(x, top - 3), WHITE);
        // Sample 3: three pieces.
        let n = img.count(BAND, column(3.0)) as f64;
        let want = rows(0.0, 7.0 - TAU) + rows(3.0, 3.5) + rows(6.0, TAU);
        assert!(near(n, want, 8.0), "{n} shaded rows at t = 3, want {want}");
        // Sample 4: the whole column but for the heading line.
        let n = img.count(BAND, column(3.8)) as f64;
        assert!(n >= height - 8.0, "{n} of {height} rows shaded at t = 3.8");
        assert_eq!(img.strays(BAND, &[plot.grown(1.0), LEGEND]), vec![]);
        assert_background(&img, plot, 130.0);
    }

    #[test]
    fn legend_and_axis_text_is_present() {
        let svg = Svg::new(hand());
        svg.assert_texts(&[
            "Collision cones",
            "t (s)",
            "heading (rad)",
            "heading",
            "conflicting",
            "headings",
            "0",
            "π/2",
            "π",
            "3π/2",
            "2π",
        ]);
        svg.assert_on_page();
    }

    #[test]
    fn many_samples_stay_in_the_plot_with_one_wrap() {
        let r = dense();
        let svg = Svg::new(r);
        let plot = svg.plot();
        let bands = svg.filled("rect", BAND);
        assert!(bands.len() > 100, "{} band rectangles", bands.len());
        // One rectangle per arc piece per pixel column at most (and the legend swatch).
        assert!(bands.len() <= 3 * (plot.x1 - plot.x0) as usize + 1);
        let in_plot = bands
            .iter()
            .filter(|e| plot.grown(1.0).contains_all(&e.coordinates()))
            .count();
        assert_eq!(in_plot, bands.len() - 1);
        // The heading goes from 5 to 12 rad: it wraps once.
        let runs = svg
            .polylines(BLACK, Some("2"))
            .iter()
            .filter(|e| plot.contains_all(&e.points()))
            .count();
        assert_eq!(runs, 2);
        svg.assert_on_page();
        let img = Image::new(r);
        assert!(img.count(BAND, plot) > 20_000);
        assert!(img.count(BLACK, plot) > 1_000, "heading line missing");
        assert_background(&img, plot, 130.0);
    }

    #[test]
    fn single_sample_is_a_dot_over_its_arcs() {
        let data = bands_data(1);
        let r = render_bands(&data.fig("one sample")).unwrap();
        let svg = Svg::new(&r);
        let plot = svg.plot();
        // (5.6, 6.9) wraps: two pieces, at the sample's time (the middle of the t0 ± 0.5 axis).
        // (The sample spans no time, so the pieces have no width.)
        let mut bands: Vec<Rect> = svg
            .filled("rect", BAND)
            .iter()
            .map(|e| e.rect())
            .filter(|r| r.x1 < LEGEND_X)
            .collect();
        bands.sort_by(|p, q| p.y0.total_cmp(&q.y0));
        assert_eq!(bands.len(), 2, "{bands:?}");
        let mid = (plot.x0 + plot.x1) / 2.0;
        assert!(bands.iter().all(|b| near(b.x0, mid, 1.0)), "{bands:?}");
        let (top, bottom) = (bands[0], bands[1]);
        assert!(near(top.y0, plot.y0, 1.0) && near(top.y1, plot.y_of(5.6, A), 1.0));
        assert!(near(bottom.y0, plot.y_of(6.9 - TAU, A), 1.0) && near(bottom.y1, plot.y1, 1.0));
        let dots = svg.filled("circle", BLACK);
        assert_eq!(dots.len(), 1);
        assert!(near(dots[0].num("cy"), plot.y_of(5.0, A), 2.0));
    }
}

mod panels {
    use super::*;

    fn point(x: f64, y: f64, y_err: Option<(f64, f64)>) -> SeriesPoint {
        SeriesPoint { x, y, y_err }
    }

    fn labels() -> Vec<String> {
        vec!["paper law".into(), "extension".into()]
    }

    /// Two panels: lines with dots, two error bars and a reference line at x = 3; two
    /// staircases on a log axis.
    fn panels() -> Vec<Panel> {
        let lines = |index: usize, ys: [f64; 4], err: bool| Series {
            index,
            style: SeriesStyle::Lines,
            points: [1.0, 2.0, 5.0, 10.0]
                .iter()
                .zip(ys)
                .enumerate()
                .map(|(k, (&x, y))| point(x, y, (err && k < 2).then_some((y - 0.1, y + 0.1))))
                .collect(),
        };
        let steps = |index: usize, xs: &[f64]| Series {
            index,
            style: SeriesStyle::Steps,
            points: xs
                .iter()
                .enumerate()
                .map(|(k, &x)| point(x, (k + 1) as f64 / xs.len() as f64, None))
                .collect(),
        };
        vec![
            Panel {
                title: "Separation".into(),
                x_label: "d (units)".into(),
                y_label: "rate".into(),
                reference_x: Some(3.0),
                series: vec![
                    lines(0, [0.2, 0.5, 0.4, 0.9], true),
                    lines(1, [0.1, 0.3, 0.6, 0.7], false),
                ],
                ..Panel::default()
            },
            Panel {
                title: "Distribution".into(),
                x_label: "time (s)".into(),
                y_label: "fraction".into(),
                x_log: true,
                series: vec![
                    steps(0, &[0.5, 2.0, 8.0, 30.0]),
                    steps(1, &[1.0, 4.0, 50.0]),
                ],
                ..Panel::default()
            },
        ]
    }

    fn render(panels: &[Panel], labels: &[String], err: &str, reference: &str) -> Rendered {
        render_panels(&PanelsFigure {
            title: "Comparison",
            series_labels: labels,
            panels,
            error_bar_label: err,
            reference_label: reference,
        })
        .unwrap()
    }

    fn fig() -> &'static Rendered {
        static R: OnceLock<Rendered> = OnceLock::new();
        cached(&R, || {
            render(&panels(), &labels(), "95 % interval", "d_sep")
        })
    }

    /// The two panels side by side (a grid of ⌈√2⌉ = 2 columns).
    const LEFT: Rect = Rect {
        x0: 0.0,
        x1: LEGEND_X / 2.0,
        y0: 0.0,
        y1: H as f64,
    };
    const RIGHT: Rect = Rect {
        x0: LEGEND_X / 2.0,
        x1: LEGEND_X,
        y0: 0.0,
        y1: H as f64,
    };

    #[test]
    fn lines_have_a_dot_per_point_in_their_panel() {
        let svg = Svg::new(fig());
        for i in 0..2 {
            let dots: Vec<_> = svg
                .filled("circle", palette(i))
                .iter()
                .filter(|e| e.is("r", "4"))
                .map(|e| (e.num("cx"), e.num("cy")))
                .collect();
            assert_eq!(dots.len(), 4, "dots of series {i}");
            assert!(LEFT.contains_all(&dots), "{dots:?}");
            let lines: Vec<_> = svg
                .polylines(palette(i), None)
                .into_iter()
                .map(|e| e.points())
                .filter(|p| p.len() == 4 && LEFT.contains_all(p))
                .collect();
            assert_eq!(lines.len(), 1, "line of series {i}");
            // Through the dots, left to right.
            assert_eq!(lines[0], dots);
        }
    }

    #[test]
    fn error_bars_and_reference_line_are_drawn() {
        let svg = Svg::new(fig());
        let bars: Vec<_> = svg
            .polylines(palette(0), Some("1"))
            .iter()
            .map(|e| e.points())
            .collect();
        assert_eq!(bars.len(), 2, "error bars: {bars:?}");
        for b in &bars {
            assert!(b.len() == 2 && b[0].0 == b[1].0 && b[0].1 > b[1].1, "{b:?}");
            assert!(LEFT.contains_all(b));
        }
        assert!(svg.polylines(palette(1), Some("1")).is_empty());
        let refs: Vec<_> = svg
            .polylines(REFERENCE, Some("2"))
            .iter()
            .flat_map(|e| e.points())
            .filter(|p| p.0 < LEGEND_X)
            .collect();
        assert!(refs.len() >= 10, "reference dashes: {refs:?}");
        assert!(LEFT.contains_all(&refs));
        assert!(
            refs.iter().all(|p| p.0 == refs[0].0),
            "not vertical: {refs:?}"
        );
    }

    #[test]
    fn steps_are_staircases_in_the_second_panel() {
        let svg = Svg::new(fig());
        for (i, n) in [(0, 4), (1, 3)] {
            let stairs: Vec<_> = svg
                .polylines(palette(i), None)
                .into_iter()
                .map(|e| e.points())
                .filter(|p| RIGHT.contains_all(p))
                .collect();
            assert_eq!(stairs.len(), 1, "staircases of series {i}");
            let s = &stairs[0];
            assert_eq!(s.len(), 2 * n - 1);
            for w in s.windows(2) {
                assert!(w[0].0 == w[1].0 || w[0].1 == w[1].1, "not a step: {w:?}");
                assert!(w[1].0 >= w[0].0 && w[1].1 <= w[0].1, "not rising: {w:?}");
            }
        }
    }

    #[test]
    fn titles_axes_and_legend_text_are_present() {
        let svg = Svg::new(fig());
        svg.assert_texts(&[
            "Comparison",
            "Separation",
            "Distribution",
            "d (units)",
            "rate",
            "time (s)",
            "fraction",
            "paper law",
            "extension",
            "95 % interval",
            "d_sep",
        ]);
        svg.assert_on_page();
        // Empty labels leave the keys out.
        let r = render(&panels(), &labels(), "", "");
        let texts = Svg::new(&r).texts();
        assert!(!texts.contains(&"95 % interval") && !texts.contains(&"d_sep"));
    }

    #[test]
    fn png_has_each_series_colour_in_its_panels() {
        let img = Image::new(fig());
        for i in 0..2 {
            for side in [LEFT, RIGHT] {
                let n = img.count(palette(i), side);
                assert!(n >= 150, "series {i}: {n} pixels in {side:?}");
            }
            assert!(img.count(palette(i), LEGEND) >= 60);
        }
        img.assert_white(
            Rect {
                y0: 200.0,
                ..LEGEND
            },
            "legend column below the entries",
        );
        img.assert_white(Rect { y1: 9.0, ..LEGEND }, "top margin");
    }

    #[test]
    fn an_empty_panel_draws_axes_only() {
        let empty = [Panel {
            title: "nothing yet".into(),
            ..Panel::default()
        }];
        let r = render(&empty, &labels()[..1], "err", "ref");
        let svg = Svg::new(&r);
        svg.assert_texts(&["nothing yet", "paper law"]);
        let data = svg
            .polylines(palette(0), None)
            .iter()
            .filter(|e| e.points().iter().all(|p| p.0 < LEGEND_X))
            .count();
        assert_eq!(data, 0);
        assert!(svg.filled("circle", palette(0)).is_empty());
        assert!(!svg.texts().contains(&"err") && !svg.texts().contains(&"ref"));
    }
}

/// What is common to all figures: determinism, dependence on the data, the palette.
mod outputs {
    use super::*;

    /// `a` and `b` differ in both formats; `a` rendered again is the same.
    fn assert_differ(what: &str, a: impl Fn() -> Rendered, b: Rendered) {
        let a1 = a();
        assert!(a1 == a(), "{what}: rendering is not deterministic");
        assert!(a1.svg != b.svg, "{what}: same SVG for different data");
        assert!(a1.png != b.png, "{what}: same PNG for different data");
    }

    #[test]
    fn different_data_gives_different_figures() {
        let (one, other) = (symmetric_tracks(3, 8.0, 0.1), symmetric_tracks(4, 8.0, 0.1));
        let traj = |tracks| {
            render_trajectories(&TrajectoryFigure {
                title: "t",
                tracks,
                circle_radius: 1.0,
                circle_every: 2.0,
            })
            .unwrap()
        };
        assert_differ("trajectories", || traj(&one), traj(&other));
        let ctl = |tracks| {
            render_controls(&ControlsFigure {
                title: "t",
                tracks,
                u_max: 1.0,
            })
            .unwrap()
        };
        assert_differ("controls", || ctl(&one), ctl(&other));
        let (a, mut b) = (bands_data(50), bands_data(50));
        b.bands[20].push((3.0, 3.2));
        assert_differ(
            "bands",
            || render_bands(&a.fig("b")).unwrap(),
            render_bands(&b.fig("b")).unwrap(),
        );
        let labels = vec!["s".to_string()];
        let panel = |y: f64| {
            let panels = [Panel {
                y_range: Some((0.0, 2.0)),
                series: vec![Series {
                    points: vec![
                        SeriesPoint {
                            x: 0.0,
                            y: 0.5,
                            y_err: None,
                        },
                        SeriesPoint {
                            x: 1.0,
                            y,
                            y_err: None,
                        },
                    ],
                    ..Series::default()
                }],
                ..Panel::default()
            }];
            render_panels(&PanelsFigure {
                title: "p",
                series_labels: &labels,
                panels: &panels,
                error_bar_label: "",
                reference_label: "",
            })
            .unwrap()
        };
        assert_differ("panels", || panel(1.0), panel(1.5));
    }

    #[test]
    fn palette_is_stable_and_index_2_is_cyan() {
        let (r, g, b) = palette(2);
        assert!(r < 60 && g > 150 && b > 150, "palette(2) = {:?}", (r, g, b));
        let first: Vec<_> = (0..8).map(palette).collect();
        for (i, c) in first.iter().enumerate() {
            assert_eq!(palette(i), *c);
            assert_eq!(palette(i + 8), *c, "colours repeat every eight");
            assert!(!first[..i].contains(c), "colour {i} repeats");
        }
    }
}

mod validation {
    use super::*;

    fn input_field(e: PlotError) -> String {
        match e {
            PlotError::InvalidInput { field, .. } => field,
            other => panic!("expected InvalidInput, got {other:?}"),
        }
    }

    fn traj<'a>(tracks: &'a [Track]) -> TrajectoryFigure<'a> {
        TrajectoryFigure {
            title: "t",
            tracks,
            circle_radius: 1.0,
            circle_every: 1.0,
        }
    }

    #[test]
    fn mismatched_lengths_name_the_field_and_the_track() {
        let mut tracks = symmetric_tracks(2, 2.0, 0.1);
        tracks[1].y.pop();
        let e = render_trajectories(&traj(&tracks)).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.starts_with("invalid figure input: tracks[1].y: "),
            "message names the field: {msg}"
        );
        assert!(msg.contains("vehicle 2"), "message names the track: {msg}");
        assert_eq!(input_field(e), "tracks[1].y");
    }

    /// `render` rejects the figure as invalid input in `field`, and its message is
    /// `invalid figure input: {field}: {reason}`.
    fn assert_rejection(render: Result<Rendered, PlotError>, field: &str) {
        let e = render.unwrap_err();
        let msg = e.to_string();
        match e {
            PlotError::InvalidInput {
                field: f,
                reason: r,
            } => {
                assert_eq!(f, field);
                assert!(!r.is_empty(), "no reason given for {f}");
                assert_eq!(msg, format!("invalid figure input: {f}: {r}"));
            }
            other => panic!("expected InvalidInput, got {other:?}"),
        }
    }

    #[test]
    fn every_figure_rejects_bad_input_naming_the_field() {
        let mut tracks = symmetric_tracks(2, 2.0, 0.1);
        tracks[1].y.pop();
        assert_rejection(render_trajectories(&traj(&tracks)), "tracks[1].y");
        let fig = ControlsFigure {
            title: "c",
            tracks: &tracks,
            u_max: f64::NAN,
        };
        assert_rejection(render_controls(&fig), "u_max");
        let mut data = bands_data(10);
        data.bands[3] = vec![(0.0, 1.0), (2.0, 1.0)];
        assert_rejection(render_bands(&data.fig("b")), "bands[3][1]");
        let fig = PanelsFigure {
            title: "p",
            series_labels: &[],
            panels: &[Panel::default()],
            error_bar_label: "",
            reference_label: "",
        };
        assert_rejection(render_panels(&fig), "series_labels");
    }

    /// Regression (issue 11): finite points at ±1.5e308 span ∞ and the drawing never
    /// ended; such a figure is refused at once, naming the axis.
    #[test]
    fn an_extent_wider_than_f64_is_rejected() {
        let mut tracks = symmetric_tracks(2, 2.0, 0.1);
        for x in tracks[0].x.iter_mut() {
            *x = -1.5e308;
        }
        for x in tracks[1].x.iter_mut() {
            *x = 1.5e308;
        }
        let e = render_trajectories(&traj(&tracks)).unwrap_err();
        assert!(e.to_string().contains("span x from"), "{e}");
        assert_eq!(input_field(e), "tracks");
        // Far apart but finite span still draws.
        for x in tracks[1].x.iter_mut() {
            *x = 1e300;
        }
        for x in tracks[0].x.iter_mut() {
            *x = -1e300;
        }
        assert!(render_trajectories(&traj(&tracks)).is_ok());
    }

    #[test]
    fn non_finite_values_are_rejected() {
        let mut tracks = symmetric_tracks(1, 2.0, 0.1);
        tracks[0].x[3] = f64::NAN;
        let e = render_trajectories(&traj(&tracks)).unwrap_err();
        assert_eq!(input_field(e), "tracks[0].x[3]");

        let mut tracks = symmetric_tracks(1, 2.0, 0.1);
        tracks[0].u_desired[5] = f64::INFINITY;
        let fig = ControlsFigure {
            title: "c",
            tracks: &tracks,
            u_max: 1.0,
        };
        assert_eq!(
            input_field(render_controls(&fig).unwrap_err()),
            "tracks[0].u_desired[5]"
        );

        let mut tracks = symmetric_tracks(1, 2.0, 0.1);
        tracks[0].desired_path = Some([(0.0, 0.0), (f64::NAN, 1.0)]);
        let e = render_trajectories(&traj(&tracks)).unwrap_err();
        assert_eq!(input_field(e), "tracks[0].desired_path[1]");
    }

    #[test]
    fn empty_inputs_are_rejected() {
        assert_eq!(
            input_field(render_trajectories(&traj(&[])).unwrap_err()),
            "tracks"
        );
        let tracks = vec![Track {
            label: "empty".into(),
            ..Track::default()
        }];
        assert_eq!(
            input_field(render_trajectories(&traj(&tracks)).unwrap_err()),
            "tracks[0].t"
        );
        let fig = ControlsFigure {
            title: "c",
            tracks: &tracks,
            u_max: 1.0,
        };
        assert_eq!(
            input_field(render_controls(&fig).unwrap_err()),
            "tracks[0].t"
        );
        let fig = BandsFigure {
            title: "b",
            t: &[],
            heading: &[],
            bands: &[],
        };
        assert_eq!(input_field(render_bands(&fig).unwrap_err()), "t");
        let fig = PanelsFigure {
            title: "p",
            series_labels: &[],
            panels: &[],
            error_bar_label: "",
            reference_label: "",
        };
        assert_eq!(input_field(render_panels(&fig).unwrap_err()), "panels");
    }

    #[test]
    fn time_going_backwards_is_rejected() {
        let mut tracks = symmetric_tracks(1, 2.0, 0.1);
        tracks[0].t[4] = 0.0;
        let e = render_trajectories(&traj(&tracks)).unwrap_err();
        assert_eq!(input_field(e), "tracks[0].t[4]");
    }

    #[test]
    fn bad_scales_are_rejected() {
        let tracks = symmetric_tracks(1, 2.0, 0.1);
        for (r, every, field) in [
            (-1.0, 1.0, "circle_radius"),
            (f64::NAN, 1.0, "circle_radius"),
            (1.0, 0.0, "circle_every"),
            (1.0, f64::NAN, "circle_every"),
            (1.0, 1e-6, "circle_every"),
        ] {
            let fig = TrajectoryFigure {
                title: "t",
                tracks: &tracks,
                circle_radius: r,
                circle_every: every,
            };
            assert_eq!(input_field(render_trajectories(&fig).unwrap_err()), field);
        }
        for u_max in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let fig = ControlsFigure {
                title: "c",
                tracks: &tracks,
                u_max,
            };
            assert_eq!(input_field(render_controls(&fig).unwrap_err()), "u_max");
        }
    }

    #[test]
    fn bad_bands_are_rejected() {
        let BandsData {
            t,
            heading,
            mut bands,
        } = bands_data(10);
        let fig = BandsFigure {
            title: "b",
            t: &t,
            heading: &heading[..9],
            bands: &bands,
        };
        assert_eq!(input_field(render_bands(&fig).unwrap_err()), "heading");
        let fig = BandsFigure {
            title: "b",
            t: &t,
            heading: &heading,
            bands: &bands[..9],
        };
        assert_eq!(input_field(render_bands(&fig).unwrap_err()), "bands");
        bands[3] = vec![(0.0, 1.0), (2.0, 1.0)];
        let fig = BandsFigure {
            title: "b",
            t: &t,
            heading: &heading,
            bands: &bands,
        };
        assert_eq!(input_field(render_bands(&fig).unwrap_err()), "bands[3][1]");
        bands[3] = vec![(f64::NAN, 1.0)];
        let fig = BandsFigure {
            title: "b",
            t: &t,
            heading: &heading,
            bands: &bands,
        };
        assert_eq!(input_field(render_bands(&fig).unwrap_err()), "bands[3][0]");
    }
}

/// Issue 14: the PNG is the SVG rasterised (anti-aliased, text included), strokes stay in the
/// plot, goals and waypoints are marked, and coinciding control lines are named.
mod crisp {
    use super::*;

    /// Bang-bang controls: u switches between ±u_max every sample (vertical strokes), u_d far
    /// outside the y range, as a dense run under limited sensing gives.
    fn switching(n: usize) -> Vec<Track> {
        (0..n)
            .map(|i| {
                let t: Vec<f64> = (0..2000).map(|k| k as f64 * 0.01).collect();
                let u = (0..t.len())
                    .map(|k| if (k + i) % 2 == 0 { 1.0 } else { -1.0 })
                    .collect();
                let u_desired = (0..t.len())
                    .map(|k| if (k / 7 + i) % 2 == 0 { 30.0 } else { -30.0 })
                    .collect();
                Track {
                    label: format!("vehicle {i}"),
                    t,
                    u,
                    u_desired,
                    ..Track::default()
                }
            })
            .collect()
    }

    /// A pixel clearly of some colour (not white, black or a grey).
    fn coloured(p: (u8, u8, u8)) -> bool {
        let (hi, lo) = (p.0.max(p.1).max(p.2), p.0.min(p.1).min(p.2));
        hi - lo > 40
    }

    #[test]
    fn steep_control_strokes_stay_inside_the_plot_area() {
        let tracks = switching(4);
        let r = render_controls(&ControlsFigure {
            title: "switching",
            tracks: &tracks,
            u_max: 1.0,
        })
        .unwrap();
        let plot = Svg::new(&r).plot();
        let img = Image::new(&r);
        let outside: Vec<_> = img
            .within(Rect {
                x0: 0.0,
                x1: LEGEND_X - 1.0,
                y0: 0.0,
                y1: H as f64,
            })
            .filter(|&(x, y, p)| coloured(p) && !plot.grown(2.0).contains((x as f64, y as f64)))
            .take(5)
            .collect();
        assert!(
            outside.is_empty(),
            "coloured pixels outside the plot: {outside:?}"
        );
        // ... and the strokes are there, inside (the last drawn covers the others).
        assert!(img.count(palette(3), plot) > 1000);
    }

    #[test]
    fn png_is_anti_aliased_and_draws_the_text() {
        let r = render_controls(&ControlsFigure {
            title: "Control input u and desired control u_d",
            tracks: six(),
            u_max: 1.0,
        })
        .unwrap();
        let img = Image::new(&r);
        // The title (26 px DejaVu Sans, centred above the chart) is drawn: dark pixels, and
        // grey edge pixels between them and the white page.
        let title = Rect {
            x0: 150.0,
            x1: 650.0,
            y0: 8.0,
            y1: 40.0,
        };
        let dark = img.within(title).filter(|p| p.2 .0 < 80).count();
        let edge = img
            .within(title)
            .filter(|p| p.2 .0 > 100 && p.2 .0 < 230 && p.2 .0 == p.2 .1)
            .count();
        assert!(
            dark > 300 && edge > 300,
            "title: {dark} dark, {edge} edge pixels"
        );
        // A track's solid line has blended pixels beside its pure ones (anti-aliasing).
        let plot = Svg::new(&r).plot();
        let (cr, cg, cb) = palette(0);
        let blended = img
            .within(plot)
            .filter(|&(_, _, p)| {
                p != palette(0) && p != WHITE && {
                    // On the segment from the colour to white.
                    let f = |c: u8, v: u8| (f64::from(v) - f64::from(c)) / (255.0 - f64::from(c));
                    let (a, b) = (f(cg, p.1), f(cb, p.2));
                    cr == 0 && p.0 < 255 && (a - b).abs() < 0.05 && a > 0.1 && a < 0.9
                }
            })
            .count();
        assert!(blended > 50, "{blended} blended pixels of track 0");
    }

    #[test]
    fn goals_and_waypoints_are_diamonds_in_the_track_colour() {
        let mut tracks = six().to_vec();
        tracks[1].waypoints = vec![(0.0, 0.0), (-9.0, 3.0)];
        tracks[4].waypoints = vec![(12.0, -10.0)];
        let r = render_trajectories(&TrajectoryFigure {
            title: "goals",
            tracks: &tracks,
            circle_radius: 1.0,
            circle_every: 2.0,
        })
        .unwrap();
        let svg = Svg::new(&r);
        let plot = svg.plot();
        // Diamond outlines (5 points, closed) in the track's colour, centred on the point.
        let diamonds = |i: usize| -> Vec<(f64, f64)> {
            svg.polylines(palette(i), Some("2"))
                .into_iter()
                .map(|e| e.points())
                .filter(|p| p.len() == 5 && p[0] == p[4] && plot.contains_all(p))
                .map(|p| centroid(&p[..4]))
                .collect()
        };
        let dots = |i: usize| -> Vec<(f64, f64)> {
            svg.filled("circle", palette(i))
                .into_iter()
                .filter(|e| e.num("r") == 3.0)
                .map(|e| (e.num("cx"), e.num("cy")))
                .filter(|&c| plot.contains(c))
                .collect()
        };
        assert_eq!(diamonds(1).len(), 2);
        assert_eq!(diamonds(4).len(), 1);
        assert!(diamonds(0).is_empty());
        // The goal (the last point) has a dot in its diamond, the waypoint before it none.
        let (goal1, goal4) = (dots(1), dots(4));
        assert_eq!((goal1.len(), goal4.len()), (1, 1));
        assert!(
            diamonds(1)
                .iter()
                .filter(|&&c| near(c.0, goal1[0].0, 1.0) && near(c.1, goal1[0].1, 1.0))
                .count()
                == 1
        );
        // A goal outside the tracks widens the axes: (12, -10) is inside the plot, right of
        // and below the goal at (-9, 3).
        let (goal1, goal4) = (goal1[0], goal4[0]);
        assert!(
            goal4.0 > goal1.0 && goal4.1 > goal1.1,
            "{goal4:?} {goal1:?}"
        );
        // Markers are drawn last, over the paths and start markers (the last start marker
        // is track 5's triangle).
        let last_start = r
            .svg
            .rfind(&format!("fill=\"{}\"", hex(palette(5))))
            .unwrap();
        let first_marker = r.svg.find(" r=\"3\"").unwrap();
        assert!(first_marker > last_start);
        svg.assert_texts(&["goal", "waypoint"]);
        // Without waypoints, no key.
        assert!(!Svg::new(trajectories_fig()).texts().contains(&"goal"));
    }

    fn trajectories_fig() -> &'static Rendered {
        static R: OnceLock<Rendered> = OnceLock::new();
        cached(&R, || {
            render_trajectories(&TrajectoryFigure {
                title: "plain",
                tracks: six(),
                circle_radius: 1.0,
                circle_every: 2.0,
            })
            .unwrap()
        })
    }

    #[test]
    fn a_non_finite_waypoint_is_rejected_naming_it() {
        let mut tracks = six().to_vec();
        tracks[2].waypoints = vec![(0.0, 0.0), (f64::NAN, 1.0)];
        let e = render_trajectories(&TrajectoryFigure {
            title: "bad",
            tracks: &tracks,
            circle_radius: 1.0,
            circle_every: 2.0,
        })
        .unwrap_err();
        assert!(
            e.to_string()
                .contains("tracks[2].waypoints[1]: is (NaN, 1)"),
            "{e}"
        );
    }

    #[test]
    fn coinciding_controls_are_named_in_the_legend() {
        // Vehicles 3, 4, 5 and 7 fly the same controls (within 1e-9), 6 differs by 1e-3.
        let base = &six()[0];
        let tracks: Vec<Track> = (3..8)
            .map(|id| {
                let d = match id {
                    6 => 1e-3,
                    7 => 1e-9,
                    _ => 0.0,
                };
                Track {
                    label: format!("vehicle {id}"),
                    u: base.u.iter().map(|u| u + d).collect(),
                    ..base.clone()
                }
            })
            .collect();
        let r = render_controls(&ControlsFigure {
            title: "identical",
            tracks: &tracks,
            u_max: 1.0,
        })
        .unwrap();
        let svg = Svg::new(&r);
        svg.assert_texts(&["coinciding lines:", "vehicles 3–5, 7", "within 1e-6 rad/s"]);
        // The figure without coinciding lines says nothing of them.
        let distinct = Svg::new(controls_fig()).texts();
        assert!(
            !distinct.iter().any(|t| t.contains("coinciding")),
            "{distinct:?}"
        );
        // Labels that are not "vehicle N" are listed as they are.
        let named: Vec<Track> = ["alpha", "beta"]
            .iter()
            .map(|l| Track {
                label: (*l).into(),
                ..base.clone()
            })
            .collect();
        let r = render_controls(&ControlsFigure {
            title: "named",
            tracks: &named,
            u_max: 1.0,
        })
        .unwrap();
        Svg::new(&r).assert_texts(&["alpha, beta"]);
        // A long list goes on over the next lines.
        let many: Vec<Track> = (0..40)
            .map(|id| Track {
                label: format!("vehicle {}", 3 * id),
                ..base.clone()
            })
            .collect();
        let r = render_controls(&ControlsFigure {
            title: "many",
            tracks: &many,
            u_max: 1.0,
        })
        .unwrap();
        Svg::new(&r).assert_texts(&[
            "vehicles 0, 3, 6,",
            "9, 12, 15, 18, 21,",
            "24, 27, 30, 33, 36…",
        ]);
    }

    fn controls_fig() -> &'static Rendered {
        static R: OnceLock<Rendered> = OnceLock::new();
        cached(&R, || {
            render_controls(&ControlsFigure {
                title: "six",
                tracks: six(),
                u_max: 1.0,
            })
            .unwrap()
        })
    }

    #[test]
    fn a_track_colour_overrides_its_position() {
        let mut tracks = vec![six()[0].clone()];
        tracks[0].colour = Some(5);
        let r = render_controls(&ControlsFigure {
            title: "one of many",
            tracks: &tracks,
            u_max: 1.0,
        })
        .unwrap();
        let svg = Svg::new(&r);
        assert!(!svg.polylines(palette(5), Some("2")).is_empty());
        assert!(svg.polylines(palette(0), Some("2")).is_empty());
    }
}
