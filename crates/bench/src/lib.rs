//! The criterion benchmarks of the datamule crates: `cargo bench -p datamule-bench` (all), or
//! `--bench NAME` for one of `geometry`, `visit` (timing), `rate` (transmission), `cluster`
//! (Algorithm 2), `sub_path` (Algorithms 3-5), `pipeline`, `stages` and `timer` (the library),
//! `simulate` and `outputs` (SVG, HTML). They live in a crate of their own, with criterion a
//! dev-dependency of this crate only, so that `cargo test --workspace` builds no criterion.
//! Figures are recorded in docs/benchmarks.md.
