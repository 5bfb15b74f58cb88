//! Mesh convergence of the free-free base-case monopile (docs/beam.md table).
//! Run: `cargo run --release -p shipcargo-beam --example convergence`.
use shipcargo_beam::*;

fn main() {
    let props = BeamProperties::new(
        Material::from_poisson(205e9, 0.3, 7850.0),
        Section::Tube {
            diameter: 8.0,
            thickness: 0.08,
            shear_coefficient: None,
        },
    )
    .unwrap();
    let run = |h: f64| {
        let mut m = Model::new();
        m.add_beam(BeamSpec::uniform(
            "pile",
            74.0,
            h,
            Theory::Timoshenko,
            props,
        ));
        let sol = m.assemble().unwrap().modal(7).unwrap();
        sol.modes
            .iter()
            .filter(|m| !m.rigid)
            .map(|m| m.frequency_hz)
            .collect::<Vec<_>>()
    };
    let reference = run(0.125);
    println!("| element size [m] | elements | f1 [Hz] | f2 [Hz] | f3 [Hz] | f4 [Hz] | error f1 / f4 vs 0.125 m |");
    println!("|---|---|---|---|---|---|---|");
    for h in [18.5, 9.25, 4.625, 2.0, 1.0, 0.5, 0.25, 0.125] {
        let f = run(h);
        println!(
            "| {h} | {} | {:.4} | {:.4} | {:.4} | {:.4} | {:.1e} / {:.1e} |",
            (74.0f64 / h).ceil(),
            f[0],
            f[1],
            f[2],
            f[3],
            (f[0] - reference[0]) / reference[0],
            (f[3] - reference[3]) / reference[3]
        );
    }
    let eb =
        (props.ei() / props.mass_per_length()).sqrt() / (2.0 * std::f64::consts::PI * 74.0 * 74.0);
    println!(
        "Euler-Bernoulli analytic f1 = {:.4} Hz (4.7300^2 * sqrt(EI/mu) / (2 pi L^2))",
        4.730_040_744_862_704f64.powi(2) * eb
    );
}
