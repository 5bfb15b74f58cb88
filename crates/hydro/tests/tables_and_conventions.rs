//! CSV tables, time/phase conventions of every source, the array constructor (Capytaine layout) and
//! frequency interpolation of complex excitation.

use num_complex::Complex64;
use shipcargo_hydro::table::{assemble_tables, parse_table};
use shipcargo_hydro::{
    ComplexArray, ComplexInterpolation, DatabaseArrays, Extrapolation, HydroDatabase, HydroError,
    Interpolation, RadiationLayout, TimeConvention,
};
use std::f64::consts::PI;

fn radiation_tables(freq_col: &str, freqs: &[&str]) -> (String, String) {
    let mut a = format!(
        "# quantity: added_mass\n# rho: 1000\n# g: 9.80665\n# depth: 50\n{freq_col},i,j,value\n"
    );
    let mut b = format!("# quantity: damping\n{freq_col},i,j,value\n");
    for (k, f) in freqs.iter().enumerate() {
        a += &format!(
            "{f},heave,heave,{}\n{f},pitch,pitch,{}\n{f},3,5,{}\n",
            1.0e6 + k as f64,
            2.0e8,
            -3.0e5
        );
        b += &format!(
            "{f},heave,heave,{}\n{f},pitch,pitch,{}\n{f},heave,pitch,0\n",
            1.0e5, 2.0e7
        );
    }
    (a, b)
}

/// The same complex excitation written as amplitude/phase-lead, amplitude/phase-lag (deg) and Capytaine
/// re/im (e^{-iwt}) gives the same project amplitude; period columns give omega = 2 pi / T.
#[test]
fn one_excitation_three_notations() {
    let x = [
        Complex64::from_polar(3.0e6, 0.4),
        Complex64::from_polar(2.0e6, -2.9),
        Complex64::from_polar(1.0e6, 3.1),
    ];
    let periods = ["20", "10", "5"];
    let (a, b) = radiation_tables("period", &periods);
    let mut lead = "# quantity: excitation\n# frequency: period\n# phase_convention: lead\n# phase_unit: deg\nperiod,heading,dof,amplitude,phase\n".to_string();
    let mut lag = "# quantity: excitation\n# phase_convention: cos(wt - phase)\n# phase_unit: rad\nperiod,heading,dof,amplitude,phase\n".to_string();
    let mut cap = "# quantity: excitation\n# time_convention: exp(-iwt)\n# phase_unit: deg\nperiod,heading,dof,re,im\n".to_string();
    for (k, t) in periods.iter().enumerate() {
        let z = x[k];
        lead += &format!("{t},180,heave,{},{}\n", z.norm(), z.arg().to_degrees());
        lag += &format!("{t},{},heave,{},{}\n", PI, z.norm(), -z.arg());
        let c = z.conj(); // Capytaine's amplitude of the same signal
        cap += &format!("{t},180,heave,{},{}\n", c.re, c.im);
    }
    let mut dbs = vec![];
    for exc in [&lead, &lag, &cap] {
        let tables = vec![
            parse_table(&a, "a.csv").unwrap(),
            parse_table(&b, "b.csv").unwrap(),
            parse_table(exc, "x.csv").unwrap(),
        ];
        dbs.push(assemble_tables(tables).unwrap());
    }
    for db in &dbs {
        assert_eq!((db.rho, db.g, db.depth), (1000.0, 9.80665, Some(50.0)));
        assert!(
            (db.omega[0] - 2.0 * PI / 20.0).abs() < 1e-12 && (db.heading[0] - PI).abs() < 1e-12
        );
        assert_eq!(
            db.added_mass[0][2][2], 1.0e6,
            "sorted by omega: period 20 s first"
        );
        assert_eq!(
            db.added_mass[0][2][4], -3.0e5,
            "i = force (heave), j = motion (pitch)"
        );
        let e = db.excitation.as_ref().unwrap();
        // omega increasing = period decreasing: index k holds periods[k].
        for (k, xk) in x.iter().enumerate() {
            assert!(
                (e.values[0][k][2] - xk).norm() < 1e-9 * xk.norm(),
                "{:?}",
                e.values[0][k][2]
            );
        }
    }
    // A re/im table without a time convention is refused, naming the missing key.
    let bad = cap.replace("# time_convention: exp(-iwt)\n", "");
    let e = parse_table(&bad, "x.csv").unwrap_err().to_string();
    assert!(e.contains("x.csv") && e.contains("time_convention"), "{e}");
}

#[test]
fn csv_bad_input_names_file_line_and_problem() {
    let (a, b) = radiation_tables("omega", &["0.5", "0.7", "0.9"]);
    let cases = [
        (
            a.replace("0.7,pitch,pitch", "0.7,pitch,bogus"),
            "line 10",
            "bogus",
        ),
        (
            a.replace("0.7,heave,heave,1000001", "0.7,heave,heave,NaN"),
            "line 9",
            "finite",
        ),
        (a.replace("0.9,", "0.6,"), "not monotonic", ""),
        (a.replace("# quantity: added_mass\n", ""), "quantity", ""),
        (
            a.replace("0.7,heave,heave,1000001\n", ""),
            "does not have the same",
            "heave",
        ),
    ];
    for (text, want, also) in cases {
        let e = parse_table(&text, "am.csv").unwrap_err().to_string();
        let line_ok = if let Some(n) = want.strip_prefix("line ") {
            e.contains(&format!("am.csv:{n}"))
        } else {
            e.contains(want)
        };
        assert!(
            line_ok && e.contains(also) && e.contains("am.csv"),
            "{want}: {e}"
        );
    }
    // Missing frequency between files.
    let (_, b2) = radiation_tables("omega", &["0.5", "0.7"]);
    let e = assemble_tables(vec![
        parse_table(&a, "am.csv").unwrap(),
        parse_table(&b2, "b.csv").unwrap(),
    ])
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("b.csv") && e.contains("frequencies differ"),
        "{e}"
    );
    let e = assemble_tables(vec![parse_table(&b, "b.csv").unwrap()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("added_mass"), "{e}");
}

fn capytaine_arrays() -> DatabaseArrays {
    let omega = vec![0.5, 0.6, 0.7, 0.8];
    let mut am = vec![[[0.0; 6]; 6]; 4];
    for (k, m) in am.iter_mut().enumerate() {
        m[2][2] = 1.0e7;
        m[4][4] = 1.0e10;
        // Capytaine added_mass[radiating][influenced]: radiating pitch (4) -> influenced heave (2).
        m[4][2] = 5.0e5 + k as f64;
        m[2][4] = -7.0e5;
    }
    // A pitch moment whose phase turns by 2.0 rad per 0.1 rad/s (k L sweeping): a good test of unwrapping.
    let x = |w: f64| Complex64::from_polar(1.0e9, -20.0 * w);
    let cap: Vec<Complex64> = omega.iter().map(|&w| x(w).conj()).collect();
    let mut dofs = [false; 6];
    dofs[2] = true;
    dofs[4] = true;
    DatabaseArrays {
        omega: omega.clone(),
        heading: vec![PI],
        dofs,
        added_mass: am,
        damping: vec![[[0.0; 6]; 6]; 4],
        added_mass_zero: None,
        added_mass_infinite: None,
        hydrostatic: None,
        excitation: Some(ComplexArray {
            re: vec![cap
                .iter()
                .map(|c| [0.0, 0.0, 1.0, 0.0, c.re, 0.0])
                .collect()],
            im: vec![cap
                .iter()
                .map(|c| [0.0, 0.0, 0.0, 0.0, c.im, 0.0])
                .collect()],
            dofs,
        }),
        froude_krylov: None,
        diffraction: None,
        rao: None,
        mass: None,
        reference_point: [0.0; 3],
        rho: 1025.0,
        g: 9.81,
        depth: None,
        time_convention: TimeConvention::ExpMinusIwt,
        radiation_layout: RadiationLayout::RadiatingInfluenced,
        source: "capytaine-like arrays".into(),
    }
}

#[test]
fn capytaine_arrays_are_transposed_and_conjugated() {
    let db = HydroDatabase::from_arrays(capytaine_arrays()).unwrap();
    // A_ij = force i due to motion j: force heave due to pitch motion = Capytaine [radiating pitch][heave].
    assert_eq!(db.added_mass[1][2][4], 5.0e5 + 1.0);
    assert_eq!(db.added_mass[1][4][2], -7.0e5);
    let e = db.excitation.as_ref().unwrap();
    assert!((e.values[0][2][4] - Complex64::from_polar(1.0e9, -20.0 * 0.7)).norm() < 1e-3);
    assert!(db.provenance.notes.iter().any(|n| n.contains("conjugated")));
    // NaN is refused with the name of the entry.
    let mut a = capytaine_arrays();
    a.added_mass[3][2][2] = f64::NAN;
    let err = HydroDatabase::from_arrays(a).unwrap_err().to_string();
    assert!(err.contains("added_mass(omega=0.8)[heave][heave]"), "{err}");
    let mut a = capytaine_arrays();
    a.omega = vec![0.5, 0.7, 0.6, 0.8];
    let err = HydroDatabase::from_arrays(a).unwrap_err().to_string();
    assert!(err.contains("not strictly increasing"), "{err}");
}

/// Amplitude + unwrapped phase between nodes follows the rotating phasor exactly in amplitude and to the
/// linear phase law; re/im interpolation cuts the chord (amplitude drop cos(1 rad) = 0.54 at mid-interval).
#[test]
fn complex_interpolation_does_not_go_through_a_wrapped_phase() {
    let db = HydroDatabase::from_arrays(capytaine_arrays()).unwrap();
    let ap = Interpolation::default();
    let reim = Interpolation {
        complex: ComplexInterpolation::ReIm,
        ..Default::default()
    };
    for w in [0.52, 0.55, 0.61, 0.66, 0.73, 0.79] {
        let exact = Complex64::from_polar(1.0e9, -20.0 * w);
        let x = db.excitation_at(w, PI, ap).unwrap()[4];
        assert!(
            (x - exact).norm() < 1e-6 * exact.norm(),
            "omega {w}: {x} vs {exact}"
        );
    }
    let mid = db.excitation_at(0.55, PI, reim).unwrap()[4];
    assert!(
        (mid.norm() / 1.0e9 - 1.0f64.cos()).abs() < 1e-9,
        "{}",
        mid.norm()
    );
    // Range and heading checks; hold-ends extrapolation is explicit.
    assert!(matches!(
        db.excitation_at(0.9, PI, ap),
        Err(HydroError::OutOfRange { .. })
    ));
    let held = Interpolation {
        extrapolation: Extrapolation::HoldEnds,
        ..Default::default()
    };
    assert_eq!(
        db.excitation_at(0.9, PI, held).unwrap(),
        db.excitation.as_ref().unwrap().values[0][3]
    );
    assert!(matches!(
        db.excitation_at(0.6, 0.0, ap),
        Err(HydroError::UnknownHeading { .. })
    ));
    assert!(
        db.excitation_at(0.6, -PI, ap).is_ok(),
        "headings compared modulo 2 pi"
    );
    // Linear interpolation of added mass at a mid point.
    let a = db.added_mass_at(0.65, ap).unwrap();
    assert!((a[2][4] - (5.0e5 + 1.5)).abs() < 1e-6);
}
