//! Reading input files without trusting their size.

use std::io::{BufRead, Read};
use std::path::Path;

use crate::IoError;

/// Reads the whole file at `path`, refusing one longer than `max_bytes`
/// (so that `--params /dev/zero` is an error, not an exhausted memory).
pub fn read_capped(path: &Path, max_bytes: u64) -> Result<Vec<u8>, IoError> {
    let error = |source| IoError::Read { path: path.to_owned(), source };
    let file = std::fs::File::open(path).map_err(error)?;
    let mut bytes = Vec::new();
    file.take(max_bytes + 1).read_to_end(&mut bytes).map_err(error)?;
    if bytes.len() as u64 > max_bytes {
        return Err(IoError::TooLarge { path: path.to_owned(), limit: max_bytes });
    }
    Ok(bytes)
}

/// Reads the whole file at `path` as UTF-8 text, at most `max_bytes`.
pub fn read_text_capped(path: &Path, max_bytes: u64) -> Result<String, IoError> {
    let bytes = read_capped(path, max_bytes)?;
    String::from_utf8(bytes).map_err(|e| IoError::Read {
        path: path.to_owned(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidData, format!("not UTF-8 text: {e}")),
    })
}

/// Longest line a line-oriented reader accepts, bytes.
pub const MAX_LINE_BYTES: usize = 1 << 16;

/// A reader that fails with `InvalidData` when a line runs longer than
/// [`MAX_LINE_BYTES`], so that a CSV parser never buffers a file without
/// newlines whole.
pub struct LineCapped<R> {
    inner: R,
    line: usize,
}

impl<R: BufRead> LineCapped<R> {
    /// Wraps a buffered reader.
    pub fn new(inner: R) -> Self {
        Self { inner, line: 0 }
    }
}

impl<R: BufRead> Read for LineCapped<R> {
    fn read(&mut self, out: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(out)?;
        for &b in &out[..n] {
            if b == b'\n' {
                self.line = 0;
            } else {
                self.line += 1;
                if self.line > MAX_LINE_BYTES {
                    return Err(std::io::Error::new(
                        std::io::ErrorKind::InvalidData,
                        format!("a line longer than {MAX_LINE_BYTES} bytes"),
                    ));
                }
            }
        }
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn caps_the_size() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("f");
        std::fs::write(&path, vec![b'x'; 100]).unwrap();
        assert_eq!(read_capped(&path, 100).unwrap().len(), 100);
        assert!(matches!(read_capped(&path, 99), Err(IoError::TooLarge { limit: 99, .. })));
        assert!(read_capped(Path::new("/dev/zero"), 1000).is_err());
    }

    #[test]
    fn caps_the_line_length() {
        let long = vec![b'x'; MAX_LINE_BYTES + 1];
        let mut out = Vec::new();
        assert!(LineCapped::new(&long[..]).read_to_end(&mut out).is_err());
        let mut fine = vec![b'x'; MAX_LINE_BYTES];
        fine.push(b'\n');
        fine.extend_from_slice(&fine.clone());
        let mut out = Vec::new();
        LineCapped::new(&fine[..]).read_to_end(&mut out).unwrap();
        assert_eq!(out.len(), fine.len());
    }
}
