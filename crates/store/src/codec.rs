//! The byte encoding of records: LEB128 varints, length-prefixed strings, and a reader that
//! reports where and why a record does not parse instead of panicking.

/// Appends values to a record.
#[derive(Default)]
pub(crate) struct Enc {
    pub(crate) buf: Vec<u8>,
}

impl Enc {
    pub(crate) fn u8(&mut self, v: u8) {
        self.buf.push(v);
    }

    pub(crate) fn uint(&mut self, mut v: u64) {
        loop {
            let byte = v.to_le_bytes()[0] & 0x7f;
            v >>= 7;
            if v == 0 {
                self.buf.push(byte);
                return;
            }
            self.buf.push(byte | 0x80);
        }
    }

    pub(crate) fn len(&mut self, n: usize) {
        self.uint(n as u64);
    }

    pub(crate) fn str(&mut self, s: &str) {
        self.len(s.len());
        self.buf.extend_from_slice(s.as_bytes());
    }
}

/// Reads values back; every error says what was being read.
pub(crate) struct Dec<'a> {
    data: &'a [u8],
    pos: usize,
}

/// Why a record did not decode.
pub(crate) type DecodeError = String;

impl<'a> Dec<'a> {
    pub(crate) fn new(data: &'a [u8]) -> Dec<'a> {
        Dec { data, pos: 0 }
    }

    pub(crate) fn at_end(&self) -> bool {
        self.pos == self.data.len()
    }

    pub(crate) fn u8(&mut self, what: &str) -> Result<u8, DecodeError> {
        let b = *self
            .data
            .get(self.pos)
            .ok_or_else(|| format!("the record ends inside {what}"))?;
        self.pos += 1;
        Ok(b)
    }

    pub(crate) fn uint(&mut self, what: &str) -> Result<u64, DecodeError> {
        let mut v: u64 = 0;
        for shift in (0..64).step_by(7) {
            let b = self.u8(what)?;
            v |= u64::from(b & 0x7f) << shift;
            if b & 0x80 == 0 {
                return Ok(v);
            }
        }
        Err(format!("{what} is not a valid number"))
    }

    /// A count of items that each take at least one byte (bounded by what is left, so a
    /// corrupt count cannot make the reader allocate without bound).
    pub(crate) fn len(&mut self, what: &str) -> Result<usize, DecodeError> {
        let n = self.uint(what)?;
        let left = (self.data.len() - self.pos) as u64;
        if n > left {
            return Err(format!("{what} ({n}) exceeds the record"));
        }
        usize::try_from(n).map_err(|_| format!("{what} ({n}) is too large"))
    }

    pub(crate) fn str(&mut self, what: &str) -> Result<&'a str, DecodeError> {
        let n = self.len(what)?;
        let bytes = &self.data[self.pos..self.pos + n];
        self.pos += n;
        std::str::from_utf8(bytes).map_err(|_| format!("{what} is not UTF-8"))
    }
}
