//! The traversal stack: a small array on the call stack that spills to the heap only when a
//! traversal needs more entries than it holds.
//!
//! A 4-wide traversal pushes up to three entries per level, so a bound for every tree the build can
//! produce would be a few hundred entries, all of them cleared on every query. The scenes met in
//! practice need far fewer (a ray through a tree of a million items rarely holds more than a dozen),
//! so the array is sized for those and the rare deeper query continues on the heap.

/// Entries held without touching the heap.
const INLINE: usize = 16;

/// A LIFO stack of `T`: the first [`INLINE`] entries in place, the rest in a vector that is
/// allocated only if it is ever needed.
#[derive(Debug)]
pub(crate) struct Stack<T> {
    inline: [T; INLINE],
    len: usize,
    spill: Vec<T>,
}

impl<T: Copy + Default> Stack<T> {
    /// An empty stack.
    #[inline(always)]
    pub fn new() -> Stack<T> {
        Stack {
            inline: [T::default(); INLINE],
            len: 0,
            spill: Vec::new(),
        }
    }

    /// Pushes `e`.
    #[inline(always)]
    pub fn push(&mut self, e: T) {
        if self.len < INLINE {
            self.inline[self.len] = e;
        } else {
            self.spill.push(e);
        }
        self.len += 1;
    }

    /// Pops the last entry pushed.
    #[inline(always)]
    pub fn pop(&mut self) -> Option<T> {
        if self.len == 0 {
            return None;
        }
        self.len -= 1;
        if self.len < INLINE {
            Some(self.inline[self.len])
        } else {
            self.spill.pop()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spills_past_the_array_and_pops_in_order() {
        let mut s = Stack::new();
        assert_eq!(s.pop(), None);
        let n = 3 * INLINE as u32 + 5;
        for round in 0..2 {
            for i in 0..n {
                s.push(i + round);
            }
            for i in (0..n).rev() {
                assert_eq!(s.pop(), Some(i + round));
            }
            assert_eq!(s.pop(), None);
        }
        assert!(s.spill.capacity() > 0, "the spill vector was used");
    }
}
