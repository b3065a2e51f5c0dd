//! Waiting loops: the one way a constant-speed car waits. A whole extra loop on a circle delays
//! everything after it by that circle's period and so shifts the phase of every later node.
//!
//! - [`add_wait_before`]: when every choice of alternatives reaches a node out of radio range,
//!   Algorithm 3 waits a loop on an earlier circle and searches again.
//! - [`crate::retime_sub_path`]: the same alternatives driven with other waiting loops (how the
//!   team planner keeps robots apart).

use crate::SubPathProblem;

/// At most this many waiting loops on one circle when repairing an out-of-range arrival.
pub const MAX_WAITS_PER_CIRCLE: u32 = 8;

/// At most this many waiting loops added in all by one [`crate::plan_sub_path`] call.
pub const MAX_WAIT_REPAIRS: u32 = 64;

/// Adds one waiting loop on the latest circle before `node` whose loops move the phase at
/// `node` (a loop of radius `R_c` shifts it by `2π R_c / R_node`, nothing when that is a whole
/// number of turns) and that has fewer than [`MAX_WAITS_PER_CIRCLE`]; returns whether it could,
/// and never more than [`MAX_WAIT_REPAIRS`] in all.
pub(crate) fn add_wait_before(problem: &mut SubPathProblem, node: &str) -> bool {
    let total: u32 = problem.waits.iter().sum();
    if total >= MAX_WAIT_REPAIRS {
        return false;
    }
    let Some(target) = problem.ids().iter().position(|id| *id == node) else {
        return false;
    };
    let circles = problem.circles();
    let radius = circles[target].radius;
    let candidate = (0..target).rev().find(|&circle| {
        moves_phase(circles[circle].radius, radius)
            && problem.waits_at(circle) < MAX_WAITS_PER_CIRCLE
    });
    let Some(circle) = candidate else {
        return false;
    };
    if problem.waits.len() <= circle {
        problem.waits.resize(circle + 1, 0);
    }
    problem.waits[circle] += 1;
    true
}

/// Whether a waiting loop on a circle of radius `loop_radius` shifts the phase at a node of
/// radius `node_radius`: by `loop_radius / node_radius` turns, nothing when that is whole.
pub(crate) fn moves_phase(loop_radius: f64, node_radius: f64) -> bool {
    let turns = (loop_radius / node_radius).fract();
    turns > 1e-6 && turns < 1.0 - 1e-6
}
