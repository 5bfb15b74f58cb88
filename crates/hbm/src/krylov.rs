//! Krylov kernels of the shift-invert eigen-solve (pure dense linear algebra on slices and faer matrices):
//! the two-level orthogonal Arnoldi (TOAR) of a first-order pencil given by the first half of its
//! shift-invert operator, classical Gram-Schmidt re-orthogonalised by the Daniel-Gragg-Kaufman-Stewart
//! criterion (CGS2), the Ritz check from the real Schur form of the Hessenberg matrix, and the dot and
//! small matrix products they stream with. What the operator is (the Hill pencil of a periodic orbit) and
//! which eigenvalues are kept is the caller's (`crate::hill`).

use crate::error::HbmError;
use crate::linear::FAER_MIN;
use faer::Mat;
use num_complex::Complex64 as C64;

/// Dot product with four partial sums: a single running sum waits for every addition (latency-bound),
/// which made the Arnoldi orthogonalisation the largest part of a small model's stability.
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            acc[l] += x[l] * y[l];
        }
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// out = alpha A B, or out += alpha A B with `accumulate`, for A dense (nrows x k) and B column-major
/// (k x `ncols`, a slice).
pub(crate) fn gemm(
    out: &mut [f64],
    accumulate: bool,
    a: &Mat<f64>,
    b: &[f64],
    ncols: usize,
    alpha: f64,
) {
    let (n, k) = (a.nrows(), a.ncols());
    // faer for the larger products: blocks of order FAER_MIN and up, or many columns at once (the constant
    // linear part's r x r blocks times all 2H+1 harmonics)
    if n >= FAER_MIN || (n >= FAER_MIN / 4 && n * k * ncols >= FAER_MIN * FAER_MIN * 4) {
        faer::linalg::matmul::matmul(
            faer::MatMut::from_column_major_slice_mut(&mut out[..n * ncols], n, ncols),
            if accumulate {
                faer::Accum::Add
            } else {
                faer::Accum::Replace
            },
            a,
            faer::MatRef::from_column_major_slice(&b[..k * ncols], k, ncols),
            alpha,
            faer::Par::Seq,
        );
        return;
    }
    for c in 0..ncols {
        let oc = &mut out[c * n..(c + 1) * n];
        if !accumulate {
            oc.fill(0.0);
        }
        for (j, &bj) in b[c * k..(c + 1) * k].iter().enumerate() {
            let f = alpha * bj;
            for (x, &aij) in oc.iter_mut().zip(a.col_as_slice(j)) {
                *x += aij * f;
            }
        }
    }
}

/// From this length of the halves of a Krylov vector on, the Gram-Schmidt products go to faer's
/// matrix-vector kernels.
pub(crate) const FAER_MIN_GS: usize = 512;

/// Eigenvalues theta of the Hessenberg matrix `hm` with |e_m^T y| / |y| of their eigenvectors y (the Ritz
/// residual per unit of the Arnoldi residual norm). Real Schur form `H = Z T Z^T` by nalgebra's Francis
/// double-shift QR, the eigenvectors of the quasi-triangular T by back-substitution (as LAPACK's dtrevc,
/// in complex arithmetic, with the divisors kept at least eps |T|), and `e_m^T Z y` from the last row of Z
/// (|Z y| = |y|). faer's general eigen-solve reduces the matrix to Hessenberg form again and forms every
/// eigenvector of H: ~140 us against ~70 us for the 24 x 24 matrices of the NLvib example. None if the QR
/// iteration does not converge or T is not quasi-triangular.
fn ritz_pairs(hm: &Mat<f64>) -> Option<Vec<(C64, f64)>> {
    let m = hm.nrows();
    let a = nalgebra::DMatrix::<f64>::from_fn(m, m, |i, j| hm[(i, j)]);
    let (z, t) = nalgebra::linalg::Schur::try_new(a, f64::EPSILON, 100 * m.max(10))?.unpack();
    let tnorm = t.iter().fold(0.0f64, |x, v| x.max(v.abs()));
    let smin = (f64::EPSILON * tnorm).max(f64::MIN_POSITIVE);
    // diagonal blocks: (first row, size 1 or 2)
    let mut blocks = Vec::with_capacity(m);
    let mut i = 0;
    while i < m {
        let size = if i + 1 < m && t[(i + 1, i)] != 0.0 {
            2
        } else {
            1
        };
        blocks.push((i, size));
        i += size;
    }
    // a quasi-triangular T has no two neighbouring nonzero subdiagonal entries
    if blocks
        .iter()
        .any(|&(p, size)| size == 2 && p + 2 < m && t[(p + 2, p + 1)] != 0.0)
    {
        return None;
    }
    let tc = |i: usize, j: usize| C64::new(t[(i, j)], 0.0);
    let guard = |d: C64, floor: f64| {
        if d.norm() < floor {
            C64::new(floor, 0.0)
        } else {
            d
        }
    };
    let mut out = Vec::with_capacity(m);
    let mut y = vec![C64::new(0.0, 0.0); m];
    for (bi, &(p, size)) in blocks.iter().enumerate() {
        let lambdas: Vec<C64> = if size == 1 {
            vec![tc(p, p)]
        } else {
            let (a, b, c, d) = (t[(p, p)], t[(p, p + 1)], t[(p + 1, p)], t[(p + 1, p + 1)]);
            let half = 0.5 * (a - d);
            let disc = half * half + b * c;
            let mid = 0.5 * (a + d);
            if disc >= 0.0 {
                vec![
                    C64::new(mid + disc.sqrt(), 0.0),
                    C64::new(mid - disc.sqrt(), 0.0),
                ]
            } else {
                vec![
                    C64::new(mid, (-disc).sqrt()),
                    C64::new(mid, -(-disc).sqrt()),
                ]
            }
        };
        for lam in lambdas {
            y.iter_mut().for_each(|v| *v = C64::new(0.0, 0.0));
            let end = p + size;
            if size == 1 {
                y[p] = C64::new(1.0, 0.0);
            } else {
                // null vector of the block minus lambda, from the row giving the larger entries
                let r0 = (tc(p, p + 1), lam - tc(p, p));
                let r1 = (lam - tc(p + 1, p + 1), tc(p + 1, p));
                let pick = if r0.0.norm() + r0.1.norm() >= r1.0.norm() + r1.1.norm() {
                    r0
                } else {
                    r1
                };
                y[p] = pick.0;
                y[p + 1] = pick.1;
            }
            for &(q, qs) in blocks[..bi].iter().rev() {
                let rhs = |row: usize| -> C64 { (q + qs..end).map(|j| tc(row, j) * y[j]).sum() };
                if qs == 1 {
                    y[q] = -rhs(q) / guard(tc(q, q) - lam, smin);
                } else {
                    let (r0, r1) = (rhs(q), rhs(q + 1));
                    let (a11, a12) = (tc(q, q) - lam, tc(q, q + 1));
                    let (a21, a22) = (tc(q + 1, q), tc(q + 1, q + 1) - lam);
                    let det = guard(a11 * a22 - a12 * a21, smin * tnorm.max(smin));
                    y[q] = -(r0 * a22 - a12 * r1) / det;
                    y[q + 1] = -(a11 * r1 - a21 * r0) / det;
                }
                // keep the growing components representable
                let big = y[q..q + qs].iter().fold(0.0f64, |x, v| x.max(v.norm()));
                if big > 1e150 {
                    y[..end].iter_mut().for_each(|v| *v *= 1e-150);
                }
            }
            let ynorm = y[..end].iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
            let last: C64 = (0..end).map(|j| y[j] * z[(m - 1, j)]).sum();
            out.push((lam, last.norm() / ynorm.max(1e-300)));
        }
    }
    Some(out)
}

/// `op(v1, v2, x1)`: the first half x1 of (H - s)^-1 [v1; v2].
pub(crate) type FirstHalfOp<'a> = dyn Fn(&[f64], &[f64], &mut [f64]) + 'a;

/// Arnoldi factorisation A V_m = V_{m+1} H_m of the shift-invert A = (H - s)^-1 of the first-order pencil,
/// as the two-level orthogonal Arnoldi (TOAR; Kressner & Roman 2014, Lu, Su & Bai 2016). A applied to
/// [v1; v2] is [x1; v1 + s x1], so it adds at most one direction x1 to the span of the halves: every Krylov
/// vector is [Q u1; Q u2] with one orthonormal Q (nr x k, k <= m + 2) and orthonormal coefficient vectors
/// u = [u1; u2] (length 2k). Each step orthogonalises x1 against Q (vectors of length nr, half the Krylov
/// vector) and the coefficients against the earlier ones (length 2k): half the basis of the plain Arnoldi
/// is stored and streamed, and the Hessenberg matrix is the same. Both Gram-Schmidt processes are classical
/// with a second pass when the DGKS criterion asks (CGS2, as ARPACK's dnaitr); the products with Q are
/// matrix-vector products with the whole of it, which stream it once each instead of one latency-bound dot
/// product and update per column.
pub(crate) struct Toar {
    /// length nr of the halves
    n: usize,
    shift: f64,
    /// orthonormal basis Q of the halves, column-major, `n` x (number of columns)
    q: Vec<f64>,
    /// coefficients [u1; u2] of each Krylov vector in the columns of Q that existed when it was made
    u: Vec<Vec<f64>>,
    /// columns of the Hessenberg matrix, h[j] has j + 2 entries
    h: Vec<Vec<f64>>,
    /// the halves Q u1, Q u2 of the newest Krylov vector (the operator's input)
    last: (Vec<f64>, Vec<f64>),
    exhausted: bool,
}

/// Classical Gram-Schmidt with a second pass when the DGKS criterion asks (CGS2, as ARPACK's dnaitr: the
/// second pass only when the first cancelled more than 1 - 1/sqrt(2) of the norm; Daniel, Gragg, Kaufman &
/// Stewart 1976). `pass(x, c)` is one pass against the basis: c = V^T x, then x -= V c. `coef` receives
/// V^T x of the input. Returns the norms of x before and after.
fn dgks(
    x: &mut [f64],
    coef: &mut [f64],
    mut pass: impl FnMut(&mut [f64], &mut [f64]),
) -> (f64, f64) {
    coef.fill(0.0);
    let x0 = dot(x, x).sqrt();
    if coef.is_empty() {
        return (x0, x0);
    }
    let mut c = vec![0.0; coef.len()];
    let (mut before, mut now) = (x0, x0);
    for _ in 0..2 {
        pass(x, &mut c);
        for (a, b) in coef.iter_mut().zip(&c) {
            *a += b;
        }
        now = dot(x, x).sqrt();
        if now > std::f64::consts::FRAC_1_SQRT_2 * before {
            break;
        }
        before = now;
    }
    (x0, now)
}

/// out += alpha Q C (or out = Q C without `accumulate`) for the first k columns of the column-major `n` x k
/// basis `q` and the column-major k x `ncols` coefficients `c` (k = c.len() / ncols).
fn q_product(
    q: &[f64],
    n: usize,
    c: &[f64],
    ncols: usize,
    out: &mut [f64],
    accumulate: bool,
    alpha: f64,
) {
    let k = c.len() / ncols;
    if n >= FAER_MIN_GS {
        faer::linalg::matmul::matmul(
            faer::MatMut::from_column_major_slice_mut(out, n, ncols),
            if accumulate {
                faer::Accum::Add
            } else {
                faer::Accum::Replace
            },
            faer::MatRef::from_column_major_slice(&q[..n * k], n, k),
            faer::MatRef::from_column_major_slice(c, k, ncols),
            alpha,
            faer::Par::Seq,
        );
        return;
    }
    for (col, ch) in out.chunks_exact_mut(n).zip(c.chunks_exact(k)) {
        if !accumulate {
            col.fill(0.0);
        }
        for (i, &ci) in ch.iter().enumerate() {
            let f = alpha * ci;
            for (o, &qv) in col.iter_mut().zip(&q[i * n..(i + 1) * n]) {
                *o += f * qv;
            }
        }
    }
}

/// Orthogonalises `x` against the columns of the column-major `n` x k basis `q` by [`dgks`]; `coef`
/// receives Q^T x of the input (length k). Returns the norms of x before and after.
fn cgs2(q: &[f64], n: usize, x: &mut [f64], coef: &mut [f64]) -> (f64, f64) {
    let k = coef.len();
    dgks(x, coef, |x, c| {
        if n >= FAER_MIN_GS {
            faer::linalg::matmul::matmul(
                faer::MatMut::from_column_major_slice_mut(c, k, 1),
                faer::Accum::Replace,
                faer::MatRef::from_column_major_slice(&q[..n * k], n, k).transpose(),
                faer::MatRef::from_column_major_slice(x, n, 1),
                1.0,
                faer::Par::Seq,
            );
        } else {
            for (i, ci) in c.iter_mut().enumerate() {
                *ci = dot(&q[i * n..(i + 1) * n], x);
            }
        }
        q_product(q, n, c, 1, x, true, -1.0);
    })
}

impl Toar {
    pub(crate) fn new(n: usize, shift: f64) -> Self {
        // deterministic start vector [r1; r2] (the same sequence for every model size)
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut v0: Vec<f64> = (0..2 * n)
            .map(|_| {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
            })
            .collect();
        let norm = dot(&v0, &v0).sqrt();
        v0.iter_mut().for_each(|x| *x /= norm);
        let (r1, r2) = v0.split_at(n);
        // Q = orth(r1, r2), u0 = Q^T [r1; r2]
        let n1 = dot(r1, r1).sqrt();
        let mut q: Vec<f64> = r1.iter().map(|x| x / n1).collect();
        let mut x = r2.to_vec();
        let mut c = [0.0];
        let (_, n2) = cgs2(&q, n, &mut x, &mut c);
        // (r2 parallel to r1 only for halves of length 1)
        let u0 = if n2 > 1e-13 {
            q.extend(x.iter().map(|v| v / n2));
            vec![n1, 0.0, c[0], n2]
        } else {
            vec![n1, c[0]]
        };
        Self {
            n,
            shift,
            q,
            u: vec![u0],
            h: Vec::new(),
            last: (r1.to_vec(), r2.to_vec()),
            exhausted: false,
        }
    }
    pub(crate) fn len(&self) -> usize {
        self.h.len()
    }
    pub(crate) fn exhausted(&self) -> bool {
        self.exhausted
    }
    fn columns(&self) -> usize {
        self.q.len() / self.n
    }
    /// Extends the factorisation to `m` vectors; `op(v1, v2, x1)` writes the first half x1 of A [v1; v2].
    pub(crate) fn extend_to(&mut self, m: usize, op: &FirstHalfOp) {
        let n = self.n;
        let dim = 2 * n;
        let mut x = vec![0.0; n];
        while self.h.len() < m && !self.exhausted {
            let jj = self.h.len();
            op(&self.last.0, &self.last.1, &mut x);
            // x1 = Q a + alpha q_new
            let k = self.columns();
            let mut a = vec![0.0; k];
            let (x0, alpha) = cgs2(&self.q, n, &mut x, &mut a);
            let grows = alpha > 1e-13 * x0.max(1e-300);
            let kn = if grows { k + 1 } else { k };
            // coefficients of A v_j = [x1; v1 + s x1] in Q_kn
            let uj = &self.u[jj];
            let kj = uj.len() / 2;
            let mut w = vec![0.0; 2 * kn];
            w[..k].copy_from_slice(&a);
            for i in 0..k {
                w[kn + i] = self.shift * a[i] + if i < kj { uj[i] } else { 0.0 };
            }
            if grows {
                w[k] = alpha;
                w[kn + k] = self.shift * alpha;
            }
            // Gram-Schmidt of the coefficients against the earlier Krylov vectors (zero-padded to kn)
            let mut hc = vec![0.0; jj + 2];
            let u = &self.u;
            let (wn0, wn) = dgks(&mut w, &mut hc[..jj + 1], |w, c| {
                for (ci, ui) in c.iter_mut().zip(u) {
                    let ki = ui.len() / 2;
                    *ci = dot(&ui[..ki], &w[..ki]) + dot(&ui[ki..], &w[kn..kn + ki]);
                }
                for (ui, &ci) in u.iter().zip(c.iter()) {
                    let ki = ui.len() / 2;
                    for i in 0..ki {
                        w[i] -= ci * ui[i];
                        w[kn + i] -= ci * ui[ki + i];
                    }
                }
            });
            hc[jj + 1] = wn;
            self.h.push(hc);
            if wn <= 1e-13 * wn0.max(1e-300) || jj + 1 == dim {
                // invariant subspace: the Ritz values are exact
                self.exhausted = true;
                self.h.last_mut().expect("pushed")[jj + 1] = 0.0;
                break;
            }
            if grows {
                self.q.extend(x.iter().map(|v| v / alpha));
            }
            w.iter_mut().for_each(|v| *v /= wn);
            self.last = self.halves(&w);
            self.u.push(w);
        }
    }
    /// Q u1 and Q u2 for the coefficients [u1; u2] (length 2 k, k the columns of Q).
    fn halves(&self, u: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let n = self.n;
        let mut out = vec![0.0; 2 * n];
        q_product(&self.q, n, u, 2, &mut out, false, 1.0);
        let v2 = out.split_off(n);
        (out, v2)
    }
    /// The Ritz values that converged (residual below 1e-9 |theta|) mapped back to eigenvalues
    /// lambda = s + 1/theta of the pencil, those within the converged radius R around the shift only, and
    /// R: the distance from s of the nearest eigenvalue whose Ritz value has not converged (shift-invert
    /// converges from the shift outwards, so R bounds the disc in which no eigenvalue is missed).
    pub(crate) fn converged(&self) -> Result<(Vec<C64>, f64), HbmError> {
        let shift = self.shift;
        let m = self.h.len();
        let hm = Mat::<f64>::from_fn(m, m, |i, c| {
            if i < self.h[c].len() {
                self.h[c][i]
            } else {
                0.0
            }
        });
        let beta = self.h[m - 1][m];
        let pairs = match ritz_pairs(&hm) {
            Some(p) => p,
            None => {
                let e = hm
                    .eigen()
                    .map_err(|e| HbmError::Linear(format!("Arnoldi Ritz values: {e:?}")))?;
                let (s, u) = (e.S(), e.U());
                (0..m)
                    .map(|i| {
                        let ynorm = (0..m).map(|k| u[(k, i)].norm_sqr()).sum::<f64>().sqrt();
                        (s[i], u[(m - 1, i)].norm() / ynorm.max(1e-300))
                    })
                    .collect()
            }
        };
        let mut conv = Vec::new();
        let mut radius = f64::INFINITY;
        for (theta, last) in pairs {
            let res = beta * last;
            let lam = if theta.norm() > 0.0 {
                C64::new(shift, 0.0) + theta.inv()
            } else {
                C64::new(f64::INFINITY, 0.0)
            };
            if res <= 1e-9 * theta.norm() {
                conv.push(lam);
            } else {
                radius = radius.min((lam - C64::new(shift, 0.0)).norm());
            }
        }
        let within = conv
            .into_iter()
            .filter(|l| (*l - C64::new(shift, 0.0)).norm() < radius)
            .collect();
        Ok((within, radius))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::band::tests::lcg;

    /// The Ritz pairs from the Schur form agree with faer's eigen-solve of the Hessenberg matrix:
    /// eigenvalues and |e_m^T y| / |y| of every eigenvector.
    #[test]
    fn ritz_pairs_match_the_general_eigen_solve() {
        let mut seed = 5u64;
        for m in [1, 2, 3, 7, 24, 91] {
            for case in 0..3 {
                let hm = Mat::<f64>::from_fn(m, m, |i, j| {
                    if i > j + 1 {
                        0.0
                    } else if case == 2 && i == j + 1 {
                        // a nearly reduced Hessenberg matrix, as when Ritz values converge
                        1e-9 * lcg(&mut seed)
                    } else {
                        lcg(&mut seed)
                    }
                });
                let pairs = ritz_pairs(&hm).expect("converges");
                assert_eq!(pairs.len(), m);
                let e = hm.eigen().expect("eigen");
                let (s, u) = (e.S(), e.U());
                for i in 0..m {
                    let ynorm = (0..m).map(|k| u[(k, i)].norm_sqr()).sum::<f64>().sqrt();
                    let want = u[(m - 1, i)].norm() / ynorm;
                    // the nearest of our eigenvalues
                    let (theta, last) = pairs
                        .iter()
                        .min_by(|a, b| (a.0 - s[i]).norm().total_cmp(&(b.0 - s[i]).norm()))
                        .copied()
                        .expect("m > 0");
                    assert!(
                        (theta - s[i]).norm() < 1e-10,
                        "m {m} case {case}: {theta} vs {}",
                        s[i]
                    );
                    assert!(
                        (last - want).abs() < 1e-7 * want.max(1e-12) + 1e-13,
                        "m {m} case {case} eigenvalue {}: {last:e} vs {want:e}",
                        s[i]
                    );
                }
            }
        }
    }

    /// TOAR's compact basis is that of an Arnoldi factorisation of the first-order operator
    /// A [v1; v2] = [x1; v1 + s x1] with x1 = A1 v1 + A2 v2: the Krylov vectors [Q u1; Q u2] are
    /// orthonormal and A V_m = V_{m+1} H_m.
    #[test]
    fn toar_is_an_arnoldi_factorisation() {
        for n in [40, 700] {
            let mut seed = 3u64;
            let a1 = Mat::<f64>::from_fn(n, n, |_, _| lcg(&mut seed));
            let a2 = Mat::<f64>::from_fn(n, n, |_, _| lcg(&mut seed));
            let x1_of = |v1: &[f64], v2: &[f64], x1: &mut [f64]| {
                for (i, x) in x1.iter_mut().enumerate() {
                    *x = (0..n)
                        .map(|k| a1[(i, k)] * v1[k] + a2[(i, k)] * v2[k])
                        .sum();
                }
            };
            let shift = 0.3;
            let mut toar = Toar::new(n, shift);
            let m = 30;
            toar.extend_to(m, &x1_of);
            assert_eq!(toar.len(), m);
            assert!(toar.columns() <= m + 2);
            let krylov: Vec<Vec<f64>> = toar
                .u
                .iter()
                .map(|u| {
                    let (v1, v2) = toar.halves(u);
                    [v1, v2].concat()
                })
                .collect();
            assert_eq!(krylov.len(), m + 1);
            for (i, vi) in krylov.iter().enumerate() {
                for (j, vj) in krylov.iter().enumerate() {
                    let want = if i == j { 1.0 } else { 0.0 };
                    let got = dot(vi, vj);
                    assert!((got - want).abs() < 1e-12, "n {n}: <v{i}, v{j}> = {got}");
                }
            }
            let mut x1 = vec![0.0; n];
            for j in 0..m {
                let (v1, v2) = krylov[j].split_at(n);
                x1_of(v1, v2, &mut x1);
                let av: Vec<f64> = x1
                    .iter()
                    .copied()
                    .chain(v1.iter().zip(&x1).map(|(p, q)| p + shift * q))
                    .collect();
                let scale = dot(&av, &av).sqrt();
                let err = (0..2 * n)
                    .map(|i| {
                        let vh: f64 = toar.h[j]
                            .iter()
                            .enumerate()
                            .map(|(l, hl)| hl * krylov[l][i])
                            .sum();
                        (av[i] - vh).abs()
                    })
                    .fold(0.0, f64::max);
                assert!(err < 1e-12 * scale, "n {n}, column {j}: {err:e}");
            }
        }
    }
}
