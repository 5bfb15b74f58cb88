//! Shared helpers of the vessel tests: scenario files written to a temporary directory.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

pub fn reference_dir() -> PathBuf {
    root().join("data/reference-vessel")
}

/// The reference vessel's station table with EI and GA multiplied by `factor`.
pub fn stiffened_stations(dir: &Path, factor: f64) -> PathBuf {
    stiffened_columns(dir, factor, &["ei_n_m2", "ga_n"])
}

/// The reference vessel's station table with EI, GA and EA multiplied by `factor`.
pub fn stiffened_stations_axially(dir: &Path, factor: f64) -> PathBuf {
    stiffened_columns(dir, factor, &["ei_n_m2", "ga_n", "ea_n"])
}

fn stiffened_columns(dir: &Path, factor: f64, columns: &[&str]) -> PathBuf {
    let text = std::fs::read_to_string(reference_dir().join("stations.csv")).unwrap();
    let mut out = String::new();
    let mut header: Vec<String> = vec![];
    for line in text.lines() {
        if line.starts_with('#') || line.trim().is_empty() {
            out += line;
        } else if header.is_empty() {
            header = line.split(',').map(|s| s.trim().to_string()).collect();
            out += line;
        } else {
            let f: Vec<String> = line
                .split(',')
                .zip(&header)
                .map(|(v, h)| {
                    if columns.contains(&h.as_str()) {
                        format!("{:e}", v.trim().parse::<f64>().unwrap() * factor)
                    } else {
                        v.to_string()
                    }
                })
                .collect();
            out += &f.join(",");
        }
        out.push('\n');
    }
    let p = dir.join("stations.csv");
    std::fs::write(&p, out).unwrap();
    p
}

/// Writes `body` (TOML) as a scenario in `dir` and returns its path.
pub fn scenario(dir: &Path, name: &str, body: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, body).unwrap();
    p
}

/// A scenario on the reference vessel's database with the given station table and extra [vessel] keys;
/// balanced by `ballast = "auto"` unless `keys` say otherwise.
pub fn reference_scenario(dir: &Path, stations: &Path, keys: &str) -> PathBuf {
    let ballast = if keys.contains("ballast") || keys.contains("allow_unbalanced") {
        ""
    } else {
        "ballast = \"auto\"\n"
    };
    let body = format!(
        "[vessel]\nstations = {:?}\nhydro = {:?}\n{ballast}{keys}\n",
        stations.display().to_string(),
        reference_dir().join("mc_like").display().to_string()
    );
    scenario(dir, &format!("s{}.toml", fastrand()), &body)
}

fn fastrand() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static N: AtomicU64 = AtomicU64::new(0);
    N.fetch_add(1, Ordering::Relaxed)
}

/// A uniform box hull: `n` stations over [-L/2, L/2], breadth b, draught d, EI, GA and mass per metre.
pub fn box_stations(dir: &Path, l: f64, b: f64, d: f64, ei: f64, ga: f64, m: f64) -> PathBuf {
    let mut s = String::from("x_m,breadth_m,draught_m,lightship_kg_per_m,ei_n_m2,ga_n\n");
    let n = 21;
    for i in 0..n {
        let x = -0.5 * l + l * i as f64 / (n - 1) as f64;
        s += &format!("{x},{b},{d},{m:e},{ei:e},{ga:e}\n");
    }
    let p = dir.join("box-stations.csv");
    std::fs::write(&p, s).unwrap();
    p
}

/// A single-frequency sectional table with uniform a33 over [-L/2, L/2] and no wave force.
pub fn uniform_sections(dir: &Path, l: f64, a33: f64) -> PathBuf {
    let s = format!(
        "# convention: exp(+iwt)\nomega_rad_s,x_from_m,x_to_m,a33_kg_per_m,b33_n_s_per_m2,f3_re_n_per_m2,f3_im_n_per_m2\n1.0,{},{},{a33:e},0,0,0\n",
        -0.5 * l,
        0.5 * l
    );
    let p = dir.join("box-sections.csv");
    std::fs::write(&p, s).unwrap();
    p
}
