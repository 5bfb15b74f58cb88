//! `shipcargo modal` and `shipcargo static` (owner: beam): natural modes and static response of a beam
//! model given as TOML (docs/model-schema.md).
use crate::CliError;
use clap::Args;
use serde::Serialize;
use shipcargo_beam::{load_model, Assembly, Dof, SolveError};

#[derive(Args, Debug)]
pub struct ModalArgs {
    /// Model file (TOML).
    pub model: std::path::PathBuf,
    /// Number of lowest modes (rigid-body modes included).
    #[arg(long, default_value_t = 10)]
    pub modes: usize,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct StaticArgs {
    /// Model file (TOML).
    pub model: std::path::PathBuf,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct ModeOut {
    index: usize,
    omega_rad_s: f64,
    frequency_hz: f64,
    rigid: bool,
}

#[derive(Serialize)]
struct ModalOut {
    modes: Vec<ModeOut>,
}

#[derive(Serialize)]
struct NodeOut {
    beam: String,
    x: f64,
    u: f64,
    w: f64,
    theta: f64,
}

#[derive(Serialize)]
struct SpringOut {
    name: String,
    force: f64,
}

#[derive(Serialize)]
struct StaticOut {
    nodes: Vec<NodeOut>,
    springs: Vec<SpringOut>,
    max_abs_moment: f64,
    max_abs_deflection: f64,
}

fn assemble(path: &std::path::Path) -> Result<Assembly, CliError> {
    let model = load_model(path).map_err(|e| CliError::input(e.message))?;
    model
        .assemble()
        .map_err(|e| CliError::input(format!("{}: {}", path.display(), e.message)))
}

fn solve_error(path: &std::path::Path, e: SolveError) -> CliError {
    match e {
        // A mechanism is a modelling error of the input (missing supports), so exit 2.
        SolveError::Mechanism { .. } | SolveError::Invalid(_) => {
            CliError::input(format!("{}: {e}", path.display()))
        }
        _ => CliError::failed(format!("{}: {e}", path.display())),
    }
}

pub fn run_modal(args: &ModalArgs) -> Result<(), CliError> {
    if args.modes == 0 {
        return Err(CliError::input("--modes must be >= 1, got 0"));
    }
    let asm = assemble(&args.model)?;
    let sol = asm
        .modal(args.modes)
        .map_err(|e| solve_error(&args.model, e))?;
    let out = ModalOut {
        modes: sol
            .modes
            .iter()
            .map(|m| ModeOut {
                index: m.index,
                omega_rad_s: m.omega,
                frequency_hz: m.frequency_hz,
                rigid: m.rigid,
            })
            .collect(),
    };
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&out).map_err(|e| CliError::failed(e.to_string()))?
        );
    } else {
        println!(
            "{}: {} DOFs, {} rigid-body mode(s)",
            args.model.display(),
            asm.dofs.len(),
            sol.rigid_count
        );
        println!(
            "{:>5} {:>14} {:>14}  kind",
            "mode", "omega [rad/s]", "f [Hz]"
        );
        for m in &out.modes {
            println!(
                "{:>5} {:>14.4} {:>14.4}  {}",
                m.index,
                m.omega_rad_s,
                m.frequency_hz,
                if m.rigid { "rigid" } else { "elastic" }
            );
        }
    }
    Ok(())
}

pub fn run_static(args: &StaticArgs) -> Result<(), CliError> {
    let asm = assemble(&args.model)?;
    let sol = asm
        .solve_static()
        .map_err(|e| solve_error(&args.model, e))?;
    let u = &sol.displacement;
    let mut nodes = Vec::new();
    let mut max_w = 0.0f64;
    for (bi, b) in asm.dofs.beams.iter().enumerate() {
        for (k, &x) in b.x.iter().enumerate() {
            let w = u[asm.dofs.index(bi, k, Dof::W)];
            max_w = max_w.max(w.abs());
            nodes.push(NodeOut {
                beam: b.name.clone(),
                x,
                u: u[asm.dofs.index(bi, k, Dof::U)],
                w,
                theta: u[asm.dofs.index(bi, k, Dof::Theta)],
            });
        }
    }
    let springs: Vec<SpringOut> = asm
        .springs
        .iter()
        .zip(&sol.spring_forces)
        .map(|(s, &f)| SpringOut {
            name: s.name.clone(),
            force: f,
        })
        .collect();
    let out = StaticOut {
        nodes,
        springs,
        max_abs_moment: sol.max_abs_moment(),
        max_abs_deflection: max_w,
    };
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&out).map_err(|e| CliError::failed(e.to_string()))?
        );
        return Ok(());
    }
    println!(
        "{}: {} DOFs, {} elements",
        args.model.display(),
        asm.dofs.len(),
        asm.elements.len()
    );
    if !out.springs.is_empty() {
        println!("\n{:<20} {:>16}", "spring", "force [kN] (+ compression)");
        for s in &out.springs {
            println!("{:<20} {:>16.3}", s.name, s.force / 1e3);
        }
    }
    for &(g, r) in &sol.reactions {
        if let Some((bi, node, dof)) = asm.dofs.describe(g) {
            println!(
                "support reaction {:<6} on '{}' at x = {:.3} m: {:.3} kN{}",
                dof.name(),
                asm.dofs.beams[bi].name,
                asm.dofs.beams[bi].x[node],
                r / 1e3,
                if dof == Dof::Theta { " m" } else { "" }
            );
        }
    }
    let stress = sol
        .internal_forces
        .iter()
        .filter_map(|e| e.stress)
        .flatten()
        .fold(0.0f64, |a, s| a.max(s.abs()));
    println!("\nmax |w|      = {:.3} mm", out.max_abs_deflection * 1e3);
    println!("max |M|      = {:.3} MN m", out.max_abs_moment / 1e6);
    println!("max |M c/I|  = {:.3} MPa", stress / 1e6);
    // A compact deflection table: at most ~20 rows per beam.
    for (bi, b) in asm.dofs.beams.iter().enumerate() {
        let step = (b.x.len() / 20).max(1);
        println!(
            "\nbeam '{}'\n{:>10} {:>12} {:>12} {:>14}",
            b.name, "x [m]", "u [mm]", "w [mm]", "theta [mrad]"
        );
        for k in (0..b.x.len())
            .step_by(step)
            .chain(std::iter::once(b.x.len() - 1))
        {
            if step > 1 && k == b.x.len() - 1 && (b.x.len() - 1) % step == 0 {
                continue;
            }
            println!(
                "{:>10.3} {:>12.4} {:>12.4} {:>14.5}",
                b.x[k],
                u[asm.dofs.index(bi, k, Dof::U)] * 1e3,
                u[asm.dofs.index(bi, k, Dof::W)] * 1e3,
                u[asm.dofs.index(bi, k, Dof::Theta)] * 1e3
            );
        }
    }
    Ok(())
}
