//! WAMIT readers against files written here from known dimensional numbers, non-dimensionalised with the
//! WAMIT manual's formulas (ch. 3-4) independently of the reader; and the bad-input cases.

use num_complex::Complex64;
use shipcargo_hydro::wamit::{load_wamit, FirstColumn, WamitOptions};
use shipcargo_hydro::{HydroError, Interpolation};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

const RHO: f64 = 1025.0;
const G: f64 = 9.81;
const ULEN: f64 = 2.5;

/// Dimensional "truth": A_ij(w), B_ij(w) for DOFs surge, heave, pitch (0, 2, 4), a smooth made-up law.
fn a_dim(i: usize, j: usize, w: f64) -> f64 {
    let base = [
        [3.1e6, 0.0, 2.0e5, 0.0, -4.2e7, 0.0],
        [0.0; 6],
        [2.2e5, 0.0, 4.4e7, 0.0, 3.3e8, 0.0],
        [0.0; 6],
        [-4.0e7, 0.0, 3.1e8, 0.0, 9.9e10, 0.0],
        [0.0; 6],
    ];
    base[i][j] * (1.0 + 0.3 / (1.0 + w * w))
}
fn b_dim(i: usize, j: usize, w: f64) -> f64 {
    let base = [
        [1.1e5, 0.0, 3.0e4, 0.0, -2.0e6, 0.0],
        [0.0; 6],
        [3.3e4, 0.0, 5.5e6, 0.0, 4.0e7, 0.0],
        [0.0; 6],
        [-2.1e6, 0.0, 4.2e7, 0.0, 8.0e9, 0.0],
        [0.0; 6],
    ];
    base[i][j] * w * (-w).exp()
}
fn x_dim(i: usize, w: f64, beta_deg: f64) -> Complex64 {
    let amp = [2.0e6, 0.0, 3.0e7, 0.0, 1.5e9, 0.0][i] * (-0.5 * w * w).exp();
    let phase = [1.0, 0.0, -0.3, 0.0, 2.0, 0.0][i] + 0.7 * w * (beta_deg.to_radians()).cos();
    Complex64::from_polar(amp, phase)
}
fn xi_dim(i: usize, w: f64, beta_deg: f64) -> Complex64 {
    let amp = [0.8, 0.0, 1.0, 0.0, 0.012, 0.0][i] / (1.0 + w * w);
    Complex64::from_polar(
        amp,
        [0.2, 0.0, -0.1, 0.0, 1.5, 0.0][i] - 0.4 * w + beta_deg.to_radians() * 0.1,
    )
}
const C_DIM: [(usize, usize, f64); 4] = [
    (2, 2, 6.05e7),
    (2, 4, 4.2e8),
    (4, 2, 4.2e8),
    (4, 4, 1.16e11),
];
const DOFS: [usize; 3] = [0, 2, 4];
const PERIODS: [f64; 4] = [20.0, 12.0, 8.0, 5.0];
const HEADINGS: [f64; 2] = [0.0, 180.0];

/// WAMIT exponents, written out from the manual's table (not taken from the crate).
fn k_rad(i: usize, j: usize) -> i32 {
    match (i < 3, j < 3) {
        (true, true) => 3,
        (false, false) => 5,
        _ => 4,
    }
}
fn k_hst(i: usize, j: usize) -> i32 {
    match (i < 3, j < 3) {
        (true, true) => 2,
        (false, false) => 4,
        _ => 3,
    }
}

/// Fortran-style `E14.6` (`  2.000000E+01`), as WAMIT writes.
fn fe(x: f64) -> String {
    let s = format!("{x:.6E}");
    let (m, e) = s.split_once('E').unwrap();
    let e: i32 = e.parse().unwrap();
    format!(
        "{:>14}",
        format!("{m}E{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
    )
}

struct Dir(PathBuf);
impl Dir {
    fn new(name: &str) -> Self {
        let p = std::env::temp_dir().join(format!(
            "shipcargo-hydro-test-{}-{name}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        Dir(p)
    }
    fn write(&self, file: &str, text: &str) -> PathBuf {
        let p = self.0.join(file);
        std::fs::write(&p, text).unwrap();
        p
    }
    fn prefix(&self) -> PathBuf {
        self.0.join("body")
    }
}
impl Drop for Dir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn dot1() -> String {
    let mut s = String::new();
    // Limits: period -1 = infinite period (omega = 0), period 0 = zero period (omega = inf).
    for (per, w) in [(-1.0, 0.0), (0.0, f64::INFINITY)] {
        for &i in &DOFS {
            for &j in &DOFS {
                let a = if w == 0.0 {
                    a_dim(i, j, 0.0)
                } else {
                    a_dim(i, j, 1e9)
                };
                s += &format!(
                    "{} {:5} {:5} {}\n",
                    fe(per),
                    i + 1,
                    j + 1,
                    fe(a / (RHO * ULEN.powi(k_rad(i, j))))
                );
            }
        }
    }
    for per in PERIODS {
        let w = 2.0 * PI / per;
        for &i in &DOFS {
            for &j in &DOFS {
                let n = RHO * ULEN.powi(k_rad(i, j));
                s += &format!(
                    "{} {:5} {:5} {} {}\n",
                    fe(per),
                    i + 1,
                    j + 1,
                    fe(a_dim(i, j, w) / n),
                    fe(b_dim(i, j, w) / (n * w))
                );
            }
        }
    }
    s
}

fn wave_file(f: impl Fn(usize, f64, f64) -> Complex64, scale: impl Fn(usize) -> f64) -> String {
    let mut s = String::new();
    for per in PERIODS {
        let w = 2.0 * PI / per;
        for beta in HEADINGS {
            for &i in &DOFS {
                let x = f(i, w, beta) / scale(i);
                s += &format!(
                    "{} {beta:10.4} {:5} {} {:12.5} {} {}\n",
                    fe(per),
                    i + 1,
                    fe(x.norm()),
                    x.arg().to_degrees(),
                    fe(x.re),
                    fe(x.im)
                );
            }
        }
    }
    s
}

fn dot3() -> String {
    wave_file(x_dim, |i| RHO * G * ULEN.powi(if i < 3 { 2 } else { 3 }))
}
fn dot4() -> String {
    // xibar = xi / (A / L^n), A = 1.
    wave_file(xi_dim, |i| 1.0 / ULEN.powi(if i < 3 { 0 } else { 1 }))
}
fn hst() -> String {
    let mut s = String::new();
    for i in 0..6 {
        for j in 0..6 {
            let c = C_DIM
                .iter()
                .find(|c| c.0 == i && c.1 == j)
                .map(|c| c.2)
                .unwrap_or(0.0);
            s += &format!(
                "{:5} {:5} {}\n",
                i + 1,
                j + 1,
                fe(c / (RHO * G * ULEN.powi(k_hst(i, j))))
            );
        }
    }
    s
}
fn gdf() -> String {
    format!("test body\n{ULEN} {G}  ULEN GRAV\n0 0 ISX ISY\n0\n")
}

fn write_all(dir: &Dir) {
    dir.write("body.1", &dot1());
    dir.write("body.3", &dot3());
    dir.write("body.4", &dot4());
    dir.write("body.hst", &hst());
    dir.write("body.gdf", &gdf());
}

fn opts() -> WamitOptions {
    WamitOptions {
        rho: Some(RHO),
        ..Default::default()
    }
}

fn rel(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale
}

#[test]
fn wamit_files_round_trip_to_dimensional_values() {
    let dir = Dir::new("roundtrip");
    write_all(&dir);
    let db = load_wamit(&[dir.prefix()], &opts()).unwrap();
    assert_eq!(db.dofs, [true, false, true, false, true, false]);
    assert_eq!(db.g, G, "g from the GDF header");
    // Sorted by increasing omega.
    let expect_w: Vec<f64> = PERIODS.iter().map(|p| 2.0 * PI / p).collect();
    for (a, b) in db.omega.iter().zip(&expect_w) {
        assert!((a - b).abs() < 1e-6 * b);
    }
    // %.6E keeps 7 digits: 1e-6 relative (to the largest entry of the same (i, j)).
    for (k, &w) in db.omega.iter().enumerate() {
        for &i in &DOFS {
            for &j in &DOFS {
                let sa = a_dim(i, j, 0.0).abs().max(1.0);
                let sb = b_dim(i, j, 1.0).abs().max(1.0);
                assert!(
                    rel(db.added_mass[k][i][j], a_dim(i, j, w), sa) < 1e-6,
                    "A{i}{j} at {w}"
                );
                assert!(
                    rel(db.damping[k][i][j], b_dim(i, j, w), sb) < 1e-6,
                    "B{i}{j} at {w}"
                );
            }
        }
    }
    let a0 = db.added_mass_zero.expect("period -1 row = zero frequency");
    let ainf = db
        .added_mass_infinite
        .expect("period 0 row = infinite frequency");
    assert!(rel(a0[2][2], a_dim(2, 2, 0.0), a_dim(2, 2, 0.0)) < 1e-6);
    assert!(rel(ainf[2][2], a_dim(2, 2, 1e9), a_dim(2, 2, 0.0)) < 1e-6);
    assert!(rel(ainf[4][4], a_dim(4, 4, 1e9), a_dim(4, 4, 0.0)) < 1e-6);
    let c = db.hydrostatic.unwrap();
    for (i, j, v) in C_DIM {
        assert!(rel(c[i][j], v, v) < 1e-6, "C{i}{j}");
    }
    let exc = db.excitation.as_ref().unwrap();
    let rao = db.rao.as_ref().unwrap();
    for (h, beta) in HEADINGS.iter().enumerate() {
        assert!((db.heading[h] - beta.to_radians()).abs() < 1e-12);
        for (k, &w) in db.omega.iter().enumerate() {
            for &i in &DOFS {
                let x = x_dim(i, w, *beta);
                assert!(
                    (exc.values[h][k][i] - x).norm() < 2e-6 * x.norm(),
                    "X{i} {beta} {w}"
                );
                let xi = xi_dim(i, w, *beta);
                assert!(
                    (rao.values[h][k][i] - xi).norm() < 2e-6 * xi.norm(),
                    "xi{i} {beta} {w}"
                );
            }
        }
    }
    // Interpolation at a node returns the node; outside the range is an error by default.
    let a = db
        .added_mass_at(db.omega[1], Interpolation::default())
        .unwrap();
    assert_eq!(a, db.added_mass[1]);
    assert!(matches!(
        db.added_mass_at(0.01, Interpolation::default()),
        Err(HydroError::OutOfRange { .. })
    ));
    // JSON round trip of the whole database.
    let back = shipcargo_hydro::HydroDatabase::from_json(&db.to_json().unwrap()).unwrap();
    assert_eq!(back, db);
}

#[test]
fn frequency_first_column_and_capytaine_dialect_switches() {
    let dir = Dir::new("dialect");
    // omega column instead of period.
    let text: String = dot1()
        .lines()
        .filter(|l| !l.trim_start().starts_with("-1.0") && !l.trim_start().starts_with("0.0"))
        .map(|l| {
            let mut f: Vec<String> = l.split_whitespace().map(String::from).collect();
            let per: f64 = f[0].parse().unwrap();
            f[0] = format!("{:.9E}", 2.0 * PI / per);
            f.join(" ") + "\n"
        })
        .collect();
    let p = dir.write("w.1", &text);
    let db = load_wamit(
        &[p],
        &WamitOptions {
            first_column: FirstColumn::Omega,
            ulen: Some(ULEN),
            ..opts()
        },
    )
    .unwrap();
    assert!((db.omega[0] - 2.0 * PI / 20.0).abs() < 1e-8);
    assert!(
        rel(
            db.added_mass[0][2][4],
            a_dim(2, 4, db.omega[0]),
            a_dim(2, 4, 0.0)
        ) < 1e-6
    );
    // Transposed I/J (Capytaine 3.0.0) and swapped limit labels (older Capytaine development writers).
    let p1 = dir.write("t.1", &dot1());
    let db = load_wamit(
        &[p1],
        &WamitOptions {
            transpose_radiation: true,
            swap_period_limits: true,
            ulen: Some(ULEN),
            ..opts()
        },
    )
    .unwrap();
    assert!(rel(db.added_mass[0][0][4], a_dim(4, 0, db.omega[0]), 4.2e7) < 1e-6);
    assert!(
        rel(
            db.added_mass_zero.unwrap()[2][2],
            a_dim(2, 2, 1e9),
            a_dim(2, 2, 0.0)
        ) < 1e-6
    );
}

fn err_text(r: Result<shipcargo_hydro::HydroDatabase, HydroError>) -> String {
    match r {
        Ok(db) => panic!("bad input was accepted: {:?}", db.provenance),
        Err(e) => e.to_string(),
    }
}

fn with(dir: &Dir, file: &str, text: &str) -> String {
    write_all(dir);
    dir.write(file, text);
    err_text(load_wamit(&[dir.prefix()], &opts()))
}

fn file_of(dir: &Dir, f: &str) -> String {
    dir.0.join(f).display().to_string()
}

#[test]
fn truncated_radiation_file_names_the_missing_entry() {
    let dir = Dir::new("trunc");
    let full = dot1();
    let lines: Vec<&str> = full.lines().collect();
    let cut = lines[..lines.len() - 2].join("\n");
    let e = with(&dir, "body.1", &cut);
    assert!(
        e.contains(&file_of(&dir, "body.1")) && e.contains("lacks entry") && e.contains("(5, 3)"),
        "{e}"
    );
    // A line cut in the middle of a number.
    let cut = format!(
        "{}\n{}",
        lines[..lines.len() - 1].join("\n"),
        &lines[lines.len() - 1][..40]
    );
    let e = with(&dir, "body.1", &cut);
    assert!(
        e.contains(&format!("{}:{}", file_of(&dir, "body.1"), lines.len())),
        "{e}"
    );
}

#[test]
fn garbled_and_non_numeric_values_name_file_and_line() {
    let dir = Dir::new("garbled");
    let mut lines: Vec<String> = dot1().lines().map(String::from).collect();
    lines[20] = lines[20].replacen("E+", "X+", 1);
    let e = with(&dir, "body.1", &lines.join("\n"));
    assert!(
        e.contains(&format!("{}:21", file_of(&dir, "body.1"))) && e.contains("not a number"),
        "{e}"
    );
    let mut lines: Vec<String> = dot3().lines().map(String::from).collect();
    let f: Vec<&str> = lines[5].split_whitespace().collect();
    lines[5] = format!("{} {} {} {} {} NaN {}", f[0], f[1], f[2], f[3], f[4], f[6]);
    let e = with(&dir, "body.3", &lines.join("\n"));
    assert!(
        e.contains(&format!("{}:6", file_of(&dir, "body.3"))) && e.contains("finite"),
        "{e}"
    );
    // Mod inconsistent with Re/Im: garbled digits.
    let mut lines: Vec<String> = dot3().lines().map(String::from).collect();
    let f: Vec<String> = lines[7].split_whitespace().map(String::from).collect();
    let re: f64 = f[5].parse().unwrap();
    lines[7] = format!(
        "{} {} {} {} {} {} {}",
        f[0],
        f[1],
        f[2],
        f[3],
        f[4],
        fe(re * 3.0 + 1.0),
        f[6]
    );
    let e = with(&dir, "body.3", &lines.join("\n"));
    assert!(
        e.contains(&format!("{}:8", file_of(&dir, "body.3"))) && e.contains("garbled"),
        "{e}"
    );
    let e = with(&dir, "body.hst", "1 1 0.0\n3 3 abc\n");
    assert!(
        e.contains(&format!("{}:2", file_of(&dir, "body.hst"))),
        "{e}"
    );
    let e = with(&dir, "body.1", "  1.0E+01 3 3 1.0\n");
    assert!(
        e.contains(&format!("{}:1", file_of(&dir, "body.1"))) && e.contains("5 columns"),
        "{e}"
    );
}

#[test]
fn non_monotonic_period_column_is_an_error() {
    let dir = Dir::new("monotonic");
    // Swap the 8 s and 5 s blocks: 20, 12, 5, 8.
    let text1 = dot1();
    let lines: Vec<&str> = text1.lines().collect();
    let limits = 18;
    let block = 9;
    let mut v: Vec<&str> = lines[..limits + 2 * block].to_vec();
    v.extend(&lines[limits + 3 * block..]);
    v.extend(&lines[limits + 2 * block..limits + 3 * block]);
    let e = with(&dir, "body.1", &v.join("\n"));
    assert!(
        e.contains("not monotonic") && e.contains(&file_of(&dir, "body.1")),
        "{e}"
    );
    // A period block split in two.
    let mut v: Vec<&str> = lines.clone();
    v.swap(limits + 3, limits + block + 3);
    let e = with(&dir, "body.1", &v.join("\n"));
    assert!(e.contains("appears again") || e.contains("twice"), "{e}");
}

#[test]
fn missing_frequency_or_dof_between_files_is_an_error() {
    let dir = Dir::new("missing");
    // .3 without its last period.
    let text: String = dot3()
        .lines()
        .filter(|l| !l.trim_start().starts_with("5.000000E+00"))
        .map(|l| format!("{l}\n"))
        .collect();
    let e = with(&dir, "body.3", &text);
    assert!(
        e.contains(&file_of(&dir, "body.3")) && e.contains("missing") && e.contains("1.256637"),
        "{e}"
    );
    // .3 missing pitch at one heading of one period.
    let text3 = dot3();
    let lines: Vec<&str> = text3.lines().collect();
    let mut v = lines.clone();
    v.remove(5);
    let e = with(&dir, "body.3", &v.join("\n"));
    assert!(e.contains("DOFs") && e.contains("pitch"), "{e}");
    // Excitation on a DOF the radiation file lacks (sway).
    let extra: String = dot3() + &format!("{} {:10.4} {:5} 1.0 0.0 1.0 0.0\n", fe(20.0), 0.0, 2);
    let e = with(&dir, "body.3", &extra);
    assert!(
        e.contains("appears again") || e.contains("sway") || e.contains("DOFs"),
        "{e}"
    );
    // No .1 at all.
    let d2 = Dir::new("no1");
    d2.write("body.3", &dot3());
    let e = err_text(load_wamit(&[d2.prefix()], &opts()));
    assert!(e.contains(".1"), "{e}");
    // A prefix with no files.
    let e = err_text(load_wamit(
        &[Path::new("/nonexistent/xyz").to_path_buf()],
        &opts(),
    ));
    assert!(e.contains("/nonexistent/xyz"), "{e}");
}
