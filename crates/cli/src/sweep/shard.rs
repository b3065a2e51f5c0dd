//! [`Shard`](crate::sweep::Shard): one piece `I/N` of a sweep, for job arrays, and
//! [`merge_shards`](crate::sweep::merge_shards), the pieces' JSON lines back in sweep order.

use std::str::FromStr;

use super::SweepError;

/// One piece `index` of `count` of a sweep (`index` in `0..count`), written `I/N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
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

    /// The file this piece's records go to: `sweep.jsonl` for the whole sweep, else
    /// `sweep-I-of-N.jsonl`.
    ///
    /// ```
    /// use datamule_cli::sweep::Shard;
    /// let shard = Shard { index: 2, count: 4 };
    /// assert_eq!(shard.file_name(), "sweep-2-of-4.jsonl");
    /// assert_eq!(Shard::from_file_name("sweep-2-of-4.jsonl"), Some(shard));
    /// assert_eq!(Shard::WHOLE.file_name(), "sweep.jsonl");
    /// assert_eq!(Shard::from_file_name("sweep-4-of-4.jsonl"), None);
    /// ```
    pub fn file_name(&self) -> String {
        if *self == Shard::WHOLE {
            "sweep.jsonl".to_owned()
        } else {
            format!("sweep-{}-of-{}.jsonl", self.index, self.count)
        }
    }

    /// The piece whose records [`file_name`](Shard::file_name) names (`sweep-I-of-N.jsonl`).
    pub fn from_file_name(name: &str) -> Option<Shard> {
        let (index, count) = name
            .strip_prefix("sweep-")?
            .strip_suffix(".jsonl")?
            .split_once("-of-")?;
        format!("{index}/{count}").parse().ok()
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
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

/// Merges the outputs of every piece `0/N .. N-1/N` of one sweep into the JSON lines of the
/// unsharded sweep: piece `I` holds the runs at positions `I, I + N, I + 2N, ...`, so run `r` is
/// line `r / N` of piece `r % N`. Lines are kept byte for byte (blank lines dropped), so with
/// `--no-timing` the result equals the unsharded `sweep.jsonl`.
///
/// # Errors
/// [`SweepError::ShardSet`] when the pieces are not `0..N` of one `N` exactly once, or their
/// line counts cannot come from one sweep (piece `I` has one line more than piece `J > I` at
/// most, and never fewer).
///
/// ```
/// use datamule_cli::sweep::{Shard, merge_shards};
/// let piece = |index| Shard { index, count: 2 };
/// let merged = merge_shards(&[(piece(1), "b\nd\n"), (piece(0), "a\nc\ne\n")])?;
/// assert_eq!(merged, "a\nb\nc\nd\ne\n");
/// assert!(merge_shards(&[(piece(0), "a\n")]).is_err()); // 1/2 is missing
/// # Ok::<(), datamule_cli::sweep::SweepError>(())
/// ```
pub fn merge_shards(pieces: &[(Shard, &str)]) -> Result<String, SweepError> {
    let problem = |problem: String| SweepError::ShardSet { problem };
    let Some(count) = pieces.first().map(|(shard, _)| shard.count) else {
        return Err(problem("no shard outputs given".to_owned()));
    };
    let mut lines: Vec<Option<Vec<&str>>> = vec![None; count];
    for (shard, text) in pieces {
        if shard.count != count {
            return Err(problem(format!(
                "{shard} and {}/{count} are pieces of different splits",
                pieces[0].0.index
            )));
        }
        let slot = &mut lines[shard.index];
        if slot.is_some() {
            return Err(problem(format!("{shard} is given twice")));
        }
        *slot = Some(text.lines().filter(|l| !l.trim().is_empty()).collect());
    }
    let lines: Vec<Vec<&str>> = lines
        .into_iter()
        .enumerate()
        .map(|(index, piece)| {
            piece.ok_or_else(|| {
                problem(format!(
                    "{} is missing (give every piece, sweep-0-of-{count}.jsonl to sweep-{}-of-{count}.jsonl)",
                    Shard { index, count },
                    count - 1
                ))
            })
        })
        .collect::<Result<_, _>>()?;
    let first = lines[0].len();
    for (index, piece) in lines.iter().enumerate() {
        let previous = if index == 0 {
            first
        } else {
            lines[index - 1].len()
        };
        if piece.len() > previous || piece.len() + 1 < first {
            return Err(problem(format!(
                "{} has {} runs but 0/{count} has {first}: an unfinished or foreign piece",
                Shard { index, count },
                piece.len()
            )));
        }
    }
    let mut merged = String::new();
    for row in 0..first {
        for piece in lines.iter().filter_map(|piece| piece.get(row)) {
            merged.push_str(piece);
            merged.push('\n');
        }
    }
    Ok(merged)
}
