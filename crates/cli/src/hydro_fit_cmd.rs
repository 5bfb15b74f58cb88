//! `shipcargo hydro fit` and `shipcargo hydro pressure` (owner: the fit/pressure side of hydro): sectional
//! a33/b33/c33 distributions fitted to a database's global coefficients, and the wave-pressure distribution
//! with the global loads it implies (docs/hydro-distributions.md).
use crate::hydro_cmd::load_database;
use crate::CliError;
use clap::Args;
use serde_json::{json, Value};
use shipcargo_hydro::fit::{fit_from_database, FitError, FitOptions, SectionalFit};
use shipcargo_hydro::pressure::{
    pressure_from_database, PressureError, PressureVariant, StationTable,
};
use shipcargo_hydro::Complex64;
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct FitArgs {
    /// Database files or prefix (dir/vessel -> dir/vessel.1, .3, .hst ...).
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
    /// Station table CSV (x_m, breadth_m, draught_m, ...), x in the database axes.
    #[arg(long)]
    pub stations: PathBuf,
    /// Wave frequency, rad/s (added mass and damping interpolated linearly).
    #[arg(long)]
    pub omega: f64,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
    /// Database format: wamit, csv or json.
    #[arg(long, default_value = "wamit")]
    pub format: String,
    /// Hydrostatic distribution: `strip` matches rho g b(x) of the station table to C; `fit` fits the family.
    #[arg(long, default_value = "strip")]
    pub c33: String,
}

#[derive(Args, Debug)]
pub struct PressureArgs {
    /// Database files or prefix.
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
    /// Station table CSV (x_m, breadth_m, draught_m, ...).
    #[arg(long)]
    pub stations: PathBuf,
    /// Wave frequency, rad/s.
    #[arg(long)]
    pub omega: f64,
    /// Wave heading, degrees: the direction the waves travel (180 = head seas); must be in the database.
    #[arg(long)]
    pub heading: f64,
    /// Which global load the distribution reproduces: heave or pitch.
    #[arg(long)]
    pub variant: String,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
    /// Database format: wamit, csv or json.
    #[arg(long, default_value = "wamit")]
    pub format: String,
}

fn read_stations(path: &Path) -> Result<StationTable, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("{}: cannot read: {e}", path.display())))?;
    StationTable::from_csv_str(&text, &path.display().to_string())
        .map_err(|e| CliError::input(e.to_string()))
}

fn check_omega(omega: f64) -> Result<(), CliError> {
    if !(omega.is_finite() && omega > 0.0) {
        return Err(CliError::input(format!(
            "--omega {omega}: must be a positive number of rad/s"
        )));
    }
    Ok(())
}

fn print_json(v: &Value) -> Result<(), CliError> {
    let text = serde_json::to_string_pretty(v)
        .map_err(|e| CliError::failed(format!("JSON output: {e}")))?;
    println!("{text}");
    Ok(())
}

fn fit_json(r: &Result<SectionalFit, FitError>) -> Value {
    match r {
        Ok(f) => serde_json::to_value(f).unwrap_or_else(|e| json!({ "error": e.to_string() })),
        Err(e) => json!({ "error": e.to_string() }),
    }
}

pub fn run_fit(args: &FitArgs) -> Result<(), CliError> {
    check_omega(args.omega)?;
    let st = read_stations(&args.stations)?;
    let db = load_database(&args.paths, &args.format)?;
    let strip: Option<Vec<f64>> = match args.c33.to_ascii_lowercase().as_str() {
        "strip" => Some(st.breadth.iter().map(|b| db.rho * db.g * b).collect()),
        "fit" => None,
        other => {
            return Err(CliError::input(format!(
                "--c33 '{other}': expected strip or fit"
            )))
        }
    };
    let fits = fit_from_database(
        &db,
        &st.x,
        args.omega,
        strip.as_deref(),
        &FitOptions::default(),
    )
    .map_err(|e| match e {
        FitError::Database(_) | FitError::Stations(_) => CliError::input(e.to_string()),
        _ => CliError::failed(e.to_string()),
    })?;
    let parts = [
        ("added_mass", &fits.added_mass),
        ("damping", &fits.damping),
        ("hydrostatic", &fits.hydrostatic),
    ];
    if args.json {
        let mut v = json!({ "omega": args.omega, "x": st.x, "units": {
            "added_mass": "kg/m (per_metre), kg (lumped)",
            "damping": "N s/m^2 (per_metre), N s/m (lumped)",
            "hydrostatic": "N/m^2 (per_metre), N/m (lumped)" },
            "convention": "m35 = -int x f dx (pitch positive bow down, x forward); residuals relative to |m33|, sqrt(|m33 m55|), |m55|" });
        for (name, r) in parts {
            v[name] = fit_json(r);
        }
        print_json(&v)?;
    } else {
        println!(
            "hydro fit at omega = {} rad/s, {} stations, x = {:.3} .. {:.3} m",
            args.omega,
            st.x.len(),
            st.x[0],
            st.x[st.x.len() - 1]
        );
        println!(
            "{:<12} {:>14} {:>14} {:>14} | {:>9} {:>9} {:>9} | {:>9}",
            "quantity", "target 33", "35", "55", "shape r35", "shape r55", "max |r|", "lumped"
        );
        for (name, r) in parts {
            match r {
                Ok(f) => println!(
                    "{:<12} {:>14.6e} {:>14.6e} {:>14.6e} | {:>9.1e} {:>9.1e} {:>9.1e} | {:>9.1e}",
                    name,
                    f.target.m33,
                    f.target.m35,
                    f.target.m55,
                    f.shape_residuals.r35,
                    f.shape_residuals.r55,
                    f.residuals.max_abs(),
                    f.lumped_residuals.max_abs()
                ),
                Err(e) => println!("{name:<12} not fitted: {e}"),
            }
        }
        println!(
            "{:>9} {:>14} {:>14} {:>14}",
            "x m", "a33 kg/m", "b33 N s/m^2", "c33 N/m^2"
        );
        let col = |r: &Result<SectionalFit, FitError>, i: usize| match r {
            Ok(f) => format!("{:>14.6e}", f.distribution.per_metre[i]),
            Err(_) => format!("{:>14}", "-"),
        };
        for (i, x) in st.x.iter().enumerate() {
            println!(
                "{x:>9.3} {} {} {}",
                col(&fits.added_mass, i),
                col(&fits.damping, i),
                col(&fits.hydrostatic, i)
            );
        }
    }
    let failed: Vec<String> = parts
        .iter()
        .filter_map(|(_, r)| r.as_ref().err().map(|e| e.to_string()))
        .collect();
    if failed.is_empty() {
        Ok(())
    } else {
        Err(CliError::failed(failed.join("; ")))
    }
}

pub fn run_pressure(args: &PressureArgs) -> Result<(), CliError> {
    check_omega(args.omega)?;
    if !args.heading.is_finite() {
        return Err(CliError::input(format!(
            "--heading {}: must be a number of degrees",
            args.heading
        )));
    }
    let variant = match args.variant.to_ascii_lowercase().as_str() {
        "heave" => PressureVariant::Heave,
        "pitch" => PressureVariant::Pitch,
        other => {
            return Err(CliError::input(format!(
                "--variant '{other}': expected heave or pitch"
            )))
        }
    };
    let st = read_stations(&args.stations)?;
    let db = load_database(&args.paths, &args.format)?;
    let r = pressure_from_database(&db, &st, args.omega, args.heading.to_radians(), variant)
        .map_err(|e| match e {
            PressureError::Degenerate { .. } => CliError::failed(e.to_string()),
            _ => CliError::input(e.to_string()),
        })?;
    let d = &r.distribution;
    if args.json {
        let c = |z: Complex64| json!({ "re": z.re, "im": z.im, "amplitude": z.norm(), "phase": z.arg() });
        let v = json!({
            "omega": r.omega, "heading": d.heading, "variant": d.variant.to_string(), "k": d.k,
            "convention": "complex amplitudes per metre of wave amplitude, q(t) = Re(Q e^{+i w t}); phase in rad; pitch positive bow down; hermite moments in beam theta = dw/dx",
            "pressure_amplitude": d.amplitude, "pressure_phase": d.phase, "thesis_phase": d.thesis_phase,
            "x": d.x,
            "nodal_force": { "amplitude": d.nodal_amplitude(), "phase": d.nodal_phase(),
                             "re": d.nodal_force.iter().map(|f| f.re).collect::<Vec<_>>(),
                             "im": d.nodal_force.iter().map(|f| f.im).collect::<Vec<_>>() },
            "hermite": { "force_re": d.hermite_force.iter().map(|f| f.re).collect::<Vec<_>>(),
                         "force_im": d.hermite_force.iter().map(|f| f.im).collect::<Vec<_>>(),
                         "moment_re": d.hermite_moment.iter().map(|f| f.re).collect::<Vec<_>>(),
                         "moment_im": d.hermite_moment.iter().map(|f| f.im).collect::<Vec<_>>() },
            "implied": { "heave_force": c(d.heave_force), "pitch_moment": c(d.pitch_moment) },
            "database": { "heave_force": c(r.heave_target), "pitch_moment": c(r.pitch_target) },
            "mismatch": r.mismatch,
        });
        return print_json(&v);
    }
    println!(
        "hydro pressure at omega = {} rad/s, heading {} deg, {} variant: k = {:.6e} rad/m",
        r.omega, args.heading, d.variant, d.k
    );
    println!(
        "  pressure amplitude p_a = {:.6e} Pa per m wave amplitude, phase {:.4} rad",
        d.amplitude, d.phase
    );
    let show = |name: &str, implied: Complex64, target: Complex64, unit: &str| {
        println!(
            "  {name:<12} implied {:.6e} {unit} at {:+.4} rad | database {:.6e} {unit} at {:+.4} rad | ratio-1 {:+.4}",
            implied.norm(),
            implied.arg(),
            target.norm(),
            target.arg(),
            implied.norm() / target.norm() - 1.0
        )
    };
    show("heave force", d.heave_force, r.heave_target, "N/m");
    show("pitch moment", d.pitch_moment, r.pitch_target, "N m/m");
    println!("{:>9} {:>14} {:>10}", "x m", "|F_i| N/m", "phase rad");
    for (i, x) in d.x.iter().enumerate() {
        println!(
            "{x:>9.3} {:>14.6e} {:>10.4}",
            d.nodal_force[i].norm(),
            d.nodal_force[i].arg()
        );
    }
    Ok(())
}
