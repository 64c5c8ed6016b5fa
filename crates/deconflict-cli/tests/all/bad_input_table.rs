//! Issue 11: bad input, table-driven. Each case writes its input files into a fresh
//! directory, runs `deconflict` there, and asserts the exact one-line error, the exit status
//! (1: bad input, 2: bad flag), an empty stdout, and that nothing was written (no `out`
//! directory, no file beside the inputs). The cases come from the list, the fuzz
//! targets' findings (`fuzz/`) and the limits of `docs/reliability.md`.

use super::*;

/// An input file's bytes.
enum Content {
    Text(&'static str),
    Bytes(&'static [u8]),
    /// `head`, then `fill` repeated `len` times, then `tail` (long lines and fields).
    Long {
        head: &'static str,
        fill: u8,
        len: usize,
        tail: &'static str,
    },
}

use Content::{Bytes, Long, Text};

impl Content {
    fn bytes(&self) -> Vec<u8> {
        match self {
            Text(t) => t.as_bytes().to_vec(),
            Bytes(b) => b.to_vec(),
            Long {
                head,
                fill,
                len,
                tail,
            } => {
                let mut v = head.as_bytes().to_vec();
                v.resize(v.len() + len, *fill);
                v.extend_from_slice(tail.as_bytes());
                v
            }
        }
    }
}

struct Case {
    name: &'static str,
    args: &'static [&'static str],
    files: &'static [(&'static str, Content)],
    code: i32,
    error: &'static str,
}

/// What is in `dir` (top-level names, sorted).
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Runs one case; returns a description of what differs, if anything.
fn check(case: &Case) -> Option<String> {
    let tmp = TempDir::new().unwrap();
    for (name, content) in case.files {
        let path = tmp.path().join(name);
        fs::create_dir_all(path.parent().unwrap()).unwrap();
        fs::write(&path, content.bytes()).unwrap();
    }
    let before = listing(tmp.path());
    let o = Command::new(env!("CARGO_BIN_EXE_deconflict"))
        .args(case.args)
        .current_dir(tmp.path())
        .env_remove("RUST_BACKTRACE")
        .env_remove("DECONFLICT_OUTPUT_LIMIT")
        .output()
        .expect("the binary runs");
    let mut problems = Vec::new();
    let err = stderr(&o);
    if err != format!("{}\n", case.error) {
        problems.push(format!("stderr {err:?}\n   expected {:?}", case.error));
    }
    if o.status.code() != Some(case.code) {
        problems.push(format!(
            "exit {:?}, expected {}",
            o.status.code(),
            case.code
        ));
    }
    if !o.stdout.is_empty() {
        problems.push(format!("stdout {:?}", stdout(&o)));
    }
    let after = listing(tmp.path());
    if after != before {
        problems.push(format!("wrote: {after:?} (inputs {before:?})"));
    }
    (!problems.is_empty()).then(|| format!("{}: {}", case.name, problems.join("; ")))
}

/// Every case, on two threads (each case is one process).
#[test]
fn every_bad_input_gives_its_one_line_error_and_writes_nothing() {
    assert!(CASES.len() >= 100, "{} cases", CASES.len());
    let mut names: Vec<&str> = CASES.iter().map(|c| c.name).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), CASES.len(), "case names repeat");
    let (first, second) = CASES.split_at(CASES.len() / 2);
    let failures: Vec<String> = std::thread::scope(|scope| {
        let other = scope.spawn(|| second.iter().filter_map(check).collect::<Vec<_>>());
        let mut failures: Vec<String> = first.iter().filter_map(check).collect();
        failures.extend(other.join().unwrap());
        failures
    });
    assert!(
        failures.is_empty(),
        "{} of {} cases:\n{}",
        failures.len(),
        CASES.len(),
        failures.join("\n")
    );
}

const CASES: &[Case] = &[
    Case {
        name: "bands_nan_x",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,nan,0,0,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field x: nan is not finite",
    },
    Case {
        name: "run_initial_nan_x",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,nan,0,0,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field x: nan is not finite",
    },
    Case {
        name: "bands_inf_y",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,inf,0,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field y: inf is not finite",
    },
    Case {
        name: "run_initial_inf_y",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,inf,0,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field y: inf is not finite",
    },
    Case {
        name: "bands_neg_inf_heading",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,-inf,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field heading: -inf is not finite",
    },
    Case {
        name: "run_initial_neg_inf_heading",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,-inf,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field heading: -inf is not finite",
    },
    Case {
        name: "bands_negative_speed",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,-1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field speed: -1 must be >= 0",
    },
    Case {
        name: "run_initial_negative_speed",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,-1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field speed: -1 must be >= 0",
    },
    Case {
        name: "bands_nan_speed",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,NaN\n"))],
        code: 1,
        error: "error: s.csv: line 2: field speed: NaN is not finite",
    },
    Case {
        name: "run_initial_nan_speed",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,NaN\n"))],
        code: 1,
        error: "error: s.csv: line 2: field speed: NaN is not finite",
    },
    Case {
        name: "bands_id_above_u32",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n4294967296,0,0,0,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field id: 4294967296 exceeds the largest id 4294967295",
    },
    Case {
        name: "run_initial_id_above_u32",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n4294967296,0,0,0,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field id: 4294967296 exceeds the largest id 4294967295",
    },
    Case {
        name: "bands_negative_id",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n-1,0,0,0,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field id: -1 must be >= 0",
    },
    Case {
        name: "run_initial_negative_id",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n-1,0,0,0,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field id: -1 must be >= 0",
    },
    Case {
        name: "bands_id_not_a_number",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed\nabc,0,0,0,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field id: \"abc\" is not an integer (ids are 0 to 4294967295)",
    },
    Case {
        name: "run_initial_id_not_a_number",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\nabc,0,0,0,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field id: \"abc\" is not an integer (ids are 0 to 4294967295)",
    },
    Case {
        name: "bands_fractional_id",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n1.5,0,0,0,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field id: \"1.5\" is not an integer (ids are 0 to 4294967295)",
    },
    Case {
        name: "run_initial_fractional_id",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n1.5,0,0,0,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field id: \"1.5\" is not an integer (ids are 0 to 4294967295)",
    },
    Case {
        name: "bands_huge_id",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Long { head: "id,x,y,heading,speed\n", fill: b'9', len: 5000, tail: ",0,0,0,1\n" })],
        code: 1,
        error: "error: s.csv: line 2: field id: \"9999999999999999999999999999999999999999999999999999999999999999…\" (5000 bytes) exceeds the largest id 4294967295",
    },
    Case {
        name: "run_initial_huge_id",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Long { head: "id,x,y,heading,speed\n", fill: b'9', len: 5000, tail: ",0,0,0,1\n" })],
        code: 1,
        error: "error: s.csv: line 2: field id: \"9999999999999999999999999999999999999999999999999999999999999999…\" (5000 bytes) exceeds the largest id 4294967295",
    },
    Case {
        name: "bands_duplicate_id",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n3,0,0,0,1\n3,5,0,0,1\n"))],
        code: 1,
        error: "error: s.csv: line 3: field id: duplicate id 3 (first on line 2)",
    },
    Case {
        name: "run_initial_duplicate_id",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n3,0,0,0,1\n3,5,0,0,1\n"))],
        code: 1,
        error: "error: s.csv: line 3: field id: duplicate id 3 (first on line 2)",
    },
    Case {
        name: "bands_missing_speed_column",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading\n0,0,0,0\n"))],
        code: 1,
        error: "error: s.csv: line 1: missing column \"speed\"",
    },
    Case {
        name: "run_initial_missing_speed_column",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading\n0,0,0,0\n"))],
        code: 1,
        error: "error: s.csv: line 1: missing column \"speed\"",
    },
    Case {
        name: "bands_unknown_column",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed,colour\n0,0,0,0,1,red\n"))],
        code: 1,
        error: "error: s.csv: line 1: unknown column \"colour\" (expected id,x,y,heading,speed and optionally u_desired)",
    },
    Case {
        name: "run_initial_unknown_column",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed,colour\n0,0,0,0,1,red\n"))],
        code: 1,
        error: "error: s.csv: line 1: unknown column \"colour\" (expected id,x,y,heading,speed and optionally u_desired)",
    },
    Case {
        name: "bands_column_twice",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed,x\n0,0,0,0,1,0\n"))],
        code: 1,
        error: "error: s.csv: line 1: column \"x\" appears twice",
    },
    Case {
        name: "run_initial_column_twice",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed,x\n0,0,0,0,1,0\n"))],
        code: 1,
        error: "error: s.csv: line 1: column \"x\" appears twice",
    },
    Case {
        name: "bands_header_only",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n"))],
        code: 1,
        error: "error: s.csv: no vehicles (the file has a header but no rows)",
    },
    Case {
        name: "run_initial_header_only",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n"))],
        code: 1,
        error: "error: s.csv: no vehicles (the file has a header but no rows)",
    },
    Case {
        name: "bands_empty_file",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text(""))],
        code: 1,
        error: "error: s.csv: line 1: missing column \"id\"",
    },
    Case {
        name: "run_initial_empty_file",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text(""))],
        code: 1,
        error: "error: s.csv: line 1: missing column \"id\"",
    },
    Case {
        name: "bands_x_beyond_working_range",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,1e31,0,0,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: x = 10000000000000000000000000000000 is out of range (expected |x| <= 1e30)",
    },
    Case {
        name: "run_initial_x_beyond_working_range",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,1e31,0,0,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: x = 10000000000000000000000000000000 is out of range (expected |x| <= 1e30)",
    },
    Case {
        name: "bands_speed_beyond_working_range",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,2e30\n"))],
        code: 1,
        error: "error: s.csv: line 2: speed = 2000000000000000000000000000000 is out of range (expected 0 <= speed <= 1e30)",
    },
    Case {
        name: "run_initial_speed_beyond_working_range",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,2e30\n"))],
        code: 1,
        error: "error: s.csv: line 2: speed = 2000000000000000000000000000000 is out of range (expected 0 <= speed <= 1e30)",
    },
    Case {
        name: "bands_x_overflows_to_infinity",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,1e400,0,0,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field x: 1e400 is not finite",
    },
    Case {
        name: "run_initial_x_overflows_to_infinity",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,1e400,0,0,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field x: 1e400 is not finite",
    },
    Case {
        name: "bands_not_utf8",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Bytes(b"id,x,y,heading,speed\x0a0,\xff\xfe,0,0,1\x0a"))],
        code: 1,
        error: "error: s.csv: line 2: not UTF-8 text (byte 23)",
    },
    Case {
        name: "run_initial_not_utf8",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Bytes(b"id,x,y,heading,speed\x0a0,\xff\xfe,0,0,1\x0a"))],
        code: 1,
        error: "error: s.csv: line 2: not UTF-8 text (byte 23)",
    },
    Case {
        name: "bands_line_beyond_limit",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Long { head: "id,x,y,heading,speed\n0,", fill: b'9', len: 1100000, tail: ",0,0,1\n" })],
        code: 1,
        error: "error: s.csv: line 2: longer than the limit of 1048576 bytes",
    },
    Case {
        name: "run_initial_line_beyond_limit",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Long { head: "id,x,y,heading,speed\n0,", fill: b'9', len: 1100000, tail: ",0,0,1\n" })],
        code: 1,
        error: "error: s.csv: line 2: longer than the limit of 1048576 bytes",
    },
    Case {
        name: "bands_field_of_half_a_megabyte",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Long { head: "id,x,y,heading,speed\n0,", fill: b'7', len: 500000, tail: "x,0,0,1\n" })],
        code: 1,
        error: "error: s.csv: line 2: field x: \"7777777777777777777777777777777777777777777777777777777777777777…\" (500001 bytes) is not a number",
    },
    Case {
        name: "run_initial_field_of_half_a_megabyte",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Long { head: "id,x,y,heading,speed\n0,", fill: b'7', len: 500000, tail: "x,0,0,1\n" })],
        code: 1,
        error: "error: s.csv: line 2: field x: \"7777777777777777777777777777777777777777777777777777777777777777…\" (500001 bytes) is not a number",
    },
    Case {
        name: "bands_too_few_fields",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,0,0\n"))],
        code: 1,
        error: "error: s.csv: line 3: CSV error: record 2 (line: 3, byte: 31): found record with 3 fields, but the previous record has 5 fields",
    },
    Case {
        name: "run_initial_too_few_fields",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,0,0\n"))],
        code: 1,
        error: "error: s.csv: line 3: CSV error: record 2 (line: 3, byte: 31): found record with 3 fields, but the previous record has 5 fields",
    },
    Case {
        name: "bands_too_many_fields",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,0,0,0,1,9\n"))],
        code: 1,
        error: "error: s.csv: line 3: CSV error: record 2 (line: 3, byte: 31): found record with 6 fields, but the previous record has 5 fields",
    },
    Case {
        name: "run_initial_too_many_fields",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,0,0,0,1,9\n"))],
        code: 1,
        error: "error: s.csv: line 3: CSV error: record 2 (line: 3, byte: 31): found record with 6 fields, but the previous record has 5 fields",
    },
    Case {
        name: "bands_u_desired_nan",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed,u_desired\n0,0,0,0,1,nan\n"))],
        code: 1,
        error: "error: s.csv: line 2: field u_desired: nan is not finite",
    },
    Case {
        name: "run_initial_u_desired_nan",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed,u_desired\n0,0,0,0,1,nan\n"))],
        code: 1,
        error: "error: s.csv: line 2: field u_desired: nan is not finite",
    },
    Case {
        name: "bands_u_desired_text",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed,u_desired\n0,0,0,0,1,left\n"))],
        code: 1,
        error: "error: s.csv: line 2: field u_desired: \"left\" is not a number",
    },
    Case {
        name: "run_initial_u_desired_text",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed,u_desired\n0,0,0,0,1,left\n"))],
        code: 1,
        error: "error: s.csv: line 2: field u_desired: \"left\" is not a number",
    },
    Case {
        name: "bands_x_empty",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,,0,0,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field x: \"\" is not a number",
    },
    Case {
        name: "run_initial_x_empty",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,,0,0,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field x: \"\" is not a number",
    },
    Case {
        name: "bands_heading_with_unit",
        args: &["bands", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,90deg,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field heading: \"90deg\" is not a number",
    },
    Case {
        name: "run_initial_heading_with_unit",
        args: &["run", "--initial", "s.csv", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,90deg,1\n"))],
        code: 1,
        error: "error: s.csv: line 2: field heading: \"90deg\" is not a number",
    },
    Case {
        name: "bands_dev_zero",
        args: &["bands", "/dev/zero"],
        files: &[],
        code: 1,
        error: "error: /dev/zero: line 1: longer than the limit of 1048576 bytes",
    },
    Case {
        name: "run_initial_dev_zero",
        args: &["run", "--initial", "/dev/zero", "--out", "out"],
        files: &[],
        code: 1,
        error: "error: /dev/zero: line 1: longer than the limit of 1048576 bytes",
    },
    Case {
        name: "bands_missing_file",
        args: &["bands", "missing.csv"],
        files: &[],
        code: 1,
        error: "error: missing.csv: No such file or directory (os error 2)",
    },
    Case {
        name: "bands_directory",
        args: &["bands", "d"],
        files: &[("d/keep", Text("x"))],
        code: 1,
        error: "error: d: Is a directory (os error 21)",
    },
    Case {
        name: "run_initial_missing_file",
        args: &["run", "--initial", "missing.csv", "--out", "out"],
        files: &[],
        code: 1,
        error: "error: missing.csv: No such file or directory (os error 2)",
    },
    Case {
        name: "bands_flag_sensing_range_below_d_sep",
        args: &["bands", "s.csv", "--sensing-range", "1"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 1,
        error: "error: s.csv: invalid sensing_range: 1 is below the pair separation d_sep = 2: a colliding pair would go unsensed; use a range of at least 2",
    },
    Case {
        name: "bands_flag_dsep_zero",
        args: &["bands", "s.csv", "--dsep", "0"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: invalid value '0' for '--dsep <UNITS>': 0 must be > 0 (see `deconflict --help`)",
    },
    Case {
        name: "bands_flag_umax_negative",
        args: &["bands", "s.csv", "--umax", "-1"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: invalid value '-1' for '--umax <RAD_PER_S>': -1 must be >= 0 (see `deconflict --help`)",
    },
    Case {
        name: "bands_flag_eps_nan",
        args: &["bands", "s.csv", "--eps", "nan"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: invalid value 'nan' for '--eps <RAD>': nan is not a finite number (see `deconflict --help`)",
    },
    Case {
        name: "bands_flag_dsep_beyond_range",
        args: &["bands", "s.csv", "--dsep", "1e31"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 1,
        error: "error: invalid --dsep, --umax or --eps: d_sep = 10000000000000000000000000000000 is out of range (expected 0 < d_sep <= 1e30)",
    },
    Case {
        name: "bands_flag_sensing_range_inf",
        args: &["bands", "s.csv", "--sensing-range", "inf"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: invalid value 'inf' for '--sensing-range <UNITS>': inf is not a finite number (see `deconflict --help`)",
    },
    Case {
        name: "run_flag_dt_zero",
        args: &["run", "--initial", "s.csv", "--dt", "0", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: invalid value '0' for '--dt <SECONDS>': 0 must be > 0 (see `deconflict --help`)",
    },
    Case {
        name: "run_flag_dt_nan",
        args: &["run", "--initial", "s.csv", "--dt", "nan", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: invalid value 'nan' for '--dt <SECONDS>': nan is not a finite number (see `deconflict --help`)",
    },
    Case {
        name: "run_flag_dt_negative",
        args: &["run", "--initial", "s.csv", "--dt", "-0.01", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: invalid value '-0.01' for '--dt <SECONDS>': -0.01 must be > 0 (see `deconflict --help`)",
    },
    Case {
        name: "run_flag_duration_negative",
        args: &["run", "--initial", "s.csv", "--duration", "-1", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: invalid value '-1' for '--duration <SECONDS>': -1 must be >= 0 (see `deconflict --help`)",
    },
    Case {
        name: "run_flag_duration_inf",
        args: &["run", "--initial", "s.csv", "--duration", "inf", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: invalid value 'inf' for '--duration <SECONDS>': inf is not a finite number (see `deconflict --help`)",
    },
    Case {
        name: "run_flag_duration_below_dt",
        args: &["run", "--initial", "s.csv", "--duration", "0.005", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 1,
        error: "error: s.csv: invalid duration: 0.005 is shorter than one time step (dt = 0.01): give a duration of at least dt, or 0 for the initial state alone",
    },
    Case {
        name: "run_flag_duration_below_given_dt",
        args: &["run", "--initial", "s.csv", "--duration", "0.5", "--dt", "1", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 1,
        error: "error: s.csv: invalid duration: 0.5 is shorter than one time step (dt = 1): give a duration of at least dt, or 0 for the initial state alone",
    },
    Case {
        name: "run_flag_duration_beyond_output_limit",
        args: &["run", "--initial", "s.csv", "--duration", "1e7", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 1,
        error: "error: the run would write about 260 GB to trajectory.csv (2 vehicles x 1000000001 written instants), more than the limit of 10 GB: write every K-th instant with --record-every K (--record-every 27 writes about 9.6 GB), shorten --duration, or pass --allow-large-output",
    },
    Case {
        name: "run_flag_more_than_1e9_steps",
        args: &["run", "--initial", "s.csv", "--duration", "1e8", "--allow-large-output", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 1,
        error: "error: s.csv: invalid duration: more than 1e9 steps",
    },
    Case {
        name: "run_flag_dsep_zero",
        args: &["run", "--initial", "s.csv", "--dsep", "0", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: invalid value '0' for '--dsep <UNITS>': 0 must be > 0 (see `deconflict --help`)",
    },
    Case {
        name: "run_flag_umax_negative",
        args: &["run", "--initial", "s.csv", "--umax", "-1", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: invalid value '-1' for '--umax <RAD_PER_S>': -1 must be >= 0 (see `deconflict --help`)",
    },
    Case {
        name: "run_flag_eps_zero",
        args: &["run", "--initial", "s.csv", "--eps", "0", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: invalid value '0' for '--eps <RAD>': 0 must be > 0 (see `deconflict --help`)",
    },
    Case {
        name: "run_flag_umax_beyond_range",
        args: &["run", "--initial", "s.csv", "--umax", "1e31", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 1,
        error: "error: invalid --dsep, --umax or --eps: u_max = 10000000000000000000000000000000 is out of range (expected 0 <= u_max <= 1e30)",
    },
    Case {
        name: "run_flag_record_every_zero",
        args: &["run", "--initial", "s.csv", "--record-every", "0", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: invalid value '0' for '--record-every <K>': 0 is not in 1..18446744073709551615 (see `deconflict --help`)",
    },
    Case {
        name: "run_flag_threads_zero",
        args: &["run", "--initial", "s.csv", "--threads", "0", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: invalid value '0' for '--threads <N>': 0 is not in 1..=1024 (see `deconflict --help`)",
    },
    Case {
        name: "run_flag_threads_too_many",
        args: &["run", "--initial", "s.csv", "--threads", "5000", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: invalid value '5000' for '--threads <N>': 5000 is not in 1..=1024 (see `deconflict --help`)",
    },
    Case {
        name: "run_flag_policy_unknown",
        args: &["run", "--initial", "s.csv", "--policy", "orcaa", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 1,
        error: "error: invalid --policy: invalid policy: unknown policy \"orcaa\" (expected one of \"deconflict\", \"deconflict-live\", \"none\", \"deconflict-asym\", \"orca\", \"orca-margin\", \"cbf\", \"bands\")",
    },
    Case {
        name: "run_flag_sensing_range_negative",
        args: &["run", "--initial", "s.csv", "--sensing-range", "-1", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: invalid value '-1' for '--sensing-range <UNITS>': -1 must be > 0 (see `deconflict --help`)",
    },
    Case {
        name: "run_flag_sensing_range_below_d_sep",
        args: &["run", "--initial", "s.csv", "--sensing-range", "1", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 1,
        error: "error: s.csv: invalid sensing_range: 1 is below the largest pair separation 2 (sum of the two largest radii): collisions between vehicles out of range would go uncounted; use a range of at least 2",
    },
    Case {
        name: "run_flag_vehicles_unknown_id",
        args: &["run", "--initial", "s.csv", "--vehicles", "7", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 1,
        error: "error: invalid --vehicles: no vehicle has id 7 (the run's 2 vehicles have ids 0 to 1)",
    },
    Case {
        name: "run_flag_vehicles_bad_range",
        args: &["run", "--initial", "s.csv", "--vehicles", "3-1", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: invalid value '3-1' for '--vehicles <IDS>': the range 3-1 is empty (write the smaller id first) (see `deconflict --help`)",
    },
    Case {
        name: "run_flag_vehicles_not_ids",
        args: &["run", "--initial", "s.csv", "--vehicles", "a,b", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: invalid value 'a,b' for '--vehicles <IDS>': \"a\" is not a vehicle id (ids are whole numbers from 0) (see `deconflict --help`)",
    },
    Case {
        name: "run_flag_unknown_flag",
        args: &["run", "--initial", "s.csv", "--colour", "red", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: unexpected argument '--colour' found (see `deconflict --help`)",
    },
    Case {
        name: "run_flag_duration_text",
        args: &["run", "--initial", "s.csv", "--duration", "long", "--out", "out"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: invalid value 'long' for '--duration <SECONDS>': \"long\" is not a number (see `deconflict --help`)",
    },
    Case {
        name: "run_no_input",
        args: &["run", "--out", "out"],
        files: &[],
        code: 2,
        error: "error: the following required arguments were not provided: <SCENARIO.toml|--initial <STATES.csv>> (see `deconflict --help`)",
    },
    Case {
        name: "run_no_out",
        args: &["run", "--initial", "s.csv"],
        files: &[("s.csv", Text("id,x,y,heading,speed\n0,0,0,0,1\n1,10,0,3.141592653589793,1\n"))],
        code: 2,
        error: "error: the following required arguments were not provided: --out <DIR> (see `deconflict --help`)",
    },
    Case {
        name: "scenario_misspelt_key",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("durration = 10.0\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 1, column 1 (`durration = 10.0`): unknown field `durration`, expected one of `name`, `duration`, `dt`, `seed`, `sensing_range`, `sensing`, `policy`, `non_cooperative_fraction`, `params`, `live`, `options`, `desired`, `vehicles`, `generate`",
    },
    Case {
        name: "scenario_dt_zero",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("dt = 0.0\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 1, column 6 (`dt = 0.0`): 0 must be a finite number > 0",
    },
    Case {
        name: "scenario_dt_negative",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("dt = -0.1\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 1, column 6 (`dt = -0.1`): -0.1 must be a finite number > 0",
    },
    Case {
        name: "scenario_dt_nan",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("dt = nan\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 1, column 6 (`dt = nan`): NaN must be a finite number > 0",
    },
    Case {
        name: "scenario_duration_negative",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("duration = -1.0\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 1, column 12 (`duration = -1.0`): -1 must be a finite number >= 0",
    },
    Case {
        name: "scenario_duration_inf",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("duration = inf\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 1, column 12 (`duration = inf`): inf must be a finite number >= 0",
    },
    Case {
        name: "scenario_duration_below_dt",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("duration = 0.005\ndt = 0.01\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: invalid duration: 0.005 is shorter than one time step (dt = 0.01): give a duration of at least dt, or 0 for the initial state alone",
    },
    Case {
        name: "scenario_duration_beyond_output_limit",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("duration = 1e7\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: the run would write about 130 GB to trajectory.csv (1 vehicles x 1000000001 written instants), more than the limit of 10 GB: write every K-th instant with --record-every K (--record-every 14 writes about 9.3 GB), shorten --duration, or pass --allow-large-output",
    },
    Case {
        name: "scenario_duration_as_string",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("duration = \"10\"\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 1, column 12 (`duration = \"10\"`): invalid type: string \"10\", expected f64",
    },
    Case {
        name: "scenario_d_sep_zero",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[params]\nd_sep = 0.0\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 2, column 9 (`d_sep = 0.0`): 0 must be a finite number > 0",
    },
    Case {
        name: "scenario_u_max_negative",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[params]\nu_max = -1.0\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 2, column 9 (`u_max = -1.0`): -1 must be a finite number >= 0",
    },
    Case {
        name: "scenario_epsilon_nan",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[params]\nepsilon = nan\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 2, column 11 (`epsilon = nan`): NaN must be a finite number > 0",
    },
    Case {
        name: "scenario_d_sep_beyond_range",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[params]\nd_sep = 1e31\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: params: d_sep = 10000000000000000000000000000000 is out of range (expected 0 < d_sep <= 1e30)",
    },
    Case {
        name: "scenario_unknown_param",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[params]\ndsep = 2.0\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 2, column 1 (`dsep = 2.0`): unknown field `dsep`, expected one of `d_sep`, `u_max`, `epsilon`, `saturation`, `right_fraction`",
    },
    Case {
        name: "scenario_right_fraction_without_asymmetric",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[params]\nright_fraction = 0.5\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: params.right_fraction: only meaningful with saturation = \"asymmetric\"",
    },
    Case {
        name: "scenario_unknown_saturation",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[params]\nsaturation = \"lopsided\"\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 2, column 14 (`saturation = \"lopsided\"`): unknown variant `lopsided`, expected `symmetric` or `asymmetric`",
    },
    Case {
        name: "scenario_policy_unknown",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("policy = \"orcaa\"\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: policy: unknown policy \"orcaa\" (expected one of \"deconflict\", \"deconflict-live\", \"none\", \"deconflict-asym\", \"orca\", \"orca-margin\", \"cbf\", \"bands\")",
    },
    Case {
        name: "scenario_policy_long",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Long { head: "policy = \"", fill: b'p', len: 100000, tail: "\"\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n" })],
        code: 1,
        error: "error: sc.toml: policy: unknown policy \"ppppppppppppppppppppppppppppppppppppppppppppppppppppppppppppppp…(100002 bytes) (expected one of \"deconflict\", \"deconflict-live\", \"none\", \"deconflict-asym\", \"orca\", \"orca-margin\", \"cbf\", \"bands\")",
    },
    Case {
        name: "scenario_policy_number",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("policy = 3\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 1, column 10 (`policy = 3`): invalid type: integer `3`, expected a string",
    },
    Case {
        name: "scenario_no_vehicles",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("duration = 1.0\n"))],
        code: 1,
        error: "error: sc.toml: vehicles: the scenario has no [[vehicles]] and no [[generate]]",
    },
    Case {
        name: "scenario_empty_file",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text(""))],
        code: 1,
        error: "error: sc.toml: vehicles: the scenario has no [[vehicles]] and no [[generate]]",
    },
    Case {
        name: "scenario_vehicle_x_nan",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[vehicles]]\nx = nan\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 2, column 5 (`x = nan`): NaN is not a finite number",
    },
    Case {
        name: "scenario_vehicle_missing_heading",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[vehicles]]\nx = 0.0\ny = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 1, column 1 (`[[vehicles]]`): missing field `heading`",
    },
    Case {
        name: "scenario_vehicle_speed_negative",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\nspeed = -1.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 5, column 9 (`speed = -1.0`): -1 must be a finite number >= 0",
    },
    Case {
        name: "scenario_vehicle_x_beyond_range",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[vehicles]]\nx = 1e31\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: vehicles[0]: x = 10000000000000000000000000000000 is out of range (expected |x| <= 1e30)",
    },
    Case {
        name: "scenario_vehicle_speed_beyond_range",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\nspeed = 1e31\n"))],
        code: 1,
        error: "error: sc.toml: vehicles[0]: speed = 10000000000000000000000000000000 is out of range (expected 0 <= speed <= 1e30)",
    },
    Case {
        name: "scenario_vehicle_radius_zero",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\nradius = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 5, column 10 (`radius = 0.0`): 0 must be a finite number > 0",
    },
    Case {
        name: "scenario_vehicle_unknown_key",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\ncolour = \"red\"\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 5, column 1 (`colour = \"red\"`): unknown field `colour`, expected one of `x`, `y`, `heading`, `speed`, `radius`, `cooperative`, `desired`",
    },
    Case {
        name: "scenario_vehicle_cooperative_not_bool",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\ncooperative = 1\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 5, column 15 (`cooperative = 1`): invalid type: integer `1`, expected a boolean",
    },
    Case {
        name: "scenario_generate_unknown_kind",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[generate]]\nkind = \"circl\"\nn = 3\nradius = 5.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 1, column 1 (`[[generate]]`): unknown kind \"circl\", expected one of `circle`, `random_disc`, `random_box`, `density`, `crossing_flows`, `head_on`, `overtaking`, `random_conflicted`",
    },
    Case {
        name: "scenario_generate_missing_kind",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[generate]]\nn = 3\nradius = 5.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 1, column 1 (`[[generate]]`): missing field `kind`",
    },
    Case {
        name: "scenario_generate_missing_radius",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[generate]]\nkind = \"circle\"\nn = 3\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 1, column 1 (`[[generate]]`): missing field `radius` (kind \"circle\")",
    },
    Case {
        name: "scenario_generate_n_zero",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[generate]]\nkind = \"circle\"\nn = 0\nradius = 5.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 3, column 5 (`n = 0`): 0 must be a count between 1 and 10000000",
    },
    Case {
        name: "scenario_generate_n_negative",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[generate]]\nkind = \"circle\"\nn = -1\nradius = 5.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 3, column 5 (`n = -1`): -1 must be a count between 1 and 10000000",
    },
    Case {
        name: "scenario_generate_n_above_limit",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[generate]]\nkind = \"circle\"\nn = 100000000\nradius = 5.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 3, column 5 (`n = 100000000`): 100000000 must be a count between 1 and 10000000",
    },
    Case {
        name: "scenario_generate_n_float",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[generate]]\nkind = \"circle\"\nn = 3.5\nradius = 5.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 3, column 5 (`n = 3.5`): invalid type: floating point `3.5`, expected i64",
    },
    Case {
        name: "scenario_generate_radius_negative",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[generate]]\nkind = \"circle\"\nn = 3\nradius = -5.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 4, column 10 (`radius = -5.0`): -5 must be a finite number > 0",
    },
    Case {
        name: "scenario_generate_field_of_another_kind",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[generate]]\nkind = \"circle\"\nn = 3\nradius = 5.0\nwidth = 3.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 1, column 1 (`[[generate]]`): unknown field `width` for kind \"circle\", expected one of `n`, `radius`, `center`, `phase`, `speed`, `desired`",
    },
    Case {
        name: "scenario_generate_unknown_field",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[generate]]\nkind = \"circle\"\nn = 3\nradius = 5.0\ncolour = 1\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 5, column 1 (`colour = 1`): unknown field `colour`, expected one of `kind`, `n`, `count`, `flows`, `per_flow`, `radius`, `width`, `height`, `spacing`, `distance`, `separation`, `neighbours`, `range`, `center`, `phase`, `offset`, `min_spacing`, `jitter`, `speed`, `fast_speed`, `slow_speed`, `heading`, `desired`",
    },
    Case {
        name: "scenario_generate_second_entry_bad",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[generate]]\nkind = \"circle\"\nn = 3\nradius = 5.0\n\n[[generate]]\nkind = \"head_on\"\nseparation = nan\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 8, column 14 (`separation = nan`): NaN must be a finite number > 0",
    },
    Case {
        name: "scenario_generate_three_flows",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[generate]]\nkind = \"crossing_flows\"\nflows = 3\nper_flow = 2\nspacing = 3.0\ndistance = 10.0\n"))],
        code: 1,
        error: "error: sc.toml: generate[0].flows: 3 must be 2 or 4",
    },
    Case {
        name: "scenario_generate_density_count_zero",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[generate]]\nkind = \"density\"\ncount = 0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 3, column 9 (`count = 0`): 0 must be a count between 1 and 10000000",
    },
    Case {
        name: "scenario_generate_impossible_spacing",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[generate]]\nkind = \"random_disc\"\nn = 50\nradius = 1.0\n"))],
        code: 1,
        error: "error: sc.toml: invalid generate[0]: cannot place 50 vehicles 2 apart: the area is too small",
    },
    Case {
        name: "scenario_generate_heading_rule_unknown",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[generate]]\nkind = \"random_disc\"\nn = 3\nradius = 20.0\nheading = \"outward\"\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 5, column 11 (`heading = \"outward\"`): unknown variant `outward`, expected `inward` or `random`",
    },
    Case {
        name: "scenario_generate_center_one_number",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[generate]]\nkind = \"circle\"\nn = 3\nradius = 5.0\ncenter = [1.0]\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 5, column 10 (`center = [1.0]`): invalid length 1, expected an array of length 2",
    },
    Case {
        name: "scenario_sensing_range_zero",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("sensing_range = 0.0\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 1, column 17 (`sensing_range = 0.0`): 0 must be a finite number > 0",
    },
    Case {
        name: "scenario_sensing_range_below_d_sep",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("sensing_range = 1.0\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n[[vehicles]]\nx = 9.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: invalid sensing_range: 1 is below the largest pair separation 2 (sum of the two largest radii): collisions between vehicles out of range would go uncounted; use a range of at least 2",
    },
    Case {
        name: "scenario_non_cooperative_fraction_above_one",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("non_cooperative_fraction = 2.0\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: non_cooperative_fraction: 2 must be in [0, 1]",
    },
    Case {
        name: "scenario_seed_negative",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("seed = -1\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 1, column 8 (`seed = -1`): invalid value: integer `-1`, expected u64",
    },
    Case {
        name: "scenario_name_not_a_string",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("name = 5\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 1, column 8 (`name = 5`): invalid type: integer `5`, expected a string",
    },
    Case {
        name: "scenario_live_without_live_policy",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[live]\nhorizon = 5.0\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: live: a [live] table needs policy = \"deconflict-live\", not \"deconflict\"",
    },
    Case {
        name: "scenario_live_horizon_negative",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("policy = \"deconflict-live\"\n[live]\nhorizon = -5.0\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 3, column 11 (`horizon = -5.0`): -5 must be a finite number of seconds > 0 or \"infinite\"",
    },
    Case {
        name: "scenario_options_unknown_key",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("policy = \"orca-margin\"\n[options]\nmargn = 0.1\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: options.margn: unknown option of policy \"orca-margin\" (expected one of \"time_horizon\", \"heading_gain\", \"margin\")",
    },
    Case {
        name: "scenario_options_not_a_number",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("policy = \"orca-margin\"\n[options]\nmargin = \"wide\"\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: options.margin: \"wide\" is not a number",
    },
    Case {
        name: "scenario_options_for_a_method_without",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[options]\nmargin = 0.1\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: options.margin: policy \"deconflict\" takes no options",
    },
    Case {
        name: "scenario_desired_unknown_kind",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[desired]\nkind = \"wander\"\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 2, column 8 (`kind = \"wander\"`): unknown variant `wander`, expected one of `path`, `constant`, `goal`, `waypoints`",
    },
    Case {
        name: "scenario_desired_goal_radius_negative",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\ndesired = { kind = \"goal\", goal = [1.0, 2.0], radius = -1.0 }\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 5, column 11 (`desired = { kind = \"goal\", goal = [1.0, 2.0], radius = -1.0 }`): -1 must be a finite number > 0",
    },
    Case {
        name: "scenario_desired_waypoints_nan",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\ndesired = { kind = \"waypoints\", points = [[1.0, nan]] }\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 5, column 11 (`desired = { kind = \"waypoints\", points = [[1.0, nan]] }`): NaN is not a finite number",
    },
    Case {
        name: "scenario_toml_syntax_error",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("duration = = 3\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 1, column 12 (`duration = = 3`): extra `=`, expected nothing",
    },
    Case {
        name: "scenario_toml_unclosed_table",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Text("[params\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: TOML parse error at line 1, column 8 (`[params`): unclosed table, expected `]`",
    },
    Case {
        name: "scenario_not_utf8",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Bytes(b"name = \x22\xff\x22\x0a[[vehicles]]\x0ax = 0.0\x0ay = 0.0\x0aheading = 0.0\x0a"))],
        code: 1,
        error: "error: sc.toml: line 1: not UTF-8 text (byte 8)",
    },
    Case {
        name: "scenario_line_beyond_limit",
        args: &["run", "sc.toml", "--out", "out"],
        files: &[("sc.toml", Long { head: "name = \"", fill: b'n', len: 1100000, tail: "\"\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n" })],
        code: 1,
        error: "error: sc.toml: line 1: longer than the limit of 1048576 bytes",
    },
    Case {
        name: "scenario_flag_policy_with_foreign_options",
        args: &["run", "sc.toml", "--policy", "cbf", "--out", "out"],
        files: &[("sc.toml", Text("policy = \"orca-margin\"\n[options]\nmargin = 0.1\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n"))],
        code: 1,
        error: "error: sc.toml: --policy cbf: invalid options.margin: unknown option of policy \"cbf\" (expected one of \"lookahead\", \"gamma\", \"share\")",
    },
    Case {
        name: "scenario_missing_file",
        args: &["run", "missing.toml", "--out", "out"],
        files: &[],
        code: 1,
        error: "error: missing.toml: No such file or directory (os error 2)",
    },
    Case {
        name: "scenario_dev_zero",
        args: &["run", "/dev/zero", "--out", "out"],
        files: &[],
        code: 1,
        error: "error: /dev/zero: line 1: longer than the limit of 1048576 bytes",
    },
    Case {
        name: "campaign_misspelt_key",
        args: &["compare", "c.toml", "--out", "out"],
        files: &[("c.toml", Text("durration = 3.0\nname = \"c\"\nseeds = 1\nmethods = [\"deconflict\"]\n\n[[family]]\nkind = \"circle_swap\"\nsizes = [2]\nduration = 2.0\n"))],
        code: 1,
        error: "error: c.toml: TOML parse error at line 1, column 1 (`durration = 3.0`): unknown field `durration`, expected one of `name`, `methods`, `seeds`, `dt`, `sensing_range`, `sensing`, `params`, `variant`, `family`",
    },
    Case {
        name: "campaign_family_misspelt_key",
        args: &["compare", "c.toml", "--out", "out"],
        files: &[("c.toml", Text("name = \"c\"\nseeds = 1\nmethods = [\"deconflict\"]\n\n[[family]]\nkind = \"circle_swap\"\nsizes = [2]\nduration = 2.0\nspacng = 3.0\n"))],
        code: 1,
        error: "error: c.toml: TOML parse error at line 5, column 1 (`[[family]]`): unknown field `spacng`, expected one of `name`, `sizes`, `seeds`, `duration`, `sensing`, `spacing`, `min_radius`, `jitter`",
    },
    Case {
        name: "campaign_no_family",
        args: &["compare", "c.toml", "--out", "out"],
        files: &[("c.toml", Text("name = \"c\"\nseeds = 1\nmethods = [\"deconflict\"]\n"))],
        code: 1,
        error: "error: c.toml: TOML parse error at line 1, column 1 (`name = \"c\"`): missing field `family`",
    },
    Case {
        name: "campaign_family_unknown_kind",
        args: &["compare", "c.toml", "--out", "out"],
        files: &[("c.toml", Text("name = \"c\"\nseeds = 1\nmethods = [\"deconflict\"]\n\n[[family]]\nkind = \"circle_swapp\"\nsizes = [2]\nduration = 2.0\n"))],
        code: 1,
        error: "error: c.toml: TOML parse error at line 6, column 8 (`kind = \"circle_swapp\"`): unknown variant `circle_swapp`, expected one of `circle_swap`, `random_disc`, `crossing_flows`, `head_on`, `overtaking`, `random_conflicted`",
    },
    Case {
        name: "campaign_sizes_empty",
        args: &["compare", "c.toml", "--out", "out"],
        files: &[("c.toml", Text("name = \"c\"\nseeds = 1\nmethods = [\"deconflict\"]\n\n[[family]]\nkind = \"circle_swap\"\nsizes = []\nduration = 2.0\n"))],
        code: 1,
        error: "error: c.toml: family[0].sizes: is empty",
    },
    Case {
        name: "campaign_seeds_zero",
        args: &["compare", "c.toml", "--out", "out"],
        files: &[("c.toml", Text("name = \"c\"\nseeds = 0\nmethods = [\"deconflict\"]\n\n[[family]]\nkind = \"circle_swap\"\nsizes = [2]\nduration = 2.0\n"))],
        code: 1,
        error: "error: c.toml: TOML parse error at line 2, column 9 (`seeds = 0`): 0 must be a count between 1 and 10000000",
    },
    Case {
        name: "campaign_method_unknown",
        args: &["compare", "c.toml", "--out", "out"],
        files: &[("c.toml", Text("name = \"c\"\nseeds = 1\nmethods = [\"orcaa\"]\n\n[[family]]\nkind = \"circle_swap\"\nsizes = [2]\nduration = 2.0\n"))],
        code: 1,
        error: "error: c.toml: methods[0]: unknown method \"orcaa\" (built-ins: none, deconflict, deconflict-live, orca, cbf, bands; or a [[variant]] name)",
    },
    Case {
        name: "campaign_dt_zero",
        args: &["compare", "c.toml", "--out", "out"],
        files: &[("c.toml", Text("dt = 0.0\nname = \"c\"\nseeds = 1\nmethods = [\"deconflict\"]\n\n[[family]]\nkind = \"circle_swap\"\nsizes = [2]\nduration = 2.0\n"))],
        code: 1,
        error: "error: c.toml: TOML parse error at line 1, column 6 (`dt = 0.0`): 0 must be a finite number > 0",
    },
    Case {
        name: "campaign_duration_below_dt",
        args: &["compare", "c.toml", "--out", "out"],
        files: &[("c.toml", Text("name = \"c\"\nseeds = 1\nmethods = [\"deconflict\"]\n\n[[family]]\nkind = \"circle_swap\"\nsizes = [2]\nduration = 0.001\n"))],
        code: 1,
        error: "error: c.toml: family[0].duration: 0.001 is shorter than one time step (dt = 0.01): give a duration of at least dt, or 0 for the initial state alone",
    },
    Case {
        name: "campaign_toml_syntax_error",
        args: &["compare", "c.toml", "--out", "out"],
        files: &[("c.toml", Text("name = \nname = \"c\"\nseeds = 1\nmethods = [\"deconflict\"]\n\n[[family]]\nkind = \"circle_swap\"\nsizes = [2]\nduration = 2.0\n"))],
        code: 1,
        error: "error: c.toml: TOML parse error at line 1, column 8 (`name =`): string values must be quoted, expected literal string",
    },
    Case {
        name: "campaign_family_name_twice",
        args: &["compare", "c.toml", "--out", "out"],
        files: &[("c.toml", Text("name = \"c\"\nseeds = 1\nmethods = [\"deconflict\"]\n\n[[family]]\nkind = \"circle_swap\"\nsizes = [2]\nduration = 2.0\n\n[[family]]\nkind = \"circle_swap\"\nsizes = [4]\n"))],
        code: 1,
        error: "error: c.toml: family[1].name: \"circle_swap\" is used twice",
    },
    Case {
        name: "campaign_variant_unknown_policy",
        args: &["compare", "c.toml", "--out", "out"],
        files: &[("c.toml", Text("name = \"c\"\nseeds = 1\nmethods = [\"deconflict\"]\n\n[[family]]\nkind = \"circle_swap\"\nsizes = [2]\nduration = 2.0\n\n[[variant]]\nname = \"v\"\npolicy = \"orcaa\"\n"))],
        code: 1,
        error: "error: c.toml: TOML parse error at line 12, column 10 (`policy = \"orcaa\"`): unknown variant `orcaa`, expected one of `deconflict`, `deconflict-live`, `orca`, `cbf`",
    },
    Case {
        name: "campaign_family_radius_negative",
        args: &["compare", "c.toml", "--out", "out"],
        files: &[("c.toml", Text("name = \"c\"\nseeds = 1\nmethods = [\"deconflict\"]\n\n[[family]]\nkind = \"circle_swap\"\nsizes = [2]\nduration = 2.0\nspacing = -1.0\n"))],
        code: 1,
        error: "error: c.toml: TOML parse error at line 5, column 1 (`[[family]]`): -1 must be a finite number > 0",
    },
    Case {
        name: "campaign_size_above_limit",
        args: &["compare", "c.toml", "--out", "out"],
        files: &[("c.toml", Text("name = \"c\"\nseeds = 1\nmethods = [\"deconflict\"]\n\n[[family]]\nkind = \"circle_swap\"\nsizes = [100000000]\nduration = 2.0\n"))],
        code: 1,
        error: "error: c.toml: TOML parse error at line 5, column 1 (`[[family]]`): 100000000 must be a count between 1 and 10000000",
    },
    Case {
        name: "campaign_not_utf8",
        args: &["compare", "c.toml", "--out", "out"],
        files: &[("c.toml", Bytes(b"name = \x22\xfe\x22\x0a"))],
        code: 1,
        error: "error: c.toml: line 1: not UTF-8 text (byte 8)",
    },
    Case {
        name: "campaign_print_scenario_out_of_range",
        args: &["compare", "c.toml", "--print-scenario", "99", "--out", "out"],
        files: &[("c.toml", Text("name = \"c\"\nseeds = 1\nmethods = [\"deconflict\"]\n\n[[family]]\nkind = \"circle_swap\"\nsizes = [2]\nduration = 2.0\n"))],
        code: 1,
        error: "error: invalid run: 99: the campaign has 1 runs (0 to 0)",
    },
    Case {
        name: "campaign_shard_beyond_count",
        args: &["compare", "c.toml", "--shard", "3/2", "--out", "out"],
        files: &[("c.toml", Text("name = \"c\"\nseeds = 1\nmethods = [\"deconflict\"]\n\n[[family]]\nkind = \"circle_swap\"\nsizes = [2]\nduration = 2.0\n"))],
        code: 2,
        error: "error: invalid value '3/2' for '--shard <i/n>': \"3/2\" is not a shard i/n with 1 <= i <= n (see `deconflict --help`)",
    },
    Case {
        name: "campaign_shard_zero",
        args: &["compare", "c.toml", "--shard", "0/2", "--out", "out"],
        files: &[("c.toml", Text("name = \"c\"\nseeds = 1\nmethods = [\"deconflict\"]\n\n[[family]]\nkind = \"circle_swap\"\nsizes = [2]\nduration = 2.0\n"))],
        code: 2,
        error: "error: invalid value '0/2' for '--shard <i/n>': \"0/2\" is not a shard i/n with 1 <= i <= n (see `deconflict --help`)",
    },
    Case {
        name: "campaign_shard_text",
        args: &["compare", "c.toml", "--shard", "half", "--out", "out"],
        files: &[("c.toml", Text("name = \"c\"\nseeds = 1\nmethods = [\"deconflict\"]\n\n[[family]]\nkind = \"circle_swap\"\nsizes = [2]\nduration = 2.0\n"))],
        code: 2,
        error: "error: invalid value 'half' for '--shard <i/n>': \"half\" is not a shard i/n with 1 <= i <= n (see `deconflict --help`)",
    },
    Case {
        name: "campaign_missing_file",
        args: &["compare", "missing.toml", "--out", "out"],
        files: &[],
        code: 1,
        error: "error: missing.toml: No such file or directory (os error 2)",
    },
    Case {
        name: "campaign_preset_unknown",
        args: &["compare", "--preset", "huge", "--out", "out"],
        files: &[],
        code: 2,
        error: "error: invalid value 'huge' for '--preset <NAME>' [possible values: smoke, full] (see `deconflict --help`)",
    },
    Case {
        name: "campaign_merge_missing_dir",
        args: &["compare", "--merge", "nowhere", "--out", "out"],
        files: &[],
        code: 1,
        error: "error: nowhere/campaign.toml: No such file or directory (os error 2)",
    },
    Case {
        name: "help_unknown_topic",
        args: &["help", "scenery"],
        files: &[],
        code: 1,
        error: "error: help: unknown topic \"scenery\" (commands: run, bands, reproduce, bench, compare, encounters, help; file formats: scenario, campaign, snapshot)",
    },
];
