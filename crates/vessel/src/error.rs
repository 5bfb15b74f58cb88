//! Typed errors of the vessel crate. Bad input names the field and the value (the CLI exits with code 2,
//! Python raises `InputError`); a computation that fails is a [`VesselError::Solve`] (exit code 1).

use thiserror::Error;

#[derive(Debug, Error)]
pub enum VesselError {
    /// Bad input: a field of the scenario, a column of a table, an argument.
    #[error("{field}: {message}")]
    Input { field: String, message: String },
    /// A computation that did not succeed (singular system, eigen solver, ...).
    #[error("{what}: {detail}")]
    Solve { what: String, detail: String },
}

impl VesselError {
    pub fn input(field: impl Into<String>, message: impl Into<String>) -> Self {
        VesselError::Input {
            field: field.into(),
            message: message.into(),
        }
    }

    pub fn solve(what: impl Into<String>, detail: impl std::fmt::Display) -> Self {
        VesselError::Solve {
            what: what.into(),
            detail: detail.to_string(),
        }
    }

    /// True for bad input (exit code 2), false for a failed computation (exit code 1).
    pub fn is_input(&self) -> bool {
        matches!(self, VesselError::Input { .. })
    }
}

pub type Result<T> = std::result::Result<T, VesselError>;
