//! Building the hull: the beam model of the scenario file (or a hull beam generated from the station
//! table), buoyancy and the hydrostatic foundation, the surge restraint, and the hydrodynamic database.

use crate::config::{HydroFormat, Hydrostatics, ScenarioText, VesselFile};
use crate::error::{Result, VesselError};
use shipcargo_beam::schema::{
    BeamFile, MaterialFile, ModelFile, RayleighFile, SectionFile, SegmentFile, TheoryFile,
};
use shipcargo_beam::{At, Dof, Foundation, Model};
use shipcargo_hydro::fit::{match_supplied, FitOptions, HeaveMoments};
use shipcargo_hydro::pressure::StationTable;
use shipcargo_hydro::{load, Format, HydroDatabase, LoadOptions};

/// Default Young's modulus of a generated hull (thesis Table E.7).
pub const DEFAULT_YOUNGS_MODULUS: f64 = 205e9;

/// Rigid-body heave and pitch of a hull section at x_db (database axes): the beam DOFs (w, theta) of a
/// unit heave and of a unit pitch. Pitch is positive bow down in the database and theta ~ dw/dx on the
/// beam, so a unit pitch is w = -x_db, theta = -1. This is the one place where the sign is converted.
pub fn rigid_motion(x_db: f64) -> [(f64, f64); 2] {
    [(1.0, 0.0), (-x_db, -1.0)]
}

/// Database pitch (bow down positive) from the beam's rotation theta ~ dw/dx.
pub fn pitch_from_theta<T: std::ops::Neg<Output = T>>(theta: T) -> T {
    -theta
}

/// Loads the hydrodynamic database named in the `[vessel]` table.
pub fn load_database(vf: &VesselFile, scenario: &ScenarioText) -> Result<HydroDatabase> {
    let path = scenario.resolve(&vf.hydro);
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    // A directory holds the CSV tables of one database (one file per quantity).
    let is_dir = path.is_dir();
    let format = vf.hydro_format.unwrap_or(match ext.as_deref() {
        _ if is_dir => HydroFormat::Csv,
        Some("json") => HydroFormat::Json,
        Some("h5") | Some("hdf5") => HydroFormat::Hdf5,
        Some("csv") => HydroFormat::Csv,
        _ => HydroFormat::Wamit,
    });
    let shown = path.display().to_string();
    // Reader messages usually name the file already.
    let bad = |e: String| {
        VesselError::input(
            "vessel.hydro",
            if e.contains(&shown) {
                e
            } else {
                format!("{shown}: {e}")
            },
        )
    };
    let db = match format {
        HydroFormat::Hdf5 => {
            shipcargo_store::load_hydro_database(&path).map_err(|e| bad(e.to_string()))?
        }
        HydroFormat::Wamit | HydroFormat::Json | HydroFormat::Csv => {
            let mut opts = LoadOptions::default();
            if format == HydroFormat::Wamit {
                opts.wamit.rho = vf.rho;
            }
            let f = match format {
                HydroFormat::Wamit => Format::Wamit,
                HydroFormat::Json => Format::Json,
                _ => Format::Csv,
            };
            let paths = if is_dir && f == Format::Csv {
                let mut p: Vec<std::path::PathBuf> = std::fs::read_dir(&path)
                    .map_err(|e| bad(format!("cannot read the directory: {e}")))?
                    .filter_map(|e| e.ok().map(|e| e.path()))
                    .filter(|p| p.extension().is_some_and(|x| x.eq_ignore_ascii_case("csv")))
                    .collect();
                p.sort();
                p
            } else {
                vec![path.clone()]
            };
            load(&paths, f, &opts).map_err(|e| bad(e.to_string()))?
        }
    };
    if let Some(rho) = vf.rho {
        if format != HydroFormat::Wamit && (rho - db.rho).abs() > 1e-9 * db.rho {
            return Err(VesselError::input(
                "vessel.rho",
                format!(
                    "{rho} differs from the database's rho = {} (dimensional data are not rescaled)",
                    db.rho
                ),
            ));
        }
    }
    if !(db.dofs[2] && db.dofs[4]) {
        return Err(bad(
            "the database has no heave and pitch radiation data".into()
        ));
    }
    Ok(db)
}

/// Reads the station table.
pub fn load_stations(vf: &VesselFile, scenario: &ScenarioText) -> Result<StationTable> {
    let path = scenario.resolve(&vf.stations);
    let text = std::fs::read_to_string(&path).map_err(|e| {
        VesselError::input(
            "vessel.stations",
            format!("{}: cannot read: {e}", path.display()),
        )
    })?;
    StationTable::from_csv_str(&text, &path.display().to_string())
        .map_err(|e| VesselError::input("vessel.stations", e.to_string()))
}

/// The hull beam generated from the station table: one segment per station interval with the interval's
/// mean EI, GA, EA and mass per metre. Section: I = EI / E, shear area = GA / G (G = E / 2.6), area = EA / E
/// from the `ea_n` column, or, without it, the shear area (EA = E GA / G: the side shells and longitudinal
/// bulkheads alone, a lower bound of a hull girder's axial stiffness, noted by [`axial_stiffness_note`]); the
/// mass is non-structural mass per metre (moving in u and w, no rotary inertia: the table says nothing of the
/// vertical mass distribution, and stiffening the hull must not change its mass).
pub fn generated_hull(vf: &VesselFile, st: &StationTable) -> Result<BeamFile> {
    let missing = |c: &str| {
        VesselError::input(
            "vessel.stations",
            format!(
                "column '{c}' is needed to generate the hull beam (or name a [[beam]] with vessel.beam)"
            ),
        )
    };
    let ei = st.ei.as_ref().ok_or_else(|| missing("ei_n_m2"))?;
    let ga = st.ga.as_ref().ok_or_else(|| missing("ga_n"))?;
    let ea = st.ea.as_ref();
    let light = st
        .lightship_mass_per_m
        .as_ref()
        .ok_or_else(|| missing("lightship_kg_per_m"))?;
    let dead = st.deadweight_mass_per_m.clone();
    let e_mod = vf.youngs_modulus.unwrap_or(DEFAULT_YOUNGS_MODULUS);
    if !(e_mod.is_finite() && e_mod > 0.0) {
        return Err(VesselError::input(
            "vessel.youngs_modulus",
            format!("{e_mod} must be > 0"),
        ));
    }
    let nu = 0.3;
    let g_mod = e_mod / (2.0 * (1.0 + nu));
    let n = st.x.len();
    let x0 = st.x[0];
    let length = st.x[n - 1] - x0;
    let mass = |i: usize| light[i] + dead.as_ref().map_or(0.0, |d| d[i]);
    let mut segments = Vec::with_capacity(n - 1);
    for i in 0..n - 1 {
        let mean = |v: &[f64]| 0.5 * (v[i] + v[i + 1]);
        let (ei_m, ga_m) = (mean(ei), mean(ga));
        let area = ea.map_or(ga_m / g_mod, |v| mean(v) / e_mod);
        let m_m = 0.5 * (mass(i) + mass(i + 1));
        for (c, v) in [("ei_n_m2", ei_m), ("ga_n", ga_m), ("mass per metre", m_m)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(VesselError::input(
                    "vessel.stations",
                    format!(
                        "{c} must be > 0 between x = {} and {} m, got {v}",
                        st.x[i],
                        st.x[i + 1]
                    ),
                ));
            }
        }
        segments.push(SegmentFile {
            from: st.x[i] - x0,
            to: st.x[i + 1] - x0,
            material: None,
            section: Some(SectionFile::General {
                area,
                inertia: ei_m / e_mod,
                shear_area: Some(ga_m / g_mod),
                shear_coefficient: None,
                fibre: None,
            }),
            nonstructural_mass: Some(m_m),
        });
    }
    let first = segments[0].section.expect("section");
    let segments_mass0 = segments[0].nonstructural_mass.expect("mass");
    let element_size = vf.element_size.unwrap_or(length / 100.0);
    Ok(BeamFile {
        name: vf.hull_name(),
        length,
        element_size,
        theory: TheoryFile::Timoshenko,
        material: MaterialFile {
            youngs_modulus: e_mod,
            poisson: Some(nu),
            shear_modulus: None,
            density: 0.0,
        },
        section: first,
        nonstructural_mass: segments_mass0,
        segment: segments,
        rayleigh: vf.rayleigh.map(|r| RayleighFile {
            alpha: r.alpha,
            beta: r.beta,
        }),
    })
}

/// The note on the generated hull's axial stiffness when the station table has no `ea_n` column.
pub fn axial_stiffness_note(st: &StationTable) -> Option<String> {
    st.ea.is_none().then(|| {
        "hull EA: the station table has no ea_n column; EA = E GA / G assumed (the shear area as the axial \
         area: side shells and longitudinal bulkheads only, a lower bound of the hull girder's EA)"
            .to_string()
    })
}

/// The beam model of the scenario file with the hull beam (named or generated) and gravity.
pub fn base_model(
    vf: &VesselFile,
    scenario: &ScenarioText,
    st: &StationTable,
    g: f64,
) -> Result<(Model, String)> {
    let mut table = scenario.model.clone();
    if !table.contains_key("beam") {
        table.insert("beam".into(), toml::Value::Array(vec![]));
    }
    let mut file: ModelFile =
        toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| {
                VesselError::input("model", e.message().replace('\n', " "))
            })?;
    let hull = match &vf.beam {
        Some(name) => {
            if vf.rayleigh.is_some() {
                return Err(VesselError::input(
                    "vessel.rayleigh",
                    format!("applies to a generated hull; give rayleigh on [[beam]] '{name}'"),
                ));
            }
            if !file.beam.iter().any(|b| &b.name == name) {
                let have: Vec<&str> = file.beam.iter().map(|b| b.name.as_str()).collect();
                return Err(VesselError::input(
                    "vessel.beam",
                    format!(
                        "'{name}' is not a [[beam]] of the file (have: {})",
                        if have.is_empty() {
                            "none".into()
                        } else {
                            have.join(", ")
                        }
                    ),
                ));
            }
            name.clone()
        }
        None => {
            let b = generated_hull(vf, st)?;
            if file.beam.iter().any(|o| o.name == b.name) {
                return Err(VesselError::input(
                    "vessel.name",
                    format!(
                        "a [[beam]] called '{}' exists; name it in vessel.beam to use it as the hull, or choose another vessel.name",
                        b.name
                    ),
                ));
            }
            let name = b.name.clone();
            file.beam.insert(0, b);
            name
        }
    };
    let mut model = file
        .into_model()
        .map_err(|e| VesselError::input("model", e.message))?;
    if !scenario.has_gravity {
        model.gravity = g;
    }
    Ok((model, hull))
}

/// Hydrostatic restoring per metre at the stations (database axes): the spring on the deflection and, for
/// [`Hydrostatics::Sectional`], the rotational spring on the section rotation.
#[derive(Debug, Clone, PartialEq)]
pub struct HydrostaticSprings {
    /// c(x), N/m per m.
    pub heave: Vec<f64>,
    /// k_r(x) = rho g S(x) (z_B - z_G), N m/rad per m.
    pub rotational: Option<Vec<f64>>,
    /// (z_B - z_G) of the rotational spring, m.
    pub lever: Option<f64>,
    pub note: Option<String>,
}

/// Hydrostatic restoring per metre at the stations (database axes).
pub fn hydrostatic_per_metre(
    kind: Hydrostatics,
    st: &StationTable,
    db: &HydroDatabase,
    rho: f64,
) -> Result<HydrostaticSprings> {
    let strip: Vec<f64> = st.breadth.iter().map(|b| rho * db.g * b).collect();
    let plain = |note: Option<String>| HydrostaticSprings {
        heave: strip.clone(),
        rotational: None,
        lever: None,
        note,
    };
    match kind {
        Hydrostatics::Strip => Ok(plain(None)),
        Hydrostatics::Sectional => {
            let Some(c) = db.hydrostatic.as_ref() else {
                return Ok(plain(Some(
                    "hydrostatics: the database has no hydrostatic stiffness (.hst), so C55 keeps rho g int b x^2 dx \
                     alone (no rho g V (z_B - z_G) term)"
                        .into(),
                )));
            };
            // C55 = rho g int b x^2 dx + rho g V (z_B - z_G) (the waterplane's second moment plus the couple of
            // weight and buoyancy on a rotated section); the second term as rho g S(x) (z_B - z_G) per metre
            // with the lever uniform along the hull.
            let m = crate::distribution::Distribution::linear(&st.x, &strip).raw_moments();
            // The lever belongs to the hull the database was computed for: a station table whose waterplane
            // is not the database's (C33 more than 5 % off) keeps the strip rule.
            let off = (m[0] - c[2][2]) / c[2][2];
            if !(off.abs() <= 0.05) {
                return Ok(plain(Some(format!(
                    "hydrostatics: the station table's rho g int b dx is {:+.1} % off the database's C33, so the \
                     database's C55 does not describe this hull: no rotational spring (as \"strip\")",
                    100.0 * off
                ))));
            }
            let s = st.section_areas();
            let v = crate::distribution::Distribution::linear(&st.x, &s).raw_moments()[0];
            let lever = (c[4][4] - m[2]) / (rho * db.g * v);
            if !lever.is_finite() {
                return Ok(plain(Some(
                    "hydrostatics: no submerged volume for the rotational spring; C55 as strip"
                        .into(),
                )));
            }
            let note = format!(
                "hydrostatics: rho g b(x) plus the sectional rotational spring rho g S(x) (z_B - z_G) with z_B - z_G = {lever:.3} m from the database's C55"
            );
            Ok(HydrostaticSprings {
                heave: strip,
                rotational: Some(s.iter().map(|s| rho * db.g * s * lever).collect()),
                lever: Some(lever),
                note: Some(note),
            })
        }
        Hydrostatics::Fit => {
            let c = db.hydrostatic.as_ref().ok_or_else(|| {
                VesselError::input(
                    "vessel.hydrostatics",
                    "\"fit\" needs the database's hydrostatic stiffness (.hst)",
                )
            })?;
            let fit = match_supplied(
                "hydrostatic stiffness",
                &st.x,
                &strip,
                HeaveMoments::from_matrix6(c),
                &FitOptions::default(),
            )
            .map_err(|e| VesselError::solve("vessel.hydrostatics = \"fit\"", e))?;
            let note = format!(
                "hydrostatics: rho g b(x) tilted to the database's C33, C35, C55 (shape alone missed them by {:.2e} relative)",
                fit.shape_residuals.max_abs()
            );
            Ok(HydrostaticSprings {
                heave: fit.distribution.per_metre,
                rotational: None,
                lever: None,
                note: Some(note),
            })
        }
    }
}

/// The stations on the hull beam (x_beam = x_db + origin) with the end stations snapped onto the beam ends:
/// [`add_still_water`] checks that they agree within a millionth of the length.
fn stations_on_beam(st: &StationTable, origin: f64, length: f64) -> Vec<f64> {
    let mut xs: Vec<f64> = st.x.iter().map(|x| x + origin).collect();
    let last = xs.len() - 1;
    xs[0] = 0.0;
    xs[last] = length;
    xs
}

/// Adds ballast per metre at the stations (database axes) to the hull beam: mass moving in u and w, linear
/// between stations, and its weight.
pub fn add_ballast(
    model: &mut Model,
    hull: &str,
    origin: f64,
    st: &StationTable,
    per_metre: &[f64],
    g: f64,
) {
    let length = model.beam(hull).map(|b| b.length).expect("hull beam");
    let xs = stations_on_beam(st, origin, length);
    let last = xs.len() - 1;
    for dof in [Dof::W, Dof::U] {
        model.add_foundation(Foundation {
            name: format!(
                "{}{}",
                crate::loading::BALLAST_FOUNDATION,
                if dof == Dof::W { "w" } else { "u" }
            ),
            beam: hull.into(),
            dof,
            stations: xs.clone(),
            stiffness: vec![],
            damping: vec![],
            mass: per_metre.to_vec(),
        });
    }
    // The foundation mass carries no weight under gravity: its weight as a distributed load.
    for i in 0..last {
        model.add_distributed_load(
            hull,
            xs[i],
            xs[i + 1],
            Dof::W,
            -g * per_metre[i],
            -g * per_metre[i + 1],
        );
    }
}

/// True when the model restrains the hull beam's axial motion (a support or a prescribed u on it).
pub fn restrains_surge(model: &Model, hull: &str) -> bool {
    model
        .supports
        .iter()
        .any(|s| s.at.beam == hull && s.kind.dofs().contains(&Dof::U))
        || model
            .prescribed
            .iter()
            .any(|p| p.at.beam == hull && p.dof == Dof::U)
}

/// Adds buoyancy, the hydrostatic foundation, the surge restraint and mesh points to the model.
/// `origin`: x on the hull beam of the database reference point.
#[allow(clippy::too_many_arguments)]
pub fn add_still_water(
    model: &mut Model,
    hull: &str,
    origin: f64,
    st: &StationTable,
    springs: &HydrostaticSprings,
    rho: f64,
    g: f64,
    mesh_points_db: &[f64],
) -> Result<()> {
    let length = model.beam(hull).map(|b| b.length).expect("hull beam");
    let xb: Vec<f64> = st.x.iter().map(|x| x + origin).collect();
    let tol = 1e-6 * length;
    let (s0, s1) = (xb[0], xb[xb.len() - 1]);
    if (s0).abs() > tol || (s1 - length).abs() > tol {
        return Err(VesselError::input(
            "vessel.stations",
            format!(
                "the stations cover x = {:.6} to {:.6} m on the hull beam '{hull}' (x_db {} to {} with origin {origin}), \
                 but the beam spans 0 to {length} m: the stations must cover the hull from end to end",
                s0,
                s1,
                st.x[0],
                st.x[st.x.len() - 1]
            ),
        ));
    }
    let xs = stations_on_beam(st, origin, length);
    let last = xs.len() - 1;
    model.add_foundation(Foundation {
        name: "hydrostatic restoring".into(),
        beam: hull.into(),
        dof: Dof::W,
        stations: xs.clone(),
        stiffness: springs.heave.clone(),
        damping: vec![],
        mass: vec![],
    });
    if let Some(kr) = &springs.rotational {
        model.add_foundation(Foundation {
            name: "hydrostatic rotation".into(),
            beam: hull.into(),
            dof: Dof::Theta,
            stations: xs.clone(),
            stiffness: kr.clone(),
            damping: vec![],
            mass: vec![],
        });
    }
    // Buoyancy rho g S per metre, linear between stations (the sectional area curve between stations).
    for i in 0..last {
        let q0 = rho * g * st.section_area(i);
        let q1 = rho * g * st.section_area(i + 1);
        model.add_distributed_load(hull, xs[i], xs[i + 1], Dof::W, q0, q1);
    }
    if !restrains_surge(model, hull) {
        // Surge has no restoring: hold the hull's axial motion at the reference point.
        model.add_prescribed(At::new(hull, origin), Dof::U, 0.0);
    }
    model.add_mesh_point(At::new(hull, origin));
    model.add_mesh_point(At::new(hull, 0.5 * length));
    for &x in mesh_points_db {
        let xb = (x + origin).clamp(0.0, length);
        model.add_mesh_point(At::new(hull, xb));
    }
    Ok(())
}
