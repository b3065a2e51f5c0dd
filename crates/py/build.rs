//! No build step: the script exists so that `[build-dependencies]` (feature unification with
//! the test build, see Cargo.toml) take effect.

fn main() {}
