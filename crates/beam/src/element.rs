//! The 2D Timoshenko beam element with interdependent interpolation (Friedman & Kosmatka 1993).
//!
//! Element DOFs are ordered `[u1, w1, theta1, u2, w2, theta2]`, theta ~ dw/dx (positive when w grows with
//! x). The transverse shape functions are the exact homogeneous solutions of the static Timoshenko
//! equations, so the element has no shear locking and reproduces statics exactly for nodal loads; the
//! shear parameter uses the *element* length, Phi = 12 E I / (kappa G A L_e^2) (thesis eq. 5.1 writes the
//! total length; see docs/beam.md). Euler-Bernoulli theory is Phi = 0 without rotary inertia.

use crate::section::BeamProperties;
use nalgebra::{SMatrix, SVector};

/// 6x6 element matrix.
pub type Matrix6 = SMatrix<f64, 6, 6>;
/// 6-vector of element DOFs or forces.
pub type Vector6 = SVector<f64, 6>;

/// Beam theory of a beam.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Theory {
    /// Shear deformation and rotary inertia included.
    #[default]
    Timoshenko,
    /// Phi = 0 and no rotary inertia.
    EulerBernoulli,
}

/// Element degree of freedom kind at a node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Dof {
    /// Axial displacement u (along x).
    U,
    /// Transverse displacement w (along z, up).
    W,
    /// Rotation theta ~ dw/dx.
    Theta,
}

impl Dof {
    /// Offset of this DOF inside a node (u = 0, w = 1, theta = 2).
    pub fn offset(self) -> usize {
        match self {
            Dof::U => 0,
            Dof::W => 1,
            Dof::Theta => 2,
        }
    }

    /// Lower-case name as used in the TOML schema.
    pub fn name(self) -> &'static str {
        match self {
            Dof::U => "u",
            Dof::W => "w",
            Dof::Theta => "theta",
        }
    }

    /// Parse "u", "w" or "theta".
    pub fn parse(s: &str) -> Option<Dof> {
        match s {
            "u" => Some(Dof::U),
            "w" => Some(Dof::W),
            "theta" => Some(Dof::Theta),
            _ => None,
        }
    }
}

/// Shear parameter Phi = 12 E I / (kappa G A L_e^2) of an element of length `le` (0 for Euler-Bernoulli).
pub fn shear_parameter(props: &BeamProperties, le: f64, theory: Theory) -> f64 {
    match (theory, props.kga()) {
        (Theory::Timoshenko, Some(kga)) => 12.0 * props.ei() / (kga * le * le),
        _ => 0.0,
    }
}

/// Element stiffness: axial bar EA/L plus the Timoshenko bending stiffness
/// EI / ((1 + Phi) L^3) [12, 6L, -12, 6L; 6L, (4+Phi)L^2, -6L, (2-Phi)L^2; ...].
pub fn stiffness(props: &BeamProperties, le: f64, theory: Theory) -> Matrix6 {
    let phi = shear_parameter(props, le, theory);
    let ea = props.ea() / le;
    let c = props.ei() / ((1.0 + phi) * le.powi(3));
    let l = le;
    let mut k = Matrix6::zeros();
    k[(0, 0)] = ea;
    k[(0, 3)] = -ea;
    k[(3, 0)] = -ea;
    k[(3, 3)] = ea;
    let b = [
        [12.0, 6.0 * l, -12.0, 6.0 * l],
        [6.0 * l, (4.0 + phi) * l * l, -6.0 * l, (2.0 - phi) * l * l],
        [-12.0, -6.0 * l, 12.0, -6.0 * l],
        [6.0 * l, (2.0 - phi) * l * l, -6.0 * l, (4.0 + phi) * l * l],
    ];
    scatter_bending(&mut k, &b, c);
    k
}

/// Consistent element mass: bar mass mu L / 6 [2 1; 1 2] (mu = rho A + non-structural mass) plus the
/// Friedman & Kosmatka (1993) translational and rotary-inertia matrices, both functions of Phi.
pub fn mass(props: &BeamProperties, le: f64, theory: Theory) -> Matrix6 {
    let phi = shear_parameter(props, le, theory);
    let mu = props.mass_per_length();
    let l = le;
    let mut m = Matrix6::zeros();
    m[(0, 0)] = mu * l / 3.0;
    m[(3, 3)] = mu * l / 3.0;
    m[(0, 3)] = mu * l / 6.0;
    m[(3, 0)] = mu * l / 6.0;
    let p2 = phi * phi;
    let ct = mu * l / (210.0 * (1.0 + phi).powi(2));
    let m11 = 70.0 * p2 + 147.0 * phi + 78.0;
    let m12 = (35.0 * p2 + 77.0 * phi + 44.0) * l / 4.0;
    let m13 = 35.0 * p2 + 63.0 * phi + 27.0;
    let m14 = -(35.0 * p2 + 63.0 * phi + 26.0) * l / 4.0;
    let m22 = (7.0 * p2 + 14.0 * phi + 8.0) * l * l / 4.0;
    let m24 = -(7.0 * p2 + 14.0 * phi + 6.0) * l * l / 4.0;
    let t = [
        [m11, m12, m13, m14],
        [m12, m22, -m14, m24],
        [m13, -m14, m11, -m12],
        [m14, m24, -m12, m22],
    ];
    scatter_bending(&mut m, &t, ct);
    if theory == Theory::Timoshenko {
        let rho_i = props.material.density * props.section.inertia;
        let cr = rho_i / (30.0 * (1.0 + phi).powi(2) * l);
        let r12 = (3.0 - 15.0 * phi) * l;
        let r22 = (10.0 * p2 + 5.0 * phi + 4.0) * l * l;
        let r24 = (5.0 * p2 - 5.0 * phi - 1.0) * l * l;
        let r = [
            [36.0, r12, -36.0, r12],
            [r12, r22, -r12, r24],
            [-36.0, -r12, 36.0, -r12],
            [r12, r24, -r12, r22],
        ];
        scatter_bending(&mut m, &r, cr);
    }
    m
}

/// Adds `c * b` into the bending DOFs (w1, theta1, w2, theta2) = (1, 2, 4, 5).
fn scatter_bending(target: &mut Matrix6, b: &[[f64; 4]; 4], c: f64) {
    const IDX: [usize; 4] = [1, 2, 4, 5];
    for i in 0..4 {
        for j in 0..4 {
            target[(IDX[i], IDX[j])] += c * b[i][j];
        }
    }
}

/// Interdependent shape functions at xi = x / L_e in [0, 1]: (N_w, N_theta) over (w1, theta1, w2, theta2),
/// Friedman & Kosmatka (1993) eq. 12-13. With Phi = 0 they are the cubic Hermite functions.
pub fn bending_shape(xi: f64, le: f64, phi: f64) -> ([f64; 4], [f64; 4]) {
    let d = 1.0 / (1.0 + phi);
    let x2 = xi * xi;
    let x3 = x2 * xi;
    let nw = [
        d * (2.0 * x3 - 3.0 * x2 - phi * xi + 1.0 + phi),
        d * le * (x3 - (2.0 + 0.5 * phi) * x2 + (1.0 + 0.5 * phi) * xi),
        d * (-2.0 * x3 + 3.0 * x2 + phi * xi),
        d * le * (x3 - (1.0 - 0.5 * phi) * x2 - 0.5 * phi * xi),
    ];
    let nt = [
        d * 6.0 / le * (x2 - xi),
        d * (3.0 * x2 - (4.0 + phi) * xi + 1.0 + phi),
        -d * 6.0 / le * (x2 - xi),
        d * (3.0 * x2 - (2.0 - phi) * xi),
    ];
    (nw, nt)
}

/// Shape functions of the element for a displacement direction `dof` as a 6-vector over the element DOFs:
/// axial u is linear, w uses N_w, theta uses N_theta.
pub fn shape_vector(dof: Dof, xi: f64, le: f64, phi: f64) -> Vector6 {
    let mut n = Vector6::zeros();
    match dof {
        Dof::U => {
            n[0] = 1.0 - xi;
            n[3] = xi;
        }
        Dof::W | Dof::Theta => {
            let (nw, nt) = bending_shape(xi, le, phi);
            let src = if dof == Dof::W { nw } else { nt };
            n[1] = src[0];
            n[2] = src[1];
            n[4] = src[2];
            n[5] = src[3];
        }
    }
    n
}

/// 4-point Gauss-Legendre on [0, 1]: exact for polynomials up to degree 7, i.e. a cubic x cubic x linear
/// integrand (foundation with linearly varying coefficient).
const GAUSS4: [(f64, f64); 4] = [
    (0.069_431_844_202_973_71, 0.173_927_422_568_726_93),
    (0.330_009_478_207_571_87, 0.326_072_577_431_273_07),
    (0.669_990_521_792_428_1, 0.326_072_577_431_273_07),
    (0.930_568_155_797_026_3, 0.173_927_422_568_726_93),
];

/// Consistent matrix of a distributed foundation coefficient c(x) per metre acting on `dof` (spring
/// N/m/m, damper N s/m/m or mass kg/m), varying linearly from `c0` at node 1 to `c1` at node 2:
/// \int_0^{L_e} c(x) N^T N dx with the element's own shape functions.
pub fn foundation_matrix(dof: Dof, le: f64, phi: f64, c0: f64, c1: f64) -> Matrix6 {
    let mut out = Matrix6::zeros();
    for &(xi, wgt) in &GAUSS4 {
        let n = shape_vector(dof, xi, le, phi);
        let c = c0 + (c1 - c0) * xi;
        out += (wgt * le * c) * n * n.transpose();
    }
    out
}

/// Consistent nodal load vector of a distributed load q(x) per metre on `dof`, linear from `q0` to `q1`:
/// \int_0^{L_e} q(x) N dx (exact for the cubic N with a linear q).
pub fn distributed_load(dof: Dof, le: f64, phi: f64, q0: f64, q1: f64) -> Vector6 {
    let mut out = Vector6::zeros();
    for &(xi, wgt) in &GAUSS4 {
        let n = shape_vector(dof, xi, le, phi);
        out += (wgt * le * (q0 + (q1 - q0) * xi)) * n;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::section::{Material, Section};

    fn props() -> BeamProperties {
        BeamProperties::new(
            Material::from_poisson(205e9, 0.3, 7850.0),
            Section::Rectangle {
                width: 0.3,
                height: 0.8,
                shear_coefficient: None,
            },
        )
        .unwrap()
    }

    /// Stiffness from the strain energy of the shape functions:
    /// \int EI N_theta'^T N_theta' + kGA (N_w' - N_theta)^T (N_w' - N_theta) dx, by finite-difference
    /// derivatives and Gauss quadrature; independent of the closed form.
    #[test]
    fn stiffness_matches_energy_of_shape_functions() {
        let p = props();
        for &le in &[0.3, 1.0, 4.0] {
            let phi = shear_parameter(&p, le, Theory::Timoshenko);
            let k = stiffness(&p, le, Theory::Timoshenko);
            let mut kb = SMatrix::<f64, 4, 4>::zeros();
            let h = 1e-6;
            for &(xi, wgt) in &GAUSS4 {
                let (_, nt) = bending_shape(xi, le, phi);
                let (wp, tp) = bending_shape(xi + h, le, phi);
                let (wm, tm) = bending_shape(xi - h, le, phi);
                let mut curv = SVector::<f64, 4>::zeros();
                let mut shear = SVector::<f64, 4>::zeros();
                for a in 0..4 {
                    curv[a] = (tp[a] - tm[a]) / (2.0 * h * le);
                    shear[a] = (wp[a] - wm[a]) / (2.0 * h * le) - nt[a];
                }
                kb += wgt
                    * le
                    * (p.ei() * curv * curv.transpose()
                        + p.kga().unwrap() * shear * shear.transpose());
            }
            let idx = [1, 2, 4, 5];
            for i in 0..4 {
                for j in 0..4 {
                    let a = k[(idx[i], idx[j])];
                    let scale = k[(idx[i], idx[i])].abs().max(k[(idx[j], idx[j])].abs());
                    assert!(
                        (a - kb[(i, j)]).abs() < 1e-6 * scale,
                        "le {le} ({i},{j}) {a} vs {}",
                        kb[(i, j)]
                    );
                }
            }
        }
    }

    /// Consistent mass from the kinetic energy of the shape functions, \int mu N_w^T N_w + rho I N_t^T N_t.
    #[test]
    fn mass_matches_kinetic_energy_of_shape_functions() {
        let p = props();
        for &le in &[0.3, 1.0, 4.0] {
            let phi = shear_parameter(&p, le, Theory::Timoshenko);
            let m = mass(&p, le, Theory::Timoshenko);
            let mw = foundation_matrix(Dof::W, le, phi, p.mass_per_length(), p.mass_per_length());
            let rho_i = p.material.density * p.section.inertia;
            let mt = foundation_matrix(Dof::Theta, le, phi, rho_i, rho_i);
            let mu = foundation_matrix(Dof::U, le, phi, p.mass_per_length(), p.mass_per_length());
            let reference = mw + mt + mu;
            for i in 0..6 {
                for j in 0..6 {
                    let scale = m[(i, i)].abs().max(m[(j, j)].abs());
                    assert!(
                        (m[(i, j)] - reference[(i, j)]).abs()
                            < 1e-12 * scale.max(1.0) + 1e-10 * scale
                    );
                }
            }
        }
    }

    #[test]
    fn rigid_body_motions_have_no_strain_energy() {
        let p = props();
        let le = 0.7;
        let k = stiffness(&p, le, Theory::Timoshenko);
        let modes = [
            Vector6::new(1.0, 0.0, 0.0, 1.0, 0.0, 0.0),
            Vector6::new(0.0, 1.0, 0.0, 0.0, 1.0, 0.0),
            Vector6::new(0.0, 0.0, 1.0, 0.0, le, 1.0),
        ];
        for r in modes {
            assert!((k * r).norm() < 1e-6 * k.norm());
        }
        assert!((k - k.transpose()).norm() < 1e-9 * k.norm());
    }
}
