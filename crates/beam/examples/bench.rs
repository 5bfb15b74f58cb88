//! Benchmark: assembly, static solve and the first 10 modes of the base-case monopile on three saddles
//! for 100, 1 000 and 10 000 elements ("free": the same pile without saddles, three rigid modes;
//! "si14" = subspace iteration, 14 iterations). Run: `cargo run --release -p shipcargo-beam --example bench`.
use shipcargo_beam::*;
use std::time::Instant;

fn model(elements: usize, supported: bool) -> Model {
    let props = BeamProperties::new(
        Material::from_poisson(205e9, 0.3, 7850.0),
        Section::Tube {
            diameter: 8.0,
            thickness: 0.08,
            shear_coefficient: None,
        },
    )
    .unwrap();
    let l = 74.0;
    let mut m = Model::new();
    m.gravity(9.81);
    // Element size chosen so that the mesh has exactly `elements` elements with the saddles on nodes.
    m.add_beam(BeamSpec::uniform(
        "pile",
        l,
        l / elements as f64,
        Theory::Timoshenko,
        props,
    ));
    if supported {
        for (i, f) in [0.2, 0.5, 0.8].iter().enumerate() {
            m.add_ground_spring(
                format!("saddle-{}", i + 1),
                At::new("pile", f * l),
                Dof::W,
                1.1e9,
            );
        }
        m.add_ground_spring("stopper", At::new("pile", 0.5 * l), Dof::U, 1.1e9);
    }
    m
}

fn best<T>(reps: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut t_best = f64::INFINITY;
    let mut last = None;
    for _ in 0..reps {
        let t = Instant::now();
        let r = f();
        t_best = t_best.min(t.elapsed().as_secs_f64());
        last = Some(r);
    }
    (t_best, last.unwrap())
}

fn main() {
    println!(
        "{:>9} {:>7} {:>13} {:>13} {:>18} {:>18} {:>24}",
        "elements",
        "DOFs",
        "assembly [ms]",
        "static [ms]",
        "10 modes [ms]",
        "10 modes free [ms]",
        "asm / static [us/elem]"
    );
    for n in [100usize, 1_000, 10_000, 100_000] {
        let reps = if n >= 10_000 { 3 } else { 10 };
        if n > 10_000 {
            // Only assembly and static solve, to show their linear growth beyond the cache sizes.
            let m = model(n, true);
            let (t_asm, asm) = best(reps, || m.assemble().unwrap());
            let (t_static, _) = best(reps, || asm.solve_static().unwrap());
            println!(
                "{:>9} {:>7} {:>13.2} {:>13.2} {:>18} {:>18} {:>11.2} / {:>10.2}",
                n,
                asm.dofs.len(),
                1e3 * t_asm,
                1e3 * t_static,
                "-",
                "-",
                1e6 * t_asm / n as f64,
                1e6 * t_static / n as f64
            );
            continue;
        }
        let m = model(n, true);
        let (t_asm, asm) = best(reps, || m.assemble().unwrap());
        assert_eq!(asm.elements.len(), n);
        let (t_static, _) = best(reps, || asm.solve_static().unwrap());
        let (t_modal, sol) = best(reps.min(3), || asm.modal(10).unwrap());
        let free = model(n, false).assemble().unwrap();
        let (t_free, sol_free) = best(reps.min(3), || free.modal(10).unwrap());
        println!(
            "{:>9} {:>7} {:>13.2} {:>13.2} {:>12.1} ({:>4}) {:>12.1} ({:>4}) {:>11.2} / {:>10.2}",
            n,
            asm.dofs.len(),
            1e3 * t_asm,
            1e3 * t_static,
            1e3 * t_modal,
            method(&sol.method),
            1e3 * t_free,
            method(&sol_free.method),
            1e6 * t_asm / n as f64,
            1e6 * t_static / n as f64
        );
    }
}

fn method(m: &EigenMethod) -> String {
    match m {
        EigenMethod::Dense => "dense".into(),
        EigenMethod::SubspaceIteration { iterations, .. } => format!("si{iterations}"),
    }
}
