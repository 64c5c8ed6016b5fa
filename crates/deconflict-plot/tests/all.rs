//! Integration tests for `deconflict-plot`: each figure is drawn from synthetic data resembling
//! the paper's Section V into a temporary directory (or into `$DECONFLICT_PLOT_OUT` when set, to
//! look at the pictures), and bad input is rejected with an error naming the field.

use std::f64::consts::{PI, TAU};
use std::path::{Path, PathBuf};

use deconflict_plot::{
    draw_bands, draw_controls, draw_trajectories, palette, BandsFigure, ControlsFigure, PlotError,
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

/// A heading that turns through 2π and two conflict arcs, one of them crossing 2π.
/// Synthetic input of a bands figure.
struct BandsData {
    t: Vec<f64>,
    heading: Vec<f64>,
    bands: Vec<Vec<(f64, f64)>>,
}

fn bands_data(n: usize) -> BandsData {
    let t: Vec<f64> = (0..n).map(|k| k as f64 * 20.0 / (n - 1) as f64).collect();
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

/// Output directory: `$DECONFLICT_PLOT_OUT` (kept) when set, else a fresh temporary directory.
fn out_dir() -> (Option<tempfile::TempDir>, PathBuf) {
    match std::env::var_os("DECONFLICT_PLOT_OUT") {
        Some(d) => {
            let d = PathBuf::from(d);
            std::fs::create_dir_all(&d).unwrap();
            (None, d)
        }
        None => {
            let tmp = tempfile::tempdir().unwrap();
            let p = tmp.path().to_path_buf();
            (Some(tmp), p)
        }
    }
}

fn with_ext(stem: &Path, ext: &str) -> PathBuf {
    PathBuf::from(format!("{}.{ext}", stem.display()))
}

/// Both files exist, the SVG is SVG text, the PNG is a 1000 x 800 PNG; no temporary files left.
fn assert_outputs(stem: &Path) {
    let svg = std::fs::read_to_string(with_ext(stem, "svg")).expect("SVG written as text");
    assert!(svg.contains("<svg"), "not an SVG");
    assert!(svg.trim_end().ends_with("</svg>"), "SVG not complete");
    let png = std::fs::read(with_ext(stem, "png")).expect("PNG written");
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    let info = png::Decoder::new(std::io::Cursor::new(png))
        .read_info()
        .expect("PNG decodes")
        .info()
        .clone();
    assert_eq!((info.width, info.height), (1000, 800));
    // Other tests may be writing their own temporary files into a shared `$DECONFLICT_PLOT_OUT`.
    let own = stem.file_name().unwrap().to_string_lossy().into_owned();
    for entry in std::fs::read_dir(stem.parent().unwrap()).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        assert!(
            !(name.ends_with(".tmp") && name.contains(&own)),
            "temporary file left: {name:?}"
        );
    }
}

mod figures {
    use super::*;

    #[test]
    fn trajectories_symmetric_six() {
        let (_keep, dir) = out_dir();
        let tracks = symmetric_tracks(6, 20.0, 0.05);
        let fig = TrajectoryFigure {
            title: "Symmetric 6-vehicle collision avoidance",
            tracks: &tracks,
            circle_radius: 1.0,
            circle_every: 2.0,
        };
        let stem = dir.join("trajectories");
        draw_trajectories(&fig, &stem).unwrap();
        assert_outputs(&stem);
        // Drawing again replaces the files.
        draw_trajectories(&fig, &stem).unwrap();
        assert_outputs(&stem);
    }

    #[test]
    fn controls_symmetric_six() {
        let (_keep, dir) = out_dir();
        let tracks = symmetric_tracks(6, 20.0, 0.05);
        let fig = ControlsFigure {
            title: "Control input u and desired control u_d",
            tracks: &tracks,
            u_max: 1.0,
        };
        let stem = dir.join("controls");
        draw_controls(&fig, &stem).unwrap();
        assert_outputs(&stem);
    }

    #[test]
    fn bands_with_wraps() {
        let (_keep, dir) = out_dir();
        let BandsData { t, heading, bands } = bands_data(2001);
        let fig = BandsFigure {
            title: "Collision cones seen by the cyan vehicle",
            t: &t,
            heading: &heading,
            bands: &bands,
        };
        let stem = dir.join("bands");
        draw_bands(&fig, &stem).unwrap();
        assert_outputs(&stem);
    }

    #[test]
    fn bands_with_few_samples() {
        let (_keep, dir) = out_dir();
        let BandsData { t, heading, bands } = bands_data(12);
        let fig = BandsFigure {
            title: "few samples",
            t: &t,
            heading: &heading,
            bands: &bands,
        };
        let stem = dir.join("bands_few");
        draw_bands(&fig, &stem).unwrap();
        assert_outputs(&stem);
    }

    #[test]
    fn single_sample_and_many_tracks_draw() {
        let (_keep, dir) = out_dir();
        let mut tracks = symmetric_tracks(30, 3.0, 0.1);
        tracks.push(Track {
            label: "a parked vehicle with a very long label indeed".into(),
            t: vec![1.0],
            x: vec![0.0],
            y: vec![0.0],
            heading: vec![0.5],
            u: vec![0.0],
            u_desired: vec![0.0],
            desired_path: None,
        });
        let stem = dir.join("many");
        let fig = TrajectoryFigure {
            title: "31 tracks",
            tracks: &tracks,
            circle_radius: 1.0,
            circle_every: f64::INFINITY,
        };
        draw_trajectories(&fig, &stem).unwrap();
        assert_outputs(&stem);
        let one = &tracks[30..];
        let stem = dir.join("one");
        let fig = TrajectoryFigure {
            title: "one point",
            tracks: one,
            circle_radius: 0.0,
            circle_every: 1.0,
        };
        draw_trajectories(&fig, &stem).unwrap();
        assert_outputs(&stem);
        let stem = dir.join("one_controls");
        let fig = ControlsFigure {
            title: "one point",
            tracks: one,
            u_max: 1.0,
        };
        draw_controls(&fig, &stem).unwrap();
        assert_outputs(&stem);
    }

    #[test]
    fn stem_with_a_dot_keeps_it() {
        let (_keep, dir) = out_dir();
        let tracks = symmetric_tracks(2, 2.0, 0.1);
        let fig = ControlsFigure {
            title: "dots",
            tracks: &tracks,
            u_max: 1.0,
        };
        let stem = dir.join("fig.6");
        draw_controls(&fig, &stem).unwrap();
        assert!(dir.join("fig.6.svg").is_file());
        assert!(dir.join("fig.6.png").is_file());
    }

    #[test]
    fn palette_is_stable_and_index_2_is_cyan() {
        let (r, g, b) = palette(2);
        assert!(r < 60 && g > 150 && b > 150, "palette(2) = {:?}", (r, g, b));
        let first: Vec<_> = (0..8).map(palette).collect();
        for (i, c) in first.iter().enumerate() {
            assert_eq!(palette(i), *c);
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
    fn mismatched_lengths_name_the_field_and_write_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("bad");
        let mut tracks = symmetric_tracks(2, 2.0, 0.1);
        tracks[1].y.pop();
        let e = draw_trajectories(&traj(&tracks), &stem).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("bad"), "message names the path: {msg}");
        assert!(msg.contains("vehicle 2"), "message names the track: {msg}");
        assert_eq!(input_field(e), "tracks[1].y");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn non_finite_values_are_rejected() {
        let stem = Path::new("unused");
        let mut tracks = symmetric_tracks(1, 2.0, 0.1);
        tracks[0].x[3] = f64::NAN;
        let e = draw_trajectories(&traj(&tracks), stem).unwrap_err();
        assert_eq!(input_field(e), "tracks[0].x[3]");

        let mut tracks = symmetric_tracks(1, 2.0, 0.1);
        tracks[0].u_desired[5] = f64::INFINITY;
        let fig = ControlsFigure {
            title: "c",
            tracks: &tracks,
            u_max: 1.0,
        };
        assert_eq!(
            input_field(draw_controls(&fig, stem).unwrap_err()),
            "tracks[0].u_desired[5]"
        );

        let mut tracks = symmetric_tracks(1, 2.0, 0.1);
        tracks[0].desired_path = Some([(0.0, 0.0), (f64::NAN, 1.0)]);
        let e = draw_trajectories(&traj(&tracks), stem).unwrap_err();
        assert_eq!(input_field(e), "tracks[0].desired_path[1]");
    }

    #[test]
    fn empty_inputs_are_rejected() {
        let stem = Path::new("unused");
        assert_eq!(
            input_field(draw_trajectories(&traj(&[]), stem).unwrap_err()),
            "tracks"
        );
        let tracks = vec![Track {
            label: "empty".into(),
            ..Track::default()
        }];
        assert_eq!(
            input_field(draw_trajectories(&traj(&tracks), stem).unwrap_err()),
            "tracks[0].t"
        );
        let fig = ControlsFigure {
            title: "c",
            tracks: &tracks,
            u_max: 1.0,
        };
        assert_eq!(
            input_field(draw_controls(&fig, stem).unwrap_err()),
            "tracks[0].t"
        );
        let fig = BandsFigure {
            title: "b",
            t: &[],
            heading: &[],
            bands: &[],
        };
        assert_eq!(input_field(draw_bands(&fig, stem).unwrap_err()), "t");
    }

    #[test]
    fn time_going_backwards_is_rejected() {
        let mut tracks = symmetric_tracks(1, 2.0, 0.1);
        tracks[0].t[4] = 0.0;
        let e = draw_trajectories(&traj(&tracks), Path::new("unused")).unwrap_err();
        assert_eq!(input_field(e), "tracks[0].t[4]");
    }

    #[test]
    fn bad_scales_are_rejected() {
        let stem = Path::new("unused");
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
            assert_eq!(
                input_field(draw_trajectories(&fig, stem).unwrap_err()),
                field
            );
        }
        for u_max in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let fig = ControlsFigure {
                title: "c",
                tracks: &tracks,
                u_max,
            };
            assert_eq!(input_field(draw_controls(&fig, stem).unwrap_err()), "u_max");
        }
    }

    #[test]
    fn bad_bands_are_rejected() {
        let stem = Path::new("unused");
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
        assert_eq!(input_field(draw_bands(&fig, stem).unwrap_err()), "heading");
        let fig = BandsFigure {
            title: "b",
            t: &t,
            heading: &heading,
            bands: &bands[..9],
        };
        assert_eq!(input_field(draw_bands(&fig, stem).unwrap_err()), "bands");
        bands[3] = vec![(0.0, 1.0), (2.0, 1.0)];
        let fig = BandsFigure {
            title: "b",
            t: &t,
            heading: &heading,
            bands: &bands,
        };
        assert_eq!(
            input_field(draw_bands(&fig, stem).unwrap_err()),
            "bands[3][1]"
        );
        bands[3] = vec![(f64::NAN, 1.0)];
        let fig = BandsFigure {
            title: "b",
            t: &t,
            heading: &heading,
            bands: &bands,
        };
        assert_eq!(
            input_field(draw_bands(&fig, stem).unwrap_err()),
            "bands[3][0]"
        );
    }

    #[test]
    fn missing_directory_is_an_io_error_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("no/such/dir/fig");
        let tracks = symmetric_tracks(1, 2.0, 0.1);
        let e = draw_trajectories(&traj(&tracks), &stem).unwrap_err();
        assert!(matches!(e, PlotError::Io { .. }), "{e:?}");
        assert!(e.to_string().contains("no/such/dir/fig.svg"), "{e}");
    }
}
