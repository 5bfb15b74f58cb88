#![allow(clippy::needless_range_loop)]
//! The friction contact element in the harmonic balance: a block (DOF 0 tangential x, DOF 1 normal y)
//! pressed on a rough base by a harmonically varying normal load, with a tangential harmonic force and a
//! soft spring to ground along both coordinates (so that the mean position is determined). HBM steady
//! states against Newmark time integration of the same law (slip point carried step by step) for
//! stick-slip, stick-slip-separation and gross slip; the limits mu -> infinity (the linear model with the
//! stick stiffness k_t) and mu = 0 (frictionless); the full residual's Jacobian against finite
//! differences; and a frequency continuation whose Hill stability Newmark confirms.
use shipcargo_hbm::newmark::{HarmonicLoad, NewmarkSystem};
use shipcargo_hbm::*;
use std::sync::Arc;

const M: f64 = 1.0;
/// springs to ground along x and y [N/m]
const KX: f64 = 1.0;
const KY: f64 = 50.0;
/// dashpots to ground along x and y [N s/m]
const DX: f64 = 0.1;
const DY: f64 = 1.0;
const KN: f64 = 100.0;
const KT: f64 = 20.0;

/// Loads: normal N0 + N1 cos(w t) pressing into the contact, tangential T1 sin(w t).
#[derive(Clone, Copy)]
struct Case {
    mu: f64,
    n0: f64,
    n1: f64,
    t1: f64,
}

fn contact(mu: f64) -> FrictionContact {
    FrictionContact {
        normal_stiffness: KN,
        tangential_stiffness: KT,
        friction: mu,
        gap: 0.0,
    }
}

fn element(mu: f64, law: FrictionLaw) -> FrictionElement {
    FrictionElement {
        law,
        ..FrictionElement::coulomb(contact(mu), vec![0.0, 1.0], vec![1.0, 0.0])
    }
}

type Dense = Vec<Vec<f64>>;

/// (mass, damping, stiffness) of the linear part.
fn matrices() -> (Dense, Dense, Dense) {
    (
        vec![vec![M, 0.0], vec![0.0, M]],
        vec![vec![DX, 0.0], vec![0.0, DY]],
        vec![vec![KX, 0.0], vec![0.0, KY]],
    )
}

fn excitation(c: Case) -> Excitation {
    let z = |re: f64, im: f64| Complex64::new(re, im);
    Excitation {
        // k = 1: Fc - i Fs, F_x = T1 sin, F_y = N1 cos
        force: vec![
            (0, vec![z(0.0, 0.0), z(c.n0, 0.0)]),
            (1, vec![z(0.0, -c.t1), z(c.n1, 0.0)]),
        ],
        ..Default::default()
    }
}

fn problem(
    c: Case,
    law: FrictionLaw,
    h: usize,
    formulation: Formulation,
    extra: Vec<NonlinearElement>,
) -> HbmProblem {
    let (m, d, k) = matrices();
    let mut s = HbmSettings::new(h);
    s.samples = (64 * h).next_power_of_two();
    s.formulation = formulation;
    HbmProblem::new(
        Arc::new(ConstantMdk::from_dense(&m, &d, &k).unwrap()),
        extra,
        &excitation(c),
        s,
    )
    .unwrap()
    .with_friction(vec![element(c.mu, law)])
    .unwrap()
}

fn newmark() -> NewmarkSystem {
    let (m, d, k) = matrices();
    let mat = |a: &Vec<Vec<f64>>| faer::Mat::<f64>::from_fn(2, 2, |i, j| a[i][j]);
    NewmarkSystem {
        mass: mat(&m),
        damping: mat(&d),
        stiffness: mat(&k),
        elements: Vec::new(),
    }
}

fn load(c: Case, omega: f64) -> HarmonicLoad {
    HarmonicLoad {
        omega,
        mean: vec![0.0, c.n0],
        harmonics: vec![(1, vec![0.0, c.n1], vec![c.t1, 0.0])],
    }
}

/// Newmark of the friction model from the state `start` = (q, q') at T/`steps` over `periods` periods, the
/// slip point starting at q_x (the tangential spring unstressed): per DOF, the samples of the last period.
fn newmark_last_period(
    nm: &NewmarkSystem,
    friction: &[FrictionElement],
    c: Case,
    omega: f64,
    (q0, v0): (&[f64], &[f64]),
    steps: usize,
    periods: usize,
) -> Vec<Vec<f64>> {
    let period = 2.0 * std::f64::consts::PI / omega;
    let total = periods * steps;
    let mut tail = vec![Vec::new(); 2];
    let mut k = 0usize;
    let mut slip_points = vec![q0[0]];
    nm.integrate_friction(
        friction,
        &mut slip_points,
        &load(c, omega),
        q0,
        v0,
        period / steps as f64,
        total,
        &mut |_, q, _| {
            if k >= total - steps {
                for i in 0..2 {
                    tail[i].push(q[i]);
                }
            }
            k += 1;
        },
    )
    .unwrap();
    tail
}

/// Per DOF: max |q| over the period and the amplitudes |Q_k| of harmonics 0..=3, from samples of one
/// period.
fn measures(samples: &[Vec<f64>]) -> Vec<(f64, Vec<f64>)> {
    let n = samples[0].len();
    let b = FourierBasis::new(3, n).unwrap();
    samples
        .iter()
        .map(|s| {
            let mut c = vec![0.0; 7];
            b.analyze(s, &mut c);
            let amps = (0..=3)
                .map(|k| {
                    if k == 0 {
                        c[0].abs()
                    } else {
                        c[2 * k - 1].hypot(c[2 * k])
                    }
                })
                .collect();
            (s.iter().fold(0.0f64, |m, v| m.max(v.abs())), amps)
        })
        .collect()
}

/// The HBM orbit at `omega` and Newmark run to its steady state from the HBM orbit's start
/// (T/`steps`, `periods` periods): the largest difference of the peaks and harmonic amplitudes
/// relative to each DOF's peak, and the fractions of the period (HBM) open and slipping.
fn compare(c: Case, omega: f64, h: usize, periods: usize) -> (f64, f64, f64, Solution) {
    compare_law(c, FrictionLaw::Coulomb, omega, h, periods)
}

fn compare_law(
    c: Case,
    law: FrictionLaw,
    omega: f64,
    h: usize,
    periods: usize,
) -> (f64, f64, f64, Solution) {
    // Newton from the linear response for a closed contact; with separation, from the orbits of
    // growing normal load amplitudes (the impacts at recontact make the cold start fail)
    let mut start: Option<Vec<f64>> = None;
    let mut n1 = 0.8;
    while n1 < c.n1 {
        let p = problem(Case { n1, ..c }, law, h, Formulation::Condensed, Vec::new());
        start = Some(
            p.solve(omega, 1.0, start.as_deref())
                .unwrap_or_else(|e| panic!("N1 = {n1}: {e}"))
                .unknowns,
        );
        n1 += 0.1;
    }
    let p = problem(c, law, h, Formulation::Condensed, Vec::new());
    let sol = p.solve(omega, 1.0, start.as_deref()).unwrap();
    let steps = 4096;
    let ts = time::reconstruct(&p, omega, &sol.coefficients, steps).unwrap();
    let phases = {
        let el = &p.friction()[0];
        el.contact.periodic(&ts.g[0], &ts.g[1], 0.0).phase
    };
    let open = phases
        .iter()
        .filter(|x| **x == friction::FrictionPhase::Open)
        .count() as f64
        / steps as f64;
    let slip = phases
        .iter()
        .filter(|x| {
            matches!(
                x,
                friction::FrictionPhase::SlipPositive | friction::FrictionPhase::SlipNegative
            )
        })
        .count() as f64
        / steps as f64;
    let q0: Vec<f64> = ts.q.iter().map(|q| q[0]).collect();
    let v0: Vec<f64> = ts.qdot.iter().map(|q| q[0]).collect();
    let tail = newmark_last_period(
        &newmark(),
        p.friction(),
        c,
        omega,
        (&q0, &v0),
        steps,
        periods,
    );
    let (a, b) = (measures(&ts.q), measures(&tail));
    let mut worst = 0.0f64;
    for i in 0..2 {
        let scale = a[i].0;
        worst = worst.max((a[i].0 - b[i].0).abs() / scale);
        for kk in 0..=3 {
            worst = worst.max((a[i].1[kk] - b[i].1[kk]).abs() / scale);
        }
        println!(
            "dof {i}: HBM peak {:.6} amps {:?}; Newmark peak {:.6} amps {:?}",
            a[i].0, a[i].1, b[i].0, b[i].1
        );
    }
    (worst, open, slip, sol)
}

#[test]
fn stick_slip_with_contact_closed_matches_newmark() {
    let c = Case {
        mu: 0.3,
        n0: 1.0,
        n1: 0.3,
        t1: 0.22,
    };
    let (worst, open, slip, _) = compare(c, 0.7, 15, 60);
    println!("stick-slip: open {open:.3}, slipping {slip:.3}, worst {worst:.2e}");
    assert_eq!(open, 0.0);
    assert!(slip > 0.05 && slip < 0.7, "slipping {slip}");
    assert!(worst < 1e-2, "{worst}");
}

#[test]
fn stick_slip_separation_matches_newmark() {
    let c = Case {
        mu: 0.3,
        n0: 1.0,
        n1: 1.5,
        t1: 0.32,
    };
    let (worst, open, slip, _) = compare(c, 0.7, 30, 60);
    println!("stick-slip-separation: open {open:.3}, slipping {slip:.3}, worst {worst:.2e}");
    assert!(open > 0.1 && open < 0.5, "open {open}");
    assert!(slip > 0.05, "slipping {slip}");
    assert!(worst < 1e-2, "{worst}");
}

/// The regularised law f_t = mu f_n tanh(g_t' / v_s) (velocity dependent, no history) in both methods.
#[test]
fn regularized_law_matches_newmark() {
    let c = Case {
        mu: 0.3,
        n0: 1.0,
        n1: 0.3,
        t1: 0.22,
    };
    let law = FrictionLaw::Regularized {
        velocity_scale: 0.01,
    };
    let (worst, _, _, _) = compare_law(c, law, 0.7, 21, 60);
    println!("regularized: worst {worst:.2e}");
    assert!(worst < 1e-2, "{worst}");
}

#[test]
fn gross_slip_matches_newmark() {
    let c = Case {
        mu: 0.3,
        n0: 1.0,
        n1: 0.3,
        t1: 2.0,
    };
    let (worst, open, slip, _) = compare(c, 0.7, 15, 60);
    println!("gross slip: open {open:.3}, slipping {slip:.3}, worst {worst:.2e}");
    assert_eq!(open, 0.0);
    assert!(slip > 0.9, "slipping {slip}");
    assert!(worst < 1e-2, "{worst}");
}

/// Harmonic k of the linear diagonal model with stiffnesses (kx, ky): Q_k = F_k / (k_i - (k w)^2 M + i k w
/// D_i), as (cos, sin) coefficients per DOF.
fn linear_response(c: Case, omega: f64, kx: f64, ky: f64) -> [[f64; 3]; 2] {
    let mut out = [[0.0; 3]; 2];
    let f = [
        [Complex64::new(0.0, 0.0), Complex64::new(0.0, -c.t1)],
        [Complex64::new(c.n0, 0.0), Complex64::new(c.n1, 0.0)],
    ];
    for (i, (kk, dd)) in [(kx, DX), (ky, DY)].into_iter().enumerate() {
        out[i][0] = f[i][0].re / kk;
        let z = Complex64::new(kk - omega * omega * M, omega * dd);
        let q = f[i][1] / z;
        out[i][1] = q.re;
        out[i][2] = -q.im;
    }
    out
}

fn assert_linear(sol: &Solution, n: usize, expect: [[f64; 3]; 2], tol: f64, what: &str) {
    let mut worst = 0.0f64;
    let scale = expect.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    for i in 0..2 {
        for b in 0..3 {
            worst = worst.max((sol.coefficients[b * n + i] - expect[i][b]).abs() / scale);
        }
    }
    // no higher harmonics
    for b in 3..sol.coefficients.len() / n {
        for i in 0..2 {
            worst = worst.max(sol.coefficients[b * n + i].abs() / scale);
        }
    }
    println!("{what}: largest coefficient error {worst:.2e} of the largest");
    assert!(worst < tol, "{what}: {worst:e}");
}

#[test]
fn large_friction_sticks_and_equals_the_linear_model() {
    let c = Case {
        mu: 1e6,
        n0: 1.0,
        n1: 0.3,
        t1: 0.5,
    };
    let omega = 0.7;
    for formulation in [Formulation::Condensed, Formulation::Full] {
        let p = problem(c, FrictionLaw::Coulomb, 7, formulation, Vec::new());
        let sol = p.solve(omega, 1.0, None).unwrap();
        assert_linear(
            &sol,
            2,
            linear_response(c, omega, KX + KT, KY + KN),
            1e-8,
            &format!("mu = 1e6, {formulation:?}"),
        );
    }
}

#[test]
fn zero_friction_equals_the_frictionless_model() {
    let c = Case {
        mu: 0.0,
        n0: 1.0,
        n1: 0.3,
        t1: 0.5,
    };
    let omega = 0.7;
    for formulation in [Formulation::Condensed, Formulation::Full] {
        let p = problem(c, FrictionLaw::Coulomb, 7, formulation, Vec::new());
        let sol = p.solve(omega, 1.0, None).unwrap();
        assert_linear(
            &sol,
            2,
            linear_response(c, omega, KX, KY + KN),
            1e-8,
            &format!("mu = 0, {formulation:?}"),
        );
        let fd = p.frequency_data(omega).unwrap();
        let forces = p.element_forces(&fd, &sol.unknowns, 1.0);
        // to the FFT's round-off of the normal force
        let normal = forces[0][0].abs();
        assert!(
            forces[1].iter().all(|f| f.abs() < 1e-15 * normal),
            "{:?}",
            forces[1]
        );
    }
}

/// The Jacobians of the full and the condensed residual with a friction contact (stick, slip and open
/// samples in the period) against central differences, alone and after a single-coordinate element (a
/// cubic spring across both DOFs: the contact's coordinates then come second and third).
#[test]
fn jacobians_match_finite_differences() {
    let c = Case {
        mu: 0.3,
        n0: 1.0,
        n1: 1.5,
        t1: 0.32,
    };
    let omega = 0.7;
    for law in [
        FrictionLaw::Coulomb,
        FrictionLaw::Regularized {
            velocity_scale: 0.05,
        },
    ] {
        for (formulation, extra) in [
            (Formulation::Full, false),
            (Formulation::Condensed, false),
            (Formulation::Full, true),
            (Formulation::Condensed, true),
        ] {
            let extra = if extra {
                vec![NonlinearElement {
                    law: Law::Cubic { stiffness: 50.0 },
                    direction: vec![1.0, 0.3],
                    gap: 0.0,
                }]
            } else {
                Vec::new()
            };
            let with_extra = !extra.is_empty();
            let p = problem(c, law, 5, formulation, extra);
            let mut fd = p.frequency_data(omega).unwrap();
            // a point off the solution: the linear response with a tangential offset
            let mut x = p.linear_guess(&fd, 1.0);
            for (i, v) in x.iter_mut().enumerate() {
                *v += 1e-3 * ((i * 7 % 11) as f64 - 5.0);
            }
            let ev = p.eval(&mut fd, &x, 1.0, true);
            let jac = ev.jacobian.unwrap();
            let scale_x = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let h = 1e-7 * scale_x;
            let mut worst = 0.0f64;
            let jmax = (0..jac.nrows())
                .flat_map(|i| (0..jac.ncols()).map(move |j| (i, j)))
                .fold(0.0f64, |m, (i, j)| m.max(jac[(i, j)].abs()));
            for j in 0..x.len() {
                let (mut xp, mut xm) = (x.clone(), x.clone());
                xp[j] += h;
                xm[j] -= h;
                let rp = p.eval(&mut fd, &xp, 1.0, false).residual;
                let rm = p.eval(&mut fd, &xm, 1.0, false).residual;
                for i in 0..x.len() {
                    let d = (rp[i] - rm[i]) / (2.0 * h);
                    worst = worst.max((d - jac[(i, j)]).abs() / jmax);
                }
            }
            println!("{law:?} {formulation:?} (cubic spring too: {with_extra}): Jacobian error {worst:.2e} of the largest entry");
            assert!(worst < 1e-5, "{law:?} {formulation:?}: {worst:e}");
        }
    }
}

const EXAMPLE: &str = include_str!("../../../data/examples/hbm-2dof-friction-contact.toml");

/// The example TOML builds the same problem as the library calls and its continuation runs through the
/// whole range.
#[test]
fn example_spec_runs_and_equals_the_library_problem() {
    let spec = SystemSpec::from_toml_str(EXAMPLE).unwrap();
    assert_eq!(spec.elements().len(), 0);
    assert_eq!(spec.friction(), vec![element(0.3, FrictionLaw::Coulomb)]);
    let c = Case {
        mu: 0.3,
        n0: 1.0,
        n1: 0.3,
        t1: 0.22,
    };
    let omega = 0.7;
    let from_spec = spec.build().unwrap().solve(omega, 1.0, None).unwrap();
    let direct = problem(
        c,
        FrictionLaw::Coulomb,
        15,
        Formulation::Condensed,
        Vec::new(),
    )
    .solve(omega, 1.0, None)
    .unwrap();
    let scale = direct
        .coefficients
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    for (a, b) in from_spec.coefficients.iter().zip(&direct.coefficients) {
        assert!((a - b).abs() <= 1e-9 * scale, "{a} vs {b}");
    }
    let branch = spec.run(&mut |_| true).unwrap();
    println!(
        "{} points, note {:?}, termination {:?}",
        branch.points.len(),
        branch.stability_note,
        branch.termination
    );
    assert!(branch.complete(), "{:?}", branch.termination);
}

/// Bad friction contact input is reported with the field and the value.
#[test]
fn bad_friction_input_names_the_field() {
    let with = |from: &str, to: &str| {
        assert!(EXAMPLE.contains(from), "{from}");
        SystemSpec::from_toml_str(&EXAMPLE.replace(from, to))
            .unwrap_err()
            .to_string()
    };
    for (from, to, needle) in [
        ("friction = 0.3", "friction = -0.1", "nonlinear[0].friction"),
        ("friction = 0.3", "friction = nan", "nonlinear[0].friction"),
        (
            "tangential_stiffness = 20.0",
            "tangential_stiffness = -2.5",
            "nonlinear[0].tangential_stiffness",
        ),
        (
            "tangential_stiffness = 20.0",
            "tangential_stiffness = inf",
            "nonlinear[0].tangential_stiffness",
        ),
        (
            "law = \"coulomb\"",
            "law = \"regularized\"",
            "nonlinear[0].velocity_scale",
        ),
        (
            "law = \"coulomb\"",
            "law = \"regularized\"\nvelocity_scale = -0.01",
            "nonlinear[0].velocity_scale",
        ),
        (
            "tangent = [1.0, 0.0]",
            "tangent = [1.0, 0.0, 0.0]",
            "nonlinear[0].tangent",
        ),
        (
            "normal = [0.0, 1.0]",
            "normal = [1.0]",
            "nonlinear[0].normal",
        ),
        ("gap = 0.0", "gap = inf", "nonlinear[0].gap"),
    ] {
        let e = with(from, to);
        println!("{to}: {e}");
        assert!(e.contains(needle), "{to}: {e}");
        let value = to.rsplit(" = ").next().unwrap();
        if !to.contains('[') && to != "law = \"regularized\"" {
            assert!(
                e.to_lowercase().contains(value),
                "{to}: {e} does not name {value}"
            );
        }
    }
}

/// The smallest singular value of the Hill pencil Q(s) = s^2 Mt + s Ct + J at the complex exponent s, over
/// its largest: J the full balance's Jacobian at the full unknowns q, Mt = I (x) M, Ct = 2 Nabla (x) M +
/// I (x) D (the Coulomb law has no velocity part). Zero where s is an exponent of the pencil.
fn pencil_singularity(
    full: &HbmProblem,
    fd: &mut problem::FrequencyData,
    q: &[f64],
    s: Complex64,
) -> f64 {
    let (m, d, _) = matrices();
    let nc = 2;
    let nco = full.basis().n_coef();
    let nx = nc * nco;
    let j = full.eval_full(fd, q, 1.0, true).jacobian.unwrap();
    let nab = full.basis().derivative_matrix(fd.omega);
    let mut ct = vec![0.0; nx * nx];
    for b in 0..nco {
        for i in 0..nc {
            for jj in 0..nc {
                ct[(b * nc + i) * nx + b * nc + jj] += d[i][jj];
                for b2 in 0..nco {
                    ct[(b * nc + i) * nx + b2 * nc + jj] += 2.0 * nab[b * nco + b2] * m[i][jj];
                }
            }
        }
    }
    let qs = faer::Mat::<faer::c64>::from_fn(nx, nx, |r, c| {
        let mt = if r % nc == c % nc && r / nc == c / nc {
            m[r % nc][c % nc]
        } else {
            0.0
        };
        let v = s * s * mt + s * ct[r * nx + c] + j[(r, c)];
        faer::c64::new(v.re, v.im)
    });
    let sv = qs.singular_values().unwrap();
    sv[sv.len() - 1] / sv[0]
}

/// A frequency continuation of the example through the slip resonance with Hill stability by the fast
/// method (the continuation's default): every point gets a verdict, the dense Hill method gives the same
/// verdicts, every exponent the fast method reports is an exponent of the dense pencil, and Newmark
/// started 2 % off the HBM orbit of stable points returns to it. (The Coulomb law's pencil has many real
/// exponents, so the dense method's selection by smallest |Im| and the fast method's search around its
/// shift may report different members of the spectrum; their critical exponents then differ.)
#[test]
fn continuation_with_stability_agrees_with_dense_hill_and_newmark() {
    let spec = SystemSpec::from_toml_str(EXAMPLE).unwrap();
    let problem = spec.build().unwrap();
    let settings = spec.continuation.clone().unwrap();
    let branch = continue_branch(&problem, &settings, &mut |_| true).unwrap();
    assert!(branch.complete(), "{:?}", branch.termination);
    assert!(
        branch.stability_note.is_none(),
        "{:?}",
        branch.stability_note
    );
    let n = branch.points.len();
    assert!(branch.points.iter().all(|p| p.stable.is_some()));
    let stable = branch
        .points
        .iter()
        .filter(|p| p.stable == Some(true))
        .count();
    println!(
        "{n} points, {stable} stable, {} stability changes",
        branch.stability_changes.len()
    );
    let full = problem.with_formulation(Formulation::Full).unwrap();
    let nm = newmark();
    let c = Case {
        mu: 0.3,
        n0: 1.0,
        n1: 0.3,
        t1: 0.22,
    };
    let mut worst_exp = 0.0f64;
    let mut worst_orbit = 0.0f64;
    let mut checked = 0;
    for idx in [n / 6, n / 3, n / 2, 2 * n / 3, 5 * n / 6] {
        let pt = &branch.points[idx];
        let omega = pt.omega;
        let mut fd = problem.frequency_data(omega).unwrap();
        let x = problem.unknowns_from_coefficients(&pt.coefficients);
        let q = problem.to_full_unknowns(&fd, &x, 1.0);
        let dense = stability::hill(&full, &mut fd, &q, 1.0).unwrap();
        let fast = pt.floquet_exponents.as_ref().unwrap();
        let fast_critical = fast.iter().fold(f64::NEG_INFINITY, |m: f64, e| m.max(e.0));
        println!(
            "omega {omega:.4}: fast stable {:?} critical Re {fast_critical:.3e}; dense stable {} critical {:?}",
            pt.stable, dense.stable, dense.critical
        );
        println!("  fast {fast:?}\n  dense {:?}", dense.exponents);
        assert_eq!(pt.stable, Some(dense.stable), "omega {omega}");
        for e in fast {
            let sing = pencil_singularity(&full, &mut fd, &q, Complex64::new(e.0, e.1));
            worst_exp = worst_exp.max(sing);
        }
        if !dense.stable {
            continue;
        }
        // Newmark from the orbit perturbed by 2 %
        let steps = 2048;
        let ts = time::reconstruct(&problem, omega, &pt.coefficients, steps).unwrap();
        let q0: Vec<f64> = ts.q.iter().map(|q| 1.02 * q[0]).collect();
        let v0: Vec<f64> = ts.qdot.iter().map(|q| q[0]).collect();
        let tail = newmark_last_period(&nm, problem.friction(), c, omega, (&q0, &v0), steps, 80);
        for i in 0..2 {
            let peak = ts.q[i].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let misfit = (0..steps)
                .map(|j| (tail[i][j] - ts.q[i][j]).abs())
                .fold(0.0f64, f64::max)
                / peak;
            worst_orbit = worst_orbit.max(misfit);
        }
        checked += 1;
    }
    println!("fast exponents in the dense pencil: smallest singular value {worst_exp:.2e} of the largest; Newmark orbit misfit {worst_orbit:.2e} of the peak over {checked} stable points");
    assert!(checked >= 3, "only {checked} stable points checked");
    assert!(worst_exp < 1e-9, "{worst_exp}");
    assert!(worst_orbit < 1e-2, "{worst_orbit}");
}

/// A tangential coordinate held only by friction (no stiffness along it in the linear part): the static
/// harmonic's dynamic stiffness is singular, and the problem says so with a typed error instead of
/// returning one member of the neutral family of periodic states.
#[test]
fn tangent_held_only_by_friction_is_reported() {
    let c = Case {
        mu: 0.3,
        n0: 1.0,
        n1: 0.3,
        t1: 0.22,
    };
    let m = vec![vec![M, 0.0], vec![0.0, M]];
    let d = vec![vec![DX, 0.0], vec![0.0, DY]];
    let k = vec![vec![0.0, 0.0], vec![0.0, KY]];
    for formulation in [Formulation::Condensed, Formulation::Full] {
        let mut s = HbmSettings::new(7);
        s.formulation = formulation;
        let p = HbmProblem::new(
            Arc::new(ConstantMdk::from_dense(&m, &d, &k).unwrap()),
            Vec::new(),
            &excitation(c),
            s,
        )
        .and_then(|p| p.with_friction(vec![element(c.mu, FrictionLaw::Coulomb)]))
        .and_then(|p| p.solve(0.7, 1.0, None).map(|_| ()));
        let e = p.unwrap_err();
        println!("{formulation:?}: {e}");
        assert!(matches!(e, HbmError::Singular { harmonic: 0, .. }), "{e:?}");
    }
}

/// A friction contact that leaves its normal force to a unilateral spring of the model
/// (`applies_normal_force = false`) and its stick spring to the linear part (`stick_spring_in_linear_part`,
/// the element adds f_t - k_t g_t) is the same contact: the stick-slip orbit of both forms agrees.
#[test]
fn shared_normal_force_and_stick_spring_give_the_same_orbit() {
    let c = Case {
        mu: 0.3,
        n0: 1.0,
        n1: 0.3,
        t1: 0.22,
    };
    let (omega, h) = (0.7, 15);
    let alone = problem(
        c,
        FrictionLaw::Coulomb,
        h,
        Formulation::Condensed,
        Vec::new(),
    );
    let a = alone.solve(omega, 1.0, None).unwrap();
    let (m, d, mut k) = matrices();
    k[0][0] += KT;
    let mut el = element(c.mu, FrictionLaw::Coulomb);
    el.applies_normal_force = false;
    el.stick_spring_in_linear_part = true;
    for formulation in [Formulation::Condensed, Formulation::Full] {
        let mut s = HbmSettings::new(h);
        s.samples = (64 * h).next_power_of_two();
        s.formulation = formulation;
        let normal = NonlinearElement {
            law: Law::Unilateral { stiffness: KN },
            direction: vec![0.0, 1.0],
            gap: 0.0,
        };
        let shared = HbmProblem::new(
            Arc::new(ConstantMdk::from_dense(&m, &d, &k).unwrap()),
            vec![normal],
            &excitation(c),
            s,
        )
        .unwrap()
        .with_friction(vec![el.clone()])
        .unwrap();
        let b = shared.solve(omega, 1.0, None).unwrap();
        let scale = a.coefficients.iter().fold(0.0f64, |x, v| x.max(v.abs()));
        let diff = (a.coefficients.iter().zip(&b.coefficients))
            .fold(0.0f64, |x, (p, q)| x.max((p - q).abs()))
            / scale;
        println!("{formulation:?}: shared normal force and stick spring against the contact alone: {diff:.2e}");
        assert!(diff < 1e-8, "{diff}");
    }
}
