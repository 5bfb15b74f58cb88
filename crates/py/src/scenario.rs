//! Ship-cargo scenario bindings: a scenario file becomes the two-way model (docs/coupled.md); a run at one sea
//! state comes back with numpy arrays, saddle-force time series and an HDF5 writer.

use crate::errors::{input_error, store_error};
use crate::vessel::{column, mode_kind, vessel_error};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use shipcargo_coupled::output::{summary_json, sweep_csv, sweep_json, sweep_tables};
use shipcargo_coupled::records::{
    modes_record, run_record, solution_record, sweep_labelled, sweep_record,
};
use shipcargo_coupled::scenario::SweepParameter;
use shipcargo_coupled::{CoupledModel, Mode, RunResult, SweepResult, SweepSettings};
use shipcargo_hbm::Harmonics;
use std::sync::Arc;

#[pyclass(module = "shipcargo._core", name = "Scenario", frozen)]
pub struct PyScenario {
    model: Arc<CoupledModel>,
}

/// Writes a labelled record; an existing file is replaced only with `overwrite`.
fn save_labelled(
    rec: &shipcargo_store::LabelledRecord,
    path: &std::path::Path,
    overwrite: bool,
) -> PyResult<()> {
    if !overwrite && path.exists() {
        return Err(input_error(
            "path",
            format!(
                "{}: the file exists; pass overwrite=True to replace it",
                path.display()
            ),
        ));
    }
    rec.save(path, overwrite)
        .map_err(|e| store_error(e, &path.display().to_string()))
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
        self.model.is_linear()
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
            .detach(|| shipcargo_coupled::run_with(&m, omega, amplitude, stability))
            .map_err(vessel_error)?;
        Ok(PyRun {
            model: self.model.clone(),
            result,
        })
    }

    /// Sweep over `parameter` ("omega" | "amplitude") from `start` to `stop`; `omega` / `amplitude` hold the
    /// other parameter. `progress(info: dict) -> bool | None` is called after every point with the GIL
    /// held; returning False stops the sweep (termination "cancelled"); Ctrl-C stops it too and raises
    /// KeyboardInterrupt.
    #[pyo3(signature = (parameter, start, stop, step, omega, amplitude, stability = true, step_max = None, max_points = None, progress = None))]
    #[allow(clippy::too_many_arguments)]
    fn sweep(
        &self,
        py: Python<'_>,
        parameter: &str,
        start: f64,
        stop: f64,
        step: f64,
        omega: f64,
        amplitude: f64,
        stability: bool,
        step_max: Option<f64>,
        max_points: Option<usize>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<PySweep> {
        let parameter = match parameter {
            "omega" => SweepParameter::Omega,
            "amplitude" => SweepParameter::Amplitude,
            other => {
                return Err(input_error(
                    "sweep.parameter",
                    format!("'{other}': expected 'omega' or 'amplitude'"),
                ))
            }
        };
        let settings = SweepSettings {
            parameter,
            from: start,
            to: stop,
            step,
            step_max,
            max_points,
            omega,
            amplitude,
            stability,
        };
        let m = self.model.clone();
        let mut raised: Option<PyErr> = None;
        let result = py.detach(|| {
            let mut cb = |p: &shipcargo_coupled::SweepProgress| -> bool {
                crate::errors::report_progress(&progress, &mut raised, |d| {
                    d.set_item("index", p.index)?;
                    d.set_item("omega", p.omega)?;
                    d.set_item("amplitude", p.amplitude)?;
                    d.set_item("fraction", p.fraction)
                })
            };
            shipcargo_coupled::sweep(&m, &settings, &mut cb)
        });
        if let Some(e) = raised {
            return Err(e);
        }
        Ok(PySweep {
            model: self.model.clone(),
            result: result.map_err(vessel_error)?,
        })
    }

    /// Coupled eigenfrequencies (contacts closed): dict of arrays `omega`, `frequency_hz`,
    /// `hull_energy_fraction`, `iterations`; with `out` the modes record is written there too.
    #[pyo3(signature = (n, omega = None, dry = false, out = None, overwrite = false))]
    fn modes<'py>(
        &self,
        py: Python<'py>,
        n: usize,
        omega: Option<f64>,
        dry: bool,
        out: Option<std::path::PathBuf>,
        overwrite: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        if let Some(p) = out.as_ref().filter(|p| !overwrite && p.exists()) {
            return Err(input_error(
                "out",
                format!(
                    "{}: the file exists; pass overwrite=True to replace it",
                    p.display()
                ),
            ));
        }
        let kind = mode_kind(dry, omega)?;
        let m = self.model.clone();
        let modes = py
            .detach(|| shipcargo_coupled::modes(&m, n, kind))
            .map_err(vessel_error)?;
        if let Some(p) = &out {
            let added = match (dry, omega) {
                (true, _) => "dry (no added mass)".to_string(),
                (false, Some(w)) => format!("frozen at {w} rad/s"),
                (false, None) => "self-consistent (each mode at its own frequency)".to_string(),
            };
            let rec = modes_record(&self.model, &modes, &added);
            save_labelled(&rec, p, overwrite)?;
        }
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

    /// Stopper forces per item (N, compression positive) at times `t` (s), (n_stoppers, len(t)).
    fn stopper_force<'py>(&self, py: Python<'py>, t: Vec<f64>) -> Bound<'py, PyArray2<f64>> {
        self.contact_series(py, &self.model.stoppers, &t, true)
    }

    /// Stopper openings (m, positive open, zero at first contact) at times `t`.
    fn stopper_gap<'py>(&self, py: Python<'py>, t: Vec<f64>) -> Bound<'py, PyArray2<f64>> {
        self.contact_series(py, &self.model.stoppers, &t, false)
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

    /// Bending-moment envelope of a cargo beam or of the hull ("hull"): dict of arrays `x` (m), `mean`,
    /// `max`, `min` (N m per item, sagging positive).
    fn moment_envelope<'py>(&self, py: Python<'py>, beam: &str) -> PyResult<Bound<'py, PyDict>> {
        let r = &self.result;
        let b = if beam == "hull" {
            r.hull.as_ref()
        } else {
            r.cargo.iter().find(|c| c.name == beam)
        }
        .ok_or_else(|| {
            let mut names: Vec<String> = r.cargo.iter().map(|c| c.name.clone()).collect();
            if r.hull.is_some() {
                names.push("hull".into());
            }
            input_error("beam", format!("'{beam}' is none of {names:?}"))
        })?;
        let d = PyDict::new(py);
        d.set_item("x", b.x.clone().into_pyarray(py))?;
        d.set_item("mean", b.moment_mean.clone().into_pyarray(py))?;
        d.set_item("max", b.moment_max.clone().into_pyarray(py))?;
        d.set_item("min", b.moment_min.clone().into_pyarray(py))?;
        Ok(d)
    }

    /// The friction of saddle `saddle` over one period, sampled at t_j = j T / n: `t` (s), `force` (N per
    /// item on the cargo, +x forward), `displacement` (m, the cargo relative to the deck), `slip` (m, the
    /// slip point), `state` ("open", "stick", "slip").
    fn friction_samples<'py>(&self, py: Python<'py>, saddle: &str) -> PyResult<Bound<'py, PyDict>> {
        let r = &self.result;
        let Some(s) = r.saddles.iter().find(|s| s.name == saddle) else {
            let have: Vec<&str> = r.saddles.iter().map(|s| s.name.as_str()).collect();
            return Err(input_error(
                "saddle",
                format!("'{saddle}' is none of {have:?}"),
            ));
        };
        let Some(f) = &s.friction else {
            return Err(input_error(
                "saddle",
                format!("'{saddle}' has no friction (or the run is the linear variant)"),
            ));
        };
        let ns = f.force_samples.len();
        let period = 2.0 * std::f64::consts::PI / r.omega;
        let d = PyDict::new(py);
        let t: Vec<f64> = (0..ns).map(|j| period * j as f64 / ns as f64).collect();
        d.set_item("t", t.into_pyarray(py))?;
        d.set_item("force", f.force_samples.clone().into_pyarray(py))?;
        d.set_item(
            "displacement",
            f.displacement_samples.clone().into_pyarray(py),
        )?;
        d.set_item("slip", f.slip_samples.clone().into_pyarray(py))?;
        d.set_item("state", f.state_samples.clone())?;
        Ok(d)
    }

    /// Writes the run record (labelled HDF5, docs/store.md).
    #[pyo3(signature = (path, overwrite = false))]
    fn to_hdf5(&self, path: std::path::PathBuf, overwrite: bool) -> PyResult<()> {
        let rec = run_record(&self.model, &self.result);
        save_labelled(&rec, &path, overwrite)
    }
}

impl PyRun {
    fn series<'py>(&self, py: Python<'py>, t: &[f64], force: bool) -> Bound<'py, PyArray2<f64>> {
        self.contact_series(py, &self.model.saddles, t, force)
    }

    /// Forces (per item) or openings of `s` at times `t`.
    fn contact_series<'py>(
        &self,
        py: Python<'py>,
        s: &[shipcargo_coupled::Contact],
        t: &[f64],
        force: bool,
    ) -> Bound<'py, PyArray2<f64>> {
        let r = &self.result;
        let n = r.coefficients.len() / (2 * r.harmonics + 1);
        let h = r.harmonics;
        let at = |dof: usize, tt: f64| {
            let c = &r.coefficients;
            c[dof]
                + (1..=h)
                    .map(|k| {
                        let a = k as f64 * r.omega * tt;
                        c[Harmonics::cos(k) * n + dof] * a.cos()
                            + c[Harmonics::sin(k) * n + dof] * a.sin()
                    })
                    .sum::<f64>()
        };
        // the DOF's rate, for the contact's dashpot
        let rate = |dof: usize, tt: f64| {
            let c = &r.coefficients;
            (1..=h)
                .map(|k| {
                    let kw = k as f64 * r.omega;
                    let a = kw * tt;
                    kw * (c[Harmonics::sin(k) * n + dof] * a.cos()
                        - c[Harmonics::cos(k) * n + dof] * a.sin())
                })
                .sum::<f64>()
        };
        numpy::ndarray::Array2::from_shape_fn((s.len(), t.len()), |(i, j)| {
            let g = s[i].coordinate(|dof| at(dof, t[j]));
            if force {
                let gdot = s[i].coordinate(|dof| rate(dof, t[j]));
                s[i].force(g, gdot, r.linear) / s[i].count as f64
            } else {
                s[i].gap - g
            }
        })
        .into_pyarray(py)
    }
}

/// A sweep: the JSON of `shipcargo sweep --json`, per-point tables as numpy arrays, HDF5 and CSV writers.
#[pyclass(module = "shipcargo._core", name = "Sweep", frozen)]
pub struct PySweep {
    model: Arc<CoupledModel>,
    result: SweepResult,
}

#[pymethods]
impl PySweep {
    fn summary_json(&self) -> String {
        sweep_json(&self.result).to_string()
    }

    /// Per-point tables: {group: {"names": [...], column: (n_points, n_objects) array, ...}} for the
    /// groups saddles, lashings, stoppers, cargo, hull, reference_point.
    fn tables<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        for t in sweep_tables(&self.result) {
            let d = PyDict::new(py);
            d.set_item("names", t.names.clone())?;
            for c in t.columns {
                d.set_item(c.name, c.values.into_pyarray(py))?;
            }
            out.set_item(t.group, d)?;
        }
        Ok(out)
    }

    /// Harmonic coefficients of every DOF per point, (n_points, n_dof, 2H+1).
    #[getter]
    fn coefficients<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray3<f64>> {
        sweep_record(&self.model, &self.result)
            .coefficients
            .into_pyarray(py)
    }

    /// Writes the sweep record (labelled HDF5, docs/store.md).
    #[pyo3(signature = (path, overwrite = false))]
    fn to_hdf5(&self, path: std::path::PathBuf, overwrite: bool) -> PyResult<()> {
        let rec = sweep_labelled(&self.model, &self.result);
        save_labelled(&rec, &path, overwrite)
    }

    fn to_csv(&self, path: std::path::PathBuf) -> PyResult<()> {
        shipcargo_store::write_text_atomic(&path, &sweep_csv(&self.result))
            .map_err(|e| store_error(e, &path.display().to_string()))
    }
}
