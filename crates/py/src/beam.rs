//! Beam model bindings: the model is given in the CLI's TOML schema (text, or the same structure as a
//! dict serialised to JSON), assembled once, then solved for modes or statics.

use crate::errors::{beam_solve_error, json_error, model_error, store_error};
use numpy::{IntoPyArray, PyArray1, PyArray3};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use shipcargo_beam::schema::ModelFile;
use shipcargo_beam::{Assembly, Dof};
use shipcargo_store::ndarray::{Array1, Array2, Array3};
use shipcargo_store::{ModalRecord, Record};
use std::collections::BTreeMap;

const DOFS: [Dof; 3] = [Dof::U, Dof::W, Dof::Theta];

/// An assembled beam model.
#[pyclass(module = "shipcargo._core", name = "BeamModel", frozen)]
pub struct PyBeamModel {
    assembly: Assembly,
}

impl PyBeamModel {
    fn nodes(&self) -> (Vec<f64>, Vec<u32>, Vec<[usize; 3]>) {
        let mut x = Vec::new();
        let mut beam = Vec::new();
        let mut idx = Vec::new();
        for (b, bd) in self.assembly.dofs.beams.iter().enumerate() {
            for (n, &xn) in bd.x.iter().enumerate() {
                x.push(xn);
                beam.push(b as u32);
                idx.push(DOFS.map(|d| self.assembly.dofs.index(b, n, d)));
            }
        }
        (x, beam, idx)
    }

    /// (n_nodes, 3) array of a global DOF vector, components u, w, theta.
    fn per_node(&self, v: &[f64]) -> Array2<f64> {
        let (_, _, idx) = self.nodes();
        Array2::from_shape_fn((idx.len(), 3), |(n, c)| v[idx[n][c]])
    }
}

fn assemble(model: shipcargo_beam::Model) -> PyResult<PyBeamModel> {
    let assembly = model.assemble().map_err(model_error)?;
    Ok(PyBeamModel { assembly })
}

/// Builds a model from TOML text (the `shipcargo modal/static` file format).
#[pyfunction]
pub fn beam_model_from_toml(text: &str) -> PyResult<PyBeamModel> {
    assemble(shipcargo_beam::parse_model(text).map_err(model_error)?)
}

/// Builds a model from the JSON form of the same schema.
#[pyfunction]
pub fn beam_model_from_json(text: &str) -> PyResult<PyBeamModel> {
    let file: ModelFile = serde_json::from_str(text).map_err(|e| json_error("model", e))?;
    assemble(file.into_model().map_err(model_error)?)
}

/// Natural modes.
#[pyclass(module = "shipcargo._core", name = "ModalResult", frozen)]
pub struct PyModal {
    record: ModalRecord,
}

#[pymethods]
impl PyModal {
    /// Circular frequencies, rad/s, ascending (rigid modes included), (n_modes,).
    #[getter]
    fn omega<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.record.omega.clone().into_pyarray(py)
    }
    #[getter]
    fn frequency_hz<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.record
            .omega
            .mapv(|w| w / (2.0 * std::f64::consts::PI))
            .into_pyarray(py)
    }
    #[getter]
    fn rigid<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        self.record.rigid.clone().into_pyarray(py)
    }
    /// Mass-normalised shapes, (n_modes, n_nodes, 3) with components u, w, theta.
    #[getter]
    fn shapes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        self.record.mode_shapes.clone().into_pyarray(py)
    }
    /// Node positions along their beam, m, (n_nodes,).
    #[getter]
    fn node_x<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.record.node_x.clone().into_pyarray(py)
    }
    /// Index into `beam_names` of each node's beam, (n_nodes,).
    #[getter]
    fn node_beam<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u32>> {
        self.record.node_beam.clone().into_pyarray(py)
    }
    #[getter]
    fn beam_names(&self) -> Vec<String> {
        self.record.beam_names.clone()
    }
    fn to_hdf5(&self, path: std::path::PathBuf) -> PyResult<()> {
        self.record
            .save(&path)
            .map_err(|e| store_error(e, &path.display().to_string()))
    }
    fn __len__(&self) -> usize {
        self.record.omega.len()
    }
}

#[pymethods]
impl PyBeamModel {
    /// The lowest `n` modes.
    fn modal(&self, py: Python<'_>, n: usize) -> PyResult<PyModal> {
        let sol = py
            .detach(|| self.assembly.modal(n))
            .map_err(|e| beam_solve_error(e, "n"))?;
        let (x, beam, idx) = self.nodes();
        let nm = sol.modes.len();
        let shapes = Array3::from_shape_fn((nm, idx.len(), 3), |(m, nd, c)| {
            sol.modes[m].shape[idx[nd][c]]
        });
        let record = ModalRecord {
            omega: Array1::from_iter(sol.modes.iter().map(|m| m.omega)),
            rigid: Array1::from_iter(sol.modes.iter().map(|m| m.rigid)),
            mode_shapes: shapes,
            components: vec!["u".into(), "w".into(), "theta".into()],
            component_units: vec!["m".into(), "m".into(), "rad".into()],
            node_x: Array1::from(x),
            node_beam: Array1::from(beam),
            beam_names: self
                .assembly
                .dofs
                .beams
                .iter()
                .map(|b| b.name.clone())
                .collect(),
            normalisation: "mass (phi^T M phi = 1)".into(),
            settings: BTreeMap::from([(
                "rigid_count".to_string(),
                shipcargo_store::AttrValue::Int(sol.rigid_count as i64),
            )]),
        };
        Ok(PyModal { record })
    }

    /// Static solution as a dict of numpy arrays: node_x, node_beam, displacement (n_nodes, 3: u, w, theta),
    /// spring_forces (positive in compression), reactions (dof index, force), element internal forces,
    /// max_abs_moment, max_abs_deflection.
    fn static_solve<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let sol = py
            .detach(|| self.assembly.solve_static())
            .map_err(|e| beam_solve_error(e, "model"))?;
        let (x, beam, _) = self.nodes();
        let disp = self.per_node(&sol.displacement);
        let max_w = disp.column(1).iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let d = PyDict::new(py);
        d.set_item("node_x", Array1::from(x).into_pyarray(py))?;
        d.set_item("node_beam", Array1::from(beam).into_pyarray(py))?;
        d.set_item("displacement", disp.into_pyarray(py))?;
        d.set_item(
            "spring_forces",
            Array1::from(sol.spring_forces.clone()).into_pyarray(py),
        )?;
        d.set_item(
            "spring_names",
            self.assembly
                .springs
                .iter()
                .map(|s| s.name.clone())
                .collect::<Vec<_>>(),
        )?;
        d.set_item(
            "reactions",
            sol.reactions
                .iter()
                .map(|&(g, f)| (g, f))
                .collect::<Vec<_>>(),
        )?;
        let ne = sol.internal_forces.len();
        let ef = |f: &dyn Fn(&shipcargo_beam::ElementForces) -> [f64; 2]| {
            Array2::from_shape_fn((ne, 2), |(e, k)| f(&sol.internal_forces[e])[k]).into_pyarray(py)
        };
        d.set_item(
            "element_beam",
            Array1::from_iter(sol.internal_forces.iter().map(|e| e.beam as u32)).into_pyarray(py),
        )?;
        d.set_item("element_x", ef(&|e| e.x))?;
        d.set_item("normal_force", ef(&|e| e.normal))?;
        d.set_item("shear_force", ef(&|e| e.shear))?;
        d.set_item("bending_moment", ef(&|e| e.moment))?;
        d.set_item("max_abs_moment", sol.max_abs_moment())?;
        d.set_item("max_abs_deflection", max_w)?;
        d.set_item(
            "beam_names",
            self.assembly
                .dofs
                .beams
                .iter()
                .map(|b| b.name.clone())
                .collect::<Vec<_>>(),
        )?;
        Ok(d)
    }

    /// Total number of DOFs (3 per node).
    #[getter]
    fn n_dof(&self) -> usize {
        self.assembly.dofs.len()
    }
}
