//! Unix `compress` (`.Z`): the LZW format of IGS archives' older RINEX
//! files (`*.98o.Z`, `*.15d.Z`).
//!
//! Format (as `ncompress` and gzip's `unlzw` read it): magic `1F 9D`, a
//! flag byte (bits 0–4 the largest code width, 9–16; bit 7 block mode,
//! where code 256 clears the table), then codes packed least-significant
//! bit first, 9 bits wide to start. Codes come in groups of eight: when
//! the width grows or the table is cleared, the rest of the current group
//! (`width` bytes) is padding and skipped — the quirk that makes a naive
//! LZW decoder fail on real files.

// Input path (issue #10): no indexing that can panic.
#![deny(clippy::indexing_slicing)]

/// The magic of a `.Z` stream.
pub const MAGIC: [u8; 2] = [0x1f, 0x9d];
const FIRST_WIDTH: u32 = 9;
const MAX_WIDTH: u32 = 16;
const CLEAR: usize = 256;
const BLOCK_MODE: u8 = 0x80;
const WIDTH_MASK: u8 = 0x1f;

/// Decompresses a `.Z` stream; `fits(size)` is asked as the output grows
/// and stops it with its error (the caller's size limits).
pub fn uncompress<E>(
    bytes: &[u8],
    bad: impl Fn(String) -> E,
    fits: impl Fn(usize) -> Result<(), E>,
) -> Result<Vec<u8>, E> {
    let [m0, m1, flags, data @ ..] = bytes else {
        return Err(bad("shorter than its header".into()));
    };
    if [*m0, *m1] != MAGIC {
        return Err(bad("not a compress (.Z) stream".into()));
    }
    let max_width = u32::from(flags & WIDTH_MASK);
    if !(FIRST_WIDTH..=MAX_WIDTH).contains(&max_width) {
        return Err(bad(format!("code width {max_width} outside 9..16")));
    }
    let block_mode = flags & BLOCK_MODE != 0;
    let table_size = 1usize << max_width;
    // Each entry: (prefix code, last byte); codes below 256 are bytes.
    let mut prefix = vec![0u16; table_size];
    let mut suffix: Vec<u8> = (0..table_size).map(|c| (c & 0xff) as u8).collect();
    let first_free = if block_mode { CLEAR + 1 } else { CLEAR };
    let mut reader = Bits::new(data);
    let mut width = FIRST_WIDTH;
    let mut free = first_free;
    let mut previous: Option<usize> = None;
    let mut last_byte = 0u8;
    let mut out = Vec::with_capacity(data.len().saturating_mul(3));
    let mut stack = Vec::new();
    loop {
        if free > (1 << width) - 1 && width < max_width {
            reader.skip_to_group(width);
            width += 1;
        }
        let Some(code) = reader.take(width) else {
            return Ok(out);
        };
        let Some(prev) = previous else {
            if code > 0xff {
                return Err(bad(format!("first code {code} is not a byte")));
            }
            last_byte = code as u8;
            out.push(last_byte);
            previous = Some(code);
            continue;
        };
        if block_mode && code == CLEAR {
            prefix.fill(0);
            reader.skip_to_group(width);
            width = FIRST_WIDTH;
            free = first_free - 1;
            continue;
        }
        let mut c = code;
        stack.clear();
        if c >= free {
            if c > free {
                return Err(bad(format!("code {c} beyond the table ({free})")));
            }
            stack.push(last_byte);
            c = prev;
        }
        while c > 0xff {
            stack.push(suffix.get(c).copied().unwrap_or(0));
            c = usize::from(prefix.get(c).copied().unwrap_or(0));
            if stack.len() > table_size {
                return Err(bad("a loop in the code table".into()));
            }
        }
        last_byte = c as u8;
        stack.push(last_byte);
        out.extend(stack.iter().rev());
        if free < table_size {
            if let (Some(p), Some(s)) = (prefix.get_mut(free), suffix.get_mut(free)) {
                *p = prev as u16;
                *s = last_byte;
            }
            free += 1;
        }
        previous = Some(code);
        fits(out.len())?;
    }
}

/// A least-significant-bit-first reader that knows where its group began.
struct Bits<'a> {
    data: &'a [u8],
    pos: usize,
    group_start: usize,
}

impl<'a> Bits<'a> {
    fn new(data: &'a [u8]) -> Self {
        Self {
            data,
            pos: 0,
            group_start: 0,
        }
    }

    /// The next `width`-bit code, or `None` at the end of the data.
    fn take(&mut self, width: u32) -> Option<usize> {
        let width = width as usize;
        if self.pos + width > self.data.len() * 8 {
            return None;
        }
        let mut code = 0usize;
        for k in 0..width {
            let bit = self.pos + k;
            let byte = self.data.get(bit / 8).copied()?;
            code |= usize::from((byte >> (bit % 8)) & 1) << k;
        }
        self.pos += width;
        Some(code)
    }

    /// Skips the rest of the current group of eight `width`-bit codes.
    fn skip_to_group(&mut self, width: u32) {
        let group = 8 * width as usize;
        let used = self.pos - self.group_start;
        self.pos = self.group_start + used.div_ceil(group) * group;
        self.group_start = self.pos;
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn run(bytes: &[u8]) -> Result<Vec<u8>, String> {
        uncompress(bytes, |e| e, |_| Ok(()))
    }

    #[test]
    fn a_stream_made_by_compress_decompresses() {
        // `printf 'TOBEORNOTTOBEORTOBEORNOT' | compress -c` (ncompress 4.2.4.6).
        let z = [
            0x1f, 0x9d, 0x90, 0x54, 0x9e, 0x08, 0x29, 0xf2, 0x44, 0x8a, 0x93, 0x27, 0x54, 0x02,
            0x0e, 0x2c, 0xa8, 0x90, 0xa0, 0x41, 0x84,
        ];
        assert_eq!(run(&z).unwrap(), b"TOBEORNOTTOBEORTOBEORNOT");
    }

    #[test]
    fn bad_streams_are_errors() {
        assert!(run(&[0x1f, 0x9d]).is_err());
        assert!(run(&[0x1f, 0x8b, 0x90, 1]).is_err());
        assert!(run(&[0x1f, 0x9d, 0x08, 1]).is_err());
        // A first code beyond the bytes, then codes beyond the table.
        assert!(run(&[0x1f, 0x9d, 0x90, 0xff, 0xff, 0xff, 0xff]).is_err());
    }
}
