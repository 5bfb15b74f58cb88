//! `shipcargo-study`: parametric grids and Monte Carlo samples over a ship-cargo scenario (docs/study-schema.md).
//!
//! A study file names a base scenario, grids and random draws of scenario values addressed by dotted paths
//! (`saddle.S1.stiffness`: the `[[saddle]]` named S1; `waves.amplitude`), and what to run per case (one sea
//! state, a sweep, or the coupled modes, for each requested mode and variant). The cases run in parallel and
//! land one by one in a study HDF5 file (shipcargo-store), each append atomic: an interrupted study resumes
//! with the cases still missing, and its result equals an uninterrupted run's.

// `!(x > 0.0)` is how a check that also rejects NaN reads most plainly.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod cases;
pub mod config;
pub mod design;
pub mod edit;
pub mod runner;

pub use cases::{expand, Case};
pub use config::{Analysis, Study};
pub use runner::{
    record_from_json, record_to_json, run_case, run_study, StudyProgress, StudyRun, StudySummary,
};

/// Errors of a study: bad input (exit 2 before any case runs) or the study file.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    #[error("{field}: {message}")]
    Input { field: String, message: String },
    #[error("{0}")]
    Store(#[from] shipcargo_store::StoreError),
}

impl StudyError {
    pub fn input(field: impl Into<String>, message: impl Into<String>) -> Self {
        StudyError::Input {
            field: field.into(),
            message: message.into(),
        }
    }
    pub fn is_input(&self) -> bool {
        matches!(self, StudyError::Input { .. })
    }
}

pub type Result<T> = std::result::Result<T, StudyError>;
