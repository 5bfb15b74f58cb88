//! Hydrodynamic database bindings: readers, array constructor (Capytaine route), numpy views, RAOs,
//! sectional fits, pressure distributions and HDF5 storage.

use crate::errors::{hydro_error, input_error, json_error, store_error};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;
use shipcargo_hydro::fit::{fit_heave_distributions, FitOptions, HeaveMoments};
use shipcargo_hydro::pressure::{pressure_distribution, PressureVariant, StationTable};
use shipcargo_hydro::waves::{wave_number, WaterDepth};
use shipcargo_hydro::{
    rigid_body_rao, DatabaseArrays, Extrapolation, Format, HydroDatabase, Interpolation,
    LoadOptions, MassProperties, Matrix6, WamitOptions, WaveResponse,
};
use shipcargo_store::ndarray::{Array1, Array2, Array3};
use shipcargo_store::num_complex::Complex64;
use std::path::PathBuf;

fn m6<'py>(py: Python<'py>, m: &Matrix6) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((6, 6), |(i, j)| m[i][j]).into_pyarray(py)
}

fn stack<'py>(py: Python<'py>, ms: &[Matrix6]) -> Bound<'py, PyArray3<f64>> {
    Array3::from_shape_fn((ms.len(), 6, 6), |(k, i, j)| ms[k][i][j]).into_pyarray(py)
}

fn wave<'py>(py: Python<'py>, w: &WaveResponse, nw: usize) -> Bound<'py, PyArray3<Complex64>> {
    let nh = w.values.len();
    Array3::from_shape_fn((nh, nw, 6), |(h, k, d)| w.values[h][k][d]).into_pyarray(py)
}

fn interp(extrapolate: bool) -> Interpolation {
    Interpolation {
        extrapolation: if extrapolate {
            Extrapolation::HoldEnds
        } else {
            Extrapolation::Forbid
        },
        ..Default::default()
    }
}

fn matrix_arg(name: &str, m: Option<Vec<Vec<f64>>>) -> PyResult<Option<Matrix6>> {
    let Some(m) = m else { return Ok(None) };
    if m.len() != 6 || m.iter().any(|r| r.len() != 6) {
        return Err(input_error(
            name,
            format!(
                "{name} must be a 6x6 matrix (surge..yaw), got {} rows",
                m.len()
            ),
        ));
    }
    let mut out = [[0.0; 6]; 6];
    for (i, r) in m.iter().enumerate() {
        out[i].copy_from_slice(r);
    }
    Ok(Some(out))
}

/// (RAO values, solved DOFs, comparison with the source's RAOs as JSON).
type RaoTuple<'py> = (
    Bound<'py, PyArray3<Complex64>>,
    Bound<'py, PyArray1<bool>>,
    Option<String>,
);

/// A hydrodynamic database in SI units and the project's conventions.
#[pyclass(module = "shipcargo._core", name = "HydroDatabase", frozen)]
pub struct PyHydro {
    pub db: HydroDatabase,
}

#[pymethods]
impl PyHydro {
    /// Wave frequencies, rad/s, (n_w,).
    #[getter]
    fn omega<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Array1::from(self.db.omega.clone()).into_pyarray(py)
    }
    /// Headings, rad (direction the waves travel; pi = head seas), (n_h,).
    #[getter]
    fn heading<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Array1::from(self.db.heading.clone()).into_pyarray(py)
    }
    /// DOFs with radiation data (surge, sway, heave, roll, pitch, yaw), (6,) bool.
    #[getter]
    fn dofs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        Array1::from(self.db.dofs.to_vec()).into_pyarray(py)
    }
    /// Added mass A(w), (n_w, 6, 6); [k, i, j] = force i due to motion j.
    #[getter]
    fn added_mass<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        stack(py, &self.db.added_mass)
    }
    /// Radiation damping B(w), (n_w, 6, 6).
    #[getter]
    fn damping<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        stack(py, &self.db.damping)
    }
    #[getter]
    fn added_mass_zero<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.db.added_mass_zero.as_ref().map(|m| m6(py, m))
    }
    #[getter]
    fn added_mass_infinite<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.db.added_mass_infinite.as_ref().map(|m| m6(py, m))
    }
    /// Hydrostatic restoring matrix C, (6, 6), or None.
    #[getter]
    fn hydrostatic<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.db.hydrostatic.as_ref().map(|m| m6(py, m))
    }
    /// Rigid-body mass matrix from the source, (6, 6), or None.
    #[getter]
    fn mass_matrix<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.db.mass.as_ref().map(|m| m6(py, m))
    }
    /// Wave excitation per unit wave amplitude, complex, e^{+i w t}, (n_h, n_w, 6), or None.
    #[getter]
    fn excitation<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray3<Complex64>>> {
        self.db
            .excitation
            .as_ref()
            .map(|w| wave(py, w, self.db.omega.len()))
    }
    /// DOFs with excitation data, (6,) bool, or None.
    #[getter]
    fn excitation_dofs<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<bool>>> {
        self.db
            .excitation
            .as_ref()
            .map(|w| Array1::from(w.dofs.to_vec()).into_pyarray(py))
    }
    #[getter]
    fn froude_krylov<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray3<Complex64>>> {
        self.db
            .froude_krylov
            .as_ref()
            .map(|w| wave(py, w, self.db.omega.len()))
    }
    #[getter]
    fn diffraction<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray3<Complex64>>> {
        self.db
            .diffraction
            .as_ref()
            .map(|w| wave(py, w, self.db.omega.len()))
    }
    /// The source's own motion RAOs, (n_h, n_w, 6) complex, or None.
    #[getter]
    fn source_rao<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray3<Complex64>>> {
        self.db
            .rao
            .as_ref()
            .map(|w| wave(py, w, self.db.omega.len()))
    }
    /// Reference point of the DOFs, m.
    #[getter]
    fn reference_point(&self) -> [f64; 3] {
        self.db.reference_point
    }
    #[getter]
    fn rho(&self) -> f64 {
        self.db.rho
    }
    #[getter]
    fn g(&self) -> f64 {
        self.db.g
    }
    /// Water depth, m (inf = deep water).
    #[getter]
    fn depth(&self) -> f64 {
        self.db.depth.unwrap_or(f64::INFINITY)
    }
    /// Source format, files and conversion notes, as JSON.
    #[getter]
    fn provenance_json(&self) -> String {
        serde_json::to_string(&self.db.provenance).unwrap_or_default()
    }
    /// The `shipcargo hydro import --json` view of the database.
    fn to_json(&self) -> String {
        self.db.json_view().to_string()
    }

    /// A(w) interpolated linearly, (6, 6).
    #[pyo3(signature = (omega, extrapolate=false))]
    fn added_mass_at<'py>(
        &self,
        py: Python<'py>,
        omega: f64,
        extrapolate: bool,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let m = self
            .db
            .added_mass_at(omega, interp(extrapolate))
            .map_err(|e| hydro_error(e, "omega"))?;
        Ok(m6(py, &m))
    }
    /// B(w) interpolated linearly, (6, 6).
    #[pyo3(signature = (omega, extrapolate=false))]
    fn damping_at<'py>(
        &self,
        py: Python<'py>,
        omega: f64,
        extrapolate: bool,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let m = self
            .db
            .damping_at(omega, interp(extrapolate))
            .map_err(|e| hydro_error(e, "omega"))?;
        Ok(m6(py, &m))
    }
    /// Excitation at (omega, heading), amplitude/unwrapped-phase interpolation, (6,) complex.
    #[pyo3(signature = (omega, heading, extrapolate=false))]
    fn excitation_at<'py>(
        &self,
        py: Python<'py>,
        omega: f64,
        heading: f64,
        extrapolate: bool,
    ) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
        let v = self
            .db
            .excitation_at(omega, heading, interp(extrapolate))
            .map_err(|e| hydro_error(e, "omega"))?;
        Ok(Array1::from(v.to_vec()).into_pyarray(py))
    }

    /// Rigid-body RAOs. Returns (values (n_h, n_w, 6) complex, dofs (6,) bool, comparison JSON or None).
    #[pyo3(signature = (mass_matrix=None, mass_properties_json=None))]
    fn rao<'py>(
        &self,
        py: Python<'py>,
        mass_matrix: Option<Vec<Vec<f64>>>,
        mass_properties_json: Option<&str>,
    ) -> PyResult<RaoTuple<'py>> {
        let mut mp: MassProperties = match mass_properties_json {
            Some(j) => serde_json::from_str(j).map_err(|e| json_error("mass", e))?,
            None => MassProperties::default(),
        };
        if let Some(m) = matrix_arg("mass_matrix", mass_matrix)? {
            mp.matrix = Some(m);
        }
        if mp.matrix.is_none() && mp.mass.is_none() {
            return Err(input_error(
                "mass_matrix",
                "give a 6x6 mass_matrix about the reference point, or mass and centre_of_gravity",
            ));
        }
        let r = rigid_body_rao(&self.db, &mp).map_err(|e| hydro_error(e, "mass_matrix"))?;
        let nw = r.omega.len();
        let cmp = r
            .comparison
            .as_ref()
            .map(|c| serde_json::to_string(c).unwrap_or_default());
        Ok((
            wave(py, &r.rao, nw),
            Array1::from(r.dofs.to_vec()).into_pyarray(py),
            cmp,
        ))
    }

    /// Fits a33, b33, c33 along the hull at `omega` (JSON of the hydro crate's HeaveDistributions).
    #[pyo3(signature = (x, omega, extrapolate=false))]
    fn fit_distributions(&self, x: Vec<f64>, omega: f64, extrapolate: bool) -> PyResult<String> {
        let hydrostatic = self.db.hydrostatic.ok_or_else(|| {
            input_error(
                "database",
                "the database has no hydrostatic matrix (needed for c33)",
            )
        })?;
        let a = self
            .db
            .added_mass_at(omega, interp(extrapolate))
            .map_err(|e| hydro_error(e, "omega"))?;
        let b = self
            .db
            .damping_at(omega, interp(extrapolate))
            .map_err(|e| hydro_error(e, "omega"))?;
        let fit = fit_heave_distributions(
            &x,
            omega,
            HeaveMoments::from_matrix6(&a),
            HeaveMoments::from_matrix6(&b),
            HeaveMoments::from_matrix6(&hydrostatic),
            &FitOptions::default(),
        )
        .map_err(|e| input_error("x", e))?;
        serde_json::to_string(&fit).map_err(|e| json_error("fit", e))
    }

    /// Pressure distribution matched to the heave force (variant "heave") or pitch moment ("pitch") at
    /// (omega, heading); JSON of the hydro crate's PressureDistribution.
    #[pyo3(signature = (x, breadth, draught, omega, heading, variant="heave", extrapolate=false))]
    #[allow(clippy::too_many_arguments)]
    fn pressure_distribution(
        &self,
        x: Vec<f64>,
        breadth: Vec<f64>,
        draught: Vec<f64>,
        omega: f64,
        heading: f64,
        variant: &str,
        extrapolate: bool,
    ) -> PyResult<String> {
        let v = match variant {
            "heave" => PressureVariant::Heave,
            "pitch" => PressureVariant::Pitch,
            other => {
                return Err(input_error(
                    "variant",
                    format!("variant must be 'heave' or 'pitch', got '{other}'"),
                ))
            }
        };
        let st = StationTable::new(x, breadth, draught).map_err(|e| input_error("x", e))?;
        let depth = WaterDepth::from_metres(self.db.depth.unwrap_or(f64::INFINITY));
        let k = wave_number(omega, depth, self.db.g).map_err(|e| input_error("omega", e))?;
        let f = self
            .db
            .excitation_at(omega, heading, interp(extrapolate))
            .map_err(|e| hydro_error(e, "omega"))?;
        let target = match v {
            PressureVariant::Heave => f[2],
            PressureVariant::Pitch => f[4],
        };
        let d = pressure_distribution(&st, k, heading, depth, v, target)
            .map_err(|e| input_error("x", e))?;
        let mut j = serde_json::to_value(&d).map_err(|e| json_error("pressure", e))?;
        j["target"] = serde_json::json!([target.re, target.im]);
        Ok(j.to_string())
    }

    /// Saves the database: `.json` -> the hydro crate's JSON, anything else -> HDF5 (docs/store.md).
    fn save(&self, path: PathBuf) -> PyResult<()> {
        let shown = path.display().to_string();
        if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"))
        {
            let text = self.db.to_json().map_err(|e| hydro_error(e, "database"))?;
            shipcargo_store::write_text_atomic(&path, &text).map_err(|e| store_error(e, &shown))
        } else {
            shipcargo_store::save_hydro_database(&path, &self.db)
                .map_err(|e| store_error(e, &shown))
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "HydroDatabase({} frequencies {:.4}..{:.4} rad/s, {} headings, DOFs {}, source {})",
            self.db.omega.len(),
            self.db.omega.first().copied().unwrap_or(f64::NAN),
            self.db.omega.last().copied().unwrap_or(f64::NAN),
            self.db.heading.len(),
            shipcargo_hydro::database::dof_list(&self.db.dofs),
            self.db.provenance.format
        )
    }
}

/// Reads WAMIT numeric output (a prefix or explicit files); `options_json` is the hydro crate's
/// `WamitOptions` as JSON (missing fields take their defaults on the Python side).
#[pyfunction]
pub fn hydro_read_wamit(paths: Vec<PathBuf>, options_json: &str) -> PyResult<PyHydro> {
    let wamit: WamitOptions =
        serde_json::from_str(options_json).map_err(|e| json_error("options", e))?;
    let db = shipcargo_hydro::load(&paths, Format::Wamit, &LoadOptions { wamit })
        .map_err(|e| hydro_error(e, "prefix"))?;
    Ok(PyHydro { db })
}

/// Reads the documented CSV tables (one file per quantity).
#[pyfunction]
pub fn hydro_read_table(paths: Vec<PathBuf>) -> PyResult<PyHydro> {
    let db = shipcargo_hydro::load(&paths, Format::Csv, &LoadOptions::default())
        .map_err(|e| hydro_error(e, "paths"))?;
    Ok(PyHydro { db })
}

/// Loads a database saved by `save`: HDF5, or the hydro crate's JSON for `.json`.
#[pyfunction]
pub fn hydro_load(path: PathBuf) -> PyResult<PyHydro> {
    let shown = path.display().to_string();
    let db = if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"))
    {
        shipcargo_hydro::load(&[path], Format::Json, &LoadOptions::default())
            .map_err(|e| hydro_error(e, "path"))?
    } else {
        shipcargo_store::load_hydro_database(&path).map_err(|e| store_error(e, &shown))?
    };
    Ok(PyHydro { db })
}

/// Builds a database from plain arrays (JSON of the hydro crate's `DatabaseArrays`): the route from
/// Capytaine, whose e^{-i w t} convention and (radiating, influenced) index order are converted there.
#[pyfunction]
pub fn hydro_from_arrays(arrays_json: &str) -> PyResult<PyHydro> {
    let a: DatabaseArrays =
        serde_json::from_str(arrays_json).map_err(|e| json_error("dataset", e))?;
    let db = HydroDatabase::from_arrays(a).map_err(|e| hydro_error(e, "dataset"))?;
    Ok(PyHydro { db })
}
