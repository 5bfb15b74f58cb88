//! Benchmarks that print their figures (run: cargo bench -p shipcargo-coupled). One thread.
//! The two-way base case (reference vessel, four 74 m piles lumped as one beam, three saddles, H = 15):
//! build, one sea state (static + periodic), and a 300-point frequency sweep 0.2-1.5 rad/s at 3 m waves
//! (pseudo-arclength continuation, with and without stability; the linear variant on the same grid); then
//! four separate piles side by side (12 saddles).
use shipcargo_coupled::scenario::SweepParameter;
use shipcargo_coupled::{CoupledModel, SweepSettings};
use std::time::Instant;

fn scenario(dir: &std::path::Path, piles: usize) -> std::path::PathBuf {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let base = std::fs::read_to_string(root.join("data/examples/coupled/monopile-two-way.toml"))
        .unwrap()
        .replace(
            "../../reference-vessel",
            &root.join("data/reference-vessel").display().to_string(),
        );
    let text = if piles == 1 {
        base
    } else {
        // four identical piles, count = 1 each, the same saddle layout
        let (head, tail) = base.split_at(base.find("[[cargo]]").unwrap());
        let mut s = head.replace("[[beam]]\nname = \"pile\"", "[[beam]]\nname = \"pile0\"");
        let beam = &s[s.find("[[beam]]").unwrap()..s.find("[vessel]").unwrap()].to_string();
        for p in 1..piles {
            s += &beam.replace("pile0", &format!("pile{p}"));
        }
        let tables = &tail[..tail.find("[waves]").unwrap()];
        for p in 0..piles {
            s += &tables
                .replace("beam = \"pile\"", &format!("beam = \"pile{p}\""))
                .replace("cargo = \"pile\"", &format!("cargo = \"pile{p}\""))
                .replace("count = 4", "count = 1")
                .replace("name = \"S", &format!("name = \"P{p}S"));
        }
        s + &tail[tail.find("[waves]").unwrap()..]
    };
    let p = dir.join(format!("bench{piles}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

fn main() {
    let dir = std::env::temp_dir().join(format!("shipcargo-coupled-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for piles in [1usize, 4] {
        let path = scenario(&dir, piles);
        for linear in [false, true] {
            let t = Instant::now();
            let m = CoupledModel::from_path_with(&path, None, Some(linear)).unwrap();
            let build = t.elapsed().as_secs_f64();
            let t = Instant::now();
            let r = shipcargo_coupled::run(&m, 0.6, 3.0).unwrap();
            let one = t.elapsed().as_secs_f64();
            // a sweep 0.2-1.5 rad/s at 3 m: continuation from a first step of 0.005 rad/s (the step adapts
            // to the response; about 300 points), the linear variant on a grid of 300 points
            for stability in [false, true] {
                if linear && stability {
                    continue;
                }
                let st = SweepSettings {
                    parameter: SweepParameter::Omega,
                    from: 0.2,
                    to: 1.5,
                    step: if linear { 1.3 / 299.0 } else { 0.005 },
                    step_max: None,
                    max_points: None,
                    omega: f64::NAN,
                    amplitude: 3.0,
                    stability,
                };
                let t = Instant::now();
                let s = shipcargo_coupled::sweep(&m, &st, &mut |_| true).unwrap();
                let wall = t.elapsed().as_secs_f64();
                let cont = s.timings.map_or(0.0, |t| t.total_s);
                println!(
                    "{} pile beam(s), {} saddles, {} DOFs, {}{}: build {:.0} ms, one sea state {:.1} ms ({} Newton \
                     iterations); sweep {} points in {:.2} s ({:.1} ms per point; continuation {:.2} s, of it \
                     frequency data {:.2} s, stability {:.2} s; summaries {:.2} s), {} folds, complete {}",
                    piles,
                    m.saddles.len(),
                    r.coefficients.len() / (2 * r.harmonics + 1),
                    if linear { "linear" } else { "nonlinear" },
                    if stability { " with stability" } else { "" },
                    1e3 * build,
                    1e3 * one,
                    r.newton.map_or(0, |n| n.iterations),
                    s.points.len(),
                    wall,
                    1e3 * wall / s.points.len() as f64,
                    cont,
                    s.timings.map_or(0.0, |t| t.frequency_data_s),
                    s.timings.map_or(0.0, |t| t.stability_s),
                    wall - cont,
                    s.folds.len(),
                    s.complete(),
                );
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
