//! The hull's surge as a degree of freedom (docs/vessel.md, "Surge").
//!
//! Kinematics. The hull beam's DOFs are the axial motion u of its axis, the deflection w and the section
//! rotation theta ~ dw/dx. A point of a section at height z above the beam axis moves longitudinally by
//! u - z theta (plane sections). The beam axis lies `axis_height` = z_a above the database's reference
//! point, so the reference point sits at -z_a on the beam and its surge is xi_1 = u + z_a theta; with heave xi_3 = w and pitch (bow down) xi_5 = -theta, the rigid
//! pitch about the reference point is u = z_a, w = -x_db, theta = -1 (the body point's motion
//! xi + alpha x r with alpha = (0, xi_5, 0)).
//!
//! Radiation and excitation. The database's surge force and its couplings are pressures on the hull's
//! sections; they are applied at the reference point's height, where the database's pitch terms are
//! moments about, so that the heave-pitch model (fitted to A33, A35, A55 and X3, X5) keeps its moments:
//!
//! - A11(w), B11(w) distributed along the hull like the submerged sectional area S(x), as a foundation on
//!   u_r(x) = u + z_a theta (the surge of the section at the reference height). For the rigid modes u_r
//!   is 1 in surge and 0 in heave and pitch, so the foundation's rigid-body block is A11 alone;
//! - the couplings as local cross terms between u_r(x) and w(x) distributed along the hull: the surge force
//!   per metre due to the section's vertical motion, c13(x) = (alpha + beta x) sigma(x) with
//!   int c13 dx = A13 and -int x c13 dx = A15 (a unit pitch is w = -x), and the vertical force per metre
//!   due to the section's surge, c31(x), with int c31 dx = A31 and -int x c31 dx = A51; sigma(x) =
//!   S(x) / int S dx. Distributed, they put no point moment into the hull girder's bending moment;
//! - the surge wave force X1 distributed like the Froude-Krylov surge force of a wall-sided section,
//!   f1(x) ~ b(x) int_{-d}^0 D(k, z) dz e^{-i k x cos beta}, scaled to X1, on u_r.
//!
//! The rigid-body projection of the whole (the stiff-hull check) is then the database's 3 x 3 surge,
//! heave, pitch system.

use crate::distribution::Distribution;
use num_complex::Complex64 as C64;
use shipcargo_beam::element::{self, Dof};
use shipcargo_hydro::pressure::GL6;
use shipcargo_hydro::waves::WaterDepth;
use shipcargo_hydro::Matrix6;

/// Indices of surge, heave and pitch in the database's six DOFs.
pub const SURGE_HEAVE_PITCH: [usize; 3] = [0, 2, 4];

/// Natural frequency of the hull's rigid surge on the hold spring of harmonic 0, rad/s: far below any wave
/// frequency, so that the spring only removes the mean surge's indeterminacy (docs/vessel.md, "Surge").
pub const STATIC_HOLD_FREQUENCY: f64 = 0.01;

/// A 3 x 3 block over (surge, heave, pitch), database indexing A[i][j] = force i due to motion j.
pub type Block3 = [[f64; 3]; 3];

/// The (surge, heave, pitch) block of a 6 x 6 database matrix.
pub fn block(m: &Matrix6) -> Block3 {
    let d = SURGE_HEAVE_PITCH;
    std::array::from_fn(|i| std::array::from_fn(|j| m[d[i]][d[j]]))
}

/// The released surge: where the database's surge terms enter the hull.
#[derive(Debug, Clone, PartialEq)]
pub struct SurgeModel {
    /// Height of the beam axis above the database reference point, m.
    pub axis_height: f64,
    /// Global (u, w, theta) DOFs of the hull node at the reference point.
    pub reference_dofs: [usize; 3],
    /// Database (surge, heave, pitch) added-mass and damping blocks at the radiation grid frequencies,
    /// and the added mass at infinity and zero where the radiation model has those limits.
    pub added_mass: Vec<Block3>,
    pub damping: Vec<Block3>,
    pub added_mass_infinite: Option<Block3>,
    pub added_mass_zero: Option<Block3>,
    /// Shape of the surge radiation along the hull, database axes, unit integral (S(x) / int S dx).
    pub shape: Distribution,
    /// First and second moments of `shape` about the reference point, m and m^2.
    pub shape_moments: [f64; 2],
    /// Stiffness of the spring on the reference node's u in harmonic 0 only, N/m.
    pub hold_stiffness: f64,
}

impl SurgeModel {
    /// (alpha, beta) of a coupling distribution (alpha + beta x) sigma(x) whose integral is `force` and
    /// whose pitch moment -int x (.) dx is `moment`.
    pub fn coupling(&self, force: f64, moment: f64) -> (f64, f64) {
        let [m1, m2] = self.shape_moments;
        // alpha + beta m1 = force, alpha m1 + beta m2 = -moment; m2 - m1^2 > 0 (the shape's variance)
        let det = m2 - m1 * m1;
        (
            (force * m2 + moment * m1) / det,
            (-moment - m1 * force) / det,
        )
    }

    /// The surge terms of one element: [int sigma N_r N_r^T, int sigma N_r N_w^T, int x sigma N_r N_w^T]
    /// with sigma linear from c0 to c1 and x = xa + xi le in database axes (6-point Gauss: exact for the
    /// polynomial degrees involved, at most 7).
    pub fn element_matrices(
        &self,
        le: f64,
        phi: f64,
        xa: f64,
        c0: f64,
        c1: f64,
    ) -> [[[f64; 6]; 6]; 3] {
        let mut out = [[[0.0; 6]; 6]; 3];
        for (g, wg) in GL6 {
            let xi = 0.5 * (g + 1.0);
            let nr = self.reference_height_shape(xi, le, phi);
            let nw = element::shape_vector(Dof::W, xi, le, phi);
            let w = 0.5 * wg * le * (c0 + (c1 - c0) * xi);
            let x = xa + xi * le;
            for r in 0..6 {
                for c in 0..6 {
                    out[0][r][c] += w * nr[r] * nr[c];
                    out[1][r][c] += w * nr[r] * nw[c];
                    out[2][r][c] += w * x * nr[r] * nw[c];
                }
            }
        }
        out
    }

    /// Shape vector of u_r = u + z_a theta on an element at local coordinate xi.
    pub fn reference_height_shape(&self, xi: f64, le: f64, phi: f64) -> [f64; 6] {
        let nu = element::shape_vector(Dof::U, xi, le, phi);
        let nt = element::shape_vector(Dof::Theta, xi, le, phi);
        std::array::from_fn(|r| nu[r] + self.axis_height * nt[r])
    }
}

/// int_{-d}^0 D(k, z) dz, the depth integral of the incident pressure's attenuation over a wall-sided
/// section of draught d (m): (1 - e^{-k d}) / k in deep water, (sinh k h - sinh k (h - d)) / (k cosh k h) in
/// water of depth h. Tends to d as k -> 0.
pub fn depth_integral(k: f64, d: f64, depth: WaterDepth) -> f64 {
    if d <= 0.0 {
        return 0.0;
    }
    let kd = k * d;
    if kd < 1e-8 {
        return d;
    }
    match depth {
        WaterDepth::Infinite => -(-kd).exp_m1() / k,
        WaterDepth::Finite(h) => {
            let d = d.min(h);
            // e^{-k h} form of (sinh k h - sinh k (h - d)) / (k cosh k h), stable for large k h
            let e = |x: f64| (-x).exp();
            let num = (1.0 - e(2.0 * k * h)) - e(k * d) * (1.0 - e(2.0 * k * (h - d)));
            num / (k * (1.0 + e(2.0 * k * h)))
        }
    }
}

/// Complex 3 x 3 solve (Gaussian elimination with partial pivoting); None when singular.
pub fn solve3(z: [[C64; 3]; 3], f: [C64; 3]) -> Option<[C64; 3]> {
    let m = nalgebra::Matrix3::from_fn(|r, c| z[r][c]);
    let x = m.lu().solve(&nalgebra::Vector3::new(f[0], f[1], f[2]))?;
    Some([x[0], x[1], x[2]])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn depth_integral_is_the_integral_of_the_attenuation() {
        let (k, d) = (0.04, 6.5);
        for depth in [WaterDepth::Infinite, WaterDepth::Finite(30.0)] {
            // midpoint rule on the attenuation of the hydro crate
            let n = 20_000;
            let h = d / n as f64;
            let num: f64 = (0..n)
                .map(|i| {
                    let z = (i as f64 + 0.5) * h;
                    h * shipcargo_hydro::pressure::attenuation(k, z, depth)
                })
                .sum();
            let got = depth_integral(k, d, depth);
            assert!((got - num).abs() < 1e-8 * d, "{depth:?}: {got} vs {num}");
        }
        assert_eq!(depth_integral(0.0, d, WaterDepth::Infinite), d);
    }

    #[test]
    fn coupling_distribution_has_the_asked_force_and_moment() {
        let x = [-80.0, -20.0, 0.0, 30.0, 85.0];
        let s = [20.0, 250.0, 270.0, 260.0, 15.0];
        let total = Distribution::linear(&x, &s).raw_moments()[0];
        let shape = Distribution::linear(&x, &s.map(|v| v / total));
        let m = shape.raw_moments();
        let sm = SurgeModel {
            axis_height: 0.0,
            reference_dofs: [0, 1, 2],
            added_mass: vec![],
            damping: vec![],
            added_mass_infinite: None,
            added_mass_zero: None,
            shape,
            shape_moments: [m[1], m[2]],
            hold_stiffness: 0.0,
        };
        let (f, mo) = (2.6e6, 4.2e8);
        let (a, b) = sm.coupling(f, mo);
        let force = a * m[0] + b * m[1];
        let moment = -(a * m[1] + b * m[2]);
        assert!((force - f).abs() < 1e-9 * f && (moment - mo).abs() < 1e-9 * mo);
    }
}
