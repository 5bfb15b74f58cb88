//! The linear part of the equations of motion, given per harmonic as a complex dynamic stiffness
//! Z_k(omega) on a fixed sparsity pattern (docs/hbm.md, "Unknowns and linear part").
//!
//! A [`LinearPart`] only fills values; the engine ([`LinearSolver`]) partitions the DOFs into free (c) and
//! imposed (o) ones (thesis eq. 5.4), computes the symbolic LU of Z^cc once and a numeric LU per (k, omega).
//! Frequency-dependent terms (added mass A(k w), damping B(k w)) are evaluated by the implementor at k*omega.

use crate::band::{bandwidths, fill_band, reverse_cuthill_mckee, BandLu};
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
    /// Mass and viscous damping values on the pattern for harmonic block k of Hill's method at fundamental
    /// omega; None when the part has no such split. A frequency-dependent part evaluates them at one
    /// frequency of the block's band k omega +- omega/2 (docs/hbm.md, "Frequency-dependent linear parts");
    /// for block 0 that frequency is the part's choice (the hull's: omega/2), not the harmonic balance's
    /// k omega = 0.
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
    band: Option<BandPlan>,
    /// For every entry (i, j) of the cc pattern the index of (j, i); None if the pattern is not symmetric.
    cc_transpose: Option<Vec<usize>>,
}

/// Ordering and bandwidths of the banded LU of Z^cc.
struct BandPlan {
    /// perm[new] = old, iperm[old] = new
    perm: Vec<usize>,
    iperm: Vec<usize>,
    kl: usize,
    ku: usize,
}

impl BandPlan {
    /// Column `col` (original ordering) into column `c` of `m` row-interleaved right-hand sides of a banded
    /// solve (band ordering).
    fn gather(&self, col: &[C64], rows: &mut [C64], m: usize, c: usize) {
        for (new, &old) in self.perm.iter().enumerate() {
            rows[new * m + c] = col[old];
        }
    }
    /// Column `c` of the `m` row-interleaved right-hand sides of a banded solve (band ordering), back in
    /// the original ordering.
    fn scatter(&self, rows: &[C64], m: usize, c: usize, col: &mut [C64]) {
        for (new, &old) in self.perm.iter().enumerate() {
            col[old] = rows[new * m + c];
        }
    }
}

/// The banded LU is chosen when its factor work n kl (kl + ku + 1) is at most this many times the
/// number of entries of Z^cc (a chain: 1, the benchmark beam with two DOFs per node: 3.5). A general sparse
/// LU costs a few times the entries of its factors plus its symbolic bookkeeping per factorisation; a band
/// that is much wider than the pattern is dense is left to it. Measured: the beam's Z^cc (band 3, 3)
/// 15 % less frequency-data time banded; the coupled ship-cargo model (599 free DOFs, band 13, 13 after
/// reverse Cuthill-McKee, work 47 per entry) 45 % more, so it stays sparse.
const BAND_WORK_PER_ENTRY: usize = 16;

enum Factor {
    Dense(SmallLu<C64>),
    Band(BandLu<C64>),
    Sparse(Box<SparseLu<usize, C64>>),
}

/// Dense LU with partial pivoting in one column-major buffer, for the small systems solved thousands of
/// times per branch (Z^cc below [`DENSE_LIMIT`] DOFs, condensed Newton matrices): no work-space
/// allocation per factorisation or solve (a general library LU allocates its scratch on every call, which
/// dominated the 2-DOF benchmarks), and [`SmallLu::refill`] refactors into the same buffers.
pub(crate) struct SmallLu<T> {
    n: usize,
    /// L (unit, below the diagonal) and U, column-major
    lu: Vec<T>,
    /// Row interchanges in order (LAPACK's ipiv): row k was swapped with row ipiv[k] >= k.
    ipiv: Vec<usize>,
}

pub(crate) trait Scalar:
    Copy
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
    + std::ops::SubAssign
{
    fn modulus(self) -> f64;
    /// |x|^2: orders pivots like the modulus without its hypot.
    fn modulus_sqr(self) -> f64;
    /// |Re| + |Im|: the pivot measure of LAPACK's izamax (dcabs1), without the hypot of the modulus.
    fn abs1(self) -> f64;
    fn is_zero(self) -> bool;
    fn zero() -> Self;
    fn one() -> Self;
}
impl Scalar for f64 {
    fn modulus(self) -> f64 {
        self.abs()
    }
    fn modulus_sqr(self) -> f64 {
        self * self
    }
    fn abs1(self) -> f64 {
        self.abs()
    }
    fn is_zero(self) -> bool {
        self == 0.0
    }
    fn zero() -> Self {
        0.0
    }
    fn one() -> Self {
        1.0
    }
}
impl Scalar for C64 {
    fn modulus(self) -> f64 {
        self.norm()
    }
    fn modulus_sqr(self) -> f64 {
        self.norm_sqr()
    }
    fn abs1(self) -> f64 {
        self.re.abs() + self.im.abs()
    }
    fn is_zero(self) -> bool {
        self.re == 0.0 && self.im == 0.0
    }
    fn zero() -> Self {
        C64::new(0.0, 0.0)
    }
    fn one() -> Self {
        C64::new(1.0, 0.0)
    }
}

impl<T: Scalar> SmallLu<T> {
    /// Factor the column-major n x n matrix `a` (consumed).
    pub(crate) fn new(n: usize, a: Vec<T>) -> Self {
        let mut lu = Self {
            n,
            lu: a,
            ipiv: Vec::new(),
        };
        lu.factor();
        lu
    }

    /// The factors of P A = L U computed elsewhere (faer's blocked LU, for the larger dense blocks):
    /// `lu` holds L (unit, below the diagonal) and U column-major, `perm[i]` is the row of A that is row i
    /// of P A.
    pub(crate) fn from_factors(n: usize, lu: Vec<T>, perm: &[usize]) -> Self {
        // the permutation as LAPACK's sequence of interchanges, which the solve applies in order
        let mut at: Vec<usize> = (0..n).collect();
        let mut pos: Vec<usize> = (0..n).collect();
        let mut ipiv = Vec::with_capacity(n);
        for (k, &want) in perm.iter().enumerate().take(n) {
            let p = pos[want];
            ipiv.push(p);
            let (rk, rp) = (at[k], at[p]);
            at.swap(k, p);
            pos[rk] = p;
            pos[rp] = k;
        }
        Self { n, lu, ipiv }
    }

    /// Refactor an n x n matrix written by `fill` into the zeroed column-major buffer of this one.
    pub(crate) fn refill(&mut self, n: usize, fill: impl FnOnce(&mut [T])) {
        self.n = n;
        self.lu.clear();
        self.lu.resize(n * n, T::zero());
        fill(&mut self.lu);
        self.factor();
    }

    fn factor(&mut self) {
        let n = self.n;
        let a = &mut self.lu;
        self.ipiv.clear();
        for k in 0..n {
            // the largest |a_ik| (compared squared: the same order without a hypot per entry)
            let (mut p, mut best) = (k, a[k * n + k].modulus_sqr());
            for i in k + 1..n {
                let v = a[k * n + i].modulus_sqr();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            self.ipiv.push(p);
            if p != k {
                for j in 0..n {
                    a.swap(j * n + k, j * n + p);
                }
            }
            let piv = a[k * n + k];
            if piv.is_zero() {
                continue;
            }
            for i in k + 1..n {
                a[k * n + i] = a[k * n + i] / piv;
            }
            // column k (the multipliers) and the columns right of it as disjoint slices, so that the
            // update loop has no bounds checks and vectorises
            let (left, right) = a.split_at_mut((k + 1) * n);
            let lk = &left[k * n + k + 1..(k + 1) * n];
            for col in right.chunks_exact_mut(n) {
                let akj = col[k];
                if akj.is_zero() {
                    continue;
                }
                for (x, &l) in col[k + 1..].iter_mut().zip(lk) {
                    *x -= l * akj;
                }
            }
        }
    }
    /// Smallest and largest |U_ii|.
    pub(crate) fn pivot_range(&self) -> (f64, f64) {
        let n = self.n;
        (0..n).fold((f64::INFINITY, 0.0f64), |(lo, hi), i| {
            let v = self.lu[i * n + i].modulus();
            (lo.min(v), hi.max(v))
        })
    }
    /// x <- A^-1 x for one column, in place (row interchanges applied in order, then L and U).
    pub(crate) fn solve_in_place(&self, x: &mut [T]) {
        #[cfg(target_arch = "x86_64")]
        if self.n >= SIMD_MIN && has_avx2_fma() {
            // SAFETY: the CPU has the features the function is compiled for.
            unsafe { self.solve_in_place_avx2(x) };
            return;
        }
        self.solve_kernel(x);
    }

    /// The solve compiled for AVX2 and FMA (four f64 per instruction instead of SSE2's two), chosen at run
    /// time so that the binary runs on any x86-64.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn solve_in_place_avx2(&self, x: &mut [T]) {
        self.solve_kernel(x);
    }

    #[inline(always)]
    fn solve_kernel(&self, x: &mut [T]) {
        let n = self.n;
        for (k, &p) in self.ipiv.iter().enumerate() {
            if p != k {
                x.swap(k, p);
            }
        }
        let x = &mut x[..n];
        for k in 0..n {
            let xk = x[k];
            let col = &self.lu[k * n..(k + 1) * n];
            for (xi, &l) in x[k + 1..].iter_mut().zip(&col[k + 1..]) {
                *xi -= l * xk;
            }
        }
        for k in (0..n).rev() {
            let col = &self.lu[k * n..(k + 1) * n];
            x[k] = x[k] / col[k];
            let xk = x[k];
            for (xi, &u) in x[..k].iter_mut().zip(&col[..k]) {
                *xi -= u * xk;
            }
        }
    }
}

/// True if the CPU has AVX2 and FMA, for the kernels compiled for them (std caches the detection).
#[cfg(target_arch = "x86_64")]
#[inline]
fn has_avx2_fma() -> bool {
    std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
}

/// From this order on the single-column solves of [`SmallLu`] run the AVX2 kernel (where the CPU has it);
/// below it the columns are too short to fill the vectors.
const SIMD_MIN: usize = 16;

/// From this order on dense products, matrix-vector products and LUs go to faer's blocked SIMD kernels;
/// below it their dispatch costs more than the arithmetic (the 2-DOF examples: blocks of 2 and 4).
pub(crate) const FAER_MIN: usize = 64;

impl SmallLu<f64> {
    /// Factor `a` by faer's blocked LU (for blocks of order [`FAER_MIN`] and up, where the unblocked
    /// elimination streams the matrix once per column), kept in this type's layout for its single-column
    /// solves.
    pub(crate) fn blocked(a: faer::MatRef<'_, f64>) -> Self {
        Self::from_faer(&a.partial_piv_lu())
    }

    /// The factors of faer's LU in this type's layout.
    pub(crate) fn from_faer(f: &faer::linalg::solvers::PartialPivLu<f64>) -> Self {
        let (l, u) = (f.L(), f.U());
        let n = u.nrows();
        let mut lu = vec![0.0; n * n];
        for j in 0..n {
            for i in 0..n {
                lu[j * n + i] = if i > j { l[(i, j)] } else { u[(i, j)] };
            }
        }
        Self::from_factors(n, lu, f.P().arrays().0)
    }
}

thread_local! {
    /// Right-hand sides of banded solves, interleaved by row; kept per thread, as a fresh buffer of this
    /// size (~200 kB for 1000 DOFs and 13 columns) was zeroed and page-faulted per call.
    static BAND_ROWS: std::cell::RefCell<Vec<C64>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Z_k(omega) of one harmonic: values, derivative values and the LU of Z^cc.
pub struct HarmonicFactor {
    pub harmonic: usize,
    pub omega: f64,
    values: Vec<C64>,
    dvalues: Vec<C64>,
    /// None only after a failed refactorisation.
    factor: Option<Factor>,
    /// Z^cc and dZ^cc/domega equal their transposes (complex symmetric, not Hermitian).
    symmetric: bool,
}

impl HarmonicFactor {
    /// True if Z^cc = (Z^cc)^T and dZ^cc/domega = (dZ^cc/domega)^T exactly (symmetric M, D, K).
    pub fn symmetric(&self) -> bool {
        self.symmetric
    }
}

impl LinearSolver {
    /// `imposed`: DOF indices with prescribed motion (sorted, unique, < n).
    pub fn new(linear: &dyn LinearPart, imposed: &[usize]) -> Result<Self, HbmError> {
        Self::with_band_work(linear, imposed, BAND_WORK_PER_ENTRY)
    }

    /// As [`Self::new`], with the banded LU of Z^cc above [`DENSE_LIMIT`] DOFs chosen when its factor work
    /// is at most `band_work_per_entry` times the entries of Z^cc (else the general sparse LU; 0 takes it
    /// for every non-diagonal pattern).
    pub(crate) fn with_band_work(
        linear: &dyn LinearPart,
        imposed: &[usize],
        band_work_per_entry: usize,
    ) -> Result<Self, HbmError> {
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
        let cc_transpose = {
            let (cp, ri) = (cc_pattern.col_ptr(), cc_pattern.row_idx());
            let mut tr = Vec::with_capacity(ri.len());
            let mut ok = true;
            'cols: for j in 0..nc {
                for &i in &ri[cp[j]..cp[j + 1]] {
                    // rows are sorted within each column
                    match ri[cp[i]..cp[i + 1]].binary_search(&j) {
                        Ok(q) => tr.push(cp[i] + q),
                        Err(_) => {
                            ok = false;
                            break 'cols;
                        }
                    }
                }
            }
            ok.then_some(tr)
        };
        let band = if nc > DENSE_LIMIT {
            band_plan(&cc_pattern, band_work_per_entry)
        } else {
            None
        };
        let symbolic = if nc > DENSE_LIMIT && band.is_none() {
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
            band,
            cc_transpose,
        })
    }

    /// "dense", "band (kl, ku)" or "sparse": how Z^cc is factorised.
    pub fn factorisation(&self) -> String {
        match (&self.band, &self.symbolic) {
            (Some(b), _) => format!("band ({}, {})", b.kl, b.ku),
            (None, Some(_)) => "sparse".into(),
            (None, None) => "dense".into(),
        }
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
        let mut f = HarmonicFactor {
            harmonic: k,
            omega,
            values: Vec::new(),
            dvalues: Vec::new(),
            factor: None,
            symmetric: false,
        };
        self.refactor(linear, k, omega, &mut f)?;
        Ok(f)
    }

    /// Factorise Z_k^cc(omega) into `f`, reusing its buffers (values, LU storage) when the factorisation
    /// is of the same kind: the continuation refactors every harmonic at every new frequency, and for small
    /// models allocating them again cost more than the factorisation itself. On error `f` holds no factor.
    pub fn refactor(
        &self,
        linear: &dyn LinearPart,
        k: usize,
        omega: f64,
        f: &mut HarmonicFactor,
    ) -> Result<(), HbmError> {
        let nnz = linear.pattern().row_idx().len();
        f.harmonic = k;
        f.omega = omega;
        let old = f.factor.take();
        f.values.clear();
        f.values.resize(nnz, C64::new(0.0, 0.0));
        f.dvalues.clear();
        f.dvalues.resize(nnz, C64::new(0.0, 0.0));
        linear.values(k, omega, &mut f.values);
        linear.values_domega(k, omega, &mut f.dvalues);
        let values = &f.values;
        let nc = self.free.len();
        let singular = |detail: String| HbmError::Singular {
            harmonic: k,
            omega,
            detail,
        };
        if self.cc_map.iter().any(|&p| {
            let v = values[p];
            !v.re.is_finite() || !v.im.is_finite()
        }) {
            return Err(singular("non-finite entries".into()));
        }
        let cc_map = &self.cc_map;
        let factor = match (&self.band, &self.symbolic) {
            (Some(plan), _) => {
                let fill = |ab: &mut Vec<C64>| {
                    fill_band(
                        &self.cc_pattern,
                        &plan.iperm,
                        plan.kl,
                        plan.ku,
                        |p| values[cc_map[p]],
                        ab,
                    )
                };
                let lu = match old {
                    Some(Factor::Band(mut lu)) => {
                        lu.refill(fill);
                        lu
                    }
                    _ => {
                        let mut ab = Vec::new();
                        fill(&mut ab);
                        BandLu::new(nc, plan.kl, plan.ku, ab)
                    }
                };
                let (mind, maxd) = lu.pivot_range();
                if !is_well_conditioned(mind, 1e-14 * maxd) {
                    return Err(singular(format!("pivot ratio {:.2e}", mind / maxd)));
                }
                Factor::Band(lu)
            }
            (None, None) => {
                let (cp, ri) = (self.cc_pattern.col_ptr(), self.cc_pattern.row_idx());
                let fill = |a: &mut [C64]| {
                    for j in 0..nc {
                        for p in cp[j]..cp[j + 1] {
                            a[j * nc + ri[p]] += values[cc_map[p]];
                        }
                    }
                };
                let lu = match old {
                    Some(Factor::Dense(mut lu)) => {
                        lu.refill(nc, fill);
                        lu
                    }
                    _ => {
                        let mut a = vec![C64::new(0.0, 0.0); nc * nc];
                        fill(&mut a);
                        SmallLu::new(nc, a)
                    }
                };
                // Partial pivoting does not fail on singular matrices; check the pivots of U.
                let (mind, maxd) = lu.pivot_range();
                if nc > 0 && !is_well_conditioned(mind, 1e-14 * maxd) {
                    return Err(singular(format!("pivot ratio {:.2e}", mind / maxd)));
                }
                Factor::Dense(lu)
            }
            (None, Some(sym)) => {
                let cc_vals: Vec<C64> = cc_map.iter().map(|&p| values[p]).collect();
                let mat = SparseColMatRef::new(self.cc_pattern.as_ref(), &cc_vals);
                let lu = SparseLu::try_new_with_symbolic(sym.clone(), mat)
                    .map_err(|e| singular(format!("{e:?}")))?;
                Factor::Sparse(Box::new(lu))
            }
        };
        let dvalues = &f.dvalues;
        f.symmetric = self.cc_transpose.as_ref().is_some_and(|tr| {
            tr.iter().enumerate().all(|(p, &q)| {
                let (a, b) = (cc_map[p], cc_map[q]);
                values[a] == values[b] && dvalues[a] == dvalues[b]
            })
        });
        f.factor = Some(factor);
        Ok(())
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

    /// With a banded factor: `y[:, e] = (Z^cc)^{-1} w_e` for the sparse columns `w_e` (entries (i, v)) and
    /// `q = (Z^cc)^{-1} b`, assembled and solved in the band's row-interleaved layout without a dense
    /// right-hand side (the frequency data of large models: the copies of that matrix into and out of the
    /// solve were about a third of their time). Returns false, touching nothing, for other factors.
    pub(crate) fn solve_sparse_columns(
        &self,
        f: &HarmonicFactor,
        w: &[Vec<(usize, f64)>],
        b: &[C64],
        y: &mut Mat<C64>,
        q: &mut [C64],
    ) -> Result<bool, HbmError> {
        let (Some(Factor::Band(lu)), Some(plan)) = (f.factor.as_ref(), self.band.as_ref()) else {
            return Ok(false);
        };
        let (n, ne) = (b.len(), w.len());
        let m = ne + 1;
        let finite = BAND_ROWS.with_borrow_mut(|rows| {
            rows.clear();
            rows.resize(n * m, C64::new(0.0, 0.0));
            for (e, col) in w.iter().enumerate() {
                for &(i, v) in col {
                    rows[plan.iperm[i] * m + e] += C64::new(v, 0.0);
                }
            }
            plan.gather(b, rows, m, ne);
            lu.solve_rows(&mut rows[..n * m], m);
            for e in 0..ne {
                plan.scatter(rows, m, e, y.col_as_slice_mut(e));
            }
            plan.scatter(rows, m, ne, q);
            rows[..n * m]
                .iter()
                .all(|v| v.re.is_finite() && v.im.is_finite())
        });
        if finite {
            Ok(true)
        } else {
            Err(HbmError::Singular {
                harmonic: f.harmonic,
                omega: f.omega,
                detail: "non-finite solution".into(),
            })
        }
    }

    /// rhs <- (Z^cc)^{-1} rhs (columns of an nc x m matrix). Fails on non-finite results (singular Z).
    pub fn solve(&self, f: &HarmonicFactor, rhs: &mut Mat<C64>) -> Result<(), HbmError> {
        self.solve_columns(f, rhs, 0)
    }

    /// As [`Self::solve`] for the columns `first..` of `rhs` only.
    pub fn solve_columns(
        &self,
        f: &HarmonicFactor,
        rhs: &mut Mat<C64>,
        first: usize,
    ) -> Result<(), HbmError> {
        let bad = || HbmError::Singular {
            harmonic: f.harmonic,
            omega: f.omega,
            detail: "non-finite solution".into(),
        };
        match f.factor.as_ref().ok_or_else(bad)? {
            Factor::Dense(lu) => {
                for j in first..rhs.ncols() {
                    lu.solve_in_place(rhs.col_as_slice_mut(j));
                }
            }
            Factor::Band(lu) => {
                let plan = self.band.as_ref().expect("band factor has a plan");
                let (n, m) = (rhs.nrows(), rhs.ncols() - first);
                BAND_ROWS.with_borrow_mut(|rows| {
                    rows.resize(n * m, C64::new(0.0, 0.0));
                    for c in 0..m {
                        plan.gather(rhs.col_as_slice(first + c), rows, m, c);
                    }
                    lu.solve_rows(&mut rows[..n * m], m);
                    for c in 0..m {
                        plan.scatter(rows, m, c, rhs.col_as_slice_mut(first + c));
                    }
                });
            }
            Factor::Sparse(lu) => {
                let m = rhs.ncols() - first;
                lu.solve_in_place(rhs.as_mut().subcols_mut(first, m))
            }
        }
        for j in first..rhs.ncols() {
            if rhs
                .col_as_slice(j)
                .iter()
                .any(|v| !v.re.is_finite() || !v.im.is_finite())
            {
                return Err(bad());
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

/// The banded plan of Z^cc if the band is cheap: the natural ordering or reverse Cuthill-McKee,
/// whichever has the smaller factor work n kl (kl + ku + 1), if that is at most
/// `band_work_per_entry` (in the product [`BAND_WORK_PER_ENTRY`]) times the entries of the pattern.
fn band_plan(
    pattern: &SymbolicSparseColMat<usize>,
    band_work_per_entry: usize,
) -> Option<BandPlan> {
    let n = pattern.ncols();
    let work = |(kl, ku): (usize, usize)| n * kl * (kl + ku + 1);
    let natural: Vec<usize> = (0..n).collect();
    let bw_natural = bandwidths(pattern, &natural);
    let rcm = reverse_cuthill_mckee(pattern);
    let mut irc = vec![0; n];
    for (new, &old) in rcm.iter().enumerate() {
        irc[old] = new;
    }
    let bw_rcm = bandwidths(pattern, &irc);
    let (perm, iperm, (kl, ku)) = if work(bw_rcm) < work(bw_natural) {
        (rcm, irc, bw_rcm)
    } else {
        (natural.clone(), natural, bw_natural)
    };
    (work((kl, ku)) <= band_work_per_entry * pattern.row_idx().len()).then_some(BandPlan {
        perm,
        iperm,
        kl,
        ku,
    })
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::band::tests::lcg;

    #[test]
    fn blocked_lu_solves_as_the_unblocked_one() {
        let n = 37;
        let mut seed = 7u64;
        let a = faer::Mat::<f64>::from_fn(n, n, |_, _| lcg(&mut seed));
        let b: Vec<f64> = (0..n).map(|_| lcg(&mut seed)).collect();
        let unblocked = SmallLu::new(n, (0..n * n).map(|p| a[(p % n, p / n)]).collect());
        let blocked = SmallLu::blocked(a.as_ref());
        let (mut x1, mut x2) = (b.clone(), b.clone());
        unblocked.solve_in_place(&mut x1);
        blocked.solve_in_place(&mut x2);
        // A x = b to round-off, and both the same
        for i in 0..n {
            let ax: f64 = (0..n).map(|j| a[(i, j)] * x2[j]).sum();
            assert!((ax - b[i]).abs() < 1e-12, "row {i}: {ax} vs {}", b[i]);
            assert!((x1[i] - x2[i]).abs() < 1e-10 * x1[i].abs().max(1.0));
        }
    }

    /// A beam-like model (two DOFs per node, 4x4 element blocks) of `nodes` nodes, numbered in a
    /// scrambled order so that the band comes from the reordering.
    fn beam_like(nodes: usize, seed: u64) -> ConstantMdk {
        let n = 2 * nodes;
        let label: Vec<usize> = (0..n).map(|i| (i * 37 + 11) % n).collect();
        let mut st = seed;
        let (mut tm, mut td, mut tk) = (Vec::new(), Vec::new(), Vec::new());
        for e in 0..nodes - 1 {
            let dofs = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3];
            for a in 0..4 {
                for b in a..4 {
                    let (k, m, d) = (lcg(&mut st), lcg(&mut st), lcg(&mut st));
                    let diag = if a == b { 4.0 } else { 0.0 };
                    for (i, j) in [(dofs[a], dofs[b]), (dofs[b], dofs[a])] {
                        if a == b && i != dofs[a] {
                            continue;
                        }
                        tk.push((label[i], label[j], k + diag));
                        tm.push((label[i], label[j], 0.1 * m + 0.5 * diag));
                        td.push((label[i], label[j], 0.01 * d));
                        if a == b {
                            break;
                        }
                    }
                }
            }
        }
        ConstantMdk::from_sparse(
            &sparse_from_triplets(n, &tm).unwrap(),
            &sparse_from_triplets(n, &td).unwrap(),
            &sparse_from_triplets(n, &tk).unwrap(),
        )
        .unwrap()
    }

    #[test]
    fn band_lu_after_rcm_matches_the_sparse_lu() {
        for (nodes, imposed) in [(60usize, vec![]), (101, vec![0usize, 57])] {
            let lin = beam_like(nodes, 3 + nodes as u64);
            let band = LinearSolver::new(&lin, &imposed).unwrap();
            let sparse = LinearSolver::with_band_work(&lin, &imposed, 0).unwrap();
            assert!(
                band.factorisation().starts_with("band"),
                "{}",
                band.factorisation()
            );
            assert_eq!(sparse.factorisation(), "sparse");
            let nc = band.free().len();
            let mut st = 99u64;
            for (k, omega) in [(0usize, 0.7), (1, 0.7), (3, 1.9), (20, 0.35)] {
                let fb = band.factor(&lin, k, omega).unwrap();
                let fs = sparse.factor(&lin, k, omega).unwrap();
                let rhs = Mat::<C64>::from_fn(nc, 4, |_, _| C64::new(lcg(&mut st), lcg(&mut st)));
                let (mut xb, mut xs) = (rhs.clone(), rhs.clone());
                band.solve(&fb, &mut xb).unwrap();
                sparse.solve(&fs, &mut xs).unwrap();
                // residual Z x - b of the band solution, and agreement with the sparse one
                let mut worst = 0.0f64;
                let mut scale = 0.0f64;
                for j in 0..4 {
                    let x: Vec<C64> = (0..nc).map(|i| xb[(i, j)]).collect();
                    let mut zx = vec![C64::new(0.0, 0.0); nc];
                    band.apply_cc(&fb, false, &x, &mut zx);
                    for i in 0..nc {
                        worst = worst.max((zx[i] - rhs[(i, j)]).norm());
                        scale = scale.max(xs[(i, j)].norm());
                    }
                }
                let diff = (0..4)
                    .flat_map(|j| (0..nc).map(move |i| (i, j)))
                    .fold(0.0f64, |m, (i, j)| m.max((xb[(i, j)] - xs[(i, j)]).norm()));
                assert!(worst < 1e-11, "k {k}: residual {worst:.2e}");
                assert!(
                    diff < 1e-10 * scale,
                    "k {k}: band vs sparse {diff:.2e} (|x| {scale:.2e})"
                );
            }
        }
    }
}
