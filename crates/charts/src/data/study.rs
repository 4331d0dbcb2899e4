//! A parameter study's result files: study.json, study.csv, worst.csv, and
//! of each set (`sets/NNNN/`, a sweep directory) its bands.json and
//! summary.json.

use std::path::{Component, Path, PathBuf};

use judder_model::ParamKey;
use judder_results::{
    BANDS_JSON, Band, BandsFile, Peak, ResultsError, STUDY_CSV, STUDY_JSON, STUDY_RUN, SUMMARY_JSON,
    SWEEP_RUN, SetDoc, StudyDoc, StudyRow, Summary, WORST_CSV, read_study_table, worst_band,
};

use crate::ChartError;

/// One varied axis of a study, as the charts show it.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyAxis {
    /// The registry keys it moves together (`mechanical.ki`).
    pub params: Vec<String>,
    /// Its values, SI units, in set order.
    pub values: Vec<f64>,
    /// Whether the study file spaced it logarithmically (`"scale": "log"`).
    pub log: bool,
}

impl StudyAxis {
    /// `ki = ko (N/m)`: the symbols of its parameters and their unit.
    pub fn label(&self) -> String {
        let infos: Vec<_> =
            self.params.iter().filter_map(|k| ParamKey::parse(k).ok()).map(|k| k.info()).collect();
        if infos.len() != self.params.len() || infos.is_empty() {
            return self.params.join(" = ");
        }
        let symbols: Vec<&str> = infos.iter().map(|i| i.symbol).collect();
        match infos[0].unit {
            "-" => symbols.join(" = "),
            unit => format!("{} ({unit})", symbols.join(" = ")),
        }
    }

    /// `ki = ko` without the unit.
    pub fn symbols(&self) -> String {
        self.params
            .iter()
            .map(|k| ParamKey::parse(k).map_or(k.as_str(), |k| k.info().symbol))
            .collect::<Vec<_>>()
            .join(" = ")
    }

    /// The unit of its parameters (`N/m`), empty when dimensionless.
    pub fn unit(&self) -> &'static str {
        match self.params.first().and_then(|k| ParamKey::parse(k).ok()).map(|k| k.info().unit) {
            Some("-") | None => "",
            Some(unit) => unit,
        }
    }
}

/// One set of a study: its entry in study.json and its sweep's bands.
#[derive(Debug, Clone, PartialEq)]
pub struct SetData {
    /// The set's entry of study.json.
    pub set: SetDoc,
    /// Its directory.
    pub dir: PathBuf,
    /// Its bands.json.
    pub bands: BandsFile,
    /// Its summary.json.
    pub summary: Summary,
}

/// Everything a study wrote, but the sets' roots.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyData {
    /// study.json.
    pub doc: StudyDoc,
    /// The axes, in file order.
    pub axes: Vec<StudyAxis>,
    /// The varied parameters, one per column of study.csv.
    pub columns: Vec<String>,
    /// study.csv: one row per set, hot-spot number and series.
    pub rows: Vec<StudyRow>,
    /// The most dangerous band of each set (the rows of worst.csv), by set.
    pub worst: Vec<StudyRow>,
    /// Every set, by index.
    pub sets: Vec<SetData>,
}

impl StudyData {
    /// Reads a study directory: study.json, study.csv and worst.csv
    /// (verified against the manifest), and each set's bands.json and
    /// summary.json (verified against the set's own manifest).
    pub fn load(dir: &Path) -> Result<Self, ChartError> {
        judder_results::verify_run(dir, STUDY_RUN, &[STUDY_JSON, STUDY_CSV, WORST_CSV])?;
        let doc = StudyDoc::read(dir)?;
        let (columns, rows) = read_study_table(dir)?;
        let definition = doc.definition.get("vary").and_then(|v| v.as_array());
        let axes = doc
            .axes
            .iter()
            .enumerate()
            .map(|(k, a)| {
                let scale = definition.and_then(|v| v.get(k)).and_then(|v| v.get("scale"));
                let log = scale.and_then(|s| s.as_str()) == Some("log") && a.values.iter().all(|&v| v > 0.0);
                StudyAxis { params: a.params.clone(), values: a.values.clone(), log }
            })
            .collect();
        let mut sets = Vec::with_capacity(doc.sets.len());
        for set in &doc.sets {
            let dir = set_dir(dir, set)?;
            judder_results::verify_run(&dir, SWEEP_RUN, &[BANDS_JSON, SUMMARY_JSON])?;
            let bands = BandsFile::read(&dir)?;
            let summary = Summary::read(&dir)?;
            sets.push(SetData { set: set.clone(), dir, bands, summary });
        }
        let worst = worst_rows(&rows);
        Ok(Self { doc, axes, columns, rows, worst, sets })
    }

    /// The set of index `index`.
    pub fn set(&self, index: usize) -> Option<&SetData> {
        self.sets.iter().find(|s| s.set.index == index)
    }

    /// The value of each axis for set `index`.
    pub fn values_of(&self, index: usize) -> Option<&[f64]> {
        self.doc.sets.iter().find(|s| s.index == index).map(|s| s.values.as_slice())
    }
}

/// The directory of `set` in the study directory `dir`: a relative path
/// without `..` (study.json says where).
pub(crate) fn set_dir(dir: &Path, set: &SetDoc) -> Result<PathBuf, ChartError> {
    let relative = Path::new(&set.dir);
    if relative.as_os_str().is_empty() || !relative.components().all(|c| matches!(c, Component::Normal(_))) {
        let message = format!("set {}: directory {:?} is not a path inside the study", set.index, set.dir);
        return Err(ResultsError::Malformed { path: dir.join(STUDY_JSON), message }.into());
    }
    Ok(dir.join(relative))
}

/// The rows of worst.csv from those of study.csv: per set the band that
/// [`worst_band`] picks (the rule `judder sweep` writes worst.csv by).
fn worst_rows(rows: &[StudyRow]) -> Vec<StudyRow> {
    let mut sets: Vec<usize> = rows.iter().map(|r| r.set).collect();
    sets.sort_unstable();
    sets.dedup();
    sets.into_iter()
        .filter_map(|set| {
            let of_set: Vec<&StudyRow> = rows.iter().filter(|r| r.set == set).collect();
            let bands: Vec<Band> = of_set
                .iter()
                .map(|r| Band {
                    hot_spots: r.hot_spots,
                    branch: r.branch.clone(),
                    unstable: Vec::new(),
                    above_threshold: Vec::new(),
                    peak: match (r.peak_speed_hz, r.peak_growth_per_s, r.peak_frequency_hz) {
                        (Some(speed_hz), Some(growth_per_s), Some(frequency_hz)) => {
                            Some(Peak { speed_hz, growth_per_s, frequency_hz })
                        }
                        _ => None,
                    },
                    peaks: Vec::new(),
                    unstable_fraction: r.unstable_fraction,
                })
                .collect();
            let worst = worst_band(&bands)?;
            let k = bands.iter().position(|b| std::ptr::eq(b, worst))?;
            Some(of_set[k].clone())
        })
        .collect()
}
