//! Pressure distribution (thesis eq. E.9-E.11) on a box barge, where the Froude-Krylov heave force and pitch
//! moment are known in closed form, and against a brute-force scan of the thesis' objective E.10.

use num_complex::Complex64;
use shipcargo_hydro::pressure::{
    pressure_distribution, wave_shape, Mismatch, PressureError, PressureVariant, StationTable,
};
use shipcargo_hydro::waves::{wave_number, WaterDepth};

const RHO: f64 = 1025.0;
const G: f64 = 9.81;

fn box_stations(n: usize, l: f64, b: f64, t: f64) -> StationTable {
    let x: Vec<f64> = (0..n)
        .map(|i| -l / 2.0 + l * i as f64 / (n - 1) as f64)
        .collect();
    StationTable::new(x, vec![b; n], vec![t; n]).unwrap()
}

/// Froude-Krylov heave force and pitch moment of a wall-sided box (only the flat bottom carries vertical
/// pressure): P = rho g e^{-kT} e^{-i kappa x}, kappa = k cos(beta), a = L/2:
///   F3 = rho g B e^{-kT} 2 sin(kappa a) / kappa
///   F5 = -rho g B e^{-kT} int x e^{-i kappa x} dx = 2 i rho g B e^{-kT} (sin(kappa a)/kappa^2 - a cos(kappa a)/kappa)
fn froude_krylov_box(k: f64, beta: f64, l: f64, b: f64, t: f64) -> (Complex64, Complex64) {
    let kappa = k * beta.cos();
    let a = l / 2.0;
    let amp = RHO * G * b * (-k * t).exp();
    if kappa.abs() < 1e-12 {
        return (Complex64::new(amp * l, 0.0), Complex64::new(0.0, 0.0));
    }
    let f3 = amp * 2.0 * (kappa * a).sin() / kappa;
    let f5 = Complex64::new(
        0.0,
        2.0 * amp * ((kappa * a).sin() / (kappa * kappa) - a * (kappa * a).cos() / kappa),
    );
    (Complex64::new(f3, 0.0), f5)
}

#[test]
fn box_in_waves_heave_variant_implies_the_froude_krylov_pitch_moment() {
    let (l, b, t) = (150.0, 36.0, 6.0);
    // 21 stations as in the thesis; short waves are integrated on sub-intervals, not at the stations
    let st = box_stations(21, l, b, t);
    let mut worst = 0.0f64;
    for &omega in &[0.1, 0.3, 0.6, 0.9, 1.2, 2.0] {
        for &beta in &[std::f64::consts::PI, 0.0, 2.0] {
            let k = wave_number(omega, WaterDepth::Infinite, G).unwrap();
            let (f3, f5) = froude_krylov_box(k, beta, l, b, t);
            if f3.norm() < 1e-3 * RHO * G * b * l {
                continue; // near a cancellation of the heave force: the heave variant is ill-posed there
            }
            let d = pressure_distribution(
                &st,
                k,
                beta,
                WaterDepth::Infinite,
                PressureVariant::Heave,
                f3,
            )
            .unwrap();
            // the distribution is the FK pressure itself: p_a = rho g (per metre of wave amplitude), in phase
            let tol = 1e-9;
            assert!(
                (d.amplitude / (RHO * G) - 1.0).abs() < tol,
                "w {omega} beta {beta}: p_a {}",
                d.amplitude
            );
            assert!((d.heave_force - f3).norm() < tol * f3.norm());
            let scale = RHO * G * b * l * l;
            worst = worst
                .max((d.amplitude / (RHO * G) - 1.0).abs())
                .max((d.pitch_moment - f5).norm() / scale);
            assert!(
                (d.pitch_moment - f5).norm() < tol * scale,
                "w {omega} beta {beta}: {} vs {f5}",
                d.pitch_moment
            );
            // nodal forces sum to F3 and their first moment is -F5
            let sum: Complex64 = d.nodal_force.iter().sum();
            let mom: Complex64 = d.nodal_force.iter().zip(&d.x).map(|(f, x)| -f * *x).sum();
            assert!((sum - f3).norm() < tol * f3.norm());
            assert!((mom - f5).norm() < tol * scale);
            let hsum: Complex64 = d.hermite_force.iter().sum();
            assert!((hsum - f3).norm() < tol * f3.norm());
            // Hermite loads do the virtual work of f on the rigid pitch field w = x (w_i = x_i, theta_i = 1):
            // sum F_i x_i + M_i = int x f dx = -F5
            let hwork: Complex64 = d
                .hermite_force
                .iter()
                .zip(&d.hermite_moment)
                .zip(&d.x)
                .map(|((f, m), x)| f * *x + m)
                .sum();
            assert!(
                (hwork + f5).norm() < tol * scale,
                "w {omega} beta {beta}: Hermite work"
            );
            // and the pitch variant aimed at this F5 gives back the same distribution and F3
            if f5.norm() > 1e-3 * scale {
                let p = pressure_distribution(
                    &st,
                    k,
                    beta,
                    WaterDepth::Infinite,
                    PressureVariant::Pitch,
                    f5,
                )
                .unwrap();
                assert!((p.heave_force - f3).norm() < 1e-8 * f3.norm());
                let mm = Mismatch::of(&p, f3, f5);
                assert!(mm.heave_amplitude.abs() < 1e-8 && mm.pitch_amplitude.abs() < 1e-12);
            }
        }
    }
    println!(
        "VALIDATION|hydro|heave-matched pressure distribution on a box barge, 0.1-2 rad/s, three headings (thesis eq. E.9-E.10)|the Froude-Krylov pressure rho g and pitch moment in closed form|{worst:.1e}|1e-9|hydro/tests/pressure_box.rs::box_in_waves_heave_variant_implies_the_froude_krylov_pitch_moment"
    );
}

#[test]
fn long_waves_give_hydrostatic_pressure_and_a_zero_pitch_moment_on_a_symmetric_box() {
    let (l, b, t) = (100.0, 20.0, 5.0);
    let st = box_stations(11, l, b, t);
    let k = wave_number(0.01, WaterDepth::Infinite, G).unwrap();
    let c33 = RHO * G * b * l;
    let d = pressure_distribution(
        &st,
        k,
        std::f64::consts::PI,
        WaterDepth::Infinite,
        PressureVariant::Heave,
        Complex64::new(c33, 0.0),
    )
    .unwrap();
    assert!((d.amplitude / (RHO * G) - 1.0).abs() < 1e-4);
    assert!(d.pitch_moment.norm() < 1e-3 * c33 * l);
}

#[test]
fn closed_form_phase_is_the_minimum_of_the_thesis_objective() {
    // An asymmetric hull-like station table, thesis eq. E.10 evaluated literally on a fine phase grid:
    // f(eps) = F3a / sum_i A_i e^{-k d_i} cos(k x_i + eps), minimised over f > 0.
    let x: Vec<f64> = (0..21).map(|i| -85.5 + 171.0 * i as f64 / 20.0).collect();
    let breadth: Vec<f64> = x
        .iter()
        .map(|&x: &f64| {
            if x > 20.0 {
                42.0 * (1.0 - ((x - 20.0) / 70.0).powi(2))
            } else {
                42.0
            }
        })
        .collect();
    let draught: Vec<f64> = x
        .iter()
        .map(|&x| {
            if x < -50.0 {
                6.5 - 4.0 * (-50.0 - x) / 35.5
            } else {
                6.5
            }
        })
        .collect();
    let st = StationTable::new(x.clone(), breadth.clone(), draught.clone()).unwrap();
    let f3a = 5.0e7;
    for &omega in &[0.12, 0.4, 0.6, 1.12] {
        let k = wave_number(omega, WaterDepth::Infinite, G).unwrap();
        // thesis discretisation: tributary areas A_i at the nodes, head seas phase + k x_i
        let mut area = vec![0.0; x.len()];
        for i in 0..x.len() - 1 {
            let h = x[i + 1] - x[i];
            area[i] += h / 6.0 * (2.0 * breadth[i] + breadth[i + 1]);
            area[i + 1] += h / 6.0 * (breadth[i] + 2.0 * breadth[i + 1]);
        }
        let denom = |eps: f64| -> f64 {
            (0..x.len())
                .map(|i| area[i] * (-k * draught[i]).exp() * (k * x[i] + eps).cos())
                .sum()
        };
        let mut best = (f64::INFINITY, 0.0);
        let n = 200_000;
        for j in 0..n {
            let eps = -std::f64::consts::PI + 2.0 * std::f64::consts::PI * j as f64 / n as f64;
            let f = f3a / denom(eps);
            if f > 0.0 && f < best.0 {
                best = (f, eps);
            }
        }
        // the library on the same nodal discretisation: nodal shape integrals with b D lumped per node are what
        // the thesis sums; compare with the library's own (consistent) integral at the same tolerance as the
        // two discretisations agree, and the phase law exactly on the thesis sum.
        let s: Complex64 = (0..x.len())
            .map(|i| Complex64::from_polar(area[i] * (-k * draught[i]).exp(), k * x[i]))
            .sum();
        assert!(
            (best.0 / (f3a / s.norm()) - 1.0).abs() < 1e-9,
            "w {omega}: scan {} vs closed {}",
            best.0,
            f3a / s.norm()
        );
        let dphi = (best.1 + s.arg() + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
            - std::f64::consts::PI;
        assert!(
            dphi.abs() < 1e-4,
            "w {omega}: scan phase {} vs -arg S {}",
            best.1,
            -s.arg()
        );
        let d = pressure_distribution(
            &st,
            k,
            std::f64::consts::PI,
            WaterDepth::Infinite,
            PressureVariant::Heave,
            Complex64::new(f3a, 0.0),
        )
        .unwrap();
        assert!((d.heave_force.re - f3a).abs() < 1e-6 * f3a && d.heave_force.im.abs() < 1e-6 * f3a);
        // p_a of the consistent integral vs the nodal sum: same within the discretisation difference
        assert!(
            (d.amplitude / best.0 - 1.0).abs() < 0.05 + 2.0 * (k * 8.55).powi(2),
            "w {omega}: {} vs {}",
            d.amplitude,
            best.0
        );
        let shape = wave_shape(&st, k, std::f64::consts::PI, WaterDepth::Infinite).unwrap();
        assert!((d.thesis_phase + shape.heave.arg()).abs() < 1e-12);
    }
}

#[test]
fn bad_input_is_an_error() {
    let st = box_stations(5, 100.0, 20.0, 5.0);
    let k = 0.1;
    assert!(matches!(
        pressure_distribution(
            &st,
            f64::NAN,
            0.0,
            WaterDepth::Infinite,
            PressureVariant::Heave,
            Complex64::new(1.0, 0.0)
        ),
        Err(PressureError::WaveNumber(_))
    ));
    assert!(matches!(
        pressure_distribution(
            &st,
            k,
            0.0,
            WaterDepth::Infinite,
            PressureVariant::Heave,
            Complex64::new(f64::NAN, 0.0)
        ),
        Err(PressureError::Target { .. })
    ));
    // a symmetric box in long head waves has no pitch moment to scale: the pitch variant is degenerate
    let e = pressure_distribution(
        &st,
        0.0,
        std::f64::consts::PI,
        WaterDepth::Infinite,
        PressureVariant::Pitch,
        Complex64::new(1e6, 0.0),
    );
    assert!(matches!(e, Err(PressureError::Degenerate { .. })), "{e:?}");
    assert!(StationTable::new(vec![0.0, 0.0], vec![1.0, 1.0], vec![1.0, 1.0]).is_err());
    let csv = "# c\nx_m,breadth_m,draught_m\n0,10,2\n5,abc,2\n";
    let e = StationTable::from_csv_str(csv, "s.csv").unwrap_err();
    assert_eq!(
        e.to_string(),
        "s.csv:4: column 'breadth_m': 'abc' is not a number"
    );
    let e = StationTable::from_csv_str("x_m,breadth_m\n0,1\n1,1\n", "t.csv").unwrap_err();
    assert!(
        e.to_string()
            .contains("required column 'draught_m' missing"),
        "{e}"
    );
    let e = StationTable::from_csv_str("x_m,breadth_m,draught_m\n0,1,1\n-1,1,1\n", "u.csv")
        .unwrap_err();
    assert!(e.to_string().starts_with("u.csv:3:"), "{e}");
}
