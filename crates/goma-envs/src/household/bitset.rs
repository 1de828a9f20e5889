//! A set of small indices for plan states: one machine word inline while every index is below
//! 64 (a copy, no allocation, the common case), words on the heap beyond. The planner's counts
//! (closed containers) come from the episode file, so no width is fixed.

/// A set of indices. Sets made by [`BitSet::with_capacity`] for the same capacity compare and
/// hash alike whatever is inserted below it.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub(crate) enum BitSet {
    /// Indices below 64.
    Word(u64),
    /// Any indices: bit `i % 64` of word `i / 64`.
    Words(Box<[u64]>),
}

impl BitSet {
    /// The empty set, able to hold indices below `capacity` without growing.
    pub(crate) fn with_capacity(capacity: usize) -> Self {
        if capacity <= 64 {
            Self::Word(0)
        } else {
            Self::Words(vec![0; capacity.div_ceil(64)].into_boxed_slice())
        }
    }

    /// Whether `i` is in the set.
    pub(crate) fn contains(&self, i: usize) -> bool {
        match self {
            Self::Word(w) => i < 64 && (w >> i) & 1 == 1,
            Self::Words(ws) => ws.get(i / 64).is_some_and(|w| (w >> (i % 64)) & 1 == 1),
        }
    }

    /// This set with `i` added (growing if `i` is past its capacity).
    #[must_use]
    pub(crate) fn with(&self, i: usize) -> Self {
        match self {
            Self::Word(w) if i < 64 => Self::Word(w | 1 << i),
            Self::Word(w) => {
                let mut ws = vec![0; i / 64 + 1];
                ws[0] = *w;
                ws[i / 64] |= 1 << (i % 64);
                Self::Words(ws.into_boxed_slice())
            }
            Self::Words(ws) => {
                let mut ws = ws.to_vec();
                if ws.len() <= i / 64 {
                    ws.resize(i / 64 + 1, 0);
                }
                ws[i / 64] |= 1 << (i % 64);
                Self::Words(ws.into_boxed_slice())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::BitSet;

    #[test]
    fn holds_any_index_inline_or_on_the_heap() {
        for capacity in [0, 31, 32, 64, 65, 200] {
            let mut s = BitSet::with_capacity(capacity);
            for i in [0, 31, 32, 33, 63, 64, 65, 127, 128, 199] {
                assert!(!s.contains(i), "{capacity}: {i}");
                s = s.with(i);
                assert!(s.contains(i), "{capacity}: {i}");
                assert!(!s.contains(i + 1000));
            }
            assert!(!s.contains(1) && !s.contains(66));
        }
        assert_eq!(BitSet::with_capacity(64), BitSet::Word(0));
        assert_eq!(BitSet::with_capacity(80).with(70), BitSet::with_capacity(80).with(70));
        assert_ne!(BitSet::with_capacity(80).with(70), BitSet::with_capacity(80).with(71));
    }
}
