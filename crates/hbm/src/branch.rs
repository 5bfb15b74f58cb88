//! A branch of periodic solutions as it is stored and printed: the `[continuation]` table, the points
//! with their physical response, folds and stability changes, and the filter that keeps the folds where
//! the branch really turns back.

use crate::continuation::{ArcSettings, Corrector, Termination};
use crate::error::HbmError;
use crate::problem::{HbmProblem, HbmSettings};
use crate::profile::Timings;
use crate::reduced::{BasisInfo, StabilityMethod};
use crate::stability::Bifurcation;
use serde::{Deserialize, Serialize};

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
    /// The settings of the arclength continuation proper.
    pub fn arc(&self) -> ArcSettings {
        ArcSettings {
            from: self.from,
            to: self.to,
            step: self.step,
            step_min: self.step_min,
            step_max: self.step_max,
            max_points: self.max_points,
            max_corrector_iterations: self.max_corrector_iterations,
            tolerance: self.tolerance,
            corrector: self.corrector,
        }
    }

    /// (omega, lambda) at the value p of the continuation parameter.
    pub fn omega_lambda(&self, p: f64) -> (f64, f64) {
        match self.parameter {
            Parameter::Frequency => (p, self.lambda),
            Parameter::Amplitude => (self.omega.unwrap_or(0.0), p),
        }
    }

    /// The value of the continuation parameter at (omega, lambda).
    pub fn parameter_of(&self, omega: f64, lambda: f64) -> f64 {
        match self.parameter {
            Parameter::Frequency => omega,
            Parameter::Amplitude => lambda,
        }
    }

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

/// Keeps the turning points where the branch really goes back. With `fold_resolution` = 0 every sign
/// change of the tangent's parameter component stays a fold. Otherwise the folds are the turning points of
/// the converged points' parameter sequence under a hysteresis of `fold_resolution` (a zig-zag filter: a
/// running extremum becomes a fold once the parameter has retreated from it by more than the resolution).
/// The points, not the tangents, decide: next to a kink of a piecewise-smooth branch the tangent's
/// parameter component can change sign while the points keep advancing. Each fold is the tangent-based
/// (interpolated) one next to the extremum where there is one, else the extremal point itself.
pub(crate) fn keep_significant_folds(branch: &mut Branch) {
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

/// A maximum of a response measure refined between branch points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RefinedPeak {
    pub omega: f64,
    pub lambda: f64,
    pub value: f64,
    pub coefficients: Vec<f64>,
}
