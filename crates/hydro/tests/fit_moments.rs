//! Sectional distribution fitting (thesis E.2.1, eq. E.3): the fitted a(x) reproduces given global moments.
//! The targets come from known analytic distributions integrated here with a fine Simpson rule, and the
//! fitted distribution's moments are recomputed here the same way from its station values (independently of
//! the library's Gauss weights).

use shipcargo_hydro::fit::{
    fit_sectional, match_supplied, FitError, FitOptions, HeaveMoments, SectionalDistribution,
};

fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let n = n + n % 2;
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

fn moments_by_simpson(f: impl Fn(f64) -> f64 + Copy, a: f64, b: f64) -> HeaveMoments {
    HeaveMoments::new(
        simpson(f, a, b, 200_000),
        -simpson(|x| x * f(x), a, b, 200_000),
        simpson(|x| x * x * f(x), a, b, 200_000),
    )
}

/// The continuous distribution's moments: Simpson over each element of the linear interpolant.
fn moments_of_fit(d: &SectionalDistribution) -> HeaveMoments {
    let mut m = HeaveMoments::new(0.0, 0.0, 0.0);
    for i in 0..d.x.len() - 1 {
        let (a, b) = (d.x[i], d.x[i + 1]);
        let mi = moments_by_simpson(|x| d.value_at(x), a, b);
        m.m33 += mi.m33;
        m.m35 += mi.m35;
        m.m55 += mi.m55;
    }
    m
}

fn stations(n: usize, a: f64, b: f64) -> Vec<f64> {
    (0..n)
        .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
        .collect()
}

#[test]
fn reproduces_moments_of_an_asymmetric_hull_like_distribution() {
    // a ship-like added-mass curve that is not in the fitted family: flat midbody, fuller aft, fine bow
    let (xa, xf) = (-85.5, 85.5);
    let f = |x: f64| {
        let s = (x - xa) / (xf - xa);
        2.0e6 * (1.0 - (2.0 * s - 1.0).powi(6)).max(0.0).sqrt() * (1.2 - 0.5 * s) + 1.0e4
    };
    let target = moments_by_simpson(f, xa, xf);
    let x = stations(21, xa, xf);
    let fit = fit_sectional("added mass", &x, target, &FitOptions::default()).unwrap();
    assert!(fit.residuals.max_abs() < 1e-12, "{:?}", fit.residuals);
    assert!(
        fit.lumped_residuals.max_abs() < 1e-12,
        "{:?}",
        fit.lumped_residuals
    );
    assert!(fit.distribution.per_metre.iter().all(|&v| v > 0.0));
    assert!(fit.distribution.lumped.iter().all(|&v| v > 0.0));
    // independent recomputation of the piecewise-linear moments
    let m = moments_of_fit(&fit.distribution);
    assert!(
        (m.m33 / target.m33 - 1.0).abs() < 1e-9,
        "{} vs {}",
        m.m33,
        target.m33
    );
    assert!(((m.m35 - target.m35) / (target.m33 * target.m55).sqrt()).abs() < 1e-9);
    assert!((m.m55 / target.m55 - 1.0).abs() < 1e-9);
    // lumped point values: plain sums
    let l = &fit.distribution.lumped;
    let s0: f64 = l.iter().sum();
    let s1: f64 = l.iter().zip(&x).map(|(v, x)| v * x).sum();
    let s2: f64 = l.iter().zip(&x).map(|(v, x)| v * x * x).sum();
    assert!((s0 / target.m33 - 1.0).abs() < 1e-12);
    assert!(((-s1 - target.m35) / (target.m33 * target.m55).sqrt()).abs() < 1e-12);
    assert!((s2 / target.m55 - 1.0).abs() < 1e-12);
    // the A35 sign convention: this curve is fuller aft (x < 0), so A35 = -int x a dx > 0
    assert!(target.m35 > 0.0);
    let shape = fit.shape.unwrap();
    assert!(shape.beta >= 1.0 && shape.alpha > 0.0);
}

#[test]
fn symmetric_target_and_other_station_sets() {
    // a symmetric Gaussian-like target: A35 = 0
    let f = |x: f64| (-(x / 40.0f64).powi(4)).exp();
    for &n in &[11usize, 35, 101] {
        let target = moments_by_simpson(f, -80.0, 80.0);
        let fit = fit_sectional(
            "damping",
            &stations(n, -80.0, 80.0),
            target,
            &FitOptions::default(),
        )
        .unwrap();
        assert!(
            fit.residuals.max_abs() < 1e-12,
            "n = {n}: {:?}",
            fit.residuals
        );
        assert!(fit.distribution.per_metre.iter().all(|&v| v > 0.0));
    }
}

#[test]
fn user_supplied_distribution_keeps_its_moments_and_can_be_matched() {
    // strip theory c33 = rho g b(x) for a box with a tapered bow: moments by hand
    let (rho, g, b0) = (1025.0, 9.81, 40.0);
    let x = stations(41, -80.0, 80.0);
    let b: Vec<f64> = x
        .iter()
        .map(|&x| {
            if x > 40.0 {
                b0 * (1.0 - 0.8 * (x - 40.0) / 40.0)
            } else {
                b0
            }
        })
        .collect();
    let c: Vec<f64> = b.iter().map(|b| rho * g * b).collect();
    let d = SectionalDistribution::from_per_metre("hydrostatic stiffness", &x, &c).unwrap();
    let m = d.moments();
    // hand: box -80..40 plus a trapezoid 40..80 from 40 to 8 m breadth
    let area = 120.0 * b0 + 40.0 * (b0 + 0.2 * b0) / 2.0;
    let first = b0 * (40.0f64.powi(2) - 80.0f64.powi(2)) / 2.0
        + simpson(
            |x| x * b0 * (1.0 - 0.8 * (x - 40.0) / 40.0),
            40.0,
            80.0,
            2000,
        );
    assert!((m.m33 / (rho * g * area) - 1.0).abs() < 1e-13);
    assert!((m.m35 / (-rho * g * first) - 1.0).abs() < 1e-12);
    // lumped = consistent nodal integrals: sum and first moment exact
    let lm = d.lumped_moments();
    assert!((lm.m33 / m.m33 - 1.0).abs() < 1e-13 && (lm.m35 / m.m35 - 1.0).abs() < 1e-12);
    // match it to a C55 that includes a (negative) BG term: same shape family, exact moments
    let target = HeaveMoments::new(m.m33, m.m35, 0.97 * m.m55);
    let fit = match_supplied(
        "hydrostatic stiffness",
        &x,
        &c,
        target,
        &FitOptions::default(),
    )
    .unwrap();
    assert!(fit.residuals.max_abs() < 1e-12 && fit.lumped_residuals.max_abs() < 1e-12);
    assert!(fit.shape.is_none());
    assert!(fit.distribution.per_metre.iter().all(|&v| v > 0.0));
}

#[test]
fn infeasible_and_bad_inputs_are_errors() {
    let x = stations(21, -50.0, 50.0);
    let o = FitOptions::default();
    // centroid outside the hull
    let e = fit_sectional("added mass", &x, HeaveMoments::new(1.0, -60.0, 4000.0), &o).unwrap_err();
    assert!(matches!(e, FitError::Infeasible { .. }), "{e}");
    // negative variance (violates Cauchy-Schwarz)
    let e = fit_sectional("added mass", &x, HeaveMoments::new(1.0, 10.0, 50.0), &o).unwrap_err();
    assert!(matches!(e, FitError::Infeasible { .. }), "{e}");
    // radius of gyration larger than the hull allows
    let e = fit_sectional("added mass", &x, HeaveMoments::new(1.0, 0.0, 3000.0), &o).unwrap_err();
    assert!(matches!(e, FitError::Infeasible { .. }), "{e}");
    assert!(matches!(
        fit_sectional("damping", &x, HeaveMoments::new(f64::NAN, 0.0, 1.0), &o),
        Err(FitError::NotFinite { .. })
    ));
    assert!(matches!(
        fit_sectional("damping", &x, HeaveMoments::new(-1.0, 0.0, 1.0), &o),
        Err(FitError::Infeasible { .. })
    ));
    assert!(matches!(
        fit_sectional(
            "damping",
            &[0.0, 1.0, 1.0],
            HeaveMoments::new(1.0, 0.0, 0.1),
            &o
        ),
        Err(FitError::Stations(_))
    ));
    assert!(matches!(
        SectionalDistribution::from_per_metre("a33", &[0.0, 1.0, 2.0], &[1.0, -1.0, 1.0]),
        Err(FitError::NegativeValue { index: 1, .. })
    ));
    // too concentrated for the station spacing: no positive piecewise-linear function has it -> diagnosed
    let e = fit_sectional(
        "damping",
        &x,
        HeaveMoments::new(1.0, -2.5, 2.5 * 2.5 + 0.01),
        &o,
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            FitError::NotConverged { .. } | FitError::Optimiser { .. }
        ),
        "{e}"
    );
}
