#![allow(clippy::needless_range_loop)]
//! The fast Hill stability (reduced basis + shift-invert Arnoldi, `StabilityMethod::ShiftInvert`) against
//! the dense Hill matrix: identical verdicts and critical exponents on the 2-DOF contact examples (no
//! reduction below 41 free DOFs), the same verdicts on a 45-DOF chain with three contacts and a 120-DOF
//! chain with twelve contacts where the basis is reduced, and a frequency-dependent twin of a constant
//! linear part.
use shipcargo_hbm::faer::sparse::SymbolicSparseColMat;
use shipcargo_hbm::linear::sparse_from_triplets;
use shipcargo_hbm::*;
use std::sync::Arc;

#[path = "../examples/support/chain.rs"]
mod support;

fn spec(name: &str) -> SystemSpec {
    let path = format!("{}/../../data/examples/{name}", env!("CARGO_MANIFEST_DIR"));
    SystemSpec::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn critical(p: &BranchPoint) -> f64 {
    p.floquet_exponents
        .as_ref()
        .unwrap()
        .iter()
        .fold(f64::NEG_INFINITY, |m, e| m.max(e.0))
}

fn both(problem: &HbmProblem, settings: &ContinuationSettings) -> (Branch, Branch) {
    let mut s = settings.clone();
    s.stability = true;
    s.stability_method = StabilityMethod::ShiftInvert;
    let fast = continue_branch(problem, &s, &mut |_| true).unwrap();
    s.stability_method = StabilityMethod::Hill;
    let dense = continue_branch(problem, &s, &mut |_| true).unwrap();
    assert!(fast.stability_note.is_none(), "{:?}", fast.stability_note);
    assert!(dense.stability_note.is_none(), "{:?}", dense.stability_note);
    assert_eq!(fast.points.len(), dense.points.len());
    (fast, dense)
}

#[test]
fn fast_hill_equals_dense_hill_on_the_two_dof_contact_examples() {
    for name in [
        "hbm-2dof-nlvib-unilateral.toml",
        "hbm-2dof-unilateral-contact.toml",
    ] {
        let sp = spec(name);
        let problem = sp.build().unwrap();
        let (fast, dense) = both(&problem, sp.continuation.as_ref().unwrap());
        let mut worst = 0.0f64;
        for (a, b) in fast.points.iter().zip(dense.points.iter()) {
            assert_eq!(a.stable, b.stable, "{name} at omega {}", a.omega);
            let d = (critical(a) - critical(b)).abs();
            worst = worst.max(d);
            assert!(
                d < 1e-9 * a.omega,
                "{name} at omega {}: {} vs {}",
                a.omega,
                critical(a),
                critical(b)
            );
        }
        let kinds = |b: &Branch| -> Vec<(f64, Bifurcation, bool)> {
            b.stability_changes
                .iter()
                .map(|c| (c.omega, c.kind, c.becomes_stable))
                .collect()
        };
        assert_eq!(kinds(&fast), kinds(&dense), "{name}");
        let n_unstable = fast
            .points
            .iter()
            .filter(|p| p.stable == Some(false))
            .count();
        println!(
            "{name}: {} points ({n_unstable} unstable), {} stability changes, max |critical difference| {worst:.1e}; stability {:.3} s fast, {:.3} s dense",
            fast.points.len(),
            fast.stability_changes.len(),
            fast.timings.stability_s,
            dense.timings.stability_s
        );
        assert!(n_unstable > 10);
        println!(
            "VALIDATION|hbm|reduced-basis shift-invert Hill vs dense Hill, {name}: {} points, {n_unstable} unstable|dense Hill matrix on all free DOFs|same verdicts and stability changes; critical exponents to {worst:.1e}|1e-9 omega|hbm/tests/stability_fast.rs::fast_hill_equals_dense_hill_on_the_two_dof_contact_examples",
            fast.points.len()
        );
    }
    // The NLvib example passes fold, period-doubling and Neimark-Sacker regions.
    let sp = spec("hbm-2dof-nlvib-unilateral.toml");
    let b = sp.run(&mut |_| true).unwrap();
    for kind in [
        Bifurcation::Fold,
        Bifurcation::PeriodDoubling,
        Bifurcation::NeimarkSacker,
    ] {
        assert!(
            b.stability_changes.iter().any(|c| c.kind == kind),
            "{kind:?} missing"
        );
    }
}

/// Fixed-fixed chain of `n` unit masses, springs `k`, damping 0.01 M + 0.002 K, unilateral springs at
/// three DOFs, force on one DOF.
fn chain(n: usize, k: f64, h: usize) -> HbmProblem {
    let (mut tm, mut td, mut tk) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..n {
        tm.push((i, i, 1.0));
        tk.push((i, i, 2.0 * k));
        td.push((i, i, 0.01 + 0.002 * 2.0 * k));
        if i + 1 < n {
            for (a, b) in [(i, i + 1), (i + 1, i)] {
                tk.push((a, b, -k));
                td.push((a, b, -0.002 * k));
            }
        }
    }
    let lin = ConstantMdk::from_sparse(
        &sparse_from_triplets(n, &tm).unwrap(),
        &sparse_from_triplets(n, &td).unwrap(),
        &sparse_from_triplets(n, &tk).unwrap(),
    )
    .unwrap();
    let elements = [n / 4, n / 2, 3 * n / 4]
        .iter()
        .map(|&d| {
            let mut w = vec![0.0; n];
            w[d] = 1.0;
            NonlinearElement {
                law: Law::Unilateral { stiffness: 2.0 * k },
                direction: w,
                gap: 0.6,
            }
        })
        .collect();
    let mut f = vec![Complex64::new(0.0, 0.0); n];
    f[n / 3] = Complex64::new(0.05 * k / n as f64, 0.0);
    let mut s = HbmSettings::new(h);
    s.samples = 128;
    HbmProblem::new(
        Arc::new(lin),
        elements,
        &Excitation {
            force: vec![(1, f)],
            ..Default::default()
        },
        s,
    )
    .unwrap()
}

#[test]
fn reduced_basis_keeps_the_dense_verdicts_on_a_45_dof_chain() {
    let problem = chain(45, 400.0, 4);
    let settings = ContinuationSettings {
        from: 1.4,
        to: 0.7,
        step: 0.02,
        max_points: 30,
        ..Default::default()
    };
    let (fast, dense) = both(&problem, &settings);
    let basis = fast.stability_basis.clone().unwrap();
    println!("basis {basis:?}");
    assert!(basis.size < 45, "the basis must be reduced: {basis:?}");
    let mut worst = 0.0f64;
    let mut agree = 0;
    for (a, b) in fast.points.iter().zip(dense.points.iter()) {
        let (ca, cb) = (critical(a), critical(b));
        worst = worst.max((ca - cb).abs());
        if a.stable == b.stable {
            agree += 1;
        }
        println!(
            "omega {:.4} fast {:?} {ca:.4e} dense {:?} {cb:.4e}",
            a.omega, a.stable, b.stable
        );
    }
    println!(
        "{} points, {agree} same verdict, max |critical difference| {worst:.2e}; changes fast {} dense {}",
        fast.points.len(),
        fast.stability_changes.len(),
        dense.stability_changes.len()
    );
    assert_eq!(agree, fast.points.len());
    assert!(dense.points.iter().any(|p| p.stable == Some(false)));
}

/// A frequency-dependent twin of a constant linear part: structural mass and damping M - A, D - B plus
/// "hydrodynamic" A, B handed out through `mass_damping_at` only (no constant `mass_values`), with A, B
/// constant here, so Z_k is the same as the constant part's.
struct Twin {
    inner: ConstantMdk,
    m_s: Vec<f64>,
    d_s: Vec<f64>,
    a: Vec<f64>,
    b: Vec<f64>,
}

impl Twin {
    fn new(inner: ConstantMdk) -> Self {
        let m = inner.mass_values().unwrap();
        let d = inner.damping_values().unwrap();
        let a: Vec<f64> = m.iter().map(|v| 0.3 * v).collect();
        let b: Vec<f64> = d.iter().map(|v| 0.6 * v).collect();
        Self {
            m_s: m.iter().zip(a.iter()).map(|(m, a)| m - a).collect(),
            d_s: d.iter().zip(b.iter()).map(|(d, b)| d - b).collect(),
            a,
            b,
            inner,
        }
    }
}

impl LinearPart for Twin {
    fn n_dof(&self) -> usize {
        self.inner.n_dof()
    }
    fn pattern(&self) -> &SymbolicSparseColMat<usize> {
        self.inner.pattern()
    }
    fn values(&self, k: usize, omega: f64, out: &mut [Complex64]) {
        // Z_k = K - (k w)^2 (M_s + A(k w)) + i k w (D_s + B(k w))
        let mut z0 = vec![Complex64::new(0.0, 0.0); out.len()];
        self.inner.values(0, omega, &mut z0);
        let kw = k as f64 * omega;
        for p in 0..out.len() {
            out[p] = Complex64::new(
                z0[p].re - kw * kw * (self.m_s[p] + self.a[p]),
                kw * (self.d_s[p] + self.b[p]),
            );
        }
    }
    fn values_domega(&self, k: usize, omega: f64, out: &mut [Complex64]) {
        let kf = k as f64;
        for p in 0..out.len() {
            out[p] = Complex64::new(
                -2.0 * kf * kf * omega * (self.m_s[p] + self.a[p]),
                kf * (self.d_s[p] + self.b[p]),
            );
        }
    }
    fn mass_damping_at(&self, _k: usize, _omega: f64) -> Option<(Vec<f64>, Vec<f64>)> {
        Some((
            self.m_s
                .iter()
                .zip(self.a.iter())
                .map(|(m, a)| m + a)
                .collect(),
            self.d_s
                .iter()
                .zip(self.b.iter())
                .map(|(d, b)| d + b)
                .collect(),
        ))
    }
}

#[test]
fn frequency_dependent_twin_with_constant_coefficients_gives_the_same_verdicts() {
    let sp = spec("hbm-2dof-nlvib-unilateral.toml");
    let constant = sp.build().unwrap();
    let m = sp.system.mass.clone();
    let d = sp.system.damping.clone().unwrap();
    let k = sp.system.stiffness.clone();
    let twin_lin = Twin::new(ConstantMdk::from_dense(&m, &d, &k).unwrap());
    assert!(twin_lin.mass_values().is_none());
    let twin = HbmProblem::new(
        Arc::new(twin_lin),
        sp.elements(),
        &sp.excitation(),
        sp.hbm_settings(),
    )
    .unwrap();
    let mut settings = sp.continuation.clone().unwrap();
    settings.max_points = 110;
    for method in [StabilityMethod::ShiftInvert, StabilityMethod::Hill] {
        settings.stability_method = method;
        let a = continue_branch(&constant, &settings, &mut |_| true).unwrap();
        let b = continue_branch(&twin, &settings, &mut |_| true).unwrap();
        assert!(b.stability_note.is_none(), "{:?}", b.stability_note);
        assert_eq!(a.points.len(), b.points.len());
        let mut worst = 0.0f64;
        for (p, q) in a.points.iter().zip(b.points.iter()) {
            assert_eq!(p.stable, q.stable, "{method:?} at omega {}", p.omega);
            worst = worst.max((critical(p) - critical(q)).abs());
        }
        let n_unstable = a.points.iter().filter(|p| p.stable == Some(false)).count();
        println!(
            "{method:?}: {} points, {n_unstable} unstable, max |critical difference| {worst:.1e}",
            a.points.len()
        );
        assert!(n_unstable > 10);
        assert!(worst < 1e-6);
    }
}

#[test]
fn twelve_contact_chain_reduced_fast_hill_against_dense_hill() {
    let problem = support::chain(120, 12, 3);
    let full = problem.with_formulation(Formulation::Full).unwrap();
    let red = ReducedModel::new(&problem, 0.8, 1.0, &ReductionSettings::default()).unwrap();
    println!("basis {:?}", red.info());
    assert!(red.info().size < 120);
    let mut unstable = 0;
    for omega in [0.8, 0.85, 0.9, 0.95, 1.0] {
        let sol = problem.solve(omega, 1.0, None).unwrap();
        let mut fd = problem.frequency_data(omega).unwrap();
        let q = problem.to_full_unknowns(&fd, &sol.unknowns, 1.0);
        let dense = stability::hill(&full, &mut fd, &q, 1.0).unwrap();
        let fast = red.stability(&problem, omega, &sol.unknowns, 1.0).unwrap();
        let closed = problem
            .element_coordinates(omega, &sol.unknowns, 1.0)
            .unwrap()
            .iter()
            .filter(|g| {
                let mut x = vec![0.0; problem.basis().samples()];
                problem.basis().synthesize(g, &mut x);
                x.iter().any(|&v| v > 0.1)
            })
            .count();
        println!(
            "omega {omega}: {closed} contacts close; dense {} {:?}, fast {} {:?} (radius {:?})",
            dense.stable, dense.critical, fast.stable, fast.critical, fast.search_radius
        );
        assert_eq!(dense.stable, fast.stable, "omega {omega}");
        assert!((dense.critical.0 - fast.critical.0).abs() < 0.1 * dense.critical.0.abs() + 1e-3);
        if !dense.stable {
            unstable += 1;
        }
    }
    println!("{unstable} of 5 unstable");
}

/// A linear part that gives Z_k only (no mass/damping split).
struct ZOnly(ConstantMdk);

impl LinearPart for ZOnly {
    fn n_dof(&self) -> usize {
        self.0.n_dof()
    }
    fn pattern(&self) -> &SymbolicSparseColMat<usize> {
        self.0.pattern()
    }
    fn values(&self, k: usize, omega: f64, out: &mut [Complex64]) {
        self.0.values(k, omega, out)
    }
    fn values_domega(&self, k: usize, omega: f64, out: &mut [Complex64]) {
        self.0.values_domega(k, omega, out)
    }
}

#[test]
fn without_a_mass_damping_split_stability_is_reported_missing_not_stable() {
    let sp = spec("hbm-2dof-nlvib-unilateral.toml");
    let lin = ZOnly(
        ConstantMdk::from_dense(
            &sp.system.mass,
            sp.system.damping.as_ref().unwrap(),
            &sp.system.stiffness,
        )
        .unwrap(),
    );
    assert!(lin.mass_damping_at(1, 0.7).is_none());
    let problem = HbmProblem::new(
        Arc::new(lin),
        sp.elements(),
        &sp.excitation(),
        sp.hbm_settings(),
    )
    .unwrap();
    let mut settings = sp.continuation.clone().unwrap();
    settings.max_points = 5;
    for method in [StabilityMethod::ShiftInvert, StabilityMethod::Hill] {
        settings.stability_method = method;
        let b = continue_branch(&problem, &settings, &mut |_| true).unwrap();
        let note = b.stability_note.clone().unwrap_or_default();
        assert!(note.contains("mass_damping_at"), "{method:?}: {note}");
        assert!(b.points.iter().all(|p| p.stable.is_none()));
    }
}
