//! Fixed-width bitsets over the dense individual numbering. Up to 256 individuals live
//! inline (no allocation: the apartment has ~100); larger worlds use the heap.

const INLINE: usize = 4;

/// A bitset of individuals.
#[derive(Debug, PartialEq, Eq, Hash)]
pub struct Bits {
    inline: [u64; INLINE],
    heap: Option<Box<[u64]>>,
    words: usize,
}

impl Default for Bits {
    /// The set over no individual.
    fn default() -> Bits {
        Bits::empty(0)
    }
}

impl Clone for Bits {
    fn clone(&self) -> Bits {
        Bits {
            inline: self.inline,
            heap: self.heap.clone(),
            words: self.words,
        }
    }

    /// Reuses this set's storage when it has the same width (the arenas copy sets into slots
    /// that held sets of the same world).
    fn clone_from(&mut self, source: &Bits) {
        match (&mut self.heap, &source.heap) {
            (Some(mine), Some(theirs)) if mine.len() == theirs.len() => {
                mine.copy_from_slice(theirs);
            }
            _ => *self = source.clone(),
        }
        self.inline = source.inline;
        self.words = source.words;
    }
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

    /// The words (64 members each, member `i` in word `i / 64`, bit `i % 64`).
    #[inline]
    pub(crate) fn words(&self) -> &[u64] {
        match &self.heap {
            Some(h) => h,
            None => &self.inline[..self.words],
        }
    }

    /// The words, for writing.
    #[inline]
    pub(crate) fn words_mut(&mut self) -> &mut [u64] {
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

    /// True when some member of `self` is in `a` and not in `b`.
    #[inline]
    pub fn any_and_not(&self, a: &Bits, b: &Bits) -> bool {
        let (s, a, b) = (self.words(), a.words(), b.words());
        (0..s.len()).any(|i| s[i] & a[i] & !b[i] != 0)
    }

    /// True when some member of `self` is not in `a`.
    #[inline]
    pub fn any_not(&self, a: &Bits) -> bool {
        self.words().iter().zip(a.words()).any(|(s, a)| s & !a != 0)
    }

    /// Number of members of `self` not in `other`, or some number ≥ `cap` when there are
    /// that many.
    #[inline]
    pub fn count_and_not_up_to(&self, other: &Bits, cap: usize) -> usize {
        let mut n = 0;
        for (a, b) in self.words().iter().zip(other.words()) {
            n += (a & !b).count_ones() as usize;
            if n >= cap {
                return n;
            }
        }
        n
    }

    /// True when `self` and `other` share a member.
    #[inline]
    pub fn intersects(&self, other: &Bits) -> bool {
        self.words()
            .iter()
            .zip(other.words())
            .any(|(a, b)| a & b != 0)
    }

    /// True when every member of `self` is in `other`.
    #[inline]
    pub fn is_subset(&self, other: &Bits) -> bool {
        !self.any_not(other)
    }

    /// Number of members, or some number ≥ `cap` when there are that many (a cheap "more
    /// than a few?").
    #[inline]
    pub fn count_up_to(&self, cap: usize) -> usize {
        let mut n = 0;
        for w in self.words() {
            n += w.count_ones() as usize;
            if n >= cap {
                return n;
            }
        }
        n
    }

    /// The only member, if there is exactly one.
    #[inline]
    pub fn single(&self) -> Option<usize> {
        let mut found = None;
        for (i, w) in self.words().iter().enumerate() {
            if *w == 0 {
                continue;
            }
            if found.is_some() || w.count_ones() > 1 {
                return None;
            }
            found = Some(i * 64 + w.trailing_zeros() as usize);
        }
        found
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

    #[test]
    fn set_relations_and_reused_copies() {
        for n in [100, 1000] {
            let of = |xs: &[usize]| {
                let mut b = Bits::empty(n);
                xs.iter().for_each(|x| b.set(*x));
                b
            };
            let (a, b, c) = (of(&[1, 70, 99]), of(&[70, 99]), of(&[99]));
            assert!(a.any_and_not(&b, &c), "70 is in a and b, not c");
            assert!(!c.any_and_not(&b, &c));
            assert!(a.any_not(&b) && !b.any_not(&a));
            assert!(b.is_subset(&a) && !a.is_subset(&b));
            assert!(a.intersects(&c) && !of(&[1]).intersects(&c));
            assert!(a.count_up_to(2) >= 2);
            assert_eq!(a.count_and_not_up_to(&b, 9), 1);
            assert!(a.count_and_not_up_to(&c, 2) >= 2);
            assert_eq!(a.count_up_to(9), 3);
            assert_eq!(c.single(), Some(99));
            assert_eq!(a.single(), None);
            assert_eq!(Bits::empty(n).single(), None);
            let mut copy = Bits::full(n);
            copy.clone_from(&a);
            assert_eq!(copy, a);
        }
    }
}
