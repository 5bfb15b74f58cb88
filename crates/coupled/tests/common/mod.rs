//! Helpers shared by the integration tests.

use std::path::{Path, PathBuf};

#[path = "../fixtures/pile.rs"]
mod pile_group;

/// The base case's pile group on its three saddles (1 m elements, the outer saddles' k_z and k_theta, H = 8),
/// no vessel: the tests add one, or deck motion.
pub fn pile() -> String {
    format!(
        "gravity = 9.81\n{}\n[analysis]\nharmonics = 8\n",
        pile_group::pile_group(1.0, true, "")
    )
}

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
