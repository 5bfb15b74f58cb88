//! Sweeps of a scenario over the wave frequency or the wave amplitude: pseudo-arclength continuation of the
//! periodic response (folds, Hill stability per point; hbm continuation) for the nonlinear model, a
//! direct solve per step for the linear variant. Every point carries the summary of a single run.
//!
//! In a frequency sweep the wave load (two-way) or the deck motion (one-way) is evaluated at each
//! frequency along the branch (an `ExcitationSource`), so the continuation's tangent sees how the
//! excitation changes with omega. In an amplitude sweep the engine's amplitude scale lambda is the wave
//! amplitude in metres.

use crate::assembly::CoupledModel;
use crate::run::{
    check_sea_state, hbm_error, linear_part, linear_response, loads, problem, static_state,
    summarize, varying_problem, RunResult,
};
use crate::scenario::{ScenarioTables, SweepParameter};
use shipcargo_hbm::linear::LinearSolver;
use shipcargo_hbm::{
    continue_branch_from, Bifurcation, Branch, ContinuationSettings, Parameter, Progress,
};
use shipcargo_vessel::VesselError;
use std::time::Instant;

type Result<T> = std::result::Result<T, VesselError>;

/// What to sweep and where the other parameter stays.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepSettings {
    pub parameter: SweepParameter,
    pub from: f64,
    pub to: f64,
    /// First step (continuation) or the grid step (linear variant), in parameter units.
    pub step: f64,
    /// Largest continuation step (default 5 step).
    pub step_max: Option<f64>,
    pub max_points: Option<usize>,
    /// Wave frequency (rad/s) of an amplitude sweep, wave amplitude (m) of a frequency sweep.
    pub omega: f64,
    pub amplitude: f64,
    /// Hill stability of every point (nonlinear model).
    pub stability: bool,
}

impl SweepSettings {
    /// The `[sweep]` and `[waves]` tables of a scenario (None without `[sweep]`).
    pub fn from_tables(t: &ScenarioTables) -> Option<Self> {
        let s = t.sweep?;
        let w = t.waves;
        Some(Self {
            parameter: s.parameter,
            from: s.from,
            to: s.to,
            step: s.step,
            step_max: s.step_max,
            max_points: s.max_points,
            omega: w.map_or(f64::NAN, |w| w.omega),
            amplitude: w.map_or(f64::NAN, |w| w.amplitude),
            stability: true,
        })
    }

    fn validate(&self) -> Result<()> {
        let bad = |f: &str, m: String| Err(VesselError::input(format!("sweep.{f}"), m));
        if !(self.from.is_finite() && self.to.is_finite()) || self.from == self.to {
            return bad(
                "to",
                format!(
                    "from = {} and to = {} must be finite and different",
                    self.from, self.to
                ),
            );
        }
        if !(self.step > 0.0 && self.step.is_finite()) {
            return bad("step", format!("{} must be > 0", self.step));
        }
        if let Some(m) = self.step_max {
            if !(m >= self.step && m.is_finite()) {
                return bad("step_max", format!("{m} must be >= step = {}", self.step));
            }
        }
        if self.max_points == Some(0) {
            return bad("max_points", "must be at least 1".into());
        }
        match self.parameter {
            SweepParameter::Omega => {
                if !(self.from > 0.0 && self.to > 0.0) {
                    return bad(
                        "from",
                        format!(
                            "frequencies must be > 0 (from = {}, to = {})",
                            self.from, self.to
                        ),
                    );
                }
                check_sea_state(self.from, self.amplitude)
            }
            SweepParameter::Amplitude => {
                if !(self.from >= 0.0 && self.to >= 0.0) {
                    return bad(
                        "from",
                        format!(
                            "amplitudes must be >= 0 (from = {}, to = {})",
                            self.from, self.to
                        ),
                    );
                }
                check_sea_state(self.omega, self.from.max(self.to))
            }
        }
    }

    fn steps(&self) -> usize {
        ((self.to - self.from).abs() / self.step - 1e-9).ceil() as usize
    }
}

/// A turning point of the branch.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepFold {
    /// The point just after the fold.
    pub index: usize,
    pub omega: f64,
    pub amplitude: f64,
}

/// A change of stability between points `index - 1` and `index`.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepStabilityChange {
    pub index: usize,
    pub omega: f64,
    pub amplitude: f64,
    /// `fold`, `period_doubling` or `neimark_sacker`.
    pub kind: String,
    pub becomes_stable: bool,
}

/// What a sweep reports after each point.
pub struct SweepProgress {
    pub index: usize,
    /// Share of the parameter range covered, 0..1 (not monotone around folds).
    pub fraction: f64,
    pub omega: f64,
    pub amplitude: f64,
}

/// A swept scenario.
#[derive(Debug, Clone)]
pub struct SweepResult {
    pub parameter: SweepParameter,
    /// One run summary per point, in branch order.
    pub points: Vec<RunResult>,
    pub folds: Vec<SweepFold>,
    pub stability_changes: Vec<SweepStabilityChange>,
    /// Why the sweep stopped short of `to` (None: it reached the end).
    pub termination: Option<String>,
    /// Why stability is missing where it was asked for.
    pub stability_note: Option<String>,
    /// Floquet exponents (Re, Im) per point, when computed.
    pub floquet_exponents: Vec<Option<Vec<(f64, f64)>>>,
    /// Arc-length step per point (0 for the first; grid step for the linear variant).
    pub steps: Vec<f64>,
    pub settings: SweepSettings,
    pub wall_time_s: f64,
    pub newton_iterations: usize,
    /// Wall time per part of the continuation (nonlinear model).
    pub timings: Option<shipcargo_hbm::Timings>,
}

impl SweepResult {
    pub fn complete(&self) -> bool {
        self.termination.is_none()
    }
}

/// Sweep the scenario. `progress` is called after every point; returning false stops the sweep (its
/// points so far are returned, with the termination "cancelled").
pub fn sweep(
    model: &CoupledModel,
    s: &SweepSettings,
    progress: &mut dyn FnMut(&SweepProgress) -> bool,
) -> Result<SweepResult> {
    s.validate()?;
    let t0 = Instant::now();
    if model.is_linear() {
        return linear_sweep(model, s, progress, t0);
    }
    let (omega0, lambda0) = match s.parameter {
        SweepParameter::Omega => (s.from, 1.0),
        SweepParameter::Amplitude => (s.omega, s.from),
    };
    // Frequency sweeps evaluate the sea state along the branch; at fixed omega the excitation is
    // fixed and lambda is the wave amplitude in metres.
    let problem = match s.parameter {
        SweepParameter::Omega => varying_problem(model, omega0, s.amplitude)?,
        SweepParameter::Amplitude => problem(model, omega0, 1.0)?,
    };
    let err = hbm_error(omega0);
    // The first point from the static state with contact, as a single run does.
    let mut fd = problem.frequency_data(omega0).map_err(&err)?;
    let st = static_state(&problem, &mut fd, omega0)?;
    let stat = st.coefficients[..problem.n_dof()].to_vec();
    let first = match problem.solve_with(&mut fd, lambda0, Some(&st.unknowns)) {
        Ok(x) => x,
        Err(_) => problem.solve(omega0, lambda0, None).map_err(&err)?,
    };
    drop(fd);
    let settings = ContinuationSettings {
        parameter: match s.parameter {
            SweepParameter::Omega => Parameter::Frequency,
            SweepParameter::Amplitude => Parameter::Amplitude,
        },
        from: s.from,
        to: s.to,
        step: s.step,
        step_max: s.step_max,
        max_points: s.max_points.unwrap_or(5000),
        omega: (s.parameter == SweepParameter::Amplitude).then_some(s.omega),
        lambda: 1.0,
        stability: s.stability,
        ..Default::default()
    };
    let wave = |omega: f64, lambda: f64| match s.parameter {
        SweepParameter::Omega => (omega, s.amplitude),
        SweepParameter::Amplitude => (omega, lambda),
    };
    let branch: Branch = continue_branch_from(
        &problem,
        &settings,
        Some(&first.unknowns),
        &mut |p: &Progress| {
            let (omega, amplitude) = wave(p.point.omega, p.point.lambda);
            progress(&SweepProgress {
                index: p.index,
                fraction: p.fraction,
                omega,
                amplitude,
            })
        },
    )
    .map_err(&err)?;
    let mut points = Vec::with_capacity(branch.points.len());
    for pt in &branch.points {
        let (omega, amplitude) = wave(pt.omega, pt.lambda);
        let loads = loads(model, omega, amplitude)?;
        let verdict = match (&pt.stable, &pt.floquet_exponents) {
            (Some(stable), Some(ex)) if !ex.is_empty() => {
                let crit = ex
                    .iter()
                    .copied()
                    .max_by(|a, b| a.0.total_cmp(&b.0))
                    .expect("non-empty");
                Some((*stable, crit))
            }
            _ => None,
        };
        let newton = shipcargo_hbm::NewtonReport {
            iterations: pt.newton_iterations,
            residual_norm: pt.residual_norm,
            last_step_norm: 0.0,
        };
        let mut r = summarize(
            model,
            omega,
            amplitude,
            &pt.coefficients,
            &stat,
            &loads,
            Some(newton),
            verdict,
        )?;
        r.floquet_exponents = pt.floquet_exponents.clone().filter(|e| !e.is_empty());
        points.push(r);
    }
    let at = |index: usize, omega: f64, lambda: f64| {
        let (omega, amplitude) = wave(omega, lambda);
        (index, omega, amplitude)
    };
    Ok(SweepResult {
        parameter: s.parameter,
        folds: branch
            .folds
            .iter()
            .map(|f| {
                let (index, omega, amplitude) = at(f.index, f.omega, f.lambda);
                SweepFold {
                    index,
                    omega,
                    amplitude,
                }
            })
            .collect(),
        stability_changes: branch
            .stability_changes
            .iter()
            .map(|c| {
                let (index, omega, amplitude) = at(c.index, c.omega, c.lambda);
                SweepStabilityChange {
                    index,
                    omega,
                    amplitude,
                    kind: bifurcation_name(c.kind).into(),
                    becomes_stable: c.becomes_stable,
                }
            })
            .collect(),
        termination: branch.termination.message(),
        stability_note: branch.stability_note.clone(),
        floquet_exponents: branch
            .points
            .iter()
            .map(|p| p.floquet_exponents.clone())
            .collect(),
        steps: branch.points.iter().map(|p| p.step).collect(),
        settings: *s,
        wall_time_s: t0.elapsed().as_secs_f64(),
        newton_iterations: branch.total_newton_iterations,
        timings: Some(branch.timings),
        points,
    })
}

/// The linear variant: one direct solve per grid point (the response is unique; no folds).
fn linear_sweep(
    model: &CoupledModel,
    s: &SweepSettings,
    progress: &mut dyn FnMut(&SweepProgress) -> bool,
    t0: Instant,
) -> Result<SweepResult> {
    let (linear, imposed) = linear_part(model);
    let solver = LinearSolver::new(linear.as_ref(), &imposed)
        .map_err(|e| VesselError::solve("linear part", e))?;
    let m = s.steps();
    let max = s.max_points.unwrap_or(usize::MAX);
    let mut points = Vec::new();
    let mut termination = None;
    let mut stat: Option<Vec<f64>> = None;
    for i in 0..=m {
        if i >= max {
            termination = Some(format!(
                "stopped at sweep.max_points = {max} before reaching the end"
            ));
            break;
        }
        let p = if i == m {
            s.to
        } else {
            s.from + (s.to - s.from) * i as f64 * s.step / (s.to - s.from).abs()
        };
        let (omega, amplitude) = match s.parameter {
            SweepParameter::Omega => (p, s.amplitude),
            SweepParameter::Amplitude => (s.omega, p),
        };
        let loads = loads(model, omega, amplitude)?;
        let coef = linear_response(linear.as_ref(), &solver, &loads, omega)?;
        let st = stat.get_or_insert_with(|| coef[..linear.n_dof()].to_vec());
        points.push(summarize(
            model, omega, amplitude, &coef, st, &loads, None, None,
        )?);
        let go = progress(&SweepProgress {
            index: i,
            fraction: i as f64 / m.max(1) as f64,
            omega,
            amplitude,
        });
        if !go {
            termination = Some("cancelled".into());
            break;
        }
    }
    let n = points.len();
    Ok(SweepResult {
        parameter: s.parameter,
        points,
        folds: Vec::new(),
        stability_changes: Vec::new(),
        termination,
        stability_note: s
            .stability
            .then(|| "the linear variant has no stability verdict (its response is unique)".into()),
        floquet_exponents: vec![None; n],
        steps: (0..n).map(|i| if i == 0 { 0.0 } else { s.step }).collect(),
        settings: *s,
        wall_time_s: t0.elapsed().as_secs_f64(),
        newton_iterations: 0,
        timings: None,
    })
}

fn bifurcation_name(b: Bifurcation) -> &'static str {
    match b {
        Bifurcation::Fold => "fold",
        Bifurcation::PeriodDoubling => "period_doubling",
        Bifurcation::NeimarkSacker => "neimark_sacker",
    }
}
