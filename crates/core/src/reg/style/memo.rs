//! Per-thread memos of the human styles' work on one set of beliefs: how often a speaker says
//! a feature, and an entity's features. Every request on the same snapshot asks them again
//! (a planner asks for each object in turn), and they cost more than the search itself.
//!
//! A memo is valid in one *scope*: what its values were computed from, held (so that no
//! pointer it compares is reused while it lives) and compared by identity. Another scope
//! starts it afresh, and so does a memo grown past [`MAX_ENTRIES`].

use rustc_hash::FxHashMap;
use std::hash::Hash;
use std::sync::Arc;

/// The entries a memo keeps before it starts again.
const MAX_ENTRIES: usize = 1 << 14;

/// What a memo's values were computed from.
pub(super) trait Scope {
    /// True when values computed in `other` hold in `self`.
    fn same(&self, other: &Self) -> bool;
}

/// True when both are absent, or the same allocation.
pub(super) fn same_arc<T>(a: &Option<Arc<T>>, b: &Option<Arc<T>>) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => Arc::ptr_eq(a, b),
        _ => false,
    }
}

/// Values by key, in one scope.
pub(super) struct Memo<S, K, V> {
    scope: Option<S>,
    values: FxHashMap<K, V>,
}

impl<S, K, V> Default for Memo<S, K, V> {
    fn default() -> Self {
        Memo {
            scope: None,
            values: FxHashMap::default(),
        }
    }
}

impl<S: Scope, K: Eq + Hash, V: Clone> Memo<S, K, V> {
    /// The value of `key` in `scope`, computed by `compute` when not kept (which must not use
    /// this memo).
    pub(super) fn get_or(&mut self, scope: S, key: K, compute: impl FnOnce() -> V) -> V {
        let kept = self.scope.as_ref().is_some_and(|s| s.same(&scope));
        if !kept || self.values.len() >= MAX_ENTRIES {
            self.values.clear();
            self.scope = Some(scope);
        }
        self.values.entry(key).or_insert_with(compute).clone()
    }
}

#[cfg(test)]
mod tests {
    use super::{Memo, Scope, same_arc};
    use std::sync::Arc;

    struct S(u64, Option<Arc<u8>>);

    impl Scope for S {
        fn same(&self, other: &S) -> bool {
            self.0 == other.0 && same_arc(&self.1, &other.1)
        }
    }

    #[test]
    fn a_memo_keeps_values_in_its_scope_only() {
        let mut m: Memo<S, u32, u32> = Memo::default();
        let a = Arc::new(1);
        assert_eq!(m.get_or(S(1, Some(a.clone())), 7, || 70), 70);
        assert_eq!(m.get_or(S(1, Some(a.clone())), 7, || 71), 70, "kept");
        // equal contents in another allocation are another scope
        assert_eq!(m.get_or(S(1, Some(Arc::new(1))), 7, || 72), 72);
        assert_eq!(m.get_or(S(2, None), 7, || 73), 73);
        assert_eq!(m.get_or(S(2, None), 7, || 74), 73);
    }
}
