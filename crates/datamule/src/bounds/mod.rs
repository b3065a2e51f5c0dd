//! What no plan can beat, and the best plan of the model on small fields: the lower bounds on
//! the full collection time and the exact optimum. Nothing here plans a mission; the planner
//! (`crate::plan`) calls only [`exact`], for the improved preset's exact finalist, and the
//! CLI's `plan` prints the bounds beside each plan.
//!
//! - [`lower`]: the plain and the assignment bound, valid for every viable plan
//!   (`docs/lower-bound.md`).
//! - [`model`]: the model bound, valid for every plan made of the model's legs and stays.
//! - [`legs`]: every leg's alternatives between every pair of circles and the least stay on a
//!   circle, shared by [`model`] and [`exact`].
//! - [`exact`]: the model's optimum for `n ≤ 8`, `k ≤ 3` (`docs/exact.md`).

pub mod exact;
pub mod legs;
pub mod lower;
pub mod model;

pub use exact::{ExactOptimum, exact_optimum, exact_optimum_capped};
pub use lower::{LowerBound, LowerBoundError, lower_bound, ratio};
pub use model::{ModelBound, model_bound};
