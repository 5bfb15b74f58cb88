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
//! "Stability").
//!
//! Hill pencil: `Q(lambda) = lambda^2 Mt + lambda Ct + J` on the harmonic-major coefficients (r per block)
//! with `Mt = blockdiag(M_k)`, `Ct = 2 Nabla (x) M_k + blockdiag(D_k) + W A_v W^T` and J the harmonic
//! balance Jacobian (block k uses `Z_k(w)` and `mass_damping_at(k, w)`). Its first-order form H has the
//! shift-invert `(H - s)^-1 [v1; v2] = [x1; v1 + s x1]` with `Q(s) x1 = -Mt v2 - (Ct + s Mt) v1`, so one
//! factorisation of the real matrix Q(s) serves all Arnoldi steps. Q(s) = L(s) + W~ G W~^T (L block
//! diagonal per harmonic, the contacts of rank n_e (2H+1)) is factorised by Woodbury: an LU of every
//! harmonic block of L and one of I + G W~^T L^-1 W~, size n_e (2H+1). The selection by smallest |Im| is
//! the dense method's (not Lazarus & Thomas' eigenvector weights), so that the fast and the dense verdicts
//! can be compared one to one. Elements whose force is constant along the orbit (contacts open over the
//! whole period) contribute nothing to Q and are left out of the Woodbury factor.
//!
//! Arnoldi (as the two-level orthogonal TOAR, which stores the Krylov vectors of the first-order pencil
//! through one basis of their halves; classical Gram-Schmidt, re-orthogonalised by the DGKS criterion)
//! converges to the eigenvalues nearest the shift first. For a reduced basis the shift is s = 0.4 w on
//! the positive real axis (regular for a stable linear part, also at a fold where J is singular); a full
//! basis (a small model, whose 2r exponents are usually all found by count) keeps s = 0. With Re_c the
//! largest real part found in the
//! fundamental strip |Im| <= 0.55 w (0.55, as the truncation puts a period-doubling pair slightly outside
//! w/2), the Krylov space grows until 2r exponents are found or the converged radius R around s reaches
//! both |s - min(Re_c, 0) + 0.55 i w| and |0.8 w - s + 0.55 i w|: then every exponent of the strip with
//! Re >= min(Re_c, 0) lies inside, so the verdict and the critical exponent are those of the whole strip,
//! and unstable exponents are found up to Re = 0.8 w at the strip's edges (multipliers up to ~150; with
//! s = 0.4 w up to 1.08 w on the real axis). R is reported as `Stability::search_radius` (measured from
//! s). Unlike a disc around 0, the one around 0.4 w holds only the strip's copy of the lightly damped
//! exponents near the axis, so fewer Ritz values must converge.
//!
//! Reduced basis (only when the free DOFs exceed [`FULL_BASIS_LIMIT`]): the lowest modes of (K, M) plus the
//! static modes `(K + sigma M)^-1 W` of the contact coordinates (residual flexibility, MacNeal/Rubin; the
//! Craig-Bampton idea with free-interface modes), M-orthonormalised. The contact coordinates are
//! reproduced exactly at zero frequency, so the stiffening of a closed contact is represented; modes above
//! the cut-off enter quasi-statically. The shift sigma = omega_ref^2 makes the static modes exist for
//! floating bodies (singular K). Models up to [`FULL_BASIS_LIMIT`] free DOFs use all DOFs: there the
//! exponents are those of the dense Hill matrix.

use crate::error::HbmError;
use crate::krylov::{dot, gemm, Toar, FAER_MIN_GS};
use crate::linear::{LinearSolver, SmallLu, FAER_MIN};
use crate::newton::is_well_conditioned;
use crate::problem::HbmProblem;
use crate::stability::{sort_as_hill, Stability};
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
        let ne = problem.n_elements();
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
        let lin = problem.linear();
        let solver = problem.linear_solver();
        let h = problem.harmonics();
        let nco = 2 * h + 1;
        let r = self.k_r.nrows();
        let ne = problem.n_elements();
        let nr = r * nco;
        // per-harmonic reduced Z_k, M_k, D_k (re-projected only when they change with k)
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
        let coords = problem.element_coordinates(omega, x, lambda)?;
        // An element whose force is constant along the orbit (a contact open over the whole period, as the
        // AFT samples it: dF/dG = 0) adds nothing to Q(lambda); the contact terms and the Woodbury factor
        // below run over the other elements only (the benchmark chain: 4 of 12 contacts close).
        let mut afts = Vec::with_capacity(ne);
        let mut velocity = Vec::with_capacity(ne);
        let mut active = Vec::with_capacity(ne);
        for (e, el) in problem.elements().iter().enumerate() {
            let a = problem.element_aft(e, &coords[e], omega, true);
            if a.jac.iter().chain(&a.jac_velocity).any(|&g| g != 0.0) {
                afts.push(a);
                velocity.push(el.law.velocity_dependent());
                active.push(e);
            }
        }
        let ne = active.len();
        let w_r = Mat::<f64>::from_fn(r, ne, |i, c| self.w_r[(i, active[c])]);
        // Per harmonic k the rows [off_k, off_k + s_k) (s_0 = r, s_k = 2r): blocks of Mt, Ct (linear part)
        // and the real form of Z_k; the contact terms are W~ G W~^T with W~ = I (x) W_r.
        // (block0: index of harmonic k's first block of r coefficients)
        let block0 = |k: usize| if k == 0 { 0 } else { 2 * k - 1 };
        let off = |k: usize| block0(k) * r;
        let size = |k: usize| if k == 0 { r } else { 2 * r };
        let mut mblk = Vec::with_capacity(h + 1);
        let mut cblk = Vec::with_capacity(h + 1);
        let mut zblk = Vec::with_capacity(h + 1);
        for k in 0..=h {
            let (zr, zi) = &zk[k];
            let (m, d) = (&mk[k], &dk[k]);
            let kw = k as f64 * omega;
            let sk = size(k);
            let mut mb = Mat::<f64>::zeros(sk, sk);
            let mut cb = Mat::<f64>::zeros(sk, sk);
            let mut zb = Mat::<f64>::zeros(sk, sk);
            for blk in 0..sk / r {
                for i in 0..r {
                    for c in 0..r {
                        mb[(blk * r + i, blk * r + c)] = m[(i, c)];
                        cb[(blk * r + i, blk * r + c)] = d[(i, c)];
                        zb[(blk * r + i, blk * r + c)] = zr[(i, c)];
                    }
                }
            }
            if k > 0 {
                for i in 0..r {
                    for c in 0..r {
                        // [Re; -Im] rows of Z (c - i s): [[Zr, Zi], [-Zi, Zr]]
                        zb[(i, r + c)] = zi[(i, c)];
                        zb[(r + i, c)] = -zi[(i, c)];
                        // 2 Nabla M: Nabla (c, s) -> k w (s, -c)
                        cb[(i, r + c)] += 2.0 * kw * m[(i, c)];
                        cb[(r + i, c)] -= 2.0 * kw * m[(i, c)];
                    }
                }
            }
            mblk.push(mb);
            cblk.push(cb);
            zblk.push(zb);
        }
        let nq = ne * nco;
        // index of the contact unknown (block b, element e)
        let ci = |b: usize, e: usize| b * ne + e;
        // W~^T v and W~ y
        let wt = |v: &[f64], out: &mut [f64]| {
            if r >= FAER_MIN {
                faer::linalg::matmul::matmul(
                    faer::MatMut::from_column_major_slice_mut(out, ne, nco),
                    faer::Accum::Replace,
                    w_r.transpose(),
                    faer::MatRef::from_column_major_slice(v, r, nco),
                    1.0,
                    faer::Par::Seq,
                );
            } else {
                for b in 0..nco {
                    for e in 0..ne {
                        out[ci(b, e)] = dot(w_r.col_as_slice(e), &v[b * r..(b + 1) * r]);
                    }
                }
            }
        };
        // G(s) = blockdiag_e(dF_e/dG + s dF_e/dG'): one dense (2H+1)^2 block per element (row-major); in the
        // contact-index layout it couples only (b, e) with (b', e), so products with it cost n_e (2H+1)^2
        // per vector instead of (n_e (2H+1))^2.
        let gmat = |s: f64| -> Vec<Vec<f64>> {
            afts.iter()
                .enumerate()
                .map(|(e, a)| {
                    if velocity[e] {
                        a.jac
                            .iter()
                            .zip(&a.jac_velocity)
                            .map(|(g, gv)| g + s * gv)
                            .collect()
                    } else {
                        a.jac.clone()
                    }
                })
                .collect()
        };
        // y = G t in the contact-index layout
        let apply_g = |g: &[Vec<f64>], t: &[f64], y: &mut [f64]| {
            let mut te = vec![0.0; nco];
            for (e, ge) in g.iter().enumerate() {
                for (cb, x) in te.iter_mut().enumerate() {
                    *x = t[ci(cb, e)];
                }
                for (rb, row) in ge.chunks_exact(nco).enumerate() {
                    y[ci(rb, e)] = dot(row, &te);
                }
            }
        };
        // Factor Q(s) = L(s) + W~ G(s) W~^T by Woodbury: LU of every L_k(s) and of C = I + G S,
        // S = W~^T L^-1 W~ (block diagonal per harmonic); s = 0 unless singular (an exact fold).
        struct Factored {
            shift: f64,
            l: Vec<SmallLu<f64>>,
            /// L_k^-1 W_k (s_k x ne nb_k) per harmonic
            lw: Vec<Mat<f64>>,
            g: Vec<Vec<f64>>,
            c: SmallLu<f64>,
        }
        let pivots_ok = |lu: &SmallLu<f64>, tol: f64| {
            let (mind, maxd) = lu.pivot_range();
            maxd == 0.0 || is_well_conditioned(mind, tol * maxd)
        };
        let factor = |s: f64| -> Option<Factored> {
            let mut l = Vec::with_capacity(h + 1);
            let mut lw = Vec::with_capacity(h + 1);
            for k in 0..=h {
                let sk = size(k);
                let q = Mat::<f64>::from_fn(sk, sk, |a, b| {
                    zblk[k][(a, b)] + s * cblk[k][(a, b)] + s * s * mblk[k][(a, b)]
                });
                // blocked LU and triangular solves for L_k^-1 W_k (faer) from order FAER_MIN on
                let blocked = (sk >= FAER_MIN).then(|| q.partial_piv_lu());
                let f = match &blocked {
                    Some(lu) => SmallLu::from_faer(lu),
                    None => {
                        SmallLu::new(sk, q.col_iter().flat_map(|c| c.iter().copied()).collect())
                    }
                };
                if !pivots_ok(&f, 1e-13) {
                    return None;
                }
                let nb = sk / r;
                let mut w = Mat::<f64>::zeros(sk, ne * nb);
                for blk in 0..nb {
                    for e in 0..ne {
                        for i in 0..r {
                            w[(blk * r + i, blk * ne + e)] = w_r[(i, e)];
                        }
                    }
                }
                match &blocked {
                    Some(lu) => lu.solve_in_place(w.as_mut()),
                    None => {
                        for c in 0..w.ncols() {
                            f.solve_in_place(w.col_as_slice_mut(c));
                        }
                    }
                }
                l.push(f);
                lw.push(w);
            }
            let g = gmat(s);
            // S: within harmonic k, S[(b, e), (b', e')] = W_r[:, e] . (L_k^-1 W_k)[rows of b, col (b', e')]
            let mut sm = Mat::<f64>::zeros(nq, nq);
            for k in 0..=h {
                let b0 = block0(k);
                let nb = size(k) / r;
                for bl in 0..nb {
                    for e in 0..ne {
                        for bc in 0..nb {
                            for e2 in 0..ne {
                                let v: f64 = (0..r)
                                    .map(|i| w_r[(i, e)] * lw[k][(bl * r + i, bc * ne + e2)])
                                    .sum();
                                sm[(ci(b0 + bl, e), ci(b0 + bc, e2))] = v;
                            }
                        }
                    }
                }
            }
            // C = I + G S (column-major for the LU): per element e, the rows (., e) of C are G_e times the
            // same rows of S, one (2H+1) x (2H+1) by (2H+1) x n_q product each
            let mut cm = vec![0.0; nq * nq];
            for (e, ge) in g.iter().enumerate() {
                let se = Mat::<f64>::from_fn(nco, nq, |cb, b| sm[(ci(cb, e), b)]);
                let ce = faer::MatRef::from_row_major_slice(ge, nco, nco) * &se;
                for b in 0..nq {
                    for rb in 0..nco {
                        cm[b * nq + ci(rb, e)] = ce[(rb, b)];
                    }
                }
            }
            for b in 0..nq {
                cm[b * nq + b] += 1.0;
            }
            let c = if nq >= FAER_MIN {
                SmallLu::blocked(faer::MatRef::from_column_major_slice(&cm, nq, nq))
            } else {
                SmallLu::new(nq, cm)
            };
            if !pivots_ok(&c, 1e-13) {
                return None;
            }
            Some(Factored {
                shift: s,
                l,
                lw,
                g,
                c,
            })
        };
        // The shift. A reduced basis holds modes up to 2 (H+1) w whose copies never enter the strip, so the
        // converged radius decides when Arnoldi stops; there s = 0.4 w on the positive real axis: a disc
        // around it that reaches the strip's corners on the imaginary axis (|Im| = 0.55 w) covers the right
        // half of the strip up to Re = 0.8 w (1.08 w on the real axis), but of the lightly damped exponents
        // just left of the axis only the copy in the strip (a disc around 0 reaching as far right also
        // holds lambda +- i w), so fewer Ritz values must converge (the 1000-DOF chain: 90 Krylov vectors
        // instead of 135). Q(s) is regular there for a stable linear part, also at a fold, where J is
        // singular. A full basis (a small model) usually finds all 2r exponents, by count, before any
        // radius is reached, and they converge fastest around s = 0 (the NLvib example: 24 vectors at
        // every point, against 24-28 around 0.4 w); there the shift moves off 0 only at an exact fold.
        let centre = if self.basis.is_some() {
            STRIP_SHIFT
        } else {
            0.0
        };
        // (nudged by 1e-3 of the centre, or of w around 0, where Q(s) is singular)
        let nudge = if centre > 0.0 { centre } else { 1.0 };
        let Some(fac) = [0.0, -1e-3, 1e-3]
            .into_iter()
            .find_map(|d| factor((centre + d * nudge) * omega))
        else {
            return Err(HbmError::Linear(
                "Hill matrix: J + s Ct + s^2 Mt singular for every trial shift".into(),
            ));
        };
        let shift = fac.shift;
        let dim = 2 * nr;
        // A constant linear part has the same M_k, D_k in every harmonic: the products with them then take
        // all harmonic blocks at once (r x r times r x (2H+1)).
        let uniform = (1..=h).all(|k| mk[k] == mk[0] && dk[k] == dk[0]);
        // work vectors of the operator, allocated once per point
        let scratch =
            std::cell::RefCell::new((vec![0.0; nr], vec![0.0; nr], vec![0.0; nq], vec![0.0; nq]));
        let op = |v1: &[f64], v2: &[f64], x1: &mut [f64]| {
            let sc = &mut *scratch.borrow_mut();
            let (a, zs, t, y) = (&mut sc.0[..], &mut sc.1[..], &mut sc.2[..], &mut sc.3[..]);
            // rhs = -Mt v2 - (Ct + s Mt) v1 with Ct = blockdiag(D_k) + 2 Nabla (x) M_k: per harmonic
            // -(M_k a + D_k v1) with a = v2 + s v1 + 2 k w (v1_s, -v1_c) in the (cosine, sine) rows
            for ((x, p), q) in a.iter_mut().zip(v2).zip(v1) {
                *x = p + shift * q;
            }
            for k in 1..=h {
                let (o, kw2) = (off(k), 2.0 * k as f64 * omega);
                for i in 0..r {
                    a[o + i] += kw2 * v1[o + r + i];
                    a[o + r + i] -= kw2 * v1[o + i];
                }
            }
            if uniform {
                gemm(zs, false, &mk[0], a, nco, -1.0);
                gemm(zs, true, &dk[0], v1, nco, -1.0);
            } else {
                for k in 0..=h {
                    let (o, sk) = (off(k), size(k));
                    let nb = sk / r;
                    gemm(&mut zs[o..o + sk], false, &mk[k], &a[o..o + sk], nb, -1.0);
                    gemm(&mut zs[o..o + sk], true, &dk[k], &v1[o..o + sk], nb, -1.0);
                }
            }
            if velocity.iter().any(|&x| x) {
                wt(v1, t);
                for (e, a) in afts.iter().enumerate() {
                    if !velocity[e] {
                        continue;
                    }
                    for rb in 0..nco {
                        let f: f64 = (0..nco)
                            .map(|cb| a.jac_velocity[rb * nco + cb] * t[ci(cb, e)])
                            .sum();
                        for i in 0..r {
                            zs[rb * r + i] -= w_r[(i, e)] * f;
                        }
                    }
                }
            }
            // x1 = Q(s)^-1 rhs (Woodbury): L^-1 rhs - (L^-1 W~) C^-1 G W~^T L^-1 rhs
            for k in 0..=h {
                let (o, sk) = (off(k), size(k));
                fac.l[k].solve_in_place(&mut zs[o..o + sk]);
            }
            wt(zs, t);
            apply_g(&fac.g, t, y);
            fac.c.solve_in_place(y);
            x1.copy_from_slice(zs);
            for k in 0..=h {
                let (o, sk) = (off(k), size(k));
                let (b0, nb) = (block0(k), sk / r);
                gemm(
                    &mut x1[o..o + sk],
                    true,
                    &fac.lw[k],
                    &y[b0 * ne..(b0 + nb) * ne],
                    1,
                    -1.0,
                );
            }
        };
        // At most 2r exponents (one per family); an exponent is missed only beyond the converged radius
        // (module docs).
        let wanted = 2 * r;
        let mut arnoldi = Toar::new(nr, shift);
        // A small model wants few exponents: 2r + 20 vectors find them. The previous point's size is used
        // only for long Krylov vectors, where each Ritz check (an eigen-solve of the Hessenberg matrix)
        // costs milliseconds; small pencils restart from the default, which a size carried along a branch
        // would only ever raise.
        let default_first = (wanted + 20).min(KRYLOV_START);
        let first = if nr >= FAER_MIN_GS {
            krylov_start.max(default_first)
        } else {
            default_first
        };
        let mut m = dim.min(first);
        loop {
            arnoldi.extend_to(m, &op);
            let (sel, radius, in_strip) = strip_selection(arnoldi.converged()?, omega);
            // Converged: every exponent of the strip with Re >= min(Re_c, 0) lies within the radius, Re_c
            // the largest real part found in the strip: the verdict and the critical exponent are those
            // of the whole strip.
            let re_c = sel
                .iter()
                .filter(|l| l.1.abs() <= STRIP_HALF_WIDTH * omega)
                .map(|l| l.0)
                .reduce(f64::max)
                .map_or(0.0, |re| re.min(0.0));
            // ... and the right half of the strip is covered up to Re = RE_COVERED w at its edges
            let needed = (shift - re_c)
                .hypot(STRIP_HALF_WIDTH * omega)
                .max((RE_COVERED * omega - shift).hypot(STRIP_HALF_WIDTH * omega));
            let done = in_strip >= wanted || radius >= needed || arnoldi.len() >= dim;
            if done || arnoldi.exhausted() {
                let mut sel = sel;
                if sel.is_empty() && dim <= DENSE_FALLBACK {
                    // Every exponent lies beyond the converged radius: the basis' modes are far above the
                    // highest harmonic (a quasi-statically driven structure, e.g. a one-way cargo on its
                    // saddles), so no copy of an exponent falls into the strip. The reduced pencil is small
                    // then: all its eigenvalues densely, selected by the dense method's rule.
                    sel = dense_exponents(&mblk, &cblk, &zblk, &afts, &velocity, &w_r, h, r)?;
                }
                sel.truncate(wanted);
                let size = arnoldi.len();
                return Ok((Stability::from_exponents(sel, omega, Some(radius)), size));
            }
            m = dim.min(m + (m / KRYLOV_GROWTH).max(4));
        }
    }
}

/// Largest first size of the Krylov space (2r + 20 below it); it grows by 1/[`KRYLOV_GROWTH`] (at least 4
/// vectors) until the convergence test of [`ReducedModel::stability`] holds. Each test is a dense
/// eigen-solve of the Hessenberg matrix (O(m^3)); a continuation starts from the previous point's size, so
/// small steps cost little.
const KRYLOV_START: usize = 40;
const KRYLOV_GROWTH: usize = 16;

/// Shift of the Arnoldi spectral transformation for a reduced basis, in units of omega (see
/// [`ReducedModel::stability`]).
const STRIP_SHIFT: f64 = 0.4;

/// Real part, in units of omega, up to which unstable exponents at the strip's edges |Im| = 0.55 w lie
/// within the converged radius (multipliers up to exp(0.8 2 pi) ~ 150).
const RE_COVERED: f64 = 0.8;

/// Half width of the fundamental strip in units of omega as the exponents are counted: 0.55, not 0.5, as
/// the truncated Hill matrix puts the pair of a period-doubling multiplier slightly outside |Im| = w/2.
const STRIP_HALF_WIDTH: f64 = 0.55;

/// Largest first-order size 2 r (2H+1) of the reduced Hill pencil solved densely when Arnoldi finds no
/// exponent within its radius.
const DENSE_FALLBACK: usize = 2000;

/// All eigenvalues of the reduced Hill pencil lambda^2 Mt + lambda Ct + J (J = blockdiag Z_k + W~ G W~^T,
/// Ct with the contact velocity terms), linearised as [[0, I], [-Mt^-1 J, -Mt^-1 Ct]], sorted as the dense
/// method sorts them (smallest |Im| first, then largest Re).
#[allow(clippy::too_many_arguments)]
fn dense_exponents(
    mblk: &[Mat<f64>],
    cblk: &[Mat<f64>],
    zblk: &[Mat<f64>],
    afts: &[crate::problem::ElementAft],
    velocity: &[bool],
    w_r: &Mat<f64>,
    h: usize,
    r: usize,
) -> Result<Vec<(f64, f64)>, HbmError> {
    let nco = 2 * h + 1;
    let nr = r * nco;
    let off = |k: usize| if k == 0 { 0 } else { (2 * k - 1) * r };
    let (mut j, mut ct) = (Mat::<f64>::zeros(nr, nr), Mat::<f64>::zeros(nr, nr));
    for k in 0..=h {
        let o = off(k);
        let sk = zblk[k].nrows();
        for a in 0..sk {
            for c in 0..sk {
                j[(o + a, o + c)] = zblk[k][(a, c)];
                ct[(o + a, o + c)] = cblk[k][(a, c)];
            }
        }
    }
    // contact terms: rows of harmonic block b are b r .. b r + r
    for (e, a) in afts.iter().enumerate() {
        for rb in 0..nco {
            for cb in 0..nco {
                let g = a.jac[rb * nco + cb];
                let gv = if velocity[e] {
                    a.jac_velocity[rb * nco + cb]
                } else {
                    0.0
                };
                if g == 0.0 && gv == 0.0 {
                    continue;
                }
                for i in 0..r {
                    for i2 in 0..r {
                        let w = w_r[(i, e)] * w_r[(i2, e)];
                        j[(rb * r + i, cb * r + i2)] += w * g;
                        ct[(rb * r + i, cb * r + i2)] += w * gv;
                    }
                }
            }
        }
    }
    let mut a = Mat::<f64>::zeros(2 * nr, 2 * nr);
    for k in 0..=h {
        let (o, sk) = (off(k), mblk[k].nrows());
        let lu = mblk[k].partial_piv_lu();
        let mut rhs_j = j.subrows(o, sk).to_owned();
        let mut rhs_c = ct.subrows(o, sk).to_owned();
        lu.solve_in_place(rhs_j.as_mut());
        lu.solve_in_place(rhs_c.as_mut());
        for x in 0..sk {
            for c in 0..nr {
                a[(nr + o + x, c)] = -rhs_j[(x, c)];
                a[(nr + o + x, nr + c)] = -rhs_c[(x, c)];
            }
        }
    }
    for i in 0..nr {
        a[(i, nr + i)] = 1.0;
    }
    let eig: Vec<C64> = a
        .eigenvalues()
        .map_err(|e| HbmError::Linear(format!("reduced Hill eigenvalues: {e:?}")))?;
    let mut sel: Vec<(f64, f64)> = eig
        .iter()
        .filter(|z| z.re.is_finite() && z.im.is_finite())
        .map(|z| (z.re, z.im))
        .collect();
    sort_as_hill(&mut sel);
    Ok(sel)
}

/// Selected exponents (Re, Im), the converged radius, and how many lie in the strip.
type RitzSelection = (Vec<(f64, f64)>, f64, usize);

/// The converged exponents within the radius as the dense method selects them: smallest |Im| first (the
/// truncated Hill matrix puts the pair of a period-doubling multiplier slightly outside |Im| = w/2, so the
/// strip is not cut sharply), then largest Re; with the radius and how many lie in the strip
/// |Im| <= 0.55 omega.
fn strip_selection((within, radius): (Vec<C64>, f64), omega: f64) -> RitzSelection {
    let mut sel: Vec<(f64, f64)> = within.iter().map(|l| (l.re, l.im)).collect();
    sort_as_hill(&mut sel);
    let in_strip = sel
        .iter()
        .filter(|l| l.1.abs() <= STRIP_HALF_WIDTH * omega)
        .count();
    (sel, radius, in_strip)
}
