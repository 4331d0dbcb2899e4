//! CSV result files: a row struct per file, written and read by the `csv`
//! crate through serde, with the header checked on reading.
//!
//! Files are plain RFC 4180 CSV with a header line; judder's own fields
//! never need quoting (numbers, names without commas).

use std::io::Write;
use std::path::Path;

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::ResultsError;

/// The row type of one CSV result file.
pub trait Row: Serialize + DeserializeOwned {
    /// Field names of the header, in file order (the struct's field order).
    const HEADER: &'static [&'static str];

    /// The header line, without its newline.
    fn header_line() -> String {
        Self::HEADER.join(",")
    }
}

fn csv_error(e: csv::Error) -> std::io::Error {
    std::io::Error::other(e)
}

/// Writes `rows` (no header) to `out`: a block of a file, e.g. one unit's
/// rows of roots.csv, assembled into the file later.
pub fn write_rows<'a, R: Row + 'a>(
    out: &mut dyn Write,
    rows: impl IntoIterator<Item = &'a R>,
) -> std::io::Result<()> {
    let mut writer = csv::WriterBuilder::new().has_headers(false).from_writer(out);
    for row in rows {
        writer.serialize(row).map_err(csv_error)?;
    }
    writer.flush()
}

/// `rows` (no header) as bytes.
pub fn rows_block<'a, R: Row + 'a>(rows: impl IntoIterator<Item = &'a R>) -> Vec<u8> {
    let mut out = Vec::new();
    write_rows(&mut out, rows).expect("writing to memory cannot fail");
    out
}

/// Writes a whole CSV file atomically: the header, then `rows`.
pub fn write_csv<'a, R: Row + 'a>(
    path: &Path,
    rows: impl IntoIterator<Item = &'a R>,
) -> Result<(), ResultsError> {
    judder_io::atomic_write_with(path, |w| {
        writeln!(w, "{}", R::header_line())?;
        write_rows(w, rows)
    })?;
    Ok(())
}

/// Reads every row of the CSV file `path`, after checking that its header is
/// exactly `R::HEADER`, and calls `each` with it (an `Err` from `each` names
/// the line). Returns the number of rows. Errors name the file and line.
pub fn read_csv<R: Row>(
    path: &Path,
    mut each: impl FnMut(R) -> Result<(), String>,
) -> Result<u64, ResultsError> {
    let file =
        std::fs::File::open(path).map_err(|source| ResultsError::Read { path: path.to_owned(), source })?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(judder_io::LineCapped::new(std::io::BufReader::new(file)));
    let header = reader.headers().map_err(|e| ResultsError::malformed(path, format!("line 1: {e}")))?.clone();
    if header.iter().ne(R::HEADER.iter().copied()) {
        let found: Vec<&str> = header.iter().collect();
        return Err(ResultsError::malformed(
            path,
            format!("line 1: the header is {:?}, expected {:?}", found.join(","), R::header_line()),
        ));
    }
    let mut rows = 0;
    let mut record = csv::StringRecord::new();
    loop {
        let line = reader.position().line();
        match reader.read_record(&mut record) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => return Err(ResultsError::malformed(path, describe(&e, line))),
        }
        let line = record.position().map_or(line, |p| p.line());
        let row: R = record.deserialize(Some(&header)).map_err(|e| {
            let message = match e.kind() {
                csv::ErrorKind::Deserialize { err, .. } => match err.field() {
                    Some(i) => format!(
                        "line {line}: {} {:?}: {}",
                        header.get(i as usize).unwrap_or("?"),
                        record.get(i as usize).unwrap_or(""),
                        err.kind()
                    ),
                    None => format!("line {line}: {}", err.kind()),
                },
                _ => describe(&e, line),
            };
            ResultsError::malformed(path, message)
        })?;
        each(row).map_err(|message| ResultsError::malformed(path, format!("line {line}: {message}")))?;
        rows += 1;
    }
    Ok(rows)
}

/// A csv error in the user's terms, with the line.
fn describe(e: &csv::Error, line: u64) -> String {
    match e.kind() {
        csv::ErrorKind::UnequalLengths { expected_len, len, pos } => format!(
            "line {}: {len} fields, the header has {expected_len}",
            pos.as_ref().map_or(line, |p| p.line())
        ),
        csv::ErrorKind::Io(io) => format!("line {line}: {io}"),
        _ => format!("line {line}: {e}"),
    }
}
