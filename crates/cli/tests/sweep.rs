//! `datamule sweep` end to end: files written, shards that concatenate to the whole sweep,
//! charts redrawn from the pieces, shards merged back byte for byte, and the plan summary's lower-bound table.

use std::path::{Path, PathBuf};

use datamule_cli::sweep::read_records;

/// A fresh directory under the system's temporary directory.
fn scratch(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("datamule-sweep-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch directory");
    dir
}

fn run(args: &[&str]) -> String {
    let mut out = Vec::new();
    datamule_cli::cli::run(args.iter().copied(), &mut out).expect("the command succeeds");
    String::from_utf8(out).expect("utf-8 output")
}

fn sorted_lines(path: &Path) -> Vec<String> {
    let mut lines: Vec<String> = std::fs::read_to_string(path)
        .expect("readable")
        .lines()
        .map(str::to_owned)
        .collect();
    lines.sort();
    lines
}

#[test]
fn shards_concatenate_to_the_whole_sweep_and_chart_alike() {
    let dir = scratch("shards");
    let common = [
        "sweep",
        "--generate",
        "6,1",
        "--field",
        "120",
        "--seeds",
        "1..2",
        "--agents",
        "1,2",
        "--preset",
        "paper,improved",
        "--no-timing",
    ];
    let whole = dir.join("whole");
    let mut args: Vec<&str> = common.to_vec();
    let whole_str = whole.display().to_string();
    args.extend(["--out", &whole_str]);
    let printed = run(&args);
    assert!(printed.contains("8 runs"), "{printed}");
    for file in ["sweep.jsonl", "fig2.svg", "fig3.svg", "comparison.md"] {
        assert!(whole.join(file).is_file(), "{file} missing");
    }
    let records = read_records(&std::fs::read_to_string(whole.join("sweep.jsonl")).expect("read"))
        .expect("records");
    assert_eq!(records.len(), 8);
    for record in &records {
        assert!(record.error.is_none(), "{:?}", record.error);
        assert_eq!(record.seconds, 0.0);
        let (full, bound) = (
            record.full_time.expect("planned"),
            record.lower_bound.expect("bound"),
        );
        assert!(bound <= full + 1e-6, "bound {bound} > full {full}");
    }

    let pieces = dir.join("pieces");
    let pieces_str = pieces.display().to_string();
    let mut concatenated = String::new();
    for shard in ["0/3", "1/3", "2/3"] {
        let mut args: Vec<&str> = common.to_vec();
        args.extend(["--shard", shard, "--out", &pieces_str]);
        run(&args);
        let name = format!("sweep-{}-of-3.jsonl", &shard[..1]);
        concatenated.push_str(&std::fs::read_to_string(pieces.join(name)).expect("a piece"));
    }
    std::fs::write(pieces.join("all.jsonl"), &concatenated).expect("write");
    assert_eq!(
        sorted_lines(&pieces.join("all.jsonl")),
        sorted_lines(&whole.join("sweep.jsonl"))
    );

    let redrawn = dir.join("redrawn");
    let redrawn_str = redrawn.display().to_string();
    let all = pieces.join("all.jsonl").display().to_string();
    run(&["sweep", "--charts", &all, "--out", &redrawn_str]);
    for file in ["fig2.svg", "fig3.svg", "comparison.md"] {
        assert_eq!(
            std::fs::read_to_string(redrawn.join(file)).expect("redrawn"),
            std::fs::read_to_string(whole.join(file)).expect("whole"),
            "{file} differs"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn merged_shards_are_byte_identical_to_the_whole_sweep() {
    let dir = scratch("merge");
    let common = [
        "sweep",
        "--generate",
        "6,1",
        "--field",
        "120",
        "--seeds",
        "1..3",
        "--agents",
        "1,2",
        "--preset",
        "paper",
        "--no-timing",
    ];
    let (whole, pieces, merged) = (dir.join("whole"), dir.join("pieces"), dir.join("merged"));
    let path = |p: &Path| p.display().to_string();
    let mut args = common.to_vec();
    let whole_str = path(&whole);
    args.extend(["--out", &whole_str]);
    run(&args);
    // 6 runs in 4 pieces: pieces 0 and 1 hold two runs, 2 and 3 one.
    let pieces_str = path(&pieces);
    let mut files = Vec::new();
    for shard in ["3/4", "1/4", "0/4", "2/4"] {
        let mut args = common.to_vec();
        args.extend(["--shard", shard, "--out", &pieces_str]);
        run(&args);
        files.push(path(
            &pieces.join(format!("sweep-{}-of-4.jsonl", &shard[..1])),
        ));
    }
    let merged_str = path(&merged);
    let mut args = vec!["sweep", "--merge"];
    args.extend(files.iter().map(String::as_str));
    args.extend(["--out", &merged_str]);
    let printed = run(&args);
    assert!(printed.contains("sweep.jsonl: 6 runs"), "{printed}");
    for file in ["sweep.jsonl", "fig2.svg", "fig3.svg"] {
        assert_eq!(
            std::fs::read(merged.join(file)).expect("merged"),
            std::fs::read(whole.join(file)).expect("whole"),
            "{file} differs"
        );
    }
    // Without one piece there is nothing to merge.
    let mut args = vec!["sweep", "--merge"];
    args.extend(files[1..].iter().map(String::as_str));
    args.extend(["--out", &merged_str]);
    let mut sink = Vec::new();
    let error = datamule_cli::cli::run(args.iter().copied(), &mut sink).expect_err("3/4 missing");
    assert!(format!("{error:?}").contains("ShardSet"), "{error:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_sweep_arguments_are_errors() {
    let dir = scratch("bad");
    let out = dir.display().to_string();
    for args in [
        vec!["sweep", "--shard", "3/3", "--out", &out],
        vec!["sweep", "--seeds", "5..1", "--out", &out],
        vec!["sweep", "--presets", "fast", "--out", &out],
        vec!["sweep", "--generate", "40", "--out", &out],
        vec!["sweep", "--merge", "pieces.jsonl", "--out", &out],
        vec![
            "sweep",
            "--merge",
            "sweep-0-of-1.jsonl",
            "--charts",
            "x",
            "--out",
            &out,
        ],
    ] {
        let mut sink = Vec::new();
        assert!(
            datamule_cli::cli::run(args.iter().copied(), &mut sink).is_err(),
            "{args:?}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn plan_prints_the_lower_bound_ratio() {
    let dir = scratch("plan");
    let out = dir.display().to_string();
    let printed = run(&[
        "plan",
        "--agents",
        "2",
        "--out",
        &out,
        "--no-svg",
        "--no-animation",
    ]);
    let table = printed
        .split("Lower bound on the full collection time")
        .nth(1)
        .expect("the lower-bound table is printed");
    let row = table.lines().nth(3).expect("one row");
    let ratio: f64 = row
        .split_whitespace()
        .nth(3)
        .and_then(|f| f.parse().ok())
        .expect("a ratio");
    assert!(ratio >= 1.0, "{row}");
    // The assignment bound's and the model bound's ratios follow, the model bound the tighter.
    let fields: Vec<f64> = row
        .split_whitespace()
        .map(|f| f.parse().expect("numbers"))
        .collect();
    assert_eq!(fields.len(), 10, "{row}");
    assert!(fields[7] >= 1.0 && fields[7] <= ratio, "{row}");
    assert!(fields[9] >= 1.0 && fields[9] <= fields[7], "{row}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The visible files of `dir` (not the hidden journal or partial files), by name, with their
/// bytes.
fn outputs(dir: &Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .expect("a folder")
        .map(|entry| entry.expect("an entry").path())
        .filter(|path| {
            path.file_name()
                .is_some_and(|name| !name.to_string_lossy().starts_with('.'))
        })
        .map(|path| {
            let name = path
                .file_name()
                .expect("named")
                .to_string_lossy()
                .into_owned();
            (name, std::fs::read(&path).expect("readable"))
        })
        .collect()
}

/// Issue 26: a sweep killed with SIGKILL at chosen moments and resumed each time ends with the
/// outputs of an uninterrupted sweep, byte for byte; between the kills no visible output file
/// is ever a truncated one (each is absent or the whole file).
#[test]
fn a_killed_sweep_resumes_to_the_bytes_of_an_uninterrupted_one_issue_26() {
    let dir = scratch("killed");
    let (whole, resumed) = (dir.join("whole"), dir.join("resumed"));
    let sweep = [
        "sweep",
        "--generate",
        "30,6",
        "--field",
        "180",
        "--seeds",
        "1..8",
        "--agents",
        "2..4",
        "--no-timing",
    ];
    let datamule = env!("CARGO_BIN_EXE_datamule");
    let status = std::process::Command::new(datamule)
        .args(sweep)
        .args(["--out", whole.to_str().expect("utf-8")])
        .stdout(std::process::Stdio::null())
        .status()
        .expect("runs");
    assert!(status.success());
    let expected = outputs(&whole);
    assert_eq!(expected.len(), 3, "{:?}", expected.keys());
    // Kill moments in milliseconds, fixed so the test is repeatable; each resumed run finishes
    // what the killed ones left.
    let mut kills = 0;
    let mut finished = false;
    let mut said = String::new();
    for delay in [
        300, 150, 700, 60, 1100, 450, 900, 200, 1500, 2500, 4000, 8000, 16000,
    ] {
        let log = dir.join(format!("log-{kills}.txt"));
        let mut child = std::process::Command::new(datamule)
            .args(sweep)
            .args(["--out", resumed.to_str().expect("utf-8"), "--resume"])
            .stdout(std::fs::File::create(&log).expect("a log"))
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("starts");
        std::thread::sleep(std::time::Duration::from_millis(delay));
        let status = child.try_wait().expect("waits");
        if status.is_none() {
            child.kill().expect("killed");
            child.wait().expect("reaped");
            kills += 1;
        }
        said.push_str(&std::fs::read_to_string(&log).expect("the log"));
        if let Some(status) = status {
            assert!(status.success(), "a resumed sweep failed: {status}");
            finished = true;
            break;
        }
        for (name, bytes) in outputs(&resumed) {
            assert_eq!(
                Some(&bytes),
                expected.get(&name),
                "{name} after {kills} kills is not the whole file"
            );
        }
    }
    assert!(finished, "the sweep never finished: {said}");
    assert!(
        kills >= 2,
        "the sweep finished before it could be killed twice"
    );
    // A resume after a kill read the finished runs back from the journal.
    let reused: Vec<usize> = said
        .lines()
        .filter_map(|line| line.strip_prefix("resuming: "))
        .filter_map(|rest| rest.split_whitespace().next()?.parse().ok())
        .collect();
    assert!(reused.iter().any(|&runs| runs > 0), "{said}");
    assert_eq!(outputs(&resumed), expected);
    // The journal is gone once the outputs are written, and so are the killed runs' partial
    // files.
    let hidden: Vec<String> = std::fs::read_dir(&resumed)
        .expect("a folder")
        .map(|entry| {
            entry
                .expect("an entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .filter(|name| name.starts_with('.'))
        .collect();
    assert!(hidden.is_empty(), "{hidden:?}");
    std::fs::remove_dir_all(&dir).expect("removed");
}

/// Resuming with other arguments than the journal's sweep is refused with a clear error.
#[test]
fn resuming_another_sweep_is_refused_issue_26() {
    let dir = scratch("other");
    std::fs::write(
        dir.join(".sweep.jsonl.journal"),
        "{\"Sweep\":\"another sweep\"}\n",
    )
    .expect("written");
    let mut out = Vec::new();
    let error = datamule_cli::cli::run(
        [
            "sweep",
            "--generate",
            "8,1",
            "--field",
            "100",
            "--seeds",
            "1",
            "--agents",
            "2",
            "--no-timing",
            "--resume",
            "--out",
            dir.to_str().expect("utf-8"),
        ],
        &mut out,
    )
    .expect_err("refused");
    let message = datamule::error::error_chain(&error);
    assert!(message.contains("journal of another sweep"), "{message}");
    std::fs::remove_dir_all(&dir).expect("removed");
}

/// Issue 29: `sweep` takes `plan`'s tolerance flags and sets them on generated and fixed
/// scenarios alike: each run is the plan `plan` makes of that scenario with the same flags,
/// time buffers included, and a tolerance out of range is refused naming its field.
#[test]
fn sweep_tolerance_flags_plan_as_plan_does() {
    let dir = scratch("tolerances");
    let tolerances = ["--start-delay-tolerance", "1", "--speed-tolerance", "1"];
    let out = dir.join("sweep").display().to_string();
    let mut args = vec![
        "sweep",
        "--generate",
        "6,1",
        "--field",
        "120",
        "--seeds",
        "2",
        "--agents",
        "2",
        "--preset",
        "paper",
        "--no-timing",
        "--out",
        &out,
    ];
    args.extend_from_slice(&tolerances);
    run(&args);
    let text = std::fs::read_to_string(dir.join("sweep").join("sweep.jsonl")).expect("read");
    let records = read_records(&text).expect("records");
    assert_eq!(records.len(), 1);
    // The same field generated and planned on its own, with the same flags.
    let field = dir.join("field.ron").display().to_string();
    run(&[
        "generate",
        "--nodes",
        "6",
        "--obstacles",
        "1",
        "--field",
        "120",
        "--start-nodes",
        "2",
        "--seed",
        "2",
        "--out",
        &field,
    ]);
    let plans = dir.join("plans").display().to_string();
    let mut args = vec![
        "plan",
        &field,
        "--agents",
        "2",
        "--seed",
        "2",
        "--no-svg",
        "--no-animation",
        "--out",
        &plans,
    ];
    args.extend_from_slice(&tolerances);
    run(&args);
    let plan = std::fs::read_to_string(dir.join("plans/field/plan-k2.json")).expect("plan");
    let plan = datamule_format::PlanFile::from_json_str(&plan, "plan").expect("a plan");
    let timing = plan.timing.expect("the plan carries time buffers");
    assert_eq!(
        (timing.start_delay_tolerance, timing.speed_tolerance),
        (1.0, 0.01)
    );
    assert_eq!(records[0].full_time, Some(plan.metrics.full_time));
    // A fixed scenario (the embedded one) gets them too: a bad value names the field.
    let out = dir.join("bad").display().to_string();
    let error = datamule_cli::cli::run(
        [
            "sweep",
            "--seeds",
            "1",
            "--agents",
            "2",
            "--speed-tolerance",
            "80",
            "--out",
            &out,
        ],
        &mut Vec::new(),
    )
    .expect_err("a speed tolerance of 80 % is out of range");
    let message = datamule::error::error_chain(&error);
    assert!(message.contains("speed_tolerance"), "{message}");
    let _ = std::fs::remove_dir_all(&dir);
}
