//! Integration tests of datamule-aco-cluster through its public API.

mod cluster;
mod cost;
mod errors;
mod generators;
mod local_search;
mod mtsp;
