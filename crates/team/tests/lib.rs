//! The team crate's integration tests, one binary: closest approach and the resolver.
mod approach;
mod resolve;
