#![allow(clippy::needless_range_loop)]
//! Verification against NLvib (Krack & Gross): the Duffing oscillator (example 01) and the two-DOF chain
//! with cubic springs (example 02), same H and N as NLvib. References in tests/nlvib/ (the project's copy of
//! the NLvib reference runs): refined peaks (peaks.json) and every continuation point re-converged
//! to |R| ~ 1e-13 (*_hb_polished.csv).
use shipcargo_hbm::*;
use std::sync::Arc;

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/nlvib/");

fn json(name: &str) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(format!("{DIR}{name}")).unwrap()).unwrap()
}

fn mat(v: &serde_json::Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

fn problem(sys: &serde_json::Value, formulation: Formulation) -> HbmProblem {
    let lin = ConstantMdk::from_dense(&mat(&sys["M"]), &mat(&sys["D"]), &mat(&sys["K"])).unwrap();
    let elements = sys["nonlinear_elements"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            assert_eq!(e["type"], "cubicSpring");
            NonlinearElement {
                law: Law::Cubic {
                    stiffness: e["stiffness"].as_f64().unwrap(),
                },
                direction: e["force_direction"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect(),
                gap: 0.0,
            }
        })
        .collect();
    let fex: Vec<Complex64> = sys["Fex1"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| Complex64::new(x.as_f64().unwrap(), 0.0))
        .collect();
    let mut s = HbmSettings::new(sys["H"].as_u64().unwrap() as usize);
    s.samples = sys["N"].as_u64().unwrap() as usize;
    s.formulation = formulation;
    HbmProblem::new(
        Arc::new(lin),
        elements,
        &Excitation {
            force: vec![(1, fex)],
            ..Default::default()
        },
        s,
    )
    .unwrap()
}

fn polished(name: &str) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(format!("{DIR}{name}")).unwrap();
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split(',').map(|x| x.trim().parse().unwrap()).collect())
        .collect()
}

fn settings(sys: &serde_json::Value) -> ContinuationSettings {
    let c = &sys["continuation"];
    ContinuationSettings {
        from: c["lam_s"].as_f64().unwrap(),
        to: c["lam_e"].as_f64().unwrap(),
        step: c["ds"].as_f64().unwrap(),
        ..Default::default()
    }
}

fn a1(n: usize, dof: usize) -> impl Fn(&[f64]) -> f64 {
    move |c: &[f64]| c[n + dof].hypot(c[2 * n + dof])
}

type Measure = Box<dyn Fn(&[f64]) -> f64>;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Every NLvib point (polished) is a solution of our residual: re-solving from it moves it by < 1e-9.
fn check_polished_points(p: &HbmProblem, rows: &[Vec<f64>]) {
    let n = p.n_dof();
    let mut worst: f64 = 0.0;
    for row in rows {
        let (om, coef) = (row[0], &row[1..]);
        let x0 = p.unknowns_from_coefficients(coef);
        let sol = p.solve(om, 1.0, Some(&x0)).unwrap();
        let amax = coef.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (a, b) in sol.coefficients.iter().zip(coef.iter()) {
            worst = worst.max((a - b).abs() / amax);
        }
        assert!(
            sol.newton.iterations <= 3,
            "Om {om}: {} iterations",
            sol.newton.iterations
        );
        assert_eq!(sol.coefficients.len(), n * (2 * p.harmonics() + 1));
    }
    assert!(
        worst < 1e-9,
        "largest relative change of a polished NLvib point: {worst}"
    );
}

#[test]
fn duffing_peak_and_folds_match_nlvib() {
    let sys = json("01_duffing_system.json");
    let peaks = json("peaks.json");
    let p = problem(&sys, Formulation::Condensed);
    let branch = continue_branch(&p, &settings(&sys), &mut |_| true).unwrap();
    assert!(branch.complete(), "{:?}", branch.termination);
    let peak = refine_maximum(&p, &branch, &a1(1, 0)).unwrap();
    let r = &peaks["01_duffing"]["refined_peak"];
    let (ra, rw) = (r["amplitude"].as_f64().unwrap(), r["Om"].as_f64().unwrap());
    println!(
        "Duffing peak: {} at {} (NLvib {ra} at {rw})",
        peak.value, peak.omega
    );
    assert!(rel(peak.value, ra) < 1e-3 && rel(peak.omega, rw) < 1e-3);
    println!(
        "VALIDATION|hbm|Duffing oscillator (NLvib example 1): refined peak amplitude and frequency, {} folds|NLvib (MATLAB) run of the same system|{:.1e} / {:.1e}|1e-3|hbm/tests/nlvib.rs::duffing_peak_and_folds_match_nlvib",
        branch.folds.len(),
        rel(peak.value, ra),
        rel(peak.omega, rw)
    );
    // hardening Duffing: two turning points, the upper one right at the peak, and stability changes there
    assert_eq!(branch.folds.len(), 2, "{:?}", branch.folds);
    assert!(rel(branch.folds[0].omega, rw) < 1e-2);
    assert!(branch.folds[1].omega < branch.folds[0].omega);
    assert_eq!(branch.stability_changes.len(), 2);
    assert!(branch
        .stability_changes
        .iter()
        .all(|s| s.kind == Bifurcation::Fold));
    check_polished_points(&p, &polished("01_duffing_hb_polished.csv"));
}

#[test]
fn two_dof_cubic_peaks_match_nlvib() {
    let sys = json("02_2dof_cubic_system.json");
    let peaks = &json("peaks.json")["02_2dof_cubic"];
    for formulation in [Formulation::Condensed, Formulation::Full] {
        let p = problem(&sys, formulation);
        let mut s = settings(&sys);
        s.stability = formulation == Formulation::Condensed;
        let branch = continue_branch(&p, &s, &mut |_| true).unwrap();
        assert!(branch.complete(), "{:?}", branch.termination);
        let rms = |c: &[f64]| {
            (0..c.len() / 2)
                .map(|b| c[2 * b] * c[2 * b])
                .sum::<f64>()
                .sqrt()
                / 2f64.sqrt()
        };
        let cases: [(&str, Measure); 3] = [
            ("a_fund_dof1", Box::new(a1(2, 0))),
            ("a_fund_dof2", Box::new(a1(2, 1))),
            ("a_rms_nlvib", Box::new(rms)),
        ];
        for (name, m) in cases.iter() {
            let peak = refine_maximum(&p, &branch, m.as_ref()).unwrap();
            let r = &peaks[*name]["refined_peak"];
            let (ra, rw) = (r["amplitude"].as_f64().unwrap(), r["Om"].as_f64().unwrap());
            println!(
                "{formulation:?} {name}: {} at {} (NLvib {ra} at {rw})",
                peak.value, peak.omega
            );
            assert!(rel(peak.value, ra) < 1e-3, "{name} amplitude");
            assert!(rel(peak.omega, rw) < 1e-3, "{name} frequency");
            if *name == "a_fund_dof1" {
                println!(
                    "VALIDATION|hbm|2-DOF cubic oscillator (NLvib example 2), {formulation:?} formulation: peak of DOF 1|NLvib|{:.1e} / {:.1e}|1e-3|hbm/tests/nlvib.rs::two_dof_cubic_peaks_match_nlvib",
                    rel(peak.value, ra),
                    rel(peak.omega, rw)
                );
            }
        }
        assert!(branch.folds.len() >= 2, "{:?}", branch.folds);
        check_polished_points(&p, &polished("02_2dof_cubic_hb_polished.csv"));
    }
}
