//! Cost per continuation point of the benchmark chain (n unit masses, 12 unilateral contacts, H = 15, the
//! sweep of `benches/hbm_bench.rs` from 0.9 rad/s), free of the cold start: branches of 11 and 21 points are
//! computed and the difference is divided by 10 (the first point, an amplitude homotopy, and the basis of
//! the stability reduction are the same in both). Uses only the library's long-standing API, so the same
//! file measures older revisions side by side.
//!
//! `cargo run --release -p shipcargo-hbm --example chain_points -- [N ...]` (default 250 1000 4000)
use shipcargo_hbm::fourier::default_samples;
use shipcargo_hbm::linear::sparse_from_triplets;
use shipcargo_hbm::*;
use std::sync::Arc;

/// Fixed-fixed chain of `n` unit masses with springs k = ((n+1)/pi)^2 (first mode ~1 rad/s), damping
/// 0.02 M + 1e-4 K, `nc` unilateral springs (stiffness 2k, gap 0.1) at evenly spaced DOFs, a force at
/// mid-span with static deflection ~0.05 (the contacts near mid-span close at 0.9 rad/s), H harmonics.
fn chain(n: usize, nc: usize, h: usize) -> HbmProblem {
    let k = ((n + 1) as f64 / std::f64::consts::PI).powi(2);
    let (mut tm, mut td, mut tk) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..n {
        tm.push((i, i, 1.0));
        tk.push((i, i, 2.0 * k));
        td.push((i, i, 0.02 + 1e-4 * 2.0 * k));
        if i + 1 < n {
            for (a, b) in [(i, i + 1), (i + 1, i)] {
                tk.push((a, b, -k));
                td.push((a, b, -1e-4 * k));
            }
        }
    }
    let lin = ConstantMdk::from_sparse(
        &sparse_from_triplets(n, &tm).unwrap(),
        &sparse_from_triplets(n, &td).unwrap(),
        &sparse_from_triplets(n, &tk).unwrap(),
    )
    .unwrap();
    let elements = (0..nc)
        .map(|c| {
            let mut w = vec![0.0; n];
            w[(c + 1) * n / (nc + 1)] = 1.0;
            NonlinearElement {
                law: Law::Unilateral { stiffness: 2.0 * k },
                direction: w,
                gap: 0.1,
            }
        })
        .collect();
    let mut f = vec![Complex64::new(0.0, 0.0); n];
    // the static deflection under a load P at mid-span is about P (n+1)/(4k); aim at ~0.05 there
    f[n / 2] = Complex64::new(0.2 * k / (n + 1) as f64, 0.0);
    let mut s = HbmSettings::new(h);
    s.samples = default_samples(h);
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

fn main() {
    faer::set_global_parallelism(faer::Par::Seq);
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let sizes = if sizes.is_empty() {
        vec![250, 1000, 4000]
    } else {
        sizes
    };
    for n in sizes {
        let p = chain(n, 12, 15);
        for stability in [false, true] {
            let run = |points: usize| {
                let settings = ContinuationSettings {
                    from: 0.9,
                    to: 1.2,
                    step: 0.01,
                    max_points: points,
                    stability,
                    ..Default::default()
                };
                continue_branch(&p, &settings, &mut |_| true).expect("branch")
            };
            let (short, long) = (run(11), run(21));
            let d = (long.points.len() - short.points.len()) as f64;
            let per = |f: fn(&Branch) -> f64| 1e3 * (f(&long) - f(&short)) / d;
            println!(
                "chain {n:>5} DOFs, stability {stability:<5}: {:>6.1} ms/point (frequency data {:>5.1}, linear solves {:>5.1}, AFT {:>4.1}, stability {:>5.1}); {} Newton iterations over the {} extra points, last omega {:.4}",
                per(|b| b.wall_time_s),
                per(|b| b.timings.frequency_data_s),
                per(|b| b.timings.linear_solve_s),
                per(|b| b.timings.aft_s),
                per(|b| b.timings.stability_s),
                long.total_newton_iterations - short.total_newton_iterations,
                d,
                long.points.last().map_or(f64::NAN, |q| q.omega)
            );
        }
    }
}
