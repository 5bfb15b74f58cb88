//! The full balance on the free DOFs (Krack & Gross ch. 2): per harmonic
//! Z_k^cc(omega) Q_k + W_c F_k(Q) - b_k(omega, lambda) = 0, b_k = F^c_k - Z_k^co Q^o_k.

use super::aft::ElementAft;
use super::frequency::FrequencyData;
use super::{czero, dot, Evaluation, HbmProblem};
use crate::harmonics::Harmonics;
use faer::Mat;

impl HbmProblem {
    /// Residual (+ derivatives) of the full balance Z^cc Q + W_c F - b(w, lambda) = 0 on the free DOFs.
    pub fn eval_full(
        &self,
        fd: &mut FrequencyData,
        q: &[f64],
        lambda: f64,
        derivatives: bool,
    ) -> Evaluation {
        self.ensure_zreal(fd);
        let fd = &*fd;
        let coords = self.element_coords_full(&fd.ex, q, lambda);
        let afts: Vec<ElementAft> = self.coordinate_afts(&coords, fd.omega, derivatives);
        // Z_k Q_k - lambda_k b_k + W_c F_k(Q) per harmonic, with the omega and lambda derivatives
        let (mut r, mut dw) = self.dynamic_stiffness_times(fd, q);
        let mut dl = self.subtract_excitation(fd, lambda, &mut r, &mut dw);
        self.add_element_forces(&afts, &mut r, &mut dw);
        if !derivatives {
            return Evaluation {
                residual: r,
                jacobian: None,
                d_omega: None,
                d_lambda: None,
            };
        }
        self.add_base_motion_derivatives(fd, &afts, lambda, &mut dw, &mut dl);
        Evaluation {
            residual: r,
            jacobian: Some(self.full_jacobian(fd, &afts)),
            d_omega: Some(dw),
            d_lambda: Some(dl),
        }
    }

    /// Rows and size of harmonic k's block of the full unknowns (nc values per coefficient block).
    fn harmonic_block(&self, k: usize) -> (usize, usize) {
        let nc = self.n_free();
        if k == 0 {
            (0, nc)
        } else {
            (Harmonics::cos(k) * nc, 2 * nc)
        }
    }

    /// Z_k Q_k and dZ_k/dw Q_k in the real block form of every harmonic.
    fn dynamic_stiffness_times(&self, fd: &FrequencyData, q: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let (zs, dzs) = fd.zreal.as_ref().expect("built");
        let nx = self.n_free() * self.basis.n_coef();
        let mut r = vec![0.0; nx];
        let mut dw = vec![0.0; nx];
        for k in 0..=self.settings.harmonics {
            let (off, m) = self.harmonic_block(k);
            let z = &zs[k];
            let dz = &dzs[k];
            for i in 0..m {
                let mut s = 0.0;
                let mut ds = 0.0;
                for j in 0..m {
                    s += z[(i, j)] * q[off + j];
                    ds += dz[(i, j)] * q[off + j];
                }
                r[off + i] = s;
                dw[off + i] = ds;
            }
        }
        (r, dw)
    }

    /// Subtracts lambda_k b_k from `r` and its omega derivative from `dw`; returns dR/dlambda.
    fn subtract_excitation(
        &self,
        fd: &FrequencyData,
        lambda: f64,
        r: &mut [f64],
        dw: &mut [f64],
    ) -> Vec<f64> {
        let nc = self.n_free();
        let ex = &fd.ex;
        let mut dl = vec![0.0; r.len()];
        for k in 0..=self.settings.harmonics {
            let lk = Harmonics::amplitude_factor(k, lambda);
            let (off, _) = self.harmonic_block(k);
            // b_k = F_c - Z^co Q^o (times lambda for k >= 1); db/dw = dF_c - Z'^co Q^o - Z^co dQ^o
            let f = &fd.factors[k];
            let mut zq = vec![czero(); nc];
            self.solver.apply_co(f, false, &ex.qo[k], &mut zq);
            let mut dzq = vec![czero(); nc];
            self.solver.apply_co(f, true, &ex.qo[k], &mut dzq);
            if let Some(dex) = &fd.dex {
                self.solver.apply_co(f, false, &dex.qo[k], &mut dzq);
                for i in 0..nc {
                    dzq[i] -= dex.fc[k][i];
                }
            }
            for i in 0..nc {
                let b = ex.fc[k][i] - zq[i];
                let db = -dzq[i];
                if k == 0 {
                    r[i] -= b.re;
                    dw[i] -= db.re;
                } else {
                    r[off + i] -= lk * b.re;
                    r[off + nc + i] += lk * b.im;
                    dw[off + i] -= lk * db.re;
                    dw[off + nc + i] += lk * db.im;
                    dl[off + i] = -b.re;
                    dl[off + nc + i] = b.im;
                }
            }
        }
        dl
    }

    /// Adds W_c F(Q) to `r` and W_c dF/dw to `dw`.
    fn add_element_forces(&self, afts: &[ElementAft], r: &mut [f64], dw: &mut [f64]) {
        let nc = self.n_free();
        for (e, a) in afts.iter().enumerate() {
            for &(i, w) in &self.wc[e] {
                for blk in 0..self.basis.n_coef() {
                    r[blk * nc + i] += w * a.force[blk];
                    dw[blk * nc + i] += w * a.domega[blk];
                }
            }
        }
    }

    /// d(base)/dlambda (and d(base)/domega of a varying source) for elements touching imposed DOFs.
    fn add_base_motion_derivatives(
        &self,
        fd: &FrequencyData,
        afts: &[ElementAft],
        lambda: f64,
        dw: &mut [f64],
        dl: &mut [f64],
    ) {
        let (nc, h, nco) = (self.n_free(), self.settings.harmonics, self.basis.n_coef());
        let ex = &fd.ex;
        // d(coordinate)/dlambda and /domega through the imposed motion, per coordinate (None: no imposed
        // DOF in its direction)
        let base: Vec<Option<(Vec<f64>, Vec<f64>)>> = (0..afts.len())
            .map(|e| {
                if self.wo[e].is_empty() {
                    return None;
                }
                let mut db = vec![0.0; nco];
                let mut dbw = vec![0.0; nco];
                for &(i, w) in &self.wo[e] {
                    for k in 1..=h {
                        db[Harmonics::cos(k)] += w * ex.qo[k][i].re;
                        db[Harmonics::sin(k)] -= w * ex.qo[k][i].im;
                    }
                    if let Some(dex) = &fd.dex {
                        dbw[0] += w * dex.qo[0][i].re;
                        for k in 1..=h {
                            dbw[Harmonics::cos(k)] += w * lambda * dex.qo[k][i].re;
                            dbw[Harmonics::sin(k)] -= w * lambda * dex.qo[k][i].im;
                        }
                    }
                }
                Some((db, dbw))
            })
            .collect();
        for (e, a) in afts.iter().enumerate() {
            let blocks = std::iter::once((e, &a.jac))
                .chain(a.coupling.iter().map(|(l, b)| (*l, b)))
                .filter_map(|(l, b)| base[l].as_ref().map(|d| (b, d)));
            for (jac, (db, dbw)) in blocks {
                for &(i, w) in &self.wc[e] {
                    for rb in 0..nco {
                        let row = &jac[rb * nco..(rb + 1) * nco];
                        dl[rb * nc + i] += w * dot(row, db);
                        if fd.dex.is_some() {
                            dw[rb * nc + i] += w * dot(row, dbw);
                        }
                    }
                }
            }
        }
    }

    /// J = blockdiag_k(Z_k real form) + sum over coordinates e, l of W_e dF_e/dG_l W_l^T (l = e, and the
    /// coordinates coupled to e).
    fn full_jacobian(&self, fd: &FrequencyData, afts: &[ElementAft]) -> Mat<f64> {
        let (zs, _) = fd.zreal.as_ref().expect("built");
        let (nc, nco) = (self.n_free(), self.basis.n_coef());
        let nx = nc * nco;
        let mut jac = Mat::<f64>::zeros(nx, nx);
        for k in 0..=self.settings.harmonics {
            let (off, m) = self.harmonic_block(k);
            for i in 0..m {
                for j in 0..m {
                    jac[(off + i, off + j)] = zs[k][(i, j)];
                }
            }
        }
        for (e, a) in afts.iter().enumerate() {
            let blocks =
                std::iter::once((e, &a.jac)).chain(a.coupling.iter().map(|(l, b)| (*l, b)));
            for (l, block) in blocks {
                for &(i, wi) in &self.wc[e] {
                    for &(j, wj) in &self.wc[l] {
                        for rb in 0..nco {
                            for cb in 0..nco {
                                let v = block[rb * nco + cb];
                                if v != 0.0 {
                                    jac[(rb * nc + i, cb * nc + j)] += wi * wj * v;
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
