#![allow(clippy::needless_range_loop)]
//! The fixed-parameter corrector of `Corrector::Auto` (local parametrisation by the parameter where the
//! tangent is steep in it) against the pseudo-arclength plane corrector: the same branch (every point of
//! one lies on a quadratic interpolant of the other within the corrector tolerance), the same folds, and
//! on the NLvib unilateral example the same stability verdicts along the branch.
use shipcargo_hbm::*;
use std::sync::Arc;

/// NLvib example 01 (tests/nlvib/01_duffing_system.json): q'' + 0.05 q' + q + 0.1 q^3 = 0.18 cos(w t),
/// H 7, N 29; its resonance bends to w ~ 1.4 with two folds.
fn duffing() -> HbmProblem {
    let lin = ConstantMdk::from_dense(&[vec![1.0]], &[vec![0.05]], &[vec![1.0]]).unwrap();
    let mut s = HbmSettings::new(7);
    s.samples = 29;
    HbmProblem::new(
        Arc::new(lin),
        vec![NonlinearElement {
            law: Law::Cubic { stiffness: 0.1 },
            direction: vec![1.0],
            gap: 0.0,
        }],
        &Excitation {
            force: vec![(1, vec![Complex64::new(0.18, 0.0)])],
            ..Default::default()
        },
        s,
    )
    .unwrap()
}

fn run(p: &HbmProblem, corrector: Corrector, step: f64) -> Branch {
    let settings = ContinuationSettings {
        from: 0.5,
        to: 2.0,
        step,
        stability: false,
        corrector,
        ..Default::default()
    };
    let b = continue_branch(p, &settings, &mut |_| true).unwrap();
    assert!(b.complete(), "{:?}", b.termination);
    b
}

/// Point of branch `b` as (omega / scale, coefficients / scale).
fn state(p: &BranchPoint, ws: f64, xs: f64) -> Vec<f64> {
    std::iter::once(p.omega / ws)
        .chain(p.coefficients.iter().map(|v| v / xs))
        .collect()
}

/// Largest distance of the points of `a` from the curve through the points of `b` (quadratic
/// interpolation in chord length through the three points of `b` nearest each point of `a`), in scaled
/// units (omega by its largest value, coefficients by their largest magnitude).
fn distance(a: &Branch, b: &Branch) -> f64 {
    let ws = b.points.iter().fold(0.0f64, |m, p| m.max(p.omega));
    let xs = b
        .points
        .iter()
        .flat_map(|p| p.coefficients.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let bs: Vec<Vec<f64>> = b.points.iter().map(|p| state(p, ws, xs)).collect();
    let d2 = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(x, y)| (x - y) * (x - y)).sum::<f64>();
    let mut worst = 0.0f64;
    for pa in &a.points {
        let ya = state(pa, ws, xs);
        let j = (0..bs.len())
            .min_by(|&i, &k| d2(&bs[i], &ya).total_cmp(&d2(&bs[k], &ya)))
            .unwrap()
            .clamp(1, bs.len() - 2);
        let (p0, p1, p2) = (&bs[j - 1], &bs[j], &bs[j + 1]);
        let (s1, s2) = (d2(p0, p1).sqrt(), d2(p0, p1).sqrt() + d2(p1, p2).sqrt());
        // Lagrange quadratic through (0, p0), (s1, p1), (s2, p2)
        let at = |s: f64| -> Vec<f64> {
            let l0 = (s - s1) * (s - s2) / (s1 * s2);
            let l1 = s * (s - s2) / (s1 * (s1 - s2));
            let l2 = s * (s - s1) / (s2 * (s2 - s1));
            (0..p0.len())
                .map(|i| l0 * p0[i] + l1 * p1[i] + l2 * p2[i])
                .collect()
        };
        // golden section over the chord-length parameter
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut lo, mut hi) = (0.0, s2);
        for _ in 0..200 {
            let (t1, t2) = (hi - g * (hi - lo), lo + g * (hi - lo));
            if d2(&at(t1), &ya) < d2(&at(t2), &ya) {
                hi = t2
            } else {
                lo = t1
            }
        }
        worst = worst.max(d2(&at(0.5 * (lo + hi)), &ya).sqrt());
    }
    worst
}

#[test]
fn fixed_parameter_corrector_follows_the_plane_branch_through_both_folds() {
    let p = duffing();
    let plane = run(&p, Corrector::Plane, 0.01);
    let auto = run(&p, Corrector::Auto, 0.01);
    assert_eq!(plane.folds.len(), 2, "{:?}", plane.folds);
    assert_eq!(auto.folds.len(), 2, "{:?}", auto.folds);
    for (f, g) in plane.folds.iter().zip(&auto.folds) {
        // folds interpolated between points: agree to a fraction of the step
        assert!(
            (f.omega - g.omega).abs() < 2e-3,
            "{} vs {}",
            f.omega,
            g.omega
        );
    }
    let (d_ab, d_ba) = (distance(&auto, &plane), distance(&plane, &auto));
    println!(
        "points {} / {} ({} at fixed parameter), distance {d_ab:.2e} / {d_ba:.2e}",
        auto.points.len(),
        plane.points.len(),
        auto.fixed_parameter_steps
    );
    assert_eq!(plane.fixed_parameter_steps, 0);
    assert!(auto.fixed_parameter_steps * 3 > auto.points.len());
    assert!(d_ab < 1e-6 && d_ba < 1e-6, "{d_ab:.2e} {d_ba:.2e}");
}

/// The exact-penalty examples: NLvib's two-DOF unilateral example (data/examples/hbm-2dof-nlvib-unilateral.toml:
/// contact closure, two folds, stability changes of all three kinds) and the 2-DOF contact variant. `auto`
/// uses the fixed parameter only where no sample straddles the contact kink, but that changes the step
/// history leading into the contact region, and there the exact penalty makes the discretised branch
/// piecewise smooth: a run with step 5e-4 shows it zig-zagging by ~1e-4 in omega with stable points at the
/// turns, so the number of stability changes depends on the sampling (NLvib example: 16 with the plane
/// corrector, 14 with `auto`), and even the fine branch's own sampling there changes with round-off.
/// Checked instead against that fine branch (plane corrector): every point of either branch lies on it
/// (within 1e-3 of its polyline, scaled; measured ~1.5e-4: no jump to a coexisting branch), its verdict
/// is the fine branch's at the nearest point except next to the toggles (at most 10 % of the points;
/// measured 2-12 of 162-169 and 4-11 of 317-320), the `auto` branch at most 5 % of its points worse than
/// the plane one, and the folds agree.
fn against_fine_branch(file: &str) {
    let path = format!("{}/../../data/examples/{file}", env!("CARGO_MANIFEST_DIR"));
    let mut spec = SystemSpec::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let run = |spec: &SystemSpec| {
        let b = spec.run(&mut |_| true).unwrap();
        assert!(b.complete(), "{:?}", b.termination);
        b
    };
    let mut branches = Vec::new();
    for corrector in [Corrector::Plane, Corrector::Auto] {
        spec.continuation.as_mut().unwrap().corrector = corrector;
        let b = run(&spec);
        println!(
            "{file} {corrector:?}: {} points ({} at fixed parameter), {} Newton iterations, frequency data \
             {:.3} s, folds {:?}, {} changes",
            b.points.len(),
            b.fixed_parameter_steps,
            b.total_newton_iterations,
            b.timings.frequency_data_s,
            b.folds.iter().map(|f| f.omega).collect::<Vec<_>>(),
            b.stability_changes.len()
        );
        branches.push(b);
    }
    let c = spec.continuation.as_mut().unwrap();
    let step = c.step;
    c.corrector = Corrector::Plane;
    c.step = 5e-4;
    c.step_max = Some(1e-3);
    c.max_points = 30000;
    let fine = run(&spec);
    let (plane, auto) = (&branches[0], &branches[1]);
    assert!(auto.fixed_parameter_steps > 0);
    assert_eq!(plane.folds.len(), fine.folds.len());
    assert_eq!(auto.folds.len(), fine.folds.len());
    for ((f, g), h) in plane.folds.iter().zip(&auto.folds).zip(&fine.folds) {
        // linear interpolation of the tangent's zero between points ~0.005-0.04 apart: within 0.4 of the
        // initial step (NLvib example: lower fold plane 0.6561, auto 0.6552, fine 0.6539)
        println!("fold {} / {} / fine {}", f.omega, g.omega, h.omega);
        assert!((f.omega - h.omega).abs() < 0.4 * step && (g.omega - h.omega).abs() < 0.4 * step);
    }
    let ws = fine.points.iter().fold(0.0f64, |m, p| m.max(p.omega));
    let xs = fine
        .points
        .iter()
        .flat_map(|p| p.coefficients.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let fs: Vec<Vec<f64>> = fine.points.iter().map(|p| state(p, ws, xs)).collect();
    let mut differs = Vec::new();
    for b in [plane, auto] {
        let mut differ = 0;
        let mut worst = 0.0f64;
        for pa in &b.points {
            let ya = state(pa, ws, xs);
            let d2 = |u: &[f64]| {
                u.iter()
                    .zip(&ya)
                    .map(|(x, y)| (x - y) * (x - y))
                    .sum::<f64>()
            };
            let j = (0..fs.len())
                .min_by(|&i, &k| d2(&fs[i]).total_cmp(&d2(&fs[k])))
                .unwrap();
            // distance to the fine branch's polyline next to its nearest point
            let seg = |a: &[f64], b: &[f64]| {
                let ab: f64 = a.iter().zip(b).map(|(x, y)| (y - x) * (y - x)).sum();
                let t = if ab > 0.0 {
                    (a.iter()
                        .zip(b)
                        .zip(&ya)
                        .map(|((x, y), z)| (y - x) * (z - x))
                        .sum::<f64>()
                        / ab)
                        .clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let q: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect();
                d2(&q).sqrt()
            };
            let near = (j.saturating_sub(1)..(j + 1).min(fs.len() - 1))
                .map(|i| seg(&fs[i], &fs[i + 1]))
                .fold(d2(&fs[j]).sqrt(), f64::min);
            worst = worst.max(near);
            if pa.stable != fine.points[j].stable {
                differ += 1;
            }
        }
        println!(
            "{file} {:?}: {differ} of {} verdicts differ from the fine branch ({} points), largest distance \
             {worst:.2e}",
            b.continuation.corrector,
            b.points.len(),
            fine.points.len()
        );
        // fine points are ~1e-3 apart (scaled): a point of the same branch is within about half of that
        assert!(worst < 1e-3, "{worst:.2e}");
        assert!(
            differ * 10 <= b.points.len(),
            "{differ} of {}",
            b.points.len()
        );
        differs.push(differ);
    }
    // the auto branch is as consistent with the fine one as the plane branch, up to 5 % of the points
    assert!(
        differs[1] * 20 <= differs[0] * 20 + auto.points.len(),
        "{differs:?}"
    );
}

#[test]
fn nlvib_unilateral_example_keeps_folds_and_verdicts() {
    against_fine_branch("hbm-2dof-nlvib-unilateral.toml");
}

#[test]
fn contact_example_keeps_folds_and_verdicts() {
    against_fine_branch("hbm-2dof-unilateral-contact.toml");
}
