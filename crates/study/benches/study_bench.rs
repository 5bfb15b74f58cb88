//! Benchmark that prints its figures (run: cargo bench -p shipcargo-study). The thesis' number-of-saddles
//! x saddle-stiffness grid (Table 6.8: 2-7 saddles placed evenly, every saddle's stiffness 1.1e7-1.1e10
//! N/m on 30 log steps, 180 nonlinear cases at one sea state) on the base case, one-way with 1 and 2 jobs
//! and two-way with 2 jobs, written to a study file each; with a per-case breakdown.
use shipcargo_study::{run_study, Study};
use std::time::Instant;

fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let base = root.join("data/scenarios/base-case.toml");
    let dir = tempfile::tempdir().unwrap();
    println!(
        "study bench: {} cores available",
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    // one case's parts: building the model (scenario, vessel with cached hydro fits, cargo, contacts) and
    // solving it (static state, then Newton from it at the sea state)
    for mode in ["one-way", "two-way"] {
        let m_of = if mode == "one-way" {
            shipcargo_coupled::scenario::Mode::OneWay
        } else {
            shipcargo_coupled::scenario::Mode::TwoWay
        };
        let m = shipcargo_coupled::CoupledModel::from_path_with(&base, Some(m_of), None).unwrap();
        let n = 20;
        let t = Instant::now();
        for _ in 0..n {
            shipcargo_coupled::CoupledModel::from_path_with(&base, Some(m_of), None).unwrap();
        }
        let build = t.elapsed().as_secs_f64() / n as f64;
        let t = Instant::now();
        let mut iters = 0;
        for _ in 0..n {
            let r = shipcargo_coupled::run(&m, 0.6, 3.0).unwrap();
            iters = r.newton.as_ref().map_or(0, |nw| nw.iterations);
        }
        let solve = t.elapsed().as_secs_f64() / n as f64;
        println!(
            "base case {mode}: build {:.1} ms, solve {:.1} ms ({iters} Newton iterations from the static state)",
            1e3 * build,
            1e3 * solve
        );
    }
    for (mode, jobs) in [
        ("one-way", 1usize),
        ("one-way", 2),
        ("two-way", 1),
        ("two-way", 2),
    ] {
        let text = format!(
            r#"base = {:?}
name = "saddles-x-stiffness"
[[grid]]
generator = "saddles"
values = [2, 3, 4, 5, 6, 7]
[[grid]]
path = "saddle.*.stiffness"
from = 1.1e7
to = 1.1e10
count = 30
scale = "log"
[run]
mode = "{mode}"
"#,
            base.display().to_string()
        );
        let study = Study::from_str_in(&text, dir.path(), "bench").unwrap();
        let out = dir.path().join(format!("{mode}-{jobs}.h5"));
        let t = Instant::now();
        let s = run_study(&study, &out, jobs, false, &|_| {}).unwrap();
        let wall = t.elapsed().as_secs_f64();
        let file = shipcargo_store::StudyFile::open(&out).unwrap();
        let cases = file.cases().unwrap();
        let case_time: f64 = cases
            .iter()
            .map(|c| file.read_case(&c.name).unwrap().elapsed_s.unwrap_or(0.0))
            .sum();
        println!(
            "{mode:>7}, {jobs} job(s): {} cases ({} complete, {} failed) in {wall:.2} s wall; cases {case_time:.2} s summed ({:.1} ms/case), the rest (journal, merge, labelled arrays) {:.2} s",
            s.total,
            s.completed,
            s.failed,
            1e3 * case_time / s.total as f64,
            (wall - case_time / jobs as f64).max(0.0)
        );
    }
}
