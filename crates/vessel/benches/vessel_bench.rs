//! Benchmarks that print their figures (run: cargo bench -p shipcargo-vessel). One thread.
//! 1. building the reference vessel (station table, 41 database frequencies, 83 sectional fits, assembly);
//! 2. the linear part: all Z_k(omega), k = 0..15, at one frequency (values on the pattern), and the same
//!    with the sparse LU of each Z_k; the 300-point sweep figure is 300 times the first;
//! 3. the hull RAO per frequency (wave load + one factorisation + solve);
//!
//! Each with the surge held (default) and free (`surge = "free"`, docs/vessel.md section 2a).
use shipcargo_hbm::linear::LinearSolver;
use shipcargo_hbm::{Complex64, LinearPart};
use shipcargo_vessel::Vessel;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = std::env::temp_dir().join(format!("shipcargo-vessel-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let r = root.join("data/reference-vessel");
    // The first build fits the radiation distributions; later ones take them from the hydro cache, so the
    // held and free figures below compare like with like.
    let cold = dir.join("cold.toml");
    std::fs::write(
        &cold,
        format!(
            "[vessel]\nstations = {:?}\nhydro = {:?}\nballast = \"auto\"\n",
            r.join("stations.csv").display().to_string(),
            r.join("mc_like").display().to_string()
        ),
    )
    .unwrap();
    let t = Instant::now();
    Vessel::from_path(&cold).unwrap();
    println!(
        "first build (83 radiation fits): {:.1} ms",
        1e3 * t.elapsed().as_secs_f64()
    );
    for (element_size, surge) in [
        (4.275, "held"),
        (4.275, "free"),
        (1.71, "held"),
        (1.71, "free"),
    ] {
        let scen = dir.join("s.toml");
        std::fs::write(
            &scen,
            format!(
                "[vessel]\nstations = {:?}\nhydro = {:?}\nballast = \"auto\"\nelement_size = {element_size}\nsurge = \"{surge}\"\n",
                r.join("stations.csv").display().to_string(),
                r.join("mc_like").display().to_string()
            ),
        )
        .unwrap();
        let t = Instant::now();
        let v = Vessel::from_path(&scen).unwrap();
        let build = t.elapsed().as_secs_f64();
        let ne = v.assembly.elements.len();
        let nnz = v.linear.pattern().row_idx().len();
        let mut out = vec![Complex64::new(0.0, 0.0); nnz];
        let h = 15;
        let reps = 200;
        let mut times = Vec::with_capacity(reps);
        for i in 0..reps {
            let w = 0.3 + 0.004 * i as f64;
            let t = Instant::now();
            for k in 0..=h {
                v.linear.values(k, w, &mut out);
                v.linear.values_domega(k, w, &mut out);
            }
            times.push(t.elapsed().as_secs_f64());
        }
        let zk = median(times);
        let solver = LinearSolver::new(&v.linear, &v.fixed).unwrap();
        let mut times = Vec::with_capacity(20);
        for i in 0..20 {
            let w = 0.3 + 0.04 * i as f64;
            let t = Instant::now();
            for k in 0..=h {
                solver.factor(&v.linear, k, w).unwrap();
            }
            times.push(t.elapsed().as_secs_f64());
        }
        let factor = median(times);
        let omegas: Vec<f64> = (0..100).map(|i| 0.2 + 0.013 * i as f64).collect();
        let t = Instant::now();
        v.rao(&omegas).unwrap();
        let rao = t.elapsed().as_secs_f64() / omegas.len() as f64;
        println!(
            "surge {surge}, hull of {ne} elements ({} DOFs, {nnz} pattern entries): build {:.1} ms; Z_k and dZ_k/dw for k = 0..{h} at one \
             frequency {:.3} ms (300-point sweep {:.3} s); with the LU of every Z_k {:.2} ms; RAO {:.2} ms per frequency",
            v.assembly.dofs.len(),
            1e3 * build,
            1e3 * zk,
            300.0 * zk,
            1e3 * (zk + factor),
            1e3 * rao
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
