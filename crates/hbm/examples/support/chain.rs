//! The benchmark chain, shared by `benches/hbm_bench.rs`, `examples/chain_points.rs` and
//! `tests/stability_fast.rs` (each includes this file with `#[path]`).
use shipcargo_hbm::fourier::default_samples;
use shipcargo_hbm::linear::sparse_from_triplets;
use shipcargo_hbm::*;
use std::sync::Arc;

/// Fixed-fixed chain of `n` unit masses with springs k = ((n+1)/pi)^2 (first mode ~1 rad/s), damping
/// 0.02 M + 1e-4 K, `nc` unilateral springs (stiffness 2k, gap 0.1) at evenly spaced DOFs, a force at
/// mid-span with static deflection ~0.05 (the contacts near mid-span close at 0.9 rad/s), H harmonics.
pub fn chain(n: usize, nc: usize, h: usize) -> HbmProblem {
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
