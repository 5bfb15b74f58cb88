//! One-way mode: bases moved by [[deck_motion]] (no vessel) against rigid-body dynamics, and one-way against
//! two-way on a hull that is made stiffer and stiffer.

use common::{pile, root, stiffened};
use num_complex::Complex64 as C64;
use shipcargo_coupled::{ContactResult, CoupledModel, RunResult};
use std::path::Path;

mod common;

#[test]
fn heaving_deck_accelerates_the_cargo_as_a_rigid_body() {
    // Every base heaves by Z cos(w t): far below the pile's first mode the saddles carry m w^2 Z in total.
    let dir = tempfile::tempdir().unwrap();
    let z = 0.5;
    let mut body = format!("mode = \"one-way\"\n{}", pile());
    for s in ["S1", "S2", "S3"] {
        body += &format!("\n[[deck_motion]]\nsaddle = \"{s}\"\ncos = {z}\n");
    }
    let p = dir.path().join("d.toml");
    std::fs::write(&p, body).unwrap();
    let m = CoupledModel::from_path(&p).unwrap();
    let omega = 0.6;
    let r = shipcargo_coupled::run(&m, omega, 1.0).unwrap();
    let total: C64 = r
        .saddles
        .iter()
        .map(|s| C64::new(s.force_cos[1], -s.force_sin[1]))
        .sum::<C64>()
        * 4.0;
    let mass = 4.0 * 7850.0 * std::f64::consts::PI * (16.0 - 3.92f64 * 3.92) * 74.0;
    // deck up by Z at t = 0: the cargo accelerates downwards, the saddles unload: -m w^2 Z on the cargo's
    // support force (compression positive)
    let want = -mass * omega * omega * z;
    println!("sum of dynamic saddle forces {total:.6e} N vs -m w^2 Z = {want:.6e} N");
    assert!((total.re / want - 1.0).abs() < 2e-3 && total.im.abs() < 1e-3 * want.abs());
    println!(
        "VALIDATION|coupled|one-way, every saddle base heaving Z cos(omega t) at 0.6 rad/s|rigid cargo: the dynamic saddle forces sum to -m omega^2 Z|{:.1e}|2e-3|coupled/tests/one_way.rs::heaving_deck_accelerates_the_cargo_as_a_rigid_body",
        (total.re / want - 1.0).abs()
    );
    // the static forces still carry the weight
    let s: f64 = r.static_saddles.iter().map(|s| s.1 * 4.0).sum();
    assert!((s / (mass * 9.81) - 1.0).abs() < 1e-9);
}

/// One-way against two-way (linear variants: no contact loss to blur the comparison) on the base case
/// plus `tables`, the hull's EI and GA x 1 / 30 / 1000: the largest difference of the first-harmonic
/// forces of the contacts `of` picks, over the largest force.
fn one_way_vs_two_way(tables: &str, of: fn(&RunResult) -> &[ContactResult]) -> Vec<f64> {
    let dir = tempfile::tempdir().unwrap();
    let mut diffs = vec![];
    for factor in [1.0, 30.0, 1000.0] {
        let st = stiffened(dir.path(), factor);
        let body = format!(
            "{}\n{tables}\n[vessel]\nstations = {:?}\nhydro = {:?}\nballast = \"auto\"\n",
            pile(),
            st.display().to_string(),
            root()
                .join("data/reference-vessel/mc_like")
                .display()
                .to_string()
        );
        let p = dir.path().join("s.toml");
        std::fs::write(&p, body).unwrap();
        let two = CoupledModel::from_path_with(&p, None, Some(true))
            .and_then(|m| shipcargo_coupled::run(&m, 0.6, 1.0))
            .unwrap();
        let one =
            CoupledModel::from_path_with(&p, Some(shipcargo_coupled::Mode::OneWay), Some(true))
                .and_then(|m| shipcargo_coupled::run(&m, 0.6, 1.0))
                .unwrap();
        let mut d: f64 = 0.0;
        let mut scale: f64 = 0.0;
        for (a, b) in of(&two).iter().zip(of(&one)) {
            let (za, zb) = (
                C64::new(a.force_cos[1], -a.force_sin[1]),
                C64::new(b.force_cos[1], -b.force_sin[1]),
            );
            d = d.max((za - zb).norm());
            scale = scale.max(za.norm());
        }
        println!(
            "hull EI x {factor}: one-way vs two-way dynamic forces differ by {:.2e} of the largest ({:.4e} N)",
            d / scale,
            scale
        );
        diffs.push(d / scale);
    }
    assert!(diffs[1] < diffs[0] && diffs[2] < diffs[1], "{diffs:?}");
    assert!(diffs[2] < 0.02, "{diffs:?}");
    diffs
}

#[test]
fn one_way_and_two_way_converge_as_the_hull_stiffens() {
    let diffs = one_way_vs_two_way("", |r| &r.saddles);
    println!(
        "VALIDATION|coupled|one-way vs two-way, linear, hull EI and GA x 1 / 30 / 1000|the two must converge as the hull stiffens|first-harmonic saddle forces {:.1} % / {:.2} % / {:.2} % apart|decreasing, < 2 %|coupled/tests/one_way.rs::one_way_and_two_way_converge_as_the_hull_stiffens",
        100.0 * diffs[0],
        100.0 * diffs[1],
        100.0 * diffs[2]
    );
}

/// Stoppers at both ends of the piles on the deck 2 m above the hull's axis, against the piles' end faces
/// 4 m below theirs: in one-way mode the deck's axial motion at the stopper (u - z theta of the hull) and
/// the deck rotation under the saddles (the tilt of their reactions) come from the hull alone.
#[test]
fn stopper_forces_of_one_way_and_two_way_converge_as_the_hull_stiffens() {
    let stoppers = r#"
[[stopper]]
name = "aft"
cargo = "pile"
at = 0.0
stiffness = 5e8
hull_z = 2.0
cargo_z = -4.0

[[stopper]]
name = "fore"
cargo = "pile"
at = 74.0
stiffness = 5e8
hull_z = 2.0
cargo_z = -4.0
"#;
    let diffs = one_way_vs_two_way(stoppers, |r| &r.stoppers);
    println!(
        "VALIDATION|coupled|stoppers fore and aft (eccentric), one-way vs two-way, linear, hull EI and GA x 1 / 30 / 1000|the two must converge as the hull stiffens|first-harmonic stopper forces {:.1} % / {:.2} % / {:.2} % apart|decreasing, < 2 %|coupled/tests/one_way.rs::stopper_forces_of_one_way_and_two_way_converge_as_the_hull_stiffens",
        100.0 * diffs[0],
        100.0 * diffs[1],
        100.0 * diffs[2]
    );
}

/// The base case with `extra` keys in the middle saddle's table, data paths made absolute.
fn base_with_s2(dir: &Path, extra: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(root().join("data/scenarios/base-case.toml"))
        .unwrap()
        .replace(
            "\"../reference-vessel/",
            &format!("\"{}/", root().join("data/reference-vessel").display()),
        )
        .replacen(
            "at = 37.0\nstiffness = 1.1e9",
            &format!("at = 37.0\nstiffness = 1.1e9\n{extra}"),
            1,
        );
    let p = dir.join(format!("s2-{}.toml", extra.len()));
    std::fs::write(&p, text).unwrap();
    p
}

/// A saddle node of its own, one-way and two-way: a massless node on a nearly rigid support gives the
/// saddle forces of the model without it; with 20 t per saddle the node's mean balance holds
/// (k_support d0 = items (F0 + m g)) and the deck reactions grow by the saddles' weight.
#[test]
fn saddle_node_limits_and_balance_in_both_modes() {
    use shipcargo_coupled::scenario::Mode;
    let dir = tempfile::tempdir().unwrap();
    let plain = base_with_s2(dir.path(), "");
    let rigid = base_with_s2(dir.path(), "mass = 0.0\nsupport_stiffness = 1e15");
    let heavy = base_with_s2(dir.path(), "mass = 2e4\nsupport_stiffness = 2e9");
    for mode in [Mode::OneWay, Mode::TwoWay] {
        let run = |p: &Path| {
            CoupledModel::from_path_with(p, Some(mode), None)
                .and_then(|m| shipcargo_coupled::run(&m, 0.6, 3.0))
                .unwrap()
        };
        let (a, b, c) = (run(&plain), run(&rigid), run(&heavy));
        let mut worst = 0.0f64;
        for (x, y) in a.saddles.iter().zip(&b.saddles) {
            worst = worst.max((x.force_max - y.force_max).abs() / x.force_max);
            worst = worst.max((x.force_min - y.force_min).abs() / x.force_max);
        }
        assert!(
            worst < 1e-5,
            "{mode:?}: rigid massless node vs none: {worst:.2e}"
        );
        assert!(a.saddles[1].deflection_max.is_none());
        let s2 = &c.saddles[1];
        let items = 4.0;
        let lhs = items * 2e9 * s2.deflection_cos[0];
        let rhs = items * (s2.force_mean + 2e4 * 9.81);
        assert!(
            (lhs - rhs).abs() < 1e-5 * rhs,
            "{mode:?}: node balance {lhs} vs {rhs}"
        );
        println!(
            "{mode:?}: rigid massless node vs none {worst:.1e}; 20 t saddle: deflection {:.3} .. {:.3} mm, \
             F_max {:.3} MN (without the node {:.3} MN), balance {:.1e}",
            1e3 * s2.deflection_min.unwrap(),
            1e3 * s2.deflection_max.unwrap(),
            s2.force_max / 1e6,
            a.saddles[1].force_max / 1e6,
            (lhs - rhs).abs() / rhs
        );
    }
}
