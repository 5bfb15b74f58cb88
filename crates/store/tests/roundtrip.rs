//! Exact round trips Rust -> HDF5 -> Rust for every record, the study layout, and atomicity.
//!
//! Values are chosen to stress exactness: non-representable decimals, subnormals, NaN where the
//! schema allows missing data, negative zero, long and non-ASCII strings.

use shipcargo_store::ndarray::{Array1, Array2, Array3, ArrayD, IxDyn};
use shipcargo_store::num_complex::Complex64;
use shipcargo_store::serde_json::json;
use shipcargo_store::*;
use std::collections::BTreeMap;

/// Deterministic "awkward" numbers: a cheap LCG mapped to wide-ranging magnitudes.
fn awkward(seed: u64, n: usize) -> Vec<f64> {
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (0..n)
        .map(|i| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let m = (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            let e = ((s >> 3) % 40) as i32 - 20;
            match i % 17 {
                5 => f64::MIN_POSITIVE / 3.0, // subnormal
                11 => -0.0,
                _ => m * 10f64.powi(e),
            }
        })
        .collect()
}

fn bits_eq(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

fn branch(n: usize, n_dof: usize, h: u32) -> BranchRecord {
    let nc = 2 * h as usize + 1;
    let coeff = Array3::from_shape_vec((n, n_dof, nc), awkward(1, n * n_dof * nc)).unwrap();
    let fl = awkward(7, n * 2 * n_dof * 2);
    let floquet = Array2::from_shape_fn((n, 2 * n_dof), |(i, j)| {
        Complex64::new(fl[2 * (i * 2 * n_dof + j)], fl[2 * (i * 2 * n_dof + j) + 1])
    });
    let mut settings = BTreeMap::new();
    settings.insert("tolerance".to_string(), AttrValue::Float(1e-10 / 3.0));
    settings.insert("max_iterations".to_string(), AttrValue::Int(30));
    settings.insert("condensed".to_string(), AttrValue::Bool(true));
    settings.insert(
        "predictor".to_string(),
        AttrValue::Text("tangent — secant fallback".into()),
    );
    BranchRecord {
        omega: Array1::from(awkward(2, n)),
        excitation_scale: None,
        coefficients: coeff,
        amplitude: Array2::from_shape_vec((n, n_dof), awkward(3, n * n_dof)).unwrap(),
        peak: Array2::from_shape_vec((n, n_dof), awkward(4, n * n_dof)).unwrap(),
        stable: Some(Array1::from_iter((0..n).map(|i| i % 3 != 1))),
        floquet_exponents: Some(floquet),
        newton_iterations: Array1::from_iter((0..n).map(|i| (i * 7 % 13) as u32)),
        residual_norm: Array1::from(awkward(5, n)),
        step_size: Some(Array1::from(awkward(6, n))),
        folds: vec![
            BranchMarker {
                point_index: 3,
                omega: 1.0 / 3.0,
                amplitude: awkward(8, n_dof),
                kind: "fold".into(),
                becomes_stable: None,
            },
            BranchMarker {
                point_index: 7,
                omega: 2.0f64.sqrt(),
                amplitude: awkward(9, n_dof),
                kind: "fold".into(),
                becomes_stable: None,
            },
        ],
        stability_changes: vec![BranchMarker {
            point_index: 5,
            omega: std::f64::consts::PI,
            amplitude: awkward(10, n_dof),
            kind: "neimark_sacker".into(),
            becomes_stable: Some(false),
        }],
        harmonics: h,
        samples: 1024,
        termination: "reached end value omega = 1.6 rad/s".into(),
        dof_names: Some((0..n_dof).map(|i| format!("dof {i} (Δ)")).collect()),
        settings,
    }
}

fn modal() -> ModalRecord {
    let (nm, nn) = (6, 11);
    ModalRecord {
        omega: Array1::from(vec![0.0, 1e-9, 3.3, 7.0 / 3.0 * 10.0, 123.456, 1e4 / 7.0]),
        rigid: Array1::from(vec![true, true, false, false, false, false]),
        mode_shapes: Array3::from_shape_vec((nm, nn, 3), awkward(11, nm * nn * 3)).unwrap(),
        components: vec!["u".into(), "w".into(), "theta".into()],
        component_units: vec!["m".into(), "m".into(), "rad".into()],
        node_x: Array1::linspace(0.0, 1.044, nn),
        node_beam: Array1::from_iter((0..nn).map(|i| (i >= 6) as u32)),
        beam_names: vec!["pile".into(), "deck".into()],
        normalisation: "mass".into(),
        settings: BTreeMap::from([("model".to_string(), AttrValue::Text("strip.toml".into()))]),
    }
}

fn hydro(nw: usize, nh: usize, full: bool) -> HydroRecord {
    let cplx = |seed| {
        let v = awkward(seed, 2 * nh * nw * 6);
        WaveRecord {
            values: Array3::from_shape_fn((nh, nw, 6), |(i, j, k)| {
                let p = (i * nw + j) * 6 + k;
                Complex64::new(v[2 * p], v[2 * p + 1])
            }),
            dof_present: [true, false, true, false, true, seed % 2 == 0],
        }
    };
    let m66 = |s| Array2::from_shape_vec((6, 6), awkward(s, 36)).unwrap();
    HydroRecord {
        omega: Array1::linspace(0.1, 2.0, nw),
        heading: Array1::from_iter((0..nh).map(|i| std::f64::consts::PI * i as f64)),
        dof_present: [true, false, true, false, true, false],
        added_mass: Array3::from_shape_vec((nw, 6, 6), awkward(20, nw * 36)).unwrap(),
        damping: Array3::from_shape_vec((nw, 6, 6), awkward(21, nw * 36)).unwrap(),
        hydrostatic: Some(m66(22)),
        excitation: Some(cplx(23)),
        added_mass_zero: full.then(|| m66(24)),
        added_mass_infinite: full.then(|| m66(25)),
        froude_krylov: full.then(|| cplx(26)),
        diffraction: full.then(|| cplx(27)),
        rao: full.then(|| cplx(28)),
        mass_matrix: full.then(|| m66(29)),
        reference_point: [85.5, 0.0, -1.0 / 3.0],
        rho: 1025.0,
        gravity: 9.80665,
        water_depth: if full { None } else { Some(30.0) },
        source_format: "wamit".into(),
        source_files: vec!["mc_like.1".into(), "mc_like.3".into()],
        source_notes: if full {
            vec!["ρ from --rho".into()]
        } else {
            vec![]
        },
        metadata: BTreeMap::from([("panels".to_string(), AttrValue::Int(1964))]),
    }
}

#[test]
fn branch_round_trip_is_bit_exact() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("branch.h5");
    let b = branch(12, 3, 5);
    b.save(&p).unwrap();
    let r = BranchRecord::load(&p).unwrap();
    // PartialEq on f64 would accept -0.0 == 0.0; check bits too.
    assert_eq!(r, b);
    assert!(bits_eq(
        r.coefficients.as_slice().unwrap(),
        b.coefficients.as_slice().unwrap()
    ));
    assert_eq!(r.settings["tolerance"], AttrValue::Float(1e-10 / 3.0));
}

#[test]
fn branch_without_optional_parts_and_empty_markers() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("b.h5");
    let mut b = branch(4, 1, 0);
    b.stable = None;
    b.floquet_exponents = None;
    b.step_size = None;
    b.dof_names = None;
    b.folds.clear();
    b.stability_changes.clear();
    b.excitation_scale = Some(Array1::from(vec![0.1, 0.2, 0.3, 0.4]));
    b.settings.clear();
    b.save(&p).unwrap();
    assert_eq!(BranchRecord::load(&p).unwrap(), b);
}

#[test]
fn solution_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("s.h5");
    let s = SolutionRecord {
        omega: 1.268716739456121,
        coefficients: Array2::from_shape_vec((2, 15), awkward(40, 30)).unwrap(),
        amplitude: Array1::from(awkward(41, 2)),
        peak: Array1::from(awkward(42, 2)),
        converged: false,
        newton_iterations: 50,
        residual_norm: 3.2e-4,
        stable: Some(false),
        floquet_exponents: Some(Array1::from(vec![
            Complex64::new(0.1, -1.0),
            Complex64::new(-0.3, 2.0),
        ])),
        harmonics: 7,
        samples: 29,
        dof_names: None,
        settings: BTreeMap::new(),
    };
    s.save(&p).unwrap();
    assert_eq!(SolutionRecord::load(&p).unwrap(), s);
}

#[test]
fn modal_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("m.h5");
    let m = modal();
    m.save(&p).unwrap();
    assert_eq!(ModalRecord::load(&p).unwrap(), m);
}

#[test]
fn hydro_record_round_trip_with_optional_parts_and_infinite_depth() {
    let dir = tempfile::tempdir().unwrap();
    for full in [false, true] {
        let p = dir.path().join(format!("h{full}.h5"));
        let h = hydro(20, 2, full);
        h.save(&p).unwrap();
        assert_eq!(HydroRecord::load(&p).unwrap(), h, "full = {full}");
    }
}

#[test]
fn wrong_kind_and_bad_shapes_are_errors_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("m.h5");
    modal().save(&p).unwrap();
    let e = BranchRecord::load(&p).unwrap_err().to_string();
    assert!(e.contains("'modal'") && e.contains("hbm_branch"), "{e}");

    let mut b = branch(5, 2, 3);
    b.amplitude = Array2::zeros((5, 3));
    let e = b.save(dir.path().join("bad.h5")).unwrap_err().to_string();
    assert!(e.contains("branch.amplitude"), "{e}");
    assert!(!dir.path().join("bad.h5").exists());

    let mut b = branch(5, 2, 3);
    b.settings.insert("harmonics".into(), AttrValue::Int(1));
    let e = b.save(dir.path().join("bad.h5")).unwrap_err().to_string();
    assert!(
        e.contains("settings.harmonics") && e.contains("reserved"),
        "{e}"
    );

    let e = ModalRecord::load(dir.path().join("missing.h5"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing.h5"), "{e}");
}

#[test]
fn failed_write_leaves_the_previous_file_intact_and_no_temp_files() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("r.h5");
    let good = modal();
    good.save(&p).unwrap();
    let before = std::fs::read(&p).unwrap();
    // A write that fails halfway (after creating datasets) must not touch the destination.
    let err = write_atomic(&p, |f| {
        good.write_child(f, "partial")?;
        Err(StoreError::Invalid {
            field: "test".into(),
            problem: "interrupted".into(),
        })
    });
    assert!(err.is_err());
    assert_eq!(std::fs::read(&p).unwrap(), before);
    assert_eq!(ModalRecord::load(&p).unwrap(), good);
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(
        names,
        vec!["r.h5".to_string()],
        "temporary files left behind"
    );
}

#[test]
fn study_appends_cases_in_order_and_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("study.h5");
    let meta = BTreeMap::from([("grid".to_string(), AttrValue::Text("gap x heading".into()))]);
    let study = StudyFile::open_or_create(&p, "gap sweep", "saddle gap vs heading", &meta).unwrap();

    let input = json!({"system": {"mass": [[1.0]], "stiffness": [[1.0]]}, "hbm": {"harmonics": 7},
                       "tiny": 1e-300, "third": 1.0/3.0, "text": "ü"});
    let mut results = BTreeMap::new();
    results.insert(
        "branch".to_string(),
        CaseResult::Branch(Box::new(branch(6, 2, 2))),
    );
    results.insert("modes".to_string(), CaseResult::Modal(Box::new(modal())));
    results.insert(
        "saddle_force_max".to_string(),
        CaseResult::Array(ArrayResult {
            data: ArrayD::from_shape_vec(IxDyn(&[3]), vec![1.5e6, -0.0, 2.0 / 3.0]).unwrap(),
            units: "N".into(),
            description: "maximum compressive saddle force".into(),
        }),
    );
    let c1 = CaseRecord {
        name: "gap=0.01,heading=180".into(),
        parameters: json!({"gap": 0.01, "heading_deg": 180}),
        input: input.clone(),
        status: CaseStatus::Complete,
        elapsed_s: Some(0.25),
        results,
    };
    let c0 = CaseRecord {
        name: "zz-first".into(),
        parameters: json!({"gap": 0.0}),
        input: input.clone(),
        status: CaseStatus::Failed(
            "Newton did not converge at omega = 0.61 rad/s: residual 3.1e-3 after 30 iterations"
                .into(),
        ),
        elapsed_s: None,
        results: BTreeMap::new(),
    };
    study.append_case(&c0, false).unwrap();
    // Reopening (a later run of the study) and appending more.
    let study = StudyFile::open_or_create(&p, "ignored", "ignored", &BTreeMap::new()).unwrap();
    study.append_case(&c1, false).unwrap();

    let listed = study.cases().unwrap();
    assert_eq!(
        listed.iter().map(|c| c.name.as_str()).collect::<Vec<_>>(),
        vec!["zz-first", "gap=0.01,heading=180"]
    );
    assert_eq!(study.read_case("zz-first").unwrap(), c0);
    assert_eq!(study.read_case("gap=0.01,heading=180").unwrap(), c1);
    let (name, desc, m) = study.metadata().unwrap();
    assert_eq!(
        (name.as_str(), desc.as_str()),
        ("gap sweep", "saddle gap vs heading")
    );
    assert_eq!(m, meta);

    // Duplicate names are refused unless replacing; replacing keeps the case's position.
    let e = study.append_case(&c0, false).unwrap_err().to_string();
    assert!(e.contains("already exists"), "{e}");
    let mut c0b = c0.clone();
    c0b.status = CaseStatus::Complete;
    study.append_case(&c0b, true).unwrap();
    let listed = study.cases().unwrap();
    assert_eq!(listed[0].name, "zz-first");
    assert_eq!(listed[0].status, CaseStatus::Complete);
    assert!(study.contains("zz-first").unwrap() && !study.contains("nope").unwrap());

    let bad = CaseRecord {
        name: "a/b".into(),
        ..c0.clone()
    };
    let e = study.append_case(&bad, false).unwrap_err().to_string();
    assert!(e.contains("case.name") && e.contains("a/b"), "{e}");
}

#[test]
fn concurrent_appends_from_threads_lose_no_case() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("study.h5");
    let study = StudyFile::open_or_create(&p, "t", "", &BTreeMap::new()).unwrap();
    std::thread::scope(|s| {
        for t in 0..4 {
            let study = study.clone();
            s.spawn(move || {
                for i in 0..5 {
                    let c = CaseRecord {
                        name: format!("t{t}-{i}"),
                        parameters: json!({"t": t, "i": i}),
                        input: json!(null),
                        status: CaseStatus::Complete,
                        elapsed_s: None,
                        results: BTreeMap::new(),
                    };
                    study.append_case(&c, false).unwrap();
                }
            });
        }
    });
    assert_eq!(study.cases().unwrap().len(), 20);
}

/// The real reference-vessel database (WAMIT files read by the hydro crate) survives HDF5 unchanged.
#[test]
fn reference_vessel_database_round_trip() {
    let prefix = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/reference-vessel/mc_like");
    let db = shipcargo_hydro::load(
        &[prefix],
        shipcargo_hydro::Format::Wamit,
        &shipcargo_hydro::LoadOptions::default(),
    )
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("mc_like.h5");
    save_hydro_database(&p, &db).unwrap();
    let back = load_hydro_database(&p).unwrap();
    assert_eq!(back, db);
    assert!(db.excitation.is_some() && db.hydrostatic.is_some());
}
