//! `shipcargo modal` and `shipcargo static` (owner: beam). Placeholder until the beam crate lands.
use crate::CliError;
use clap::Args;

#[derive(Args, Debug)]
pub struct ModalArgs {
    pub model: std::path::PathBuf,
}

#[derive(Args, Debug)]
pub struct StaticArgs {
    pub model: std::path::PathBuf,
}

pub fn run_modal(_args: &ModalArgs) -> Result<(), CliError> {
    Err(CliError::failed("modal: not built yet"))
}

pub fn run_static(_args: &StaticArgs) -> Result<(), CliError> {
    Err(CliError::failed("static: not built yet"))
}
