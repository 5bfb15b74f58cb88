//! Fast Hill stability for models of any size: Hill's method (Krack & Gross ch. 5.2; Lazarus & Thomas
//! 2010) on a reduced basis of the free DOFs, with only the Floquet exponents nearest the imaginary axis
//! computed by shift-invert Arnoldi instead of the dense eigenvalues of the whole Hill matrix.
//!
//! Why Hill and not a time-domain monodromy: the Hill exponents are the exact linearisation of the
//! *truncated* harmonic balance, so they change sign where the HBM branch itself folds, and harmonic block
//! k can use A(k w), B(k w) of a frequency-dependent linear part. A monodromy matrix of the variational
//! equations along the reconstructed HBM orbit was tried and rejected: on the NLvib unilateral example
//! (H = 21) the HBM orbit is ~2 % from the exact periodic orbit in velocity, the contact durations along it
//! are off, and its verdicts differed from dense Hill at 41 of 162 points and from shooting at 38 of 60
//! compared points, while Hill (H = 21) agrees with shooting at 18 of 21 sampled points (docs/hbm.md,
//! "Stability (Hill)").
//!
//! The stability of one orbit ([`ReducedModel::stability`]) is an orchestration of the parts in
//! `crate::hill`, whose module documentation gives the method: the Hill pencil on the basis in block form
//! (`HillPencil`, with the contact terms of the elements that take part, `Contacts`), the Woodbury factor
//! of Q(s) at a real shift (`WoodburyFactor`) and the shift-invert operator (`ShiftInvert`), whose TOAR
//! search (`crate::krylov`) grows until the converged radius covers the fundamental strip.
//!
//! Reduced basis (only when the free DOFs exceed [`FULL_BASIS_LIMIT`]): the lowest modes of (K, M) plus the
//! static modes `(K + sigma M)^-1 W` of the contact coordinates (residual flexibility, MacNeal/Rubin; the
//! Craig-Bampton idea with free-interface modes), M-orthonormalised. The contact coordinates are
//! reproduced exactly at zero frequency, so the stiffening of a closed contact is represented; modes above
//! the cut-off enter quasi-statically. The shift sigma = omega_ref^2 makes the static modes exist for
//! floating bodies (singular K). Models up to [`FULL_BASIS_LIMIT`] free DOFs use all DOFs: there the
//! exponents are those of the dense Hill matrix.

use crate::error::HbmError;
use crate::hill::{Contacts, HarmonicMatrices, HillPencil, ShiftInvert};
use crate::linear::LinearSolver;
use crate::problem::HbmProblem;
use crate::stability::Stability;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu as SparseLu, SymbolicLu};
use faer::sparse::SparseColMatRef;
use faer::{Mat, Side};
use num_complex::Complex64 as C64;
use serde::{Deserialize, Serialize};

/// Up to this many free DOFs the fast Hill method uses all of them (no reduction: the dense Hill exponents).
pub const FULL_BASIS_LIMIT: usize = 40;

/// Which stability method the continuation uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum StabilityMethod {
    /// Hill's method on a reduced basis, exponents near the imaginary axis by shift-invert Arnoldi
    /// ([`ReducedModel`]); any model size.
    #[default]
    ShiftInvert,
    /// Dense Hill matrix on all free DOFs (reference for small models, size 2 n (2H+1) <= 3000).
    Hill,
}

/// How the reduced basis was built (reported on the branch).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BasisInfo {
    /// Free DOFs of the model.
    pub free_dofs: usize,
    /// Size r of the basis (2r Floquet exponents).
    pub size: usize,
    /// Retained vibration modes (0 when the basis is all free DOFs).
    pub modes: usize,
    /// Static modes of the contact coordinates (after removing dependent ones).
    pub static_modes: usize,
    /// Highest retained natural frequency [rad/s] (0 without reduction).
    pub highest_mode: f64,
    /// Frequency cut-off used to choose the modes [rad/s] (0 without reduction).
    pub cutoff: f64,
}

/// Options of the reduced basis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReductionSettings {
    /// Keep the modes with natural frequency up to `cutoff_factor` times the highest excitation frequency;
    /// default 2 (H + 1): the truncated Hill eigenvectors carry harmonics up to H around an exponent of the
    /// strip, so modes up to about (H + 1/2) w take part in the perturbation dynamics; the factor 2 is
    /// margin for the local stiffening of closed contacts (45-DOF chain with three contacts, H = 4: modes
    /// up to (H + 1) w changed 3 of 60 verdicts, up to 2 (H + 1) w none).
    pub cutoff_factor: Option<f64>,
    /// Keep at least this many modes (if the model has them).
    pub min_modes: usize,
    /// Keep at most this many modes.
    pub max_modes: usize,
    /// Fixed number of modes (overrides the cut-off).
    pub modes: Option<usize>,
}

impl Default for ReductionSettings {
    fn default() -> Self {
        Self {
            cutoff_factor: None,
            min_modes: 4,
            max_modes: 40,
            modes: None,
        }
    }
}

/// Reduced linear model for Hill's method: basis T (free DOFs x r), reduced stiffness and contact
/// directions. Z_k, mass and damping are projected per frequency and harmonic.
pub struct ReducedModel {
    /// None: the identity (all free DOFs).
    basis: Option<Mat<f64>>,
    k_r: Mat<f64>,
    /// T^T W_c, r x n_elements.
    w_r: Mat<f64>,
    info: BasisInfo,
    /// K, M, D on the full pattern and T^T M T, T^T D T (K's projection is `k_r`), if the model has a
    /// mass/damping split.
    split: Option<Split>,
}

/// See [`ReducedModel::split`].
struct Split {
    k: Vec<f64>,
    m: Vec<f64>,
    d: Vec<f64>,
    m_r: Mat<f64>,
    d_r: Mat<f64>,
}

/// True if the values `z` of Z_k(omega) on the pattern are K - (k w)^2 M + i k w D (to round-off), so that
/// the projected Z_k is the combination of the projected K, M, D.
fn is_kmd(z: &[C64], s: &Split, kw: f64) -> bool {
    z.iter()
        .zip(s.k.iter().zip(s.m.iter().zip(&s.d)))
        .all(|(z, (k, (m, d)))| {
            let tol = 1e-13 * (k.abs() + kw * kw * m.abs() + kw * d.abs());
            (z.re - (k - kw * kw * m)).abs() <= tol && (z.im - kw * d).abs() <= tol
        })
}

fn cc_real(solver: &LinearSolver, full: &[f64]) -> Vec<f64> {
    solver.cc_map().iter().map(|&p| full[p]).collect()
}

/// y = A x for the cc pattern (column-compressed) with real values, x and y n x m.
fn spmm(solver: &LinearSolver, vals: &[f64], x: &Mat<f64>) -> Mat<f64> {
    let pat = solver.cc_pattern();
    let (cp, ri) = (pat.col_ptr(), pat.row_idx());
    let n = pat.nrows();
    let mut y = Mat::<f64>::zeros(n, x.ncols());
    for c in 0..x.ncols() {
        for j in 0..n {
            let xj = x[(j, c)];
            if xj == 0.0 {
                continue;
            }
            for p in cp[j]..cp[j + 1] {
                y[(ri[p], c)] += vals[p] * xj;
            }
        }
    }
    y
}

/// M-orthonormalise the columns of `y` (with `my` = M y): returns T = y V S^-1/2, dropping directions with
/// S below 1e-10 of the largest (dependent columns).
fn m_orthonormal(y: &Mat<f64>, my: &Mat<f64>) -> Result<Mat<f64>, HbmError> {
    // Unit M-norm columns first: static modes (K + sigma M)^-1 W are ~1/k in size, M-normalised modes
    // ~1/sqrt(m); without this the static directions would look dependent.
    let ncol = y.ncols();
    let norms: Vec<f64> = (0..ncol)
        .map(|c| {
            let v: f64 = (0..y.nrows()).map(|i| y[(i, c)] * my[(i, c)]).sum();
            if v > 0.0 {
                1.0 / v.sqrt()
            } else {
                0.0
            }
        })
        .collect();
    let y = Mat::<f64>::from_fn(y.nrows(), ncol, |i, c| y[(i, c)] * norms[c]);
    let my = Mat::<f64>::from_fn(my.nrows(), ncol, |i, c| my[(i, c)] * norms[c]);
    let g = y.transpose() * &my;
    let g = Mat::<f64>::from_fn(g.nrows(), g.ncols(), |i, j| 0.5 * (g[(i, j)] + g[(j, i)]));
    let e = g
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| HbmError::Linear(format!("reduced basis Gram matrix: {e:?}")))?;
    let s = e.S();
    let smax = (0..g.nrows()).map(|i| s[i]).fold(0.0, f64::max);
    let keep: Vec<usize> = (0..g.nrows()).filter(|&i| s[i] > 1e-10 * smax).collect();
    let u = e.U();
    let b = Mat::<f64>::from_fn(g.nrows(), keep.len(), |i, c| {
        u[(i, keep[c])] / s[keep[c]].sqrt()
    });
    Ok(&y * &b)
}

/// Pseudo-random number in [-0.5, 0.5) (deterministic LCG).
fn next_random(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
}

/// M-orthonormal columns by modified Gram-Schmidt, twice (stable for the strongly graded columns of a
/// subspace iteration, whose lowest-mode content grows by lambda_max/lambda_min per step); a column that
/// vanishes is replaced by a random one so the block keeps its size.
fn m_gram_schmidt(solver: &LinearSolver, mcc: &[f64], mut y: Mat<f64>, seed: &mut u64) -> Mat<f64> {
    let (n, p) = (y.nrows(), y.ncols());
    let mut my = spmm(solver, mcc, &y);
    for j in 0..p {
        let mut replaced = false;
        loop {
            let norm0: f64 = (0..n)
                .map(|i| y[(i, j)] * my[(i, j)])
                .sum::<f64>()
                .max(0.0)
                .sqrt();
            for _ in 0..2 {
                for c in 0..j {
                    let d: f64 = (0..n).map(|i| y[(i, c)] * my[(i, j)]).sum();
                    for i in 0..n {
                        y[(i, j)] -= d * y[(i, c)];
                        my[(i, j)] -= d * my[(i, c)];
                    }
                }
            }
            let norm: f64 = (0..n)
                .map(|i| y[(i, j)] * my[(i, j)])
                .sum::<f64>()
                .max(0.0)
                .sqrt();
            if norm > 1e-10 * norm0 && norm > 0.0 || replaced {
                let inv = if norm > 0.0 { 1.0 / norm } else { 0.0 };
                for i in 0..n {
                    y[(i, j)] *= inv;
                    my[(i, j)] *= inv;
                }
                break;
            }
            // dependent column: restart it from a random vector
            for i in 0..n {
                y[(i, j)] = next_random(seed);
            }
            let col = Mat::<f64>::from_fn(n, 1, |i, _| y[(i, j)]);
            let mcol = spmm(solver, mcc, &col);
            for i in 0..n {
                my[(i, j)] = mcol[(i, 0)];
            }
            replaced = true;
        }
    }
    y
}

impl ReducedModel {
    /// Build the basis for stability of `problem` at frequencies up to `omega_max`, with the modes of
    /// (K, M(omega_ref)).
    pub fn new(
        problem: &HbmProblem,
        omega_ref: f64,
        omega_max: f64,
        settings: &ReductionSettings,
    ) -> Result<Self, HbmError> {
        let mut model = Self::build(problem, omega_ref, omega_max, settings)?;
        let lin = problem.linear();
        let solver = problem.linear_solver();
        if let Some((m, d)) = lin.mass_damping_at(1, omega_ref) {
            let mut z0 = vec![C64::new(0.0, 0.0); lin.pattern().row_idx().len()];
            lin.values(0, omega_ref, &mut z0);
            model.split = Some(Split {
                k: z0.iter().map(|z| z.re).collect(),
                m_r: model.project_real(solver, &m),
                d_r: model.project_real(solver, &d),
                m,
                d,
            });
        }
        Ok(model)
    }

    fn build(
        problem: &HbmProblem,
        omega_ref: f64,
        omega_max: f64,
        settings: &ReductionSettings,
    ) -> Result<Self, HbmError> {
        let lin = problem.linear();
        let solver = problem.linear_solver();
        let nc = problem.n_free();
        let ne = problem.n_coordinates();
        if !(omega_ref > 0.0 && omega_ref.is_finite() && omega_max.is_finite()) {
            return Err(HbmError::input(
                "stability",
                format!("reference frequency must be positive, got {omega_ref}"),
            ));
        }
        let nnz = lin.pattern().row_idx().len();
        let mut z0 = vec![num_complex::Complex64::new(0.0, 0.0); nnz];
        lin.values(0, omega_ref, &mut z0);
        let kfull: Vec<f64> = z0.iter().map(|z| z.re).collect();
        let kcc = cc_real(solver, &kfull);
        let Some((mfull, _)) = lin.mass_damping_at(1, omega_ref) else {
            return Err(HbmError::input(
                "stability",
                "the linear part provides no mass/damping split (LinearPart::mass_damping_at) for the variational equations",
            ));
        };
        let mcc = cc_real(solver, &mfull);
        let mut wc = Mat::<f64>::zeros(nc, ne);
        for (e, w) in problem.wc().iter().enumerate() {
            for &(i, v) in w {
                wc[(i, e)] += v;
            }
        }
        let requested = settings.modes;
        let full_basis = match requested {
            Some(m) => m + ne >= nc,
            None => nc <= FULL_BASIS_LIMIT,
        };
        if full_basis {
            let k_r = solver.dense_cc_real(&kfull);
            return Ok(Self {
                basis: None,
                k_r,
                w_r: wc,
                split: None,
                info: BasisInfo {
                    free_dofs: nc,
                    size: nc,
                    modes: 0,
                    static_modes: 0,
                    highest_mode: 0.0,
                    cutoff: 0.0,
                },
            });
        }
        // Shifted stiffness K + sigma M (positive definite for K >= 0, M > 0), sparse LU once.
        let sigma = omega_ref * omega_ref;
        let ks: Vec<f64> = kcc
            .iter()
            .zip(mcc.iter())
            .map(|(k, m)| k + sigma * m)
            .collect();
        let pat = solver.cc_pattern();
        let sym = SymbolicLu::try_new(pat.as_ref())
            .map_err(|e| HbmError::Linear(format!("symbolic LU (reduced basis): {e:?}")))?;
        let lu = SparseLu::try_new_with_symbolic(sym, SparseColMatRef::new(pat.as_ref(), &ks))
            .map_err(|e| HbmError::Linear(format!("LU of K + sigma M (reduced basis): {e:?}")))?;
        let solve = |x: &mut Mat<f64>| -> Result<(), HbmError> {
            lu.solve_in_place(x.as_mut());
            if (0..x.ncols()).any(|c| (0..x.nrows()).any(|i| !x[(i, c)].is_finite())) {
                return Err(HbmError::Linear(
                    "K + sigma M is singular (reduced basis)".into(),
                ));
            }
            Ok(())
        };
        let max_modes = requested.unwrap_or(settings.max_modes).min(nc - ne.min(nc));
        let p = (max_modes + 8).min(nc);
        // Subspace iteration (Bathe) on (K + sigma M)^-1 M with Rayleigh-Ritz; deterministic start.
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut x = Mat::<f64>::from_fn(nc, p, |_, _| next_random(&mut seed));
        let mut lam_prev = vec![f64::INFINITY; p];
        let mut lam = vec![0.0; p];
        let mut xr = x.clone();
        for _ in 0..60 {
            let mx = spmm(solver, &mcc, &x);
            let mut y = mx.clone();
            solve(&mut y)?;
            let t = m_gram_schmidt(solver, &mcc, y, &mut seed);
            // Ritz problem in the M-orthonormal basis: (T^T Ks T) z = lambda z.
            let kst = spmm(solver, &ks, &t);
            let kh = t.transpose() * &kst;
            let kh = Mat::<f64>::from_fn(kh.nrows(), kh.ncols(), |i, j| {
                0.5 * (kh[(i, j)] + kh[(j, i)])
            });
            let e = kh
                .self_adjoint_eigen(Side::Lower)
                .map_err(|e| HbmError::Linear(format!("Ritz eigenproblem: {e:?}")))?;
            xr = &t * e.U();
            let np = kh.nrows();
            lam = (0..np).map(|i| e.S()[i]).collect();
            let conv = (0..max_modes.min(np))
                .all(|i| (lam[i] - lam_prev[i]).abs() <= 1e-9 * lam[i].abs().max(sigma));
            lam_prev = lam.clone();
            x = xr.clone();
            if conv {
                break;
            }
        }
        let omegas: Vec<f64> = lam.iter().map(|l| (l - sigma).max(0.0).sqrt()).collect();
        let cutoff = settings
            .cutoff_factor
            .unwrap_or(2.0 * (problem.harmonics() as f64 + 1.0))
            * omega_max;
        let m = match requested {
            Some(m) => m.min(omegas.len()),
            None => omegas
                .iter()
                .take(max_modes)
                .filter(|&&w| w <= cutoff)
                .count()
                .max(settings.min_modes.min(max_modes))
                .min(omegas.len()),
        };
        let mut stat = wc.clone();
        solve(&mut stat)?;
        let mut y = Mat::<f64>::zeros(nc, m + ne);
        for c in 0..m {
            for i in 0..nc {
                y[(i, c)] = xr[(i, c)];
            }
        }
        for c in 0..ne {
            for i in 0..nc {
                y[(i, m + c)] = stat[(i, c)];
            }
        }
        let my = spmm(solver, &mcc, &y);
        let t = m_orthonormal(&y, &my)?;
        let kt = spmm(solver, &kcc, &t);
        let k_r = t.transpose() * &kt;
        let w_r = t.transpose() * &wc;
        let r = t.ncols();
        Ok(Self {
            basis: Some(t),
            k_r,
            w_r,
            split: None,
            info: BasisInfo {
                free_dofs: nc,
                size: r,
                modes: m,
                static_modes: r - m.min(r),
                highest_mode: if m > 0 { omegas[m - 1] } else { 0.0 },
                cutoff: if requested.is_some() { 0.0 } else { cutoff },
            },
        })
    }

    pub fn info(&self) -> &BasisInfo {
        &self.info
    }

    /// Project real values on the full pattern onto the basis (dense r x r).
    fn project_real(&self, solver: &LinearSolver, full: &[f64]) -> Mat<f64> {
        match &self.basis {
            None => solver.dense_cc_real(full),
            Some(t) => {
                let at = spmm(solver, &cc_real(solver, full), t);
                t.transpose() * &at
            }
        }
    }

    /// Project complex values on the full pattern onto the basis: (Re, Im) parts, r x r each.
    fn project_complex(&self, solver: &LinearSolver, full: &[C64]) -> (Mat<f64>, Mat<f64>) {
        let re: Vec<f64> = full.iter().map(|z| z.re).collect();
        let im: Vec<f64> = full.iter().map(|z| z.im).collect();
        (
            self.project_real(solver, &re),
            self.project_real(solver, &im),
        )
    }

    /// Hill stability of the orbit with unknowns `x` (of `problem`'s configured formulation) at `omega`,
    /// `lambda`; see the module documentation.
    pub fn stability(
        &self,
        problem: &HbmProblem,
        omega: f64,
        x: &[f64],
        lambda: f64,
    ) -> Result<Stability, HbmError> {
        self.stability_sized(problem, omega, x, lambda, 0)
            .map(|(s, _)| s)
    }

    /// As [`Self::stability`], with the first Krylov space of `krylov_start` vectors (0: the default; a
    /// continuation passes the size its previous point needed, so that a point costs one Ritz check
    /// instead of one per growth step); returns the size used.
    pub(crate) fn stability_sized(
        &self,
        problem: &HbmProblem,
        omega: f64,
        x: &[f64],
        lambda: f64,
        krylov_start: usize,
    ) -> Result<(Stability, usize), HbmError> {
        // The Hill pencil on the basis: the linear part per harmonic and the contact terms of the elements
        // whose force varies along the orbit.
        let linear = self.harmonic_matrices(problem, omega)?;
        let contacts = Contacts::along_orbit(problem, &self.w_r, omega, x, lambda)?;
        let pencil = HillPencil::new(linear, contacts, omega);
        // The exponents of the fundamental strip by shift-invert TOAR on the Woodbury factor of Q(s); at
        // most 2r exponents (one per family), an exponent is missed only beyond the converged radius.
        let wanted = 2 * pencil.basis_size();
        let found = ShiftInvert::new(&pencil, self.basis.is_some())?
            .strip_exponents(wanted, krylov_start)?;
        let mut exponents = found.exponents;
        if exponents.is_empty() && 2 * pencil.n_rows() <= DENSE_FALLBACK {
            // Every exponent lies beyond the converged radius: the basis' modes are far above the highest
            // harmonic (a quasi-statically driven structure, e.g. a one-way cargo on its saddles), so no
            // copy of an exponent falls into the strip. The reduced pencil is small then: all its
            // eigenvalues densely, selected by the dense method's rule.
            exponents = pencil.dense_exponents()?;
        }
        exponents.truncate(wanted);
        let stability = Stability::from_exponents(exponents, omega, Some(found.radius));
        Ok((stability, found.krylov_size))
    }

    /// The linear part on the basis per harmonic k = 0..=H at `omega`: Z_k, and M_k, D_k of
    /// `mass_damping_at(k, omega)` (re-projected only when they change with k).
    fn harmonic_matrices(
        &self,
        problem: &HbmProblem,
        omega: f64,
    ) -> Result<HarmonicMatrices, HbmError> {
        let lin = problem.linear();
        let solver = problem.linear_solver();
        let h = problem.harmonics();
        let r = self.k_r.nrows();
        let nnz = lin.pattern().row_idx().len();
        let mut zbuf = vec![C64::new(0.0, 0.0); nnz];
        let mut zk = Vec::with_capacity(h + 1);
        let mut mk: Vec<Mat<f64>> = Vec::with_capacity(h + 1);
        let mut dk: Vec<Mat<f64>> = Vec::with_capacity(h + 1);
        let mut last: Option<(Vec<f64>, Vec<f64>)> = None;
        for k in 0..=h {
            lin.values(k, omega, &mut zbuf);
            let Some(md) = lin.mass_damping_at(k, omega) else {
                return Err(HbmError::input(
                    "stability",
                    "the linear part provides no mass/damping split (LinearPart::mass_damping_at) for Hill's method",
                ));
            };
            let kw = k as f64 * omega;
            // A constant K, M, D (checked on the values, O(nnz)): the projection is the combination of the
            // projected matrices. Projecting Z_k costs 2 n_c r^2 per part and harmonic (the 1000-DOF chain,
            // r = 52, H = 15: ~170 Mflop per point).
            if let Some(sp) = self
                .split
                .as_ref()
                .filter(|sp| md.0 == sp.m && md.1 == sp.d && is_kmd(&zbuf, sp, kw))
            {
                let zr =
                    Mat::<f64>::from_fn(r, r, |i, j| self.k_r[(i, j)] - kw * kw * sp.m_r[(i, j)]);
                let zi = Mat::<f64>::from_fn(r, r, |i, j| kw * sp.d_r[(i, j)]);
                zk.push((zr, zi));
                mk.push(sp.m_r.clone());
                dk.push(sp.d_r.clone());
                continue;
            }
            zk.push(self.project_complex(solver, &zbuf));
            if last.as_ref() == Some(&md) && k > 0 {
                mk.push(mk[k - 1].clone());
                dk.push(dk[k - 1].clone());
            } else {
                mk.push(self.project_real(solver, &md.0));
                dk.push(self.project_real(solver, &md.1));
                last = Some(md);
            }
        }
        Ok(HarmonicMatrices {
            z: zk,
            m: mk,
            d: dk,
        })
    }
}

/// Largest first-order size 2 r (2H+1) of the reduced Hill pencil solved densely when Arnoldi finds no
/// exponent within its radius.
const DENSE_FALLBACK: usize = 2000;
