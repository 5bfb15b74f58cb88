//! Newmark time integration (average acceleration, gamma = 1/2, beta = 1/4) with Newton iterations on the
//! nonlinear element forces, for dense small systems. Used to confirm HBM steady states by integrating
//! until the response is periodic.
//!
//! Friction contacts ([`FrictionElement`], the `*_friction` methods) carry their slip point from step to
//! step: each Newton iteration of a step applies [`crate::FrictionContact::step`] from the slip point of
//! the last converged step with its consistent tangent, and the converged step's slip point is kept.

use crate::elements::NonlinearElement;
use crate::error::{HbmError, NewtonFailure};
use crate::friction::{FrictionElement, FrictionLaw};
use crate::newton::dense_solve;
use faer::Mat;

/// M q'' + D q' + K q + sum_e W_e f_e(W_e^T q, W_e^T q') = f(t).
pub struct NewmarkSystem {
    pub mass: Mat<f64>,
    pub damping: Mat<f64>,
    pub stiffness: Mat<f64>,
    pub elements: Vec<NonlinearElement>,
}

/// Harmonic load f(t) = F0 + sum_k (Fc_k cos k w t + Fs_k sin k w t), per DOF.
#[derive(Debug, Clone)]
pub struct HarmonicLoad {
    pub omega: f64,
    pub mean: Vec<f64>,
    /// (k, cos amplitudes, sin amplitudes)
    pub harmonics: Vec<(usize, Vec<f64>, Vec<f64>)>,
}

impl HarmonicLoad {
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        out.copy_from_slice(&self.mean);
        for (k, c, s) in &self.harmonics {
            let a = *k as f64 * self.omega * t;
            let (sa, ca) = a.sin_cos();
            for i in 0..out.len() {
                out[i] += c[i] * ca + s[i] * sa;
            }
        }
    }
}

/// `on_step(t, q, q')` of [`NewmarkSystem::integrate_states`].
pub type StateObserver<'a> = dyn FnMut(f64, &[f64], &[f64]) + 'a;

/// Samples of the last integrated period and how periodic it was.
pub struct SteadyState {
    /// q[i][j] at t_j = t_start + j dt over the last period (j = 0..steps_per_period)
    pub q: Vec<Vec<f64>>,
    /// max_i |q_i(t_end) - q_i(t_end - T)| / max |q| over the last two periods
    pub periodicity_error: f64,
    pub periods: usize,
}

impl NewmarkSystem {
    fn n(&self) -> usize {
        self.mass.nrows()
    }

    #[allow(clippy::too_many_arguments)]
    fn nonlinear(
        &self,
        friction: &[FrictionElement],
        slip: &[f64],
        q: &[f64],
        v: &[f64],
        kt: &mut Mat<f64>,
        ct: &mut Mat<f64>,
        f: &mut [f64],
    ) {
        let n = self.n();
        f.iter_mut().for_each(|x| *x = 0.0);
        for i in 0..n {
            for j in 0..n {
                kt[(i, j)] = 0.0;
                ct[(i, j)] = 0.0;
            }
        }
        for el in &self.elements {
            let w = &el.direction;
            let g: f64 = (0..n).map(|i| w[i] * q[i]).sum();
            let gd: f64 = (0..n).map(|i| w[i] * v[i]).sum();
            let e = el.eval(g, gd);
            for i in 0..n {
                if w[i] == 0.0 {
                    continue;
                }
                f[i] += w[i] * e.force;
                for j in 0..n {
                    kt[(i, j)] += w[i] * w[j] * e.dfdg;
                    ct[(i, j)] += w[i] * w[j] * e.dfdgdot;
                }
            }
        }
        for (el, &s) in friction.iter().zip(slip) {
            let (wn, wt) = (&el.normal, &el.tangent);
            let ev = friction_eval(el, s, q, v);
            for i in 0..n {
                f[i] += wn[i] * ev.normal_force + wt[i] * ev.tangential_force;
                if wn[i] == 0.0 && wt[i] == 0.0 {
                    continue;
                }
                for j in 0..n {
                    kt[(i, j)] += wn[i] * wn[j] * ev.dfn_dgn
                        + wt[i] * (wn[j] * ev.dft_dgn + wt[j] * ev.dft_dgt);
                    ct[(i, j)] += wt[i] * wt[j] * ev.dft_dvt;
                }
            }
        }
    }

    /// Integrate `steps` steps of size `dt` from (q0, v0); `on_step(t, q)` sees every state.
    pub fn integrate(
        &self,
        load: &HarmonicLoad,
        q0: &[f64],
        v0: &[f64],
        dt: f64,
        steps: usize,
        on_step: &mut dyn FnMut(f64, &[f64]),
    ) -> Result<(Vec<f64>, Vec<f64>), HbmError> {
        self.integrate_states(load, q0, v0, dt, steps, &mut |t, q, _| on_step(t, q))
    }

    /// As [`NewmarkSystem::integrate`], with `on_step(t, q, q')` seeing the velocities too (for forces of
    /// velocity-dependent laws).
    pub fn integrate_states(
        &self,
        load: &HarmonicLoad,
        q0: &[f64],
        v0: &[f64],
        dt: f64,
        steps: usize,
        on_step: &mut StateObserver,
    ) -> Result<(Vec<f64>, Vec<f64>), HbmError> {
        self.integrate_friction(&[], &mut [], load, q0, v0, dt, steps, on_step)
    }

    /// As [`NewmarkSystem::integrate_states`] with the friction contacts `friction` in addition to the
    /// elements; `slip` holds their slip points (the initial ones on entry, the final ones on return).
    #[allow(clippy::too_many_arguments)]
    pub fn integrate_friction(
        &self,
        friction: &[FrictionElement],
        slip: &mut [f64],
        load: &HarmonicLoad,
        q0: &[f64],
        v0: &[f64],
        dt: f64,
        steps: usize,
        on_step: &mut StateObserver,
    ) -> Result<(Vec<f64>, Vec<f64>), HbmError> {
        let n = self.n();
        if slip.len() != friction.len() {
            return Err(HbmError::input(
                "slip",
                format!(
                    "has {} slip points for {} friction contacts",
                    slip.len(),
                    friction.len()
                ),
            ));
        }
        for (f, el) in friction.iter().enumerate() {
            el.validate(&format!("friction[{f}]"))?;
            for (name, w) in [("normal", &el.normal), ("tangent", &el.tangent)] {
                if w.len() != n {
                    return Err(HbmError::input(
                        format!("friction[{f}].{name}"),
                        format!("has {} entries, expected {n}", w.len()),
                    ));
                }
            }
        }
        for (name, a) in [("damping", &self.damping), ("stiffness", &self.stiffness)] {
            if a.nrows() != n || a.ncols() != n {
                return Err(HbmError::input(
                    name,
                    format!("is {}x{}, expected {n}x{n}", a.nrows(), a.ncols()),
                ));
            }
        }
        let (gamma, beta) = (0.5, 0.25);
        let mut q = q0.to_vec();
        let mut v = v0.to_vec();
        let mut kt = Mat::<f64>::zeros(n, n);
        let mut ct = Mat::<f64>::zeros(n, n);
        let mut fnl = vec![0.0; n];
        let mut fex = vec![0.0; n];
        // initial acceleration from the equation of motion
        load.eval(0.0, &mut fex);
        self.nonlinear(friction, slip, &q, &v, &mut kt, &mut ct, &mut fnl);
        let rhs: Vec<f64> = (0..n)
            .map(|i| {
                fex[i]
                    - fnl[i]
                    - (0..n)
                        .map(|j| self.damping[(i, j)] * v[j] + self.stiffness[(i, j)] * q[j])
                        .sum::<f64>()
            })
            .collect();
        let mut a = dense_solve(&self.mass, &rhs)
            .ok_or_else(|| HbmError::input("mass", "singular mass matrix"))?;
        let mut t = 0.0;
        on_step(t, &q, &v);
        for _ in 0..steps {
            t += dt;
            load.eval(t, &mut fex);
            let mut qn = q.clone();
            let mut converged = false;
            let mut last = (0.0, 0);
            for it in 0..50 {
                let an: Vec<f64> = (0..n)
                    .map(|i| {
                        (qn[i] - q[i]) / (beta * dt * dt)
                            - v[i] / (beta * dt)
                            - (0.5 / beta - 1.0) * a[i]
                    })
                    .collect();
                let vn: Vec<f64> = (0..n)
                    .map(|i| v[i] + dt * ((1.0 - gamma) * a[i] + gamma * an[i]))
                    .collect();
                self.nonlinear(friction, slip, &qn, &vn, &mut kt, &mut ct, &mut fnl);
                let mut r = vec![0.0; n];
                let mut scale = 0.0f64;
                for i in 0..n {
                    let mut s = fnl[i] - fex[i];
                    for j in 0..n {
                        s += self.mass[(i, j)] * an[j]
                            + self.damping[(i, j)] * vn[j]
                            + self.stiffness[(i, j)] * qn[j];
                    }
                    r[i] = -s;
                    scale = scale.max(fex[i].abs()).max(fnl[i].abs());
                }
                let rn = r.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                last = (rn, it);
                if rn <= 1e-11 * scale.max(1e-300) || (it > 0 && rn == 0.0) {
                    converged = true;
                    break;
                }
                let keff = Mat::<f64>::from_fn(n, n, |i, j| {
                    self.stiffness[(i, j)]
                        + kt[(i, j)]
                        + gamma / (beta * dt) * (self.damping[(i, j)] + ct[(i, j)])
                        + self.mass[(i, j)] / (beta * dt * dt)
                });
                let dq = dense_solve(&keff, &r).ok_or_else(|| {
                    HbmError::Linear(format!("singular Newmark matrix at t = {t}"))
                })?;
                let dn = dq.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                for i in 0..n {
                    qn[i] += dq[i];
                }
                let qn_max = qn.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                if dn <= 1e-14 * qn_max.max(1e-300) {
                    converged = true;
                    break;
                }
            }
            if !converged {
                return Err(HbmError::NotConverged {
                    omega: load.omega,
                    failure: NewtonFailure {
                        iterations: last.1,
                        residual_norm: last.0,
                        last_step_norm: 0.0,
                        last_damping: 1.0,
                        reason: format!("Newmark step at t = {t}"),
                    },
                });
            }
            let an: Vec<f64> = (0..n)
                .map(|i| {
                    (qn[i] - q[i]) / (beta * dt * dt)
                        - v[i] / (beta * dt)
                        - (0.5 / beta - 1.0) * a[i]
                })
                .collect();
            let vn: Vec<f64> = (0..n)
                .map(|i| v[i] + dt * ((1.0 - gamma) * a[i] + gamma * an[i]))
                .collect();
            // the converged step's slip points are the next step's history
            for (el, s) in friction.iter().zip(slip.iter_mut()) {
                *s = friction_eval(el, *s, &qn, &vn).slip_point;
            }
            q = qn;
            v = vn;
            a = an;
            on_step(t, &q, &v);
        }
        Ok((q, v))
    }

    /// Integrate `periods` periods of the load with `steps_per_period` steps each from rest (or q0) and
    /// return the last period.
    pub fn steady_state(
        &self,
        load: &HarmonicLoad,
        q0: &[f64],
        periods: usize,
        steps_per_period: usize,
    ) -> Result<SteadyState, HbmError> {
        self.steady_state_friction(&[], &mut [], load, q0, periods, steps_per_period)
    }

    /// As [`NewmarkSystem::steady_state`] with friction contacts and their slip points `slip` (initial
    /// on entry, final on return).
    pub fn steady_state_friction(
        &self,
        friction: &[FrictionElement],
        slip: &mut [f64],
        load: &HarmonicLoad,
        q0: &[f64],
        periods: usize,
        steps_per_period: usize,
    ) -> Result<SteadyState, HbmError> {
        let n = self.n();
        let period = 2.0 * std::f64::consts::PI / load.omega;
        let dt = period / steps_per_period as f64;
        let total = periods * steps_per_period;
        let mut hist: Vec<Vec<f64>> = Vec::with_capacity(2 * steps_per_period + 1);
        let keep_from = total.saturating_sub(2 * steps_per_period);
        let mut step = 0usize;
        self.integrate_friction(
            friction,
            slip,
            load,
            q0,
            &vec![0.0; n],
            dt,
            total,
            &mut |_, q, _| {
                if step >= keep_from {
                    hist.push(q.to_vec());
                }
                step += 1;
            },
        )?;
        let m = hist.len();
        let last: Vec<Vec<f64>> = hist[m - steps_per_period - 1..].to_vec();
        let prev: Vec<Vec<f64>> = hist[..=steps_per_period.min(m - 1)].to_vec();
        let qmax = last
            .iter()
            .flatten()
            .fold(0.0f64, |a, x| a.max(x.abs()))
            .max(1e-300);
        let mut err = 0.0f64;
        if prev.len() == last.len() {
            for (a, b) in last.iter().zip(prev.iter()) {
                for i in 0..n {
                    err = err.max((a[i] - b[i]).abs());
                }
            }
        }
        let q = (0..n)
            .map(|i| last.iter().map(|s| s[i]).collect())
            .collect();
        Ok(SteadyState {
            q,
            periodicity_error: err / qmax,
            periods,
        })
    }
}

/// A friction contact's forces at (q, q') from slip point `slip` with their derivatives.
struct FrictionEval {
    normal_force: f64,
    tangential_force: f64,
    slip_point: f64,
    dfn_dgn: f64,
    dft_dgn: f64,
    dft_dgt: f64,
    dft_dvt: f64,
}

fn friction_eval(el: &FrictionElement, slip: f64, q: &[f64], v: &[f64]) -> FrictionEval {
    let dot = |w: &[f64], x: &[f64]| -> f64 { w.iter().zip(x).map(|(a, b)| a * b).sum() };
    let (gn, gt) = (dot(&el.normal, q), dot(&el.tangent, q));
    let mut ev = match el.law {
        FrictionLaw::Coulomb => {
            let st = el.contact.step(slip, gn, gt);
            FrictionEval {
                normal_force: st.normal_force,
                tangential_force: st.tangential_force,
                slip_point: st.slip_point,
                dfn_dgn: st.dfn_dgn,
                dft_dgn: st.dft_dgn,
                dft_dgt: st.dft_dgt,
                dft_dvt: 0.0,
            }
        }
        FrictionLaw::Regularized { velocity_scale } => {
            let (f_n, f_t, a, b, c) =
                el.contact
                    .regularized(velocity_scale, gn, dot(&el.tangent, v));
            FrictionEval {
                normal_force: f_n,
                tangential_force: f_t,
                slip_point: gt,
                dfn_dgn: a,
                dft_dgn: b,
                dft_dgt: 0.0,
                dft_dvt: c,
            }
        }
    };
    // a normal force carried by another element enters only through the friction limit
    if !el.applies_normal_force {
        ev.normal_force = 0.0;
        ev.dfn_dgn = 0.0;
    }
    // the complement of a stick spring the linear part holds
    if el.stick_spring_in_linear_part {
        ev.tangential_force -= el.contact.tangential_stiffness * gt;
        ev.dft_dgt -= el.contact.tangential_stiffness;
    }
    ev
}
