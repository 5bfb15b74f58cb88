//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// The base case's pile group: four 74 m piles lumped (count = 4) on three saddles (thesis Table 6.2), no
/// vessel: the tests add one, or deck motion.
pub const PILE: &str = r#"
gravity = 9.81
[[beam]]
name = "pile"
length = 74.0
element_size = 1.0
material = { youngs_modulus = 205e9, poisson = 0.3, density = 7850 }
section = { kind = "tube", diameter = 8.0, thickness = 0.08 }

[[cargo]]
beam = "pile"
position = 48.5
count = 4

[[saddle]]
name = "S1"
cargo = "pile"
at = 14.8
stiffness = 1.1e9
linear_stiffness = 6.5e3
rotational_stiffness = 1.46e6

[[saddle]]
name = "S2"
cargo = "pile"
at = 37.0
stiffness = 1.1e9

[[saddle]]
name = "S3"
cargo = "pile"
at = 59.2
stiffness = 1.1e9
linear_stiffness = 6.5e3
rotational_stiffness = 1.46e6

[analysis]
harmonics = 8
"#;

/// The repository root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The reference vessel's station table with EI and GA times `factor`, written into `dir`.
pub fn stiffened(dir: &Path, factor: f64) -> std::path::PathBuf {
    let text = std::fs::read_to_string(root().join("data/reference-vessel/stations.csv")).unwrap();
    let mut header: Vec<String> = vec![];
    let mut out = String::new();
    for line in text.lines() {
        if line.starts_with('#') {
            out += line;
        } else if header.is_empty() {
            header = line.split(',').map(|s| s.trim().into()).collect();
            out += line;
        } else {
            let v: Vec<String> = line
                .split(',')
                .zip(&header)
                .map(|(v, h)| {
                    if h == "ei_n_m2" || h == "ga_n" {
                        format!("{:e}", v.parse::<f64>().unwrap() * factor)
                    } else {
                        v.into()
                    }
                })
                .collect();
            out += &v.join(",");
        }
        out.push('\n');
    }
    let p = dir.join(format!("st{factor}.csv"));
    std::fs::write(&p, out).unwrap();
    p
}
