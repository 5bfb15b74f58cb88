//! Boundary-condition partitioning, the mechanism check, the static solve and force recovery.

use crate::assembly::{sparse_from_triplets, sparse_mul, Assembly, SparseMatrix};
use crate::element::{Dof, Vector6};
use crate::error::SolveError;
use faer::linalg::solvers::Solve;
use faer::sparse::Triplet;
use faer::{Mat, Side};
use nalgebra::{DMatrix, SymmetricEigen};

/// Split of the DOFs into free and fixed (constrained) ones.
#[derive(Debug, Clone, PartialEq)]
pub struct Partition {
    /// Free global DOFs, ascending.
    pub free: Vec<usize>,
    /// For every global DOF its index among the free ones (None = fixed).
    pub free_index: Vec<Option<usize>>,
}

impl Partition {
    /// Restriction of a full sparse matrix to the free rows and columns.
    pub fn reduce(&self, a: &SparseMatrix) -> SparseMatrix {
        let mut t = Vec::with_capacity(a.compute_nnz());
        let col_ptr = a.symbolic().col_ptr();
        let rows = a.symbolic().row_idx();
        let vals = a.val();
        for j in 0..a.ncols() {
            let Some(jf) = self.free_index[j] else {
                continue;
            };
            for k in col_ptr[j]..col_ptr[j + 1] {
                if let Some(i) = self.free_index[rows[k]] {
                    t.push(Triplet::new(i, jf, vals[k]));
                }
            }
        }
        let n = self.free.len();
        sparse_from_triplets(n, &t)
    }

    /// Full vector from free values, fixed DOFs taken from `fixed` (global index, value).
    pub fn expand(&self, free_values: &[f64], fixed: &[(usize, f64)]) -> Vec<f64> {
        let mut full = vec![0.0; self.free_index.len()];
        for (k, &g) in self.free.iter().enumerate() {
            full[g] = free_values[k];
        }
        for &(g, v) in fixed {
            full[g] = v;
        }
        full
    }
}

/// Internal forces of one element at both ends, from the end forces K_e u_e - f_e (foundation reaction
/// included). Sign convention: N tension positive; V = force in +z on the section face whose outward
/// normal is +x; M positive sagging (conjugate to theta ~ dw/dx, M = E I dtheta/dx), so dM/dx = -V.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementForces {
    /// Beam number in the DOF map.
    pub beam: usize,
    pub x: [f64; 2],
    pub normal: [f64; 2],
    pub shear: [f64; 2],
    pub moment: [f64; 2],
    /// Bending stress M c / I at the extreme fibre c (positive in tension at the bottom fibre for
    /// sagging); None when the section has no fibre distance.
    pub stress: Option<[f64; 2]>,
}

/// Result of a static solve.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticSolution {
    /// Displacements of all DOFs (prescribed values at fixed DOFs).
    pub displacement: Vec<f64>,
    /// Support reactions (global DOF, force on the structure: +z for w), one per constrained DOF.
    pub reactions: Vec<(usize, f64)>,
    /// Point-spring forces, same order as [`Assembly::springs`], positive in compression.
    pub spring_forces: Vec<f64>,
    /// Internal forces per element.
    pub internal_forces: Vec<ElementForces>,
}

impl StaticSolution {
    /// Largest |M| over all element ends.
    pub fn max_abs_moment(&self) -> f64 {
        self.internal_forces
            .iter()
            .flat_map(|e| e.moment)
            .fold(0.0, |a, m| a.max(m.abs()))
    }
}

impl Assembly {
    /// Free/fixed split of the DOFs from `constraints`.
    pub fn partition(&self) -> Partition {
        let n = self.dofs.len();
        let mut free_index = vec![None; n];
        let mut fixed = vec![false; n];
        for &(g, _) in &self.constraints {
            fixed[g] = true;
        }
        let mut free = Vec::with_capacity(n);
        for (g, slot) in free_index.iter_mut().enumerate() {
            if !fixed[g] {
                *slot = Some(free.len());
                free.push(g);
            }
        }
        Partition { free, free_index }
    }

    /// Rigid-body motions of each beam as full DOF vectors, three per beam: translation in u,
    /// translation in w, small rotation about the beam centre (w = (x - L/2) / (L/2), theta = 2 / L);
    /// for a standalone node its u, w and theta.
    /// The beam elements have exactly these in their null space.
    pub fn rigid_body_modes(&self) -> Vec<Vec<f64>> {
        let n = self.dofs.len();
        let mut out = Vec::new();
        for (bi, b) in self.dofs.beams.iter().enumerate() {
            let half = 0.5 * b.length;
            let mut tu = vec![0.0; n];
            let mut tw = vec![0.0; n];
            let mut rot = vec![0.0; n];
            if b.length == 0.0 {
                // a standalone node: no elements, each of its DOFs is free of beam stiffness
                tu[self.dofs.index(bi, 0, Dof::U)] = 1.0;
                tw[self.dofs.index(bi, 0, Dof::W)] = 1.0;
                rot[self.dofs.index(bi, 0, Dof::Theta)] = 1.0;
                out.extend([tu, tw, rot]);
                continue;
            }
            for (k, &x) in b.x.iter().enumerate() {
                tu[self.dofs.index(bi, k, Dof::U)] = 1.0;
                tw[self.dofs.index(bi, k, Dof::W)] = 1.0;
                rot[self.dofs.index(bi, k, Dof::W)] = (x - half) / half;
                rot[self.dofs.index(bi, k, Dof::Theta)] = 1.0 / half;
            }
            out.extend([tu, tw, rot]);
        }
        out
    }

    /// Rigid-body motions that neither the constraints nor the springs/foundation restrain, as full DOF
    /// vectors with a description each. Empty for a well-supported model.
    ///
    /// Why this is exact: K = K_beams + K_restraint with both positive semi-definite, and the null space of
    /// K_beams is spanned by the per-beam rigid modes R (E A, E I, kappa G A > 0), so K_ff v = 0 iff
    /// v = R c with R c = 0 on the fixed DOFs and c^T R^T K_restraint R c = 0. R^T K_restraint R is a
    /// small dense matrix built from the restraints alone, so no round-off of the large beam stiffness
    /// enters the test.
    pub fn unrestrained_motions(&self) -> (Vec<Vec<f64>>, Vec<String>) {
        let r = self.rigid_body_modes();
        let nr = r.len();
        let kr: Vec<Vec<f64>> = r
            .iter()
            .map(|v| sparse_mul(&self.restraint_stiffness, v))
            .collect();
        let mut g = DMatrix::<f64>::zeros(nr, nr);
        // Rigid mode i lives on the DOFs of beam i / 3 only: restrict the dot products to that range.
        let ranges: Vec<(usize, usize)> = self
            .dofs
            .beams
            .iter()
            .map(|b| (b.offset, b.offset + 3 * b.x.len()))
            .collect();
        for i in 0..nr {
            let (lo, hi) = ranges[i / 3];
            for j in 0..nr {
                g[(i, j)] = r[i][lo..hi]
                    .iter()
                    .zip(&kr[j][lo..hi])
                    .map(|(a, b)| a * b)
                    .sum();
            }
        }
        let gmax = g.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if gmax > 0.0 {
            g /= gmax;
        }
        for &(dof, _) in &self.constraints {
            for i in 0..nr {
                for j in 0..nr {
                    g[(i, j)] += r[i][dof] * r[j][dof];
                }
            }
        }
        let g = 0.5 * (&g + g.transpose());
        let eig = SymmetricEigen::new(g);
        let scale = eig.eigenvalues.iter().fold(1.0f64, |a, v| a.max(v.abs()));
        let mut vectors = Vec::new();
        let mut descriptions = Vec::new();
        for k in 0..nr {
            if eig.eigenvalues[k] > 1e-11 * scale {
                continue;
            }
            let c = eig.eigenvectors.column(k);
            let cmax = c.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let mut parts = Vec::new();
            for (bi, b) in self.dofs.beams.iter().enumerate() {
                for (m, what) in ["translation in u", "translation in w", "rotation"]
                    .iter()
                    .enumerate()
                {
                    if c[3 * bi + m].abs() > 0.1 * cmax {
                        parts.push(format!("beam '{}' {what}", b.name));
                    }
                }
            }
            descriptions.push(parts.join(" + "));
            let mut v = vec![0.0; self.dofs.len()];
            for (i, ri) in r.iter().enumerate() {
                if c[i] != 0.0 {
                    for (vv, x) in v.iter_mut().zip(ri) {
                        *vv += c[i] * x;
                    }
                }
            }
            vectors.push(v);
        }
        (vectors, descriptions)
    }

    /// Linear static solve K u = f with the constraints (supports, prescribed displacements).
    /// Returns [`SolveError::Mechanism`] when some rigid motion is not removed.
    pub fn solve_static(&self) -> Result<StaticSolution, SolveError> {
        self.solve_static_with_load(&self.load)
    }

    /// Static solve for a given full load vector (length = number of DOFs).
    pub fn solve_static_with_load(&self, load: &[f64]) -> Result<StaticSolution, SolveError> {
        let n = self.dofs.len();
        if load.len() != n {
            return Err(SolveError::Invalid(format!(
                "load vector has {} entries, expected {n}",
                load.len()
            )));
        }
        let (_, motions) = self.unrestrained_motions();
        if !motions.is_empty() {
            return Err(SolveError::Mechanism { motions });
        }
        let part = self.partition();
        let nf = part.free.len();
        // Right-hand side f_f - K_fp u_p.
        let mut up = vec![0.0; n];
        for &(g, v) in &self.constraints {
            up[g] = v;
        }
        let kup = sparse_mul(&self.stiffness, &up);
        let mut rhs = Mat::<f64>::zeros(nf, 1);
        for (k, &g) in part.free.iter().enumerate() {
            rhs[(k, 0)] = load[g] - kup[g];
        }
        let kff = part.reduce(&self.stiffness);
        let u_free: Vec<f64> = if nf == 0 {
            Vec::new()
        } else {
            let llt = kff
                .sp_cholesky(Side::Lower)
                .map_err(|e| SolveError::Factorization {
                    what: "static stiffness".into(),
                    detail: format!("{e:?}"),
                })?;
            let mut x = rhs.clone();
            llt.solve_in_place(x.as_mut());
            let u: Vec<f64> = (0..nf).map(|k| x[(k, 0)]).collect();
            // Residual check as a second guard against a numerically singular K_ff.
            let r = sparse_mul(&kff, &u);
            let res: f64 = r
                .iter()
                .enumerate()
                .map(|(k, v)| (v - rhs[(k, 0)]).powi(2))
                .sum::<f64>()
                .sqrt();
            let bn: f64 = (0..nf).map(|k| rhs[(k, 0)].powi(2)).sum::<f64>().sqrt();
            let kun: f64 = r.iter().map(|v| v * v).sum::<f64>().sqrt();
            if !u.iter().all(|v| v.is_finite()) || res > 1e-6 * (bn + kun).max(f64::MIN_POSITIVE) {
                return Err(SolveError::Factorization {
                    what: "static stiffness".into(),
                    detail: format!(
                        "relative residual {:e} too large",
                        res / (bn + kun).max(f64::MIN_POSITIVE)
                    ),
                });
            }
            u
        };
        let u = part.expand(&u_free, &self.constraints);
        let ku = sparse_mul(&self.stiffness, &u);
        let reactions = self
            .constraints
            .iter()
            .map(|&(g, _)| (g, ku[g] - load[g]))
            .collect();
        Ok(StaticSolution {
            spring_forces: self.spring_forces(&u),
            internal_forces: self.internal_forces(&u),
            displacement: u,
            reactions,
        })
    }

    /// Point-spring forces for a displacement vector, positive in compression: k (q_b - q_a).
    pub fn spring_forces(&self, u: &[f64]) -> Vec<f64> {
        self.springs
            .iter()
            .map(|s| s.stiffness * s.terms.iter().map(|&(i, c)| c * u[i]).sum::<f64>())
            .collect()
    }

    /// Internal forces N, V, M at both ends of every element from its end forces
    /// (K_e + K_foundation,e) u_e - f_e, where f_e is the element's equivalent distributed load.
    pub fn internal_forces(&self, u: &[f64]) -> Vec<ElementForces> {
        self.elements
            .iter()
            .map(|e| {
                let ue = Vector6::from_fn(|k, _| u[e.dofs[k]]);
                let f = (e.stiffness + e.foundation_stiffness) * ue - e.load;
                // End forces act on the element; the section force on a -x face is minus the internal force.
                let normal = [-f[0], f[3]];
                let shear = [-f[1], f[4]];
                let moment = [-f[2], f[5]];
                let stress = e.properties.section.fibre.map(|c| {
                    [
                        moment[0] * c / e.properties.section.inertia,
                        moment[1] * c / e.properties.section.inertia,
                    ]
                });
                ElementForces {
                    beam: e.beam,
                    x: e.x,
                    normal,
                    shear,
                    moment,
                    stress,
                }
            })
            .collect()
    }
}
