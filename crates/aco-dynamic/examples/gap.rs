//! ACO vs exact gap (placeholder).
fn main() {}
