//! The comparison harness: the CBF filter's closed form against brute force, every baseline's
//! command within ±u_max and finite, campaign results byte-identical across runs, thread
//! counts and shards, resume, and the Wilson interval.

use std::path::Path;

use core::f64::consts::PI;
use deconflict::{Params, Sensed, Sensing, VehicleState};
use deconflict_baselines::{
    solve_turn_qp, Cbf, HeadingBands, Orca, OrcaWithMargin, TurnConstraint,
};
use deconflict_eval::bench::neighbour_lists;
use deconflict_eval::{
    merge_dirs, read_results, results_header, run_campaign, wilson_interval, Campaign, Progress,
    Shard, RESULTS_FILE,
};
use deconflict_sim::{command, Avoidance, Scratch, SplitMix64};

fn quiet(_: Progress<'_>) {}

/// A small campaign: every method, four families, two seeds; about a second in the test
/// profile.
const TINY: &str = r#"
name = "tiny"
methods = ["none", "deconflict", "orca", "cbf", "bands", "deconflict-asym", "orca-m0.1"]
seeds = 2

[[variant]]
name = "deconflict-asym"
policy = "deconflict"

[[variant]]
name = "orca-m0.1"
policy = "orca"
margin = 0.1

[[family]]
kind = "circle_swap"
sizes = [4]
seeds = 1
duration = 12.0

[[family]]
kind = "random_disc"
sizes = [5]
radius = 8.0
duration = 12.0
non_cooperative_fraction = 0.3

[[family]]
kind = "head_on"
separation = 8.0
duration = 10.0

[[family]]
kind = "crossing_flows"
flows = 2
sizes = [4]
distance = 6.0
duration = 12.0
"#;

fn tiny() -> Campaign {
    Campaign::parse(TINY, "tiny").expect("the tiny campaign is valid")
}

fn results(dir: &Path) -> Vec<u8> {
    std::fs::read(dir.join(RESULTS_FILE)).expect("results.csv exists")
}

/// The QP optimum by brute force: the feasible grid point nearest u_d, or (infeasible) the
/// grid point of least largest violation.
fn brute_force(u_d: f64, u_max: f64, c: &[TurnConstraint], steps: usize) -> (f64, f64, bool) {
    let mut best_feasible: Option<f64> = None;
    let mut least = (f64::INFINITY, 0.0);
    for k in 0..=steps {
        let u = -u_max + 2.0 * u_max * k as f64 / steps as f64;
        let worst = c.iter().map(|c| c.excess(u)).fold(0.0, f64::max);
        if worst <= 0.0 {
            let closer = best_feasible.is_none_or(|b| (u - u_d).abs() < (b - u_d).abs());
            if closer {
                best_feasible = Some(u);
            }
        }
        if worst < least.0 {
            least = (worst, u);
        }
    }
    match best_feasible {
        Some(u) => (u, 0.0, true),
        None => (least.1, least.0, false),
    }
}

#[test]
fn cbf_closed_form_matches_brute_force_on_a_grid() {
    let mut rng = SplitMix64::new(0xCBF);
    let (u_max, steps) = (1.0, 20_000);
    let grid = 2.0 * u_max / steps as f64;
    let (mut feasible, mut infeasible) = (0, 0);
    for case in 0..2_000 {
        let k = 1 + (rng.next_u64() % 6) as usize;
        let c: Vec<TurnConstraint> = (0..k)
            .map(|_| TurnConstraint {
                a: if rng.unit() < 0.1 {
                    0.0
                } else {
                    rng.range(-2.0, 2.0)
                },
                b: rng.range(-1.0, 1.5),
            })
            .collect();
        let u_d = rng.range(-1.5, 1.5);
        let qp = solve_turn_qp(u_d, u_max, &c);
        let (u_bf, worst_bf, ok_bf) = brute_force(u_d.clamp(-u_max, u_max), u_max, &c, steps);
        assert!(
            qp.u.abs() <= u_max && qp.u.is_finite(),
            "case {case}: {qp:?}"
        );
        if ok_bf {
            // A feasible grid point exists, so the closed form is feasible and at least as
            // close to u_d (within one grid step).
            assert!(qp.feasible, "case {case}: {c:?} u_d {u_d}: {qp:?}");
            assert!(
                (qp.u - u_bf).abs() <= grid + 1e-12,
                "case {case}: closed form {} vs grid {u_bf}",
                qp.u
            );
            feasible += 1;
        } else if qp.feasible {
            // The feasible set is thinner than the grid: the closed form's point must satisfy
            // every constraint.
            assert!(c.iter().all(|c| c.excess(qp.u) <= 1e-9), "case {case}");
        } else {
            // The least largest violation: no grid point does better (up to the slope times
            // half a grid step).
            let slope = c.iter().map(|c| c.a.abs()).fold(0.0, f64::max);
            assert!(
                qp.violation <= worst_bf + slope * grid + 1e-9,
                "case {case}: violation {} vs grid {worst_bf}",
                qp.violation
            );
            infeasible += 1;
        }
    }
    assert!(
        feasible > 200 && infeasible > 200,
        "{feasible} feasible, {infeasible} infeasible cases"
    );
}

#[test]
fn baselines_stay_within_u_max_and_finite() {
    let params = Params::default();
    let mut scratch = Scratch::new(params).unwrap();
    let policies: Vec<Box<dyn Avoidance>> = vec![
        Box::new(Cbf::default()),
        Box::new(
            Cbf::default()
                .with_lookahead(1.0)
                .with_gamma(2.0)
                .with_share(1.0),
        ),
        Box::new(HeadingBands),
        Box::new(Orca::default()),
        Box::new(OrcaWithMargin {
            orca: Orca::default(),
            margin: 0.1,
        }),
        Box::new(deconflict_sim::AsymmetricDeconflict {
            right_fraction: 0.5,
        }),
    ];
    let mut cases = Vec::new();
    for k in [0, 1, 3, 10, 30] {
        cases.extend(neighbour_lists(k, 40, 7));
    }
    // Degenerate geometry: a neighbour on top of the own vehicle, one inside d_sep, a static
    // one, exactly head-on and exactly behind.
    let own = VehicleState::at(0.0, 0.0).with_heading(0.3);
    let at = |x: f64, y: f64, h: f64, v: f64| {
        Sensed::new(&VehicleState::at(x, y).with_heading(h).with_speed(v), 2.0)
    };
    cases.push((own, vec![at(0.0, 0.0, 0.3, 1.0)]));
    cases.push((own, vec![at(0.5, 0.2, PI, 1.0), at(-0.3, 0.1, 1.0, 0.0)]));
    cases.push((
        own,
        vec![at(5.0 * 0.3f64.cos(), 5.0 * 0.3f64.sin(), 0.3 + PI, 1.0)],
    ));
    cases.push((
        own,
        vec![at(-4.0 * 0.3f64.cos(), -4.0 * 0.3f64.sin(), 0.3, 2.0)],
    ));
    let mut rng = SplitMix64::new(11);
    for (own, sensed) in &cases {
        for p in &policies {
            for _ in 0..3 {
                let u_d = rng.range(-5.0, 5.0);
                let c = command(&**p, &mut scratch, own, u_d, Sensing::list(sensed), 0.01)
                    .expect("valid input");
                assert!(
                    c.u.is_finite() && c.u.abs() <= params.u_max,
                    "{}: u = {} for {} neighbours",
                    p.name(),
                    c.u,
                    sensed.len()
                );
                assert!(c.u_desired.is_finite() && c.gamma_plus.is_finite());
            }
        }
    }
}

#[test]
fn every_command_of_a_campaign_run_is_bounded() {
    // Whole runs, through the world: the turn rate flown never exceeds u_max.
    let c = tiny();
    for method in &c.methods {
        let scenario = c.scenario(1, 5, 0).unwrap();
        let (policy, _) = method.build();
        let mut world = deconflict_sim::World::with_policy(
            scenario.settings,
            scenario.vehicles().unwrap(),
            policy,
        )
        .unwrap();
        world
            .run(|w| {
                for s in w.steps() {
                    assert!(s.command.u.is_finite() && s.command.u.abs() <= 1.0);
                }
                Ok(())
            })
            .unwrap();
    }
}

fn smoke() -> Campaign {
    Campaign::preset("smoke").expect("the smoke preset is valid")
}

#[test]
fn smoke_results_are_byte_identical_across_runs_and_thread_counts() {
    let c = smoke();
    let dirs: Vec<_> = (0..2).map(|_| tempfile::tempdir().unwrap()).collect();
    for (threads, dir) in [1, 2].iter().zip(&dirs) {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(*threads)
            .build()
            .unwrap();
        let out = pool
            .install(|| run_campaign(&c, dir.path(), None, &quiet))
            .unwrap();
        assert_eq!(out.ran, c.runs().len());
    }
    let a = results(dirs[0].path());
    assert!(a == results(dirs[1].path()), "1 and 2 threads differ");
    // Rows are in run order.
    let rows = read_results(&dirs[0].path().join(RESULTS_FILE)).unwrap();
    assert!(rows.iter().enumerate().all(|(k, r)| r.run == k));
}

/// Regression (issue 11): resuming a partial merge appended the missing runs after later
/// ones, so results.csv was no longer in run order (nor byte-identical to an unsharded
/// run); and merging into one of the inputs rewrote its shard.txt. Now the resume ends with
/// the unsharded file, byte for byte, and merging into an input is refused.
#[test]
fn resuming_a_partial_merge_ends_in_run_order() {
    let c = tiny();
    let whole = tempfile::tempdir().unwrap();
    run_campaign(&c, whole.path(), None, &quiet).unwrap();
    let second = tempfile::tempdir().unwrap();
    let shard = Shard { index: 2, count: 2 };
    run_campaign(&c, second.path(), Some(shard), &quiet).unwrap();
    let merged = tempfile::tempdir().unwrap();
    let (_, rows) = merge_dirs(&[second.path().to_path_buf()], merged.path()).unwrap();
    assert!(rows.len() < c.runs().len(), "the merge is partial");
    let resumed = run_campaign(&c, merged.path(), None, &quiet).unwrap();
    assert!(resumed.ran > 0);
    assert!(
        results(merged.path()) == results(whole.path()),
        "resumed partial merge differs from the unsharded run"
    );
    let into_input = merge_dirs(&[second.path().to_path_buf()], second.path());
    let err = into_input.unwrap_err().to_string();
    assert!(err.contains("also an input"), "{err}");
}

#[test]
fn smoke_shards_merge_to_the_unsharded_file() {
    let c = smoke();
    let whole = tempfile::tempdir().unwrap();
    run_campaign(&c, whole.path(), None, &quiet).unwrap();
    let shards: Vec<_> = (0..2).map(|_| tempfile::tempdir().unwrap()).collect();
    for (i, dir) in shards.iter().enumerate() {
        let shard = Shard {
            index: i + 1,
            count: 2,
        };
        let out = run_campaign(&c, dir.path(), Some(shard), &quiet).unwrap();
        assert!(out.rows.iter().all(|r| shard.owns(r.run)));
    }
    // `deconflict compare --merge`.
    let merged = tempfile::tempdir().unwrap();
    let inputs: Vec<_> = shards.iter().map(|d| d.path().to_path_buf()).collect();
    merge_dirs(&inputs, merged.path()).unwrap();
    assert!(results(merged.path()) == results(whole.path()));
    // Plain concatenation (`tail -n +2`) sorted by the run column gives the same rows.
    let text = |d: &Path| String::from_utf8(results(d)).unwrap();
    let mut lines: Vec<String> = shards
        .iter()
        .flat_map(|d| {
            text(d.path())
                .lines()
                .skip(1)
                .map(str::to_string)
                .collect::<Vec<_>>()
        })
        .collect();
    lines.sort_by_key(|l| l.split(',').next().unwrap().parse::<usize>().unwrap());
    let whole_text = text(whole.path());
    let expected: Vec<&str> = whole_text.lines().skip(1).collect();
    assert_eq!(lines, expected);
}

#[test]
fn an_interrupted_campaign_resumes_where_it_stopped() {
    let c = tiny();
    let full = tempfile::tempdir().unwrap();
    run_campaign(&c, full.path(), None, &quiet).unwrap();
    let reference = String::from_utf8(results(full.path())).unwrap();

    let dir = tempfile::tempdir().unwrap();
    run_campaign(&c, dir.path(), None, &quiet).unwrap();
    // Keep the header and the first 9 rows, plus half of the 10th (killed mid-write).
    let lines: Vec<&str> = reference.lines().collect();
    let mut cut = lines[..10].join("\n");
    cut.push('\n');
    cut.push_str(&lines[10][..lines[10].len() / 2]);
    std::fs::write(dir.path().join(RESULTS_FILE), cut).unwrap();
    let out = run_campaign(&c, dir.path(), None, &quiet).unwrap();
    assert_eq!(out.skipped, 9);
    assert_eq!(out.ran, c.runs().len() - 9);
    assert_eq!(String::from_utf8(results(dir.path())).unwrap(), reference);
    // Nothing left to do: a third invocation runs nothing.
    let again = run_campaign(&c, dir.path(), None, &quiet).unwrap();
    assert_eq!((again.skipped, again.ran), (c.runs().len(), 0));
    // A different campaign in the same directory is refused.
    let other = Campaign::parse(&TINY.replace("seeds = 2", "seeds = 3"), "tiny").unwrap();
    assert!(run_campaign(&other, dir.path(), None, &quiet).is_err());
    // So is another shard.
    let shard = Some(Shard { index: 1, count: 2 });
    assert!(run_campaign(&c, dir.path(), shard, &quiet).is_err());
}

#[test]
fn wilson_interval_matches_known_values() {
    let close = |(lo, hi): (f64, f64), (a, b): (f64, f64)| {
        assert!((lo - a).abs() < 1e-4 && (hi - b).abs() < 1e-4, "{lo} {hi}")
    };
    close(wilson_interval(0, 10), (0.0, 0.2775));
    close(wilson_interval(10, 10), (0.7225, 1.0));
    close(wilson_interval(5, 10), (0.2366, 0.7634));
    close(wilson_interval(1, 20), (0.0089, 0.2361));
    close(wilson_interval(0, 100), (0.0, 0.0370));
    assert_eq!(wilson_interval(0, 0), (0.0, 1.0));
}

#[test]
fn campaign_files_are_validated() {
    let bad = [
        (
            TINY.replace("seeds = 2", "seeds = 2\nspeed = 3"),
            "unknown field",
        ),
        (TINY.replace("duration = 10.0", "duration = nan"), "finite"),
        (TINY.replace("\"bands\",", "\"bands\", \"bands\","), "twice"),
        (TINY.replace("\"bands\",", "\"warp\","), "unknown method"),
        (TINY.replace("flows = 2", "flows = 3"), "2 or 4"),
        (
            TINY.replace("sizes = [4]\nseeds = 1", "sizes = [4]\nseeds = 2"),
            "seed",
        ),
        (TINY.replace("margin = 0.1", "margin = -0.1"), ">= 0"),
    ];
    for (text, needle) in bad {
        let e = Campaign::parse(&text, "bad").expect_err(needle).to_string();
        assert!(e.contains(needle), "{e:?} should mention {needle:?}");
    }
    assert!("1/2".parse::<Shard>().is_ok());
    for s in ["0/2", "3/2", "1/0", "x", "1-2"] {
        assert!(s.parse::<Shard>().is_err(), "{s}");
    }
    // The presets parse (and every scenario in them builds).
    Campaign::preset("smoke").unwrap();
    Campaign::preset("full").unwrap();
}

#[test]
fn cbf_counts_infeasible_calls() {
    // Exactly head-on at 3 units: a = 0 and h < 0 side, the filter has no authority.
    let cbf = Cbf::default();
    let mut scratch = Scratch::new(Params::default()).unwrap();
    let own = VehicleState::at(0.0, 0.0);
    let other = Sensed::new(&VehicleState::at(3.0, 0.0).with_heading(PI), 2.0);
    let c = cbf
        .steer(&mut scratch, &own, 0.2, Sensing::list(&[other]), 0.01)
        .unwrap();
    assert_eq!(cbf.failures(), 1);
    assert_eq!(c.u, 0.2, "no authority: the desired control is flown");
    // Offset a little: the filter turns away.
    let other = Sensed::new(&VehicleState::at(6.0, 0.5).with_heading(PI), 2.0);
    let c = cbf
        .steer(&mut scratch, &own, 0.0, Sensing::list(&[other]), 0.01)
        .unwrap();
    assert!(
        c.u < 0.0,
        "turns right, away from a neighbour on the left: {}",
        c.u
    );
}

/// The rows of `text` (a results.csv) without the `run` column, which numbers runs across
/// methods and so moves when a method is added, keyed for comparison.
fn rows_without_run_index(text: &str) -> Vec<String> {
    text.lines()
        .skip(1)
        .map(|line| line.split_once(',').expect("a run column").1.to_string())
        .collect()
}

/// Adding `deconflict-live` leaves every other method's results as they were, and the
/// continuous-time pair metrics (issue 11, defect 1) change only what they must: the smoke
/// campaign's rows of the methods that existed before the extension (golden file written by
/// the build of commit c19a160, which sampled pairs at the instants only) are byte-identical,
/// the run index aside, except in the minimum separation and its time (which can only go
/// down: the sweep includes every sampled instant) and the collision pairs and entries (which
/// can only go up: a pair inside between two instants is a collision).
#[test]
fn existing_methods_rows_are_unchanged_by_the_extension() {
    let golden = include_str!("../golden/smoke-results-c19a160.csv");
    let header = results_header();
    assert_eq!(
        golden.lines().next().unwrap(),
        header,
        "the results header changed"
    );
    let columns: Vec<&str> = header.split(',').skip(1).collect();
    let dir = tempfile::tempdir().unwrap();
    run_campaign(&smoke(), dir.path(), None, &quiet).unwrap();
    let now = String::from_utf8(results(dir.path())).unwrap();
    let before = rows_without_run_index(golden);
    let kept: Vec<String> = rows_without_run_index(&now)
        .into_iter()
        .filter(|row| !row.starts_with("deconflict-live,"))
        .collect();
    assert_eq!(before.len(), kept.len());
    let (mut lower, mut more_collisions) = (0, 0);
    for (b, k) in before.iter().zip(&kept) {
        for ((name, old), new) in columns.iter().zip(b.split(',')).zip(k.split(',')) {
            if old == new {
                continue;
            }
            let (old_v, new_v): (f64, f64) = (old.parse().unwrap(), new.parse().unwrap());
            match *name {
                "min_separation" => {
                    assert!(new_v < old_v, "{name}: {old} -> {new} in {b}");
                    lower += 1;
                }
                "min_separation_time" => {}
                "collision_pairs" | "collision_events" => {
                    assert!(new_v > old_v, "{name}: {old} -> {new} in {b}");
                    more_collisions += 1;
                }
                _ => panic!("{name} changed: {old} -> {new} in {b}"),
            }
        }
    }
    // The sweep finds closer approaches between the instants in many runs (58 of 126 with
    // this build), and collisions the samples missed in some (the heading-band baseline).
    assert!(
        lower > 0 && more_collisions > 0,
        "{lower} {more_collisions}"
    );
    // And the new method is there, once per (family, n, seed).
    let live = rows_without_run_index(&now)
        .into_iter()
        .filter(|row| row.starts_with("deconflict-live,"))
        .count();
    assert_eq!(live * 7, before.len());
}

/// Every committed campaign file parses and validates (they are not all run by the tests).
#[test]
fn committed_campaign_files_are_valid() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../campaigns");
    let mut checked = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let campaign =
                Campaign::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert!(!campaign.runs().is_empty());
            checked += 1;
        }
    }
    assert!(checked >= 5, "only {checked} campaign files found");
}

/// A campaign builds each scenario as a value; the text `--print-scenario` shows parses back
/// to the same scenario (vehicles, generators, settings, seed), for every family of every
/// committed campaign at its smallest size and first seed (and a second seed), so that
/// `deconflict run` on the printed text flies exactly the campaign's run.
#[test]
fn printed_campaign_scenarios_parse_to_the_built_ones() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../campaigns");
    let registry = deconflict_sim::Registry::laws();
    let mut checked = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let campaign = Campaign::load(&path).unwrap();
        for (f, family) in campaign.families.iter().enumerate() {
            let n = family.sizes[0];
            for seed in [0, 7] {
                let built = campaign.scenario(f, n, seed).unwrap();
                let text = campaign.scenario_text(f, n, seed).unwrap();
                let parsed = deconflict_sim::Scenario::parse(&text, "unused", &registry)
                    .unwrap_or_else(|e| panic!("{}: {e}\n{text}", path.display()));
                assert_eq!(parsed, built, "{} family {}", path.display(), family.name);
                checked += 1;
            }
        }
    }
    assert!(checked >= 20, "{checked} scenarios checked");
}
