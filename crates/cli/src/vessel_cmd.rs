//! `shipcargo vessel ...`: the flexible hull of a scenario file (docs/scenario-schema.md, docs/vessel.md):
//! `rao` (hull response to regular waves), `modes` (dry, frozen-wet, self-consistent wet) and
//! `still-water` (equilibrium and bending moment).

use crate::output::emit;
use crate::{outln, CliError};
use clap::{Args, Subcommand};
use num_complex::Complex64 as C64;
use serde_json::{json, Value};
use shipcargo_coupled::{vessel_of, Scenario};
use shipcargo_vessel::{ModeKind, Vessel, VesselError};
use std::path::PathBuf;
use std::sync::Arc;

#[derive(Args, Debug)]
pub struct VesselArgs {
    #[command(subcommand)]
    pub command: VesselCommand,
}

#[derive(Subcommand, Debug)]
pub enum VesselCommand {
    /// Heave, pitch and midship bending moment per metre of wave amplitude, beside the database's rigid-body RAO.
    Rao(RaoArgs),
    /// Natural modes of the floating hull: dry, wet with the added mass frozen at --omega, or self-consistent wet.
    Modes(ModesArgs),
    /// Still-water equilibrium: sinkage, trim and the bending moment along the hull (sagging positive).
    StillWater(StillWaterArgs),
}

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct RaoArgs {
    /// Scenario file (TOML with a [vessel] table).
    pub scenario: PathBuf,
    /// First frequency, rad/s.
    #[arg(long)]
    pub from: f64,
    /// Last frequency, rad/s.
    #[arg(long)]
    pub to: f64,
    /// Frequency step, rad/s.
    #[arg(long)]
    pub step: f64,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct ModesArgs {
    pub scenario: PathBuf,
    /// Number of lowest modes.
    #[arg(long, default_value_t = 6)]
    pub modes: usize,
    /// No added mass (hydrostatic restoring kept).
    #[arg(long, conflicts_with = "omega")]
    pub dry: bool,
    /// Added mass frozen at this frequency, rad/s (default: each mode self-consistent).
    #[arg(long)]
    pub omega: Option<f64>,
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct StillWaterArgs {
    pub scenario: PathBuf,
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &VesselArgs) -> Result<(), CliError> {
    match &args.command {
        VesselCommand::Rao(a) => run_rao(a),
        VesselCommand::Modes(a) => run_modes(a),
        VesselCommand::StillWater(a) => run_still_water(a),
    }
}

fn vessel_error(path: &std::path::Path, e: VesselError) -> CliError {
    let msg = format!("{}: {e}", path.display());
    if e.is_input() {
        CliError::input(msg)
    } else {
        CliError::failed(msg)
    }
}

/// The vessel of a scenario file; with `[[cargo]]` in it, the loaded ship of the two-way model (hull, cargo on
/// its saddles closed, ballast), so that its loading condition and still water count the cargo.
fn load(path: &std::path::Path) -> Result<Arc<Vessel>, CliError> {
    let scenario = Scenario::from_path(path).map_err(|e| vessel_error(path, e.into()))?;
    let v = vessel_of(&scenario).map_err(|e| vessel_error(path, e))?;
    for n in &v.notes {
        eprintln!("note: {n}");
    }
    Ok(v)
}

/// Frequencies from, from + step, ..., up to `to` (inclusive within a millionth of a step).
pub fn frequency_grid(from: f64, to: f64, step: f64) -> Result<Vec<f64>, CliError> {
    for (name, v) in [("--from", from), ("--to", to), ("--step", step)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(CliError::input(format!(
                "{name} {v} must be a positive number"
            )));
        }
    }
    if to < from {
        return Err(CliError::input(format!("--to {to} is below --from {from}")));
    }
    let n = ((to - from) / step + 1e-6).floor() as usize + 1;
    if n > 100_000 {
        return Err(CliError::input(format!(
            "--step {step} gives {n} frequencies from {from} to {to}; the limit is 100000"
        )));
    }
    Ok((0..n).map(|i| from + step * i as f64).collect())
}

fn amp_phase(v: &[C64]) -> Value {
    json!({
        "amplitude": v.iter().map(|z| z.norm()).collect::<Vec<_>>(),
        "phase_deg": v.iter().map(|z| z.arg().to_degrees()).collect::<Vec<_>>(),
    })
}

fn run_rao(a: &RaoArgs) -> Result<(), CliError> {
    let omegas = frequency_grid(a.from, a.to, a.step)?;
    let v = load(&a.scenario)?;
    let p = v.rao(&omegas).map_err(|e| vessel_error(&a.scenario, e))?;
    let col = |f: fn(&shipcargo_vessel::RaoPoint) -> C64| p.iter().map(f).collect::<Vec<C64>>();
    let (heave, pitch, moment) = (
        col(|r| r.heave),
        col(|r| r.pitch),
        col(|r| r.midship_moment),
    );
    let (dh, dp) = (col(|r| r.database_heave), col(|r| r.database_pitch));
    let (surge, ds) = (col(|r| r.surge), col(|r| r.database_surge));
    if a.json {
        let out = json!({
            "omega": omegas,
            "heave": amp_phase(&heave),
            "pitch": amp_phase(&pitch),
            "surge": amp_phase(&surge),
            "midship_moment": amp_phase(&moment),
            "database": {"heave": amp_phase(&dh), "pitch": amp_phase(&dp), "surge": amp_phase(&ds)},
        });
        return emit(&(out.to_string() + "\n"));
    }
    let mut out = String::new();
    outln!(
        out,
        "hull RAO at the database reference point, per metre of wave amplitude (heading {} deg); phases vs the incident crest",
        v.settings.heading.to_degrees()
    );
    outln!(
        out,
        "{:>8} {:>10} {:>8} {:>10} {:>8} | {:>10} {:>8} {:>10} {:>8} | {:>11} {:>8}",
        "omega",
        "heave m/m",
        "deg",
        "db heave",
        "deg",
        "pitch r/m",
        "deg",
        "db pitch",
        "deg",
        "M_mid Nm/m",
        "deg"
    );
    for i in 0..omegas.len() {
        outln!(
            out,
            "{:8.4} {:10.5} {:8.2} {:10.5} {:8.2} | {:10.3e} {:8.2} {:10.3e} {:8.2} | {:11.4e} {:8.2}",
            omegas[i],
            heave[i].norm(),
            heave[i].arg().to_degrees(),
            dh[i].norm(),
            dh[i].arg().to_degrees(),
            pitch[i].norm(),
            pitch[i].arg().to_degrees(),
            dp[i].norm(),
            dp[i].arg().to_degrees(),
            moment[i].norm(),
            moment[i].arg().to_degrees()
        );
    }
    emit(&out)
}

/// The added mass of `--modes N [--dry | --omega W]` (clap keeps --dry and --omega apart), checked.
pub fn mode_kind(modes: usize, dry: bool, omega: Option<f64>) -> Result<ModeKind, CliError> {
    if modes == 0 {
        return Err(CliError::input("--modes 0: ask for at least one mode"));
    }
    match (dry, omega) {
        (true, _) => Ok(ModeKind::Dry),
        (false, Some(w)) if !(w.is_finite() && w > 0.0) => Err(CliError::input(format!(
            "--omega {w} must be a positive frequency in rad/s"
        ))),
        (false, Some(w)) => Ok(ModeKind::Frozen(w)),
        (false, None) => Ok(ModeKind::SelfConsistent),
    }
}

fn run_modes(a: &ModesArgs) -> Result<(), CliError> {
    let kind = mode_kind(a.modes, a.dry, a.omega)?;
    let v = load(&a.scenario)?;
    let modes = v
        .modes(a.modes, kind)
        .map_err(|e| vessel_error(&a.scenario, e))?;
    if a.json {
        let out = json!({
            "modes": modes.iter().map(|m| json!({
                "index": m.index,
                "omega_rad_s": m.omega,
                "frequency_hz": m.frequency_hz,
                "iterations": m.iterations,
                "converged": m.converged,
            })).collect::<Vec<_>>()
        });
        return emit(&(out.to_string() + "\n"));
    }
    let mut out = String::new();
    let what = match kind {
        ModeKind::Dry => "dry (no added mass)".to_string(),
        ModeKind::Frozen(w) => format!("wet, added mass at {w} rad/s"),
        ModeKind::SelfConsistent => "wet, self-consistent".to_string(),
    };
    outln!(out, "modes of the floating hull, {what}");
    outln!(
        out,
        "{:>5} {:>12} {:>12} {:>10}",
        "mode",
        "omega rad/s",
        "f Hz",
        "iterations"
    );
    for m in &modes {
        outln!(
            out,
            "{:>5} {:12.5} {:12.5} {:>10}{}",
            m.index,
            m.omega,
            m.frequency_hz,
            m.iterations,
            if m.converged { "" } else { "  (not converged)" }
        );
    }
    emit(&out)
}

fn run_still_water(a: &StillWaterArgs) -> Result<(), CliError> {
    let v = load(&a.scenario)?;
    let s = v.still_water().map_err(|e| vessel_error(&a.scenario, e))?;
    let (imax, mmax) = s
        .moment
        .iter()
        .enumerate()
        .fold((0, 0.0f64), |acc, (i, m)| {
            if m.abs() > acc.1.abs() {
                (i, *m)
            } else {
                acc
            }
        });
    if a.json {
        let out = json!({
            "x": s.x, "deflection": s.deflection, "moment": s.moment, "shear": s.shear,
            "heave": s.heave, "pitch": s.pitch, "weight": s.weight, "buoyancy": s.buoyancy,
            "max_abs_moment": mmax.abs(), "max_abs_moment_at": s.x[imax],
            "loading": serde_json::to_value(&s.loading).unwrap_or(Value::Null),
        });
        return emit(&(out.to_string() + "\n"));
    }
    let mut out = String::new();
    outln!(
        out,
        "still water: weight {:.6e} N, buoyancy at the table draught {:.6e} N",
        s.weight,
        s.buoyancy
    );
    outln!(out, "{}", s.loading.summary());
    outln!(
        out,
        "heave at the reference point {:+.4} m, pitch {:+.3e} rad (bow down positive)",
        s.heave,
        s.pitch
    );
    outln!(
        out,
        "largest bending moment {:+.4e} N m at x = {:.2} m ({})",
        mmax,
        s.x[imax],
        if mmax >= 0.0 { "sagging" } else { "hogging" }
    );
    outln!(
        out,
        "{:>10} {:>12} {:>14} {:>14}",
        "x m",
        "w m",
        "M N m",
        "V N"
    );
    for i in 0..s.x.len() {
        outln!(
            out,
            "{:10.3} {:12.5e} {:14.5e} {:14.5e}",
            s.x[i],
            s.deflection[i],
            s.moment[i],
            s.shear[i]
        );
    }
    emit(&out)
}
