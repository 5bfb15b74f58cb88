//! Alternating frequency-time evaluation of the nonlinear element forces (Krack & Gross ch. 2.4;
//! docs/hbm.md, "AFT"): the element coordinate is synthesised at the time samples, the law evaluated per
//! sample, and the force and its derivatives analysed back to harmonics.

use super::excitation::ExcitationHarmonics;
use super::frequency::FrequencyData;
use super::{Formulation, HbmProblem};
use crate::error::HbmError;
use crate::friction::FrictionLaw;
use crate::harmonics::Harmonics;
use crate::profile::{Part, Timer};
use num_complex::Complex64 as C64;

/// AFT result for one element coordinate (the force along it).
pub struct ElementAft {
    /// Force coefficients (2H+1).
    pub force: Vec<f64>,
    /// dF/dG including the velocity term, row-major (2H+1)^2; empty when not requested.
    pub jac: Vec<f64>,
    /// dF/dG_c for the other coordinates c of the same element (a friction contact's tangential force
    /// depends on its normal coordinate), each (c, row-major (2H+1)^2 block); empty for the
    /// single-coordinate elements and when the Jacobian is not requested.
    pub coupling: Vec<(usize, Vec<f64>)>,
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
            coupling: Vec::new(),
            jac_velocity,
            domega,
        }
    }

    /// AFT of every element coordinate from the coordinates' coefficients `coords` (one 2H+1 vector per
    /// coordinate, numbered as in the module [`crate::problem`]): the one place that maps elements to
    /// coordinates. A friction contact gives its normal force (dF_n/dG_n; dF_n/dG_t = 0) and its
    /// tangential force (dF_t/dG_t, coupled to the normal coordinate by dF_t/dG_n).
    pub fn coordinate_afts(
        &self,
        coords: &[Vec<f64>],
        omega: f64,
        jacobian: bool,
    ) -> Vec<ElementAft> {
        let ne = self.elements.len();
        let mut out: Vec<ElementAft> = (0..ne)
            .map(|e| self.element_aft(e, &coords[e], omega, jacobian))
            .collect();
        for (f, el) in self.friction.iter().enumerate() {
            let _t = Timer::start(Part::Aft);
            let (cn, ct) = (ne + 2 * f, ne + 2 * f + 1);
            let a = el.aft(&self.basis, &coords[cn], &coords[ct], omega, jacobian);
            let nco = self.basis.n_coef();
            let velocity = jacobian && el.velocity_dependent();
            // a normal force carried by another element enters only through the friction limit
            let applied = el.applies_normal_force;
            out.push(ElementAft {
                force: if applied {
                    a.normal_force
                } else {
                    vec![0.0; nco]
                },
                jac: match (jacobian, applied) {
                    (false, _) => Vec::new(),
                    (true, true) => a.jac_nn,
                    (true, false) => vec![0.0; nco * nco],
                },
                coupling: Vec::new(),
                jac_velocity: Vec::new(),
                domega: vec![0.0; nco],
            });
            let (mut force_t, mut jac_tt) = (a.tangential_force, a.jac_tt);
            if el.stick_spring_in_linear_part {
                // the complement f_t - k_t g_t of the stick spring the linear part holds
                let kt = el.contact.tangential_stiffness;
                for (f, g) in force_t.iter_mut().zip(&coords[ct]) {
                    *f -= kt * g;
                }
                if jacobian {
                    for b in 0..nco {
                        jac_tt[b * nco + b] -= kt;
                    }
                }
            }
            out.push(ElementAft {
                force: force_t,
                jac: if jacobian { jac_tt } else { Vec::new() },
                coupling: if jacobian {
                    vec![(cn, a.jac_tn)]
                } else {
                    Vec::new()
                },
                jac_velocity: if velocity { a.jac_tv } else { Vec::new() },
                domega: a.tangential_domega,
            });
        }
        out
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
        (0..self.n_coordinates())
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
        self.coordinate_afts(&coords, fd.omega, true)
    }

    /// Element forces (coefficients, per element coordinate) at unknowns `x` of the configured
    /// formulation.
    pub fn element_forces(&self, fd: &FrequencyData, x: &[f64], lambda: f64) -> Vec<Vec<f64>> {
        let coords = self.coordinates_with(&fd.ex, x, lambda);
        self.coordinate_afts(&coords, fd.omega, false)
            .into_iter()
            .map(|a| a.force)
            .collect()
    }

    /// True if an element with a piecewise-linear law (the exact unilateral penalty) has time samples on
    /// both sides of its kink at unknowns `x`: the AFT residual is then only piecewise smooth, with a kink
    /// wherever a sample enters or leaves contact (docs/hbm.md, "Folds on contact branches").
    /// A friction contact's normal spring is such a law too, and its Coulomb march changes phase (stick,
    /// slip, open) at kinks of the same kind.
    pub(crate) fn samples_straddle_kink(&self, fd: &FrequencyData, x: &[f64], lambda: f64) -> bool {
        if !self.elements.iter().any(|e| e.law.piecewise_linear()) && self.friction.is_empty() {
            return false;
        }
        let coords = self.coordinates_with(&fd.ex, x, lambda);
        let mut s = vec![0.0; self.basis.samples()];
        let singles = self.elements.iter().zip(&coords).any(|(e, g)| {
            if !e.law.piecewise_linear() {
                return false;
            }
            self.basis.synthesize(g, &mut s);
            let closed = s.iter().filter(|&&v| v > e.gap).count();
            closed > 0 && closed < s.len()
        });
        let ne = self.elements.len();
        singles
            || self.friction.iter().enumerate().any(|(f, el)| {
                let (gn, gt) = (&coords[ne + 2 * f], &coords[ne + 2 * f + 1]);
                match el.law {
                    FrictionLaw::Coulomb => {
                        el.contact
                            .phases_mix(&self.basis, gn, gt, el.initial_slip_point)
                    }
                    FrictionLaw::Regularized { .. } => {
                        self.basis.synthesize(gn, &mut s);
                        let closed = s.iter().filter(|&&v| v > el.contact.gap).count();
                        closed > 0 && closed < s.len()
                    }
                }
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
        let (ne, nco) = (self.n_coordinates(), self.basis.n_coef());
        match self.settings.formulation {
            Formulation::Condensed => (0..ne)
                .map(|e| (0..nco).map(|b| x[b * ne + e]).collect())
                .collect(),
            Formulation::Full => self.element_coords_full(ex, x, lambda),
        }
    }
}
