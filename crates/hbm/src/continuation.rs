//! Pseudo-arclength continuation in frequency or excitation amplitude (Krack & Gross ch. 4.2;
//! hbm-notes "Continuation"): tangent predictor, corrector at fixed parameter where the branch is smooth
//! and far from a fold (local parametrisation) or else orthogonal to the tangent, step adapted to the
//! corrector's iteration count within bounds, folds from sign changes of the tangent's parameter component,
//! Hill stability per point with markers where it changes.

use crate::error::{HbmError, NewtonFailure};
use crate::newton::{dense_solve, inf_norm_scaled, two_norm_scaled};
use crate::problem::{Formulation, FrequencyData, HbmProblem, HbmSettings};
use crate::profile::{self, Part, Timer, Timings};
use crate::reduced::{BasisInfo, ReducedModel, ReductionSettings, StabilityMethod};
use crate::stability::{self, Bifurcation};
use faer::Mat;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Continuation parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Parameter {
    /// Excitation frequency omega [rad/s] at fixed amplitude scale `lambda`.
    #[default]
    Frequency,
    /// Amplitude scale lambda of the harmonics k >= 1 of the excitation at fixed `omega`.
    Amplitude,
}

/// Corrector of the continuation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Corrector {
    /// Local parametrisation by the parameter where the tangent is steep in it (Rheinboldt 1986;
    /// Allgower & Georg 1990, ch. 10.2): Newton on the unknowns at the predictor's parameter, which reuses
    /// one set of frequency data per point; the plane corrector near folds and wherever the fixed-parameter
    /// point is not consistent with the step.
    #[default]
    Auto,
    /// Always the hyperplane orthogonal to the tangent (pseudo-arclength), then the sphere.
    Plane,
}

/// Continuation settings (the `[continuation]` table).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ContinuationSettings {
    pub parameter: Parameter,
    /// Start and end value of the parameter (`from` may be larger than `to`).
    pub from: f64,
    pub to: f64,
    /// Initial arc-length step, in parameter units (it equals the parameter increment where the response
    /// does not change); the unknowns are scaled by the first point's largest coefficient.
    pub step: f64,
    /// Step bounds; default step/1000 (small steps are needed where a contact closes: grazing) and 5 step.
    pub step_min: Option<f64>,
    pub step_max: Option<f64>,
    pub max_points: usize,
    /// Fixed frequency for amplitude continuation.
    pub omega: Option<f64>,
    /// Fixed amplitude scale for frequency continuation (default 1).
    pub lambda: f64,
    /// Compute the stability of every point.
    pub stability: bool,
    /// `shift_invert` (default: Hill's method on a reduced basis, exponents near the imaginary axis by
    /// shift-invert Arnoldi; any model size) or `hill` (dense Hill matrix on all free DOFs, small models;
    /// the reference).
    pub stability_method: StabilityMethod,
    /// Number of vibration modes of the reduced basis for `shift_invert` (default: the modes up to 2 (H + 1)
    /// times the highest frequency of the sweep, 4 to 40; models up to 40 free DOFs use all DOFs).
    pub stability_modes: Option<usize>,
    /// Corrector iterations before the step is halved.
    pub max_corrector_iterations: usize,
    /// Corrector tolerance on the scaled residual (default 1e-8: stiff contact models with hundreds of DOFs
    /// reach their round-off floor around 1e-10..1e-9, where iterating further only costs time).
    pub tolerance: f64,
    /// Smallest reversal of the parameter that counts as a fold; default 1e-3 of |to - from|, 0 reports
    /// every sign change of the tangent's parameter component. Sampling a non-smooth law (the exact
    /// unilateral contact) in AFT makes the discretised branch piecewise smooth, with a kink wherever a
    /// time sample enters or leaves contact; at such kinks the tangent can reverse over a parameter range
    /// far below any physical hysteresis (about 1e-4 of the sweep for the 2-DOF contact example at
    /// N = 1024). Those reversals are counted in [`Branch::minor_reversals`], not listed as folds.
    pub fold_resolution: Option<f64>,
    /// `auto` (default: fixed parameter where the tangent's parameter component is at least
    /// [`LOCAL_PARAMETER_MIN`], else the plane) or `plane` (always the pseudo-arclength plane).
    pub corrector: Corrector,
}

impl Default for ContinuationSettings {
    fn default() -> Self {
        Self {
            parameter: Parameter::Frequency,
            from: 0.0,
            to: 0.0,
            step: 0.0,
            step_min: None,
            step_max: None,
            max_points: 5000,
            omega: None,
            lambda: 1.0,
            stability: true,
            stability_method: StabilityMethod::ShiftInvert,
            stability_modes: None,
            max_corrector_iterations: 15,
            tolerance: 1e-8,
            fold_resolution: None,
            corrector: Corrector::Auto,
        }
    }
}

impl ContinuationSettings {
    pub fn validate(&self) -> Result<(), HbmError> {
        let bad = |f: &str, m: String| Err(HbmError::input(format!("continuation.{f}"), m));
        if !self.from.is_finite() || !self.to.is_finite() || self.from == self.to {
            return bad(
                "to",
                format!(
                    "from = {} and to = {} must be finite and different",
                    self.from, self.to
                ),
            );
        }
        if !(self.step > 0.0 && self.step.is_finite()) {
            return bad("step", format!("must be positive, got {}", self.step));
        }
        if self.parameter == Parameter::Frequency && (self.from <= 0.0 || self.to <= 0.0) {
            return bad(
                "from",
                format!(
                    "frequencies must be positive (from = {}, to = {})",
                    self.from, self.to
                ),
            );
        }
        if self.parameter == Parameter::Amplitude
            && !matches!(self.omega, Some(w) if w > 0.0 && w.is_finite())
        {
            return bad(
                "omega",
                "amplitude continuation needs a positive fixed omega".into(),
            );
        }
        if let (Some(a), Some(b)) = (self.step_min, self.step_max) {
            if !(a > 0.0 && a <= b) {
                return bad(
                    "step_min",
                    format!("need 0 < step_min <= step_max (got {a}, {b})"),
                );
            }
        }
        if self.max_points < 1 {
            return bad("max_points", "must be at least 1".into());
        }
        if let Some(r) = self.fold_resolution {
            if !(r >= 0.0 && r.is_finite()) {
                return bad("fold_resolution", format!("must be >= 0, got {r}"));
            }
        }
        Ok(())
    }
}

/// One point of a branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BranchPoint {
    pub omega: f64,
    pub lambda: f64,
    /// All n DOFs, harmonic-major [Q0 (n); Qc1 (n); Qs1 (n); ...].
    pub coefficients: Vec<f64>,
    /// Fundamental amplitude sqrt(Qc1^2 + Qs1^2) per DOF.
    pub amplitude: Vec<f64>,
    /// max_t |q_i(t)| per DOF over the period (all harmonics).
    pub peak: Vec<f64>,
    pub newton_iterations: usize,
    pub residual_norm: f64,
    /// Arc-length step that led to this point (scaled units; 0 for the first point).
    pub step: f64,
    /// Parameter component of the unit tangent (scaled); its sign change marks a fold.
    pub tangent_parameter: f64,
    pub stable: Option<bool>,
    /// Floquet exponents (Re, Im) when stability was computed.
    pub floquet_exponents: Option<Vec<(f64, f64)>>,
}

/// A turning point of the branch (interpolated between points `index - 1` and `index`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fold {
    pub index: usize,
    pub omega: f64,
    pub lambda: f64,
    /// Interpolated fundamental amplitude per DOF.
    pub amplitude: Vec<f64>,
}

/// A change of stability between points `index - 1` and `index`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StabilityChange {
    pub index: usize,
    pub omega: f64,
    pub lambda: f64,
    pub kind: Bifurcation,
    /// True if the branch becomes stable at this change.
    pub becomes_stable: bool,
}

/// Why a branch ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Termination {
    ReachedEnd,
    MaxPoints,
    /// The parameter left [min - 10 %, max + 10 %] of the range (the branch turned back).
    LeftRange {
        parameter: f64,
    },
    /// The corrector failed with the smallest step: the branch cannot be continued here.
    StepTooSmall {
        parameter: f64,
        step: f64,
        failure: NewtonFailure,
    },
    /// A linear solve failed (e.g. undamped resonance).
    LinearFailure {
        parameter: f64,
        message: String,
    },
    /// The progress callback asked to stop.
    Cancelled,
}

impl Termination {
    /// Why the branch stopped short of its end value, in words; None when it reached the end.
    pub fn message(&self) -> Option<String> {
        match self {
            Termination::ReachedEnd => None,
            Termination::MaxPoints => {
                Some("stopped at the maximum number of points before reaching the end".into())
            }
            Termination::LeftRange { parameter } => Some(format!(
                "the branch turned back and left the range at {parameter}"
            )),
            Termination::StepTooSmall {
                parameter,
                step,
                failure,
            } => Some(format!(
                "the branch cannot be continued beyond {parameter} (step {step:.3e}): corrector {failure}"
            )),
            Termination::LinearFailure { parameter, message } => Some(format!(
                "linear solve failed near {parameter}: {message}"
            )),
            Termination::Cancelled => Some("cancelled".into()),
        }
    }
}

/// A continued branch of periodic solutions, ready to be stored (HDF5) or printed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Branch {
    pub hbm: HbmSettings,
    pub continuation: ContinuationSettings,
    pub n_dof: usize,
    pub points: Vec<BranchPoint>,
    pub folds: Vec<Fold>,
    pub stability_changes: Vec<StabilityChange>,
    pub termination: Termination,
    /// Why stability is missing, if it was asked for and could not be computed.
    pub stability_note: Option<String>,
    /// The reduced basis of the `shift_invert` stability (None for dense Hill or without stability).
    #[serde(default)]
    pub stability_basis: Option<BasisInfo>,
    /// Wall time per part of the computation (this thread).
    #[serde(default)]
    pub timings: Timings,
    pub wall_time_s: f64,
    pub total_newton_iterations: usize,
    /// Tangent reversals narrower than `continuation.fold_resolution`, left out of `folds`.
    #[serde(default)]
    pub minor_reversals: usize,
    /// Points reached by the fixed-parameter corrector of [`Corrector::Auto`] (the others by the plane or
    /// the sphere).
    #[serde(default)]
    pub fixed_parameter_steps: usize,
}

impl Branch {
    pub fn omega(&self) -> Vec<f64> {
        self.points.iter().map(|p| p.omega).collect()
    }
    /// True if the branch reached the end value.
    pub fn complete(&self) -> bool {
        self.termination == Termination::ReachedEnd
    }
    /// Largest fundamental amplitude of `dof` over the points, with its frequency.
    pub fn max_amplitude(&self, dof: usize) -> Option<(f64, f64)> {
        self.points
            .iter()
            .map(|p| (p.amplitude[dof], p.omega))
            .max_by(|a, b| a.0.total_cmp(&b.0))
    }
}

/// What the progress callback sees after each point.
pub struct Progress<'a> {
    pub index: usize,
    pub point: &'a BranchPoint,
    /// Fraction of the parameter range covered, 0..1 (not monotone around folds).
    pub fraction: f64,
}

/// Amplitude and peak per DOF from harmonic-major coefficients.
pub fn amplitudes_and_peaks(problem: &HbmProblem, coefficients: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let n = problem.n_dof();
    let b = problem.basis();
    let nco = b.n_coef();
    let mut amp = vec![0.0; n];
    let mut peak = vec![0.0; n];
    let mut c = vec![0.0; nco];
    let mut s = vec![0.0; b.samples()];
    for i in 0..n {
        for (blk, cv) in c.iter_mut().enumerate() {
            *cv = coefficients[blk * n + i];
        }
        amp[i] = c[1].hypot(c[2]);
        b.synthesize(&c, &mut s);
        peak[i] = s.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    }
    (amp, peak)
}

/// Stability method prepared for a branch.
enum Engine {
    /// The problem in the full formulation (dense Hill).
    Hill(Box<HbmProblem>),
    /// The reduced model and the Krylov size of the previous point.
    Reduced(Box<ReducedModel>, std::cell::Cell<usize>),
}

struct Continuer<'a> {
    problem: &'a HbmProblem,
    par: Parameter,
    fixed_omega: f64,
    fixed_lambda: f64,
    xs: f64,
    ps: f64,
    rs: f64,
    fd: Option<FrequencyData>,
    /// The last evaluation with a Jacobian that has not been used yet (see [`Continuer::trial`]).
    cached: Option<Cached>,
    /// Line-search trials at a new frequency take the residual from the frequency data in hand, shifted
    /// to first order ([`HbmProblem::residual_near`]), instead of refactorising every harmonic. Used where
    /// that refactorisation is what a trial costs: frequency continuation of the condensed form with Z^cc
    /// beyond the dense limit (the 1000-DOF chain: ~8 ms per refactorisation against ~0.1 ms for the AFT of
    /// a trial). Below it the exact trials cost less than the AFT itself and are kept.
    near_trials: bool,
}

/// A scaled residual and Jacobian at scaled y: `a` is [J_u, J_p] (n x (n+1)) if `full`, else J_u.
struct Cached {
    y: Vec<f64>,
    r: Vec<f64>,
    a: Mat<f64>,
    full: bool,
}

impl<'a> Continuer<'a> {
    fn omega_lambda(&self, p: f64) -> (f64, f64) {
        match self.par {
            Parameter::Frequency => (p, self.fixed_lambda),
            Parameter::Amplitude => (self.fixed_omega, p),
        }
    }

    fn fd(&mut self, omega: f64) -> Result<&mut FrequencyData, HbmError> {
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

    /// Scaled residual, Jacobian [J_u, J_s] (n x (n+1)) at scaled y = [x/xs; p/ps].
    fn eval(&mut self, y: &[f64], jac: bool) -> Result<(Vec<f64>, Option<Mat<f64>>), HbmError> {
        if let Some(c) = self.cached.as_ref().filter(|c| c.y == y) {
            if !jac {
                return Ok((c.r.clone(), None));
            }
            if c.full {
                let c = self.cached.take().expect("checked");
                return Ok((c.r, Some(c.a)));
            }
        }
        self.eval_uncached(y, jac)
    }

    /// A line-search trial at scaled y that is likely to become the next iterate (the full step): the
    /// residual, with the Jacobian the next iteration (or the tangent at a converged point) needs computed
    /// now and kept, so that the AFT and assembly at y run once. `full`: [J_u, J_p] for the plane and
    /// sphere correctors, else J_u alone (fixed parameter).
    fn trial(&mut self, y: &[f64], full: bool) -> Result<Vec<f64>, HbmError> {
        let (r, a) = if full {
            let (r, a) = self.eval_uncached(y, true)?;
            (r, a.expect("requested"))
        } else {
            self.eval_x_uncached(y)?
        };
        self.cached = Some(Cached {
            y: y.to_vec(),
            r: r.clone(),
            a,
            full,
        });
        Ok(r)
    }

    /// Scaled residual for a line-search trial at scaled y, and whether it is exact (see `near_trials`).
    fn eval_near(&mut self, y: &[f64]) -> Result<(Vec<f64>, bool), HbmError> {
        if self.near_trials {
            let n = y.len() - 1;
            let (omega, lambda) = self.omega_lambda(y[n] * self.ps);
            if let Some(fd) = self
                .fd
                .as_ref()
                .filter(|f| f.omega.is_finite() && f.omega != omega)
            {
                let x: Vec<f64> = y[..n].iter().map(|v| v * self.xs).collect();
                if let Some(r) = self.problem.residual_near(fd, &x, lambda, omega - fd.omega) {
                    return Ok((r.iter().map(|v| v / self.rs).collect(), false));
                }
            }
        }
        Ok((self.eval(y, false)?.0, true))
    }

    fn eval_uncached(
        &mut self,
        y: &[f64],
        jac: bool,
    ) -> Result<(Vec<f64>, Option<Mat<f64>>), HbmError> {
        let n = y.len() - 1;
        let p = y[n] * self.ps;
        let x: Vec<f64> = y[..n].iter().map(|v| v * self.xs).collect();
        let (omega, lambda) = self.omega_lambda(p);
        let (xs, ps, rs, par) = (self.xs, self.ps, self.rs, self.par);
        let problem = self.problem;
        let fd = self.fd_with(omega, jac)?;
        let ev = problem.eval(fd, &x, lambda, jac);
        let r: Vec<f64> = ev.residual.iter().map(|v| v / rs).collect();
        if !jac {
            return Ok((r, None));
        }
        let j = ev.jacobian.expect("requested");
        let dp = match par {
            Parameter::Frequency => ev.d_omega.expect("requested"),
            Parameter::Amplitude => ev.d_lambda.expect("requested"),
        };
        let mut a = Mat::<f64>::zeros(n, n + 1);
        for i in 0..n {
            for k in 0..n {
                a[(i, k)] = j[(i, k)] * xs / rs;
            }
            a[(i, n)] = dp[i] * ps / rs;
        }
        Ok((r, Some(a)))
    }
}

impl Continuer<'_> {
    /// True if the residual is smooth around scaled y: no exact-penalty element with time samples on both
    /// sides of its kink.
    fn smooth_at(&mut self, y: &[f64]) -> Result<bool, HbmError> {
        let n = y.len() - 1;
        let x: Vec<f64> = y[..n].iter().map(|v| v * self.xs).collect();
        let (omega, lambda) = self.omega_lambda(y[n] * self.ps);
        let problem = self.problem;
        let fd = self.fd_with(omega, false)?;
        Ok(!problem.samples_straddle_kink(fd, &x, lambda))
    }

    /// Scaled residual and Jacobian J_u (n x n) at scaled y with the parameter held fixed: the frequency
    /// data of y's parameter without their omega derivatives (a fixed-parameter corrector never needs them).
    fn eval_x(&mut self, y: &[f64]) -> Result<(Vec<f64>, Mat<f64>), HbmError> {
        if self.cached.as_ref().is_some_and(|c| c.y == y) {
            let n = y.len() - 1;
            let c = self.cached.take().expect("checked");
            let a = if c.full {
                Mat::<f64>::from_fn(n, n, |i, k| c.a[(i, k)])
            } else {
                c.a
            };
            return Ok((c.r, a));
        }
        self.eval_x_uncached(y)
    }

    fn eval_x_uncached(&mut self, y: &[f64]) -> Result<(Vec<f64>, Mat<f64>), HbmError> {
        let n = y.len() - 1;
        let p = y[n] * self.ps;
        let x: Vec<f64> = y[..n].iter().map(|v| v * self.xs).collect();
        let (omega, lambda) = self.omega_lambda(p);
        let (xs, rs) = (self.xs, self.rs);
        let problem = self.problem;
        let fd = self.fd_with(omega, false)?;
        let ev = problem.eval_fixed_frequency(fd, &x, lambda, true);
        let r: Vec<f64> = ev.residual.iter().map(|v| v / rs).collect();
        let j = ev.jacobian.expect("requested");
        let a = Mat::<f64>::from_fn(n, n, |i, k| j[(i, k)] * xs / rs);
        Ok((r, a))
    }
}

/// Unit tangent of the solution curve: null vector of [J_u, J_s], bordered with the previous tangent so
/// that it keeps its orientation (t . t_prev = 1 before normalising).
fn tangent(a: &Mat<f64>, t_prev: &[f64]) -> Option<Vec<f64>> {
    let n = a.nrows();
    let mut b = Mat::<f64>::zeros(n + 1, n + 1);
    for i in 0..n {
        for k in 0..=n {
            b[(i, k)] = a[(i, k)];
        }
    }
    for k in 0..=n {
        b[(n, k)] = t_prev[k];
    }
    let mut rhs = vec![0.0; n + 1];
    rhs[n] = 1.0;
    let t = dense_solve(&b, &rhs)?;
    let norm = t.iter().map(|v| v * v).sum::<f64>().sqrt();
    Some(t.iter().map(|v| v / norm).collect())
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
    let par = settings.parameter;
    let fixed_omega = settings.omega.unwrap_or(0.0);
    let mut c = Continuer {
        problem,
        par,
        fixed_omega,
        fixed_lambda: settings.lambda,
        xs: 1.0,
        ps: 1.0,
        rs: 1.0,
        fd: None,
        cached: None,
        near_trials: false,
    };
    // The first-order shift needs Z and the excitation smooth in omega: constant M, D, K (Z quadratic in
    // omega) and a fixed excitation. Tabulated hydrodynamics (interpolated between grid frequencies, dZ/dw
    // jumping there) and a wave load evaluated per frequency take exact trials: with shifted ones the
    // coupled ship-cargo sweep of the base case turned back at 0.33 rad/s.
    c.near_trials = par == Parameter::Frequency
        && problem.settings().formulation == Formulation::Condensed
        && problem.n_free() > crate::linear::DENSE_LIMIT
        && !problem.varying_excitation()
        && problem.linear().mass_values().is_some()
        && problem.linear().damping_values().is_some();
    let (omega0, lambda0) = c.omega_lambda(settings.from);
    // First point: fixed-parameter Newton from the linear response.
    // (with the amplitude homotopy of HbmProblem::solve if Newton from the linear response fails)
    let first = problem.solve(omega0, lambda0, initial)?;
    c.fd(omega0)?;
    let (xs0, rs0) = problem.scales(c.fd.as_ref().expect("set"), lambda0);
    let xmax = first.unknowns.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    c.xs = xmax.max(xs0).max(1e-300);
    c.rs = rs0;
    c.ps = settings.from.abs().max(settings.to.abs()).max(1e-300);
    let dir = (settings.to - settings.from).signum();
    let ds0 = settings.step / c.ps;
    let ds_min = settings.step_min.unwrap_or(settings.step / 1000.0) / c.ps;
    let ds_max = settings.step_max.unwrap_or(settings.step * 5.0) / c.ps;
    let (lo, hi) = (
        settings.from.min(settings.to),
        settings.from.max(settings.to),
    );
    let span = hi - lo;

    let mut stability_note: Option<String> = None;
    let mut stability_basis = None;
    let engine = if settings.stability {
        match settings.stability_method {
            StabilityMethod::Hill => Some(Engine::Hill(Box::new(
                problem.with_formulation(Formulation::Full)?,
            ))),
            StabilityMethod::ShiftInvert => {
                let omega_max = match par {
                    Parameter::Frequency => 1.1 * hi,
                    Parameter::Amplitude => fixed_omega,
                };
                let red = ReductionSettings {
                    modes: settings.stability_modes,
                    ..Default::default()
                };
                let _t = Timer::start(Part::Stability);
                match ReducedModel::new(problem, omega0, omega_max, &red) {
                    Ok(m) => {
                        stability_basis = Some(m.info().clone());
                        Some(Engine::Reduced(Box::new(m), std::cell::Cell::new(0)))
                    }
                    Err(e) => {
                        stability_note = Some(format!("no stability: {e}"));
                        None
                    }
                }
            }
        }
    } else {
        None
    };

    let n = problem.n_unknowns();
    let mut y: Vec<f64> = first
        .unknowns
        .iter()
        .map(|v| v / c.xs)
        .chain(std::iter::once(settings.from / c.ps))
        .collect();
    let mut t_prev = vec![0.0; n + 1];
    t_prev[n] = dir;
    let (_, a0) = c.eval(&y, true)?;
    let mut t = tangent(&a0.expect("requested"), &t_prev).unwrap_or(t_prev.clone());

    let mut branch = Branch {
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
    };

    // Records a converged point; returns false if the callback cancels.
    let mut record = |c: &mut Continuer,
                      branch: &mut Branch,
                      y: &[f64],
                      iters: usize,
                      res: f64,
                      step: f64,
                      tp: f64,
                      note: &mut Option<String>|
     -> Result<bool, HbmError> {
        let p = y[n] * c.ps;
        let (omega, lambda) = c.omega_lambda(p);
        let x: Vec<f64> = y[..n].iter().map(|v| v * c.xs).collect();
        let fd = c.fd(omega)?;
        let (coefficients, amplitude, peak) = {
            let _t = Timer::start(Part::Output);
            let coefficients = problem.recover(fd, &x, lambda);
            let (amplitude, peak) = amplitudes_and_peaks(problem, &coefficients);
            (coefficients, amplitude, peak)
        };
        let (mut stable, mut floquet) = (None, None);
        let mut stab_obj = None;
        if let Some(engine) = &engine {
            if note.is_none() {
                let _t = Timer::start(Part::Stability);
                let result = match engine {
                    Engine::Hill(full) => {
                        let q = problem.to_full_unknowns(fd, &x, lambda);
                        stability::hill(full, fd, &q, lambda)
                    }
                    Engine::Reduced(m, krylov) => m
                        .stability_sized(problem, omega, &x, lambda, krylov.get())
                        .map(|(s, size)| {
                            krylov.set(size);
                            s
                        }),
                };
                match result {
                    Ok(s) => {
                        stable = Some(s.stable);
                        floquet = Some(s.exponents.clone());
                        stab_obj = Some(s);
                    }
                    Err(e) => *note = Some(e.to_string()),
                }
            }
        }
        let point = BranchPoint {
            omega,
            lambda,
            coefficients,
            amplitude,
            peak,
            newton_iterations: iters,
            residual_norm: res,
            step,
            tangent_parameter: tp,
            stable,
            floquet_exponents: floquet,
        };
        let idx = branch.points.len();
        if let Some(prev) = branch.points.last() {
            if prev.tangent_parameter * tp < 0.0 {
                // linear interpolation of the zero of the tangent's parameter component
                let w = prev.tangent_parameter / (prev.tangent_parameter - tp);
                let lerp = |a: f64, b: f64| a + w * (b - a);
                branch.folds.push(Fold {
                    index: idx,
                    omega: lerp(prev.omega, omega),
                    lambda: lerp(prev.lambda, lambda),
                    amplitude: prev
                        .amplitude
                        .iter()
                        .zip(point.amplitude.iter())
                        .map(|(a, b)| lerp(*a, *b))
                        .collect(),
                });
            }
            if let (Some(s0), Some(s1)) = (prev.stable, stable) {
                if s0 != s1 {
                    // classify by the critical exponent of the unstable side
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
                        stability::Stability {
                            stable: false,
                            exponents: vec![],
                            critical: crit,
                            search_radius: None,
                        }
                        .classify(prev.omega)
                    } else {
                        stab_obj.as_ref().expect("computed").classify(omega)
                    };
                    branch.stability_changes.push(StabilityChange {
                        index: idx,
                        omega: 0.5 * (prev.omega + omega),
                        lambda: 0.5 * (prev.lambda + lambda),
                        kind,
                        becomes_stable: s1,
                    });
                }
            }
        }
        branch.total_newton_iterations += iters;
        branch.points.push(point);
        let fraction = ((p - settings.from) / (settings.to - settings.from)).clamp(0.0, 1.0);
        Ok(progress(&Progress {
            index: idx,
            point: branch.points.last().expect("pushed"),
            fraction,
        }))
    };

    if !record(
        &mut c,
        &mut branch,
        &y,
        first.newton.iterations,
        first.newton.residual_norm,
        0.0,
        t[n],
        &mut stability_note,
    )? {
        branch.termination = Termination::Cancelled;
        branch.wall_time_s = t0.elapsed().as_secs_f64();
        branch.timings = Timings::since(prof0, branch.wall_time_s);
        branch.stability_note = stability_note;
        branch.stability_basis = stability_basis;
        keep_significant_folds(&mut branch);
        return Ok(branch);
    }

    let mut ds = ds0;
    // curvature of the branch from the last step (none yet: the first step uses the plane corrector)
    let mut kappa = f64::INFINITY;
    let tol = settings.tolerance;
    'outer: while branch.points.len() < settings.max_points {
        // predictor + corrector, halving the step on failure
        // The fixed-parameter corrector is for smooth branches: Rheinboldt's local parametrisation assumes
        // a smooth solution manifold, and where exact-penalty samples straddle the contact kink the
        // discretised branch has a kink per sample crossing; there the plane corrector's sampling (and its
        // step control through the kinks) is kept.
        let smooth_here = settings.corrector == Corrector::Auto && c.smooth_at(&y)?;
        let (y_new, iters, res, t_new) = loop {
            let yp: Vec<f64> = y.iter().zip(t.iter()).map(|(a, b)| a + ds * b).collect();
            if settings.corrector == Corrector::Auto && fold_far_ahead(&t, kappa, ds) && smooth_here
            {
                let out = corrector_with(
                    &mut c,
                    &yp,
                    Constraint::Parameter,
                    tol,
                    settings.max_corrector_iterations.min(LOCAL_MAX_ITERATIONS),
                );
                if let Ok(Ok((yc, it, rn))) = out {
                    if consistent_with_step(&y, &yc, &t, ds) && c.smooth_at(&yc)? {
                        let tc = new_tangent(&mut c, &y, &yc, &t)?;
                        if same_piece(&t, &tc) {
                            branch.fixed_parameter_steps += 1;
                            break (yc, it, rn, tc);
                        }
                    }
                }
            }
            let mut out = corrector(&mut c, &yp, &t, tol, settings.max_corrector_iterations);
            if !matches!(out, Ok(Ok(_))) {
                out = corrector_with(
                    &mut c,
                    &yp,
                    Constraint::Sphere(&y, ds),
                    tol,
                    settings.max_corrector_iterations,
                );
            }
            match out {
                Ok(Ok((yc, it, rn))) => {
                    let tc = new_tangent(&mut c, &y, &yc, &t)?;
                    break (yc, it, rn, tc);
                }
                Ok(Err(failure)) => {
                    if ds <= ds_min * (1.0 + 1e-12) {
                        branch.termination = Termination::StepTooSmall {
                            parameter: yp[n] * c.ps,
                            step: ds * c.ps,
                            failure,
                        };
                        break 'outer;
                    }
                    ds = (ds * 0.5).max(ds_min);
                }
                Err(e) => {
                    if ds <= ds_min * (1.0 + 1e-12) {
                        branch.termination = Termination::LinearFailure {
                            parameter: yp[n] * c.ps,
                            message: e.to_string(),
                        };
                        break 'outer;
                    }
                    ds = (ds * 0.5).max(ds_min);
                }
            }
        };
        let p_new = y_new[n] * c.ps;
        let passed_end = (p_new - settings.to) * dir >= 0.0;
        if passed_end {
            // land exactly on the end value: fixed-parameter Newton from the interpolated state
            let p_old = y[n] * c.ps;
            let w = ((settings.to - p_old) / (p_new - p_old)).clamp(0.0, 1.0);
            let x_int: Vec<f64> = (0..n)
                .map(|i| (y[i] + w * (y_new[i] - y[i])) * c.xs)
                .collect();
            let (omega, lambda) = c.omega_lambda(settings.to);
            let fd = c.fd(omega)?;
            match problem.solve_with(fd, lambda, Some(&x_int)) {
                Ok(sol) => {
                    let ye: Vec<f64> = sol
                        .unknowns
                        .iter()
                        .map(|v| v / c.xs)
                        .chain(std::iter::once(settings.to / c.ps))
                        .collect();
                    let tpar = t_new[n];
                    if !record(
                        &mut c,
                        &mut branch,
                        &ye,
                        sol.newton.iterations,
                        sol.newton.residual_norm,
                        ds,
                        tpar,
                        &mut stability_note,
                    )? {
                        branch.termination = Termination::Cancelled;
                        break 'outer;
                    }
                }
                Err(_) => {
                    if !record(
                        &mut c,
                        &mut branch,
                        &y_new,
                        iters,
                        res,
                        ds,
                        t_new[n],
                        &mut stability_note,
                    )? {
                        branch.termination = Termination::Cancelled;
                        break 'outer;
                    }
                }
            }
            branch.termination = Termination::ReachedEnd;
            break;
        }
        if !record(
            &mut c,
            &mut branch,
            &y_new,
            iters,
            res,
            ds,
            t_new[n],
            &mut stability_note,
        )? {
            branch.termination = Termination::Cancelled;
            break;
        }
        if p_new < lo - 0.1 * span || p_new > hi + 0.1 * span {
            branch.termination = Termination::LeftRange { parameter: p_new };
            break;
        }
        // step control from the corrector effort (NLvib-like: grow when easy, shrink when hard)
        let cosang: f64 = t.iter().zip(t_new.iter()).map(|(a, b)| a * b).sum();
        if iters <= 3 && cosang > 0.99 {
            ds = (ds * 1.5).min(ds_max);
        } else if iters >= 8 || cosang < 0.9 {
            ds = (ds * 0.5).max(ds_min);
        }
        kappa = curvature(&y, &y_new, &t, &t_new);
        y = y_new;
        t = t_new;
    }
    branch.wall_time_s = t0.elapsed().as_secs_f64();
    branch.timings = Timings::since(prof0, branch.wall_time_s);
    branch.stability_note = stability_note;
    branch.stability_basis = stability_basis;
    keep_significant_folds(&mut branch);
    Ok(branch)
}

/// Keeps the turning points where the branch really goes back. With `fold_resolution` = 0 every sign
/// change of the tangent's parameter component stays a fold. Otherwise the folds are the turning points of
/// the converged points' parameter sequence under a hysteresis of `fold_resolution` (a zig-zag filter: a
/// running extremum becomes a fold once the parameter has retreated from it by more than the resolution).
/// The points, not the tangents, decide: next to a kink of a piecewise-smooth branch the tangent's
/// parameter component can change sign while the points keep advancing. Each fold is the tangent-based
/// (interpolated) one next to the extremum where there is one, else the extremal point itself.
fn keep_significant_folds(branch: &mut Branch) {
    let s = &branch.continuation;
    let resolution = s.fold_resolution.unwrap_or(1e-3 * (s.to - s.from).abs());
    if resolution == 0.0 {
        return;
    }
    let parameter_of = |omega: f64, lambda: f64| match s.parameter {
        Parameter::Frequency => omega,
        Parameter::Amplitude => lambda,
    };
    let parameter: Vec<f64> = branch
        .points
        .iter()
        .map(|q| parameter_of(q.omega, q.lambda))
        .collect();
    let mut direction = (s.to - s.from).signum();
    let mut extremum = 0;
    let mut turns = Vec::new();
    for (i, &p) in parameter.iter().enumerate().skip(1) {
        if (p - parameter[extremum]) * direction > 0.0 {
            extremum = i;
        } else if (parameter[extremum] - p) * direction > resolution {
            turns.push(extremum);
            direction = -direction;
            extremum = i;
        }
    }
    let raw = std::mem::take(&mut branch.folds);
    branch.folds = turns
        .iter()
        .map(|&e| {
            // a tangent fold with index e lies between points e-1 and e; index e+1 between e and e+1
            raw.iter()
                .filter(|f| f.index == e || f.index == e + 1)
                .min_by(|a, b| {
                    let d = |f: &Fold| (parameter_of(f.omega, f.lambda) - parameter[e]).abs();
                    d(a).total_cmp(&d(b))
                })
                .cloned()
                .unwrap_or_else(|| {
                    let q = &branch.points[e];
                    Fold {
                        index: e,
                        omega: q.omega,
                        lambda: q.lambda,
                        amplitude: q.amplitude.clone(),
                    }
                })
        })
        .collect();
    branch.minor_reversals += raw.len().saturating_sub(branch.folds.len());
}

/// The watchdog of the fixed-parameter Newton is not used in the corrector: there a merit increase can
/// mean a jump to another part of the branch.
const WATCHDOG_IN_CORRECTOR: bool = false;

type CorrectorOutcome = Result<(Vec<f64>, usize, f64), NewtonFailure>;

/// A line-search trial: damping, merit, point, augmented residual, whether the residual is exact.
type Trial = (f64, f64, Vec<f64>, Vec<f64>, bool);

/// A corrector gives up after [`STALL_ITERATIONS`] consecutive iterations whose line search ended at a
/// damping of at most this. The Newton direction is then no descent direction of the merit: the iterate
/// sits at a kink of the exact-penalty residual, on the wrong piece for the local linearisation, and the
/// iteration creeps at the minimal damping until `max_corrector_iterations` (observed on the NLvib
/// unilateral example, its contact variant and the 1000-DOF chain: no corrector run with three such
/// iterations in a row converged, one of the contact variant converged after two; the failed runs were
/// ~90 % of all AFT evaluations of the NLvib branch). Giving up early lets the sphere corrector, and then
/// the halved step, run sooner; the runs that converged on those branches are unchanged.
const STALL_DAMPING: f64 = 1.0 / 128.0;
const STALL_ITERATIONS: usize = 3;

/// Newton on [R(y) = 0; t . (y - y_p) = 0] with backtracking.
/// Arc-length constraint of the corrector.
#[derive(Clone, Copy)]
enum Constraint<'a> {
    /// t . (y - y_p) = 0: the hyperplane through the predictor orthogonal to the tangent.
    Plane(&'a [f64]),
    /// (|y - center|^2 - r^2) / (2 r) = 0: the sphere around the last point (NLvib's parametrisation). It
    /// still cuts the branch where the branch turns by more than 90 degrees within one step (grazing).
    Sphere(&'a [f64], f64),
    /// y_n = yp_n: the parameter of the predictor (local parametrisation by the parameter). Newton on the
    /// unknowns alone, so every iterate and line-search trial shares one set of frequency data.
    Parameter,
}

/// Where the fixed-parameter corrector of [`Corrector::Auto`] is used. Rheinboldt's local parametrisation
/// (Rheinboldt 1986, *Numerical Analysis of Parametrized Nonlinear Equations*; Allgower & Georg 1990,
/// ch. 10.2) fixes the unknown with the largest tangent component; here only the parameter is a candidate,
/// because only fixing it saves frequency data. Its component is scale dependent (the unknowns are scaled by
/// the first point, and a resonance can be orders of magnitude larger), so the test is not a threshold on
/// |t_n| but the distance to the next fold: t_n changes along the arc at most at the curvature's rate, so a
/// fold is at least |t_n| / kappa ahead. The parameter is fixed if that is more than [`LOCAL_FOLD_STEPS`]
/// steps away (and |t_n| is above round-off). Close to a fold the line y_n = const meets the branch at a
/// growing angle, J_u becomes singular and a coexisting branch can be nearer than this one: the plane is
/// used there.
fn fold_far_ahead(t: &[f64], kappa: f64, ds: f64) -> bool {
    let tn = t[t.len() - 1].abs();
    tn >= LOCAL_PARAMETER_MIN && tn >= LOCAL_FOLD_STEPS * kappa * ds
}

/// Smallest |t_n| of the unit (scaled) tangent for a fixed-parameter step.
pub const LOCAL_PARAMETER_MIN: f64 = 1e-6;
/// A fold must be at least this many steps ahead (estimated from the curvature) for a fixed-parameter step.
const LOCAL_FOLD_STEPS: f64 = 2.0;
/// Iterations of a fixed-parameter corrector before it gives way to the plane.
const LOCAL_MAX_ITERATIONS: usize = 8;

/// A fixed-parameter point is accepted only if its secant from the last point is at most this many steps
/// long ...
const LOCAL_STEP_FACTOR: f64 = 1.5;
/// ... and within arccos(0.9) ~ 26 degrees of the tangent (a point of the same branch piece, not a
/// coexisting one at the same parameter); the new tangent must also be within that angle of the old one.
const LOCAL_COS_MIN: f64 = 0.9;

/// True if the converged fixed-parameter point `y_new` continues the branch from `y` along the tangent `t`
/// with step `ds` (otherwise the plane corrector is run from the same predictor).
fn consistent_with_step(y: &[f64], y_new: &[f64], t: &[f64], ds: f64) -> bool {
    let (mut sn, mut along) = (0.0, 0.0);
    for ((a, b), ti) in y_new.iter().zip(y).zip(t) {
        let d = a - b;
        sn += d * d;
        along += d * ti;
    }
    let sn = sn.sqrt();
    sn <= LOCAL_STEP_FACTOR * ds && along >= LOCAL_COS_MIN * sn
}

/// True if the tangent `t_new` at a fixed-parameter point continues `t` without a fold in between (a step at
/// fixed parameter cannot cross one: the parameter component keeps its sign) or a sharp turn (a kink of a
/// piecewise-smooth branch, which the plane and sphere correctors pass with the step control).
fn same_piece(t: &[f64], t_new: &[f64]) -> bool {
    let n = t.len() - 1;
    let cos: f64 = t.iter().zip(t_new).map(|(a, b)| a * b).sum();
    t[n] * t_new[n] > 0.0 && cos >= LOCAL_COS_MIN
}

/// Curvature estimate of the branch between two points: |t_new - t| / |y_new - y|.
fn curvature(y: &[f64], y_new: &[f64], t: &[f64], t_new: &[f64]) -> f64 {
    let d2 = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(u, v)| (u - v) * (u - v)).sum::<f64>();
    let s = d2(y, y_new).sqrt();
    if s > 0.0 {
        d2(t, t_new).sqrt() / s
    } else {
        f64::INFINITY
    }
}

/// Unit tangent at the converged point `y_new` reached from `y` (previous tangent `t`), oriented by the
/// secant: unlike the old tangent, the secant still points forward after a sharp turn of the branch.
fn new_tangent(
    c: &mut Continuer,
    y: &[f64],
    y_new: &[f64],
    t: &[f64],
) -> Result<Vec<f64>, HbmError> {
    let (_, a) = c.eval(y_new, true)?;
    let sec: Vec<f64> = y_new.iter().zip(y.iter()).map(|(a, b)| a - b).collect();
    let sn = sec.iter().map(|v| v * v).sum::<f64>().sqrt();
    let orient: Vec<f64> = if sn > 0.0 {
        sec.iter().map(|v| v / sn).collect()
    } else {
        t.to_vec()
    };
    Ok(tangent(&a.expect("requested"), &orient).unwrap_or(orient))
}

fn corrector(
    c: &mut Continuer,
    yp: &[f64],
    t: &[f64],
    tol: f64,
    max_it: usize,
) -> Result<CorrectorOutcome, HbmError> {
    corrector_with(c, yp, Constraint::Plane(t), tol, max_it)
}

fn corrector_with(
    c: &mut Continuer,
    yp: &[f64],
    con: Constraint,
    tol: f64,
    max_it: usize,
) -> Result<CorrectorOutcome, HbmError> {
    let n = yp.len() - 1;
    let mut y = yp.to_vec();
    let aug = |r: &[f64], y: &[f64]| -> Vec<f64> {
        let mut v = r.to_vec();
        v.push(match con {
            Constraint::Plane(t) => t
                .iter()
                .zip(y.iter().zip(yp.iter()))
                .map(|(ti, (a, b))| ti * (a - b))
                .sum(),
            Constraint::Sphere(ctr, r) => {
                (y.iter()
                    .zip(ctr.iter())
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum::<f64>()
                    - r * r)
                    / (2.0 * r)
            }
            Constraint::Parameter => y[n] - yp[n],
        });
        v
    };
    let grad = |y: &[f64]| -> Vec<f64> {
        match con {
            Constraint::Plane(t) => t.to_vec(),
            Constraint::Sphere(ctr, r) => {
                y.iter().zip(ctr.iter()).map(|(a, b)| (a - b) / r).collect()
            }
            Constraint::Parameter => (0..=n).map(|k| if k == n { 1.0 } else { 0.0 }).collect(),
        }
    };
    // the first iteration needs the Jacobian at the predictor (unless it already satisfies the tolerance)
    let full = !matches!(con, Constraint::Parameter);
    let r = c.trial(&y, full)?;
    let mut ra = aug(&r, &y);
    let mut rn = inf_norm_scaled(&ra, 1.0);
    let mut last_step = 0.0;
    let mut last_damping = 1.0;
    let mut watchdog_used = false;
    let mut stalled = 0;
    for it in 0..=max_it {
        if rn <= tol {
            return Ok(Ok((y, it, rn)));
        }
        if it == max_it {
            break;
        }
        let step = if matches!(con, Constraint::Parameter) {
            // the constraint row is e_n with a zero residual: dy_n = 0 and J_u dx = -R
            let (_, a) = c.eval_x(&y)?;
            let neg: Vec<f64> = ra[..n].iter().map(|v| -v).collect();
            dense_solve(&a, &neg).map(|mut dx| {
                dx.push(0.0);
                dx
            })
        } else {
            let (_, a) = c.eval(&y, true)?;
            let a = a.expect("requested");
            let mut b = Mat::<f64>::zeros(n + 1, n + 1);
            for i in 0..n {
                for k in 0..=n {
                    b[(i, k)] = a[(i, k)];
                }
            }
            let gr = grad(&y);
            for k in 0..=n {
                b[(n, k)] = gr[k];
            }
            let neg: Vec<f64> = ra.iter().map(|v| -v).collect();
            dense_solve(&b, &neg)
        };
        let Some(dy) = step else {
            return Ok(Err(NewtonFailure {
                iterations: it,
                residual_norm: rn,
                last_step_norm: last_step,
                last_damping,
                reason: "singular extended Jacobian".into(),
            }));
        };
        let mut alpha = 1.0;
        let mut best: Option<Trial> = None;
        let m0 = two_norm_scaled(&ra, 1.0);
        loop {
            let yt: Vec<f64> = y
                .iter()
                .zip(dy.iter())
                .map(|(a, d)| a + alpha * d)
                .collect();
            let ev = if alpha == 1.0 {
                c.trial(&yt, full).map(|r| (r, true))
            } else {
                c.eval_near(&yt)
            };
            let (rt, exact) = match ev {
                Ok((r, exact)) => (aug(&r, &yt), exact),
                Err(_) => (vec![f64::INFINITY], true),
            };
            let mt = two_norm_scaled(&rt, 1.0);
            let mt = if mt.is_finite() { mt } else { f64::INFINITY };
            if best.as_ref().is_none_or(|b| mt < b.1) {
                best = Some((alpha, mt, yt, rt, exact));
            }
            // Watchdog: accept a full step that increases the merit at most every other iteration.
            // Next to a kink of a piecewise-linear contact law the full step lands on the other side,
            // where the next (exact) linearisation reaches the solution; damping would stall there.
            if WATCHDOG_IN_CORRECTOR
                && alpha == 1.0
                && mt < 10.0 * m0
                && !watchdog_used
                && mt > (1.0 - 1e-4) * m0
            {
                watchdog_used = true;
                break;
            }
            if mt <= (1.0 - 1e-4 * alpha) * m0 {
                watchdog_used = false;
                break;
            }
            if alpha * 0.5 < 1.0 / 1024.0 {
                break;
            }
            alpha *= 0.5;
        }
        let (al, bm, yb, rb, exact) = best.expect("one trial");
        // an approximate trial residual is replaced by the exact one (the iteration tests and solves with it)
        let (bm, rb) = if exact {
            (bm, rb)
        } else {
            match c.trial(&yb, full) {
                Ok(r) => {
                    let r = aug(&r, &yb);
                    let m = two_norm_scaled(&r, 1.0);
                    (if m.is_finite() { m } else { f64::INFINITY }, r)
                }
                Err(_) => (f64::INFINITY, vec![f64::INFINITY]),
            }
        };
        let bn = if bm.is_finite() {
            inf_norm_scaled(&rb, 1.0)
        } else {
            f64::INFINITY
        };
        if !bn.is_finite() {
            return Ok(Err(NewtonFailure {
                iterations: it + 1,
                residual_norm: rn,
                last_step_norm: last_step,
                last_damping,
                reason: "non-finite residual".into(),
            }));
        }
        last_step = dy.iter().fold(0.0f64, |m, d| m.max((al * d).abs()));
        last_damping = al;
        y = yb;
        ra = rb;
        rn = bn;
        if last_step < 1e-9 && rn <= 100.0 * tol {
            return Ok(Ok((y, it + 1, rn)));
        }
        stalled = if al <= STALL_DAMPING { stalled + 1 } else { 0 };
        if stalled >= STALL_ITERATIONS {
            return Ok(Err(NewtonFailure {
                iterations: it + 1,
                residual_norm: rn,
                last_step_norm: last_step,
                last_damping,
                reason: "stalled (line search at minimal damping)".into(),
            }));
        }
    }
    Ok(Err(NewtonFailure {
        iterations: max_it,
        residual_norm: rn,
        last_step_norm: last_step,
        last_damping,
        reason: "max iterations".into(),
    }))
}

/// A maximum of a response measure refined between branch points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RefinedPeak {
    pub omega: f64,
    pub lambda: f64,
    pub value: f64,
    pub coefficients: Vec<f64>,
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
    let par = settings.parameter;
    let mut c = Continuer {
        problem,
        par,
        fixed_omega: settings.omega.unwrap_or(0.0),
        fixed_lambda: settings.lambda,
        xs: 1.0,
        ps: settings.from.abs().max(settings.to.abs()).max(1e-300),
        rs: 1.0,
        fd: None,
        cached: None,
        near_trials: false,
    };
    let pval = |p: &BranchPoint| match par {
        Parameter::Frequency => p.omega,
        Parameter::Amplitude => p.lambda,
    };
    let pm = &branch.points[imax];
    let xm = problem.unknowns_from_coefficients(&pm.coefficients);
    let fdm = problem.frequency_data(pm.omega)?;
    let (xs0, rs0) = problem.scales(&fdm, pm.lambda);
    c.xs = xm.iter().fold(xs0, |m, v| m.max(v.abs()));
    c.rs = rs0;
    let to_y = |p: &BranchPoint, c: &Continuer| -> Vec<f64> {
        problem
            .unknowns_from_coefficients(&p.coefficients)
            .iter()
            .map(|v| v / c.xs)
            .chain(std::iter::once(pval(p) / c.ps))
            .collect()
    };
    let ya = to_y(&branch.points[ia], &c);
    let yb = to_y(&branch.points[ib], &c);
    let chord: Vec<f64> = ya.iter().zip(yb.iter()).map(|(a, b)| b - a).collect();
    let norm = chord.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-300);
    let dir: Vec<f64> = chord.iter().map(|v| v / norm).collect();
    let n = ya.len() - 1;
    let eval_at = |theta: f64, c: &mut Continuer| -> Result<(f64, Vec<f64>, f64, f64), HbmError> {
        let yt: Vec<f64> = ya
            .iter()
            .zip(chord.iter())
            .map(|(a, d)| a + theta * d)
            .collect();
        match corrector(c, &yt, &dir, settings.tolerance.max(1e-12), 40)? {
            Ok((y, _, _)) => {
                let p = y[n] * c.ps;
                let (omega, lambda) = c.omega_lambda(p);
                let x: Vec<f64> = y[..n].iter().map(|v| v * c.xs).collect();
                let fd = c.fd(omega)?;
                let coef = problem.recover(fd, &x, lambda);
                Ok((measure(&coef), coef, omega, lambda))
            }
            Err(failure) => Err(HbmError::NotConverged {
                omega: yt[n] * c.ps,
                failure,
            }),
        }
    };
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut lo, mut hi) = (0.0, 1.0);
    let mut t1 = hi - g * (hi - lo);
    let mut t2 = lo + g * (hi - lo);
    let mut f1 = eval_at(t1, &mut c)?;
    let mut f2 = eval_at(t2, &mut c)?;
    for _ in 0..60 {
        if hi - lo < 1e-9 {
            break;
        }
        if f1.0 > f2.0 {
            hi = t2;
            t2 = t1;
            f2 = f1;
            t1 = hi - g * (hi - lo);
            f1 = eval_at(t1, &mut c)?;
        } else {
            lo = t1;
            t1 = t2;
            f1 = f2;
            t2 = lo + g * (hi - lo);
            f2 = eval_at(t2, &mut c)?;
        }
    }
    let best = if f1.0 > f2.0 { f1 } else { f2 };
    Ok(RefinedPeak {
        omega: best.2,
        lambda: best.3,
        value: best.0,
        coefficients: best.1,
    })
}
