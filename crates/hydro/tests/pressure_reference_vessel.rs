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
