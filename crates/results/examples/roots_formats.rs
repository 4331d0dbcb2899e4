//! roots.csv against roots.parquet for the rows of a finished sweep, for
//! scripts/bench-python.sh: size and write time of each.
//!
//!     cargo run --release -p judder-results --example roots_formats DIR
//!
//! Reads DIR/roots.csv, cuts it into units of 64 speeds (as a sweep's merge
//! writes them), then writes both files into a temporary directory the way
//! the merge does (CSV: each unit's rows block through a buffered atomic
//! file; Parquet: one row group per unit), best of 3, and prints
//! `csv_bytes`, `parquet_bytes`, `csv_write_s`, `parquet_write_s`.

use std::path::PathBuf;
use std::time::Instant;

use judder_results::{RootRow, RootsParquetWriter, Row, read_csv, rows_block};

fn main() {
    let dir = PathBuf::from(std::env::args().nth(1).expect("usage: roots_formats DIR"));
    let mut units: Vec<Vec<RootRow>> = Vec::new();
    let mut speeds = 0usize;
    let mut last = f64::NAN;
    read_csv(&dir.join("roots.csv"), |row: RootRow| {
        if row.speed_hz != last {
            if speeds.is_multiple_of(64) {
                units.push(Vec::new());
            }
            speeds += 1;
            last = row.speed_hz;
        }
        units.last_mut().expect("a unit is open").push(row);
        Ok(())
    })
    .expect("a readable roots.csv");
    let out = std::env::temp_dir().join(format!("judder-roots-formats-{}", std::process::id()));
    std::fs::create_dir_all(&out).expect("a temporary directory");
    let best = |f: &dyn Fn() -> u64| {
        (0..3)
            .map(|_| {
                let started = Instant::now();
                let bytes = f();
                (started.elapsed().as_secs_f64(), bytes)
            })
            .fold((f64::INFINITY, 0), |a, b| if b.0 < a.0 { b } else { a })
    };
    let (csv_s, csv_bytes) = best(&|| {
        let path = out.join("roots.csv");
        let mut file = judder_io::AtomicFile::create(&path).expect("create roots.csv");
        file.writer().write_all(format!("{}\n", RootRow::header_line()).as_bytes()).expect("write");
        for unit in &units {
            file.writer().write_all(&rows_block(unit)).expect("write");
        }
        file.commit().expect("commit");
        std::fs::metadata(&path).expect("written").len()
    });
    let (parquet_s, parquet_bytes) = best(&|| {
        let mut writer = RootsParquetWriter::create(&out).expect("create roots.parquet");
        for unit in &units {
            writer.write_group(unit).expect("write");
        }
        writer.commit().expect("commit").bytes
    });
    std::fs::remove_dir_all(&out).expect("remove the temporary directory");
    println!("rows {}", units.iter().map(Vec::len).sum::<usize>());
    println!("csv_bytes {csv_bytes}");
    println!("parquet_bytes {parquet_bytes}");
    println!("csv_write_s {csv_s:.4}");
    println!("parquet_write_s {parquet_s:.4}");
}
