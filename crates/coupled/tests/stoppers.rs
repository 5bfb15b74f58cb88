//! Axial stoppers against closed-form references: a pile on three saddles whose deck bases are pitched and
//! moved axially (one-way, `[[deck_motion]]`), held fore and aft by stoppers.
//!
//! Physics checked (docs/coupled.md, "Stoppers"): on a deck rotated by theta the saddle reactions tilt and
//! push the cargo by -W theta along x (the g sin(theta) of the ship's frame), so a static bow-up trim
//! loads the aft stopper by W theta; under a harmonic pitch Theta and an axial deck motion U at the stopper
//! the pile, axially rigid, is a mass m on the stopper spring k: m u'' + k (u - z_c theta_c - U) = -W Theta;
//! on a near-rigid ship (two-way) the stopper force is the cargo-securing estimate m (a_x + g theta).

use common::{pile, root, stiffened};
use num_complex::Complex64 as C;
use shipcargo_beam::Dof;
use shipcargo_coupled::{CoupledModel, RunResult};
use std::f64::consts::PI;

mod common;

const G: f64 = 9.81;
const L: f64 = 40.0;
const SADDLES: [f64; 3] = [8.0, 20.0, 32.0];

/// Pile mass, kg (steel tube D 8 m, t 0.08 m, 40 m).
fn pile_mass() -> f64 {
    let (d, t) = (8.0f64, 0.08f64);
    7850.0 * PI / 4.0 * (d * d - (d - 2.0 * t).powi(2)) * L
}

/// The scenario: `stoppers` the `[[stopper]]` tables, `motion` the `[[deck_motion]]` tables.
fn scenario(stoppers: &str, motion: &str, extra: &str) -> CoupledModel {
    build(stoppers, motion, extra).unwrap()
}

fn build(
    stoppers: &str,
    motion: &str,
    extra: &str,
) -> Result<CoupledModel, shipcargo_vessel::VesselError> {
    let mut saddles = String::new();
    for (i, x) in SADDLES.iter().enumerate() {
        saddles += &format!(
            "[[saddle]]\nname = \"S{}\"\ncargo = \"pile\"\nat = {x}\nstiffness = 5e9\nlaw = \"linear\"\n\n",
            i + 1
        );
    }
    let text = format!(
        r#"mode = "one-way"
gravity = 9.81
{extra}

[[beam]]
name = "pile"
length = {L}
element_size = 2.0
material = {{ youngs_modulus = 205e9, poisson = 0.3, density = 7850 }}
section = {{ kind = "tube", diameter = 8.0, thickness = 0.08 }}

[[cargo]]
beam = "pile"
position = 30.0

{saddles}
{stoppers}
{motion}

[waves]
omega = 0.8
amplitude = 1.0

[analysis]
harmonics = 3
"#
    );
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("s.toml");
    std::fs::write(&p, text).unwrap();
    CoupledModel::from_path(&p)
}

fn stopper<'a>(r: &'a RunResult, name: &str) -> &'a shipcargo_coupled::ContactResult {
    r.stoppers.iter().find(|s| s.name == name).unwrap()
}

const LINEAR_STOPPERS: &str = r#"
[[stopper]]
name = "aft"
cargo = "pile"
at = 0.0
stiffness = 2e8
law = "linear"
cargo_z = -4.0
"#;

/// A bow-up static trim (theta = dw/dx > 0 at every base, the bases on the trimmed deck): the aft stopper
/// carries the pile's weight times the trim angle, the tilt of the saddle reactions.
#[test]
fn static_trim_loads_the_aft_stopper_with_the_weight_times_the_angle() {
    let trim = 0.01;
    let mut motion = String::new();
    for (i, x) in SADDLES.iter().enumerate() {
        // the deck through the hull point 30 + 20 m, rotated by `trim`
        let w = (x - 20.0) * trim;
        motion += &format!(
            "[[deck_motion]]\nsaddle = \"S{n}\"\nharmonic = 0\ncos = {w}\n[[deck_motion]]\nsaddle = \"S{n}\"\ndof = \"theta\"\nharmonic = 0\ncos = {trim}\n",
            n = i + 1
        );
    }
    let m = scenario(LINEAR_STOPPERS, &motion, "");
    let r = shipcargo_coupled::run(&m, 0.8, 0.0).unwrap();
    let w = pile_mass() * G;
    let f = r.static_stoppers[0].1;
    let expected = w * trim;
    let rel = (f - expected).abs() / expected;
    println!(
        "static aft stopper {f:.6e} N, W theta = {expected:.6e} N (W = {w:.6e} N), rel {rel:.1e}; saddles sum {:.6e}",
        r.static_saddles.iter().map(|s| s.1).sum::<f64>()
    );
    assert!(rel < 1e-6, "{rel}");
    // the saddles still carry the weight (the tilt acts along x only)
    let sum: f64 = r.static_saddles.iter().map(|s| s.1).sum();
    assert!((sum - w).abs() < 1e-6 * w);
    println!(
        "VALIDATION|coupled|pile on three saddles, static bow-up trim 0.01 rad, one linear aft stopper|W theta (tilt of the saddle reactions)|{rel:.1e}|1e-6|coupled/tests/stoppers.rs::static_trim_loads_the_aft_stopper_with_the_weight_times_the_angle"
    );
}

/// Harmonic pitch and axial deck motion: the stopper force against the rigid-pile oscillator.
#[test]
fn harmonic_pitch_and_surge_against_the_rigid_pile_oscillator() {
    let (theta, surge) = (0.02, 0.05);
    let omega = 0.8;
    let mut motion = String::new();
    for (i, x) in SADDLES.iter().enumerate() {
        let w = (x - 20.0) * theta;
        motion += &format!(
            "[[deck_motion]]\nsaddle = \"S{n}\"\ncos = {w}\n[[deck_motion]]\nsaddle = \"S{n}\"\ndof = \"theta\"\ncos = {theta}\n",
            n = i + 1
        );
    }
    motion += &format!("[[deck_motion]]\nstopper = \"aft\"\nsin = {surge}\n");
    let m = scenario(LINEAR_STOPPERS, &motion, "");
    let r = shipcargo_coupled::run(&m, omega, 1.0).unwrap();
    // reference: complex amplitudes q = qc - i qs; the pile pitches with the bases (theta_c = Theta cos)
    let (mass, k, zc) = (pile_mass(), 2e8, -4.0);
    let w = mass * G;
    let th = C::new(theta, 0.0);
    let ud = C::new(0.0, -surge);
    // m u'' + k (u - zc th - ud) = -W th
    let u = (k * (zc * th + ud) - w * th) / (k - mass * omega * omega);
    // compression of an aft stopper: -(delta) with delta = u - zc th - ud
    let f = -k * (u - zc * th - ud);
    let s = stopper(&r, "aft");
    let got = C::new(s.force_cos[1], -s.force_sin[1]);
    let rel = (got - f).norm() / f.norm();
    println!(
        "aft stopper first harmonic {got:.6e} N, rigid-pile oscillator {f:.6e} N, rel {rel:.1e}; static {:.3e} N",
        s.force_cos[0]
    );
    assert!(rel < 2e-3, "{rel}");
    println!(
        "VALIDATION|coupled|pile on three saddles pitched 0.02 rad and moved 0.05 m axially at 0.8 rad/s, linear aft stopper 4 m below the axis|rigid-pile oscillator m u'' + k (u - z theta - U) = -W theta|{rel:.1e}|2e-3|coupled/tests/stoppers.rs::harmonic_pitch_and_surge_against_the_rigid_pile_oscillator"
    );
}

/// Two-way on the reference vessel made 1000 times stiffer: a linear stopper against the piles' aft end
/// faces (4 m below their axes) on the deck 8 m above the hull's axis holds piles whose axes lie Z = 12 m
/// above it. Rigidly, the piles move axially by -Z theta with the ship, so the stopper pushes them with
/// m Z w^2 theta (their axial acceleration) plus W theta (the tilt of the saddle reactions): the classic
/// longitudinal cargo-securing force m (a_x + g theta).
#[test]
fn stiff_ship_stopper_force_is_mass_times_axial_acceleration_plus_weight_times_pitch() {
    let dir = tempfile::tempdir().unwrap();
    let st = stiffened(dir.path(), 1000.0);
    let (d, t, len) = (8.0f64, 0.08f64, 74.0);
    let text = format!(
        r#"linear = true
{pile}
[[stopper]]
name = "aft"
cargo = "pile"
at = 0.0
stiffness = 1e9
law = "linear"
hull_z = 8.0
cargo_z = -4.0

[vessel]
stations = {st:?}
hydro = {hydro:?}
ballast = "auto"
"#,
        pile = pile(),
        st = st.display().to_string(),
        hydro = root()
            .join("data/reference-vessel/mc_like")
            .display()
            .to_string(),
    );
    let p = dir.path().join("s.toml");
    std::fs::write(&p, text).unwrap();
    let m = CoupledModel::from_path(&p).unwrap();
    let v = m.vessel().unwrap();
    let theta_dof = v
        .assembly
        .dofs
        .dof_at(&v.hull_name, 48.5, Dof::Theta)
        .unwrap();
    let mass = 7850.0 * PI / 4.0 * (d * d - (d - 2.0 * t).powi(2)) * len;
    let z = 12.0;
    let mut worst: f64 = 0.0;
    for omega in [0.4, 0.6, 0.8] {
        let r = shipcargo_coupled::run(&m, omega, 1.0).unwrap();
        let n = r.coefficients.len() / (2 * r.harmonics + 1);
        let c = &r.coefficients;
        let theta = C::new(c[n + theta_dof], -c[2 * n + theta_dof]);
        let expected = (mass * G + mass * z * omega * omega) * theta;
        let s = stopper(&r, "aft");
        let got = C::new(s.force_cos[1], -s.force_sin[1]);
        let rel = (got - expected).norm() / expected.norm();
        println!(
            "omega {omega}: aft stopper {:.5e} N, m (g + Z w^2) theta = {:.5e} N (theta {:.3e} rad), rel {rel:.1e}",
            got.norm(),
            expected.norm(),
            theta.norm()
        );
        worst = worst.max(rel);
    }
    assert!(worst < 5e-3, "{worst}");
    println!(
        "VALIDATION|coupled|two-way, reference vessel EI x 1000, four 74 m piles, a linear stopper 8 m above the hull axis against the end faces (pile axes 12 m up), 0.4-0.8 rad/s|cargo-securing force m (g + Z w^2) theta (tilt of the saddle reactions plus axial acceleration)|{worst:.1e}|5e-3|coupled/tests/stoppers.rs::stiff_ship_stopper_force_is_mass_times_axial_acceleration_plus_weight_times_pitch"
    );
}

/// `[[deck_motion]]` entries that cannot be applied name the entry and the reason.
#[test]
fn deck_motion_errors_name_the_entry() {
    let cases = [
        (
            "[[deck_motion]]\nstopper = \"nose\"\ncos = 0.01\n",
            "deck_motion[0].stopper",
            "'nose' is not a stopper",
        ),
        (
            "[[deck_motion]]\nsaddle = \"S1\"\nstopper = \"aft\"\ncos = 0.01\n",
            "deck_motion[0].stopper",
            "not both",
        ),
        (
            "[[deck_motion]]\nstopper = \"aft\"\ndof = \"theta\"\ncos = 0.01\n",
            "deck_motion[0].dof",
            "axial",
        ),
    ];
    for (motion, field, message) in cases {
        // (checked with the scenario, before it is assembled)
        let text = build(LINEAR_STOPPERS, motion, "")
            .and_then(|m| shipcargo_coupled::run(&m, 0.8, 1.0))
            .unwrap_err()
            .to_string();
        assert!(
            text.contains(field) && text.contains(message),
            "{motion}: {text}"
        );
    }
    // a rotation of a base that does not rotate: a cargo without stoppers and saddles without k_theta
    let e = build(
        "",
        "[[deck_motion]]\nsaddle = \"S2\"\ndof = \"theta\"\ncos = 0.01\n",
        "",
    )
    .and_then(|m| shipcargo_coupled::run(&m, 0.8, 1.0))
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("deck_motion[0].dof") && e.contains("does not rotate"),
        "{e}"
    );
}
