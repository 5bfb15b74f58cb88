//! Pressure distributions for the Capytaine reference vessel at every frequency: the distribution reproduces
//! its target global load, the long-wave limit is hydrostatic, and the implied other load is reported
//! (the thesis Table E.4 mismatch; `cargo test -p shipcargo-hydro --test pressure_reference_vessel -- --nocapture`
//! prints the table).

use num_complex::Complex64;
use shipcargo_hydro::pressure::{pressure_distribution, Mismatch, PressureVariant, StationTable};
use shipcargo_hydro::waves::{wave_number, WaterDepth};

fn data_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/reference-vessel")
}

#[test]
fn reproduces_targets_and_reports_the_mismatch_per_frequency() {
    let d: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(data_dir().join("mc_like.json")).unwrap())
            .unwrap();
    let st = StationTable::from_csv_str(
        &std::fs::read_to_string(data_dir().join("stations.csv")).unwrap(),
        "stations.csv",
    )
    .unwrap();
    let (rho, g) = (d["rho"].as_f64().unwrap(), d["g"].as_f64().unwrap());
    let c33 = d["hydrostatic"][1][1].as_f64().unwrap();
    let omega: Vec<f64> = d["omega"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let headings: Vec<f64> = d["heading"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let head = headings
        .iter()
        .position(|&h| (h - std::f64::consts::PI).abs() < 1e-9)
        .unwrap();
    println!("head seas | heave variant: p_a kPa, |F5 impl|/|X5|-1 | pitch variant: p_a kPa, |F3 impl|/|X3|-1");
    for (i, &w) in omega.iter().enumerate() {
        let x = |dof: usize| {
            Complex64::new(
                d["excitation"]["re"][head][i][dof].as_f64().unwrap(),
                d["excitation"]["im"][head][i][dof].as_f64().unwrap(),
            )
        };
        let (x3, x5) = (x(1), x(2));
        let k = wave_number(w, WaterDepth::Infinite, g).unwrap();
        let h = pressure_distribution(
            &st,
            k,
            headings[head],
            WaterDepth::Infinite,
            PressureVariant::Heave,
            x3,
        )
        .unwrap();
        assert!((h.heave_force - x3).norm() < 1e-10 * x3.norm(), "omega {w}");
        let sum: Complex64 = h.nodal_force.iter().sum();
        assert!((sum - x3).norm() < 1e-10 * x3.norm());
        let p = pressure_distribution(
            &st,
            k,
            headings[head],
            WaterDepth::Infinite,
            PressureVariant::Pitch,
            x5,
        )
        .unwrap();
        assert!(
            (p.pitch_moment - x5).norm() < 1e-10 * x5.norm(),
            "omega {w}"
        );
        let mh = Mismatch::of(&h, x3, x5);
        let mp = Mismatch::of(&p, x3, x5);
        assert!(mh.heave_amplitude.abs() < 1e-10 && mp.pitch_amplitude.abs() < 1e-10);
        if i == 0 {
            // long waves (kL = 0.17): the pressure is hydrostatic over the waterplane, p_a -> rho g |X3| / C33
            let expect = rho * g * x3.norm() / c33;
            assert!(
                (h.amplitude / expect - 1.0).abs() < 0.01,
                "p_a {} vs {expect}",
                h.amplitude
            );
            assert!(
                mh.pitch_amplitude.abs() < 0.05,
                "long-wave pitch mismatch {}",
                mh.pitch_amplitude
            );
        }
        println!(
            "{w:5.2} | {:7.3} {:+8.3} | {:7.3} {:+8.3}",
            h.amplitude / 1e3,
            mh.pitch_amplitude,
            p.amplitude / 1e3,
            mp.heave_amplitude
        );
    }
}

/// With p_a = rho g and eps = 0 the model pressure is the undisturbed (Froude-Krylov) pressure on the flat
/// bottom of the wall-sided sections, so rho g I3 must equal Capytaine's Froude-Krylov heave force of the
/// panel mesh (an independent integration over 2 500 panels). The pitch moment also carries the horizontal
/// pressure on the sloped run, forefoot and end caps (lever z), which the waterplane model leaves out; it is
/// small (measured 9e-5 of rho g A_wp (50 m)^2, heave 3.3e-4 of rho g A_wp).
#[test]
fn unit_pressure_shape_is_the_froude_krylov_force_of_the_panel_mesh() {
    use shipcargo_hydro::pressure::wave_shape;
    let d: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(data_dir().join("mc_like.json")).unwrap())
            .unwrap();
    let st = StationTable::from_csv_str(
        &std::fs::read_to_string(data_dir().join("stations.csv")).unwrap(),
        "stations.csv",
    )
    .unwrap();
    let (rho, g) = (d["rho"].as_f64().unwrap(), d["g"].as_f64().unwrap());
    let omega: Vec<f64> = d["omega"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let headings: Vec<f64> = d["heading"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let (mut worst3, mut worst5) = (0.0f64, 0.0f64);
    for (h, &beta) in headings.iter().enumerate() {
        for (i, &w) in omega.iter().enumerate() {
            let fk = |dof: usize| {
                Complex64::new(
                    d["froude_krylov"]["re"][h][i][dof].as_f64().unwrap(),
                    d["froude_krylov"]["im"][h][i][dof].as_f64().unwrap(),
                )
            };
            let k = wave_number(w, WaterDepth::Infinite, g).unwrap();
            let s = wave_shape(&st, k, beta, WaterDepth::Infinite).unwrap();
            let (f3, f5) = (s.heave * (rho * g), s.pitch * (rho * g));
            // errors relative to the long-wave scales C33 and C55-like rho g int x^2 b dx
            let e3 = (f3 - fk(1)).norm() / (rho * g * s.area);
            let e5 = (f5 - fk(2)).norm() / (rho * g * s.area * 50.0 * 50.0);
            worst3 = worst3.max(e3);
            worst5 = worst5.max(e5);
        }
    }
    println!("max |rho g I3 - FK3| / (rho g A_wp) = {worst3:.2e}, max |rho g I5 - FK5| / (rho g A_wp 50^2) = {worst5:.2e}");
    assert!(worst3 < 1e-3, "{worst3}");
    assert!(worst5 < 1e-3, "{worst5}");
}
