# Thin recipes over cargo; `just ci` is exactly what CI runs (.ci/run).

# Plan the embedded paper scenario for k = 2..5 agents.
plan *ARGS:
    cargo run --release -- plan {{ARGS}}

# The whole test suite (unit, integration, property and doc tests).
test:
    cargo test --workspace

# Every property test with a random seed and more cases (CI uses the fixed seed of
# .cargo/config.toml); run it before a submission.
soak CASES="256":
    seed=$(od -An -N4 -tu4 /dev/urandom | tr -d ' '); echo "PROPTEST_RNG_SEED=$seed"; \
    PROPTEST_RNG_SEED=$seed PROPTEST_CASES={{CASES}} cargo test --workspace --release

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
