//! Integration tests of datamule-transmission through its public API.

mod errors;
mod generators;
mod properties;
mod table_1;
