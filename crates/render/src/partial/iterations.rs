//! Sets of SPPM iteration indices, kept exactly as sorted disjoint half-open ranges, and the shards a
//! render splits into.
//!
//! A partial file stores the set of iterations its sums cover, so any split (contiguous ranges,
//! interleaved `i = K mod N`, checkpoints resumed any number of times) merges and reports what is
//! missing without guessing.

use std::fmt;
use std::ops::Range;

/// A set of iteration indices as sorted, disjoint, non-adjacent, non-empty half-open ranges.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct IterationSet {
    ranges: Vec<Range<u32>>,
}

impl IterationSet {
    /// The empty set.
    pub fn new() -> IterationSet {
        IterationSet::default()
    }

    /// All iterations of `range`.
    pub fn from_range(range: Range<u32>) -> IterationSet {
        let mut s = IterationSet::new();
        s.insert(range);
        s
    }

    /// The union of `ranges` (in any order, overlapping or not).
    pub fn from_ranges(ranges: impl IntoIterator<Item = Range<u32>>) -> IterationSet {
        let mut s = IterationSet::new();
        for r in ranges {
            s.insert(r);
        }
        s
    }

    /// The ranges, sorted, disjoint and non-adjacent.
    pub fn ranges(&self) -> &[Range<u32>] {
        &self.ranges
    }

    /// Number of iterations in the set.
    pub fn len(&self) -> u64 {
        self.ranges.iter().map(|r| u64::from(r.end - r.start)).sum()
    }

    /// True if the set holds no iteration.
    pub fn is_empty(&self) -> bool {
        self.ranges.is_empty()
    }

    /// One past the largest iteration (0 for the empty set).
    pub fn end(&self) -> u32 {
        self.ranges.last().map_or(0, |r| r.end)
    }

    /// True if iteration `i` is in the set.
    pub fn contains(&self, i: u32) -> bool {
        self.ranges.iter().any(|r| r.contains(&i))
    }

    /// Adds the iterations of `range` (an empty range adds nothing).
    pub fn insert(&mut self, range: Range<u32>) {
        if range.start >= range.end {
            return;
        }
        let (mut start, mut end) = (range.start, range.end);
        // Ranges that overlap or touch the new one are absorbed into it.
        let mut kept = Vec::with_capacity(self.ranges.len() + 1);
        let mut placed = false;
        for r in self.ranges.drain(..) {
            if r.end < start {
                kept.push(r);
            } else if r.start > end {
                if !placed {
                    kept.push(start..end);
                    placed = true;
                }
                kept.push(r);
            } else {
                start = start.min(r.start);
                end = end.max(r.end);
            }
        }
        if !placed {
            kept.push(start..end);
        }
        self.ranges = kept;
    }

    /// The union of both sets.
    pub fn union(&self, other: &IterationSet) -> IterationSet {
        let mut s = self.clone();
        for r in &other.ranges {
            s.insert(r.clone());
        }
        s
    }

    /// The iterations both sets hold.
    pub fn intersection(&self, other: &IterationSet) -> IterationSet {
        let mut out = IterationSet::new();
        for a in &self.ranges {
            for b in &other.ranges {
                out.insert(a.start.max(b.start)..a.end.min(b.end));
            }
        }
        out
    }

    /// The iterations of `self` that are not in `other`.
    pub fn difference(&self, other: &IterationSet) -> IterationSet {
        let mut out = IterationSet::new();
        for a in &self.ranges {
            let mut start = a.start;
            for b in &other.ranges {
                if b.end <= start || b.start >= a.end {
                    continue;
                }
                out.insert(start..b.start.max(start));
                start = b.end;
                if start >= a.end {
                    break;
                }
            }
            out.insert(start..a.end);
        }
        out
    }

    /// True if every iteration of `other` is in `self`.
    pub fn includes(&self, other: &IterationSet) -> bool {
        other.difference(self).is_empty()
    }
}

impl fmt::Display for IterationSet {
    /// `0..4, 8..9` (half-open ranges); `none` for the empty set.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.ranges.is_empty() {
            return write!(f, "none");
        }
        for (k, r) in self.ranges.iter().enumerate() {
            if k > 0 {
                write!(f, ", ")?;
            }
            write!(f, "{}..{}", r.start, r.end)?;
        }
        Ok(())
    }
}

/// How a render's iterations are dealt out to shards.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShardMode {
    /// Shard K of N renders one contiguous block, [K I / N, (K + 1) I / N).
    Contiguous,
    /// Shard K of N renders the iterations i with i mod N = K.
    Interleaved,
}

/// Shard `index` (0-based) of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which shard, 0 <= index < count.
    pub index: u32,
    /// How many shards.
    pub count: u32,
    /// How iterations are dealt out.
    pub mode: ShardMode,
}

impl Shard {
    /// Parses `K/N` (0 <= K < N).
    pub fn parse(s: &str, mode: ShardMode) -> Result<Shard, String> {
        let (k, n) = s
            .split_once('/')
            .ok_or_else(|| format!("expected K/N (e.g. 0/4), found '{s}'"))?;
        let index: u32 = k
            .trim()
            .parse()
            .map_err(|_| format!("bad shard index in '{s}'"))?;
        let count: u32 = n
            .trim()
            .parse()
            .map_err(|_| format!("bad shard count in '{s}'"))?;
        if count == 0 || index >= count {
            return Err(format!(
                "shard '{s}': need 0 <= K < N (shards are numbered from 0)"
            ));
        }
        Ok(Shard { index, count, mode })
    }

    /// The iterations of this shard out of `total`.
    pub fn iterations(&self, total: u32) -> IterationSet {
        let (k, n, t) = (
            u64::from(self.index),
            u64::from(self.count),
            u64::from(total),
        );
        match self.mode {
            ShardMode::Contiguous => {
                IterationSet::from_range((k * t / n) as u32..((k + 1) * t / n) as u32)
            }
            ShardMode::Interleaved => IterationSet::from_ranges(
                (self.index..total)
                    .step_by(self.count as usize)
                    .map(|i| i..i + 1),
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(r: &[(u32, u32)]) -> IterationSet {
        IterationSet::from_ranges(r.iter().map(|&(a, b)| a..b))
    }

    #[test]
    fn insert_normalises_overlapping_and_touching_ranges() {
        let s = set(&[(8, 10), (0, 2), (2, 4), (12, 12), (9, 11), (20, 21)]);
        assert_eq!(s.ranges(), &[0..4, 8..11, 20..21]);
        assert_eq!(s.len(), 8);
        assert_eq!(s.to_string(), "0..4, 8..11, 20..21");
        assert_eq!(IterationSet::new().to_string(), "none");
        assert!(s.contains(3) && !s.contains(4) && s.contains(20));
        let s = set(&[(5, 6), (0, 30)]);
        assert_eq!(s, IterationSet::from_range(0..30));
        assert_eq!(s.len(), 30);
    }

    #[test]
    fn set_algebra() {
        let a = set(&[(0, 10), (20, 30)]);
        let b = set(&[(5, 25)]);
        assert_eq!(a.intersection(&b), set(&[(5, 10), (20, 25)]));
        assert_eq!(a.difference(&b), set(&[(0, 5), (25, 30)]));
        assert_eq!(b.difference(&a), set(&[(10, 20)]));
        assert_eq!(a.union(&b), set(&[(0, 30)]));
        assert!(set(&[(0, 30)]).includes(&a));
        assert!(!a.includes(&b));
        let holes = set(&[(1, 2), (3, 4), (6, 9)]);
        assert_eq!(
            set(&[(0, 10)]).difference(&holes),
            set(&[(0, 1), (2, 3), (4, 6), (9, 10)])
        );
    }

    #[test]
    fn shards_partition_the_iterations() {
        for mode in [ShardMode::Contiguous, ShardMode::Interleaved] {
            for n in 1..9 {
                for total in [0, 1, 5, 14, 100] {
                    let mut all = IterationSet::new();
                    let mut count = 0;
                    for k in 0..n {
                        let s = Shard {
                            index: k,
                            count: n,
                            mode,
                        }
                        .iterations(total);
                        assert!(all.intersection(&s).is_empty());
                        count += s.len();
                        all = all.union(&s);
                    }
                    assert_eq!(count, u64::from(total));
                    assert_eq!(all, IterationSet::from_range(0..total));
                }
            }
        }
        let s = Shard::parse("2/3", ShardMode::Interleaved).unwrap();
        assert_eq!(s.iterations(10), set(&[(2, 3), (5, 6), (8, 9)]));
        let s = Shard::parse("1/3", ShardMode::Contiguous).unwrap();
        assert_eq!(s.iterations(14), set(&[(4, 9)]));
        for bad in ["3/3", "1", "a/2", "0/0", "-1/2"] {
            assert!(Shard::parse(bad, ShardMode::Contiguous).is_err(), "{bad}");
        }
    }
}
