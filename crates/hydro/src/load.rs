//! One loader for every caller (CLI, fit/pressure commands, Python bindings): a path list and a format.

use crate::database::HydroDatabase;
use crate::error::{HydroError, Result};
use crate::wamit::{load_wamit, WamitOptions};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Input format of [`load`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Format {
    /// WAMIT numeric output (also WASIM/WADAM WAMIT export): files or a file prefix.
    Wamit,
    /// The documented CSV tables, one per quantity.
    Csv,
    /// A database serialised with [`HydroDatabase::to_json`].
    Json,
}

impl Format {
    /// `wamit`, `csv` or `json`.
    pub fn parse(text: &str) -> Result<Self> {
        match text.trim().to_ascii_lowercase().as_str() {
            "wamit" => Ok(Self::Wamit),
            "csv" => Ok(Self::Csv),
            "json" => Ok(Self::Json),
            other => Err(HydroError::Invalid(format!(
                "format '{other}': expected wamit, csv or json"
            ))),
        }
    }
}

/// Options of [`load`]; `wamit` applies to the WAMIT format only.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LoadOptions {
    pub wamit: WamitOptions,
}

/// Loads and validates a hydrodynamic database.
pub fn load(paths: &[PathBuf], format: Format, options: &LoadOptions) -> Result<HydroDatabase> {
    if paths.is_empty() {
        return Err(HydroError::Missing("no input files".into()));
    }
    match format {
        Format::Wamit => load_wamit(paths, &options.wamit),
        Format::Csv => crate::table::load_tables(paths),
        Format::Json => {
            if paths.len() != 1 {
                return Err(HydroError::Invalid(
                    "the json format takes exactly one file".into(),
                ));
            }
            let text = std::fs::read_to_string(&paths[0]).map_err(|e| HydroError::Io {
                file: paths[0].display().to_string(),
                reason: e.to_string(),
            })?;
            HydroDatabase::from_json(&text)
        }
    }
}
