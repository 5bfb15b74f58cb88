//! Per-metre distributions along the hull (added mass a(x), damping b(x), hydrostatic stiffness c(x), mass,
//! sectional wave force) in the axes of the hydrodynamic database (x forward from its reference point).
//!
//! A distribution is a list of segments, each linear between its end values: a station table gives
//! consecutive segments that share their end values (continuous, piecewise linear), a strip table gives
//! constant segments. The hull mesh has a node at every segment end, so on every element the distribution
//! is linear and its consistent foundation matrix is exact (shipcargo-beam `foundation_matrix`).

use crate::error::{Result, VesselError};
use shipcargo_hydro::fit::HeaveMoments;

/// One stretch [x0, x1] with value v0 at x0 and v1 at x1, linear in between.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    pub x0: f64,
    pub x1: f64,
    pub v0: f64,
    pub v1: f64,
    /// A strip value (constant over the segment): a moment-matching tilt scales it as a whole.
    pub constant: bool,
}

impl Segment {
    fn mid(&self) -> f64 {
        0.5 * (self.x0 + self.x1)
    }
}

/// A distribution per metre; zero outside its segments.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Distribution {
    pub segments: Vec<Segment>,
}

/// How a moment-matching tilt ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TiltReport {
    pub iterations: usize,
    /// Largest relative moment residual after the tilt.
    pub residual: f64,
    /// Largest relative moment residual of the untilted distribution, scaled to the target's 33 value.
    pub shape_residual: f64,
}

impl Distribution {
    /// Piecewise linear through (x_i, v_i) (x ascending).
    pub fn linear(x: &[f64], v: &[f64]) -> Self {
        let segments = x
            .windows(2)
            .zip(v.windows(2))
            .map(|(x, v)| Segment {
                x0: x[0],
                x1: x[1],
                v0: v[0],
                v1: v[1],
                constant: false,
            })
            .collect();
        Distribution { segments }
    }

    /// Constant v_i on [from_i, to_i].
    pub fn strips(from: &[f64], to: &[f64], v: &[f64]) -> Self {
        let segments = from
            .iter()
            .zip(to)
            .zip(v)
            .map(|((&x0, &x1), &v)| Segment {
                x0,
                x1,
                v0: v,
                v1: v,
                constant: true,
            })
            .collect();
        Distribution { segments }
    }

    /// The same segments with other end values (`f(segment) -> (v0, v1)`).
    pub fn map_values(&self, f: impl Fn(&Segment) -> (f64, f64)) -> Self {
        Distribution {
            segments: self
                .segments
                .iter()
                .map(|s| {
                    let (v0, v1) = f(s);
                    Segment { v0, v1, ..*s }
                })
                .collect(),
        }
    }

    pub fn scaled(&self, factor: f64) -> Self {
        self.map_values(|s| (factor * s.v0, factor * s.v1))
    }

    /// Segment ends, ascending, duplicates removed: the hull mesh needs a node at each.
    pub fn breakpoints(&self) -> Vec<f64> {
        let mut x: Vec<f64> = self.segments.iter().flat_map(|s| [s.x0, s.x1]).collect();
        x.sort_by(f64::total_cmp);
        x.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * b.abs().max(1.0));
        x
    }

    /// Value at x (a point on a segment boundary takes the segment that starts there).
    pub fn value_at(&self, x: f64) -> f64 {
        self.segments
            .iter()
            .rev()
            .find(|s| x >= s.x0 && x <= s.x1)
            .map_or(0.0, |s| {
                let l = s.x1 - s.x0;
                if l <= 0.0 {
                    s.v0
                } else {
                    s.v0 + (s.v1 - s.v0) * (x - s.x0) / l
                }
            })
    }

    /// End values on [xa, xb], an interval inside one segment (a mesh element): the segment containing its
    /// midpoint, evaluated at both ends; (0, 0) outside every segment.
    pub fn on_interval(&self, xa: f64, xb: f64) -> (f64, f64) {
        let xm = 0.5 * (xa + xb);
        match self.segments.iter().find(|s| xm >= s.x0 && xm <= s.x1) {
            None => (0.0, 0.0),
            Some(s) => {
                let l = s.x1 - s.x0;
                let at = |x: f64| s.v0 + (s.v1 - s.v0) * (x - s.x0) / l;
                (at(xa), at(xb))
            }
        }
    }

    /// (weight, evaluation point, value index) terms of the raw moments int x^j v dx, j = 0, 1, 2, exact for
    /// the piecewise-linear function (Simpson's rule is exact up to cubics).
    fn terms(&self) -> Vec<([f64; 3], f64, usize, bool)> {
        let mut out = Vec::with_capacity(2 * self.segments.len());
        for (i, s) in self.segments.iter().enumerate() {
            let l = s.x1 - s.x0;
            let xm = s.mid();
            let pw = |x: f64| [1.0, x, x * x];
            let (p0, pm, p1) = (pw(s.x0), pw(xm), pw(s.x1));
            if s.constant {
                let w = std::array::from_fn(|j| l / 6.0 * (p0[j] + 4.0 * pm[j] + p1[j]));
                out.push((w, xm, i, true));
            } else {
                let w0 = std::array::from_fn(|j| l / 6.0 * (p0[j] + 2.0 * pm[j]));
                let w1 = std::array::from_fn(|j| l / 6.0 * (2.0 * pm[j] + p1[j]));
                out.push((w0, s.x0, i, false));
                out.push((w1, s.x1, i, true));
            }
        }
        out
    }

    /// int v, int x v, int x^2 v.
    pub fn raw_moments(&self) -> [f64; 3] {
        let mut m = [0.0; 3];
        for (w, _, i, second) in self.terms() {
            let s = &self.segments[i];
            let v = if second { s.v1 } else { s.v0 };
            for j in 0..3 {
                m[j] += w[j] * v;
            }
        }
        m
    }

    /// The database-convention moments: m33 = int v, m35 = -int x v (pitch bow down), m55 = int x^2 v.
    pub fn heave_moments(&self) -> HeaveMoments {
        let m = self.raw_moments();
        HeaveMoments::new(m[0], -m[1], m[2])
    }

    /// The distribution multiplied by exp(c0 + c1 xi + c2 xi^2) (xi = (x - centre) / half-span) with c found
    /// by Newton so that its three moments equal `target` (the minimum-relative-entropy change of shape;
    /// the same tilt as the hydro crate's `match_supplied`, here on segments so that strip tables keep their
    /// strips). Values must be >= 0 with a positive integral.
    pub fn tilted_to(&self, quantity: &str, target: HeaveMoments) -> Result<(Self, TiltReport)> {
        let bad = |m: String| VesselError::input(quantity.to_string(), m);
        if self.segments.is_empty() {
            return Err(bad("empty distribution".into()));
        }
        if self
            .segments
            .iter()
            .any(|s| !(s.v0 >= 0.0 && s.v1 >= 0.0 && s.v0.is_finite() && s.v1.is_finite()))
        {
            return Err(bad(
                "a moment-matched distribution must be non-negative everywhere".into(),
            ));
        }
        let t = [target.m33, -target.m35, target.m55];
        if !(t[0] > 0.0 && t[2] > 0.0 && t.iter().all(|v| v.is_finite())) {
            return Err(bad(format!(
                "target moments ({:e}, {:e}, {:e}) cannot be met by a positive distribution",
                target.m33, target.m35, target.m55
            )));
        }
        let scale = [t[0].abs(), (t[0] * t[2]).abs().sqrt(), t[2].abs()];
        let bp = self.breakpoints();
        let (lo, hi) = (bp[0], bp[bp.len() - 1]);
        let (centre, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        let terms = self.terms();
        let base: Vec<f64> = terms
            .iter()
            .map(|&(_, _, i, second)| {
                let s = &self.segments[i];
                if second {
                    s.v1
                } else {
                    s.v0
                }
            })
            .collect();
        let moments = |c: &[f64; 3]| -> ([f64; 3], [[f64; 3]; 3]) {
            let mut m = [0.0; 3];
            let mut jac = [[0.0; 3]; 3];
            for (k, &(w, x, _, _)) in terms.iter().enumerate() {
                let xi = (x - centre) / half;
                let v = base[k] * (c[0] + c[1] * xi + c[2] * xi * xi).exp();
                for j in 0..3 {
                    m[j] += w[j] * v;
                    jac[j][0] += w[j] * v;
                    jac[j][1] += w[j] * v * xi;
                    jac[j][2] += w[j] * v * xi * xi;
                }
            }
            (m, jac)
        };
        let resid =
            |m: &[f64; 3]| -> [f64; 3] { std::array::from_fn(|j| (m[j] - t[j]) / scale[j]) };
        let norm = |r: &[f64; 3]| r.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let m0 = moments(&[0.0; 3]).0;
        if !(m0[0] > 0.0) {
            return Err(bad("the distribution integrates to zero".into()));
        }
        let mut c = [(t[0] / m0[0]).ln(), 0.0, 0.0];
        let (ms, _) = moments(&c);
        let shape_residual = norm(&resid(&ms));
        let mut r = resid(&ms);
        let mut iterations = 0;
        while norm(&r) > 1e-13 && iterations < 100 {
            iterations += 1;
            let (_, jac) = moments(&c);
            let a = nalgebra::Matrix3::from_fn(|i, j| jac[i][j] / scale[i]);
            let rhs = nalgebra::Vector3::new(-r[0], -r[1], -r[2]);
            let Some(step) = a.lu().solve(&rhs) else {
                break;
            };
            // Backtracking keeps the tilt from overshooting into huge exponents.
            let mut lam = 1.0;
            let current = norm(&r);
            loop {
                let trial = [
                    c[0] + lam * step[0],
                    c[1] + lam * step[1],
                    c[2] + lam * step[2],
                ];
                let rt = resid(&moments(&trial).0);
                if norm(&rt) < current || lam < 1e-6 {
                    c = trial;
                    r = rt;
                    break;
                }
                lam *= 0.5;
            }
        }
        let residual = norm(&r);
        if !(residual <= 1e-9) {
            return Err(VesselError::solve(
                format!("{quantity}: moment matching"),
                format!(
                    "did not converge: relative residual {residual:.2e} after {iterations} Newton steps \
                     (the target may be more concentrated than the segments allow)"
                ),
            ));
        }
        let tilt = |x: f64| {
            let xi = (x - centre) / half;
            (c[0] + c[1] * xi + c[2] * xi * xi).exp()
        };
        let out = self.map_values(|s| {
            if s.constant {
                let f = tilt(s.mid());
                (s.v0 * f, s.v1 * f)
            } else {
                (s.v0 * tilt(s.x0), s.v1 * tilt(s.x1))
            }
        });
        Ok((
            out,
            TiltReport {
                iterations,
                residual,
                shape_residual,
            },
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moments_of_linear_and_strip_distributions_are_exact() {
        // v = 2 + x on [-1, 3]: int v = 16, int x v = 2*4 + 28/3 ... computed by hand
        let d = Distribution::linear(&[-1.0, 1.0, 3.0], &[1.0, 3.0, 5.0]);
        let m = d.raw_moments();
        // int_{-1}^{3} (2 + x) dx = 8 + 4 = 12; int x(2+x) = 8 + 28/3; int x^2 (2+x) = 56/3 + 20
        assert!((m[0] - 12.0).abs() < 1e-12);
        assert!((m[1] - (8.0 + 28.0 / 3.0)).abs() < 1e-12);
        assert!((m[2] - (56.0 / 3.0 + 20.0)).abs() < 1e-12);
        let s = Distribution::strips(&[0.0, 1.0], &[1.0, 3.0], &[2.0, 1.0]);
        let m = s.raw_moments();
        assert!((m[0] - 4.0).abs() < 1e-12);
        assert!((m[1] - (1.0 + 4.0)).abs() < 1e-12);
        assert!((m[2] - (2.0 / 3.0 + 26.0 / 3.0)).abs() < 1e-12);
    }

    #[test]
    fn tilt_meets_target_moments_on_strips_and_lines() {
        // mean 0.2 m, variance 5.96 m^2: feasible for both (a hat on [-5, 5] has 25/6)
        let target = HeaveMoments::new(10.0, -2.0, 60.0);
        for d in [
            Distribution::linear(&[-5.0, 0.0, 5.0], &[1.0, 2.0, 1.0]),
            Distribution::strips(&[-5.0, -2.0, 2.0], &[-2.0, 2.0, 5.0], &[1.0, 2.0, 1.5]),
        ] {
            let (t, rep) = d.tilted_to("test", target).unwrap();
            let m = t.heave_moments();
            assert!((m.m33 - 10.0).abs() < 1e-10, "{m:?}");
            assert!((m.m35 + 2.0).abs() < 1e-10, "{m:?}");
            assert!((m.m55 - 60.0).abs() < 1e-10, "{m:?}");
            assert!(rep.residual < 1e-12);
        }
    }
}
