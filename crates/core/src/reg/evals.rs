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
    pub fn len(self) -> usize {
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

/// The arenas of a search's evaluations.
#[derive(Debug, Default)]
pub(crate) struct Arenas {
    vars: Vec<TermId>,
    patterns: Vec<Pattern>,
    bits: Vec<Bits>,
}

fn span_at(len: usize, n: usize) -> Span {
    Span {
        start: u32_of(len, "evaluation arena"),
        len: u32_of(n, "evaluation span"),
    }
}

impl Arenas {
    /// Forgets every evaluation, keeping the capacity.
    pub fn clear(&mut self) {
        self.vars.clear();
        self.patterns.clear();
        self.bits.clear();
    }

    /// The entities of a span of variables.
    #[inline]
    pub fn vars(&self, s: Span) -> &[TermId] {
        &self.vars[s.range()]
    }

    /// The patterns of a span.
    #[inline]
    pub fn patterns(&self, s: Span) -> &[Pattern] {
        &self.patterns[s.range()]
    }

    /// The bitsets of a span (unary domains or projections).
    #[inline]
    pub fn bits(&self, s: Span) -> &[Bits] {
        &self.bits[s.range()]
    }

    /// The patterns and, mutably, the bitsets of two spans (to match in place).
    #[inline]
    pub fn patterns_and_bits(&mut self, p: Span, b: Span) -> (&[Pattern], &mut [Bits]) {
        (&self.patterns[p.range()], &mut self.bits[b.range()])
    }

    /// Mutable bitsets of a span.
    #[inline]
    pub fn bits_mut(&mut self, s: Span) -> &mut [Bits] {
        &mut self.bits[s.range()]
    }

    /// New variables at the end of the arena: a copy of `from`, then `extra`.
    pub fn copy_vars(&mut self, from: Span, extra: Option<TermId>) -> Span {
        let start = self.vars.len();
        self.vars.extend_from_within(from.range());
        self.vars.extend(extra);
        span_at(start, self.vars.len() - start)
    }

    /// New variables at the end of the arena.
    pub fn push_vars(&mut self, vars: impl IntoIterator<Item = TermId>) -> Span {
        let start = self.vars.len();
        self.vars.extend(vars);
        span_at(start, self.vars.len() - start)
    }

    /// New patterns at the end of the arena: a copy of `from`, then `extra`.
    pub fn copy_patterns(&mut self, from: Span, extra: impl IntoIterator<Item = Pattern>) -> Span {
        let start = self.patterns.len();
        self.patterns.extend_from_within(from.range());
        self.patterns.extend(extra);
        span_at(start, self.patterns.len() - start)
    }

    /// New bitsets at the end of the arena: a copy of `from`, padded with `fill` to `len`.
    pub fn copy_bits(&mut self, from: Span, len: usize, fill: &Bits) -> Span {
        debug_assert!(from.len() <= len, "domains only grow");
        let start = self.bits.len();
        self.bits.extend_from_within(from.range());
        while self.bits.len() - start < len {
            self.bits.push(fill.clone());
        }
        span_at(start, len)
    }
}
