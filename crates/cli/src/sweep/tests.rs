//! Unit tests of the sweep: shards, runs, records and charts.

use datamule::Preset;

use super::*;

fn small_spec(shard: Shard) -> SweepSpec {
    SweepSpec {
        scenarios: ScenarioSource::Generated {
            nodes: 5,
            obstacles: 1,
            field: 120.0,
        },
        seeds: vec![1, 2],
        agents: vec![1, 2],
        presets: vec![Preset::Paper],
        shard,
        timing: false,
        tolerances: Default::default(),
    }
}

#[test]
fn shards_partition_the_runs() {
    let spec = small_spec(Shard::WHOLE);
    let total = runs(&spec).len();
    assert_eq!(total, 4);
    for count in 1..=5 {
        let mut covered = vec![0; total];
        for index in 0..count {
            let shard = Shard { index, count };
            for (run, hits) in covered.iter_mut().enumerate() {
                if shard.keeps(run) {
                    *hits += 1;
                }
            }
        }
        assert!(
            covered.iter().all(|&hits| hits == 1),
            "{count}: {covered:?}"
        );
    }
}

#[test]
fn shard_outputs_concatenate_to_the_whole_sweep() {
    let mut whole = Vec::new();
    let records = run_sweep(&small_spec(Shard::WHOLE), &mut whole).expect("sweeps");
    assert_eq!(records.len(), 4);
    assert!(
        records
            .iter()
            .all(|r| r.error.is_none() && r.full_time.is_some())
    );
    for r in &records {
        // Every plan is at least the lower bound.
        assert!(r.ratio.is_some_and(|ratio| ratio >= 1.0 - 1e-9));
    }
    let mut pieces = Vec::new();
    for index in (0..3).rev() {
        run_sweep(&small_spec(Shard { index, count: 3 }), &mut pieces).expect("sweeps");
    }
    let sorted = |bytes: &[u8]| {
        let mut lines: Vec<String> = String::from_utf8_lossy(bytes)
            .lines()
            .map(str::to_owned)
            .collect();
        lines.sort();
        lines
    };
    assert_eq!(sorted(&whole), sorted(&pieces));
    let read = read_records(&String::from_utf8_lossy(&pieces)).expect("reads");
    let fig2 = fig2_svg(&read);
    let fig3 = fig3_svg(&read);
    assert!(fig2.starts_with("<svg") && fig2.contains("lower bound"));
    assert!(fig3.contains("top priority (paper)"));
    // One preset only: nothing to pair.
    assert_eq!(comparison_table(&read), "");
    // Same records in another order: the same chart.
    let mut reversed = read.clone();
    reversed.reverse();
    assert_eq!(fig3_svg(&reversed), fig3);
}

#[test]
fn merged_shards_are_the_whole_sweep_byte_for_byte() {
    let mut whole = Vec::new();
    run_sweep(&small_spec(Shard::WHOLE), &mut whole).expect("sweeps");
    let whole = String::from_utf8(whole).expect("utf-8");
    // 4 runs: in 3 pieces (2, 1, 1 runs), and in 5 (the last one empty).
    for count in [1, 2, 3, 5] {
        let texts: Vec<(Shard, String)> = (0..count)
            .rev()
            .map(|index| {
                let shard = Shard { index, count };
                let mut bytes = Vec::new();
                run_sweep(&small_spec(shard), &mut bytes).expect("sweeps");
                (shard, String::from_utf8(bytes).expect("utf-8"))
            })
            .collect();
        let pieces: Vec<(Shard, &str)> = texts.iter().map(|(s, t)| (*s, t.as_str())).collect();
        assert_eq!(
            merge_shards(&pieces).expect("merges"),
            whole,
            "{count} pieces"
        );
    }
}

#[test]
fn shard_sets_that_are_not_one_sweep_are_errors() {
    let piece = |index, count| Shard { index, count };
    let problem = |pieces: &[(Shard, &str)]| match merge_shards(pieces) {
        Err(SweepError::ShardSet { problem }) => problem,
        other => panic!("expected a ShardSet error, got {other:?}"),
    };
    assert!(problem(&[]).contains("no shard"));
    assert!(problem(&[(piece(0, 2), "a\n")]).contains("1/2 is missing"));
    assert!(problem(&[(piece(0, 2), "a\n"), (piece(0, 2), "b\n")]).contains("0/2 is given twice"));
    assert!(problem(&[(piece(0, 2), "a\n"), (piece(1, 3), "b\n")]).contains("different splits"));
    // Piece 1 cannot hold more runs than piece 0, nor two fewer.
    assert!(problem(&[(piece(0, 2), "a\n"), (piece(1, 2), "b\nd\n")]).contains("1/2 has 2 runs"));
    assert!(
        problem(&[(piece(0, 2), "a\nc\ne\n"), (piece(1, 2), "b\n")]).contains("1/2 has 1 runs")
    );
    assert_eq!(
        Shard::from_file_name("sweep-1-of-2.jsonl"),
        Some(piece(1, 2))
    );
    for bad in [
        "sweep.jsonl",
        "sweep-1-of-1.jsonl",
        "sweep-a-of-2.jsonl",
        "x-0-of-2.jsonl",
    ] {
        assert_eq!(Shard::from_file_name(bad), None, "{bad}");
    }
}

#[test]
fn output_does_not_depend_on_the_thread_count() {
    let spec = SweepSpec {
        presets: vec![Preset::Paper, Preset::Improved],
        ..small_spec(Shard::WHOLE)
    };
    let run_with = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool");
        let mut bytes = Vec::new();
        pool.install(|| run_sweep(&spec, &mut bytes))
            .expect("sweeps");
        bytes
    };
    let one = run_with(1);
    assert!(!one.is_empty());
    assert_eq!(one, run_with(2));
}

#[test]
fn unreadable_lines_are_named() {
    let error = read_records("\n{}\n").expect_err("not a record");
    assert!(
        matches!(error, SweepError::Parse { line: 2, .. }),
        "{error}"
    );
}

#[test]
fn seeds_parse_as_lists_and_ranges() {
    assert_eq!(parse_seeds("1..3,7,2").ok(), Some(vec![1, 2, 3, 7]));
    for bad in ["", "a", "3..1", "1..x"] {
        assert!(parse_seeds(bad).is_err(), "{bad}");
    }
}

/// Issue 26: an empty item is a typo, not a list separator to skip.
#[test]
fn lists_with_an_empty_item_are_errors_issue_26() {
    for bad in ["1,,2", ",2", "2,", " , "] {
        assert!(parse_seeds(bad).is_err(), "{bad}");
        let error = crate::sweep::parse_counts(bad).unwrap_err().to_string();
        assert!(error.contains(&format!("`{bad}`")), "{error}");
    }
    assert_eq!(crate::sweep::parse_counts(" 2 , 4 ").ok(), Some(vec![2, 4]));
}

#[test]
fn bad_shards_are_errors() {
    for text in ["", "1", "a/2", "2/2", "0/0", "-1/2"] {
        assert!(text.parse::<Shard>().is_err(), "{text}");
    }
    assert_eq!("0/1".parse::<Shard>().ok(), Some(Shard::WHOLE));
}

#[test]
fn comparison_pairs_runs_and_computes_gains() {
    let record = |preset, seed, full, priority| SweepRecord {
        scenario: "s".into(),
        seed,
        k: 2,
        preset,
        full_time: Some(full),
        priority_time: Some(priority),
        estimated_time: None,
        zone_counts: vec![],
        lower_bound: Some(50.0),
        ratio: Some(full / 50.0),
        seconds: 0.0,
        error: None,
    };
    let records = vec![
        record(Preset::Improved, 1, 80.0, 40.0),
        record(Preset::Paper, 1, 100.0, 50.0),
        record(Preset::Paper, 2, 100.0, 50.0),
        record(Preset::Improved, 2, 90.0, 60.0),
        record(Preset::Paper, 3, 100.0, 50.0), // unpaired
    ];
    let table = comparison_table(&records);
    assert!(
        table.contains("| s | 1 | 2 | 100.0 | 80.0 | 20.0 % |"),
        "{table}"
    );
    assert!(table.contains("| s | 2 | 2 | 100.0 | 90.0 | 10.0 % |"));
    assert!(!table.contains("| s | 3 |"));
    assert!(table.contains("| 2 | 15.0 % | 10.0 % | 20.0 % |"));
    assert!(table.contains("worse than the paper preset's in 1 of 2 runs"));
}

#[test]
fn spread_takes_mean_min_and_max_per_k() {
    let record = |k, seed, full| SweepRecord {
        scenario: "s".into(),
        seed,
        k,
        preset: Preset::Paper,
        full_time: Some(full),
        priority_time: None,
        estimated_time: None,
        zone_counts: vec![],
        lower_bound: None,
        ratio: None,
        seconds: 0.0,
        error: None,
    };
    let records = vec![record(3, 1, 10.0), record(2, 1, 4.0), record(2, 2, 8.0)];
    let spread = spread(&records, Preset::Paper, |r| r.full_time);
    assert_eq!(spread.len(), 2);
    assert_eq!(
        (spread[0].k, spread[0].mean, spread[0].min, spread[0].max),
        (2, 6.0, 4.0, 8.0)
    );
    assert_eq!((spread[1].k, spread[1].runs), (3, 1));
}
