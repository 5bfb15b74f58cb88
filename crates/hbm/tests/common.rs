#![allow(clippy::needless_range_loop)]
#![allow(dead_code)]
use shipcargo_hbm::*;
use std::sync::Arc;

pub fn chain2(
    elements: Vec<NonlinearElement>,
    h: usize,
    n: usize,
    formulation: Formulation,
    force: Vec<(usize, Vec<Complex64>)>,
) -> HbmProblem {
    let m = vec![vec![1.0, 0.0], vec![0.0, 1.0]];
    let d = vec![vec![0.06, -0.03], vec![-0.03, 0.06]];
    let k = vec![vec![2.0, -1.0], vec![-1.0, 2.0]];
    let lin = ConstantMdk::from_dense(&m, &d, &k).unwrap();
    let mut s = HbmSettings::new(h);
    s.samples = n;
    s.formulation = formulation;
    HbmProblem::new(
        Arc::new(lin),
        elements,
        &Excitation {
            force,
            ..Default::default()
        },
        s,
    )
    .unwrap()
}

pub fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}
