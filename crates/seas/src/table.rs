//! Reading the sea-state CSV files (tabulated spectra, components) with the project's table reader
//! (`shipcargo-tabular`): fixed numeric columns by header name as serde records, errors that name file, line,
//! column and value.

use crate::error::SeaError;
use serde::de::DeserializeOwned;
use shipcargo_tabular::{Dialect, Table};
use std::path::Path;

/// RFC 4180 quoting, every row as wide as the header; headers and cells are trimmed, blank lines and lines
/// starting with `#` are skipped, columns other than the record's are ignored.
const DIALECT: Dialect = Dialect {
    delimiters: b",",
    quoting: true,
    flexible: false,
    lowercase_header: false,
};

/// Reads the records `T` of `path`, whose fields are `columns`; `values` gives a record's numbers in the order
/// of `columns` for the finiteness check. Returns the shown path and the records with their line numbers.
pub(crate) fn read_records<T: DeserializeOwned, const N: usize>(
    path: &Path,
    columns: [&'static str; N],
    values: impl Fn(&T) -> [f64; N],
) -> Result<(String, Vec<(u64, T)>), SeaError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| SeaError::Io {
        path: shown.clone(),
        message: e.to_string(),
    })?;
    let table = Table::parse(&text, &DIALECT).map_err(|e| SeaError::Csv {
        path: shown.clone(),
        message: e.to_string(),
    })?;
    let header = table.header.as_ref();
    for column in columns {
        if header.and_then(|h| h.position(column)).is_none() {
            return Err(SeaError::MissingColumn {
                path: shown,
                column,
            });
        }
    }
    let bad = |line: u64, column: &str, value: &str| SeaError::BadNumber {
        path: shown.clone(),
        line,
        column: columns.into_iter().find(|c| *c == column).unwrap_or(""),
        value: value.to_string(),
    };
    let mut records = Vec::with_capacity(table.rows.len());
    for record in table.records::<T>() {
        let (row, record) = record.map_err(|e| bad(e.line, &e.column, &e.value))?;
        for (column, v) in columns.into_iter().zip(values(&record)) {
            if !v.is_finite() {
                return Err(bad(row.line, column, table.cell(row, column)));
            }
        }
        records.push((row.line, record));
    }
    Ok((shown, records))
}

/// `value` of `column` on `line` must be >= 0.
pub(crate) fn non_negative(
    path: &str,
    line: u64,
    column: &'static str,
    value: f64,
) -> Result<(), SeaError> {
    if value < 0.0 {
        return Err(SeaError::Negative {
            path: path.to_string(),
            line,
            column,
            value,
        });
    }
    Ok(())
}

/// The frequency `value` on `line` must exceed the previous row's.
pub(crate) fn increasing(
    path: &str,
    line: u64,
    value: f64,
    previous: Option<&f64>,
) -> Result<(), SeaError> {
    match previous {
        Some(&previous) if value <= previous => Err(SeaError::NotIncreasing {
            path: path.to_string(),
            line,
            value,
            previous,
        }),
        _ => Ok(()),
    }
}
