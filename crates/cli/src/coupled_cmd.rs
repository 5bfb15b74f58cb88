//! `shipcargo run` and `shipcargo modes`: the ship-cargo scenario at one sea state, and its coupled
//! eigenfrequencies (docs/coupled.md, docs/scenario-schema.md).

use crate::output::emit;
use crate::{outln, CliError};
use clap::{Args, ValueEnum};
use serde_json::json;
use shipcargo_coupled::output::{solution_record, summary_json};
use shipcargo_coupled::{CoupledModel, Mode};
use shipcargo_store::Record;
use shipcargo_vessel::VesselError;
use std::path::PathBuf;

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ModeArg {
    TwoWay,
    OneWay,
}

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct RunArgs {
    /// Scenario file (TOML: beam model, [vessel], [[cargo]], [[saddle]], ...).
    pub scenario: PathBuf,
    /// Override the file's `mode`.
    #[arg(long, value_enum)]
    pub mode: Option<ModeArg>,
    /// Every contact a linear spring (tension allowed).
    #[arg(long)]
    pub linear: bool,
    /// Wave frequency, rad/s (default: [waves] omega).
    #[arg(long)]
    pub omega: Option<f64>,
    /// Wave amplitude, m (default: [waves] amplitude).
    #[arg(long)]
    pub amplitude: Option<f64>,
    /// Skip the stability analysis ("stable": null; the linear variant is always null).
    #[arg(long)]
    pub no_stability: bool,
    #[arg(long)]
    pub json: bool,
    /// Write the solution (all DOF harmonics, settings) to this HDF5 file.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct ModesArgs {
    pub scenario: PathBuf,
    #[arg(long, default_value_t = 10)]
    pub modes: usize,
    /// No added mass.
    #[arg(long, conflicts_with = "omega")]
    pub dry: bool,
    /// Added mass frozen at this frequency, rad/s (default: self-consistent).
    #[arg(long)]
    pub omega: Option<f64>,
    #[arg(long)]
    pub json: bool,
}

fn err(path: &std::path::Path, e: VesselError) -> CliError {
    let msg = format!("{}: {e}", path.display());
    if e.is_input() {
        CliError::input(msg)
    } else {
        CliError::failed(msg)
    }
}

fn build(
    path: &std::path::Path,
    mode: Option<ModeArg>,
    linear: bool,
) -> Result<CoupledModel, CliError> {
    let mode = mode.map(|m| match m {
        ModeArg::TwoWay => Mode::TwoWay,
        ModeArg::OneWay => Mode::OneWay,
    });
    let m = CoupledModel::from_path_with(path, mode, linear.then_some(true))
        .map_err(|e| err(path, e))?;
    for n in &m.notes() {
        eprintln!("note: {n}");
    }
    Ok(m)
}

pub fn run(a: &RunArgs) -> Result<(), CliError> {
    let m = build(&a.scenario, a.mode, a.linear)?;
    let waves = m.tables.waves;
    let omega = a.omega.or(waves.map(|w| w.omega)).ok_or_else(|| {
        CliError::input(format!(
            "{}: waves.omega: give [waves] omega or --omega",
            a.scenario.display()
        ))
    })?;
    let amplitude = a.amplitude.or(waves.map(|w| w.amplitude)).ok_or_else(|| {
        CliError::input(format!(
            "{}: waves.amplitude: give [waves] amplitude or --amplitude",
            a.scenario.display()
        ))
    })?;
    let r = m
        .run_with(omega, amplitude, !a.no_stability)
        .map_err(|e| err(&a.scenario, e))?;
    if let Some(p) = &a.out {
        solution_record(&m, &r)
            .save(p)
            .map_err(|e| CliError::failed(format!("--out {}: {e}", p.display())))?;
    }
    if a.json {
        return emit(&(summary_json(&r).to_string() + "\n"));
    }
    let mut out = String::new();
    outln!(
        out,
        "{}{}, omega {omega} rad/s, wave amplitude {amplitude} m, H = {}",
        if r.one_way { "one-way" } else { "two-way" },
        if r.linear { " linear" } else { "" },
        r.harmonics
    );
    outln!(
        out,
        "{:<12} {:>12} {:>12} {:>12} {:>12} {:>10}",
        "saddle",
        "static MN",
        "F min MN",
        "F max MN",
        "gap max mm",
        "open"
    );
    for (s, (_, f0)) in r.saddles.iter().zip(&r.static_saddles) {
        outln!(
            out,
            "{:<12} {:12.4} {:12.4} {:12.4} {:12.3} {:10.3}",
            s.name,
            f0 / 1e6,
            s.force_min / 1e6,
            s.force_max / 1e6,
            1e3 * s.gap_max,
            s.open_fraction
        );
    }
    for c in &r.cargo {
        outln!(
            out,
            "cargo {}: max |M| {:.4} MN m at {:.2} m, sigma {}, deflection {:.3} mm",
            c.name,
            c.max_abs_moment / 1e6,
            c.max_abs_moment_at,
            c.max_bending_stress
                .map_or("-".into(), |s| format!("{:.3} MPa", s / 1e6)),
            1e3 * c.max_deflection
        );
    }
    match (r.stable, r.critical_exponent) {
        (Some(st), Some((re, im))) => outln!(
            out,
            "stability (Hill): {} (critical Floquet exponent {re:+.3e} {im:+.3e}i 1/s)",
            if st { "stable" } else { "unstable" }
        ),
        _ => outln!(out, "stability: not computed"),
    }
    if let Some(h) = &r.hull {
        outln!(
            out,
            "hull: max |M| {:.4} MN m at x = {:.2} m",
            h.max_abs_moment / 1e6,
            h.max_abs_moment_at
        );
    }
    if let Some(p) = &a.out {
        outln!(out, "written: {}", p.display());
    }
    emit(&out)
}

pub fn modes(a: &ModesArgs) -> Result<(), CliError> {
    let kind = crate::vessel_cmd::mode_kind(a.modes, a.dry, a.omega)?;
    // the coupled modes are the two-way system's, whatever the file's mode
    let m = build(&a.scenario, Some(ModeArg::TwoWay), false)?;
    let modes = m.modes(a.modes, kind).map_err(|e| err(&a.scenario, e))?;
    if a.json {
        let out = json!({"modes": modes.iter().map(|md| json!({
            "index": md.index, "omega_rad_s": md.omega, "frequency_hz": md.frequency_hz,
            "hull_energy_fraction": md.hull_energy_fraction, "iterations": md.iterations,
        })).collect::<Vec<_>>()});
        return emit(&(out.to_string() + "\n"));
    }
    let mut out = String::new();
    outln!(
        out,
        "{:>5} {:>12} {:>10} {:>12}",
        "mode",
        "omega rad/s",
        "f Hz",
        "hull energy"
    );
    for md in &modes {
        outln!(
            out,
            "{:>5} {:12.5} {:10.5} {:12.3}",
            md.index,
            md.omega,
            md.frequency_hz,
            md.hull_energy_fraction
        );
    }
    emit(&out)
}
