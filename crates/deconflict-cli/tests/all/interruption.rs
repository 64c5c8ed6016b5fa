//! Issue 11, defects 7-9: a run stopped by a signal leaves no temporary file and exits 128 +
//! signal; a killed run's temporary files are removed by the next run into its directory;
//! figures of an earlier run do not stay beside new results; a run beyond the output limit
//! is refused before it writes anything.

use super::*;

/// The temporary files in `dir` (names `.NAME.PID.SEQ.tmp`).
fn temp_files(dir: &Path) -> Vec<String> {
    fs::read_dir(dir)
        .map(|entries| {
            entries
                .flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.ends_with(".tmp"))
                .collect()
        })
        .unwrap_or_default()
}

/// Starts a long run into `out` (an hour of simulated time, no figures) and waits until its
/// trajectory.csv is being written.
#[cfg(unix)]
fn long_run(out: &Path) -> std::process::Child {
    let mut child = Command::new(env!("CARGO_BIN_EXE_deconflict"))
        .args([
            "run",
            &scenario("head_on.toml"),
            "--duration",
            "3600",
            "--no-plots",
            "--no-replay",
            "--quiet",
            "--out",
            s(out),
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let started = std::time::Instant::now();
    while temp_files(out).is_empty() {
        if started.elapsed().as_secs() > 60 || child.try_wait().unwrap().is_some() {
            let _ = child.kill();
            panic!("no temporary trajectory.csv appeared in {}", out.display());
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child
}

#[cfg(unix)]
fn send(child: &std::process::Child, signal: &str) {
    let status = Command::new("kill")
        .args(["-s", signal, &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(status.success());
}

/// Regression (issue 11): SIGINT or SIGTERM left `.trajectory.csv.<pid>.tmp` (5.4 GB after
/// a minute) and ended the process by the signal. Now the temporary file is removed and
/// the process exits with 130 resp. 143, saying so.
#[cfg(unix)]
#[test]
fn a_signal_removes_the_unfinished_files_and_exits_128_plus_the_signal() {
    for (signal, code) in [("INT", 130), ("TERM", 143)] {
        let tmp = TempDir::new().unwrap();
        let out = tmp.path().join("out");
        let child = long_run(&out);
        send(&child, signal);
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(code), "SIG{signal}: {}", stderr(&o));
        assert_eq!(temp_files(&out), Vec::<String>::new(), "SIG{signal}");
        assert!(!out.join("trajectory.csv").exists());
        let err = stderr(&o);
        assert!(
            err.contains(&format!(
                "error: interrupted by SIG{signal}: removed 1 unfinished temporary file;"
            )),
            "{err}"
        );
    }
}

/// A run killed outright (SIGKILL: no handler runs) leaves its temporary file; the next
/// command writing that directory removes it and says so.
#[cfg(unix)]
#[test]
fn the_next_run_removes_a_killed_runs_temporary_files() {
    let tmp = TempDir::new().unwrap();
    let out = tmp.path().join("out");
    let mut child = long_run(&out);
    child.kill().unwrap();
    child.wait().unwrap();
    let left = temp_files(&out);
    assert_eq!(left.len(), 1, "{left:?}");
    let o = deconflict(&[
        "run",
        &scenario("head_on.toml"),
        "--duration",
        "1",
        "--no-plots",
        "--quiet",
        "--out",
        s(&out),
    ]);
    assert_success(&o);
    assert_eq!(
        stderr(&o).trim_end(),
        format!(
            "warning: {}: removed 1 temporary file of an earlier run that was killed ({})",
            out.display(),
            left[0]
        )
    );
    assert_eq!(temp_files(&out), Vec::<String>::new());
}

/// Regression (issue 11): `--no-plots` into a directory with an earlier run's figures left
/// them beside the new data. They are removed, and the summary says so; the same for the
/// replay with `--no-replay`.
#[test]
fn figures_of_an_earlier_run_do_not_stay_beside_new_results() {
    let tmp = TempDir::new().unwrap();
    let out = tmp.path().join("out");
    let head_on = scenario("head_on.toml");
    assert_success(&deconflict(&[
        "run",
        &head_on,
        "--duration",
        "1",
        "--out",
        s(&out),
    ]));
    for f in [
        "trajectories.svg",
        "trajectories.png",
        "controls.svg",
        "controls.png",
        "replay.html",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let o = deconflict(&[
        "run",
        &head_on,
        "--duration",
        "2",
        "--no-plots",
        "--no-replay",
        "--out",
        s(&out),
    ]);
    assert_success(&o);
    assert!(
        stdout(&o).contains(
            "(figures skipped: --no-plots); removed the earlier trajectories.svg, \
             trajectories.png, controls.svg, controls.png, replay.html (not of this run)\n"
        ),
        "{}",
        stdout(&o)
    );
    let mut left: Vec<String> = fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, [".deconflict.lock", "metrics.json", "trajectory.csv"]);
    // Nothing to remove: the summary is as before.
    let again = deconflict(&[
        "run",
        &head_on,
        "--duration",
        "2",
        "--no-plots",
        "--no-replay",
        "--out",
        s(&out),
    ]);
    assert!(!stdout(&again).contains("removed"), "{}", stdout(&again));
}

/// `compare --no-plots` removes the comparison figures of earlier results.
#[test]
fn compare_without_plots_removes_earlier_figures() {
    let tmp = TempDir::new().unwrap();
    let config = tmp.path().join("tiny.toml");
    fs::write(
        &config,
        "name = \"tiny\"\nseeds = 1\nmethods = [\"deconflict\"]\n\n[[family]]\nkind = \"head_on\"\nduration = 2.0\n",
    )
    .unwrap();
    let out = tmp.path().join("out");
    assert_success(&deconflict(&["compare", s(&config), "--out", s(&out)]));
    assert!(out.join("min_separation.svg").exists());
    let o = deconflict(&["compare", s(&config), "--no-plots", "--out", s(&out)]);
    assert_success(&o);
    assert!(!out.join("min_separation.svg").exists());
    assert!(!out.join("min_separation.png").exists());
    assert!(
        stdout(&o).contains("removed the earlier min_separation.svg, min_separation.png"),
        "{}",
        stdout(&o)
    );
}

/// Regression (issue 11): `--duration 1e7` was accepted and would have written ~270 GB. The
/// estimate refuses it before anything is written, suggesting --record-every; with the
/// suggested value, or --allow-large-output, the check passes.
#[test]
fn a_run_beyond_the_output_limit_is_refused_before_it_starts() {
    let tmp = TempDir::new().unwrap();
    let out = tmp.path().join("out");
    let head_on = scenario("head_on.toml");
    let o = deconflict(&["run", &head_on, "--duration", "1e7", "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(
        stderr(&o).trim_end(),
        "error: the run would write about 260 GB to trajectory.csv (2 vehicles x 1000000001 \
         written instants), more than the limit of 10 GB: write every K-th instant with \
         --record-every K (--record-every 27 writes about 9.6 GB), shorten --duration, or pass \
         --allow-large-output"
    );
    assert!(!out.exists(), "the output directory was created");
    // The limit as the environment sets it (DECONFLICT_OUTPUT_LIMIT, bytes): a small run
    // above it is refused, and flies with --allow-large-output.
    let limited = |extra: &[&str]| {
        let mut args = vec!["run", &head_on, "--duration", "1", "--no-plots", "--quiet"];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--out", s(&out)]);
        Command::new(env!("CARGO_BIN_EXE_deconflict"))
            .args(&args)
            .env("DECONFLICT_OUTPUT_LIMIT", "1000")
            .output()
            .unwrap()
    };
    let o = limited(&[]);
    assert_eq!(
        stderr(&o).trim_end(),
        "error: the run would write about 26 kB to trajectory.csv (2 vehicles x 101 written \
         instants), more than the limit of 1.0 kB: write every K-th instant with \
         --record-every K (--record-every 50 writes about 780 bytes), shorten --duration, or pass \
         --allow-large-output"
    );
    assert!(!out.exists());
    assert_success(&limited(&["--record-every", "50"]));
    assert_success(&limited(&["--allow-large-output"]));
}
