//! The base case swept across w_n / 3 (0.667 rad/s for the reference vessel), where harmonic 3 leaves the
//! radiation table: with the tail beyond the table (docs/vessel.md, "Beyond the radiation grid") the saddle
//! forces and their omega derivative have no jump there. The same measure at a frequency where no harmonic
//! crosses a table frequency is the noise floor (quadratic extrapolation, Newton tolerance) the jump is
//! compared with. Depends only on smoothness, not on the base case's numbers.

use shipcargo_coupled::{CoupledModel, RunResult, Scenario};
use std::path::Path;

/// The base case with H harmonics (a lighter copy: H = 5 >= 3, so harmonic 3 is in the balance).
fn base_case(harmonics: usize) -> CoupledModel {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenarios/base-case.toml");
    let mut s = Scenario::from_path(&p).unwrap();
    s.tables.analysis.harmonics = harmonics;
    CoupledModel::assemble(&s).unwrap()
}

/// Every saddle's force coefficients (k = 0..H, cos and sin), N per pile.
fn saddle_forces(r: &RunResult) -> Vec<f64> {
    r.saddles
        .iter()
        .flat_map(|s| s.force_cos.iter().chain(&s.force_sin).copied())
        .collect()
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The hull's third-harmonic heave and pitch (what the radiation of harmonic 3 acts on first).
fn hull_third_harmonic(r: &RunResult) -> Vec<f64> {
    vec![
        r.heave_cos[3],
        r.heave_sin[3],
        r.pitch_cos[3],
        r.pitch_sin[3],
    ]
}

/// (value jump, slope jump), relative, of `f` of the runs: quadratics through the three points on each side
/// of `w0` (step `d`), extrapolated to w0.
fn jumps(runs: &[RunResult; 6], f: fn(&RunResult) -> Vec<f64>, d: f64) -> (f64, f64) {
    let [l3, l2, l1, r1, r2, r3] = runs.each_ref().map(f);
    let n = l1.len();
    let (mut dv, mut ds, mut v, mut sl, mut sr) = (
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
    );
    for i in 0..n {
        let left = 3.0 * l1[i] - 3.0 * l2[i] + l3[i];
        let right = 3.0 * r1[i] - 3.0 * r2[i] + r3[i];
        let (d1, d2) = (l1[i] - l2[i], l2[i] - l3[i]);
        let (e1, e2) = (r2[i] - r1[i], r3[i] - r2[i]);
        let left_slope = (5.0 * d1 - 3.0 * d2) / (2.0 * d);
        let right_slope = (5.0 * e1 - 3.0 * e2) / (2.0 * d);
        dv[i] = left - right;
        ds[i] = left_slope - right_slope;
        v[i] = 0.5 * (left + right);
        sl[i] = left_slope;
        sr[i] = right_slope;
    }
    (norm(&dv) / norm(&v), norm(&ds) / norm(&sl).max(norm(&sr)))
}

/// The runs at w0 + j d, j = -3, -2, -1, 1, 2, 3.
fn runs_around(m: &CoupledModel, w0: f64, d: f64, amplitude: f64) -> [RunResult; 6] {
    [-3.0, -2.0, -1.0, 1.0, 2.0, 3.0]
        .map(|j| shipcargo_coupled::run(m, w0 + j * d, amplitude).unwrap())
}

#[test]
fn saddle_forces_have_no_jump_where_harmonic_3_leaves_the_radiation_table() {
    let m = base_case(5);
    let grid = &m.vessel().unwrap().radiation.omega;
    let wn = grid[grid.len() - 1];
    let w_cross = wn / 3.0;
    // The lift-off regime: the smallest wave amplitude of 1.5, 3, 4.5, 6 m at which a saddle opens at
    // w_n / 3 (the contact nonlinearity is what feeds harmonic 3).
    let amplitude = [1.5, 3.0, 4.5, 6.0]
        .into_iter()
        .find(|&a| {
            let r = shipcargo_coupled::run(&m, w_cross, a).unwrap();
            r.saddles.iter().any(|s| s.open_fraction > 0.0)
        })
        .expect("a saddle lifts off at w_n / 3");
    // A reference frequency where no harmonic k <= 5 is within 3 d of a table frequency (or w_n): the
    // measure's noise floor in the same regime.
    let d = 2e-3;
    let clear = |w: f64| {
        (1..=5).all(|k| {
            grid.iter()
                .all(|g| (k as f64 * w - g).abs() > 3.5 * k as f64 * d)
        })
    };
    let w_ref = (1..200)
        .map(|i| w_cross - 0.002 * i as f64)
        .find(|&w| clear(w))
        .expect("a clear reference frequency");
    let (at, clear_runs) = (
        runs_around(&m, w_cross, d, amplitude),
        runs_around(&m, w_ref, d, amplitude),
    );
    // The AFT samples the contacts' kinks at discrete times, so the solution is only piecewise smooth in
    // omega on a fine scale: the reference frequency measures that floor. The jump of the former rule
    // (A33 +7.6 %, B33 -> 0 for harmonic 3) put the hull's third harmonic 8 times above it (1.1e-2 against
    // 1.4e-3) and the saddle forces' third harmonic twice (2.7e-3 against 1.3e-3).
    for (what, f) in [
        ("saddle forces", saddle_forces as fn(&RunResult) -> Vec<f64>),
        ("hull heave and pitch, k = 3", hull_third_harmonic),
    ] {
        let (jv, js) = jumps(&at, f, d);
        let (rv, rs) = jumps(&clear_runs, f, d);
        println!(
            "amplitude {amplitude} m, {what}: at w_n/3 = {w_cross:.4} value jump {jv:.2e}, slope jump {js:.2e}; \
             at {w_ref:.4} (no crossing) {rv:.2e}, {rs:.2e}"
        );
        assert!(
            jv < 1e-6_f64.max(3.0 * rv),
            "{what}: value jump {jv} (floor {rv})"
        );
        assert!(
            js < 1e-3_f64.max(3.0 * rs),
            "{what}: slope jump {js} (floor {rs})"
        );
    }
}

/// Hill's block 0 on the two-way model: it sees the hull's A(w/2), B(w/2) (not the dry mass), and the dense
/// Hill matrix with that rule and the reduced (shift-invert) method give the same verdict (and the sign of
/// their critical exponents). A coarse copy of the base case (hull and pile elements of 8 m, H = 2) keeps
/// the dense Hill matrix below its size limit.
#[test]
fn hill_block_zero_sees_the_wet_hull_and_dense_and_reduced_hill_agree() {
    use shipcargo_hbm::{stability, Formulation, LinearPart, ReducedModel, ReductionSettings};
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenarios/base-case.toml");
    let mut s = Scenario::from_path(&p).unwrap();
    for b in s
        .text
        .model
        .get_mut("beam")
        .unwrap()
        .as_array_mut()
        .unwrap()
    {
        b.as_table_mut()
            .unwrap()
            .insert("element_size".into(), toml::Value::Float(8.0));
    }
    s.text
        .vessel_table
        .as_mut()
        .unwrap()
        .as_table_mut()
        .unwrap()
        .insert("element_size".into(), toml::Value::Float(8.0));
    s.tables.analysis.harmonics = 2;
    let m = CoupledModel::assemble(&s).unwrap();
    let lin = &m.vessel().unwrap().linear;
    let omega = 0.7;
    let (m0, d0) = lin.mass_damping_at(0, omega).unwrap();
    assert_eq!(
        (m0.clone(), d0.clone()),
        lin.mass_damping_at_frequency(0.5 * omega)
    );
    let (dry, _) = lin.harmonic_mass_damping(0, omega);
    let (sum0, sum_dry) = (m0.iter().sum::<f64>(), dry.iter().sum::<f64>());
    println!("block 0: sum of M + A(w/2) entries {sum0:.4e}, dry {sum_dry:.4e}");
    assert!(sum0 > 1.5 * sum_dry);
    for (omega, amplitude) in [(0.7, 4.5), (1.2, 3.0)] {
        let r = shipcargo_coupled::run(&m, omega, amplitude).unwrap();
        let p = shipcargo_coupled::problem(&m, omega, amplitude).unwrap();
        let x = p.unknowns_from_coefficients(&r.coefficients);
        let full = p.with_formulation(Formulation::Full).unwrap();
        let mut fd = p.frequency_data(omega).unwrap();
        let q = p.to_full_unknowns(&fd, &x, 1.0);
        let dense = stability::hill(&full, &mut fd, &q, 1.0).unwrap();
        let red = ReducedModel::new(&p, omega, omega, &ReductionSettings::default()).unwrap();
        let fast = red.stability(&p, omega, &x, 1.0).unwrap();
        println!(
            "omega {omega}, amplitude {amplitude}: open {:?}; dense Hill {:?}, reduced {:?} (basis {} of {})",
            r.saddles.iter().map(|s| s.open_fraction).collect::<Vec<_>>(),
            dense.critical,
            fast.critical,
            red.info().size,
            p.n_free()
        );
        // The verdicts agree; the critical exponents need not (both select the 2n exponents of smallest
        // |Im|, n the free DOFs resp. the basis size, which are copies of different families, as on the
        // quasi-static one-way case of tests/sweep.rs), but both are damped or both are not.
        assert_eq!(fast.stable, dense.stable, "omega {omega}");
        assert_eq!(
            dense.critical.0 < 0.0,
            fast.critical.0 < 0.0,
            "omega {omega}"
        );
    }
}
