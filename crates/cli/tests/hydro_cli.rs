//! `shipcargo hydro import` / `shipcargo hydro rao` end to end on the reference vessel and the CSV example,
//! and bad input giving exit code 2 with file, line and problem.

mod common;
use common::{json, root, run};

#[test]
fn import_wamit_json_has_the_documented_layout() {
    let (code, out, err) = run(&[
        "hydro",
        "import",
        "--format",
        "wamit",
        "data/reference-vessel/mc_like",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    let nw = v["omega"].as_array().unwrap().len();
    assert_eq!(nw, 41);
    assert_eq!(v["heading"].as_array().unwrap().len(), 2);
    assert!(
        (v["heading"][1].as_f64().unwrap() - std::f64::consts::PI).abs() < 1e-9,
        "headings in rad"
    );
    let a = &v["added_mass"];
    assert_eq!(a.as_array().unwrap().len(), nw);
    assert_eq!(a[0].as_array().unwrap().len(), 6);
    assert!(a[0][1][1].is_null(), "sway is absent: null");
    assert!(a[0][2][2].as_f64().unwrap() > 1e7, "heave added mass in kg");
    assert!(v["damping"][5][4][4].as_f64().unwrap() > 0.0);
    assert!(v["hydrostatic"][2][2].as_f64().unwrap() > 1e7);
    let re = &v["excitation"]["re"];
    assert_eq!(re.as_array().unwrap().len(), 2);
    assert_eq!(re[0].as_array().unwrap().len(), nw);
    assert!(re[0][0][1].is_null() && v["excitation"]["im"][1][3][2].is_number());
    // Heave excitation at the longest wave ~ rho g A_wp = C33 (Froude-Krylov, long-wave limit).
    let x3 = (re[1][0][2].as_f64().unwrap().powi(2)
        + v["excitation"]["im"][1][0][2].as_f64().unwrap().powi(2))
    .sqrt();
    let c33 = v["hydrostatic"][2][2].as_f64().unwrap();
    assert!((x3 / c33 - 1.0).abs() < 0.05, "X3/C33 = {}", x3 / c33);
}

#[test]
fn import_csv_example_summary() {
    let files = ["added_mass", "damping", "hydrostatic", "excitation"]
        .map(|f| format!("data/examples/hydro-csv/{f}.csv"));
    let mut args = vec!["hydro", "import", "--format", "csv"];
    args.extend(files.iter().map(|s| s.as_str()));
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("5 frequencies") && out.contains("surge, heave, pitch"),
        "{out}"
    );
}

#[test]
fn rao_json_for_the_reference_vessel() {
    let (code, out, err) = run(&[
        "hydro",
        "rao",
        "data/reference-vessel/mc_like",
        "--mass",
        "data/examples/hydro-reference-vessel/MASS.toml",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    let amp = &v["amplitude"];
    // Longest wave (0.1 rad/s): heave ~ 1, pitch ~ k = w^2/g, sway absent.
    let k = 0.1f64 * 0.1 / 9.81;
    for h in 0..2 {
        assert!((amp[h][0][2].as_f64().unwrap() - 1.0).abs() < 0.03);
        assert!((amp[h][0][4].as_f64().unwrap() / k - 1.0).abs() < 0.03);
        assert!(amp[h][0][1].is_null());
    }
    assert!(v["comparison"].is_null(), "no .4 file: nothing to compare");
}

#[test]
fn bad_inputs_exit_2_naming_file_and_line() {
    let dir = std::env::temp_dir().join(format!("shipcargo-hydro-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = std::fs::read_to_string(root().join("data/reference-vessel/mc_like.1")).unwrap();
    let mut lines: Vec<&str> = good.lines().collect();
    let garbled = lines[30].replace('E', "#");
    lines[30] = &garbled;
    let bad = dir.join("bad.1");
    std::fs::write(&bad, lines.join("\n")).unwrap();
    let (code, _, err) = run(&["hydro", "import", bad.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains(&format!("{}:31", bad.display())), "{err}");
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    // Missing mass file and a mass file with an unknown key.
    let (code, _, err) = run(&[
        "hydro",
        "rao",
        "data/reference-vessel/mc_like",
        "--mass",
        "/nonexistent/MASS.toml",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("/nonexistent/MASS.toml"), "{err}");
    let m = dir.join("MASS.toml");
    std::fs::write(&m, "mass = 1.0e7\ncentre_of_gravity = [0, 0, 0]\n").unwrap();
    let (code, _, err) = run(&[
        "hydro",
        "rao",
        "data/reference-vessel/mc_like",
        "--mass",
        m.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("radii_of_gyration"), "{err}");
    let (code, _, err) = run(&[
        "hydro",
        "import",
        "--format",
        "nemoh",
        "data/reference-vessel/mc_like",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("nemoh"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
