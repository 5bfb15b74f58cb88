//! The harmonic balance problem: residual and analytic Jacobian in the condensed and the full
//! (uncondensed) formulation, recovery of all DOFs, reactions at imposed DOFs, and the fixed-frequency solve.
//!
//! Real unknowns are ordered harmonic-major as in NLvib: `[X0 (m); Xc1 (m); Xs1 (m); ...; XcH; XsH]` where m
//! is the number of coordinates (DOFs in the full form, nonlinear elements in the condensed form); block b
//! is 0 for the mean, 2k-1 for cos k tau and 2k for sin k tau. Complex harmonic X_k = Xc_k - i Xs_k.

use crate::elements::NonlinearElement;
use crate::error::HbmError;
use crate::fourier::{default_samples, FourierBasis};
use crate::linear::{HarmonicFactor, LinearPart, LinearSolver};
use crate::newton::{self, NewtonReport, NewtonSettings};
use crate::profile::{Part, Timer};
use faer::Mat;
use num_complex::Complex64 as C64;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Which equations Newton solves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Formulation {
    /// Harmonics of the element coordinates g_e only (receptance per harmonic; hbm-notes "Condensation").
    #[default]
    Condensed,
    /// All free DOFs (dense Jacobian; for cross-checks and small systems).
    Full,
}

/// Harmonic balance settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HbmSettings {
    pub harmonics: usize,
    pub samples: usize,
    pub formulation: Formulation,
    pub newton: NewtonSettings,
}

impl HbmSettings {
    pub fn new(harmonics: usize) -> Self {
        Self {
            harmonics,
            samples: default_samples(harmonics),
            formulation: Formulation::Condensed,
            newton: NewtonSettings::default(),
        }
    }
}

/// Harmonic excitation. Complex amplitudes F_k = Fc_k - i Fs_k, so f(t) = Re(sum F_k e^{i k w t}).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Excitation {
    /// (harmonic k, force amplitudes over all n DOFs). k = 0 is the static load (gravity, pretension).
    pub force: Vec<(usize, Vec<C64>)>,
    /// DOFs (0-based) with imposed displacement (one-way mode, thesis eq. 5.4).
    pub imposed_dofs: Vec<usize>,
    /// (harmonic k, displacement amplitudes over `imposed_dofs`).
    pub imposed: Vec<(usize, Vec<C64>)>,
}

/// An excitation that changes with the excitation frequency: the wave load on a hull (the diffraction
/// force depends on omega), or the deck motion a hull imposes on its cargo. The imposed DOFs are fixed when
/// the problem is built; every evaluation returns values over exactly those DOFs.
pub trait ExcitationSource: Send + Sync {
    /// The excitation at `omega` (lambda = 1).
    fn excitation(&self, omega: f64) -> Result<Excitation, HbmError>;
}

/// The excitation split onto free and imposed DOFs, per harmonic 0..=H.
#[derive(Debug, Clone, PartialEq)]
pub struct ExcitationHarmonics {
    /// Forces on the free DOFs, on the imposed DOFs, and the imposed displacements.
    pub fc: Vec<Vec<C64>>,
    pub fo: Vec<Vec<C64>>,
    pub qo: Vec<Vec<C64>>,
}

impl ExcitationHarmonics {
    fn zeros(h: usize, nc: usize, no: usize) -> Self {
        Self {
            fc: vec![vec![czero(); nc]; h + 1],
            fo: vec![vec![czero(); no]; h + 1],
            qo: vec![vec![czero(); no]; h + 1],
        }
    }

    /// (a - b) / d, harmonic by harmonic.
    fn difference(a: &Self, b: &Self, d: f64) -> Self {
        let diff = |x: &[Vec<C64>], y: &[Vec<C64>]| -> Vec<Vec<C64>> {
            x.iter()
                .zip(y)
                .map(|(u, v)| u.iter().zip(v).map(|(p, q)| (p - q) / d).collect())
                .collect()
        };
        Self {
            fc: diff(&a.fc, &b.fc),
            fo: diff(&a.fo, &b.fo),
            qo: diff(&a.qo, &b.qo),
        }
    }
}

/// Where the excitation comes from.
#[derive(Clone)]
enum ExcitationKind {
    Fixed(Arc<ExcitationHarmonics>),
    /// Evaluated at every frequency; its omega derivative by central differences (relative step
    /// [`SOURCE_STEP`]), since the sources interpolate tabulated hydrodynamic data.
    Varying(Arc<dyn ExcitationSource>),
}

/// Relative frequency step of the central difference d(excitation)/d(omega) of a varying source.
const SOURCE_STEP: f64 = 1e-6;

/// Real block forms of Z^cc and dZ^cc/domega per harmonic.
type RealBlocks = (Vec<Mat<f64>>, Vec<Mat<f64>>);

/// Everything that depends on the frequency only: factorisations, receptances, linear responses. A
/// continuation refills one instance at every new frequency ([`HbmProblem::refresh_frequency_data`]), so
/// its buffers are allocated once per branch.
pub struct FrequencyData {
    pub omega: f64,
    /// The excitation at omega, and its omega derivative for a varying source (None: constant).
    ex: Arc<ExcitationHarmonics>,
    dex: Option<ExcitationHarmonics>,
    factors: Vec<HarmonicFactor>,
    /// Y_k = (Z_k^cc)^{-1} W_c (nc x ne)
    y: Vec<Mat<C64>>,
    /// H_k = W_c^T Y_k (ne x ne)
    h: Vec<Mat<C64>>,
    /// dH_k/domega for the harmonics whose Z is not complex symmetric (empty matrix otherwise: there
    /// dH F = -Y^T Z' (Y F) is formed per evaluation, see [`HbmProblem::eval_condensed`]).
    dh: Vec<Mat<C64>>,
    /// True once dH (or its symmetric shortcut) and dg_ex are there.
    derivatives: bool,
    /// q_ex,k = Z^-1 (F_c,k - Z^co Q^o_k) and its omega derivative (unit amplitude scale)
    qex: Vec<Vec<C64>>,
    /// g_ex,k = W_c^T q_ex,k + W_o^T Q^o_k and its omega derivative
    gex: Vec<Vec<C64>>,
    dgex: Vec<Vec<C64>>,
    /// Real block form of Z^cc (and derivative) per harmonic, built on demand for the full formulation.
    zreal: Option<RealBlocks>,
    /// Right-hand sides of the solves (nc x (ne + 1)), kept for the next refill.
    rhs: Mat<C64>,
}

/// AFT result for one element.
pub struct ElementAft {
    /// Force coefficients (2H+1).
    pub force: Vec<f64>,
    /// dF/dG including the velocity term, row-major (2H+1)^2; empty when not requested.
    pub jac: Vec<f64>,
    /// dF/dGdot (velocity part alone, for Hill's method), row-major; empty if not requested or not velocity
    /// dependent.
    pub jac_velocity: Vec<f64>,
    /// dF/domega at fixed coefficients (through the velocity).
    pub domega: Vec<f64>,
}

/// Residual of a formulation with its derivatives.
pub struct Evaluation {
    pub residual: Vec<f64>,
    pub jacobian: Option<Mat<f64>>,
    pub d_omega: Option<Vec<f64>>,
    pub d_lambda: Option<Vec<f64>>,
}

/// A converged periodic solution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    pub omega: f64,
    /// Excitation amplitude scale (1 = the excitation as given; it multiplies harmonics k >= 1).
    pub lambda: f64,
    /// Coefficients of all n DOFs (free and imposed), harmonic-major, length n (2H+1).
    pub coefficients: Vec<f64>,
    /// Unknowns of the formulation that was solved.
    pub unknowns: Vec<f64>,
    pub newton: NewtonReport,
}

/// Harmonic balance problem: linear part, nonlinear elements, excitation, settings.
pub struct HbmProblem {
    linear: Arc<dyn LinearPart>,
    solver: LinearSolver,
    basis: FourierBasis,
    elements: Vec<NonlinearElement>,
    /// W restricted to free / imposed DOFs, sparse (local index, weight)
    wc: Vec<Vec<(usize, f64)>>,
    wo: Vec<Vec<(usize, f64)>>,
    /// local index of every DOF: (imposed, index among the free or the imposed DOFs)
    local: Vec<(bool, usize)>,
    excitation: ExcitationKind,
    settings: HbmSettings,
}

/// Per-thread AFT work arrays (samples of g, g', f, df/dg, df/dg' and a spectrum), reused by every
/// [`HbmProblem::element_aft`] call instead of being allocated per Newton iteration.
#[derive(Default)]
struct AftWork {
    gs: Vec<f64>,
    vs: Vec<f64>,
    gd: Vec<f64>,
    fs: Vec<f64>,
    dg: Vec<f64>,
    dv: Vec<f64>,
    spec: Vec<C64>,
    sf: Vec<C64>,
}

thread_local! {
    static AFT_WORK: std::cell::RefCell<AftWork> = std::cell::RefCell::new(AftWork::default());
}

fn czero() -> C64 {
    C64::new(0.0, 0.0)
}

/// Environment variable with the memory limit, in GB, of one harmonic balance problem.
pub const MAX_MEMORY_VAR: &str = "SHIPCARGO_MAX_MEMORY_GB";

/// Default memory limit of one problem, GB: half of a 24 GB machine.
pub const DEFAULT_MAX_MEMORY_GB: f64 = 12.0;

/// Most AFT samples per period (a typo such as samples = 1e9 must not allocate gigabytes of FFT buffers).
pub const MAX_SAMPLES: usize = 1 << 22;

fn max_memory_bytes() -> f64 {
    std::env::var(MAX_MEMORY_VAR)
        .ok()
        .and_then(|v| v.trim().parse::<f64>().ok())
        .filter(|v| v.is_finite() && *v > 0.0)
        .unwrap_or(DEFAULT_MAX_MEMORY_GB)
        * 1e9
}

/// Memory estimate of a problem before anything is allocated: per harmonic the factorisation (a few times
/// the pattern's entries, complex) and the receptances Y_k, H_k and their derivatives; the dense Newton
/// Jacobian of the formulation (and of the full one for dense Hill stability, not counted here).
fn check_size(
    settings: &HbmSettings,
    free: usize,
    elements: usize,
    nnz: usize,
) -> Result<(), HbmError> {
    if settings.samples > MAX_SAMPLES {
        return Err(HbmError::input(
            "hbm.samples",
            format!(
                "{} samples per period exceed the limit {MAX_SAMPLES}",
                settings.samples
            ),
        ));
    }
    let h = settings.harmonics as f64;
    let (nc, ne) = (free as f64, elements as f64);
    let per_harmonic = 16.0 * (8.0 * nnz as f64 + 2.0 * nc * (ne + 1.0) + 2.0 * ne * ne);
    let unknowns = (2.0 * h + 1.0)
        * match settings.formulation {
            Formulation::Condensed => ne,
            Formulation::Full => nc,
        };
    let bytes = (h + 1.0) * per_harmonic + 8.0 * unknowns * unknowns;
    let limit = max_memory_bytes();
    if bytes > limit {
        return Err(HbmError::input(
            "hbm.harmonics",
            format!(
                "{} harmonics with {free} free DOFs and {elements} nonlinear elements ({:?} formulation, {:.1e} \
                 unknowns) need about {:.1} GB; the limit is {:.1} GB (set {MAX_MEMORY_VAR} to raise it)",
                settings.harmonics,
                settings.formulation,
                unknowns,
                bytes / 1e9,
                limit / 1e9
            ),
        ));
    }
    Ok(())
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl HbmProblem {
    pub fn new(
        linear: Arc<dyn LinearPart>,
        elements: Vec<NonlinearElement>,
        excitation: &Excitation,
        settings: HbmSettings,
    ) -> Result<Self, HbmError> {
        let mut p = Self::build(linear, elements, &excitation.imposed_dofs, settings)?;
        let ex = p.split_excitation(excitation, "excitation")?;
        p.excitation = ExcitationKind::Fixed(Arc::new(ex));
        Ok(p)
    }

    /// A problem whose excitation depends on the frequency (evaluated by `source` at every omega), with
    /// displacements imposed at `imposed_dofs`. The source is evaluated once at `omega_check` to check its
    /// sizes.
    pub fn with_source(
        linear: Arc<dyn LinearPart>,
        elements: Vec<NonlinearElement>,
        imposed_dofs: &[usize],
        source: Arc<dyn ExcitationSource>,
        omega_check: f64,
        settings: HbmSettings,
    ) -> Result<Self, HbmError> {
        let mut p = Self::build(linear, elements, imposed_dofs, settings)?;
        p.excitation = ExcitationKind::Varying(source);
        p.excitation_at(omega_check)?;
        Ok(p)
    }

    fn build(
        linear: Arc<dyn LinearPart>,
        elements: Vec<NonlinearElement>,
        imposed_dofs: &[usize],
        settings: HbmSettings,
    ) -> Result<Self, HbmError> {
        let n = linear.n_dof();
        if settings.harmonics == 0 {
            return Err(HbmError::input("hbm.harmonics", "must be at least 1"));
        }
        check_size(
            &settings,
            n.saturating_sub(imposed_dofs.len()),
            elements.len(),
            linear.pattern().row_idx().len(),
        )?;
        let basis = FourierBasis::new(settings.harmonics, settings.samples)?;
        let mut imposed = imposed_dofs.to_vec();
        imposed.sort_unstable();
        let solver = LinearSolver::new(linear.as_ref(), &imposed)?;
        let mut local = vec![(false, 0usize); n];
        for (l, &i) in solver.free().iter().enumerate() {
            local[i] = (false, l);
        }
        for (l, &i) in solver.imposed().iter().enumerate() {
            local[i] = (true, l);
        }
        let (mut wc, mut wo) = (Vec::new(), Vec::new());
        for (e, el) in elements.iter().enumerate() {
            if el.direction.len() != n {
                return Err(HbmError::input(
                    format!("nonlinear[{e}].direction"),
                    format!("has {} entries, expected {n}", el.direction.len()),
                ));
            }
            if el.direction.iter().all(|&w| w == 0.0) || el.direction.iter().any(|w| !w.is_finite())
            {
                return Err(HbmError::input(
                    format!("nonlinear[{e}].direction"),
                    "must be finite and not all zero",
                ));
            }
            let (mut c, mut o) = (Vec::new(), Vec::new());
            for (i, &w) in el.direction.iter().enumerate() {
                if w != 0.0 {
                    let (imp, l) = local[i];
                    if imp {
                        o.push((l, w))
                    } else {
                        c.push((l, w))
                    }
                }
            }
            if c.is_empty() {
                return Err(HbmError::input(
                    format!("nonlinear[{e}].direction"),
                    "acts only on imposed DOFs (its force would be a known load)",
                ));
            }
            wc.push(c);
            wo.push(o);
        }
        let ex = ExcitationHarmonics::zeros(
            settings.harmonics,
            solver.free().len(),
            solver.imposed().len(),
        );
        Ok(Self {
            linear,
            solver,
            basis,
            elements,
            wc,
            wo,
            local,
            excitation: ExcitationKind::Fixed(Arc::new(ex)),
            settings,
        })
    }

    /// Split an excitation over all DOFs onto the free and imposed DOFs (`field` names it in errors).
    fn split_excitation(
        &self,
        excitation: &Excitation,
        field: &str,
    ) -> Result<ExcitationHarmonics, HbmError> {
        let n = self.n_dof();
        let h = self.settings.harmonics;
        let mut imposed = excitation.imposed_dofs.clone();
        imposed.sort_unstable();
        if imposed != self.solver.imposed() {
            return Err(HbmError::input(
                format!("{field}.imposed_dofs"),
                format!(
                    "{:?} differ from the problem's imposed DOFs {:?}",
                    imposed,
                    self.solver.imposed()
                ),
            ));
        }
        let mut ex = ExcitationHarmonics::zeros(h, self.n_free(), imposed.len());
        for (k, f) in &excitation.force {
            if *k > h {
                return Err(HbmError::input(
                    field,
                    format!("force harmonic {k} exceeds hbm.harmonics = {h}"),
                ));
            }
            if f.len() != n {
                return Err(HbmError::input(
                    field,
                    format!(
                        "force of harmonic {k} has {} entries, expected {n}",
                        f.len()
                    ),
                ));
            }
            for (i, v) in f.iter().enumerate() {
                if !(v.re.is_finite() && v.im.is_finite()) {
                    return Err(HbmError::input(
                        field,
                        format!("force of harmonic {k} at DOF {i} is not finite ({v})"),
                    ));
                }
                let (imp, l) = self.local[i];
                if imp {
                    ex.fo[*k][l] += v
                } else {
                    ex.fc[*k][l] += v
                }
            }
        }
        for (k, q) in &excitation.imposed {
            if *k > h {
                return Err(HbmError::input(
                    format!("{field}.imposed"),
                    format!("harmonic {k} exceeds hbm.harmonics = {h}"),
                ));
            }
            if q.len() != excitation.imposed_dofs.len() {
                return Err(HbmError::input(
                    format!("{field}.imposed"),
                    format!(
                        "harmonic {k} has {} values for {} imposed DOFs",
                        q.len(),
                        imposed.len()
                    ),
                ));
            }
            for (v, &dof) in q.iter().zip(excitation.imposed_dofs.iter()) {
                if !(v.re.is_finite() && v.im.is_finite()) {
                    return Err(HbmError::input(
                        format!("{field}.imposed"),
                        format!("harmonic {k} at DOF {dof} is not finite ({v})"),
                    ));
                }
                ex.qo[*k][self.local[dof].1] += v;
            }
        }
        Ok(ex)
    }

    /// The excitation at `omega` (lambda = 1), split onto free and imposed DOFs.
    pub fn excitation_at(&self, omega: f64) -> Result<Arc<ExcitationHarmonics>, HbmError> {
        match &self.excitation {
            ExcitationKind::Fixed(ex) => Ok(ex.clone()),
            ExcitationKind::Varying(src) => {
                let e = src.excitation(omega)?;
                Ok(Arc::new(self.split_excitation(&e, "excitation source")?))
            }
        }
    }

    /// True if the excitation depends on the frequency.
    pub fn varying_excitation(&self) -> bool {
        matches!(self.excitation, ExcitationKind::Varying(_))
    }

    pub fn n_dof(&self) -> usize {
        self.solver.n_dof()
    }
    pub fn n_free(&self) -> usize {
        self.solver.free().len()
    }
    pub fn n_elements(&self) -> usize {
        self.elements.len()
    }
    pub fn harmonics(&self) -> usize {
        self.settings.harmonics
    }
    pub fn basis(&self) -> &FourierBasis {
        &self.basis
    }
    pub fn settings(&self) -> &HbmSettings {
        &self.settings
    }
    pub fn elements(&self) -> &[NonlinearElement] {
        &self.elements
    }
    pub fn linear(&self) -> &dyn LinearPart {
        self.linear.as_ref()
    }
    pub fn linear_solver(&self) -> &LinearSolver {
        &self.solver
    }
    /// Number of real unknowns of the configured formulation.
    pub fn n_unknowns(&self) -> usize {
        self.n_unknowns_of(self.settings.formulation)
    }
    pub fn n_unknowns_of(&self, f: Formulation) -> usize {
        let m = match f {
            Formulation::Condensed => self.elements.len(),
            Formulation::Full => self.n_free(),
        };
        m * self.basis.n_coef()
    }

    fn lam_k(k: usize, lambda: f64) -> f64 {
        if k == 0 {
            1.0
        } else {
            lambda
        }
    }

    /// Factorise every harmonic at `omega` and compute receptances and linear responses.
    pub fn frequency_data(&self, omega: f64) -> Result<FrequencyData, HbmError> {
        self.frequency_data_with(omega, true)
    }

    /// Frequency data, with the omega derivatives (dH/dw, dg_ex/dw) only if `derivatives`; residual-only
    /// evaluations (line-search trials of the corrector) do not need them. See [`Self::ensure_derivatives`].
    pub(crate) fn frequency_data_with(
        &self,
        omega: f64,
        derivatives: bool,
    ) -> Result<FrequencyData, HbmError> {
        let mut fd = FrequencyData {
            omega: f64::NAN,
            ex: Arc::new(ExcitationHarmonics::zeros(0, 0, 0)),
            dex: None,
            factors: Vec::new(),
            y: Vec::new(),
            h: Vec::new(),
            dh: Vec::new(),
            derivatives: false,
            qex: Vec::new(),
            gex: Vec::new(),
            dgex: Vec::new(),
            zreal: None,
            rhs: Mat::new(),
        };
        self.refresh_frequency_data(&mut fd, omega, derivatives)?;
        Ok(fd)
    }

    /// Recompute `fd` (of this problem) at `omega` in place, reusing its buffers. On error `fd` is left
    /// invalid (omega NaN), so that no stale data are used.
    pub fn refresh_frequency_data(
        &self,
        fd: &mut FrequencyData,
        omega: f64,
        derivatives: bool,
    ) -> Result<(), HbmError> {
        if !omega.is_finite() || omega <= 0.0 {
            return Err(HbmError::input(
                "omega",
                format!("must be positive and finite, got {omega}"),
            ));
        }
        let _t = Timer::start(Part::FrequencyData);
        fd.omega = f64::NAN;
        fd.derivatives = false;
        fd.dex = None;
        fd.zreal = None;
        let (nc, ne) = (self.n_free(), self.elements.len());
        let h = self.settings.harmonics;
        let ex = self.excitation_at(omega)?;
        fd.ex = ex.clone();
        fd.factors.truncate(h + 1);
        fd.y.resize_with(h + 1, || Mat::zeros(nc, ne));
        fd.h.resize_with(h + 1, || Mat::zeros(ne, ne));
        fd.qex.resize_with(h + 1, || vec![czero(); nc]);
        fd.gex.resize_with(h + 1, || vec![czero(); ne]);
        if fd.rhs.nrows() != nc || fd.rhs.ncols() != ne + 1 {
            fd.rhs = Mat::zeros(nc, ne + 1);
        }
        for k in 0..=h {
            if k < fd.factors.len() {
                self.solver
                    .refactor(self.linear.as_ref(), k, omega, &mut fd.factors[k])?;
            } else {
                fd.factors
                    .push(self.solver.factor(self.linear.as_ref(), k, omega)?);
            }
            let f = &fd.factors[k];
            // columns: W_c of every element, then the excitation b_k = F_c - Z^co Q^o
            let rhs = &mut fd.rhs;
            {
                let b = rhs.col_as_slice_mut(ne);
                b.fill(czero());
                self.solver.apply_co(f, false, &ex.qo[k], b);
                for (bi, fi) in b.iter_mut().zip(&ex.fc[k]) {
                    *bi = fi - *bi;
                }
            }
            let (yk, qk) = (&mut fd.y[k], &mut fd.qex[k]);
            if !self
                .solver
                .solve_sparse_columns(f, &self.wc, rhs.col_as_slice(ne), yk, qk)?
            {
                for e in 0..ne {
                    rhs.col_as_slice_mut(e).fill(czero());
                    for &(i, v) in &self.wc[e] {
                        rhs[(i, e)] = C64::new(v, 0.0);
                    }
                }
                self.solver.solve(f, rhs)?;
                qk.copy_from_slice(rhs.col_as_slice(ne));
                for e in 0..ne {
                    yk.col_as_slice_mut(e).copy_from_slice(rhs.col_as_slice(e));
                }
            }
            let (hk, g) = (&mut fd.h[k], &mut fd.gex[k]);
            hk.fill(czero());
            g.fill(czero());
            for (r, w) in self.wc.iter().enumerate() {
                for &(i, v) in w {
                    for c in 0..ne {
                        hk[(r, c)] += yk[(i, c)] * v;
                    }
                    g[r] += qk[i] * v;
                }
                for &(i, v) in &self.wo[r] {
                    g[r] += ex.qo[k][i] * v;
                }
            }
        }
        fd.omega = omega;
        drop(_t);
        if derivatives {
            self.ensure_derivatives(fd)?;
        }
        Ok(())
    }

    /// Adds dH_k/dw and dg_ex,k/dw to frequency data made without them:
    /// d(Z^-1 x) = Z^-1 (dx - Z' Z^-1 x), with dx = dF^c - Z'^co Q^o - Z^co dQ^o for the excitation
    /// column and dg_ex = W_c^T dq_ex + W_o^T dQ^o (dF, dQ zero unless the excitation varies with omega).
    /// With a complex-symmetric Z (symmetric M, D, K), dH = -W^T Z^-1 Z' Z^-1 W = -Y^T (Z' Y) is not
    /// formed: its product with the force harmonics is three matrix-vector products per evaluation
    /// (2 n_e n_c + nnz), while forming it costs n_e^2 n_c per frequency (the 1000-DOF chain with 12
    /// contacts: 144 000 complex products per harmonic).
    pub(crate) fn ensure_derivatives(&self, fd: &mut FrequencyData) -> Result<(), HbmError> {
        if fd.derivatives {
            return Ok(());
        }
        let _t = Timer::start(Part::FrequencyData);
        if let ExcitationKind::Varying(_) = self.excitation {
            let d = SOURCE_STEP * fd.omega;
            let up = self.excitation_at(fd.omega + d)?;
            let down = self.excitation_at(fd.omega - d)?;
            fd.dex = Some(ExcitationHarmonics::difference(&up, &down, 2.0 * d));
        }
        let ex = fd.ex.clone();
        let (nc, ne) = (self.n_free(), self.elements.len());
        let mut xbuf = vec![czero(); nc];
        let mut ybuf = vec![czero(); nc];
        let nh = fd.factors.len();
        fd.dh.resize_with(nh, Mat::new);
        fd.dgex.resize_with(nh, Vec::new);
        for (k, f) in fd.factors.iter().enumerate() {
            // Symmetric: only the excitation column is solved (dH is applied per evaluation).
            let symmetric = f.symmetric();
            let first = if symmetric { ne } else { 0 };
            let drhs = &mut fd.rhs;
            for col in first..=ne {
                for i in 0..nc {
                    xbuf[i] = if col < ne {
                        fd.y[k][(i, col)]
                    } else {
                        fd.qex[k][i]
                    };
                }
                ybuf.iter_mut().for_each(|v| *v = czero());
                self.solver.apply_cc(f, true, &xbuf, &mut ybuf);
                if col == ne {
                    self.solver.apply_co(f, true, &ex.qo[k], &mut ybuf);
                    if let Some(dex) = &fd.dex {
                        for i in 0..nc {
                            ybuf[i] -= dex.fc[k][i];
                        }
                        self.solver.apply_co(f, false, &dex.qo[k], &mut ybuf);
                    }
                }
                for i in 0..nc {
                    drhs[(i, col)] = -ybuf[i];
                }
            }
            self.solver.solve_columns(f, drhs, first)?;
            let dhk = &mut fd.dh[k];
            if symmetric {
                *dhk = Mat::new();
            } else {
                *dhk = Mat::zeros(ne, ne);
            }
            let dg = &mut fd.dgex[k];
            dg.clear();
            dg.resize(ne, czero());
            for (r, w) in self.wc.iter().enumerate() {
                for &(i, v) in w {
                    if !symmetric {
                        for c in 0..ne {
                            dhk[(r, c)] += drhs[(i, c)] * v;
                        }
                    }
                    dg[r] += drhs[(i, ne)] * v;
                }
                if let Some(dex) = &fd.dex {
                    for &(i, v) in &self.wo[r] {
                        dg[r] += dex.qo[k][i] * v;
                    }
                }
            }
        }
        fd.derivatives = true;
        Ok(())
    }

    /// dH_k/domega as a matrix (for checks; the evaluations use its product with the forces).
    #[cfg(test)]
    fn dh_matrix(&self, fd: &FrequencyData, k: usize) -> Mat<C64> {
        let f = &fd.factors[k];
        if !f.symmetric() {
            return fd.dh[k].clone();
        }
        let (nc, ne) = (self.n_free(), self.elements.len());
        let mut out = Mat::<C64>::zeros(ne, ne);
        for c in 0..ne {
            let mut zy = vec![czero(); nc];
            self.solver
                .apply_cc(f, true, fd.y[k].col_as_slice(c), &mut zy);
            for r in 0..ne {
                out[(r, c)] = -(0..nc).map(|i| fd.y[k][(i, r)] * zy[i]).sum::<C64>();
            }
        }
        out
    }

    fn ensure_zreal(&self, fd: &mut FrequencyData) {
        if fd.zreal.is_some() {
            return;
        }
        let nc = self.n_free();
        let mut zs = Vec::new();
        let mut dzs = Vec::new();
        for f in &fd.factors {
            let k = f.harmonic;
            let mk = |z: Mat<C64>| -> Mat<f64> {
                if k == 0 {
                    Mat::from_fn(nc, nc, |i, j| z[(i, j)].re)
                } else {
                    // [Re; -Im] rows of Z (c - i s): [[Zr, Zi], [-Zi, Zr]]
                    Mat::from_fn(2 * nc, 2 * nc, |i, j| {
                        let (bi, ii) = (i / nc, i % nc);
                        let (bj, jj) = (j / nc, j % nc);
                        let z = z[(ii, jj)];
                        match (bi, bj) {
                            (0, 0) | (1, 1) => z.re,
                            (0, 1) => z.im,
                            _ => -z.im,
                        }
                    })
                }
            };
            zs.push(mk(self.solver.dense_cc(f, false)));
            dzs.push(mk(self.solver.dense_cc(f, true)));
        }
        fd.zreal = Some((zs, dzs));
    }

    /// AFT of element `e` for its coordinate coefficients `g` (2H+1, including any base motion).
    pub fn element_aft(&self, e: usize, g: &[f64], omega: f64, jacobian: bool) -> ElementAft {
        let _t = Timer::start(Part::Aft);
        let b = &self.basis;
        let (nn, nco) = (b.samples(), b.n_coef());
        let el = &self.elements[e];
        let velocity = el.law.velocity_dependent();
        // Residual-only calls (line search) and velocity-independent laws skip the (2H+1)^2 arrays.
        let mut force = vec![0.0; nco];
        let mut jac = if jacobian {
            vec![0.0; nco * nco]
        } else {
            Vec::new()
        };
        let mut jac_velocity = if jacobian && velocity {
            vec![0.0; nco * nco]
        } else {
            Vec::new()
        };
        let mut domega = vec![0.0; nco];
        AFT_WORK.with(|w| {
            let wk = &mut *w.borrow_mut();
            for v in [&mut wk.gs, &mut wk.vs, &mut wk.fs, &mut wk.dg, &mut wk.dv] {
                v.resize(nn, 0.0);
            }
            wk.gd.resize(nco, 0.0);
            b.synthesize(g, &mut wk.gs);
            if velocity {
                b.derivative(g, omega, &mut wk.gd);
                b.synthesize(&wk.gd, &mut wk.vs);
            } else {
                // velocity-independent laws ignore g'
                wk.vs.iter_mut().for_each(|v| *v = 0.0);
            }
            for j in 0..nn {
                let ev = el.eval(wk.gs[j], wk.vs[j]);
                wk.fs[j] = ev.force;
                wk.dg[j] = ev.dfdg;
                wk.dv[j] = ev.dfdgdot;
            }
            if jacobian {
                // the force and df/dg by one complex FFT; the product matrices need S_0..S_2H only
                b.spectrum_pair_low(&wk.fs, &wk.dg, 2 * b.harmonics(), &mut wk.sf, &mut wk.spec);
                b.analyze_from_spectrum(&wk.sf, &mut force);
                b.product_matrix_low(&wk.spec, &mut jac);
                if velocity {
                    b.spectrum_low(&wk.dv, 2 * b.harmonics(), &mut wk.spec);
                    b.product_matrix_low(&wk.spec, &mut jac_velocity);
                }
            } else {
                b.analyze(&wk.fs, &mut force);
            }
        });
        if jacobian && velocity {
            // dF/dG += A_v Nabla(omega); dF/domega = A_v Nabla(1) G
            let nab = b.derivative_matrix(omega);
            let mut g1 = vec![0.0; nco];
            b.derivative(g, 1.0, &mut g1);
            for r in 0..nco {
                for c in 0..nco {
                    let mut s = 0.0;
                    for m in 0..nco {
                        s += jac_velocity[r * nco + m] * nab[m * nco + c];
                    }
                    jac[r * nco + c] += s;
                }
                domega[r] = (0..nco).map(|m| jac_velocity[r * nco + m] * g1[m]).sum();
            }
        }
        ElementAft {
            force,
            jac,
            jac_velocity,
            domega,
        }
    }

    /// Element coordinate coefficients from full unknowns Q (free DOFs) plus imposed base motion.
    fn element_coords_full(
        &self,
        ex: &ExcitationHarmonics,
        q: &[f64],
        lambda: f64,
    ) -> Vec<Vec<f64>> {
        let (nc, h) = (self.n_free(), self.settings.harmonics);
        let nco = 2 * h + 1;
        (0..self.elements.len())
            .map(|e| {
                let mut g = vec![0.0; nco];
                for (blk, gb) in g.iter_mut().enumerate() {
                    for &(i, w) in &self.wc[e] {
                        *gb += w * q[blk * nc + i];
                    }
                }
                for &(i, w) in &self.wo[e] {
                    g[0] += w * ex.qo[0][i].re;
                    for k in 1..=h {
                        let z = ex.qo[k][i] * lambda;
                        g[2 * k - 1] += w * z.re;
                        g[2 * k] += w * (-z.im);
                    }
                }
                g
            })
            .collect()
    }

    /// Residual (+ derivatives) of the condensed balance G - g_ex(w, lambda) + H(w) F(G) = 0.
    pub fn eval_condensed(
        &self,
        fd: &FrequencyData,
        x: &[f64],
        lambda: f64,
        derivatives: bool,
    ) -> Evaluation {
        self.eval_condensed_shifted(fd, x, lambda, derivatives, 0.0, true)
    }

    /// The condensed residual at omega = fd.omega + `shift` from the frequency data at fd.omega, to first
    /// order in the shift: H + shift dH/dw and g_ex + shift dg_ex/dw (the AFT at the shifted omega is
    /// exact). Needs the derivatives in `fd` (None without them, or in the full formulation). Error
    /// O(shift^2 |d^2H/dw^2| |F|): for line-search trials of the corrector, whose frequencies differ from
    /// the last one by a fraction of a corrector step, instead of refactorising every harmonic per trial.
    pub(crate) fn residual_near(
        &self,
        fd: &FrequencyData,
        x: &[f64],
        lambda: f64,
        shift: f64,
    ) -> Option<Vec<f64>> {
        (fd.derivatives && self.settings.formulation == Formulation::Condensed).then(|| {
            self.eval_condensed_shifted(fd, x, lambda, false, shift, false)
                .residual
        })
    }

    /// `d_omega`: with `derivatives`, also the omega derivative (only the continuation's plane and sphere
    /// correctors and tangents use it; Newton at fixed frequency does not, and for a complex-symmetric Z it
    /// costs three matrix-vector products per harmonic).
    fn eval_condensed_shifted(
        &self,
        fd: &FrequencyData,
        x: &[f64],
        lambda: f64,
        derivatives: bool,
        shift: f64,
        d_omega: bool,
    ) -> Evaluation {
        let (ne, h) = (self.elements.len(), self.settings.harmonics);
        let nco = 2 * h + 1;
        let omega = fd.omega + shift;
        let afts: Vec<ElementAft> = (0..ne)
            .map(|e| {
                let g: Vec<f64> = (0..nco).map(|b| x[b * ne + e]).collect();
                self.element_aft(e, &g, omega, derivatives)
            })
            .collect();
        let nx = ne * nco;
        let mut r = x.to_vec();
        let mut dw = vec![0.0; nx];
        let mut dl = vec![0.0; nx];
        // dH F is needed for the omega derivative and for a shifted residual
        let with_d = ((derivatives && d_omega) || shift != 0.0) && fd.derivatives;
        let nc = self.n_free();
        let (mut fk, mut dfk) = (vec![czero(); ne], vec![czero(); ne]);
        let mut dhf = vec![czero(); ne];
        let (mut u, mut v) = if with_d {
            (vec![czero(); nc], vec![czero(); nc])
        } else {
            (Vec::new(), Vec::new())
        };
        for k in 0..=h {
            let lk = Self::lam_k(k, lambda);
            for (j, f) in afts.iter().enumerate() {
                (fk[j], dfk[j]) = if k == 0 {
                    (C64::new(f.force[0], 0.0), C64::new(f.domega[0], 0.0))
                } else {
                    (
                        C64::new(f.force[2 * k - 1], -f.force[2 * k]),
                        C64::new(f.domega[2 * k - 1], -f.domega[2 * k]),
                    )
                };
            }
            if with_d {
                let fac = &fd.factors[k];
                if fac.symmetric() {
                    // dH F = -Y^T Z' (Y F) (complex symmetric Z; see ensure_derivatives)
                    // (matrix-vector products by faer's SIMD complex kernels for large models, where
                    // the plain loops summed each dot product serially; below FAER_MIN DOFs its
                    // dispatch costs more than the loops)
                    use faer::linalg::matmul::matmul;
                    use faer::{Accum, MatMut, MatRef, Par};
                    let yk = &fd.y[k];
                    if nc >= crate::linear::FAER_MIN {
                        matmul(
                            MatMut::from_column_major_slice_mut(&mut u, nc, 1),
                            Accum::Replace,
                            yk,
                            MatRef::from_column_major_slice(&fk, ne, 1),
                            C64::new(1.0, 0.0),
                            Par::Seq,
                        );
                    } else {
                        u.fill(czero());
                        for (j, fj) in fk.iter().enumerate() {
                            for (ul, yl) in u.iter_mut().zip(yk.col_as_slice(j)) {
                                *ul += yl * fj;
                            }
                        }
                    }
                    v.fill(czero());
                    self.solver.apply_cc(fac, true, &u, &mut v);
                    if nc >= crate::linear::FAER_MIN {
                        matmul(
                            MatMut::from_column_major_slice_mut(&mut dhf, ne, 1),
                            Accum::Replace,
                            yk.transpose(),
                            MatRef::from_column_major_slice(&v, nc, 1),
                            C64::new(-1.0, 0.0),
                            Par::Seq,
                        );
                    } else {
                        for (i, d) in dhf.iter_mut().enumerate() {
                            *d = -yk
                                .col_as_slice(i)
                                .iter()
                                .zip(&v)
                                .map(|(a, b)| a * b)
                                .sum::<C64>();
                        }
                    }
                } else {
                    for (i, d) in dhf.iter_mut().enumerate() {
                        *d = (0..ne).map(|j| fd.dh[k][(i, j)] * fk[j]).sum();
                    }
                }
            }
            for i in 0..ne {
                let dgx = if with_d { fd.dgex[k][i] * lk } else { czero() };
                let dhf = if with_d { dhf[i] } else { czero() };
                let mut gx = fd.gex[k][i] * lk;
                let mut hf = czero();
                let mut hdf = czero();
                for j in 0..ne {
                    hf += fd.h[k][(i, j)] * fk[j];
                    if with_d {
                        hdf += fd.h[k][(i, j)] * dfk[j];
                    }
                }
                if shift != 0.0 {
                    gx += dgx * shift;
                    hf += dhf * shift;
                }
                if k == 0 {
                    r[i] += -gx.re + hf.re;
                    dw[i] = -dgx.re + dhf.re + hdf.re;
                    dl[i] = 0.0;
                } else {
                    r[(2 * k - 1) * ne + i] += -gx.re + hf.re;
                    r[(2 * k) * ne + i] += gx.im - hf.im;
                    dw[(2 * k - 1) * ne + i] = -dgx.re + dhf.re + hdf.re;
                    dw[(2 * k) * ne + i] = dgx.im - dhf.im - hdf.im;
                    dl[(2 * k - 1) * ne + i] = -fd.gex[k][i].re;
                    dl[(2 * k) * ne + i] = fd.gex[k][i].im;
                }
            }
        }
        if !derivatives {
            return Evaluation {
                residual: r,
                jacobian: None,
                d_omega: None,
                d_lambda: None,
            };
        }
        // J = I + Hreal * blockdiag_e(dF_e/dG_e); Hreal per harmonic [[Hr, Hi], [-Hi, Hr]] on (c, s).
        let mut jac = Mat::<f64>::zeros(nx, nx);
        for i in 0..nx {
            jac[(i, i)] = 1.0;
        }
        for k in 0..=h {
            let rows: Vec<usize> = if k == 0 {
                vec![0]
            } else {
                vec![2 * k - 1, 2 * k]
            };
            for (ri, &rb) in rows.iter().enumerate() {
                for (ci, &cb) in rows.iter().enumerate() {
                    for i in 0..ne {
                        for j in 0..ne {
                            let hz = fd.h[k][(i, j)];
                            let coef = if k == 0 {
                                hz.re
                            } else {
                                match (ri, ci) {
                                    (0, 0) | (1, 1) => hz.re,
                                    (0, 1) => hz.im,
                                    _ => -hz.im,
                                }
                            };
                            if coef == 0.0 {
                                continue;
                            }
                            let a = &afts[j].jac;
                            for col in 0..nco {
                                let v = a[cb * nco + col];
                                if v != 0.0 {
                                    jac[(rb * ne + i, col * ne + j)] += coef * v;
                                }
                            }
                        }
                    }
                }
            }
        }
        Evaluation {
            residual: r,
            jacobian: Some(jac),
            d_omega: Some(dw),
            d_lambda: Some(dl),
        }
    }

    /// Residual (+ derivatives) of the full balance Z^cc Q + W_c F - b(w, lambda) = 0 on the free DOFs.
    pub fn eval_full(
        &self,
        fd: &mut FrequencyData,
        q: &[f64],
        lambda: f64,
        derivatives: bool,
    ) -> Evaluation {
        self.ensure_zreal(fd);
        let (nc, ne, h) = (self.n_free(), self.elements.len(), self.settings.harmonics);
        let nco = 2 * h + 1;
        let nx = nc * nco;
        let omega = fd.omega;
        let (zs, dzs) = fd.zreal.as_ref().expect("built");
        let ex = fd.ex.clone();
        let coords = self.element_coords_full(&ex, q, lambda);
        let afts: Vec<ElementAft> = (0..ne)
            .map(|e| self.element_aft(e, &coords[e], omega, derivatives))
            .collect();
        let mut r = vec![0.0; nx];
        let mut dw = vec![0.0; nx];
        let mut dl = vec![0.0; nx];
        for k in 0..=h {
            let lk = Self::lam_k(k, lambda);
            let (off, m) = if k == 0 {
                (0, nc)
            } else {
                ((2 * k - 1) * nc, 2 * nc)
            };
            let z = &zs[k];
            let dz = &dzs[k];
            for i in 0..m {
                let mut s = 0.0;
                let mut ds = 0.0;
                for j in 0..m {
                    s += z[(i, j)] * q[off + j];
                    ds += dz[(i, j)] * q[off + j];
                }
                r[off + i] = s;
                dw[off + i] = ds;
            }
            // b_k = F_c - Z^co Q^o (times lambda for k >= 1); db/dw = dF_c - Z'^co Q^o - Z^co dQ^o
            let f = &fd.factors[k];
            let mut zq = vec![czero(); nc];
            self.solver.apply_co(f, false, &ex.qo[k], &mut zq);
            let mut dzq = vec![czero(); nc];
            self.solver.apply_co(f, true, &ex.qo[k], &mut dzq);
            if let Some(dex) = &fd.dex {
                self.solver.apply_co(f, false, &dex.qo[k], &mut dzq);
                for i in 0..nc {
                    dzq[i] -= dex.fc[k][i];
                }
            }
            for i in 0..nc {
                let b = ex.fc[k][i] - zq[i];
                let db = -dzq[i];
                if k == 0 {
                    r[i] -= b.re;
                    dw[i] -= db.re;
                } else {
                    r[off + i] -= lk * b.re;
                    r[off + nc + i] += lk * b.im;
                    dw[off + i] -= lk * db.re;
                    dw[off + nc + i] += lk * db.im;
                    dl[off + i] = -b.re;
                    dl[off + nc + i] = b.im;
                }
            }
        }
        for (e, a) in afts.iter().enumerate() {
            for &(i, w) in &self.wc[e] {
                for blk in 0..nco {
                    r[blk * nc + i] += w * a.force[blk];
                    dw[blk * nc + i] += w * a.domega[blk];
                }
            }
        }
        if !derivatives {
            return Evaluation {
                residual: r,
                jacobian: None,
                d_omega: None,
                d_lambda: None,
            };
        }
        // d(base)/dlambda (and d(base)/domega of a varying source) for elements touching imposed DOFs
        for (e, a) in afts.iter().enumerate() {
            if self.wo[e].is_empty() {
                continue;
            }
            let mut db = vec![0.0; nco];
            let mut dbw = vec![0.0; nco];
            for &(i, w) in &self.wo[e] {
                for k in 1..=h {
                    db[2 * k - 1] += w * ex.qo[k][i].re;
                    db[2 * k] -= w * ex.qo[k][i].im;
                }
                if let Some(dex) = &fd.dex {
                    dbw[0] += w * dex.qo[0][i].re;
                    for k in 1..=h {
                        dbw[2 * k - 1] += w * lambda * dex.qo[k][i].re;
                        dbw[2 * k] -= w * lambda * dex.qo[k][i].im;
                    }
                }
            }
            for &(i, w) in &self.wc[e] {
                for rb in 0..nco {
                    let row = &a.jac[rb * nco..(rb + 1) * nco];
                    dl[rb * nc + i] += w * dot(row, &db);
                    if fd.dex.is_some() {
                        dw[rb * nc + i] += w * dot(row, &dbw);
                    }
                }
            }
        }
        let mut jac = Mat::<f64>::zeros(nx, nx);
        for k in 0..=h {
            let (off, m) = if k == 0 {
                (0, nc)
            } else {
                ((2 * k - 1) * nc, 2 * nc)
            };
            for i in 0..m {
                for j in 0..m {
                    jac[(off + i, off + j)] = zs[k][(i, j)];
                }
            }
        }
        for (e, a) in afts.iter().enumerate() {
            for &(i, wi) in &self.wc[e] {
                for &(j, wj) in &self.wc[e] {
                    for rb in 0..nco {
                        for cb in 0..nco {
                            let v = a.jac[rb * nco + cb];
                            if v != 0.0 {
                                jac[(rb * nc + i, cb * nc + j)] += wi * wj * v;
                            }
                        }
                    }
                }
            }
        }
        Evaluation {
            residual: r,
            jacobian: Some(jac),
            d_omega: Some(dw),
            d_lambda: Some(dl),
        }
    }

    /// As [`Self::eval`] with the Jacobian but without the omega derivative (Newton at fixed frequency).
    pub(crate) fn eval_fixed_frequency(
        &self,
        fd: &mut FrequencyData,
        x: &[f64],
        lambda: f64,
        derivatives: bool,
    ) -> Evaluation {
        self.eval_with(fd, x, lambda, derivatives, false)
    }

    /// Evaluate the configured formulation.
    pub fn eval(
        &self,
        fd: &mut FrequencyData,
        x: &[f64],
        lambda: f64,
        derivatives: bool,
    ) -> Evaluation {
        self.eval_with(fd, x, lambda, derivatives, true)
    }

    /// `d_omega`: with `derivatives`, also the condensed form's omega derivative.
    fn eval_with(
        &self,
        fd: &mut FrequencyData,
        x: &[f64],
        lambda: f64,
        derivatives: bool,
        d_omega: bool,
    ) -> Evaluation {
        match self.settings.formulation {
            Formulation::Condensed => {
                self.eval_condensed_shifted(fd, x, lambda, derivatives, 0.0, d_omega)
            }
            Formulation::Full => self.eval_full(fd, x, lambda, derivatives),
        }
    }

    /// Linear response (elements inactive) as the initial guess of the configured formulation.
    pub fn linear_guess(&self, fd: &FrequencyData, lambda: f64) -> Vec<f64> {
        self.linear_guess_of(self.settings.formulation, fd, lambda)
    }

    pub fn linear_guess_of(&self, f: Formulation, fd: &FrequencyData, lambda: f64) -> Vec<f64> {
        let h = self.settings.harmonics;
        let (m, src) = match f {
            Formulation::Condensed => (self.elements.len(), &fd.gex),
            Formulation::Full => (self.n_free(), &fd.qex),
        };
        let mut x = vec![0.0; m * (2 * h + 1)];
        for k in 0..=h {
            let lk = Self::lam_k(k, lambda);
            for i in 0..m {
                let v = src[k][i] * lk;
                if k == 0 {
                    x[i] = v.re;
                } else {
                    x[(2 * k - 1) * m + i] = v.re;
                    x[(2 * k) * m + i] = -v.im;
                }
            }
        }
        x
    }

    /// Scales (unknown, residual) of the configured formulation from the linear response magnitude.
    pub fn scales(&self, fd: &FrequencyData, lambda: f64) -> (f64, f64) {
        let gap = self.elements.iter().fold(0.0f64, |m, e| m.max(e.gap.abs()));
        match self.settings.formulation {
            Formulation::Condensed => {
                let g = self.linear_guess(fd, lambda);
                let s = g.iter().fold(gap, |m, v| m.max(v.abs())).max(1e-300);
                (s, s)
            }
            Formulation::Full => {
                let g = self.linear_guess(fd, lambda);
                let xs = g.iter().fold(gap, |m, v| m.max(v.abs())).max(1e-300);
                let fs = fd
                    .ex
                    .fc
                    .iter()
                    .flatten()
                    .fold(0.0f64, |m, v| m.max(v.norm()));
                let fs = if fs > 0.0 {
                    fs
                } else {
                    // imposed-displacement-only excitation: measure forces by Z^co Q^o
                    let mut m = 0.0f64;
                    for f in &fd.factors {
                        let mut zq = vec![czero(); self.n_free()];
                        self.solver
                            .apply_co(f, false, &fd.ex.qo[f.harmonic], &mut zq);
                        m = zq.iter().fold(m, |a, v| a.max(v.norm()));
                    }
                    m.max(1e-300)
                };
                (xs, fs)
            }
        }
    }

    /// Element forces (coefficients, per element) at unknowns `x` of the configured formulation.
    pub fn element_forces(&self, fd: &FrequencyData, x: &[f64], lambda: f64) -> Vec<Vec<f64>> {
        let coords = self.coordinates_with(&fd.ex, x, lambda);
        (0..self.elements.len())
            .map(|e| self.element_aft(e, &coords[e], fd.omega, false).force)
            .collect()
    }

    /// True if an element with a piecewise-linear law (the exact unilateral penalty) has time samples on
    /// both sides of its kink at unknowns `x`: the AFT residual is then only piecewise smooth, with a kink
    /// wherever a sample enters or leaves contact (docs/hbm.md, "Folds on contact branches").
    pub(crate) fn samples_straddle_kink(&self, fd: &FrequencyData, x: &[f64], lambda: f64) -> bool {
        if !self.elements.iter().any(|e| e.law.piecewise_linear()) {
            return false;
        }
        let coords = self.coordinates_with(&fd.ex, x, lambda);
        let mut s = vec![0.0; self.basis.samples()];
        self.elements.iter().zip(&coords).any(|(e, g)| {
            if !e.law.piecewise_linear() {
                return false;
            }
            self.basis.synthesize(g, &mut s);
            let closed = s.iter().filter(|&&v| v > e.gap).count();
            closed > 0 && closed < s.len()
        })
    }

    /// Element coordinate coefficients g_e (with base motion) at unknowns `x` of a solution at `omega`.
    pub fn element_coordinates(
        &self,
        omega: f64,
        x: &[f64],
        lambda: f64,
    ) -> Result<Vec<Vec<f64>>, HbmError> {
        Ok(match self.settings.formulation {
            Formulation::Condensed => {
                self.coordinates_with(&ExcitationHarmonics::zeros(0, 0, 0), x, lambda)
            }
            Formulation::Full => self.coordinates_with(&*self.excitation_at(omega)?, x, lambda),
        })
    }

    fn coordinates_with(&self, ex: &ExcitationHarmonics, x: &[f64], lambda: f64) -> Vec<Vec<f64>> {
        let (ne, nco) = (self.elements.len(), self.basis.n_coef());
        match self.settings.formulation {
            Formulation::Condensed => (0..ne)
                .map(|e| (0..nco).map(|b| x[b * ne + e]).collect())
                .collect(),
            Formulation::Full => self.element_coords_full(ex, x, lambda),
        }
    }

    /// Coefficients of all n DOFs (harmonic-major) from the unknowns: the recovery
    /// q_c,k = q_ex,k - Y_k F_k in the condensed form (hbm-notes, "Condensation").
    pub fn recover(&self, fd: &FrequencyData, x: &[f64], lambda: f64) -> Vec<f64> {
        let (n, nc, h) = (self.n_dof(), self.n_free(), self.settings.harmonics);
        let nco = 2 * h + 1;
        let mut out = vec![0.0; n * nco];
        let free = self.solver.free();
        match self.settings.formulation {
            Formulation::Full => {
                for b in 0..nco {
                    for (l, &i) in free.iter().enumerate() {
                        out[b * n + i] = x[b * nc + l];
                    }
                }
            }
            Formulation::Condensed => {
                let forces = self.element_forces(fd, x, lambda);
                for k in 0..=h {
                    let lk = Self::lam_k(k, lambda);
                    for (l, &i) in free.iter().enumerate() {
                        let mut q = fd.qex[k][l] * lk;
                        for (e, f) in forces.iter().enumerate() {
                            let fk = if k == 0 {
                                C64::new(f[0], 0.0)
                            } else {
                                C64::new(f[2 * k - 1], -f[2 * k])
                            };
                            q -= fd.y[k][(l, e)] * fk;
                        }
                        if k == 0 {
                            out[i] = q.re;
                        } else {
                            out[(2 * k - 1) * n + i] = q.re;
                            out[(2 * k) * n + i] = -q.im;
                        }
                    }
                }
            }
        }
        for (l, &i) in self.solver.imposed().iter().enumerate() {
            for k in 0..=h {
                let z = fd.ex.qo[k][l] * Self::lam_k(k, lambda);
                if k == 0 {
                    out[i] = z.re;
                } else {
                    out[(2 * k - 1) * n + i] = z.re;
                    out[(2 * k) * n + i] = -z.im;
                }
            }
        }
        out
    }

    /// Reaction forces at the imposed DOFs, R^o = Z^oc Q^c + Z^oo Q^o + W_o F_nl - F^o (the force the
    /// prescribed motion must apply; thesis eq. 5.4 with the sign correction of hbm-notes), harmonic-major
    /// coefficients over the imposed DOFs (sorted).
    pub fn reactions(
        &self,
        fd: &FrequencyData,
        coefficients: &[f64],
        x: &[f64],
        lambda: f64,
    ) -> Vec<f64> {
        let (n, h) = (self.n_dof(), self.settings.harmonics);
        let free = self.solver.free();
        let imp = self.solver.imposed();
        let no = imp.len();
        let nco = 2 * h + 1;
        let mut out = vec![0.0; no * nco];
        if no == 0 {
            return out;
        }
        let forces = self.element_forces(fd, x, lambda);
        let cplx = |v: &[f64], b: usize, k: usize, i: usize| -> C64 {
            let _ = b;
            if k == 0 {
                C64::new(v[i], 0.0)
            } else {
                C64::new(v[(2 * k - 1) * n + i], -v[(2 * k) * n + i])
            }
        };
        for k in 0..=h {
            let f = &fd.factors[k];
            let qc: Vec<C64> = free.iter().map(|&i| cplx(coefficients, 0, k, i)).collect();
            let qo: Vec<C64> = imp.iter().map(|&i| cplx(coefficients, 0, k, i)).collect();
            let mut r = vec![czero(); no];
            self.solver.apply_oc(f, &qc, &mut r);
            self.solver.apply_oo(f, &qo, &mut r);
            for (e, fe) in forces.iter().enumerate() {
                let fk = if k == 0 {
                    C64::new(fe[0], 0.0)
                } else {
                    C64::new(fe[2 * k - 1], -fe[2 * k])
                };
                for &(i, w) in &self.wo[e] {
                    r[i] += fk * w;
                }
            }
            for i in 0..no {
                let v = r[i] - fd.ex.fo[k][i] * Self::lam_k(k, lambda);
                if k == 0 {
                    out[i] = v.re;
                } else {
                    out[(2 * k - 1) * no + i] = v.re;
                    out[(2 * k) * no + i] = -v.im;
                }
            }
        }
        out
    }

    /// As [`Self::solve`] with precomputed frequency data.
    pub fn solve_with(
        &self,
        fd: &mut FrequencyData,
        lambda: f64,
        initial: Option<&[f64]>,
    ) -> Result<Solution, HbmError> {
        let nx = self.n_unknowns();
        let x0 = match initial {
            Some(x) if x.len() == nx => x.to_vec(),
            Some(x) => {
                return Err(HbmError::input(
                    "initial",
                    format!("has {} unknowns, expected {nx}", x.len()),
                ))
            }
            None => self.linear_guess(fd, lambda),
        };
        let (xs, rs) = self.scales(fd, lambda);
        let omega = fd.omega;
        let outcome = {
            let mut res =
                |x: &[f64], jac: bool| -> Result<(Vec<f64>, Option<Mat<f64>>), HbmError> {
                    let ev = self.eval_fixed_frequency(fd, x, lambda, jac);
                    Ok((ev.residual, ev.jacobian))
                };
            newton::solve(&mut res, &x0, &vec![xs; nx], rs, &self.settings.newton)?
        };
        match outcome {
            Ok((x, report)) => {
                let coefficients = self.recover(fd, &x, lambda);
                Ok(Solution {
                    omega,
                    lambda,
                    coefficients,
                    unknowns: x,
                    newton: report,
                })
            }
            Err((_, failure)) => Err(HbmError::NotConverged { omega, failure }),
        }
    }

    /// Convert unknowns of the configured formulation into the other formulation's unknowns.
    pub fn to_full_unknowns(&self, fd: &FrequencyData, x: &[f64], lambda: f64) -> Vec<f64> {
        match self.settings.formulation {
            Formulation::Full => x.to_vec(),
            Formulation::Condensed => {
                let all = self.recover(fd, x, lambda);
                let (n, nc) = (self.n_dof(), self.n_free());
                let mut q = vec![0.0; nc * self.basis.n_coef()];
                for b in 0..self.basis.n_coef() {
                    for (l, &i) in self.solver.free().iter().enumerate() {
                        q[b * nc + l] = all[b * n + i];
                    }
                }
                q
            }
        }
    }

    /// Unknowns of the configured formulation from harmonic-major coefficients of all DOFs (the inverse of
    /// [`Self::recover`] on converged points): g_e = W_e^T q (condensed) or the free DOFs (full).
    pub fn unknowns_from_coefficients(&self, coefficients: &[f64]) -> Vec<f64> {
        let (n, nco) = (self.n_dof(), self.basis.n_coef());
        match self.settings.formulation {
            Formulation::Condensed => {
                let ne = self.elements.len();
                let mut x = vec![0.0; ne * nco];
                for (e, el) in self.elements.iter().enumerate() {
                    for b in 0..nco {
                        x[b * ne + e] = (0..n)
                            .map(|i| el.direction[i] * coefficients[b * n + i])
                            .sum();
                    }
                }
                x
            }
            Formulation::Full => {
                let nc = self.n_free();
                let mut q = vec![0.0; nc * nco];
                for b in 0..nco {
                    for (l, &i) in self.solver.free().iter().enumerate() {
                        q[b * nc + l] = coefficients[b * n + i];
                    }
                }
                q
            }
        }
    }

    /// A copy of this problem with another formulation (same linear part, elements and excitation).
    pub fn with_formulation(&self, f: Formulation) -> Result<HbmProblem, HbmError> {
        let mut settings = self.settings.clone();
        settings.formulation = f;
        Ok(HbmProblem {
            linear: self.linear.clone(),
            solver: LinearSolver::new(self.linear.as_ref(), self.solver.imposed())?,
            basis: self.basis.clone(),
            elements: self.elements.clone(),
            wc: self.wc.clone(),
            wo: self.wo.clone(),
            local: self.local.clone(),
            excitation: self.excitation.clone(),
            settings,
        })
    }

    /// Element force velocity Jacobians (dF/dGdot) at full unknowns, for Hill's method.
    pub(crate) fn element_afts_full(
        &self,
        fd: &FrequencyData,
        q: &[f64],
        lambda: f64,
    ) -> Vec<ElementAft> {
        let coords = self.element_coords_full(&fd.ex, q, lambda);
        (0..self.elements.len())
            .map(|e| self.element_aft(e, &coords[e], fd.omega, true))
            .collect()
    }

    pub(crate) fn wc(&self) -> &[Vec<(usize, f64)>] {
        &self.wc
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elements::Law;
    use crate::linear::ConstantMdk;

    /// dH/domega and dg_ex/domega of frequency data against central differences, for a complex-symmetric
    /// Z (where dH = -Y^T Z' Y replaces the solves) and for a non-symmetric one (solves), with an imposed
    /// DOF moving.
    #[test]
    fn omega_derivatives_match_central_differences() {
        for skew in [0.0, 0.3] {
            let m = vec![
                vec![1.0, 0.0, 0.0],
                vec![0.0, 2.0, 0.0],
                vec![0.0, 0.0, 1.0],
            ];
            let d = vec![
                vec![0.1, -0.05, 0.0],
                vec![-0.05, 0.1 + skew, -0.05],
                vec![0.0, -0.05, 0.1],
            ];
            // skew > 0: a non-symmetric stiffness (follower-force-like term)
            let k = vec![
                vec![2.0, -1.0 + skew, 0.0],
                vec![-1.0, 2.0, -1.0],
                vec![0.0, -1.0 - skew, 2.0],
            ];
            let lin = ConstantMdk::from_dense(&m, &d, &k).unwrap();
            let el = |dir: Vec<f64>| NonlinearElement {
                law: Law::Unilateral { stiffness: 10.0 },
                direction: dir,
                gap: 0.1,
            };
            let c = |re: f64| C64::new(re, 0.0);
            let p = HbmProblem::new(
                Arc::new(lin),
                vec![el(vec![1.0, 0.0, 0.0]), el(vec![0.0, 1.0, -1.0])],
                &Excitation {
                    force: vec![
                        (1, vec![c(0.0), c(0.1), c(0.0)]),
                        (2, vec![c(0.05), c(0.0), c(0.0)]),
                    ],
                    imposed_dofs: vec![2],
                    imposed: vec![(1, vec![c(0.02)])],
                },
                HbmSettings::new(3),
            )
            .unwrap();
            let w = 0.9;
            let fd = p.frequency_data(w).unwrap();
            assert_eq!(fd.factors[1].symmetric(), skew == 0.0);
            let dw = 1e-6;
            let (up, down) = (
                p.frequency_data(w + dw).unwrap(),
                p.frequency_data(w - dw).unwrap(),
            );
            let mut worst = 0.0f64;
            for kk in 0..=3 {
                let dh = p.dh_matrix(&fd, kk);
                for r in 0..2 {
                    for col in 0..2 {
                        let cd = (up.h[kk][(r, col)] - down.h[kk][(r, col)]) / (2.0 * dw);
                        worst = worst.max((dh[(r, col)] - cd).norm() / (1.0 + cd.norm()));
                    }
                    let cd = (up.gex[kk][r] - down.gex[kk][r]) / (2.0 * dw);
                    worst = worst.max((fd.dgex[kk][r] - cd).norm() / (1.0 + cd.norm()));
                }
            }
            assert!(worst < 1e-7, "skew {skew}: {worst:.2e}");
        }
    }
}
