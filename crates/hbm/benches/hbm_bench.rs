#![allow(clippy::needless_range_loop)]
//! Benchmarks that print their figures (run: cargo bench -p shipcargo-hbm). Single thread (faer Par::Seq).
//! 1. the NLvib 2-DOF unilateral sweep (data/examples/hbm-2dof-nlvib-unilateral.toml: H 21, N 1024,
//!    w 0.8 -> 0.5) and its contact variant (gap 0.5, w 1.5 -> 0.7), with and without Hill stability;
//! 2. a 101-node Euler-Bernoulli beam (202 DOFs, banded) with three unilateral supports: one frequency with
//!    H = 5, and a 200-point frequency sweep with H = 20;
//! 3. (HBM_BENCH=friction) the time of one AFT evaluation with its Jacobian of a friction contact (Coulomb,
//!    both coordinates) against a unilateral contact on the same normal coordinate, at the same H and N.
use shipcargo_hbm::linear::sparse_from_triplets;
use shipcargo_hbm::*;
use std::sync::Arc;
use std::time::Instant;

#[path = "../examples/support/chain.rs"]
mod support;
use support::chain;

/// Per-part breakdown of a branch's wall time, plus the I/O of writing it (JSON to a temporary file).
fn breakdown(b: &Branch, io_s: f64) -> String {
    let t = &b.timings;
    let rest =
        t.total_s - t.aft_s - t.frequency_data_s - t.linear_solve_s - t.stability_s - t.output_s;
    format!(
        "      AFT {:.3} s, frequency data {:.3} s, linear solves {:.3} s, stability {:.3} s, output {:.3} s, rest {:.3} s, I/O {:.3} s; calls: AFT {}, frequency data {}, linear solves {}",
        t.aft_s, t.frequency_data_s, t.linear_solve_s, t.stability_s, t.output_s, rest, io_s,
        t.calls[0], t.calls[1], t.calls[2]
    )
}

fn write_out(b: &Branch) -> f64 {
    let t = Instant::now();
    let path = std::env::temp_dir().join("hbm_bench_branch.json");
    std::fs::write(&path, serde_json::to_string(b).unwrap()).unwrap();
    let _ = std::fs::remove_file(&path);
    t.elapsed().as_secs_f64()
}

fn sweep(name: &str, path: &str, stability: Option<StabilityMethod>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut spec = SystemSpec::from_toml_str(&text).unwrap();
    let c = spec.continuation.as_mut().unwrap();
    c.stability = stability.is_some();
    if let Some(m) = stability {
        c.stability_method = m;
    }
    let t = Instant::now();
    let b = spec.run(&mut |_| true).unwrap();
    let wall = t.elapsed().as_secs_f64();
    let io = write_out(&b);
    let unstable = b.points.iter().filter(|p| p.stable == Some(false)).count();
    println!(
        "{name:<38} stability={:<12}: {:>8.3} s wall, {:>4} points ({unstable} unstable, {} changes), {:>5} Newton iterations, {} folds, end {:?}",
        format!("{stability:?}"),
        wall,
        b.points.len(),
        b.stability_changes.len(),
        b.total_newton_iterations,
        b.folds.len(),
        b.termination
    );
    println!("{}", breakdown(&b, io));
}

/// Pinned-pinned EB beam, L = 10 m, EI = 1e6 N m^2, rho A = 100 kg/m, 100 elements; Rayleigh damping
/// (2 % at the first mode, 9.87 rad/s, stiffness proportional); unilateral supports (k = 1e5 N/m, gap 5 mm)
/// below x = 2.5, 5 and 7.5 m; harmonic load 1 kN at x = 3 m.
fn beam(h: usize, samples: usize) -> HbmProblem {
    let (ne, l, ei, rho_a) = (100usize, 10.0f64, 1e6f64, 100.0f64);
    let le = l / ne as f64;
    let nn = ne + 1;
    // DOFs w_i = 2i, theta_i = 2i+1; the end w are removed (pinned), so map to reduced indices
    let full = 2 * nn;
    let removed = [0usize, 2 * ne];
    let map: Vec<Option<usize>> = {
        let mut m = vec![None; full];
        let mut c = 0;
        for (i, slot) in m.iter_mut().enumerate() {
            if !removed.contains(&i) {
                *slot = Some(c);
                c += 1;
            }
        }
        m
    };
    let n = full - removed.len();
    let ke = [
        [12.0, 6.0 * le, -12.0, 6.0 * le],
        [6.0 * le, 4.0 * le * le, -6.0 * le, 2.0 * le * le],
        [-12.0, -6.0 * le, 12.0, -6.0 * le],
        [6.0 * le, 2.0 * le * le, -6.0 * le, 4.0 * le * le],
    ];
    let me = [
        [156.0, 22.0 * le, 54.0, -13.0 * le],
        [22.0 * le, 4.0 * le * le, 13.0 * le, -3.0 * le * le],
        [54.0, 13.0 * le, 156.0, -22.0 * le],
        [-13.0 * le, -3.0 * le * le, -22.0 * le, 4.0 * le * le],
    ];
    let beta = 2.0 * 0.02 / 9.87;
    let (mut tk, mut tm, mut td) = (Vec::new(), Vec::new(), Vec::new());
    for e in 0..ne {
        let dofs = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3];
        for a in 0..4 {
            for b in 0..4 {
                if let (Some(i), Some(j)) = (map[dofs[a]], map[dofs[b]]) {
                    let kv = ei / le.powi(3) * ke[a][b];
                    tk.push((i, j, kv));
                    tm.push((i, j, rho_a * le / 420.0 * me[a][b]));
                    td.push((i, j, beta * kv));
                }
            }
        }
    }
    let lin = ConstantMdk::from_sparse(
        &sparse_from_triplets(n, &tm).unwrap(),
        &sparse_from_triplets(n, &td).unwrap(),
        &sparse_from_triplets(n, &tk).unwrap(),
    )
    .unwrap();
    let node_w = |x: f64| map[2 * (x / le).round() as usize].unwrap();
    let elements = [2.5, 5.0, 7.5]
        .iter()
        .map(|&x| {
            let mut w = vec![0.0; n];
            w[node_w(x)] = -1.0; // g = -w: the beam pressing down onto the support
            NonlinearElement {
                law: Law::Unilateral { stiffness: 1e5 },
                direction: w,
                gap: 0.005,
            }
        })
        .collect();
    let mut f = vec![Complex64::new(0.0, 0.0); n];
    f[node_w(3.0)] = Complex64::new(1e3, 0.0);
    let mut s = HbmSettings::new(h);
    s.samples = samples;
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

/// Seconds per call of each of `fs`: the fastest of 15 batches of `reps` calls, the batches of the
/// functions interleaved (the machine is shared: the fastest batch is the least disturbed one).
fn per_call(reps: usize, fs: &mut [&mut dyn FnMut() -> f64]) -> Vec<f64> {
    let mut sink = 0.0;
    let mut best = vec![f64::INFINITY; fs.len()];
    for _ in 0..15 {
        for (f, b) in fs.iter_mut().zip(best.iter_mut()) {
            let s = Instant::now();
            for _ in 0..reps {
                sink += f();
            }
            *b = b.min(s.elapsed().as_secs_f64() / reps as f64);
        }
    }
    assert!(sink.is_finite());
    best
}

/// One AFT evaluation (forces and Jacobian) of a Coulomb friction contact against a unilateral contact on
/// the same normal coordinate: a period with stick, slip and separation (g_n = 1e-4 (0.4 + cos),
/// g_t = 6e-6 sin + 2e-6 cos 3), the friction contact's time over both of its coordinates.
fn friction_aft() {
    for (h, n) in [(5usize, 256usize), (15, 1024), (21, 1024), (41, 2048)] {
        let contact = FrictionContact {
            normal_stiffness: 1.0e8,
            tangential_stiffness: 2.0e7,
            friction: 0.3,
            gap: 0.0,
        };
        let el = FrictionElement::coulomb(contact, vec![0.0, 1.0], vec![1.0, 0.0]);
        let lin = ConstantMdk::from_dense(
            &[vec![1.0, 0.0], vec![0.0, 1.0]],
            &[vec![0.0, 0.0], vec![0.0, 0.0]],
            &[vec![1.0, 0.0], vec![0.0, 1.0]],
        )
        .unwrap();
        let mut settings = HbmSettings::new(h);
        settings.samples = n;
        let p = HbmProblem::new(
            Arc::new(lin),
            vec![NonlinearElement {
                law: Law::Unilateral {
                    stiffness: contact.normal_stiffness,
                },
                direction: vec![0.0, 1.0],
                gap: 0.0,
            }],
            &Excitation::default(),
            settings,
        )
        .unwrap();
        let nco = 2 * h + 1;
        let (mut gn, mut gt) = (vec![0.0; nco], vec![0.0; nco]);
        gn[0] = 4e-5;
        gn[1] = 1e-4;
        gt[2] = 6e-6;
        gt[Harmonics::cos(3)] = 2e-6;
        let b = p.basis();
        let marched = contact.aft(b, &gn, &gt, 0.0).periodic.unwrap();
        let mut resets: Vec<usize> = marched.tangential.iter().filter_map(|d| d.reset).collect();
        resets.sort_unstable();
        resets.dedup();
        let phases = marched.phase;
        let count =
            |f: fn(&friction::FrictionPhase) -> bool| phases.iter().filter(|x| f(x)).count();
        let reps = 20_000 / h;
        let (mut sn, mut st) = (vec![0.0; n], vec![0.0; n]);
        b.synthesize(&gn, &mut sn);
        b.synthesize(&gt, &mut st);
        let t = per_call(
            reps,
            &mut [
                &mut || p.element_aft(0, &gn, 1.0, true).jac[0],
                &mut || el.aft(b, &gn, &gt, 1.0, true).jac_tt[0],
                &mut || contact.periodic(&sn, &st, 0.0).tangential_force[0],
                &mut || el.aft(b, &gn, &gt, 1.0, false).tangential_force[0],
            ],
        );
        let (t_uni, t_fri) = (t[0], t[1]);
        println!(
            "      friction parts: march {:.2} us, AFT without Jacobian {:.2} us",
            1e6 * t[2],
            1e6 * t[3]
        );
        println!(
            "AFT with Jacobian, H {h:>2} N {n:>4}: unilateral {:>7.2} us, friction contact (2 coordinates) {:>7.2} us = {:.2}x (samples open {}, stick {}, slip {}; {} stick intervals)",
            1e6 * t_uni,
            1e6 * t_fri,
            t_fri / t_uni,
            count(|x| *x == friction::FrictionPhase::Open),
            count(|x| *x == friction::FrictionPhase::Stick),
            count(|x| x.resets() && *x != friction::FrictionPhase::Open),
            resets.len(),
        );
    }
}

fn main() {
    faer::set_global_parallelism(faer::Par::Seq);
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/examples/");
    let only = std::env::var("HBM_BENCH").unwrap_or_default();
    if only.is_empty() || only == "friction" {
        friction_aft();
    }
    if only.is_empty() || only == "2dof" {
        for stab in [
            None,
            Some(StabilityMethod::ShiftInvert),
            Some(StabilityMethod::Hill),
        ] {
            for (name, file) in [
                (
                    "2-DOF NLvib unilateral (H21 N1024)",
                    "hbm-2dof-nlvib-unilateral.toml",
                ),
                (
                    "2-DOF unilateral (schema, H21 N1024)",
                    "hbm-2dof-unilateral.toml",
                ),
                (
                    "2-DOF unilateral contact variant",
                    "hbm-2dof-unilateral-contact.toml",
                ),
            ] {
                sweep(name, &format!("{root}{file}"), stab);
            }
        }
    }
    if only.is_empty() || only == "chain" {
        // n-DOF chain, 12 contacts, H = 15: one point with stability (solve, then basis setup once per
        // branch and the stability of the point)
        for n in [250usize, 1000, 4000] {
            let p = chain(n, 12, 15);
            let omega = 0.9;
            let t = Instant::now();
            let sol = p.solve(omega, 1.0, None).unwrap();
            let t_solve = t.elapsed().as_secs_f64();
            let t = Instant::now();
            let red = ReducedModel::new(&p, omega, omega, &ReductionSettings::default()).unwrap();
            let t_basis = t.elapsed().as_secs_f64();
            let t = Instant::now();
            let st = red.stability(&p, omega, &sol.unknowns, 1.0).unwrap();
            let t_stab = t.elapsed().as_secs_f64();
            let contact = p
                .element_coordinates(omega, &sol.unknowns, 1.0)
                .unwrap()
                .iter()
                .filter(|g| {
                    let mut x = vec![0.0; p.basis().samples()];
                    p.basis().synthesize(g, &mut x);
                    x.iter().any(|&v| v > 0.1)
                })
                .count();
            // continuation points (predictor-corrector) with and without stability
            let mut per_point = [0.0; 2];
            for (slot, stab) in [(0usize, false), (1, true)] {
                let settings = ContinuationSettings {
                    from: omega,
                    to: 1.2,
                    step: 0.01,
                    max_points: 11,
                    stability: stab,
                    ..Default::default()
                };
                let b = continue_branch(&p, &settings, &mut |_| true).unwrap();
                // the first point is the cold start (amplitude homotopy), the basis is built once
                let t = &b.timings;
                let cold = t_solve;
                per_point[slot] = (b.wall_time_s - cold) / (b.points.len() - 1) as f64;
                if stab {
                    println!(
                        "      continuation, {} points: {:.1} ms/point without stability, {:.1} ms/point with (stability {:.1} ms/point incl. basis, frequency data {:.1} ms/point, {:.1} frequency-data calls/point, linear solves {:.1} ms/point)",
                        b.points.len(),
                        1e3 * per_point[0],
                        1e3 * per_point[1],
                        1e3 * t.stability_s / b.points.len() as f64,
                        1e3 * t.frequency_data_s / b.points.len() as f64,
                        t.calls[1] as f64 / b.points.len() as f64,
                        1e3 * t.linear_solve_s / b.points.len() as f64
                    );
                }
            }
            println!(
                "chain {n:>5} DOFs, 12 contacts ({contact} closing), H 15, Z^cc {}: solve {:.1} ms ({} Newton it.), basis {:.1} ms ({:?}), stability {:.1} ms (stable {}, critical {:.3e}, radius {:.2?})",
                p.linear_solver().factorisation(),
                1e3 * t_solve,
                sol.newton.iterations,
                1e3 * t_basis,
                red.info(),
                1e3 * t_stab,
                st.stable,
                st.critical.0,
                st.search_radius
            );
        }
    }
    if !only.is_empty() && only != "beam" {
        return;
    }

    // 101-node beam, one frequency, H = 5
    let p5 = beam(5, 256);
    let omega = 9.0;
    let mut times = Vec::new();
    let mut sol = None;
    for _ in 0..20 {
        let t = Instant::now();
        sol = Some(p5.solve(omega, 1.0, None).unwrap());
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    let s = sol.unwrap();
    let contact: Vec<f64> = p5
        .element_coordinates(omega, &s.unknowns, 1.0)
        .unwrap()
        .iter()
        .map(|g| g[0].abs() + g[1].hypot(g[2]))
        .collect();
    println!(
        "101-node beam, 202 DOFs, 3 supports, H 5, N 256, one frequency: median {:.2} ms (min {:.2} ms), {} Newton iterations, support |g| ~ {:.4?} m (gap 0.005)",
        1e3 * times[times.len() / 2],
        1e3 * times[0],
        s.newton.iterations,
        contact
    );

    // 200-point sweep, H = 20
    let p20 = beam(20, 512);
    let mc: usize = std::env::var("HBM_MAXCORR")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(15);
    let settings = ContinuationSettings {
        from: 6.0,
        to: 14.0,
        step: 0.05,
        max_points: 200,
        stability: false,
        max_corrector_iterations: mc,
        corrector: if std::env::var("HBM_PLANE").is_ok() {
            Corrector::Plane
        } else {
            Corrector::Auto
        },
        tolerance: std::env::var("HBM_TOL")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(1e-8),
        ..Default::default()
    };
    for stab in [false, true] {
        let mut settings = settings.clone();
        settings.stability = stab;
        // HBM_MODES: fixed number of modes of the stability basis (convergence check of the reduction)
        settings.stability_modes = std::env::var("HBM_MODES").ok().and_then(|v| v.parse().ok());
        let t = Instant::now();
        let b = continue_branch(&p20, &settings, &mut |_| true).unwrap();
        let wall = t.elapsed().as_secs_f64();
        println!(
            "101-node beam, H 20, N 512, sweep 6 -> 14 rad/s, stability {stab}: {:.3} s wall for {} points ({:.2} ms/point), {} Newton iterations, {} folds, {} unstable, end {:?}, basis {:?}",
            wall,
            b.points.len(),
            1e3 * wall / b.points.len() as f64,
            b.total_newton_iterations,
            b.folds.len(),
            b.points.iter().filter(|p| p.stable == Some(false)).count(),
            b.termination,
            b.stability_basis
        );
        println!("{}", breakdown(&b, write_out(&b)));
    }
    let b = continue_branch(&p20, &settings, &mut |_| true).unwrap();
    println!(
        "   last omega {:.4}, corrector max {mc}",
        b.points.last().unwrap().omega
    );
}
