//! The harmonic balance problem (Krack & Gross ch. 2): its linear part, nonlinear elements and excitation,
//! the choice of formulation, recovery of all DOFs, reactions at imposed DOFs, and the Newton solve at a
//! fixed frequency. Its parts by concept: `excitation` (forces and imposed motion per harmonic),
//! `frequency` (the frequency data: factorised Z_k and receptances), `aft` (nonlinear forces by AFT),
//! `condensed` and `full` (the two balance equations with their Jacobians). The homotopy fallback of
//! [`HbmProblem::solve`] and the continuation are in [`crate::driver`].
//!
//! Real unknowns are ordered harmonic-major as in NLvib ([`crate::Harmonics`]): `[X0 (m); Xc1 (m); Xs1 (m);
//! ...; XcH; XsH]` where m is the number of coordinates (DOFs in the full form, element coordinates in the
//! condensed form). Complex harmonic X_k = Xc_k - i Xs_k.
//!
//! Element coordinates: every [`NonlinearElement`] has one, g_e = W_e^T q; every [`FrictionElement`] two,
//! its normal and its tangential coordinate, numbered after all single-coordinate elements (friction
//! contact f has the coordinates n_e + 2 f and n_e + 2 f + 1). The AFT returns one force per coordinate
//! with its Jacobian block and the blocks coupling it to the other coordinates of the same element
//! ([`ElementAft::coupling`]); the balance equations need nothing else.

mod aft;
mod condensed;
mod excitation;
mod frequency;
mod full;

pub use aft::ElementAft;
pub use excitation::{Excitation, ExcitationHarmonics, ExcitationSource};
pub use frequency::FrequencyData;

use excitation::ExcitationKind;

use crate::elements::NonlinearElement;
use crate::error::HbmError;
use crate::fourier::{default_samples, FourierBasis};
use crate::friction::FrictionElement;
use crate::harmonics::Harmonics;
use crate::linear::{LinearPart, LinearSolver};
use crate::newton::{self, NewtonReport, NewtonSettings};
use faer::Mat;
use num_complex::Complex64 as C64;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Which equations Newton solves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Formulation {
    /// Harmonics of the element coordinates g_e only (receptance per harmonic; docs/hbm.md, "Condensation").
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
    /// friction contacts (two coordinates each, after those of `elements`)
    friction: Vec<FrictionElement>,
    /// W of every coordinate restricted to free / imposed DOFs, sparse (local index, weight)
    wc: Vec<Vec<(usize, f64)>>,
    wo: Vec<Vec<(usize, f64)>>,
    /// local index of every DOF: (imposed, index among the free or the imposed DOFs)
    local: Vec<(bool, usize)>,
    excitation: ExcitationKind,
    settings: HbmSettings,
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

/// W over all DOFs split into its free and imposed parts (local index, weight), checked: length n, finite,
/// not all zero, not only on imposed DOFs. `field` names the vector in errors.
#[allow(clippy::type_complexity)]
fn sparse_direction(
    local: &[(bool, usize)],
    direction: &[f64],
    field: &str,
) -> Result<(Vec<(usize, f64)>, Vec<(usize, f64)>), HbmError> {
    let n = local.len();
    if direction.len() != n {
        return Err(HbmError::input(
            field,
            format!("has {} entries, expected {n}", direction.len()),
        ));
    }
    if direction.iter().all(|&w| w == 0.0) || direction.iter().any(|w| !w.is_finite()) {
        return Err(HbmError::input(field, "must be finite and not all zero"));
    }
    let (mut c, mut o) = (Vec::new(), Vec::new());
    for (i, &w) in direction.iter().enumerate() {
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
            field,
            "acts only on imposed DOFs (its force would be a known load)",
        ));
    }
    Ok((c, o))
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
            let (c, o) =
                sparse_direction(&local, &el.direction, &format!("nonlinear[{e}].direction"))?;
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
            friction: Vec::new(),
            wc,
            wo,
            local,
            excitation: ExcitationKind::Fixed(Arc::new(ex)),
            settings,
        })
    }

    /// Adds friction contacts ([`FrictionElement`], two coordinates each) to the problem; call it before
    /// computing frequency data. `friction[f]` names contact f in errors.
    pub fn with_friction(mut self, friction: Vec<FrictionElement>) -> Result<Self, HbmError> {
        for (f, el) in friction.iter().enumerate() {
            let field = format!("friction[{f}]");
            el.validate(&field)?;
            for (name, dir) in [("normal", &el.normal), ("tangent", &el.tangent)] {
                let (c, o) = sparse_direction(&self.local, dir, &format!("{field}.{name}"))?;
                self.wc.push(c);
                self.wo.push(o);
            }
        }
        self.friction.extend(friction);
        check_size(
            &self.settings,
            self.n_free(),
            self.n_coordinates(),
            self.linear.pattern().row_idx().len(),
        )?;
        Ok(self)
    }

    pub fn n_dof(&self) -> usize {
        self.solver.n_dof()
    }
    pub fn n_free(&self) -> usize {
        self.solver.free().len()
    }
    /// Number of single-coordinate elements ([`Self::elements`]).
    pub fn n_elements(&self) -> usize {
        self.elements.len()
    }
    /// Number of element coordinates: one per single-coordinate element, two per friction contact.
    pub fn n_coordinates(&self) -> usize {
        self.elements.len() + 2 * self.friction.len()
    }
    /// The friction contacts.
    pub fn friction(&self) -> &[FrictionElement] {
        &self.friction
    }
    /// W of element coordinate `c` over all DOFs (see the module's numbering).
    pub fn coordinate_direction(&self, c: usize) -> &[f64] {
        let ne = self.elements.len();
        if c < ne {
            &self.elements[c].direction
        } else {
            let f = &self.friction[(c - ne) / 2];
            if (c - ne) % 2 == 0 {
                &f.normal
            } else {
                &f.tangent
            }
        }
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
            Formulation::Condensed => self.n_coordinates(),
            Formulation::Full => self.n_free(),
        };
        m * self.basis.n_coef()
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
            Formulation::Condensed => (self.n_coordinates(), &fd.gex),
            Formulation::Full => (self.n_free(), &fd.qex),
        };
        let mut x = vec![0.0; m * Harmonics::new(h).n_coef()];
        for k in 0..=h {
            let lk = Harmonics::amplitude_factor(k, lambda);
            for i in 0..m {
                let v = src[k][i] * lk;
                Harmonics::set_complex(&mut x, m, k, i, v);
            }
        }
        x
    }

    /// Scales (unknown, residual) of the configured formulation from the linear response magnitude.
    pub fn scales(&self, fd: &FrequencyData, lambda: f64) -> (f64, f64) {
        let gap = self
            .elements
            .iter()
            .map(|e| e.gap)
            .chain(self.friction.iter().map(|f| f.contact.gap))
            .fold(0.0f64, |m, g| m.max(g.abs()));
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

    /// Coefficients of all n DOFs (harmonic-major) from the unknowns: the recovery
    /// q_c,k = q_ex,k - Y_k F_k in the condensed form (docs/hbm.md, "Condensation").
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
                    let lk = Harmonics::amplitude_factor(k, lambda);
                    for (l, &i) in free.iter().enumerate() {
                        let mut q = fd.qex[k][l] * lk;
                        for (e, f) in forces.iter().enumerate() {
                            let fk = Harmonics::complex(f, 1, k, 0);
                            q -= fd.y[k][(l, e)] * fk;
                        }
                        Harmonics::set_complex(&mut out, n, k, i, q);
                    }
                }
            }
        }
        for (l, &i) in self.solver.imposed().iter().enumerate() {
            for k in 0..=h {
                let z = fd.ex.qo[k][l] * Harmonics::amplitude_factor(k, lambda);
                Harmonics::set_complex(&mut out, n, k, i, z);
            }
        }
        out
    }

    /// Reaction forces at the imposed DOFs, R^o = Z^oc Q^c + Z^oo Q^o + W_o F_nl - F^o (the force the
    /// prescribed motion must apply; thesis eq. 5.4 with the sign of docs/hbm.md, "Sign correction of
    /// thesis eq. 5.4"), harmonic-major coefficients over the imposed DOFs (sorted).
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
        for k in 0..=h {
            let f = &fd.factors[k];
            let qc: Vec<C64> = free
                .iter()
                .map(|&i| Harmonics::complex(coefficients, n, k, i))
                .collect();
            let qo: Vec<C64> = imp
                .iter()
                .map(|&i| Harmonics::complex(coefficients, n, k, i))
                .collect();
            let mut r = vec![czero(); no];
            self.solver.apply_oc(f, &qc, &mut r);
            self.solver.apply_oo(f, &qo, &mut r);
            for (e, fe) in forces.iter().enumerate() {
                let fk = Harmonics::complex(fe, 1, k, 0);
                for &(i, w) in &self.wo[e] {
                    r[i] += fk * w;
                }
            }
            for i in 0..no {
                let v = r[i] - fd.ex.fo[k][i] * Harmonics::amplitude_factor(k, lambda);
                Harmonics::set_complex(&mut out, no, k, i, v);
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
                let ne = self.n_coordinates();
                let mut x = vec![0.0; ne * nco];
                for e in 0..ne {
                    let direction = self.coordinate_direction(e);
                    for b in 0..nco {
                        x[b * ne + e] =
                            (0..n).map(|i| direction[i] * coefficients[b * n + i]).sum();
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
            friction: self.friction.clone(),
            wc: self.wc.clone(),
            wo: self.wo.clone(),
            local: self.local.clone(),
            excitation: self.excitation.clone(),
            settings,
        })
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
