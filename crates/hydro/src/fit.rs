//! Sectional heave distributions a33(x), b33(x), c33(x) along the hull whose integrals reproduce the global
//! heave-pitch coefficients of a panel code (thesis appendix E.2.1, eq. E.3):
//!
//! ```text
//! A33 = int a(x) dx,     A35 = A53 = -int x a(x) dx,     A55 = int x^2 a(x) dx     (likewise B and C)
//! ```
//!
//! Sign convention: x forward from the database reference point, z up, pitch positive bow down (right-handed
//! about +y), so the heave of the section at x due to pitch theta is -x theta; a section force f(x) dx gives the
//! pitch moment -x f(x) dx. This is the WAMIT/Capytaine convention and gives the minus sign of A35 above (the
//! reference-vessel data confirm it: its added mass sits aft, A35 > 0; tests/fit_reference_vessel.rs).
//!
//! # The family (our own definition; the thesis shows its form only in figures E.7, E.8)
//!
//! A skew generalised normal shape on the stations,
//!
//! ```text
//! s(x) = exp(-|z|^beta) * 2 / (1 + exp(-lambda z)),     z = (x - mu) / alpha,     beta >= 1
//! ```
//!
//! the generalised normal kernel of thesis eq. E.4 (beta sets the flatness/kurtosis: beta = 2 is Gaussian,
//! beta -> infinity a box) times a logistic skew factor (Azzalini's construction with the logistic CDF;
//! lambda = 0 is symmetric). The fitted distribution is
//!
//! ```text
//! a(x) = s(x) exp(c0 + c1 xi + c2 xi^2),      xi = (x - x_mid) / H   (H = half the station span)
//! ```
//!
//! and is positive everywhere by construction. Two steps:
//! 1. shape: (mu, alpha, beta, lambda) minimise, with argmin's Nelder-Mead, the misfit of the normalised mean
//!    and standard deviation to the target ones plus a small regularisation towards beta = `beta_prior`,
//!    lambda = 0 (the moment conditions alone leave a two-parameter family of solutions; the thesis notes the
//!    non-uniqueness too);
//! 2. exactness: the exponential tilt (c0, c1, c2) is solved by damped Newton so that the three moments are met
//!    to `tolerance` (default 1e-13 relative). This is the minimum-relative-entropy
//!    projection of the shape onto the moment constraints, so it changes the shape as little as possible.
//!
//! # Representation
//!
//! The result lives on the stations: `per_metre[i] = a(x_i)`, meant to be interpolated linearly between
//! stations (a distributed foundation on beam elements), and the moments are exact for that piecewise-linear
//! function (3-point Gauss per element, exact for it). `lumped[i]` are point values at the nodes (the thesis'
//! "orange bars") matched separately so that sum F_i, -sum x_i F_i, sum x_i^2 F_i reproduce the same targets —
//! the consistent nodal integrals of a piecewise-linear load would miss A55 by O(h^2).

use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;
use thiserror::Error;

/// Errors of the fitting functions.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum FitError {
    #[error("stations: {0}")]
    Stations(String),
    #[error("{quantity}: target moments are not finite (33: {m33}, 35: {m35}, 55: {m55})")]
    NotFinite {
        quantity: String,
        m33: f64,
        m35: f64,
        m55: f64,
    },
    #[error(
        "{quantity}: no positive distribution on [{x_min}, {x_max}] m has these moments: {reason} \
         (33: {m33:e}, 35: {m35:e}, 55: {m55:e})"
    )]
    Infeasible {
        quantity: String,
        reason: String,
        x_min: f64,
        x_max: f64,
        m33: f64,
        m35: f64,
        m55: f64,
    },
    #[error("{quantity}: sectional value {value} at station {index} (x = {x} m) is negative or not finite")]
    NegativeValue {
        quantity: String,
        index: usize,
        x: f64,
        value: f64,
    },
    #[error(
        "{quantity}: moment matching did not converge: max relative residual {residual:e} after {iterations} \
         Newton iterations (last step length {step:e})"
    )]
    NotConverged {
        quantity: String,
        residual: f64,
        iterations: usize,
        step: f64,
    },
    #[error("hydrodynamic database: {0}")]
    Database(String),
    #[error("{quantity}: shape optimisation failed: {reason}")]
    Optimiser { quantity: String, reason: String },
}

/// The three heave-pitch coefficients (A33, A35, A55), in the database convention (A35 = -int x a dx).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HeaveMoments {
    pub m33: f64,
    pub m35: f64,
    pub m55: f64,
}

impl HeaveMoments {
    pub fn new(m33: f64, m35: f64, m55: f64) -> Self {
        HeaveMoments { m33, m35, m55 }
    }

    /// Takes (3,3), (3,5) and (5,5) of a 6x6 matrix in DOF order surge..yaw (indices 2 and 4), averaging the
    /// (3,5)/(5,3) pair, which potential theory makes equal and a panel code gives equal to its accuracy.
    pub fn from_matrix6(m: &[[f64; 6]; 6]) -> Self {
        HeaveMoments {
            m33: m[2][2],
            m35: 0.5 * (m[2][4] + m[4][2]),
            m55: m[4][4],
        }
    }

    fn check(&self, quantity: &str) -> Result<(), FitError> {
        if !(self.m33.is_finite() && self.m35.is_finite() && self.m55.is_finite()) {
            return Err(FitError::NotFinite {
                quantity: quantity.into(),
                m33: self.m33,
                m35: self.m35,
                m55: self.m55,
            });
        }
        Ok(())
    }
}

/// Relative moment residuals: (achieved - target) / scale with scale |A33|, sqrt(|A33 A55|) and |A55|.
/// The A35 scale is the Cauchy-Schwarz bound of |A35|, because A35 itself vanishes for a symmetric hull.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MomentResiduals {
    pub r33: f64,
    pub r35: f64,
    pub r55: f64,
}

impl MomentResiduals {
    pub fn between(achieved: &HeaveMoments, target: &HeaveMoments) -> Self {
        let s33 = target.m33.abs();
        let s55 = target.m55.abs();
        let s35 = (s33 * s55).sqrt();
        let rel = |a: f64, t: f64, s: f64| if s > 0.0 { (a - t) / s } else { a - t };
        MomentResiduals {
            r33: rel(achieved.m33, target.m33, s33),
            r35: rel(achieved.m35, target.m35, s35),
            r55: rel(achieved.m55, target.m55, s55),
        }
    }

    pub fn max_abs(&self) -> f64 {
        self.r33.abs().max(self.r35.abs()).max(self.r55.abs())
    }
}

/// Station positions, checked: at least 3, finite, strictly increasing. The first and last station are the
/// ends of the hull (aft and forward perpendiculars or the hull extremities).
#[derive(Debug, Clone, PartialEq)]
struct Stations<'a> {
    x: &'a [f64],
    mid: f64,
    half: f64,
}

impl<'a> Stations<'a> {
    fn new(x: &'a [f64]) -> Result<Self, FitError> {
        if x.len() < 3 {
            return Err(FitError::Stations(format!(
                "need at least 3 stations, got {}",
                x.len()
            )));
        }
        for (i, w) in x.windows(2).enumerate() {
            if !(w[0].is_finite() && w[1].is_finite()) {
                return Err(FitError::Stations(format!(
                    "x[{}] or x[{}] is not finite",
                    i,
                    i + 1
                )));
            }
            if w[1] <= w[0] {
                return Err(FitError::Stations(format!(
                    "x must increase strictly: x[{}] = {} m, x[{}] = {} m",
                    i,
                    w[0],
                    i + 1,
                    w[1]
                )));
            }
        }
        let (a, b) = (x[0], x[x.len() - 1]);
        Ok(Stations {
            x,
            mid: 0.5 * (a + b),
            half: 0.5 * (b - a),
        })
    }

    /// Weights W[k][i] with int x^k a(x) dx = sum_i W[k][i] a_i for the piecewise-linear a through the
    /// station values (3-point Gauss-Legendre per element: exact for these degree <= 3 integrands).
    fn continuous_weights(&self) -> [Vec<f64>; 3] {
        let n = self.x.len();
        let mut w = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        let gp = [-(0.6f64).sqrt(), 0.0, (0.6f64).sqrt()];
        let gw = [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0];
        for i in 0..n - 1 {
            let (xa, xb) = (self.x[i], self.x[i + 1]);
            let h = xb - xa;
            for q in 0..3 {
                let s = 0.5 * (gp[q] + 1.0);
                let xq = xa + s * h;
                let wq = 0.5 * h * gw[q];
                for (k, wk) in w.iter_mut().enumerate() {
                    let f = wq * xq.powi(k as i32);
                    wk[i] += f * (1.0 - s);
                    wk[i + 1] += f * s;
                }
            }
        }
        w
    }

    fn lumped_weights(&self) -> [Vec<f64>; 3] {
        [
            vec![1.0; self.x.len()],
            self.x.to_vec(),
            self.x.iter().map(|x| x * x).collect(),
        ]
    }
}

/// Consistent nodal integrals int N_i a dx of the piecewise-linear a through the station values.
fn consistent_nodal(x: &[f64], v: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; x.len()];
    for i in 0..x.len().saturating_sub(1) {
        let h = x[i + 1] - x[i];
        out[i] += h / 6.0 * (2.0 * v[i] + v[i + 1]);
        out[i + 1] += h / 6.0 * (v[i] + 2.0 * v[i + 1]);
    }
    out
}

/// Moments (database convention) of values `v` under moment weights `w`.
fn moments_of(w: &[Vec<f64>; 3], v: &[f64]) -> HeaveMoments {
    let dot = |a: &[f64]| a.iter().zip(v).map(|(p, q)| p * q).sum::<f64>();
    HeaveMoments {
        m33: dot(&w[0]),
        m35: -dot(&w[1]),
        m55: dot(&w[2]),
    }
}

/// The skew generalised normal shape (see the module documentation); `value` is not normalised.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SkewGeneralisedNormal {
    /// Location mu (m).
    pub mu: f64,
    /// Scale alpha (m).
    pub alpha: f64,
    /// Shape (flatness) beta >= 1.
    pub beta: f64,
    /// Skewness lambda (0 = symmetric; > 0 leans forward).
    pub lambda: f64,
}

impl SkewGeneralisedNormal {
    pub fn value(&self, x: f64) -> f64 {
        let z = (x - self.mu) / self.alpha;
        (-z.abs().powf(self.beta)).exp() * 2.0 / (1.0 + (-self.lambda * z).exp())
    }
}

/// Floor added to the shape, relative to its peak, so that the fitted distribution is strictly positive even
/// where exp(-|z|^beta) underflows (the thesis relaxed "zero at the ends" the same way).
pub const POSITIVITY_FLOOR: f64 = 1e-6;

/// Options of [`fit_sectional`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// Preferred flatness beta of the shape (thesis Tables E.1-E.3 found b about 3-5).
    pub beta_prior: f64,
    /// Weight of the regularisation towards beta_prior and lambda = 0 (relative to the squared normalised
    /// mean/deviation misfit).
    pub regularisation: f64,
    /// Nelder-Mead iterations for the shape.
    pub max_shape_iterations: u64,
    /// Required max relative moment residual after the exact step.
    pub tolerance: f64,
    pub max_newton_iterations: usize,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            beta_prior: 3.0,
            regularisation: 1e-3,
            max_shape_iterations: 3000,
            tolerance: 1e-13,
            max_newton_iterations: 100,
        }
    }
}

/// A sectional distribution on stations (fitted or user-supplied).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SectionalDistribution {
    /// Station positions (m), in the database axes.
    pub x: Vec<f64>,
    /// Value per metre at each station (e.g. kg/m for a33), linear between stations.
    pub per_metre: Vec<f64>,
    /// Point value at each station node (e.g. kg), for lumped models.
    pub lumped: Vec<f64>,
}

impl SectionalDistribution {
    /// A user-supplied distribution (strip theory, per-strip panel output...): per-metre values at the
    /// stations, linear in between. `lumped` are the consistent nodal integrals int N_i a dx of hat functions.
    pub fn from_per_metre(quantity: &str, x: &[f64], per_metre: &[f64]) -> Result<Self, FitError> {
        Stations::new(x)?;
        if per_metre.len() != x.len() {
            return Err(FitError::Stations(format!(
                "{quantity}: {} values for {} stations",
                per_metre.len(),
                x.len()
            )));
        }
        for (i, &v) in per_metre.iter().enumerate() {
            if !(v.is_finite() && v >= 0.0) {
                return Err(FitError::NegativeValue {
                    quantity: quantity.into(),
                    index: i,
                    x: x[i],
                    value: v,
                });
            }
        }
        let lumped = consistent_nodal(x, per_metre);
        Ok(SectionalDistribution {
            x: x.to_vec(),
            per_metre: per_metre.to_vec(),
            lumped,
        })
    }

    /// Global moments of the piecewise-linear per-metre distribution (exact integrals).
    pub fn moments(&self) -> HeaveMoments {
        let st = Stations {
            x: &self.x,
            mid: 0.0,
            half: 1.0,
        };
        moments_of(&st.continuous_weights(), &self.per_metre)
    }

    /// Global moments of the lumped point values.
    pub fn lumped_moments(&self) -> HeaveMoments {
        let st = Stations {
            x: &self.x,
            mid: 0.0,
            half: 1.0,
        };
        moments_of(&st.lumped_weights(), &self.lumped)
    }

    /// Per-metre value at x (linear between stations, 0 outside the hull).
    pub fn value_at(&self, x: f64) -> f64 {
        let n = self.x.len();
        if n == 0 || x < self.x[0] || x > self.x[n - 1] {
            return 0.0;
        }
        let i = self.x.partition_point(|&s| s <= x).clamp(1, n - 1);
        let (xa, xb) = (self.x[i - 1], self.x[i]);
        let s = (x - xa) / (xb - xa);
        self.per_metre[i - 1] * (1.0 - s) + self.per_metre[i] * s
    }
}

/// Result of fitting (or matching) one quantity.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SectionalFit {
    pub distribution: SectionalDistribution,
    /// The shape of step 1; `None` for a user-supplied distribution that was only matched.
    pub shape: Option<SkewGeneralisedNormal>,
    /// Tilt coefficients (c0, c1, c2) of the exact step for the per-metre values.
    pub tilt: [f64; 3],
    pub target: HeaveMoments,
    /// Moment residuals of the shape alone (scaled to the target A33) — how far the family is from the target
    /// before the exact step.
    pub shape_residuals: MomentResiduals,
    /// Residuals of the per-metre (piecewise-linear) distribution.
    pub residuals: MomentResiduals,
    /// Residuals of the lumped nodal values.
    pub lumped_residuals: MomentResiduals,
    pub shape_iterations: u64,
    pub newton_iterations: usize,
}

/// Checks that some positive measure on [x_min, x_max] has the target moments (mean inside, positive variance
/// below the Bhatia-Davis bound) and returns (mean, variance).
fn feasibility(quantity: &str, st: &Stations, t: &HeaveMoments) -> Result<(f64, f64), FitError> {
    t.check(quantity)?;
    let (x_min, x_max) = (st.x[0], st.x[st.x.len() - 1]);
    let err = |reason: String| FitError::Infeasible {
        quantity: quantity.into(),
        reason,
        x_min,
        x_max,
        m33: t.m33,
        m35: t.m35,
        m55: t.m55,
    };
    if t.m33 <= 0.0 {
        return Err(err("the 33 coefficient must be > 0".into()));
    }
    let mean = -t.m35 / t.m33;
    let var = t.m55 / t.m33 - mean * mean;
    if !(mean > x_min && mean < x_max) {
        return Err(err(format!(
            "centroid -M35/M33 = {mean} m lies outside the hull"
        )));
    }
    if var <= 0.0 {
        return Err(err(format!(
            "M55/M33 - centroid^2 = {var} m^2 must be > 0 (Cauchy-Schwarz)"
        )));
    }
    let bound = (x_max - mean) * (mean - x_min);
    if var >= bound {
        return Err(err(format!(
            "radius of gyration^2 {var} m^2 exceeds the bound {bound} m^2 for this hull span"
        )));
    }
    Ok((mean, var))
}

/// Exponential tilt: finds c with sum_i W[k][i] p_i exp(c0 + c1 xi_i + c2 xi_i^2) = target_k (k = 0, 1, 2,
/// weights and targets in the scaled coordinate xi) by damped Newton on the residual scaled by target_0.
fn tilt(
    quantity: &str,
    w: &[Vec<f64>; 3],
    xi: &[f64],
    base: &[f64],
    target: [f64; 3],
    opts: &FitOptions,
) -> Result<([f64; 3], Vec<f64>, usize), FitError> {
    let n = base.len();
    let scale = target[0];
    let eval = |c: &[f64; 3]| -> (Vec<f64>, [f64; 3]) {
        let a: Vec<f64> = (0..n)
            .map(|i| base[i] * (c[0] + c[1] * xi[i] + c[2] * xi[i] * xi[i]).exp())
            .collect();
        let mut r = [0.0; 3];
        for k in 0..3 {
            r[k] = (w[k].iter().zip(&a).map(|(p, q)| p * q).sum::<f64>() - target[k]) / scale;
        }
        (a, r)
    };
    // NaN counts as infinitely bad (f64::max would drop it)
    let norm = |r: &[f64; 3]| {
        r.iter()
            .map(|v| if v.is_nan() { f64::INFINITY } else { v.abs() })
            .fold(0.0, f64::max)
    };
    // start with c0 that matches the 33 moment
    let m0: f64 = w[0].iter().zip(base).map(|(p, q)| p * q).sum();
    let mut c = [(target[0] / m0).ln(), 0.0, 0.0];
    let (mut a, mut r) = eval(&c);
    let mut step = 1.0;
    for it in 0..=opts.max_newton_iterations {
        if norm(&r) <= 0.25 * opts.tolerance {
            return Ok((c, a, it));
        }
        if it == opts.max_newton_iterations {
            break;
        }
        // Jacobian J[k][j] = sum_i W[k][i] a_i xi_i^j / scale
        let mut jac = nalgebra::Matrix3::<f64>::zeros();
        for k in 0..3 {
            for j in 0..3 {
                jac[(k, j)] = (0..n)
                    .map(|i| w[k][i] * a[i] * xi[i].powi(j as i32))
                    .sum::<f64>()
                    / scale;
            }
        }
        let rhs = nalgebra::Vector3::new(-r[0], -r[1], -r[2]);
        let dc = match jac.lu().solve(&rhs) {
            Some(d) => d,
            None => break,
        };
        step = 1.0;
        let r0 = norm(&r);
        loop {
            let trial = [
                c[0] + step * dc[0],
                c[1] + step * dc[1],
                c[2] + step * dc[2],
            ];
            let (at, rt) = eval(&trial);
            if norm(&rt) < r0 || step < 1e-10 {
                c = trial;
                a = at;
                r = rt;
                break;
            }
            step *= 0.5;
        }
        if !a.iter().all(|v| v.is_finite()) {
            break;
        }
    }
    Err(FitError::NotConverged {
        quantity: quantity.into(),
        residual: norm(&r),
        iterations: opts.max_newton_iterations,
        step,
    })
}

fn scaled_targets(st: &Stations, t: &HeaveMoments) -> [f64; 3] {
    let m0 = t.m33;
    let m1 = -t.m35;
    let m2 = t.m55;
    let (c, h) = (st.mid, st.half);
    [
        m0,
        (m1 - c * m0) / h,
        (m2 - 2.0 * c * m1 + c * c * m0) / (h * h),
    ]
}

fn scaled_weights(st: &Stations, w: &[Vec<f64>; 3]) -> [Vec<f64>; 3] {
    // int xi^k a = int ((x - c)/h)^k a, from the x-moment weights
    let (c, h) = (st.mid, st.half);
    let n = w[0].len();
    [
        w[0].clone(),
        (0..n).map(|i| (w[1][i] - c * w[0][i]) / h).collect(),
        (0..n)
            .map(|i| (w[2][i] - 2.0 * c * w[1][i] + c * c * w[0][i]) / (h * h))
            .collect(),
    ]
}

/// Matches a positive base distribution (per-metre values at the stations) to the target moments by the
/// exponential tilt, for both the per-metre and the lumped representation.
fn match_base(
    quantity: &str,
    st: &Stations,
    base: &[f64],
    target: &HeaveMoments,
    opts: &FitOptions,
) -> Result<
    (
        SectionalDistribution,
        [f64; 3],
        MomentResiduals,
        MomentResiduals,
        usize,
    ),
    FitError,
> {
    let xi: Vec<f64> = st.x.iter().map(|x| (x - st.mid) / st.half).collect();
    let ts = scaled_targets(st, target);
    let wc = st.continuous_weights();
    let (c, per_metre, it) = tilt(quantity, &scaled_weights(st, &wc), &xi, base, ts, opts)?;
    // lumped: start from the consistent nodal integrals of the matched per-metre distribution
    let nodal0 = consistent_nodal(st.x, &per_metre);
    let wl = st.lumped_weights();
    let (_, lumped, _) = tilt(quantity, &scaled_weights(st, &wl), &xi, &nodal0, ts, opts)?;
    let residuals = MomentResiduals::between(&moments_of(&wc, &per_metre), target);
    let lumped_residuals = MomentResiduals::between(&moments_of(&wl, &lumped), target);
    Ok((
        SectionalDistribution {
            x: st.x.to_vec(),
            per_metre,
            lumped,
        },
        c,
        residuals,
        lumped_residuals,
        it,
    ))
}

struct ShapeProblem<'a> {
    st: &'a Stations<'a>,
    w: &'a [Vec<f64>; 3],
    mean: f64,
    sd: f64,
    opts: FitOptions,
}

impl ShapeProblem<'_> {
    /// theta = [mu / H, ln(alpha / H), ln(beta - 1), lambda]
    fn shape(&self, th: &[f64]) -> SkewGeneralisedNormal {
        SkewGeneralisedNormal {
            mu: self.st.mid + th[0] * self.st.half,
            alpha: th[1].exp() * self.st.half,
            beta: 1.0 + th[2].exp(),
            lambda: th[3],
        }
    }

    /// Shape values at the stations plus the positivity floor (module documentation).
    fn values(&self, s: &SkewGeneralisedNormal) -> Vec<f64> {
        let v: Vec<f64> = self.st.x.iter().map(|&x| s.value(x)).collect();
        let peak = v.iter().cloned().fold(0.0, f64::max);
        if !(peak > 0.0 && peak.is_finite()) {
            return v;
        }
        // normalised to a unit peak: the moments only see ratios, and the tilt then starts near c0 = ln(A33)
        v.iter().map(|&a| a / peak + POSITIVITY_FLOOR).collect()
    }
}

impl CostFunction for ShapeProblem<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, th: &Self::Param) -> Result<f64, argmin::core::Error> {
        // keep the shape meaningful: mu on the hull, 0.01 H <= alpha <= 2 H, 1 < beta <= 1 + e^3, |lambda| <= 20
        if th.iter().any(|v| !v.is_finite())
            || th[0].abs() > 1.0
            || th[1] < (0.01f64).ln()
            || th[1] > (2.0f64).ln()
            || th[2].abs() > 3.0
            || th[3].abs() > 20.0
        {
            return Ok(1e30);
        }
        let s = self.shape(th);
        let v = self.values(&s);
        let m = moments_of(self.w, &v);
        if !(m.m33 > 0.0 && m.m33.is_finite()) {
            return Ok(1e30);
        }
        let mean = -m.m35 / m.m33;
        let var = (m.m55 / m.m33 - mean * mean).max(0.0);
        let h = self.st.half;
        let e1 = (mean - self.mean) / h;
        let e2 = (var.sqrt() - self.sd) / h;
        let rb = (s.beta / self.opts.beta_prior).ln();
        let rl = s.lambda / 4.0;
        Ok(e1 * e1 + e2 * e2 + self.opts.regularisation * (rb * rb + rl * rl))
    }
}

/// Fits a positive sectional distribution to the global moments `target` (one quantity at one frequency):
/// skew-generalised-normal shape, then the exact exponential tilt (module documentation).
///
/// `x`: station positions (m), increasing, the first and last at the hull ends, in the axes of the database
/// reference point. `quantity` only names the quantity in errors (e.g. "added mass").
pub fn fit_sectional(
    quantity: &str,
    x: &[f64],
    target: HeaveMoments,
    opts: &FitOptions,
) -> Result<SectionalFit, FitError> {
    let st = Stations::new(x)?;
    let (mean, var) = feasibility(quantity, &st, &target)?;
    let sd = var.sqrt();
    let w = st.continuous_weights();
    let problem = ShapeProblem {
        st: &st,
        w: &w,
        mean,
        sd,
        opts: *opts,
    };
    let h = st.half;
    // start: GN(beta = beta_prior) with the target mean and deviation; alpha = sd sqrt(G(1/b)/G(3/b)) is
    // 1.64 sd for b = 3 and within 25 % of that for 2 <= b <= 6 — close enough for a start.
    let b0 = opts.beta_prior.max(1.0 + 1e-3);
    let th0 = vec![
        (mean - st.mid) / h,
        (1.64 * sd / h).clamp(0.011, 1.9).ln(),
        (b0 - 1.0).ln().clamp(-2.9, 2.9),
        0.0,
    ];
    let mut simplex = vec![th0.clone()];
    for (j, d) in [0.05, 0.1, 0.3, 0.5].iter().enumerate() {
        let mut p = th0.clone();
        p[j] += d;
        simplex.push(p);
    }
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(1e-14)
        .map_err(|e| FitError::Optimiser {
            quantity: quantity.into(),
            reason: e.to_string(),
        })?;
    let res = Executor::new(problem, solver)
        .configure(|s| s.max_iters(opts.max_shape_iterations))
        .run()
        .map_err(|e| FitError::Optimiser {
            quantity: quantity.into(),
            reason: e.to_string(),
        })?;
    let shape_iterations = res.state().get_iter();
    let th = res.state().get_best_param().cloned().unwrap_or(th0);
    let problem = ShapeProblem {
        st: &st,
        w: &w,
        mean,
        sd,
        opts: *opts,
    };
    let shape = problem.shape(&th);
    let base = problem.values(&shape);
    // shape alone, scaled to the target 33 value
    let m = moments_of(&w, &base);
    let sc = target.m33 / m.m33;
    let shape_residuals = MomentResiduals::between(
        &HeaveMoments {
            m33: m.m33 * sc,
            m35: m.m35 * sc,
            m55: m.m55 * sc,
        },
        &target,
    );
    let (distribution, tilt, residuals, lumped_residuals, newton_iterations) =
        match_base(quantity, &st, &base, &target, opts)?;
    Ok(SectionalFit {
        distribution,
        shape: Some(shape),
        tilt,
        target,
        shape_residuals,
        residuals,
        lumped_residuals,
        shape_iterations,
        newton_iterations,
    })
}

/// Matches a user-supplied positive distribution (per-metre values at the stations, e.g. from strip theory)
/// to the global moments with the same exact step as [`fit_sectional`], keeping its shape as far as the
/// moments allow. Use [`SectionalDistribution::from_per_metre`] to take it unchanged instead.
pub fn match_supplied(
    quantity: &str,
    x: &[f64],
    per_metre: &[f64],
    target: HeaveMoments,
    opts: &FitOptions,
) -> Result<SectionalFit, FitError> {
    let supplied = SectionalDistribution::from_per_metre(quantity, x, per_metre)?;
    if let Some(i) = supplied.per_metre.iter().position(|&v| v <= 0.0) {
        return Err(FitError::NegativeValue {
            quantity: quantity.into(),
            index: i,
            x: x[i],
            value: per_metre[i],
        });
    }
    let st = Stations::new(x)?;
    feasibility(quantity, &st, &target)?;
    let w = st.continuous_weights();
    let m = moments_of(&w, per_metre);
    let sc = target.m33 / m.m33;
    let shape_residuals = MomentResiduals::between(
        &HeaveMoments {
            m33: m.m33 * sc,
            m35: m.m35 * sc,
            m55: m.m55 * sc,
        },
        &target,
    );
    let (distribution, tilt, residuals, lumped_residuals, newton_iterations) =
        match_base(quantity, &st, per_metre, &target, opts)?;
    Ok(SectionalFit {
        distribution,
        shape: None,
        tilt,
        target,
        shape_residuals,
        residuals,
        lumped_residuals,
        shape_iterations: 0,
        newton_iterations,
    })
}

/// Added mass, damping and hydrostatic distributions at one frequency.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HeaveDistributions {
    pub omega: f64,
    pub added_mass: SectionalFit,
    pub damping: SectionalFit,
    pub hydrostatic: SectionalFit,
}

/// Fits a33, b33 and c33 at one frequency from the global (33, 35, 55) coefficients.
pub fn fit_heave_distributions(
    x: &[f64],
    omega: f64,
    added_mass: HeaveMoments,
    damping: HeaveMoments,
    hydrostatic: HeaveMoments,
    opts: &FitOptions,
) -> Result<HeaveDistributions, FitError> {
    Ok(HeaveDistributions {
        omega,
        added_mass: fit_sectional("added mass", x, added_mass, opts)?,
        damping: fit_sectional("damping", x, damping, opts)?,
        hydrostatic: fit_sectional("hydrostatic stiffness", x, hydrostatic, opts)?,
    })
}

/// Convenience wrapper on a [`crate::HydroDatabase`]: added mass and damping interpolated at `omega`
/// (piecewise linear, no extrapolation; within 1e-6 of a tabulated frequency that one is used), hydrostatics from its C matrix; the (3,5)/(5,3) pairs are averaged.
/// `hydrostatic_per_metre`, when given (e.g. rho g b(x) from the station table), is matched to C instead of
/// fitting the family ([`match_supplied`]).
pub fn fit_from_database(
    db: &crate::HydroDatabase,
    x: &[f64],
    omega: f64,
    hydrostatic_per_metre: Option<&[f64]>,
    opts: &FitOptions,
) -> Result<DatabaseFits, FitError> {
    let dberr = |e: crate::HydroError| FitError::Database(e.to_string());
    if !(db.dofs[2] && db.dofs[4]) {
        return Err(FitError::Database(
            "the database has no heave and pitch radiation data".into(),
        ));
    }
    let omega = snap_to_table(&db.omega, omega);
    let interp = crate::database::Interpolation::default();
    let a = HeaveMoments::from_matrix6(&db.added_mass_at(omega, interp).map_err(dberr)?);
    let b = HeaveMoments::from_matrix6(&db.damping_at(omega, interp).map_err(dberr)?);
    let c = db
        .hydrostatic
        .as_ref()
        .map(HeaveMoments::from_matrix6)
        .ok_or_else(|| FitError::Database("the database has no hydrostatic stiffness".into()))?;
    let hydrostatic = match hydrostatic_per_metre {
        Some(v) => match_supplied("hydrostatic stiffness", x, v, c, opts),
        None => fit_sectional("hydrostatic stiffness", x, c, opts),
    };
    Ok(DatabaseFits {
        omega,
        added_mass: fit_sectional("added mass", x, a, opts),
        damping: fit_sectional("damping", x, b, opts),
        hydrostatic,
    })
}

/// The three fits of [`fit_from_database`]; each may fail on its own (e.g. a damping whose moments no positive
/// distribution on the stations can have at very low frequency), so each is a `Result`.
#[derive(Debug, Clone, PartialEq)]
pub struct DatabaseFits {
    pub omega: f64,
    pub added_mass: Result<SectionalFit, FitError>,
    pub damping: Result<SectionalFit, FitError>,
    pub hydrostatic: Result<SectionalFit, FitError>,
}

/// A frequency within 1e-6 relative of a tabulated one is taken as that one: WAMIT files carry periods with
/// a few significant digits, so "0.1 rad/s" read back from a period column is 0.1 (1 +- 1e-8), which would
/// otherwise fall a hair outside the table or interpolate needlessly.
pub fn snap_to_table(table: &[f64], omega: f64) -> f64 {
    table
        .iter()
        .cloned()
        .find(|w| (w - omega).abs() <= 1e-6 * w.abs())
        .unwrap_or(omega)
}
