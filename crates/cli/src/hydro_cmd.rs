//! `shipcargo hydro ...` (owner: hydro database side): `import`, `rao`; `fit` and `pressure` are dispatched
//! to `hydro_fit_cmd` (owner: fit/pressure side).
use crate::hydro_fit_cmd::{run_fit, run_pressure, FitArgs, PressureArgs};
use crate::output::emit;
use crate::{outln, CliError};
use clap::{Args, Subcommand};
use serde_json::{json, Value};
use shipcargo_hydro::database::dof_list;
use shipcargo_hydro::{
    load, rigid_body_rao, FirstColumn, Format, HydroDatabase, HydroError, LoadOptions,
    MassProperties, WamitOptions, DOF_NAMES,
};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct HydroArgs {
    #[command(subcommand)]
    pub command: HydroCommand,
}

#[derive(Subcommand, Debug)]
pub enum HydroCommand {
    /// Read and validate a hydrodynamic database; print a summary or (--json) the whole database.
    Import(ImportArgs),
    /// Rigid-body RAOs from the database and a mass file (amplitude and phase per DOF).
    Rao(RaoArgs),
    /// Fitted sectional a33, b33, c33 distributions per station and the moment check.
    Fit(FitArgs),
    /// Wave-pressure distribution per station and the global forces it implies.
    Pressure(PressureArgs),
}

/// How to read the database (shared by `import` and `rao`).
#[derive(Args, Debug)]
pub struct SourceArgs {
    /// WAMIT files or a file prefix (dir/vessel -> dir/vessel.1, .3, .hst, ...), or CSV tables.
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
    /// Input format: wamit, csv or json (a database saved as JSON).
    #[arg(long, default_value = "wamit")]
    pub format: String,
    /// Water density, kg/m^3 (WAMIT files do not carry it; default 1025).
    #[arg(long)]
    pub rho: Option<f64>,
    /// Gravity, m/s^2 (default: the .gdf header, else 9.81).
    #[arg(long)]
    pub g: Option<f64>,
    /// WAMIT length scale ULEN, m (default: the .gdf header, else 1).
    #[arg(long)]
    pub ulen: Option<f64>,
    /// Water depth, m (default infinite).
    #[arg(long)]
    pub depth: Option<f64>,
    /// First column of WAMIT files: period (s) or omega (rad/s).
    #[arg(long, default_value = "period")]
    pub first_column: String,
    /// Read .1 rows with I and J swapped (Capytaine 3.0.0 export).
    #[arg(long)]
    pub transpose_radiation: bool,
    /// Read period -1 as omega = inf and 0 as omega = 0: only for writers that swap WAMIT's labels
    /// (some Capytaine development versions; 3.0.0 writes WAMIT's own).
    #[arg(long)]
    pub swap_period_limits: bool,
}

#[derive(Args, Debug)]
pub struct ImportArgs {
    #[command(flatten)]
    pub source: SourceArgs,
    /// Print the whole database as JSON (SI units, project conventions).
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct RaoArgs {
    #[command(flatten)]
    pub source: SourceArgs,
    /// Mass properties (TOML: `matrix` 6x6, or `mass`, `centre_of_gravity`, `radii_of_gyration`/`inertia`).
    #[arg(long)]
    pub mass: PathBuf,
    /// Print the RAOs as JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &HydroArgs) -> Result<(), CliError> {
    match &args.command {
        HydroCommand::Import(a) => run_import(a),
        HydroCommand::Rao(a) => run_rao(a),
        HydroCommand::Fit(a) => run_fit(a),
        HydroCommand::Pressure(a) => run_pressure(a),
    }
}

/// Maps a library error to the CLI's: bad input -> exit 2, failed computation -> exit 1.
pub fn hydro_error(e: HydroError) -> CliError {
    match e {
        HydroError::Singular { .. } => CliError::failed(e.to_string()),
        _ => CliError::input(e.to_string()),
    }
}

/// Loads a database with default WAMIT options (for the fit/pressure commands in `hydro_fit_cmd`).
pub fn load_database(paths: &[PathBuf], format: &str) -> Result<HydroDatabase, CliError> {
    let format = Format::parse(format).map_err(|e| CliError::input(format!("--format: {e}")))?;
    load(paths, format, &LoadOptions::default()).map_err(hydro_error)
}

fn load_source(s: &SourceArgs) -> Result<HydroDatabase, CliError> {
    let format = Format::parse(&s.format).map_err(|e| CliError::input(format!("--format: {e}")))?;
    let first_column = match s.first_column.to_ascii_lowercase().as_str() {
        "period" => FirstColumn::Period,
        "omega" => FirstColumn::Omega,
        other => {
            return Err(CliError::input(format!(
                "--first-column '{other}': expected period or omega"
            )))
        }
    };
    for (name, v) in [
        ("--rho", s.rho),
        ("--g", s.g),
        ("--ulen", s.ulen),
        ("--depth", s.depth),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return Err(CliError::input(format!(
                    "{name} {v}: must be a positive number"
                )));
            }
        }
    }
    let options = LoadOptions {
        wamit: WamitOptions {
            rho: s.rho,
            g: s.g,
            ulen: s.ulen,
            depth: s.depth,
            first_column,
            transpose_radiation: s.transpose_radiation,
            swap_period_limits: s.swap_period_limits,
            ..Default::default()
        },
    };
    let mut db = load(&s.paths, format, &options).map_err(hydro_error)?;
    if format == Format::Csv {
        // CSV tables state rho/g/depth in their headers; command-line values override them.
        if let Some(r) = s.rho {
            db.rho = r;
        }
        if let Some(g) = s.g {
            db.g = g;
        }
        if s.depth.is_some() {
            db.depth = s.depth;
        }
    }
    Ok(db)
}

fn print_json(v: &Value) -> Result<(), CliError> {
    let text = serde_json::to_string_pretty(v)
        .map_err(|e| CliError::failed(format!("JSON output: {e}")))?;
    emit(&(text + "\n"))
}

fn run_import(a: &ImportArgs) -> Result<(), CliError> {
    let db = load_source(&a.source)?;
    if a.json {
        return print_json(&db.json_view());
    }
    let mut out = String::new();
    let w0 = db.omega[0];
    let w1 = db.omega[db.omega.len() - 1];
    outln!(out, "hydrodynamic database ({})", db.provenance.format);
    for f in &db.provenance.files {
        outln!(out, "  file      {f}");
    }
    outln!(
        out,
        "  omega     {} frequencies, {w0:.4} .. {w1:.4} rad/s",
        db.omega.len()
    );
    outln!(
        out,
        "  headings  {}",
        if db.heading.is_empty() {
            "none".to_string()
        } else {
            db.heading
                .iter()
                .map(|b| format!("{:.1} deg", b.to_degrees()))
                .collect::<Vec<_>>()
                .join(", ")
        }
    );
    outln!(out, "  DOFs      {} (radiation)", dof_list(&db.dofs));
    outln!(
        out,
        "  limits    zero-frequency A: {}, infinite-frequency A: {}",
        if db.added_mass_zero.is_some() {
            "yes"
        } else {
            "no"
        },
        if db.added_mass_infinite.is_some() {
            "yes"
        } else {
            "no"
        }
    );
    for (name, r) in [
        ("excitation", &db.excitation),
        ("Froude-Krylov", &db.froude_krylov),
        ("diffraction", &db.diffraction),
        ("RAOs", &db.rao),
    ] {
        if let Some(r) = r {
            outln!(out, "  {name:<13} {}", dof_list(&r.dofs));
        }
    }
    if let Some(c) = &db.hydrostatic {
        outln!(
            out,
            "  C33 {:.6e} N/m, C35 {:.6e} N, C55 {:.6e} N m",
            c[2][2],
            c[2][4],
            c[4][4]
        );
    }
    outln!(
        out,
        "  rho {} kg/m^3, g {} m/s^2, depth {}",
        db.rho,
        db.g,
        db.depth
            .map(|d| format!("{d} m"))
            .unwrap_or_else(|| "infinite".into())
    );
    for n in &db.provenance.notes {
        outln!(out, "  note      {n}");
    }
    emit(&out)
}

fn run_rao(a: &RaoArgs) -> Result<(), CliError> {
    let db = load_source(&a.source)?;
    let name = a.mass.display().to_string();
    let text = std::fs::read_to_string(&a.mass)
        .map_err(|e| CliError::input(format!("{name}: cannot read: {e}")))?;
    let mass = MassProperties::from_toml_str(&text, &name).map_err(hydro_error)?;
    let r = rigid_body_rao(&db, &mass).map_err(|e| match e {
        HydroError::Singular { .. } => hydro_error(e),
        other => CliError::input(format!("{name}: {other}")),
    })?;
    if a.json {
        let dofs: Vec<&str> = (0..6)
            .filter(|&d| r.dofs[d])
            .map(|d| DOF_NAMES[d])
            .collect();
        return print_json(&json!({
            "omega": r.omega,
            "heading": r.heading,
            "dofs": dofs,
            "amplitude": r.rao.json_part(|c| c.norm()),
            "phase": r.rao.json_part(|c| c.arg()),
            "re": r.rao.json_part(|c| c.re),
            "im": r.rao.json_part(|c| c.im),
            "comparison": r.comparison,
            "conventions": "per unit wave amplitude: m/m (surge, sway, heave), rad/m (roll, pitch, yaw); \
                q(t) = amplitude cos(w t + phase), phase in rad relative to the incident elevation at the origin; \
                positive pitch = bow down; heading = direction the waves travel, rad, pi = head seas",
        }));
    }
    let mut out = String::new();
    let idx: Vec<usize> = (0..6).filter(|&d| r.dofs[d]).collect();
    for (h, beta) in r.heading.iter().enumerate() {
        outln!(
            out,
            "heading {:.1} deg (amplitude per unit wave amplitude, phase lead in deg)",
            beta.to_degrees()
        );
        let mut head = format!("{:>9}", "omega");
        for &d in &idx {
            head += &format!(" {:>12} {:>8}", format!("|{}|", DOF_NAMES[d]), "phase");
        }
        outln!(out, "{head}");
        for (k, w) in r.omega.iter().enumerate() {
            let mut line = format!("{w:9.4}");
            for &d in &idx {
                let c = r.rao.values[h][k][d];
                line += &format!(" {:12.5e} {:8.2}", c.norm(), c.arg().to_degrees());
            }
            outln!(out, "{line}");
        }
    }
    if let Some(cmp) = &r.comparison {
        outln!(out, "comparison with the database's own RAOs:");
        for c in cmp {
            outln!(out,
                "  heading {:6.1} deg {:<6} max |X - X_db| / max |X_db| = {:.3e} (at {:.3} rad/s), max phase \
                 difference {:.2} deg",
                c.heading.to_degrees(),
                c.dof,
                c.max_relative_difference,
                c.omega_of_max,
                c.max_phase_difference.to_degrees()
            );
        }
    }
    emit(&out)
}
