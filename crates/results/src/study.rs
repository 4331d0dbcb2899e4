//! The files of a parameter study: study.json, study.csv and worst.csv (each
//! set's own sweep files are in `sets/NNNN/`).

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::json::{check_schema, read_json};
use crate::{Band, ResultsError};

/// File name of the study document.
pub const STUDY_JSON: &str = "study.json";
/// File name of the study table.
pub const STUDY_CSV: &str = "study.csv";
/// File name of the worst-case table.
pub const WORST_CSV: &str = "worst.csv";
/// The manifest's name for a study's own files.
pub const STUDY_RUN: &str = "study";
/// Version of the study layouts.
pub const STUDY_SCHEMA_VERSION: u32 = 1;

/// One axis of study.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxisDoc {
    /// Registry keys moved together.
    pub params: Vec<String>,
    /// The values, SI units.
    pub values: Vec<f64>,
}

/// One parameter set of study.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SetDoc {
    /// Index, from 0.
    pub index: usize,
    /// Its directory, relative to the study's.
    pub dir: String,
    /// The value of each axis.
    pub values: Vec<f64>,
    /// The fingerprint of its map.
    pub fingerprint: String,
}

/// study.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyDoc {
    /// [`STUDY_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// `judder <version>`.
    pub program: String,
    /// Study name.
    pub name: String,
    /// SHA-256 of the study file.
    pub file_sha256: String,
    /// The study file as given.
    pub definition: serde_json::Value,
    /// The axes, in file order.
    pub axes: Vec<AxisDoc>,
    /// Every set, by index (the last axis varies fastest).
    pub sets: Vec<SetDoc>,
    /// Cells over all sets.
    pub cells: u64,
    /// SHA-256 over the sets' fingerprints: the study's identity.
    pub fingerprint: String,
}

impl StudyDoc {
    /// Reads `dir/study.json`, checking its schema version.
    pub fn read(dir: &Path) -> Result<Self, ResultsError> {
        let path = dir.join(STUDY_JSON);
        let doc: StudyDoc = read_json(&path)?;
        check_schema(&path, doc.schema_version, STUDY_SCHEMA_VERSION)?;
        Ok(doc)
    }

    /// The registry keys of the varied parameters, one per column of
    /// study.csv (an axis moving several parameters gives several columns).
    pub fn columns(&self) -> Vec<String> {
        self.axes.iter().flat_map(|a| a.params.iter().cloned()).collect()
    }

    /// The value of every varied parameter for a set, in [`Self::columns`] order.
    pub fn column_values(&self, set: &SetDoc) -> Vec<f64> {
        self.axes.iter().zip(&set.values).flat_map(|(a, &v)| a.params.iter().map(move |_| v)).collect()
    }
}

/// One row of study.csv (or worst.csv): one band of one set.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyRow {
    /// Set index.
    pub set: usize,
    /// The varied parameters' values, SI, in [`StudyDoc::columns`] order.
    pub values: Vec<f64>,
    /// Hot-spot number.
    pub hot_spots: u32,
    /// Series: anti-phase, in-phase or rightmost.
    pub branch: String,
    /// Speed of the peak growth, Hz.
    pub peak_speed_hz: Option<f64>,
    /// Peak growth rate σω, 1/s.
    pub peak_growth_per_s: Option<f64>,
    /// Judder frequency at the peak, Hz.
    pub peak_frequency_hz: Option<f64>,
    /// Lowest finite critical speed where σ turns positive, Hz.
    pub first_onset_hz: Option<f64>,
    /// Share of the speed grid where σ > 0.
    pub unstable_fraction: f64,
}

impl StudyRow {
    /// The row of `band` of set `set` with the varied values `values`.
    pub fn of_band(set: usize, values: Vec<f64>, band: &Band) -> Self {
        Self {
            set,
            values,
            hot_spots: band.hot_spots,
            branch: band.branch.clone(),
            peak_speed_hz: band.peak.map(|p| p.speed_hz),
            peak_growth_per_s: band.peak.map(|p| p.growth_per_s),
            peak_frequency_hz: band.peak.map(|p| p.frequency_hz),
            first_onset_hz: band.unstable.iter().find_map(|i| i.from_hz),
            unstable_fraction: band.unstable_fraction,
        }
    }
}

fn number(x: f64) -> String {
    crate::format::write_shortest(x, &mut crate::format::Shortest::new()).to_owned()
}

fn optional(x: Option<f64>) -> String {
    x.map_or(String::new(), number)
}

/// study.csv or worst.csv as bytes: `set`, one column per varied parameter,
/// then the band columns (worst.csv without `unstable_fraction`).
pub fn study_table(columns: &[String], rows: &[StudyRow], with_fraction: bool) -> Vec<u8> {
    let mut writer = csv::WriterBuilder::new().from_writer(Vec::new());
    let mut header: Vec<&str> = vec!["set"];
    header.extend(columns.iter().map(String::as_str));
    header.extend([
        "hot_spots",
        "branch",
        "peak_speed_hz",
        "peak_growth_per_s",
        "peak_frequency_hz",
        "first_onset_hz",
    ]);
    if with_fraction {
        header.push("unstable_fraction");
    }
    writer.write_record(&header).expect("writing to memory cannot fail");
    for row in rows {
        let mut record = vec![row.set.to_string()];
        record.extend(row.values.iter().map(|&v| number(v)));
        record.extend([
            row.hot_spots.to_string(),
            row.branch.clone(),
            optional(row.peak_speed_hz),
            optional(row.peak_growth_per_s),
            optional(row.peak_frequency_hz),
            optional(row.first_onset_hz),
        ]);
        if with_fraction {
            record.push(number(row.unstable_fraction));
        }
        writer.write_record(&record).expect("writing to memory cannot fail");
    }
    writer.into_inner().expect("writing to memory cannot fail")
}

/// The most dangerous band of a set: the largest peak growth; of equal
/// peaks a labelled series before `rightmost` (which repeats it).
pub fn worst_band(bands: &[Band]) -> Option<&Band> {
    bands.iter().filter(|b| b.peak.is_some()).max_by(|a, b| {
        let g = |x: &Band| x.peak.map_or(f64::NEG_INFINITY, |p| p.growth_per_s);
        g(a).total_cmp(&g(b))
            .then_with(|| (b.branch == crate::RIGHTMOST).cmp(&(a.branch == crate::RIGHTMOST)))
    })
}

/// Reads study.csv of a study directory: the column names of the varied
/// parameters, and every row.
pub fn read_study_table(dir: &Path) -> Result<(Vec<String>, Vec<StudyRow>), ResultsError> {
    let path = dir.join(STUDY_CSV);
    let file =
        std::fs::File::open(&path).map_err(|source| ResultsError::Read { path: path.clone(), source })?;
    let mut reader =
        csv::ReaderBuilder::new().from_reader(judder_io::LineCapped::new(std::io::BufReader::new(file)));
    let header =
        reader.headers().map_err(|e| ResultsError::malformed(&path, format!("line 1: {e}")))?.clone();
    let fixed = [
        "hot_spots",
        "branch",
        "peak_speed_hz",
        "peak_growth_per_s",
        "peak_frequency_hz",
        "first_onset_hz",
        "unstable_fraction",
    ];
    if header.len() < 1 + fixed.len()
        || header.get(0) != Some("set")
        || header.iter().rev().take(fixed.len()).ne(fixed.iter().rev().copied())
    {
        return Err(ResultsError::malformed(&path, "line 1: not a study.csv header"));
    }
    let columns: Vec<String> =
        header.iter().skip(1).take(header.len() - 1 - fixed.len()).map(str::to_owned).collect();
    let mut rows = Vec::new();
    for (k, record) in reader.records().enumerate() {
        let line = k + 2;
        let record = record.map_err(|e| ResultsError::malformed(&path, format!("line {line}: {e}")))?;
        let field = |i: usize| record.get(i).unwrap_or("");
        let num = |i: usize| -> Result<f64, ResultsError> {
            field(i).parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| {
                ResultsError::malformed(
                    &path,
                    format!("line {line}: {} {:?} is not a number", header.get(i).unwrap_or("?"), field(i)),
                )
            })
        };
        let opt = |i: usize| if field(i).is_empty() { Ok(None) } else { num(i).map(Some) };
        let c = columns.len();
        rows.push(StudyRow {
            set: field(0)
                .parse()
                .map_err(|_| ResultsError::malformed(&path, format!("line {line}: set {:?}", field(0))))?,
            values: (1..=c).map(&num).collect::<Result<_, _>>()?,
            hot_spots: field(c + 1).parse().map_err(|_| {
                ResultsError::malformed(&path, format!("line {line}: hot_spots {:?}", field(c + 1)))
            })?,
            branch: field(c + 2).to_owned(),
            peak_speed_hz: opt(c + 3)?,
            peak_growth_per_s: opt(c + 4)?,
            peak_frequency_hz: opt(c + 5)?,
            first_onset_hz: opt(c + 6)?,
            unstable_fraction: num(c + 7)?,
        });
    }
    Ok((columns, rows))
}
