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
    /// State derivative and the variational right-hand side A(t, y) phi (2n x 2n row-major).
    fn rhs(
        &self,
        minv: &[Vec<f64>],
        omega: f64,
        t: f64,
        y: &[f64],
        phi: &[f64],
    ) -> (Vec<f64>, Vec<f64>) {
        let n = self.n();
        let mut dy = vec![0.0; 2 * n];
        let mut dphi = vec![0.0; 4 * n * n];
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
        {
            let p = phi;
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
        (dy, dphi)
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
                let (dy, dp) = self.rhs(&minv, omega, t + c * h, &yt, &pt);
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

/// Fast Hill verdicts against shooting at every 8th point of a branch; returns (compared, agreeing, clear
/// disagreements) where "clear" means the shooting multiplier is more than 5 % from the unit circle, and
/// the frequencies of the disagreements.
fn compare_with_shooting(name: &str) -> (usize, usize, usize, Vec<f64>) {
    let path = format!("{}/../../data/examples/{name}", env!("CARGO_MANIFEST_DIR"));
    let mut spec = SystemSpec::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    // The compared points (every 8th) are those of the plane corrector's branch. On these exact-penalty
    // branches the sampling of the bent peak depends on the step history that leads into it, which the
    // fixed-parameter steps of `auto` in the contact-free part change; the verdicts of the `auto` branch
    // are checked against a fine branch in tests/corrector.rs.
    spec.continuation.as_mut().unwrap().corrector = Corrector::Plane;
    let b = spec.run(&mut |_| true).unwrap();
    assert_eq!(
        b.continuation.stability_method,
        StabilityMethod::ShiftInvert
    );
    let dense = dense_of(&spec);
    let (n, h) = (spec.n_dof(), b.hbm.harmonics);
    let (mut compared, mut agree, mut clear_bad) = (0, 0, 0);
    let mut bad = Vec::new();
    for p in b.points.iter().step_by(8) {
        let y0 = state0(n, h, p.omega, &p.coefficients);
        let (_, mu, res) = dense.shoot(p.omega, &y0, 20000);
        assert!(res < 1e-9, "shooting did not converge at {}", p.omega);
        let mmax = mu.iter().fold(0.0f64, |m, z| m.max(z.norm()));
        let shoot_stable = mmax < 1.0;
        compared += 1;
        if Some(shoot_stable) == p.stable {
            agree += 1;
        } else {
            println!(
                "{name}: omega {:.5} HBM/Hill {:?}, shooting max |mu| {mmax:.4}",
                p.omega, p.stable
            );
            if (mmax.ln()).abs() > 0.05 {
                clear_bad += 1;
            }
            bad.push(p.omega);
        }
    }
    println!("{name}: {agree} of {compared} verdicts agree with shooting, {clear_bad} clear disagreements");
    (compared, agree, clear_bad, bad)
}

#[test]
fn verdicts_agree_with_shooting_on_the_contact_example() {
    // Outside the bent peak every verdict agrees. On the peak (1.22 < omega < 1.27) the AFT-sampled exact
    // penalty makes the discretised branch piecewise smooth and Hill's verdict toggles at its kinks
    // (docs/hbm.md, "Folds on contact branches"): there 4 of the compared points disagree (dense Hill gives
    // the same exponents to 1e-13, tests/stability_fast.rs).
    let (compared, agree, _, bad) = compare_with_shooting("hbm-2dof-unilateral-contact.toml");
    assert!(compared >= 35);
    assert!(bad.iter().all(|&w| w > 1.22 && w < 1.27), "{bad:?}");
    assert!(agree + 5 >= compared, "{agree} of {compared}");
    println!(
        "VALIDATION|hbm|Hill stability verdicts along the 2-DOF contact branch|shooting (Floquet multipliers of the time-integrated monodromy matrix)|{agree} of {compared} agree (the rest on the bent peak, 1.22-1.27 rad/s)|all but 5|hbm/tests/shooting.rs::verdicts_agree_with_shooting_on_the_contact_example"
    );
}

#[test]
fn verdicts_against_shooting_on_the_nlvib_example() {
    // H = 21 leaves this orbit ~2 % from the exact one in velocity (shooting from the HBM state moves it
    // that far), so Hill's verdict is that of the truncated harmonic balance; count how often it agrees.
    let (compared, agree, _, _) = compare_with_shooting("hbm-2dof-nlvib-unilateral.toml");
    assert!(compared >= 20);
    assert!(agree * 10 >= compared * 8, "{agree} of {compared}");
}
