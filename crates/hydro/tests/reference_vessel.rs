//! The Capytaine reference vessel (data/reference-vessel): WAMIT-format files vs the JSON dump of the same
//! solve (project convention), hydrostatics vs hand formulas from the station table, and long-wave RAOs.

use num_complex::Complex64;
use serde_json::Value;
use shipcargo_hydro::{load, rigid_body_rao, Format, LoadOptions, MassProperties, WamitOptions};
use std::path::PathBuf;

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data/reference-vessel")
}

fn dump() -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir().join("mc_like.json")).unwrap()).unwrap()
}

fn db() -> shipcargo_hydro::HydroDatabase {
    let opts = LoadOptions {
        wamit: WamitOptions {
            rho: Some(dump()["rho"].as_f64().unwrap()),
            ..Default::default()
        },
    };
    load(&[dir().join("mc_like")], Format::Wamit, &opts).unwrap()
}

fn dof_index(name: &str) -> usize {
    ["surge", "sway", "heave", "roll", "pitch", "yaw"]
        .iter()
        .position(|n| n.eq_ignore_ascii_case(name))
        .unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

#[test]
fn wamit_files_agree_with_the_dump_to_1e6() {
    let j = dump();
    let db = db();
    let dofs: Vec<usize> = j["dofs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| dof_index(d.as_str().unwrap()))
        .collect();
    let omega: Vec<f64> = j["omega"].as_array().unwrap().iter().map(f).collect();
    assert_eq!(db.omega.len(), omega.len());
    for (a, b) in db.omega.iter().zip(&omega) {
        assert!((a - b).abs() < 1e-6 * b, "omega {a} vs {b}");
    }
    assert_eq!(db.g, f(&j["g"]));
    let mut worst = [0.0f64; 4];
    for (a, &da) in dofs.iter().enumerate() {
        for (b, &db_) in dofs.iter().enumerate() {
            for (key, table, slot) in [
                ("added_mass", &db.added_mass, 0),
                ("damping", &db.damping, 1),
            ] {
                let series: Vec<f64> = (0..omega.len()).map(|k| f(&j[key][k][a][b])).collect();
                let scale = series
                    .iter()
                    .fold(0.0f64, |m, v| m.max(v.abs()))
                    .max(1e-300);
                for (k, v) in series.iter().enumerate() {
                    worst[slot] = worst[slot].max((table[k][da][db_] - v).abs() / scale);
                }
            }
            let c = f(&j["hydrostatic"][a][b]);
            let cmax = 1e-9 * f(&j["hydrostatic"][2][2]);
            worst[2] =
                worst[2].max((db.hydrostatic.unwrap()[da][db_] - c).abs() / c.abs().max(cmax));
        }
    }
    let exc = db.excitation.as_ref().unwrap();
    let headings: Vec<f64> = j["heading"].as_array().unwrap().iter().map(f).collect();
    for (h, beta) in headings.iter().enumerate() {
        let hi = db.heading_index(*beta).unwrap();
        for (a, &d) in dofs.iter().enumerate() {
            let series: Vec<Complex64> = (0..omega.len())
                .map(|k| {
                    Complex64::new(
                        f(&j["excitation"]["re"][h][k][a]),
                        f(&j["excitation"]["im"][h][k][a]),
                    )
                })
                .collect();
            let scale = series.iter().fold(0.0f64, |m, v| m.max(v.norm()));
            for (k, v) in series.iter().enumerate() {
                worst[3] = worst[3].max((exc.values[hi][k][d] - v).norm() / scale);
            }
        }
    }
    println!(
        "max relative difference WAMIT vs dump: A {:.2e}, B {:.2e}, C {:.2e}, X {:.2e}",
        worst[0], worst[1], worst[2], worst[3]
    );
    assert!(worst.iter().all(|w| *w < 1e-6), "{worst:?}");
    println!(
        "VALIDATION|hydro|reference vessel WAMIT files read back (A, B, C, X)|Capytaine's own dump of the same run|{:.1e} / {:.1e} / {:.1e} / {:.1e}|1e-6|hydro/tests/reference_vessel.rs::wamit_files_agree_with_the_dump_to_1e6",
        worst[0], worst[1], worst[2], worst[3]
    );
}

/// C33 = rho g A_wp, C35 = -rho g int x b dx, C55 = rho g (I_wp + V (z_B - z_G)) with the waterplane from
/// the station table (trapezoid on 43 stations: ~0.1 % discretisation error, hence the tolerances) and V,
/// z_B, z_G from the dump.
#[test]
fn hydrostatics_match_hand_formulas() {
    let j = dump();
    let db = db();
    let text = std::fs::read_to_string(dir().join("stations.csv")).unwrap();
    let mut rows = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    let ix = header.iter().position(|h| *h == "x_m").unwrap();
    let ib = header.iter().position(|h| *h == "breadth_m").unwrap();
    let pts: Vec<(f64, f64)> = rows
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|s| s.trim().parse().unwrap()).collect();
            (v[ix], v[ib])
        })
        .collect();
    let trap = |g: &dyn Fn(f64, f64) -> f64| -> f64 {
        pts.windows(2)
            .map(|w| (w[1].0 - w[0].0) * (g(w[0].0, w[0].1) + g(w[1].0, w[1].1)) / 2.0)
            .sum()
    };
    let awp = trap(&|_, b| b);
    let mx = trap(&|x, b| x * b);
    let iy = trap(&|x, b| x * x * b);
    let (rho, g) = (db.rho, db.g);
    let v = f(&j["volume_mesh"]);
    let zb = f(&j["center_of_buoyancy"][2]);
    let zg = f(&j["center_of_gravity"][2]);
    let c = db.hydrostatic.unwrap();
    let r33 = c[2][2] / (rho * g * awp);
    let r35 = c[2][4] / (-rho * g * mx);
    let r55 = c[4][4] / (rho * g * (iy + v * (zb - zg)));
    println!("C33/hand {r33:.5}, C35/hand {r35:.5}, C55/hand {r55:.5}");
    assert!((r33 - 1.0).abs() < 5e-3 && (r55 - 1.0).abs() < 5e-3 && (r35 - 1.0).abs() < 1e-2);
    assert!((c[2][4] - c[4][2]).abs() < 1e-9 * c[4][4]);
    println!(
        "VALIDATION|hydro|reference vessel hydrostatics C33, C35, C55|rho g A_wp, -rho g int x b, rho g (I_wp + V (z_B - z_G)) from the station table|{:.1e} / {:.1e} / {:.1e}|5e-3 / 1e-2 / 5e-3 (trapezoid on 43 stations)|hydro/tests/reference_vessel.rs::hydrostatics_match_hand_formulas",
        (r33 - 1.0).abs(),
        (r35 - 1.0).abs(),
        (r55 - 1.0).abs()
    );
}

/// Long waves on the real hull: heave RAO -> 1, pitch RAO -> i k cos(beta), with the dump's mass matrix.
#[test]
fn reference_vessel_long_wave_raos() {
    let j = dump();
    let db = db();
    let dofs: Vec<usize> = j["dofs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| dof_index(d.as_str().unwrap()))
        .collect();
    let mut m = [[0.0; 6]; 6];
    for (a, &da) in dofs.iter().enumerate() {
        for (b, &db_) in dofs.iter().enumerate() {
            m[da][db_] = f(&j["mass_matrix"][a][b]);
        }
    }
    let r = rigid_body_rao(
        &db,
        &MassProperties {
            matrix: Some(m),
            ..Default::default()
        },
    )
    .unwrap();
    let mut heave_err = vec![];
    let mut pitch_err = vec![];
    for (k, &w) in db.omega.iter().enumerate().take(4) {
        let kw = w * w / db.g;
        let (mut eh, mut ep) = (0.0f64, 0.0f64);
        for (h, beta) in db.heading.iter().enumerate() {
            let x = r.rao.values[h][k];
            let p = x[4] / Complex64::new(0.0, kw * beta.cos());
            println!(
                "omega {w:.2} beta {:5.1} deg: |heave| {:.4} phase {:7.2} deg, |pitch|/k {:.4} phase vs i k cos(b) \
                 {:7.2} deg",
                beta.to_degrees(),
                x[2].norm(),
                x[2].arg().to_degrees(),
                x[4].norm() / kw,
                p.arg().to_degrees()
            );
            eh = eh.max((x[2] - 1.0).norm());
            ep = ep.max((p - 1.0).norm());
        }
        heave_err.push(eh);
        pitch_err.push(ep);
    }
    println!("heave |X-1| {heave_err:?}, pitch |X/(ik cos b)-1| {pitch_err:?}");
    // At the lowest tabulated frequency (0.1 rad/s, kL = 0.17) the box-barge analysis gives errors of a
    // few 1e-3 (rao_solve.rs); allow 3 % for hull shape and added mass, and require convergence.
    assert!(
        heave_err[0] < 0.03 && pitch_err[0] < 0.03,
        "{heave_err:?} {pitch_err:?}"
    );
    assert!(heave_err[0] < heave_err[3] && pitch_err[0] < pitch_err[3]);
    println!(
        "VALIDATION|hydro|reference vessel rigid-body RAO in long waves (0.1 rad/s)|heave -> 1, pitch -> i k cos(beta)|{:.1e} / {:.1e}|3e-2, decreasing with omega|hydro/tests/reference_vessel.rs::reference_vessel_long_wave_raos",
        heave_err[0], pitch_err[0]
    );
}
