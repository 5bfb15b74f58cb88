//! `shipcargo run`, `shipcargo sweep` and `shipcargo modes`: the ship-cargo scenario at one sea state,
//! swept over wave frequency or amplitude, and its coupled eigenfrequencies (docs/coupled.md, docs/scenario-schema.md).

use crate::output::emit;
use crate::{outln, CliError};
use clap::{Args, ValueEnum};
use serde_json::json;
use shipcargo_coupled::output::{summary_json, sweep_csv, sweep_json};
use shipcargo_coupled::records::{modes_record, run_record, sweep_labelled};
use shipcargo_coupled::scenario::SweepParameter;
use shipcargo_coupled::{CoupledModel, Mode, SweepSettings};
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
    /// Write the run record (labelled HDF5, docs/store.md: saddle forces over time and per harmonic,
    /// cargo and hull moments, the static state, all DOF harmonics) to this file.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace an existing --out file (otherwise an existing file is left alone and the command fails).
    #[arg(long)]
    pub overwrite: bool,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ParameterArg {
    Omega,
    Amplitude,
}

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct SweepArgs {
    /// Scenario file (TOML); its [sweep] table gives the defaults of --parameter, --from, --to, --step.
    pub scenario: PathBuf,
    #[arg(long, value_enum)]
    pub mode: Option<ModeArg>,
    /// Every contact a linear spring (tension allowed); solved at every step, no continuation.
    #[arg(long)]
    pub linear: bool,
    /// What to sweep: the wave frequency (rad/s) or the wave amplitude (m).
    #[arg(long, value_enum)]
    pub parameter: Option<ParameterArg>,
    #[arg(long)]
    pub from: Option<f64>,
    #[arg(long)]
    pub to: Option<f64>,
    /// First continuation step (grid step of the linear variant), in parameter units.
    #[arg(long)]
    pub step: Option<f64>,
    /// Largest continuation step (default 5 step).
    #[arg(long)]
    pub step_max: Option<f64>,
    #[arg(long)]
    pub max_points: Option<usize>,
    /// Wave frequency of an amplitude sweep (default: [waves] omega).
    #[arg(long)]
    pub omega: Option<f64>,
    /// Wave amplitude of a frequency sweep (default: [waves] amplitude).
    #[arg(long)]
    pub amplitude: Option<f64>,
    /// Skip the stability of every point.
    #[arg(long)]
    pub no_stability: bool,
    /// The sweep record (labelled HDF5, docs/store.md): per-point saddle, lashing, cargo and hull results,
    /// stability, Floquet exponents, all DOF harmonics.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an existing --out file (otherwise an existing file is left alone and the command fails).
    #[arg(long)]
    pub overwrite: bool,
    /// One row per point: omega, amplitude, stable, saddle/lashing/cargo/hull summaries.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Print {"points": [...], "folds": [...], ...} on stdout.
    #[arg(long)]
    pub json: bool,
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
    /// Write the modes record (labelled HDF5, docs/store.md: frequencies, hull energy fractions, shapes).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace an existing --out file.
    #[arg(long)]
    pub overwrite: bool,
}

/// Refuses an existing output file unless --overwrite was given (checked before the computation).
fn check_out(path: Option<&std::path::Path>, overwrite: bool) -> Result<(), CliError> {
    match path {
        Some(p) if !overwrite && p.exists() => Err(CliError::input(format!(
            "--out {}: the file exists; pass --overwrite to replace it",
            p.display()
        ))),
        _ => Ok(()),
    }
}

fn save_record(
    rec: &shipcargo_store::LabelledRecord,
    path: &std::path::Path,
    overwrite: bool,
) -> Result<(), CliError> {
    rec.save(path, overwrite)
        .map_err(|e| CliError::failed(format!("--out {}: {e}", path.display())))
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
    check_out(a.out.as_deref(), a.overwrite)?;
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
    let r = shipcargo_coupled::run_with(&m, omega, amplitude, !a.no_stability)
        .map_err(|e| err(&a.scenario, e))?;
    if let Some(p) = &a.out {
        save_record(&run_record(&m, &r), p, a.overwrite)?;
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
        if r.stoppers.is_empty() {
            "saddle"
        } else {
            "saddle/stop"
        },
        "static MN",
        "F min MN",
        "F max MN",
        "gap max mm",
        "open"
    );
    let contacts =
        (r.saddles.iter().zip(&r.static_saddles)).chain(r.stoppers.iter().zip(&r.static_stoppers));
    for (s, (_, f0)) in contacts {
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
    for s in &r.saddles {
        if let Some(f) = &s.friction {
            outln!(
                out,
                "friction {}: {:.4} to {:.4} MN on the cargo (+x forward), stick {:.3}, slip {:.3}, slip {:.3} mm per cycle, {:.4e} J per cycle",
                s.name,
                f.force_min / 1e6,
                f.force_max / 1e6,
                f.stick_fraction,
                f.slip_fraction,
                1e3 * f.slip_per_cycle,
                f.dissipation_per_cycle
            );
        }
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

pub fn sweep(a: &SweepArgs) -> Result<(), CliError> {
    check_out(Some(&a.out), a.overwrite)?;
    let m = build(&a.scenario, a.mode, a.linear)?;
    let file = m.tables.sweep;
    let waves = m.tables.waves;
    let need = |v: Option<f64>, key: &str| {
        v.ok_or_else(|| {
            CliError::input(format!(
                "{}: sweep.{key}: give [sweep] {key} or --{key}",
                a.scenario.display()
            ))
        })
    };
    let parameter = match a.parameter {
        Some(ParameterArg::Omega) => SweepParameter::Omega,
        Some(ParameterArg::Amplitude) => SweepParameter::Amplitude,
        None => file.map_or(SweepParameter::Omega, |f| f.parameter),
    };
    let (fixed_key, fixed) = match parameter {
        SweepParameter::Omega => ("amplitude", a.amplitude.or(waves.map(|w| w.amplitude))),
        SweepParameter::Amplitude => ("omega", a.omega.or(waves.map(|w| w.omega))),
    };
    let fixed = fixed.ok_or_else(|| {
        CliError::input(format!(
            "{}: waves.{fixed_key}: a sweep over {} needs [waves] {fixed_key} or --{fixed_key}",
            a.scenario.display(),
            parameter.name()
        ))
    })?;
    let settings = SweepSettings {
        parameter,
        from: need(a.from.or(file.map(|f| f.from)), "from")?,
        to: need(a.to.or(file.map(|f| f.to)), "to")?,
        step: need(a.step.or(file.map(|f| f.step)), "step")?,
        step_max: a.step_max.or(file.and_then(|f| f.step_max)),
        max_points: a.max_points.or(file.and_then(|f| f.max_points)),
        omega: if parameter == SweepParameter::Amplitude {
            fixed
        } else {
            f64::NAN
        },
        amplitude: if parameter == SweepParameter::Omega {
            fixed
        } else {
            f64::NAN
        },
        stability: !a.no_stability,
    };
    // Progress on stderr: indicatif draws only on a terminal, so JSON on stdout and logs stay clean.
    let bar = indicatif::ProgressBar::new(1000).with_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} {percent:>3}% {msg}",
        )
        .expect("static template"),
    );
    let result = shipcargo_coupled::sweep(&m, &settings, &mut |p| {
        bar.set_position((p.fraction.clamp(0.0, 1.0) * 1000.0).round() as u64);
        bar.set_message(format!(
            "point {}, omega {:.4} rad/s, amplitude {:.3} m",
            p.index + 1,
            p.omega,
            p.amplitude
        ));
        true
    });
    bar.finish_and_clear();
    let r = result.map_err(|e| err(&a.scenario, e))?;
    save_record(&sweep_labelled(&m, &r), &a.out, a.overwrite)?;
    if let Some(p) = &a.csv {
        shipcargo_store::write_text_atomic(p, &sweep_csv(&r))
            .map_err(|e| CliError::failed(format!("--csv {}: {e}", p.display())))?;
    }
    if a.json {
        emit(&(sweep_json(&r).to_string() + "\n"))?;
    } else {
        let mut out = String::new();
        outln!(
            out,
            "{} points over {} from {} to {} in {:.2} s, {} fold(s), {} stability change(s); written: {}",
            r.points.len(),
            parameter.name(),
            settings.from,
            settings.to,
            r.wall_time_s,
            r.folds.len(),
            r.stability_changes.len(),
            a.out.display()
        );
        for f in &r.folds {
            outln!(
                out,
                "fold at omega {:.5} rad/s, amplitude {:.4} m",
                f.omega,
                f.amplitude
            );
        }
        if let Some(n) = &r.stability_note {
            outln!(out, "note: {n}");
        }
        emit(&out)?;
    }
    match &r.termination {
        None => Ok(()),
        Some(msg) => Err(CliError::failed(format!(
            "{}: sweep: {msg}; the {} points computed so far are in {}",
            a.scenario.display(),
            r.points.len(),
            a.out.display()
        ))),
    }
}

pub fn modes(a: &ModesArgs) -> Result<(), CliError> {
    check_out(a.out.as_deref(), a.overwrite)?;
    let kind = crate::vessel_cmd::mode_kind(a.modes, a.dry, a.omega)?;
    // the coupled modes are the two-way system's, whatever the file's mode
    let m = build(&a.scenario, Some(ModeArg::TwoWay), false)?;
    let modes = shipcargo_coupled::modes(&m, a.modes, kind).map_err(|e| err(&a.scenario, e))?;
    if let Some(p) = &a.out {
        let added = match (a.dry, a.omega) {
            (true, _) => "dry (no added mass)".to_string(),
            (false, Some(w)) => format!("frozen at {w} rad/s"),
            (false, None) => "self-consistent (each mode at its own frequency)".to_string(),
        };
        save_record(&modes_record(&m, &modes, &added), p, a.overwrite)?;
    }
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
