//! The linear part of the equations of motion, given per harmonic as a complex dynamic stiffness
//! Z_k(omega) on a fixed sparsity pattern (hbm-notes, "Unknowns and linear part").
//!
//! A [`LinearPart`] only fills values; the engine ([`LinearSolver`]) partitions the DOFs into free (c) and
//! imposed (o) ones (thesis eq. 5.4), computes the symbolic LU of Z^cc once and a numeric LU per (k, omega).
//! Frequency-dependent terms (added mass A(k w), damping B(k w)) are evaluated by the implementor at k*omega.

use crate::error::HbmError;
use crate::newton::is_well_conditioned;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu as SparseLu, SymbolicLu};
use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMat, Triplet};
use faer::Mat;
use num_complex::Complex64 as C64;

/// Complex dynamic stiffness Z_k(omega) per harmonic on a fixed sparsity pattern. Object safe.
pub trait LinearPart: Send + Sync {
    /// Number of DOFs (free and imposed).
    fn n_dof(&self) -> usize;
    /// Column-compressed pattern shared by every Z_k(omega) and dZ_k/domega (n x n).
    fn pattern(&self) -> &SymbolicSparseColMat<usize>;
    /// Values of Z_k(omega) in the order of `pattern().row_idx()`.
    fn values(&self, k: usize, omega: f64, out: &mut [C64]);
    /// Values of dZ_k/domega (for continuation in frequency and the tangent).
    fn values_domega(&self, k: usize, omega: f64, out: &mut [C64]);
    /// Mass matrix values on the pattern, if the model has a constant one (needed by Hill's method).
    fn mass_values(&self) -> Option<Vec<f64>> {
        None
    }
    /// Viscous damping matrix values on the pattern, if constant (needed by Hill's method).
    fn damping_values(&self) -> Option<Vec<f64>> {
        None
    }
    /// Mass and viscous damping values on the pattern as seen by harmonic k at fundamental omega
    /// (frequency-dependent parts: M + A(k omega), D + B(k omega)); None when the part has no such split.
    fn mass_damping_at(&self, k: usize, omega: f64) -> Option<(Vec<f64>, Vec<f64>)> {
        let _ = (k, omega);
        Some((self.mass_values()?, self.damping_values()?))
    }
}

/// Constant M, D, K: Z_k = K - (k w)^2 M + i k w D.
#[derive(Debug, Clone)]
pub struct ConstantMdk {
    pattern: SymbolicSparseColMat<usize>,
    m: Vec<f64>,
    d: Vec<f64>,
    k: Vec<f64>,
}

impl ConstantMdk {
    /// From sparse matrices (any patterns; the union is used).
    pub fn from_sparse(
        m: &SparseColMat<usize, f64>,
        d: &SparseColMat<usize, f64>,
        k: &SparseColMat<usize, f64>,
    ) -> Result<Self, HbmError> {
        let n = k.nrows();
        for (name, a) in [("mass", m), ("damping", d), ("stiffness", k)] {
            if a.nrows() != n || a.ncols() != n {
                return Err(HbmError::input(
                    name,
                    format!("is {}x{}, expected {n}x{n}", a.nrows(), a.ncols()),
                ));
            }
        }
        let mut entries = std::collections::BTreeMap::<(usize, usize), [f64; 3]>::new();
        for (which, a) in [m, d, k].iter().enumerate() {
            let a = a.as_ref();
            let (sym, val) = a.parts();
            for j in 0..n {
                let start = sym.col_ptr()[j];
                let end = sym.col_ptr()[j + 1];
                for p in start..end {
                    let i = sym.row_idx()[p];
                    let v = val[p];
                    if !v.is_finite() {
                        let name = ["mass", "damping", "stiffness"][which];
                        return Err(HbmError::input(
                            format!("{name}[{i}][{j}]"),
                            format!("non-finite value {v}"),
                        ));
                    }
                    entries.entry((j, i)).or_insert([0.0; 3])[which] += v;
                }
            }
        }
        Self::from_entries(n, entries)
    }

    /// From dense row-major matrices (small systems).
    pub fn from_dense(m: &[Vec<f64>], d: &[Vec<f64>], k: &[Vec<f64>]) -> Result<Self, HbmError> {
        let n = k.len();
        let mut entries = std::collections::BTreeMap::<(usize, usize), [f64; 3]>::new();
        for (which, (name, a)) in [("mass", m), ("damping", d), ("stiffness", k)]
            .iter()
            .enumerate()
        {
            if a.len() != n {
                return Err(HbmError::input(
                    *name,
                    format!("has {} rows, expected {n}", a.len()),
                ));
            }
            for (i, row) in a.iter().enumerate() {
                if row.len() != n {
                    return Err(HbmError::input(
                        format!("{name}[{i}]"),
                        format!("has {} entries, expected {n}", row.len()),
                    ));
                }
                for (j, &v) in row.iter().enumerate() {
                    if !v.is_finite() {
                        return Err(HbmError::input(
                            format!("{name}[{i}][{j}]"),
                            format!("non-finite value {v}"),
                        ));
                    }
                    if v != 0.0 || i == j {
                        entries.entry((j, i)).or_insert([0.0; 3])[which] += v;
                    }
                }
            }
        }
        Self::from_entries(n, entries)
    }

    fn from_entries(
        n: usize,
        entries: std::collections::BTreeMap<(usize, usize), [f64; 3]>,
    ) -> Result<Self, HbmError> {
        // Make sure the diagonal is in the pattern (partitioning and LU pivoting rely on it).
        let mut entries = entries;
        for i in 0..n {
            entries.entry((i, i)).or_insert([0.0; 3]);
        }
        let mut col_ptr = vec![0usize; n + 1];
        let mut row_idx = Vec::with_capacity(entries.len());
        let (mut m, mut d, mut k) = (Vec::new(), Vec::new(), Vec::new());
        for (&(j, i), v) in &entries {
            col_ptr[j + 1] += 1;
            row_idx.push(i);
            m.push(v[0]);
            d.push(v[1]);
            k.push(v[2]);
        }
        for j in 0..n {
            col_ptr[j + 1] += col_ptr[j];
        }
        let pattern = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        Ok(Self { pattern, m, d, k })
    }
}

impl LinearPart for ConstantMdk {
    fn n_dof(&self) -> usize {
        self.pattern.nrows()
    }
    fn pattern(&self) -> &SymbolicSparseColMat<usize> {
        &self.pattern
    }
    fn values(&self, k: usize, omega: f64, out: &mut [C64]) {
        let kw = k as f64 * omega;
        for (p, o) in out.iter_mut().enumerate() {
            *o = C64::new(self.k[p] - kw * kw * self.m[p], kw * self.d[p]);
        }
    }
    fn values_domega(&self, k: usize, omega: f64, out: &mut [C64]) {
        let kf = k as f64;
        for (p, o) in out.iter_mut().enumerate() {
            *o = C64::new(-2.0 * kf * kf * omega * self.m[p], kf * self.d[p]);
        }
    }
    fn mass_values(&self) -> Option<Vec<f64>> {
        Some(self.m.clone())
    }
    fn damping_values(&self) -> Option<Vec<f64>> {
        Some(self.d.clone())
    }
}

/// Entry of an off-diagonal partition block: (local row, local col, index into the full values).
type BlockEntry = (usize, usize, usize);

/// Below this many free DOFs Z^cc is factorised densely.
pub const DENSE_LIMIT: usize = 40;

/// Partitioned linear solver with the symbolic factorisation of Z^cc shared by all harmonics and frequencies.
pub struct LinearSolver {
    n: usize,
    free: Vec<usize>,
    imposed: Vec<usize>,
    cc_pattern: SymbolicSparseColMat<usize>,
    /// For every entry of the cc pattern, its index in the full values.
    cc_map: Vec<usize>,
    co: Vec<BlockEntry>,
    oc: Vec<BlockEntry>,
    oo: Vec<BlockEntry>,
    symbolic: Option<SymbolicLu<usize>>,
}

enum Factor {
    Dense(SmallLu<C64>),
    Sparse(Box<SparseLu<usize, C64>>),
}

/// Dense LU with partial pivoting in one column-major buffer, for the small systems solved thousands of
/// times per branch (Z^cc below [`DENSE_LIMIT`] DOFs, condensed Newton matrices): no work-space
/// allocation per factorisation or solve (a general library LU allocates its scratch on every call, which
/// dominated the 2-DOF benchmarks).
pub(crate) struct SmallLu<T> {
    n: usize,
    /// L (unit, below the diagonal) and U, column-major
    lu: Vec<T>,
    perm: Vec<usize>,
}

pub(crate) trait Scalar:
    Copy
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
    + std::ops::SubAssign
{
    fn modulus(self) -> f64;
}
impl Scalar for f64 {
    fn modulus(self) -> f64 {
        self.abs()
    }
}
impl Scalar for C64 {
    fn modulus(self) -> f64 {
        self.norm()
    }
}

impl<T: Scalar> SmallLu<T> {
    /// Factor the column-major n x n matrix `a` (consumed).
    pub(crate) fn new(n: usize, mut a: Vec<T>) -> Self {
        let mut perm: Vec<usize> = (0..n).collect();
        for k in 0..n {
            let (mut p, mut best) = (k, a[k * n + k].modulus());
            for i in k + 1..n {
                let v = a[k * n + i].modulus();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if p != k {
                perm.swap(k, p);
                for j in 0..n {
                    a.swap(j * n + k, j * n + p);
                }
            }
            let piv = a[k * n + k];
            if piv.modulus() == 0.0 {
                continue;
            }
            for i in k + 1..n {
                a[k * n + i] = a[k * n + i] / piv;
            }
            for j in k + 1..n {
                let akj = a[j * n + k];
                if akj.modulus() == 0.0 {
                    continue;
                }
                for i in k + 1..n {
                    let l = a[k * n + i];
                    a[j * n + i] -= l * akj;
                }
            }
        }
        Self { n, lu: a, perm }
    }
    /// Smallest and largest |U_ii|.
    pub(crate) fn pivot_range(&self) -> (f64, f64) {
        let n = self.n;
        (0..n).fold((f64::INFINITY, 0.0f64), |(lo, hi), i| {
            let v = self.lu[i * n + i].modulus();
            (lo.min(v), hi.max(v))
        })
    }
    /// x <- A^-1 x for one column (`work` of length n).
    pub(crate) fn solve_column(&self, x: &mut [T], work: &mut [T]) {
        let n = self.n;
        for i in 0..n {
            work[i] = x[self.perm[i]];
        }
        for k in 0..n {
            let wk = work[k];
            for i in k + 1..n {
                work[i] -= self.lu[k * n + i] * wk;
            }
        }
        for k in (0..n).rev() {
            work[k] = work[k] / self.lu[k * n + k];
            let wk = work[k];
            for i in 0..k {
                work[i] -= self.lu[k * n + i] * wk;
            }
        }
        x[..n].copy_from_slice(&work[..n]);
    }
}

/// Z_k(omega) of one harmonic: values, derivative values and the LU of Z^cc.
pub struct HarmonicFactor {
    pub harmonic: usize,
    pub omega: f64,
    values: Vec<C64>,
    dvalues: Vec<C64>,
    factor: Factor,
}

impl LinearSolver {
    /// `imposed`: DOF indices with prescribed motion (sorted, unique, < n).
    pub fn new(linear: &dyn LinearPart, imposed: &[usize]) -> Result<Self, HbmError> {
        let n = linear.n_dof();
        let pattern = linear.pattern();
        if pattern.nrows() != n || pattern.ncols() != n {
            return Err(HbmError::input("linear part", "pattern is not n x n"));
        }
        let mut local = vec![usize::MAX; n];
        let mut is_imposed = vec![false; n];
        for &i in imposed {
            if i >= n {
                return Err(HbmError::input(
                    "excitation.imposed.dof",
                    format!("DOF {} out of range 1..{n}", i + 1),
                ));
            }
            if is_imposed[i] {
                return Err(HbmError::input(
                    "excitation.imposed.dof",
                    format!("DOF {} imposed twice", i + 1),
                ));
            }
            is_imposed[i] = true;
        }
        let free: Vec<usize> = (0..n).filter(|&i| !is_imposed[i]).collect();
        let imposed_sorted: Vec<usize> = (0..n).filter(|&i| is_imposed[i]).collect();
        for (l, &i) in free.iter().enumerate() {
            local[i] = l;
        }
        for (l, &i) in imposed_sorted.iter().enumerate() {
            local[i] = l;
        }
        let nc = free.len();
        let mut col_ptr = vec![0usize; nc + 1];
        let mut row_idx = Vec::new();
        let mut cc_map = Vec::new();
        let (mut co, mut oc, mut oo) = (Vec::new(), Vec::new(), Vec::new());
        for j in 0..n {
            for p in pattern.col_ptr()[j]..pattern.col_ptr()[j + 1] {
                let i = pattern.row_idx()[p];
                match (is_imposed[i], is_imposed[j]) {
                    (false, false) => {
                        col_ptr[local[j] + 1] += 1;
                        row_idx.push(local[i]);
                        cc_map.push(p);
                    }
                    (false, true) => co.push((local[i], local[j], p)),
                    (true, false) => oc.push((local[i], local[j], p)),
                    (true, true) => oo.push((local[i], local[j], p)),
                }
            }
        }
        for j in 0..nc {
            col_ptr[j + 1] += col_ptr[j];
        }
        // Rows within each column are sorted because the free DOFs keep their order.
        let cc_pattern = SymbolicSparseColMat::new_checked(nc, nc, col_ptr, None, row_idx);
        let symbolic = if nc > DENSE_LIMIT {
            Some(
                SymbolicLu::try_new(cc_pattern.as_ref())
                    .map_err(|e| HbmError::Linear(format!("symbolic LU: {e:?}")))?,
            )
        } else {
            None
        };
        Ok(Self {
            n,
            free,
            imposed: imposed_sorted,
            cc_pattern,
            cc_map,
            co,
            oc,
            oo,
            symbolic,
        })
    }

    pub fn n_dof(&self) -> usize {
        self.n
    }
    pub fn free(&self) -> &[usize] {
        &self.free
    }
    pub fn imposed(&self) -> &[usize] {
        &self.imposed
    }
    /// Pattern of Z^cc (free DOFs, local indices).
    pub fn cc_pattern(&self) -> &SymbolicSparseColMat<usize> {
        &self.cc_pattern
    }
    /// For every entry of the Z^cc pattern, its index in the full values.
    pub fn cc_map(&self) -> &[usize] {
        &self.cc_map
    }

    /// Factorise Z_k^cc(omega).
    pub fn factor(
        &self,
        linear: &dyn LinearPart,
        k: usize,
        omega: f64,
    ) -> Result<HarmonicFactor, HbmError> {
        let nnz = linear.pattern().row_idx().len();
        let mut values = vec![C64::new(0.0, 0.0); nnz];
        let mut dvalues = vec![C64::new(0.0, 0.0); nnz];
        linear.values(k, omega, &mut values);
        linear.values_domega(k, omega, &mut dvalues);
        let nc = self.free.len();
        let singular = |detail: String| HbmError::Singular {
            harmonic: k,
            omega,
            detail,
        };
        let cc_vals: Vec<C64> = self.cc_map.iter().map(|&p| values[p]).collect();
        if cc_vals
            .iter()
            .any(|v| !v.re.is_finite() || !v.im.is_finite())
        {
            return Err(singular("non-finite entries".into()));
        }
        let factor = match &self.symbolic {
            None => {
                let mut a = vec![C64::new(0.0, 0.0); nc * nc];
                let (cp, ri) = (self.cc_pattern.col_ptr(), self.cc_pattern.row_idx());
                for j in 0..nc {
                    for p in cp[j]..cp[j + 1] {
                        a[j * nc + ri[p]] += cc_vals[p];
                    }
                }
                let lu = SmallLu::new(nc, a);
                // Partial pivoting does not fail on singular matrices; check the pivots of U.
                let (mind, maxd) = lu.pivot_range();
                if nc > 0 && !is_well_conditioned(mind, 1e-14 * maxd) {
                    return Err(singular(format!("pivot ratio {:.2e}", mind / maxd)));
                }
                Factor::Dense(lu)
            }
            Some(sym) => {
                let mat = SparseColMatRef::new(self.cc_pattern.as_ref(), &cc_vals);
                let lu = SparseLu::try_new_with_symbolic(sym.clone(), mat)
                    .map_err(|e| singular(format!("{e:?}")))?;
                Factor::Sparse(Box::new(lu))
            }
        };
        Ok(HarmonicFactor {
            harmonic: k,
            omega,
            values,
            dvalues,
            factor,
        })
    }

    /// The linear response of harmonic k at omega to the load `f` (all DOFs) with the imposed DOFs moving by
    /// `qo` (in the order of [`Self::imposed`]): Z^cc q_c = f_c - Z^co q_o (thesis eq. 5.4), all DOFs returned.
    pub fn solve_harmonic(
        &self,
        linear: &dyn LinearPart,
        k: usize,
        omega: f64,
        f: &[C64],
        qo: &[C64],
    ) -> Result<Vec<C64>, HbmError> {
        let fac = self.factor(linear, k, omega)?;
        let mut zq = vec![C64::new(0.0, 0.0); self.free.len()];
        self.apply_co(&fac, false, qo, &mut zq);
        let mut rhs = Mat::<C64>::zeros(self.free.len(), 1);
        for (i, &g) in self.free.iter().enumerate() {
            rhs[(i, 0)] = f[g] - zq[i];
        }
        self.solve(&fac, &mut rhs)?;
        let mut q = vec![C64::new(0.0, 0.0); self.n];
        for (i, &g) in self.free.iter().enumerate() {
            q[g] = rhs[(i, 0)];
        }
        for (i, &g) in self.imposed.iter().enumerate() {
            q[g] = qo[i];
        }
        Ok(q)
    }

    /// rhs <- (Z^cc)^{-1} rhs (columns of an nc x m matrix). Fails on non-finite results (singular Z).
    pub fn solve(&self, f: &HarmonicFactor, rhs: &mut Mat<C64>) -> Result<(), HbmError> {
        match &f.factor {
            Factor::Dense(lu) => {
                let n = rhs.nrows();
                let mut col = vec![C64::new(0.0, 0.0); n];
                let mut work = vec![C64::new(0.0, 0.0); n];
                for j in 0..rhs.ncols() {
                    for i in 0..n {
                        col[i] = rhs[(i, j)];
                    }
                    lu.solve_column(&mut col, &mut work);
                    for i in 0..n {
                        rhs[(i, j)] = col[i];
                    }
                }
            }
            Factor::Sparse(lu) => lu.solve_in_place(rhs.as_mut()),
        }
        for j in 0..rhs.ncols() {
            for i in 0..rhs.nrows() {
                let v = rhs[(i, j)];
                if !v.re.is_finite() || !v.im.is_finite() {
                    return Err(HbmError::Singular {
                        harmonic: f.harmonic,
                        omega: f.omega,
                        detail: "non-finite solution".into(),
                    });
                }
            }
        }
        Ok(())
    }

    fn apply_block(entries: &[BlockEntry], vals: &[C64], x: &[C64], y: &mut [C64]) {
        for &(i, j, p) in entries {
            y[i] += vals[p] * x[j];
        }
    }

    /// y += Z^cc x (or dZ^cc/domega x with `derivative`).
    pub fn apply_cc(&self, f: &HarmonicFactor, derivative: bool, x: &[C64], y: &mut [C64]) {
        let vals = if derivative { &f.dvalues } else { &f.values };
        let (cp, ri) = (self.cc_pattern.col_ptr(), self.cc_pattern.row_idx());
        for j in 0..self.free.len() {
            for p in cp[j]..cp[j + 1] {
                y[ri[p]] += vals[self.cc_map[p]] * x[j];
            }
        }
    }
    /// y_c += Z^co x_o.
    pub fn apply_co(&self, f: &HarmonicFactor, derivative: bool, x: &[C64], y: &mut [C64]) {
        Self::apply_block(
            &self.co,
            if derivative { &f.dvalues } else { &f.values },
            x,
            y,
        )
    }
    /// y_o += Z^oc x_c.
    pub fn apply_oc(&self, f: &HarmonicFactor, x: &[C64], y: &mut [C64]) {
        Self::apply_block(&self.oc, &f.values, x, y)
    }
    /// y_o += Z^oo x_o.
    pub fn apply_oo(&self, f: &HarmonicFactor, x: &[C64], y: &mut [C64]) {
        Self::apply_block(&self.oo, &f.values, x, y)
    }

    /// Dense Z^cc (or its derivative) — for the uncondensed cross-check formulation of small systems.
    pub fn dense_cc(&self, f: &HarmonicFactor, derivative: bool) -> Mat<C64> {
        let nc = self.free.len();
        let vals = if derivative { &f.dvalues } else { &f.values };
        let mut a = Mat::<C64>::zeros(nc, nc);
        let (cp, ri) = (self.cc_pattern.col_ptr(), self.cc_pattern.row_idx());
        for j in 0..nc {
            for p in cp[j]..cp[j + 1] {
                a[(ri[p], j)] += vals[self.cc_map[p]];
            }
        }
        a
    }

    /// A real constant matrix given on the full pattern, restricted to the free DOFs (dense).
    pub fn dense_cc_real(&self, full_values: &[f64]) -> Mat<f64> {
        let nc = self.free.len();
        let mut a = Mat::<f64>::zeros(nc, nc);
        let (cp, ri) = (self.cc_pattern.col_ptr(), self.cc_pattern.row_idx());
        for j in 0..nc {
            for p in cp[j]..cp[j + 1] {
                a[(ri[p], j)] += full_values[self.cc_map[p]];
            }
        }
        a
    }
}

/// Build a real sparse matrix from triplets (convenience for users of [`ConstantMdk::from_sparse`]).
pub fn sparse_from_triplets(
    n: usize,
    triplets: &[(usize, usize, f64)],
) -> Result<SparseColMat<usize, f64>, HbmError> {
    let t: Vec<Triplet<usize, usize, f64>> = triplets
        .iter()
        .map(|&(i, j, v)| Triplet::new(i, j, v))
        .collect();
    SparseColMat::try_new_from_triplets(n, n, &t).map_err(|e| HbmError::Linear(format!("{e:?}")))
}
