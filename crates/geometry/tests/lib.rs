//! Integration tests of datamule-geometry through its public API (one binary, modules below).

#[path = "../src/generators.rs"]
#[allow(dead_code)]
mod generators;

mod oracle;

mod hull_index;
mod hull_properties;
mod hull_tangents;
mod queries;
mod tangents;
