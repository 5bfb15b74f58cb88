//! Verification of the beam crate against independent references: Euler-Bernoulli and Timoshenko closed
//! forms, hand calculations of the thesis' monopile cases (force method), and internal consistency checks
//! (rigid-body modes, symmetry, dense vs sparse eigensolvers).

use shipcargo_beam::*;
use std::f64::consts::PI;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// One row of docs/validation.md: scripts/validation.py collects these lines from the test output.
fn validation(check: &str, reference: &str, result: String, tolerance: &str, test: &str) {
    println!("VALIDATION|beam|{check}|{reference}|{result}|{tolerance}|beam/tests/verification.rs::{test}");
}

fn worst(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| rel(*x, *y))
        .fold(0.0, f64::max)
}

/// Roots of cos(x) cosh(x) = 1 (free-free Euler-Bernoulli beam), by bisection near (2n + 1) pi / 2.
fn free_free_roots(n: usize) -> Vec<f64> {
    (1..=n)
        .map(|i| {
            let f = |x: f64| x.cos() * x.cosh() - 1.0;
            let c = (2 * i + 1) as f64 * PI / 2.0;
            let (mut a, mut b) = (c - 0.5, c + 0.5);
            for _ in 0..200 {
                let m = 0.5 * (a + b);
                if f(a) * f(m) <= 0.0 {
                    b = m
                } else {
                    a = m
                }
            }
            0.5 * (a + b)
        })
        .collect()
}

const STRIP_L: f64 = 1.044;

fn strip(theory: Theory) -> (Model, BeamProperties) {
    let props = BeamProperties::new(
        Material::from_poisson(205e9, 0.3, 7830.0),
        Section::Rectangle {
            width: 0.023,
            height: 0.005,
            shear_coefficient: None,
        },
    )
    .unwrap();
    let mut m = Model::new();
    m.add_beam(BeamSpec::uniform("strip", STRIP_L, 0.01, theory, props));
    (m, props)
}

fn elastic_hz(sol: &ModalSolution) -> Vec<f64> {
    sol.modes
        .iter()
        .filter(|m| !m.rigid)
        .map(|m| m.frequency_hz)
        .collect()
}

#[test]
fn strip_free_free_table_f3() {
    let (model, p) = strip(Theory::EulerBernoulli);
    let sol = model.assemble().unwrap().modal(6).unwrap();
    assert_eq!(sol.rigid_count, 3);
    assert!(sol.modes[..3].iter().all(|m| m.rigid));
    let c = (p.ei() / p.mass_per_length()).sqrt() / (2.0 * PI * STRIP_L * STRIP_L);
    let analytic: Vec<f64> = free_free_roots(3).iter().map(|b| b * b * c).collect();
    let fe = elastic_hz(&sol);
    let thesis = [24.13, 66.51, 130.39];
    for i in 0..3 {
        eprintln!(
            "VERIFY strip free-free mode {}: FE {:.4} Hz, EB analytic {:.4} Hz, thesis {}",
            i + 1,
            fe[i],
            analytic[i],
            thesis[i]
        );
        assert!(
            rel(fe[i], analytic[i]) < 1e-3,
            "mode {i}: {} vs {}",
            fe[i],
            analytic[i]
        );
        // The thesis' rounded analytic values are reproduced to their printed digits.
        assert!(
            rel(fe[i], thesis[i]) < 1e-3,
            "mode {i}: {} vs thesis {}",
            fe[i],
            thesis[i]
        );
    }
    // Rigid modes are zero-frequency relative to the first elastic one.
    assert!(sol.modes[2].omega < 1e-3 * sol.modes[3].omega);
    validation(
        "strip 1.044 m free-free, Euler-Bernoulli, first 3 elastic modes (thesis Table F.3)",
        "analytic (cos x cosh x = 1); thesis 24.13 / 66.51 / 130.39 Hz",
        format!(
            "{:.4} / {:.4} / {:.4} Hz; {:.1e} from analytic",
            fe[0],
            fe[1],
            fe[2],
            worst(&fe[..3], &analytic)
        ),
        "1e-3",
        "strip_free_free_table_f3",
    );
}

#[test]
fn strip_pinned_pinned_table_f3() {
    let (mut model, p) = strip(Theory::EulerBernoulli);
    model.add_support(At::new("strip", 0.0), SupportKind::Pinned);
    model.add_support(At::new("strip", STRIP_L), SupportKind::Pinned);
    let sol = model.assemble().unwrap().modal(3).unwrap();
    assert_eq!(sol.rigid_count, 0);
    let c = (p.ei() / p.mass_per_length()).sqrt() / (2.0 * PI * STRIP_L * STRIP_L);
    let thesis = [10.64, 42.57, 95.79];
    for (i, m) in sol.modes.iter().enumerate() {
        let n = (i + 1) as f64;
        let analytic = (n * PI).powi(2) * c;
        assert!(!m.rigid);
        eprintln!(
            "VERIFY strip pinned mode {}: FE {:.4} Hz, EB analytic {analytic:.4} Hz, thesis {}",
            i + 1,
            m.frequency_hz,
            thesis[i]
        );
        assert!(
            rel(m.frequency_hz, analytic) < 1e-3,
            "mode {i}: {} vs {analytic}",
            m.frequency_hz
        );
        assert!(rel(m.frequency_hz, thesis[i]) < 1e-3);
    }
    let fe: Vec<f64> = sol.modes.iter().map(|m| m.frequency_hz).collect();
    let analytic: Vec<f64> = (1..=3).map(|n| (n as f64 * PI).powi(2) * c).collect();
    validation(
        "strip pinned-pinned, Euler-Bernoulli, first 3 modes",
        "(n pi)^2 / (2 pi L^2) sqrt(EI / rho A); thesis 10.64 / 42.57 / 95.79 Hz",
        format!(
            "{:.4} / {:.4} / {:.4} Hz; {:.1e}",
            fe[0],
            fe[1],
            fe[2],
            worst(&fe, &analytic)
        ),
        "1e-3",
        "strip_pinned_pinned_table_f3",
    );
}

#[test]
fn mode_shapes_are_mass_normalised_and_orthogonal() {
    let (model, _) = strip(Theory::Timoshenko);
    let asm = model.assemble().unwrap();
    let sol = asm.modal(6).unwrap();
    for a in &sol.modes {
        for b in &sol.modes {
            let mb = assembly::sparse_mul(&asm.mass, &b.shape);
            let d: f64 = a.shape.iter().zip(&mb).map(|(x, y)| x * y).sum();
            let expected = if a.index == b.index { 1.0 } else { 0.0 };
            assert!((d - expected).abs() < 1e-8, "{} {} {d}", a.index, b.index);
        }
    }
}

/// Thick simply supported beam (L/h = 5) against the Timoshenko frequency equation with rotary inertia:
/// E I k^4 - rho A w^2 - rho I (1 + E / (kappa G)) k^2 w^2 + rho^2 I / (kappa G) w^4 = 0, k = n pi / L.
#[test]
fn thick_simply_supported_timoshenko_closed_form() {
    let (l, b, h) = (2.0, 0.2, 0.4);
    let mat = Material::from_poisson(205e9, 0.3, 7850.0);
    let props = BeamProperties::new(
        mat,
        Section::Rectangle {
            width: b,
            height: h,
            shear_coefficient: None,
        },
    )
    .unwrap();
    let kappa_g = props.kga().unwrap() / props.section.area;
    let (rho, a, i, e) = (
        mat.density,
        props.section.area,
        props.section.inertia,
        mat.youngs_modulus,
    );
    let exact: Vec<f64> = (1..=3)
        .map(|n| {
            let k = n as f64 * PI / l;
            let qa = rho * rho * i / kappa_g;
            let qb = -(rho * a + k * k * rho * i * (1.0 + e / kappa_g));
            let qc = e * i * k.powi(4);
            ((-qb - (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa)).sqrt()
        })
        .collect();
    let bending = |theory: Theory| -> Vec<f64> {
        let mut m = Model::new();
        m.add_beam(BeamSpec::uniform("b", l, 0.02, theory, props));
        m.add_support(At::new("b", 0.0), SupportKind::Pinned);
        m.add_support(At::new("b", l), SupportKind::Roller);
        let asm = m.assemble().unwrap();
        let sol = asm.modal(12).unwrap();
        // Axial and bending modes are uncoupled; keep the modes whose shape is transverse.
        let w = asm.dofs.beam_dofs(0, Dof::W);
        let u = asm.dofs.beam_dofs(0, Dof::U);
        sol.modes
            .iter()
            .filter(|md| {
                let sw: f64 = w.iter().map(|&g| md.shape[g].powi(2)).sum();
                let su: f64 = u.iter().map(|&g| md.shape[g].powi(2)).sum();
                sw > su
            })
            .map(|md| md.omega)
            .take(3)
            .collect()
    };
    let timo = bending(Theory::Timoshenko);
    let eb = bending(Theory::EulerBernoulli);
    for n in 0..3 {
        eprintln!("VERIFY thick SS mode {}: Timoshenko FE {:.3} rad/s, closed form {:.3}, EB FE {:.3} ({:+.1} %)", n + 1, timo[n], exact[n], eb[n], 100.0 * (eb[n] - exact[n]) / exact[n]);
        assert!(
            rel(timo[n], exact[n]) < 5e-3,
            "mode {n}: {} vs {}",
            timo[n],
            exact[n]
        );
        let eb_exact = ((n + 1) as f64 * PI / l).powi(2) * (e * i / (rho * a)).sqrt();
        assert!(rel(eb[n], eb_exact) < 1e-3);
        // Euler-Bernoulli misses shear and rotary inertia: visibly off for a thick beam.
        assert!(
            rel(eb[n], exact[n]) > 0.05,
            "EB mode {n} only {} off",
            rel(eb[n], exact[n])
        );
    }
    validation(
        "thick simply supported beam, L/h = 5, Timoshenko, first 3 bending modes",
        "Timoshenko frequency equation with rotary inertia",
        format!(
            "{:.1e} (Euler-Bernoulli {:+.0} / {:+.0} / {:+.0} %)",
            worst(&timo, &exact),
            100.0 * (eb[0] / exact[0] - 1.0),
            100.0 * (eb[1] / exact[1] - 1.0),
            100.0 * (eb[2] / exact[2] - 1.0)
        ),
        "5e-3",
        "thick_simply_supported_timoshenko_closed_form",
    );
}

#[test]
fn cantilever_uniform_load_tip_deflection_and_root_forces() {
    let (l, q) = (3.0, -2.0e4);
    let props = BeamProperties::new(
        Material::from_poisson(205e9, 0.3, 7850.0),
        Section::Rectangle {
            width: 0.1,
            height: 0.3,
            shear_coefficient: None,
        },
    )
    .unwrap();
    let mut m = Model::new();
    m.add_beam(BeamSpec::uniform("c", l, 0.3, Theory::Timoshenko, props));
    m.add_support(At::new("c", 0.0), SupportKind::Clamped);
    m.add_distributed_load("c", 0.0, l, Dof::W, q, q);
    let asm = m.assemble().unwrap();
    let sol = asm.solve_static().unwrap();
    let tip = sol.displacement[asm.dofs.dof_at("c", l, Dof::W).unwrap()];
    let exact = q * l.powi(4) / (8.0 * props.ei()) + q * l * l / (2.0 * props.kga().unwrap());
    eprintln!("VERIFY cantilever tip: FE {tip:.6e} m, closed form {exact:.6e} m");
    assert!(rel(tip, exact) < 1e-3, "{tip} vs {exact}");
    // Root: M(0) = q L^2 / 2 (sagging positive), V(0) = q L (force in +z on the +x face).
    let root = &sol.internal_forces[0];
    assert!(rel(root.moment[0], q * l * l / 2.0) < 1e-9);
    assert!(rel(root.shear[0], q * l) < 1e-9);
    // Support reaction balances the load.
    let rw = sol
        .reactions
        .iter()
        .find(|r| r.0 == asm.dofs.dof_at("c", 0.0, Dof::W).unwrap())
        .unwrap()
        .1;
    assert!(rel(rw, -q * l) < 1e-9);
    validation(
        "cantilever under uniform load, Timoshenko, tip deflection",
        "q L^4 / (8 EI) + q L^2 / (2 kappa G A)",
        format!("{:.6} mm; {:.1e}", tip * 1e3, rel(tip, exact)),
        "1e-3",
        "cantilever_uniform_load_tip_deflection_and_root_forces",
    );
}

fn monopile() -> BeamProperties {
    BeamProperties::new(
        Material::from_poisson(205e9, 0.3, 7850.0),
        Section::Tube {
            diameter: 8.0,
            thickness: 0.08,
            shear_coefficient: None,
        },
    )
    .unwrap()
}

/// The base-case monopile resting on the middle saddle only: each half is a cantilever of a = L/2 under
/// its own weight, so the end deflects relative to the middle by q a^4 / (8 E I) + q a^2 / (2 kappa G A).
#[test]
fn monopile_on_middle_saddle_hand_calculation() {
    let (l, g, k) = (74.0, 9.81, 1.1e9);
    let p = monopile();
    let mut m = Model::new();
    m.gravity(g);
    m.add_beam(BeamSpec::uniform("pile", l, 1.0, Theory::Timoshenko, p));
    m.add_ground_spring("saddle-2", At::new("pile", 37.0), Dof::W, k);
    // Symmetry: no axial motion or rotation at the middle.
    m.add_prescribed(At::new("pile", 37.0), Dof::U, 0.0);
    m.add_prescribed(At::new("pile", 37.0), Dof::Theta, 0.0);
    let asm = m.assemble().unwrap();
    let sol = asm.solve_static().unwrap();
    let w = |x: f64| sol.displacement[asm.dofs.dof_at("pile", x, Dof::W).unwrap()];
    let q = p.mass_per_length() * g;
    let a = l / 2.0;
    let hand = q * a.powi(4) / (8.0 * p.ei()) + q * a * a / (2.0 * p.kga().unwrap());
    let fe = w(37.0) - w(0.0);
    eprintln!(
        "VERIFY middle saddle: FE end-vs-middle {:.4} mm, hand {:.4} mm (kappa {:.4})",
        fe * 1e3,
        hand * 1e3,
        p.section.shear_area.unwrap() / p.section.area
    );
    assert!(rel(fe, hand) < 1e-3, "{fe} vs {hand}");
    // About 12.6 mm by the hand formula above; the thesis' own beam tool gave 12 mm.
    assert!(fe > 0.0115 && fe < 0.0135, "{fe}");
    // The saddle carries the whole weight: spring force = q L (compression positive).
    assert!(rel(sol.spring_forces[0], q * l) < 1e-9);
    assert!(rel(w(37.0), -q * l / k) < 1e-9);
    validation(
        "74 m monopile resting on the middle saddle only, end deflection",
        "two cantilevers L/2: q a^4 / (8 EI) + q a^2 / (2 kappa G A); thesis' beam tool 12 mm",
        format!("{:.4} mm; {:.1e}", fe * 1e3, rel(fe, hand)),
        "1e-3",
        "monopile_on_middle_saddle_hand_calculation",
    );
}

/// Three saddles at 0.2 / 0.5 / 0.8 L on a rigid deck, by the force method: the middle reaction R2 is the
/// redundant; the span s = 0.6 L between the outer saddles is simply supported with overhangs a = 0.2 L.
#[test]
fn monopile_three_saddles_force_method() {
    let (l, g, k) = (74.0, 9.81, 1.1e9);
    let p = monopile();
    let mut m = Model::new();
    m.gravity(g);
    m.add_beam(BeamSpec::uniform("pile", l, 1.0, Theory::Timoshenko, p));
    for (name, x) in [("s1", 0.2 * l), ("s2", 0.5 * l), ("s3", 0.8 * l)] {
        m.add_ground_spring(name, At::new("pile", x), Dof::W, k);
    }
    m.add_ground_spring("stopper", At::new("pile", 0.5 * l), Dof::U, k);
    let asm = m.assemble().unwrap();
    let sol = asm.solve_static().unwrap();
    let q = p.mass_per_length() * g;
    let weight = q * l;
    let f = &sol.spring_forces;
    assert!(rel(f[0] + f[1] + f[2], weight) < 1e-9);
    assert!(f[3].abs() < 1e-6 * weight);

    let (ei, kga) = (p.ei(), p.kga().unwrap());
    let (s, a) = (0.6 * l, 0.2 * l);
    // Midspan sag of the span relative to the outer saddles under the full uniform load (overhang end
    // moments q a^2 / 2 lift the middle), and the midspan lift per unit upward point load at midspan.
    let sag_q = 5.0 * q * s.powi(4) / (384.0 * ei) + q * s * s / (8.0 * kga)
        - q * a * a / 2.0 * s * s / (8.0 * ei);
    let lift_p = s.powi(3) / (48.0 * ei) + s / (4.0 * kga);
    // Compatibility: (w2 - w1) = -(R2 - R1) / k = -sag_q + R2 lift_p with R1 = (W - R2) / 2.
    let r2 = (sag_q + weight / (2.0 * k)) / (lift_p + 1.5 / k);
    let r1 = 0.5 * (weight - r2);
    eprintln!("VERIFY three saddles: FE R1 {:.1} R2 {:.1} R3 {:.1} kN, force method R1 {:.1} R2 {:.1} kN, weight {:.1} kN", f[0] / 1e3, f[1] / 1e3, f[2] / 1e3, r1 / 1e3, r2 / 1e3, weight / 1e3);
    assert!(rel(f[1], r2) < 1e-3, "{} vs {r2}", f[1]);
    assert!(
        rel(f[0], r1) < 1e-3 && rel(f[2], r1) < 1e-3,
        "{} {} vs {r1}",
        f[0],
        f[2]
    );
    validation(
        "monopile on three saddles (0.2/0.5/0.8 L, 1.1 GN/m, rigid deck), reactions",
        "force method with the saddle flexibilities",
        format!(
            "{:.1} / {:.1} / {:.1} kN; {:.1e}",
            f[0] / 1e3,
            f[1] / 1e3,
            f[2] / 1e3,
            rel(f[1], r2).max(rel(f[0], r1))
        ),
        "1e-3",
        "monopile_three_saddles_force_method",
    );
    // Stress consistent with M c / I at the section of the largest moment.
    let e = sol
        .internal_forces
        .iter()
        .max_by(|x, y| x.moment[0].abs().total_cmp(&y.moment[0].abs()))
        .unwrap();
    assert!(rel(e.stress.unwrap()[0], e.moment[0] * 4.0 / p.section.inertia) < 1e-12);
}

/// Free-free monopile: frequencies from a sequence of meshes converge (consistent mass: from above).
#[test]
fn monopile_free_free_mesh_convergence() {
    let p = monopile();
    let freqs = |h: f64| -> Vec<f64> {
        let mut m = Model::new();
        m.add_beam(BeamSpec::uniform("pile", 74.0, h, Theory::Timoshenko, p));
        let sol = m.assemble().unwrap().modal(6).unwrap();
        assert_eq!(sol.rigid_count, 3);
        elastic_hz(&sol)
    };
    let reference = freqs(0.25);
    let mut previous_error = [f64::INFINITY; 3];
    for h in [8.0, 4.0, 2.0, 1.0] {
        let f = freqs(h);
        for i in 0..3 {
            let err = (f[i] - reference[i]) / reference[i];
            assert!(
                err > -1e-9,
                "h {h} mode {i}: below the fine-mesh value ({err})"
            );
            assert!(err < previous_error[i], "h {h} mode {i}: not converging");
            previous_error[i] = err;
        }
    }
    assert!(
        previous_error.iter().all(|&e| e < 5e-4),
        "{previous_error:?}"
    );
}

#[test]
fn sparse_subspace_iteration_matches_dense() {
    let p = monopile();
    for supported in [false, true] {
        let mut m = Model::new();
        m.add_beam(BeamSpec::uniform(
            "pile",
            74.0,
            0.125,
            Theory::Timoshenko,
            p,
        ));
        if supported {
            m.add_support(At::new("pile", 0.0), SupportKind::Pinned);
            m.add_ground_spring("s", At::new("pile", 50.0), Dof::W, 1.1e9);
        }
        let asm = m.assemble().unwrap();
        let mut dense = ModalOptions::new(10);
        dense.dense_limit = usize::MAX;
        let mut sparse = ModalOptions::new(10);
        sparse.dense_limit = 0;
        let a = asm.modal_with(dense).unwrap();
        let b = asm.modal_with(sparse).unwrap();
        assert_eq!(a.method, EigenMethod::Dense);
        assert!(matches!(b.method, EigenMethod::SubspaceIteration { .. }));
        let first_elastic = a.modes[a.rigid_count].omega;
        for (x, y) in a.modes.iter().zip(&b.modes) {
            assert_eq!(x.rigid, y.rigid);
            if x.rigid {
                assert!(x.omega < 1e-3 * first_elastic && y.omega < 1e-3 * first_elastic);
                continue;
            }
            assert!(
                (x.omega - y.omega).abs() < 1e-7 * first_elastic.max(x.omega),
                "{} vs {}",
                x.omega,
                y.omega
            );
        }
    }
}

#[test]
fn assembled_matrices_are_symmetric_and_rigid_modes_are_in_the_null_space() {
    let p = monopile();
    let mut m = Model::new();
    m.add_beam(BeamSpec::uniform("pile", 74.0, 3.0, Theory::Timoshenko, p));
    m.add_beam(BeamSpec::uniform(
        "deck",
        100.0,
        5.0,
        Theory::EulerBernoulli,
        p,
    ));
    m.add_mass(At::new("pile", 10.0), 1e4, 1e3);
    let asm = m.assemble().unwrap();
    for mat in [&asm.stiffness, &asm.mass] {
        let d = mat.to_dense();
        let scale = (0..d.nrows()).map(|i| d[(i, i)].abs()).fold(0.0, f64::max);
        for i in 0..d.nrows() {
            for j in 0..d.ncols() {
                assert!((d[(i, j)] - d[(j, i)]).abs() <= 1e-12 * scale);
            }
        }
    }
    let kscale = (0..asm.dofs.len())
        .map(|i| asm.stiffness.to_dense()[(i, i)])
        .fold(0.0, f64::max);
    for r in asm.rigid_body_modes() {
        let kr = assembly::sparse_mul(&asm.stiffness, &r);
        assert!(kr.iter().all(|v| v.abs() < 1e-9 * kscale));
    }
    let (null, _) = asm.unrestrained_motions();
    assert_eq!(null.len(), 6);
}

#[test]
fn mechanism_is_a_typed_error_naming_the_motion() {
    let p = monopile();
    let mut m = Model::new();
    m.gravity(9.81);
    m.add_beam(BeamSpec::uniform("pile", 74.0, 2.0, Theory::Timoshenko, p));
    m.add_ground_spring("only", At::new("pile", 37.0), Dof::W, 1.1e9);
    m.add_ground_spring("axial", At::new("pile", 37.0), Dof::U, 1.1e9);
    let err = m.assemble().unwrap().solve_static().unwrap_err();
    match &err {
        SolveError::Mechanism { motions } => {
            assert_eq!(motions.len(), 1);
            assert!(motions[0].contains("rotation"), "{motions:?}");
        }
        other => panic!("expected a mechanism, got {other:?}"),
    }
    // A rotational spring at the same node removes it.
    m.add_ground_spring("rot", At::new("pile", 37.0), Dof::Theta, 1e6);
    assert!(m.assemble().unwrap().solve_static().is_ok());
}

/// Two beams joined end to end by stiff node-to-node springs behave as one cantilever of twice the length.
#[test]
fn node_to_node_springs_join_beams() {
    let props = BeamProperties::new(
        Material::from_poisson(205e9, 0.3, 7850.0),
        Section::Rectangle {
            width: 0.2,
            height: 0.4,
            shear_coefficient: None,
        },
    )
    .unwrap();
    let (l, load) = (5.0, -1e4);
    let mut m = Model::new();
    m.add_beam(BeamSpec::uniform("a", l, 0.5, Theory::Timoshenko, props));
    m.add_beam(BeamSpec::uniform("b", l, 0.5, Theory::Timoshenko, props));
    m.add_support(At::new("a", 0.0), SupportKind::Clamped);
    for dof in [Dof::U, Dof::W, Dof::Theta] {
        m.add_link_spring(
            format!("joint-{}", dof.name()),
            At::new("a", l),
            At::new("b", 0.0),
            dof,
            1e16,
        );
    }
    m.add_load(At::new("b", l), Dof::W, load);
    let asm = m.assemble().unwrap();
    let sol = asm.solve_static().unwrap();
    let tip = sol.displacement[asm.dofs.dof_at("b", l, Dof::W).unwrap()];
    let exact =
        load * (2.0 * l).powi(3) / (3.0 * props.ei()) + load * 2.0 * l / props.kga().unwrap();
    assert!(rel(tip, exact) < 1e-4, "{tip} vs {exact}");
    // The joint transmits the tip load as a shear force (compression sign: k (q_b - q_a)).
    let joint_w = sol.spring_forces[1];
    assert!(rel(joint_w.abs(), load.abs()) < 1e-6);
}

/// Uniform Euler-Bernoulli beam on a uniform foundation k per metre: with consistent foundation matrices
/// K_f = (k / mu) M_w exactly, so every free-free eigenvalue shifts by k / mu and the rigid heave mode
/// has omega^2 = k / mu; a uniform load sinks the beam rigidly by q / k.
#[test]
fn uniform_foundation_shifts_eigenvalues_and_floats_the_beam() {
    let props = BeamProperties::new(
        Material::from_poisson(205e9, 0.3, 7830.0),
        Section::General {
            area: 4.78,
            inertia: 103.8,
            shear_area: Some(2.0),
            fibre: Some(6.0),
        },
    )
    .unwrap();
    let (l, k) = (171.0, 5.77e5 * 9.81 / 171.0 * 10.0);
    let build = |foundation: bool| {
        let mut m = Model::new();
        m.add_beam(BeamSpec::uniform(
            "hull",
            l,
            3.0,
            Theory::EulerBernoulli,
            props,
        ));
        if foundation {
            m.add_foundation(Foundation {
                name: "c33".into(),
                beam: "hull".into(),
                dof: Dof::W,
                stations: vec![0.0, 40.0, 171.0],
                stiffness: vec![k, k, k],
                damping: vec![],
                mass: vec![],
            });
        }
        // Axial restraint so that only u is fixed.
        m.add_ground_spring("surge", At::new("hull", 85.5), Dof::U, 1e6);
        m.assemble().unwrap()
    };
    let bare = build(false).modal(5).unwrap();
    let floating = build(true).modal(5).unwrap();
    let mu = props.mass_per_length();
    assert_eq!(bare.rigid_count, 2);
    assert_eq!(floating.rigid_count, 0);
    // Bare: two rigid (heave, pitch), then the surge spring mode and the bending modes.
    let shift = k / mu;
    // Heave and pitch of the floating beam both sit at omega^2 = k / mu (the surge spring mode is lower).
    let rigid_like = floating
        .modes
        .iter()
        .filter(|m| rel(m.eigenvalue, shift) < 1e-8)
        .count();
    assert_eq!(
        rigid_like,
        2,
        "{:?}",
        floating
            .modes
            .iter()
            .map(|m| m.eigenvalue)
            .collect::<Vec<_>>()
    );
    let first_bending_bare = bare
        .modes
        .iter()
        .find(|m| !m.rigid && m.eigenvalue > 1.0)
        .unwrap()
        .eigenvalue;
    assert!(floating
        .modes
        .iter()
        .any(|m| rel(m.eigenvalue, first_bending_bare + shift) < 1e-8));

    let q = -1e5;
    let mut m = Model::new();
    m.add_beam(BeamSpec::uniform("hull", l, 3.0, Theory::Timoshenko, props));
    m.add_foundation(Foundation {
        name: "c33".into(),
        beam: "hull".into(),
        dof: Dof::W,
        stations: vec![0.0, 171.0],
        stiffness: vec![k, k],
        damping: vec![1.0, 1.0],
        mass: vec![2.0, 2.0],
    });
    m.add_ground_spring("surge", At::new("hull", 85.5), Dof::U, 1e6);
    m.add_distributed_load("hull", 0.0, l, Dof::W, q, q);
    let asm = m.assemble().unwrap();
    let sol = asm.solve_static().unwrap();
    for &g in &asm.dofs.beam_dofs(0, Dof::W) {
        assert!(rel(sol.displacement[g], q / k) < 1e-8);
    }
    // Bending moment vanishes for a rigidly sinking beam.
    assert!(sol.max_abs_moment() < 1e-6 * q.abs() * l * l);
}

/// A foundation varying linearly between stations integrates exactly: the heave stiffness of the
/// assembled foundation (1^T K_f 1 over w) equals the integral of k(x).
#[test]
fn varying_foundation_integrates_station_values() {
    let props = monopile();
    let mut m = Model::new();
    m.add_beam(BeamSpec::uniform(
        "hull",
        100.0,
        7.0,
        Theory::Timoshenko,
        props,
    ));
    let stations = vec![0.0, 10.0, 55.0, 100.0];
    let k = vec![0.0, 3e5, 1e5, 2e5];
    m.add_foundation(Foundation {
        name: "c33".into(),
        beam: "hull".into(),
        dof: Dof::W,
        stations: stations.clone(),
        stiffness: k.clone(),
        damping: vec![],
        mass: k.clone(),
    });
    let asm = m.assemble().unwrap();
    let ones: Vec<f64> = {
        let mut v = vec![0.0; asm.dofs.len()];
        for g in asm.dofs.beam_dofs(0, Dof::W) {
            v[g] = 1.0;
        }
        v
    };
    let kr = assembly::sparse_mul(&asm.restraint_stiffness, &ones);
    let total: f64 = kr.iter().zip(&ones).map(|(a, b)| a * b).sum();
    let integral: f64 = stations
        .windows(2)
        .zip(k.windows(2))
        .map(|(s, v)| 0.5 * (v[0] + v[1]) * (s[1] - s[0]))
        .sum();
    assert!(rel(total, integral) < 1e-12);
    for s in stations {
        assert!(asm.dofs.node_at(0, s).is_some());
    }
}

#[test]
fn bad_models_give_named_errors() {
    let p = monopile();
    let mut m = Model::new();
    m.add_beam(BeamSpec::uniform("pile", -3.0, 1.0, Theory::Timoshenko, p));
    assert_eq!(
        m.assemble().unwrap_err().message,
        "beam 'pile': length must be > 0, got -3"
    );
    let mut m = Model::new();
    m.add_beam(BeamSpec::uniform("pile", 74.0, 1.0, Theory::Timoshenko, p));
    m.add_support(At::new("pile", 80.0), SupportKind::Pinned);
    assert!(m
        .assemble()
        .unwrap_err()
        .message
        .contains("at = 80 is outside beam 'pile'"));
}
