//! The hull as an HBM linear part: Z_k(w) = K + C - (k w)^2 (M + A(k w)) + i k w (D + B(k w)), with A and
//! B the consistent foundation matrices of a(x; w), b(x; w) (architecture, "Interfaces that matter").
//!
//! A(w) and B(w) are assembled once per frequency of the radiation grid and interpolated linearly in w
//! (linear interpolation of the assembled matrices equals assembling the linearly interpolated
//! distributions, and keeps the moments of a linearly interpolated database exact). Outside the grid they
//! follow the tail of `shipcargo_hydro::tail` with the exponents of the radiation model (matched to the
//! heave integrals of the end distributions): above the last frequency w_n, A = A_inf + f_p((w_n/w)^2)
//! (A(w_n) - A_inf) (A(w_n) held without A_inf) and B = B(w_n) (w_n/w)^n; below the first w_1,
//! A = A(0) + f_q((w/w_1)^2) (A(w_1) - A(0)) (A(w_1) held without A(0)) and B = B(w_1) (w/w_1)^m. Value and
//! heave slope are continuous at both ends (docs/vessel.md, "Beyond the radiation grid").
//!
//! Hill's method asks for the mass and damping of every harmonic block ([`LinearPart::mass_damping_at`]):
//! block k >= 1 sees A(k w), B(k w); block 0 sees A(w/2), B(w/2) (docs/hbm.md, "Frequency-dependent
//! linear parts").

use faer::sparse::SymbolicSparseColMat;
use num_complex::Complex64 as C64;
use shipcargo_hbm::LinearPart;
use shipcargo_hydro::tail::{self, TailExponents, TailWeights};
use std::collections::BTreeMap;

/// Builder of values on one shared column-compressed pattern.
#[derive(Debug, Clone, Default)]
pub struct PatternBuilder {
    n: usize,
    entries: BTreeMap<(usize, usize), usize>,
}

impl PatternBuilder {
    pub fn new(n: usize) -> Self {
        let mut b = PatternBuilder {
            n,
            entries: BTreeMap::new(),
        };
        for i in 0..n {
            b.entries.insert((i, i), 0);
        }
        b
    }

    /// Registers entry (row, col).
    pub fn add(&mut self, row: usize, col: usize) {
        self.entries.entry((col, row)).or_insert(0);
    }

    /// Freezes the pattern: (pattern, lookup of (row, col) -> value index).
    pub fn finish(mut self) -> (SymbolicSparseColMat<usize>, PatternIndex) {
        let mut col_ptr = vec![0usize; self.n + 1];
        let mut row_idx = Vec::with_capacity(self.entries.len());
        for (p, (&(j, i), slot)) in self.entries.iter_mut().enumerate() {
            *slot = p;
            col_ptr[j + 1] += 1;
            row_idx.push(i);
        }
        for j in 0..self.n {
            col_ptr[j + 1] += col_ptr[j];
        }
        let pattern = SymbolicSparseColMat::new_checked(self.n, self.n, col_ptr, None, row_idx);
        (pattern, PatternIndex(self.entries))
    }
}

/// (row, col) -> position in the values of a frozen pattern.
#[derive(Debug, Clone, Default)]
pub struct PatternIndex(BTreeMap<(usize, usize), usize>);

impl PatternIndex {
    pub fn get(&self, row: usize, col: usize) -> Option<usize> {
        self.0.get(&(col, row)).copied()
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// (row, col, position) of every entry.
    pub fn entries(&self) -> impl Iterator<Item = (usize, usize, usize)> + '_ {
        self.0.iter().map(|(&(j, i), &p)| (i, j, p))
    }
}

/// Interpolation of the radiation terms at one frequency: (array index, weight) pairs for a, b and their
/// derivatives in w. Index `grid.len()` is the w = infinity added mass, `grid.len() + 1` the w = 0 one.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct HydroWeights {
    pub a: [(usize, f64); 2],
    pub b: [(usize, f64); 2],
    pub da: [(usize, f64); 2],
    pub db: [(usize, f64); 2],
}

/// Weights of the rule of the module documentation at frequency `s` (rad/s), with the tail `tail` (its
/// `has_infinite` / `has_zero` say whether the arrays `grid.len()` / `grid.len() + 1` exist).
pub fn hydro_weights(grid: &[f64], tail: &TailExponents, s: f64) -> HydroWeights {
    let n = grid.len();
    let mut w = HydroWeights::default();
    if n == 0 || s <= 0.0 {
        return w;
    }
    let tol = 1e-9 * grid[n - 1];
    let last = n - 1;
    let pairs = |t: TailWeights, end: usize, limit: usize| {
        (
            [(end, t.end), (limit, t.limit)],
            [(end, t.d_end), (limit, t.d_limit)],
        )
    };
    if s < grid[0] - tol {
        (w.a, w.da) = pairs(tail::added_mass_low(tail, grid[0], s), 0, n + 1);
        (w.b, w.db) = pairs(tail::damping_low(tail, grid[0], s), 0, 0);
    } else if s > grid[last] + tol {
        (w.a, w.da) = pairs(tail::added_mass_high(tail, grid[last], s), last, n);
        (w.b, w.db) = pairs(tail::damping_high(tail, grid[last], s), last, last);
    } else if n == 1 {
        w.a = [(0, 1.0), (0, 0.0)];
        w.b = [(0, 1.0), (0, 0.0)];
    } else {
        let i = grid.partition_point(|&g| g <= s).clamp(1, last);
        let (lo, hi) = (i - 1, i);
        let h = grid[hi] - grid[lo];
        let t = ((s - grid[lo]) / h).clamp(0.0, 1.0);
        w.a = [(lo, 1.0 - t), (hi, t)];
        w.b = [(lo, 1.0 - t), (hi, t)];
        w.da = [(lo, -1.0 / h), (hi, 1.0 / h)];
        w.db = [(lo, -1.0 / h), (hi, 1.0 / h)];
    }
    w
}

/// The hull's per-harmonic dynamic stiffness on one sparsity pattern.
#[derive(Debug, Clone)]
pub struct VesselLinear {
    pub(crate) pattern: SymbolicSparseColMat<usize>,
    /// Structural and hydrostatic stiffness K + C.
    pub(crate) k: Vec<f64>,
    pub(crate) m: Vec<f64>,
    pub(crate) d: Vec<f64>,
    /// Radiation grid and the assembled A, B at each of its frequencies.
    pub(crate) grid: Vec<f64>,
    pub(crate) a: Vec<Vec<f64>>,
    pub(crate) b: Vec<Vec<f64>>,
    pub(crate) a_inf: Option<Vec<f64>>,
    pub(crate) a_zero: Option<Vec<f64>>,
    /// Exponents of the tail beyond the grid (from the radiation model).
    pub(crate) tail: TailExponents,
    pub(crate) frozen: bool,
    /// A free surge's hold in harmonic 0 only: (pattern position of the reference node's u, stiffness N/m).
    /// The mean surge has no restoring; the spring makes Z_0 regular and carries the mean horizontal load,
    /// which this model does not have (docs/vessel.md, "Surge").
    pub(crate) static_hold: Option<(usize, f64)>,
}

impl VesselLinear {
    fn array_a(&self, i: usize) -> &[f64] {
        if i == self.grid.len() {
            self.a_inf
                .as_deref()
                .expect("infinite-frequency added mass")
        } else if i == self.grid.len() + 1 {
            self.a_zero.as_deref().expect("zero-frequency added mass")
        } else {
            &self.a[i]
        }
    }

    /// Radiation frequency that harmonic k sees at fundamental omega.
    fn radiation_frequency(&self, k: usize, omega: f64) -> f64 {
        if k == 0 {
            0.0
        } else if self.frozen {
            omega
        } else {
            k as f64 * omega
        }
    }

    fn weights(&self, s: f64) -> HydroWeights {
        let tail = TailExponents {
            has_infinite: self.a_inf.is_some(),
            has_zero: self.a_zero.is_some(),
            ..self.tail
        };
        hydro_weights(&self.grid, &tail, s)
    }

    /// Sum of weighted arrays at position p.
    fn mix(&self, pairs: &[(usize, f64); 2], b: bool, p: usize) -> f64 {
        pairs
            .iter()
            .filter(|(_, w)| *w != 0.0)
            .map(|&(i, w)| w * if b { self.b[i][p] } else { self.array_a(i)[p] })
            .sum()
    }

    /// Added-mass values A(s) on the pattern at frequency s.
    pub fn added_mass_values(&self, s: f64) -> Vec<f64> {
        let w = self.weights(s);
        (0..self.k.len())
            .map(|p| self.mix(&w.a, false, p))
            .collect()
    }

    /// Damping values B(s) on the pattern at frequency s.
    pub fn damping_values_at(&self, s: f64) -> Vec<f64> {
        let w = self.weights(s);
        (0..self.k.len()).map(|p| self.mix(&w.b, true, p)).collect()
    }

    /// M + A and D + B that harmonic k sees at fundamental omega (harmonic 0: the dry M and D).
    pub fn harmonic_mass_damping(&self, k: usize, omega: f64) -> (Vec<f64>, Vec<f64>) {
        self.mass_damping_at_frequency(self.radiation_frequency(k, omega))
    }

    /// M + A(s) and D + B(s) at radiation frequency s (s <= 0: the dry M and D).
    pub fn mass_damping_at_frequency(&self, s: f64) -> (Vec<f64>, Vec<f64>) {
        let w = self.weights(s);
        let m = (0..self.m.len())
            .map(|p| self.m[p] + self.mix(&w.a, false, p))
            .collect();
        let d = (0..self.d.len())
            .map(|p| self.d[p] + self.mix(&w.b, true, p))
            .collect();
        (m, d)
    }

    /// Stiffness values K + C on the pattern.
    pub fn stiffness_values(&self) -> &[f64] {
        &self.k
    }

    /// The harmonic-0 surge hold (pattern position, stiffness N/m) of a free surge; None when held.
    pub fn static_hold(&self) -> Option<(usize, f64)> {
        self.static_hold
    }

    /// True when the radiation terms depend on frequency.
    pub fn has_radiation(&self) -> bool {
        !self.grid.is_empty()
    }
}

impl LinearPart for VesselLinear {
    fn n_dof(&self) -> usize {
        self.pattern.nrows()
    }

    fn pattern(&self) -> &SymbolicSparseColMat<usize> {
        &self.pattern
    }

    fn values(&self, k: usize, omega: f64, out: &mut [C64]) {
        let kw = k as f64 * omega;
        let s = self.radiation_frequency(k, omega);
        if self.grid.is_empty() || s <= 0.0 {
            for (p, o) in out.iter_mut().enumerate() {
                *o = C64::new(self.k[p] - kw * kw * self.m[p], kw * self.d[p]);
            }
            // harmonic 0 is always this branch (its radiation frequency is 0)
            if let (0, Some((p, ks))) = (k, self.static_hold) {
                out[p].re += ks;
            }
            return;
        }
        let w = self.weights(s);
        for (p, o) in out.iter_mut().enumerate() {
            let a = self.mix(&w.a, false, p);
            let b = self.mix(&w.b, true, p);
            *o = C64::new(self.k[p] - kw * kw * (self.m[p] + a), kw * (self.d[p] + b));
        }
    }

    fn values_domega(&self, k: usize, omega: f64, out: &mut [C64]) {
        let kf = k as f64;
        let kw = kf * omega;
        let s = self.radiation_frequency(k, omega);
        // ds/domega: k for the harmonic rule, 1 for frozen coefficients, 0 for the mean.
        let ds = if k == 0 {
            0.0
        } else if self.frozen {
            1.0
        } else {
            kf
        };
        let w = if self.grid.is_empty() || s <= 0.0 {
            HydroWeights::default()
        } else {
            self.weights(s)
        };
        for (p, o) in out.iter_mut().enumerate() {
            let a = self.mix(&w.a, false, p);
            let b = self.mix(&w.b, true, p);
            let da = self.mix(&w.da, false, p);
            let db = self.mix(&w.db, true, p);
            *o = C64::new(
                -2.0 * kf * kw * (self.m[p] + a) - kw * kw * da * ds,
                kf * (self.d[p] + b) + kw * db * ds,
            );
        }
    }

    fn mass_values(&self) -> Option<Vec<f64>> {
        (!self.has_radiation()).then(|| self.m.clone())
    }

    /// Hill block k's M + A and D + B (frozen per block; docs/hbm.md, "Frequency-dependent linear parts"):
    /// a perturbation e^{lambda t} of the fundamental strip (|Im lambda| <= w/2) has its block-k content at
    /// k w +- Im lambda. Block k >= 1 takes the centre k w of its band [k w - w/2, k w + w/2]. Block 0's
    /// content lies at |Im lambda| in [0, w/2]; it takes w/2, where it meets block 1 at a period doubling,
    /// so that its error bound (w/2) is every block's and the hull it sees is wet (its dry mass alone is
    /// several times too light for the rigid modes near their natural frequencies). Fold verdicts do not
    /// depend on the choice (lambda = 0 is an eigenvalue of J alone). Frozen coefficients: every block at w.
    fn mass_damping_at(&self, k: usize, omega: f64) -> Option<(Vec<f64>, Vec<f64>)> {
        if k == 0 && self.has_radiation() {
            let s = if self.frozen { omega } else { 0.5 * omega };
            return Some(self.mass_damping_at_frequency(s));
        }
        Some(self.harmonic_mass_damping(k, omega))
    }

    fn damping_values(&self) -> Option<Vec<f64>> {
        (!self.has_radiation()).then(|| self.d.clone())
    }
}
