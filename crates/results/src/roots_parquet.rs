//! roots.parquet: the rows of roots.csv as an Apache Parquet file.
//!
//! The same columns with the same types as [`RootRow`] (speed_hz f64,
//! hot_spots u32, branch string, sigma, im, growth_per_s, frequency_hz f64,
//! certified bool), no nulls, zstd-compressed, one row group per sweep unit
//! (the writer holds one unit in memory, as the CSV's). The floats are the
//! rows' f64s as stored IEEE doubles, so a file read back gives the numbers
//! of roots.csv bit for bit. Written atomically (`.roots.parquet.tmp-PID`,
//! fsync, rename) and recorded in the manifest with its length and SHA-256.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use arrow_array::cast::AsArray;
use arrow_array::types::{Float64Type, UInt32Type};
use arrow_array::{ArrayRef, BooleanArray, Float64Array, RecordBatch, StringArray, UInt32Array};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use judder_io::AtomicFile;
use judder_model::Branch;
use parquet::arrow::ArrowWriter;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::basic::{Compression, ZstdLevel};
use parquet::file::properties::WriterProperties;

use crate::{FileEntry, HashingWriter, ROOTS_CSV, ResultsError, RootRow, Row};

/// File name of the Parquet copy of roots.csv.
pub const ROOTS_PARQUET: &str = "roots.parquet";

/// zstd level of roots.parquet (3, zstd's default: most of the size of the
/// highest levels at a fraction of their time).
const ZSTD_LEVEL: i32 = 3;

/// Rows per batch when reading.
const READ_BATCH: usize = 8192;

/// Which roots files a sweep writes (`--format`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RootsFormat {
    /// roots.csv only (the default).
    #[default]
    Csv,
    /// roots.parquet only.
    Parquet,
    /// Both.
    Both,
}

impl RootsFormat {
    /// Whether roots.csv is written.
    pub fn csv(self) -> bool {
        matches!(self, RootsFormat::Csv | RootsFormat::Both)
    }

    /// Whether roots.parquet is written.
    pub fn parquet(self) -> bool {
        matches!(self, RootsFormat::Parquet | RootsFormat::Both)
    }
}

/// The Arrow schema of roots.parquet: [`RootRow`]'s columns and types.
pub fn roots_schema() -> SchemaRef {
    let f64_field = |name: &str| Field::new(name, DataType::Float64, false);
    Arc::new(Schema::new(vec![
        f64_field("speed_hz"),
        Field::new("hot_spots", DataType::UInt32, false),
        Field::new("branch", DataType::Utf8, false),
        f64_field("sigma"),
        f64_field("im"),
        f64_field("growth_per_s"),
        f64_field("frequency_hz"),
        Field::new("certified", DataType::Boolean, false),
    ]))
}

/// An [`AtomicFile`] as an owned writer, for the Parquet writer.
struct AtomicSink(AtomicFile);

impl std::io::Write for AtomicSink {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.writer().write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.0.writer().flush()
    }
}

/// roots.parquet being written: one row group per [`Self::write_group`].
pub struct RootsParquetWriter {
    path: PathBuf,
    writer: ArrowWriter<HashingWriter<AtomicSink>>,
    rows: u64,
}

impl RootsParquetWriter {
    /// Starts `dir/roots.parquet` (a temporary file until [`Self::commit`]).
    pub fn create(dir: &Path) -> Result<Self, ResultsError> {
        let path = dir.join(ROOTS_PARQUET);
        let file = AtomicFile::create(&path)?;
        let properties = WriterProperties::builder()
            .set_compression(Compression::ZSTD(ZstdLevel::try_new(ZSTD_LEVEL).expect("a valid zstd level")))
            .set_max_row_group_row_count(None)
            .build();
        let writer =
            ArrowWriter::try_new(HashingWriter::new(AtomicSink(file)), roots_schema(), Some(properties))
                .map_err(|e| write_error(&path, e))?;
        Ok(Self { path, writer, rows: 0 })
    }

    /// Writes `rows` as one row group (nothing when empty).
    pub fn write_group(&mut self, rows: &[RootRow]) -> Result<(), ResultsError> {
        if rows.is_empty() {
            return Ok(());
        }
        let f64s = |f: fn(&RootRow) -> f64| -> ArrayRef {
            Arc::new(Float64Array::from_iter_values(rows.iter().map(f)))
        };
        let columns: Vec<ArrayRef> = vec![
            f64s(|r| r.speed_hz),
            Arc::new(UInt32Array::from_iter_values(rows.iter().map(|r| r.hot_spots))),
            Arc::new(StringArray::from_iter_values(rows.iter().map(|r| r.branch.name()))),
            f64s(|r| r.sigma),
            f64s(|r| r.im),
            f64s(|r| r.growth_per_s),
            f64s(|r| r.frequency_hz),
            Arc::new(BooleanArray::from(rows.iter().map(|r| r.certified).collect::<Vec<bool>>())),
        ];
        let batch = RecordBatch::try_new(roots_schema(), columns).map_err(|e| write_error(&self.path, e))?;
        self.writer.write(&batch).map_err(|e| write_error(&self.path, e))?;
        self.writer.flush().map_err(|e| write_error(&self.path, e))?;
        self.rows += rows.len() as u64;
        Ok(())
    }

    /// Writes the footer, syncs and renames the file into place; returns its
    /// manifest entry.
    pub fn commit(self) -> Result<FileEntry, ResultsError> {
        let path = self.path;
        let hashing = self.writer.into_inner().map_err(|e| write_error(&path, e))?;
        let (sha256, bytes) = hashing.digest();
        hashing.into_inner().0.commit()?;
        Ok(FileEntry { name: ROOTS_PARQUET.to_owned(), bytes, sha256, rows: None })
    }
}

fn write_error(path: &Path, error: impl std::fmt::Display) -> ResultsError {
    ResultsError::Write(judder_io::IoError::Write {
        path: path.to_owned(),
        source: std::io::Error::other(error.to_string()),
    })
}

/// Reads roots.parquet, calling `each` for every row in file order (an
/// `Err` from it names the row). The schema must be [`roots_schema`]'s.
pub fn read_roots_parquet(
    path: &Path,
    mut each: impl FnMut(RootRow) -> Result<(), String>,
) -> Result<u64, ResultsError> {
    let malformed = |message: String| ResultsError::malformed(path, message);
    let file =
        std::fs::File::open(path).map_err(|source| ResultsError::Read { path: path.to_owned(), source })?;
    let builder = ParquetRecordBatchReaderBuilder::try_new(file).map_err(|e| malformed(e.to_string()))?;
    let expected = roots_schema();
    let found = builder.schema();
    let same = found.fields().len() == expected.fields().len()
        && found
            .fields()
            .iter()
            .zip(expected.fields())
            .all(|(a, b)| a.name() == b.name() && a.data_type() == b.data_type() && !a.is_nullable());
    if !same {
        let names: Vec<String> =
            found.fields().iter().map(|f| format!("{}: {}", f.name(), f.data_type())).collect();
        return Err(malformed(format!(
            "the columns are [{}], expected {} (f64, u32, utf8, f64 × 4, bool, no nulls)",
            names.join(", "),
            RootRow::header_line()
        )));
    }
    let reader = builder.with_batch_size(READ_BATCH).build().map_err(|e| malformed(e.to_string()))?;
    let mut rows = 0;
    for batch in reader {
        let batch = batch.map_err(|e| malformed(e.to_string()))?;
        let f64s = |i: usize| batch.column(i).as_primitive::<Float64Type>();
        let (speed, sigma, im, growth, frequency) = (f64s(0), f64s(3), f64s(4), f64s(5), f64s(6));
        let hot_spots = batch.column(1).as_primitive::<UInt32Type>();
        let branch = batch.column(2).as_string::<i32>();
        let certified = batch.column(7).as_boolean();
        if batch.columns().iter().any(|c| c.null_count() > 0) {
            return Err(malformed("a column holds nulls".to_owned()));
        }
        for i in 0..batch.num_rows() {
            let name = branch.value(i);
            let branch = Branch::ALL
                .into_iter()
                .find(|b| b.name() == name)
                .ok_or_else(|| malformed(format!("row {}: unknown branch {name:?}", rows + 1)))?;
            let row = RootRow {
                speed_hz: speed.value(i),
                hot_spots: hot_spots.value(i),
                branch,
                sigma: sigma.value(i),
                im: im.value(i),
                growth_per_s: growth.value(i),
                frequency_hz: frequency.value(i),
                certified: certified.value(i),
            };
            rows += 1;
            each(row).map_err(|message| malformed(format!("row {rows}: {message}")))?;
        }
    }
    Ok(rows)
}

/// The roots file of a sweep directory: roots.csv when there is one, else
/// roots.parquet, else None.
pub fn roots_file(dir: &Path) -> Option<&'static str> {
    [ROOTS_CSV, ROOTS_PARQUET].into_iter().find(|name| dir.join(name).exists())
}

/// Reads the roots of a sweep directory from roots.csv, or from
/// roots.parquet when there is no CSV; `each` as [`crate::read_csv`]'s.
pub fn read_roots(dir: &Path, each: impl FnMut(RootRow) -> Result<(), String>) -> Result<u64, ResultsError> {
    match roots_file(dir) {
        Some(ROOTS_PARQUET) => read_roots_parquet(&dir.join(ROOTS_PARQUET), each),
        _ => crate::read_csv(&dir.join(ROOTS_CSV), each),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows() -> Vec<RootRow> {
        let mut rows = Vec::new();
        for (k, branch) in Branch::ALL.into_iter().enumerate() {
            rows.push(RootRow {
                speed_hz: 41.39 + k as f64 * 0.01,
                hot_spots: 10 + k as u32,
                branch,
                sigma: -0.1f64.powi(k as i32 + 3) * std::f64::consts::PI,
                im: 10.0 + 1.0 / 3.0,
                growth_per_s: f64::MIN_POSITIVE * (k as f64 + 1.0),
                frequency_hz: 1e300 / 7.0,
                certified: k != 2,
            });
        }
        rows
    }

    #[test]
    fn rows_read_back_bit_for_bit_and_the_manifest_entry_hashes_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let mut writer = RootsParquetWriter::create(dir.path()).unwrap();
        writer.write_group(&rows()[..2]).unwrap();
        writer.write_group(&[]).unwrap();
        writer.write_group(&rows()[2..]).unwrap();
        let entry = writer.commit().unwrap();
        assert_eq!(entry, FileEntry { rows: None, ..FileEntry::of_file(dir.path(), ROOTS_PARQUET).unwrap() });
        let mut back = Vec::new();
        let n = read_roots(dir.path(), |row| {
            back.push(row);
            Ok(())
        })
        .unwrap();
        assert_eq!(n, 4);
        for (a, b) in back.iter().zip(rows()) {
            assert_eq!(a.sigma.to_bits(), b.sigma.to_bits());
            assert_eq!(a.growth_per_s.to_bits(), b.growth_per_s.to_bits());
            assert_eq!(*a, b);
        }
        let leftovers: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(leftovers.len(), 1, "no temporary file is left");
    }

    #[test]
    fn a_foreign_file_is_refused_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join(ROOTS_PARQUET), b"not parquet").unwrap();
        let err = read_roots(dir.path(), |_| Ok(())).unwrap_err().to_string();
        assert!(err.contains("roots.parquet"), "{err}");
    }
}
