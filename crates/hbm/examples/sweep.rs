//! Run the continuation of a system TOML and print every point: cargo run --release -p shipcargo-hbm --example sweep -- FILE.toml
use shipcargo_hbm::*;
fn main() {
    let path = std::env::args().nth(1).expect("usage: sweep FILE.toml");
    let toml = std::fs::read_to_string(path).unwrap();
    let spec = SystemSpec::from_toml_str(&toml).unwrap();
    let t = std::time::Instant::now();
    let b = spec.run(&mut |_p| true).unwrap();
    println!(
        "points {} time {:?} term {:?} newton {}",
        b.points.len(),
        t.elapsed(),
        b.termination,
        b.total_newton_iterations
    );
    for p in b.points.iter().step_by(1) {
        println!(
            "{:.5} a {:?} peak {:?} it {} st {:?} tp {:.3}",
            p.omega, p.amplitude, p.peak, p.newton_iterations, p.stable, p.tangent_parameter
        );
    }
    println!("folds {:?}", b.folds);
    println!("changes {:?}", b.stability_changes);
    println!("note {:?}", b.stability_note);
}
