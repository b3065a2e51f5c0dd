//! The built binary for each class of error: one `error:` message on standard error and the
//! exit code `--help` documents (1 not valid or not viable, 2 usage, 3 input/output); `verify`
//! and `validate` over many files; a closed standard output never panics (issue 15); `export`
//! (its own module).

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// `datamule export`'s formats and errors.
mod export;

use crate::common::repo;

/// A fresh directory under the system temp dir.
fn temp_dir(name: &str) -> PathBuf {
    crate::common::temp_dir("exit", name)
}

fn datamule(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_datamule"))
        .args(args)
        .output()
        .expect("binary runs")
}

/// Runs `args`, asserts the exit code and exactly one `error:` message (containing `needle`)
/// on standard error; returns standard output.
fn check(args: &[&str], code: i32, needle: &str) -> String {
    let output = datamule(args);
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    assert_eq!(
        output.status.code(),
        Some(code),
        "{args:?}\nstdout: {stdout}\nstderr: {stderr}"
    );
    assert_eq!(
        stderr
            .lines()
            .filter(|line| line.contains("error:"))
            .count(),
        1,
        "{args:?}: one message, got:\n{stderr}"
    );
    assert!(stderr.starts_with("error: "), "{args:?}: {stderr}");
    assert!(
        stderr.contains(needle),
        "{args:?}: `{needle}` missing:\n{stderr}"
    );
    stdout
}

/// Plans `scenario` into `root` and returns the plan files written.
fn plan(scenario: &str, root: &Path, agents: &str) -> Vec<String> {
    let output = datamule(&[
        "plan",
        &repo(scenario),
        "--agents",
        agents,
        "--no-svg",
        "--no-animation",
        "--out",
        &root.display().to_string(),
    ]);
    assert!(output.status.success(), "{output:?}");
    let stem = Path::new(scenario).file_stem().expect("stem");
    let dir = root.join(stem);
    let mut plans: Vec<String> = std::fs::read_dir(&dir)
        .expect("plan folder")
        .flatten()
        .map(|entry| entry.path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "json"))
        .map(|path| path.display().to_string())
        .collect();
    plans.sort();
    plans
}

#[test]
fn usage_errors_print_once_and_exit_2() {
    let fig1 = repo("scenarios/fig1.ron");
    check(&["plan", "--preset", "fast"], 2, "fast");
    check(&["plan", &fig1, "--agents", "2..5"], 2, "at most 1");
    check(&["plan", &fig1, "--agents", "x"], 2, "bad agent counts");
    check(&["plan", &fig1, "--dt", "0.5"], 2, "--trajectory");
    check(&["plan", &fig1, "--trajectory", "--dt", "0"], 2, "--dt");
    check(
        &["generate", "--nodes", "3", "--start-nodes", "5"],
        2,
        "--nodes 3",
    );
    check(&["sweep", "--seeds", "5..1"], 2, "bad seeds");
    check(&["verify"], 2, "PLAN");
    check(&["verify", &fig1], 2, "--scenario");
    check(&["validate"], 2, "SCENARIO");
    check(&["draw", &fig1], 2, "is a scenario, not a plan");
    check(&["frobnicate"], 2, "frobnicate");
}

#[test]
fn missing_files_exit_3() {
    let stdout = check(&["validate", "no/such.ron"], 3, "could not be read");
    assert!(stdout.starts_with("no/such.ron: cannot read"), "{stdout}");
    check(&["plan", "no/such.ron"], 3, "cannot read no/such.ron");
    check(&["verify", "no/such.json"], 3, "could not be read");
    check(&["draw", "no/such.json"], 3, "cannot read no/such.json");
    check(&["mtsp", "no/such.tsp", "-m", "2"], 3, "no/such.tsp");
}

#[test]
fn invalid_inputs_exit_1_naming_the_file() {
    let dir = temp_dir("invalid");
    let text = dir.join("not-tsplib.tsp");
    std::fs::write(&text, "NAME : x\nhello\n").expect("write");
    let text = text.display().to_string();
    check(&["mtsp", &text, "-m", "2"], 1, &format!("{text}: line 2"));
    let bad = dir.join("bad.ron");
    std::fs::write(&bad, "(field: (width: 1.0, height: 1.0), robot: 3)").expect("write");
    let bad = bad.display().to_string();
    check(&["plan", &bad], 1, &bad);
    let not_a_plan = dir.join("not-a-plan.json");
    std::fs::write(&not_a_plan, "{\"k\": 1}").expect("write");
    check(
        &["draw", &not_a_plan.display().to_string()],
        1,
        "not-a-plan.json",
    );
    let stdout = check(
        &["validate", &repo("scenarios/fig1.ron"), &bad],
        1,
        "of 2 scenarios, 1 not valid",
    );
    assert_eq!(stdout.lines().filter(|l| !l.starts_with(' ')).count(), 2);
}

#[test]
fn validate_takes_many_files_one_line_each() {
    let files: Vec<String> = [
        "corridor.ron",
        "fig1.ron",
        "paper.ron",
        "two-ends.ron",
        "open-field.json",
    ]
    .iter()
    .map(|name| repo(&format!("scenarios/{name}")))
    .collect();
    let mut args = vec!["validate"];
    args.extend(files.iter().map(String::as_str));
    let output = datamule(&args);
    assert!(output.status.success(), "{output:?}");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert_eq!(stdout.lines().count(), files.len(), "{stdout}");
    for (line, file) in stdout.lines().zip(&files) {
        assert!(line.starts_with(&format!("{file}: ok (")), "{line}");
    }
    assert!(stdout.contains("1 sensor node,"), "singular: {stdout}");
}

#[test]
fn verify_checks_every_plan_given() {
    let root = temp_dir("verify-many");
    let plans = plan("scenarios/two-ends.ron", &root, "1..3");
    assert_eq!(plans.len(), 3);
    let mut args = vec!["verify"];
    args.extend(plans.iter().map(String::as_str));
    let output = datamule(&args);
    assert!(output.status.success(), "{output:?}");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert_eq!(stdout.lines().count(), 3, "{stdout}");
    for (line, plan) in stdout.lines().zip(&plans) {
        assert!(line.starts_with(&format!("{plan}: viable (k = ")), "{line}");
    }

    // Against the right scenario: still viable; against another: one line, no follow-ons.
    let two_ends = repo("scenarios/two-ends.ron");
    let mut args = vec!["verify", "--scenario", &two_ends];
    args.extend(plans.iter().map(String::as_str));
    assert!(datamule(&args).status.success());
    let corridor = repo("scenarios/corridor.ron");
    let stdout = check(
        &["verify", "--scenario", &corridor, &plans[0]],
        1,
        "of 1 plan, 1 not viable",
    );
    assert_eq!(stdout.lines().count(), 1, "{stdout}");
    assert!(stdout.contains("another scenario than"), "{stdout}");

    // A missing file among good ones: the others are still checked; I/O wins the exit code.
    let stdout = check(
        &["verify", &plans[0], "missing.json", &plans[1]],
        3,
        "of 3 plans, 1 could not be read",
    );
    assert_eq!(stdout.lines().count(), 3, "{stdout}");
}

#[test]
fn a_closed_pipe_never_panics() {
    let fig1 = repo("scenarios/fig1.ron");
    // Far more output than a pipe buffer holds.
    let mut args = vec!["validate".to_string()];
    args.extend(std::iter::repeat_n(fig1, 4000));
    let mut child = Command::new(env!("CARGO_BIN_EXE_datamule"))
        .args(&args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("binary runs");
    drop(child.stdout.take());
    let output = child.wait_with_output().expect("binary ends");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn help_states_the_exit_codes() {
    for command in [&["--help"][..], &["plan", "--help"], &["verify", "--help"]] {
        let output = datamule(command);
        let stdout = String::from_utf8_lossy(&output.stdout);
        assert!(
            stdout.contains("Exit codes: 0 success; 1 ") && stdout.contains("2 usage error; 3 "),
            "{command:?}: {stdout}"
        );
    }
}

#[test]
fn plan_runs_write_separate_folders_and_never_mix() {
    let root = temp_dir("folders");
    assert_eq!(plan("scenarios/two-ends.ron", &root, "1..3").len(), 3);
    // A second run of the same scenario replaces the first run's plans.
    assert_eq!(plan("scenarios/two-ends.ron", &root, "2").len(), 1);
    let metrics =
        std::fs::read_to_string(root.join("two-ends/metrics.csv")).expect("metrics written");
    assert_eq!(metrics.lines().count(), 2, "{metrics}");
    // Another scenario gets its own folder.
    assert_eq!(plan("scenarios/fig1.ron", &root, "1").len(), 1);
    assert!(root.join("two-ends/plan-k2.json").exists());
}
