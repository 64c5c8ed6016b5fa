//! The one integration-test binary of the CLI crate: drives the real `deconflict` binary.
//!
//! Every test works in its own temporary directory; none depends on the current directory.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use tempfile::TempDir;

const HEADER: &str = "t,id,x,y,heading,u,u_desired,gamma_plus,gamma_minus,in_conflict";

fn deconflict(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_deconflict"))
        .args(args)
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

fn scenario(name: &str) -> String {
    scenarios_dir().join(name).to_string_lossy().into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 temp path")
}

fn assert_success(o: &Output) {
    assert!(
        o.status.success(),
        "exit {:?}\nstdout:\n{}\nstderr:\n{}",
        o.status,
        stdout(o),
        stderr(o)
    );
}

mod bad_input_table;
mod guarantees;
mod help;
mod interruption;
mod printed_scenarios;
mod progress;
mod replay;

mod run {
    use super::*;

    fn check_outputs(dir: &Path, figures: bool) {
        let csv = fs::read_to_string(dir.join("trajectory.csv")).unwrap();
        let mut lines = csv.lines();
        assert_eq!(lines.next(), Some(HEADER));
        let first = lines.next().expect("at least one row");
        let cols: Vec<&str> = first.split(',').collect();
        assert_eq!(cols.len(), 10, "{first}");
        assert_eq!(cols[0], "0");
        assert!(cols[9] == "true" || cols[9] == "false", "{first}");

        let json: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(dir.join("metrics.json")).unwrap()).unwrap();
        for key in [
            "min_separation",
            "collisions",
            "first_conflict_free_time",
            "relapses",
            "vehicles",
            "steps",
            "dt",
            "duration",
            "policy",
            "n",
        ] {
            assert!(json.get(key).is_some(), "metrics.json lacks {key}");
        }
        let n = json["n"].as_u64().unwrap() as usize;
        assert_eq!(json["vehicles"].as_array().unwrap().len(), n);
        let steps = json["steps"].as_u64().unwrap() as usize;
        assert_eq!(csv.lines().count(), 1 + n * (steps + 1));
        for f in [
            "trajectories.svg",
            "trajectories.png",
            "controls.svg",
            "controls.png",
        ] {
            assert_eq!(dir.join(f).exists(), figures, "{f}");
        }
        let leftovers: Vec<_> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".tmp"))
            .collect();
        assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    }

    #[test]
    fn every_scenario_file_runs_and_writes_all_outputs() {
        let tmp = TempDir::new().unwrap();
        let mut files: Vec<PathBuf> = fs::read_dir(scenarios_dir())
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .collect();
        files.sort();
        assert!(files.len() >= 2, "no scenarios found");
        for file in files {
            let out = tmp.path().join(file.file_stem().unwrap());
            let o = deconflict(&["run", s(&file), "--out", s(&out)]);
            assert_success(&o);
            assert!(stdout(&o).contains("min separation"), "{}", stdout(&o));
            check_outputs(&out, true);
        }
    }

    #[test]
    fn record_every_thins_the_csv_but_not_the_metrics() {
        let tmp = TempDir::new().unwrap();
        let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
        let file = scenario("paper_symmetric.toml");
        assert_success(&deconflict(&["run", &file, "--out", s(&a), "--no-plots"]));
        assert_success(&deconflict(&[
            "run",
            &file,
            "--out",
            s(&b),
            "--no-plots",
            "--record-every",
            "10",
        ]));
        let rows = |d: &Path| {
            fs::read_to_string(d.join("trajectory.csv"))
                .unwrap()
                .lines()
                .count()
        };
        assert_eq!(rows(&a), 1 + 6 * 2001);
        assert_eq!(rows(&b), 1 + 6 * 201);
        assert_eq!(
            fs::read(a.join("metrics.json")).unwrap(),
            fs::read(b.join("metrics.json")).unwrap()
        );
        assert!(!b.join("trajectories.png").exists());
    }

    #[test]
    fn flags_override_the_scenario() {
        let tmp = TempDir::new().unwrap();
        let out = tmp.path().join("o");
        let o = deconflict(&[
            "run",
            &scenario("paper_symmetric.toml"),
            "--out",
            s(&out),
            "--duration",
            "2",
            "--dt",
            "0.02",
            "--sensing-range",
            "30",
            "--dsep",
            "2.5",
            "--no-plots",
        ]);
        assert_success(&o);
        let json: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
        assert_eq!(json["steps"], 100);
        assert_eq!(json["dt"], 0.02);
        assert_eq!(json["sensing_range"], 30.0);
        assert_eq!(json["params"]["d_sep"], 2.5);
    }

    #[test]
    fn a_snapshot_runs_with_the_paper_defaults() {
        let tmp = TempDir::new().unwrap();
        let csv = tmp.path().join("s.csv");
        fs::write(
            &csv,
            "id,x,y,heading,speed,u_desired\n3,0,0,0,1,\n7,10,0,3.141592653589793,1,0.1\n",
        )
        .unwrap();
        let out = tmp.path().join("o");
        let o = deconflict(&["run", "--initial", s(&csv), "--out", s(&out)]);
        assert_success(&o);
        check_outputs(&out, true);
        let json: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
        assert_eq!(json["duration"], 20.0);
        assert_eq!(json["dt"], 0.01);
        assert_eq!(json["params"]["d_sep"], 2.0);
        assert_eq!(json["params"]["u_max"], 1.0);
        assert_eq!(json["params"]["epsilon"], 0.1);
        assert_eq!(json["collisions"], 0);
        let csv = fs::read_to_string(out.join("trajectory.csv")).unwrap();
        assert!(csv.lines().nth(2).unwrap().starts_with("0,7,10,0,"));
    }

    #[test]
    fn vehicles_starting_at_the_same_point_warn_and_run() {
        let tmp = TempDir::new().unwrap();
        let csv = tmp.path().join("same.csv");
        fs::write(
            &csv,
            "id,x,y,heading,speed\n0,1,1,0,1\n1,1,1,3.141592653589793,1\n",
        )
        .unwrap();
        let out = tmp.path().join("o");
        let o = deconflict(&[
            "run",
            "--initial",
            s(&csv),
            "--out",
            s(&out),
            "--duration",
            "3",
        ]);
        assert_success(&o);
        let err = stderr(&o);
        assert!(err.starts_with("warning: "), "{err}");
        assert!(err.contains("closer than their separation"), "{err}");
        assert!(out.join("trajectory.csv").exists());
    }

    #[test]
    fn figures_are_skipped_for_more_than_200_vehicles() {
        let tmp = TempDir::new().unwrap();
        let file = tmp.path().join("big.toml");
        fs::write(
            &file,
            "duration = 0.05\n[desired]\nkind = \"constant\"\n\
             [[generate]]\nkind = \"density\"\ncount = 201\n",
        )
        .unwrap();
        let out = tmp.path().join("o");
        let o = deconflict(&["run", s(&file), "--out", s(&out)]);
        assert_success(&o);
        assert!(stdout(&o).contains("figures skipped"), "{}", stdout(&o));
        check_outputs(&out, false);
    }
}

mod determinism {
    use super::*;

    fn run(out: &Path, extra: &[&str]) -> (Vec<u8>, Vec<u8>) {
        let file = scenario("paper_random.toml");
        let mut args = vec!["run", &file, "--out", s(out), "--no-plots"];
        args.extend_from_slice(extra);
        assert_success(&deconflict(&args));
        (
            fs::read(out.join("trajectory.csv")).unwrap(),
            fs::read(out.join("metrics.json")).unwrap(),
        )
    }

    #[test]
    fn same_input_gives_identical_bytes() {
        let tmp = TempDir::new().unwrap();
        let a = run(&tmp.path().join("a"), &[]);
        let b = run(&tmp.path().join("b"), &[]);
        assert!(a.0 == b.0, "trajectory.csv differs between two runs");
        assert!(a.1 == b.1, "metrics.json differs between two runs");
    }

    #[test]
    fn thread_count_does_not_change_the_bytes() {
        let tmp = TempDir::new().unwrap();
        let one = run(&tmp.path().join("one"), &["--threads", "1"]);
        let two = run(&tmp.path().join("two"), &["--threads", "2"]);
        assert!(one.0 == two.0, "trajectory.csv differs: 1 vs 2 threads");
        assert!(one.1 == two.1, "metrics.json differs: 1 vs 2 threads");
    }

    #[test]
    fn thread_count_does_not_change_the_bytes_of_a_parallel_run() {
        // More vehicles than one work chunk of the world (512), so the steps really are split
        // across threads.
        let tmp = TempDir::new().unwrap();
        let file = tmp.path().join("crowd.toml");
        fs::write(
            &file,
            "duration = 0.5\nsensing_range = 10.0\nseed = 3\n\
             [[generate]]\nkind = \"density\"\ncount = 1500\n",
        )
        .unwrap();
        let bytes = |threads: &str| {
            let out = tmp.path().join(threads);
            let o = deconflict(&["run", s(&file), "--out", s(&out), "--threads", threads]);
            assert_success(&o);
            assert!(stdout(&o).contains("figures skipped"));
            (
                fs::read(out.join("trajectory.csv")).unwrap(),
                fs::read(out.join("metrics.json")).unwrap(),
            )
        };
        let (one, two) = (bytes("1"), bytes("2"));
        assert!(one.0 == two.0, "trajectory.csv differs: 1 vs 2 threads");
        assert!(one.1 == two.1, "metrics.json differs: 1 vs 2 threads");
    }
}

mod bad_input {
    use super::*;

    /// Runs with `args` (`{out}` replaced by a fresh output path) and checks the contract:
    /// non-zero exit, one `error:` line naming every `needles` item, no panic, no output.
    fn rejects(args: &[&str], needles: &[&str]) {
        let tmp = TempDir::new().unwrap();
        let out = tmp.path().join("out");
        let args: Vec<&str> = args
            .iter()
            .map(|a| if *a == "{out}" { s(&out) } else { a })
            .collect();
        let o = deconflict(&args);
        let err = stderr(&o);
        assert!(!o.status.success(), "accepted {args:?}");
        assert!(err.starts_with("error: "), "{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "not one line: {err}");
        assert!(!err.contains("panicked"), "{err}");
        for n in needles {
            assert!(err.contains(n), "{err:?} does not mention {n:?}");
        }
        assert!(!out.exists(), "output written for {args:?}");
    }

    fn snapshot(dir: &TempDir, name: &str, text: &str) -> String {
        let p = dir.path().join(name);
        fs::write(&p, text).unwrap();
        p.to_string_lossy().into_owned()
    }

    fn rejects_snapshot(text: &str, needles: &[&str]) {
        let tmp = TempDir::new().unwrap();
        let file = snapshot(&tmp, "states.csv", text);
        let mut with_file = vec!["states.csv"];
        with_file.extend_from_slice(needles);
        rejects(&["run", "--initial", &file, "--out", "{out}"], &with_file);
        rejects(&["bands", &file], &with_file);
    }

    #[test]
    fn snapshot_with_nan() {
        rejects_snapshot(
            "id,x,y,heading,speed\n0,0,0,0,1\n1,nan,0,3,1\n",
            &["line 3", "x", "not finite"],
        );
    }

    #[test]
    fn snapshot_with_infinity() {
        rejects_snapshot(
            "id,x,y,heading,speed\n0,0,0,0,1\n1,5,0,inf,1\n",
            &["line 3", "heading", "not finite"],
        );
    }

    #[test]
    fn snapshot_missing_a_column() {
        rejects_snapshot(
            "id,x,y,heading\n0,0,0,0\n",
            &["line 1", "missing column", "speed"],
        );
    }

    #[test]
    fn snapshot_with_an_unknown_column() {
        rejects_snapshot(
            "id,x,y,heading,speed,colour\n0,0,0,0,1,red\n",
            &["line 1", "unknown column", "colour"],
        );
    }

    #[test]
    fn snapshot_with_a_duplicate_id() {
        rejects_snapshot(
            "id,x,y,heading,speed\n4,0,0,0,1\n4,5,0,3,1\n",
            &["line 3", "id", "duplicate"],
        );
    }

    fn rejects_scenario(text: &str, needles: &[&str]) {
        let tmp = TempDir::new().unwrap();
        let file = snapshot(&tmp, "bad.toml", text);
        let mut with_file = vec!["bad.toml"];
        with_file.extend_from_slice(needles);
        rejects(&["run", &file, "--out", "{out}"], &with_file);
    }

    const GENERATE: &str = "[[generate]]\nkind = \"head_on\"\nseparation = 4.0\n";

    #[test]
    fn scenario_with_a_misspelt_key() {
        rejects_scenario(
            &format!("duration = 5.0\n[params]\nd_sepp = 2.0\n{GENERATE}"),
            &["line 3", "d_sepp"],
        );
    }

    #[test]
    fn scenario_with_nan() {
        rejects_scenario(
            &format!("duration = nan\n{GENERATE}"),
            &["line 1", "duration"],
        );
    }

    #[test]
    fn scenario_with_non_positive_d_sep() {
        rejects_scenario(
            &format!("[params]\nd_sep = 0.0\n{GENERATE}"),
            &["line 2", "d_sep"],
        );
        rejects_scenario(
            &format!("[params]\nd_sep = -2.0\n{GENERATE}"),
            &["line 2", "d_sep"],
        );
    }

    #[test]
    fn scenario_with_non_positive_dt() {
        rejects_scenario(&format!("dt = 0.0\n{GENERATE}"), &["line 1", "dt"]);
        rejects_scenario(&format!("dt = -0.01\n{GENERATE}"), &["line 1", "dt"]);
    }

    #[test]
    fn missing_files() {
        rejects(
            &["run", "no-such-file.toml", "--out", "{out}"],
            &["no-such-file.toml"],
        );
        rejects(
            &["run", "--initial", "no-such.csv", "--out", "{out}"],
            &["no-such.csv"],
        );
    }

    #[test]
    fn bad_flags() {
        let file = scenario("head_on.toml");
        for (flag, value) in [
            ("--dt", "nan"),
            ("--dt", "0"),
            ("--dt", "-1"),
            ("--duration", "inf"),
            ("--duration", "-1"),
            ("--dsep", "0"),
            ("--dsep", "-2"),
            ("--umax", "NaN"),
            ("--eps", "0"),
            ("--sensing-range", "0"),
            ("--threads", "0"),
            ("--record-every", "0"),
        ] {
            rejects(&["run", &file, "--out", "{out}", flag, value], &[flag]);
        }
        rejects(&["run", "--out", "{out}"], &["SCENARIO.toml"]);
    }

    #[test]
    fn sensing_flags_set_the_model_and_bad_values_name_the_flag() {
        let tmp = TempDir::new().unwrap();
        let file = scenario("head_on.toml");
        let run = |dir: &str, extra: &[&str]| {
            let out = tmp.path().join(dir);
            let mut args = vec![
                "run",
                &file,
                "--out",
                s(&out),
                "--duration",
                "3",
                "--no-plots",
            ];
            args.extend_from_slice(extra);
            assert_success(&deconflict(&args));
            (
                fs::read_to_string(out.join("metrics.json")).unwrap(),
                fs::read(out.join("trajectory.csv")).unwrap(),
            )
        };
        let (plain, plain_csv) = run("plain", &[]);
        let (zero, zero_csv) = run("zero", &["--position-noise", "0", "--latency-steps", "0"]);
        assert_eq!(plain, zero, "zero flags change nothing");
        assert_eq!(plain_csv, zero_csv);
        let (noisy, noisy_csv) = run(
            "noisy",
            &[
                "--position-noise",
                "0.2",
                "--heading-noise",
                "0.05",
                "--speed-noise",
                "0.1",
                "--latency-steps",
                "4",
                "--dropout",
                "0.25",
                "--period-steps",
                "3",
                "--own-position-noise",
                "0.1",
                "--own-heading-noise",
                "0.01",
                "--own-noise-correlation-time",
                "1.5",
            ],
        );
        assert_ne!(plain_csv, noisy_csv);
        let json: serde_json::Value = serde_json::from_str(&noisy).unwrap();
        let m = &json["sensing"];
        assert_eq!(m["position_noise"], 0.2);
        assert_eq!(m["latency_steps"], 4);
        assert_eq!(m["dropout"], 0.25);
        assert_eq!(m["period_steps"], 3);
        assert_eq!(m["own_noise_correlation_time"], 1.5);
        assert!(!plain.contains("\"sensing\""));
        for (flag, value) in [
            ("--position-noise", "-0.1"),
            ("--heading-noise", "inf"),
            ("--dropout", "1.5"),
            ("--period-steps", "0"),
            ("--latency-steps", "-2"),
            ("--own-noise-correlation-time", "-1"),
        ] {
            rejects(
                &["run", &file, "--out", "{out}", flag, value],
                &[flag, value],
            );
        }
    }
}

mod bands {
    use super::*;

    fn bands(text: &str) -> Vec<Vec<String>> {
        let tmp = TempDir::new().unwrap();
        let file = tmp.path().join("s.csv");
        fs::write(&file, text).unwrap();
        let o = deconflict(&["bands", s(&file)]);
        assert_success(&o);
        let out = stdout(&o);
        let mut lines = out.lines();
        assert_eq!(
            lines.next(),
            Some("id,in_conflict,gamma_plus,gamma_minus,u,bands")
        );
        lines
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect()
    }

    fn arcs(field: &str) -> Vec<(f64, f64)> {
        if field.is_empty() {
            return Vec::new();
        }
        field
            .split(';')
            .map(|p| {
                let (lo, hi) = p.split_once(':').expect("lo:hi");
                (lo.parse().unwrap(), hi.parse().unwrap())
            })
            .collect()
    }

    #[test]
    fn head_on_band_matches_the_closed_form() {
        // Two vehicles head-on 10 apart, d_sep 2: the own cone is (−2α, 2α), α = asin(0.2).
        let rows = bands("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n");
        assert_eq!(rows.len(), 2);
        let alpha = 0.2f64.asin();
        let tau = std::f64::consts::TAU;
        assert_eq!(rows[0][0], "0");
        assert_eq!(rows[0][1], "true");
        let a = arcs(&rows[0][5]);
        assert_eq!(a.len(), 1, "{:?}", rows[0]);
        assert!((a[0].0 - (tau - 2.0 * alpha)).abs() < 1e-12, "{a:?}");
        assert!((a[0].1 - (tau + 2.0 * alpha)).abs() < 1e-12, "{a:?}");
        // In conflict: γ⁺ = −2α (the turn out of the cone), and F turns at u_max.
        let gamma_plus: f64 = rows[0][2].parse().unwrap();
        assert!((gamma_plus + 2.0 * alpha).abs() < 1e-12, "{gamma_plus}");
        assert_eq!(rows[0][4], "1");
        // The other vehicle's band is the same cone about its own heading π.
        let b = arcs(&rows[1][5]);
        let pi = std::f64::consts::PI;
        assert!((b[0].0 - (pi - 2.0 * alpha)).abs() < 1e-12, "{b:?}");
        assert!((b[0].1 - (pi + 2.0 * alpha)).abs() < 1e-12, "{b:?}");
    }

    #[test]
    fn vehicles_flying_apart_have_no_bands() {
        let rows =
            bands("id,x,y,heading,speed,u_desired\n0,0,0,3.141592653589793,1,0.5\n1,10,0,0,1,\n");
        for r in &rows {
            assert_eq!(r.len(), 6, "{r:?}");
            assert_eq!(r[1], "false");
            assert_eq!(r[5], "", "{r:?}");
        }
        // Unconstrained: u is the desired control (0.5 from the column, 0 without one).
        assert_eq!(rows[0][4], "0.5");
        assert_eq!(rows[1][4], "0");
    }

    #[test]
    fn sensing_range_hides_distant_vehicles() {
        let tmp = TempDir::new().unwrap();
        let file = tmp.path().join("s.csv");
        fs::write(
            &file,
            "id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n",
        )
        .unwrap();
        let o = deconflict(&["bands", s(&file), "--sensing-range", "5"]);
        assert_success(&o);
        assert!(stdout(&o).lines().skip(1).all(|l| l.ends_with(",")));
    }
}

mod reproduce {
    use super::*;

    #[test]
    fn writes_every_figure_and_the_report() {
        let tmp = TempDir::new().unwrap();
        let out = tmp.path().join("repro");
        // From another directory: the paper's scenarios are embedded in the binary.
        let o = Command::new(env!("CARGO_BIN_EXE_deconflict"))
            .args(["reproduce", "--out", s(&out)])
            .current_dir(tmp.path())
            .output()
            .unwrap();
        assert_success(&o);
        for k in 5..=9 {
            for ext in ["svg", "png"] {
                let f = out.join(format!("fig{k}.{ext}"));
                assert!(
                    fs::metadata(&f).is_ok_and(|m| m.len() > 1000),
                    "{}",
                    f.display()
                );
            }
        }
        let report = fs::read_to_string(out.join("REPORT.md")).unwrap();
        assert!(
            report.contains(&format!("deconflict reproduce --out {}", s(&out))),
            "{report}"
        );
        for needle in [
            "| pass |",
            "quarter-second",
            "identical control inputs",
            "8 seconds",
            "within one second",
            "ε/2",
            "2√3",
        ] {
            assert!(report.contains(needle), "REPORT.md lacks {needle:?}");
        }
        // Theorem 2's bound for the paper's parameters is exact.
        let row = report
            .lines()
            .find(|l| l.contains("Theorem 2, eq. (40)"))
            .unwrap();
        assert!(row.ends_with("| pass |"), "{row}");
        assert!(stdout(&o).contains("paper claims pass"), "{}", stdout(&o));
    }
}

mod bench {
    use super::*;

    #[test]
    fn quick_bench_prints_the_table_and_writes_the_documented_json() {
        let dir = TempDir::new().unwrap();
        let json = dir.path().join("bench.json");
        let o = deconflict(&["bench", "--quick", "--json", s(&json)]);
        assert_success(&o);
        let out = stdout(&o);
        assert!(out.contains("ORCA"), "{out}");
        let v: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(&json).unwrap()).unwrap();
        let ks: Vec<u64> = v["control"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c["k"].as_u64().unwrap())
            .collect();
        assert_eq!(ks, [5, 10, 30]);
        for c in v["control"].as_array().unwrap() {
            assert!(c["deconflict_ns_per_vehicle"].as_f64().unwrap() > 0.0);
            assert!(c["orca_ns_per_vehicle"].as_f64().unwrap() > 0.0);
        }
        for st in v["step"].as_array().unwrap() {
            assert!(st["n"].as_u64().unwrap() > 0);
            assert!(st["threads"].as_u64().unwrap() >= 1);
            assert!(st["seconds_per_step"].as_f64().unwrap() > 0.0);
        }
        assert!(v.get("bytes_per_vehicle").is_some());
    }
}

mod scale {
    use super::*;

    /// The scale scenarios parse and run; the 10⁶-vehicle one is cut to one step here (its
    /// full second is a command, see docs/performance.md).
    #[test]
    fn scale_scenarios_run_with_a_thinned_record() {
        let tmp = TempDir::new().unwrap();
        for (name, duration) in [("ten_thousand", "0.05"), ("million", "0.01")] {
            let file = scenarios_dir().join("scale").join(format!("{name}.toml"));
            let out = tmp.path().join(name);
            let o = deconflict(&[
                "run",
                s(&file),
                "--duration",
                duration,
                "--record-every",
                "1000",
                "--out",
                s(&out),
            ]);
            assert_success(&o);
            let csv = fs::read_to_string(out.join("trajectory.csv")).unwrap();
            assert!(csv
                .starts_with("t,id,x,y,heading,u,u_desired,gamma_plus,gamma_minus,in_conflict\n"));
            let m: serde_json::Value =
                serde_json::from_str(&fs::read_to_string(out.join("metrics.json")).unwrap())
                    .unwrap();
            assert!(m["n"].as_u64().unwrap() >= 10_000);
        }
    }
}

/// A `deconflict-live` run of a campaign, printed with `--print-scenario` and flown with
/// `deconflict run`, replays its campaign row (the `[live]` table carries the options).
#[test]
fn printed_live_scenarios_replay_their_campaign_run() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("smoke");
    assert_success(&deconflict(&[
        "compare",
        "--preset",
        "smoke",
        "--out",
        s(&out),
    ]));
    let rows = deconflict_eval::read_results(&out.join("results.csv")).unwrap();
    let live: Vec<_> = rows
        .iter()
        .filter(|r| r.method == "deconflict-live")
        .collect();
    assert!(live.len() >= 10);
    // A few runs of different families, among them one with a collision if there is one.
    let mut picked: Vec<_> = live.iter().step_by(live.len() / 4).copied().collect();
    picked.extend(live.iter().find(|r| r.collision_pairs > 0).copied());
    for row in picked {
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
        assert!(text.contains("policy = \"deconflict-live\"") && text.contains("[live]"));
        let file = dir.path().join(format!("run{}.toml", row.run));
        std::fs::write(&file, text).unwrap();
        let run_dir = dir.path().join(format!("run{}", row.run));
        assert_success(&deconflict(&[
            "run",
            s(&file),
            "--out",
            s(&run_dir),
            "--no-plots",
        ]));
        let json = std::fs::read_to_string(run_dir.join("metrics.json")).unwrap();
        let metrics: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(metrics["policy"], "deconflict-live");
        assert_eq!(metrics["live"]["exit"], "shared-sense");
        assert_eq!(
            metrics["collision_pair_count"].as_u64(),
            Some(row.collision_pairs as u64),
            "run {}",
            row.run
        );
        // Bit for bit: parsed from the file's text with the standard library's exact parser
        // (serde_json's default float parser may be one ulp off).
        let key = "\"min_separation\": ";
        let start = json.find(key).expect("min_separation in metrics.json") + key.len();
        let text = &json[start..];
        let end = text.find([',', '\n']).unwrap();
        let min: f64 = text[..end].trim().parse().unwrap();
        assert_eq!(
            Some(min),
            row.min_separation,
            "run {}: min separation",
            row.run
        );
    }
}

/// `--policy` picks the method for a snapshot or overrides a scenario's; `deconflict-live`
/// then flies its recommended options for the run's u_max and ε (recorded in metrics.json),
/// and an unknown name is a one-line error that writes nothing.
#[test]
fn the_policy_flag_selects_deconflict_live() {
    let dir = tempfile::tempdir().unwrap();
    let states = dir.path().join("states.csv");
    std::fs::write(
        &states,
        "id,x,y,heading,speed\n0,0,0,0,1\n1,12,0.5,3.141592653589793,1\n",
    )
    .unwrap();
    let live = |args: &[&str], out: &Path| -> serde_json::Value {
        let mut all = args.to_vec();
        all.extend(["--policy", "deconflict-live", "--out", s(out), "--no-plots"]);
        assert_success(&deconflict(&all));
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap()
    };
    let m = live(&["run", "--initial", s(&states)], &dir.path().join("a"));
    assert_eq!(m["policy"], "deconflict-live");
    assert_eq!(m["live"]["horizon"].as_f64(), Some(std::f64::consts::TAU));
    assert_eq!(m["collisions"], 0);
    // u_max = 2: the horizon follows, 2π/u_max.
    let file = scenario("head_on.toml");
    let m = live(&["run", &file, "--umax", "2"], &dir.path().join("b"));
    assert_eq!(m["live"]["horizon"].as_f64(), Some(std::f64::consts::PI));
    // The paper's law by default: no "live" record.
    let out = dir.path().join("c");
    assert_success(&deconflict(&["run", &file, "--out", s(&out), "--no-plots"]));
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    assert!(m.get("live").is_none());
    let bad = dir.path().join("d");
    let o = deconflict(&["run", &file, "--policy", "bogus", "--out", s(&bad)]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("--policy") && stderr(&o).contains("bogus"),
        "{}",
        stderr(&o)
    );
    assert!(!bad.exists());
}

/// Regression (issue 11): two processes writing one `--out` both went ahead and doubled a
/// campaign's rows. A directory held by another writer is refused with an error naming it,
/// for `run` and `compare`, and nothing is written; once released, it works.
#[test]
fn a_locked_output_directory_is_refused() {
    let tmp = TempDir::new().unwrap();
    let out = tmp.path().join("o");
    let lock = deconflict_sim::DirLock::acquire(&out).unwrap();
    for args in [
        vec!["run", &scenario("head_on.toml")[..], "--out", s(&out)],
        vec!["compare", "--preset", "smoke", "--out", s(&out)],
    ] {
        let o = deconflict(&args);
        assert!(!o.status.success(), "{args:?} ran into a locked directory");
        let err = stderr(&o);
        assert!(
            err.contains("another deconflict process"),
            "{args:?}: {err}"
        );
        let written: Vec<_> = fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .filter(|n| n != deconflict_sim::LOCK_FILE)
            .collect();
        assert!(written.is_empty(), "{args:?} wrote {written:?}");
    }
    drop(lock);
    // Another test of this binary that spawned a process while the lock was held shares
    // the lock's descriptor in that child from fork until exec (where O_CLOEXEC closes it),
    // so the directory can stay locked for that moment after `drop`: under load, long
    // enough to refuse this run. Only that refusal is retried, for at most ten seconds.
    let run = || {
        deconflict(&[
            "run",
            &scenario("head_on.toml"),
            "--out",
            s(&out),
            "--no-plots",
        ])
    };
    let mut o = run();
    for _ in 0..100 {
        if o.status.success() || !stderr(&o).contains("another deconflict process") {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
        o = run();
    }
    assert!(o.status.success(), "{}", stderr(&o));
}

/// `run --vehicles`: the control plot's selection (issue 14).
mod vehicle_selection {
    use super::*;

    #[test]
    fn the_control_plot_draws_the_selected_vehicles_in_their_colours() {
        let tmp = TempDir::new().unwrap();
        let out = tmp.path().join("out");
        assert_success(&deconflict(&[
            "run",
            &scenario("random_disc.toml"),
            "--duration",
            "2",
            "--vehicles",
            "0,3-5",
            "--out",
            s(&out),
        ]));
        let controls = fs::read_to_string(out.join("controls.svg")).unwrap();
        let legend = |svg: &str, label: &str| svg.contains(&format!(">\n{label}\n</text>"));
        for id in [0, 3, 4, 5] {
            assert!(legend(&controls, &format!("vehicle {id}")), "vehicle {id}");
        }
        for id in [1, 2, 6, 19] {
            assert!(!legend(&controls, &format!("vehicle {id}")), "vehicle {id}");
        }
        // Vehicle 3 keeps its colour (palette 3: green) of the trajectories figure.
        assert!(controls.contains("stroke=\"#289628\""));
        assert!(!controls.contains("stroke=\"#D72828\""), "vehicle 1's red");
        let trajectories = fs::read_to_string(out.join("trajectories.svg")).unwrap();
        assert!(legend(&trajectories, "vehicle 19"));
    }

    #[test]
    fn an_unknown_id_is_refused_naming_it() {
        let tmp = TempDir::new().unwrap();
        let out = tmp.path().join("out");
        let o = deconflict(&[
            "run",
            &scenario("random_disc.toml"),
            "--vehicles",
            "2,0-25",
            "--out",
            s(&out),
        ]);
        assert_eq!(o.status.code(), Some(1));
        assert_eq!(
            stderr(&o).trim_end(),
            "error: invalid --vehicles: no vehicle has id 20 (the run's 20 vehicles have ids 0 to 19)"
        );
        assert!(!out.exists());
        let o = deconflict(&[
            "run",
            &scenario("random_disc.toml"),
            "--vehicles",
            "5-3",
            "--out",
            s(&out),
        ]);
        assert_eq!(o.status.code(), Some(2));
        assert!(
            stderr(&o).contains("the range 5-3 is empty"),
            "{}",
            stderr(&o)
        );
    }
}

/// `run --mcap`: the run as MCAP, read back with the `mcap` crate (issue 14).
#[cfg(feature = "mcap")]
mod mcap_export {
    use std::collections::BTreeMap;

    use super::*;

    const TOPICS: [(&str, &str); 5] = [
        ("/tf", "foxglove.FrameTransforms"),
        ("/poses", "foxglove.PosesInFrame"),
        ("/scene", "foxglove.SceneUpdate"),
        ("/bands", "foxglove.SceneUpdate"),
        ("/bands/data", "deconflict.HeadingBands"),
    ];

    fn export(dir: &Path, extra: &[&str]) -> Vec<u8> {
        let file = dir.join("run.mcap");
        let mut args = vec!["run", "--no-plots", "--out", s(dir), "--mcap", s(&file)];
        args.extend_from_slice(extra);
        let o = deconflict(&args);
        assert_success(&o);
        assert!(stdout(&o).contains("MCAP messages"), "{}", stdout(&o));
        fs::read(file).unwrap()
    }

    #[test]
    fn poses_scene_and_bands_read_back_and_match_the_trajectory() {
        let tmp = TempDir::new().unwrap();
        let file = scenario("paper_symmetric.toml");
        let bytes = export(tmp.path(), &[&file, "--record-every", "50"]);
        // 20 s at dt = 0.01 s: instants 0, 50, ..., 2000.
        let instants = 41;

        let mut by_topic: BTreeMap<String, Vec<(u64, serde_json::Value)>> = BTreeMap::new();
        let mut raw_poses: Vec<String> = Vec::new();
        for m in mcap::MessageStream::new(&bytes).unwrap() {
            let m = m.unwrap();
            let schema = m.channel.schema.as_ref().expect("a schema");
            let want = TOPICS
                .iter()
                .find(|t| t.0 == m.channel.topic)
                .expect("known topic");
            assert_eq!(schema.name, want.1, "{}", m.channel.topic);
            assert_eq!(schema.encoding, "jsonschema");
            assert_eq!(m.channel.message_encoding, "json");
            let schema_doc: serde_json::Value = serde_json::from_slice(&schema.data).unwrap();
            assert_eq!(schema_doc["title"], want.1);
            assert_eq!(m.log_time, m.publish_time);
            if m.channel.topic == "/poses" {
                raw_poses.push(String::from_utf8(m.data.to_vec()).unwrap());
            }
            by_topic
                .entry(m.channel.topic.clone())
                .or_default()
                .push((m.log_time, serde_json::from_slice(&m.data).unwrap()));
        }
        assert_eq!(by_topic.len(), 5);
        for (topic, msgs) in &by_topic {
            assert_eq!(msgs.len(), instants, "{topic}");
        }
        let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
        assert_eq!(summary.stats.unwrap().message_count, 5 * instants as u64);

        // The pose of every vehicle at instant 10 (t = 5 s) is its trajectory.csv row.
        let csv = fs::read_to_string(tmp.path().join("trajectory.csv")).unwrap();
        let rows: Vec<Vec<&str>> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect())
            .collect();
        assert_eq!(rows.len(), 6 * instants);
        let (log_time, poses) = &by_topic["/poses"][10];
        assert_eq!(*log_time, 5_000_000_000);
        assert_eq!(poses["timestamp"]["sec"], 5);
        assert_eq!(poses["frame_id"], "world");
        let poses = poses["poses"].as_array().unwrap();
        assert_eq!(poses.len(), 6);
        // serde_json's default float parsing is not exact: read the positions' own digits
        // (Rust's `parse` is), in document order.
        let exact: Vec<(f64, f64)> = {
            let text = &raw_poses[10];
            let key = "\"position\":{\"x\":";
            text.match_indices(key)
                .map(|(k, _)| {
                    let rest = &text[k + key.len()..];
                    let (x, rest) = rest.split_once(",\"y\":").unwrap();
                    let y = &rest[..rest.find([',', '}']).unwrap()];
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect()
        };
        assert_eq!(exact.len(), 6);
        for (i, pose) in poses.iter().enumerate() {
            let row = &rows[10 * 6 + i];
            assert_eq!(row[0], "5");
            assert_eq!(row[1], i.to_string());
            let f = |k: usize| row[k].parse::<f64>().unwrap();
            assert_eq!(exact[i], (f(2), f(3)), "position of vehicle {i}");
            let p = &pose["position"];
            assert!((p["x"].as_f64().unwrap() - f(2)).abs() < 1e-15);
            let q = &pose["orientation"];
            let h = 2.0 * q["z"].as_f64().unwrap().atan2(q["w"].as_f64().unwrap());
            let d = (h - f(4)).rem_euclid(std::f64::consts::TAU);
            assert!(d.min(std::f64::consts::TAU - d) < 1e-12, "heading of {i}");
            // The same instant in the other topics.
            let tf = &by_topic["/tf"][10].1["transforms"][i];
            assert_eq!(tf["child_frame_id"], format!("vehicle_{i}"));
            assert!((tf["translation"]["x"].as_f64().unwrap() - f(2)).abs() < 1e-15);
            let scene = &by_topic["/scene"][10].1["entities"][i];
            assert_eq!(scene["id"], format!("vehicle {i}"));
            // A disc of radius d_sep / 2 = 1.
            assert_eq!(scene["cylinders"][0]["size"]["x"].as_f64().unwrap(), 2.0);
            assert_eq!(
                scene["cylinders"][0]["pose"]["position"]["y"]
                    .as_f64()
                    .unwrap(),
                f(3)
            );
            let data = &by_topic["/bands/data"][10].1["vehicles"][i];
            assert_eq!(data["id"], i);
            assert!((data["u"].as_f64().unwrap() - f(5)).abs() < 1e-15);
            assert_eq!(data["in_conflict"].as_bool().unwrap(), row[9] == "true");
        }
        // At t = 0 all six head for the centre: every vehicle has conflicting headings,
        // drawn as arcs around it.
        let (t0, bands) = &by_topic["/bands/data"][0];
        assert_eq!(*t0, 0);
        for v in bands["vehicles"].as_array().unwrap() {
            assert!(!v["bands"].as_array().unwrap().is_empty(), "{v}");
        }
        let arcs = &by_topic["/bands"][0].1["entities"][0]["lines"];
        assert!(arcs[0]["points"].as_array().unwrap().len() >= 2);
        let leftovers: Vec<_> = fs::read_dir(tmp.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".tmp"))
            .collect();
        assert!(leftovers.is_empty(), "{leftovers:?}");
    }

    #[test]
    fn the_mcap_file_is_deterministic_whatever_the_thread_count() {
        let tmp = TempDir::new().unwrap();
        let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
        fs::create_dir(&a).unwrap();
        fs::create_dir(&b).unwrap();
        let file = scenario("circle_swap.toml");
        let args = ["--duration", "3", "--record-every", "20"];
        let one = export(
            &a,
            &[&[file.as_str(), "--threads", "1"][..], &args].concat(),
        );
        let two = export(
            &b,
            &[&[file.as_str(), "--threads", "2"][..], &args].concat(),
        );
        assert!(one == two, "MCAP bytes differ between 1 and 2 threads");
    }
}
