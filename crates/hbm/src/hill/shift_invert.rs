//! The Floquet exponents of the fundamental strip by shift-invert Arnoldi on the Hill pencil.
//!
//! The first-order form H of the pencil has the shift-invert `(H - s)^-1 [v1; v2] = [x1; v1 + s x1]` with
//! `Q(s) x1 = -Mt v2 - (Ct + s Mt) v1`, so one factorisation of Q(s) ([`WoodburyFactor`]) serves all Arnoldi
//! steps. Arnoldi (as the two-level orthogonal TOAR of Lu, Su & Bai, [`crate::krylov::Toar`]: it stores the
//! Krylov vectors of the first-order pencil through one basis of their halves; classical Gram-Schmidt,
//! re-orthogonalised by the Daniel-Gragg-Kaufman-Stewart criterion) converges to the eigenvalues nearest the
//! shift first. For a reduced basis the shift is s = 0.4 w on the positive real axis (regular for a stable
//! linear part, also at a fold where J is singular); a full basis (a small model, whose 2r exponents are
//! usually all found by count) keeps s = 0. With Re_c the largest real part found in the fundamental strip
//! |Im| <= 0.55 w (0.55, as the truncation puts a period-doubling pair slightly outside w/2), the Krylov
//! space grows until 2r exponents are found or the converged radius R around s reaches both
//! |s - min(Re_c, 0) + 0.55 i w| and |0.8 w - s + 0.55 i w|: then every exponent of the strip with
//! Re >= min(Re_c, 0) lies inside, so the verdict and the critical exponent are those of the whole strip,
//! and unstable exponents are found up to Re = 0.8 w at the strip's edges (multipliers up to ~150; with
//! s = 0.4 w up to 1.08 w on the real axis). R is reported as `Stability::search_radius` (measured from
//! s). Unlike a disc around 0, the one around 0.4 w holds only the strip's copy of the lightly damped
//! exponents near the axis, so fewer Ritz values must converge. The selection by smallest |Im| is the
//! dense method's (not Lazarus & Thomas' eigenvector weights), so that the fast and the dense verdicts
//! can be compared one to one.

use super::pencil::HillPencil;
use super::woodbury::WoodburyFactor;
use crate::error::HbmError;
use crate::krylov::{Toar, FAER_MIN_GS};
use crate::stability::sort_as_hill;
use num_complex::Complex64 as C64;
use std::cell::RefCell;

/// Largest first size of the Krylov space (2r + 20 below it); it grows by 1/[`KRYLOV_GROWTH`] (at least 4
/// vectors) until the convergence test of [`ShiftInvert::strip_exponents`] holds. Each test is a dense
/// eigen-solve of the Hessenberg matrix (O(m^3)); a continuation starts from the previous point's size, so
/// small steps cost little.
const KRYLOV_START: usize = 40;
const KRYLOV_GROWTH: usize = 16;

/// Shift of the Arnoldi spectral transformation for a reduced basis, in units of omega (see
/// [`ShiftInvert::new`]).
const STRIP_SHIFT: f64 = 0.4;

/// Real part, in units of omega, up to which unstable exponents at the strip's edges |Im| = 0.55 w lie
/// within the converged radius (multipliers up to exp(0.8 2 pi) ~ 150).
const RE_COVERED: f64 = 0.8;

/// Half width of the fundamental strip in units of omega as the exponents are counted: 0.55, not 0.5, as
/// the truncated Hill matrix puts the pair of a period-doubling multiplier slightly outside |Im| = w/2.
const STRIP_HALF_WIDTH: f64 = 0.55;

/// The operator `[v1; v2] -> x1`, the first half of (H - s)^-1 [v1; v2] for the first-order form H of the
/// Hill pencil, on the Woodbury factor of Q(s).
pub(crate) struct ShiftInvert<'a> {
    pencil: &'a HillPencil,
    factor: WoodburyFactor,
    /// work vectors of the operator, allocated once per point
    scratch: RefCell<Work>,
}

/// Work vectors of [`ShiftInvert::apply`]: the shifted input a and the right-hand side zs (length
/// r (2H+1)), contact-index vectors t and y (length n_e (2H+1)).
struct Work {
    a: Vec<f64>,
    zs: Vec<f64>,
    t: Vec<f64>,
    y: Vec<f64>,
}

/// The exponents the search found.
pub(crate) struct StripExponents {
    /// Exponents (Re, Im) within the converged radius, in the dense method's order.
    pub(crate) exponents: Vec<(f64, f64)>,
    /// Converged radius around the shift.
    pub(crate) radius: f64,
    /// Size of the Krylov space used.
    pub(crate) krylov_size: usize,
}

impl<'a> ShiftInvert<'a> {
    /// The operator with its shift for `pencil` on a reduced basis (`reduced`) or on all free DOFs.
    pub(crate) fn new(pencil: &'a HillPencil, reduced: bool) -> Result<Self, HbmError> {
        // The shift. A reduced basis holds modes up to 2 (H+1) w whose copies never enter the strip, so the
        // converged radius decides when Arnoldi stops; there s = 0.4 w on the positive real axis: a disc
        // around it that reaches the strip's corners on the imaginary axis (|Im| = 0.55 w) covers the right
        // half of the strip up to Re = 0.8 w (1.08 w on the real axis), but of the lightly damped exponents
        // just left of the axis only the copy in the strip (a disc around 0 reaching as far right also
        // holds lambda +- i w), so fewer Ritz values must converge (the 1000-DOF chain: 90 Krylov vectors
        // instead of 135). Q(s) is regular there for a stable linear part, also at a fold, where J is
        // singular. A full basis (a small model) usually finds all 2r exponents, by count, before any
        // radius is reached, and they converge fastest around s = 0 (the NLvib example: 24 vectors at
        // every point, against 24-28 around 0.4 w); there the shift moves off 0 only at an exact fold.
        let centre = if reduced { STRIP_SHIFT } else { 0.0 };
        let omega = pencil.omega();
        // (nudged by 1e-3 of the centre, or of w around 0, where Q(s) is singular)
        let nudge = if centre > 0.0 { centre } else { 1.0 };
        let Some(factor) = [0.0, -1e-3, 1e-3]
            .into_iter()
            .find_map(|d| WoodburyFactor::new(pencil, (centre + d * nudge) * omega))
        else {
            return Err(HbmError::Linear(
                "Hill matrix: J + s Ct + s^2 Mt singular for every trial shift".into(),
            ));
        };
        let (nr, nq) = (pencil.n_rows(), pencil.n_contact_rows());
        Ok(Self {
            pencil,
            factor,
            scratch: RefCell::new(Work {
                a: vec![0.0; nr],
                zs: vec![0.0; nr],
                t: vec![0.0; nq],
                y: vec![0.0; nq],
            }),
        })
    }

    pub(crate) fn shift(&self) -> f64 {
        self.factor.shift()
    }

    /// x1, the first half of (H - s)^-1 [v1; v2]: x1 = Q(s)^-1 (-Mt v2 - (Ct + s Mt) v1).
    pub(crate) fn apply(&self, v1: &[f64], v2: &[f64], x1: &mut [f64]) {
        let Work { a, zs, t, y } = &mut *self.scratch.borrow_mut();
        self.pencil.shift_invert_rhs(self.shift(), v1, v2, a, t, zs);
        self.factor.solve(self.pencil, zs, t, y, x1);
    }

    /// Grows the Krylov space from `krylov_start` vectors (0: the default) until `wanted` exponents of
    /// the strip are found or the converged radius covers the strip (module documentation).
    pub(crate) fn strip_exponents(
        &self,
        wanted: usize,
        krylov_start: usize,
    ) -> Result<StripExponents, HbmError> {
        let (omega, shift) = (self.pencil.omega(), self.shift());
        let nr = self.pencil.n_rows();
        let dim = 2 * nr;
        let op = |v1: &[f64], v2: &[f64], x1: &mut [f64]| self.apply(v1, v2, x1);
        let mut arnoldi = Toar::new(nr, shift);
        // A small model wants few exponents: 2r + 20 vectors find them. The previous point's size is used
        // only for long Krylov vectors, where each Ritz check (an eigen-solve of the Hessenberg matrix)
        // costs milliseconds; small pencils restart from the default, which a size carried along a branch
        // would only ever raise.
        let default_first = (wanted + 20).min(KRYLOV_START);
        let first = if nr >= FAER_MIN_GS {
            krylov_start.max(default_first)
        } else {
            default_first
        };
        let mut m = dim.min(first);
        loop {
            arnoldi.extend_to(m, &op);
            let (sel, radius, in_strip) = strip_selection(arnoldi.converged()?, omega);
            // Converged: every exponent of the strip with Re >= min(Re_c, 0) lies within the radius, Re_c
            // the largest real part found in the strip: the verdict and the critical exponent are those
            // of the whole strip.
            let re_c = sel
                .iter()
                .filter(|l| l.1.abs() <= STRIP_HALF_WIDTH * omega)
                .map(|l| l.0)
                .reduce(f64::max)
                .map_or(0.0, |re| re.min(0.0));
            // ... and the right half of the strip is covered up to Re = RE_COVERED w at its edges
            let needed = (shift - re_c)
                .hypot(STRIP_HALF_WIDTH * omega)
                .max((RE_COVERED * omega - shift).hypot(STRIP_HALF_WIDTH * omega));
            let done = in_strip >= wanted || radius >= needed || arnoldi.len() >= dim;
            if done || arnoldi.exhausted() {
                return Ok(StripExponents {
                    exponents: sel,
                    radius,
                    krylov_size: arnoldi.len(),
                });
            }
            m = dim.min(m + (m / KRYLOV_GROWTH).max(4));
        }
    }
}

/// Selected exponents (Re, Im), the converged radius, and how many lie in the strip.
type RitzSelection = (Vec<(f64, f64)>, f64, usize);

/// The converged exponents within the radius as the dense method selects them: smallest |Im| first (the
/// truncated Hill matrix puts the pair of a period-doubling multiplier slightly outside |Im| = w/2, so the
/// strip is not cut sharply), then largest Re; with the radius and how many lie in the strip
/// |Im| <= 0.55 omega.
fn strip_selection((within, radius): (Vec<C64>, f64), omega: f64) -> RitzSelection {
    let mut sel: Vec<(f64, f64)> = within.iter().map(|l| (l.re, l.im)).collect();
    sort_as_hill(&mut sel);
    let in_strip = sel
        .iter()
        .filter(|l| l.1.abs() <= STRIP_HALF_WIDTH * omega)
        .count();
    (sel, radius, in_strip)
}
