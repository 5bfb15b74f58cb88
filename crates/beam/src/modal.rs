//! Modal analysis: K phi = omega^2 M phi on the free DOFs.
//!
//! Small models: dense, Cholesky M = L L^T and the symmetric eigenproblem of L^-1 K L^-T (faer).
//! Large models: subspace iteration with a shift, X <- (K + s M)^-1 M X and Rayleigh-Ritz, using one sparse
//! Cholesky factorisation. s = 0 when the model has no rigid-body motion; otherwise s > 0 keeps K + s M
//! positive definite, so free-free rigid modes are found like any other mode (a block method, so their
//! multiplicity is no problem).

use crate::assembly::{for_each_entry, sparse_from_triplets, sparse_mul, Assembly, SparseMatrix};
use crate::error::SolveError;
use faer::linalg::solvers::Solve;
use faer::sparse::Triplet;
use faer::{Mat, Par, Side};
use nalgebra::{DMatrix, SymmetricEigen};

/// One natural mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// 1-based, ascending frequency.
    pub index: usize,
    /// Circular frequency, rad/s (sqrt of the eigenvalue, negative round-off clipped to 0).
    pub omega: f64,
    pub frequency_hz: f64,
    /// Rigid-body mode (one of the motions no support or spring restrains).
    pub rigid: bool,
    /// Eigenvalue omega^2 as computed (may be slightly negative for rigid modes).
    pub eigenvalue: f64,
    /// Mass-normalised shape over all DOFs (phi^T M phi = 1, zero at fixed DOFs).
    pub shape: Vec<f64>,
}

/// Which eigensolver produced the result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EigenMethod {
    Dense,
    /// Subspace iteration: iterations used, shift s, and the largest final relative residual.
    SubspaceIteration {
        iterations: usize,
        shift: f64,
        residual: f64,
    },
}

#[derive(Debug, Clone, PartialEq)]
pub struct ModalSolution {
    pub modes: Vec<Mode>,
    /// Number of rigid-body motions of the model (free DOFs).
    pub rigid_count: usize,
    pub method: EigenMethod,
}

/// Settings of [`Assembly::modal_with`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModalOptions {
    /// Number of lowest modes wanted (rigid ones included).
    pub modes: usize,
    /// Use the dense solver up to this many free DOFs.
    pub dense_limit: usize,
    /// Relative residual ||K x - lambda M x|| / ((|lambda| + lambda_N) ||M x||) for convergence.
    pub tolerance: f64,
    pub max_iterations: usize,
}

impl ModalOptions {
    pub fn new(modes: usize) -> Self {
        ModalOptions {
            modes,
            dense_limit: 1500,
            tolerance: 1e-10,
            max_iterations: 500,
        }
    }
}

impl Assembly {
    /// The lowest `modes` natural modes (dense or sparse solver chosen by size).
    pub fn modal(&self, modes: usize) -> Result<ModalSolution, SolveError> {
        self.modal_with(ModalOptions::new(modes))
    }

    /// Modal analysis with explicit options.
    pub fn modal_with(&self, opt: ModalOptions) -> Result<ModalSolution, SolveError> {
        if opt.modes == 0 {
            return Err(SolveError::Invalid("modes must be >= 1, got 0".into()));
        }
        let part = self.partition();
        let nf = part.free.len();
        if nf == 0 {
            return Err(SolveError::Invalid("the model has no free DOFs".into()));
        }
        let rigid_count = self.unrestrained_motions().0.len();
        let kff = part.reduce(&self.stiffness);
        let mff = part.reduce(&self.mass);
        let nmodes = opt.modes.min(nf);
        let dense = nf <= opt.dense_limit || 2 * nmodes + 8 >= nf;
        // Memory before anything is allocated: dense K, M, work and vectors (4 n^2), or the subspace
        // iteration's blocks (about 6 n (2 m + 8)); refused beyond the limit with the estimate.
        let (nf64, m64) = (nf as f64, nmodes as f64);
        let bytes = 8.0
            * if dense {
                4.0 * nf64 * nf64
            } else {
                6.0 * nf64 * (2.0 * m64 + 8.0)
            };
        let limit = crate::model::max_memory_bytes();
        if bytes > limit {
            return Err(SolveError::Invalid(format!(
                "modes: {nmodes} modes of {nf} free DOFs ({} eigensolver) need about {}; the limit is {} \
                 (set {} to raise it)",
                if dense { "dense" } else { "subspace" },
                crate::model::memory_text(bytes),
                crate::model::memory_text(limit),
                crate::model::MAX_MEMORY_VAR
            )));
        }
        let (values, vectors, method) = if dense {
            let (v, x) = dense_eigen(
                &kff,
                &mff,
                nmodes,
                default_shift(&kff, &mff, rigid_count > 0),
            )?;
            (v, x, EigenMethod::Dense)
        } else {
            subspace_iteration(&kff, &mff, nmodes, rigid_count > 0, &opt)?
        };
        let modes = values
            .iter()
            .zip(vectors)
            .enumerate()
            .map(|(k, (&lambda, x))| {
                let omega = lambda.max(0.0).sqrt();
                Mode {
                    index: k + 1,
                    omega,
                    frequency_hz: omega / (2.0 * std::f64::consts::PI),
                    rigid: k < rigid_count,
                    eigenvalue: lambda,
                    shape: part.expand(&x, &[]),
                }
            })
            .collect();
        Ok(ModalSolution {
            modes,
            rigid_count,
            method,
        })
    }
}

fn to_dense(a: &SparseMatrix) -> Mat<f64> {
    let n = a.nrows();
    let mut d = Mat::<f64>::zeros(n, n);
    let col_ptr = a.symbolic().col_ptr();
    let rows = a.symbolic().row_idx();
    let vals = a.val();
    for j in 0..n {
        for k in col_ptr[j]..col_ptr[j + 1] {
            d[(rows[k], j)] += vals[k];
        }
    }
    d
}

type Eigenpairs = (Vec<f64>, Vec<Vec<f64>>);
type SubspaceResult = (Vec<f64>, Vec<Vec<f64>>, EigenMethod);

/// Dense inverse formulation: with A = K + s M = L L^T, the eigenpairs of B = L^-1 M L^-T are
/// nu = 1 / (lambda + s). The lowest modes are the dominant ones of B, so the backward-stable dense
/// eigensolver's error eps * ||B|| is small relative to them (the direct form L_M^-1 K L_M^-T would carry
/// an absolute error eps * lambda_max, which swamps the first modes of a fine mesh).
fn dense_eigen(
    k: &SparseMatrix,
    m: &SparseMatrix,
    nmodes: usize,
    shift: f64,
) -> Result<Eigenpairs, SolveError> {
    let n = k.nrows();
    let kd = to_dense(k);
    let md = to_dense(m);
    let mut a = Mat::<f64>::from_fn(n, n, |i, j| kd[(i, j)] + shift * md[(i, j)]);
    // Jacobi scaling of A keeps its Cholesky factor well conditioned across translational and rotational DOFs.
    let scale: Vec<f64> = (0..n)
        .map(|i| {
            if a[(i, i)] > 0.0 {
                1.0 / a[(i, i)].sqrt()
            } else {
                1.0
            }
        })
        .collect();
    for j in 0..n {
        for i in 0..n {
            a[(i, j)] *= scale[i] * scale[j];
        }
    }
    let ms = Mat::<f64>::from_fn(n, n, |i, j| md[(i, j)] * scale[i] * scale[j]);
    let llt = a.llt(Side::Lower).map_err(|e| SolveError::Factorization {
        what: "K + s M (dense modal)".into(),
        detail: format!("{e:?}"),
    })?;
    let l = llt.L();
    // B = L^-1 M L^-T, via X = L^-1 M and B = L^-1 X^T (M symmetric).
    let mut x = ms.clone();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, x.as_mut(), Par::Seq);
    let mut bm = x.transpose().to_owned();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, bm.as_mut(), Par::Seq);
    let bm = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (bm[(i, j)] + bm[(j, i)]));
    let eig = bm
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| SolveError::Factorization {
            what: "dense symmetric eigenproblem".into(),
            detail: format!("{e:?}"),
        })?;
    let s = eig.S();
    let mut y = eig.U().to_owned();
    // phi = L^-T y has phi^T M phi = nu; divide by sqrt(nu) for mass normalisation.
    faer::linalg::triangular_solve::solve_upper_triangular_in_place(
        l.transpose(),
        y.as_mut(),
        Par::Seq,
    );
    let mut values = Vec::with_capacity(nmodes);
    let mut vectors = Vec::with_capacity(nmodes);
    for c in (n - nmodes..n).rev() {
        let nu = s[c];
        if nu <= 0.0 {
            return Err(SolveError::Factorization {
                what: "mass matrix".into(),
                detail: format!("not positive definite (eigenvalue {nu:e} of the inverse problem)"),
            });
        }
        values.push(1.0 / nu - shift);
        let norm = 1.0 / nu.sqrt();
        vectors.push((0..n).map(|i| scale[i] * y[(i, c)] * norm).collect());
    }
    Ok((values, vectors))
}

/// Shift s for K + s M: 0 without rigid-body motion, else 1e-9 max(K_ii / M_ii) (an upper estimate of the
/// spectrum), so that s M dominates the round-off of K in its null space (~1e-16 K_ii) by seven orders.
fn default_shift(k: &SparseMatrix, m: &SparseMatrix, has_rigid: bool) -> f64 {
    if !has_rigid {
        return 0.0;
    }
    let n = k.nrows();
    let diag = |a: &SparseMatrix| {
        let mut d = vec![0.0; n];
        for_each_entry(a, |i, j, v| {
            if i == j {
                d[j] += v;
            }
        });
        d
    };
    let (kd, md) = (diag(k), diag(m));
    let ratio_max = kd
        .iter()
        .zip(&md)
        .filter(|(_, &mm)| mm > 0.0)
        .fold(0.0f64, |a, (&kk, &mm)| a.max(kk / mm));
    1e-9 * ratio_max
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn subspace_iteration(
    k: &SparseMatrix,
    m: &SparseMatrix,
    nmodes: usize,
    has_rigid: bool,
    opt: &ModalOptions,
) -> Result<SubspaceResult, SolveError> {
    let n = k.nrows();
    let p = (2 * nmodes).max(nmodes + 8).min(n);
    let mut shift = default_shift(k, m, has_rigid);
    let fallback = default_shift(k, m, true);
    let mut factor = None;
    for _ in 0..4 {
        let mut t: Vec<Triplet<usize, usize, f64>> =
            Vec::with_capacity(k.compute_nnz() + m.compute_nnz());
        for (a, c) in [(k, 1.0), (m, shift)] {
            if c == 0.0 {
                continue;
            }
            for_each_entry(a, |i, j, v| t.push(Triplet::new(i, j, c * v)));
        }
        let shifted = sparse_from_triplets(n, &t);
        match shifted.sp_cholesky(Side::Lower) {
            Ok(f) => {
                factor = Some(f);
                break;
            }
            Err(_) => shift = if shift == 0.0 { fallback } else { shift * 1e3 },
        }
    }
    let factor = factor.ok_or_else(|| SolveError::Factorization {
        what: "shifted stiffness K + s M".into(),
        detail: "not positive definite".into(),
    })?;

    // Deterministic start block: M-weighted pseudo-random vectors (a fixed linear congruential sequence).
    let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
    let mut x = Mat::<f64>::from_fn(n, p, |_, _| {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    });
    let mut values = vec![0.0; p];
    let mut vectors: Vec<Vec<f64>> = Vec::new();
    let mut worst = f64::INFINITY;
    let mut best_residual = f64::INFINITY;
    let mut stalled = 0usize;
    for it in 1..=opt.max_iterations {
        // Y = (K + s M)^-1 M X.
        let mut y = Mat::<f64>::zeros(n, p);
        for j in 0..p {
            let col: Vec<f64> = (0..n).map(|i| x[(i, j)]).collect();
            let mx = sparse_mul(m, &col);
            for i in 0..n {
                y[(i, j)] = mx[i];
            }
        }
        factor.solve_in_place(y.as_mut());
        // Rayleigh-Ritz on span(Y): K_r z = lambda M_r z.
        let cols: Vec<Vec<f64>> = (0..p)
            .map(|j| (0..n).map(|i| y[(i, j)]).collect())
            .collect();
        let kc: Vec<Vec<f64>> = cols.iter().map(|c| sparse_mul(k, c)).collect();
        let mc: Vec<Vec<f64>> = cols.iter().map(|c| sparse_mul(m, c)).collect();
        let kr = DMatrix::<f64>::from_fn(p, p, |i, j| {
            0.5 * (dot(&cols[i], &kc[j]) + dot(&cols[j], &kc[i]))
        });
        let mr = DMatrix::<f64>::from_fn(p, p, |i, j| {
            0.5 * (dot(&cols[i], &mc[j]) + dot(&cols[j], &mc[i]))
        });
        let (lam, z) = reduced_eigen(&kr, &mr)?;
        // New block X = Y Z, sorted ascending.
        let mut new_vectors = Vec::with_capacity(p);
        for jj in 0..p {
            let mut v = vec![0.0; n];
            for (c, col) in cols.iter().enumerate() {
                let w = z[(c, jj)];
                if w != 0.0 {
                    for (vi, ci) in v.iter_mut().zip(col) {
                        *vi += w * ci;
                    }
                }
            }
            new_vectors.push(v);
        }
        for (j, v) in new_vectors.iter().enumerate() {
            for i in 0..n {
                x[(i, j)] = v[i];
            }
        }
        values = lam;
        let lam_ref = values[nmodes - 1].abs().max(f64::MIN_POSITIVE);
        worst = 0.0;
        for j in 0..nmodes {
            let v = &new_vectors[j];
            let kv = sparse_mul(k, v);
            let mv = sparse_mul(m, v);
            let r: f64 = kv
                .iter()
                .zip(&mv)
                .map(|(a, b)| (a - values[j] * b).powi(2))
                .sum::<f64>()
                .sqrt();
            let mn: f64 = mv.iter().map(|b| b * b).sum::<f64>().sqrt();
            worst = worst.max(r / ((values[j].abs() + lam_ref) * mn));
        }
        vectors = new_vectors;
        // Round-off floor: for fine meshes ||K|| / lambda_N is huge and the residual cannot fall below
        // ~eps ||K|| / lambda_N. Accept once the residual is small and has stopped decreasing.
        if worst < 0.5 * best_residual {
            best_residual = worst;
            stalled = 0;
        } else {
            stalled += 1;
        }
        if worst < opt.tolerance || (stalled >= 3 && best_residual < 1e-7) {
            vectors.truncate(nmodes);
            values.truncate(nmodes);
            return Ok((
                values,
                vectors,
                EigenMethod::SubspaceIteration {
                    iterations: it,
                    shift,
                    residual: worst,
                },
            ));
        }
    }
    let _ = (values, vectors);
    Err(SolveError::NotConverged {
        iterations: opt.max_iterations,
        residual: worst,
    })
}

/// Dense generalized symmetric eigenproblem of the reduced matrices; eigenvectors M_r-orthonormal.
fn reduced_eigen(
    kr: &DMatrix<f64>,
    mr: &DMatrix<f64>,
) -> Result<(Vec<f64>, DMatrix<f64>), SolveError> {
    let p = kr.nrows();
    let chol = mr
        .clone()
        .cholesky()
        .ok_or_else(|| SolveError::Factorization {
            what: "reduced mass matrix in subspace iteration".into(),
            detail: "not positive definite (subspace collapsed)".into(),
        })?;
    let l = chol.l();
    let linv = l
        .clone()
        .try_inverse()
        .ok_or_else(|| SolveError::Factorization {
            what: "reduced mass matrix".into(),
            detail: "singular".into(),
        })?;
    let a = &linv * kr * linv.transpose();
    let a = 0.5 * (&a + a.transpose());
    let eig = SymmetricEigen::new(a);
    let mut order: Vec<usize> = (0..p).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let lt_inv = linv.transpose();
    let mut z = DMatrix::<f64>::zeros(p, p);
    let mut lam = Vec::with_capacity(p);
    for (c, &o) in order.iter().enumerate() {
        lam.push(eig.eigenvalues[o]);
        let col = &lt_inv * eig.eigenvectors.column(o);
        z.set_column(c, &col);
    }
    Ok((lam, z))
}
