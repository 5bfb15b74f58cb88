//! Runs the continuation of a system file several times and prints wall time, per-part timings and call
//! counts (`Branch::timings`), for profiling (e.g. under `perf record`) without the CLI's process start.
//!
//! `cargo run --release -p shipcargo-hbm --example sweep_profile -- FILE.toml [REPS] [none|fast|hill]`
use shipcargo_hbm::*;

fn main() {
    faer::set_global_parallelism(faer::Par::Seq);
    let args: Vec<String> = std::env::args().collect();
    let Some(path) = args.get(1) else {
        eprintln!("usage: sweep_profile FILE.toml [REPS] [none|fast|hill]");
        std::process::exit(2);
    };
    let reps: usize = args.get(2).and_then(|r| r.parse().ok()).unwrap_or(5);
    let method = args.get(3).map(String::as_str).unwrap_or("none");
    let text = std::fs::read_to_string(path).expect("readable system file");
    let mut spec = SystemSpec::from_toml_str(&text).expect("valid system file");
    let c = spec.continuation.as_mut().expect("a [continuation] table");
    c.stability = method != "none";
    if method == "hill" {
        c.stability_method = StabilityMethod::Hill;
    }
    let mut best = f64::INFINITY;
    for _ in 0..reps {
        let t = std::time::Instant::now();
        let b = spec.run(&mut |_| true).expect("branch");
        let wall = t.elapsed().as_secs_f64();
        best = best.min(wall);
        let tm = &b.timings;
        println!(
            "{wall:.4} s, {} points, {} stability changes, folds {:?}; AFT {:.4} s, frequency data {:.4} s, \
             linear solves {:.4} s, stability {:.4} s; calls {:?}; {} Newton iterations",
            b.points.len(),
            b.stability_changes.len(),
            b.folds.iter().map(|f| f.omega).collect::<Vec<_>>(),
            tm.aft_s,
            tm.frequency_data_s,
            tm.linear_solve_s,
            tm.stability_s,
            tm.calls,
            b.total_newton_iterations
        );
    }
    println!("best {best:.4} s");
}
