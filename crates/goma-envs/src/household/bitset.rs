//! Sets of small indices for plan states. The planner's counts (closed containers) come from
//! the episode file, so no width is fixed: it plans with a `u32` when every index fits (a copy,
//! the common case and as fast as before) and with [`Wide`] words on the heap beyond.

use std::fmt::Debug;
use std::hash::Hash;

/// A set of indices below the capacity it was made for.
pub(crate) trait BitSet: Clone + Eq + Hash + Debug {
    /// The empty set; `None` when `capacity` indices do not fit this type.
    fn empty(capacity: usize) -> Option<Self>;
    /// Whether `i` is in the set.
    fn contains(&self, i: usize) -> bool;
    /// This set with `i` added (`i` below the capacity it was made for).
    #[must_use]
    fn with(&self, i: usize) -> Self;
}

impl BitSet for u32 {
    fn empty(capacity: usize) -> Option<Self> {
        (capacity <= 32).then_some(0)
    }

    fn contains(&self, i: usize) -> bool {
        i < 32 && (self >> i) & 1 == 1
    }

    fn with(&self, i: usize) -> Self {
        self | 1u32.checked_shl(i as u32).expect("an index within the capacity")
    }
}

/// Any number of indices: bit `i % 64` of word `i / 64`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub(crate) struct Wide(Box<[u64]>);

impl BitSet for Wide {
    fn empty(capacity: usize) -> Option<Self> {
        Some(Wide(vec![0; capacity.div_ceil(64)].into_boxed_slice()))
    }

    fn contains(&self, i: usize) -> bool {
        self.0.get(i / 64).is_some_and(|w| (w >> (i % 64)) & 1 == 1)
    }

    fn with(&self, i: usize) -> Self {
        let mut words = self.0.clone();
        words[i / 64] |= 1 << (i % 64);
        Wide(words)
    }
}

#[cfg(test)]
mod tests {
    use super::{BitSet, Wide};

    fn round_trip<B: BitSet>(capacity: usize) {
        let mut s = B::empty(capacity).expect("fits");
        let mut indices: Vec<usize> = (0..capacity).step_by(7).collect();
        indices.extend(capacity.checked_sub(1).filter(|last| last % 7 != 0));
        for i in indices {
            assert!(!s.contains(i), "{capacity}: {i}");
            s = s.with(i);
            assert!(s.contains(i) && !s.contains(i + 1000), "{capacity}: {i}");
        }
        assert!(!s.contains(1) && !s.contains(capacity));
    }

    #[test]
    fn holds_every_index_below_its_capacity() {
        for capacity in [0, 1, 31, 32] {
            round_trip::<u32>(capacity);
        }
        assert_eq!(u32::empty(33), None);
        for capacity in [0, 1, 33, 64, 65, 200] {
            round_trip::<Wide>(capacity);
        }
        assert_eq!(Wide::empty(80).unwrap().with(70), Wide::empty(80).unwrap().with(70));
        assert_ne!(Wide::empty(80).unwrap().with(70), Wide::empty(80).unwrap().with(71));
    }
}
