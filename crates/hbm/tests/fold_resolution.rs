//! Folds of the 2-DOF contact example (data/examples/hbm-2dof-unilateral-contact.toml) with the exact
//! piecewise-linear contact law: the discretised branch zig-zags where time samples enter contact, and the
//! fold filter must leave exactly the two physical turning points — the grazing point, where the linear
//! response first reaches the gap (an independent reference from the linear receptance), and the bent
//! resonance peak.
use num_complex::Complex64 as C;
use shipcargo_hbm::*;

const SPEC: &str = include_str!("../../../data/examples/hbm-2dof-unilateral-contact.toml");

fn run(fold_resolution: Option<f64>) -> Branch {
    let mut spec = SystemSpec::from_toml_str(SPEC).unwrap();
    let c = spec.continuation.as_mut().unwrap();
    c.stability = false;
    c.fold_resolution = fold_resolution;
    spec.run(&mut |_| true).unwrap()
}

/// |q1| of the linear system (no contact) under f = [0, 0.1] cos(w t): (K - w^2 M + i w D) q = f.
fn linear_q1(w: f64) -> f64 {
    let z = |k: f64, d: f64, m: f64| C::new(k - w * w * m, w * d);
    let (a, b, d) = (z(2.0, 0.06, 1.0), z(-1.0, -0.03, 0.0), z(2.0, 0.06, 1.0));
    let det = a * d - b * b;
    (-b * 0.1 / det).norm()
}

#[test]
fn fold_filter_leaves_the_grazing_point_and_the_peak() {
    // grazing: the highest frequency below the resonance region where the linear |q1| equals the gap 0.5
    let (mut lo, mut hi) = (1.0, 1.5);
    assert!(linear_q1(lo) > 0.5 && linear_q1(hi) < 0.5);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if linear_q1(mid) > 0.5 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let grazing = 0.5 * (lo + hi);

    let all = run(Some(0.0));
    let filtered = run(None);
    assert_eq!(all.points.len(), filtered.points.len());
    assert_eq!(all.minor_reversals, 0);
    assert!(all.folds.len() >= 10, "raw reversals: {}", all.folds.len());
    assert_eq!(
        filtered.folds.len() + filtered.minor_reversals,
        all.folds.len()
    );
    let w: Vec<f64> = filtered.folds.iter().map(|f| f.omega).collect();
    assert_eq!(w.len(), 2, "folds at {w:?}");
    // the lower fold sits at grazing (the branch turns where contact begins)
    assert!(
        (w[0] - grazing).abs() < 1e-3 * grazing,
        "{} vs grazing {grazing}",
        w[0]
    );
    // the upper fold is the right-most point of the bent peak (on the contact branch past grazing)
    let w_max = all.points[filtered.folds[0].index..]
        .iter()
        .map(|p| p.omega)
        .fold(0.0, f64::max);
    assert!((w[1] - w_max).abs() < 1e-3 * w_max, "{} vs {w_max}", w[1]);
    assert!(
        w[1] > grazing + 0.1,
        "contact bends the peak to higher frequency"
    );
}
