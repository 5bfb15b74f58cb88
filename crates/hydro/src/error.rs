//! Typed errors of the database side of the crate (readers, interpolation, RAO solve).

use thiserror::Error;

/// Everything that can go wrong when reading, assembling or using a [`crate::HydroDatabase`].
///
/// Reader errors carry the file (as given by the caller) and the 1-based line number so that a user can go
/// straight to the offending row.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum HydroError {
    /// A file could not be read at all.
    #[error("{file}: cannot read: {reason}")]
    Io { file: String, reason: String },
    /// A row of a data file is malformed (wrong column count, non-numeric or non-finite value, bad index...).
    #[error("{file}:{line}: {problem}")]
    Parse {
        file: String,
        line: usize,
        problem: String,
    },
    /// A file is readable row by row but incomplete or inconsistent as a whole (missing DOFs or frequencies,
    /// non-monotonic period column, duplicated entries...).
    #[error("{file}: {problem}")]
    Inconsistent { file: String, problem: String },
    /// The assembled database (or arrays handed to the constructor) is not valid.
    #[error("invalid hydrodynamic database: {0}")]
    Invalid(String),
    /// A frequency outside the tabulated range was requested without an extrapolation rule.
    #[error("omega = {omega} rad/s is outside the tabulated range [{min:.6}, {max:.6}] rad/s (no extrapolation allowed)")]
    OutOfRange { omega: f64, min: f64, max: f64 },
    /// A heading that is not in the database was requested.
    #[error(
        "heading {heading:.6} rad ({deg:.3} deg) is not in the database (available: {available})"
    )]
    UnknownHeading {
        heading: f64,
        deg: f64,
        available: String,
    },
    /// A quantity needed for a computation is absent (e.g. no excitation for an RAO).
    #[error("missing data: {0}")]
    Missing(String),
    /// The equation of motion could not be solved (singular dynamic stiffness).
    #[error(
        "singular equation of motion at omega = {omega} rad/s, heading {heading} rad: {detail}"
    )]
    Singular {
        omega: f64,
        heading: f64,
        detail: String,
    },
}

pub type Result<T> = std::result::Result<T, HydroError>;
