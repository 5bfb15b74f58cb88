//! Materials, cross-sections and the per-segment beam properties the elements use.
//!
//! Shear coefficients (kappa = shear area / area):
//! - rectangle: 5/6 (the energy-consistent value of the parabolic shear stress distribution);
//! - circular tube: Cowper's (1966) hollow-circle formula at nu = 0 (see [`tube_shear_coefficient`]):
//!   exactly 0.5 in the thin-wall limit (the value the thesis uses for monopiles), 6/7 for a solid
//!   circle, continuous in between; see docs/beam.md.
//! - general: the user gives the shear area (or kappa) directly.

use crate::error::ModelError;

/// Linear elastic isotropic material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Young's modulus E, Pa.
    pub youngs_modulus: f64,
    /// Shear modulus G, Pa.
    pub shear_modulus: f64,
    /// Density, kg/m^3.
    pub density: f64,
}

impl Material {
    /// Material from E and Poisson's ratio: G = E / (2 (1 + nu)).
    pub fn from_poisson(youngs_modulus: f64, poisson: f64, density: f64) -> Self {
        Material {
            youngs_modulus,
            shear_modulus: youngs_modulus / (2.0 * (1.0 + poisson)),
            density,
        }
    }

    /// Material from E and G directly.
    pub fn new(youngs_modulus: f64, shear_modulus: f64, density: f64) -> Self {
        Material {
            youngs_modulus,
            shear_modulus,
            density,
        }
    }

    /// Checks E > 0, G > 0, density >= 0; `context` names the owner (e.g. "beam 'pile'").
    pub fn validate(&self, context: &str) -> Result<(), ModelError> {
        positive(context, "youngs_modulus", self.youngs_modulus)?;
        positive(context, "shear_modulus", self.shear_modulus)?;
        non_negative(context, "density", self.density)
    }
}

/// Cross-section shape. `shear_coefficient` overrides the default kappa where given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Section {
    /// Circular tube, outer diameter and wall thickness (thickness = diameter / 2 gives a solid bar).
    Tube {
        diameter: f64,
        thickness: f64,
        shear_coefficient: Option<f64>,
    },
    /// Solid rectangle; `height` is the depth in z (the bending direction), `width` in y.
    Rectangle {
        width: f64,
        height: f64,
        shear_coefficient: Option<f64>,
    },
    /// Any section: area, second moment about the bending axis, shear area kappa*A (needed for
    /// Timoshenko theory), and optionally the extreme-fibre distance c for the bending stress M c / I.
    General {
        area: f64,
        inertia: f64,
        shear_area: Option<f64>,
        fibre: Option<f64>,
    },
}

/// Geometric section properties the element uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionProperties {
    /// Area A, m^2.
    pub area: f64,
    /// Second moment of area I about the bending axis, m^4.
    pub inertia: f64,
    /// Shear area kappa*A, m^2 (None: only Euler-Bernoulli theory possible).
    pub shear_area: Option<f64>,
    /// Extreme-fibre distance c for the bending stress, m (None: stress not reported).
    pub fibre: Option<f64>,
}

impl Section {
    /// Area, inertia, shear area and fibre distance; errors name the field and value.
    pub fn properties(&self, context: &str) -> Result<SectionProperties, ModelError> {
        match *self {
            Section::Tube {
                diameter,
                thickness,
                shear_coefficient,
            } => {
                positive(context, "section.diameter", diameter)?;
                positive(context, "section.thickness", thickness)?;
                if thickness > 0.5 * diameter {
                    return Err(ModelError::new(format!(
                        "{context}: section.thickness must be <= diameter / 2 = {}, got {thickness}",
                        0.5 * diameter
                    )));
                }
                let ro = 0.5 * diameter;
                let ri = ro - thickness;
                let area = std::f64::consts::PI * (ro * ro - ri * ri);
                let inertia = std::f64::consts::PI / 4.0 * (ro.powi(4) - ri.powi(4));
                let kappa = match shear_coefficient {
                    Some(k) => check_kappa(context, k)?,
                    None => tube_shear_coefficient(ro, ri),
                };
                Ok(SectionProperties {
                    area,
                    inertia,
                    shear_area: Some(kappa * area),
                    fibre: Some(ro),
                })
            }
            Section::Rectangle {
                width,
                height,
                shear_coefficient,
            } => {
                positive(context, "section.width", width)?;
                positive(context, "section.height", height)?;
                let area = width * height;
                let kappa = match shear_coefficient {
                    Some(k) => check_kappa(context, k)?,
                    None => 5.0 / 6.0,
                };
                Ok(SectionProperties {
                    area,
                    inertia: width * height.powi(3) / 12.0,
                    shear_area: Some(kappa * area),
                    fibre: Some(0.5 * height),
                })
            }
            Section::General {
                area,
                inertia,
                shear_area,
                fibre,
            } => {
                positive(context, "section.area", area)?;
                positive(context, "section.inertia", inertia)?;
                if let Some(s) = shear_area {
                    positive(context, "section.shear_area", s)?;
                }
                if let Some(c) = fibre {
                    positive(context, "section.fibre", c)?;
                }
                Ok(SectionProperties {
                    area,
                    inertia,
                    shear_area,
                    fibre,
                })
            }
        }
    }
}

fn check_kappa(context: &str, k: f64) -> Result<f64, ModelError> {
    if !(k > 0.0 && k <= 1.0) {
        return Err(ModelError::new(format!(
            "{context}: section.shear_coefficient must be in (0, 1], got {k}"
        )));
    }
    Ok(k)
}

/// Shear coefficient of a circular tube with outer radius `ro` and inner radius `ri` (0 = solid):
/// Cowper (1966), kappa = 6 (1 + nu) (1 + m^2)^2 / ((7 + 6 nu) (1 + m^2)^2 + (20 + 12 nu) m^2), m = ri / ro,
/// evaluated at nu = 0. At nu = 0 Cowper's formulas give the classical values this crate uses elsewhere:
/// 5/6 for the rectangle and exactly 0.5 for a thin-walled tube (the shear-flow energy value the thesis
/// uses); a solid circle gets 6/7. Give `shear_coefficient` to use a Poisson-dependent value instead.
pub fn tube_shear_coefficient(ro: f64, ri: f64) -> f64 {
    let m = ri / ro;
    let a = (1.0 + m * m).powi(2);
    6.0 * a / (7.0 * a + 20.0 * m * m)
}

/// Properties of one stretch of beam, constant along it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamProperties {
    pub material: Material,
    pub section: SectionProperties,
    /// Non-structural mass per metre, kg/m (moves in u and w with the axis; no rotary inertia).
    pub nonstructural_mass: f64,
}

impl BeamProperties {
    /// Properties from a material and a section shape.
    pub fn new(material: Material, section: Section) -> Result<Self, ModelError> {
        Ok(BeamProperties {
            material,
            section: section.properties("beam")?,
            nonstructural_mass: 0.0,
        })
    }

    /// Mass per metre, rho A + non-structural mass.
    pub fn mass_per_length(&self) -> f64 {
        self.material.density * self.section.area + self.nonstructural_mass
    }

    pub fn ea(&self) -> f64 {
        self.material.youngs_modulus * self.section.area
    }

    pub fn ei(&self) -> f64 {
        self.material.youngs_modulus * self.section.inertia
    }

    /// kappa G A (None when no shear area is known).
    pub fn kga(&self) -> Option<f64> {
        self.section
            .shear_area
            .map(|s| s * self.material.shear_modulus)
    }

    pub(crate) fn validate(&self, context: &str) -> Result<(), ModelError> {
        self.material.validate(context)?;
        positive(context, "section.area", self.section.area)?;
        positive(context, "section.inertia", self.section.inertia)?;
        non_negative(context, "nonstructural_mass", self.nonstructural_mass)
    }
}

pub(crate) fn positive(context: &str, field: &str, v: f64) -> Result<(), ModelError> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(ModelError::new(format!(
            "{context}: {field} must be > 0, got {v}"
        )))
    }
}

pub(crate) fn non_negative(context: &str, field: &str, v: f64) -> Result<(), ModelError> {
    if v >= 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(ModelError::new(format!(
            "{context}: {field} must be >= 0, got {v}"
        )))
    }
}

pub(crate) fn finite(context: &str, field: &str, v: f64) -> Result<(), ModelError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(ModelError::new(format!(
            "{context}: {field} must be a finite number, got {v}"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tube_kappa_limits() {
        // Thin wall: the shear flow q = V S / I of a thin ring has the energy form factor 2 (kappa = 0.5):
        // tau = V sin(phi) / (pi R t), \int tau^2 dA = V^2 / (pi R t), kappa A = pi R t = A / 2.
        assert!((tube_shear_coefficient(1.0, 0.9999) - 0.5).abs() < 1e-6);
        // Solid circle, Cowper at nu = 0: 6/7.
        assert!((tube_shear_coefficient(1.0, 0.0) - 6.0 / 7.0).abs() < 1e-12);
    }

    #[test]
    fn tube_properties_monopile() {
        let p = Section::Tube {
            diameter: 8.0,
            thickness: 0.08,
            shear_coefficient: None,
        }
        .properties("t")
        .unwrap();
        assert!((p.inertia - 15.6).abs() < 0.05);
        assert!((p.area - 2.0).abs() < 0.02);
    }
}
