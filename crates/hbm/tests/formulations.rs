#![allow(clippy::needless_range_loop)]
//! Cross-checks of the formulations: condensed vs full, linear H = 1 vs the direct frequency-domain solve,
//! imposed displacement vs the equivalent force, and the reaction forces at imposed DOFs.
use shipcargo_hbm::*;
use std::sync::Arc;

type Dense = Vec<Vec<f64>>;

fn chain3() -> (Dense, Dense, Dense) {
    let m = vec![
        vec![2.0, 0.0, 0.0],
        vec![0.0, 1.0, 0.0],
        vec![0.0, 0.0, 1.5],
    ];
    let d = vec![
        vec![0.08, -0.03, 0.0],
        vec![-0.03, 0.07, -0.04],
        vec![0.0, -0.04, 0.05],
    ];
    let k = vec![
        vec![3.0, -1.0, 0.0],
        vec![-1.0, 2.5, -1.5],
        vec![0.0, -1.5, 2.0],
    ];
    (m, d, k)
}

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

fn problem(els: Vec<NonlinearElement>, ex: &Excitation, h: usize, f: Formulation) -> HbmProblem {
    let (m, d, k) = chain3();
    let mut s = HbmSettings::new(h);
    s.formulation = f;
    HbmProblem::new(
        Arc::new(ConstantMdk::from_dense(&m, &d, &k).unwrap()),
        els,
        ex,
        s,
    )
    .unwrap()
}

fn max_rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let s = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b.iter())
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / s
}

#[test]
fn condensed_and_full_agree() {
    let els = vec![
        NonlinearElement {
            law: Law::Unilateral { stiffness: 5.0 },
            direction: vec![0.0, 1.0, 0.0],
            gap: 0.2,
        },
        NonlinearElement {
            law: Law::Cubic { stiffness: 0.5 },
            direction: vec![1.0, 0.0, -1.0],
            gap: 0.0,
        },
        NonlinearElement {
            law: Law::TanhFriction {
                friction_force: 0.02,
                velocity_scale: 0.05,
            },
            direction: vec![0.0, 0.0, 1.0],
            gap: 0.0,
        },
        NonlinearElement {
            law: Law::RegularizedUnilateral {
                stiffness: 3.0,
                form: Regularization::Hyperbolic,
                parameter: 50.0,
            },
            direction: vec![-1.0, 0.0, 0.0],
            gap: 0.1,
        },
    ];
    let ex = Excitation {
        force: vec![
            (0, vec![c(0.05, 0.0), c(0.0, 0.0), c(-0.02, 0.0)]),
            (1, vec![c(0.0, 0.0), c(0.3, -0.1), c(0.1, 0.0)]),
        ],
        ..Default::default()
    };
    for omega in [0.6, 0.9, 1.4] {
        let pc = problem(els.clone(), &ex, 9, Formulation::Condensed);
        let pf = problem(els.clone(), &ex, 9, Formulation::Full);
        let sc = pc.solve(omega, 1.0, None).unwrap();
        // start the full formulation from the linear response, not from the condensed answer
        let sf = pf.solve(omega, 1.0, None).unwrap();
        let d = max_rel_diff(&sc.coefficients, &sf.coefficients);
        println!(
            "omega {omega}: condensed vs full {d:.2e} ({} / {} Newton iterations)",
            sc.newton.iterations, sf.newton.iterations
        );
        assert!(d < 1e-8, "omega {omega}: {d}");
    }
}

#[test]
fn linear_h1_equals_direct_frequency_domain_solve() {
    // a linear spring written as a polynomial element: (K + k W W^T - w^2 M + i w D) Q = F
    let w = vec![1.0, -1.0, 0.0];
    let kl = 0.7;
    let els = vec![NonlinearElement {
        law: Law::Polynomial {
            coefficients: vec![kl],
        },
        direction: w.clone(),
        gap: 0.0,
    }];
    let f = vec![c(0.2, -0.05), c(0.0, 0.0), c(-0.1, 0.3)];
    let ex = Excitation {
        force: vec![(1, f.clone())],
        ..Default::default()
    };
    let (m, d, k) = chain3();
    for omega in [0.3, 0.95, 1.7] {
        // direct complex solve by Gaussian elimination written out here (independent of faer's LU)
        let mut a = vec![vec![c(0.0, 0.0); 4]; 3];
        for i in 0..3 {
            for j in 0..3 {
                a[i][j] = c(
                    k[i][j] + kl * w[i] * w[j] - omega * omega * m[i][j],
                    omega * d[i][j],
                );
            }
            a[i][3] = f[i];
        }
        for col in 0..3 {
            let piv = (col..3)
                .max_by(|&x, &y| a[x][col].norm().total_cmp(&a[y][col].norm()))
                .unwrap();
            a.swap(col, piv);
            for r in 0..3 {
                if r != col {
                    let fac = a[r][col] / a[col][col];
                    for cc in col..4 {
                        let v = a[col][cc];
                        a[r][cc] -= fac * v;
                    }
                }
            }
        }
        let q: Vec<Complex64> = (0..3).map(|i| a[i][3] / a[i][i]).collect();
        for form in [Formulation::Condensed, Formulation::Full] {
            let p = problem(els.clone(), &ex, 1, form);
            let s = p.solve(omega, 1.0, None).unwrap();
            for i in 0..3 {
                let (qc, qs) = (s.coefficients[3 + i], s.coefficients[6 + i]);
                assert!(
                    (qc - q[i].re).abs() < 1e-10 * q[i].norm().max(1e-3),
                    "{form:?} dof {i} cos: {qc} vs {}",
                    q[i].re
                );
                assert!(
                    (qs + q[i].im).abs() < 1e-10 * q[i].norm().max(1e-3),
                    "{form:?} dof {i} sin: {qs} vs {}",
                    -q[i].im
                );
                assert!(s.coefficients[i].abs() < 1e-14);
            }
        }
    }
}

#[test]
fn imposed_displacement_equals_equivalent_force_and_reactions_close_the_balance() {
    // DOF 0 prescribed: u(t) = 0.01 + 0.3 cos wt + 0.1 sin wt. Elements act on the free DOFs 1 and 2.
    let (m, d, k) = chain3();
    let u = [c(0.01, 0.0), c(0.3, -0.1)];
    let els = vec![
        NonlinearElement {
            law: Law::Cubic { stiffness: 0.8 },
            direction: vec![0.0, 1.0, 0.0],
            gap: 0.0,
        },
        NonlinearElement {
            law: Law::Unilateral { stiffness: 4.0 },
            direction: vec![0.0, 0.0, 1.0],
            gap: 0.05,
        },
    ];
    let ex = Excitation {
        force: vec![],
        imposed_dofs: vec![0],
        imposed: vec![(0, vec![u[0]]), (1, vec![u[1]])],
    };
    let omega = 1.1;
    let h = 7;
    let nco = 2 * h + 1;
    for form in [Formulation::Condensed, Formulation::Full] {
        let p = problem(els.clone(), &ex, h, form);
        let s = p.solve(omega, 1.0, None).unwrap();
        // the equivalent force model: the free 2x2 system loaded by -Z^co_k U_k
        let sub = |a: &Vec<Vec<f64>>| vec![vec![a[1][1], a[1][2]], vec![a[2][1], a[2][2]]];
        let lin2 = ConstantMdk::from_dense(&sub(&m), &sub(&d), &sub(&k)).unwrap();
        let force: Vec<(usize, Vec<Complex64>)> = (0..2)
            .map(|kk| {
                let kw = kk as f64 * omega;
                let z = |i: usize| c(k[i][0] - kw * kw * m[i][0], kw * d[i][0]);
                (kk, vec![-z(1) * u[kk], -z(2) * u[kk]])
            })
            .collect();
        let els2: Vec<NonlinearElement> = els
            .iter()
            .map(|e| NonlinearElement {
                direction: e.direction[1..].to_vec(),
                ..e.clone()
            })
            .collect();
        let mut st = HbmSettings::new(h);
        st.formulation = form;
        let p2 = HbmProblem::new(
            Arc::new(lin2),
            els2,
            &Excitation {
                force,
                ..Default::default()
            },
            st,
        )
        .unwrap();
        let s2 = p2.solve(omega, 1.0, None).unwrap();
        for b in 0..nco {
            for i in 0..2 {
                let (a, e) = (s.coefficients[b * 3 + 1 + i], s2.coefficients[b * 2 + i]);
                assert!(
                    (a - e).abs() < 1e-10,
                    "{form:?} block {b} dof {}: {a} vs {e}",
                    i + 1
                );
            }
            let expect0 = match b {
                0 => u[0].re,
                1 => u[1].re,
                2 => -u[1].im,
                _ => 0.0,
            };
            assert!((s.coefficients[b * 3] - expect0).abs() < 1e-15);
        }
        // reactions: the unconstrained 3-DOF system loaded by the reaction at DOF 0 must move DOF 0 as imposed
        let fd = p.frequency_data(omega).unwrap();
        let r = p.reactions(&fd, &s.coefficients, &s.unknowns, 1.0);
        let mut force = vec![(0, vec![c(r[0], 0.0), c(0.0, 0.0), c(0.0, 0.0)])];
        for kk in 1..=h {
            force.push((
                kk,
                vec![c(r[2 * kk - 1], -r[2 * kk]), c(0.0, 0.0), c(0.0, 0.0)],
            ));
        }
        let p3 = problem(
            els.clone(),
            &Excitation {
                force,
                ..Default::default()
            },
            h,
            form,
        );
        let x0 = p3.unknowns_from_coefficients(&s.coefficients);
        let s3 = p3.solve(omega, 1.0, Some(&x0)).unwrap();
        let d = max_rel_diff(&s3.coefficients, &s.coefficients);
        println!("{form:?}: reaction-loaded free system reproduces the imposed motion to {d:.2e}");
        assert!(d < 1e-9);
    }
}

#[test]
fn base_motion_inside_an_element_and_amplitude_scaling() {
    // A unilateral spring between the prescribed DOF 0 (a moving base) and DOF 1: g = q0 - q1 (the base
    // pushes DOF 1). Reaction loading of the free system must again reproduce the base motion.
    let u = [c(0.0, 0.0), c(0.4, 0.0)];
    let els = vec![NonlinearElement {
        law: Law::Unilateral { stiffness: 6.0 },
        direction: vec![1.0, -1.0, 0.0],
        gap: 0.1,
    }];
    let ex = Excitation {
        force: vec![(1, vec![c(0.0, 0.0), c(0.0, 0.0), c(0.05, 0.0)])],
        imposed_dofs: vec![0],
        imposed: vec![(0, vec![u[0]]), (1, vec![u[1]])],
    };
    let (omega, h) = (0.8, 9);
    let pc = problem(els.clone(), &ex, h, Formulation::Condensed);
    let pf = problem(els.clone(), &ex, h, Formulation::Full);
    let sc = pc.solve(omega, 1.0, None).unwrap();
    let sf = pf.solve(omega, 1.0, None).unwrap();
    assert!(max_rel_diff(&sc.coefficients, &sf.coefficients) < 1e-8);
    let fd = pc.frequency_data(omega).unwrap();
    let r = pc.reactions(&fd, &sc.coefficients, &sc.unknowns, 1.0);
    let mut force = vec![(0, vec![c(r[0], 0.0), c(0.0, 0.0), c(0.0, 0.0)])];
    for kk in 1..=h {
        let extra = if kk == 1 { c(0.05, 0.0) } else { c(0.0, 0.0) };
        force.push((kk, vec![c(r[2 * kk - 1], -r[2 * kk]), c(0.0, 0.0), extra]));
    }
    let p3 = problem(
        els,
        &Excitation {
            force,
            ..Default::default()
        },
        h,
        Formulation::Full,
    );
    let s3 = p3
        .solve(
            omega,
            1.0,
            Some(&p3.unknowns_from_coefficients(&sc.coefficients)),
        )
        .unwrap();
    let d = max_rel_diff(&s3.coefficients, &sc.coefficients);
    assert!(d < 1e-9, "{d}");
    // lambda scales every dynamic input: half the excitation by lambda = 0.5 equals halving the inputs
    let half = Excitation {
        force: vec![(1, vec![c(0.0, 0.0), c(0.0, 0.0), c(0.025, 0.0)])],
        imposed_dofs: vec![0],
        imposed: vec![(0, vec![u[0]]), (1, vec![u[1] * 0.5])],
    };
    let a = pc.solve(omega, 0.5, None).unwrap();
    let b = problem(pc.elements().to_vec(), &half, h, Formulation::Condensed)
        .solve(omega, 1.0, None)
        .unwrap();
    assert!(max_rel_diff(&a.coefficients, &b.coefficients) < 1e-10);
}
