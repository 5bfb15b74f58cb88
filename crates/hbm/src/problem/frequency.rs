//! Everything of a harmonic balance problem that depends on the frequency alone: the factorised dynamic
//! stiffness Z_k(omega) per harmonic, the receptances Y_k = (Z_k^cc)^-1 W_c and H_k = W_c^T Y_k of the
//! condensation (docs/hbm.md, "Condensation"), the linear responses to the excitation, and their omega
//! derivatives.

use super::excitation::{ExcitationHarmonics, ExcitationKind, SOURCE_STEP};
use super::{czero, HbmProblem};
use crate::error::HbmError;
use crate::linear::HarmonicFactor;
use crate::profile::{Part, Timer};
use faer::Mat;
use num_complex::Complex64 as C64;
use std::sync::Arc;

/// Real block forms of Z^cc and dZ^cc/domega per harmonic.
type RealBlocks = (Vec<Mat<f64>>, Vec<Mat<f64>>);

/// Everything that depends on the frequency only: factorisations, receptances, linear responses. A
/// continuation refills one instance at every new frequency ([`HbmProblem::refresh_frequency_data`]), so
/// its buffers are allocated once per branch.
pub struct FrequencyData {
    pub omega: f64,
    /// The excitation at omega, and its omega derivative for a varying source (None: constant).
    pub(super) ex: Arc<ExcitationHarmonics>,
    pub(super) dex: Option<ExcitationHarmonics>,
    pub(super) factors: Vec<HarmonicFactor>,
    /// Y_k = (Z_k^cc)^{-1} W_c (nc x ne)
    pub(super) y: Vec<Mat<C64>>,
    /// H_k = W_c^T Y_k (ne x ne)
    pub(super) h: Vec<Mat<C64>>,
    /// dH_k/domega for the harmonics whose Z is not complex symmetric (empty matrix otherwise: there
    /// dH F = -Y^T Z' (Y F) is formed per evaluation, see [`HbmProblem::eval_condensed`]).
    pub(super) dh: Vec<Mat<C64>>,
    /// True once dH (or its symmetric shortcut) and dg_ex are there.
    pub(super) derivatives: bool,
    /// q_ex,k = Z^-1 (F_c,k - Z^co Q^o_k) and its omega derivative (unit amplitude scale)
    pub(super) qex: Vec<Vec<C64>>,
    /// g_ex,k = W_c^T q_ex,k + W_o^T Q^o_k and its omega derivative
    pub(super) gex: Vec<Vec<C64>>,
    pub(super) dgex: Vec<Vec<C64>>,
    /// Real block form of Z^cc (and derivative) per harmonic, built on demand for the full formulation.
    pub(super) zreal: Option<RealBlocks>,
    /// Right-hand sides of the solves (nc x (ne + 1)), kept for the next refill.
    pub(super) rhs: Mat<C64>,
}

impl HbmProblem {
    /// Factorise every harmonic at `omega` and compute receptances and linear responses.
    pub fn frequency_data(&self, omega: f64) -> Result<FrequencyData, HbmError> {
        self.frequency_data_with(omega, true)
    }

    /// Frequency data, with the omega derivatives (dH/dw, dg_ex/dw) only if `derivatives`; residual-only
    /// evaluations (line-search trials of the corrector) do not need them. See [`Self::ensure_derivatives`].
    pub(crate) fn frequency_data_with(
        &self,
        omega: f64,
        derivatives: bool,
    ) -> Result<FrequencyData, HbmError> {
        let mut fd = FrequencyData {
            omega: f64::NAN,
            ex: Arc::new(ExcitationHarmonics::zeros(0, 0, 0)),
            dex: None,
            factors: Vec::new(),
            y: Vec::new(),
            h: Vec::new(),
            dh: Vec::new(),
            derivatives: false,
            qex: Vec::new(),
            gex: Vec::new(),
            dgex: Vec::new(),
            zreal: None,
            rhs: Mat::new(),
        };
        self.refresh_frequency_data(&mut fd, omega, derivatives)?;
        Ok(fd)
    }

    /// Recompute `fd` (of this problem) at `omega` in place, reusing its buffers. On error `fd` is left
    /// invalid (omega NaN), so that no stale data are used.
    pub fn refresh_frequency_data(
        &self,
        fd: &mut FrequencyData,
        omega: f64,
        derivatives: bool,
    ) -> Result<(), HbmError> {
        if !omega.is_finite() || omega <= 0.0 {
            return Err(HbmError::input(
                "omega",
                format!("must be positive and finite, got {omega}"),
            ));
        }
        let _t = Timer::start(Part::FrequencyData);
        fd.omega = f64::NAN;
        fd.derivatives = false;
        fd.dex = None;
        fd.zreal = None;
        let (nc, ne) = (self.n_free(), self.n_coordinates());
        let h = self.settings.harmonics;
        let ex = self.excitation_at(omega)?;
        fd.ex = ex.clone();
        fd.factors.truncate(h + 1);
        fd.y.resize_with(h + 1, || Mat::zeros(nc, ne));
        fd.h.resize_with(h + 1, || Mat::zeros(ne, ne));
        fd.qex.resize_with(h + 1, || vec![czero(); nc]);
        fd.gex.resize_with(h + 1, || vec![czero(); ne]);
        if fd.rhs.nrows() != nc || fd.rhs.ncols() != ne + 1 {
            fd.rhs = Mat::zeros(nc, ne + 1);
        }
        for k in 0..=h {
            if k < fd.factors.len() {
                self.solver
                    .refactor(self.linear.as_ref(), k, omega, &mut fd.factors[k])?;
            } else {
                fd.factors
                    .push(self.solver.factor(self.linear.as_ref(), k, omega)?);
            }
            let f = &fd.factors[k];
            // columns: W_c of every element, then the excitation b_k = F_c - Z^co Q^o
            let rhs = &mut fd.rhs;
            {
                let b = rhs.col_as_slice_mut(ne);
                b.fill(czero());
                self.solver.apply_co(f, false, &ex.qo[k], b);
                for (bi, fi) in b.iter_mut().zip(&ex.fc[k]) {
                    *bi = fi - *bi;
                }
            }
            let (yk, qk) = (&mut fd.y[k], &mut fd.qex[k]);
            if !self
                .solver
                .solve_sparse_columns(f, &self.wc, rhs.col_as_slice(ne), yk, qk)?
            {
                for e in 0..ne {
                    rhs.col_as_slice_mut(e).fill(czero());
                    for &(i, v) in &self.wc[e] {
                        rhs[(i, e)] = C64::new(v, 0.0);
                    }
                }
                self.solver.solve(f, rhs)?;
                qk.copy_from_slice(rhs.col_as_slice(ne));
                for e in 0..ne {
                    yk.col_as_slice_mut(e).copy_from_slice(rhs.col_as_slice(e));
                }
            }
            let (hk, g) = (&mut fd.h[k], &mut fd.gex[k]);
            hk.fill(czero());
            g.fill(czero());
            for (r, w) in self.wc.iter().enumerate() {
                for &(i, v) in w {
                    for c in 0..ne {
                        hk[(r, c)] += yk[(i, c)] * v;
                    }
                    g[r] += qk[i] * v;
                }
                for &(i, v) in &self.wo[r] {
                    g[r] += ex.qo[k][i] * v;
                }
            }
        }
        fd.omega = omega;
        drop(_t);
        if derivatives {
            self.ensure_derivatives(fd)?;
        }
        Ok(())
    }

    /// Adds dH_k/dw and dg_ex,k/dw to frequency data made without them:
    /// d(Z^-1 x) = Z^-1 (dx - Z' Z^-1 x), with dx = dF^c - Z'^co Q^o - Z^co dQ^o for the excitation
    /// column and dg_ex = W_c^T dq_ex + W_o^T dQ^o (dF, dQ zero unless the excitation varies with omega).
    /// With a complex-symmetric Z (symmetric M, D, K), dH = -W^T Z^-1 Z' Z^-1 W = -Y^T (Z' Y) is not
    /// formed: its product with the force harmonics is three matrix-vector products per evaluation
    /// (2 n_e n_c + nnz), while forming it costs n_e^2 n_c per frequency (the 1000-DOF chain with 12
    /// contacts: 144 000 complex products per harmonic).
    pub(crate) fn ensure_derivatives(&self, fd: &mut FrequencyData) -> Result<(), HbmError> {
        if fd.derivatives {
            return Ok(());
        }
        let _t = Timer::start(Part::FrequencyData);
        if let ExcitationKind::Varying(_) = self.excitation {
            let d = SOURCE_STEP * fd.omega;
            let up = self.excitation_at(fd.omega + d)?;
            let down = self.excitation_at(fd.omega - d)?;
            fd.dex = Some(ExcitationHarmonics::difference(&up, &down, 2.0 * d));
        }
        let ex = fd.ex.clone();
        let (nc, ne) = (self.n_free(), self.n_coordinates());
        let mut xbuf = vec![czero(); nc];
        let mut ybuf = vec![czero(); nc];
        let nh = fd.factors.len();
        fd.dh.resize_with(nh, Mat::new);
        fd.dgex.resize_with(nh, Vec::new);
        for (k, f) in fd.factors.iter().enumerate() {
            // Symmetric: only the excitation column is solved (dH is applied per evaluation).
            let symmetric = f.symmetric();
            let first = if symmetric { ne } else { 0 };
            let drhs = &mut fd.rhs;
            for col in first..=ne {
                for i in 0..nc {
                    xbuf[i] = if col < ne {
                        fd.y[k][(i, col)]
                    } else {
                        fd.qex[k][i]
                    };
                }
                ybuf.iter_mut().for_each(|v| *v = czero());
                self.solver.apply_cc(f, true, &xbuf, &mut ybuf);
                if col == ne {
                    self.solver.apply_co(f, true, &ex.qo[k], &mut ybuf);
                    if let Some(dex) = &fd.dex {
                        for i in 0..nc {
                            ybuf[i] -= dex.fc[k][i];
                        }
                        self.solver.apply_co(f, false, &dex.qo[k], &mut ybuf);
                    }
                }
                for i in 0..nc {
                    drhs[(i, col)] = -ybuf[i];
                }
            }
            self.solver.solve_columns(f, drhs, first)?;
            let dhk = &mut fd.dh[k];
            if symmetric {
                *dhk = Mat::new();
            } else {
                *dhk = Mat::zeros(ne, ne);
            }
            let dg = &mut fd.dgex[k];
            dg.clear();
            dg.resize(ne, czero());
            for (r, w) in self.wc.iter().enumerate() {
                for &(i, v) in w {
                    if !symmetric {
                        for c in 0..ne {
                            dhk[(r, c)] += drhs[(i, c)] * v;
                        }
                    }
                    dg[r] += drhs[(i, ne)] * v;
                }
                if let Some(dex) = &fd.dex {
                    for &(i, v) in &self.wo[r] {
                        dg[r] += dex.qo[k][i] * v;
                    }
                }
            }
        }
        fd.derivatives = true;
        Ok(())
    }

    /// dH_k/domega as a matrix (for checks; the evaluations use its product with the forces).
    #[cfg(test)]
    pub(super) fn dh_matrix(&self, fd: &FrequencyData, k: usize) -> Mat<C64> {
        let f = &fd.factors[k];
        if !f.symmetric() {
            return fd.dh[k].clone();
        }
        let (nc, ne) = (self.n_free(), self.n_coordinates());
        let mut out = Mat::<C64>::zeros(ne, ne);
        for c in 0..ne {
            let mut zy = vec![czero(); nc];
            self.solver
                .apply_cc(f, true, fd.y[k].col_as_slice(c), &mut zy);
            for r in 0..ne {
                out[(r, c)] = -(0..nc).map(|i| fd.y[k][(i, r)] * zy[i]).sum::<C64>();
            }
        }
        out
    }

    pub(super) fn ensure_zreal(&self, fd: &mut FrequencyData) {
        if fd.zreal.is_some() {
            return;
        }
        let nc = self.n_free();
        let mut zs = Vec::new();
        let mut dzs = Vec::new();
        for f in &fd.factors {
            let k = f.harmonic;
            let mk = |z: Mat<C64>| -> Mat<f64> {
                if k == 0 {
                    Mat::from_fn(nc, nc, |i, j| z[(i, j)].re)
                } else {
                    // [Re; -Im] rows of Z (c - i s): [[Zr, Zi], [-Zi, Zr]]
                    Mat::from_fn(2 * nc, 2 * nc, |i, j| {
                        let (bi, ii) = (i / nc, i % nc);
                        let (bj, jj) = (j / nc, j % nc);
                        let z = z[(ii, jj)];
                        match (bi, bj) {
                            (0, 0) | (1, 1) => z.re,
                            (0, 1) => z.im,
                            _ => -z.im,
                        }
                    })
                }
            };
            zs.push(mk(self.solver.dense_cc(f, false)));
            dzs.push(mk(self.solver.dense_cc(f, true)));
        }
        fd.zreal = Some((zs, dzs));
    }
}
