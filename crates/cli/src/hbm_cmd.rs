//! `shipcargo hbm` (owner: hbm). Placeholder until the hbm crate lands.
use crate::CliError;
use clap::Args;

#[derive(Args, Debug)]
pub struct HbmArgs {
    pub system: std::path::PathBuf,
}

pub fn run(_args: &HbmArgs) -> Result<(), CliError> {
    Err(CliError::failed("hbm: not built yet"))
}
