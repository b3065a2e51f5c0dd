//! Integration tests of datamule-timing through its public API.

mod edges;
mod errors;
mod generators;
mod loops;
mod phases;
mod properties;
