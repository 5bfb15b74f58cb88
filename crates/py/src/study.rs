//! Studies from Python: the single-machine runner, and the pieces of a distributed run (a worker runs one
//! case and returns its record as JSON; the client's writer journals the records and finishes the file),
//! which `shipcargo.study.run_dask` puts on a Dask cluster.

use crate::errors::{file_error, input_error};
use pyo3::prelude::*;
use shipcargo_study::{record_from_json, record_to_json, run_case, Study, StudyError, StudyRun};
use std::path::PathBuf;

fn study_error(e: StudyError) -> PyErr {
    match e {
        StudyError::Input { field, message } => input_error(&field, message),
        StudyError::Store(s) => file_error("study file", s),
    }
}

fn load(path: &std::path::Path) -> PyResult<Study> {
    Study::from_path(path).map_err(study_error)
}

/// Case names of a study (in order), after checking the study file.
#[pyfunction]
pub fn study_case_names(path: PathBuf) -> PyResult<Vec<String>> {
    let s = load(&path)?;
    Ok(shipcargo_study::expand(&s)
        .into_iter()
        .map(|c| c.name)
        .collect())
}

/// Runs case `index` of the study and returns its record as JSON (a failed case is a record too).
#[pyfunction]
pub fn study_run_case(py: Python<'_>, path: PathBuf, index: usize) -> PyResult<String> {
    let s = load(&path)?;
    let cases = shipcargo_study::expand(&s);
    let case = cases.get(index).ok_or_else(|| {
        input_error(
            "index",
            format!("case {index} of a study with {} cases", cases.len()),
        )
    })?;
    let rec = py.detach(|| run_case(&s, case));
    Ok(record_to_json(&rec).to_string())
}

/// Runs the whole study on this machine with `jobs` threads (the CLI's `shipcargo study`); returns
/// (total, skipped, completed, failed, wall time s).
#[pyfunction]
#[pyo3(signature = (path, out, jobs = None, resume = false))]
pub fn study_run(
    py: Python<'_>,
    path: PathBuf,
    out: PathBuf,
    jobs: Option<usize>,
    resume: bool,
) -> PyResult<(usize, usize, usize, usize, f64)> {
    let s = load(&path)?;
    let jobs = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if jobs == 0 {
        return Err(input_error("jobs", "must be at least 1"));
    }
    let r = py
        .detach(|| shipcargo_study::run_study(&s, &out, jobs, resume, &|_| {}))
        .map_err(study_error)?;
    Ok((r.total, r.skipped, r.completed, r.failed, r.wall_time_s))
}

/// The writer of a study file fed with case records from elsewhere (a distributed run's client).
#[pyclass(name = "StudyWriter", module = "shipcargo._core")]
pub struct PyStudyWriter {
    run: Option<StudyRun>,
}

impl PyStudyWriter {
    fn run_ref(&self) -> PyResult<&StudyRun> {
        self.run
            .as_ref()
            .ok_or_else(|| input_error("writer", "the study is finished"))
    }
}

#[pymethods]
impl PyStudyWriter {
    #[new]
    #[pyo3(signature = (path, out, resume = false))]
    fn new(path: PathBuf, out: PathBuf, resume: bool) -> PyResult<Self> {
        let s = load(&path)?;
        let run = StudyRun::open(&s, &out, resume).map_err(study_error)?;
        Ok(PyStudyWriter { run: Some(run) })
    }

    /// Indices of the cases still to run.
    fn pending(&self) -> PyResult<Vec<usize>> {
        Ok(self.run_ref()?.pending().to_vec())
    }

    #[getter]
    fn skipped(&self) -> PyResult<usize> {
        Ok(self.run_ref()?.skipped)
    }

    #[getter]
    fn n_cases(&self) -> PyResult<usize> {
        Ok(self.run_ref()?.cases().len())
    }

    /// Keeps one case record (the JSON of `study_run_case`).
    fn record(&mut self, record: &str) -> PyResult<()> {
        let v: serde_json::Value = serde_json::from_str(record)
            .map_err(|e| input_error("record", format!("not a case record: {e}")))?;
        let rec = record_from_json(&v).map_err(study_error)?;
        self.run
            .as_mut()
            .ok_or_else(|| input_error("writer", "the study is finished"))?
            .record(&rec)
            .map_err(study_error)
    }

    /// Merges the journal into the file without finishing (after an interruption).
    fn merge(&self) -> PyResult<()> {
        self.run_ref()?.merge().map_err(study_error)
    }

    /// Merges every recorded case into the file and writes the labelled arrays.
    fn finish(&mut self) -> PyResult<()> {
        let run = self
            .run
            .take()
            .ok_or_else(|| input_error("writer", "the study is finished"))?;
        run.finish().map_err(study_error)
    }
}

/// Runs the sea-fastening design search of a design file (docs/study-schema.md) on `jobs` threads and
/// returns its result as JSON: {"chosen", "pareto", "evaluations", "wall_time_s"}.
#[pyfunction]
#[pyo3(signature = (path, jobs = None))]
pub fn design_run(py: Python<'_>, path: PathBuf, jobs: Option<usize>) -> PyResult<String> {
    let search = shipcargo_study::design::DesignSearch::from_path(&path).map_err(study_error)?;
    let jobs = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if jobs == 0 {
        return Err(input_error("jobs", "must be at least 1"));
    }
    let r = py
        .detach(|| search.run(jobs, &|_| {}))
        .map_err(study_error)?;
    let v = serde_json::json!({
        "chosen": r.chosen,
        "pareto": r.pareto,
        "evaluations": r.evaluations,
        "wall_time_s": r.wall_time_s,
    });
    // NaN (a design whose solve failed) is not JSON
    Ok(v.to_string().replace("NaN", "null"))
}
