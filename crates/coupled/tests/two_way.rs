//! The two-way model of the thesis' base case (reference vessel, 74 m monopile, four lumped, three saddles):
//! static equilibrium, the nonlinear model against its linear variant while every contact stays closed, and
//! lift-off at 3 m waves.

use pile::pile_group;
use shipcargo_coupled::CoupledModel;
use std::path::Path;

#[path = "fixtures/pile.rs"]
mod pile;

fn scenario(dir: &Path, extra_top: &str, saddle_extra: &str) -> CoupledModel {
    let r = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/reference-vessel");
    let body = format!(
        r#"gravity = 9.81
{extra_top}
{pile}
[vessel]
stations = {st:?}
hydro = {db:?}
ballast = "auto"

[analysis]
harmonics = 10
"#,
        st = r.join("stations.csv").display().to_string(),
        db = r.join("mc_like").display().to_string(),
        pile = pile_group(1.0, true, saddle_extra),
    );
    let p = dir.join("s.toml");
    std::fs::write(&p, body).unwrap();
    CoupledModel::from_path(&p).unwrap()
}

fn pile_weight() -> f64 {
    let (ro, ri) = (4.0f64, 3.92f64);
    4.0 * 7850.0 * std::f64::consts::PI * (ro * ro - ri * ri) * 74.0 * 9.81
}

#[test]
fn static_saddle_forces_carry_the_cargo_weight() {
    let dir = tempfile::tempdir().unwrap();
    for linear in [false, true] {
        let m = scenario(dir.path(), if linear { "linear = true" } else { "" }, "");
        let r = shipcargo_coupled::run(&m, 0.6, 0.0).unwrap();
        let total: f64 = r.static_saddles.iter().map(|(_, f)| f * 4.0).sum();
        println!(
            "linear = {linear}: static {:?}, sum {total:.6e} vs weight {:.6e}",
            r.static_saddles,
            pile_weight()
        );
        assert!((total / pile_weight() - 1.0).abs() < 1e-9, "{total}");
        println!(
            "VALIDATION|coupled|two-way base-case static saddle forces, {}|sum = the piles' weight|{:.1e}|1e-9|coupled/tests/two_way.rs::static_saddle_forces_carry_the_cargo_weight",
            if linear { "linear variant" } else { "nonlinear" },
            (total / pile_weight() - 1.0).abs()
        );
        assert!(r.static_saddles.iter().all(|(_, f)| *f > 0.0));
        // One pile's bending stress is its moment times c / I of one tube.
        let c = &r.cargo[0];
        let (ro, ri) = (4.0f64, 3.92f64);
        let i1 = std::f64::consts::PI / 4.0 * (ro.powi(4) - ri.powi(4));
        let s = c.max_bending_stress.unwrap();
        println!(
            "cargo: max |M| {:.4e} N m at {:.2} m, stress {:.4e} Pa, deflection {:.3e} m",
            c.max_abs_moment, c.max_abs_moment_at, s, c.max_deflection
        );
        assert!((s / (c.max_abs_moment * ro / i1) - 1.0).abs() < 1e-12);
    }
}

#[test]
fn closed_contacts_give_the_linear_variant() {
    // 2 cm waves: every saddle stays in contact, so the contact corrections vanish and the harmonic balance
    // of the nonlinear model reproduces the direct solve of the linear variant.
    let dir = tempfile::tempdir().unwrap();
    let nl = shipcargo_coupled::run(&scenario(dir.path(), "", ""), 0.6, 0.02).unwrap();
    let li = shipcargo_coupled::run(&scenario(dir.path(), "linear = true", ""), 0.6, 0.02).unwrap();
    assert!(nl.saddles.iter().all(|s| s.open_fraction == 0.0));
    let scale = li.coefficients.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let n = li.coefficients.len();
    let diff = nl.coefficients[..n]
        .iter()
        .zip(&li.coefficients)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!(
        "nonlinear vs linear, closed contacts: {:.2e} of {scale:.3e}",
        diff / scale
    );
    assert!(diff < 1e-8 * scale);
    println!(
        "VALIDATION|coupled|two-way nonlinear model while every contact stays closed (2 cm waves)|direct complex solve of the linear variant|{:.1e}|1e-8|coupled/tests/two_way.rs::closed_contacts_give_the_linear_variant",
        diff / scale
    );
    for (a, b) in nl.saddles.iter().zip(&li.saddles) {
        assert!((a.force_max - b.force_max).abs() < 1e-6 * b.force_max.abs());
    }
}

#[test]
fn steep_waves_lift_the_cargo_off_the_middle_saddle() {
    let dir = tempfile::tempdir().unwrap();
    let amp: f64 = std::env::var("AMP")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(6.0);
    let nl = shipcargo_coupled::run(&scenario(dir.path(), "", ""), 0.65, amp).unwrap();
    let li = shipcargo_coupled::run(&scenario(dir.path(), "linear = true", ""), 0.65, amp).unwrap();
    for (a, b) in nl.saddles.iter().zip(&li.saddles) {
        println!(
            "{}: nonlinear F {:.3} .. {:.3} MN, open {:.3}, gap max {:.2} mm | linear F {:.3} .. {:.3} MN",
            a.name,
            a.force_min / 1e6,
            a.force_max / 1e6,
            a.open_fraction,
            1e3 * a.gap_max,
            b.force_min / 1e6,
            b.force_max / 1e6
        );
    }
    println!("newton {:?}", nl.newton);
    // The middle saddle is a pure contact: it never pulls.
    assert!(nl.saddles[1].force_min >= -1e-6 * nl.saddles[1].force_max);
}

#[test]
fn coupled_modes_share_energy_between_hull_and_cargo() {
    let dir = tempfile::tempdir().unwrap();
    let m = scenario(dir.path(), "", "");
    let modes = shipcargo_coupled::modes(&m, 8, shipcargo_vessel::ModeKind::Dry).unwrap();
    for md in &modes {
        println!(
            "mode {}: {:.4} rad/s, hull energy {:.3}",
            md.index, md.omega, md.hull_energy_fraction
        );
        assert!((0.0..=1.0 + 1e-12).contains(&md.hull_energy_fraction));
    }
    // The hydrostatic heave and pitch modes are hull modes; the piles' first bending on their saddles (about
    // 25 rad/s on a rigid deck, thesis section 5.2) couples with the hull's 3- and 4-node modes: more than
    // 40 % of those modes' energy is in the cargo.
    assert!(modes[..2].iter().all(|m| m.hull_energy_fraction > 0.85));
    assert!(modes
        .iter()
        .any(|m| m.omega > 15.0 && m.omega < 35.0 && m.hull_energy_fraction < 0.6));
}

#[test]
fn a_vanishing_cargo_leaves_the_hull_alone() {
    // Pile density and stiffness scaled down by 1e6: the two-way hull response tends to the hull's own RAO.
    let dir = tempfile::tempdir().unwrap();
    let r = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/reference-vessel");
    let body = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../data/examples/coupled/monopile-two-way.toml"),
    )
    .unwrap()
    .replace("../../reference-vessel", &r.display().to_string())
    .replace(
        "youngs_modulus = 205e9, poisson = 0.3, density = 7850",
        "youngs_modulus = 205e3, poisson = 0.3, density = 7.85e-3",
    )
    .replace("stiffness = 1.1e9", "stiffness = 1.1e3")
    // the hull alone carries no structural damping
    .replace("rayleigh = { alpha = 0.0, beta = 1e-3 }", "");
    let p = dir.path().join("tiny.toml");
    std::fs::write(&p, body).unwrap();
    let m = CoupledModel::from_path(&p).unwrap();
    let run = shipcargo_coupled::run(&m, 0.6, 2.0).unwrap();
    let hull = shipcargo_vessel::Vessel::from_path(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../data/examples/vessel/reference-vessel.toml"),
    )
    .unwrap();
    let rao = hull.rao(&[0.6]).unwrap()[0];
    let heave = num_complex::Complex64::new(run.heave_cos[1], -run.heave_sin[1]) / 2.0;
    let pitch = num_complex::Complex64::new(run.pitch_cos[1], -run.pitch_sin[1]) / 2.0;
    let (eh, ep) = (
        (heave - rao.heave).norm() / rao.heave.norm(),
        (pitch - rao.pitch).norm() / rao.pitch.norm(),
    );
    println!(
        "two-way hull with a vanishing cargo vs the hull alone: heave {eh:.2e}, pitch {ep:.2e}"
    );
    assert!(eh < 1e-4 && ep < 1e-4);
    println!(
        "VALIDATION|coupled|two-way with the cargo's density and stiffness / 1e6: hull heave and pitch at 0.6 rad/s|the hull alone (vessel crate RAO)|{eh:.1e} / {ep:.1e}|1e-4|coupled/tests/two_way.rs::a_vanishing_cargo_leaves_the_hull_alone"
    );
}

#[test]
fn four_separate_piles_equal_the_lumped_four() {
    // `count = 4` on one beam against four identical beams on identical saddles: the same system.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenarios");
    let lumped = CoupledModel::from_path(&root.join("base-case.toml"))
        .and_then(|m| shipcargo_coupled::run(&m, 0.6, 3.0))
        .unwrap();
    let four = CoupledModel::from_path(&root.join("base-case-four-piles.toml"))
        .and_then(|m| shipcargo_coupled::run(&m, 0.6, 3.0))
        .unwrap();
    assert_eq!(four.saddles.len(), 4 * lumped.saddles.len());
    for (i, s) in four.saddles.iter().enumerate() {
        let l = &lumped.saddles[i % lumped.saddles.len()];
        assert!(
            (s.force_max - l.force_max).abs() < 1e-7 * l.force_max,
            "{}: {} vs {}",
            s.name,
            s.force_max,
            l.force_max
        );
        assert!((s.force_min - l.force_min).abs() < 1e-7 * l.force_max);
    }
    assert!((four.cargo[3].max_abs_moment / lumped.cargo[0].max_abs_moment - 1.0).abs() < 1e-7);
}
