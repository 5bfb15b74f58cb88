//! The hull's surge released (`[vessel] surge = "free"`): a very stiff hull reproduces the database's
//! rigid-body surge-heave-pitch RAO of the hydro crate's own solver; the surge terms' rigid-body projection
//! is the database's; the deck's axial kinematics; the static problem; bad input.

mod common;
use common::*;
use num_complex::Complex64 as C64;
use shipcargo_hbm::linear::LinearSolver;
use shipcargo_hbm::LinearPart;
use shipcargo_hydro::rao::{rigid_body_rao, MassProperties};
use shipcargo_vessel::{Vessel, VesselError};

fn stiff(keys: &str) -> Vessel {
    let dir = tempfile::tempdir().unwrap();
    let st = stiffened_stations_axially(dir.path(), 1000.0);
    let s = reference_scenario(dir.path(), &st, keys);
    Vessel::from_path(&s).unwrap()
}

fn reference(keys: &str) -> std::result::Result<Vessel, VesselError> {
    let dir = tempfile::tempdir().unwrap();
    let s = reference_scenario(dir.path(), &reference_dir().join("stations.csv"), keys);
    Vessel::from_path(&s)
}

/// r_a^T A r_b over the pattern values of the linear part.
fn project(v: &Vessel, vals: &[f64], ra: &[f64], rb: &[f64]) -> f64 {
    let p = v.linear.pattern();
    let (cols, rows) = (p.col_ptr(), p.row_idx());
    let mut s = 0.0;
    for j in 0..p.ncols() {
        for q in cols[j]..cols[j + 1] {
            s += ra[rows[q]] * vals[q] * rb[j];
        }
    }
    s
}

/// Largest relative amplitude error and phase error (deg) over the frequencies where the reference's
/// amplitude is above 5 % of its maximum, for surge, heave and pitch.
fn misfit(ours: &[[C64; 3]], theirs: &[[C64; 3]]) -> [(f64, f64); 3] {
    let mut out = [(0.0f64, 0.0f64); 3];
    for d in 0..3 {
        let peak = theirs.iter().map(|r| r[d].norm()).fold(0.0, f64::max);
        for (x, y) in ours.iter().zip(theirs) {
            let (x, y) = (x[d], y[d]);
            if y.norm() > 0.05 * peak {
                out[d].0 = out[d].0.max((x.norm() / y.norm() - 1.0).abs());
                out[d].1 = out[d].1.max((x / y).arg().to_degrees().abs());
            }
        }
    }
    out
}

fn stiff_hull_against_the_database(axis_height: f64) -> [(f64, f64); 3] {
    let v = stiff(&format!(
        "radiation = \"fit\"\nhydrostatics = \"fit\"\nsurge = \"free\"\naxis_height = {axis_height}"
    ));
    let db = &v.database;
    assert_eq!(db.dofs, [true, false, true, false, true, false]);
    // the hydro crate's rigid-body solver with the hull's own surge-heave-pitch mass matrix
    let m3 = v.rigid_mass_matrix3();
    let mut m6 = [[0.0; 6]; 6];
    for (r, &i) in [0usize, 2, 4].iter().enumerate() {
        for (c, &j) in [0usize, 2, 4].iter().enumerate() {
            m6[i][j] = m3[r][c];
        }
    }
    let props = MassProperties {
        matrix: Some(m6),
        ..Default::default()
    };
    let rigid = rigid_body_rao(db, &props).unwrap();
    let h = db.heading_index(std::f64::consts::PI).unwrap();
    let picked: Vec<usize> = (0..db.omega.len())
        .filter(|&i| (0.2..=1.5 + 1e-9).contains(&db.omega[i]))
        .collect();
    let omegas: Vec<f64> = picked.iter().map(|&i| db.omega[i]).collect();
    let theirs: Vec<[C64; 3]> = picked
        .iter()
        .map(|&i| {
            let x = rigid.rao.values[h][i];
            [x[0], x[2], x[4]]
        })
        .collect();
    let p = v.rao(&omegas).unwrap();
    let ours: Vec<[C64; 3]> = p.iter().map(|r| [r.surge, r.heave, r.pitch]).collect();
    // the vessel's own database RAO is the same system solved by the vessel crate
    for (r, t) in p.iter().zip(&theirs) {
        let d = [r.database_surge, r.database_heave, r.database_pitch];
        for k in 0..3 {
            assert!(
                (d[k] - t[k]).norm() <= 1e-8 * t[k].norm().max(1e-6),
                "{d:?} {t:?}"
            );
        }
    }
    misfit(&ours, &theirs)
}

#[test]
fn stiff_hull_with_free_surge_reproduces_the_database_rigid_body_rao() {
    for za in [0.0, -1.0] {
        let m = stiff_hull_against_the_database(za);
        let names = ["surge", "heave", "pitch"];
        for (d, (a, p)) in m.iter().enumerate() {
            println!(
                "axis_height {za}: {} {:.3} % {:.3} deg",
                names[d],
                100.0 * a,
                p
            );
            assert!(*a < 0.01 && *p < 1.0, "{}: {a} / {p} deg", names[d]);
        }
        println!(
            "VALIDATION|vessel|reference vessel hull 1000x stiffer (EI, GA, EA), surge = \"free\", axis_height = {za} m, fitted radiation and hydrostatics, pressure-both load, surge/heave/pitch RAO at the database frequencies 0.2-1.5 rad/s|the hydro crate's rigid_body_rao, surge-heave-pitch, the hull's own mass matrix|surge {:.2} % / {:.2} deg, heave {:.2} % / {:.2} deg, pitch {:.2} % / {:.2} deg|1 % / 1 deg|vessel/tests/surge.rs::stiff_hull_with_free_surge_reproduces_the_database_rigid_body_rao",
            100.0 * m[0].0,
            m[0].1,
            100.0 * m[1].0,
            m[1].1,
            100.0 * m[2].0,
            m[2].1
        );
    }
}

#[test]
fn surge_terms_project_onto_the_database_block_and_follow_the_tail() {
    let za = 1.5;
    let v = reference(&format!("surge = \"free\"\naxis_height = {za}")).unwrap();
    let held = reference("").unwrap();
    let r = v.rigid_modes3();
    let db = &v.database;
    let idx = [0usize, 2, 4];
    // at grid frequencies: the surge rows and columns are the database's; heave-pitch is the held model's
    for &w in &[0.3, 0.6, 1.12] {
        let i = db.omega.iter().position(|&g| (g - w).abs() < 1e-9).unwrap();
        for (vals, table, held_vals) in [
            (
                v.linear.added_mass_values(w),
                &db.added_mass[i],
                held.linear.added_mass_values(w),
            ),
            (
                v.linear.damping_values_at(w),
                &db.damping[i],
                held.linear.damping_values_at(w),
            ),
        ] {
            let hr = held.rigid_modes();
            for a in 0..3 {
                for b in 0..3 {
                    let got = project(&v, &vals, &r[a], &r[b]);
                    let want = if a == 0 || b == 0 {
                        table[idx[a]][idx[b]]
                    } else {
                        project(&held, &held_vals, &hr[a - 1], &hr[b - 1])
                    };
                    let scale = (table[idx[a]][idx[a]] * table[idx[b]][idx[b]]).abs().sqrt();
                    assert!(
                        (got - want).abs() <= 1e-9 * scale,
                        "w {w} ({a},{b}): {got} vs {want}"
                    );
                }
            }
        }
    }
    // beyond the grid the surge added mass follows the heave tail toward the database's A11 at infinity
    let wn = *db.omega.last().unwrap();
    let a_inf = db.added_mass_infinite.unwrap()[0][0];
    let a_n = db.added_mass.last().unwrap()[0][0];
    let a_of = |s: f64| project(&v, &v.linear.added_mass_values(s), &r[0], &r[0]);
    let heave = |s: f64| project(&v, &v.linear.added_mass_values(s), &r[1], &r[1]);
    let (h_inf, h_n) = (
        project(&v, &v.linear.added_mass_values(1e6), &r[1], &r[1]),
        heave(wn),
    );
    for s in [2.5, 4.0, 10.0] {
        // same weight on every entry: (A11(s) - A11_inf) / (A11(w_n) - A11_inf) is the heave term's ratio
        let ratio = (heave(s) - h_inf) / (h_n - h_inf);
        let want = a_inf + ratio * (a_n - a_inf);
        assert!(
            (a_of(s) - want).abs() <= 1e-6 * a_n.abs(),
            "{s}: {} vs {want}",
            a_of(s)
        );
    }
    assert!((a_of(1e6) - a_inf).abs() <= 1e-6 * a_inf.abs());
}

#[test]
fn surge_wave_load_carries_the_database_excitation_and_keeps_heave_and_pitch() {
    let v = reference("surge = \"free\"\naxis_height = -2.0").unwrap();
    let held = reference("").unwrap();
    for w in [0.3, 0.6, 1.12] {
        let f = v.wave_load(w).unwrap();
        let x1 = f.database_surge.unwrap();
        assert!((f.surge_force - x1).norm() <= 1e-9 * x1.norm(), "{w}");
        let g = held.wave_load(w).unwrap();
        assert!((f.heave_force - g.heave_force).norm() <= 1e-9 * g.heave_force.norm());
        assert!((f.pitch_moment - g.pitch_moment).norm() <= 1e-9 * g.pitch_moment.norm());
        assert_eq!(g.surge_force, C64::new(0.0, 0.0));
        assert!(g.database_surge.is_none());
    }
}

#[test]
fn held_surge_is_todays_model_and_the_static_problem_is_the_same() {
    let default = reference("").unwrap();
    let held = reference("surge = \"held\"").unwrap();
    let free = reference("surge = \"free\"").unwrap();
    let omegas = [0.4, 0.6, 0.9];
    for (a, b) in default
        .rao(&omegas)
        .unwrap()
        .iter()
        .zip(held.rao(&omegas).unwrap())
    {
        assert_eq!(*a, b);
        assert_eq!(a.surge, C64::new(0.0, 0.0));
    }
    assert!(held.surge.is_none());
    // still water: the surge is held for the static solve, whose loads have no axial part
    let (s0, s1) = (held.still_water().unwrap(), free.still_water().unwrap());
    assert_eq!(s0.moment, s1.moment);
    assert_eq!(s0.deflection, s1.deflection);
    // the modes keep the hold at the reference point; the surge added mass and its couplings change the
    // wet heave-pitch modes only slightly (A13, A15 act through the held reference node's neighbours)
    let (m0, m1) = (
        held.modes(2, shipcargo_vessel::ModeKind::Frozen(0.6))
            .unwrap(),
        free.modes(2, shipcargo_vessel::ModeKind::Frozen(0.6))
            .unwrap(),
    );
    for (a, b) in m0.iter().zip(&m1) {
        println!(
            "wet mode at 0.6 rad/s: held {:.4}, free {:.4} rad/s",
            a.omega, b.omega
        );
        assert!((a.omega - b.omega).abs() < 0.05 * a.omega);
    }
    // the linear part releases the reference node's u; harmonic 0 holds it by the documented spring alone
    let sm = free.surge.as_ref().unwrap();
    let u0 = sm.reference_dofs[0];
    assert!(held.fixed.contains(&u0) && !free.fixed.contains(&u0));
    let (pos, ks) = free.linear.static_hold().unwrap();
    let m = free.rigid_mass_matrix3()[0][0] + free.database.added_mass[0][0][0];
    assert!((ks - m * 1e-4).abs() <= 1e-12 * ks);
    let mut z0 = vec![C64::new(0.0, 0.0); free.linear.pattern().row_idx().len()];
    let mut k0 = z0.clone();
    free.linear.values(0, 0.6, &mut z0);
    held.linear.values(0, 0.6, &mut k0);
    for (p, (a, b)) in z0.iter().zip(&k0).enumerate() {
        let want = if p == pos { b + ks } else { *b };
        assert_eq!(*a, want);
    }
    // Z_0 factorises with the surge released: a unit mean axial force at the reference node moves it 1/ks
    let solver = LinearSolver::new(&free.linear, &free.fixed).unwrap();
    let mut f = vec![C64::new(0.0, 0.0); free.assembly.dofs.len()];
    f[u0] = C64::new(1.0, 0.0);
    let q = free.solve_harmonic(&solver, 0, 0.6, &f).unwrap();
    assert!(
        (q[u0].re - 1.0 / ks).abs() <= 1e-6 / ks,
        "{}",
        q[u0].re * ks
    );
}

#[test]
fn deck_axial_motion_is_u_minus_z_theta() {
    let za = 0.8;
    let v = reference(&format!("surge = \"free\"\naxis_height = {za}")).unwrap();
    let b = &v.assembly.dofs.beams[v.hull];
    let z = 7.5;
    // at a node: u_i - z theta_i
    let i = 17;
    let t = v.deck_axial_dofs(b.x[i], z).unwrap();
    let u = v.assembly.dofs.index(v.hull, i, shipcargo_beam::Dof::U);
    let th = v.assembly.dofs.index(v.hull, i, shipcargo_beam::Dof::Theta);
    assert_eq!(t.len(), 2, "{t:?}");
    assert!(t.contains(&(u, 1.0)) && t.contains(&(th, -z)), "{t:?}");
    let eval = |t: &[(usize, f64)], q: &[f64]| t.iter().map(|&(d, c)| c * q[d]).sum::<f64>();
    let r = v.rigid_modes3();
    for x in [0.0, 12.34, 0.5 * b.length + 0.3, b.length] {
        let t = v.deck_axial_dofs(x, z).unwrap();
        // rigid surge moves every deck point by 1; a rigid pitch (bow down) about the reference point moves
        // a point z + z_a above it forward by z + z_a (xi + alpha x r, alpha = (0, 1, 0))
        assert!((eval(&t, &r[0]) - 1.0).abs() < 1e-12);
        assert!(
            (eval(&t, &r[2]) - (z + za)).abs() < 1e-9,
            "{}",
            eval(&t, &r[2])
        );
        assert!(eval(&t, &r[1]).abs() < 1e-12);
        // a uniform axial strain u = 1e-3 x is reproduced by the element's linear axial shape
        let mut q = vec![0.0; v.assembly.dofs.len()];
        for (n, &xn) in b.x.iter().enumerate() {
            q[v.assembly.dofs.index(v.hull, n, shipcargo_beam::Dof::U)] = 1e-3 * xn;
        }
        assert!((eval(&t, &q) - 1e-3 * x).abs() < 1e-12);
    }
    assert!(v
        .deck_axial_dofs(b.length + 1.0, 0.0)
        .unwrap_err()
        .is_input());
}

#[test]
fn bad_surge_input_names_the_field() {
    let e = reference("surge = \"loose\"").err().unwrap();
    let msg = e.to_string();
    assert!(
        e.is_input() && msg.starts_with("vessel.surge:") && msg.contains("loose"),
        "{msg}"
    );
    let e = reference("surge = \"free\"\naxis_height = nan")
        .err()
        .unwrap();
    assert!(
        e.is_input() && e.to_string().starts_with("vessel.axis_height"),
        "{e}"
    );
    // a WAMIT database without the surge rows and columns
    let dir = tempfile::tempdir().unwrap();
    let src = reference_dir();
    let keep = |line: &str, cols: &[usize]| {
        let f: Vec<&str> = line.split_whitespace().collect();
        !cols.iter().any(|&c| f.get(c) == Some(&"1"))
    };
    for (ext, cols) in [
        ("1", &[1usize, 2][..]),
        ("3", &[2][..]),
        ("hst", &[0, 1][..]),
    ] {
        let text = std::fs::read_to_string(src.join(format!("mc_like.{ext}"))).unwrap();
        let out: Vec<&str> = text.lines().filter(|l| keep(l, cols)).collect();
        std::fs::write(
            dir.path().join(format!("mc_like.{ext}")),
            out.join("\n") + "\n",
        )
        .unwrap();
    }
    let body = format!(
        "[vessel]\nstations = {:?}\nhydro = {:?}\nballast = \"auto\"\nsurge = \"free\"\n",
        src.join("stations.csv").display().to_string(),
        dir.path().join("mc_like").display().to_string()
    );
    let s = scenario(dir.path(), "no-surge.toml", &body);
    let held = body.replace("surge = \"free\"\n", "");
    let s_held = scenario(dir.path(), "held.toml", &held);
    let v = Vessel::from_path(&s_held).unwrap();
    assert!(!v.database.dofs[0]);
    let e = Vessel::from_path(&s).err().unwrap();
    let msg = e.to_string();
    assert!(
        e.is_input() && msg.starts_with("vessel.surge:") && msg.contains("free"),
        "{msg}"
    );
}
