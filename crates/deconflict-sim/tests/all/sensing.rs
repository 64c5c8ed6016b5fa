//! Imperfect sensing (`[sensing]`, issue 12): the statistics of the injected noise, exact
//! latency and held pictures, dropout rates, the navigation error, determinism across
//! thread counts and storage orders, validation, and off = unchanged.
//!
//! Statistical tolerances are 5 standard deviations of the estimator (a false failure about
//! once in 3.5 million runs per check); every draw is seeded, so a run is reproducible.

use std::sync::{Arc, Mutex};

use deconflict::{Error, Sensing, VehicleState};
use deconflict_sim::{
    Avoidance, ConstantTurn, Deconflict, NoAvoidance, Recording, Registry, RunSummary, Scenario,
    Scratch, SensorModel, Steer, World,
};

use crate::common::{frame, paper_settings, scenario, trace, vehicle};

/// What one control call saw: the own state handed to the policy and the sensed list.
#[derive(Clone, Debug, PartialEq)]
struct Call {
    own: VehicleState,
    sensed: Vec<VehicleState>,
}

/// A policy that records every call and steers like `inner` (calls come in storage order on
/// the calling thread: these worlds are one work item).
#[derive(Debug)]
struct Spy {
    inner: Box<dyn Avoidance>,
    calls: Arc<Mutex<Vec<Call>>>,
}

impl Avoidance for Spy {
    fn name(&self) -> &'static str {
        "spy"
    }

    fn steer(
        &self,
        scratch: &mut Scratch,
        own: &VehicleState,
        u_desired: f64,
        sensing: Sensing<'_>,
        dt: f64,
    ) -> Result<Steer, Error> {
        self.calls.lock().unwrap().push(Call {
            own: *own,
            sensed: sensing.others().map(|(_, s)| s.state()).collect(),
        });
        self.inner.steer(scratch, own, u_desired, sensing, dt)
    }

    fn steers_by_cones(&self) -> bool {
        self.inner.steers_by_cones()
    }
}

fn bits(s: &VehicleState) -> [u64; 4] {
    [
        s.position.x.to_bits(),
        s.position.y.to_bits(),
        s.heading.to_bits(),
        s.speed.to_bits(),
    ]
}

/// Runs `s` with a spy flying `inner`: every call, and the true states of every step.
fn spy_run(
    s: &Scenario,
    inner: Box<dyn Avoidance>,
) -> (World, Vec<Vec<Call>>, Vec<Vec<VehicleState>>) {
    let calls = Arc::new(Mutex::new(Vec::new()));
    let spy = Spy {
        inner,
        calls: calls.clone(),
    };
    let world = World::with_policy(s.settings, s.vehicles().unwrap(), Box::new(spy)).unwrap();
    let mut world = world.with_sensor(s.sensing, s.seed).unwrap();
    let n = world.vehicles().len();
    let mut truth = Vec::new();
    world
        .run(|w| {
            truth.push(w.states().to_vec());
            Ok(())
        })
        .unwrap();
    let calls = calls.lock().unwrap().clone();
    assert_eq!(
        calls.len(),
        n * truth.len(),
        "one call per vehicle and step"
    );
    let per_step = calls.chunks(n).map(<[Call]>::to_vec).collect();
    (world, per_step, truth)
}

/// Six vehicles crossing near the origin at several speeds, a sensing range that some pairs
/// leave and enter.
fn crossing(sensing: &str, range: Option<f64>) -> Scenario {
    let range = range.map_or(String::new(), |r| format!("sensing_range = {r}\n"));
    let text = format!(
        "duration = 3.0\nseed = 17\n{range}\
         [desired]\nkind = \"constant\"\nrate = 0.2\n\
         [[generate]]\nkind = \"random_disc\"\nn = 6\nradius = 6.0\n\
         {sensing}"
    );
    Scenario::parse(&text, "crossing", &Registry::laws()).unwrap()
}

const ALL_ZERO: &str = "[sensing]\nposition_noise = 0.0\nheading_noise = 0.0\n\
    speed_noise = 0.0\nlatency_steps = 0\ndropout = 0.0\nperiod_steps = 1\n\
    own_position_noise = 0.0\nown_heading_noise = 0.0\nown_noise_correlation_time = 0.0\n";

fn with_table(name: &str, table: &str) -> Scenario {
    let path = format!("{}/../../scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).unwrap();
    Scenario::parse(&format!("{text}\n{table}"), name, &Registry::laws()).unwrap()
}

#[test]
fn an_explicit_all_zero_sensing_table_changes_no_bit() {
    for (name, policy) in [
        ("random_disc", "deconflict"),
        ("random_disc", "deconflict-live"),
        ("crossing_flows", "none"),
        ("paper_random", "deconflict"),
    ] {
        let mut plain = scenario(name);
        let mut zero = with_table(name, ALL_ZERO);
        assert!(zero.sensing.is_perfect());
        let method = Registry::laws().get(policy, "policy").unwrap();
        plain.set_method(method).unwrap();
        zero.set_method(method).unwrap();
        plain.settings.duration = plain.settings.duration.min(8.0);
        zero.settings.duration = plain.settings.duration;
        let (mut a, mut b) = (plain.world().unwrap(), zero.world().unwrap());
        assert!(
            trace(&mut a) == trace(&mut b),
            "{name} {policy}: trajectories"
        );
        let json = |w: &World| RunSummary::of(w, name).to_json();
        assert_eq!(json(&a), json(&b), "{name} {policy}: metrics.json");
        // And a perfect model set explicitly on a world.
        let mut c = plain
            .world()
            .unwrap()
            .with_sensor(SensorModel::PERFECT, 99)
            .unwrap();
        assert!(trace(&mut c) == trace(&mut plain.world().unwrap()));
    }
}

#[test]
fn metrics_json_records_a_model_only_when_one_is_set() {
    let s = crossing("[sensing]\ndropout = 0.25\nlatency_steps = 3\n", None);
    let mut w = s.world().unwrap();
    w.run(|_| Ok(())).unwrap();
    let json = RunSummary::of(&w, "x").to_json();
    assert!(json.contains("\"sensing\""), "{json}");
    assert!(json.contains("\"dropout\": 0.25"), "{json}");
    assert!(json.contains("\"latency_steps\": 3"), "{json}");
    let mut w = crossing("", None).world().unwrap();
    w.run(|_| Ok(())).unwrap();
    assert!(!RunSummary::of(&w, "x").to_json().contains("\"sensing\""));
}

/// n draws of `model.measure` for distinct (refresh, observer, observed) keys of one truth.
fn draws(model: &SensorModel, truth: &VehicleState, n: usize) -> Vec<Option<VehicleState>> {
    (0..n)
        .map(|k| {
            let (refresh, observer, observed) = (k / 1000, (k % 1000) as u32 / 10, k as u32 % 10);
            model.measure(5, refresh, observer, observed + 100, truth)
        })
        .collect()
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn variance(x: &[f64]) -> f64 {
    let m = mean(x);
    x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (x.len() - 1) as f64
}

/// Checks that `x` are N(0, σ²) draws: mean within 5 σ/√N, variance within 5 σ² √(2/N)
/// (the estimator's standard deviation for normal data), and the fraction within ±σ within
/// 5 standard errors of 0.6827 (the shape, not only the moments).
fn assert_normal(x: &[f64], sigma: f64, what: &str) {
    let n = x.len() as f64;
    let (m, v) = (mean(x), variance(x));
    assert!(
        m.abs() < 5.0 * sigma / n.sqrt(),
        "{what}: mean {m} for σ = {sigma}"
    );
    let tol = 5.0 * sigma * sigma * (2.0 / n).sqrt();
    assert!(
        (v - sigma * sigma).abs() < tol,
        "{what}: variance {v}, expected {} ± {tol}",
        sigma * sigma
    );
    let p = 0.682_689_492;
    let inside = x.iter().filter(|v| v.abs() < sigma).count() as f64 / n;
    let tol = 5.0 * (p * (1.0 - p) / n).sqrt();
    assert!(
        (inside - p).abs() < tol,
        "{what}: {inside} within ±σ, expected {p} ± {tol}"
    );
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let (ma, mb) = (mean(a), mean(b));
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    cov / (variance(a) * variance(b)).sqrt() / (a.len() - 1) as f64
}

#[test]
fn sensed_noise_has_the_stated_normal_statistics() {
    const N: usize = 100_000;
    let model = SensorModel {
        position_noise: 0.3,
        heading_noise: 0.05,
        speed_noise: 0.2,
        ..SensorModel::PERFECT
    };
    // Speed 5 is 25 σ above 0: the floor at 0 never acts.
    let truth = VehicleState::at(3.0, -4.0)
        .with_heading(1.0)
        .with_speed(5.0);
    let got: Vec<VehicleState> = draws(&model, &truth, N).into_iter().flatten().collect();
    assert_eq!(got.len(), N, "no dropout configured");
    let ex: Vec<f64> = got
        .iter()
        .map(|s| s.position.x - truth.position.x)
        .collect();
    let ey: Vec<f64> = got
        .iter()
        .map(|s| s.position.y - truth.position.y)
        .collect();
    let eh: Vec<f64> = got.iter().map(|s| s.heading - truth.heading).collect();
    let ev: Vec<f64> = got.iter().map(|s| s.speed - truth.speed).collect();
    assert_normal(&ex, 0.3, "x");
    assert_normal(&ey, 0.3, "y");
    assert_normal(&eh, 0.05, "heading");
    assert_normal(&ev, 0.2, "speed");
    // Independent components: sample correlations within 5/√N of 0.
    let tol = 5.0 / (N as f64).sqrt();
    for (a, b, what) in [
        (&ex, &ey, "x-y"),
        (&ex, &eh, "x-heading"),
        (&ey, &ev, "y-speed"),
        (&eh, &ev, "heading-speed"),
    ] {
        let r = correlation(a, b);
        assert!(r.abs() < tol, "{what}: correlation {r}");
    }
}

#[test]
fn sensed_speed_is_never_negative_and_sigma_scales_the_same_draws() {
    let slow = VehicleState::at(0.0, 0.0).with_speed(0.05);
    let wide = SensorModel {
        speed_noise: 1.0,
        ..SensorModel::PERFECT
    };
    let got = draws(&wide, &slow, 10_000);
    assert!(got.iter().flatten().all(|s| s.speed >= 0.0));
    assert!(
        got.iter().flatten().any(|s| s.speed == 0.0),
        "the floor acts"
    );
    // Common random numbers: with only the position σ set, the same position errors as with
    // every σ set, and twice the σ gives exactly twice the error.
    let truth = VehicleState::at(0.0, 0.0).with_heading(0.3);
    let one = SensorModel {
        position_noise: 0.25,
        ..SensorModel::PERFECT
    };
    let all = SensorModel {
        heading_noise: 0.1,
        speed_noise: 0.1,
        dropout: 0.0,
        ..one
    };
    let two = SensorModel {
        position_noise: 0.5,
        ..SensorModel::PERFECT
    };
    for ((a, b), c) in draws(&one, &truth, 1000)
        .iter()
        .zip(draws(&all, &truth, 1000))
        .zip(draws(&two, &truth, 1000))
    {
        let (a, b, c) = (a.unwrap(), b.unwrap(), c.unwrap());
        assert_eq!(bits(&a)[..2], bits(&b)[..2]);
        assert_eq!((2.0 * a.position.x).to_bits(), c.position.x.to_bits());
    }
}

#[test]
fn dropout_rate_matches_the_probability() {
    const N: usize = 100_000;
    let truth = VehicleState::at(1.0, 1.0);
    for p in [0.0, 0.05, 0.3, 0.9, 1.0] {
        let model = SensorModel {
            dropout: p,
            ..SensorModel::PERFECT
        };
        let dropped = draws(&model, &truth, N)
            .iter()
            .filter(|d| d.is_none())
            .count() as f64
            / N as f64;
        let tol = 5.0 * (p * (1.0 - p) / N as f64).sqrt();
        assert!((dropped - p).abs() <= tol, "p = {p}: dropped {dropped}");
        // What is kept is the true state (no noise configured).
        assert!(draws(&model, &truth, 100)
            .iter()
            .flatten()
            .all(|s| bits(s) == bits(&truth)));
    }
}

#[test]
fn latency_shows_the_true_states_exactly_k_steps_old() {
    for k in [1usize, 7] {
        let s = crossing(&format!("[sensing]\nlatency_steps = {k}\n"), None);
        let (_, calls, truth) = spy_run(&s, Box::new(Deconflict));
        let mut delayed = 0;
        for (step, calls) in calls.iter().enumerate() {
            let then = &truth[step.saturating_sub(k)];
            for (i, call) in calls.iter().enumerate() {
                assert_eq!(bits(&call.own), bits(&truth[step][i]), "own state exact");
                let expected: Vec<_> = (then.iter().enumerate())
                    .filter(|&(j, _)| j != i)
                    .map(|(_, s)| bits(s))
                    .collect();
                let got: Vec<_> = call.sensed.iter().map(bits).collect();
                assert_eq!(got, expected, "k = {k}, step {step}, vehicle {i}");
                delayed += usize::from(step >= k && then != &truth[step]);
            }
        }
        assert!(delayed > 1000, "the delay must be visible: {delayed}");
    }
}

/// Every call against the model's formula: the picture at step s shows the true states of
/// max(0, r − k), r = s − s mod P, within range there, each kept or dropped and perturbed by
/// `SensorModel::measure` for (seed, r, observer, observed).
fn check_against_formula(s: &Scenario) -> (usize, usize) {
    let (world, calls, truth) = spy_run(s, Box::new(Deconflict));
    let model = s.sensing;
    let ids: Vec<u32> = world.vehicles().iter().map(|v| v.id).collect();
    let (mut kept, mut dropped) = (0, 0);
    for (step, calls) in calls.iter().enumerate() {
        let r = step - step % model.period_steps as usize;
        let then = &truth[r.saturating_sub(model.latency_steps as usize)];
        for (i, call) in calls.iter().enumerate() {
            let mut expected = Vec::new();
            for (j, state) in then.iter().enumerate() {
                let in_range = s
                    .settings
                    .sensing_range
                    .is_none_or(|range| (state.position - then[i].position).length() < range);
                if j == i || !in_range {
                    continue;
                }
                match model.measure(s.seed, r, ids[i], ids[j], state) {
                    Some(m) => {
                        expected.push(bits(&m));
                        kept += 1;
                    }
                    None => dropped += 1,
                }
            }
            let got: Vec<_> = call.sensed.iter().map(bits).collect();
            assert_eq!(got, expected, "step {step}, vehicle {i}");
        }
    }
    (kept, dropped)
}

#[test]
fn held_pictures_latency_noise_and_dropout_follow_the_model_exactly() {
    let table = "[sensing]\nposition_noise = 0.2\nheading_noise = 0.05\nspeed_noise = 0.1\n\
                 latency_steps = 3\ndropout = 0.2\nperiod_steps = 5\n";
    for range in [None, Some(5.0)] {
        let s = crossing(table, range);
        let (kept, dropped) = check_against_formula(&s);
        let rate = dropped as f64 / (kept + dropped) as f64;
        // The pictures are held 5 steps: ~kept/5 independent draws; 5 σ of that many.
        let draws = (kept + dropped) as f64 / 5.0;
        assert!(
            (rate - 0.2).abs() < 5.0 * (0.16 / draws).sqrt(),
            "dropout rate {rate} over {draws} draws"
        );
    }
    // The hold itself: between refreshes the list does not change at all.
    let s = crossing("[sensing]\nperiod_steps = 4\n", Some(5.0));
    let (_, calls, truth) = spy_run(&s, Box::new(Deconflict));
    for step in 0..calls.len() {
        for i in 0..calls[step].len() {
            let r = step - step % 4;
            assert_eq!(calls[step][i].sensed, calls[r][i].sensed, "step {step}");
            let visible: Vec<_> = (0..truth[r].len())
                .filter(|&j| j != i && (truth[r][j].position - truth[r][i].position).length() < 5.0)
                .map(|j| bits(&truth[r][j]))
                .collect();
            let got: Vec<_> = calls[step][i].sensed.iter().map(bits).collect();
            assert_eq!(got, visible, "held picture at step {step}");
        }
    }
}

/// 100 vehicles 100 units apart (none in range of another), 1000 steps: 10⁵ navigation
/// errors per coordinate.
fn lonely(table: &str) -> (Vec<Vec<Call>>, Vec<Vec<VehicleState>>) {
    let vehicles: Vec<_> = (0..100)
        .map(|k| {
            let start = VehicleState::at(100.0 * f64::from(k % 10), 100.0 * f64::from(k / 10));
            vehicle(
                k,
                start.with_heading(0.1 * f64::from(k)),
                ConstantTurn { rate: 0.3 },
            )
        })
        .collect();
    let mut settings = paper_settings(9.99);
    settings.sensing_range = Some(2.0);
    let text = format!("[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n{table}");
    let model = Scenario::parse(&text, "m", &Registry::laws())
        .unwrap()
        .sensing;
    let calls = Arc::new(Mutex::new(Vec::new()));
    let spy = Spy {
        inner: Box::new(NoAvoidance),
        calls: calls.clone(),
    };
    let mut world = World::with_policy(settings, vehicles, Box::new(spy))
        .unwrap()
        .with_sensor(model, 3)
        .unwrap();
    let mut truth = Vec::new();
    world
        .run(|w| {
            truth.push(w.states().to_vec());
            Ok(())
        })
        .unwrap();
    let calls = calls.lock().unwrap();
    (calls.chunks(100).map(<[Call]>::to_vec).collect(), truth)
}

/// (x, y, heading) errors of the navigation estimate, per vehicle, in step order.
fn navigation_errors(calls: &[Vec<Call>], truth: &[Vec<VehicleState>]) -> Vec<[Vec<f64>; 3]> {
    (0..100)
        .map(|i| {
            let mut e = [Vec::new(), Vec::new(), Vec::new()];
            for (c, t) in calls.iter().zip(truth) {
                let (c, t) = (&c[i].own, &t[i]);
                assert_eq!(c.speed.to_bits(), t.speed.to_bits(), "speed is exact");
                e[0].push(c.position.x - t.position.x);
                e[1].push(c.position.y - t.position.y);
                e[2].push(c.heading - t.heading);
            }
            e
        })
        .collect()
}

#[test]
fn white_navigation_error_has_the_stated_statistics() {
    let (calls, truth) = lonely("[sensing]\nown_position_noise = 0.4\nown_heading_noise = 0.02\n");
    assert_eq!(calls.len(), 1000);
    let errors = navigation_errors(&calls, &truth);
    for (c, sigma, what) in [(0, 0.4, "x"), (1, 0.4, "y"), (2, 0.02, "heading")] {
        let all: Vec<f64> = errors.iter().flat_map(|e| e[c].iter().copied()).collect();
        assert_eq!(all.len(), 100_000);
        assert_normal(&all, sigma, what);
        // Independent from step to step: lag-1 correlation within 5/√N of 0.
        let (a, b): (Vec<f64>, Vec<f64>) = errors
            .iter()
            .flat_map(|e| e[c].windows(2).map(|w| (w[0], w[1])))
            .unzip();
        let r = correlation(&a, &b);
        assert!(r.abs() < 5.0 / (a.len() as f64).sqrt(), "{what}: lag-1 {r}");
    }
}

#[test]
fn correlated_navigation_error_is_a_gauss_markov_process() {
    let tau = 0.1;
    let (calls, truth) = lonely(&format!(
        "[sensing]\nown_position_noise = 0.4\nown_noise_correlation_time = {tau}\n"
    ));
    let a = (-0.01f64 / tau).exp();
    let errors = navigation_errors(&calls, &truth);
    let all: Vec<f64> = errors.iter().flat_map(|e| e[0].iter().copied()).collect();
    let n = all.len() as f64;
    // Stationary from the first step: variance σ², with the AR(1) estimator's spread
    // σ² √(2 (1 + a²) / ((1 − a²) N)).
    let v = variance(&all);
    let tol = 5.0 * 0.16 * (2.0 * (1.0 + a * a) / ((1.0 - a * a) * n)).sqrt();
    assert!((v - 0.16).abs() < tol, "variance {v} ± {tol}");
    // Lag-1 correlation a, within 5 √((1 − a²)/N).
    let (x, y): (Vec<f64>, Vec<f64>) = errors
        .iter()
        .flat_map(|e| e[0].windows(2).map(|w| (w[0], w[1])))
        .unzip();
    let r = correlation(&x, &y);
    let tol = 5.0 * ((1.0 - a * a) / x.len() as f64).sqrt();
    assert!((r - a).abs() < tol, "lag-1 {r}, expected {a} ± {tol}");
    // No heading noise configured: the heading is exact.
    assert!(errors.iter().all(|e| e[2].iter().all(|&h| h == 0.0)));
}

/// 1600 vehicles (several parallel work items) with every imperfection on.
fn noisy_crowd() -> Scenario {
    Scenario::parse(
        "duration = 0.3\nsensing_range = 10.0\nseed = 9\n\
         [desired]\nkind = \"constant\"\nrate = 0.1\n\
         [[generate]]\nkind = \"density\"\ncount = 1600\nneighbours = 10\nrange = 10.0\n\
         [sensing]\nposition_noise = 0.3\nheading_noise = 0.05\nspeed_noise = 0.1\n\
         latency_steps = 2\ndropout = 0.1\nperiod_steps = 3\n\
         own_position_noise = 0.1\nown_heading_noise = 0.01\nown_noise_correlation_time = 1.0\n",
        "noisy-crowd",
        &Registry::laws(),
    )
    .unwrap()
}

#[test]
fn imperfect_sensing_is_bit_identical_for_1_2_and_4_threads() {
    let s = noisy_crowd();
    let reference = trace(&mut s.world().unwrap());
    let mut perfect = s.clone();
    perfect.sensing = SensorModel::PERFECT;
    assert!(
        reference != trace(&mut perfect.world().unwrap()),
        "the model must change the run"
    );
    for threads in [1, 2, 4] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let got = pool.install(|| trace(&mut s.world().unwrap()));
        assert!(got == reference, "{threads} threads differ");
    }
}

#[test]
fn imperfect_sensing_survives_re_sorting_by_id() {
    let mut s = noisy_crowd();
    s.settings.dt = 1.0;
    s.settings.duration = 25.0;
    let run = |keep: bool| {
        let mut world = s.world().unwrap();
        world.keep_spatial_order(keep);
        let mut frames = Vec::new();
        let mut recording = Recording::new(&world, 5);
        world
            .run(|w| {
                recording.observe(w);
                frames.push(frame(w));
                Ok(())
            })
            .unwrap();
        (world.reorders(), frames)
    };
    let (none, stored) = run(false);
    let (some, sorted) = run(true);
    assert_eq!(none, 0);
    assert!(some >= 2, "{some} re-sorts");
    assert!(stored == sorted, "re-sorting changed a vehicle");
}

#[test]
fn bad_sensing_values_are_named_errors() {
    let cases = [
        ("position_noise = -0.1", "sensing.position_noise", "-0.1"),
        ("heading_noise = nan", "sensing.heading_noise", "NaN"),
        ("speed_noise = inf", "sensing.speed_noise", "inf"),
        ("dropout = 1.5", "sensing.dropout", "1.5"),
        ("dropout = -0.01", "sensing.dropout", "-0.01"),
        ("period_steps = 0", "sensing.period_steps", "0"),
        ("latency_steps = -1", "sensing.latency_steps", "-1"),
        (
            "latency_steps = 1000000",
            "sensing.latency_steps",
            "1000000",
        ),
        (
            "own_position_noise = -1.0",
            "sensing.own_position_noise",
            "-1",
        ),
        (
            "own_heading_noise = nan",
            "sensing.own_heading_noise",
            "NaN",
        ),
        (
            "own_noise_correlation_time = -2.0",
            "sensing.own_noise_correlation_time",
            "-2",
        ),
        ("range = 0.0", "sensing.range", "0"),
    ];
    for (line, field, value) in cases {
        let text = format!("[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n[sensing]\n{line}\n");
        let e = Scenario::parse(&text, "bad", &Registry::laws())
            .expect_err(line)
            .to_string();
        assert!(e.contains(field) && e.contains(value), "{line}: {e}");
    }
    let misspelt = "[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n[sensing]\nlatency = 2\n";
    let e = Scenario::parse(misspelt, "bad", &Registry::laws()).unwrap_err();
    assert!(e.to_string().contains("latency"), "{e}");
    let twice = "sensing_range = 5.0\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n\
                 [sensing]\nrange = 6.0\n";
    let e = Scenario::parse(twice, "bad", &Registry::laws()).unwrap_err();
    assert!(e.to_string().contains("sensing.range"), "{e}");
    // Validated on a world too, whoever builds the model.
    let bad = SensorModel {
        dropout: f64::NAN,
        ..SensorModel::PERFECT
    };
    let w = World::new(paper_settings(1.0), Vec::new()).unwrap();
    let e = w.with_sensor(bad, 0).unwrap_err().to_string();
    assert!(e.contains("sensing.dropout") && e.contains("NaN"), "{e}");
}

#[test]
fn sensing_range_inside_the_table_is_the_top_level_key() {
    let a = crossing("[sensing]\nrange = 5.0\n", None);
    let b = crossing("", Some(5.0));
    assert_eq!(a, b);
}

#[test]
fn collisions_and_separation_are_measured_on_the_true_states() {
    // Blind vehicles (every neighbour dropped) fly their desired paths exactly as with no
    // avoidance; the metrics see the true encounters.
    let s = crossing("[sensing]\ndropout = 1.0\n", None);
    let mut blind = s.world().unwrap();
    let mut none = s.clone();
    none.sensing = SensorModel::PERFECT;
    none.set_method(Registry::laws().get("none", "policy").unwrap())
        .unwrap();
    let mut reference = none.world().unwrap();
    let states = |w: &mut World| {
        let mut out = Vec::new();
        w.run(|w| {
            out.push(w.states().iter().map(bits).collect::<Vec<_>>());
            Ok(())
        })
        .unwrap();
        out
    };
    assert!(states(&mut blind) == states(&mut reference));
    assert_eq!(
        blind.metrics().min_separation(),
        reference.metrics().min_separation()
    );
    assert_eq!(
        blind.metrics().collisions(),
        reference.metrics().collisions()
    );
}
