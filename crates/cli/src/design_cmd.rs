//! `shipcargo design DESIGN.toml [--csv DESIGNS.csv] [--json] [--jobs N]`: the sea-fastening design search
//! (docs/study-schema.md, design search): the fewest saddles that meet the limits, then the lowest largest
//! saddle force; every evaluated design and the Pareto front.

use crate::output::emit;
use crate::{outln, CliError};
use clap::Args;
use shipcargo_study::design::{Design, DesignSearch};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct DesignArgs {
    /// Design file (TOML): base, [limits], [[sea_state]], [search].
    pub design: PathBuf,
    /// Every evaluated design as CSV.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Print the result as JSON: {"chosen", "pareto", "evaluations", "wall_time_s"}.
    #[arg(long)]
    pub json: bool,
    /// Designs evaluated at once (default: the machine's cores).
    #[arg(long)]
    pub jobs: Option<usize>,
}

fn row(d: &Design) -> String {
    format!(
        "{} saddles, k = {:.3e} N/m, at {:.2}..{:.2} m{}: F_max {:.3} MN, sigma {:.2} MPa{}",
        d.saddles,
        d.stiffness,
        d.first,
        d.last,
        d.lashing_pretension
            .map_or(String::new(), |p| format!(", pretension {p:.3e} N")),
        d.saddle_force_max / 1e6,
        d.bending_stress_max / 1e6,
        if d.feasible {
            ""
        } else {
            " (violates a limit)"
        }
    )
}

pub fn run(a: &DesignArgs) -> Result<(), CliError> {
    let search = DesignSearch::from_path(&a.design)
        .map_err(|e| CliError::input(format!("{}: {e}", a.design.display())))?;
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if jobs == 0 {
        return Err(CliError::input("design: --jobs: 0 must be at least 1"));
    }
    let bar = indicatif::ProgressBar::new_spinner().with_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {pos} designs evaluated",
        )
        .expect("static template"),
    );
    let r = search
        .run(jobs, &|n| bar.set_position(n as u64))
        .map_err(|e| CliError::input(format!("design: {e}")))?;
    bar.finish_and_clear();
    if let Some(p) = &a.csv {
        let mut t = String::from(
            "saddles,stiffness_n_per_m,first_m,last_m,lashing_pretension_n,saddle_force_max_n,bending_stress_max_pa,feasible,stage,error\n",
        );
        for d in &r.evaluations {
            t += &format!(
                "{},{:e},{},{},{},{:e},{:e},{},{},\"{}\"\n",
                d.saddles,
                d.stiffness,
                d.first,
                d.last,
                d.lashing_pretension
                    .map_or(String::new(), |v| format!("{v:e}")),
                d.saddle_force_max,
                d.bending_stress_max,
                d.feasible,
                d.stage,
                d.error.as_deref().unwrap_or("").replace('"', "'")
            );
        }
        shipcargo_store::write_text_atomic(p, &t)
            .map_err(|e| CliError::failed(format!("--csv: {e}")))?;
    }
    if a.json {
        let v = serde_json::to_string_pretty(&serde_json::json!({
            "chosen": r.chosen,
            "pareto": r.pareto,
            "evaluations": r.evaluations,
            "wall_time_s": r.wall_time_s,
        }))
        .map_err(|e| CliError::failed(format!("JSON: {e}")))?;
        // NaN of failed designs is not JSON: null
        return emit(&(v.replace("NaN", "null") + "\n"));
    }
    let mut out = String::new();
    match &r.chosen {
        Some(d) => outln!(out, "chosen: {}", row(d)),
        None => outln!(out, "no design in the search box meets the limits"),
    }
    outln!(
        out,
        "Pareto front (saddles, F_max, sigma), feasible designs:"
    );
    for d in &r.pareto {
        outln!(out, "  {}", row(d));
    }
    outln!(
        out,
        "{} designs evaluated in {:.1} s with {jobs} jobs",
        r.evaluations.len(),
        r.wall_time_s
    );
    emit(&out)
}
