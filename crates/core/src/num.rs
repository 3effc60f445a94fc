//! Checked narrowing of counts and positions to the 32-bit ids and offsets the core stores.
//!
//! Term ids, dense indices, search nodes and arena offsets are `u32` to keep the hot tables
//! small. Every `usize → u32` conversion goes through [`u32_of`], which panics instead of
//! wrapping: a wrapped index silently answers wrong (an `as u16` in the pair tables once did),
//! a panic is caught by the adapters and reported. The limits that keep the panic unreachable
//! are enforced where the counts grow: the interner's term count, the search's node budget.

/// `n` as a `u32`; panics (never wraps) past `u32::MAX`, naming `what`.
#[inline]
pub(crate) fn u32_of(n: usize, what: &'static str) -> u32 {
    match u32::try_from(n) {
        Ok(v) => v,
        Err(_) => too_many(what),
    }
}

#[cold]
#[inline(never)]
fn too_many(what: &'static str) -> ! {
    panic!("{what}: more than {} entries", u32::MAX)
}
