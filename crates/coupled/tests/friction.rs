//! Saddle friction on the thesis' base case (two-way, reference vessel, four 74 m piles on three saddles,
//! 3 m waves at 0.6 rad/s): the limits that have an independent reference in the project (the stopper model
//! without friction, the linear variant with the saddles' shear springs), and the law along the solution.

use shipcargo_coupled::{CoupledModel, RunResult};
use std::path::Path;

/// A bundled scenario with every `[[saddle]]` given friction `mu` (shear stiffness 1e8 N/m per item, the
/// contact at the deck 8 m above the hull's axis and at the pile's bottom, 4 m below its axis); `extra` is
/// put at the top of the file.
fn with_friction(dir: &Path, file: &str, mu: Option<f64>, extra: &str) -> CoupledModel {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data");
    let text = std::fs::read_to_string(root.join("scenarios").join(file)).unwrap();
    let text = text.replace(
        "\"../reference-vessel/",
        &format!("\"{}/", root.join("reference-vessel").display()),
    );
    let text = match mu {
        Some(mu) => text.replace(
            "stiffness = 1.1e9\n",
            &format!(
                "stiffness = 1.1e9\nfriction = {mu}\ntangential_stiffness = 1.0e8\nhull_z = 8.0\ncargo_z = -4.0\n"
            ),
        ),
        None => text,
    };
    let p = dir.join("s.toml");
    std::fs::write(&p, format!("{extra}\n{text}")).unwrap();
    CoupledModel::from_path(&p).unwrap()
}

fn max_relative(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs() / scale))
}

fn contact_forces(r: &RunResult) -> Vec<f64> {
    (r.saddles.iter().chain(&r.stoppers))
        .flat_map(|c| [c.force_max, c.force_min, c.force_mean])
        .collect()
}

/// With mu = 0 the friction contact carries no force: the run is the stopper model's.
#[test]
fn without_friction_coefficient_the_stopper_model_is_recovered() {
    let dir = tempfile::tempdir().unwrap();
    let plain = with_friction(dir.path(), "base-case-stoppers.toml", None, "");
    let zero = with_friction(dir.path(), "base-case-stoppers.toml", Some(0.0), "");
    let (a, b) = (
        shipcargo_coupled::run(&plain, 0.6, 3.0).unwrap(),
        shipcargo_coupled::run(&zero, 0.6, 3.0).unwrap(),
    );
    let d = max_relative(&contact_forces(&b), &contact_forces(&a));
    let dq = max_relative(&b.coefficients, &a.coefficients);
    println!("mu = 0 against the stopper model: contact forces {d:.2e}, DOF harmonics {dq:.2e}");
    println!(
        "VALIDATION|coupled|two-way base case with stoppers, saddle friction mu = 0|= the stopper model without friction (contact forces, relative)|{d:.1e}|1e-6|coupled/tests/friction.rs::without_friction_coefficient_the_stopper_model_is_recovered"
    );
    assert!(d < 1e-6 && dq < 1e-6, "{d} {dq}");
    for s in &b.saddles {
        let f = s.friction.as_ref().expect("friction summary");
        assert!(f.force_max.abs() < 1e-6 && f.force_min.abs() < 1e-6);
        assert_eq!(f.dissipation_per_cycle, 0.0);
    }
}

/// Friction that never lets go is the saddles' shear spring: while every saddle stays closed (the base case
/// at 3 m), the nonlinear model equals the linear variant, which has the shear springs in its linear part.
#[test]
fn friction_that_sticks_is_the_linear_model_with_shear_springs() {
    let dir = tempfile::tempdir().unwrap();
    let stuck = with_friction(dir.path(), "base-case.toml", Some(1e4), "");
    let linear = with_friction(dir.path(), "base-case.toml", Some(1e4), "linear = true");
    let (a, b) = (
        shipcargo_coupled::run(&stuck, 0.6, 3.0).unwrap(),
        shipcargo_coupled::run(&linear, 0.6, 3.0).unwrap(),
    );
    assert!(!a.linear && b.linear);
    assert!(a.saddles.iter().all(|s| s.open_fraction == 0.0));
    let fr = |s: &shipcargo_coupled::ContactResult| s.friction.clone().expect("friction summary");
    for s in &a.saddles {
        assert_eq!(fr(s).stick_fraction, 1.0, "{}", s.name);
        assert_eq!(fr(s).slip_per_cycle, 0.0);
    }
    let dq = max_relative(&a.coefficients, &b.coefficients);
    let d = max_relative(&contact_forces(&a), &contact_forces(&b));
    println!(
        "stuck friction against the linear variant: DOF harmonics {dq:.2e}, saddle forces {d:.2e}; friction force per item {:?} kN",
        a.saddles.iter().map(|s| (1e-3 * fr(s).force_min, 1e-3 * fr(s).force_max)).collect::<Vec<_>>()
    );
    println!(
        "VALIDATION|coupled|two-way base case, saddle friction that sticks (mu = 1e4)|= the linear variant with the saddles' shear springs (DOF harmonics, relative)|{dq:.1e}|1e-8|coupled/tests/friction.rs::friction_that_sticks_is_the_linear_model_with_shear_springs"
    );
    assert!(dq < 1e-8 && d < 1e-8, "{dq} {d}");
    // the stuck shear spring's force is its stiffness times the relative axial motion at the contact
    for s in &a.saddles {
        let f = fr(s);
        let k = 1.0e8;
        let from_motion: Vec<f64> = f.displacement_samples.iter().map(|u| -k * u).collect();
        assert!(max_relative(&f.force_samples, &from_motion) < 1e-12);
    }
}

/// Along a stick-slip solution (friction and stoppers, mu = 0.1): the friction force never exceeds mu times
/// the normal force, slips only at the limit, and the slider dissipates energy.
#[test]
fn friction_force_stays_within_the_limit_of_the_normal_force() {
    let dir = tempfile::tempdir().unwrap();
    let mu = 0.1;
    let m = with_friction(dir.path(), "base-case-stoppers.toml", Some(mu), "");
    let r = shipcargo_coupled::run(&m, 0.6, 3.0).unwrap();
    let mut slipping = 0;
    let mut worst: f64 = 0.0;
    for s in &r.saddles {
        let f = s.friction.as_ref().expect("friction summary");
        let ns = f.force_samples.len();
        // the normal force per item at the same samples, from its harmonics
        let normal = |j: usize| {
            let t = 2.0 * std::f64::consts::PI * j as f64 / ns as f64;
            (0..s.force_cos.len()).fold(0.0, |a, k| {
                a + s.force_cos[k] * (k as f64 * t).cos() + s.force_sin[k] * (k as f64 * t).sin()
            })
        };
        let scale = mu * s.force_max;
        for j in 0..ns {
            let (ft, limit) = (f.force_samples[j], mu * normal(j).max(0.0));
            worst = worst.max((ft.abs() - limit) / scale);
            if f.state_samples[j] == "slip" {
                slipping += 1;
                assert!((ft.abs() - limit).abs() < 1e-2 * scale, "{} at {j}", s.name);
            }
        }
        assert!((f.stick_fraction + f.slip_fraction + s.open_fraction - 1.0).abs() < 1e-12);
        assert!(f.dissipation_per_cycle >= 0.0);
        println!(
            "{}: friction {:.1} to {:.1} kN, stick {:.3}, slip {:.3}, slip per cycle {:.2} mm, dissipation {:.0} J",
            s.name,
            1e-3 * f.force_min,
            1e-3 * f.force_max,
            f.stick_fraction,
            f.slip_fraction,
            1e3 * f.slip_per_cycle,
            f.dissipation_per_cycle
        );
    }
    println!("largest excess of |f_t| over mu f_n: {worst:.2e} of mu f_n,max; {slipping} slipping samples");
    assert!(slipping > 0, "the case slips");
    assert!(worst < 1e-2, "{worst}");
}

#[test]
fn friction_input_errors_name_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data");
    let text = std::fs::read_to_string(root.join("scenarios/base-case.toml"))
        .unwrap()
        .replace(
            "\"../reference-vessel/",
            &format!("\"{}/", root.join("reference-vessel").display()),
        );
    let cases = [
        ("friction = -0.1\ntangential_stiffness = 1e8\nhull_z = 8.0\ncargo_z = -4.0\n", "friction", "-0.1 must be >= 0"),
        ("friction = 0.2\nhull_z = 8.0\ncargo_z = -4.0\n", "tangential_stiffness", "needs tangential_stiffness"),
        ("tangential_stiffness = 1e8\n", "tangential_stiffness", "belongs to a saddle with friction"),
        ("friction = 0.2\ntangential_stiffness = 1e8\ncargo_z = -4.0\n", "hull_z", "needs hull_z"),
        ("friction = 0.2\ntangential_stiffness = 1e8\nhull_z = 8.0\ncargo_z = -4.0\nfriction_law = \"regularized\"\n", "friction_velocity", "needs friction_velocity"),
        ("friction = 0.2\ntangential_stiffness = 1e8\nhull_z = 8.0\ncargo_z = -4.0\nlaw = \"linear\"\n", "law", "carries tension"),
    ];
    for (extra, field, says) in cases {
        let p = dir.path().join("bad.toml");
        std::fs::write(
            &p,
            text.replacen(
                "stiffness = 1.1e9\n",
                &format!("stiffness = 1.1e9\n{extra}"),
                1,
            ),
        )
        .unwrap();
        let e = CoupledModel::from_path(&p)
            .err()
            .expect("refused")
            .to_string();
        assert!(
            e.contains(&format!("saddle 'S1 (0.2 L)'.{field}")) && e.contains(says),
            "{e}"
        );
    }
    let p = dir.path().join("one-way.toml");
    let one_way = text
        .replacen("stiffness = 1.1e9\n", "stiffness = 1.1e9\nfriction = 0.2\ntangential_stiffness = 1e8\nhull_z = 8.0\ncargo_z = -4.0\n", 1);
    std::fs::write(&p, format!("mode = \"one-way\"\n{one_way}")).unwrap();
    let e = CoupledModel::from_path(&p)
        .err()
        .expect("refused")
        .to_string();
    assert!(e.contains("friction needs the two-way model"), "{e}");
}
