//! Discretisation and elevation records: variance identities, repeat period, seeded phases, CSV round trip,
//! the recursive record against direct evaluation, and sample statistics of a record against the spectrum.

use num_complex::Complex64;
use shipcargo_seas::extremes::upcrossings;
use shipcargo_seas::{Components, Discretisation, SeaError, Spacing, Spectrum};
use std::f64::consts::PI;

fn jonswap() -> Spectrum {
    Spectrum::jonswap(3.0, 10.0, 3.3).unwrap()
}

#[test]
fn equal_spacing_variance_is_the_midpoint_rule_of_m0() {
    let s = jonswap();
    let wp = 2.0 * PI / 10.0;
    let disc = Discretisation {
        components: 3000,
        omega_min: 0.3 * wp,
        omega_max: 8.0 * wp,
        spacing: Spacing::Equal,
    };
    let c = Components::from_spectrum(&s, &disc, 7).unwrap();
    assert_eq!(c.len(), 3000);
    let dw = disc.d_omega();
    assert!((c.omega[0] - (disc.omega_min + 0.5 * dw)).abs() < 1e-12);
    assert!(((c.omega[2999] - c.omega[0]) - 2999.0 * dw).abs() < 1e-9);
    // The band [0.3, 8] omega_p holds m0 less the tail 1.25/8^4 of the omega^-5 law (times A_gamma).
    let m0 = s.moment(0).unwrap();
    let tail = (1.0 - 0.287 * 3.3f64.ln()) * 5.0 / 16.0 * 9.0 / (4.0 * 8f64.powi(4));
    let band = m0 - tail;
    assert!(
        (c.variance() / band - 1.0).abs() < 3e-4,
        "{} vs {}",
        c.variance(),
        band
    );
    // Equal spacing: repeat period 2 pi / d_omega.
    let period = c.repeat_period().unwrap();
    assert!((period - 2.0 * PI / dw).abs() < 1e-6 * period);
    c.check_duration(0.99 * period).unwrap();
    let err = c.check_duration(period * 1.01).unwrap_err();
    assert!(
        matches!(
            err,
            SeaError::DurationExceedsRepeatPeriod {
                components: 3000,
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().starts_with("duration = "), "{err}");
}

#[test]
fn random_spacing_is_aperiodic_and_unbiased() {
    let s = jonswap();
    let disc = Discretisation {
        components: 400,
        omega_min: 0.2,
        omega_max: 3.0,
        spacing: Spacing::Random,
    };
    let dw = disc.d_omega();
    let mut mean_var = 0.0;
    let seeds = 200;
    for seed in 0..seeds {
        let c = Components::from_spectrum(&s, &disc, seed).unwrap();
        for (i, &w) in c.omega.iter().enumerate() {
            assert!(w >= 0.2 + i as f64 * dw && w <= 0.2 + (i + 1) as f64 * dw);
        }
        assert_eq!(c.repeat_period(), None);
        c.check_duration(1e7).unwrap();
        mean_var += c.variance() / seeds as f64;
    }
    // E[variance] = int_band S (stratified sampling); the band integral from a fine midpoint rule.
    let fine = Components::from_spectrum(
        &s,
        &Discretisation {
            components: 200_000,
            spacing: Spacing::Equal,
            ..disc
        },
        0,
    )
    .unwrap();
    assert!(
        (mean_var / fine.variance() - 1.0).abs() < 2e-3,
        "{mean_var} vs {}",
        fine.variance()
    );
}

#[test]
fn phases_are_seeded_and_uniform() {
    let s = jonswap();
    let disc = Discretisation {
        components: 20_000,
        omega_min: 0.2,
        omega_max: 3.0,
        spacing: Spacing::Equal,
    };
    let a = Components::from_spectrum(&s, &disc, 11).unwrap();
    let b = Components::from_spectrum(&s, &disc, 11).unwrap();
    let c = Components::from_spectrum(&s, &disc, 12).unwrap();
    assert_eq!(a, b);
    assert_ne!(a.phase, c.phase);
    // Uniform on [0, 2 pi): mean pi, variance (2 pi)^2 / 12; sampling sd of the mean 2 pi / sqrt(12 n).
    let n = a.phase.len() as f64;
    let mean = a.phase.iter().sum::<f64>() / n;
    let var = a.phase.iter().map(|p| (p - mean).powi(2)).sum::<f64>() / n;
    assert!(a.phase.iter().all(|&p| (0.0..2.0 * PI).contains(&p)));
    assert!((mean - PI).abs() < 4.0 * 2.0 * PI / (12.0 * n).sqrt());
    assert!((var / (4.0 * PI * PI / 12.0) - 1.0).abs() < 0.03);
}

#[test]
fn csv_round_trip_and_errors() {
    let dir = std::env::temp_dir().join(format!("seas-components-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let c = Components::from_spectrum(
        &jonswap(),
        &Discretisation {
            components: 50,
            omega_min: 0.3,
            omega_max: 2.0,
            spacing: Spacing::Random,
        },
        3,
    )
    .unwrap();
    let path = dir.join("c.csv");
    c.write_csv(&path).unwrap();
    assert_eq!(Components::read_csv(&path).unwrap(), c);

    let missing = dir.join("missing.csv");
    std::fs::write(&missing, "omega_rad_s,amplitude_m\n0.5,0.1\n").unwrap();
    let err = Components::read_csv(&missing).unwrap_err();
    assert!(
        matches!(
            err,
            SeaError::MissingColumn {
                column: "phase_rad",
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().ends_with("missing column phase_rad"));

    let negative = dir.join("negative.csv");
    std::fs::write(
        &negative,
        "omega_rad_s,amplitude_m,phase_rad\n0.5,0.1,0\n0.6,-0.2,1\n",
    )
    .unwrap();
    let err = Components::read_csv(&negative).unwrap_err();
    assert!(
        matches!(err, SeaError::Negative { column: "amplitude_m", line: 3, value, .. } if value == -0.2),
        "{err}"
    );

    let zero = dir.join("zero.csv");
    std::fs::write(&zero, "omega_rad_s,amplitude_m,phase_rad\n0.0,0.1,0\n").unwrap();
    let err = Components::read_csv(&zero).unwrap_err();
    assert!(
        err.to_string()
            .ends_with("line 2: omega_rad_s = 0 must be > 0"),
        "{err}"
    );

    let text = dir.join("text.csv");
    std::fs::write(&text, "omega_rad_s,amplitude_m,phase_rad\n0.5,abc,0\n").unwrap();
    let err = Components::read_csv(&text).unwrap_err();
    assert!(err.to_string().contains("amplitude_m = \"abc\""), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn recursive_record_matches_direct_evaluation_and_phase_convention() {
    let c = Components::from_spectrum(
        &jonswap(),
        &Discretisation {
            components: 300,
            omega_min: 0.2,
            omega_max: 3.0,
            spacing: Spacing::Random,
        },
        5,
    )
    .unwrap();
    let (t0, dt, n) = (12.5, 0.37, 5000);
    let series = c.elevation_series(t0, dt, n);
    for k in (0..n).step_by(97) {
        let t = t0 + k as f64 * dt;
        assert!((series[k] - c.elevation(t)).abs() < 1e-11, "t = {t}");
    }
    // Response with H = |H| e^{i theta}: each component scaled and advanced by theta.
    let h: Vec<Complex64> = c
        .omega
        .iter()
        .map(|&w| Complex64::from_polar(2.0 + w, 0.3 * w))
        .collect();
    let r = c.response(&h, t0, dt, 200).unwrap();
    for (k, &value) in r.iter().enumerate() {
        let t = t0 + k as f64 * dt;
        let direct: f64 = (0..c.len())
            .map(|i| {
                (2.0 + c.omega[i])
                    * c.amplitude[i]
                    * (c.omega[i] * t + c.phase[i] + 0.3 * c.omega[i]).cos()
            })
            .sum();
        assert!((value - direct).abs() < 1e-10);
    }
}

#[test]
fn record_statistics_match_the_spectrum() {
    // One 3-hour record of 1500 random-spaced components: sample variance within its sampling error of
    // sum a^2/2, and the number of zero upcrossings within sampling error of duration / Tz.
    let s = jonswap();
    let c = Components::from_spectrum(
        &s,
        &Discretisation {
            components: 1500,
            omega_min: 0.25,
            omega_max: 3.2,
            spacing: Spacing::Random,
        },
        21,
    )
    .unwrap();
    let (dt, duration) = (0.25, 10800.0);
    let n = (duration / dt) as usize;
    let eta = c.elevation_series(0.0, dt, n);
    let var = eta.iter().map(|e| e * e).sum::<f64>() / n as f64;
    let m0 = c.variance();
    let m2: f64 = c
        .omega
        .iter()
        .zip(&c.amplitude)
        .map(|(w, a)| 0.5 * a * a * w * w)
        .sum();
    let tz = 2.0 * PI * (m0 / m2).sqrt();
    // About duration / (2 Tc) ~ 700 independent samples of eta^2: relative sd of the variance ~ 0.05.
    println!("variance {var:.4} vs {m0:.4}; Tz {tz:.3} s");
    assert!((var / m0 - 1.0).abs() < 0.15);
    let count = upcrossings(&eta, 0.0) as f64;
    let expected = duration / tz;
    println!("upcrossings {count} vs {expected:.1}");
    assert!((count / expected - 1.0).abs() < 0.05);
}

#[test]
fn csv_errors_name_the_line_after_comments_and_blank_lines() {
    let dir = std::env::temp_dir().join(format!("seas-components-lines-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("c.csv");
    std::fs::write(
        &path,
        "# waves\n\nomega_rad_s, amplitude_m, phase_rad, note\n# first row\n0.5, 0.1, 0, a\n\n0.6, NaN, 1, b\n",
    )
    .unwrap();
    let err = Components::read_csv(&path).unwrap_err();
    assert!(
        matches!(&err, SeaError::BadNumber { column: "amplitude_m", line: 7, value, .. } if value == "NaN"),
        "{err}"
    );
    std::fs::write(
        &path,
        "omega_rad_s,amplitude_m,phase_rad\n# sorted\n0.6,0.1,0\n\n0.5,0.1,0\n",
    )
    .unwrap();
    let err = Components::read_csv(&path).unwrap_err();
    assert!(
        err.to_string()
            .ends_with("line 5: omega_rad_s = 0.5 does not increase (previous 0.6)"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
