//! What writing the labelled records costs (docs/store.md, "Cost"): a run record against the run itself, and
//! the record of a 300-point sweep (the linear variant of the scenario, solved on a grid, gives the points;
//! the record's size depends only on the DOFs, harmonics, points and contacts).
//!
//!     cargo run --release -p shipcargo-coupled --example record_cost [scenario.toml]

use shipcargo_coupled::records::{run_record, sweep_labelled};
use shipcargo_coupled::scenario::SweepParameter;
use shipcargo_coupled::{CoupledModel, SweepSettings};
use std::path::PathBuf;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path: PathBuf = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data/scenarios/base-case.toml")
        });
    let dir = std::env::temp_dir().join(format!("shipcargo-record-cost-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;

    let m = CoupledModel::from_path_with(&path, None, None)?;
    let waves = m.tables.waves.ok_or("the scenario has no [waves]")?;
    let mut run_s = Vec::new();
    let mut r = None;
    for _ in 0..3 {
        let t = Instant::now();
        r = Some(shipcargo_coupled::run_with(
            &m,
            waves.omega,
            waves.amplitude,
            true,
        )?);
        run_s.push(t.elapsed().as_secs_f64());
    }
    let r = r.expect("ran");
    let file = dir.join("run.h5");
    let mut write_s = Vec::new();
    for _ in 0..7 {
        let t = Instant::now();
        run_record(&m, &r).save(&file, true)?;
        write_s.push(t.elapsed().as_secs_f64());
    }
    let (run_t, write_t) = (median(run_s), median(write_s));
    println!(
        "run record: {} DOFs, H = {}, N = {}: run {:.1} ms, record {:.2} ms ({:.1} % of the run), {:.2} MB",
        r.coefficients.len() / (2 * r.harmonics + 1),
        r.harmonics,
        r.samples,
        1e3 * run_t,
        1e3 * write_t,
        100.0 * write_t / run_t,
        std::fs::metadata(&file)?.len() as f64 / 1e6
    );

    let lin = CoupledModel::from_path_with(&path, None, Some(true))?;
    let (from, to) = (0.2, 1.5);
    let settings = SweepSettings {
        parameter: SweepParameter::Omega,
        from,
        to,
        step: (to - from) / 299.0,
        step_max: None,
        max_points: Some(300),
        omega: f64::NAN,
        amplitude: waves.amplitude,
        stability: false,
    };
    let s = shipcargo_coupled::sweep(&lin, &settings, &mut |_| true)?;
    let file = dir.join("sweep.h5");
    let mut write_s = Vec::new();
    for _ in 0..5 {
        let t = Instant::now();
        sweep_labelled(&lin, &s).save(&file, true)?;
        write_s.push(t.elapsed().as_secs_f64());
    }
    println!(
        "sweep record: {} points: {:.3} s, {:.1} MB",
        s.points.len(),
        median(write_s),
        std::fs::metadata(&file)?.len() as f64 / 1e6
    );
    std::fs::remove_dir_all(&dir)?;
    Ok(())
}
