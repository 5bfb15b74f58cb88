//! Cost per continuation point of the benchmark chain (n unit masses, 12 unilateral contacts, H = 15, the
//! sweep of `benches/hbm_bench.rs` from 0.9 rad/s), free of the cold start: branches of 11 and 41 points are
//! computed (the fastest of three runs each) and the difference is divided by 30 (the first point, an
//! amplitude homotopy, and the basis of the stability reduction are the same in both). Uses only the
//! library's long-standing API, so the same file measures older revisions side by side.
//!
//! `cargo run --release -p shipcargo-hbm --example chain_points -- [N ...]` (default 250 1000 4000)
use shipcargo_hbm::*;

#[path = "support/chain.rs"]
mod support;
use support::chain;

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
                // the fastest of three runs: the difference of two branch times is sensitive to the
                // load of a shared machine
                (0..3)
                    .map(|_| continue_branch(&p, &settings, &mut |_| true).expect("branch"))
                    .min_by(|a, b| a.wall_time_s.total_cmp(&b.wall_time_s))
                    .expect("three runs")
            };
            let (short, long) = (run(11), run(41));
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
