#![allow(clippy::needless_range_loop)]
//! Independent reference for the stability verdicts: shooting. The periodic orbit of the dense system is
//! found by Newton on the period map from the HBM orbit's initial state, integrated by classical RK4 with
//! a fine fixed step together with its variational equations; the Floquet multipliers are the eigenvalues
//! of the monodromy matrix at the converged orbit (Peletan et al. 2013, "shooting + monodromy").
//! This shares no code with the harmonic balance (neither the AFT samples nor the reduced basis).
use shipcargo_hbm::StabilityMethod;
use shipcargo_hbm::*;

pub struct Dense {
    pub m: Vec<Vec<f64>>,
    pub d: Vec<Vec<f64>>,
    pub k: Vec<Vec<f64>>,
    pub elements: Vec<NonlinearElement>,
    /// cosine force amplitude of the fundamental per DOF
    pub fcos: Vec<f64>,
}

fn inv(a: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let n = a.len();
    let m = faer::Mat::<f64>::from_fn(n, n, |i, j| a[i][j]);
    let id = faer::Mat::<f64>::identity(n, n);
    use faer::linalg::solvers::Solve;
    let x = m.partial_piv_lu().solve(&id);
    (0..n)
        .map(|i| (0..n).map(|j| x[(i, j)]).collect())
        .collect()
}

impl Dense {
    fn n(&self) -> usize {
        self.m.len()
    }
    /// state derivative and, with `phi`, the variational right-hand side A(t, y) phi (2n x 2n row-major)
    fn rhs(
        &self,
        minv: &[Vec<f64>],
        omega: f64,
        t: f64,
        y: &[f64],
        phi: Option<&[f64]>,
        dy: &mut [f64],
        dphi: &mut [f64],
    ) {
        let n = self.n();
        let (q, v) = y.split_at(n);
        let mut f = vec![0.0; n];
        let mut kt = vec![vec![0.0; n]; n];
        let mut ct = vec![vec![0.0; n]; n];
        let c = (omega * t).cos();
        for i in 0..n {
            f[i] = self.fcos[i] * c;
            for j in 0..n {
                f[i] -= self.d[i][j] * v[j] + self.k[i][j] * q[j];
                kt[i][j] = self.k[i][j];
                ct[i][j] = self.d[i][j];
            }
        }
        for el in &self.elements {
            let w = &el.direction;
            let g: f64 = (0..n).map(|i| w[i] * q[i]).sum();
            let gd: f64 = (0..n).map(|i| w[i] * v[i]).sum();
            let e = el.eval(g, gd);
            for i in 0..n {
                f[i] -= w[i] * e.force;
                for j in 0..n {
                    kt[i][j] += w[i] * w[j] * e.dfdg;
                    ct[i][j] += w[i] * w[j] * e.dfdgdot;
                }
            }
        }
        for i in 0..n {
            dy[i] = v[i];
            dy[n + i] = (0..n).map(|j| minv[i][j] * f[j]).sum();
        }
        if let Some(p) = phi {
            let s = 2 * n;
            // A = [[0, I], [-Minv Kt, -Minv Ct]]
            let mk: Vec<Vec<f64>> = (0..n)
                .map(|i| {
                    (0..n)
                        .map(|j| (0..n).map(|l| minv[i][l] * kt[l][j]).sum())
                        .collect()
                })
                .collect();
            let mc: Vec<Vec<f64>> = (0..n)
                .map(|i| {
                    (0..n)
                        .map(|j| (0..n).map(|l| minv[i][l] * ct[l][j]).sum())
                        .collect()
                })
                .collect();
            for col in 0..s {
                for i in 0..n {
                    dphi[i * s + col] = p[(n + i) * s + col];
                    let mut a = 0.0;
                    for j in 0..n {
                        a -= mk[i][j] * p[j * s + col] + mc[i][j] * p[(n + j) * s + col];
                    }
                    dphi[(n + i) * s + col] = a;
                }
            }
        }
    }

    /// Integrate one period with RK4 (`steps` steps) from y0, with the variational equations.
    pub fn period_map(&self, omega: f64, y0: &[f64], steps: usize) -> (Vec<f64>, Vec<f64>) {
        let n = self.n();
        let s = 2 * n;
        let minv = inv(&self.m);
        let h = 2.0 * std::f64::consts::PI / omega / steps as f64;
        let mut y = y0.to_vec();
        let mut p = vec![0.0; s * s];
        for i in 0..s {
            p[i * s + i] = 1.0;
        }
        let mut ky = vec![vec![0.0; s]; 4];
        let mut kp = vec![vec![0.0; s * s]; 4];
        for st in 0..steps {
            let t = st as f64 * h;
            for stage in 0..4 {
                let (c, prev) = match stage {
                    0 => (0.0, None),
                    1 => (0.5, Some(0)),
                    2 => (0.5, Some(1)),
                    _ => (1.0, Some(2)),
                };
                let (yt, pt): (Vec<f64>, Vec<f64>) = match prev {
                    None => (y.clone(), p.clone()),
                    Some(q) => (
                        (0..s).map(|i| y[i] + c * h * ky[q][i]).collect(),
                        (0..s * s).map(|i| p[i] + c * h * kp[q][i]).collect(),
                    ),
                };
                let (mut dy, mut dp) = (vec![0.0; s], vec![0.0; s * s]);
                self.rhs(&minv, omega, t + c * h, &yt, Some(&pt), &mut dy, &mut dp);
                ky[stage] = dy;
                kp[stage] = dp;
            }
            for i in 0..s {
                y[i] += h / 6.0 * (ky[0][i] + 2.0 * ky[1][i] + 2.0 * ky[2][i] + ky[3][i]);
            }
            for i in 0..s * s {
                p[i] += h / 6.0 * (kp[0][i] + 2.0 * kp[1][i] + 2.0 * kp[2][i] + kp[3][i]);
            }
        }
        (y, p)
    }

    /// Shooting from y0: Newton on P(y) - y = 0; returns the orbit's initial state, the multipliers and
    /// the final shooting residual.
    pub fn shoot(&self, omega: f64, y0: &[f64], steps: usize) -> (Vec<f64>, Vec<Complex64>, f64) {
        let s = 2 * self.n();
        let mut y = y0.to_vec();
        let mut res = f64::INFINITY;
        let mut phi = vec![0.0; s * s];
        for _ in 0..20 {
            let (yt, p) = self.period_map(omega, &y, steps);
            phi = p;
            let r: Vec<f64> = (0..s).map(|i| yt[i] - y[i]).collect();
            res = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if res < 1e-11 {
                break;
            }
            let a = faer::Mat::<f64>::from_fn(s, s, |i, j| {
                phi[i * s + j] - if i == j { 1.0 } else { 0.0 }
            });
            let b = faer::Mat::<f64>::from_fn(s, 1, |i, _| -r[i]);
            use faer::linalg::solvers::Solve;
            let dy = a.partial_piv_lu().solve(&b);
            for i in 0..s {
                y[i] += dy[(i, 0)];
            }
        }
        let mono = faer::Mat::<f64>::from_fn(s, s, |i, j| phi[i * s + j]);
        (y, mono.eigenvalues().unwrap(), res)
    }
}

pub fn dense_of(spec: &SystemSpec) -> Dense {
    let n = spec.n_dof();
    Dense {
        m: spec.system.mass.clone(),
        d: spec.system.damping.clone().unwrap_or(vec![vec![0.0; n]; n]),
        k: spec.system.stiffness.clone(),
        elements: spec.elements(),
        fcos: spec.excitation.cos.clone().unwrap(),
    }
}

/// Initial state (q, q') at t = 0 of harmonic-major coefficients.
pub fn state0(n: usize, h: usize, omega: f64, coef: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; 2 * n];
    for i in 0..n {
        y[i] = coef[i];
        for k in 1..=h {
            y[i] += coef[(2 * k - 1) * n + i];
            y[n + i] += k as f64 * omega * coef[2 * k * n + i];
        }
    }
    y
}
