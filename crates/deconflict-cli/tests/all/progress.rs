//! Issue 15: one progress style for run, compare, bench and reproduce. Without a terminal on
//! stderr (as here) it is plain `progress: ...` lines (every 10 s; every update with
//! DECONFLICT_PROGRESS_EVERY=0), on stderr only: stdout and the output files are the same
//! bytes with and without them, and `--quiet` silences them.

use super::*;

fn with_progress(args: &[&str], quiet: bool) -> Output {
    let mut all = args.to_vec();
    if quiet {
        all.push("--quiet");
    }
    Command::new(env!("CARGO_BIN_EXE_deconflict"))
        .args(&all)
        .env("DECONFLICT_PROGRESS_EVERY", "0")
        .output()
        .expect("the binary runs")
}

/// stdout without the wall-clock figures, which differ from run to run.
fn stable(text: &str) -> String {
    text.lines()
        .filter(|l| {
            !l.contains("wall clock") && !l.starts_with("campaign ") && !l.contains("simulated ")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn progress_goes_to_stderr_only_and_quiet_silences_it() {
    let tmp = TempDir::new().unwrap();
    let file = scenario("head_on.toml");
    let commands: Vec<(&str, Vec<String>, Vec<&str>)> = vec![
        (
            "steps",
            vec!["run".into(), file.clone(), "--no-plots".into()],
            vec!["trajectory.csv", "metrics.json"],
        ),
        (
            "runs",
            vec![
                "compare".into(),
                "--preset".into(),
                "smoke".into(),
                "--no-plots".into(),
            ],
            vec!["results.csv", "summary.md"],
        ),
        (
            "runs",
            vec!["reproduce".into()],
            vec!["REPORT.md", "fig5.svg", "fig9.png"],
        ),
    ];
    for (unit, args, files) in commands {
        let mut outputs = Vec::new();
        for quiet in [false, true] {
            let out = tmp.path().join(format!("{}-{quiet}", args[0]));
            let mut all: Vec<&str> = args.iter().map(String::as_str).collect();
            all.extend(["--out", s(&out)]);
            let o = with_progress(&all, quiet);
            assert_success(&o);
            let (out_text, err_text) = (stdout(&o), stderr(&o));
            assert!(!out_text.contains("progress:"), "{out_text}");
            let lines: Vec<&str> = err_text
                .lines()
                .filter(|l| l.starts_with("progress: "))
                .collect();
            if quiet {
                assert!(lines.is_empty(), "--quiet: {err_text}");
            } else {
                assert!(!lines.is_empty(), "{args:?}: no progress lines: {err_text}");
                assert!(
                    lines
                        .iter()
                        .all(|l| l.contains(&format!(" {unit} (")) && l.contains(" s elapsed")),
                    "{lines:?}"
                );
            }
            let bytes: Vec<Vec<u8>> = files
                .iter()
                .map(|f| {
                    let mut b = fs::read(out.join(f)).unwrap();
                    if *f == "REPORT.md" {
                        // The report names its output directory in its command line.
                        b = String::from_utf8(b)
                            .unwrap()
                            .replace(s(&out), "OUT")
                            .into_bytes();
                    }
                    b
                })
                .collect();
            outputs.push((bytes, stable(&out_text.replace(s(&out), "OUT"))));
        }
        assert!(
            outputs[0] == outputs[1],
            "{args:?}: outputs differ with progress lines"
        );
    }
    // bench: the same lines for its measurements.
    let o = with_progress(&["bench", "--quick"], false);
    assert_success(&o);
    assert!(stderr(&o).contains("progress: 1/"), "{}", stderr(&o));
    assert!(stderr(&o).contains(" measurements ("), "{}", stderr(&o));
    let o = with_progress(&["bench", "--quick"], true);
    assert_success(&o);
    assert_eq!(stderr(&o), "");
}
