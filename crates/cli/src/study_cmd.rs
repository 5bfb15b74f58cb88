//! `shipcargo study STUDY.toml --out STUDY.h5 [--jobs N] [--resume]`: the cases of a parametric or Monte
//! Carlo study in parallel, each appended to one HDF5 study file as it finishes (docs/study-schema.md).

use crate::output::emit;
use crate::{outln, CliError};
use clap::Args;
use shipcargo_study::{run_study, Study, StudyError};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct StudyArgs {
    /// Study file (TOML): base, [[grid]], [[random]], [run].
    pub study: PathBuf,
    /// The study's HDF5 file (one group per case under /cases).
    #[arg(long)]
    pub out: PathBuf,
    /// Cases run at once (default: the machine's cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Finish an interrupted study: the cases already in --out are kept and not run again.
    #[arg(long)]
    pub resume: bool,
}

fn err(e: StudyError) -> CliError {
    if e.is_input() {
        CliError::input(format!("study: {e}"))
    } else {
        CliError::failed(format!("study: {e}"))
    }
}

pub fn run(a: &StudyArgs) -> Result<(), CliError> {
    let study = Study::from_path(&a.study).map_err(|e| {
        let msg = format!("{}: {e}", a.study.display());
        if e.is_input() {
            CliError::input(msg)
        } else {
            CliError::failed(msg)
        }
    })?;
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if jobs == 0 {
        return Err(CliError::input("study: --jobs: 0 must be at least 1"));
    }
    // Progress on stderr (drawn only on a terminal): cases done, the case rate and the time left.
    let bar = indicatif::ProgressBar::new(0).with_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} cases, {per_sec}, ETA {eta} {msg}",
        )
        .expect("static template"),
    );
    let result = run_study(&study, &a.out, jobs, a.resume, &|p| {
        bar.set_length(p.total as u64);
        bar.set_position(p.done as u64);
        bar.set_message(p.case.name.clone());
    });
    bar.finish_and_clear();
    let s = result.map_err(err)?;
    let mut out = String::new();
    outln!(
        out,
        "{}: {} cases ({} run now, {} already in the file), {} complete, {} failed, {:.1} s with {jobs} jobs; written: {}",
        study.name,
        s.total,
        s.total - s.skipped,
        s.skipped,
        s.completed,
        s.failed,
        s.wall_time_s,
        a.out.display()
    );
    emit(&out)
}
