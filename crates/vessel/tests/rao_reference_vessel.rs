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
    }
}
