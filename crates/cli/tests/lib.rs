//! The CLI's integration tests, one binary: the commands run in process (`run`) and as the
//! built `datamule` binary (exit codes, hostile input), the schemas, sweeps and the mTSP mode.

mod cli;
mod common;
mod exit_codes;
mod geojson;
mod hostile;
mod mtsp;
mod schema;
mod sweep;
