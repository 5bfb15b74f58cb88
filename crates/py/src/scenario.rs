//! Ship-cargo scenario bindings: a scenario file becomes the two-way model (docs/coupled.md); a run at one sea
//! state comes back with numpy arrays, saddle-force time series and an HDF5 writer.

use crate::errors::{input_error, store_error};
use crate::vessel::{column, mode_kind, vessel_error};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use shipcargo_coupled::output::{solution_record, summary_json};
use shipcargo_coupled::{CoupledModel, Mode, RunResult};
use shipcargo_store::Record;
use std::sync::Arc;

#[pyclass(module = "shipcargo._core", name = "Scenario", frozen)]
pub struct PyScenario {
    model: Arc<CoupledModel>,
}

/// Builds a scenario; `mode` ("two-way" | "one-way") and `linear` override the file.
#[pyfunction]
#[pyo3(signature = (path, mode = None, linear = None))]
pub fn scenario_load(
    path: std::path::PathBuf,
    mode: Option<&str>,
    linear: Option<bool>,
) -> PyResult<PyScenario> {
    let mode = match mode {
        None => None,
        Some("two-way") => Some(Mode::TwoWay),
        Some("one-way") => Some(Mode::OneWay),
        Some(other) => {
            return Err(input_error(
                "mode",
                format!("mode '{other}': expected 'two-way' or 'one-way'"),
            ))
        }
    };
    let model = CoupledModel::from_path_with(&path, mode, linear).map_err(vessel_error)?;
    Ok(PyScenario {
        model: Arc::new(model),
    })
}

#[pymethods]
impl PyScenario {
    #[getter]
    fn saddle_names(&self) -> Vec<String> {
        self.model.saddles.iter().map(|s| s.name.clone()).collect()
    }
    #[getter]
    fn linear(&self) -> bool {
        self.model.elements.is_empty()
    }
    /// [waves] omega and amplitude of the file, if given.
    #[getter]
    fn waves(&self) -> Option<(f64, f64)> {
        self.model.tables.waves.map(|w| (w.omega, w.amplitude))
    }
    #[getter]
    fn notes(&self) -> Vec<String> {
        self.model.notes()
    }

    /// The response at one sea state, with Hill stability unless `stability` is false.
    #[pyo3(signature = (omega, amplitude, stability = true))]
    fn run(&self, py: Python<'_>, omega: f64, amplitude: f64, stability: bool) -> PyResult<PyRun> {
        let m = self.model.clone();
        let result = py
            .detach(|| m.run_with(omega, amplitude, stability))
            .map_err(vessel_error)?;
        Ok(PyRun {
            model: self.model.clone(),
            result,
        })
    }

    /// Coupled eigenfrequencies (contacts closed): dict of arrays `omega`, `frequency_hz`,
    /// `hull_energy_fraction`, `iterations`.
    #[pyo3(signature = (n, omega = None, dry = false))]
    fn modes<'py>(
        &self,
        py: Python<'py>,
        n: usize,
        omega: Option<f64>,
        dry: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let kind = mode_kind(dry, omega)?;
        let m = self.model.clone();
        let modes = py.detach(|| m.modes(n, kind)).map_err(vessel_error)?;
        let d = PyDict::new(py);
        d.set_item("omega", column(py, &modes, |m| m.omega))?;
        d.set_item("frequency_hz", column(py, &modes, |m| m.frequency_hz))?;
        d.set_item(
            "hull_energy_fraction",
            column(py, &modes, |m| m.hull_energy_fraction),
        )?;
        d.set_item("iterations", column(py, &modes, |m| m.iterations as u64))?;
        Ok(d)
    }
}

/// One run: the JSON summary as a dict, saddle forces and openings over time, HDF5.
#[pyclass(module = "shipcargo._core", name = "Run", frozen)]
pub struct PyRun {
    model: Arc<CoupledModel>,
    result: RunResult,
}

#[pymethods]
impl PyRun {
    /// The summary of `shipcargo run --json` (text; the Python side parses it).
    fn summary_json(&self) -> String {
        summary_json(&self.result).to_string()
    }

    #[getter]
    fn omega(&self) -> f64 {
        self.result.omega
    }

    #[getter]
    fn amplitude(&self) -> f64 {
        self.result.amplitude
    }

    /// Saddle forces per item (N, compression positive) at times `t` (s), (n_saddles, len(t)), from the
    /// harmonics of the DOFs and the contact laws (exact contact, not a Fourier series of the force).
    fn saddle_force<'py>(&self, py: Python<'py>, t: Vec<f64>) -> Bound<'py, PyArray2<f64>> {
        self.series(py, &t, true)
    }

    /// Saddle openings (m, positive open, zero at first contact) at times `t`.
    fn saddle_gap<'py>(&self, py: Python<'py>, t: Vec<f64>) -> Bound<'py, PyArray2<f64>> {
        self.series(py, &t, false)
    }

    /// Harmonic coefficients of all DOFs, (n_dof, 2H+1): [Q0, Qc1, Qs1, ...].
    #[getter]
    fn coefficients<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        solution_record(&self.model, &self.result)
            .coefficients
            .into_pyarray(py)
    }

    #[getter]
    fn static_saddle_forces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.result
            .static_saddles
            .iter()
            .map(|s| s.1)
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }

    fn to_hdf5(&self, path: std::path::PathBuf) -> PyResult<()> {
        solution_record(&self.model, &self.result)
            .save(&path)
            .map_err(|e| store_error(e, &path.display().to_string()))
    }
}

impl PyRun {
    fn series<'py>(&self, py: Python<'py>, t: &[f64], force: bool) -> Bound<'py, PyArray2<f64>> {
        let r = &self.result;
        let n = r.coefficients.len() / (2 * r.harmonics + 1);
        let h = r.harmonics;
        let at = |dof: usize, tt: f64| {
            let c = &r.coefficients;
            c[dof]
                + (1..=h)
                    .map(|k| {
                        let a = k as f64 * r.omega * tt;
                        c[(2 * k - 1) * n + dof] * a.cos() + c[(2 * k) * n + dof] * a.sin()
                    })
                    .sum::<f64>()
        };
        let s = &self.model.saddles;
        numpy::ndarray::Array2::from_shape_fn((s.len(), t.len()), |(i, j)| {
            let g = s[i].coordinate(at(s[i].cargo_w, t[j]), at(s[i].hull_w, t[j]));
            if force {
                s[i].force(g, r.linear) / s[i].count as f64
            } else {
                s[i].gap - g
            }
        })
        .into_pyarray(py)
    }
}
