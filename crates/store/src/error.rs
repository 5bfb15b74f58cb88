//! Errors of the store: every message names the file/object path and what was wrong with it.

use std::path::PathBuf;

/// Everything that can go wrong reading or writing a shipcargo HDF5 file.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    /// The HDF5 library refused an operation; `context` says which object we were touching.
    #[error("HDF5 error while {context}: {source}")]
    Hdf5 {
        context: String,
        #[source]
        source: hdf5::Error,
    },
    /// A file-system operation (temporary file, rename, copy) failed.
    #[error("I/O error on {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The file opens, but does not follow the schema (missing dataset, wrong shape, wrong kind, ...).
    #[error("schema error at {location}: {problem}")]
    Schema { location: String, problem: String },
    /// A record handed to the store is inconsistent (e.g. array shapes that do not agree).
    #[error("invalid {field}: {problem}")]
    Invalid { field: String, problem: String },
    /// A JSON attribute (study parameters / input) could not be encoded or decoded.
    #[error("JSON error in {location}: {source}")]
    Json {
        location: String,
        #[source]
        source: serde_json::Error,
    },
}

pub type Result<T> = std::result::Result<T, StoreError>;

/// Adds the "what were we doing" context to an `hdf5::Result`.
pub(crate) trait Context<T> {
    fn ctx(self, context: impl FnOnce() -> String) -> Result<T>;
}

impl<T> Context<T> for hdf5::Result<T> {
    fn ctx(self, context: impl FnOnce() -> String) -> Result<T> {
        self.map_err(|source| StoreError::Hdf5 {
            context: context(),
            source,
        })
    }
}

pub(crate) fn schema(location: impl Into<String>, problem: impl Into<String>) -> StoreError {
    StoreError::Schema {
        location: location.into(),
        problem: problem.into(),
    }
}

pub(crate) fn invalid(field: impl Into<String>, problem: impl Into<String>) -> StoreError {
    StoreError::Invalid {
        field: field.into(),
        problem: problem.into(),
    }
}
