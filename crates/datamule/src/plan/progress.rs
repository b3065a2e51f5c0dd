//! How far a planning run has got, for progress bars.

/// How far a planning run has got, for progress bars.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// Algorithm 2 is about to run.
    Clustering,
    /// The improved preset: the paper preset's plan (its reference) is about to be made.
    Reference,
    /// The improved preset's search on the route timer has spent `permille` thousandths of its
    /// stay budget (rising; 1000 when the search ends, which may be before the budget is spent).
    Search {
        /// Share of the budget spent, 0 to 1000.
        permille: u32,
    },
    /// The sub-path of agent `agent` (0-based) of `agents` is about to be planned.
    SubPath {
        /// The agent index.
        agent: usize,
        /// The number of agents.
        agents: usize,
    },
    /// The plan is complete.
    Done,
}
