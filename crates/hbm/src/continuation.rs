//! Pseudo-arclength continuation of a solution curve R(X, lambda) = 0 of any extended residual
//! (Krack & Gross ch. 4.2; docs/hbm.md, "Continuation"): tangent predictor, corrector at fixed parameter where
//! the curve is smooth and far from a fold (local parametrisation) or else orthogonal to the tangent, step
//! adapted to the corrector's iteration count within bounds, folds from sign changes of the tangent's
//! parameter component. What is done with each converged point (recovery of the physical response,
//! stability, progress) is the caller's observer: this module knows nothing about harmonic balance.

use crate::error::{HbmError, NewtonFailure};
use crate::newton::{dense_solve, inf_norm_scaled, two_norm_scaled};
use faer::Mat;
use serde::{Deserialize, Serialize};

/// A residual R(X, lambda) in n unknowns X and one parameter lambda, with the derivatives the
/// continuation needs. Methods take `&mut self` so that an implementation can keep what depends on the
/// parameter alone (for harmonic balance: the factorised dynamic stiffness at one frequency) between calls.
pub trait ExtendedResidual {
    /// Number of unknowns n.
    fn n_unknowns(&self) -> usize;
    /// R(X, lambda) alone (line-search trials).
    fn residual(&mut self, x: &[f64], lambda: f64) -> Result<Vec<f64>, HbmError>;
    /// R and dR/dX (n x n) at fixed lambda.
    fn jacobian(&mut self, x: &[f64], lambda: f64) -> Result<(Vec<f64>, Mat<f64>), HbmError>;
    /// R, dR/dX (n x n) and dR/dlambda (n).
    fn extended_jacobian(
        &mut self,
        x: &[f64],
        lambda: f64,
    ) -> Result<ExtendedLinearisation, HbmError>;
    /// Solve R(X, lambda) = 0 at fixed lambda from `initial` (None: the implementation's own start).
    fn solve_at(&mut self, lambda: f64, initial: Option<&[f64]>) -> Result<FixedPoint, HbmError>;
    /// Scales of the unknowns and of the residual at lambda (the unknowns are scaled by the larger of
    /// this and the first point's largest unknown).
    fn scales(&mut self, lambda: f64) -> Result<(f64, f64), HbmError>;
    /// A cheaper approximation of R for a line-search trial, if the implementation has one (None: the
    /// exact residual is evaluated).
    fn residual_near(&mut self, _x: &[f64], _lambda: f64) -> Option<Vec<f64>> {
        None
    }
    /// False where R is only piecewise smooth around (X, lambda): the fixed-parameter corrector of
    /// [`Corrector::Auto`] is then not used.
    fn smooth_at(&mut self, _x: &[f64], _lambda: f64) -> Result<bool, HbmError> {
        Ok(true)
    }
}

/// R, dR/dX and dR/dlambda at one point.
pub type ExtendedLinearisation = (Vec<f64>, Mat<f64>, Vec<f64>);

/// What [`maximize_on_chord`] maximises: the value at a converged point (unknowns, parameter), with what
/// the caller keeps of the best point.
pub type ChordMeasure<'a, R, T> = dyn FnMut(&mut R, &[f64], f64) -> Result<(f64, T), HbmError> + 'a;

/// A solution of R(X, lambda) = 0 at fixed lambda.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedPoint {
    pub x: Vec<f64>,
    pub iterations: usize,
    pub residual_norm: f64,
}

/// The settings of the arclength continuation proper (the curve-independent part of the
/// `[continuation]` table).
#[derive(Debug, Clone, PartialEq)]
pub struct ArcSettings {
    /// Start and end value of the parameter (`from` may be larger than `to`).
    pub from: f64,
    pub to: f64,
    /// Initial arc-length step, in parameter units.
    pub step: f64,
    /// Step bounds; default step/1000 and 5 step.
    pub step_min: Option<f64>,
    pub step_max: Option<f64>,
    pub max_points: usize,
    /// Corrector iterations before the step is halved.
    pub max_corrector_iterations: usize,
    /// Corrector tolerance on the scaled residual.
    pub tolerance: f64,
    pub corrector: Corrector,
}

/// A converged point of the curve, as the observer sees it.
pub struct ArcPoint<'a> {
    /// Index of the point on the curve (0 for the first).
    pub index: usize,
    pub x: &'a [f64],
    pub lambda: f64,
    pub iterations: usize,
    pub residual_norm: f64,
    /// Arc-length step that led to this point (scaled units; 0 for the first point).
    pub step: f64,
    /// Parameter component of the unit tangent (scaled); its sign change marks a fold.
    pub tangent_parameter: f64,
    /// Where the tangent's parameter component changed sign since the previous point: the weight w of
    /// the linear interpolation previous + w (this - previous) of its zero (a fold in between).
    pub fold: Option<f64>,
}

/// How a continuation ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    pub termination: Termination,
    /// Points reached by the fixed-parameter corrector of [`Corrector::Auto`].
    pub fixed_parameter_steps: usize,
}

/// Weight w in [0, 1] of the zero of the tangent's parameter component between two points (linear
/// interpolation), if it changed sign: the fold is at previous + w (this - previous).
pub fn fold_weight(previous: f64, this: f64) -> Option<f64> {
    (previous * this < 0.0).then(|| previous / (previous - this))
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

struct Continuer<'a, R: ExtendedResidual + ?Sized> {
    r: &'a mut R,
    xs: f64,
    ps: f64,
    rs: f64,
    /// The last evaluation with a Jacobian that has not been used yet (see [`Continuer::trial`]).
    cached: Option<Cached>,
}

/// A scaled residual and Jacobian at scaled y: `a` is [J_u, J_p] (n x (n+1)) if `full`, else J_u.
struct Cached {
    y: Vec<f64>,
    r: Vec<f64>,
    a: Mat<f64>,
    full: bool,
}

impl<R: ExtendedResidual + ?Sized> Continuer<'_, R> {
    /// Unknowns and parameter at scaled y = [x/xs; p/ps].
    fn unscaled(&self, y: &[f64]) -> (Vec<f64>, f64) {
        let n = y.len() - 1;
        (y[..n].iter().map(|v| v * self.xs).collect(), y[n] * self.ps)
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
    /// now and kept, so that the residual and its derivatives at y are evaluated once. `full`: [J_u, J_p]
    /// for the plane and sphere correctors, else J_u alone (fixed parameter).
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

    /// Scaled residual for a line-search trial at scaled y, and whether it is exact
    /// ([`ExtendedResidual::residual_near`]).
    fn eval_near(&mut self, y: &[f64]) -> Result<(Vec<f64>, bool), HbmError> {
        let (x, p) = self.unscaled(y);
        if let Some(r) = self.r.residual_near(&x, p) {
            return Ok((r.iter().map(|v| v / self.rs).collect(), false));
        }
        Ok((self.eval(y, false)?.0, true))
    }

    fn eval_uncached(
        &mut self,
        y: &[f64],
        jac: bool,
    ) -> Result<(Vec<f64>, Option<Mat<f64>>), HbmError> {
        let n = y.len() - 1;
        let (x, p) = self.unscaled(y);
        let (xs, ps, rs) = (self.xs, self.ps, self.rs);
        if !jac {
            let r = self.r.residual(&x, p)?;
            return Ok((r.iter().map(|v| v / rs).collect(), None));
        }
        let (r, j, dp) = self.r.extended_jacobian(&x, p)?;
        let r: Vec<f64> = r.iter().map(|v| v / rs).collect();
        let mut a = Mat::<f64>::zeros(n, n + 1);
        for i in 0..n {
            for k in 0..n {
                a[(i, k)] = j[(i, k)] * xs / rs;
            }
            a[(i, n)] = dp[i] * ps / rs;
        }
        Ok((r, Some(a)))
    }

    /// True if the residual is smooth around scaled y ([`ExtendedResidual::smooth_at`]).
    fn smooth_at(&mut self, y: &[f64]) -> Result<bool, HbmError> {
        let (x, p) = self.unscaled(y);
        self.r.smooth_at(&x, p)
    }

    /// Scaled residual and Jacobian J_u (n x n) at scaled y with the parameter held fixed.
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
        let (x, p) = self.unscaled(y);
        let (xs, rs) = (self.xs, self.rs);
        let (r, j) = self.r.jacobian(&x, p)?;
        let r: Vec<f64> = r.iter().map(|v| v / rs).collect();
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

/// Continue the solution curve of `r` from `settings.from` to `settings.to`. The first point is
/// [`ExtendedResidual::solve_at`] from `initial`; `observer` sees every converged point and returns false
/// to stop (Termination::Cancelled). Fails only if the first point cannot be solved or the observer fails.
pub fn trace<R: ExtendedResidual + ?Sized>(
    r: &mut R,
    settings: &ArcSettings,
    initial: Option<&[f64]>,
    observer: &mut dyn FnMut(&mut R, &ArcPoint) -> Result<bool, HbmError>,
) -> Result<Trace, HbmError> {
    let first = r.solve_at(settings.from, initial)?;
    let (xs0, rs0) = r.scales(settings.from)?;
    let xmax = first.x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut c = Continuer {
        r,
        xs: xmax.max(xs0).max(1e-300),
        ps: settings.from.abs().max(settings.to.abs()).max(1e-300),
        rs: rs0,
        cached: None,
    };
    let dir = (settings.to - settings.from).signum();
    let ds0 = settings.step / c.ps;
    let ds_min = settings.step_min.unwrap_or(settings.step / 1000.0) / c.ps;
    let ds_max = settings.step_max.unwrap_or(settings.step * 5.0) / c.ps;
    let (lo, hi) = (
        settings.from.min(settings.to),
        settings.from.max(settings.to),
    );
    let span = hi - lo;

    let n = c.r.n_unknowns();
    let mut y: Vec<f64> = first
        .x
        .iter()
        .map(|v| v / c.xs)
        .chain(std::iter::once(settings.from / c.ps))
        .collect();
    let mut t_prev = vec![0.0; n + 1];
    t_prev[n] = dir;
    let (_, a0) = c.eval(&y, true)?;
    let mut t = tangent(&a0.expect("requested"), &t_prev).unwrap_or(t_prev.clone());

    let mut trace = Trace {
        termination: Termination::MaxPoints,
        fixed_parameter_steps: 0,
    };
    let points = std::cell::Cell::new(0usize);
    let last_tangent_parameter = std::cell::Cell::new(None::<f64>);
    // Hands a converged point to the observer; false if it cancels.
    let mut record = |c: &mut Continuer<R>,
                      y: &[f64],
                      iterations: usize,
                      residual_norm: f64,
                      step: f64,
                      tangent_parameter: f64|
     -> Result<bool, HbmError> {
        let (x, lambda) = c.unscaled(y);
        let point = ArcPoint {
            index: points.get(),
            x: &x,
            lambda,
            iterations,
            residual_norm,
            step,
            tangent_parameter,
            fold: last_tangent_parameter
                .get()
                .and_then(|tp| fold_weight(tp, tangent_parameter)),
        };
        let go_on = observer(c.r, &point)?;
        points.set(points.get() + 1);
        last_tangent_parameter.set(Some(tangent_parameter));
        Ok(go_on)
    };

    if !record(&mut c, &y, first.iterations, first.residual_norm, 0.0, t[n])? {
        trace.termination = Termination::Cancelled;
        return Ok(trace);
    }

    let mut ds = ds0;
    // curvature of the branch from the last step (none yet: the first step uses the plane corrector)
    let mut kappa = f64::INFINITY;
    while points.get() < settings.max_points {
        // predictor + corrector, halving the step on failure
        // The fixed-parameter corrector is for smooth branches: Rheinboldt's local parametrisation assumes
        // a smooth solution manifold, and where exact-penalty samples straddle the contact kink the
        // discretised branch has a kink per sample crossing; there the plane corrector's sampling (and its
        // step control through the kinks) is kept.
        let smooth_here = settings.corrector == Corrector::Auto && c.smooth_at(&y)?;
        let step = StepState {
            y: &y,
            t: &t,
            kappa,
            smooth_here,
        };
        let (y_new, iters, res, t_new) =
            match advance(&mut c, &step, &mut ds, ds_min, settings, &mut trace)? {
                Some(point) => point,
                None => break,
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
            let go_on = match c.r.solve_at(settings.to, Some(&x_int)) {
                Ok(sol) => {
                    let ye: Vec<f64> = sol
                        .x
                        .iter()
                        .map(|v| v / c.xs)
                        .chain(std::iter::once(settings.to / c.ps))
                        .collect();
                    record(&mut c, &ye, sol.iterations, sol.residual_norm, ds, t_new[n])?
                }
                Err(_) => record(&mut c, &y_new, iters, res, ds, t_new[n])?,
            };
            trace.termination = if go_on {
                Termination::ReachedEnd
            } else {
                Termination::Cancelled
            };
            break;
        }
        if !record(&mut c, &y_new, iters, res, ds, t_new[n])? {
            trace.termination = Termination::Cancelled;
            break;
        }
        if p_new < lo - 0.1 * span || p_new > hi + 0.1 * span {
            trace.termination = Termination::LeftRange { parameter: p_new };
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
    Ok(trace)
}

/// Where a step of the continuation starts: the point, its unit tangent, the curvature of the last step
/// and whether the residual is smooth there.
struct StepState<'a> {
    y: &'a [f64],
    t: &'a [f64],
    kappa: f64,
    smooth_here: bool,
}

/// A converged step: scaled point, corrector iterations, residual norm, unit tangent.
type Step = (Vec<f64>, usize, f64, Vec<f64>);

/// One predictor-corrector step from `s` with step `ds` (scaled), halved on failure down to `ds_min`:
/// the fixed-parameter corrector where [`Corrector::Auto`] allows it, else the plane, then the sphere.
/// Returns the new point, corrector iterations, residual norm and tangent, or None with
/// `trace.termination` set when the step cannot be made smaller.
fn advance<R: ExtendedResidual + ?Sized>(
    c: &mut Continuer<R>,
    s: &StepState,
    ds: &mut f64,
    ds_min: f64,
    settings: &ArcSettings,
    trace: &mut Trace,
) -> Result<Option<Step>, HbmError> {
    let (y, t, kappa, smooth_here) = (s.y, s.t, s.kappa, s.smooth_here);
    let n = y.len() - 1;
    let tol = settings.tolerance;
    loop {
        let yp: Vec<f64> = y.iter().zip(t.iter()).map(|(a, b)| a + *ds * b).collect();
        if settings.corrector == Corrector::Auto && fold_far_ahead(t, kappa, *ds) && smooth_here {
            let out = corrector_with(
                c,
                &yp,
                Constraint::Parameter,
                tol,
                settings.max_corrector_iterations.min(LOCAL_MAX_ITERATIONS),
            );
            if let Ok(Ok((yc, it, rn))) = out {
                if consistent_with_step(y, &yc, t, *ds) && c.smooth_at(&yc)? {
                    let tc = new_tangent(c, y, &yc, t)?;
                    if same_piece(t, &tc) {
                        trace.fixed_parameter_steps += 1;
                        return Ok(Some((yc, it, rn, tc)));
                    }
                }
            }
        }
        let mut out = corrector(c, &yp, t, tol, settings.max_corrector_iterations);
        if !matches!(out, Ok(Ok(_))) {
            out = corrector_with(
                c,
                &yp,
                Constraint::Sphere(y, *ds),
                tol,
                settings.max_corrector_iterations,
            );
        }
        match out {
            Ok(Ok((yc, it, rn))) => {
                let tc = new_tangent(c, y, &yc, t)?;
                return Ok(Some((yc, it, rn, tc)));
            }
            Ok(Err(failure)) => {
                if *ds <= ds_min * (1.0 + 1e-12) {
                    trace.termination = Termination::StepTooSmall {
                        parameter: yp[n] * c.ps,
                        step: *ds * c.ps,
                        failure,
                    };
                    return Ok(None);
                }
                *ds = (*ds * 0.5).max(ds_min);
            }
            Err(e) => {
                if *ds <= ds_min * (1.0 + 1e-12) {
                    trace.termination = Termination::LinearFailure {
                        parameter: yp[n] * c.ps,
                        message: e.to_string(),
                    };
                    return Ok(None);
                }
                *ds = (*ds * 0.5).max(ds_min);
            }
        }
    }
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
fn new_tangent<R: ExtendedResidual + ?Sized>(
    c: &mut Continuer<R>,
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

fn corrector<R: ExtendedResidual + ?Sized>(
    c: &mut Continuer<R>,
    yp: &[f64],
    t: &[f64],
    tol: f64,
    max_it: usize,
) -> Result<CorrectorOutcome, HbmError> {
    corrector_with(c, yp, Constraint::Plane(t), tol, max_it)
}

fn corrector_with<R: ExtendedResidual + ?Sized>(
    c: &mut Continuer<R>,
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

/// Scales of a curve: unknowns, parameter and residual (y = [x/xs; p/ps], R/rs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveScales {
    pub xs: f64,
    pub ps: f64,
    pub rs: f64,
}

/// Maximise `measure` along the curve between the points `a` and `b` (unknowns, parameter): golden-section
/// search over the chord, each trial projected onto the curve by Newton on the hyperplane orthogonal to
/// the chord (the corrector of the continuation). `measure` gets a converged point (unknowns, parameter)
/// and returns the value to maximise with what the caller wants back of the best point.
pub fn maximize_on_chord<R: ExtendedResidual + ?Sized, T>(
    r: &mut R,
    a: (&[f64], f64),
    b: (&[f64], f64),
    scales: CurveScales,
    tolerance: f64,
    measure: &mut ChordMeasure<R, T>,
) -> Result<(f64, T), HbmError> {
    let mut c = Continuer {
        r,
        xs: scales.xs,
        ps: scales.ps,
        rs: scales.rs,
        cached: None,
    };
    let to_y = |(x, p): (&[f64], f64), c: &Continuer<R>| -> Vec<f64> {
        x.iter()
            .map(|v| v / c.xs)
            .chain(std::iter::once(p / c.ps))
            .collect()
    };
    let ya = to_y(a, &c);
    let yb = to_y(b, &c);
    let chord: Vec<f64> = ya.iter().zip(yb.iter()).map(|(a, b)| b - a).collect();
    let norm = chord.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-300);
    let dir: Vec<f64> = chord.iter().map(|v| v / norm).collect();
    let n = ya.len() - 1;
    let mut eval_at = |theta: f64, c: &mut Continuer<R>| -> Result<(f64, T), HbmError> {
        let yt: Vec<f64> = ya
            .iter()
            .zip(chord.iter())
            .map(|(a, d)| a + theta * d)
            .collect();
        match corrector(c, &yt, &dir, tolerance, 40)? {
            Ok((y, _, _)) => {
                let (x, p) = c.unscaled(&y);
                measure(c.r, &x, p)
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
    Ok(if f1.0 > f2.0 { f1 } else { f2 })
}
