//! The condensed balance on the element coordinates (hbm-notes "Condensation"): per harmonic
//! G_k - g_ex,k(omega, lambda) + H_k(omega) F_k(G) = 0, with H_k = W_c^T (Z_k^cc)^-1 W_c.

use super::aft::ElementAft;
use super::frequency::FrequencyData;
use super::{czero, Evaluation, Formulation, HbmProblem};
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
        let (ne, h) = (self.elements.len(), self.settings.harmonics);
        let nco = 2 * h + 1;
        let omega = fd.omega + shift;
        let afts: Vec<ElementAft> = (0..ne)
            .map(|e| {
                let g: Vec<f64> = (0..nco).map(|b| x[b * ne + e]).collect();
                self.element_aft(e, &g, omega, derivatives)
            })
            .collect();
        let nx = ne * nco;
        let mut r = x.to_vec();
        let mut dw = vec![0.0; nx];
        let mut dl = vec![0.0; nx];
        // dH F is needed for the omega derivative and for a shifted residual
        let with_d = ((derivatives && d_omega) || shift != 0.0) && fd.derivatives;
        let nc = self.n_free();
        let (mut fk, mut dfk) = (vec![czero(); ne], vec![czero(); ne]);
        let mut dhf = vec![czero(); ne];
        let (mut u, mut v) = if with_d {
            (vec![czero(); nc], vec![czero(); nc])
        } else {
            (Vec::new(), Vec::new())
        };
        for k in 0..=h {
            let lk = Self::lam_k(k, lambda);
            for (j, f) in afts.iter().enumerate() {
                (fk[j], dfk[j]) = if k == 0 {
                    (C64::new(f.force[0], 0.0), C64::new(f.domega[0], 0.0))
                } else {
                    (
                        C64::new(f.force[2 * k - 1], -f.force[2 * k]),
                        C64::new(f.domega[2 * k - 1], -f.domega[2 * k]),
                    )
                };
            }
            if with_d {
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
                            MatMut::from_column_major_slice_mut(&mut u, nc, 1),
                            Accum::Replace,
                            yk,
                            MatRef::from_column_major_slice(&fk, ne, 1),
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
                    self.solver.apply_cc(fac, true, &u, &mut v);
                    if nc >= crate::linear::FAER_MIN {
                        matmul(
                            MatMut::from_column_major_slice_mut(&mut dhf, ne, 1),
                            Accum::Replace,
                            yk.transpose(),
                            MatRef::from_column_major_slice(&v, nc, 1),
                            C64::new(-1.0, 0.0),
                            Par::Seq,
                        );
                    } else {
                        for (i, d) in dhf.iter_mut().enumerate() {
                            *d = -yk
                                .col_as_slice(i)
                                .iter()
                                .zip(&v)
                                .map(|(a, b)| a * b)
                                .sum::<C64>();
                        }
                    }
                } else {
                    for (i, d) in dhf.iter_mut().enumerate() {
                        *d = (0..ne).map(|j| fd.dh[k][(i, j)] * fk[j]).sum();
                    }
                }
            }
            for i in 0..ne {
                let dgx = if with_d { fd.dgex[k][i] * lk } else { czero() };
                let dhf = if with_d { dhf[i] } else { czero() };
                let mut gx = fd.gex[k][i] * lk;
                let mut hf = czero();
                let mut hdf = czero();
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
                if k == 0 {
                    r[i] += -gx.re + hf.re;
                    dw[i] = -dgx.re + dhf.re + hdf.re;
                    dl[i] = 0.0;
                } else {
                    r[(2 * k - 1) * ne + i] += -gx.re + hf.re;
                    r[(2 * k) * ne + i] += gx.im - hf.im;
                    dw[(2 * k - 1) * ne + i] = -dgx.re + dhf.re + hdf.re;
                    dw[(2 * k) * ne + i] = dgx.im - dhf.im - hdf.im;
                    dl[(2 * k - 1) * ne + i] = -fd.gex[k][i].re;
                    dl[(2 * k) * ne + i] = fd.gex[k][i].im;
                }
            }
        }
        if !derivatives {
            return Evaluation {
                residual: r,
                jacobian: None,
                d_omega: None,
                d_lambda: None,
            };
        }
        // J = I + Hreal * blockdiag_e(dF_e/dG_e); Hreal per harmonic [[Hr, Hi], [-Hi, Hr]] on (c, s).
        let mut jac = Mat::<f64>::zeros(nx, nx);
        for i in 0..nx {
            jac[(i, i)] = 1.0;
        }
        for k in 0..=h {
            let rows: Vec<usize> = if k == 0 {
                vec![0]
            } else {
                vec![2 * k - 1, 2 * k]
            };
            for (ri, &rb) in rows.iter().enumerate() {
                for (ci, &cb) in rows.iter().enumerate() {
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
                        }
                    }
                }
            }
        }
        Evaluation {
            residual: r,
            jacobian: Some(jac),
            d_omega: Some(dw),
            d_lambda: Some(dl),
        }
    }
}
