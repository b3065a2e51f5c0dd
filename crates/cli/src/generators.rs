//! Shared proptest settings for the crate's property tests.

use proptest::prelude::ProptestConfig;

/// `default_cases` cases, or `PROPTEST_CASES` when it is set (for deep sweeps).
pub(crate) fn config(default_cases: u32) -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|value| value.parse().ok())
        .unwrap_or(default_cases);
    ProptestConfig::with_cases(cases)
}
