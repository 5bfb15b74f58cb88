//! `shipcargo hydro fit` / `hydro pressure` end to end on the reference vessel: the WAMIT files go through the
//! importer, and the results are checked against the Capytaine arrays of mc_like.json (written by the same
//! run from the NetCDF-side dataset, not through the WAMIT files) with integrals computed here.

mod common;
use common::run;

fn data(name: &str) -> String {
    format!(
        "{}/../../data/reference-vessel/{name}",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn reference() -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(data("mc_like.json")).unwrap()).unwrap()
}

fn omega_index(r: &serde_json::Value, w: f64) -> usize {
    r["omega"]
        .as_array()
        .unwrap()
        .iter()
        .position(|v| (v.as_f64().unwrap() - w).abs() < 1e-9)
        .unwrap()
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Exact integrals of x^k times the piecewise-linear function through (x_i, v_i), k = 0, 1, 2.
fn pl_moments(x: &[f64], v: &[f64]) -> [f64; 3] {
    let mut m = [0.0; 3];
    for i in 0..x.len() - 1 {
        let (a, b, fa, fb) = (x[i], x[i + 1], v[i], v[i + 1]);
        // f = fa + (fb - fa) (x - a) / (b - a): integrate x^k f exactly via antiderivatives
        let s = (fb - fa) / (b - a);
        let c0 = fa - s * a; // f = c0 + s x
        for (k, mk) in m.iter_mut().enumerate() {
            let p = k as i32;
            *mk += c0 * (b.powi(p + 1) - a.powi(p + 1)) / (p + 1) as f64
                + s * (b.powi(p + 2) - a.powi(p + 2)) / (p + 2) as f64;
        }
    }
    m
}

#[test]
fn fit_reproduces_the_database_moments() {
    let (code, out, err) = run(&[
        "hydro",
        "fit",
        &data("mc_like"),
        "--stations",
        &data("stations.csv"),
        "--omega",
        "0.6",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let r = reference();
    let i = omega_index(&r, 0.6);
    let x = floats(&v["x"]);
    for (name, key) in [("added_mass", "added_mass"), ("damping", "damping")] {
        let m = &r[key][i];
        let g = |a: usize, b: usize| m[a][b].as_f64().unwrap();
        let (t33, t35, t55) = (g(1, 1), 0.5 * (g(1, 2) + g(2, 1)), g(2, 2));
        let f = floats(&v[name]["distribution"]["per_metre"]);
        assert!(f.iter().all(|&a| a > 0.0), "{name} not positive");
        let pm = pl_moments(&x, &f);
        assert!(
            (pm[0] / t33 - 1.0).abs() < 1e-6,
            "{name}: {} vs {t33}",
            pm[0]
        );
        assert!(
            (-pm[1] - t35).abs() / (t33 * t55).sqrt() < 1e-6,
            "{name}: {} vs {t35}",
            -pm[1]
        );
        assert!(
            (pm[2] / t55 - 1.0).abs() < 1e-6,
            "{name}: {} vs {t55}",
            pm[2]
        );
        let l = floats(&v[name]["distribution"]["lumped"]);
        let s0: f64 = l.iter().sum();
        let s2: f64 = l.iter().zip(&x).map(|(a, x)| a * x * x).sum();
        assert!((s0 / t33 - 1.0).abs() < 1e-6 && (s2 / t55 - 1.0).abs() < 1e-6);
    }
    let c = &r["hydrostatic"];
    let f = floats(&v["hydrostatic"]["distribution"]["per_metre"]);
    let pm = pl_moments(&x, &f);
    assert!((pm[0] / c[1][1].as_f64().unwrap() - 1.0).abs() < 1e-6);
    assert!((pm[2] / c[2][2].as_f64().unwrap() - 1.0).abs() < 1e-6);
    // text mode prints the moment check and one row per station
    let (code, out, _) = run(&[
        "hydro",
        "fit",
        &data("mc_like"),
        "--stations",
        &data("stations.csv"),
        "--omega",
        "0.6",
    ]);
    assert_eq!(code, 0);
    assert!(out.contains("added_mass") && out.contains("max |r|"));
    assert!(out.lines().count() >= 5 + x.len());
}

#[test]
fn pressure_reproduces_the_heave_force_and_reports_the_pitch_mismatch() {
    let r = reference();
    let i = omega_index(&r, 0.6);
    let heads = floats(&r["heading"]);
    let h = heads
        .iter()
        .position(|&b| (b - std::f64::consts::PI).abs() < 1e-9)
        .unwrap();
    let x3 = (
        r["excitation"]["re"][h][i][1].as_f64().unwrap(),
        r["excitation"]["im"][h][i][1].as_f64().unwrap(),
    );
    let x5 = (
        r["excitation"]["re"][h][i][2].as_f64().unwrap(),
        r["excitation"]["im"][h][i][2].as_f64().unwrap(),
    );
    for variant in ["heave", "pitch"] {
        let (code, out, err) = run(&[
            "hydro",
            "pressure",
            &data("mc_like"),
            "--stations",
            &data("stations.csv"),
            "--omega",
            "0.6",
            "--heading",
            "180",
            "--variant",
            variant,
            "--json",
        ]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        let re = floats(&v["nodal_force"]["re"]);
        let im = floats(&v["nodal_force"]["im"]);
        let x = floats(&v["x"]);
        let (s3r, s3i) = (re.iter().sum::<f64>(), im.iter().sum::<f64>());
        let s5r: f64 = -re.iter().zip(&x).map(|(f, x)| f * x).sum::<f64>();
        let s5i: f64 = -im.iter().zip(&x).map(|(f, x)| f * x).sum::<f64>();
        let n3 = x3.0.hypot(x3.1);
        let n5 = x5.0.hypot(x5.1);
        if variant == "heave" {
            assert!(
                ((s3r - x3.0).hypot(s3i - x3.1)) < 1e-6 * n3,
                "sum of nodal forces vs Capytaine X3"
            );
        } else {
            assert!(
                ((s5r - x5.0).hypot(s5i - x5.1)) < 1e-6 * n5,
                "nodal first moment vs Capytaine X5"
            );
        }
        // implied loads agree with the nodal sums; mismatch field is the ratio of amplitudes - 1
        let imp3 = v["implied"]["heave_force"]["amplitude"].as_f64().unwrap();
        let imp5 = v["implied"]["pitch_moment"]["amplitude"].as_f64().unwrap();
        assert!(
            (imp3 / s3r.hypot(s3i) - 1.0).abs() < 1e-9
                && (imp5 / s5r.hypot(s5i) - 1.0).abs() < 1e-9
        );
        let mm = &v["mismatch"];
        assert!((mm["pitch_amplitude"].as_f64().unwrap() - (imp5 / n5 - 1.0)).abs() < 1e-6);
        assert!((mm["heave_amplitude"].as_f64().unwrap() - (imp3 / n3 - 1.0)).abs() < 1e-6);
        let amps = floats(&v["nodal_force"]["amplitude"]);
        assert_eq!(amps.len(), x.len());
    }
}

#[test]
fn bad_arguments_give_input_errors() {
    let st = data("stations.csv");
    let db = data("mc_like");
    let (code, _, err) = run(&[
        "hydro",
        "pressure",
        &db,
        "--stations",
        &st,
        "--omega",
        "0.6",
        "--heading",
        "180",
        "--variant",
        "roll",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--variant 'roll'"), "{err}");
    let (code, _, err) = run(&[
        "hydro",
        "pressure",
        &db,
        "--stations",
        &st,
        "--omega",
        "0.6",
        "--heading",
        "90",
        "--variant",
        "heave",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("heading"), "{err}");
    let (code, _, err) = run(&[
        "hydro",
        "fit",
        &db,
        "--stations",
        "/nonexistent/stations.csv",
        "--omega",
        "0.6",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("/nonexistent/stations.csv"), "{err}");
    let (code, _, err) = run(&["hydro", "fit", &db, "--stations", &st, "--omega", "5.0"]);
    assert_eq!(code, 2);
    assert!(err.contains("outside"), "{err}");
    let (code, _, err) = run(&["hydro", "fit", &db, "--stations", &st, "--omega", "-1"]);
    assert_eq!(code, 2);
    assert!(err.contains("--omega"), "{err}");
}
