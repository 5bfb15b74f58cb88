//! The full balance on the free DOFs (Krack & Gross ch. 2.3): per harmonic
//! Z_k^cc(omega) Q_k + W_c F_k(Q) - b_k(omega, lambda) = 0, b_k = F^c_k - Z_k^co Q^o_k.

use super::aft::ElementAft;
use super::frequency::FrequencyData;
use super::{czero, dot, Evaluation, HbmProblem};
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
        let (nc, ne, h) = (self.n_free(), self.elements.len(), self.settings.harmonics);
        let nco = 2 * h + 1;
        let nx = nc * nco;
        let omega = fd.omega;
        let (zs, dzs) = fd.zreal.as_ref().expect("built");
        let ex = fd.ex.clone();
        let coords = self.element_coords_full(&ex, q, lambda);
        let afts: Vec<ElementAft> = (0..ne)
            .map(|e| self.element_aft(e, &coords[e], omega, derivatives))
            .collect();
        let mut r = vec![0.0; nx];
        let mut dw = vec![0.0; nx];
        let mut dl = vec![0.0; nx];
        for k in 0..=h {
            let lk = Self::lam_k(k, lambda);
            let (off, m) = if k == 0 {
                (0, nc)
            } else {
                ((2 * k - 1) * nc, 2 * nc)
            };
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
        for (e, a) in afts.iter().enumerate() {
            for &(i, w) in &self.wc[e] {
                for blk in 0..nco {
                    r[blk * nc + i] += w * a.force[blk];
                    dw[blk * nc + i] += w * a.domega[blk];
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
        // d(base)/dlambda (and d(base)/domega of a varying source) for elements touching imposed DOFs
        for (e, a) in afts.iter().enumerate() {
            if self.wo[e].is_empty() {
                continue;
            }
            let mut db = vec![0.0; nco];
            let mut dbw = vec![0.0; nco];
            for &(i, w) in &self.wo[e] {
                for k in 1..=h {
                    db[2 * k - 1] += w * ex.qo[k][i].re;
                    db[2 * k] -= w * ex.qo[k][i].im;
                }
                if let Some(dex) = &fd.dex {
                    dbw[0] += w * dex.qo[0][i].re;
                    for k in 1..=h {
                        dbw[2 * k - 1] += w * lambda * dex.qo[k][i].re;
                        dbw[2 * k] -= w * lambda * dex.qo[k][i].im;
                    }
                }
            }
            for &(i, w) in &self.wc[e] {
                for rb in 0..nco {
                    let row = &a.jac[rb * nco..(rb + 1) * nco];
                    dl[rb * nc + i] += w * dot(row, &db);
                    if fd.dex.is_some() {
                        dw[rb * nc + i] += w * dot(row, &dbw);
                    }
                }
            }
        }
        let mut jac = Mat::<f64>::zeros(nx, nx);
        for k in 0..=h {
            let (off, m) = if k == 0 {
                (0, nc)
            } else {
                ((2 * k - 1) * nc, 2 * nc)
            };
            for i in 0..m {
                for j in 0..m {
                    jac[(off + i, off + j)] = zs[k][(i, j)];
                }
            }
        }
        for (e, a) in afts.iter().enumerate() {
            for &(i, wi) in &self.wc[e] {
                for &(j, wj) in &self.wc[e] {
                    for rb in 0..nco {
                        for cb in 0..nco {
                            let v = a.jac[rb * nco + cb];
                            if v != 0.0 {
                                jac[(rb * nc + i, cb * nc + j)] += wi * wj * v;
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
