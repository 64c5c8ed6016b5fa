//! Issue 15: an installed binary explains its file formats (`deconflict help scenario`,
//! `campaign`, `snapshot`) from the docs embedded in it, and no help text sends a user to a
//! file of the source tree as the only source.

use super::*;

fn docs(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../docs/formats/{name}.md"));
    fs::read_to_string(path).unwrap()
}

#[test]
fn help_prints_the_file_formats_of_the_docs() {
    for topic in ["scenario", "campaign", "snapshot"] {
        let o = deconflict(&["help", topic]);
        assert_success(&o);
        assert_eq!(stdout(&o), docs(topic), "help {topic}");
    }
    let o = deconflict(&["help", "run"]);
    assert_success(&o);
    assert!(
        stdout(&o).contains("Usage: deconflict run"),
        "{}",
        stdout(&o)
    );
    let o = deconflict(&["help", "scenarios"]);
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(
        err.contains("unknown topic \"scenarios\"") && err.contains("scenario, campaign, snapshot"),
        "{err}"
    );
}

/// The scenario format names every method of the registry and every option key each takes.
#[test]
fn the_scenario_format_lists_every_policy_and_option() {
    let text = docs("scenario");
    for method in deconflict_eval::registry().methods() {
        assert!(
            text.contains(&format!("`{}`", method.name)),
            "{}",
            method.name
        );
        for option in method.options {
            assert!(
                text.contains(&format!("`{}`", option.key)),
                "{}: {}",
                method.name,
                option.key
            );
        }
    }
    assert!(text.contains("`min_spacing`") && text.contains("`[options]`"));
}

#[test]
fn no_help_text_points_at_the_source_tree_alone() {
    let mut texts = vec![stdout(&deconflict(&["--help"]))];
    for command in ["run", "bands", "reproduce", "bench", "compare"] {
        texts.push(stdout(&deconflict(&[command, "--help"])));
    }
    for text in texts {
        assert!(!text.contains("scenarios/README.md"), "{text}");
    }
}

/// The smoke preset's time is one measured figure, the same in the README and in
/// `compare --help` (they said "under a second" and "under a minute").
#[test]
fn the_smoke_preset_time_is_stated_once() {
    let readme =
        fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md")).unwrap();
    let help = stdout(&deconflict(&["compare", "--help"]));
    let figure = |text: &str, after: &str| -> String {
        let start = text
            .find(after)
            .unwrap_or_else(|| panic!("{after:?} not in:\n{text}"));
        let rest = &text[start + after.len()..];
        rest[..rest.find(" s").unwrap()].trim().to_string()
    };
    let in_help = figure(&help, "`smoke` (about ");
    let in_readme = figure(&readme, "--preset smoke: about ");
    assert_eq!(in_help, in_readme);
}
