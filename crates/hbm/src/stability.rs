//! Stability by Hill's method (Krack & Gross ch. 5.2; docs/hbm.md, "Stability (Hill)").
//!
//! Perturbing the periodic solution by e^{lambda t} p(t) gives the quadratic eigenproblem
//! [lambda^2 (I (x) M) + lambda (2 Nabla (x) M + I (x) D + dF/dQdot) + J] P = 0 with J = dR/dQ of the full
//! harmonic balance. It is linearised to the standard eigenproblem of
//! [[0, I], [-Mt^-1 J, -Mt^-1 Ct]] (size 2 n (2H+1)) and the 2n exponents with the smallest |Im lambda|
//! are kept as the Floquet exponents; Floquet multipliers mu = exp(lambda 2 pi / omega).

use crate::error::HbmError;
use crate::newton::is_well_conditioned;
use crate::problem::{FrequencyData, HbmProblem};
use faer::linalg::solvers::Solve;
use faer::Mat;
use num_complex::Complex64 as C64;
use serde::{Deserialize, Serialize};

/// Kind of a stability change between two neighbouring branch points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Bifurcation {
    /// A real multiplier through +1 (turning point / branch point).
    Fold,
    /// A real multiplier through -1.
    PeriodDoubling,
    /// A complex pair of multipliers through the unit circle.
    NeimarkSacker,
}

/// Hill stability of one periodic solution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stability {
    pub stable: bool,
    /// Selected Floquet exponents as (Re, Im).
    pub exponents: Vec<(f64, f64)>,
    /// The exponent with the largest real part.
    pub critical: (f64, f64),
    /// Shift-invert only: exponents were searched within this distance of the shift (all of them for the
    /// dense method, None).
    #[serde(default)]
    pub search_radius: Option<f64>,
}

impl Stability {
    /// The verdict from the selected exponents (Re, Im), shared by the dense and the fast method: the
    /// critical exponent is the one with the largest real part, the orbit stable if that lies below
    /// 1e-7 omega.
    pub(crate) fn from_exponents(
        exponents: Vec<(f64, f64)>,
        omega: f64,
        search_radius: Option<f64>,
    ) -> Self {
        let critical = exponents
            .iter()
            .copied()
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap_or((f64::NEG_INFINITY, 0.0));
        let tol = 1e-7 * omega.max(1e-12);
        Stability {
            stable: critical.0 < tol,
            exponents,
            critical,
            search_radius,
        }
    }

    /// Classify the critical exponent by its multiplier's angle (|Im lambda| / omega near 0: +1, near 1/2: -1).
    pub fn classify(&self, omega: f64) -> Bifurcation {
        let r = self.critical.1.abs() / omega;
        if r < 0.05 {
            Bifurcation::Fold
        } else if (r - 0.5).abs() < 0.05 {
            Bifurcation::PeriodDoubling
        } else {
            Bifurcation::NeimarkSacker
        }
    }
}

/// Order of the Floquet exponents (Re, Im) as Hill's method selects them: smallest |Im| first (the
/// fundamental strip's copy of every family; Krack & Gross ch. 5.2), ties by the largest Re.
pub(crate) fn sort_as_hill(exponents: &mut [(f64, f64)]) {
    exponents.sort_by(|x, y| x.1.abs().total_cmp(&y.1.abs()).then(y.0.total_cmp(&x.0)));
}

/// Largest size 2 n (2H+1) for which the dense Hill eigenproblem is attempted.
pub const HILL_MAX: usize = 3000;

/// The Hill pencil lambda^2 Mt + lambda Ct + J of the full harmonic balance on all free DOFs, dense:
/// `Mt = blockdiag(M_k)` per harmonic block, `Ct = 2 Nabla (x) M_k + I (x) D_k + W A_v W^T` and J = dR/dQ.
struct FullHillPencil {
    /// free DOFs n (rows of one harmonic block)
    nc: usize,
    /// coefficients 2H+1 per DOF
    nco: usize,
    omega: f64,
    /// M_k per harmonic k = 0..=H
    mk: Vec<Mat<f64>>,
    j: Mat<f64>,
    ct: Mat<f64>,
}

/// Harmonic k of harmonic block b in the order `[0; c1; s1; ...]`.
fn harmonic_of(b: usize) -> usize {
    b.div_ceil(2)
}

impl FullHillPencil {
    /// The pencil at the full (uncondensed) unknowns `q` of `full`.
    fn assemble(
        full: &HbmProblem,
        fd: &mut FrequencyData,
        q: &[f64],
        lambda: f64,
    ) -> Result<Self, HbmError> {
        let lin = full.linear();
        let solver = full.linear_solver();
        let nc = full.n_free();
        let nco = full.basis().n_coef();
        let nx = nc * nco;
        if 2 * nx > HILL_MAX {
            return Err(HbmError::input(
                "stability",
                format!(
                    "Hill matrix of size {} exceeds {HILL_MAX}; reduce the model first",
                    2 * nx
                ),
            ));
        }
        let omega = fd.omega;
        // Harmonic block k uses the M_k, D_k of the linear part (frozen coefficients: one frequency of the
        // block's band k w +- w/2, e.g. M + A(k w), block 0 at the part's choice; exact for constant M, D).
        let h = full.harmonics();
        let mut mk = Vec::with_capacity(h + 1);
        let mut dk = Vec::with_capacity(h + 1);
        for k in 0..=h {
            let Some((mv, dv)) = lin.mass_damping_at(k, omega) else {
                return Err(HbmError::input(
                    "stability",
                    "the linear part provides no mass/damping split (LinearPart::mass_damping_at) for Hill's method",
                ));
            };
            mk.push(solver.dense_cc_real(&mv));
            dk.push(solver.dense_cc_real(&dv));
        }
        let ev = full.eval_full(fd, q, lambda, true);
        let j = ev.jacobian.expect("requested");
        let afts = full.element_afts_full(fd, q, lambda);
        // Ct = 2 Nabla (x) M_k + I (x) D_k + W A_v W^T (Nabla couples only the cos/sin pair of one harmonic)
        let nab = full.basis().derivative_matrix(omega);
        let mut ct = Mat::<f64>::zeros(nx, nx);
        for b in 0..nco {
            let (m, d) = (&mk[harmonic_of(b)], &dk[harmonic_of(b)]);
            for i in 0..nc {
                for jj in 0..nc {
                    ct[(b * nc + i, b * nc + jj)] += d[(i, jj)];
                }
            }
            for b2 in 0..nco {
                let nb = nab[b * nco + b2];
                if nb != 0.0 {
                    for i in 0..nc {
                        for jj in 0..nc {
                            ct[(b * nc + i, b2 * nc + jj)] += 2.0 * nb * m[(i, jj)];
                        }
                    }
                }
            }
        }
        for (e, a) in afts.iter().enumerate() {
            // velocity-dependent laws only (the velocity part of a coordinate's own force; no element
            // couples coordinates through velocities)
            if a.jac_velocity.is_empty() {
                continue;
            }
            for &(i, wi) in &full.wc()[e] {
                for &(jj, wj) in &full.wc()[e] {
                    for rb in 0..nco {
                        for cb in 0..nco {
                            ct[(rb * nc + i, cb * nc + jj)] +=
                                wi * wj * a.jac_velocity[rb * nco + cb];
                        }
                    }
                }
            }
        }
        Ok(Self {
            nc,
            nco,
            omega,
            mk,
            j,
            ct,
        })
    }

    /// The first-order (companion) form [[0, I], [-Mt^-1 J, -Mt^-1 Ct]] of size 2 n (2H+1), with Mt^-1
    /// applied blockwise: M_k X_b = rhs_b for every harmonic block b.
    fn first_order(&self) -> Result<Mat<f64>, HbmError> {
        let (nc, nco) = (self.nc, self.nco);
        let nx = nc * nco;
        let mut lus = Vec::with_capacity(self.mk.len());
        for m in &self.mk {
            let lu = m.partial_piv_lu();
            let u = lu.U();
            let maxd = (0..nc).map(|i| u[(i, i)].abs()).fold(0.0, f64::max);
            let mind = (0..nc)
                .map(|i| u[(i, i)].abs())
                .fold(f64::INFINITY, f64::min);
            if !is_well_conditioned(mind, 1e-13 * maxd) {
                return Err(HbmError::input("stability", "mass matrix of the free DOFs is singular (massless DOFs); Hill's method needs M invertible"));
            }
            lus.push(lu);
        }
        let minv_apply = |a: &Mat<f64>| -> Mat<f64> {
            let mut out = Mat::<f64>::zeros(nx, nx);
            for b in 0..nco {
                let mut blk = a.subrows(b * nc, nc).to_owned();
                lus[harmonic_of(b)].solve_in_place(blk.as_mut());
                out.subrows_mut(b * nc, nc).copy_from(&blk);
            }
            out
        };
        let mj = minv_apply(&self.j);
        let mc = minv_apply(&self.ct);
        let mut a = Mat::<f64>::zeros(2 * nx, 2 * nx);
        for i in 0..nx {
            a[(i, nx + i)] = 1.0;
            for jj in 0..nx {
                a[(nx + i, jj)] = -mj[(i, jj)];
                a[(nx + i, nx + jj)] = -mc[(i, jj)];
            }
        }
        Ok(a)
    }
}

/// Hill stability at the full (uncondensed) unknowns `q` of `full` (a problem in the Full formulation):
/// all eigenvalues of the first-order form of the Hill pencil, the 2n with the smallest |Im lambda| kept.
pub fn hill(
    full: &HbmProblem,
    fd: &mut FrequencyData,
    q: &[f64],
    lambda: f64,
) -> Result<Stability, HbmError> {
    let pencil = FullHillPencil::assemble(full, fd, q, lambda)?;
    let eig: Vec<C64> = pencil
        .first_order()?
        .eigenvalues()
        .map_err(|e| HbmError::Linear(format!("Hill eigenvalues: {e:?}")))?;
    let mut sel: Vec<(f64, f64)> = eig.iter().map(|z| (z.re, z.im)).collect();
    sort_as_hill(&mut sel);
    sel.truncate(2 * pencil.nc);
    Ok(Stability::from_exponents(sel, pencil.omega, None))
}
