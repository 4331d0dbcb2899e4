//! A small reader for the CSV files judder writes: a header line, then rows
//! of comma-separated fields, no quoting.

use std::path::Path;

use crate::ChartError;

/// Reads `path`, finds the columns `names` in its header (in any order,
/// other columns ignored) and calls `row` with those fields of every data
/// line. Errors name the file and the line. Returns the number of rows.
pub(crate) fn for_each_row(
    path: &Path,
    names: &[&str],
    mut row: impl FnMut(&[&str]) -> Result<(), String>,
) -> Result<usize, ChartError> {
    let text =
        std::fs::read_to_string(path).map_err(|source| ChartError::Read { path: path.to_owned(), source })?;
    let mut lines = text.lines();
    let header =
        lines.next().ok_or_else(|| ChartError::malformed(path, "empty file, expected a header line"))?;
    let columns: Vec<&str> = header.split(',').map(str::trim).collect();
    let index = names
        .iter()
        .map(|name| {
            columns.iter().position(|c| c == name).ok_or_else(|| {
                ChartError::malformed(path, format!("line 1: no column {name:?} in the header {header:?}"))
            })
        })
        .collect::<Result<Vec<usize>, ChartError>>()?;
    let mut fields: Vec<&str> = Vec::with_capacity(columns.len());
    let mut picked: Vec<&str> = vec![""; names.len()];
    let mut rows = 0;
    for (k, line) in lines.enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        fields.clear();
        fields.extend(line.split(','));
        let line_no = k + 2;
        if fields.len() != columns.len() {
            return Err(ChartError::malformed(
                path,
                format!("line {line_no}: {} fields, the header has {}", fields.len(), columns.len()),
            ));
        }
        for (slot, &i) in picked.iter_mut().zip(&index) {
            *slot = fields[i].trim();
        }
        row(&picked).map_err(|message| ChartError::malformed(path, format!("line {line_no}: {message}")))?;
        rows += 1;
    }
    Ok(rows)
}

/// A finite number from field `name`.
pub(crate) fn number(field: &str, name: &str) -> Result<f64, String> {
    match field.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(format!("{name} {field:?} is not a finite number")),
    }
}

/// Reads the numeric columns `names` of `path`, one vector per column, and
/// requires at least `min_rows` rows.
pub(crate) fn read_columns(
    path: &Path,
    names: &[&str],
    min_rows: usize,
) -> Result<Vec<Vec<f64>>, ChartError> {
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    let rows = for_each_row(path, names, |fields| {
        for ((column, field), name) in columns.iter_mut().zip(fields).zip(names) {
            column.push(number(field, name)?);
        }
        Ok(())
    })?;
    if rows < min_rows {
        return Err(ChartError::malformed(path, format!("{rows} data rows, at least {min_rows} needed")));
    }
    Ok(columns)
}

/// Requires `values` to be increasing (strictly, or not decreasing).
pub(crate) fn check_increasing(
    path: &Path,
    name: &str,
    values: &[f64],
    strict: bool,
) -> Result<(), ChartError> {
    for (k, pair) in values.windows(2).enumerate() {
        if pair[1] < pair[0] || (strict && pair[1] == pair[0]) {
            return Err(ChartError::malformed(
                path,
                format!("line {}: {name} {} does not increase from {}", k + 3, pair[1], pair[0]),
            ));
        }
    }
    Ok(())
}
