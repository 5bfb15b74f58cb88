//! A rigid-body hydrodynamic database: A(w), B(w), C, excitation, optional RAOs and mass matrix.
//!
//! Stored in the project's conventions (architecture doc) exactly as `shipcargo_hydro::HydroDatabase`
//! holds them: SI units, 6 DOFs surge, sway, heave, roll, pitch, yaw about `reference_point`,
//! [i, j] = force i due to motion j, complex amplitudes with the e^{+i w t} time dependence
//! (x(t) = Re(X e^{i w t})), heading = direction the waves travel (pi = head seas), excitation and RAOs
//! per unit wave amplitude with the phase of the incident elevation at the origin. Entries of DOFs the
//! source did not provide are zero and flagged false in the `dof_present` attribute of the group (radiation
//! data) or of the complex dataset (excitation, RAOs).

use crate::error::{invalid, schema, Result, StoreError};
use crate::h5util::{
    check_shape, get_attr_map, get_f64_list, get_scalar, get_str, get_str_list, read_ds,
    set_attr_map, set_f64_list, set_scalar, set_str, set_str_list, write_ds, AttrValue,
};
use crate::record::{Record, TAG_ATTRS};
use hdf5::{Group, Location};
use ndarray::{Array1, Array2, Array3};
use num_complex::Complex64;
use shipcargo_hydro::{HydroDatabase, Matrix6, Provenance, WaveResponse};
use std::collections::BTreeMap;

pub use shipcargo_hydro::DOF_NAMES;

/// A complex quantity per heading, frequency and DOF, with the DOFs that carry data.
#[derive(Clone, Debug, PartialEq)]
pub struct WaveRecord {
    /// (n_h, n_w, 6).
    pub values: Array3<Complex64>,
    pub dof_present: [bool; 6],
}

/// The hydrodynamic database as stored.
#[derive(Clone, Debug, PartialEq)]
pub struct HydroRecord {
    /// Wave circular frequencies, rad/s, ascending, (n_w,).
    pub omega: Array1<f64>,
    /// Wave headings, rad (direction the waves travel; pi = head seas), (n_h,).
    pub heading: Array1<f64>,
    /// DOFs covered by the radiation data.
    pub dof_present: [bool; 6],
    /// Added mass A(w), (n_w, 6, 6).
    pub added_mass: Array3<f64>,
    /// Radiation damping B(w), (n_w, 6, 6).
    pub damping: Array3<f64>,
    /// Added mass at zero frequency, (6, 6), when given.
    pub added_mass_zero: Option<Array2<f64>>,
    /// Added mass at infinite frequency, (6, 6), when given.
    pub added_mass_infinite: Option<Array2<f64>>,
    /// Hydrostatic restoring matrix C, (6, 6), when given.
    pub hydrostatic: Option<Array2<f64>>,
    /// Total wave excitation per unit wave amplitude.
    pub excitation: Option<WaveRecord>,
    pub froude_krylov: Option<WaveRecord>,
    pub diffraction: Option<WaveRecord>,
    /// The source's own motion RAOs.
    pub rao: Option<WaveRecord>,
    /// Rigid-body mass matrix about the reference point, (6, 6), when given.
    pub mass_matrix: Option<Array2<f64>>,
    /// Reference point of the 6 DOFs, m.
    pub reference_point: [f64; 3],
    /// Water density, kg/m^3.
    pub rho: f64,
    /// Gravitational acceleration, m/s^2.
    pub gravity: f64,
    /// Water depth, m; `None` = infinite (stored as `inf`).
    pub water_depth: Option<f64>,
    /// Source format (`wamit`, `csv`, `arrays`, ...), files and conversion notes.
    pub source_format: String,
    pub source_files: Vec<String>,
    pub source_notes: Vec<String>,
    /// Anything else (panel count, program version, ...).
    pub metadata: BTreeMap<String, AttrValue>,
}

const HYDRO_RESERVED: &[&str] = &[
    "dof_names",
    "dof_present",
    "reference_point",
    "rho",
    "gravity",
    "water_depth",
    "source_format",
    "source_files",
    "source_notes",
    "time_convention",
    "heading_convention",
    "matrix_convention",
];

const MASS_UNITS: &str = "kg | kg m | kg m^2";
const MASS_BLOCKS: &str =
    "translation-translation kg; translation-rotation kg m; rotation-rotation kg m^2";

fn set_mask(loc: &Location, mask: &[bool; 6]) -> Result<()> {
    let arr = Array1::from(mask.to_vec());
    loc.new_attr_builder()
        .with_data(&arr)
        .create("dof_present")
        .map(|_| ())
        .map_err(|source| StoreError::Hdf5 {
            context: format!("writing attribute {}@dof_present", loc.name()),
            source,
        })
}

fn get_mask(loc: &Location) -> Result<[bool; 6]> {
    let v: Vec<bool> = loc
        .attr("dof_present")
        .and_then(|a| a.read_raw())
        .map_err(|_| schema(loc.name(), "missing or unreadable attribute 'dof_present'"))?;
    v.try_into()
        .map_err(|_| schema(loc.name(), "dof_present must have 6 entries"))
}

fn write_wave(
    g: &Group,
    name: &str,
    w: &Option<WaveRecord>,
    units: &str,
    description: &str,
) -> Result<()> {
    if let Some(w) = w {
        let ds = write_ds(g, name, &w.values, units, description)?;
        set_mask(&ds, &w.dof_present)?;
    }
    Ok(())
}

fn read_wave(g: &Group, name: &str) -> Result<Option<WaveRecord>> {
    if !g.link_exists(name) {
        return Ok(None);
    }
    let values = read_ds(g, name)?;
    let ds = g
        .dataset(name)
        .map_err(|_| schema(format!("{}/{name}", g.name()), "missing dataset"))?;
    Ok(Some(WaveRecord {
        values,
        dof_present: get_mask(&ds)?,
    }))
}

impl Record for HydroRecord {
    const KIND: &'static str = "hydro_database";

    fn validate(&self) -> Result<()> {
        let nw = self.omega.len();
        let nh = self.heading.len();
        check_shape("hydro.added_mass", self.added_mass.shape(), &[nw, 6, 6])?;
        check_shape("hydro.damping", self.damping.shape(), &[nw, 6, 6])?;
        for (name, m) in [
            ("hydro.added_mass_zero", &self.added_mass_zero),
            ("hydro.added_mass_infinite", &self.added_mass_infinite),
            ("hydro.hydrostatic", &self.hydrostatic),
            ("hydro.mass_matrix", &self.mass_matrix),
        ] {
            if let Some(m) = m {
                check_shape(name, m.shape(), &[6, 6])?;
            }
        }
        for (name, x) in [
            ("hydro.excitation", &self.excitation),
            ("hydro.froude_krylov", &self.froude_krylov),
            ("hydro.diffraction", &self.diffraction),
            ("hydro.rao", &self.rao),
        ] {
            if let Some(x) = x {
                check_shape(name, x.values.shape(), &[nh, nw, 6])?;
            }
        }
        let positive = |x: f64| x > 0.0; // false for NaN too
        if !positive(self.rho) || !positive(self.gravity) || !self.water_depth.is_none_or(positive)
        {
            return Err(invalid(
                "hydro.rho/gravity/water_depth",
                format!(
                    "must be positive (rho = {}, gravity = {}, water_depth = {:?})",
                    self.rho, self.gravity, self.water_depth
                ),
            ));
        }
        Ok(())
    }

    fn write_body(&self, g: &Group) -> Result<()> {
        let dofs: Vec<String> = DOF_NAMES.iter().map(|s| s.to_string()).collect();
        set_str_list(g, "dof_names", &dofs)?;
        set_mask(g, &self.dof_present)?;
        set_f64_list(g, "reference_point", &self.reference_point)?;
        set_scalar(g, "rho", self.rho)?;
        set_scalar(g, "gravity", self.gravity)?;
        set_scalar(g, "water_depth", self.water_depth.unwrap_or(f64::INFINITY))?;
        set_str(g, "source_format", &self.source_format)?;
        set_str_list(g, "source_files", &self.source_files)?;
        set_str_list(g, "source_notes", &self.source_notes)?;
        set_str(
            g,
            "time_convention",
            "complex amplitudes X with x(t) = Re(X exp(+i omega t)); per unit wave amplitude, \
             phase of the incident elevation at the origin",
        )?;
        set_str(
            g,
            "heading_convention",
            "heading = direction the waves travel, rad; 0 = following seas, pi = head seas (bow at +x)",
        )?;
        set_str(
            g,
            "matrix_convention",
            "[i, j] = force i due to motion j; DOFs surge, sway, heave, roll, pitch, yaw about \
             reference_point; rotations right-handed (positive pitch = bow down); absent DOFs are 0 \
             and false in dof_present",
        )?;
        set_attr_map(g, &self.metadata, &[TAG_ATTRS, HYDRO_RESERVED].concat())?;

        write_ds(g, "omega", &self.omega, "rad/s", "wave circular frequency")?;
        write_ds(
            g,
            "heading",
            &self.heading,
            "rad",
            "wave heading (direction of travel)",
        )?;
        let am = write_ds(
            g,
            "added_mass",
            &self.added_mass,
            MASS_UNITS,
            "added mass A(omega), dims (omega, force dof i, motion dof j)",
        )?;
        set_str(&am, "units_by_block", MASS_BLOCKS)?;
        let b = write_ds(
            g,
            "damping",
            &self.damping,
            "N s/m | N s | N m s",
            "radiation damping B(omega), dims (omega, force dof i, motion dof j)",
        )?;
        set_str(
            &b,
            "units_by_block",
            "translation-translation N s/m; translation-rotation N s; rotation-rotation N m s",
        )?;
        if let Some(c) = &self.hydrostatic {
            let c = write_ds(
                g,
                "hydrostatic",
                c,
                "N/m | N | N m",
                "hydrostatic restoring matrix C, dims (force dof i, motion dof j)",
            )?;
            set_str(
                &c,
                "units_by_block",
                "translation-translation N/m; translation-rotation N (per rad); rotation-rotation N m (per rad)",
            )?;
        }
        for (name, m, d) in [
            (
                "added_mass_zero_frequency",
                &self.added_mass_zero,
                "added mass at omega = 0",
            ),
            (
                "added_mass_infinite_frequency",
                &self.added_mass_infinite,
                "added mass as omega -> infinity",
            ),
            (
                "mass_matrix",
                &self.mass_matrix,
                "rigid-body mass matrix about reference_point",
            ),
        ] {
            if let Some(m) = m {
                let ds = write_ds(g, name, m, MASS_UNITS, d)?;
                set_str(&ds, "units_by_block", MASS_BLOCKS)?;
            }
        }
        let force = "N/m | N m/m";
        write_wave(
            g,
            "excitation",
            &self.excitation,
            force,
            "total wave excitation per unit wave amplitude, dims (heading, omega, dof)",
        )?;
        write_wave(
            g,
            "froude_krylov",
            &self.froude_krylov,
            force,
            "Froude-Krylov part of the excitation, dims (heading, omega, dof)",
        )?;
        write_wave(
            g,
            "diffraction",
            &self.diffraction,
            force,
            "diffraction part of the excitation, dims (heading, omega, dof)",
        )?;
        write_wave(
            g,
            "rao",
            &self.rao,
            "m/m | rad/m",
            "motion response amplitude operator of the source, dims (heading, omega, dof)",
        )?;
        Ok(())
    }

    fn read_body(g: &Group) -> Result<Self> {
        let rp = get_f64_list(g, "reference_point")?;
        let reference_point: [f64; 3] = rp
            .try_into()
            .map_err(|_| schema(g.name(), "reference_point must have 3 entries"))?;
        let depth: f64 = get_scalar(g, "water_depth")?;
        let rec = HydroRecord {
            omega: read_ds(g, "omega")?,
            heading: read_ds(g, "heading")?,
            dof_present: get_mask(g)?,
            added_mass: read_ds(g, "added_mass")?,
            damping: read_ds(g, "damping")?,
            added_mass_zero: crate::h5util::read_opt_ds(g, "added_mass_zero_frequency")?,
            added_mass_infinite: crate::h5util::read_opt_ds(g, "added_mass_infinite_frequency")?,
            hydrostatic: crate::h5util::read_opt_ds(g, "hydrostatic")?,
            excitation: read_wave(g, "excitation")?,
            froude_krylov: read_wave(g, "froude_krylov")?,
            diffraction: read_wave(g, "diffraction")?,
            rao: read_wave(g, "rao")?,
            mass_matrix: crate::h5util::read_opt_ds(g, "mass_matrix")?,
            reference_point,
            rho: get_scalar(g, "rho")?,
            gravity: get_scalar(g, "gravity")?,
            water_depth: if depth.is_infinite() {
                None
            } else {
                Some(depth)
            },
            source_format: get_str(g, "source_format")?,
            source_files: get_str_list(g, "source_files")?,
            source_notes: get_str_list(g, "source_notes")?,
            metadata: get_attr_map(g, &[TAG_ATTRS, HYDRO_RESERVED].concat())?,
        };
        rec.validate()
            .map_err(|e| schema(g.name(), e.to_string()))?;
        Ok(rec)
    }
}

fn m6_to_array(m: &Matrix6) -> Array2<f64> {
    Array2::from_shape_fn((6, 6), |(i, j)| m[i][j])
}

fn array_to_m6(a: &Array2<f64>) -> Matrix6 {
    let mut m = [[0.0; 6]; 6];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = a[[i, j]];
        }
    }
    m
}

fn wave_to_record(w: &WaveResponse, nw: usize) -> WaveRecord {
    let nh = w.values.len();
    WaveRecord {
        values: Array3::from_shape_fn((nh, nw, 6), |(h, k, d)| w.values[h][k][d]),
        dof_present: w.dofs,
    }
}

fn record_to_wave(w: &WaveRecord) -> WaveResponse {
    let (nh, nw, _) = w.values.dim();
    WaveResponse {
        dofs: w.dof_present,
        values: (0..nh)
            .map(|h| {
                (0..nw)
                    .map(|k| std::array::from_fn(|d| w.values[[h, k, d]]))
                    .collect()
            })
            .collect(),
    }
}

impl From<&HydroDatabase> for HydroRecord {
    fn from(db: &HydroDatabase) -> Self {
        let nw = db.omega.len();
        let stack =
            |ms: &[Matrix6]| Array3::from_shape_fn((ms.len(), 6, 6), |(k, i, j)| ms[k][i][j]);
        HydroRecord {
            omega: Array1::from(db.omega.clone()),
            heading: Array1::from(db.heading.clone()),
            dof_present: db.dofs,
            added_mass: stack(&db.added_mass),
            damping: stack(&db.damping),
            added_mass_zero: db.added_mass_zero.as_ref().map(m6_to_array),
            added_mass_infinite: db.added_mass_infinite.as_ref().map(m6_to_array),
            hydrostatic: db.hydrostatic.as_ref().map(m6_to_array),
            excitation: db.excitation.as_ref().map(|w| wave_to_record(w, nw)),
            froude_krylov: db.froude_krylov.as_ref().map(|w| wave_to_record(w, nw)),
            diffraction: db.diffraction.as_ref().map(|w| wave_to_record(w, nw)),
            rao: db.rao.as_ref().map(|w| wave_to_record(w, nw)),
            mass_matrix: db.mass.as_ref().map(m6_to_array),
            reference_point: db.reference_point,
            rho: db.rho,
            gravity: db.g,
            water_depth: db.depth,
            source_format: db.provenance.format.clone(),
            source_files: db.provenance.files.clone(),
            source_notes: db.provenance.notes.clone(),
            metadata: BTreeMap::new(),
        }
    }
}

impl HydroRecord {
    /// Rebuilds the hydro crate's database (validated by it). `metadata` has no counterpart there and is
    /// dropped.
    pub fn to_database(&self) -> Result<HydroDatabase> {
        self.validate()?;
        let nw = self.omega.len();
        let db = HydroDatabase {
            omega: self.omega.to_vec(),
            heading: self.heading.to_vec(),
            dofs: self.dof_present,
            added_mass: (0..nw)
                .map(|k| array_to_m6(&self.added_mass.index_axis(ndarray::Axis(0), k).to_owned()))
                .collect(),
            damping: (0..nw)
                .map(|k| array_to_m6(&self.damping.index_axis(ndarray::Axis(0), k).to_owned()))
                .collect(),
            added_mass_zero: self.added_mass_zero.as_ref().map(array_to_m6),
            added_mass_infinite: self.added_mass_infinite.as_ref().map(array_to_m6),
            hydrostatic: self.hydrostatic.as_ref().map(array_to_m6),
            excitation: self.excitation.as_ref().map(record_to_wave),
            froude_krylov: self.froude_krylov.as_ref().map(record_to_wave),
            diffraction: self.diffraction.as_ref().map(record_to_wave),
            rao: self.rao.as_ref().map(record_to_wave),
            mass: self.mass_matrix.as_ref().map(array_to_m6),
            reference_point: self.reference_point,
            rho: self.rho,
            g: self.gravity,
            depth: self.water_depth,
            provenance: Provenance {
                format: self.source_format.clone(),
                files: self.source_files.clone(),
                notes: self.source_notes.clone(),
            },
        };
        db.validate()
            .map_err(|e| invalid("hydro database", e.to_string()))?;
        Ok(db)
    }
}

/// Saves a hydro crate database as a single-object HDF5 file (atomic).
pub fn save_hydro_database(path: impl AsRef<std::path::Path>, db: &HydroDatabase) -> Result<()> {
    HydroRecord::from(db).save(path)
}

/// Loads a database written by [`save_hydro_database`] (or any `hydro_database` file).
pub fn load_hydro_database(path: impl AsRef<std::path::Path>) -> Result<HydroDatabase> {
    HydroRecord::load(path)?.to_database()
}
