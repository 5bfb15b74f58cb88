//! The user-facing system definition (TOML for the CLI, dicts via serde_json for Python): serde types,
//! validation with messages that name the field, and construction of the [`HbmProblem`].
//!
//! Schema (docs/hbm.md has the full description):
//! ```toml
//! [system]
//! mass = [[1.0, 0.0], [0.0, 1.0]]
//! damping = [[0.06, -0.03], [-0.03, 0.06]]
//! stiffness = [[2.0, -1.0], [-1.0, 2.0]]
//! [excitation]             # f(t) = cos * cos(w t) + sin * sin(w t) (+ static)
//! cos = [0.0, 0.1]
//! [[nonlinear]]
//! type = "unilateral_spring"
//! direction = [1.0, 0.0]
//! stiffness = 100.0
//! gap = 1.0
//! [hbm]
//! harmonics = 21
//! samples = 1024
//! [continuation]
//! from = 0.8
//! to = 0.5
//! step = 0.0085
//! ```

use crate::branch::{Branch, ContinuationSettings, Progress};
use crate::driver::continue_branch;
use crate::elements::{Law, NonlinearElement, Regularization};
use crate::error::HbmError;
use crate::fourier::default_samples;
use crate::friction::{FrictionContact, FrictionElement, FrictionLaw};
use crate::linear::ConstantMdk;
use crate::newton::NewtonSettings;
use crate::problem::{Excitation, Formulation, HbmProblem, HbmSettings};
use num_complex::Complex64 as C64;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MatricesSpec {
    pub mass: Vec<Vec<f64>>,
    #[serde(default)]
    pub damping: Option<Vec<Vec<f64>>>,
    pub stiffness: Vec<Vec<f64>>,
}

/// A higher force harmonic: f += cos * cos(k w t) + sin * sin(k w t).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForceHarmonicSpec {
    pub harmonic: usize,
    #[serde(default)]
    pub cos: Option<Vec<f64>>,
    #[serde(default)]
    pub sin: Option<Vec<f64>>,
}

/// Imposed displacement of one DOF (1-based): q = static + cos cos(w t) + sin sin(w t).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImposedSpec {
    pub dof: usize,
    #[serde(default, rename = "static")]
    pub static_: f64,
    #[serde(default)]
    pub cos: f64,
    #[serde(default)]
    pub sin: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ExcitationSpec {
    #[serde(default)]
    pub cos: Option<Vec<f64>>,
    #[serde(default)]
    pub sin: Option<Vec<f64>>,
    #[serde(default, rename = "static")]
    pub static_: Option<Vec<f64>>,
    #[serde(default)]
    pub harmonics: Vec<ForceHarmonicSpec>,
    #[serde(default)]
    pub imposed: Vec<ImposedSpec>,
}

fn default_form() -> Regularization {
    Regularization::Tanh
}
fn default_parameter() -> f64 {
    1000.0
}

/// One nonlinear element; `type` selects the law, `direction` is W over all DOFs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum NonlinearSpec {
    UnilateralSpring {
        direction: Vec<f64>,
        stiffness: f64,
        #[serde(default)]
        gap: f64,
        /// Dashpot c acting only while in contact, f = (k u + c v) H(u).
        #[serde(default)]
        damping: f64,
    },
    RegularizedUnilateral {
        direction: Vec<f64>,
        stiffness: f64,
        #[serde(default)]
        gap: f64,
        /// Dashpot c weighted by the form's smooth contact step.
        #[serde(default)]
        damping: f64,
        #[serde(default = "default_form")]
        form: Regularization,
        /// Regularisation parameter p [1/length]; the thesis uses 1000.
        #[serde(default = "default_parameter")]
        parameter: f64,
    },
    CubicSpring {
        direction: Vec<f64>,
        stiffness: f64,
        #[serde(default)]
        gap: f64,
    },
    Polynomial {
        direction: Vec<f64>,
        /// Coefficients of u, u^2, u^3, ...
        coefficients: Vec<f64>,
        #[serde(default)]
        gap: f64,
    },
    TanhFriction {
        direction: Vec<f64>,
        friction_force: f64,
        velocity_scale: f64,
    },
    /// A friction contact on two coordinates ([`FrictionElement`]): normal spring k_n max(g_n - gap, 0)
    /// along `normal` and a Jenkins element (or the regularised law) along `tangent`.
    FrictionContact {
        normal: Vec<f64>,
        tangent: Vec<f64>,
        normal_stiffness: f64,
        tangential_stiffness: f64,
        /// mu.
        friction: f64,
        #[serde(default)]
        gap: f64,
        #[serde(default)]
        law: FrictionLawSpec,
        /// v_s [m/s] of `law = "regularized"`.
        #[serde(default)]
        velocity_scale: Option<f64>,
        /// The slip point while sticking over the whole period [m] (default 0).
        #[serde(default)]
        initial_slip_point: f64,
    },
}

/// `law` of a friction contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FrictionLawSpec {
    #[default]
    Coulomb,
    Regularized,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HbmSpec {
    pub harmonics: i64,
    #[serde(default)]
    pub samples: Option<i64>,
    #[serde(default)]
    pub formulation: Formulation,
    #[serde(default)]
    pub newton: NewtonSettings,
}

/// The whole system definition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemSpec {
    pub system: MatricesSpec,
    #[serde(default)]
    pub excitation: ExcitationSpec,
    #[serde(default)]
    pub nonlinear: Vec<NonlinearSpec>,
    pub hbm: HbmSpec,
    #[serde(default)]
    pub continuation: Option<ContinuationSettings>,
}

fn check_square(name: &str, a: &[Vec<f64>], n: usize, symmetric: bool) -> Result<(), HbmError> {
    if a.len() != n {
        return Err(HbmError::input(
            format!("system.{name}"),
            format!(
                "has {} rows, expected {n} (the size of system.stiffness)",
                a.len()
            ),
        ));
    }
    let mut amax = 0.0f64;
    for (i, row) in a.iter().enumerate() {
        if row.len() != n {
            return Err(HbmError::input(
                format!("system.{name}[{i}]"),
                format!(
                    "has {} entries, expected {n} (matrix must be square)",
                    row.len()
                ),
            ));
        }
        for (j, v) in row.iter().enumerate() {
            if !v.is_finite() {
                return Err(HbmError::input(
                    format!("system.{name}[{i}][{j}]"),
                    format!("non-finite value {v}"),
                ));
            }
            amax = amax.max(v.abs());
        }
    }
    if symmetric {
        for i in 0..n {
            for j in 0..i {
                if (a[i][j] - a[j][i]).abs() > 1e-9 * amax {
                    return Err(HbmError::input(
                        format!("system.{name}"),
                        format!(
                            "must be symmetric: [{i}][{j}] = {} but [{j}][{i}] = {}",
                            a[i][j], a[j][i]
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}

fn check_vec(field: &str, v: &[f64], n: usize) -> Result<(), HbmError> {
    if v.len() != n {
        return Err(HbmError::input(
            field,
            format!("has {} entries, expected {n} (one per DOF)", v.len()),
        ));
    }
    if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(HbmError::input(
            format!("{field}[{i}]"),
            format!("non-finite value {x}"),
        ));
    }
    Ok(())
}

impl SystemSpec {
    pub fn from_toml_str(s: &str) -> Result<Self, HbmError> {
        let spec: SystemSpec =
            toml::from_str(s).map_err(|e| HbmError::input("toml", e.to_string()))?;
        spec.validate()?;
        Ok(spec)
    }

    pub fn from_json_str(s: &str) -> Result<Self, HbmError> {
        let spec: SystemSpec =
            serde_json::from_str(s).map_err(|e| HbmError::input("json", e.to_string()))?;
        spec.validate()?;
        Ok(spec)
    }

    pub fn n_dof(&self) -> usize {
        self.system.stiffness.len()
    }

    pub fn validate(&self) -> Result<(), HbmError> {
        let n = self.n_dof();
        if n == 0 {
            return Err(HbmError::input("system.stiffness", "is empty"));
        }
        check_square("stiffness", &self.system.stiffness, n, true)?;
        check_square("mass", &self.system.mass, n, true)?;
        // a negative diagonal entry makes the mass matrix indefinite: kinetic energy below zero
        for (i, row) in self.system.mass.iter().enumerate() {
            if row[i] < 0.0 {
                return Err(HbmError::input(
                    format!("system.mass[{i}][{i}]"),
                    format!(
                        "{} is negative: a mass matrix must be positive semi-definite",
                        row[i]
                    ),
                ));
            }
        }
        if let Some(d) = &self.system.damping {
            check_square("damping", d, n, false)?;
        }
        let ex = &self.excitation;
        for (name, v) in [("cos", &ex.cos), ("sin", &ex.sin), ("static", &ex.static_)] {
            if let Some(v) = v {
                check_vec(&format!("excitation.{name}"), v, n)?;
            }
        }
        let h = self.hbm.harmonics;
        if h <= 0 {
            return Err(HbmError::input(
                "hbm.harmonics",
                format!("must be a positive integer, got {h}"),
            ));
        }
        if let Some(s) = self.hbm.samples {
            if s < 2 * h + 1 {
                return Err(HbmError::input(
                    "hbm.samples",
                    format!(
                        "{s} samples cannot resolve {h} harmonics (need at least 2H+1 = {})",
                        2 * h + 1
                    ),
                ));
            }
        }
        for (i, fh) in ex.harmonics.iter().enumerate() {
            if fh.harmonic == 0 || fh.harmonic as i64 > h {
                return Err(HbmError::input(
                    format!("excitation.harmonics[{i}].harmonic"),
                    format!("must be in 1..={h}, got {}", fh.harmonic),
                ));
            }
            for (name, v) in [("cos", &fh.cos), ("sin", &fh.sin)] {
                if let Some(v) = v {
                    check_vec(&format!("excitation.harmonics[{i}].{name}"), v, n)?;
                }
            }
        }
        let mut seen = vec![false; n];
        for (i, im) in ex.imposed.iter().enumerate() {
            if im.dof == 0 || im.dof > n {
                return Err(HbmError::input(
                    format!("excitation.imposed[{i}].dof"),
                    format!("must be in 1..={n} (1-based), got {}", im.dof),
                ));
            }
            if seen[im.dof - 1] {
                return Err(HbmError::input(
                    format!("excitation.imposed[{i}].dof"),
                    format!("DOF {} is imposed twice", im.dof),
                ));
            }
            seen[im.dof - 1] = true;
            if ![im.static_, im.cos, im.sin].iter().all(|v| v.is_finite()) {
                return Err(HbmError::input(
                    format!("excitation.imposed[{i}]"),
                    "non-finite value",
                ));
            }
        }
        for (e, el) in self.nonlinear.iter().enumerate() {
            let f = |name: &str| format!("nonlinear[{e}].{name}");
            let pos = |name: &str, v: f64| -> Result<(), HbmError> {
                if v > 0.0 && v.is_finite() {
                    Ok(())
                } else {
                    Err(HbmError::input(
                        f(name),
                        format!("must be positive, got {v}"),
                    ))
                }
            };
            let fin = |name: &str, v: f64| -> Result<(), HbmError> {
                if v.is_finite() {
                    Ok(())
                } else {
                    Err(HbmError::input(f(name), format!("must be finite, got {v}")))
                }
            };
            let non_negative = |name: &str, v: f64| -> Result<(), HbmError> {
                if v.is_finite() && v >= 0.0 {
                    Ok(())
                } else {
                    Err(HbmError::input(f(name), format!("must be >= 0, got {v}")))
                }
            };
            let dir = match el {
                NonlinearSpec::UnilateralSpring {
                    direction,
                    stiffness,
                    gap,
                    damping,
                } => {
                    pos("stiffness", *stiffness)?;
                    fin("gap", *gap)?;
                    non_negative("damping", *damping)?;
                    direction
                }
                NonlinearSpec::RegularizedUnilateral {
                    direction,
                    stiffness,
                    gap,
                    damping,
                    parameter,
                    ..
                } => {
                    pos("stiffness", *stiffness)?;
                    fin("gap", *gap)?;
                    non_negative("damping", *damping)?;
                    pos("parameter", *parameter)?;
                    direction
                }
                NonlinearSpec::CubicSpring {
                    direction,
                    stiffness,
                    gap,
                } => {
                    fin("stiffness", *stiffness)?;
                    fin("gap", *gap)?;
                    direction
                }
                NonlinearSpec::Polynomial {
                    direction,
                    coefficients,
                    gap,
                } => {
                    if coefficients.is_empty() {
                        return Err(HbmError::input(f("coefficients"), "must not be empty"));
                    }
                    for c in coefficients {
                        fin("coefficients", *c)?;
                    }
                    fin("gap", *gap)?;
                    direction
                }
                NonlinearSpec::TanhFriction {
                    direction,
                    friction_force,
                    velocity_scale,
                } => {
                    fin("friction_force", *friction_force)?;
                    pos("velocity_scale", *velocity_scale)?;
                    direction
                }
                NonlinearSpec::FrictionContact {
                    normal,
                    tangent,
                    law,
                    velocity_scale,
                    ..
                } => {
                    match (law, velocity_scale) {
                        (FrictionLawSpec::Regularized, None) => {
                            return Err(HbmError::input(
                                f("velocity_scale"),
                                "is required with law = \"regularized\"",
                            ))
                        }
                        (FrictionLawSpec::Coulomb, Some(v)) => {
                            return Err(HbmError::input(
                                f("velocity_scale"),
                                format!("{v} is used only with law = \"regularized\""),
                            ))
                        }
                        _ => {}
                    }
                    // stiffnesses, mu, gap, velocity scale and slip point by the element's own checks
                    friction_element(el)
                        .expect("a friction contact")
                        .validate(&format!("nonlinear[{e}]"))?;
                    check_vec(&f("normal"), normal, n)?;
                    if normal.iter().all(|&w| w == 0.0) {
                        return Err(HbmError::input(f("normal"), "must not be all zero"));
                    }
                    if normal.iter().enumerate().all(|(i, &w)| w == 0.0 || seen[i]) {
                        return Err(HbmError::input(f("normal"), "acts only on imposed DOFs"));
                    }
                    tangent
                }
            };
            let name = match el {
                NonlinearSpec::FrictionContact { .. } => "tangent",
                _ => "direction",
            };
            check_vec(&f(name), dir, n)?;
            if dir.iter().all(|&w| w == 0.0) {
                return Err(HbmError::input(f(name), "must not be all zero"));
            }
            if dir.iter().enumerate().all(|(i, &w)| w == 0.0 || seen[i]) {
                return Err(HbmError::input(f(name), "acts only on imposed DOFs"));
            }
        }
        if let Some(c) = &self.continuation {
            c.validate()?;
        }
        Ok(())
    }

    pub fn hbm_settings(&self) -> HbmSettings {
        let h = self.hbm.harmonics.max(1) as usize;
        HbmSettings {
            harmonics: h,
            samples: self
                .hbm
                .samples
                .map(|s| s as usize)
                .unwrap_or_else(|| default_samples(h)),
            formulation: self.hbm.formulation,
            newton: self.hbm.newton,
        }
    }

    /// The single-coordinate elements of `[[nonlinear]]` (every type but `friction_contact`), in order.
    pub fn elements(&self) -> Vec<NonlinearElement> {
        self.nonlinear.iter().filter_map(single_element).collect()
    }

    /// The friction contacts of `[[nonlinear]]` (`type = "friction_contact"`), in order.
    pub fn friction(&self) -> Vec<FrictionElement> {
        self.nonlinear.iter().filter_map(friction_element).collect()
    }

    pub fn excitation(&self) -> Excitation {
        let n = self.n_dof();
        let ex = &self.excitation;
        let z = vec![0.0; n];
        let mut force = Vec::new();
        if let Some(s) = &ex.static_ {
            force.push((0, s.iter().map(|&v| C64::new(v, 0.0)).collect()));
        }
        let c = ex.cos.as_ref().unwrap_or(&z);
        let s = ex.sin.as_ref().unwrap_or(&z);
        force.push((
            1,
            c.iter()
                .zip(s.iter())
                .map(|(&c, &s)| C64::new(c, -s))
                .collect(),
        ));
        for fh in &ex.harmonics {
            let c = fh.cos.as_ref().unwrap_or(&z);
            let s = fh.sin.as_ref().unwrap_or(&z);
            force.push((
                fh.harmonic,
                c.iter()
                    .zip(s.iter())
                    .map(|(&c, &s)| C64::new(c, -s))
                    .collect(),
            ));
        }
        let imposed_dofs: Vec<usize> = ex.imposed.iter().map(|i| i.dof - 1).collect();
        let mut imposed = Vec::new();
        if !imposed_dofs.is_empty() {
            imposed.push((
                0,
                ex.imposed
                    .iter()
                    .map(|i| C64::new(i.static_, 0.0))
                    .collect(),
            ));
            imposed.push((
                1,
                ex.imposed.iter().map(|i| C64::new(i.cos, -i.sin)).collect(),
            ));
        }
        Excitation {
            force,
            imposed_dofs,
            imposed,
        }
    }

    /// Validate and build the harmonic balance problem.
    pub fn build(&self) -> Result<HbmProblem, HbmError> {
        self.validate()?;
        let n = self.n_dof();
        let zero = vec![vec![0.0; n]; n];
        let d = self.system.damping.as_ref().unwrap_or(&zero);
        let lin = ConstantMdk::from_dense(&self.system.mass, d, &self.system.stiffness)?;
        let problem = HbmProblem::new(
            Arc::new(lin),
            self.elements(),
            &self.excitation(),
            self.hbm_settings(),
        )?;
        let friction = self.friction();
        if friction.is_empty() {
            Ok(problem)
        } else {
            problem.with_friction(friction)
        }
    }

    /// Build and run the `[continuation]` of this system.
    pub fn run(&self, progress: &mut dyn FnMut(&Progress) -> bool) -> Result<Branch, HbmError> {
        let Some(c) = &self.continuation else {
            return Err(HbmError::input(
                "continuation",
                "missing [continuation] table (from, to, step)",
            ));
        };
        let problem = self.build()?;
        continue_branch(&problem, c, progress)
    }
}

/// The element of a single-coordinate `[[nonlinear]]` entry (None for a friction contact).
fn single_element(el: &NonlinearSpec) -> Option<NonlinearElement> {
    Some(match el {
        NonlinearSpec::UnilateralSpring {
            direction,
            stiffness,
            gap,
            damping,
        } => NonlinearElement {
            law: if *damping == 0.0 {
                Law::Unilateral {
                    stiffness: *stiffness,
                }
            } else {
                Law::DampedUnilateral {
                    stiffness: *stiffness,
                    damping: *damping,
                }
            },
            direction: direction.clone(),
            gap: *gap,
        },
        NonlinearSpec::RegularizedUnilateral {
            direction,
            stiffness,
            gap,
            damping,
            form,
            parameter,
        } => NonlinearElement {
            law: if *damping == 0.0 {
                Law::RegularizedUnilateral {
                    stiffness: *stiffness,
                    form: *form,
                    parameter: *parameter,
                }
            } else {
                Law::DampedRegularizedUnilateral {
                    stiffness: *stiffness,
                    damping: *damping,
                    form: *form,
                    parameter: *parameter,
                }
            },
            direction: direction.clone(),
            gap: *gap,
        },
        NonlinearSpec::CubicSpring {
            direction,
            stiffness,
            gap,
        } => NonlinearElement {
            law: Law::Cubic {
                stiffness: *stiffness,
            },
            direction: direction.clone(),
            gap: *gap,
        },
        NonlinearSpec::Polynomial {
            direction,
            coefficients,
            gap,
        } => NonlinearElement {
            law: Law::Polynomial {
                coefficients: coefficients.clone(),
            },
            direction: direction.clone(),
            gap: *gap,
        },
        NonlinearSpec::TanhFriction {
            direction,
            friction_force,
            velocity_scale,
        } => NonlinearElement {
            law: Law::TanhFriction {
                friction_force: *friction_force,
                velocity_scale: *velocity_scale,
            },
            direction: direction.clone(),
            gap: 0.0,
        },
        NonlinearSpec::FrictionContact { .. } => return None,
    })
}

/// The friction contact of a `type = "friction_contact"` entry (None for the other types).
fn friction_element(el: &NonlinearSpec) -> Option<FrictionElement> {
    let NonlinearSpec::FrictionContact {
        normal,
        tangent,
        normal_stiffness,
        tangential_stiffness,
        friction,
        gap,
        law,
        velocity_scale,
        initial_slip_point,
    } = el
    else {
        return None;
    };
    Some(FrictionElement {
        contact: FrictionContact {
            normal_stiffness: *normal_stiffness,
            tangential_stiffness: *tangential_stiffness,
            friction: *friction,
            gap: *gap,
        },
        law: match law {
            FrictionLawSpec::Coulomb => FrictionLaw::Coulomb,
            FrictionLawSpec::Regularized => FrictionLaw::Regularized {
                velocity_scale: velocity_scale.unwrap_or(f64::NAN),
            },
        },
        normal: normal.clone(),
        tangent: tangent.clone(),
        initial_slip_point: *initial_slip_point,
        applies_normal_force: true,
        stick_spring_in_linear_part: false,
    })
}
