//! Fixed-width bitsets over the dense individual numbering. Up to 256 individuals live
//! inline (no allocation: the apartment has ~100); larger worlds use the heap.

const INLINE: usize = 4;

/// A bitset of individuals.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Bits {
    inline: [u64; INLINE],
    heap: Option<Box<[u64]>>,
    words: usize,
}

impl Bits {
    /// No individual.
    pub fn empty(n: usize) -> Bits {
        let words = n.div_ceil(64);
        Bits {
            inline: [0; INLINE],
            heap: (words > INLINE).then(|| vec![0; words].into_boxed_slice()),
            words,
        }
    }

    /// Every individual of `n`.
    pub fn full(n: usize) -> Bits {
        let mut b = Bits::empty(n);
        for (i, w) in b.words_mut().iter_mut().enumerate() {
            let left = n - i * 64;
            *w = if left >= 64 {
                u64::MAX
            } else {
                (1u64 << left) - 1
            };
        }
        b
    }

    #[inline]
    fn words(&self) -> &[u64] {
        match &self.heap {
            Some(h) => h,
            None => &self.inline[..self.words],
        }
    }

    #[inline]
    fn words_mut(&mut self) -> &mut [u64] {
        match &mut self.heap {
            Some(h) => h,
            None => &mut self.inline[..self.words],
        }
    }

    /// Adds `i`.
    #[inline]
    pub fn set(&mut self, i: usize) {
        self.words_mut()[i / 64] |= 1 << (i % 64);
    }

    /// Removes `i`.
    #[inline]
    pub fn clear(&mut self, i: usize) {
        self.words_mut()[i / 64] &= !(1 << (i % 64));
    }

    /// True when `i` is in.
    #[inline]
    pub fn get(&self, i: usize) -> bool {
        self.words()[i / 64] & (1 << (i % 64)) != 0
    }

    /// Keeps only what is also in `other`; true when something was removed.
    #[inline]
    pub fn and_with(&mut self, other: &Bits) -> bool {
        let mut changed = false;
        for (a, b) in self.words_mut().iter_mut().zip(other.words()) {
            let n = *a & *b;
            changed |= n != *a;
            *a = n;
        }
        changed
    }

    /// Adds what is in `other`.
    #[inline]
    pub fn or_with(&mut self, other: &Bits) {
        for (a, b) in self.words_mut().iter_mut().zip(other.words()) {
            *a |= *b;
        }
    }

    /// Removes what is in `other`.
    #[inline]
    pub fn and_not(&mut self, other: &Bits) {
        for (a, b) in self.words_mut().iter_mut().zip(other.words()) {
            *a &= !*b;
        }
    }

    /// Number of members.
    #[inline]
    pub fn count(&self) -> usize {
        self.words().iter().map(|w| w.count_ones() as usize).sum()
    }

    /// True when nothing is in.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.words().iter().all(|w| *w == 0)
    }

    /// Empties the set.
    #[inline]
    pub fn clear_all(&mut self) {
        self.words_mut().iter_mut().for_each(|w| *w = 0);
    }

    /// The members, in increasing order.
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.words().iter().enumerate().flat_map(|(i, w)| {
            let mut w = *w;
            std::iter::from_fn(move || {
                if w == 0 {
                    return None;
                }
                let t = w.trailing_zeros() as usize;
                w &= w - 1;
                Some(i * 64 + t)
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bitset_basics_inline_and_heap() {
        for n in [130, 1000] {
            let mut b = Bits::empty(n);
            b.set(0);
            b.set(64);
            b.set(129);
            assert_eq!(b.iter().collect::<Vec<_>>(), vec![0, 64, 129]);
            assert_eq!(b.count(), 3);
            let full = Bits::full(n);
            assert_eq!(full.count(), n);
            let mut c = full.clone();
            assert!(c.and_with(&b));
            assert_eq!(c, b);
            b.clear(64);
            assert!(!b.get(64));
            b.clear_all();
            assert!(b.is_empty());
        }
    }
}
