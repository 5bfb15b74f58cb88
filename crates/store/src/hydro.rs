//! A rigid-body hydrodynamic database: A(w), B(w), C, excitation, optional RAOs and mass matrix.
//!
//! Stored in the project's conventions (architecture doc): SI units, 6 DOFs surge, sway, heave, roll,
//! pitch, yaw about `reference_point`, [i, j] = force i due to motion j, complex amplitudes with the
//! e^{+i w t} time dependence (x(t) = Re(X e^{i w t})), heading = direction the waves travel (pi = head
//! seas), excitation and RAOs per unit wave amplitude. DOFs the source did not provide are NaN and
//! flagged false in `dof_present`.

use crate::error::{invalid, Result};
use crate::h5util::{
    check_shape, get_attr_map, get_scalar, get_str, read_ds, read_opt_ds, set_attr_map, set_scalar,
    set_str, set_str_list, write_ds, AttrValue,
};
use crate::record::{Record, TAG_ATTRS};
use hdf5::Group;
use ndarray::{Array1, Array2, Array3};
use num_complex::Complex64;
use std::collections::BTreeMap;

pub const DOF_NAMES: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];

/// The hydrodynamic database as stored.
#[derive(Clone, Debug, PartialEq)]
pub struct HydroRecord {
    /// Wave circular frequencies, rad/s, ascending, (n_w,).
    pub omega: Array1<f64>,
    /// Wave headings, rad (direction the waves travel; pi = head seas), (n_h,).
    pub heading: Array1<f64>,
    /// Added mass A(w), (n_w, 6, 6).
    pub added_mass: Array3<f64>,
    /// Radiation damping B(w), (n_w, 6, 6).
    pub damping: Array3<f64>,
    /// Hydrostatic restoring matrix C, (6, 6).
    pub hydrostatic: Array2<f64>,
    /// Wave excitation per unit wave amplitude, complex, e^{+i w t}, (n_h, n_w, 6).
    pub excitation: Array3<Complex64>,
    /// Added mass at zero frequency, (6, 6), when given.
    pub added_mass_zero: Option<Array2<f64>>,
    /// Added mass at infinite frequency, (6, 6), when given.
    pub added_mass_infinite: Option<Array2<f64>>,
    /// Froude-Krylov part of the excitation, (n_h, n_w, 6), when given.
    pub froude_krylov: Option<Array3<Complex64>>,
    /// Diffraction part of the excitation, (n_h, n_w, 6), when given.
    pub diffraction: Option<Array3<Complex64>>,
    /// Motion RAOs per unit wave amplitude, (n_h, n_w, 6), when given.
    pub rao: Option<Array3<Complex64>>,
    /// Rigid-body mass matrix about the reference point, (6, 6), when given.
    pub mass_matrix: Option<Array2<f64>>,
    /// Which of the 6 DOFs the source provided.
    pub dof_present: [bool; 6],
    /// Reference point of the 6 DOFs, m.
    pub reference_point: [f64; 3],
    /// Water density, kg/m^3.
    pub rho: f64,
    /// Gravitational acceleration, m/s^2.
    pub gravity: f64,
    /// Water depth, m; infinite for deep water.
    pub water_depth: f64,
    /// Where the data came from (file names, program).
    pub source: String,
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
    "source",
    "time_convention",
    "heading_convention",
    "matrix_convention",
];

impl Record for HydroRecord {
    const KIND: &'static str = "hydro_database";

    fn validate(&self) -> Result<()> {
        let nw = self.omega.len();
        let nh = self.heading.len();
        check_shape("hydro.added_mass", self.added_mass.shape(), &[nw, 6, 6])?;
        check_shape("hydro.damping", self.damping.shape(), &[nw, 6, 6])?;
        check_shape("hydro.hydrostatic", self.hydrostatic.shape(), &[6, 6])?;
        check_shape("hydro.excitation", self.excitation.shape(), &[nh, nw, 6])?;
        for (name, m) in [
            ("hydro.added_mass_zero", &self.added_mass_zero),
            ("hydro.added_mass_infinite", &self.added_mass_infinite),
            ("hydro.mass_matrix", &self.mass_matrix),
        ] {
            if let Some(m) = m {
                check_shape(name, m.shape(), &[6, 6])?;
            }
        }
        for (name, x) in [
            ("hydro.froude_krylov", &self.froude_krylov),
            ("hydro.diffraction", &self.diffraction),
            ("hydro.rao", &self.rao),
        ] {
            if let Some(x) = x {
                check_shape(name, x.shape(), &[nh, nw, 6])?;
            }
        }
        let positive = |x: f64| x > 0.0; // false for NaN too
        if !positive(self.rho) || !positive(self.gravity) || !positive(self.water_depth) {
            return Err(invalid(
                "hydro.rho/gravity/water_depth",
                format!(
                    "must be positive (rho = {}, gravity = {}, water_depth = {})",
                    self.rho, self.gravity, self.water_depth
                ),
            ));
        }
        Ok(())
    }

    fn write_body(&self, g: &Group) -> Result<()> {
        let dofs: Vec<String> = DOF_NAMES.iter().map(|s| s.to_string()).collect();
        set_str_list(g, "dof_names", &dofs)?;
        let present = ndarray::Array1::from(self.dof_present.to_vec());
        g.new_attr_builder()
            .with_data(&present)
            .create("dof_present")
            .map_err(|source| crate::error::StoreError::Hdf5 {
                context: format!("writing attribute {}@dof_present", g.name()),
                source,
            })?;
        crate::h5util::set_f64_list(g, "reference_point", &self.reference_point)?;
        set_scalar(g, "rho", self.rho)?;
        set_scalar(g, "gravity", self.gravity)?;
        set_scalar(g, "water_depth", self.water_depth)?;
        set_str(g, "source", &self.source)?;
        set_str(
            g,
            "time_convention",
            "complex amplitudes X with x(t) = Re(X exp(+i omega t)); per unit wave amplitude",
        )?;
        set_str(
            g,
            "heading_convention",
            "heading = direction the waves travel, rad; pi = head seas (bow at +x)",
        )?;
        set_str(
            g,
            "matrix_convention",
            "[i, j] = force i due to motion j; DOFs surge, sway, heave, roll, pitch, yaw about reference_point; \
             rotations right-handed (positive pitch = bow down)",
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
            "SI (kg, kg m, kg m^2)",
            "added mass A(omega), dims (omega, i, j)",
        )?;
        set_str(
            &am,
            "units_by_block",
            "translation-translation kg; translation-rotation kg m; rotation-rotation kg m^2",
        )?;
        let b = write_ds(
            g,
            "damping",
            &self.damping,
            "SI (N s/m, N s, N m s)",
            "radiation damping B(omega), dims (omega, i, j)",
        )?;
        set_str(
            &b,
            "units_by_block",
            "translation-translation N s/m; translation-rotation N s; rotation-rotation N m s",
        )?;
        let c = write_ds(
            g,
            "hydrostatic",
            &self.hydrostatic,
            "SI (N/m, N, N m)",
            "hydrostatic restoring C, dims (i, j)",
        )?;
        set_str(
            &c,
            "units_by_block",
            "translation-translation N/m; translation-rotation N; rotation-rotation N m",
        )?;
        let ex = write_ds(
            g,
            "excitation",
            &self.excitation,
            "N/m, N m/m",
            "wave excitation per unit wave amplitude, dims (heading, omega, dof)",
        )?;
        set_str(
            &ex,
            "units_by_block",
            "forces N/m, moments N m/m (per metre of wave amplitude)",
        )?;
        if let Some(m) = &self.added_mass_zero {
            write_ds(
                g,
                "added_mass_zero_frequency",
                m,
                "SI (kg, kg m, kg m^2)",
                "added mass at omega = 0",
            )?;
        }
        if let Some(m) = &self.added_mass_infinite {
            write_ds(
                g,
                "added_mass_infinite_frequency",
                m,
                "SI (kg, kg m, kg m^2)",
                "added mass at omega -> infinity",
            )?;
        }
        if let Some(x) = &self.froude_krylov {
            write_ds(
                g,
                "froude_krylov",
                x,
                "N/m, N m/m",
                "Froude-Krylov part of the excitation, dims (heading, omega, dof)",
            )?;
        }
        if let Some(x) = &self.diffraction {
            write_ds(
                g,
                "diffraction",
                x,
                "N/m, N m/m",
                "diffraction part of the excitation, dims (heading, omega, dof)",
            )?;
        }
        if let Some(x) = &self.rao {
            write_ds(
                g,
                "rao",
                x,
                "m/m, rad/m",
                "motion response amplitude operator, dims (heading, omega, dof)",
            )?;
        }
        if let Some(m) = &self.mass_matrix {
            write_ds(
                g,
                "mass_matrix",
                m,
                "SI (kg, kg m, kg m^2)",
                "rigid-body mass matrix about reference_point",
            )?;
        }
        Ok(())
    }

    fn read_body(g: &Group) -> Result<Self> {
        let present: Vec<bool> =
            g.attr("dof_present")
                .and_then(|a| a.read_raw())
                .map_err(|_| {
                    crate::error::schema(g.name(), "missing or unreadable attribute 'dof_present'")
                })?;
        let dof_present: [bool; 6] = present
            .try_into()
            .map_err(|_| crate::error::schema(g.name(), "dof_present must have 6 entries"))?;
        let rp = crate::h5util::get_f64_list(g, "reference_point")?;
        let reference_point: [f64; 3] = rp
            .try_into()
            .map_err(|_| crate::error::schema(g.name(), "reference_point must have 3 entries"))?;
        let rec = HydroRecord {
            omega: read_ds(g, "omega")?,
            heading: read_ds(g, "heading")?,
            added_mass: read_ds(g, "added_mass")?,
            damping: read_ds(g, "damping")?,
            hydrostatic: read_ds(g, "hydrostatic")?,
            excitation: read_ds(g, "excitation")?,
            added_mass_zero: read_opt_ds(g, "added_mass_zero_frequency")?,
            added_mass_infinite: read_opt_ds(g, "added_mass_infinite_frequency")?,
            froude_krylov: read_opt_ds(g, "froude_krylov")?,
            diffraction: read_opt_ds(g, "diffraction")?,
            rao: read_opt_ds(g, "rao")?,
            mass_matrix: read_opt_ds(g, "mass_matrix")?,
            dof_present,
            reference_point,
            rho: get_scalar(g, "rho")?,
            gravity: get_scalar(g, "gravity")?,
            water_depth: get_scalar(g, "water_depth")?,
            source: get_str(g, "source")?,
            metadata: get_attr_map(g, &[TAG_ATTRS, HYDRO_RESERVED].concat())?,
        };
        rec.validate()
            .map_err(|e| crate::error::schema(g.name(), e.to_string()))?;
        Ok(rec)
    }
}
