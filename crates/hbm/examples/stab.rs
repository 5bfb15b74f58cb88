#![allow(clippy::needless_range_loop)]
use shipcargo_hbm::*;
fn main() {
    let toml = std::fs::read_to_string("data/examples/hbm-2dof-unilateral-contact.toml").unwrap();
    let spec = SystemSpec::from_toml_str(&toml).unwrap();
    let b = spec.run(&mut |_p| true).unwrap();
    for p in b.points.iter().filter(|p| p.omega > 0.94 && p.omega < 1.06) {
        let fl = p.floquet_exponents.as_ref().unwrap();
        let crit = fl.iter().cloned().fold(
            (f64::NEG_INFINITY, 0.0),
            |m, v| if v.0 > m.0 { v } else { m },
        );
        println!(
            "{:.5} a {:.4?} st {:?} crit {:?} tp {:.3} all {:?}",
            p.omega, p.amplitude, p.stable, crit, p.tangent_parameter, fl
        );
    }
}
