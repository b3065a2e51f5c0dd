//! Leg alternatives remembered across sub-paths: planners that plan many sequences on one field
//! (the improved preset plans several candidate teams, which share most of their legs) ask for
//! each leg's alternatives once.

use std::collections::HashMap;
use std::sync::{Mutex, MutexGuard, PoisonError};

use datamule_geometry::DirectedCircle;

use crate::alternatives::{Alternative, alternatives_between};
use crate::shared::{CircleKey, SharedHulls, circle_key};
use crate::{AlternativeParams, NoAlternativeReason};

/// The alternatives ([`crate::leg_alternatives`]) of the legs asked for so far, for one field's
/// hulls and one set of [`AlternativeParams`], by the leg's two circles (bit for bit).
///
/// Pass the same cache to [`crate::plan_sub_path_with_legs`] and
/// [`crate::time_sub_path_with_legs`] for every sub-path planned on the field: the results are
/// bit-identical to the functions without the cache (a leg's alternatives are a function of
/// its circles, the hulls and the parameters), only a leg already asked for is not enumerated
/// again. It is `Send + Sync`; a leg two threads ask for at once may be enumerated twice, with
/// the same result.
///
/// # Examples
/// ```
/// use datamule_aco_dynamic::{AlternativeParams, LegCache};
/// let cache = LegCache::new(AlternativeParams::paper());
/// assert_eq!(cache.params(), &AlternativeParams::paper());
/// assert_eq!(cache.len(), 0);
/// ```
#[derive(Debug)]
pub struct LegCache {
    params: AlternativeParams,
    legs: Mutex<LegTable>,
}

/// A leg's alternatives, or why it has none, by the leg.
type LegTable = HashMap<LegKey, Result<Vec<Alternative>, NoAlternativeReason>>;

/// A leg's two circles.
type LegKey = [CircleKey; 2];

impl LegCache {
    /// An empty cache for legs enumerated with `params`.
    pub fn new(params: AlternativeParams) -> Self {
        LegCache {
            params,
            legs: Mutex::new(HashMap::new()),
        }
    }

    /// The parameters the cache's legs are enumerated with.
    pub fn params(&self) -> &AlternativeParams {
        &self.params
    }

    /// How many legs the cache holds.
    pub fn len(&self) -> usize {
        self.lock().len()
    }

    /// Whether the cache holds no leg.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The alternatives of the leg `from → to` on `hulls`, enumerated on the first request.
    pub(crate) fn alternatives(
        &self,
        from: &DirectedCircle,
        to: &DirectedCircle,
        hulls: &SharedHulls,
    ) -> Result<Vec<Alternative>, NoAlternativeReason> {
        let key = [circle_key(from), circle_key(to)];
        if let Some(known) = self.lock().get(&key) {
            return known.clone();
        }
        let alternatives = alternatives_between(from, to, hulls, &self.params);
        self.lock()
            .entry(key)
            .or_insert_with(|| alternatives.clone());
        alternatives
    }

    fn lock(&self) -> MutexGuard<'_, LegTable> {
        // An entry is inserted whole, so a panic elsewhere cannot leave one half-written.
        self.legs.lock().unwrap_or_else(PoisonError::into_inner)
    }
}
