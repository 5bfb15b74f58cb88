//! `shipcargo hbm SYSTEM.toml --out RESULT.csv [--json]` (owner: hbm): harmonic balance continuation of a
//! user-defined system (schema in docs/hbm.md; the library type is `shipcargo_hbm::SystemSpec`).
use crate::CliError;
use clap::Args;
use shipcargo_hbm::{Branch, Harmonics, HbmError, SystemSpec};
use std::fmt::Write as _;

#[derive(Args, Debug)]
pub struct HbmArgs {
    /// System definition (TOML): [system], [excitation], [[nonlinear]], [hbm], [continuation].
    pub system: std::path::PathBuf,
    /// Output CSV: one row per continuation point.
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// Print a JSON summary (points, folds, stability changes, wall time) on stdout.
    #[arg(long)]
    pub json: bool,
}

fn to_cli(e: HbmError) -> CliError {
    match e {
        HbmError::Input { .. } => CliError::input(format!("hbm: {e}")),
        other => CliError::failed(format!("hbm: {other}")),
    }
}

/// CSV with the columns documented in docs/hbm.md: omega, stable, newton_iterations, then per DOF i (1-based)
/// a1_dof{i}, peak_dof{i}, dof{i}_c0, dof{i}_c1, dof{i}_s1, ..., dof{i}_cH, dof{i}_sH.
pub fn branch_csv(branch: &Branch) -> String {
    let n = branch.n_dof;
    let h = branch.hbm.harmonics;
    let mut s = String::from("omega,stable,newton_iterations");
    for i in 1..=n {
        let _ = write!(s, ",a1_dof{i},peak_dof{i},dof{i}_c0");
        for k in 1..=h {
            let _ = write!(s, ",dof{i}_c{k},dof{i}_s{k}");
        }
    }
    s.push('\n');
    for p in &branch.points {
        let stable = match p.stable {
            Some(true) => "true",
            Some(false) => "false",
            None => "",
        };
        let _ = write!(s, "{:.17e},{stable},{}", p.omega, p.newton_iterations);
        for i in 0..n {
            let _ = write!(
                s,
                ",{:.17e},{:.17e},{:.17e}",
                p.amplitude[i], p.peak[i], p.coefficients[i]
            );
            for k in 1..=h {
                let _ = write!(
                    s,
                    ",{:.17e},{:.17e}",
                    p.coefficients[Harmonics::cos(k) * n + i],
                    p.coefficients[Harmonics::sin(k) * n + i]
                );
            }
        }
        s.push('\n');
    }
    s
}

pub fn run(args: &HbmArgs) -> Result<(), CliError> {
    let text = std::fs::read_to_string(&args.system)
        .map_err(|e| CliError::input(format!("hbm: cannot read {}: {e}", args.system.display())))?;
    let spec = SystemSpec::from_toml_str(&text).map_err(to_cli)?;
    if spec.continuation.is_none() {
        return Err(CliError::input(
            "hbm: continuation: missing [continuation] table (from, to, step)",
        ));
    }
    // Progress on stderr: indicatif draws only when stderr is a terminal, so CSV/JSON output and logs stay
    // clean. The fraction is of the parameter range (it steps back around folds).
    let bar = indicatif::ProgressBar::new(1000).with_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} {percent:>3}% {msg}",
        )
        .expect("static template"),
    );
    let branch = spec
        .run(&mut |p| {
            bar.set_position((p.fraction * 1000.0).round() as u64);
            bar.set_message(format!(
                "point {}, omega {:.5} rad/s",
                p.index + 1,
                p.point.omega
            ));
            true
        })
        .map_err(to_cli);
    bar.finish_and_clear();
    let branch = branch?;
    shipcargo_store::write_text_atomic(&args.out, &branch_csv(&branch))
        .map_err(|e| CliError::failed(format!("hbm: cannot write {}: {e}", args.out.display())))?;
    let note = branch.termination.message();
    if args.json {
        let summary = serde_json::json!({
            "points": branch.points.len(),
            "folds": branch.folds.iter().map(|f| serde_json::json!({"omega": f.omega, "amplitude": f.amplitude})).collect::<Vec<_>>(),
            "minor_reversals": branch.minor_reversals,
            "stability_changes": branch.stability_changes.iter().map(|c| serde_json::json!({
                "omega": c.omega, "kind": c.kind, "becomes_stable": c.becomes_stable})).collect::<Vec<_>>(),
            "stability_note": branch.stability_note,
            "newton_iterations": branch.total_newton_iterations,
            "wall_time_s": branch.wall_time_s,
            "timings": branch.timings,
            "stability_basis": branch.stability_basis,
            "termination": branch.termination,
            "complete": note.is_none(),
        });
        println!(
            "{}",
            serde_json::to_string_pretty(&summary).unwrap_or_default()
        );
    }
    match note {
        None => Ok(()),
        Some(msg) => Err(CliError::failed(format!(
            "hbm: {msg}; the {} points computed so far are in {}",
            branch.points.len(),
            args.out.display()
        ))),
    }
}
