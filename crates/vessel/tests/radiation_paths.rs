//! The reference vessel with its three radiation paths (moments fitted to the database, Capytaine's strip
//! integrals as given, the strip shapes tilted to the database's moments): their pitch moments, wet modes
//! and midship wave bending moments side by side (figures quoted in docs/vessel.md).

mod common;
use common::*;
use shipcargo_vessel::{ModeKind, Vessel};

fn vessel(radiation: &str) -> Vessel {
    let dir = tempfile::tempdir().unwrap();
    let s = reference_scenario(
        dir.path(),
        &reference_dir().join("stations.csv"),
        &format!(
            "radiation = \"{radiation}\"\nsections = {:?}",
            reference_dir().join("sections.csv").display().to_string()
        ),
    );
    Vessel::from_path(&s).unwrap()
}

#[test]
fn strip_integrals_miss_the_three_dimensional_pitch_terms() {
    let v = vessel("sections");
    let t = v.sections.as_ref().unwrap();
    println!("omega  A55 strip/3-D  B55 strip/3-D");
    let mut worst: f64 = 0.0;
    for w in [0.3, 0.6, 1.0, 1.5] {
        let j = t.omega.iter().position(|x| (x - w).abs() < 1e-9).unwrap();
        let a = v.database.added_mass_at(w, Default::default()).unwrap();
        let b = v.database.damping_at(w, Default::default()).unwrap();
        let (ra, rb) = (
            t.a33[j].heave_moments().m55 / a[4][4],
            t.b33[j].heave_moments().m55 / b[4][4],
        );
        println!("{w:5.2}  {ra:8.3}  {rb:8.3}");
        // heave is the strip sum itself
        assert!((t.a33[j].heave_moments().m33 / a[2][2] - 1.0).abs() < 1e-6);
        worst = worst.max((ra - 1.0).abs());
    }
    assert!(
        worst > 0.05,
        "strip A55 differs from the 3-D A55 by more than 5 % somewhere"
    );
}

#[test]
fn wet_modes_and_midship_wave_moment_of_the_three_paths() {
    let omegas: Vec<f64> = (0..=26).map(|i| 0.2 + 0.05 * i as f64).collect();
    let mut peaks = vec![];
    for path in ["fit", "sections", "sections-matched"] {
        let v = vessel(path);
        let modes = v.modes(4, ModeKind::SelfConsistent).unwrap();
        let rao = v.rao(&omegas).unwrap();
        let (ip, peak) = rao
            .iter()
            .enumerate()
            .map(|(i, p)| (i, p.midship_moment.norm()))
            .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        let at06 = rao
            .iter()
            .find(|p| (p.omega - 0.6).abs() < 1e-9)
            .unwrap()
            .midship_moment
            .norm();
        println!(
            "{path:17} wet modes {:?} rad/s; midship |M| peak {:.3e} N m/m at {:.2} rad/s, at 0.6: {:.3e}",
            modes.iter().map(|m| (m.omega * 1e4).round() / 1e4).collect::<Vec<_>>(),
            peak,
            omegas[ip],
            at06
        );
        assert!(modes.iter().all(|m| m.converged));
        peaks.push(peak);
    }
    // The same heave-pitch loads and moments: the moment peaks agree to tens of percent, not to a factor.
    for p in &peaks[1..] {
        assert!((p / peaks[0] - 1.0).abs() < 0.5, "{peaks:?}");
    }
}
