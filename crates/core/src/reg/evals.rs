//! The evaluations of a search's nodes, kept in three arenas instead of four vectors per node:
//! a child's evaluation is its parent's copied to the end of the arenas and extended by one
//! triple, so evaluating a node allocates nothing once the arenas have grown (they are handed
//! from one search to the next with the other buffers).

use super::bits::Bits;
use super::matcher::Pattern;
use crate::num::u32_of;
use crate::vocab::TermId;

/// A run of consecutive items in one arena.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct Span {
    start: u32,
    len: u32,
}

impl Span {
    fn range(self) -> std::ops::Range<usize> {
        self.start as usize..(self.start + self.len) as usize
    }

    /// Number of items.
    pub(crate) fn len(self) -> usize {
        self.len as usize
    }
}

/// A node's evaluation: where its reference and domains lie in the arenas, and what the
/// search concluded from them.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Eval {
    /// Entity of each variable.
    pub vars: Span,
    /// The reference as patterns: the context, then the chosen triples in path order.
    pub patterns: Span,
    /// Unary domains of each variable (kept for the children's incremental match).
    pub unary: Span,
    /// Exact projections (empty while a variable is still to be typed).
    pub proj: Span,
    /// The first variable still to be typed.
    pub pending: Option<usize>,
    /// True when the reference singles out the target (and is complete if asked).
    pub goal: bool,
    /// Admissible estimate of the cost still needed (infinite: no goal below).
    pub h: f64,
}

/// The arenas of a search's evaluations. The bitsets are kept when cleared (`bits_len` is
/// the part in use) and overwritten in place by the next search: at a large world each one is
/// an allocation.
#[derive(Debug, Default)]
pub(crate) struct Arenas {
    vars: Vec<TermId>,
    patterns: Vec<Pattern>,
    bits: Vec<Bits>,
    bits_len: usize,
}

fn span_at(len: usize, n: usize) -> Span {
    Span {
        start: u32_of(len, "evaluation arena"),
        len: u32_of(n, "evaluation span"),
    }
}

impl Arenas {
    /// Forgets every evaluation, keeping the capacity.
    pub(crate) fn clear(&mut self) {
        self.vars.clear();
        self.patterns.clear();
        self.bits_len = 0;
    }

    /// Number of bitsets kept for reuse.
    pub(crate) fn bits_kept(&self) -> usize {
        self.bits.len()
    }

    /// Writes a copy of `source` at the end of the part in use.
    fn push_bits(&mut self, source: Option<usize>, fill: &Bits) {
        let at = self.bits_len;
        if at == self.bits.len() {
            let copy = source.map_or_else(|| fill.clone(), |i| self.bits[i].clone());
            self.bits.push(copy);
        } else {
            match source {
                Some(i) => {
                    let (before, after) = self.bits.split_at_mut(at);
                    after[0].clone_from(&before[i]);
                }
                None => self.bits[at].clone_from(fill),
            }
        }
        self.bits_len += 1;
    }

    /// Narrows the bitsets of `dst` by those of `src` (an earlier span, as long or shorter),
    /// position by position; returns the positions where the result is smaller than `src`'s
    /// set (bit `i`, for the first 64).
    pub(crate) fn narrow_by(&mut self, dst: Span, src: Span) -> u64 {
        debug_assert!(src.start < dst.start && src.len <= dst.len);
        let (before, after) = self.bits.split_at_mut(dst.start as usize);
        let mut changed = 0u64;
        for i in 0..src.len() {
            let (d, s) = (&mut after[i], &before[src.start as usize + i]);
            if s.any_not(d) && i < 64 {
                changed |= 1 << i;
            }
            d.and_with(s);
        }
        changed
    }

    /// The entities of a span of variables.
    #[inline]
    pub(crate) fn vars(&self, s: Span) -> &[TermId] {
        &self.vars[s.range()]
    }

    /// The patterns of a span.
    #[inline]
    pub(crate) fn patterns(&self, s: Span) -> &[Pattern] {
        &self.patterns[s.range()]
    }

    /// The bitsets of a span (unary domains or projections).
    #[inline]
    pub(crate) fn bits(&self, s: Span) -> &[Bits] {
        &self.bits[s.range()]
    }

    /// The patterns and, mutably, the bitsets of two spans (to match in place).
    #[inline]
    pub(crate) fn patterns_and_bits(&mut self, p: Span, b: Span) -> (&[Pattern], &mut [Bits]) {
        (&self.patterns[p.range()], &mut self.bits[b.range()])
    }

    /// Mutable bitsets of a span.
    #[inline]
    pub(crate) fn bits_mut(&mut self, s: Span) -> &mut [Bits] {
        &mut self.bits[s.range()]
    }

    /// New variables at the end of the arena: a copy of `from`, then `extra`.
    pub(crate) fn copy_vars(&mut self, from: Span, extra: Option<TermId>) -> Span {
        let start = self.vars.len();
        self.vars.extend_from_within(from.range());
        self.vars.extend(extra);
        span_at(start, self.vars.len() - start)
    }

    /// New variables at the end of the arena.
    pub(crate) fn push_vars(&mut self, vars: impl IntoIterator<Item = TermId>) -> Span {
        let start = self.vars.len();
        self.vars.extend(vars);
        span_at(start, self.vars.len() - start)
    }

    /// New patterns at the end of the arena: a copy of `from`, then `extra`.
    pub(crate) fn copy_patterns(
        &mut self,
        from: Span,
        extra: impl IntoIterator<Item = Pattern>,
    ) -> Span {
        let start = self.patterns.len();
        self.patterns.extend_from_within(from.range());
        self.patterns.extend(extra);
        span_at(start, self.patterns.len() - start)
    }

    /// New bitsets at the end of the arena: a copy of `from`, padded with `fill` to `len`.
    pub(crate) fn copy_bits(&mut self, from: Span, len: usize, fill: &Bits) -> Span {
        debug_assert!(from.len() <= len, "domains only grow");
        let start = self.bits_len;
        for i in from.range() {
            self.push_bits(Some(i), fill);
        }
        while self.bits_len - start < len {
            self.push_bits(None, fill);
        }
        span_at(start, len)
    }
}
