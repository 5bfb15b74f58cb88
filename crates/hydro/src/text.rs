//! Small helpers shared by the text readers: numbered data rows and strict number parsing.

use crate::error::{HydroError, Result};

/// A non-blank, non-comment row of a text file with its 1-based line number.
pub(crate) struct Row<'a> {
    pub line: usize,
    pub fields: Vec<&'a str>,
}

/// True for lines the numeric readers skip: blank, or starting with `#`, `!` or `%` (comments some
/// exporters add; WAMIT itself writes none).
fn is_comment(line: &str) -> bool {
    let t = line.trim_start();
    t.is_empty() || t.starts_with('#') || t.starts_with('!') || t.starts_with('%')
}

/// Whitespace-separated rows of a WAMIT numeric file.
pub(crate) fn whitespace_rows(text: &str) -> Vec<Row<'_>> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| !is_comment(l))
        .map(|(k, l)| Row {
            line: k + 1,
            fields: l.split_whitespace().collect(),
        })
        .collect()
}

/// Parses a finite number, accepting Fortran `D` exponents (`1.5D+03`). Names file, line and column.
pub(crate) fn number(file: &str, line: usize, what: &str, text: &str) -> Result<f64> {
    let t = text.trim();
    let v = t
        .replace(['D', 'd'], "E")
        .parse::<f64>()
        .map_err(|_| HydroError::Parse {
            file: file.into(),
            line,
            problem: format!("{what}: '{t}' is not a number"),
        })?;
    if !v.is_finite() {
        return Err(HydroError::Parse {
            file: file.into(),
            line,
            problem: format!("{what}: '{t}' is not a finite number"),
        });
    }
    Ok(v)
}

/// Parses a 1-based mode index 1..=6 (a generalised mode > 6 yields `Ok(None)` so the caller can skip it).
pub(crate) fn mode(file: &str, line: usize, what: &str, text: &str) -> Result<Option<usize>> {
    let t = text.trim();
    let v: i64 = t.parse().map_err(|_| HydroError::Parse {
        file: file.into(),
        line,
        problem: format!("{what}: '{t}' is not an integer mode index"),
    })?;
    match v {
        1..=6 => Ok(Some(v as usize - 1)),
        7.. => Ok(None),
        _ => Err(HydroError::Parse {
            file: file.into(),
            line,
            problem: format!("{what}: mode index {v} must be 1..6 (or > 6 for generalised modes)"),
        }),
    }
}

pub(crate) fn parse_err(file: &str, line: usize, problem: String) -> HydroError {
    HydroError::Parse {
        file: file.into(),
        line,
        problem,
    }
}

pub(crate) fn inconsistent(file: &str, problem: String) -> HydroError {
    HydroError::Inconsistent {
        file: file.into(),
        problem,
    }
}
