#![allow(clippy::needless_range_loop)]
//! `shipcargo hbm`: runs the schema example of docs/hbm.md and rejects bad input with exit code 2.
mod common;
use common::run;

const EXAMPLE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../data/examples/hbm-2dof-unilateral.toml"
);

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("shipcargo-hbm-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn schema_example_writes_the_csv_and_json_summary() {
    let out = tmp("u.csv");
    let (code, stdout, stderr) = run(&["hbm", EXAMPLE, "--out", out.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let csv = std::fs::read_to_string(&out).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let h = 21;
    assert_eq!(header.len(), 3 + 2 * (3 + 2 * h));
    assert_eq!(
        &header[..6],
        &[
            "omega",
            "stable",
            "newton_iterations",
            "a1_dof1",
            "peak_dof1",
            "dof1_c0"
        ]
    );
    assert_eq!(header[6], "dof1_c1");
    assert_eq!(header[7], "dof1_s1");
    assert!(
        header.contains(&"dof2_s21")
            && header.contains(&"a1_dof2")
            && header.contains(&"peak_dof2")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .enumerate()
                .map(|(i, v)| {
                    if i == 1 {
                        (v == "true") as u8 as f64
                    } else {
                        v.parse().unwrap()
                    }
                })
                .collect()
        })
        .collect();
    assert!(rows.len() > 5);
    assert!((rows[0][0] - 0.8).abs() < 1e-12 && (rows.last().unwrap()[0] - 0.5).abs() < 1e-12);
    for r in &rows {
        // a1 = sqrt(c1^2 + s1^2) for both DOFs
        let a1 = r[6].hypot(r[7]);
        assert!((r[3] - a1).abs() < 1e-12 * a1.max(1.0));
    }
    let summary: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(summary["points"].as_u64().unwrap() as usize, rows.len());
    assert!(summary["wall_time_s"].as_f64().unwrap() > 0.0);
    assert!(summary["folds"].is_array() && summary["stability_changes"].is_array());
}

fn expect_input_error(toml: &str, needle: &str) {
    let path = tmp(&format!(
        "bad-{}.toml",
        needle.replace(['.', '[', ']', ' '], "_")
    ));
    std::fs::write(&path, toml).unwrap();
    let out = tmp("bad.csv");
    let (code, _, stderr) = run(&[
        "hbm",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "expected exit 2 for {needle}: {stderr}");
    assert!(
        stderr.contains(needle),
        "message should name {needle}: {stderr}"
    );
}

#[test]
fn bad_input_exits_2_with_a_message_naming_the_field() {
    let good = std::fs::read_to_string(EXAMPLE).unwrap();
    expect_input_error(
        &good.replace(
            "mass = [[1.0, 0.0], [0.0, 1.0]]",
            "mass = [[1.0, 0.0], [0.0]]",
        ),
        "system.mass[1]",
    );
    expect_input_error(
        &good.replace(
            "stiffness = [[2.0, -1.0], [-1.0, 2.0]]",
            "stiffness = [[2.0, -1.0], [-1.5, 2.0]]",
        ),
        "symmetric",
    );
    expect_input_error(
        &good.replace("cos = [0.0, 0.1]", "cos = [0.0, 0.1, 0.2]"),
        "excitation.cos",
    );
    expect_input_error(
        &good.replace("\"unilateral_spring\"", "\"bilateral_spring\""),
        "unknown variant",
    );
    expect_input_error(
        &good.replace("harmonics = 21", "harmonics = 0"),
        "hbm.harmonics",
    );
    expect_input_error(
        &good.replace("harmonics = 21", "harmonics = -3"),
        "hbm.harmonics",
    );
    expect_input_error(
        &good.replace("direction = [1.0, 0.0]", "direction = [1.0]"),
        "nonlinear[0].direction",
    );
    expect_input_error(
        &good.replace("samples = 1024", "samples = 20"),
        "hbm.samples",
    );
    expect_input_error(
        &good.replace("step = 0.0085", "step = -1.0"),
        "continuation.step",
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.csv");
    let (code, _, stderr) = run(&[
        "hbm",
        "/nonexistent/system.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
}
