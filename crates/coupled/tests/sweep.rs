//! Sweeps: continuation points against independent single-sea-state solves (two-way base case, frequency
//! and amplitude), the linear variant against the nonlinear sweep while every contact stays closed, and a
//! one-way vibro-impact resonance with a fold whose unstable orbits Newmark leaves while it keeps the
//! stable ones.

use newmark_fixture::{dense_system, orbit_start};
use num_complex::Complex64 as C64;
use pile::pile_group;
use shipcargo_coupled::scenario::SweepParameter;
use shipcargo_coupled::{CoupledModel, ModelSystem, RunResult, SweepSettings};
use shipcargo_hbm::newmark::HarmonicLoad;
use shipcargo_hbm::LinearPart;
use std::path::Path;

#[path = "fixtures/newmark.rs"]
mod newmark_fixture;
#[path = "fixtures/pile.rs"]
mod pile;

fn base_case(linear: bool) -> CoupledModel {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenarios/base-case.toml");
    CoupledModel::from_path_with(&p, None, linear.then_some(true)).unwrap()
}

fn settings(parameter: SweepParameter, from: f64, to: f64, step: f64) -> SweepSettings {
    SweepSettings {
        parameter,
        from,
        to,
        step,
        step_max: None,
        max_points: None,
        omega: 0.6,
        amplitude: 3.0,
        stability: false,
    }
}

/// Largest relative difference of the saddle and cargo summaries of two runs.
fn difference(a: &RunResult, b: &RunResult) -> f64 {
    let mut d = 0.0f64;
    for (x, y) in a.saddles.iter().zip(&b.saddles) {
        let scale = x.force_max.abs().max(1.0);
        for (u, v) in [
            (x.force_max, y.force_max),
            (x.force_min, y.force_min),
            (x.force_mean, y.force_mean),
        ] {
            d = d.max((u - v).abs() / scale);
        }
        d = d.max((x.open_fraction - y.open_fraction).abs());
    }
    for (x, y) in a.cargo.iter().zip(&b.cargo) {
        d = d.max((x.max_abs_moment - y.max_abs_moment).abs() / x.max_abs_moment);
    }
    d
}

#[test]
fn frequency_sweep_points_solve_their_own_sea_state() {
    let m = base_case(false);
    // 4.5 m waves lift the cargo off the middle saddle around the hull's largest bending
    let mut st = settings(SweepParameter::Omega, 0.4, 1.0, 0.02);
    st.amplitude = 4.5;
    let s = shipcargo_coupled::sweep(&m, &st, &mut |_| true).unwrap();
    assert!(s.complete(), "{:?}", s.termination);
    assert!(s.points.len() > 10);
    let lift = s
        .points
        .iter()
        .filter(|p| p.saddles[1].open_fraction > 0.0)
        .count();
    println!(
        "{} points, {lift} with lift-off at the middle saddle",
        s.points.len()
    );
    assert!(lift > 0);
    let most_open = (0..s.points.len())
        .max_by(|&a, &b| {
            s.points[a].saddles[1]
                .open_fraction
                .total_cmp(&s.points[b].saddles[1].open_fraction)
        })
        .unwrap();
    let mut worst = 0.0f64;
    for i in [1, s.points.len() / 3, most_open, s.points.len() - 1] {
        let p = &s.points[i];
        let single = shipcargo_coupled::run(&m, p.omega, p.amplitude).unwrap();
        let d = difference(p, &single);
        println!(
            "omega {:.4}: F2 {:.4}..{:.4} MN, open {:.3}; vs single run {d:.2e}",
            p.omega,
            p.saddles[1].force_min / 1e6,
            p.saddles[1].force_max / 1e6,
            p.saddles[1].open_fraction
        );
        worst = worst.max(d);
    }
    assert!(worst < 1e-6, "sweep points vs single runs: {worst}");
    println!(
        "VALIDATION|coupled|two-way base case swept 0.4-1.0 rad/s at 4.5 m ({} points, {lift} with the middle saddle open), the wave load evaluated along the branch|single runs at the points' frequencies (fixed excitation, independent Newton)|{worst:.1e}|1e-6|coupled/tests/sweep.rs::frequency_sweep_points_solve_their_own_sea_state",
        s.points.len()
    );
}

#[test]
fn amplitude_sweep_ends_on_the_single_run_and_starts_static() {
    let m = base_case(false);
    let s = shipcargo_coupled::sweep(
        &m,
        &settings(SweepParameter::Amplitude, 0.0, 3.0, 0.25),
        &mut |_| true,
    )
    .unwrap();
    assert!(s.complete(), "{:?}", s.termination);
    let first = &s.points[0];
    assert_eq!(first.amplitude, 0.0);
    for (sd, (_, f0)) in first.saddles.iter().zip(&first.static_saddles) {
        assert!(
            (sd.force_max - f0).abs() < 1e-6 * f0.abs(),
            "{} at zero waves: {} vs static {f0}",
            sd.name,
            sd.force_max
        );
    }
    let last = s.points.last().unwrap();
    assert!((last.amplitude - 3.0).abs() < 1e-12);
    let single = shipcargo_coupled::run(&m, 0.6, 3.0).unwrap();
    let d = difference(last, &single);
    println!(
        "amplitude 3 m: sweep end vs single run {d:.2e}; {} points",
        s.points.len()
    );
    assert!(d < 1e-6);
    // forces grow with the waves: the largest middle-saddle force rises monotonically
    for w in s.points.windows(2) {
        assert!(w[1].saddles[1].force_max >= w[0].saddles[1].force_max - 1.0);
    }
}

#[test]
fn linear_sweep_equals_the_nonlinear_one_while_contacts_stay_closed() {
    // 0.5 m waves: every saddle stays in compression over the sweep
    let mut st = settings(SweepParameter::Omega, 0.3, 1.2, 0.05);
    st.amplitude = 0.5;
    let nl = shipcargo_coupled::sweep(&base_case(false), &st, &mut |_| true).unwrap();
    let lin = shipcargo_coupled::sweep(&base_case(true), &st, &mut |_| true).unwrap();
    assert!(nl.complete() && lin.complete());
    assert!(nl
        .points
        .iter()
        .all(|p| p.saddles.iter().all(|s| s.open_fraction == 0.0)));
    // the linear variant solves on the grid from..to; compare at its points with single nonlinear runs
    let m = base_case(false);
    let mut worst = 0.0f64;
    for p in lin.points.iter().step_by(6) {
        let single = shipcargo_coupled::run(&m, p.omega, p.amplitude).unwrap();
        worst = worst.max(difference(p, &single));
    }
    println!("linear sweep vs nonlinear runs, contacts closed: {worst:.2e}");
    assert!(worst < 1e-7);
    assert_eq!(lin.points.len(), 19);
    assert!((lin.points.last().unwrap().omega - 1.2).abs() < 1e-12);
}

/// The pile group on one-way bases heaving 2 mm in phase, every saddle with a dashpot: a vibro-impact
/// resonance.
fn pile() -> String {
    let deck: String = ["S1", "S2", "S3"]
        .iter()
        .map(|s| format!("[[deck_motion]]\nsaddle = \"{s}\"\ncos = 0.002\n"))
        .collect();
    format!(
        "mode = \"one-way\"\ngravity = 9.81\nrayleigh = {{ alpha = 0.0, beta = 1e-4 }}\n{}\n{deck}\n[analysis]\nharmonics = 8\n",
        pile_group(4.0, true, "damping = 2e6")
    )
}

/// Newmark on the one-way cargo model: the imposed deck DOFs become free DOFs on stiff penalty springs
/// driven by k_p w_deck(t) (plus a small mass so that M is regular), an independent way of imposing the base
/// motion. Returns the saddle coordinates' largest distance from the HBM orbit per period, relative to the
/// orbit's range.
fn newmark_departure(m: &CoupledModel, r: &RunResult, periods: usize) -> Vec<f64> {
    let ModelSystem::OneWay(o) = &m.system else {
        panic!("one-way")
    };
    let lin = &o.linear;
    let n = lin.n_dof();
    let omega = r.omega;
    let bases: Vec<usize> = o.bases.iter().map(|b| b.w).collect();
    let keep: Vec<usize> = (0..n)
        .filter(|i| !o.imposed.contains(i) || bases.contains(i))
        .collect();
    let local: Vec<Option<usize>> = (0..n).map(|i| keep.iter().position(|&f| f == i)).collect();
    let nf = keep.len();
    let (mv, dv) = lin.mass_damping_at(1, omega).unwrap();
    let mut z0 = vec![C64::new(0.0, 0.0); lin.pattern().row_idx().len()];
    lin.values(0, omega, &mut z0);
    let kv: Vec<f64> = z0.iter().map(|z| z.re).collect();
    let mut sys = dense_system(lin.pattern(), (&mv, &dv, &kv), &keep, &m.elements);
    let k_penalty = 1e16;
    let m_small = 1e3;
    let h = r.harmonics;
    let c = &r.coefficients;
    let mut mean: Vec<f64> = keep.iter().map(|&i| m.static_load[i]).collect();
    let mut cos1 = vec![0.0; nf];
    let mut sin1 = vec![0.0; nf];
    for &b in &bases {
        let l = local[b].unwrap();
        sys.stiffness[(l, l)] += k_penalty;
        sys.mass[(l, l)] += m_small;
        // w(t) = W0 + Wc cos + Ws sin (the deck motion is harmonic 0 and 1 only)
        mean[l] += k_penalty * c[b];
        let dyn_k = k_penalty - m_small * omega * omega;
        cos1[l] += dyn_k * c[n + b];
        sin1[l] += dyn_k * c[2 * n + b];
    }
    let load = HarmonicLoad {
        omega,
        mean,
        harmonics: vec![(1, cos1, sin1)],
    };
    let at = |i: usize, t: f64| -> f64 {
        c[i] + (1..=h)
            .map(|k| {
                let a = k as f64 * omega * t;
                c[(2 * k - 1) * n + i] * a.cos() + c[2 * k * n + i] * a.sin()
            })
            .sum::<f64>()
    };
    let (q0, v0) = orbit_start(c, n, h, omega, &keep);
    let steps = 512;
    let dt = std::f64::consts::TAU / omega / steps as f64;
    let coords: Vec<(usize, usize)> = m.saddles.iter().map(|s| (s.cargo_w, s.hull_w)).collect();
    let gap = |q: &dyn Fn(usize) -> f64| -> Vec<f64> {
        coords.iter().map(|&(a, b)| q(a) - q(b)).collect()
    };
    let mut range = 0.0f64;
    for j in 0..steps {
        let t = j as f64 * dt;
        for g in gap(&|i| at(i, t)) {
            range = range.max(g.abs());
        }
    }
    let mut worst = vec![0.0f64; periods];
    let mut step = 0usize;
    sys.integrate(&load, &q0, &v0, dt, periods * steps, &mut |t, q| {
        let p = (step / steps).min(periods - 1);
        let nm = gap(&|i| q[local[i].unwrap()]);
        let hb = gap(&|i| at(i, t));
        for (a, b) in nm.iter().zip(&hb) {
            worst[p] = worst[p].max((a - b).abs() / range);
        }
        step += 1;
    })
    .unwrap();
    worst
}

#[test]
fn unstable_orbits_past_the_fold_are_left_by_newmark_and_stable_ones_kept() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("pile.toml");
    std::fs::write(&path, pile()).unwrap();
    let m = CoupledModel::from_path(&path).unwrap();
    let mut st = settings(SweepParameter::Omega, 38.0, 46.0, 0.25);
    st.amplitude = 1.0;
    st.stability = true;
    st.max_points = Some(60);
    let s = shipcargo_coupled::sweep(&m, &st, &mut |_| true).unwrap();
    // lift-off makes the resonance soften: the branch turns back at a fold
    assert_eq!(s.folds.len(), 1, "{:?}", s.folds);
    let fold = &s.folds[0];
    println!(
        "fold at {:.4} rad/s after {} points",
        fold.omega, fold.index
    );
    assert!(fold.omega > 40.0 && fold.omega < 43.0);
    // past the fold the branch (turning back to lower frequencies) is unstable
    let after: Vec<&RunResult> = s.points[fold.index + 3..].iter().collect();
    assert!(!after.is_empty() && after.iter().all(|p| p.stable == Some(false)));
    assert!(s.points[0].stable == Some(true));

    // the stable orbit at the start of the sweep: Newmark stays on it
    let stable = shipcargo_coupled::run(&m, s.points[0].omega, 1.0).unwrap();
    let kept = newmark_departure(&m, &stable, 8);
    println!(
        "stable orbit at {:.3} rad/s: departure per period {kept:.3?}",
        stable.omega
    );
    assert!(kept.iter().all(|&d| d < 0.05), "{kept:?}");

    // the most unstable orbit past the fold, started from the sweep's own point: the departure grows
    // like exp(Re(mu) t)
    let u = after
        .iter()
        .max_by(|a, b| {
            a.critical_exponent
                .unwrap()
                .0
                .total_cmp(&b.critical_exponent.unwrap().0)
        })
        .unwrap();
    let (re, _) = u.critical_exponent.unwrap();
    let periods = 12;
    let left = newmark_departure(&m, u, periods);
    let per_period = (re * std::f64::consts::TAU / u.omega).exp();
    println!(
        "unstable orbit at {:.3} rad/s (Re mu = {re:.3} 1/s, x{per_period:.2} per period): departure {left:.3?}",
        u.omega,
    );
    assert!(left.last().unwrap() > &0.05, "{left:?}");
    // the growth per period while the departure is small (periods 4..10) against Hill's exponent
    let measured = (left[9] / left[3]).powf(1.0 / 6.0);
    println!("growth per period: Newmark {measured:.3}, Hill {per_period:.3}");
    assert!((measured / per_period - 1.0).abs() < 0.1);
    println!(
        "VALIDATION|coupled|one-way pile on heaving saddle bases: lift-off softens the resonance, fold at {:.2} rad/s; the orbit past it started in Newmark (penalty springs impose the deck)|Hill's leading Floquet multiplier per period; the stable orbit kept|growth {measured:.3} vs {per_period:.3} per period; stable orbit kept to {:.0e}|10 %; 5e-2|coupled/tests/sweep.rs::unstable_orbits_past_the_fold_are_left_by_newmark_and_stable_ones_kept",
        fold.omega,
        kept.iter().cloned().fold(0.0, f64::max)
    );
    assert!(left.last().unwrap() > &(10.0 * kept.last().unwrap()));
}

#[test]
fn reduced_hill_matches_dense_hill_on_the_one_way_model() {
    use shipcargo_hbm::{stability, Formulation, ReducedModel, ReductionSettings};
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("pile.toml");
    std::fs::write(&path, pile()).unwrap();
    let m = CoupledModel::from_path(&path).unwrap();
    // all saddles closed (stable), an orbit with the outer saddles lifting off (unstable), and a quasi-static
    // one far below the pile's modes (no copy of an exponent in the strip |Im| <= w/2: the reduced method
    // falls back to all eigenvalues of its small pencil)
    for (omega, expect_stable) in [(38.0, true), (40.834, false), (1.5, true)] {
        let r = shipcargo_coupled::run(&m, omega, 1.0).unwrap();
        let p = shipcargo_coupled::problem(&m, omega, 1.0).unwrap();
        let x = p.unknowns_from_coefficients(&r.coefficients);
        let full = p.with_formulation(Formulation::Full).unwrap();
        let mut fd = p.frequency_data(omega).unwrap();
        let q = p.to_full_unknowns(&fd, &x, 1.0);
        let dense = stability::hill(&full, &mut fd, &q, 1.0).unwrap();
        let red = ReducedModel::new(&p, omega, omega, &ReductionSettings::default()).unwrap();
        let fast = red.stability(&p, omega, &x, 1.0).unwrap();
        println!(
            "omega {omega}: open {:?}; dense Hill {:?}, reduced {:?} (basis {})",
            r.saddles
                .iter()
                .map(|s| s.open_fraction)
                .collect::<Vec<_>>(),
            dense.critical,
            fast.critical,
            red.info().size
        );
        assert_eq!(dense.stable, expect_stable);
        assert_eq!(fast.stable, dense.stable);
        assert!(!fast.exponents.is_empty());
        assert_eq!(r.stable, None);
        let (a, b) = (dense.critical.0, fast.critical.0);
        if omega > 10.0 {
            assert!((a - b).abs() < 1e-3 * a.abs(), "{a} vs {b}");
        } else {
            // quasi-static: both select the 2n exponents of smallest |Im| (n the DOFs, resp. the basis
            // size), which are copies of different families for the two sizes; the verdict agrees and every
            // selected exponent is damped
            assert!(fast.exponents.iter().all(|e| e.0 < 0.0) && a < 0.0);
        }
    }
}
