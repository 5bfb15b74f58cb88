//! Modal results of a beam model: natural frequencies, rigid-body flags, mode shapes per node.

use crate::error::{invalid, Result};
use crate::h5util::{
    check_shape, get_attr_map, get_str, get_str_list, read_ds, set_attr_map, set_str, set_str_list,
    write_ds, AttrValue,
};
use crate::record::{Record, TAG_ATTRS};
use hdf5::Group;
use ndarray::{Array1, Array3};
use std::collections::BTreeMap;

/// `n_modes` modes of a model with `n_nodes` nodes and `n_components` DOFs per node.
#[derive(Clone, Debug, PartialEq)]
pub struct ModalRecord {
    /// Natural circular frequencies, rad/s, ascending, (n_modes,).
    pub omega: Array1<f64>,
    /// Rigid-body mode flags, (n_modes,).
    pub rigid: Array1<bool>,
    /// Mode shapes, (n_modes, n_nodes, n_components).
    pub mode_shapes: Array3<f64>,
    /// Names of the per-node components, e.g. `["u", "w", "theta"]`.
    pub components: Vec<String>,
    /// Units of the per-node components (of the mode shape's scale), e.g. `["m", "m", "rad"]`.
    pub component_units: Vec<String>,
    /// Position of each node along its beam, m, (n_nodes,).
    pub node_x: Array1<f64>,
    /// Index into `beam_names` of the beam each node belongs to, (n_nodes,).
    pub node_beam: Array1<u32>,
    /// Beam names.
    pub beam_names: Vec<String>,
    /// How the shapes are scaled, e.g. "mass" (phi^T M phi = 1) or "max_abs" (largest entry 1).
    pub normalisation: String,
    /// Anything else worth keeping (model file, element count, ...).
    pub settings: BTreeMap<String, AttrValue>,
}

const MODAL_RESERVED: &[&str] = &[
    "components",
    "component_units",
    "beam_names",
    "normalisation",
];

impl Record for ModalRecord {
    const KIND: &'static str = "modal";

    fn validate(&self) -> Result<()> {
        let n = self.omega.len();
        let (nm, nn, nc) = self.mode_shapes.dim();
        check_shape("modal.rigid", self.rigid.shape(), &[n])?;
        check_shape("modal.mode_shapes", &[nm], &[n])?;
        check_shape("modal.node_x", self.node_x.shape(), &[nn])?;
        check_shape("modal.node_beam", self.node_beam.shape(), &[nn])?;
        check_shape("modal.components", &[self.components.len()], &[nc])?;
        check_shape(
            "modal.component_units",
            &[self.component_units.len()],
            &[nc],
        )?;
        if let Some(b) = self
            .node_beam
            .iter()
            .find(|&&b| b as usize >= self.beam_names.len())
        {
            return Err(invalid(
                "modal.node_beam",
                format!("index {b} but only {} beam names", self.beam_names.len()),
            ));
        }
        Ok(())
    }

    fn write_body(&self, g: &Group) -> Result<()> {
        set_str_list(g, "components", &self.components)?;
        set_str_list(g, "component_units", &self.component_units)?;
        set_str_list(g, "beam_names", &self.beam_names)?;
        set_str(g, "normalisation", &self.normalisation)?;
        set_attr_map(g, &self.settings, &[TAG_ATTRS, MODAL_RESERVED].concat())?;
        write_ds(
            g,
            "omega",
            &self.omega,
            "rad/s",
            "natural circular frequency",
        )?;
        // Written for readers' convenience; the reader derives nothing from it.
        let hz = self.omega.mapv(|w| w / (2.0 * std::f64::consts::PI));
        write_ds(
            g,
            "frequency_hz",
            &hz,
            "Hz",
            "natural frequency omega / (2 pi)",
        )?;
        write_ds(g, "rigid", &self.rigid, "", "true for rigid-body modes")?;
        let ms = write_ds(
            g,
            "mode_shapes",
            &self.mode_shapes,
            "see component_units",
            "mode shapes, dims (mode, node, component)",
        )?;
        set_str_list(&ms, "components", &self.components)?;
        set_str_list(&ms, "component_units", &self.component_units)?;
        set_str(&ms, "normalisation", &self.normalisation)?;
        write_ds(
            g,
            "node_x",
            &self.node_x,
            "m",
            "node position along its beam",
        )?;
        write_ds(
            g,
            "node_beam",
            &self.node_beam,
            "1",
            "index into the beam_names attribute",
        )?;
        Ok(())
    }

    fn read_body(g: &Group) -> Result<Self> {
        let rec = ModalRecord {
            omega: read_ds(g, "omega")?,
            rigid: read_ds(g, "rigid")?,
            mode_shapes: read_ds(g, "mode_shapes")?,
            components: get_str_list(g, "components")?,
            component_units: get_str_list(g, "component_units")?,
            node_x: read_ds(g, "node_x")?,
            node_beam: read_ds(g, "node_beam")?,
            beam_names: get_str_list(g, "beam_names")?,
            normalisation: get_str(g, "normalisation")?,
            settings: get_attr_map(g, &[TAG_ATTRS, MODAL_RESERVED].concat())?,
        };
        rec.validate()
            .map_err(|e| crate::error::schema(g.name(), e.to_string()))?;
        Ok(rec)
    }
}
