//! `shipcargo` — command-line front end of the workspace.
//!
//! Each subcommand family lives in its own module; this file only dispatches and turns errors into exit
//! codes: 2 for bad input (a message naming the field and value), 1 for a failure of the computation.

mod beam_cmd;
mod coupled_cmd;
mod design_cmd;
mod error;
mod hbm_cmd;
mod hydro_cmd;
mod hydro_fit_cmd;
mod output;
mod study_cmd;
mod vessel_cmd;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

pub use error::CliError;

/// Coupled hydro-structural dynamics of stiff cargo on heavy-lift vessels.
#[derive(Parser, Debug)]
#[command(name = "shipcargo", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Natural frequencies and mode shapes of a beam model (TOML).
    Modal(beam_cmd::ModalArgs),
    /// Static deflection, spring forces and internal forces of a beam model (TOML).
    Static(beam_cmd::StaticArgs),
    /// Harmonic balance solve / frequency continuation of a user-defined system (TOML).
    Hbm(hbm_cmd::HbmArgs),
    /// Hydrodynamic databases: import, RAOs, sectional fits, pressure distributions.
    Hydro(hydro_cmd::HydroArgs),
    /// The flexible hull in waves (scenario TOML): RAOs, dry and wet modes, still-water bending.
    Vessel(vessel_cmd::VesselArgs),
    /// Ship-cargo scenario at one sea state: saddle forces, detachment, cargo and hull bending.
    Run(coupled_cmd::RunArgs),
    /// Ship-cargo scenario swept over wave frequency or amplitude (continuation with folds and stability).
    Sweep(coupled_cmd::SweepArgs),
    /// Parametric grid or Monte Carlo study over a scenario: cases in parallel into one resumable HDF5 file.
    Study(study_cmd::StudyArgs),
    /// Sea-fastening design search: the fewest saddles that meet the force and stress limits, then the
    /// lowest force; the Pareto front.
    Design(design_cmd::DesignArgs),
    /// Coupled eigenfrequencies of a ship-cargo scenario (contacts closed), with the hull's energy share.
    Modes(coupled_cmd::ModesArgs),
}

/// Piped into `head` or `less`, a command-line tool should end quietly when the reader goes away, as Unix
/// tools do; Rust ignores SIGPIPE by default, which turns every later `println!` into a panic.
fn restore_default_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called once at start-up before any thread exists; SIG_DFL is always a valid disposition.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn main() -> ExitCode {
    restore_default_sigpipe();
    shipcargo_hbm::sequential_dense_kernels();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // clap prints help/version on stdout with exit 0 and usage errors on stderr with exit 2.
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    let result = match cli.command {
        Command::Modal(args) => beam_cmd::run_modal(&args),
        Command::Static(args) => beam_cmd::run_static(&args),
        Command::Hbm(args) => hbm_cmd::run(&args),
        Command::Hydro(args) => hydro_cmd::run(&args),
        Command::Vessel(args) => vessel_cmd::run(&args),
        Command::Run(args) => coupled_cmd::run(&args),
        Command::Sweep(args) => coupled_cmd::sweep(&args),
        Command::Modes(args) => coupled_cmd::modes(&args),
        Command::Study(args) => study_cmd::run(&args),
        Command::Design(args) => design_cmd::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
