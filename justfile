# Thin recipes over cargo; `just ci` is exactly what CI runs (.ci/run).

# Plan the embedded paper scenario for k = 2..5 agents.
plan *ARGS:
    cargo run --release -- plan {{ARGS}}

# The whole test suite (unit, integration, property and doc tests).
test:
    cargo test --workspace

# Benchmarks (criterion).
bench:
    cargo bench --workspace

# Format check and clippy with warnings denied.
lint:
    cargo fmt --all -- --check
    cargo clippy --workspace --all-targets -- -D warnings

# Exactly what CI runs.
ci:
    .ci/run
