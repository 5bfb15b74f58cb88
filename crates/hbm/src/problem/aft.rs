//! Alternating frequency-time evaluation of the nonlinear element forces (Krack & Gross ch. 2.4;
//! docs/hbm.md, "AFT"): the element coordinate is synthesised at the time samples, the law evaluated per
//! sample, and the force and its derivatives analysed back to harmonics.

use super::excitation::ExcitationHarmonics;
use super::frequency::FrequencyData;
use super::{Formulation, HbmProblem};
use crate::error::HbmError;
use crate::harmonics::Harmonics;
use crate::profile::{Part, Timer};
use num_complex::Complex64 as C64;

/// AFT result for one element.
pub struct ElementAft {
    /// Force coefficients (2H+1).
    pub force: Vec<f64>,
    /// dF/dG including the velocity term, row-major (2H+1)^2; empty when not requested.
    pub jac: Vec<f64>,
    /// dF/dGdot (velocity part alone, for Hill's method), row-major; empty if not requested or not velocity
    /// dependent.
    pub jac_velocity: Vec<f64>,
    /// dF/domega at fixed coefficients (through the velocity).
    pub domega: Vec<f64>,
}

/// Per-thread AFT work arrays (samples of g, g', f, df/dg, df/dg' and a spectrum), reused by every
/// [`HbmProblem::element_aft`] call instead of being allocated per Newton iteration.
#[derive(Default)]
struct AftWork {
    gs: Vec<f64>,
    vs: Vec<f64>,
    gd: Vec<f64>,
    fs: Vec<f64>,
    dg: Vec<f64>,
    dv: Vec<f64>,
    spec: Vec<C64>,
    sf: Vec<C64>,
}

thread_local! {
    static AFT_WORK: std::cell::RefCell<AftWork> = std::cell::RefCell::new(AftWork::default());
}

impl HbmProblem {
    /// AFT of element `e` for its coordinate coefficients `g` (2H+1, including any base motion).
    pub fn element_aft(&self, e: usize, g: &[f64], omega: f64, jacobian: bool) -> ElementAft {
        let _t = Timer::start(Part::Aft);
        let b = &self.basis;
        let (nn, nco) = (b.samples(), b.n_coef());
        let el = &self.elements[e];
        let velocity = el.law.velocity_dependent();
        // Residual-only calls (line search) and velocity-independent laws skip the (2H+1)^2 arrays.
        let mut force = vec![0.0; nco];
        let mut jac = if jacobian {
            vec![0.0; nco * nco]
        } else {
            Vec::new()
        };
        let mut jac_velocity = if jacobian && velocity {
            vec![0.0; nco * nco]
        } else {
            Vec::new()
        };
        let mut domega = vec![0.0; nco];
        AFT_WORK.with(|w| {
            let wk = &mut *w.borrow_mut();
            for v in [&mut wk.gs, &mut wk.vs, &mut wk.fs, &mut wk.dg, &mut wk.dv] {
                v.resize(nn, 0.0);
            }
            wk.gd.resize(nco, 0.0);
            b.synthesize(g, &mut wk.gs);
            if velocity {
                b.derivative(g, omega, &mut wk.gd);
                b.synthesize(&wk.gd, &mut wk.vs);
            } else {
                // velocity-independent laws ignore g'
                wk.vs.iter_mut().for_each(|v| *v = 0.0);
            }
            for j in 0..nn {
                let ev = el.eval(wk.gs[j], wk.vs[j]);
                wk.fs[j] = ev.force;
                wk.dg[j] = ev.dfdg;
                wk.dv[j] = ev.dfdgdot;
            }
            if jacobian {
                // the force and df/dg by one complex FFT; the product matrices need S_0..S_2H only
                b.spectrum_pair_low(&wk.fs, &wk.dg, 2 * b.harmonics(), &mut wk.sf, &mut wk.spec);
                b.analyze_from_spectrum(&wk.sf, &mut force);
                b.product_matrix_low(&wk.spec, &mut jac);
                if velocity {
                    b.spectrum_low(&wk.dv, 2 * b.harmonics(), &mut wk.spec);
                    b.product_matrix_low(&wk.spec, &mut jac_velocity);
                }
            } else {
                b.analyze(&wk.fs, &mut force);
            }
        });
        if jacobian && velocity {
            b.add_velocity_terms(&jac_velocity, g, omega, &mut jac, &mut domega);
        }
        ElementAft {
            force,
            jac,
            jac_velocity,
            domega,
        }
    }

    /// Element coordinate coefficients from full unknowns Q (free DOFs) plus imposed base motion.
    pub(super) fn element_coords_full(
        &self,
        ex: &ExcitationHarmonics,
        q: &[f64],
        lambda: f64,
    ) -> Vec<Vec<f64>> {
        let (nc, h) = (self.n_free(), self.settings.harmonics);
        let nco = 2 * h + 1;
        (0..self.elements.len())
            .map(|e| {
                let mut g = vec![0.0; nco];
                for (blk, gb) in g.iter_mut().enumerate() {
                    for &(i, w) in &self.wc[e] {
                        *gb += w * q[blk * nc + i];
                    }
                }
                for &(i, w) in &self.wo[e] {
                    g[0] += w * ex.qo[0][i].re;
                    for k in 1..=h {
                        let z = ex.qo[k][i] * lambda;
                        g[Harmonics::cos(k)] += w * z.re;
                        g[Harmonics::sin(k)] += w * (-z.im);
                    }
                }
                g
            })
            .collect()
    }

    /// Element force velocity Jacobians (dF/dGdot) at full unknowns, for Hill's method.
    pub(crate) fn element_afts_full(
        &self,
        fd: &FrequencyData,
        q: &[f64],
        lambda: f64,
    ) -> Vec<ElementAft> {
        let coords = self.element_coords_full(&fd.ex, q, lambda);
        (0..self.elements.len())
            .map(|e| self.element_aft(e, &coords[e], fd.omega, true))
            .collect()
    }

    /// Element forces (coefficients, per element) at unknowns `x` of the configured formulation.
    pub fn element_forces(&self, fd: &FrequencyData, x: &[f64], lambda: f64) -> Vec<Vec<f64>> {
        let coords = self.coordinates_with(&fd.ex, x, lambda);
        (0..self.elements.len())
            .map(|e| self.element_aft(e, &coords[e], fd.omega, false).force)
            .collect()
    }

    /// True if an element with a piecewise-linear law (the exact unilateral penalty) has time samples on
    /// both sides of its kink at unknowns `x`: the AFT residual is then only piecewise smooth, with a kink
    /// wherever a sample enters or leaves contact (docs/hbm.md, "Folds on contact branches").
    pub(crate) fn samples_straddle_kink(&self, fd: &FrequencyData, x: &[f64], lambda: f64) -> bool {
        if !self.elements.iter().any(|e| e.law.piecewise_linear()) {
            return false;
        }
        let coords = self.coordinates_with(&fd.ex, x, lambda);
        let mut s = vec![0.0; self.basis.samples()];
        self.elements.iter().zip(&coords).any(|(e, g)| {
            if !e.law.piecewise_linear() {
                return false;
            }
            self.basis.synthesize(g, &mut s);
            let closed = s.iter().filter(|&&v| v > e.gap).count();
            closed > 0 && closed < s.len()
        })
    }

    /// Element coordinate coefficients g_e (with base motion) at unknowns `x` of a solution at `omega`.
    pub fn element_coordinates(
        &self,
        omega: f64,
        x: &[f64],
        lambda: f64,
    ) -> Result<Vec<Vec<f64>>, HbmError> {
        Ok(match self.settings.formulation {
            Formulation::Condensed => {
                self.coordinates_with(&ExcitationHarmonics::zeros(0, 0, 0), x, lambda)
            }
            Formulation::Full => self.coordinates_with(&*self.excitation_at(omega)?, x, lambda),
        })
    }

    pub(super) fn coordinates_with(
        &self,
        ex: &ExcitationHarmonics,
        x: &[f64],
        lambda: f64,
    ) -> Vec<Vec<f64>> {
        let (ne, nco) = (self.elements.len(), self.basis.n_coef());
        match self.settings.formulation {
            Formulation::Condensed => (0..ne)
                .map(|e| (0..nco).map(|b| x[b * ne + e]).collect())
                .collect(),
            Formulation::Full => self.element_coords_full(ex, x, lambda),
        }
    }
}
