//! A text rewritten from a source (segments copied as they are, others written in place of
//! a source range), and the way back: an offset of the rewritten text → the line, in the
//! source, of the byte it came from.

/// Maps byte offsets of a source text to 1-based line numbers in O(log n).
#[derive(Debug, Default)]
pub(crate) struct LineIndex {
    /// Byte offsets of every `\n`.
    newlines: Vec<usize>,
}

impl LineIndex {
    /// Indexes the line breaks of `text`.
    pub(crate) fn new(text: &str) -> Self {
        let newlines = text.match_indices('\n').map(|(i, _)| i).collect();
        Self { newlines }
    }

    /// The line of the byte at `offset`.
    pub(crate) fn line(&self, offset: usize) -> u32 {
        u32::try_from(self.newlines.partition_point(|&nl| nl < offset) + 1).unwrap_or(u32::MAX)
    }
}

/// A rewritten text's offsets back to its source: the rewrite is a sequence of segments, each
/// copied from the source or written anew in place of a source range, and at most one text
/// inserted afterwards.
#[derive(Debug, Default)]
pub(crate) struct Origins {
    /// `(rewritten offset, source offset, copied)` at the start of every segment, in order.
    segments: Vec<(usize, usize, bool)>,
    /// The inserted text: where it starts in the final text and its length.
    inserted: Option<(usize, usize)>,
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

    /// The source offset of the rewritten byte at `offset` (a byte written anew maps to the
    /// start of the range it replaced, an inserted one to where it was put).
    pub(crate) fn source(&self, offset: usize) -> usize {
        let offset = match self.inserted {
            Some((at, len)) if offset >= at => offset.saturating_sub(len).max(at),
            _ => offset,
        };
        let i = self.segments.partition_point(|s| s.0 <= offset);
        match i.checked_sub(1).map(|i| self.segments[i]) {
            Some((rewritten, source, true)) => source + (offset - rewritten),
            Some((_, source, false)) => source,
            None => offset,
        }
    }
}

/// A text being rewritten from `source`, front to back.
#[derive(Debug)]
pub(crate) struct Rewrite<'a> {
    source: &'a str,
    out: String,
    /// The source is copied into `out` up to here.
    copied: usize,
    origins: Origins,
}

impl<'a> Rewrite<'a> {
    /// A rewrite of `source` that has written nothing yet.
    pub(crate) fn new(source: &'a str) -> Self {
        Self {
            source,
            out: String::with_capacity(source.len() + 256),
            copied: 0,
            origins: Origins::default(),
        }
    }

    /// Copies the source up to `end` as it is.
    pub(crate) fn keep_to(&mut self, end: usize) {
        if end > self.copied {
            self.origins.segment(self.out.len(), self.copied, true);
            self.out.push_str(&self.source[self.copied..end]);
            self.copied = end;
        }
    }

    /// Writes `with` in place of the source's `start..end` (after what is written).
    pub(crate) fn replace(&mut self, start: usize, end: usize, with: &str) {
        self.replace_with(start, end, |out| out.push_str(with));
    }

    /// Writes what `write` appends in place of the source's `start..end`.
    pub(crate) fn replace_with(
        &mut self,
        start: usize,
        end: usize,
        write: impl FnOnce(&mut String),
    ) {
        self.keep_to(start);
        self.origins.segment(self.out.len(), start, false);
        write(&mut self.out);
        self.copied = end;
    }

    /// The offset in the rewritten text of the source offset `at` (at or after what has been
    /// written), were the source copied up to it.
    pub(crate) fn offset(&self, at: usize) -> usize {
        self.out.len() + (at - self.copied)
    }

    /// The rewritten text (the rest of the source copied) and its origins, with `text`
    /// inserted at `at`, an offset of the rewritten text (every later offset moves by its
    /// length).
    pub(crate) fn finish(mut self, at: usize, text: &str) -> (String, Origins) {
        self.keep_to(self.source.len());
        self.out.insert_str(at, text);
        self.origins.inserted = Some((at, text.len()));
        (self.out, self.origins)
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
        o.inserted = Some((1, 10));
        assert_eq!(
            [0, 1, 10, 11, 12, 15, 16].map(|i| o.source(i)),
            [0, 1, 1, 1, 2, 5, 6]
        );
    }

    #[test]
    fn a_rewrite_maps_back_to_its_source() {
        let source = "<a>&e;</a>\nrest";
        let mut r = Rewrite::new(source);
        r.replace(3, 6, "expanded\ntext");
        assert_eq!(r.offset(6), 16);
        let (text, origins) = r.finish(2, " x='1'");
        assert_eq!(text, "<a x='1'>expanded\ntext</a>\nrest");
        let lines = LineIndex::new(source);
        let line = |offset| lines.line(origins.source(offset));
        // the inserted and replaced bytes are where they were put; the rest where it was
        assert_eq!([0, 3, 9, 20, 23, 29].map(line), [1, 1, 1, 1, 1, 2]);
        assert_eq!(origins.source(text.len() - 1), source.len() - 1);
    }
}
