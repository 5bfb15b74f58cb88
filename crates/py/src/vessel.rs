//! Vessel bindings: a scenario file with a `[vessel]` table becomes a built hull (docs/vessel.md) whose RAOs,
//! modes, still-water state and wave bending moments come back as numpy arrays.

use crate::errors::{input_error, solver_error};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use shipcargo_vessel::{ModeKind, Vessel, VesselError};

/// One field of every item as a numpy array (result columns).
pub fn column<'py, T, U: numpy::Element>(
    py: Python<'py>,
    items: &[T],
    f: impl Fn(&T) -> U,
) -> Bound<'py, PyArray1<U>> {
    items.iter().map(f).collect::<Vec<U>>().into_pyarray(py)
}

/// Which added mass modes carry: `dry`, frozen at `omega`, or self-consistent (neither).
pub fn mode_kind(dry: bool, omega: Option<f64>) -> PyResult<ModeKind> {
    match (dry, omega) {
        (true, Some(_)) => Err(input_error(
            "dry",
            "give either dry=True or omega, not both",
        )),
        (true, None) => Ok(ModeKind::Dry),
        (false, Some(w)) => Ok(ModeKind::Frozen(w)),
        (false, None) => Ok(ModeKind::SelfConsistent),
    }
}

pub fn vessel_error(e: VesselError) -> PyErr {
    match &e {
        VesselError::Input { field, .. } => input_error(field, &e),
        VesselError::Solve { .. } => solver_error(&e),
    }
}

/// Positions along the hull and a complex quantity there.
type AlongHull<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<num_complex::Complex64>>,
);

/// A flexible hull built from a scenario file.
#[pyclass(module = "shipcargo._core", name = "Vessel", frozen)]
pub struct PyVessel {
    vessel: std::sync::Arc<Vessel>,
}

fn complex_array<'py>(
    py: Python<'py>,
    v: Vec<num_complex::Complex64>,
) -> Bound<'py, PyArray1<num_complex::Complex64>> {
    v.into_pyarray(py)
}

/// Builds the vessel of a scenario file: with `[[cargo]]` in it, the loaded ship of the two-way model (as
/// `shipcargo vessel` does).
#[pyfunction]
pub fn vessel_load(path: std::path::PathBuf) -> PyResult<PyVessel> {
    let scenario =
        shipcargo_coupled::Scenario::from_path(&path).map_err(|e| vessel_error(e.into()))?;
    let vessel = shipcargo_coupled::vessel_of(&scenario).map_err(vessel_error)?;
    Ok(PyVessel { vessel })
}

#[pymethods]
impl PyVessel {
    /// The loading condition (docs/vessel.md section 3a) as JSON.
    #[getter]
    fn loading_json(&self) -> String {
        serde_json::to_string(&self.vessel.loading).unwrap_or_default()
    }

    /// Remarks on how the model was built (fit fallbacks, assumptions).
    #[getter]
    fn notes(&self) -> Vec<String> {
        self.vessel.notes.clone()
    }

    /// Name of the hull beam.
    #[getter]
    fn hull_name(&self) -> String {
        self.vessel.hull_name.clone()
    }

    /// Wave heading, degrees.
    #[getter]
    fn heading_deg(&self) -> f64 {
        self.vessel.settings.heading.to_degrees()
    }

    /// Number of DOFs of the hull model.
    #[getter]
    fn n_dof(&self) -> usize {
        self.vessel.assembly.dofs.len()
    }

    /// Hull RAO at `omega` (rad/s): dict of complex arrays `heave` (m/m), `pitch` (rad/m, bow down),
    /// `surge` (m/m at the reference point; zero while held), `midship_moment` (N m/m, sagging),
    /// `database_heave`, `database_pitch`, `database_surge`, and `omega`.
    fn rao<'py>(&self, py: Python<'py>, omega: Vec<f64>) -> PyResult<Bound<'py, PyDict>> {
        let p = py
            .detach(|| self.vessel.rao(&omega))
            .map_err(vessel_error)?;
        let d = PyDict::new(py);
        d.set_item("omega", omega.into_pyarray(py))?;
        type Get = fn(&shipcargo_vessel::RaoPoint) -> num_complex::Complex64;
        let cols: [(&str, Get); 7] = [
            ("heave", |r| r.heave),
            ("pitch", |r| r.pitch),
            ("surge", |r| r.surge),
            ("midship_moment", |r| r.midship_moment),
            ("database_heave", |r| r.database_heave),
            ("database_pitch", |r| r.database_pitch),
            ("database_surge", |r| r.database_surge),
        ];
        for (name, f) in cols {
            d.set_item(name, complex_array(py, p.iter().map(f).collect()))?;
        }
        Ok(d)
    }

    /// The lowest `n` modes: `dry` (no added mass), added mass frozen at `omega`, or self-consistent (default).
    #[pyo3(signature = (n, omega = None, dry = false))]
    fn modes<'py>(
        &self,
        py: Python<'py>,
        n: usize,
        omega: Option<f64>,
        dry: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let kind = mode_kind(dry, omega)?;
        let modes = py
            .detach(|| self.vessel.modes(n, kind))
            .map_err(vessel_error)?;
        let d = PyDict::new(py);
        d.set_item("omega", column(py, &modes, |m| m.omega))?;
        d.set_item("frequency_hz", column(py, &modes, |m| m.frequency_hz))?;
        d.set_item("iterations", column(py, &modes, |m| m.iterations as u64))?;
        d.set_item("converged", column(py, &modes, |m| m.converged))?;
        // Vertical deflection of each mode along the hull, (n_modes, n_nodes).
        let nodes = self.vessel.hull_nodes();
        let w = numpy::ndarray::Array2::from_shape_fn((modes.len(), nodes.len()), |(i, j)| {
            modes[i].shape[nodes[j].0]
        });
        d.set_item(
            "x",
            nodes
                .iter()
                .map(|n| n.2)
                .collect::<Vec<_>>()
                .into_pyarray(py),
        )?;
        let w: Bound<'py, PyArray2<f64>> = w.into_pyarray(py);
        d.set_item("shape_w", w)?;
        Ok(d)
    }

    /// Still-water equilibrium: dict with `x` (m, database axes), `deflection`, `moment` (sagging +), `shear`
    /// along the hull, and `heave`, `pitch`, `weight`, `buoyancy`.
    fn still_water<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = py
            .detach(|| self.vessel.still_water())
            .map_err(vessel_error)?;
        let d = PyDict::new(py);
        d.set_item("x", s.x.into_pyarray(py))?;
        d.set_item("deflection", s.deflection.into_pyarray(py))?;
        d.set_item("moment", s.moment.into_pyarray(py))?;
        d.set_item("shear", s.shear.into_pyarray(py))?;
        d.set_item("heave", s.heave)?;
        d.set_item("pitch", s.pitch)?;
        d.set_item("weight", s.weight)?;
        d.set_item("buoyancy", s.buoyancy)?;
        Ok(d)
    }

    /// Wave bending moment along the hull per metre of wave amplitude at `omega`: (x, complex M(x)).
    fn wave_moment<'py>(&self, py: Python<'py>, omega: f64) -> PyResult<AlongHull<'py>> {
        let (q, _) = py
            .detach(|| self.vessel.response(omega))
            .map_err(vessel_error)?;
        let (x, m) = self.vessel.moment_along(&q);
        Ok((x.into_pyarray(py), complex_array(py, m)))
    }
}
