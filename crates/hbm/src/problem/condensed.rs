//! The condensed balance on the element coordinates (docs/hbm.md, "Condensation"): per harmonic
//! G_k - g_ex,k(omega, lambda) + H_k(omega) F_k(G) = 0, with H_k = W_c^T (Z_k^cc)^-1 W_c.

use super::aft::ElementAft;
use super::frequency::FrequencyData;
use super::{czero, Evaluation, Formulation, HbmProblem};
use crate::harmonics::Harmonics;
use faer::Mat;
use num_complex::Complex64 as C64;

impl HbmProblem {
    /// Residual (+ derivatives) of the condensed balance G - g_ex(w, lambda) + H(w) F(G) = 0.
    pub fn eval_condensed(
        &self,
        fd: &FrequencyData,
        x: &[f64],
        lambda: f64,
        derivatives: bool,
    ) -> Evaluation {
        self.eval_condensed_shifted(fd, x, lambda, derivatives, 0.0, true)
    }

    /// The condensed residual at omega = fd.omega + `shift` from the frequency data at fd.omega, to first
    /// order in the shift: H + shift dH/dw and g_ex + shift dg_ex/dw (the AFT at the shifted omega is
    /// exact). Needs the derivatives in `fd` (None without them, or in the full formulation). Error
    /// O(shift^2 |d^2H/dw^2| |F|): for line-search trials of the corrector, whose frequencies differ from
    /// the last one by a fraction of a corrector step, instead of refactorising every harmonic per trial.
    pub(crate) fn residual_near(
        &self,
        fd: &FrequencyData,
        x: &[f64],
        lambda: f64,
        shift: f64,
    ) -> Option<Vec<f64>> {
        (fd.derivatives && self.settings.formulation == Formulation::Condensed).then(|| {
            self.eval_condensed_shifted(fd, x, lambda, false, shift, false)
                .residual
        })
    }

    /// `d_omega`: with `derivatives`, also the omega derivative (only the continuation's plane and sphere
    /// correctors and tangents use it; Newton at fixed frequency does not, and for a complex-symmetric Z it
    /// costs three matrix-vector products per harmonic).
    pub(super) fn eval_condensed_shifted(
        &self,
        fd: &FrequencyData,
        x: &[f64],
        lambda: f64,
        derivatives: bool,
        shift: f64,
        d_omega: bool,
    ) -> Evaluation {
        let ne = self.n_coordinates();
        let afts = self.condensed_afts(x, fd.omega + shift, derivatives);
        // dH F is needed for the omega derivative and for a shifted residual
        let with_d = ((derivatives && d_omega) || shift != 0.0) && fd.derivatives;
        let mut dh = DhProduct::new(with_d, self.n_free(), ne);
        let (mut r, mut dw, mut dl) = (x.to_vec(), vec![0.0; x.len()], vec![0.0; x.len()]);
        for k in 0..=self.settings.harmonics {
            let lk = Harmonics::amplitude_factor(k, lambda);
            let (fk, dfk) = force_harmonic(&afts, k);
            let dhf = self.dh_times(fd, k, &fk, &mut dh);
            for i in 0..ne {
                // G_k - g_ex,k + H_k F_k = 0; shifted: g_ex + shift dg_ex/dw, H + shift dH/dw
                let dgx = if with_d { fd.dgex[k][i] * lk } else { czero() };
                let dhf = dhf[i];
                let (mut gx, mut hf, mut hdf) = (fd.gex[k][i] * lk, czero(), czero());
                for j in 0..ne {
                    hf += fd.h[k][(i, j)] * fk[j];
                    if with_d {
                        hdf += fd.h[k][(i, j)] * dfk[j];
                    }
                }
                if shift != 0.0 {
                    gx += dgx * shift;
                    hf += dhf * shift;
                }
                Harmonics::add_complex(&mut r, ne, k, i, -gx + hf);
                // d/domega: -dg_ex/dw + dH/dw F + H dF/dw (the AFT's velocity term)
                Harmonics::set_complex(&mut dw, ne, k, i, -dgx + dhf + hdf);
                if k > 0 {
                    Harmonics::set_complex(&mut dl, ne, k, i, -fd.gex[k][i]);
                }
            }
        }
        Evaluation {
            jacobian: derivatives.then(|| self.condensed_jacobian(fd, &afts)),
            d_omega: derivatives.then_some(dw),
            d_lambda: derivatives.then_some(dl),
            residual: r,
        }
    }

    /// AFT of every element coordinate at the condensed unknowns x (the coordinates G_e, harmonic-major).
    fn condensed_afts(&self, x: &[f64], omega: f64, derivatives: bool) -> Vec<ElementAft> {
        let (ne, nco) = (self.n_coordinates(), self.basis.n_coef());
        let coords: Vec<Vec<f64>> = (0..ne)
            .map(|e| (0..nco).map(|b| x[b * ne + e]).collect())
            .collect();
        self.coordinate_afts(&coords, omega, derivatives)
    }

    /// dH_k/dw F_k per element (zero without the derivatives, see [`DhProduct`]).
    fn dh_times<'w>(
        &self,
        fd: &FrequencyData,
        k: usize,
        fk: &[C64],
        w: &'w mut DhProduct,
    ) -> &'w [C64] {
        if !w.active {
            return &w.dhf;
        }
        let (nc, ne) = (self.n_free(), self.n_coordinates());
        let (u, v, dhf) = (&mut w.u, &mut w.v, &mut w.dhf);
        let fac = &fd.factors[k];
        if fac.symmetric() {
            // dH F = -Y^T Z' (Y F) (complex symmetric Z; see ensure_derivatives)
            // (matrix-vector products by faer's SIMD complex kernels for large models, where
            // the plain loops summed each dot product serially; below FAER_MIN DOFs its
            // dispatch costs more than the loops)
            use faer::linalg::matmul::matmul;
            use faer::{Accum, MatMut, MatRef, Par};
            let yk = &fd.y[k];
            if nc >= crate::linear::FAER_MIN {
                matmul(
                    MatMut::from_column_major_slice_mut(u, nc, 1),
                    Accum::Replace,
                    yk,
                    MatRef::from_column_major_slice(fk, ne, 1),
                    C64::new(1.0, 0.0),
                    Par::Seq,
                );
            } else {
                u.fill(czero());
                for (j, fj) in fk.iter().enumerate() {
                    for (ul, yl) in u.iter_mut().zip(yk.col_as_slice(j)) {
                        *ul += yl * fj;
                    }
                }
            }
            v.fill(czero());
            self.solver.apply_cc(fac, true, u, v);
            if nc >= crate::linear::FAER_MIN {
                matmul(
                    MatMut::from_column_major_slice_mut(dhf, ne, 1),
                    Accum::Replace,
                    yk.transpose(),
                    MatRef::from_column_major_slice(v, nc, 1),
                    C64::new(-1.0, 0.0),
                    Par::Seq,
                );
            } else {
                for (i, d) in dhf.iter_mut().enumerate() {
                    *d = -yk
                        .col_as_slice(i)
                        .iter()
                        .zip(v.iter())
                        .map(|(a, b)| a * b)
                        .sum::<C64>();
                }
            }
        } else {
            for (i, d) in dhf.iter_mut().enumerate() {
                *d = (0..ne).map(|j| fd.dh[k][(i, j)] * fk[j]).sum();
            }
        }
        &w.dhf
    }

    /// J = I + Hreal * dF/dG; Hreal per harmonic [[Hr, Hi], [-Hi, Hr]] on (c, s), dF/dG block diagonal
    /// per element (dF_j/dG_j, and dF_j/dG_l for the coordinates l coupled to j).
    fn condensed_jacobian(&self, fd: &FrequencyData, afts: &[ElementAft]) -> Mat<f64> {
        let (ne, nco) = (self.n_coordinates(), self.basis.n_coef());
        let nx = ne * nco;
        let mut jac = Mat::<f64>::zeros(nx, nx);
        for i in 0..nx {
            jac[(i, i)] = 1.0;
        }
        for k in 0..=self.settings.harmonics {
            for (ri, rb) in Harmonics::blocks(k).enumerate() {
                for (ci, cb) in Harmonics::blocks(k).enumerate() {
                    for i in 0..ne {
                        for j in 0..ne {
                            let hz = fd.h[k][(i, j)];
                            let coef = if k == 0 {
                                hz.re
                            } else {
                                match (ri, ci) {
                                    (0, 0) | (1, 1) => hz.re,
                                    (0, 1) => hz.im,
                                    _ => -hz.im,
                                }
                            };
                            if coef == 0.0 {
                                continue;
                            }
                            let a = &afts[j].jac;
                            for col in 0..nco {
                                let v = a[cb * nco + col];
                                if v != 0.0 {
                                    jac[(rb * ne + i, col * ne + j)] += coef * v;
                                }
                            }
                            for (l, a) in &afts[j].coupling {
                                for col in 0..nco {
                                    let v = a[cb * nco + col];
                                    if v != 0.0 {
                                        jac[(rb * ne + i, col * ne + l)] += coef * v;
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
        jac
    }
}

/// Harmonic k of the element forces F_k and of their omega derivative at fixed coefficients, per
/// element, complex (Q_k = Qc_k - i Qs_k).
fn force_harmonic(afts: &[ElementAft], k: usize) -> (Vec<C64>, Vec<C64>) {
    afts.iter()
        .map(|f| {
            (
                Harmonics::complex(&f.force, 1, k, 0),
                Harmonics::complex(&f.domega, 1, k, 0),
            )
        })
        .unzip()
}

/// Work arrays of the products dH_k/dw F_k; inactive (zero products) where the omega derivative is not
/// needed or the frequency data have none.
struct DhProduct {
    active: bool,
    u: Vec<C64>,
    v: Vec<C64>,
    dhf: Vec<C64>,
}

impl DhProduct {
    fn new(active: bool, nc: usize, ne: usize) -> Self {
        let n = if active { nc } else { 0 };
        Self {
            active,
            u: vec![czero(); n],
            v: vec![czero(); n],
            dhf: vec![czero(); ne],
        }
    }
}
