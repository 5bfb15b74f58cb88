//! `shipcargo hydro ...` (owner: hydro). Placeholder until the hydro crate lands.
use crate::CliError;
use clap::Args;

#[derive(Args, Debug)]
pub struct HydroArgs {
    pub rest: Vec<String>,
}

pub fn run(_args: &HydroArgs) -> Result<(), CliError> {
    Err(CliError::failed("hydro: not built yet"))
}
