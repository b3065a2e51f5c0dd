//! Every violation's message names what it is about.

use super::*;

fn node() -> String {
    "N9".to_string()
}

/// Every located violation names its agent, segment and node in the message, counting
/// agents, segments and obstacles from 1 (issue 15: as the figures label them).
#[test]
fn messages_name_where_the_violation_is() {
    let located: Vec<(Violation, &[&str])> = vec![
        (
            Violation::PositionGap {
                agent: 3,
                segment: 7,
                gap: 0.5,
            },
            &["agent 4", "segment 8"],
        ),
        (
            Violation::HeadingGap {
                agent: 3,
                segment: 7,
                gap: 0.5,
            },
            &["agent 4", "segment 8"],
        ),
        (
            Violation::Curvature {
                agent: 3,
                segment: 7,
                curvature: 0.5,
                max: 0.25,
            },
            &["agent 4", "segment 8"],
        ),
        (
            Violation::MalformedSegment {
                agent: 3,
                segment: 7,
                reason: "x".into(),
            },
            &["agent 4", "segment 8"],
        ),
        (
            Violation::HullPenetration {
                agent: 3,
                segment: 7,
                hull: 2,
                depth: 1.0,
            },
            &["agent 4", "segment 8", "obstacle 3"],
        ),
        (
            Violation::Clearance {
                agent: 3,
                segment: 7,
                obstacle: 2,
                clearance: 0.1,
                d_safe: 1.0,
            },
            &["agent 4", "segment 8", "obstacle 3"],
        ),
        (
            Violation::DownloadIncomplete {
                agent: 3,
                node: node(),
                downloaded: 1.0,
                required: 2.0,
            },
            &["agent 4", "node N9"],
        ),
        (
            Violation::UploadIncomplete {
                agent: 3,
                node: node(),
                uploaded: 1.0,
                required: 2.0,
            },
            &["agent 4", "node N9"],
        ),
        (
            Violation::VisitNotDriven {
                agent: 3,
                node: node(),
                arrival: 1.0,
            },
            &["agent 4", "node N9"],
        ),
        (
            Violation::VisitMismatch {
                agent: 3,
                node: node(),
                field: "zone",
                reported: 1.0,
                expected: 2.0,
            },
            &["agent 4", "node N9", "zone"],
        ),
        (
            Violation::LoopsMismatch {
                agent: 3,
                node: node(),
                reported: 2,
                turns: 1.25,
            },
            &["agent 4", "node N9", "2 loops", "1.250000 times"],
        ),
        (
            Violation::ScenarioInvalid {
                part: "sensor N9 radius".into(),
                reason: "must be positive and finite, got 0".into(),
            },
            &["scenario: sensor N9 radius must be positive"],
        ),
        (
            Violation::ScenarioMismatch {
                part: "sensor N9 data".into(),
                reported: "250000.0".into(),
                expected: "500000.0".into(),
            },
            &[
                "sensor N9 data",
                "`250000.0` in the plan",
                "`500000.0` given",
            ],
        ),
        (
            Violation::WrongStart {
                agent: 3,
                node: node(),
                distance: 1.0,
                heading_gap: 0.0,
            },
            &["agent 4", "node N9"],
        ),
        (
            Violation::WrongEnd {
                agent: 3,
                reason: "r".into(),
            },
            &["agent 4"],
        ),
        (Violation::EmptyPath { agent: 3 }, &["agent 4"]),
        (Violation::NodeMissing { node: node() }, &["node N9"]),
        (
            Violation::NodeVisitedTwice {
                node: node(),
                agents: vec![0, 3],
            },
            &["node N9", "[1, 4]"],
        ),
        (
            Violation::UnknownNode {
                agent: 3,
                node: node(),
            },
            &["agent 4", "N9"],
        ),
        (
            Violation::TimeMismatch {
                agent: 3,
                segment: 7,
                what: "duration",
                reported: 1.0,
                expected: 2.0,
            },
            &["agent 4", "segment 8", "duration"],
        ),
        (
            Violation::BufferWithoutJog {
                agent: 3,
                node: node(),
                late: 1.0,
            },
            &["agent 4", "node N9", "no jog"],
        ),
        (
            Violation::BufferExceedsJog {
                agent: 3,
                node: node(),
                late: 1.0,
                needed: 4.04,
                extra: 2.0,
            },
            &["agent 4", "node N9", "4.040000 m", "2.000000 m"],
        ),
        (
            Violation::JogNotRealizable {
                agent: 3,
                segment: 7,
                node: node(),
                reason: "r".into(),
            },
            &["agent 4", "segment 8", "node N9"],
        ),
        (
            Violation::JogMalformed {
                agent: 3,
                segment: 7,
                reason: "r".into(),
            },
            &["agent 4", "segment 8"],
        ),
        (
            Violation::StayNotRobust {
                agent: 3,
                node: node(),
                what: "stay",
                stay: 6.0,
                required: 8.08,
            },
            &["agent 4", "node N9", "6.000000 s", "8.080000 s"],
        ),
        (
            Violation::StayOutOfRange {
                agent: 3,
                node: node(),
                distance: 17.0,
            },
            &["agent 4", "node N9", "17.000000 m"],
        ),
        (
            Violation::RobotsTooCloseForTolerances {
                first: 0,
                second: 3,
                time: 1.0,
                distance: 2.0,
                required: 3.0,
                first_segment: 1,
                second_segment: 7,
                resolution: 0.01,
            },
            &["agents 1 and 4", "2.000 m", "3.000 m", "segments 2 and 8"],
        ),
        (
            Violation::TimingClaimMismatch {
                reported: "absent".into(),
                expected: "x".into(),
            },
            &["plan: timing is absent"],
        ),
        (
            Violation::MetricMismatch {
                metric: "full_time".into(),
                reported: 1.0,
                expected: 2.0,
            },
            &["full_time"],
        ),
    ];
    for (violation, parts) in located {
        let message = violation.to_string();
        for part in parts {
            assert!(message.contains(part), "`{part}` not in `{message}`");
        }
        // Lowercase, no trailing period (STYLE §10).
        assert!(!message.ends_with('.'), "{message}");
        assert!(
            message.chars().next().is_some_and(|c| !c.is_uppercase()),
            "{message}"
        );
    }
}

#[test]
fn report_is_viable_only_when_empty() {
    let report = VerifyReport {
        violations: vec![
            Violation::EmptyPath { agent: 0 },
            Violation::NodeMissing { node: node() },
        ],
    };
    assert!(!report.is_viable());
    assert_eq!(
        report.to_string(),
        "agent 1: empty sub-path\nnode N9: not visited by any agent"
    );
    let empty = VerifyReport {
        violations: Vec::new(),
    };
    assert!(empty.is_viable());
    assert_eq!(empty.to_string(), "viable");
}
