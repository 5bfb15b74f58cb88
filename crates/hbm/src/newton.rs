//! Damped Newton method with scaling of unknowns and residual (Krack & Gross ch. 4.1; Armijo backtracking).

use crate::error::{HbmError, NewtonFailure};
use faer::linalg::solvers::Solve;
use faer::Mat;
use serde::{Deserialize, Serialize};

/// Newton settings. The residual is measured as max_i |R_i| / r_scale and must fall below `tolerance`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NewtonSettings {
    pub tolerance: f64,
    pub max_iterations: usize,
    /// Smallest line-search factor tried before accepting the best trial step anyway.
    pub min_damping: f64,
}

impl Default for NewtonSettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 40,
            min_damping: 1.0 / 4096.0,
        }
    }
}

/// Outcome of a converged Newton iteration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NewtonReport {
    pub iterations: usize,
    pub residual_norm: f64,
    pub last_step_norm: f64,
}

/// Residual evaluator: returns the residual and, when asked, the Jacobian (both unscaled).
pub trait Residual {
    fn eval(&mut self, x: &[f64], jacobian: bool)
        -> Result<(Vec<f64>, Option<Mat<f64>>), HbmError>;
}

impl<F> Residual for F
where
    F: FnMut(&[f64], bool) -> Result<(Vec<f64>, Option<Mat<f64>>), HbmError>,
{
    fn eval(
        &mut self,
        x: &[f64],
        jacobian: bool,
    ) -> Result<(Vec<f64>, Option<Mat<f64>>), HbmError> {
        self(x, jacobian)
    }
}

pub(crate) fn inf_norm_scaled(r: &[f64], scale: f64) -> f64 {
    r.iter().fold(0.0f64, |m, v| {
        if v.is_finite() {
            m.max(v.abs())
        } else {
            f64::INFINITY
        }
    }) / scale
}

/// Solve A x = b (dense, partial pivoting); `None` if A is numerically singular or the result non-finite.
/// Euclidean norm of the scaled residual: the merit function of the line search. (Within a piece of a
/// piecewise-linear contact law the Newton direction is a descent direction for it, unlike for the max norm.)
pub(crate) fn two_norm_scaled(r: &[f64], scale: f64) -> f64 {
    r.iter().map(|v| v * v).sum::<f64>().sqrt() / scale
}

/// `pivot > threshold`, false for NaN (a singular or non-finite factorisation).
pub(crate) fn is_well_conditioned(pivot: f64, threshold: f64) -> bool {
    matches!(
        pivot.partial_cmp(&threshold),
        Some(std::cmp::Ordering::Greater)
    )
}

/// Up to this size [`dense_solve`] uses the allocation-free [`crate::linear::SmallLu`].
const SMALL_DENSE: usize = 96;

pub(crate) fn dense_solve(a: &Mat<f64>, b: &[f64]) -> Option<Vec<f64>> {
    let _t = crate::profile::Timer::start(crate::profile::Part::LinearSolve);
    let n = b.len();
    if n > SMALL_DENSE {
        let decoupled = decoupled_unknowns(a);
        if decoupled.len() >= n / 8 {
            return solve_with_decoupled(a, b, &decoupled);
        }
    }
    equilibrated_solve(a, b, false)
}

/// Unknowns j (not the last) whose column of `a` is zero outside row j and the last row, with
/// |a_jj| >= |a_last,j| > 0. In the condensed balance J = I + H blockdiag(dF_e/dG_e) these are the
/// coordinates of the elements whose force does not change along the orbit (a contact open over the
/// whole period: dF_e/dG_e = 0), whose columns are the identity's; the last row is the continuation's
/// border (arclength or tangent condition).
fn decoupled_unknowns(a: &Mat<f64>) -> Vec<usize> {
    let n = a.nrows();
    if n < 2 || a.ncols() != n {
        return Vec::new();
    }
    let last = n - 1;
    (0..last)
        .filter(|&j| {
            let col = a.col(j);
            let d = col[j].abs();
            d > 0.0
                && d >= col[last].abs()
                && col
                    .iter()
                    .enumerate()
                    .all(|(i, v)| *v == 0.0 || i == j || i == last)
        })
        .collect()
}

/// Solve with the `decoupled` unknowns eliminated first: a decoupled x_j enters only row j and the last
/// row, so x_j = (b_j - sum_k a_jk x_k) / a_jj for the others' x_k, and those solve the remaining rows
/// with the last row reduced by sum_j a_last,j / a_jj (row j). This is the LU with partial pivoting with
/// the decoupled columns ordered first (their pivot |a_jj| >= |a_last,j| is the one partial pivoting
/// takes), exact, and costs the LU of the coupled unknowns only (the 1000-DOF benchmark chain with 8 of
/// 12 contacts open: 125 instead of 373).
fn solve_with_decoupled(a: &Mat<f64>, b: &[f64], decoupled: &[usize]) -> Option<Vec<f64>> {
    let n = b.len();
    let last = n - 1;
    let mut is_dec = vec![false; n];
    for &j in decoupled {
        is_dec[j] = true;
    }
    let coupled: Vec<usize> = (0..n).filter(|&i| !is_dec[i]).collect();
    let nr = coupled.len();
    let mut ar = Mat::<f64>::from_fn(nr, nr, |p, q| a[(coupled[p], coupled[q])]);
    let mut br: Vec<f64> = coupled.iter().map(|&i| b[i]).collect();
    // the last row is the last coupled one
    for &j in decoupled {
        let f = a[(last, j)] / a[(j, j)];
        if f == 0.0 {
            continue;
        }
        for (q, &c) in coupled.iter().enumerate() {
            ar[(nr - 1, q)] -= f * a[(j, c)];
        }
        br[nr - 1] -= f * b[j];
    }
    let xr = equilibrated_solve(&ar, &br, true)?;
    let mut x = vec![0.0; n];
    for (&i, &v) in coupled.iter().zip(&xr) {
        x[i] = v;
    }
    for &j in decoupled {
        let s: f64 = coupled.iter().zip(&xr).map(|(&c, v)| a[(j, c)] * v).sum();
        x[j] = (b[j] - s) / a[(j, j)];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// LU solve with column equilibration; None if a pivot is below 1e-15 of the largest (with
/// `unit_pivots`, the largest is at least 1: the equilibrated pivots of eliminated decoupled columns).
fn equilibrated_solve(a: &Mat<f64>, b: &[f64], unit_pivots: bool) -> Option<Vec<f64>> {
    let n = b.len();
    let floor = if unit_pivots { 1.0 } else { 0.0 };
    // Column equilibration keeps the pivot test meaningful when unknowns have different units.
    let mut cs = vec![1.0; n];
    for (j, c) in cs.iter_mut().enumerate() {
        let m = (0..n).fold(0.0f64, |m, i| m.max(a[(i, j)].abs()));
        if m > 0.0 {
            *c = 1.0 / m;
        }
    }
    if n <= SMALL_DENSE {
        let mut a2 = vec![0.0; n * n];
        for j in 0..n {
            for i in 0..n {
                a2[j * n + i] = a[(i, j)] * cs[j];
            }
        }
        let lu = crate::linear::SmallLu::new(n, a2);
        let (mind, maxd) = lu.pivot_range();
        if n > 0 && !is_well_conditioned(mind, 1e-15 * maxd.max(floor)) {
            return None;
        }
        let mut x = b.to_vec();
        lu.solve_in_place(&mut x);
        for (xi, c) in x.iter_mut().zip(cs.iter()) {
            *xi *= c;
        }
        return if x.iter().all(|v| v.is_finite()) {
            Some(x)
        } else {
            None
        };
    }
    let a2 = Mat::<f64>::from_fn(n, n, |i, j| a[(i, j)] * cs[j]);
    let lu = a2.partial_piv_lu();
    let u = lu.U();
    let maxd = (0..n).map(|i| u[(i, i)].abs()).fold(floor, f64::max);
    let mind = (0..n)
        .map(|i| u[(i, i)].abs())
        .fold(f64::INFINITY, f64::min);
    if n > 0 && !is_well_conditioned(mind, 1e-15 * maxd) {
        return None;
    }
    let mut rhs = Mat::<f64>::from_fn(n, 1, |i, _| b[i]);
    lu.solve_in_place(rhs.as_mut());
    let x: Vec<f64> = (0..n).map(|i| rhs[(i, 0)] * cs[i]).collect();
    if x.iter().all(|v| v.is_finite()) {
        Some(x)
    } else {
        None
    }
}

/// Converged (solution, report) or failed (last iterate, diagnostics).
pub type NewtonOutcome = Result<(Vec<f64>, NewtonReport), (Vec<f64>, NewtonFailure)>;

/// Damped Newton iteration from `x0`. `x_scale` (per unknown) measures step sizes, `r_scale` the residual.
/// Returns the solution or a [`NewtonFailure`] with the diagnostics of the last iterate (and that iterate).
pub fn solve(
    f: &mut dyn Residual,
    x0: &[f64],
    x_scale: &[f64],
    r_scale: f64,
    s: &NewtonSettings,
) -> Result<NewtonOutcome, HbmError> {
    let mut x = x0.to_vec();
    let (mut r, _) = f.eval(&x, false)?;
    let mut rn = inf_norm_scaled(&r, r_scale);
    let mut last_step = 0.0;
    let mut last_damping = 1.0;
    let mut watchdog_used = false;
    for it in 0..=s.max_iterations {
        if rn <= s.tolerance {
            return Ok(Ok((
                x,
                NewtonReport {
                    iterations: it,
                    residual_norm: rn,
                    last_step_norm: last_step,
                },
            )));
        }
        if it == s.max_iterations {
            break;
        }
        let (_, jac) = f.eval(&x, true)?;
        let jac = jac.expect("jacobian requested");
        let neg: Vec<f64> = r.iter().map(|v| -v).collect();
        let Some(dx) = dense_solve(&jac, &neg) else {
            return Ok(Err((
                x,
                NewtonFailure {
                    iterations: it,
                    residual_norm: rn,
                    last_step_norm: last_step,
                    last_damping,
                    reason: "singular Jacobian".into(),
                },
            )));
        };
        // Backtracking on the scaled residual; if no trial decreases it, keep the best one (a kink of a
        // piecewise-linear contact law can make every short step look bad while the full step is fine).
        let mut alpha = 1.0;
        let mut best: Option<(f64, f64, Vec<f64>, Vec<f64>)> = None;
        let m0 = two_norm_scaled(&r, r_scale);
        loop {
            let xt: Vec<f64> = x
                .iter()
                .zip(dx.iter())
                .map(|(a, d)| a + alpha * d)
                .collect();
            let (rt, _) = f.eval(&xt, false)?;
            let mt = two_norm_scaled(&rt, r_scale);
            let mt = if mt.is_finite() { mt } else { f64::INFINITY };
            let better = best.as_ref().is_none_or(|b| mt < b.1);
            if better {
                best = Some((alpha, mt, xt, rt));
            }
            // Watchdog: accept a full step that increases the merit at most every other iteration.
            // Next to a kink of a piecewise-linear contact law the full step lands on the other side,
            // where the next (exact) linearisation reaches the solution; damping would stall there.
            if alpha == 1.0 && mt < 10.0 * m0 && !watchdog_used && mt > (1.0 - 1e-4) * m0 {
                watchdog_used = true;
                break;
            }
            if mt <= (1.0 - 1e-4 * alpha) * m0 {
                watchdog_used = false;
                break;
            }
            if alpha * 0.5 < s.min_damping {
                break;
            }
            alpha *= 0.5;
        }
        let (a, bm, xb, rb) = best.expect("at least one trial");
        let bn = if bm.is_finite() {
            inf_norm_scaled(&rb, r_scale)
        } else {
            f64::INFINITY
        };
        if !bn.is_finite() {
            return Ok(Err((
                x,
                NewtonFailure {
                    iterations: it + 1,
                    residual_norm: rn,
                    last_step_norm: last_step,
                    last_damping,
                    reason: "non-finite residual".into(),
                },
            )));
        }
        last_step = dx
            .iter()
            .zip(x_scale.iter())
            .fold(0.0f64, |m, (d, sc)| m.max((a * d / sc).abs()));
        last_damping = a;
        x = xb;
        r = rb;
        rn = bn;
        // Stagnation at round-off: the step no longer changes x.
        if last_step < 1e-9 && rn <= 100.0 * s.tolerance {
            return Ok(Ok((
                x,
                NewtonReport {
                    iterations: it + 1,
                    residual_norm: rn,
                    last_step_norm: last_step,
                },
            )));
        }
    }
    Ok(Err((
        x,
        NewtonFailure {
            iterations: s.max_iterations,
            residual_norm: rn,
            last_step_norm: last_step,
            last_damping,
            reason: "max iterations".into(),
        },
    )))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::band::tests::lcg;

    /// A bordered system in which every third column is the identity's apart from the border row, as in
    /// the condensed balance with open contacts: eliminating those unknowns first gives the solution of
    /// the LU of the whole matrix.
    #[test]
    fn decoupled_unknowns_solve_as_the_whole_lu() {
        let n = 200;
        let mut seed = 7u64;
        let mut a = Mat::<f64>::from_fn(n, n, |_, _| lcg(&mut seed));
        for i in 0..n {
            a[(i, i)] += 20.0;
        }
        // columns 3, 6, 9, ... (below the border row) are decoupled; column 30 has a border entry larger
        // than its diagonal, which partial pivoting would not take as the pivot
        let chosen: Vec<usize> = (3..n - 1).step_by(3).collect();
        for &j in &chosen {
            for i in 0..n - 1 {
                if i != j {
                    a[(i, j)] = 0.0;
                }
            }
            a[(j, j)] = 1.0 + 0.5 * lcg(&mut seed).abs();
            a[(n - 1, j)] = 0.9 * lcg(&mut seed);
        }
        a[(n - 1, 30)] = 3.0 * a[(30, 30)];
        let found = decoupled_unknowns(&a);
        let expected: Vec<usize> = chosen.iter().copied().filter(|&j| j != 30).collect();
        assert_eq!(found, expected);
        let b: Vec<f64> = (0..n).map(|_| lcg(&mut seed)).collect();
        let x = dense_solve(&a, &b).expect("regular");
        let mut reference = Mat::<f64>::from_fn(n, 1, |i, _| b[i]);
        a.partial_piv_lu().solve_in_place(reference.as_mut());
        let err = (0..n)
            .map(|i| (x[i] - reference[(i, 0)]).abs())
            .fold(0.0, f64::max);
        let scale = (0..n).map(|i| reference[(i, 0)].abs()).fold(0.0, f64::max);
        assert!(err <= 1e-12 * scale, "error {err:e} of {scale:e}");
        // and the residual of the equations themselves
        let res = (0..n)
            .map(|i| ((0..n).map(|k| a[(i, k)] * x[k]).sum::<f64>() - b[i]).abs())
            .fold(0.0, f64::max);
        assert!(res <= 1e-12, "residual {res:e}");
    }

    /// A singular coupled block is reported as singular, also when unknowns were eliminated first.
    #[test]
    fn singular_coupled_block_is_detected() {
        let n = 120;
        let mut seed = 11u64;
        let mut a = Mat::<f64>::from_fn(n, n, |_, _| lcg(&mut seed));
        for j in (0..n - 1).step_by(2) {
            for i in 0..n {
                a[(i, j)] = if i == j { 1.0 } else { 0.0 };
            }
        }
        // two equal coupled columns
        for i in 0..n {
            a[(i, 3)] = a[(i, 1)];
        }
        assert!(decoupled_unknowns(&a).len() >= n / 8);
        assert!(dense_solve(&a, &vec![1.0; n]).is_none());
    }
}
