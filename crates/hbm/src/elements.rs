//! Nonlinear element laws f(g, gdot) acting on a relative coordinate g = W^T q (+ imposed base motion).
//!
//! Sign convention: the element adds the nodal force W f to the left-hand side of
//! M q'' + D q' + K q + W f(g, g') = f_ex, like a spring. Choose W so that g grows when the two bodies
//! approach each other; then for the unilateral laws f >= 0 is the compressive contact force (the
//! project's convention: saddle force positive in compression) and contact exists while g > gap
//! (detachment = g < gap, the opening being gap - g). A negative gap is an initial interference (preload).
//! Every law is evaluated on u = g - gap, so `gap` shifts the cubic and polynomial springs as well.

use serde::{Deserialize, Serialize};

/// Smooth approximations of k max(u, 0); `parameter` p [1/m] sets the transition width 1/p.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Regularization {
    /// f = k u (1 + tanh(p u)) / 2. Smooth with a smooth derivative; allows a slight tensile force for a
    /// small negative u, the behaviour the thesis describes for its regularised saddle curve (fig. 5.2,
    /// 6.14, regularisation parameter 1000). The thesis does not print its formula; this is the form used here.
    #[default]
    Tanh,
    /// f = (k/p) ln(1 + e^{p u}) (softplus): never tensile, but a small compressive force at u <= 0.
    Softplus,
    /// f = k (u + sqrt(u^2 + 1/p^2)) / 2 (hyperbolic): never tensile, force k/(2p) at u = 0.
    Hyperbolic,
}

/// Force law of one element. All forces along W, u = g - gap, v = g'.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Law {
    /// Exact piecewise-linear penalty f = k max(u, 0) (derivative k H(u), H(0) = 0).
    Unilateral { stiffness: f64 },
    /// Smooth unilateral spring, see [`Regularization`].
    RegularizedUnilateral {
        stiffness: f64,
        form: Regularization,
        parameter: f64,
    },
    /// f = k u^3 (NLvib `cubicSpring` with u = w^T q).
    Cubic { stiffness: f64 },
    /// f = sum_j c_j u^(j+1): `coefficients[0]` is the linear stiffness, `[1]` quadratic, ...
    Polynomial { coefficients: Vec<f64> },
    /// Regularised Coulomb friction f = F tanh(v / v_s) (velocity dependent).
    TanhFriction {
        friction_force: f64,
        velocity_scale: f64,
    },
}

/// Value and partial derivatives of an element force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceEval {
    pub force: f64,
    pub dfdg: f64,
    pub dfdgdot: f64,
}

impl Law {
    /// Force and derivatives at relative displacement `u` (= g - gap) and velocity `v`.
    pub fn eval(&self, u: f64, v: f64) -> ForceEval {
        match self {
            Law::Unilateral { stiffness } => {
                if u > 0.0 {
                    ForceEval {
                        force: stiffness * u,
                        dfdg: *stiffness,
                        dfdgdot: 0.0,
                    }
                } else {
                    ForceEval {
                        force: 0.0,
                        dfdg: 0.0,
                        dfdgdot: 0.0,
                    }
                }
            }
            Law::RegularizedUnilateral {
                stiffness: k,
                form,
                parameter: p,
            } => {
                let (f, df) = match form {
                    Regularization::Tanh => {
                        let t = (p * u).tanh();
                        (
                            0.5 * k * u * (1.0 + t),
                            0.5 * k * ((1.0 + t) + u * p * (1.0 - t * t)),
                        )
                    }
                    Regularization::Softplus => {
                        let x = p * u;
                        // ln(1+e^x) = max(x,0) + ln(1+e^{-|x|}) avoids overflow.
                        let sp = x.max(0.0) + (-x.abs()).exp().ln_1p();
                        let sig = if x >= 0.0 {
                            1.0 / (1.0 + (-x).exp())
                        } else {
                            x.exp() / (1.0 + x.exp())
                        };
                        (k / p * sp, k * sig)
                    }
                    Regularization::Hyperbolic => {
                        let r = (u * u + 1.0 / (p * p)).sqrt();
                        (0.5 * k * (u + r), 0.5 * k * (1.0 + u / r))
                    }
                };
                ForceEval {
                    force: f,
                    dfdg: df,
                    dfdgdot: 0.0,
                }
            }
            Law::Cubic { stiffness } => ForceEval {
                force: stiffness * u * u * u,
                dfdg: 3.0 * stiffness * u * u,
                dfdgdot: 0.0,
            },
            Law::Polynomial { coefficients } => {
                // Horner for f = u * (c0 + u (c1 + u c2 ...)) and its derivative.
                let mut p = 0.0;
                let mut dp = 0.0;
                for c in coefficients.iter().rev() {
                    dp = dp * u + p;
                    p = p * u + c;
                }
                ForceEval {
                    force: u * p,
                    dfdg: p + u * dp,
                    dfdgdot: 0.0,
                }
            }
            Law::TanhFriction {
                friction_force,
                velocity_scale,
            } => {
                let t = (v / velocity_scale).tanh();
                ForceEval {
                    force: friction_force * t,
                    dfdg: 0.0,
                    dfdgdot: friction_force * (1.0 - t * t) / velocity_scale,
                }
            }
        }
    }

    /// True if the force depends on the velocity (needs the velocity term of the AFT Jacobian).
    pub fn velocity_dependent(&self) -> bool {
        matches!(self, Law::TanhFriction { .. })
    }

    /// Tangent stiffness used to linearise the element around u = 0 for a first guess.
    pub fn reference_stiffness(&self) -> f64 {
        match self {
            Law::Unilateral { stiffness } | Law::RegularizedUnilateral { stiffness, .. } => {
                *stiffness
            }
            Law::Cubic { .. } | Law::TanhFriction { .. } => 0.0,
            Law::Polynomial { coefficients } => coefficients.first().copied().unwrap_or(0.0),
        }
    }
}

/// One nonlinear element: law, force direction W over the DOFs of the model, and gap.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NonlinearElement {
    pub law: Law,
    /// W as a dense vector over all DOFs of the linear part (free and imposed).
    pub direction: Vec<f64>,
    /// Gap (>0: contact starts at g = gap) or interference (<0).
    pub gap: f64,
}

impl NonlinearElement {
    pub fn eval(&self, g: f64, gdot: f64) -> ForceEval {
        self.law.eval(g - self.gap, gdot)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_match_finite_differences() {
        let laws = [
            Law::Unilateral { stiffness: 3.0 },
            Law::RegularizedUnilateral {
                stiffness: 2.0,
                form: Regularization::Tanh,
                parameter: 7.0,
            },
            Law::RegularizedUnilateral {
                stiffness: 2.0,
                form: Regularization::Softplus,
                parameter: 7.0,
            },
            Law::RegularizedUnilateral {
                stiffness: 2.0,
                form: Regularization::Hyperbolic,
                parameter: 7.0,
            },
            Law::Cubic { stiffness: 0.4 },
            Law::Polynomial {
                coefficients: vec![1.0, -0.5, 0.25, 0.1],
            },
            Law::TanhFriction {
                friction_force: 0.8,
                velocity_scale: 0.05,
            },
        ];
        for law in &laws {
            for &(u, v) in &[(0.31, 0.02), (-0.17, -0.03), (0.9, 0.2)] {
                let e = law.eval(u, v);
                let h = 1e-6;
                let fg = (law.eval(u + h, v).force - law.eval(u - h, v).force) / (2.0 * h);
                let fv = (law.eval(u, v + h).force - law.eval(u, v - h).force) / (2.0 * h);
                assert!(
                    (fg - e.dfdg).abs() < 1e-6 * (1.0 + fg.abs()),
                    "{law:?} dfdg {fg} vs {}",
                    e.dfdg
                );
                assert!(
                    (fv - e.dfdgdot).abs() < 1e-6 * (1.0 + fv.abs()),
                    "{law:?} dfdv {fv} vs {}",
                    e.dfdgdot
                );
            }
        }
    }

    #[test]
    fn regularised_forms_approach_the_exact_penalty() {
        let exact = Law::Unilateral { stiffness: 1e6 };
        for form in [
            Regularization::Tanh,
            Regularization::Softplus,
            Regularization::Hyperbolic,
        ] {
            let reg = Law::RegularizedUnilateral {
                stiffness: 1e6,
                form,
                parameter: 1000.0,
            };
            // 5 mm from the kink the thesis' parameter 1000 should be accurate (fig. 5.2) to < 1 %.
            for u in [0.005, -0.005] {
                let (fe, fr) = (exact.eval(u, 0.0).force, reg.eval(u, 0.0).force);
                assert!(
                    (fe - fr).abs() < 0.01 * 1e6 * 0.005,
                    "{form:?} at {u}: {fr} vs {fe}"
                );
            }
        }
        // the tanh form is slightly tensile (f < 0) just below contact, as in thesis fig. 6.14
        let tanh = Law::RegularizedUnilateral {
            stiffness: 1e6,
            form: Regularization::Tanh,
            parameter: 1000.0,
        };
        assert!(tanh.eval(-0.001, 0.0).force < 0.0);
    }
}
