//! The cross-crate suite: verifier mutation tests, the hostile-input corpus, the property suite
//! (random scenarios → plan → verifier) and determinism.

mod suite {
    pub mod architecture;
    pub mod command;
    pub mod corpus;
    pub mod determinism;
    pub mod estimates;
    pub mod exact;
    pub mod fixtures;
    pub mod generators;
    pub mod large;
    pub mod lower_bound;
    pub mod mutation;
    pub mod priorities;
    pub mod properties;
    pub mod replan;
    pub mod start_data;
    pub mod team;
    pub mod time_buffers;
    pub mod timing_margin;
    pub mod verifier_agreement;
}
