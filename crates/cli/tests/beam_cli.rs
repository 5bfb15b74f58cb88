//! `shipcargo modal` / `shipcargo static` end to end: JSON output against analytic values, and bad input
//! giving exit code 2 with one line naming the field and value.

mod common;
use common::{json, run};

/// Euler-Bernoulli strip: f_n = (beta_n L)^2 / (2 pi L^2) sqrt(E I / (rho A)), h = 5 mm bending depth.
fn strip_constant() -> f64 {
    let (l, h, e, rho) = (1.044f64, 0.005f64, 205e9f64, 7830.0f64);
    (e * h * h / 12.0 / rho).sqrt() / (2.0 * std::f64::consts::PI * l * l)
}

#[test]
fn modal_strip_free_free_json() {
    let (code, out, err) = run(&[
        "modal",
        "data/examples/strip-free-free.toml",
        "--modes",
        "6",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 6);
    for (i, m) in modes.iter().enumerate() {
        assert_eq!(m["index"].as_u64().unwrap() as usize, i + 1);
        assert_eq!(m["rigid"].as_bool().unwrap(), i < 3);
        let f = m["frequency_hz"].as_f64().unwrap();
        let w = m["omega_rad_s"].as_f64().unwrap();
        assert!((w - 2.0 * std::f64::consts::PI * f).abs() <= 1e-9 * w.max(1.0));
    }
    // Roots of cos x cosh x = 1.
    let roots = [
        4.730_040_744_862_704f64,
        7.853_204_624_095_838,
        10.995_607_838_001_67,
    ];
    for (k, r) in roots.iter().enumerate() {
        let f = modes[3 + k]["frequency_hz"].as_f64().unwrap();
        let exact = r * r * strip_constant();
        assert!((f - exact).abs() < 1e-3 * exact, "{f} vs {exact}");
    }
}

#[test]
fn modal_strip_pinned_pinned_json() {
    let (code, out, err) = run(&[
        "modal",
        "data/examples/strip-pinned-pinned.toml",
        "--modes",
        "3",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    for (k, m) in v["modes"].as_array().unwrap().iter().enumerate() {
        let exact = ((k + 1) as f64 * std::f64::consts::PI).powi(2) * strip_constant();
        let f = m["frequency_hz"].as_f64().unwrap();
        assert!(!m["rigid"].as_bool().unwrap());
        assert!((f - exact).abs() < 1e-3 * exact, "{f} vs {exact}");
    }
}

#[test]
fn static_monopile_three_saddles_json() {
    let (code, out, err) = run(&[
        "static",
        "data/examples/monopile-three-saddles.toml",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    let springs = v["springs"].as_array().unwrap();
    let force = |name: &str| {
        springs.iter().find(|s| s["name"] == name).unwrap()["force"]
            .as_f64()
            .unwrap()
    };
    // Weight of the tube: rho g pi (ro^2 - ri^2) L.
    let weight = 7850.0 * 9.81 * std::f64::consts::PI * (4.0f64.powi(2) - 3.92f64.powi(2)) * 74.0;
    let total = force("saddle-1") + force("saddle-2") + force("saddle-3");
    assert!(
        (total - weight).abs() < 1e-6 * weight,
        "{total} vs {weight}"
    );
    assert!((force("saddle-1") - force("saddle-3")).abs() < 1e-6 * weight);
    // On a rigid flat deck the stiff pile shares its weight almost evenly (the force method in the beam
    // crate's tests gives the exact split); each saddle carries between a quarter and 40 %.
    for name in ["saddle-1", "saddle-2", "saddle-3"] {
        assert!(
            force(name) > 0.25 * weight && force(name) < 0.4 * weight,
            "{name}"
        );
    }
    let nodes = v["nodes"].as_array().unwrap();
    assert!(nodes
        .iter()
        .any(|n| n["beam"] == "pile" && (n["x"].as_f64().unwrap() - 14.8).abs() < 1e-9));
    let max_w = nodes
        .iter()
        .map(|n| n["w"].as_f64().unwrap().abs())
        .fold(0.0, f64::max);
    assert!((v["max_abs_deflection"].as_f64().unwrap() - max_w).abs() < 1e-15);
    assert!(v["max_abs_moment"].as_f64().unwrap() > 0.0);
}

#[test]
fn human_readable_tables() {
    let (code, out, _) = run(&["static", "data/examples/monopile-three-saddles.toml"]);
    assert_eq!(code, 0);
    assert!(out.contains("saddle-2") && out.contains("max |M|"));
    let (code, out, _) = run(&[
        "modal",
        "data/examples/monopile-free-free.toml",
        "--modes",
        "5",
    ]);
    assert_eq!(code, 0);
    assert!(out.contains("rigid") && out.contains("elastic"));
}

const BASE: &str = r#"
[[beam]]
name = "pile"
length = 74.0
element_size = 1.0
material = { youngs_modulus = 205e9, poisson = 0.3, density = 7850.0 }
section = { kind = "tube", diameter = 8.0, thickness = 0.08 }
[[support]]
beam = "pile"
at = 0.0
kind = "pinned"
[[spring]]
name = "saddle-2"
beam = "pile"
at = 37.0
dof = "w"
stiffness = 1.1e9
"#;

fn bad_case(name: &str, text: &str, command: &str, expect: &[&str]) {
    let dir = std::env::temp_dir().join(format!("shipcargo-beam-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    let (code, out, err) = run(&[command, path.to_str().unwrap()]);
    assert_eq!(code, 2, "{name}: exit {code}, stdout {out}, stderr {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{name}: not one line: {err}"
    );
    assert!(
        !err.contains("panicked") && !err.contains("backtrace"),
        "{name}: {err}"
    );
    for e in expect {
        assert!(err.contains(e), "{name}: '{e}' not in: {err}");
    }
}

#[test]
fn bad_input_exits_2_with_one_named_line() {
    bad_case(
        "neg-length",
        &BASE.replace("length = 74.0", "length = -3.0"),
        "modal",
        &["length", "-3"],
    );
    bad_case(
        "zero-size",
        &BASE.replace("element_size = 1.0", "element_size = 0.0"),
        "modal",
        &["element_size", "0"],
    );
    bad_case(
        "zero-k",
        &BASE.replace("stiffness = 1.1e9", "stiffness = 0.0"),
        "static",
        &["stiffness", "saddle-2"],
    );
    bad_case(
        "neg-k",
        &BASE.replace("stiffness = 1.1e9", "stiffness = -5.0"),
        "static",
        &["stiffness", "-5"],
    );
    bad_case(
        "support-outside",
        &BASE.replace("at = 0.0", "at = 80.0"),
        "static",
        &["at = 80", "outside"],
    );
    bad_case(
        "spring-outside",
        &BASE.replace("at = 37.0", "at = -1.0"),
        "static",
        &["at = -1", "saddle-2"],
    );
    bad_case(
        "section-kind",
        &BASE.replace("kind = \"tube\"", "kind = \"box\""),
        "modal",
        &["box", "section"],
    );
    bad_case(
        "dof",
        &BASE.replace("dof = \"w\"", "dof = \"x\""),
        "static",
        &["dof", "`x`"],
    );
    bad_case(
        "missing-length",
        &BASE.replace("length = 74.0\n", ""),
        "modal",
        &["length"],
    );
    bad_case(
        "support-kind",
        &BASE.replace("kind = \"pinned\"", "kind = \"welded\""),
        "static",
        &["welded"],
    );
    bad_case("not-toml", "[[beam]\nname = ", "modal", &["line"]);
    // A pinned end plus one vertical spring leaves no rigid motion: it works. Without the support the
    // pile can rotate about the saddle and slide: a mechanism, reported as bad input.
    let free = BASE.replace(
        "[[support]]\nbeam = \"pile\"\nat = 0.0\nkind = \"pinned\"\n",
        "",
    );
    bad_case(
        "mechanism",
        &free,
        "static",
        &["mechanism", "rotation", "translation in u"],
    );
    let (code, _, err) = run(&["modal", "/nonexistent/model.toml"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("/nonexistent/model.toml"));
}
