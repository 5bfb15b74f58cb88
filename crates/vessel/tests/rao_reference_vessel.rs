//! A hull far stiffer than the reference vessel, with hydrostatics and radiation fitted to the database and
//! the two-moment wave load, must reproduce the database's rigid-body heave-pitch RAO; the thesis' single
//! pressure variants (heave- or pitch-matched) miss it (thesis figs. E.20/E.22).

mod common;
use common::*;
use shipcargo_vessel::{RaoPoint, Vessel};

fn omegas() -> Vec<f64> {
    (0..=26).map(|i| 0.2 + 0.05 * i as f64).collect()
}

/// Largest relative amplitude error and phase error (deg) over the points whose database amplitude is above
/// 5 % of its maximum, for heave and pitch.
fn misfit(p: &[RaoPoint]) -> [(f64, f64); 2] {
    let mut out = [(0.0f64, 0.0f64); 2];
    for (d, get) in [
        |r: &RaoPoint| (r.heave, r.database_heave),
        |r: &RaoPoint| (r.pitch, r.database_pitch),
    ]
    .iter()
    .enumerate()
    {
        let peak = p.iter().map(|r| get(r).1.norm()).fold(0.0, f64::max);
        for r in p {
            let (x, y) = get(r);
            if y.norm() > 0.05 * peak {
                out[d].0 = out[d].0.max((x.norm() / y.norm() - 1.0).abs());
                out[d].1 = out[d].1.max((x / y).arg().to_degrees().abs());
            }
        }
    }
    out
}

fn stiff_rao(excitation: &str) -> Vec<RaoPoint> {
    let dir = tempfile::tempdir().unwrap();
    let st = stiffened_stations(dir.path(), 1000.0);
    let s = reference_scenario(
        dir.path(),
        &st,
        &format!("radiation = \"fit\"\nhydrostatics = \"fit\"\nexcitation = \"{excitation}\""),
    );
    Vessel::from_path(&s).unwrap().rao(&omegas()).unwrap()
}

#[test]
fn stiff_hull_with_two_moment_load_reproduces_the_database_rao() {
    let p = stiff_rao("pressure-both");
    let [(ha, hp), (pa, pp)] = misfit(&p);
    println!(
        "pressure-both: heave {:.3} % {:.3} deg, pitch {:.3} % {:.3} deg",
        100.0 * ha,
        hp,
        100.0 * pa,
        pp
    );
    assert!(ha < 0.01 && hp < 1.0, "heave misses by {ha} / {hp} deg");
    assert!(pa < 0.01 && pp < 1.0, "pitch misses by {pa} / {pp} deg");
    println!(
        "VALIDATION|vessel|reference vessel hull 1000x stiffer, fitted radiation and hydrostatics, pressure-both load, heave and pitch RAO 0.2-1.5 rad/s|the database's rigid-body RAO|heave {:.2} % / {:.2} deg, pitch {:.2} % / {:.2} deg|1 % / 1 deg|vessel/tests/rao_reference_vessel.rs::stiff_hull_with_two_moment_load_reproduces_the_database_rao",
        100.0 * ha,
        hp,
        100.0 * pa,
        pp
    );
}

#[test]
fn single_moment_pressure_variants_miss_the_database_rao() {
    for (variant, matched) in [("pressure-heave", 0usize), ("pressure-pitch", 1)] {
        let p = stiff_rao(variant);
        let m = misfit(&p);
        println!(
            "{variant}: heave {:.1} % {:.1} deg, pitch {:.1} % {:.1} deg",
            100.0 * m[0].0,
            m[0].1,
            100.0 * m[1].0,
            m[1].1
        );
        // The unmatched moment is off by tens of percent somewhere in the band (the thesis' failure).
        let other = 1 - matched;
        assert!(m[other].0 > 0.1, "{variant}: {m:?}");
        println!(
            "VALIDATION|vessel|the same with the thesis' single-moment load {variant} (its fig. E.20/E.22)|the database's rigid-body RAO (must miss)|misses by {:.0} % in {}|> 10 %|vessel/tests/rao_reference_vessel.rs::single_moment_pressure_variants_miss_the_database_rao",
            100.0 * m[other].0,
            ["heave", "pitch"][other]
        );
    }
}

#[test]
fn what_is_left_is_the_databases_own_asymmetry() {
    // The database's A35 and A53 (B35, B53) differ by about 1 % (panel discretisation), a distributed model is
    // reciprocal by construction: the stiff hull equals the database's RAO with symmetrised pairs.
    let dir = tempfile::tempdir().unwrap();
    let st = stiffened_stations(dir.path(), 1000.0);
    let s = reference_scenario(
        dir.path(),
        &st,
        "radiation = \"fit\"\nhydrostatics = \"fit\"",
    );
    let v = Vessel::from_path(&s).unwrap();
    let m = v.rigid_mass_matrix();
    let db = &v.database;
    let mut worst: f64 = 0.0;
    for p in v.rao(&omegas()).unwrap() {
        let w = p.omega;
        let a = db.added_mass_at(w, Default::default()).unwrap();
        let b = db.damping_at(w, Default::default()).unwrap();
        let c = db.hydrostatic.unwrap();
        let x = db
            .excitation_at(w, std::f64::consts::PI, Default::default())
            .unwrap();
        let idx = [2usize, 4];
        let z = |r: usize, q: usize| {
            let (i, j) = (idx[r], idx[q]);
            let sym = |t: &[[f64; 6]; 6]| 0.5 * (t[i][j] + t[j][i]);
            num_complex::Complex64::new(-w * w * (m[r][q] + sym(&a)) + sym(&c), w * sym(&b))
        };
        let det = z(0, 0) * z(1, 1) - z(0, 1) * z(1, 0);
        let heave = (x[2] * z(1, 1) - z(0, 1) * x[4]) / det;
        let pitch = (z(0, 0) * x[4] - z(1, 0) * x[2]) / det;
        worst = worst
            .max((p.heave - heave).norm() / heave.norm().max(0.05))
            .max((p.pitch - pitch).norm() / pitch.norm().max(1e-3));
    }
    println!("stiff hull vs symmetrised database RAO: {worst:.2e}");
    assert!(worst < 1e-3, "{worst}");
    println!(
        "VALIDATION|vessel|stiff hull RAO vs the database's RAO with symmetrised (3,5)/(5,3) coefficients|database rigid-body equations, reciprocal|{worst:.1e}|1e-3|vessel/tests/rao_reference_vessel.rs::what_is_left_is_the_databases_own_asymmetry"
    );
}
