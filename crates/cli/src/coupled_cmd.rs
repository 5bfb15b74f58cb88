//! `shipcargo run` and `shipcargo modes`: the ship-cargo scenario at one sea state, and its coupled
//! eigenfrequencies (docs/coupled.md, docs/scenario-schema.md).

use crate::output::emit;
use crate::{outln, CliError};
use clap::{Args, ValueEnum};
use serde_json::{json, Value};
use shipcargo_coupled::{BeamResult, ContactResult, CoupledModel, RunResult};
use shipcargo_store::ndarray::{Array1, Array2};
use shipcargo_store::{AttrValue, Record, SolutionRecord};
use shipcargo_vessel::{ModeKind, ScenarioText, VesselError};
use std::collections::BTreeMap;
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
    /// Skip the stability analysis ("stable": null).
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
    let mut s = ScenarioText::from_path(path).map_err(|e| err(path, e))?;
    if let Some(m) = mode {
        let v = match m {
            ModeArg::TwoWay => "two-way",
            ModeArg::OneWay => "one-way",
        };
        s.scenario
            .insert("mode".into(), toml::Value::String(v.into()));
    }
    if linear {
        s.scenario
            .insert("linear".into(), toml::Value::Boolean(true));
    }
    let m = CoupledModel::from_scenario(&s).map_err(|e| err(path, e))?;
    for n in &m.vessel.notes {
        eprintln!("note: {n}");
    }
    Ok(m)
}

fn contact_json(c: &ContactResult) -> Value {
    json!({
        "name": c.name, "force_max": c.force_max, "force_min": c.force_min, "force_mean": c.force_mean,
        "force_cos": c.force_cos, "force_sin": c.force_sin, "gap_max": c.gap_max, "gap_min": c.gap_min,
        "gap_cos": c.gap_cos, "gap_sin": c.gap_sin, "open_fraction": c.open_fraction,
    })
}

fn beam_json(b: &BeamResult) -> Value {
    json!({
        "name": b.name, "max_abs_moment": b.max_abs_moment, "max_abs_moment_at": b.max_abs_moment_at,
        "max_bending_stress": b.max_bending_stress, "max_deflection": b.max_deflection,
    })
}

/// The JSON summary of one run (docs/coupled.md, "Output").
pub fn run_json(m: &CoupledModel, r: &RunResult) -> Value {
    json!({
        "mode": "two-way",
        "linear": r.linear,
        "omega": r.omega,
        "amplitude": r.amplitude,
        "harmonics": r.harmonics,
        "stable": Value::Null,
        "static": {"saddles": r.static_saddles.iter().map(|(n, f)| json!({"name": n, "force": f})).collect::<Vec<_>>()},
        "saddles": r.saddles.iter().map(contact_json).collect::<Vec<_>>(),
        "lashings": r.lashings.iter().map(contact_json).collect::<Vec<_>>(),
        "cargo": r.cargo.iter().map(beam_json).collect::<Vec<_>>(),
        "hull": {
            "heave_cos": r.heave_cos, "heave_sin": r.heave_sin,
            "pitch_cos": r.pitch_cos, "pitch_sin": r.pitch_sin,
            "max_abs_moment": r.hull.max_abs_moment,
            "max_abs_moment_at": r.hull.max_abs_moment_at - m.vessel.settings.origin,
        },
        "newton": match &r.newton {
            Some(n) => json!({"iterations": n.iterations, "residual_norm": n.residual_norm, "last_step_norm": n.last_step_norm}),
            None => json!({"iterations": 0, "residual_norm": 0.0, "direct": true}),
        },
    })
}

fn save(path: &std::path::Path, m: &CoupledModel, r: &RunResult) -> Result<(), CliError> {
    let n = m.vessel.assembly.dofs.len();
    let nb = 2 * r.harmonics + 1;
    let coef = Array2::from_shape_fn((n, nb), |(i, b)| r.coefficients[b * n + i]);
    let amplitude = Array1::from_shape_fn(n, |i| coef[(i, 1)].hypot(coef[(i, 2)]));
    let ns = 64 * nb;
    let peak = Array1::from_shape_fn(n, |i| {
        (0..ns)
            .map(|j| {
                let t = std::f64::consts::TAU * j as f64 / ns as f64;
                let v = coef[(i, 0)]
                    + (1..=r.harmonics)
                        .map(|k| {
                            coef[(i, 2 * k - 1)] * (k as f64 * t).cos()
                                + coef[(i, 2 * k)] * (k as f64 * t).sin()
                        })
                        .sum::<f64>();
                v.abs()
            })
            .fold(0.0, f64::max)
    });
    let dofs = &m.vessel.assembly.dofs;
    let names = (0..n)
        .map(|g| match dofs.describe(g) {
            Some((b, node, d)) => format!(
                "{}:{:.6}:{}",
                dofs.beams[b].name,
                dofs.beams[b].x[node],
                d.name()
            ),
            None => format!("dof{g}"),
        })
        .collect();
    let mut settings = BTreeMap::new();
    settings.insert("mode".into(), AttrValue::Text("two-way".into()));
    settings.insert("linear".into(), AttrValue::Bool(r.linear));
    settings.insert("wave_amplitude".into(), AttrValue::Float(r.amplitude));
    settings.insert(
        "summary_json".into(),
        AttrValue::Text(run_json(m, r).to_string()),
    );
    let rec = SolutionRecord {
        omega: r.omega,
        coefficients: coef,
        amplitude,
        peak,
        converged: true,
        newton_iterations: r.newton.map_or(0, |n| n.iterations as u32),
        residual_norm: r.newton.map_or(0.0, |n| n.residual_norm),
        stable: None,
        floquet_exponents: None,
        harmonics: r.harmonics as u32,
        samples: 0,
        dof_names: Some(names),
        settings,
    };
    rec.save(path)
        .map_err(|e| CliError::failed(format!("--out {}: {e}", path.display())))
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
    if !a.no_stability {
        eprintln!("note: stability of the coupled model is not computed in this version (\"stable\": null)");
    }
    let r = m.run(omega, amplitude).map_err(|e| err(&a.scenario, e))?;
    if let Some(p) = &a.out {
        save(p, &m, &r)?;
    }
    if a.json {
        return emit(&(run_json(&m, &r).to_string() + "\n"));
    }
    let mut out = String::new();
    outln!(
        out,
        "two-way{}, omega {omega} rad/s, wave amplitude {amplitude} m, H = {}",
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
    outln!(out, "hull: max |M| {:.4} MN m", r.hull.max_abs_moment / 1e6);
    if let Some(p) = &a.out {
        outln!(out, "written: {}", p.display());
    }
    emit(&out)
}

pub fn modes(a: &ModesArgs) -> Result<(), CliError> {
    if a.modes == 0 {
        return Err(CliError::input("--modes 0: ask for at least one mode"));
    }
    if let Some(w) = a.omega {
        if !(w.is_finite() && w > 0.0) {
            return Err(CliError::input(format!(
                "--omega {w} must be a positive frequency in rad/s"
            )));
        }
    }
    let m = build(&a.scenario, None, false)?;
    let kind = match (a.dry, a.omega) {
        (true, _) => ModeKind::Dry,
        (false, Some(w)) => ModeKind::Frozen(w),
        (false, None) => ModeKind::SelfConsistent,
    };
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
