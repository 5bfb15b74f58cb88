//! Fits on the Capytaine reference vessel (data/reference-vessel): the moment conventions against the hull
//! geometry, and the fitted a33, b33, c33 at every frequency of the database.

use shipcargo_hydro::fit::{
    fit_sectional, match_supplied, FitOptions, HeaveMoments, SectionalDistribution,
};
use shipcargo_hydro::pressure::StationTable;

fn data_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/reference-vessel")
}

fn json() -> serde_json::Value {
    let text = std::fs::read_to_string(data_dir().join("mc_like.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn stations() -> StationTable {
    let p = data_dir().join("stations.csv");
    StationTable::from_csv_str(&std::fs::read_to_string(&p).unwrap(), "stations.csv").unwrap()
}

/// (3,3), (3,5) averaged with (5,3), (5,5) of a 3x3 [surge, heave, pitch] block.
fn moments(m: &serde_json::Value) -> HeaveMoments {
    let g = |i: usize, j: usize| m[i][j].as_f64().unwrap();
    HeaveMoments::new(g(1, 1), 0.5 * (g(1, 2) + g(2, 1)), g(2, 2))
}

#[test]
fn pitch_coupling_sign_matches_the_hull_geometry() {
    let d = json();
    let st = stations();
    let (rho, g) = (d["rho"].as_f64().unwrap(), d["g"].as_f64().unwrap());
    // strip hydrostatics c33 = rho g b(x): C33 = rho g A_wp, C35 = -rho g int x b dx (pitch bow down, x fwd)
    let c33: Vec<f64> = st.breadth.iter().map(|b| rho * g * b).collect();
    let strip = SectionalDistribution::from_per_metre("c33", &st.x, &c33)
        .unwrap()
        .moments();
    let c = moments(&d["hydrostatic"]);
    assert!(
        (strip.m33 / c.m33 - 1.0).abs() < 3e-3,
        "C33 strip {} vs Capytaine {}",
        strip.m33,
        c.m33
    );
    assert!(
        (strip.m35 / c.m35 - 1.0).abs() < 1e-2,
        "C35 strip {} vs Capytaine {}",
        strip.m35,
        c.m35
    );
    // C55 differs from rho g int x^2 b by the volume term rho g V (z_B - z_G) (negative here: G above B)
    let v = d["volume_mesh"].as_f64().unwrap();
    let zb = d["center_of_buoyancy"][2].as_f64().unwrap();
    let zg = d["center_of_gravity"][2].as_f64().unwrap();
    let c55_hand = strip.m55 + rho * g * v * (zb - zg);
    assert!(
        (c55_hand / c.m55 - 1.0).abs() < 3e-3,
        "C55 hand {c55_hand} vs Capytaine {}",
        c.m55
    );
    // the hull is fuller aft (wide transom, fine bow): int x b^2 dx < 0, and Capytaine's A35 (= -int x a33 dx
    // for a strip-like a33 ~ b^2) is positive at every frequency — the sign convention of fit.rs
    let b2: Vec<f64> = st.breadth.iter().map(|b| b * b).collect();
    let m_b2 = SectionalDistribution::from_per_metre("b^2", &st.x, &b2)
        .unwrap()
        .moments();
    assert!(m_b2.m35 > 0.0);
    for (i, a) in d["added_mass"].as_array().unwrap().iter().enumerate() {
        let a = moments(a);
        assert!(a.m35 > 0.0, "omega index {i}: A35 = {}", a.m35);
    }
}

#[test]
fn fits_every_frequency_of_the_reference_vessel() {
    let d = json();
    let st = stations();
    let omega: Vec<f64> = d["omega"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let opts = FitOptions::default();
    let c = moments(&d["hydrostatic"]);
    let (rho, g) = (d["rho"].as_f64().unwrap(), d["g"].as_f64().unwrap());
    let c33: Vec<f64> = st.breadth.iter().map(|b| rho * g * b).collect();
    let cfit = match_supplied("hydrostatic stiffness", &st.x, &c33, c, &opts).unwrap();
    assert!(cfit.residuals.max_abs() < 1e-10 && cfit.lumped_residuals.max_abs() < 1e-10);
    let cshape = fit_sectional("hydrostatic stiffness", &st.x, c, &opts).unwrap();
    assert!(cshape.residuals.max_abs() < 1e-10);
    println!("omega   a33: shape r35 r55 | exact max|r| lumped | b33: exact max|r| lumped");
    let mut damping_fitted = 0;
    for (i, &w) in omega.iter().enumerate() {
        let a = fit_sectional("added mass", &st.x, moments(&d["added_mass"][i]), &opts).unwrap();
        assert!(
            a.residuals.max_abs() < 1e-10,
            "omega {w}: {:?}",
            a.residuals
        );
        assert!(
            a.lumped_residuals.max_abs() < 1e-10,
            "omega {w}: {:?}",
            a.lumped_residuals
        );
        assert!(a.distribution.per_metre.iter().all(|&v| v > 0.0));
        let b = fit_sectional("damping", &st.x, moments(&d["damping"][i]), &opts);
        let bdesc = match &b {
            Ok(f) => {
                assert!(
                    f.residuals.max_abs() < 1e-10
                        && f.distribution.per_metre.iter().all(|&v| v > 0.0)
                );
                damping_fitted += 1;
                format!(
                    "{:.1e} {:.1e}",
                    f.residuals.max_abs(),
                    f.lumped_residuals.max_abs()
                )
            }
            Err(e) => format!("not fitted: {e}"),
        };
        if w >= 0.3 {
            assert!(b.is_ok(), "omega {w}: {bdesc}");
        }
        println!(
            "{w:5.2}  {:+.2e} {:+.2e} | {:.1e} {:.1e} | {bdesc}",
            a.shape_residuals.r35,
            a.shape_residuals.r55,
            a.residuals.max_abs(),
            a.lumped_residuals.max_abs()
        );
    }
    assert!(damping_fitted >= omega.len() - 6);
}
