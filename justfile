# Thin recipes over cargo; `just ci` is exactly what CI runs (.ci/run).

# Plan the embedded paper scenario for k = 2..5 agents.
plan *ARGS:
    cargo run --release -- plan {{ARGS}}

# The whole test suite (unit, integration, property and doc tests).
test:
    cargo test --workspace

# Every property test with a random seed and more cases (CI uses the fixed seed of
# .cargo/config.toml), then every fuzz target for MINUTES minutes each, one at a time; run it
# before a submission. `just soak 256 0` skips the fuzzing.
soak CASES="256" MINUTES="10":
    seed=$(od -An -N4 -tu4 /dev/urandom | tr -d ' '); echo "PROPTEST_RNG_SEED=$seed"; \
    PROPTEST_RNG_SEED=$seed PROPTEST_CASES={{CASES}} cargo test --workspace --release
    just fuzz {{MINUTES}}

# Every cargo-fuzz target for MINUTES minutes, one after the other (needs `cargo install
# cargo-fuzz`; nightly, or stable with RUSTC_BOOTSTRAP=1), each seeded with fuzz/corpus/TARGET
# (scenario targets also with tests/corpus and scenarios); corpora are minimized afterwards.
fuzz MINUTES="10":
    #!/usr/bin/env sh
    set -eu
    [ "{{MINUTES}}" -gt 0 ] || exit 0
    cd fuzz
    export RUSTC_BOOTSTRAP=1
    cargo fuzz build
    for target in $(cargo fuzz list); do
        mkdir -p corpus/$target
        case $target in
            scenario_pipeline|outputs) seeds="../tests/corpus ../scenarios" ;;
            *) seeds="" ;;
        esac
        cargo fuzz run $target corpus/$target $seeds -- -max_len=16384 \
            -max_total_time=$(( {{MINUTES}} * 60 ))
        cargo fuzz cmin $target corpus/$target -- -max_len=16384
    done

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
