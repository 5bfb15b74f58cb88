//! Dispersion relation and linear wave kinematics (thesis eq. 2.12, E.5) against independent references:
//! w(k) evaluated directly from w^2 = g k tanh(k h) (a "tanh table" built here), an independent bisection,
//! the shallow- and deep-water series, and the closed-form pressure under a wave.

use shipcargo_hydro::waves::{
    celerity, depth_factor, group_velocity, omega_from_wave_number, solve_dispersion, wave_number,
    RegularWave, WaterDepth, WaveError,
};

const G: f64 = 9.81;

#[test]
fn inverts_a_tanh_table_for_several_depths() {
    // For each depth pick kh, compute w directly (the table), and ask the solver for k back.
    for &h in &[0.5, 5.0, 20.0, 100.0, 4000.0] {
        for &kh in &[
            1e-5, 1e-3, 0.05, 0.3, 0.7, 1.0, 1.5, 3.0, 7.0, 15.0, 40.0, 300.0,
        ] {
            let k: f64 = kh / h;
            let omega = (G * k * (k * h).tanh()).sqrt();
            let s = solve_dispersion(omega, WaterDepth::Finite(h), G).unwrap();
            let rel = (s.k - k).abs() / k;
            assert!(
                rel < 2e-14,
                "h = {h}, kh = {kh}: k = {} vs {k} (rel {rel:e})",
                s.k
            );
            assert!(
                s.iterations <= 8,
                "h = {h}, kh = {kh}: {} iterations",
                s.iterations
            );
        }
    }
}

/// Plain bisection on F(k) = g k tanh(k h) - w^2, written independently of the library's Newton.
fn bisection(omega: f64, h: f64) -> f64 {
    let f = |k: f64| G * k * (k * h).tanh() - omega * omega;
    let (mut lo, mut hi) = (0.0, 1.0);
    while f(hi) < 0.0 {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn agrees_with_independent_bisection() {
    let mut worst = 0.0f64;
    for &h in &[1.0, 12.0, 30.0, 250.0] {
        for i in 1..=40 {
            let omega = 0.05 * i as f64;
            let k = wave_number(omega, WaterDepth::Finite(h), G).unwrap();
            let kb = bisection(omega, h);
            worst = worst.max((k - kb).abs() / kb);
            assert!(
                (k - kb).abs() / kb < 1e-13,
                "h = {h}, w = {omega}: {k} vs bisection {kb}"
            );
        }
    }
    println!(
        "VALIDATION|hydro|finite-depth dispersion omega^2 = g k tanh(k h), h 1-250 m, 0.05-2 rad/s|independent bisection|{worst:.1e}|1e-13|hydro/tests/waves_dispersion.rs::agrees_with_independent_bisection"
    );
}

#[test]
fn deep_and_shallow_limits() {
    // h = infinity: k = w^2 / g exactly
    for &w in &[0.1, 0.6, 2.0, 10.0] {
        assert_eq!(wave_number(w, WaterDepth::Infinite, G).unwrap(), w * w / G);
        assert_eq!(
            wave_number(w, WaterDepth::from_metres(f64::INFINITY), G).unwrap(),
            w * w / G
        );
    }
    // very deep finite water: tanh(kh) = 1 in f64, so the result is the deep-water value to rounding
    let w = 0.6;
    let k = wave_number(w, WaterDepth::Finite(5000.0), G).unwrap();
    assert!(
        (k - w * w / G).abs() <= 2.0 * f64::EPSILON * k,
        "{k} vs {}",
        w * w / G
    );
    // shallow water: y tanh y = alpha with y^2 = alpha (1 + alpha/3 + ...) => k h = sqrt(alpha)(1 + alpha/6 - 11 alpha^2/360)
    let h = 10.0;
    let w = 1e-3;
    let alpha = w * w * h / G;
    let series = alpha.sqrt() * (1.0 + alpha / 6.0 - 11.0 * alpha * alpha / 360.0) / h;
    let k = wave_number(w, WaterDepth::Finite(h), G).unwrap();
    assert!((k - series).abs() / series < 1e-13, "{k} vs {series}");
    assert!((celerity(1e-6, WaterDepth::Finite(h), G).unwrap() - (G * h).sqrt()).abs() < 1e-9);
    // group velocity: c/2 in deep water, -> c in shallow water
    let c = celerity(0.8, WaterDepth::Infinite, G).unwrap();
    assert!((group_velocity(0.8, WaterDepth::Infinite, G).unwrap() - 0.5 * c).abs() < 1e-14);
    let cs = celerity(1e-4, WaterDepth::Finite(5.0), G).unwrap();
    assert!((group_velocity(1e-4, WaterDepth::Finite(5.0), G).unwrap() / cs - 1.0).abs() < 1e-8);
    // omega_from_wave_number is the inverse
    let k = wave_number(0.7, WaterDepth::Finite(25.0), G).unwrap();
    assert!((omega_from_wave_number(k, WaterDepth::Finite(25.0), G).unwrap() - 0.7).abs() < 1e-15);
    assert_eq!(wave_number(0.0, WaterDepth::Finite(25.0), G).unwrap(), 0.0);
}

#[test]
fn bad_arguments_are_errors() {
    assert_eq!(
        wave_number(-1.0, WaterDepth::Infinite, G),
        Err(WaveError::Frequency(-1.0))
    );
    assert!(matches!(
        wave_number(f64::NAN, WaterDepth::Infinite, G),
        Err(WaveError::Frequency(_))
    ));
    assert_eq!(
        wave_number(1.0, WaterDepth::Finite(0.0), G),
        Err(WaveError::Depth(0.0))
    );
    assert_eq!(
        wave_number(1.0, WaterDepth::Finite(-3.0), G),
        Err(WaveError::Depth(-3.0))
    );
    assert!(matches!(
        wave_number(1.0, WaterDepth::Finite(f64::NAN), G),
        Err(WaveError::Depth(_))
    ));
    assert_eq!(
        wave_number(1.0, WaterDepth::Infinite, 0.0),
        Err(WaveError::Gravity(0.0))
    );
    assert!(matches!(
        depth_factor(0.1, 1.0, WaterDepth::Infinite),
        Err(WaveError::OutsideWater { .. })
    ));
    assert!(matches!(
        depth_factor(0.1, -11.0, WaterDepth::Finite(10.0)),
        Err(WaveError::OutsideWater { .. })
    ));
}

#[test]
fn elevation_and_pressure_follow_the_project_convention() {
    let (rho, zeta) = (1025.0, 1.5);
    let h = 30.0;
    let wave = RegularWave::new(
        zeta,
        0.6,
        std::f64::consts::PI,
        WaterDepth::Finite(h),
        rho,
        G,
    )
    .unwrap();
    let k = wave.k;
    // head seas: zeta(x, t) = zeta_a cos(w t + k x) (thesis eq. E.7)
    for &(x, t) in &[(0.0, 0.0), (20.0, 1.3), (-55.0, 4.1)] {
        let expect = zeta * (0.6 * t + k * x).cos();
        assert!((wave.elevation(x, 0.0, t) - expect).abs() < 1e-12);
        // linearised dynamic free-surface condition: the dynamic pressure at z = 0 is rho g zeta
        let p0 = wave.pressure(x, 0.0, 0.0, t).unwrap();
        assert!((p0 - rho * G * expect).abs() < 1e-9 * rho * G);
        // finite depth: cosh(k(h+z))/cosh(kh), evaluated directly here
        let z = -7.0;
        let direct = rho * G * expect * (k * (h + z)).cosh() / (k * h).cosh() - rho * G * z;
        assert!((wave.pressure(x, 0.0, z, t).unwrap() - direct).abs() < 1e-9 * rho * G);
    }
    // deep water: e^{kz}; complex amplitude phase -k x cos(beta) (following seas)
    let deep = RegularWave::new(1.0, 1.0, 0.0, WaterDepth::Infinite, rho, G).unwrap();
    let p = deep.pressure_amplitude(10.0, 0.0, -5.0).unwrap();
    let kd = 1.0 / G;
    assert!((p.norm() - rho * G * (-5.0 * kd).exp()).abs() < 1e-9);
    assert!((p.arg() + 10.0 * kd).abs() < 1e-14);
    // very deep finite water: no overflow in cosh for k h ~ 1e3
    let f = depth_factor(2.0, -3.0, WaterDepth::Finite(600.0)).unwrap();
    assert!((f - (-6.0f64).exp()).abs() < 1e-15);
}
