#![allow(clippy::needless_range_loop)]
//! Excitation that changes with the frequency (an `ExcitationSource`): the omega derivatives of both
//! formulations against central differences, a frequency sweep of an unbalance-driven oscillator
//! against its closed-form receptance, and a constant source against the fixed excitation.
mod common;
use common::*;
use shipcargo_hbm::*;
use std::sync::Arc;

/// 3-DOF chain: DOF 0 is a moving base (imposed), DOFs 1 and 2 are free masses.
fn chain3() -> ConstantMdk {
    let m = vec![
        vec![1.0, 0.0, 0.0],
        vec![0.0, 1.0, 0.0],
        vec![0.0, 0.0, 0.7],
    ];
    let d = vec![
        vec![0.05, -0.05, 0.0],
        vec![-0.05, 0.08, -0.03],
        vec![0.0, -0.03, 0.03],
    ];
    let k = vec![
        vec![1.5, -1.5, 0.0],
        vec![-1.5, 2.5, -1.0],
        vec![0.0, -1.0, 1.0],
    ];
    ConstantMdk::from_dense(&m, &d, &k).unwrap()
}

/// A force on DOF 2 growing like omega^2 (rotating unbalance) and a base motion whose static and first
/// harmonic parts both change with omega.
struct Source;

impl ExcitationSource for Source {
    fn excitation(&self, omega: f64) -> Result<Excitation, HbmError> {
        Ok(Excitation {
            force: vec![
                (0, vec![c(0.0, 0.0), c(0.01, 0.0), c(-0.02, 0.0)]),
                (
                    1,
                    vec![c(0.0, 0.0), c(0.0, 0.0), c(0.08, -0.03) * omega * omega],
                ),
            ],
            imposed_dofs: vec![0],
            imposed: vec![
                (0, vec![c(0.01 * omega, 0.0)]),
                (1, vec![c(0.1 / (1.0 + omega), 0.05 * omega)]),
            ],
        })
    }
}

fn elements() -> Vec<NonlinearElement> {
    vec![
        // saddle between the base and mass 1
        NonlinearElement {
            law: Law::Unilateral { stiffness: 30.0 },
            direction: vec![-1.0, 1.0, 0.0],
            gap: 0.02,
        },
        NonlinearElement {
            law: Law::RegularizedUnilateral {
                stiffness: 10.0,
                form: Regularization::Tanh,
                parameter: 50.0,
            },
            direction: vec![0.0, -1.0, 1.0],
            gap: 0.05,
        },
    ]
}

fn problem(form: Formulation, h: usize) -> HbmProblem {
    let mut s = HbmSettings::new(h);
    s.samples = 64;
    s.formulation = form;
    HbmProblem::with_source(
        Arc::new(chain3()),
        elements(),
        &[0],
        Arc::new(Source),
        1.0,
        s,
    )
    .unwrap()
}

#[test]
fn omega_derivative_of_a_varying_excitation_matches_central_differences() {
    for form in [Formulation::Condensed, Formulation::Full] {
        let p = problem(form, 4);
        assert!(p.varying_excitation());
        let (omega, lambda) = (1.13, 1.2);
        let mut fd = p.frequency_data(omega).unwrap();
        let mut x = p.linear_guess(&fd, lambda);
        for (i, v) in x.iter_mut().enumerate() {
            *v = *v * 3.0 + 0.01 * ((i as f64) * 0.7).sin();
        }
        let ev = p.eval(&mut fd, &x, lambda, true);
        let dw = ev.d_omega.unwrap();
        let h = 1e-5;
        let mut fdp = p.frequency_data(omega + h).unwrap();
        let mut fdm = p.frequency_data(omega - h).unwrap();
        let rp = p.eval(&mut fdp, &x, lambda, false).residual;
        let rm = p.eval(&mut fdm, &x, lambda, false).residual;
        let scale = dw.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            scale > 1e-3,
            "{form:?}: the omega derivative must not vanish"
        );
        for row in 0..dw.len() {
            let fdv = (rp[row] - rm[row]) / (2.0 * h);
            assert!(
                (fdv - dw[row]).abs() < 1e-6 * scale,
                "{form:?} dR/dw row {row}: {fdv} vs {}",
                dw[row]
            );
        }
    }
}

/// Mass-spring-damper driven by an unbalance m_u e omega^2: X = m_u e omega^2 / (k - m omega^2 + i c omega).
struct Unbalance {
    me: f64,
}

impl ExcitationSource for Unbalance {
    fn excitation(&self, omega: f64) -> Result<Excitation, HbmError> {
        Ok(Excitation {
            force: vec![(1, vec![c(self.me * omega * omega, 0.0)])],
            ..Default::default()
        })
    }
}

#[test]
fn frequency_sweep_of_an_unbalance_follows_its_receptance() {
    let (m, cd, k, me) = (2.0, 0.1, 8.0, 0.01);
    let lin = ConstantMdk::from_dense(&[vec![m]], &[vec![cd]], &[vec![k]]).unwrap();
    // a stop far outside the motion: the response stays linear
    let stop = NonlinearElement {
        law: Law::Unilateral { stiffness: 100.0 },
        direction: vec![1.0],
        gap: 10.0,
    };
    let p = HbmProblem::with_source(
        Arc::new(lin),
        vec![stop],
        &[],
        Arc::new(Unbalance { me }),
        1.0,
        HbmSettings::new(3),
    )
    .unwrap();
    let settings = ContinuationSettings {
        from: 0.5,
        to: 4.0,
        step: 0.05,
        stability: false,
        ..Default::default()
    };
    let branch = continue_branch(&p, &settings, &mut |_| true).unwrap();
    assert!(branch.complete());
    assert!(branch.points.len() > 10, "{} points", branch.points.len());
    let mut worst = 0.0f64;
    for pt in &branch.points {
        let w = pt.omega;
        let exact = me * w * w / ((k - m * w * w).powi(2) + (cd * w).powi(2)).sqrt();
        worst = worst.max((pt.amplitude[0] - exact).abs() / exact);
    }
    assert!(worst < 1e-8, "amplitude vs receptance: worst {worst}");
    println!(
        "VALIDATION|hbm|frequency sweep with an excitation that varies with omega (unbalance m e omega^2), {} points|closed-form receptance|{worst:.1e}|1e-8|hbm/tests/varying_excitation.rs::frequency_sweep_of_an_unbalance_follows_its_receptance",
        branch.points.len()
    );
    // the sweep crosses the resonance sqrt(k/m) = 2 rad/s
    let wn = (k / m).sqrt();
    assert!(
        branch.points.iter().any(|p| p.omega < wn) && branch.points.iter().any(|p| p.omega > wn)
    );
}

/// A source that returns the same excitation at every frequency.
struct Constant(Excitation);

impl ExcitationSource for Constant {
    fn excitation(&self, _omega: f64) -> Result<Excitation, HbmError> {
        Ok(self.0.clone())
    }
}

#[test]
fn constant_source_solves_like_the_fixed_excitation() {
    let ex = Source.excitation(1.0).unwrap();
    let mut s = HbmSettings::new(5);
    s.samples = 128;
    let fixed = HbmProblem::new(Arc::new(chain3()), elements(), &ex, s.clone()).unwrap();
    let varying = HbmProblem::with_source(
        Arc::new(chain3()),
        elements(),
        &[0],
        Arc::new(Constant(ex)),
        1.0,
        s,
    )
    .unwrap();
    for omega in [0.6, 1.0, 1.4] {
        let a = fixed.solve(omega, 1.0, None).unwrap();
        let b = varying.solve(omega, 1.0, None).unwrap();
        let scale = a.coefficients.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (u, v) in a.coefficients.iter().zip(&b.coefficients) {
            assert!((u - v).abs() < 1e-10 * scale, "omega {omega}: {u} vs {v}");
        }
    }
}

#[test]
fn a_source_with_other_imposed_dofs_is_refused() {
    let r = HbmProblem::with_source(
        Arc::new(chain3()),
        elements(),
        &[1],
        Arc::new(Source),
        1.0,
        HbmSettings::new(2),
    );
    let e = r.err().expect("imposed DOFs differ").to_string();
    assert!(e.contains("imposed_dofs"), "{e}");
}
