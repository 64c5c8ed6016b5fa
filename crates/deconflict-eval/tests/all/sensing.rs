//! Campaigns with imperfect sensing (`[sensing]`, issue 12): the campaign table and the
//! families' overrides, results identical across thread counts, an all-zero table changing no
//! byte, and the degradation curves against the rows they summarise.

use std::path::Path;

use deconflict_eval::{run_campaign, Campaign, Degradation, Progress, ResultRow, RESULTS_FILE};
use deconflict_sim::SensorModel;

fn quiet(_: Progress<'_>) {}

const BASE: &str = r#"
name = "noisy"
methods = ["deconflict", "orca", "cbf"]
seeds = 2
"#;

const FAMILIES: &str = r#"
[[family]]
name = "disc"
kind = "random_disc"
sizes = [5]
radius = 8.0
duration = 10.0

[[family]]
name = "disc-pos0.3"
kind = "random_disc"
sizes = [5]
radius = 8.0
duration = 10.0
[family.sensing]
position_noise = 0.3

[[family]]
name = "disc-lat20"
kind = "random_disc"
sizes = [5]
radius = 8.0
duration = 10.0
[family.sensing]
latency_steps = 20

[[family]]
name = "disc-both"
kind = "random_disc"
sizes = [5]
radius = 8.0
duration = 10.0
[family.sensing]
latency_steps = 20
dropout = 0.5
"#;

fn noisy() -> Campaign {
    Campaign::parse(&format!("{BASE}{FAMILIES}"), "noisy").unwrap()
}

fn run(c: &Campaign, threads: usize) -> (Vec<u8>, Vec<ResultRow>) {
    let dir = tempfile::tempdir().unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let outcome = pool
        .install(|| run_campaign(c, dir.path(), None, &quiet))
        .unwrap();
    let bytes = std::fs::read(dir.path().join(RESULTS_FILE)).unwrap();
    (bytes, outcome.rows)
}

#[test]
fn family_sensing_overrides_the_campaigns_table() {
    let text = format!("{BASE}[sensing]\ndropout = 0.1\nheading_noise = 0.02\n{FAMILIES}");
    let c = Campaign::parse(&text, "x").unwrap();
    let by_name = |n: &str| c.families.iter().find(|f| f.name == n).unwrap().sensing;
    assert_eq!(by_name("disc").dropout, 0.1);
    assert_eq!(by_name("disc-pos0.3").position_noise, 0.3);
    assert_eq!(by_name("disc-pos0.3").heading_noise, 0.02);
    assert_eq!(by_name("disc-both").dropout, 0.5);
    // Every run's scenario carries its family's model, keyed by the run's seed.
    let s = c.scenario(1, 5, 1).unwrap();
    assert_eq!(s.sensing, by_name("disc-pos0.3"));
    assert_eq!(s.seed, 1);
}

#[test]
fn bad_campaign_sensing_is_a_named_error() {
    for (table, field) in [
        ("[sensing]\ndropout = 2.0\n", "sensing.dropout"),
        ("[sensing]\nperiod_steps = 0\n", "sensing.period_steps"),
        (
            "sensing_range = 5.0\n[sensing]\nrange = 5.0\n",
            "sensing.range",
        ),
    ] {
        let e = Campaign::parse(&format!("{BASE}{table}{FAMILIES}"), "x")
            .unwrap_err()
            .to_string();
        assert!(e.contains(field), "{table}: {e}");
    }
    let family_range = format!("{BASE}{FAMILIES}range = 4.0\n");
    let e = Campaign::parse(&family_range, "x").unwrap_err().to_string();
    assert!(e.contains("sensing.range"), "{e}");
    // A symmetric swap depends on the seed only through random sensing.
    let swap = |sensing: &str| {
        format!("{BASE}[[family]]\nkind = \"circle_swap\"\nsizes = [4]\nseeds = 3\n{sensing}")
    };
    assert!(Campaign::parse(&swap(""), "x").is_err());
    assert!(Campaign::parse(&swap("[family.sensing]\nlatency_steps = 3\n"), "x").is_err());
    assert!(Campaign::parse(&swap("[family.sensing]\nposition_noise = 0.1\n"), "x").is_ok());
}

#[test]
fn an_all_zero_campaign_table_changes_no_byte_of_the_results() {
    let plain = Campaign::parse(
        &format!(
            "{BASE}{}",
            &FAMILIES[..FAMILIES.find("\n[[family]]\nname = \"disc-pos").unwrap()]
        ),
        "noisy",
    )
    .unwrap();
    let zero_text = format!(
        "{BASE}[sensing]\nposition_noise = 0.0\nheading_noise = 0.0\nspeed_noise = 0.0\n\
         latency_steps = 0\ndropout = 0.0\nperiod_steps = 1\nown_position_noise = 0.0\n\
         own_heading_noise = 0.0\nown_noise_correlation_time = 0.0\n{}",
        &FAMILIES[..FAMILIES.find("\n[[family]]\nname = \"disc-pos").unwrap()]
    );
    let zero = Campaign::parse(&zero_text, "noisy").unwrap();
    assert!(zero.families.iter().all(|f| f.sensing.is_perfect()));
    assert_eq!(run(&plain, 1).0, run(&zero, 1).0);
    assert!(Degradation::new(&plain, &run(&plain, 1).1).is_none());
}

#[test]
fn noisy_campaigns_are_byte_identical_across_thread_counts_and_noise_matters() {
    let c = noisy();
    let (one, rows) = run(&c, 1);
    let (two, _) = run(&c, 2);
    assert_eq!(one, two, "results.csv differs between 1 and 2 threads");
    // The imperfect families fly differently from the perfect one.
    let metric = |family: &str| -> Vec<(String, u64, Option<f64>, f64)> {
        rows.iter()
            .filter(|r| r.family == family)
            .map(|r| (r.method.clone(), r.seed, r.min_separation, r.deviation_mean))
            .collect()
    };
    assert_ne!(metric("disc"), metric("disc-pos0.3"));
    assert_ne!(metric("disc"), metric("disc-lat20"));
}

#[test]
fn degradation_points_count_the_rows_of_their_families() {
    let c = noisy();
    let (_, rows) = run(&c, 2);
    let d = Degradation::new(&c, &rows).expect("the campaign has imperfect sensing");
    // Two axes (disc-both changes two keys and belongs to none), two levels each, three
    // methods.
    assert_eq!(d.points.len(), 2 * 2 * 3);
    for p in &d.points {
        let family = match (p.axis, p.level) {
            (_, 0.0) => "disc",
            ("position_noise", _) => "disc-pos0.3",
            ("latency_steps", _) => "disc-lat20",
            other => panic!("unexpected point {other:?}"),
        };
        let mine: Vec<&ResultRow> = rows
            .iter()
            .filter(|r| r.family == family && r.method == d.methods[p.method])
            .collect();
        assert_eq!(p.runs, mine.len());
        assert_eq!(
            p.failures,
            mine.iter().filter(|r| r.collision_pairs > 0).count()
        );
        assert_eq!(
            p.deep_failures,
            mine.iter()
                .filter(|r| r.min_separation.is_some_and(|d| d < 1.8))
                .count()
        );
        let mut seps: Vec<f64> = mine.iter().filter_map(|r| r.min_separation).collect();
        seps.sort_by(f64::total_cmp);
        // Two runs: the nearest-rank median is the smaller one, p95 the larger.
        let (median, _, hi) = p.min_separation.unwrap();
        assert_eq!((median, hi), (seps[0], seps[1]));
    }
    let figures = d.figures();
    assert_eq!(figures.len(), 3);
    assert!(figures.iter().all(|f| f.panels.len() == 2));
    let md = d.markdown();
    assert!(
        md.contains("## position_noise") && md.contains("## latency_steps"),
        "{md}"
    );
}

#[test]
fn the_committed_robustness_campaign_sweeps_one_key_per_family() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../campaigns/robustness.toml");
    let c = Campaign::load(&path).unwrap();
    assert_eq!(
        c.methods
            .iter()
            .map(|m| m.name.as_str())
            .collect::<Vec<_>>(),
        ["deconflict", "deconflict-live", "orca", "cbf"]
    );
    let perfect = c.families.iter().filter(|f| f.sensing.is_perfect()).count();
    assert_eq!(perfect, 2, "one perfect family per scenario");
    for f in &c.families {
        let m = f.sensing;
        let p = SensorModel::PERFECT;
        let changed = [
            m.position_noise != p.position_noise,
            m.heading_noise != p.heading_noise,
            m.speed_noise != p.speed_noise,
            m.latency_steps != p.latency_steps,
            m.dropout != p.dropout,
            m.period_steps != p.period_steps,
            m.own_position_noise != p.own_position_noise,
            m.own_heading_noise != p.own_heading_noise,
        ]
        .iter()
        .filter(|&&c| c)
        .count();
        assert!(changed <= 1, "{} changes {changed} keys", f.name);
    }
}
