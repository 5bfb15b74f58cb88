//! Rigid-body RAO solve against hand solutions: a 1-DOF heave oscillator and the long-wave limits of a box
//! barge whose Froude-Krylov excitation is integrated analytically here (independently of the crate).

use num_complex::Complex64;
use shipcargo_hydro::{
    rigid_body_rao, ComplexArray, DatabaseArrays, HydroDatabase, MassProperties, Matrix6,
    RadiationLayout, TimeConvention,
};
use std::f64::consts::PI;

const RHO: f64 = 1025.0;
const G: f64 = 9.81;

fn arrays(omega: Vec<f64>, heading: Vec<f64>, dofs: [bool; 6]) -> DatabaseArrays {
    let n = omega.len();
    DatabaseArrays {
        omega,
        heading,
        dofs,
        added_mass: vec![[[0.0; 6]; 6]; n],
        damping: vec![[[0.0; 6]; 6]; n],
        added_mass_zero: None,
        added_mass_infinite: None,
        hydrostatic: None,
        excitation: None,
        froude_krylov: None,
        diffraction: None,
        rao: None,
        mass: None,
        reference_point: [0.0; 3],
        rho: RHO,
        g: G,
        depth: None,
        time_convention: TimeConvention::ExpPlusIwt,
        radiation_layout: RadiationLayout::ForceMotion,
        source: "test".into(),
    }
}

/// Heave-only: |X| = |F| / |C - w^2 (M + A) + i w B|, phase = arg F - arg(Z); given in Capytaine's
/// e^{-iwt} convention to exercise the conversion.
#[test]
fn heave_oscillator_matches_the_hand_solution() {
    let omega: Vec<f64> = (1..=30).map(|k| 0.1 * k as f64).collect();
    let (m, c33) = (2.0e7, 6.0e7);
    let a33 = |w: f64| 1.5e7 + 4.0e6 / (1.0 + w * w);
    let b33 = |w: f64| 3.0e6 * w * (-0.5 * w).exp();
    let f_proj = |w: f64| Complex64::from_polar(5.5e7 * (-0.3 * w * w).exp(), -0.4 + 0.2 * w);
    let mut dofs = [false; 6];
    dofs[2] = true;
    let mut a = arrays(omega.clone(), vec![PI], dofs);
    a.time_convention = TimeConvention::ExpMinusIwt;
    let mut re = vec![[0.0; 6]; omega.len()];
    let mut im = vec![[0.0; 6]; omega.len()];
    for (k, &w) in omega.iter().enumerate() {
        a.added_mass[k][2][2] = a33(w);
        a.damping[k][2][2] = b33(w);
        let cap = f_proj(w).conj(); // what Capytaine would store
        re[k][2] = cap.re;
        im[k][2] = cap.im;
    }
    let mut c = [[0.0; 6]; 6];
    c[2][2] = c33;
    a.hydrostatic = Some(c);
    a.excitation = Some(ComplexArray {
        re: vec![re],
        im: vec![im],
        dofs,
    });
    let db = HydroDatabase::from_arrays(a).unwrap();
    let mut mm: Matrix6 = [[0.0; 6]; 6];
    mm[2][2] = m;
    let r = rigid_body_rao(
        &db,
        &MassProperties {
            matrix: Some(mm),
            ..Default::default()
        },
    )
    .unwrap();
    let mut worst = 0.0f64;
    for (k, &w) in omega.iter().enumerate() {
        let z = Complex64::new(c33 - w * w * (m + a33(w)), w * b33(w));
        let amp = f_proj(w).norm() / z.norm();
        let phase = f_proj(w).arg() - z.arg();
        let x = r.rao.values[0][k][2];
        worst = worst.max((x - Complex64::from_polar(amp, phase)).norm() / amp);
    }
    assert!(worst < 1e-12, "worst relative error {worst:e}");
    assert_eq!(r.dofs, dofs);
}

/// Froude-Krylov force and moment on a box (length l, beam b, draught t) in deep water, per unit amplitude,
/// project convention: incident pressure p = rho g e^{kz} e^{-i k c x} (c = cos beta, waves along x).
/// Returns (F1, F3, M5) about the waterline origin; M5 = (r x F)_y = z F1 - x F3 with the pressure pushing
/// along the inward normal.
fn box_froude_krylov(k: f64, c: f64, l: f64, b: f64, t: f64) -> (Complex64, Complex64, Complex64) {
    let i = Complex64::i();
    let a = k * c;
    let rg = RHO * G;
    // I0 = int e^{-iax} dx, I1 = int x e^{-iax} dx over [-l/2, l/2].
    let (i0, i1) = if a.abs() < 1e-12 {
        (Complex64::new(l, 0.0), Complex64::new(0.0, 0.0))
    } else {
        let s = (a * l / 2.0).sin();
        let co = (a * l / 2.0).cos();
        (
            Complex64::new(2.0 * s / a, 0.0),
            i * (l * co / a - 2.0 * s / (a * a)),
        )
    };
    let ekt = (-k * t).exp();
    // Bottom z = -t, inward normal +z.
    let f3 = rg * ekt * b * i0;
    let m5_bottom = -rg * ekt * b * i1;
    // Ends: aft (x = -l/2) inward normal +x, fore (x = +l/2) inward normal -x.
    let ends = (i * a * l / 2.0).exp() - (-i * a * l / 2.0).exp();
    let j0 = (1.0 - ekt) / k; // int_{-t}^0 e^{kz} dz
    let j1 = -1.0 / (k * k) + ekt * (t / k + 1.0 / (k * k)); // int z e^{kz} dz
    let f1 = rg * b * ends * j0;
    let m5_ends = rg * b * ends * j1;
    (f1, f3, m5_bottom + m5_ends)
}

/// Long waves: heave RAO -> 1 and pitch RAO -> i k cos(beta) (the hull follows the surface slope; positive
/// pitch = bow down = -d eta/dx), surge -> -i cos(beta) (orbital displacement), with Froude-Krylov forcing only.
#[test]
fn box_barge_long_wave_limits() {
    let (l, b, t) = (171.0, 42.0, 6.5);
    let vol = l * b * t;
    let m = RHO * vol;
    let z_g = 4.0; // above the waterline: exercises the surge-pitch coupling m z_G
    let omega: Vec<f64> = vec![0.01, 0.02, 0.04, 0.08, 0.15];
    let headings = vec![0.0, PI];
    let dofs = [true, false, true, false, true, false];
    let mut a = arrays(omega.clone(), headings.clone(), dofs);
    // Hand hydrostatics: C33 = rho g A_wp, C55 = rho g (I_wp + V (z_B - z_G)); symmetric box: C35 = 0.
    let mut c = [[0.0; 6]; 6];
    c[2][2] = RHO * G * l * b;
    c[4][4] = RHO * G * (b * l.powi(3) / 12.0 + vol * (-t / 2.0 - z_g));
    a.hydrostatic = Some(c);
    let mut re = vec![vec![[0.0; 6]; omega.len()]; 2];
    let mut im = re.clone();
    for (h, beta) in headings.iter().enumerate() {
        for (k, &w) in omega.iter().enumerate() {
            let kw = w * w / G;
            let (f1, f3, m5) = box_froude_krylov(kw, beta.cos(), l, b, t);
            for (d, f) in [(0, f1), (2, f3), (4, m5)] {
                re[h][k][d] = f.re;
                im[h][k][d] = f.im;
            }
        }
    }
    a.excitation = Some(ComplexArray { re, im, dofs });
    let db = HydroDatabase::from_arrays(a).unwrap();
    let mass = MassProperties {
        mass: Some(m),
        centre_of_gravity: Some([0.0, 0.0, z_g]),
        radii_of_gyration: Some([0.35 * b, 0.25 * l, 0.26 * l]),
        ..Default::default()
    };
    let r = rigid_body_rao(&db, &mass).unwrap();
    let mut prev = [f64::INFINITY; 3];
    for (k, &w) in omega.iter().enumerate().rev() {
        let kw = w * w / G;
        let mut err = [0.0f64; 3];
        for (h, beta) in headings.iter().enumerate() {
            let x = r.rao.values[h][k];
            let cb = beta.cos();
            err[0] = err[0].max((x[0] - Complex64::new(0.0, -cb)).norm());
            err[1] = err[1].max((x[2] - 1.0).norm());
            err[2] = err[2].max((x[4] / Complex64::new(0.0, kw * cb) - 1.0).norm());
        }
        println!(
            "box barge, omega {w:5.2} rad/s, kL {:.4}: |surge + i cos b| {:.2e}, |heave - 1| {:.2e}, \
             |pitch/(i k cos b) - 1| {:.2e}",
            kw * l,
            err[0],
            err[1],
            err[2]
        );
        // Heave (O(k^2)) and pitch (O(k)) errors must shrink as the waves lengthen; surge keeps an O(k T)
        // term of changing sign (orbital decay with depth, pitch coupling), so only its limit is checked.
        for d in 1..3 {
            assert!(
                err[d] <= prev[d] * 1.0001,
                "dof {d}: error grew from {} to {}",
                prev[d],
                err[d]
            );
        }
        prev = err;
    }
    assert!(
        prev.iter().all(|e| *e < 1e-4),
        "errors at the longest wave {prev:?}"
    );
}

/// A database RAO equal to the solution compares to zero; the comparison names heading and DOF.
#[test]
fn comparison_with_the_database_rao() {
    let omega: Vec<f64> = vec![0.3, 0.6, 0.9];
    let mut dofs = [false; 6];
    dofs[2] = true;
    let mut a = arrays(omega.clone(), vec![PI], dofs);
    let mut c = [[0.0; 6]; 6];
    c[2][2] = 1.0e6;
    a.hydrostatic = Some(c);
    let f = [
        Complex64::new(1.0e6, 2.0e5),
        Complex64::new(8.0e5, 3.0e5),
        Complex64::new(2.0e5, -1.0e5),
    ];
    let m = 1.0e5;
    let x: Vec<Complex64> = omega
        .iter()
        .zip(&f)
        .map(|(w, f)| f / (1.0e6 - w * w * m))
        .collect();
    let pack = |v: &[Complex64]| ComplexArray {
        re: vec![v.iter().map(|z| [0.0, 0.0, z.re, 0.0, 0.0, 0.0]).collect()],
        im: vec![v.iter().map(|z| [0.0, 0.0, z.im, 0.0, 0.0, 0.0]).collect()],
        dofs,
    };
    a.excitation = Some(pack(&f));
    let mut own = x.clone();
    own[1] *= 1.1; // 10 % off at one frequency
    a.rao = Some(pack(&own));
    let db = HydroDatabase::from_arrays(a).unwrap();
    let mut mm = [[0.0; 6]; 6];
    mm[2][2] = m;
    let r = rigid_body_rao(
        &db,
        &MassProperties {
            matrix: Some(mm),
            ..Default::default()
        },
    )
    .unwrap();
    let cmp = &r.comparison.unwrap()[0];
    assert_eq!(cmp.dof, "heave");
    let peak = own.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let expect = (own[1] - x[1]).norm() / peak;
    assert!(
        (cmp.max_relative_difference - expect).abs() < 1e-12
            && (cmp.omega_of_max - 0.6).abs() < 1e-15
    );
}

/// Mass matrix about a reference point from CoG and radii of gyration (parallel-axis terms by hand).
#[test]
fn mass_matrix_about_the_reference_point() {
    let p = MassProperties::from_toml_str(
        "mass = 2.0e7\ncentre_of_gravity = [3.0, 0.0, 5.0]\nradii_of_gyration = [15.0, 45.0, 46.0]\n",
        "MASS.toml",
    )
    .unwrap();
    let m = p.matrix_about([1.0, 0.0, 0.0]).unwrap();
    let (ms, rx, rz) = (2.0e7, 2.0, 5.0);
    assert_eq!(m[0][0], ms);
    assert!((m[0][4] - ms * rz).abs() < 1e-6); // surge due to pitch: + m z_G
    assert!((m[2][4] + ms * rx).abs() < 1e-6); // heave due to pitch: - m x_G
    assert!((m[4][0] - ms * rz).abs() < 1e-6 && (m[4][2] + ms * rx).abs() < 1e-6);
    assert!((m[4][4] - ms * (45.0f64.powi(2) + rx * rx + rz * rz)).abs() < 1e-3);
    assert!((m[3][3] - ms * (15.0f64.powi(2) + rz * rz)).abs() < 1e-3);
    // Inertia tensor component I_xz = -sum m x z: the parallel-axis term is -m r_x r_z.
    assert!(
        (m[3][5] + ms * rx * rz).abs() < 1e-3,
        "I_xz about the point: {}",
        m[3][5]
    );
    let e = MassProperties::from_toml_str("mass = 1.0\nunknown = 3\n", "bad.toml").unwrap_err();
    assert!(e.to_string().contains("bad.toml") && e.to_string().contains("unknown"));
}
