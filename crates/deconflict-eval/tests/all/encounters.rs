//! Encounter campaigns: the small version of the 10⁶-encounter runs (docs/guarantees.md),
//! determinism across thread counts, sharding, merging and resume, and the exact
//! Clopper–Pearson bound against a direct binomial sum.

use std::fs;
use std::path::Path;

use deconflict_eval::{
    clopper_pearson_upper, merge_encounters, run_encounters, EncounterSpec, EncounterSummary,
    Shard, Speeds, Theorem, BLOCKS_FILE, ENCOUNTERS_FILE, LOSSES_FILE,
};

fn run(spec: &EncounterSpec, dir: &Path, shard: Option<Shard>, threads: usize) -> EncounterSummary {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| run_encounters(spec, dir, shard, &|_, _| {}))
        .unwrap()
        .summary
}

fn bytes(dir: &Path) -> Vec<Vec<u8>> {
    [ENCOUNTERS_FILE, BLOCKS_FILE, LOSSES_FILE]
        .iter()
        .map(|f| fs::read(dir.join(f)).unwrap())
        .collect()
}

/// 10³ encounters per theorem at the default Δt = 0.01 s: no loss of separation, every start
/// accepted by the monitor, and the loss-rate bound 1 − 0.05^(1/N).
#[test]
fn a_thousand_encounters_per_theorem_lose_no_separation_at_the_default_dt() {
    for theorem in [Theorem::One, Theorem::Two] {
        let dir = tempfile::tempdir().unwrap();
        let spec = EncounterSpec {
            theorem,
            count: 1000,
            ..EncounterSpec::default()
        };
        let s = run(&spec, dir.path(), None, 2);
        assert_eq!(s.count, 1000);
        assert_eq!(s.losses, 0, "{theorem:?}: {}", s.text());
        assert_eq!(s.premise_rejected, 0, "{theorem:?}: {}", s.text());
        assert!(s.min_separation >= 2.0, "{}", s.min_separation);
        assert_eq!(s.loss_rate_upper_95, 1.0 - 0.05f64.powf(1e-3));
        if theorem == Theorem::Two {
            // The draw puts (nearly) every encounter in conflict, within d_min + 2 d_sep.
            assert!(s.started_in_conflict >= 990, "{}", s.started_in_conflict);
        }
        let json: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(dir.path().join(ENCOUNTERS_FILE)).unwrap())
                .unwrap();
        for key in ["count", "losses", "loss_rate_upper_95"] {
            assert!(json.get(key).is_some(), "encounters.json lacks {key}");
        }
    }
}

/// The detector can fail: far above the discrete-time bound (Δt = 0.5 s against 0.025 s)
/// the same draws lose separation, the monitor says so (Δt outside the bound), and no loss
/// is charged to a premise the monitor accepted.
#[test]
fn a_coarse_dt_loses_separation_outside_the_monitors_premises() {
    let dir = tempfile::tempdir().unwrap();
    let spec = EncounterSpec {
        theorem: Theorem::Two,
        count: 1000,
        dt: 0.5,
        ..EncounterSpec::default()
    };
    let s = run(&spec, dir.path(), None, 2);
    assert!(s.losses > 0, "{}", s.text());
    assert_eq!(s.premise_rejected, 1000);
    assert_eq!(s.losses_premise_at_start, 0);
    let losses = fs::read_to_string(dir.path().join(LOSSES_FILE)).unwrap();
    assert_eq!(losses.lines().count() as u64, s.losses + 1);
}

/// Unequal speeds are outside both theorems: the monitor rejects the starts.
#[test]
fn unequal_speeds_are_a_class_outside_the_theorems() {
    let dir = tempfile::tempdir().unwrap();
    let spec = EncounterSpec {
        theorem: Theorem::Two,
        speeds: Speeds::Unequal,
        count: 200,
        ..EncounterSpec::default()
    };
    let s = run(&spec, dir.path(), None, 1);
    assert_eq!(s.count, 200);
    assert!(s.premise_rejected >= 190, "{}", s.text());
}

/// Same bytes on 1 and 2 threads; two shards merged give the unsharded bytes; a directory
/// that lost its last block row is resumed to the same bytes.
#[test]
fn threads_shards_merge_and_resume_give_the_same_bytes() {
    let spec = EncounterSpec {
        theorem: Theorem::One,
        count: 2500,
        dt: 0.05,
        ..EncounterSpec::default()
    };
    let (one, two) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    run(&spec, one.path(), None, 1);
    run(&spec, two.path(), None, 2);
    assert_eq!(bytes(one.path()), bytes(two.path()));

    let (a, b, merged) = (
        tempfile::tempdir().unwrap(),
        tempfile::tempdir().unwrap(),
        tempfile::tempdir().unwrap(),
    );
    let s1 = run(&spec, a.path(), Some("1/2".parse().unwrap()), 2);
    let s2 = run(&spec, b.path(), Some("2/2".parse().unwrap()), 2);
    // Blocks 0 and 2 (1000 + 500 encounters) in shard 1/2, block 1 in 2/2.
    assert_eq!((s1.count, s2.count), (1500, 1000));
    let m = merge_encounters(&[a.path().into(), b.path().into()], merged.path()).unwrap();
    assert_eq!(m.count, 2500);
    assert_eq!(bytes(merged.path()), bytes(one.path()));

    // Resume: drop the last block (and leave a half-written line behind).
    let blocks = fs::read_to_string(two.path().join(BLOCKS_FILE)).unwrap();
    let kept: Vec<&str> = blocks.lines().collect();
    let mut text = kept[..kept.len() - 1].join("\n");
    text.push_str("\n2,100");
    fs::write(two.path().join(BLOCKS_FILE), text).unwrap();
    fs::remove_file(two.path().join(ENCOUNTERS_FILE)).unwrap();
    run(&spec, two.path(), None, 2);
    assert_eq!(bytes(two.path()), bytes(one.path()));

    // Another campaign in the same directory is refused, naming the file.
    let other = EncounterSpec { seed: 2, ..spec };
    let e = run_encounters(&other, one.path(), None, &|_, _| {}).unwrap_err();
    assert!(e.to_string().contains("config.json"), "{e}");
}

/// P(X ≤ k; n, p) by a direct sum of the binomial pmf (binomial coefficients by products),
/// independent of the crate's log-space recurrence.
fn binomial_cdf(k: u64, n: u64, p: f64) -> f64 {
    (0..=k)
        .map(|i| {
            let mut c = 1.0;
            for m in 0..i {
                c *= (n - m) as f64 / (m + 1) as f64;
            }
            c * p.powi(i as i32) * (1.0 - p).powi((n - i) as i32)
        })
        .sum()
}

/// The bound is the p at which P(X ≤ k) = 0.05 (to 1e-9), k = 0 has the closed form, and it
/// decreases with n and increases with k.
#[test]
fn clopper_pearson_upper_bound_solves_the_binomial_tail() {
    for (k, n) in [(1, 10), (3, 20), (5, 100), (10, 1000), (0, 1_000_000)] {
        let p = clopper_pearson_upper(k, n, 0.05);
        assert!(
            (binomial_cdf(k, n, p) - 0.05).abs() < 1e-9,
            "k {k} n {n}: {p}"
        );
    }
    // 1 − 0.05^(1/N) ≈ 3/N: 2.996e-6 at N = 10⁶.
    let zero = clopper_pearson_upper(0, 1_000_000, 0.05);
    assert!((zero - 2.995_728e-6).abs() < 1e-11, "{zero}");
    assert!(clopper_pearson_upper(3, 100, 0.05) < clopper_pearson_upper(3, 50, 0.05));
    assert!(clopper_pearson_upper(4, 100, 0.05) > clopper_pearson_upper(3, 100, 0.05));
    assert_eq!(clopper_pearson_upper(7, 7, 0.05), 1.0);
}
