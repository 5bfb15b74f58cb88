//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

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
