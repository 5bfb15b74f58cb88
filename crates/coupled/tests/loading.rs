//! The loaded ship of the base case: the cargo counted once, at its place, in both modes, and the ballast
//! that balances it (closed-form pile mass, the station table's own integrals).

use shipcargo_coupled::{CoupledModel, Mode};

const G: f64 = 9.81;

fn base_case() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenarios/base-case.toml")
}

#[test]
fn the_base_case_counts_its_four_piles_once_at_their_place_in_both_modes() {
    let path = base_case();
    // four 74 m tubes, D 8 m, t 80 mm, steel 7850 kg/m^3, their middle at 44.5 + 37 m on the hull beam
    let area = std::f64::consts::PI / 4.0 * (8.0f64.powi(2) - 7.84f64.powi(2));
    let piles = 4.0 * 7850.0 * area * 74.0 * G;
    let mut seen = Vec::new();
    for mode in [Mode::TwoWay, Mode::OneWay] {
        let m = CoupledModel::from_path_with(&path, Some(mode), None).unwrap();
        let v = m.vessel().unwrap();
        let l = &v.loading;
        assert!(
            (l.cargo_n - piles).abs() < 1e-6 * piles,
            "{mode:?}: cargo {} vs {piles}",
            l.cargo_n
        );
        assert!(
            l.balanced && l.weight_imbalance.abs() < 1e-9,
            "{mode:?}: {l:?}"
        );
        assert!(l.lcg_offset_m.abs() < 1e-6, "{mode:?}: {}", l.lcg_offset_m);
        // the ballast is the displacement less lightship, consumables and the piles
        let b = l.ballast.as_ref().unwrap().mass_kg * G;
        let rest = l.buoyancy_n - l.lightship_n - l.deadweight_n - piles;
        assert!(
            (b - rest).abs() < 1e-6 * rest,
            "{mode:?}: ballast {b} vs {rest}"
        );
        seen.push((
            l.ballast.as_ref().unwrap().c0,
            l.ballast.as_ref().unwrap().c1,
        ));
    }
    // the same ballast in both modes (the one-way hull carries the piles as their rigid-deck reactions)
    assert!((seen[0].0 - seen[1].0).abs() < 1e-6 * seen[0].0.abs());
    assert!((seen[0].1 - seen[1].1).abs() < 1e-6 * seen[0].0.abs());
}

#[test]
fn run_json_reports_the_loading_condition() {
    let path = base_case();
    let m = CoupledModel::from_path_with(&path, None, Some(true)).unwrap();
    let r = shipcargo_coupled::run(&m, 0.6, 1.0).unwrap();
    let j = shipcargo_coupled::output::summary_json(&r);
    let l = &j["loading"];
    for k in [
        "weight_n",
        "buoyancy_n",
        "lcg_m",
        "lcb_m",
        "sinkage_m",
        "trim_rad",
    ] {
        assert!(l[k].is_number(), "loading.{k} missing: {l}");
    }
    assert_eq!(l["ballast_rule"], "auto");
    let v = m.vessel().unwrap();
    assert_eq!(l["weight_n"].as_f64().unwrap(), v.loading.weight_n);
}
