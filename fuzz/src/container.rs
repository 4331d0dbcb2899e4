//! Several files in one fuzz input, as text that stays readable in a
//! corpus:
//!
//! ```text
//! preamble (flags for the target, usually empty)
//! === roots.csv ===
//! speed_hz,hot_spots,...
//! 40.0,9,anti-phase,...
//! === bands.json x3 ===
//! {...}
//! ```
//!
//! A header line is `=== NAME ===` or `=== NAME xN ===` at the start of a
//! line, NAME one of the target's file names; `xN` repeats the content N
//! times (so that a mutation can make a line longer than a reader's cap
//! cheaply), up to [`MAX_FILE_BYTES`]. A file's content runs to the newline
//! before the next header (or to the end, less one final newline).

/// Largest file a container expands to, bytes (more than a CSV line's cap,
/// `judder_io::MAX_LINE_BYTES`).
pub const MAX_FILE_BYTES: usize = 1 << 20;

/// Most repetitions of a header's `xN`.
const MAX_REPEAT: usize = 1 << 20;

/// One file of a container.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct File {
    /// Index of its name in the names the container was read with.
    pub name: usize,
    /// Its content, expanded.
    pub bytes: Vec<u8>,
}

/// A decoded container: the bytes before the first header, and the files.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Container<'a> {
    /// Bytes before the first header.
    pub preamble: &'a [u8],
    /// The files, in input order (a name may repeat; the last one wins when
    /// they are written).
    pub files: Vec<File>,
}

/// A header line's name index and repeat count.
fn header(line: &[u8], names: &[&str]) -> Option<(usize, usize)> {
    let inner = line.strip_prefix(b"=== ")?.strip_suffix(b" ===")?;
    let inner = std::str::from_utf8(inner).ok()?;
    let (name, repeat) = match inner.rsplit_once(" x") {
        Some((name, count)) if !count.is_empty() && count.bytes().all(|b| b.is_ascii_digit()) => {
            (name, count.parse::<usize>().unwrap_or(MAX_REPEAT).min(MAX_REPEAT))
        }
        _ => (inner, 1),
    };
    names.iter().position(|n| *n == name).map(|i| (i, repeat))
}

/// Splits `data` into its files; `names` are the file names a header may give.
pub fn decode<'a>(data: &'a [u8], names: &[&str]) -> Container<'a> {
    // (start of the header line, end of it including its newline, name, repeat)
    let mut headers = Vec::new();
    let mut start = 0;
    while start < data.len() {
        let end = data[start..].iter().position(|&b| b == b'\n').map_or(data.len(), |i| start + i);
        if let Some((name, repeat)) = header(&data[start..end], names) {
            headers.push((start, (end + 1).min(data.len()), name, repeat));
        }
        start = end + 1;
    }
    let preamble_end = headers.first().map_or(data.len(), |h| h.0);
    let preamble = &data[..preamble_end];
    let files = headers
        .iter()
        .enumerate()
        .map(|(i, &(_, content_start, name, repeat))| {
            let content_end = match headers.get(i + 1) {
                Some(next) => next.0.saturating_sub(1).max(content_start),
                None if data.ends_with(b"\n") => (data.len() - 1).max(content_start),
                None => data.len(),
            };
            let content = &data[content_start..content_end];
            let repeat =
                if content.is_empty() { 1 } else { repeat.min(MAX_FILE_BYTES / content.len()).max(1) };
            File { name, bytes: content.repeat(repeat) }
        })
        .collect();
    Container { preamble, files }
}

/// The container of `files` (name, content) with an empty preamble, the
/// inverse of [`decode`] for contents without header lines.
pub fn encode(files: &[(&str, &[u8])]) -> Vec<u8> {
    let mut out = Vec::new();
    for (name, bytes) in files {
        out.extend_from_slice(format!("=== {name} ===\n").as_bytes());
        out.extend_from_slice(bytes);
        out.push(b'\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const NAMES: &[&str] = &["a.csv", "b.json"];

    #[test]
    fn encode_then_decode_gives_the_files() {
        let files: &[(&str, &[u8])] = &[("a.csv", b"x,y\n1,2\n"), ("b.json", b"{}"), ("a.csv", b"")];
        let c = decode(&encode(files), NAMES);
        assert!(c.preamble.is_empty());
        let got: Vec<(usize, &[u8])> = c.files.iter().map(|f| (f.name, &f.bytes[..])).collect();
        assert_eq!(got, vec![(0, &b"x,y\n1,2\n"[..]), (1, &b"{}"[..]), (0, &b""[..])]);
    }

    #[test]
    fn repeats_are_capped_and_unknown_headers_are_content() {
        let c = decode(b"flags\n=== a.csv x99999999999999999999 ===\nab\n=== c.txt ===\n", NAMES);
        assert_eq!(c.preamble, b"flags\n");
        assert_eq!(c.files.len(), 1);
        assert!(c.files[0].bytes.len() <= MAX_FILE_BYTES);
        assert!(c.files[0].bytes.starts_with(b"ab\n=== c.txt ===ab"));
    }
}
