//! [`Shard`](crate::sweep::Shard): one piece `I/N` of a sweep, for job arrays.

use std::str::FromStr;

use super::SweepError;

/// One piece `index` of `count` of a sweep (`index` in `0..count`), written `I/N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This piece, `0..count`.
    pub index: usize,
    /// How many pieces.
    pub count: usize,
}

impl Shard {
    /// The whole sweep, `0/1`.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Whether run number `run` (its position in [`runs`](fn@crate::sweep::runs)) belongs to this piece.
    pub fn keeps(&self, run: usize) -> bool {
        run % self.count == self.index
    }
}

impl FromStr for Shard {
    type Err = SweepError;

    fn from_str(text: &str) -> Result<Self, SweepError> {
        let bad = || SweepError::BadShard {
            text: text.to_owned(),
        };
        let (index, count) = text.split_once('/').ok_or_else(bad)?;
        let index: usize = index.trim().parse().map_err(|_| bad())?;
        let count: usize = count.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}
