//! The guarantee monitor and the encounter command through the binary (docs/guarantees.md):
//! `run --monitor`, `bands --monitor`, `run --dt-margin`, `encounters` with its interface
//! fixed by issue 12; monitor off leaves every output as it was.

use super::*;

fn run_dir(extra: &[&str]) -> (TempDir, String, serde_json::Value) {
    let dir = TempDir::new().unwrap();
    let mut args = vec![
        "run",
        &scenario("paper_symmetric.toml"),
        "--out",
        s(dir.path()),
        "--no-plots",
        "--no-replay",
        "--quiet",
    ]
    .into_iter()
    .map(String::from)
    .collect::<Vec<_>>();
    args.extend(extra.iter().map(|a| a.to_string()));
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    assert_success(&deconflict(&refs));
    let csv = fs::read_to_string(dir.path().join("trajectory.csv")).unwrap();
    let json = serde_json::from_str(&fs::read_to_string(dir.path().join("metrics.json")).unwrap())
        .unwrap();
    (dir, csv, json)
}

/// `--monitor` adds `guarantee_time_fraction` and three trajectory columns, and nothing else:
/// without the key and the columns the outputs are those of a run without it. Fig. 5's
/// vehicles start in conflict and are conflict-free after about a quarter second, so the
/// Theorem 1 fraction is strictly inside (0, 1); every vehicle is in conflict with all five
/// others at t = 0, so Theorem 2's premise (a single conflict) fails there too.
#[test]
fn run_monitor_adds_the_fractions_and_columns_only() {
    let (_a, plain_csv, plain) = run_dir(&[]);
    let (_b, csv, mut json) = run_dir(&["--monitor"]);
    assert!(plain.get("guarantee_time_fraction").is_none());
    let f = json["guarantee_time_fraction"].clone();
    let (t1, t2) = (
        f["theorem1"].as_f64().unwrap(),
        f["theorem2"].as_f64().unwrap(),
    );
    assert!(t1 > 0.9 && t1 < 1.0, "{f}");
    assert!(t2 >= t1 && t2 < 1.0, "{f}");
    json.as_object_mut()
        .unwrap()
        .remove("guarantee_time_fraction");
    assert_eq!(json, plain);

    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        format!("{HEADER},theorem1,theorem2,conflicts")
    );
    let first: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&first[10..], ["false", "false", "5"]);
    let stripped: Vec<String> = csv
        .lines()
        .skip(1)
        .map(|l| l.rsplitn(4, ',').nth(3).unwrap().to_string())
        .collect();
    let plain_rows: Vec<&str> = plain_csv.lines().skip(1).collect();
    assert_eq!(stripped, plain_rows);
    // The last instant: conflict-free, both theorems' premises hold.
    let last: Vec<&str> = csv.lines().last().unwrap().split(',').collect();
    assert_eq!(&last[10..], ["true", "true", "0"]);
}

/// `bands --monitor` appends the monitor's columns; a head-on pair 10 apart is in conflict
/// beyond d_min (Theorem 2 holds, Theorem 1 does not); `--dt 0.05` is above ε/(4 u_max).
#[test]
fn bands_monitor_appends_the_premises() {
    let dir = TempDir::new().unwrap();
    let file = dir.path().join("s.csv");
    fs::write(
        &file,
        "id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n2,0,30,0,1\n",
    )
    .unwrap();
    let plain = deconflict(&["bands", s(&file)]);
    assert_success(&plain);
    let o = deconflict(&["bands", s(&file), "--monitor"]);
    assert_success(&o);
    let text = stdout(&o);
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("id,in_conflict,gamma_plus,gamma_minus,u,bands,theorem1,theorem2,conflicts")
    );
    let rows: Vec<&str> = lines.collect();
    assert!(rows[0].ends_with(",false,true,1"), "{}", rows[0]);
    assert!(rows[2].ends_with(",true,true,0"), "{}", rows[2]);
    let stripped: Vec<String> = rows
        .iter()
        .map(|l| l.rsplitn(4, ',').nth(3).unwrap().to_string())
        .collect();
    let plain_rows: Vec<String> = stdout(&plain).lines().skip(1).map(String::from).collect();
    assert_eq!(stripped, plain_rows);
    let coarse = deconflict(&["bands", s(&file), "--monitor", "--dt", "0.05"]);
    assert_success(&coarse);
    assert!(stdout(&coarse)
        .lines()
        .nth(3)
        .unwrap()
        .ends_with(",false,false,0"));
    // --dt without --monitor is refused.
    let o = deconflict(&["bands", s(&file), "--dt", "0.05"]);
    assert!(!o.status.success());
}

/// `--dt-margin` widens ε to 4 u_max Δt where Δt is above the bound (recorded in
/// metrics.json), and changes nothing where it is within.
#[test]
fn run_dt_margin_widens_epsilon_only_above_the_bound() {
    let (_a, _, plain) = run_dir(&["--duration", "2"]);
    let (_b, _, within) = run_dir(&["--duration", "2", "--dt-margin"]);
    assert_eq!(plain, within);
    let (_c, _, coarse) = run_dir(&["--duration", "2", "--dt", "0.05", "--dt-margin"]);
    assert_eq!(coarse["params"]["epsilon"].as_f64(), Some(0.2));
}

/// `encounters --theorem 2 --count N --out DIR` writes encounters.json with the fixed keys
/// and prints a one-screen summary; bad input is a one-line error naming the flag.
#[test]
fn encounters_writes_the_fixed_interface() {
    let dir = TempDir::new().unwrap();
    let out = dir.path().join("e");
    let o = deconflict(&[
        "encounters",
        "--theorem",
        "2",
        "--count",
        "300",
        "--out",
        s(&out),
        "--quiet",
    ]);
    assert_success(&o);
    let text = stdout(&o);
    assert!(text.lines().count() <= 24, "{text}");
    assert!(text.contains("losses of separation: 0"), "{text}");
    let json: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("encounters.json")).unwrap()).unwrap();
    assert_eq!(json["count"], 300);
    assert_eq!(json["losses"], 0);
    let bound = json["loss_rate_upper_95"].as_f64().unwrap();
    assert!((bound - (1.0 - 0.05f64.powf(1.0 / 300.0))).abs() < 1e-15);
    // Sharded into two directories and merged: the same encounters.json.
    let (a, b, m) = (
        dir.path().join("a"),
        dir.path().join("b"),
        dir.path().join("m"),
    );
    for (shard, d) in [("1/2", &a), ("2/2", &b)] {
        let o = deconflict(&[
            "encounters",
            "--theorem",
            "2",
            "--count",
            "300",
            "--out",
            s(d),
            "--shard",
            shard,
            "--quiet",
        ]);
        assert_success(&o);
    }
    assert_success(&deconflict(&[
        "encounters",
        "--merge",
        s(&a),
        s(&b),
        "--out",
        s(&m),
        "--quiet",
    ]));
    // Shard 2/2 of a single block is empty; the merge still holds every encounter.
    assert_eq!(
        fs::read(m.join("encounters.json")).unwrap(),
        fs::read(out.join("encounters.json")).unwrap()
    );
    for bad in [
        vec!["encounters", "--theorem", "3", "--out", "x"],
        vec!["encounters", "--theorem", "1", "--count", "0", "--out", "x"],
        vec!["encounters", "--theorem", "1", "--dt", "nan", "--out", "x"],
    ] {
        let o = deconflict(&bad);
        assert!(!o.status.success(), "{bad:?}");
        assert!(stderr(&o).starts_with("error:"), "{bad:?}: {}", stderr(&o));
    }
}
