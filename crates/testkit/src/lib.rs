//! Test support shared by the datamule crates (a dev-dependency only).
//!
//! [`proptest_config`] is the one proptest configuration of the workspace: each property states
//! how many cases it runs by default, and `PROPTEST_CASES` overrides every one of them at once
//! (`PROPTEST_CASES=2000 cargo test --workspace` for a deep sweep, `PROPTEST_CASES=4` for a
//! quick one). [`outputs`] checks that the CLI's figures, pages and tables parse;
//! [`fixtures`] holds the small scenario the crates' tests share.
//!
//! ```
//! let config = datamule_testkit::proptest_config(64);
//! match std::env::var("PROPTEST_CASES") {
//!     Ok(cases) => assert_eq!(config.cases.to_string(), cases),
//!     Err(_) => assert_eq!(config.cases, 64),
//! }
//! ```

use proptest::test_runner::{Config, FileFailurePersistence};

/// Scenario texts shared by the crates' tests.
pub mod fixtures;
/// Checks that outputs (SVG, HTML, CSV) parse.
pub mod outputs;

/// `default_cases` cases, or `PROPTEST_CASES` when it is set to a number.
pub fn proptest_config(default_cases: u32) -> Config {
    Config {
        cases: cases_from(
            std::env::var("PROPTEST_CASES").ok().as_deref(),
            default_cases,
        ),
        ..Config::default()
    }
}

/// [`proptest_config`] with shrunk failures saved to `path` (relative to the package root), so
/// that they are replayed first from then on.
pub fn proptest_config_saving_to(default_cases: u32, path: &'static str) -> Config {
    Config {
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(path))),
        ..proptest_config(default_cases)
    }
}

/// The case count: `value` when it parses as a number, `default_cases` otherwise.
fn cases_from(value: Option<&str>, default_cases: u32) -> u32 {
    value
        .and_then(|text| text.trim().parse().ok())
        .unwrap_or(default_cases)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_environment_overrides_the_default() {
        assert_eq!(cases_from(Some("12"), 256), 12);
        assert_eq!(cases_from(Some(" 7 "), 256), 7);
    }

    #[test]
    fn without_a_number_the_default_holds() {
        assert_eq!(cases_from(None, 256), 256);
        assert_eq!(cases_from(Some("many"), 256), 256);
    }
}

/// The example in the crate's README, run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
