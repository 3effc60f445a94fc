//! Lines of a document that was rewritten: a byte offset in the rewritten text → the line, in
//! the text as read, of the byte it came from.

/// Maps byte offsets of a source text to 1-based line numbers in O(log n).
#[derive(Debug, Default)]
pub(crate) struct LineIndex {
    /// Byte offsets of every `\n`.
    newlines: Vec<usize>,
}

impl LineIndex {
    /// Indexes the line breaks of `text`.
    pub(crate) fn new(text: &str) -> Self {
        let newlines = text
            .bytes()
            .enumerate()
            .filter_map(|(i, b)| (b == b'\n').then_some(i))
            .collect();
        Self { newlines }
    }

    /// The line of the byte at `offset`.
    pub(crate) fn line(&self, offset: usize) -> u32 {
        u32::try_from(self.newlines.partition_point(|&nl| nl < offset) + 1).unwrap_or(u32::MAX)
    }
}

/// A rewritten text's offsets back to its source: the rewrite is a sequence of segments, each
/// copied from the source or written anew in place of a source range.
#[derive(Debug, Default)]
pub(crate) struct Origins {
    /// `(rewritten offset, source offset, copied)` at the start of every segment, in order.
    segments: Vec<(usize, usize, bool)>,
}

impl Origins {
    /// Records that from `rewritten` on, the text is copied from `source` on (`copied`), or
    /// written in place of the source range that starts at `source`.
    pub(crate) fn segment(&mut self, rewritten: usize, source: usize, copied: bool) {
        if let Some(last) = self.segments.last_mut()
            && last.0 == rewritten
        {
            *last = (rewritten, source, copied);
            return;
        }
        self.segments.push((rewritten, source, copied));
    }

    /// Records `len` bytes written anew at rewritten offset `at` (inside what was already
    /// rewritten): later offsets move, and the inserted bytes map to where they were put.
    pub(crate) fn insert(&mut self, at: usize, len: usize) {
        let source = self.source(at);
        let i = self.segments.partition_point(|s| s.0 < at);
        let copied = i
            .checked_sub(1)
            .is_some_and(|j| self.segments[j].2 && self.segments.get(i).is_none_or(|s| s.0 > at));
        for s in &mut self.segments[i..] {
            s.0 += len;
        }
        let mut added = vec![(at, source, false)];
        if copied {
            added.push((at + len, source, true));
        }
        self.segments.splice(i..i, added);
    }

    /// The source offset of the rewritten byte at `offset` (a byte written anew maps to the
    /// start of the range it replaced).
    pub(crate) fn source(&self, offset: usize) -> usize {
        let i = self.segments.partition_point(|s| s.0 <= offset);
        match i.checked_sub(1).map(|i| self.segments[i]) {
            Some((rewritten, source, true)) => source + (offset - rewritten),
            Some((_, source, false)) => source,
            None => offset,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_of_offsets() {
        let index = LineIndex::new("a\nbc\n\nd");
        let lines: Vec<u32> = (0..7).map(|o| index.line(o)).collect();
        assert_eq!(lines, [1, 1, 2, 2, 2, 3, 4]);
    }

    #[test]
    fn rewritten_offsets_come_back_to_their_source() {
        // source "ab&e;cd" rewritten "abXYZcd": `&e;` (2..5) became `XYZ` (2..5)
        let mut o = Origins::default();
        o.segment(0, 0, true);
        o.segment(2, 2, false);
        o.segment(5, 5, true);
        assert_eq!(
            (0..7).map(|i| o.source(i)).collect::<Vec<_>>(),
            [0, 1, 2, 2, 2, 5, 6]
        );
        // ten bytes inserted at 1, inside the first copied segment
        o.insert(1, 10);
        assert_eq!(
            [0, 1, 10, 11, 12, 15, 16].map(|i| o.source(i)),
            [0, 1, 1, 1, 2, 5, 6]
        );
        // and at the start of a segment
        o.insert(15, 1);
        assert_eq!([14, 15, 16, 17].map(|i| o.source(i)), [2, 5, 5, 6]);
    }
}
