//! Issue 11 defect 6 and issue 15: every method a campaign flies is a `policy` of a scenario
//! file, and `compare --print-scenario N` prints a file that `deconflict run` flies to the
//! campaign's metrics — for every method of the smoke preset, `orca-margin` and the eq. (42)
//! variant `deconflict-asym` included.

use super::*;

/// metrics.json's `key` as written, parsed with the standard library's exact parser
/// (serde_json's default float parser may be one ulp off).
fn exact(json: &str, key: &str) -> Option<f64> {
    let key = format!("\"{key}\": ");
    let start = json.find(&key)? + key.len();
    let text = &json[start..];
    let end = text.find([',', '\n'])?;
    text[..end].trim().parse().ok()
}

/// The per-vehicle `field` of metrics.json for the vehicles `keep` selects, as the campaign
/// averages them (in id order, sum / count).
fn mean_of(metrics: &serde_json::Value, field: &str, keep: &[bool]) -> Option<f64> {
    let vehicles = metrics["vehicles"].as_array()?;
    let (sum, count) = vehicles
        .iter()
        .zip(keep)
        .filter(|(_, &k)| k)
        .map(|(v, _)| v[field].as_f64().unwrap())
        .fold((0.0, 0usize), |(s, c), v| (s + v, c + 1));
    (count > 0).then(|| sum / count as f64)
}

#[test]
fn printed_scenarios_replay_every_smoke_method() {
    let dir = TempDir::new().unwrap();
    let out = dir.path().join("smoke");
    assert_success(&deconflict(&[
        "compare",
        "--preset",
        "smoke",
        "--no-plots",
        "--out",
        s(&out),
    ]));
    let rows = deconflict_eval::read_results(&out.join("results.csv")).unwrap();
    let campaign = deconflict_eval::Campaign::preset("smoke").unwrap();
    let methods: Vec<&str> = campaign.methods.iter().map(|m| m.name.as_str()).collect();
    for name in ["orca-margin", "deconflict-asym"] {
        assert!(methods.contains(&name), "{methods:?}");
    }
    // Every method on the first scenario of every family (one (n, seed) each).
    let mut families_seen = Vec::new();
    let mut checked = 0;
    for row in &rows {
        let key = (row.family.clone(), row.method.clone());
        if families_seen.contains(&key) {
            continue;
        }
        families_seen.push(key);
        let printed = deconflict(&[
            "compare",
            "--preset",
            "smoke",
            "--out",
            s(&out),
            "--print-scenario",
            &row.run.to_string(),
        ]);
        assert_success(&printed);
        let text = stdout(&printed);
        let file = dir.path().join(format!("run{}.toml", row.run));
        fs::write(&file, &text).unwrap();
        let run_dir = dir.path().join(format!("run{}", row.run));
        let o = deconflict(&["run", s(&file), "--out", s(&run_dir), "--no-plots"]);
        assert_success(&o);
        let json = fs::read_to_string(run_dir.join("metrics.json")).unwrap();
        let m: serde_json::Value = serde_json::from_str(&json).unwrap();
        let what = format!("run {} ({} on {})\n{text}", row.run, row.method, row.family);
        assert_eq!(m["steps"].as_u64(), Some(row.steps as u64), "{what}");
        let cooperative: Vec<bool> =
            deconflict_sim::Scenario::load(&file, &deconflict_eval::registry())
                .unwrap()
                .vehicles()
                .unwrap()
                .iter()
                .map(|v| v.cooperative)
                .collect();
        assert_eq!(
            cooperative.iter().filter(|&&c| c).count(),
            row.cooperative,
            "{what}"
        );
        if row.cooperative == cooperative.len() {
            // Pair metrics: a mixed run counts only pairs with a cooperative vehicle.
            assert_eq!(
                m["collision_pair_count"].as_u64(),
                Some(row.collision_pairs as u64),
                "{what}"
            );
            assert_eq!(exact(&json, "min_separation"), row.min_separation, "{what}");
            assert_eq!(
                m["min_separation_time"].as_f64(),
                row.min_separation_time,
                "{what}"
            );
            assert_eq!(
                m["first_conflict_free_time"].as_f64(),
                row.time_conflict_free,
                "{what}"
            );
            assert_eq!(
                exact(&json, "time_in_collision"),
                Some(row.time_in_collision),
                "{what}"
            );
        }
        for (field, campaign_value) in [
            ("control_effort", row.effort_mean),
            ("deviation", row.deviation_mean),
            ("sign_changes_per_second", row.chattering_mean),
        ] {
            assert_eq!(
                mean_of(&m, field, &cooperative),
                Some(campaign_value),
                "{field}: {what}"
            );
        }
        checked += 1;
    }
    assert_eq!(checked, campaign.methods.len() * campaign.families.len());
}

/// A scenario file names any method of the registry and sets its options; a misspelt option
/// or one the method does not take is a one-line error naming the key and the known ones.
#[test]
fn scenario_files_name_every_method_and_its_options() {
    let dir = TempDir::new().unwrap();
    let base = "duration = 1.0\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n\
                [[vehicles]]\nx = 10.0\ny = 0.0\nheading = 3.14159\n";
    for (policy, options) in [
        ("orca-margin", "[options]\nmargin = 0.2\ntime_horizon = 8\n"),
        ("deconflict-asym", "[options]\nright_fraction = 0.25\n"),
        ("cbf", "[options]\ngamma = 2.0\n"),
        ("orca", ""),
    ] {
        let file = dir.path().join(format!("{policy}.toml"));
        fs::write(&file, format!("policy = \"{policy}\"\n{base}{options}")).unwrap();
        let run = dir.path().join(policy);
        let o = deconflict(&["run", s(&file), "--out", s(&run), "--no-plots"]);
        assert_success(&o);
        let m: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(run.join("metrics.json")).unwrap()).unwrap();
        assert_eq!(m["policy"], policy);
    }
    for (text, expected) in [
        (
            "policy = \"orca-margin\"\n[options]\nmargn = 0.2\n",
            "options.margn: unknown option of policy \"orca-margin\" (expected one of \"time_horizon\", \"heading_gain\", \"margin\")",
        ),
        (
            "policy = \"bands\"\n[options]\nmargin = 0.2\n",
            "options.margin: policy \"bands\" takes no options",
        ),
        (
            "policy = \"deconflict-asym\"\n[options]\nright_fraction = 2.0\n",
            "options.right_fraction: 2 must be a number in [0, 1]",
        ),
        (
            "policy = \"rvo\"\n",
            "unknown policy \"rvo\" (expected one of \"deconflict\", \"deconflict-live\", \"none\", \"deconflict-asym\", \"orca\", \"orca-margin\", \"cbf\", \"bands\")",
        ),
    ] {
        let file = dir.path().join("bad.toml");
        let (policy, options) = text.split_once('\n').unwrap();
        fs::write(&file, format!("{policy}\n{base}{options}")).unwrap();
        let bad = dir.path().join("bad");
        let o = deconflict(&["run", s(&file), "--out", s(&bad)]);
        assert!(!o.status.success(), "{text}");
        let err = stderr(&o);
        assert!(err.contains(expected), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(!bad.exists());
    }
    // --policy on the command line: every registry name, and the scenario's options must
    // fit the method chosen.
    let file = dir.path().join("orca-margin.toml");
    let o = deconflict(&[
        "run",
        s(&file),
        "--policy",
        "bands",
        "--out",
        s(&dir.path().join("x")),
    ]);
    assert!(!o.status.success());
    assert!(
        stderr(&o)
            .contains("--policy bands: invalid options.margin: policy \"bands\" takes no options"),
        "{}",
        stderr(&o)
    );
    let o = deconflict(&[
        "run",
        s(&dir.path().join("orca.toml")),
        "--policy",
        "deconflict-asym",
        "--no-plots",
        "--out",
        s(&dir.path().join("y")),
    ]);
    assert_success(&o);
}
