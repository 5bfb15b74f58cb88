//! Size limits: a problem whose harmonic balance would need more memory than the limit is refused before
//! anything is allocated, with the estimate and the limit in the message.
mod common;
use common::*;
use shipcargo_hbm::*;

#[test]
fn huge_harmonic_counts_and_sample_counts_are_refused() {
    let el = NonlinearElement {
        law: Law::Cubic { stiffness: 0.5 },
        direction: vec![1.0, 0.0],
        gap: 0.0,
    };
    let m = vec![vec![1.0, 0.0], vec![0.0, 1.0]];
    let d = vec![vec![0.1, 0.0], vec![0.0, 0.1]];
    let k = vec![vec![2.0, -1.0], vec![-1.0, 2.0]];
    let lin = std::sync::Arc::new(ConstantMdk::from_dense(&m, &d, &k).unwrap());
    let ex = Excitation {
        force: vec![(1, vec![c(1.0, 0.0), c(0.0, 0.0)])],
        ..Default::default()
    };
    let mut s = HbmSettings::new(200_000);
    s.samples = 400_003;
    s.formulation = Formulation::Full;
    let e = HbmProblem::new(lin.clone(), vec![el.clone()], &ex, s)
        .err()
        .expect("refused")
        .to_string();
    assert!(
        e.starts_with("hbm.harmonics: 200000 harmonics") && e.contains("GB; the limit is"),
        "{e}"
    );
    let mut s = HbmSettings::new(5);
    s.samples = 1 << 30;
    let e = HbmProblem::new(lin.clone(), vec![el.clone()], &ex, s)
        .err()
        .expect("refused")
        .to_string();
    assert!(e.starts_with("hbm.samples"), "{e}");
    // an ordinary problem is untouched
    HbmProblem::new(lin, vec![el], &ex, HbmSettings::new(15)).unwrap();
}
