//! A boundary's result files: boundary.csv and boundary.json.

use std::path::Path;

use judder_results::{BOUNDARY_CSV, BOUNDARY_JSON, BOUNDARY_RUN, BoundaryDoc, BoundaryRow, ResultsError};

use super::require;
use crate::ChartError;

/// Everything `judder boundary --out` wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryData {
    /// boundary.json: what was traced, the curves' ends, folds, the
    /// critical speeds at the seed slices and the shading.
    pub doc: BoundaryDoc,
    /// boundary.csv, grouped by curve and in order along each.
    pub curves: Vec<Vec<BoundaryRow>>,
}

impl BoundaryData {
    /// Reads both files (verified against the manifest) and checks that
    /// they agree: the rows of curve k are consecutive, as many as
    /// boundary.json says, finite and inside its speed range; the shading
    /// lies in the parameter range.
    pub fn load(dir: &Path) -> Result<Self, ChartError> {
        require(dir, BOUNDARY_JSON, &[BOUNDARY_CSV])?;
        super::verify(dir, BOUNDARY_RUN, &[BOUNDARY_CSV, BOUNDARY_JSON])?;
        let doc = BoundaryDoc::read(dir)?;
        let path = dir.join(BOUNDARY_CSV);
        let mut curves: Vec<Vec<BoundaryRow>> = Vec::new();
        let [f0, f1] = doc.speed_range_hz;
        let slack = 1e-9 * (f1 - f0).abs();
        judder_results::read_csv(&path, |row: BoundaryRow| {
            if !(row.param_value.is_finite() && row.speed_hz.is_finite()) {
                return Err("a value is not finite".into());
            }
            if row.speed_hz < f0 - slack || row.speed_hz > f1 + slack {
                return Err(format!("speed {} Hz is outside {f0}..{f1} Hz", row.speed_hz));
            }
            if row.side != "above" && row.side != "below" {
                return Err(format!("side must be above or below, got {:?}", row.side));
            }
            if row.curve == curves.len() {
                curves.push(Vec::new());
            }
            if row.curve + 1 != curves.len() {
                return Err(format!("curve {} is not the current or the next one", row.curve));
            }
            curves[row.curve].push(row);
            Ok(())
        })?;
        let counts: Vec<usize> = curves.iter().map(Vec::len).collect();
        let expected: Vec<usize> = doc.curves.iter().map(|c| c.points).collect();
        if counts != expected {
            let message = format!("points per curve {counts:?}, but {BOUNDARY_JSON} says {expected:?}");
            return Err(ResultsError::Malformed { path, message }.into());
        }
        let [a, b] = doc.range;
        let inside = |v: f64| v.is_finite() && v >= a - 1e-9 * (b - a).abs() && v <= b + 1e-9 * (b - a).abs();
        let ranges_ok =
            a.is_finite() && b.is_finite() && a < b && f0.is_finite() && f1.is_finite() && f0 < f1;
        if !(ranges_ok && doc.shading.iter().all(|s| inside(s.param_value))) {
            let message =
                "the parameter or speed range is not increasing, or a shading value lies outside it";
            return Err(
                ResultsError::Malformed { path: dir.join(BOUNDARY_JSON), message: message.into() }.into()
            );
        }
        Ok(Self { doc, curves })
    }
}
