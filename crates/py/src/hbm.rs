//! Harmonic balance bindings. The Python `shipcargo.hbm.System` turns its arguments into the JSON form of
//! the `shipcargo hbm` TOML schema, so both front ends go through the same `SystemSpec` (and its
//! validation messages name the same fields).

use crate::errors::{hbm_error, input_error, json_error, store_error};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use shipcargo_hbm::{stability, Branch, Formulation, SystemSpec};
use shipcargo_store::ndarray::Array1;
use shipcargo_store::num_complex::Complex64;
use shipcargo_store::{coefficients_per_dof, BranchRecord, Record, SolutionRecord};

fn parse_spec(spec_json: &str) -> PyResult<SystemSpec> {
    let spec: SystemSpec = serde_json::from_str(spec_json).map_err(|e| json_error("system", e))?;
    spec.validate().map_err(hbm_error)?;
    Ok(spec)
}

/// Validates a system definition (JSON of the TOML schema); raises InputError naming the field.
#[pyfunction]
pub fn hbm_validate(spec_json: &str) -> PyResult<()> {
    parse_spec(spec_json).map(|_| ())
}

/// One periodic solution.
#[pyclass(module = "shipcargo._core", name = "Solution", frozen)]
pub struct PySolution {
    record: SolutionRecord,
    lambda: f64,
}

#[pymethods]
impl PySolution {
    /// Excitation frequency, rad/s.
    #[getter]
    fn omega(&self) -> f64 {
        self.record.omega
    }
    /// Excitation amplitude scale (1 = as given).
    #[getter]
    fn excitation_scale(&self) -> f64 {
        self.lambda
    }
    /// Harmonic coefficients, (n_dof, 2H+1), per DOF [Q0, Qc1, Qs1, ..., QcH, QsH].
    #[getter]
    fn coefficients<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.record.coefficients.clone().into_pyarray(py)
    }
    /// Fundamental amplitude sqrt(Qc1^2 + Qs1^2) per DOF, (n_dof,).
    #[getter]
    fn amplitude<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.record.amplitude.clone().into_pyarray(py)
    }
    /// max_t |q_i(t)| over one period per DOF, (n_dof,).
    #[getter]
    fn peak<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.record.peak.clone().into_pyarray(py)
    }
    #[getter]
    fn newton_iterations(&self) -> u32 {
        self.record.newton_iterations
    }
    #[getter]
    fn residual_norm(&self) -> f64 {
        self.record.residual_norm
    }
    /// Hill stability, or None if not computed.
    #[getter]
    fn stable(&self) -> Option<bool> {
        self.record.stable
    }
    /// Floquet exponents (complex, 1/s), or None.
    #[getter]
    fn floquet_exponents<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<Complex64>>> {
        self.record
            .floquet_exponents
            .clone()
            .map(|a| a.into_pyarray(py))
    }
    #[getter]
    fn harmonics(&self) -> u32 {
        self.record.harmonics
    }
    #[getter]
    fn samples(&self) -> u32 {
        self.record.samples
    }
    /// Writes the solution to an HDF5 file (atomic; layout in docs/store.md).
    fn to_hdf5(&self, path: std::path::PathBuf) -> PyResult<()> {
        self.record
            .save(&path)
            .map_err(|e| store_error(e, &path.display().to_string()))
    }
    fn __repr__(&self) -> String {
        format!(
            "Solution(omega={}, amplitude={:?}, stable={})",
            self.record.omega,
            self.record.amplitude.to_vec(),
            match self.record.stable {
                Some(true) => "True",
                Some(false) => "False",
                None => "None",
            }
        )
    }
}

/// Solves at a fixed frequency. `spec_json` includes the `[hbm]` table.
#[pyfunction]
#[pyo3(signature = (spec_json, omega, excitation_scale=1.0, stability=true))]
pub fn hbm_solve(
    py: Python<'_>,
    spec_json: &str,
    omega: f64,
    excitation_scale: f64,
    stability: bool,
) -> PyResult<PySolution> {
    if !(omega.is_finite() && omega > 0.0) {
        return Err(input_error(
            "omega",
            format!("omega must be a positive frequency in rad/s, got {omega}"),
        ));
    }
    if !excitation_scale.is_finite() {
        return Err(input_error(
            "excitation_scale",
            format!("must be finite, got {excitation_scale}"),
        ));
    }
    let spec = parse_spec(spec_json)?;
    let lambda = excitation_scale;
    let result = py.detach(|| -> Result<_, shipcargo_hbm::HbmError> {
        let problem = spec.build()?;
        let sol = problem.solve(omega, lambda, None)?;
        let (amp, peak) = shipcargo_hbm::amplitudes_and_peaks(&problem, &sol.coefficients);
        let hill = if stability {
            let full = problem.with_formulation(Formulation::Full)?;
            let mut fd = problem.frequency_data(omega)?;
            let q = problem.to_full_unknowns(&fd, &sol.unknowns, lambda);
            Some(stability::hill(&full, &mut fd, &q, lambda)?)
        } else {
            None
        };
        Ok((
            problem.n_dof(),
            sol,
            amp,
            peak,
            hill,
            problem.settings().clone(),
        ))
    });
    let (n_dof, sol, amp, peak, hill, settings) = result.map_err(hbm_error)?;
    let mut s = std::collections::BTreeMap::new();
    if let Ok(v) = serde_json::to_value(&settings) {
        shipcargo_store::flatten_settings("hbm", &v, &mut s);
    }
    s.remove("hbm_harmonics");
    s.remove("hbm_samples");
    s.insert(
        "excitation_scale".into(),
        shipcargo_store::AttrValue::Float(lambda),
    );
    let record = SolutionRecord {
        omega: sol.omega,
        coefficients: coefficients_per_dof(&sol.coefficients, n_dof),
        amplitude: Array1::from(amp),
        peak: Array1::from(peak),
        converged: true,
        newton_iterations: sol.newton.iterations.min(u32::MAX as usize) as u32,
        residual_norm: sol.newton.residual_norm,
        stable: hill.as_ref().map(|h| h.stable),
        floquet_exponents: hill
            .as_ref()
            .map(|h| Array1::from_iter(h.exponents.iter().map(|&(re, im)| Complex64::new(re, im)))),
        harmonics: settings.harmonics as u32,
        samples: settings.samples as u32,
        dof_names: None,
        settings: s,
    };
    Ok(PySolution { record, lambda })
}

/// A continued branch of periodic solutions.
#[pyclass(module = "shipcargo._core", name = "Branch", frozen)]
pub struct PyBranch {
    branch: Branch,
    record: BranchRecord,
}

#[pymethods]
impl PyBranch {
    /// Excitation frequency of each point, rad/s, (n,).
    #[getter]
    fn omega<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.record.omega.clone().into_pyarray(py)
    }
    /// Excitation amplitude scale of each point, (n,).
    #[getter]
    fn excitation_scale<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Array1::from_iter(self.branch.points.iter().map(|p| p.lambda)).into_pyarray(py)
    }
    /// Harmonic coefficients, (n, n_dof, 2H+1), per DOF [Q0, Qc1, Qs1, ..., QcH, QsH].
    #[getter]
    fn coefficients<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        self.record.coefficients.clone().into_pyarray(py)
    }
    /// Fundamental amplitude sqrt(Qc1^2 + Qs1^2), (n, n_dof).
    #[getter]
    fn amplitude<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.record.amplitude.clone().into_pyarray(py)
    }
    /// max_t |q(t)| over one period, (n, n_dof).
    #[getter]
    fn peak<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.record.peak.clone().into_pyarray(py)
    }
    /// Hill stability per point, (n,) bool; None when stability was not computed.
    #[getter]
    fn stable<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<bool>>> {
        self.record.stable.clone().map(|a| a.into_pyarray(py))
    }
    /// Floquet exponents per point, (n, m) complex, 1/s; None when not computed.
    #[getter]
    fn floquet_exponents<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<Complex64>>> {
        self.record
            .floquet_exponents
            .clone()
            .map(|a| a.into_pyarray(py))
    }
    #[getter]
    fn newton_iterations<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u32>> {
        self.record.newton_iterations.clone().into_pyarray(py)
    }
    #[getter]
    fn residual_norm<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.record.residual_norm.clone().into_pyarray(py)
    }
    /// Arc-length step that produced each point (scaled units), (n,).
    #[getter]
    fn step<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Array1::from_iter(self.branch.points.iter().map(|p| p.step)).into_pyarray(py)
    }
    /// Tangent reversals narrower than the continuation's `fold_resolution`, not listed in `folds`.
    #[getter]
    fn minor_reversals(&self) -> usize {
        self.branch.minor_reversals
    }
    /// Turning points: list of dicts {index, omega, excitation_scale, amplitude (n_dof,)}.
    #[getter]
    fn folds<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.branch
            .folds
            .iter()
            .map(|f| {
                let d = PyDict::new(py);
                d.set_item("index", f.index)?;
                d.set_item("omega", f.omega)?;
                d.set_item("excitation_scale", f.lambda)?;
                d.set_item(
                    "amplitude",
                    Array1::from(f.amplitude.clone()).into_pyarray(py),
                )?;
                Ok(d)
            })
            .collect()
    }
    /// Stability changes: list of dicts {index, omega, excitation_scale, kind, becomes_stable}.
    #[getter]
    fn stability_changes<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.record
            .stability_changes
            .iter()
            .zip(&self.branch.stability_changes)
            .map(|(m, s)| {
                let d = PyDict::new(py);
                d.set_item("index", s.index)?;
                d.set_item("omega", s.omega)?;
                d.set_item("excitation_scale", s.lambda)?;
                d.set_item("kind", m.kind.clone())?;
                d.set_item("becomes_stable", s.becomes_stable)?;
                Ok(d)
            })
            .collect()
    }
    /// Why the continuation stopped: "reached_end", "max_points", "left_range", "step_too_small",
    /// "linear_failure" or "cancelled".
    #[getter]
    fn termination(&self) -> String {
        self.record.termination.clone()
    }
    /// Full termination record as JSON (parameter value, step, Newton diagnostics where applicable).
    #[getter]
    fn termination_json(&self) -> String {
        serde_json::to_string(&self.branch.termination).unwrap_or_default()
    }
    /// True if the branch reached the end value.
    #[getter]
    fn complete(&self) -> bool {
        self.branch.complete()
    }
    #[getter]
    fn stability_note(&self) -> Option<String> {
        self.branch.stability_note.clone()
    }
    #[getter]
    fn wall_time_s(&self) -> f64 {
        self.branch.wall_time_s
    }
    #[getter]
    fn total_newton_iterations(&self) -> usize {
        self.branch.total_newton_iterations
    }
    #[getter]
    fn harmonics(&self) -> usize {
        self.branch.hbm.harmonics
    }
    #[getter]
    fn samples(&self) -> usize {
        self.branch.hbm.samples
    }
    #[getter]
    fn n_dof(&self) -> usize {
        self.branch.n_dof
    }
    /// HBM and continuation settings as JSON.
    #[getter]
    fn settings_json(&self) -> String {
        serde_json::json!({"hbm": self.branch.hbm, "continuation": self.branch.continuation})
            .to_string()
    }
    /// Writes the branch to an HDF5 file (atomic; layout in docs/store.md).
    fn to_hdf5(&self, path: std::path::PathBuf) -> PyResult<()> {
        self.record
            .save(&path)
            .map_err(|e| store_error(e, &path.display().to_string()))
    }
    fn __len__(&self) -> usize {
        self.branch.points.len()
    }
    fn __repr__(&self) -> String {
        let (lo, hi) = self
            .branch
            .points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.omega), b.max(p.omega))
            });
        format!(
            "Branch({} points, omega {lo:.6}..{hi:.6} rad/s, {} folds, termination={})",
            self.branch.points.len(),
            self.branch.folds.len(),
            self.record.termination
        )
    }
}

/// Runs the `[continuation]` of `spec_json`. `progress(info: dict) -> bool | None` is called after every
/// point with the GIL held; returning False stops the branch (termination "cancelled"). Ctrl-C stops it
/// too and raises KeyboardInterrupt.
#[pyfunction]
#[pyo3(signature = (spec_json, progress=None))]
pub fn hbm_continue(
    py: Python<'_>,
    spec_json: &str,
    progress: Option<Py<PyAny>>,
) -> PyResult<PyBranch> {
    let spec = parse_spec(spec_json)?;
    let mut raised: Option<PyErr> = None;
    let result = py.detach(|| {
        let mut cb = |p: &shipcargo_hbm::Progress| -> bool {
            crate::errors::report_progress(&progress, &mut raised, |d| {
                d.set_item("index", p.index)?;
                d.set_item("omega", p.point.omega)?;
                d.set_item("excitation_scale", p.point.lambda)?;
                d.set_item("amplitude", p.point.amplitude.clone())?;
                d.set_item("stable", p.point.stable)?;
                d.set_item("newton_iterations", p.point.newton_iterations)?;
                d.set_item("fraction", p.fraction)
            })
        };
        spec.run(&mut cb)
    });
    if let Some(e) = raised {
        return Err(e);
    }
    let branch = result.map_err(hbm_error)?;
    let record = BranchRecord::from(&branch);
    Ok(PyBranch { branch, record })
}
