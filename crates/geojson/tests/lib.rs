//! The GeoJSON crate's integration tests, one binary: import, projection and the round trip
//! through the planner.
mod import;
mod projection;
mod round_trip;
