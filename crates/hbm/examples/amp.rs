#![allow(clippy::needless_range_loop)]
use shipcargo_hbm::*;
fn main() {
    let toml = std::fs::read_to_string("data/examples/hbm-2dof-unilateral-contact.toml").unwrap();
    let spec = SystemSpec::from_toml_str(&toml).unwrap();
    let p = spec.build().unwrap();
    let s = ContinuationSettings {
        parameter: Parameter::Amplitude,
        from: 1e-3,
        to: 1.0,
        step: 0.02,
        omega: Some(1.04),
        stability: false,
        ..Default::default()
    };
    let b = continue_branch(&p, &s, &mut |_| true).unwrap();
    println!("{:?} {}", b.termination, b.points.len());
    for q in b.points.iter().rev().take(8) {
        println!(
            "{} {:?} {:?} {}",
            q.lambda, q.amplitude, q.peak, q.newton_iterations
        );
    }
}
