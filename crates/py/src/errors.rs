//! Mapping of the library's typed errors onto the Python exceptions of `shipcargo.errors`.
//!
//! The exception classes are defined in Python (so that `InputError` can derive from both
//! `ShipcargoError` and `ValueError`, and carry keyword attributes); they are looked up at raise time.
//! Should that import fail (a broken installation), a plain built-in exception of the same family is
//! raised instead, so an error is never lost.

use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pyo3::IntoPyObjectExt;
use shipcargo_beam::{ModelError, SolveError};
use shipcargo_hbm::HbmError;
use shipcargo_hydro::HydroError;
use shipcargo_store::StoreError;

fn build(
    class: &str,
    message: String,
    kwargs: impl FnOnce(&Bound<'_, PyDict>) -> PyResult<()>,
) -> PyErr {
    Python::attach(|py| {
        let made = (|| -> PyResult<PyErr> {
            let cls = py.import("shipcargo.errors")?.getattr(class)?;
            let kw = PyDict::new(py);
            kwargs(&kw)?;
            let obj = cls.call((message.clone(),), Some(&kw))?;
            Ok(PyErr::from_value(obj))
        })();
        match made {
            Ok(e) => e,
            Err(_) => match class {
                "InputError" => PyValueError::new_err(message),
                "FileError" => PyOSError::new_err(message),
                _ => PyRuntimeError::new_err(message),
            },
        }
    })
}

/// `InputError(message, argument=...)`: a `ValueError` naming the bad argument or field.
pub fn input_error(argument: &str, message: impl std::fmt::Display) -> PyErr {
    let argument = argument.to_owned();
    build("InputError", message.to_string(), |kw| {
        kw.set_item("argument", argument)
    })
}

/// `FileError(message, filename=...)`: an `OSError` for unreadable/unwritable files.
pub fn file_error(filename: &str, message: impl std::fmt::Display) -> PyErr {
    let filename = filename.to_owned();
    build("FileError", message.to_string(), |kw| {
        kw.set_item("filename", filename)
    })
}

/// `SolverError(message)`: a computation failed for a reason other than non-convergence.
pub fn solver_error(message: impl std::fmt::Display) -> PyErr {
    build("SolverError", message.to_string(), |_| Ok(()))
}

/// `ConvergenceError(message, **diagnostics)`.
pub fn convergence_error(
    message: impl std::fmt::Display,
    diagnostics: Vec<(&'static str, Py<PyAny>)>,
) -> PyErr {
    build("ConvergenceError", message.to_string(), |kw| {
        for (k, v) in diagnostics {
            kw.set_item(k, v)?;
        }
        Ok(())
    })
}

fn obj<'py, T: IntoPyObjectExt<'py>>(py: Python<'py>, v: T) -> Py<PyAny> {
    v.into_py_any(py).unwrap_or_else(|_| py.None())
}

pub fn hbm_error(e: HbmError) -> PyErr {
    match &e {
        HbmError::Input { field, .. } => input_error(field, &e),
        HbmError::NotConverged { omega, failure } => Python::attach(|py| {
            let f = failure.clone();
            let diag = vec![
                ("omega", obj(py, omega)),
                ("iterations", obj(py, f.iterations)),
                ("residual_norm", obj(py, f.residual_norm)),
                ("last_step_norm", obj(py, f.last_step_norm)),
                ("damping", obj(py, f.last_damping)),
                ("reason", obj(py, f.reason.clone())),
            ];
            convergence_error(&e, diag)
        }),
        HbmError::Singular { .. } | HbmError::Linear(_) => solver_error(&e),
    }
}

/// `argument` names the Python argument the data came from (e.g. "prefix", "paths").
pub fn hydro_error(e: HydroError, argument: &str) -> PyErr {
    match &e {
        HydroError::Io { file, .. } => file_error(file, &e),
        HydroError::OutOfRange { .. } => input_error("omega", &e),
        HydroError::UnknownHeading { .. } => input_error("heading", &e),
        HydroError::Singular { .. } => solver_error(&e),
        HydroError::Parse { .. }
        | HydroError::Inconsistent { .. }
        | HydroError::Invalid(_)
        | HydroError::Missing(_) => input_error(argument, &e),
    }
}

pub fn store_error(e: StoreError, path: &str) -> PyErr {
    match &e {
        StoreError::Io { .. } | StoreError::Hdf5 { .. } => file_error(path, &e),
        StoreError::Invalid { field, .. } => input_error(field, &e),
        StoreError::Schema { .. } | StoreError::Json { .. } => input_error("path", &e),
    }
}

pub fn model_error(e: ModelError) -> PyErr {
    input_error("model", &e)
}

pub fn beam_solve_error(e: SolveError, argument: &str) -> PyErr {
    match &e {
        SolveError::Mechanism { .. } => input_error("model", &e),
        SolveError::Invalid(_) => input_error(argument, &e),
        SolveError::Factorization { .. } => solver_error(&e),
        SolveError::NotConverged {
            iterations,
            residual,
        } => Python::attach(|py| {
            convergence_error(
                &e,
                vec![
                    ("iterations", obj(py, iterations)),
                    ("residual_norm", obj(py, residual)),
                ],
            )
        }),
    }
}

/// JSON produced on the Python side (from user dicts) that does not parse is an input error.
pub fn json_error(argument: &str, e: serde_json::Error) -> PyErr {
    input_error(argument, format!("{argument}: {e}"))
}

/// One call of a Python progress callback from a long computation running without the GIL: takes the GIL,
/// stops on Ctrl-C (the KeyboardInterrupt is kept in `raised`), fills the info dict with `fill` and calls
/// `progress(info)`; returns false (stop) when the callback returns False or raises (kept in `raised`).
pub fn report_progress(
    progress: &Option<Py<PyAny>>,
    raised: &mut Option<PyErr>,
    fill: impl FnOnce(&Bound<'_, PyDict>) -> PyResult<()>,
) -> bool {
    Python::attach(|py| {
        if let Err(e) = py.check_signals() {
            *raised = Some(e);
            return false;
        }
        let Some(f) = progress else { return true };
        let call = || -> PyResult<bool> {
            let d = PyDict::new(py);
            fill(&d)?;
            let r = f.bind(py).call1((d,))?;
            Ok(r.is_none() || r.is_truthy()?)
        };
        match call() {
            Ok(go_on) => go_on,
            Err(e) => {
                *raised = Some(e);
                false
            }
        }
    })
}
