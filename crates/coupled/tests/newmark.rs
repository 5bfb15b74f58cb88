//! The two-way model with frozen hydrodynamic coefficients (a constant-coefficient time-domain model) by
//! harmonic balance and by Newmark time integration of the same equations: a box hull carrying a pile on
//! three saddles, waves steep enough to open the middle saddle. Newmark starts on the HBM orbit and must
//! stay on it (the orbit is stable and the time integration is an independent solution of the equations).

use newmark_fixture::{dense_system, orbit_start};
use num_complex::Complex64 as C64;
use shipcargo_coupled::CoupledModel;
use shipcargo_hbm::newmark::HarmonicLoad;
use shipcargo_hbm::LinearPart;
use std::path::Path;

#[path = "fixtures/newmark.rs"]
mod newmark_fixture;

const RHO: f64 = 1025.0;
const G: f64 = 9.81;
const OMEGA: f64 = 0.8;

/// `s2_extra`: further keys of the middle saddle's table; `tables`: further tables of the scenario.
fn box_scenario(dir: &Path, amplitude: f64, s2_extra: &str, tables: &str) -> CoupledModel {
    let (b, d) = (20.0f64, 5.0f64);
    let m = RHO * b * d;
    let mut st = String::from("x_m,breadth_m,draught_m,lightship_kg_per_m,ei_n_m2,ga_n\n");
    for i in 0..=10 {
        st += &format!("{},{b},{d},{m},5e11,1e11\n", -50.0 + 10.0 * i as f64);
    }
    std::fs::write(dir.join("st.csv"), st).unwrap();
    let k = OMEGA * OMEGA / G;
    let mut sec = String::from(
        "# convention: exp(+iwt)\nomega_rad_s,x_from_m,x_to_m,a33_kg_per_m,b33_n_s_per_m2,f3_re_n_per_m2,f3_im_n_per_m2\n",
    );
    for i in 0..10 {
        let x0 = -50.0 + 10.0 * i as f64;
        // Froude-Krylov heave force of a head wave on a wall-sided strip: rho g b e^{-k d} e^{+i k x}
        let f = C64::from_polar(RHO * G * b * (-k * d).exp(), k * (x0 + 5.0));
        sec += &format!(
            "{OMEGA},{x0},{},{},2e4,{},{}\n",
            x0 + 10.0,
            0.8 * m,
            f.re,
            f.im
        );
    }
    std::fs::write(dir.join("sec.csv"), sec).unwrap();
    let db = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/reference-vessel/mc_like");
    let body = format!(
        r#"gravity = 9.81
rayleigh = {{ alpha = 0.0, beta = 2e-3 }}

[[beam]]
name = "pile"
length = 40.0
element_size = 4.0
material = {{ youngs_modulus = 205e9, poisson = 0.3, density = 7850 }}
section = {{ kind = "tube", diameter = 8.0, thickness = 0.08 }}

[vessel]
stations = "st.csv"
hydro = {db:?}
# the barge's table is not balanced with the pile; the comparison with Newmark holds either way
allow_unbalanced = true
sections = "sec.csv"
radiation = "sections"
excitation = "sections"
frequency_dependence = "frozen"
element_size = 10.0

[[cargo]]
beam = "pile"
position = 30.0

[[saddle]]
name = "S1"
cargo = "pile"
at = 8.0
stiffness = 5e8
linear_stiffness = 1e4

[[saddle]]
name = "S2"
cargo = "pile"
at = 20.0
stiffness = 5e8
{s2_extra}

[[saddle]]
name = "S3"
cargo = "pile"
at = 32.0
stiffness = 5e8
linear_stiffness = 1e4

{tables}

[waves]
omega = {OMEGA}
amplitude = {amplitude}

[analysis]
harmonics = 40
"#,
        db = db.display().to_string(),
    );
    std::fs::write(dir.join("s.toml"), body).unwrap();
    CoupledModel::from_path(&dir.join("s.toml")).unwrap()
}

#[test]
fn harmonic_balance_orbit_is_kept_by_newmark() {
    let (f, o) = against_newmark("", "");
    println!(
        "VALIDATION|coupled|box hull with a pile on three saddles, frozen hydro, 2.5 m waves, the saddles lifting off, H = 40|Newmark (T/2048) on the same equations, started on the HBM orbit|low-pass force extremes {f:.1e} of the range; open fractions {o:.3} apart|5e-3; 0.02|coupled/tests/newmark.rs::harmonic_balance_orbit_is_kept_by_newmark"
    );
}

/// The middle saddle with a node of its own (mass, rotary inertia, support springs; thesis fig. 5.6):
/// Newmark keeps the HBM orbit, the saddle's deflection agrees, and its mean satisfies the node's static
/// balance k_support d0 = F0 + m g (to the AFT's aliasing).
#[test]
fn saddle_with_its_own_mass_by_harmonic_balance_and_newmark() {
    let (f, o) = against_newmark(
        "mass = 2e4\nrotary_inertia = 1e4\nsupport_stiffness = 2e9\nsupport_rotational_stiffness = 1e9",
        "",
    );
    println!(
        "VALIDATION|coupled|the box case with the middle saddle on a node of its own (20 t, support 2 GN/m), lifting off|Newmark on the same equations; the node's static balance|low-pass force and deflection extremes {f:.1e} of the range; open fractions {o:.3} apart|5e-3; 0.02; 1e-5|coupled/tests/newmark.rs::saddle_with_its_own_mass_by_harmonic_balance_and_newmark"
    );
}

/// The middle saddle with a dashpot (2 MN s/m) that acts only while it is closed, under model-level
/// Rayleigh damping that no longer reaches the contact links: Newmark on the same equations (the same
/// switched dashpot) keeps the HBM orbit; the compared forces are the totals, spring and dashpot.
#[test]
fn saddle_dashpot_acting_only_while_closed_by_harmonic_balance_and_newmark() {
    let (f, o) = against_newmark("damping = 2e6", "");
    println!(
        "VALIDATION|coupled|the box case with a 2 MN s/m dashpot on the middle saddle, acting only while closed, the saddle lifting off|Newmark on the same equations, started on the HBM orbit|low-pass force extremes {f:.1e} of the range; open fractions {o:.3} apart|5e-3; 0.02|coupled/tests/newmark.rs::saddle_dashpot_acting_only_while_closed_by_harmonic_balance_and_newmark"
    );
}

/// Model-level Rayleigh damping (beta = 2e-3) and a saddle dashpot c on the middle saddle, which lifts
/// off: the force the saddle transmits, rebuilt from the assembled matrices (the contact link's K and D
/// entries between the cargo and the deck point, the clearance term and the contact's nonlinear
/// correction), is zero while the saddle is open, and equals the reported force (spring + dashpot) while
/// it is closed. The link's D entry is the dashpot alone: beta k of the link would be a 1 MN s/m dashpot
/// across the opening.
#[test]
fn open_saddle_transmits_no_force_under_rayleigh_damping() {
    let dir = tempfile::tempdir().unwrap();
    let (amplitude, c) = (2.5, 2e6);
    let model = box_scenario(dir.path(), amplitude, &format!("damping = {c}"), "");
    let r = shipcargo_coupled::run(&model, OMEGA, amplitude).unwrap();
    let s = &model.saddles[1];
    let asm = &model.vessel().unwrap().assembly;
    let entry = |a: &shipcargo_beam::SparseMatrix, i: usize, j: usize| {
        let mut v = 0.0;
        shipcargo_beam::assembly::for_each_entry(a, |r, col, x| {
            if r == i && col == j {
                v += x
            }
        });
        v
    };
    let (k_link, c_link) = (
        -entry(&asm.stiffness, s.cargo_w, s.hull_w),
        -entry(&asm.damping, s.cargo_w, s.hull_w),
    );
    let items = s.count as f64;
    assert!(
        (k_link - s.stiffness).abs() < 1e-9 * s.stiffness,
        "{k_link}"
    );
    assert!(
        (c_link - items * c).abs() < 1e-9 * c,
        "link damping {c_link}"
    );
    let el = &model.elements[s.element.unwrap()];
    let (n, h) = (model.static_load.len(), r.harmonics);
    let coef = &r.coefficients;
    // a DOF combination and its rate at phase tau
    let sample = |w: &dyn Fn(usize) -> f64, tau: f64| {
        let (mut q, mut v) = (0.0, 0.0);
        for i in (0..n).filter(|&i| w(i) != 0.0) {
            q += w(i) * coef[i];
            for k in 1..=h {
                let (sn, cs) = (k as f64 * tau).sin_cos();
                let (a, b) = (coef[(2 * k - 1) * n + i], coef[2 * k * n + i]);
                q += w(i) * (a * cs + b * sn);
                v += w(i) * k as f64 * OMEGA * (b * cs - a * sn);
            }
        }
        (q, v)
    };
    let terms = |i: usize| {
        s.terms
            .iter()
            .filter(|t| t.0 == i)
            .map(|t| t.1)
            .sum::<f64>()
    };
    let ns = 32 * (2 * h + 1);
    let (mut open_worst, mut closed_worst, mut scale, mut leak, mut dash) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64, f64::MIN);
    let mut open_samples = 0;
    for j in 0..ns {
        let tau = std::f64::consts::TAU * j as f64 / ns as f64;
        let (g, gdot) = sample(&terms, tau);
        let (ge, gedot) = sample(&|i| el.direction[i], tau);
        let transmitted =
            k_link * g + c_link * gdot - s.stiffness * s.gap - el.eval(ge, gedot).force;
        scale = scale.max((k_link * (g - s.gap)).abs());
        if g < s.gap {
            open_samples += 1;
            open_worst = open_worst.max(transmitted.abs());
            leak = leak.max(2e-3 * k_link * gdot.abs());
            dash = dash.max(0.0);
        } else {
            closed_worst = closed_worst.max((transmitted - s.force(g, gdot, false)).abs());
            dash = dash.max(c_link * gdot / items);
        }
    }
    println!(
        "S2 open over {open_samples} of {ns} samples: transmitted force while open {open_worst:.3e} N \
         (scale {scale:.3e} N; beta k of the link would transmit up to {leak:.3e} N); closed: vs reported \
         {closed_worst:.3e} N; dashpot share max {dash:.3e} N, reported {:.3e} N",
        r.saddles[1].damping_force_max
    );
    assert!(open_samples > ns / 20, "the saddle must open");
    assert!(open_worst <= 1e-9 * scale, "{open_worst}");
    assert!(closed_worst <= 1e-9 * scale, "{closed_worst}");
    // beta k of the link while open: 22 kN, 0.2 % of the scale, against the exact zero above
    assert!(
        leak > 1e-3 * scale,
        "the Rayleigh share would have been visible: {leak}"
    );
    assert!(
        (r.saddles[1].damping_force_max - dash).abs() <= 1e-9 * scale,
        "{dash}"
    );
}

/// Unilateral stoppers at both ends of the pile, on the deck 5 m above the hull's axis and against the
/// pile's end faces 4 m below its axis, the aft one wedged in by 0.5 mm: the pitch and the tilt of the
/// saddle reactions drive the pile axially, and each stopper lets go over part of the period.
#[test]
fn stoppers_by_harmonic_balance_and_newmark() {
    let (f, o) = against_newmark("", STOPPERS);
    println!(
        "VALIDATION|coupled|the box case with unilateral stoppers fore and aft (eccentric, one preloaded), both letting go|Newmark on the same equations, started on the HBM orbit|low-pass force extremes {f:.1e} of the range; open fractions {o:.3} apart|5e-3; 0.02|coupled/tests/newmark.rs::stoppers_by_harmonic_balance_and_newmark"
    );
}

/// Stoppers fore and aft. Rayleigh damping does not act on contact links, so the pile's rigid axial motion
/// on the stoppers is damped by an explicit axial dashpot between the pile and the deck (4e5 N s/m, about
/// what beta k of the two stopper links would give).
const STOPPERS: &str = r#"
[[damper]]
name = "axial damper"
beam = "pile"
at = 0.0
dof = "u"
damping = 4e5
to_beam = "hull"
to_at = 30.0

[[stopper]]
name = "aft"
cargo = "pile"
at = 0.0
stiffness = 2e8
gap = -5e-4
hull_z = 5.0
cargo_z = -4.0

[[stopper]]
name = "fore"
cargo = "pile"
at = 40.0
stiffness = 2e8
hull_z = 5.0
cargo_z = -4.0
"#;

/// Runs the box case by HBM and Newmark; returns the worst low-pass extreme difference (of the range)
/// and the worst open-fraction difference.
fn against_newmark(s2_extra: &str, tables: &str) -> (f64, f64) {
    let dir = tempfile::tempdir().unwrap();
    let amplitude = 2.5;
    let model = box_scenario(dir.path(), amplitude, s2_extra, tables);
    let r = shipcargo_coupled::run(&model, OMEGA, amplitude).unwrap();
    for s in r.saddles.iter().chain(&r.stoppers) {
        println!(
            "HBM {}: F {:.4} .. {:.4} MN, open {:.3}",
            s.name,
            s.force_min / 1e6,
            s.force_max / 1e6,
            s.open_fraction
        );
    }
    assert!(
        r.saddles[1].open_fraction > 0.05,
        "the middle saddle must open"
    );

    // The same equations in the time domain on the free DOFs (frozen A, B: constant M, D, K).
    let vessel = model.vessel().unwrap();
    let lin = &vessel.linear;
    let n = lin.n_dof();
    let free: Vec<usize> = (0..n).filter(|i| !vessel.fixed.contains(i)).collect();
    let local: Vec<Option<usize>> = (0..n).map(|i| free.iter().position(|&f| f == i)).collect();
    let (mv, dv) = lin.harmonic_mass_damping(1, OMEGA);
    let sys = dense_system(
        lin.pattern(),
        (&mv, &dv, lin.stiffness_values()),
        &free,
        &model.elements,
    );
    let wave = vessel.wave_load(OMEGA).unwrap();
    let load = HarmonicLoad {
        omega: OMEGA,
        mean: free.iter().map(|&i| model.static_load[i]).collect(),
        harmonics: vec![(
            1,
            free.iter().map(|&i| amplitude * wave.nodal[i].re).collect(),
            free.iter()
                .map(|&i| -amplitude * wave.nodal[i].im)
                .collect(),
        )],
    };
    // Start on the HBM orbit at t = 0.
    let h = r.harmonics;
    let c = &r.coefficients;
    let (q0, v0) = orbit_start(c, n, h, OMEGA, &free);
    let steps = 2048;
    let periods = 6;
    let dt = std::f64::consts::TAU / OMEGA / steps as f64;
    let mut hist: Vec<Vec<f64>> = Vec::new();
    let mut rates: Vec<Vec<f64>> = Vec::new();
    let mut step = 0;
    sys.integrate_states(&load, &q0, &v0, dt, periods * steps, &mut |_, q, v| {
        if step >= (periods - 1) * steps {
            hist.push(q.to_vec());
            rates.push(v.to_vec());
        }
        step += 1;
    })
    .unwrap();
    // Impacts ring the high modes (both solutions resolve them differently: H harmonics against the time
    // step), so the forces are compared low-pass, through their harmonics 0..=5, and the open fraction raw.
    let low = 5;
    let lowpass = |c: &[f64], s: &[f64]| -> (f64, f64) {
        let (mut hi, mut lo) = (f64::MIN, f64::MAX);
        for j in 0..1024 {
            let t = std::f64::consts::TAU * j as f64 / 1024.0;
            let v = c[0]
                + (1..=low)
                    .map(|k| c[k] * (k as f64 * t).cos() + s[k] * (k as f64 * t).sin())
                    .sum::<f64>();
            hi = hi.max(v);
            lo = lo.min(v);
        }
        (hi, lo)
    };
    // the same low-pass extremes of a series sampled over one period (its harmonics 0..=low first)
    let lowpass_of_samples = |f: &[f64]| -> (f64, f64) {
        let (mut c, mut sn) = (vec![f.iter().sum::<f64>() / steps as f64], vec![0.0]);
        for k in 1..=low {
            let (mut a, mut b) = (0.0, 0.0);
            for (j, v) in f.iter().enumerate() {
                let t = k as f64 * std::f64::consts::TAU * j as f64 / steps as f64;
                a += v * t.cos();
                b += v * t.sin();
            }
            c.push(2.0 * a / steps as f64);
            sn.push(2.0 * b / steps as f64);
        }
        lowpass(&c, &sn)
    };
    let (mut worst_force, mut worst_open) = (0.0f64, 0.0f64);
    let contacts = model.saddles.iter().chain(&model.stoppers);
    for (s, hbm) in contacts.zip(r.saddles.iter().chain(&r.stoppers)) {
        let at = |j: usize| {
            let (q, v) = (&hist[j], &rates[j]);
            (
                s.coordinate(|g| q[local[g].unwrap()]),
                s.coordinate(|g| v[local[g].unwrap()]),
            )
        };
        let f: Vec<f64> = (0..steps)
            .map(|j| {
                let (g, gdot) = at(j);
                s.force(g, gdot, false) / s.count as f64
            })
            .collect();
        let (nmax, nmin) = lowpass_of_samples(&f);
        let (hmax, hmin) = lowpass(&hbm.force_cos, &hbm.force_sin);
        let range = hmax - hmin;
        let (emax, emin) = ((nmax - hmax) / range, (nmin - hmin) / range);
        let open = f.iter().filter(|&&v| v <= 1e-9 * range).count() as f64 / f.len() as f64;
        println!(
            "{}: low-pass F Newmark {:.4} .. {:.4} MN, HBM {:.4} .. {:.4} MN ({emax:+.1e} / {emin:+.1e} of the range); \
             raw peak Newmark {:.4}, HBM {:.4} MN; open {open:.3} vs {:.3}",
            s.name,
            nmin / 1e6,
            nmax / 1e6,
            hmin / 1e6,
            hmax / 1e6,
            f.iter().cloned().fold(f64::MIN, f64::max) / 1e6,
            hbm.force_max / 1e6,
            hbm.open_fraction
        );
        assert!(
            emax.abs() < 5e-3 && emin.abs() < 5e-3,
            "{}: {emax} {emin}",
            s.name
        );
        assert!(
            (open - hbm.open_fraction).abs() < 0.02,
            "{}: open {open} vs {}",
            s.name,
            hbm.open_fraction
        );
        worst_force = worst_force.max(emax.abs()).max(emin.abs());
        worst_open = worst_open.max((open - hbm.open_fraction).abs());
    }
    // a saddle with its own node: its deflection (deck minus node) over the period, and the node's balance
    for (s, hbm) in model.saddles.iter().zip(&r.saddles) {
        let Some((deck, ks)) = s.support else {
            assert!(hbm.deflection_max.is_none());
            continue;
        };
        let (id, inode) = (local[deck].unwrap(), local[s.hull_w].unwrap());
        let d: Vec<f64> = hist[..steps].iter().map(|q| q[id] - q[inode]).collect();
        let (nmax, nmin) = lowpass_of_samples(&d);
        let (hmax, hmin) = lowpass(&hbm.deflection_cos, &hbm.deflection_sin);
        let range = hmax - hmin;
        let e = ((nmax - hmax) / range)
            .abs()
            .max(((nmin - hmin) / range).abs());
        println!(
            "{} deflection: low-pass Newmark {:.4} .. {:.4} mm, HBM {:.4} .. {:.4} mm ({e:.1e} of the range)",
            s.name,
            1e3 * nmin,
            1e3 * nmax,
            1e3 * hmin,
            1e3 * hmax
        );
        assert!(e < 5e-3, "deflection {e}");
        worst_force = worst_force.max(e);
        // mean balance of the node: support force = mean contact force + the saddle's weight (to the
        // aliasing of the AFT: the reported mean force is the fine-sampled law on the gap series, the
        // balance holds for the AFT's N samples)
        let weight = 2e4 * G;
        let lhs = ks * hbm.deflection_cos[0];
        let rhs = hbm.force_mean * s.count as f64 + weight;
        assert!(
            (lhs - rhs).abs() < 1e-5 * rhs,
            "node balance {lhs} vs {rhs}"
        );
        println!(
            "{} node balance: k d0 = {lhs:.6e} N, F0 + m g = {rhs:.6e} N",
            s.name
        );
    }
    (worst_force, worst_open)
}
