//! The one error type of the command-line program.

use thiserror::Error;

#[derive(Debug, Error)]
pub enum CliError {
    /// The user's input is wrong (a file, a field, a value): exit code 2.
    #[error("{0}")]
    Input(String),
    /// The input was accepted but the computation failed (e.g. did not converge): exit code 1.
    #[error("{0}")]
    Failed(String),
}

impl CliError {
    pub fn input(msg: impl Into<String>) -> Self {
        CliError::Input(msg.into())
    }

    pub fn failed(msg: impl Into<String>) -> Self {
        CliError::Failed(msg.into())
    }

    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Input(_) => 2,
            CliError::Failed(_) => 1,
        }
    }
}
