//! Banded LU with partial pivoting for the per-harmonic dynamic stiffness Z_k^cc of chain- and beam-like
//! models, after a bandwidth-reducing ordering (reverse Cuthill-McKee).
//!
//! Storage and algorithm follow LAPACK's `zgbtf2` / `zgbtrs` (Anderson et al., *LAPACK Users' Guide*,
//! 3rd ed. 1999, "Band Storage"): for kl sub- and ku super-diagonals column j keeps the rows
//! j - kl - ku ..= j + kl (the extra kl rows above hold the fill of the row interchanges), the factor costs
//! O(n kl (kl + ku)) and a solve O(n (2 kl + ku)) per right-hand side, against a general sparse LU's
//! symbolic bookkeeping per numeric factorisation.

use crate::linear::Scalar;
use faer::sparse::SymbolicSparseColMat;
use num_complex::Complex64 as C64;

/// Reverse Cuthill-McKee ordering of the symmetrised pattern (George & Liu, *Computer Solution of Large
/// Sparse Positive Definite Systems*, 1981, envelope methods): breadth-first from a pseudo-peripheral node of each
/// connected component, neighbours by increasing degree, reversed. Returns `perm` with
/// `perm[new] = old`.
pub(crate) fn reverse_cuthill_mckee(pattern: &SymbolicSparseColMat<usize>) -> Vec<usize> {
    let n = pattern.ncols();
    let adj = symmetric_adjacency(pattern);
    let degree: Vec<usize> = adj.iter().map(|a| a.len()).collect();
    let mut visited = vec![false; n];
    let mut level = vec![usize::MAX; n];
    let mut order = Vec::with_capacity(n);
    // Breadth-first search from `s` over the unvisited nodes, neighbours by increasing degree: the
    // visiting order and its depth.
    let mut bfs = |s: usize, visited: &[bool]| -> (Vec<usize>, usize) {
        let mut out = vec![s];
        level[s] = 0;
        let mut head = 0;
        let mut nb = Vec::new();
        while head < out.len() {
            let v = out[head];
            head += 1;
            nb.clear();
            nb.extend(
                adj[v]
                    .iter()
                    .copied()
                    .filter(|&u| !visited[u] && level[u] == usize::MAX),
            );
            nb.sort_by_key(|&u| (degree[u], u));
            for &u in &nb {
                level[u] = level[v] + 1;
                out.push(u);
            }
        }
        let depth = level[*out.last().expect("non-empty")];
        for &u in &out {
            level[u] = usize::MAX;
        }
        (out, depth)
    };
    for start in 0..n {
        if visited[start] {
            continue;
        }
        // pseudo-peripheral start: restart from the last (deepest) node while the depth grows
        let (mut comp, mut depth) = bfs(start, &visited);
        for _ in 0..8 {
            let (cand, d) = bfs(*comp.last().expect("non-empty"), &visited);
            if d > depth {
                comp = cand;
                depth = d;
            } else {
                break;
            }
        }
        for &v in &comp {
            visited[v] = true;
        }
        order.extend(comp);
    }
    order.reverse();
    order
}

fn symmetric_adjacency(pattern: &SymbolicSparseColMat<usize>) -> Vec<Vec<usize>> {
    let n = pattern.ncols();
    let mut adj = vec![Vec::new(); n];
    let (cp, ri) = (pattern.col_ptr(), pattern.row_idx());
    for j in 0..n {
        for &i in &ri[cp[j]..cp[j + 1]] {
            if i != j {
                adj[i].push(j);
                adj[j].push(i);
            }
        }
    }
    for a in &mut adj {
        a.sort_unstable();
        a.dedup();
    }
    adj
}

/// Lower and upper bandwidth of the pattern under the ordering `iperm` (`iperm[old] = new`).
pub(crate) fn bandwidths(pattern: &SymbolicSparseColMat<usize>, iperm: &[usize]) -> (usize, usize) {
    let (cp, ri) = (pattern.col_ptr(), pattern.row_idx());
    let (mut kl, mut ku) = (0, 0);
    for j in 0..pattern.ncols() {
        for &i in &ri[cp[j]..cp[j + 1]] {
            let (a, b) = (iperm[i], iperm[j]);
            if a > b {
                kl = kl.max(a - b);
            } else {
                ku = ku.max(b - a);
            }
        }
    }
    (kl, ku)
}

/// Banded LU factors (LAPACK band storage, leading dimension 2 kl + ku + 1) and row interchanges.
pub(crate) struct BandLu<T> {
    n: usize,
    kl: usize,
    ku: usize,
    ab: Vec<T>,
    ipiv: Vec<usize>,
    /// 1 / U_jj (a complex division costs several multiplications; the solves multiply instead)
    inv_diag: Vec<T>,
}

impl<T: Scalar> BandLu<T> {
    /// Leading dimension of the band storage.
    pub(crate) fn ldab(kl: usize, ku: usize) -> usize {
        2 * kl + ku + 1
    }

    /// Index of A(i, j) (|i - j| within the band) in the storage.
    #[inline]
    fn at(kl: usize, ku: usize, i: usize, j: usize) -> usize {
        j * Self::ldab(kl, ku) + kl + ku + i - j
    }

    /// Factor the matrix given in band storage `ab` (entries outside the original band zero), in place
    /// (LAPACK zgbtf2, unblocked).
    pub(crate) fn new(n: usize, kl: usize, ku: usize, ab: Vec<T>) -> Self {
        let mut lu = Self {
            n,
            kl,
            ku,
            ab,
            ipiv: Vec::new(),
            inv_diag: Vec::new(),
        };
        lu.factor();
        lu
    }

    /// Refactor a matrix of the same shape written by `fill` into this factor's band storage (which
    /// `fill` clears and resizes), reusing its buffers.
    pub(crate) fn refill(&mut self, fill: impl FnOnce(&mut Vec<T>)) {
        fill(&mut self.ab);
        self.factor();
    }

    fn factor(&mut self) {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        let ab = &mut self.ab;
        let ld = Self::ldab(kl, ku);
        debug_assert_eq!(ab.len(), ld * n);
        let ipiv = &mut self.ipiv;
        ipiv.clear();
        ipiv.resize(n, 0);
        let inv_diag = &mut self.inv_diag;
        inv_diag.clear();
        let kv = kl + ku;
        // last column touched so far by row interchanges
        let mut ju = 0usize;
        for j in 0..n {
            let km = kl.min(n - 1 - j);
            let (mut p, mut best) = (0, ab[Self::at(kl, ku, j, j)].abs1());
            for i in 1..=km {
                let v = ab[Self::at(kl, ku, j + i, j)].abs1();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            ipiv[j] = j + p;
            if best == 0.0 {
                // singular column: leave it, the pivot check of the caller reports it
                inv_diag.push(T::one() / ab[Self::at(kl, ku, j, j)]);
                continue;
            }
            ju = ju.max((j + ku + p).min(n - 1));
            if p != 0 {
                for c in j..=ju {
                    ab.swap(Self::at(kl, ku, j, c), Self::at(kl, ku, j + p, c));
                }
            }
            // 1 / U_jj: the multipliers' scale and the solves' diagonal (U_jj is final once its row
            // interchange is done)
            let rpiv = T::one() / ab[Self::at(kl, ku, j, j)];
            inv_diag.push(rpiv);
            for i in 1..=km {
                let q = Self::at(kl, ku, j + i, j);
                ab[q] = ab[q] * rpiv;
            }
            if km > 0 {
                let col_j = j * ld + kv;
                for c in j + 1..=ju {
                    let a = ab[Self::at(kl, ku, j, c)];
                    if a.abs1() == 0.0 {
                        continue;
                    }
                    let col_c = c * ld + kv + j - c;
                    for i in 1..=km {
                        let l = ab[col_j + i];
                        ab[col_c + i] -= l * a;
                    }
                }
            }
        }
    }

    /// Smallest and largest |U_jj| (compared squared: one square root per bound, not per pivot).
    pub(crate) fn pivot_range(&self) -> (f64, f64) {
        let (lo, hi) = (0..self.n).fold((f64::INFINITY, 0.0f64), |(lo, hi), j| {
            let v = self.ab[Self::at(self.kl, self.ku, j, j)].modulus_sqr();
            (lo.min(v), hi.max(v))
        });
        (lo.sqrt(), hi.sqrt())
    }

    /// B <- A^-1 B (LAPACK zgbtrs, no transpose) for `m` right-hand sides stored row by row
    /// (`b[i * m + c]`, row i of column c): the columns of one row are independent, so the inner loops over
    /// them have no dependency chain (a single column's band solve waits on every previous row) and
    /// vectorise.
    pub(crate) fn solve_rows(&self, b: &mut [T], m: usize) {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        let ld = Self::ldab(kl, ku);
        let kv = kl + ku;
        debug_assert_eq!(b.len(), n * m);
        for j in 0..n {
            let p = self.ipiv[j];
            if p != j {
                let (lo, hi) = b.split_at_mut(p * m);
                lo[j * m..(j + 1) * m].swap_with_slice(&mut hi[..m]);
            }
            let km = kl.min(n - 1 - j);
            let col = j * ld + kv;
            let (head, tail) = b.split_at_mut((j + 1) * m);
            let bj = &head[j * m..];
            for i in 1..=km {
                let l = self.ab[col + i];
                for (x, &y) in tail[(i - 1) * m..i * m].iter_mut().zip(bj) {
                    *x -= l * y;
                }
            }
        }
        for j in (0..n).rev() {
            let col = j * ld + kv;
            let (head, tail) = b.split_at_mut(j * m);
            let bj = &mut tail[..m];
            let d = self.inv_diag[j];
            for x in bj.iter_mut() {
                *x = *x * d;
            }
            let top = j.saturating_sub(kv);
            for i in top..j {
                let u = self.ab[col + i - j];
                for (x, &y) in head[i * m..(i + 1) * m].iter_mut().zip(bj.iter()) {
                    *x -= u * y;
                }
            }
        }
    }
}

/// Band storage of Z^cc from its values on the pattern, in the ordering `iperm` (`iperm[old] = new`).
pub(crate) fn fill_band(
    pattern: &SymbolicSparseColMat<usize>,
    iperm: &[usize],
    kl: usize,
    ku: usize,
    values: impl Fn(usize) -> C64,
    out: &mut Vec<C64>,
) {
    let n = pattern.ncols();
    let ld = BandLu::<C64>::ldab(kl, ku);
    out.clear();
    out.resize(ld * n, C64::new(0.0, 0.0));
    let (cp, ri) = (pattern.col_ptr(), pattern.row_idx());
    for j in 0..n {
        for p in cp[j]..cp[j + 1] {
            let (a, b) = (iperm[ri[p]], iperm[j]);
            out[b * ld + kl + ku + a - b] += values(p);
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Deterministic pseudo-random numbers in (-1, 1) (the crate's unit tests share it).
    pub(crate) fn lcg(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    #[test]
    fn band_lu_solves_random_banded_systems_like_a_dense_lu() {
        let mut st = 7u64;
        for &(n, kl, ku) in &[
            (1, 0, 0),
            (5, 1, 1),
            (40, 3, 2),
            (57, 0, 4),
            (33, 5, 0),
            (80, 7, 7),
        ] {
            let ld = BandLu::<C64>::ldab(kl, ku);
            let mut ab = vec![C64::new(0.0, 0.0); ld * n];
            let mut dense = vec![C64::new(0.0, 0.0); n * n];
            for j in 0..n {
                for i in j.saturating_sub(ku)..(j + kl + 1).min(n) {
                    // weak diagonal: pivoting is needed
                    let v = C64::new(lcg(&mut st), lcg(&mut st)) * if i == j { 0.1 } else { 1.0 };
                    ab[BandLu::<C64>::at(kl, ku, i, j)] = v;
                    dense[j * n + i] = v;
                }
            }
            let lu = BandLu::new(n, kl, ku, ab);
            // three right-hand sides at once, interleaved by row
            let m = 3;
            let x: Vec<C64> = (0..n * m)
                .map(|_| C64::new(lcg(&mut st), lcg(&mut st)))
                .collect();
            let mut b = vec![C64::new(0.0, 0.0); n * m];
            for c in 0..m {
                for j in 0..n {
                    for i in 0..n {
                        b[i * m + c] += dense[j * n + i] * x[j * m + c];
                    }
                }
            }
            let mut y = b.clone();
            lu.solve_rows(&mut y, m);
            // residual of each computed solution, relative to |A| |y|
            for c in 0..m {
                let mut worst = 0.0f64;
                let (mut an, mut yn) = (0.0f64, 0.0f64);
                for i in 0..n {
                    let mut r = -b[i * m + c];
                    for j in 0..n {
                        r += dense[j * n + i] * y[j * m + c];
                        an = an.max(dense[j * n + i].norm());
                    }
                    worst = worst.max(r.norm());
                    yn = yn.max(y[i * m + c].norm());
                }
                assert!(
                    worst <= 1e-12 * an * yn * n as f64,
                    "n {n} kl {kl} ku {ku} column {c}: residual {worst:.2e}"
                );
            }
        }
    }

    #[test]
    fn rcm_recovers_the_band_of_a_shuffled_chain() {
        // tridiagonal chain of 30 nodes, numbered in a scrambled order
        let n = 30;
        let label: Vec<usize> = (0..n).map(|i| (i * 7) % n).collect();
        let mut cols = vec![Vec::new(); n];
        for i in 0..n {
            for j in [i.wrapping_sub(1), i, i + 1] {
                if j < n {
                    cols[label[j]].push(label[i]);
                }
            }
        }
        let mut col_ptr = vec![0];
        let mut row_idx = Vec::new();
        for c in &mut cols {
            c.sort_unstable();
            row_idx.extend_from_slice(c);
            col_ptr.push(row_idx.len());
        }
        let pat = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        let identity: Vec<usize> = (0..n).collect();
        assert!(bandwidths(&pat, &identity).0 > 5);
        let perm = reverse_cuthill_mckee(&pat);
        let mut iperm = vec![0; n];
        for (new, &old) in perm.iter().enumerate() {
            iperm[old] = new;
        }
        assert_eq!(bandwidths(&pat, &iperm), (1, 1));
    }
}
