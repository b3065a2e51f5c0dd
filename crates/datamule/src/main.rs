//! The `datamule` command line.
fn main() {}
