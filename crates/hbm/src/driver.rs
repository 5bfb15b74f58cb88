//! The solve driver above the harmonic balance problem and the continuation: the balance equations of an
//! [`HbmProblem`] as an extended residual in frequency or amplitude ([`HbmCurve`]), the fixed-frequency
//! solve with its amplitude homotopy fallback, and the branch continuation with the per-point observer that
//! recovers the physical response, computes Hill stability and marks folds and stability changes.

use crate::branch::{
    amplitudes_and_peaks, keep_significant_folds, Branch, BranchPoint, ContinuationSettings, Fold,
    Parameter, Progress, RefinedPeak, StabilityChange,
};
use crate::continuation::{
    self, maximize_on_chord, ArcPoint, CurveScales, ExtendedResidual, FixedPoint, Termination,
};
use crate::error::HbmError;
use crate::problem::{Formulation, FrequencyData, HbmProblem, Solution};
use crate::profile::{self, Part, Timer, Timings};
use crate::reduced::{BasisInfo, ReducedModel, ReductionSettings, StabilityMethod};
use crate::stability::{self, Stability};
use faer::Mat;
use std::time::Instant;

/// The harmonic balance equations of a problem as a curve R(X, p) = 0 in the continuation parameter p:
/// the frequency at a fixed amplitude scale, or the amplitude scale at a fixed frequency. Keeps one set of
/// frequency data, refilled in place at every new frequency (one set of buffers per branch).
pub struct HbmCurve<'a> {
    problem: &'a HbmProblem,
    parameter: Parameter,
    fixed_omega: f64,
    fixed_lambda: f64,
    fd: Option<FrequencyData>,
    /// Line-search trials at a new frequency take the residual from the frequency data in hand, shifted
    /// to first order ([`HbmProblem::residual_near`]), instead of refactorising every harmonic. Used where
    /// that refactorisation is what a trial costs: frequency continuation of the condensed form with Z^cc
    /// beyond the dense limit (the 1000-DOF chain: ~8 ms per refactorisation against ~0.1 ms for the AFT of
    /// a trial). Below it the exact trials cost less than the AFT itself and are kept.
    near_trials: bool,
}

impl<'a> HbmCurve<'a> {
    /// The curve of `problem` in `parameter`, the other of (omega, lambda) fixed.
    pub fn new(
        problem: &'a HbmProblem,
        parameter: Parameter,
        fixed_omega: f64,
        fixed_lambda: f64,
    ) -> Self {
        Self {
            problem,
            parameter,
            fixed_omega,
            fixed_lambda,
            fd: None,
            near_trials: false,
        }
    }

    /// The curve of a continuation with `settings`.
    fn of(problem: &'a HbmProblem, settings: &ContinuationSettings) -> Self {
        Self::new(
            problem,
            settings.parameter,
            settings.omega.unwrap_or(0.0),
            settings.lambda,
        )
    }

    /// (omega, lambda) at parameter value p.
    pub fn omega_lambda(&self, p: f64) -> (f64, f64) {
        match self.parameter {
            Parameter::Frequency => (p, self.fixed_lambda),
            Parameter::Amplitude => (self.fixed_omega, p),
        }
    }

    /// Frequency data at omega with their omega derivatives.
    pub fn frequency_data(&mut self, omega: f64) -> Result<&mut FrequencyData, HbmError> {
        self.fd_with(omega, true)
    }

    /// Frequency data at omega, with the omega derivatives only if asked for (a residual-only trial
    /// point of the line search does not need them; they are added when the point is accepted).
    fn fd_with(&mut self, omega: f64, derivatives: bool) -> Result<&mut FrequencyData, HbmError> {
        match &mut self.fd {
            // refilled in place: one set of buffers per branch
            Some(f) if f.omega != omega => {
                self.problem.refresh_frequency_data(f, omega, derivatives)?
            }
            Some(_) => {}
            None => self.fd = Some(self.problem.frequency_data_with(omega, derivatives)?),
        }
        let fd = self.fd.as_mut().expect("just set");
        if derivatives {
            self.problem.ensure_derivatives(fd)?;
        }
        Ok(fd)
    }
}

impl ExtendedResidual for HbmCurve<'_> {
    fn n_unknowns(&self) -> usize {
        self.problem.n_unknowns()
    }

    fn residual(&mut self, x: &[f64], p: f64) -> Result<Vec<f64>, HbmError> {
        let (omega, lambda) = self.omega_lambda(p);
        let problem = self.problem;
        let fd = self.fd_with(omega, false)?;
        Ok(problem.eval(fd, x, lambda, false).residual)
    }

    /// The frequency data of p without their omega derivatives (a fixed-parameter corrector never needs
    /// them).
    fn jacobian(&mut self, x: &[f64], p: f64) -> Result<(Vec<f64>, Mat<f64>), HbmError> {
        let (omega, lambda) = self.omega_lambda(p);
        let problem = self.problem;
        let fd = self.fd_with(omega, false)?;
        let ev = problem.eval_fixed_frequency(fd, x, lambda, true);
        Ok((ev.residual, ev.jacobian.expect("requested")))
    }

    fn extended_jacobian(
        &mut self,
        x: &[f64],
        p: f64,
    ) -> Result<(Vec<f64>, Mat<f64>, Vec<f64>), HbmError> {
        let (omega, lambda) = self.omega_lambda(p);
        let (problem, parameter) = (self.problem, self.parameter);
        let fd = self.fd_with(omega, true)?;
        let ev = problem.eval(fd, x, lambda, true);
        let dp = match parameter {
            Parameter::Frequency => ev.d_omega.expect("requested"),
            Parameter::Amplitude => ev.d_lambda.expect("requested"),
        };
        Ok((ev.residual, ev.jacobian.expect("requested"), dp))
    }

    /// Newton at fixed parameter; without `initial`, from the linear response with the amplitude
    /// homotopy of [`HbmProblem::solve`] as fallback.
    fn solve_at(&mut self, p: f64, initial: Option<&[f64]>) -> Result<FixedPoint, HbmError> {
        let (omega, lambda) = self.omega_lambda(p);
        let problem = self.problem;
        let fd = self.frequency_data(omega)?;
        let sol = solve_from(problem, fd, lambda, initial)?;
        Ok(FixedPoint {
            x: sol.unknowns,
            iterations: sol.newton.iterations,
            residual_norm: sol.newton.residual_norm,
        })
    }

    fn scales(&mut self, p: f64) -> Result<(f64, f64), HbmError> {
        let (omega, lambda) = self.omega_lambda(p);
        let problem = self.problem;
        let fd = self.frequency_data(omega)?;
        Ok(problem.scales(fd, lambda))
    }

    fn residual_near(&mut self, x: &[f64], p: f64) -> Option<Vec<f64>> {
        if !self.near_trials {
            return None;
        }
        let (omega, lambda) = self.omega_lambda(p);
        let fd = self
            .fd
            .as_ref()
            .filter(|f| f.omega.is_finite() && f.omega != omega)?;
        self.problem.residual_near(fd, x, lambda, omega - fd.omega)
    }

    /// No exact-penalty element with time samples on both sides of its kink.
    fn smooth_at(&mut self, x: &[f64], p: f64) -> Result<bool, HbmError> {
        let (omega, lambda) = self.omega_lambda(p);
        let problem = self.problem;
        let fd = self.fd_with(omega, false)?;
        Ok(!problem.samples_straddle_kink(fd, x, lambda))
    }
}

impl HbmProblem {
    /// Solve at fixed `omega` and amplitude scale `lambda` from `initial` (or the linear response).
    /// Without `initial`, a failed Newton from the linear response falls back to a continuation in the
    /// excitation amplitude from lambda/1000 to lambda at fixed omega (a homotopy from the nearly linear
    /// response), which passes contact closure where a plain Newton step cannot.
    pub fn solve(
        &self,
        omega: f64,
        lambda: f64,
        initial: Option<&[f64]>,
    ) -> Result<Solution, HbmError> {
        let mut fd = self.frequency_data(omega)?;
        solve_from(self, &mut fd, lambda, initial)
    }
}

/// [`HbmProblem::solve`] with the frequency data in hand.
fn solve_from(
    problem: &HbmProblem,
    fd: &mut FrequencyData,
    lambda: f64,
    initial: Option<&[f64]>,
) -> Result<Solution, HbmError> {
    let omega = fd.omega;
    match problem.solve_with(fd, lambda, initial) {
        // (bounded recursion: the homotopy start solves at lambda/1000 and gives up below 1e-10)
        Err(HbmError::NotConverged { failure, .. })
            if initial.is_none() && lambda.abs() > 1e-10 =>
        {
            let settings = ContinuationSettings {
                parameter: Parameter::Amplitude,
                from: lambda * 1e-3,
                to: lambda,
                step: lambda.abs() / 50.0,
                omega: Some(omega),
                stability: false,
                ..Default::default()
            };
            let branch = continue_branch(problem, &settings, &mut |_| true)?;
            match (branch.complete(), branch.points.last()) {
                (true, Some(p)) => {
                    let x0 = problem.unknowns_from_coefficients(&p.coefficients);
                    problem.solve_with(fd, lambda, Some(&x0))
                }
                _ => Err(HbmError::NotConverged { omega, failure }),
            }
        }
        other => other,
    }
}

/// Continue a branch of `problem` with `settings`. `progress` is called after every point; returning
/// `false` stops the continuation (Termination::Cancelled). Fails only if the first point cannot be solved.
pub fn continue_branch(
    problem: &HbmProblem,
    settings: &ContinuationSettings,
    progress: &mut dyn FnMut(&Progress) -> bool,
) -> Result<Branch, HbmError> {
    continue_branch_from(problem, settings, None, progress)
}

/// As [`continue_branch`], with the first point's Newton started from `initial` (unknowns of the
/// problem's formulation, e.g. a solution reached by a homotopy of the caller's) instead of the linear
/// response.
pub fn continue_branch_from(
    problem: &HbmProblem,
    settings: &ContinuationSettings,
    initial: Option<&[f64]>,
    progress: &mut dyn FnMut(&Progress) -> bool,
) -> Result<Branch, HbmError> {
    settings.validate()?;
    let t0 = Instant::now();
    let prof0 = profile::snapshot();
    let mut curve = HbmCurve::of(problem, settings);
    // The first-order shift needs Z and the excitation smooth in omega: constant M, D, K (Z quadratic in
    // omega) and a fixed excitation. Tabulated hydrodynamics (interpolated between grid frequencies, dZ/dw
    // jumping there) and a wave load evaluated per frequency take exact trials: with shifted ones the
    // coupled ship-cargo sweep of the base case turned back at 0.33 rad/s.
    curve.near_trials = settings.parameter == Parameter::Frequency
        && problem.settings().formulation == Formulation::Condensed
        && problem.n_free() > crate::linear::DENSE_LIMIT
        && !problem.varying_excitation()
        && problem.linear().mass_values().is_some()
        && problem.linear().damping_values().is_some();
    let mut recorder = BranchRecorder::new(problem, settings);
    // First point: fixed-parameter Newton from the linear response (with the amplitude homotopy of
    // HbmProblem::solve if that fails).
    let trace = continuation::trace(&mut curve, &settings.arc(), initial, &mut |curve, point| {
        recorder.record(curve, point, progress)
    })?;
    let mut branch = recorder.branch;
    branch.termination = trace.termination;
    branch.fixed_parameter_steps = trace.fixed_parameter_steps;
    branch.wall_time_s = t0.elapsed().as_secs_f64();
    branch.timings = Timings::since(prof0, branch.wall_time_s);
    branch.stability_note = recorder.stability.note;
    branch.stability_basis = recorder.stability.basis;
    keep_significant_folds(&mut branch);
    Ok(branch)
}

/// Stability method prepared for a branch.
enum Engine {
    /// The problem in the full formulation (dense Hill).
    Hill(Box<HbmProblem>),
    /// The reduced model and the Krylov size of the previous point.
    Reduced(Box<ReducedModel>, std::cell::Cell<usize>),
}

/// Hill stability of the points of a branch (Krack & Gross ch. 5.2; docs/hbm.md, "Stability (Hill)"),
/// prepared at the first point.
struct StabilityObserver {
    engine: Option<Engine>,
    prepared: bool,
    /// Why stability is missing, if it was asked for and could not be computed.
    note: Option<String>,
    basis: Option<BasisInfo>,
}

impl StabilityObserver {
    fn new() -> Self {
        Self {
            engine: None,
            prepared: false,
            note: None,
            basis: None,
        }
    }

    /// The stability method of `settings` for a branch starting at `omega0`.
    fn prepare(
        &mut self,
        problem: &HbmProblem,
        settings: &ContinuationSettings,
        omega0: f64,
    ) -> Result<(), HbmError> {
        self.prepared = true;
        if !settings.stability {
            return Ok(());
        }
        self.engine = match settings.stability_method {
            StabilityMethod::Hill => Some(Engine::Hill(Box::new(
                problem.with_formulation(Formulation::Full)?,
            ))),
            StabilityMethod::ShiftInvert => {
                let omega_max = match settings.parameter {
                    Parameter::Frequency => 1.1 * settings.from.max(settings.to),
                    Parameter::Amplitude => settings.omega.unwrap_or(0.0),
                };
                let red = ReductionSettings {
                    modes: settings.stability_modes,
                    ..Default::default()
                };
                let _t = Timer::start(Part::Stability);
                match ReducedModel::new(problem, omega0, omega_max, &red) {
                    Ok(m) => {
                        self.basis = Some(m.info().clone());
                        Some(Engine::Reduced(Box::new(m), std::cell::Cell::new(0)))
                    }
                    Err(e) => {
                        self.note = Some(format!("no stability: {e}"));
                        None
                    }
                }
            }
        };
        Ok(())
    }

    /// Stability at unknowns `x` (None without stability, or once it has failed: the note says why).
    fn at(
        &mut self,
        problem: &HbmProblem,
        fd: &mut FrequencyData,
        x: &[f64],
        lambda: f64,
    ) -> Option<Stability> {
        let engine = self.engine.as_ref()?;
        if self.note.is_some() {
            return None;
        }
        let _t = Timer::start(Part::Stability);
        let result = match engine {
            Engine::Hill(full) => {
                let q = problem.to_full_unknowns(fd, x, lambda);
                stability::hill(full, fd, &q, lambda)
            }
            Engine::Reduced(m, krylov) => m
                .stability_sized(problem, fd.omega, x, lambda, krylov.get())
                .map(|(s, size)| {
                    krylov.set(size);
                    s
                }),
        };
        match result {
            Ok(s) => Some(s),
            Err(e) => {
                self.note = Some(e.to_string());
                None
            }
        }
    }
}

/// The observer of a branch continuation: per converged point the recovery of all DOFs, amplitudes and
/// peaks, stability, the fold (interpolated where the tangent's parameter component changes sign) and
/// stability change against the previous point, and the progress report.
struct BranchRecorder<'a> {
    problem: &'a HbmProblem,
    settings: &'a ContinuationSettings,
    stability: StabilityObserver,
    branch: Branch,
}

impl<'a> BranchRecorder<'a> {
    fn new(problem: &'a HbmProblem, settings: &'a ContinuationSettings) -> Self {
        Self {
            problem,
            settings,
            stability: StabilityObserver::new(),
            branch: Branch {
                hbm: problem.settings().clone(),
                continuation: settings.clone(),
                n_dof: problem.n_dof(),
                points: Vec::new(),
                folds: Vec::new(),
                stability_changes: Vec::new(),
                termination: Termination::MaxPoints,
                stability_note: None,
                stability_basis: None,
                timings: Timings::default(),
                wall_time_s: 0.0,
                total_newton_iterations: 0,
                minor_reversals: 0,
                fixed_parameter_steps: 0,
            },
        }
    }

    /// Records a converged point; false if the progress callback cancels.
    fn record(
        &mut self,
        curve: &mut HbmCurve,
        point: &ArcPoint,
        progress: &mut dyn FnMut(&Progress) -> bool,
    ) -> Result<bool, HbmError> {
        let (problem, settings) = (self.problem, self.settings);
        let (omega, lambda) = curve.omega_lambda(point.lambda);
        if !self.stability.prepared {
            self.stability
                .prepare(problem, settings, settings.omega_lambda(settings.from).0)?;
        }
        let x = point.x;
        let fd = curve.frequency_data(omega)?;
        let (coefficients, amplitude, peak) = {
            let _t = Timer::start(Part::Output);
            let coefficients = problem.recover(fd, x, lambda);
            let (amplitude, peak) = amplitudes_and_peaks(problem, &coefficients);
            (coefficients, amplitude, peak)
        };
        let stab = self.stability.at(problem, fd, x, lambda);
        let point_out = BranchPoint {
            omega,
            lambda,
            coefficients,
            amplitude,
            peak,
            newton_iterations: point.iterations,
            residual_norm: point.residual_norm,
            step: point.step,
            tangent_parameter: point.tangent_parameter,
            stable: stab.as_ref().map(|s| s.stable),
            floquet_exponents: stab.as_ref().map(|s| s.exponents.clone()),
        };
        let branch = &mut self.branch;
        let idx = branch.points.len();
        if let Some(prev) = branch.points.last() {
            if let Some(w) = point.fold {
                branch
                    .folds
                    .push(interpolated_fold(idx, w, prev, &point_out));
            }
            if let Some(change) = stability_change(idx, prev, &point_out, stab.as_ref()) {
                branch.stability_changes.push(change);
            }
        }
        branch.total_newton_iterations += point.iterations;
        branch.points.push(point_out);
        let fraction =
            ((point.lambda - settings.from) / (settings.to - settings.from)).clamp(0.0, 1.0);
        Ok(progress(&Progress {
            index: idx,
            point: branch.points.last().expect("pushed"),
            fraction,
        }))
    }
}

/// The fold between `prev` and `this` at weight w of the linear interpolation.
fn interpolated_fold(index: usize, w: f64, prev: &BranchPoint, this: &BranchPoint) -> Fold {
    let lerp = |a: f64, b: f64| a + w * (b - a);
    Fold {
        index,
        omega: lerp(prev.omega, this.omega),
        lambda: lerp(prev.lambda, this.lambda),
        amplitude: prev
            .amplitude
            .iter()
            .zip(this.amplitude.iter())
            .map(|(a, b)| lerp(*a, *b))
            .collect(),
    }
}

/// A change of stability between `prev` and `this` (stability `stab` at `this`), classified by the
/// critical exponent of the unstable side.
fn stability_change(
    index: usize,
    prev: &BranchPoint,
    this: &BranchPoint,
    stab: Option<&Stability>,
) -> Option<StabilityChange> {
    let (s0, s1) = (prev.stable?, this.stable?);
    if s0 == s1 {
        return None;
    }
    let kind = if s1 {
        let fl = prev
            .floquet_exponents
            .as_ref()
            .expect("stable implies exponents");
        let crit = fl
            .iter()
            .copied()
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap_or((0.0, 0.0));
        Stability {
            stable: false,
            exponents: vec![],
            critical: crit,
            search_radius: None,
        }
        .classify(prev.omega)
    } else {
        stab.expect("computed").classify(this.omega)
    };
    Some(StabilityChange {
        index,
        omega: 0.5 * (prev.omega + this.omega),
        lambda: 0.5 * (prev.lambda + this.lambda),
        kind,
        becomes_stable: s1,
    })
}

/// Refine the maximum of `measure(coefficients)` along the branch: golden-section search over the chord
/// between the neighbours of the largest point, each trial projected onto the branch by Newton on the
/// hyperplane orthogonal to the chord (the same corrector as the continuation).
pub fn refine_maximum(
    problem: &HbmProblem,
    branch: &Branch,
    measure: &dyn Fn(&[f64]) -> f64,
) -> Result<RefinedPeak, HbmError> {
    let np = branch.points.len();
    if np < 3 {
        return Err(HbmError::input(
            "branch",
            "needs at least three points to refine a maximum",
        ));
    }
    let imax = (0..np)
        .max_by(|&a, &b| {
            measure(&branch.points[a].coefficients)
                .total_cmp(&measure(&branch.points[b].coefficients))
        })
        .expect("non-empty");
    let (ia, ib) = (imax.saturating_sub(1), (imax + 1).min(np - 1));
    let settings = &branch.continuation;
    let pm = &branch.points[imax];
    let xm = problem.unknowns_from_coefficients(&pm.coefficients);
    let fdm = problem.frequency_data(pm.omega)?;
    let (xs0, rs0) = problem.scales(&fdm, pm.lambda);
    let scales = CurveScales {
        xs: xm.iter().fold(xs0, |m, v| m.max(v.abs())),
        ps: settings.from.abs().max(settings.to.abs()).max(1e-300),
        rs: rs0,
    };
    let end = |p: &BranchPoint| {
        (
            problem.unknowns_from_coefficients(&p.coefficients),
            settings.parameter_of(p.omega, p.lambda),
        )
    };
    let (a, b) = (end(&branch.points[ia]), end(&branch.points[ib]));
    let mut curve = HbmCurve::of(problem, settings);
    let (value, (coefficients, omega, lambda)) = maximize_on_chord(
        &mut curve,
        (&a.0, a.1),
        (&b.0, b.1),
        scales,
        settings.tolerance.max(1e-12),
        &mut |curve, x, p| {
            let (omega, lambda) = curve.omega_lambda(p);
            let fd = curve.frequency_data(omega)?;
            let coef = problem.recover(fd, x, lambda);
            Ok((measure(&coef), (coef, omega, lambda)))
        },
    )?;
    Ok(RefinedPeak {
        omega,
        lambda,
        value,
        coefficients,
    })
}
