//! Time reconstruction of a periodic solution over one period: displacements, velocities, element
//! coordinates and forces at N equidistant instants t_j = (2 pi j / N) / omega.

use crate::error::HbmError;
use crate::fourier::FourierBasis;
use crate::problem::HbmProblem;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PeriodSeries {
    pub t: Vec<f64>,
    /// q[i][j]: DOF i at t_j; likewise qdot.
    pub q: Vec<Vec<f64>>,
    pub qdot: Vec<Vec<f64>>,
    /// Element coordinate g_e, its rate, and the element force f_e (positive = compression for contacts),
    /// per element coordinate (a friction contact has two, normal then tangential).
    pub g: Vec<Vec<f64>>,
    pub gdot: Vec<Vec<f64>>,
    pub force: Vec<Vec<f64>>,
}

/// Reconstruct one period from harmonic-major `coefficients` of all DOFs (as in a Solution/BranchPoint).
pub fn reconstruct(
    problem: &HbmProblem,
    omega: f64,
    coefficients: &[f64],
    samples: usize,
) -> Result<PeriodSeries, HbmError> {
    let h = problem.harmonics();
    let n = problem.n_dof();
    let b = FourierBasis::new(h, samples)?;
    let nco = b.n_coef();
    if coefficients.len() != n * nco {
        return Err(HbmError::input(
            "coefficients",
            format!("has {} values, expected {}", coefficients.len(), n * nco),
        ));
    }
    let t: Vec<f64> = (0..samples).map(|j| b.tau(j) / omega).collect();
    let mut q = Vec::with_capacity(n);
    let mut qdot = Vec::with_capacity(n);
    let mut c = vec![0.0; nco];
    let mut cd = vec![0.0; nco];
    for i in 0..n {
        for (blk, cv) in c.iter_mut().enumerate() {
            *cv = coefficients[blk * n + i];
        }
        b.derivative(&c, omega, &mut cd);
        let mut s = vec![0.0; samples];
        let mut sd = vec![0.0; samples];
        b.synthesize(&c, &mut s);
        b.synthesize(&cd, &mut sd);
        q.push(s);
        qdot.push(sd);
    }
    let mut g = Vec::new();
    let mut gdot = Vec::new();
    let mut force = Vec::new();
    for el in problem.elements() {
        let gs: Vec<f64> = (0..samples)
            .map(|j| (0..n).map(|i| el.direction[i] * q[i][j]).sum())
            .collect();
        let vs: Vec<f64> = (0..samples)
            .map(|j| (0..n).map(|i| el.direction[i] * qdot[i][j]).sum())
            .collect();
        force.push(
            gs.iter()
                .zip(vs.iter())
                .map(|(a, v)| el.eval(*a, *v).force)
                .collect(),
        );
        g.push(gs);
        gdot.push(vs);
    }
    // friction contacts: the normal coordinate and force, then the tangential ones (the Coulomb law
    // marched over these samples to its periodic state)
    for el in problem.friction() {
        let project = |w: &[f64], x: &[Vec<f64>]| -> Vec<f64> {
            (0..samples)
                .map(|j| (0..n).map(|i| w[i] * x[i][j]).sum())
                .collect()
        };
        let (gn, gt) = (project(&el.normal, &q), project(&el.tangent, &q));
        let (vn, vt) = (project(&el.normal, &qdot), project(&el.tangent, &qdot));
        let (fn_, ft) = el.period_forces(&gn, &gt, &vt);
        g.extend([gn, gt]);
        gdot.extend([vn, vt]);
        force.extend([fn_, ft]);
    }
    Ok(PeriodSeries {
        t,
        q,
        qdot,
        g,
        gdot,
        force,
    })
}
