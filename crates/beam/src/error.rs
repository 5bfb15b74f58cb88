//! Typed errors of the beam crate.

use thiserror::Error;

/// The model is invalid; the message names the offending field and value, on one line.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{message}")]
pub struct ModelError {
    pub message: String,
}

impl ModelError {
    pub fn new(message: impl Into<String>) -> Self {
        ModelError {
            message: message.into(),
        }
    }
}

/// A solver could not produce a result.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SolveError {
    /// The stiffness matrix is singular: some rigid-body motion is not removed by supports or springs.
    /// `motions` describes the unrestrained motions (e.g. "beam 'pile' translation in w").
    #[error("mechanism: rigid motion not removed by supports or springs ({})", motions.join("; "))]
    Mechanism { motions: Vec<String> },
    /// A factorisation failed (e.g. a non-positive pivot in Cholesky).
    #[error("{what}: factorisation failed ({detail})")]
    Factorization { what: String, detail: String },
    /// The iterative eigensolver did not converge; diagnostics included.
    #[error("eigensolver did not converge after {iterations} iterations (largest relative residual {residual:e})")]
    NotConverged { iterations: usize, residual: f64 },
    /// The request itself is invalid (e.g. zero modes, a displacement vector of the wrong length).
    #[error("{0}")]
    Invalid(String),
}
