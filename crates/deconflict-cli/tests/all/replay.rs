//! `replay.html`: written by `run` (not with `--no-replay`), self-contained, its embedded data
//! the run's trajectory; `compare --replay RUN`. The browser tests (tests/browser/) play it.

use super::*;

/// The JSON embedded in a replay page.
fn embedded(page: &str) -> serde_json::Value {
    let open = "<script type=\"application/json\" id=\"replay-data\">";
    let start = page.find(open).expect("the data script") + open.len();
    let end = start + page[start..].find("</script>").expect("its end");
    serde_json::from_str(&page[start..end]).expect("the embedded data is JSON")
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

fn run_into(out: &Path, extra: &[&str]) -> Output {
    let file = scenario("paper_random.toml");
    let mut args = vec!["run", &file, "--out", s(out)];
    args.extend_from_slice(extra);
    let o = deconflict(&args);
    assert_success(&o);
    o
}

#[test]
fn the_replay_is_self_contained_and_its_data_is_the_trajectory() {
    let tmp = TempDir::new().unwrap();
    let out = tmp.path().join("r");
    let o = run_into(&out, &["--record-every", "5", "--no-plots"]);
    let page = fs::read_to_string(out.join("replay.html")).unwrap();
    assert!(
        stdout(&o).contains(&format!(
            "replay.html ({} kB,",
            (page.len() as f64 / 1e3).round()
        )),
        "the summary states the size: {}",
        stdout(&o)
    );
    // Nothing to fetch: no URL, no external script, style or image.
    for needle in [
        "http://",
        "https://",
        "<script src",
        "<link",
        "<img",
        "@import",
        "url(",
    ] {
        assert!(!page.contains(needle), "replay.html contains {needle:?}");
    }
    let data = embedded(&page);
    assert_eq!(data["format"], "deconflict-replay 1");
    let ids: Vec<u64> = data["ids"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    assert_eq!(ids, [0, 1, 2, 3, 4, 5]);
    let stride = data["stride"].as_u64().unwrap();
    assert_eq!(stride % 5, 0, "frames are rows of trajectory.csv");
    assert_eq!(
        numbers(&data["radius"]),
        [1.0; 6],
        "discs of radius d_sep/2"
    );
    let t = numbers(&data["t"]);
    assert_eq!(t.len(), 2000 / stride as usize + 1);

    // Every frame against the csv rows of that instant.
    let csv = fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let mut rows = std::collections::HashMap::new();
    for line in csv.lines().skip(1) {
        let c: Vec<&str> = line.split(',').collect();
        let v: Vec<f64> = c[..9].iter().map(|x| x.parse().unwrap()).collect();
        let key = ((v[0] * 1e4).round() as i64, v[1] as u64);
        rows.insert(key, (v, c[9] == "true"));
    }
    let mut compared = 0;
    for (f, &tf) in t.iter().enumerate() {
        let state = numbers(&data["state"][f]);
        let control = numbers(&data["control"][f]);
        let modes = data["mode"][f].as_str().unwrap().as_bytes();
        assert_eq!((state.len(), control.len(), modes.len()), (18, 24, 6));
        for (k, &id) in ids.iter().enumerate() {
            let (row, in_conflict) = rows
                .get(&((tf * 1e4).round() as i64, id))
                .unwrap_or_else(|| panic!("no csv row at t = {tf} for vehicle {id}"));
            let close = |got: f64, want: f64, tol: f64, what: &str| {
                assert!(
                    (got - want).abs() <= tol,
                    "t = {tf} vehicle {id} {what}: replay {got}, csv {want}"
                )
            };
            close(state[3 * k], row[2], 5e-4, "x");
            close(state[3 * k + 1], row[3], 5e-4, "y");
            close(state[3 * k + 2], row[4], 5e-5, "heading");
            for (j, what) in ["u", "u_desired", "gamma_plus", "gamma_minus"]
                .iter()
                .enumerate()
            {
                close(control[4 * k + j], row[5 + j], 5e-4, what);
            }
            // Modes: 0 free, 1 constrained, 2 in conflict, 3 colliding (none in this run).
            let mode = modes[k] - b'0';
            assert!(mode <= 2, "t = {tf} vehicle {id}: mode {mode}");
            assert_eq!(
                mode == 2,
                *in_conflict,
                "t = {tf} vehicle {id}: mode {mode}"
            );
            compared += 1;
        }
    }
    assert_eq!(compared, 6 * t.len());
    // Desired paths start where the vehicles do.
    let path0 = numbers(&data["paths"][0]);
    let state0 = numbers(&data["state"][0]);
    assert!((path0[0] - state0[0]).abs() < 1e-3 && (path0[1] - state0[1]).abs() < 1e-3);
}

#[test]
fn no_replay_skips_it_and_the_replay_changes_no_other_file() {
    let tmp = TempDir::new().unwrap();
    let with = tmp.path().join("with");
    let without = tmp.path().join("without");
    run_into(&with, &["--threads", "1"]);
    let o = run_into(&without, &["--no-replay", "--threads", "2"]);
    assert!(!without.join("replay.html").exists());
    assert!(!stdout(&o).contains("replay"), "{}", stdout(&o));
    for f in [
        "trajectory.csv",
        "metrics.json",
        "trajectories.svg",
        "trajectories.png",
        "controls.svg",
        "controls.png",
    ] {
        assert!(
            fs::read(with.join(f)).unwrap() == fs::read(without.join(f)).unwrap(),
            "{f} differs with and without the replay"
        );
    }
    // The replay itself is deterministic: same bytes whatever the thread count.
    let again = tmp.path().join("again");
    run_into(&again, &["--threads", "2"]);
    assert!(
        fs::read(with.join("replay.html")).unwrap() == fs::read(again.join("replay.html")).unwrap(),
        "replay.html differs between 1 and 2 threads"
    );
}

#[test]
fn long_runs_are_thinned_to_the_frame_cap_on_rows_of_the_csv() {
    let tmp = TempDir::new().unwrap();
    let out = tmp.path().join("long");
    let o = deconflict(&[
        "run",
        &scenario("head_on.toml"),
        "--out",
        s(&out),
        "--dt",
        "0.001",
        "--duration",
        "12",
        "--record-every",
        "7",
        "--no-plots",
    ]);
    assert_success(&o);
    let data = embedded(&fs::read_to_string(out.join("replay.html")).unwrap());
    let stride = data["stride"].as_u64().unwrap();
    let frames = data["t"].as_array().unwrap().len();
    assert_eq!(stride % 7, 0, "stride {stride}");
    assert!(frames <= 2001, "{frames} frames");
    assert!(
        frames > 1000,
        "thinned no more than needed: {frames} frames"
    );
    assert!(
        stdout(&o).contains(&format!("{frames} frames)")),
        "{}",
        stdout(&o)
    );
}

#[test]
fn compare_writes_the_replay_of_one_campaign_run() {
    let tmp = TempDir::new().unwrap();
    let out = tmp.path().join("c");
    let o = deconflict(&[
        "compare",
        "--preset",
        "smoke",
        "--out",
        s(&out),
        "--replay",
        "0",
    ]);
    assert_success(&o);
    let page = fs::read_to_string(out.join("replay-0.html")).unwrap();
    let data = embedded(&page);
    assert!(
        data["name"].as_str().unwrap().contains("run 0"),
        "{}",
        data["name"]
    );
    // The run of `--print-scenario 0`, flown by `deconflict run`, starts the same.
    let printed = deconflict(&[
        "compare",
        "--preset",
        "smoke",
        "--out",
        s(&out),
        "--print-scenario",
        "0",
    ]);
    assert_success(&printed);
    let file = tmp.path().join("run0.toml");
    fs::write(&file, stdout(&printed)).unwrap();
    let ran = tmp.path().join("ran");
    assert_success(&deconflict(&[
        "run",
        s(&file),
        "--out",
        s(&ran),
        "--no-plots",
    ]));
    let flown = embedded(&fs::read_to_string(ran.join("replay.html")).unwrap());
    for key in ["ids", "t", "state", "control", "mode", "goals"] {
        assert_eq!(data[key], flown[key], "{key}");
    }
    assert!(
        !out.join("results.csv").exists(),
        "--replay flies one run only"
    );
    let bad = deconflict(&[
        "compare",
        "--preset",
        "smoke",
        "--out",
        s(&out),
        "--replay",
        "100000",
    ]);
    assert!(!bad.status.success());
    assert!(
        stderr(&bad).contains("invalid --replay: run 100000"),
        "{}",
        stderr(&bad)
    );
}
