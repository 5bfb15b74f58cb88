//! Factorisation of the Hill pencil at a real shift, Q(s) = L(s) + W~ G(s) W~^T, by the Woodbury identity:
//! an LU of every harmonic block of L (block diagonal per harmonic) and one of the capacitance matrix
//! C = I + G S, S = W~^T L^-1 W~, of size n_e (2H+1) for the contact coordinates. One factorisation of
//! the real matrix Q(s) serves all Arnoldi steps of the shift-invert operator.

use super::pencil::HillPencil;
use crate::krylov::gemm;
use crate::linear::{SmallLu, FAER_MIN};
use crate::newton::is_well_conditioned;
use faer::linalg::solvers::Solve;
use faer::Mat;

/// Q(s)^-1 by Woodbury: L^-1 rhs - (L^-1 W~) C^-1 G W~^T L^-1 rhs.
pub(crate) struct WoodburyFactor {
    shift: f64,
    /// LU of L_k(s) per harmonic
    l: Vec<SmallLu<f64>>,
    /// L_k^-1 W_k (s_k x ne nb_k) per harmonic
    lw: Vec<Mat<f64>>,
    /// G(s), one (2H+1)^2 block per element
    g: Vec<Vec<f64>>,
    /// LU of C = I + G S
    c: SmallLu<f64>,
}

/// The pivots of `lu` span less than 1/`tol` (or all vanish: an empty block).
fn pivots_ok(lu: &SmallLu<f64>, tol: f64) -> bool {
    let (mind, maxd) = lu.pivot_range();
    maxd == 0.0 || is_well_conditioned(mind, tol * maxd)
}

impl WoodburyFactor {
    /// The factor of Q(s) of `p`; None where L_k(s) or C is singular to 1e-13 of its pivots.
    pub(crate) fn new(p: &HillPencil, s: f64) -> Option<Self> {
        let (h, r, ne, nq) = (
            p.harmonics(),
            p.basis_size(),
            p.n_contacts(),
            p.n_contact_rows(),
        );
        let nco = p.n_coef();
        let w_r = p.w_r();
        let mut l = Vec::with_capacity(h + 1);
        let mut lw = Vec::with_capacity(h + 1);
        for k in 0..=h {
            let sk = p.size(k);
            let q = p.linear_block(k, s);
            // blocked LU and triangular solves for L_k^-1 W_k (faer) from order FAER_MIN on
            let blocked = (sk >= FAER_MIN).then(|| q.partial_piv_lu());
            let f = match &blocked {
                Some(lu) => SmallLu::from_faer(lu),
                None => SmallLu::new(sk, q.col_iter().flat_map(|c| c.iter().copied()).collect()),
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
        let g = p.contact_stiffness(s);
        // S: within harmonic k, S[(b, e), (b', e')] = W_r[:, e] . (L_k^-1 W_k)[rows of b, col (b', e')]
        let mut sm = Mat::<f64>::zeros(nq, nq);
        for k in 0..=h {
            let b0 = HillPencil::block0(k);
            let nb = p.size(k) / r;
            for bl in 0..nb {
                for e in 0..ne {
                    for bc in 0..nb {
                        for e2 in 0..ne {
                            let v: f64 = (0..r)
                                .map(|i| w_r[(i, e)] * lw[k][(bl * r + i, bc * ne + e2)])
                                .sum();
                            sm[(p.ci(b0 + bl, e), p.ci(b0 + bc, e2))] = v;
                        }
                    }
                }
            }
        }
        // C = I + G S (column-major for the LU): per element e, the rows (., e) of C are G_e times the
        // same rows of S, one (2H+1) x (2H+1) by (2H+1) x n_q product each
        let mut cm = vec![0.0; nq * nq];
        for (e, ge) in g.iter().enumerate() {
            let se = Mat::<f64>::from_fn(nco, nq, |cb, b| sm[(p.ci(cb, e), b)]);
            let mut ce = faer::MatRef::from_row_major_slice(ge, nco, nco) * &se;
            // a coupled element (friction contact): + dF_e/dG_l S_l
            for (l, block) in p.coupling(e) {
                let sl = Mat::<f64>::from_fn(nco, nq, |cb, b| sm[(p.ci(cb, *l), b)]);
                ce += faer::MatRef::from_row_major_slice(block, nco, nco) * &sl;
            }
            for b in 0..nq {
                for rb in 0..nco {
                    cm[b * nq + p.ci(rb, e)] = ce[(rb, b)];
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
        Some(Self {
            shift: s,
            l,
            lw,
            g,
            c,
        })
    }

    /// The shift s of the factored Q(s).
    pub(crate) fn shift(&self) -> f64 {
        self.shift
    }

    /// x = Q(s)^-1 rhs; `rhs` is overwritten with L^-1 rhs, `t` and `y` (length n_e (2H+1)) are work
    /// vectors.
    pub(crate) fn solve(
        &self,
        p: &HillPencil,
        rhs: &mut [f64],
        t: &mut [f64],
        y: &mut [f64],
        x: &mut [f64],
    ) {
        let (h, r, ne) = (p.harmonics(), p.basis_size(), p.n_contacts());
        for k in 0..=h {
            let (o, sk) = (p.offset(k), p.size(k));
            self.l[k].solve_in_place(&mut rhs[o..o + sk]);
        }
        p.wt(rhs, t);
        p.apply_g(&self.g, t, y);
        self.c.solve_in_place(y);
        x.copy_from_slice(rhs);
        for k in 0..=h {
            let (o, sk) = (p.offset(k), p.size(k));
            let (b0, nb) = (HillPencil::block0(k), sk / r);
            gemm(
                &mut x[o..o + sk],
                true,
                &self.lw[k],
                &y[b0 * ne..(b0 + nb) * ne],
                1,
                -1.0,
            );
        }
    }
}
