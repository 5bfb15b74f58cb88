//! Coupled eigenfrequencies: every contact closed and linear (the closed springs of the linear part), dry,
//! wet with the added mass frozen at a frequency, or wet self-consistent, with the share of each mode's
//! kinetic energy that is in the hull (hull beam DOFs, its added mass included).

use crate::assembly::{CoupledModel, ModelSystem};
use shipcargo_hbm::LinearPart;
use shipcargo_vessel::{ModeKind, VesselError};

#[derive(Debug, Clone, PartialEq)]
pub struct CoupledMode {
    pub index: usize,
    pub omega: f64,
    pub frequency_hz: f64,
    pub iterations: usize,
    pub converged: bool,
    /// phi^T M_hull phi / phi^T M phi with the mass (and added mass) the mode was computed with.
    pub hull_energy_fraction: f64,
    /// Mode shape over every DOF of the two-way system (the normalisation of the vessel's modes).
    pub shape: Vec<f64>,
}

pub fn modes(
    model: &CoupledModel,
    n: usize,
    kind: ModeKind,
) -> Result<Vec<CoupledMode>, VesselError> {
    // Coupled modes are those of the two-way system (every contact closed).
    let ModelSystem::TwoWay(v) = &model.system else {
        return Err(VesselError::input(
            "mode",
            "coupled modes need the two-way model (mode = \"two-way\")",
        ));
    };
    let modes = v.modes(n, kind)?;
    let mut hull = vec![false; v.assembly.dofs.len()];
    for (w, t, _) in v.hull_nodes() {
        hull[w] = true;
        hull[t] = true;
        hull[w - 1] = true; // u of the same node
    }
    let pat = v.linear.pattern();
    Ok(modes
        .iter()
        .map(|m| {
            // harmonic 0 sees no added mass; harmonic 1 at s sees A(s)
            let (k, s) = match kind {
                ModeKind::Dry => (0, 1.0),
                ModeKind::Frozen(w) => (1, w),
                ModeKind::SelfConsistent => (1, m.omega),
            };
            let (mass, _) = v.linear.harmonic_mass_damping(k, s);
            let (mut total, mut part) = (0.0, 0.0);
            for j in 0..pat.ncols() {
                for p in pat.col_ptr()[j]..pat.col_ptr()[j + 1] {
                    let i = pat.row_idx()[p];
                    let e = m.shape[i] * mass[p] * m.shape[j];
                    total += e;
                    if hull[i] && hull[j] {
                        part += e;
                    }
                }
            }
            CoupledMode {
                index: m.index,
                omega: m.omega,
                frequency_hz: m.frequency_hz,
                iterations: m.iterations,
                converged: m.converged,
                hull_energy_fraction: part / total,
                shape: m.shape.clone(),
            }
        })
        .collect())
}
