//! `datamule export` through the built binary (a module of the `exit_codes` test binary): every
//! format from a fig1 plan with `--origin`, the files named per robot from 1, and the errors
//! with their exit codes (no geographic reference: 2 naming `--origin`; an unwritable `--out`:
//! 3 naming the path).

use super::{check, datamule, plan, temp_dir};

#[test]
fn export_writes_every_format_named_per_robot() {
    let root = temp_dir("export-formats");
    let plans = plan("scenarios/fig1.ron", &root, "1");
    let out = root.join("exported");
    let out_arg = out.display().to_string();
    for (format, name) in [
        ("waypoints", "plan-k1-robot1.waypoints"),
        ("qgc-plan", "plan-k1-robot1.plan"),
        ("mcap", "plan-k1.mcap"),
        ("csv", "plan-k1-robot1.csv"),
    ] {
        let output = datamule(&[
            "export",
            &plans[0],
            "--format",
            format,
            "--out",
            &out_arg,
            "--origin",
            "-33.9,18.4",
            "--altitude",
            "40",
        ]);
        assert!(output.status.success(), "{format}: {output:?}");
        let stdout = String::from_utf8_lossy(&output.stdout);
        let path = out.join(name);
        assert_eq!(stdout.trim(), format!("wrote {}", path.display()));
        let bytes = std::fs::read(&path).expect("written");
        match format {
            "waypoints" => {
                assert!(bytes.starts_with(b"QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t-33.89"))
            }
            "qgc-plan" => {
                assert!(String::from_utf8_lossy(&bytes).contains("\"fileType\": \"Plan\""))
            }
            "mcap" => assert!(bytes.starts_with(b"\x89MCAP0\r\n")),
            _ => assert!(bytes.starts_with(b"agent,t,x,y,heading,turn_rate,role,node\n1,0,")),
        }
    }
}

#[test]
fn export_errors_are_clear_with_their_exit_codes() {
    let root = temp_dir("export-errors");
    let plans = plan("scenarios/fig1.ron", &root, "1");
    let out = root.join("out").display().to_string();
    let args = |extra: &[&'static str]| {
        let mut args = vec![
            "export".to_string(),
            plans[0].clone(),
            "--out".into(),
            out.clone(),
        ];
        args.extend(extra.iter().map(|s| s.to_string()));
        args
    };
    let run = |args: Vec<String>, code, needle: &str| {
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        check(&refs, code, needle);
    };
    run(args(&["--format", "waypoints"]), 2, "--origin LAT,LON");
    run(
        args(&["--format", "qgc-plan"]),
        2,
        "no geographic reference",
    );
    run(
        args(&["--format", "waypoints", "--origin", "north"]),
        2,
        "--origin takes LAT,LON",
    );
    run(
        args(&["--format", "waypoints", "--origin", "91,0"]),
        2,
        "--origin must be",
    );
    run(args(&["--format", "mcap", "--dt", "0"]), 2, "--dt must be");
    run(
        args(&["--format", "csv", "--dt", "1e-9"]),
        2,
        "robot 1: sampled every",
    );
    run(args(&["--format", "gpx"]), 2, "gpx");
    // An --out below a regular file cannot be created: exit 3 naming it.
    let blocker = root.join("a-file");
    std::fs::write(&blocker, "").expect("file");
    let below = blocker.join("out").display().to_string();
    let refs = ["export", &plans[0], "--format", "csv", "--out", &below];
    check(&refs, 3, &format!("cannot write {below}"));
    let missing = root.join("missing.json").display().to_string();
    check(
        &["export", &missing, "--format", "csv", "--out", &out],
        3,
        "cannot read",
    );
}
