//! Integration tests of datamule-aco-dynamic (public API only).

mod checker;
mod errors;
mod example1;
mod generators;
mod obstacles;
mod properties;
mod shared;
mod solvers;
mod timer;
