//! Rigid-body motion RAOs from the database and a mass matrix.
//!
//! Per frequency w and heading beta, on the DOFs that carry both radiation and excitation data, solve
//! `(-w^2 (M + A(w)) + i w (B(w) + B_ext) + C + C_ext) X = F(w, beta)` in the project convention
//! (`q = Re(X e^{+iwt})`, per unit wave amplitude). DOFs absent from the database are held fixed; the
//! couplings of the mass matrix to them are dropped (for a port-starboard symmetric hull in head or following
//! seas the symmetric and antisymmetric DOFs decouple anyway).

use crate::database::{dof_list, HydroDatabase, Matrix6, WaveResponse, DOF_NAMES};
use crate::error::{HydroError, Result};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

/// Rigid-body mass properties, as read from a `MASS.toml` (docs/hydro.md, "RAOs").
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassProperties {
    /// Full 6x6 mass matrix about the database reference point (overrides the fields below).
    pub matrix: Option<Matrix6>,
    /// Mass, kg.
    pub mass: Option<f64>,
    /// Centre of gravity in the database axes, m.
    pub centre_of_gravity: Option<[f64; 3]>,
    /// Radii of gyration about axes through the CoG parallel to x, y, z, m.
    pub radii_of_gyration: Option<[f64; 3]>,
    /// Inertia tensor about the CoG, kg m^2 (alternative to the radii).
    pub inertia: Option<[[f64; 3]; 3]>,
    /// Additional stiffness (moorings, ...), 6x6 about the reference point.
    pub external_stiffness: Option<Matrix6>,
    /// Additional linear damping (viscous roll, ...), 6x6 about the reference point.
    pub external_damping: Option<Matrix6>,
}

impl MassProperties {
    /// Parses the TOML text of a mass file; `file` names it in messages.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self> {
        toml::from_str(text).map_err(|e| HydroError::Inconsistent {
            file: file.into(),
            problem: e.to_string().trim().to_string(),
        })
    }

    /// The 6x6 rigid-body mass matrix about `reference_point`.
    ///
    /// With r = CoG - reference point and `[r]x a = r x a`: `M = [[m I, -m [r]x], [m [r]x, I_G - m [r]x [r]x]]`
    /// (the translation of a body point is `xi + alpha x r`).
    pub fn matrix_about(&self, reference_point: [f64; 3]) -> Result<Matrix6> {
        if let Some(m) = self.matrix {
            for (i, row) in m.iter().enumerate() {
                for (j, v) in row.iter().enumerate() {
                    if !v.is_finite() {
                        return Err(HydroError::Invalid(format!(
                            "mass matrix[{i}][{j}] = {v} is not finite"
                        )));
                    }
                }
            }
            return Ok(m);
        }
        let m = self
            .mass
            .ok_or_else(|| HydroError::Missing("mass file needs 'matrix' or 'mass'".into()))?;
        if !(m.is_finite() && m > 0.0) {
            return Err(HydroError::Invalid(format!("mass = {m} must be positive")));
        }
        let cog = self.centre_of_gravity.ok_or_else(|| {
            HydroError::Missing("mass file needs 'centre_of_gravity' [x, y, z]".into())
        })?;
        let ig: [[f64; 3]; 3] = match (self.inertia, self.radii_of_gyration) {
            (Some(i), _) => i,
            (None, Some(k)) => {
                let mut i = [[0.0; 3]; 3];
                for a in 0..3 {
                    if !(k[a].is_finite() && k[a] >= 0.0) {
                        return Err(HydroError::Invalid(format!("radius of gyration {} = {}", a, k[a])));
                    }
                    i[a][a] = m * k[a] * k[a];
                }
                i
            }
            (None, None) => {
                return Err(HydroError::Missing(
                    "mass file needs 'radii_of_gyration' [kxx, kyy, kzz] or 'inertia' (3x3 about the CoG)".into(),
                ))
            }
        };
        let r = [
            cog[0] - reference_point[0],
            cog[1] - reference_point[1],
            cog[2] - reference_point[2],
        ];
        if r.iter().chain(ig.iter().flatten()).any(|v| !v.is_finite()) {
            return Err(HydroError::Invalid(
                "centre of gravity or inertia is not finite".into(),
            ));
        }
        // Skew matrix S with S a = r x a.
        let s = [[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]];
        let mut out = [[0.0; 6]; 6];
        for a in 0..3 {
            out[a][a] = m;
            for b in 0..3 {
                out[a][3 + b] = -m * s[a][b];
                out[3 + a][b] = m * s[a][b];
                let ss: f64 = s[a].iter().zip(s.iter()).map(|(x, row)| x * row[b]).sum();
                out[3 + a][3 + b] = ig[a][b] - m * ss;
            }
        }
        Ok(out)
    }
}

/// Agreement of computed RAOs with the database's own, per heading and DOF.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RaoComparison {
    pub heading: f64,
    pub dof: String,
    /// max_w |X - X_db| / max_w |X_db|.
    pub max_relative_difference: f64,
    /// Largest phase difference, rad, over frequencies where |X_db| > 5 % of its maximum.
    pub max_phase_difference: f64,
    /// The frequency of the largest complex difference, rad/s.
    pub omega_of_max: f64,
}

/// Result of [`rigid_body_rao`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RigidBodyRao {
    pub omega: Vec<f64>,
    pub heading: Vec<f64>,
    /// DOFs solved for; the others are held fixed and reported as absent.
    pub dofs: [bool; 6],
    /// Motion per unit wave amplitude, m/m and rad/m, project convention; `[heading][omega][dof]`.
    pub rao: WaveResponse,
    /// Present when the database has its own RAOs.
    pub comparison: Option<Vec<RaoComparison>>,
}

/// Solves the rigid-body equation of motion at every tabulated frequency and heading.
pub fn rigid_body_rao(db: &HydroDatabase, mass: &MassProperties) -> Result<RigidBodyRao> {
    let m6 = mass.matrix_about(db.reference_point)?;
    let exc = db.excitation.as_ref().ok_or_else(|| {
        HydroError::Missing("the database has no wave excitation: cannot compute RAOs".into())
    })?;
    let c = db.hydrostatic.unwrap_or([[0.0; 6]; 6]);
    let zero = [[0.0; 6]; 6];
    let c_ext = mass.external_stiffness.unwrap_or(zero);
    let b_ext = mass.external_damping.unwrap_or(zero);
    let dofs: [bool; 6] = std::array::from_fn(|d| db.dofs[d] && exc.dofs[d]);
    let idx: Vec<usize> = (0..6).filter(|&d| dofs[d]).collect();
    if idx.is_empty() {
        return Err(HydroError::Missing(format!(
            "no DOF has both radiation ({}) and excitation ({}) data",
            dof_list(&db.dofs),
            dof_list(&exc.dofs)
        )));
    }
    let n = idx.len();
    let mut values = vec![vec![[Complex64::new(0.0, 0.0); 6]; db.omega.len()]; db.heading.len()];
    for (k, &w) in db.omega.iter().enumerate() {
        let a = &db.added_mass[k];
        let b = &db.damping[k];
        let z = DMatrix::from_fn(n, n, |r, s| {
            let (i, j) = (idx[r], idx[s]);
            Complex64::new(
                -w * w * (m6[i][j] + a[i][j]) + c[i][j] + c_ext[i][j],
                w * (b[i][j] + b_ext[i][j]),
            )
        });
        let lu = z.clone().lu();
        // Relative pivot check: a structurally singular system (e.g. surge with no restoring at w -> 0 is fine,
        // but a DOF with no mass, added mass and stiffness is not).
        let scale = z.iter().map(|v| v.norm()).fold(0.0, f64::max);
        let u = lu.u();
        let min_pivot = (0..n)
            .map(|r| u[(r, r)].norm())
            .fold(f64::INFINITY, f64::min);
        for (h, &beta) in db.heading.iter().enumerate() {
            if min_pivot.is_nan() || min_pivot <= 1e-13 * scale {
                return Err(HydroError::Singular {
                    omega: w,
                    heading: beta,
                    detail: format!(
                        "smallest pivot {min_pivot:.3e} vs matrix scale {scale:.3e} on DOFs {}",
                        dof_list(&dofs)
                    ),
                });
            }
            let f = DVector::from_fn(n, |r, _| exc.values[h][k][idx[r]]);
            let x = lu.solve(&f).ok_or_else(|| HydroError::Singular {
                omega: w,
                heading: beta,
                detail: "LU solve failed".into(),
            })?;
            for r in 0..n {
                values[h][k][idx[r]] = x[r];
            }
        }
    }
    let rao = WaveResponse { dofs, values };
    let comparison = db.rao.as_ref().map(|own| compare(db, &rao, own));
    Ok(RigidBodyRao {
        omega: db.omega.clone(),
        heading: db.heading.clone(),
        dofs,
        rao,
        comparison,
    })
}

fn compare(db: &HydroDatabase, ours: &WaveResponse, theirs: &WaveResponse) -> Vec<RaoComparison> {
    let mut out = vec![];
    for (h, &beta) in db.heading.iter().enumerate() {
        for d in 0..6 {
            if !(ours.dofs[d] && theirs.dofs[d]) {
                continue;
            }
            let peak = theirs.values[h]
                .iter()
                .map(|v| v[d].norm())
                .fold(0.0, f64::max);
            let mut max_diff = 0.0;
            let mut omega_of_max = db.omega[0];
            let mut max_phase = 0.0f64;
            for (k, &w) in db.omega.iter().enumerate() {
                let (x, y) = (ours.values[h][k][d], theirs.values[h][k][d]);
                let diff = (x - y).norm();
                if diff > max_diff {
                    max_diff = diff;
                    omega_of_max = w;
                }
                if y.norm() > 0.05 * peak && x.norm() > 0.0 {
                    max_phase = max_phase.max((x / y).arg().abs());
                }
            }
            out.push(RaoComparison {
                heading: beta,
                dof: DOF_NAMES[d].into(),
                max_relative_difference: if peak > 0.0 {
                    max_diff / peak
                } else {
                    max_diff
                },
                max_phase_difference: max_phase,
                omega_of_max,
            });
        }
    }
    out
}
