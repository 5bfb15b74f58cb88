//! `shipcargo-beam`: 2D Timoshenko beam finite elements.
//!
//! - [`element`]: interdependent-interpolation Timoshenko element (Friedman & Kosmatka 1993): stiffness,
//!   consistent mass with rotary inertia, foundation matrices and load vectors.
//! - [`section`]: materials, sections and shear coefficients.
//! - [`model`]: the model built from code ([`Model`], [`BeamSpec`], springs, masses, supports...).
//! - [`schema`]: the TOML model file ([`parse_model`], [`load_model`]).
//! - [`assembly`]: meshing (nodes at every requested position), the [`DofMap`] and the sparse global
//!   K, M, D ([`Assembly`]).
//! - [`statics`]: static solve, mechanism detection, spring forces, internal forces N, V, M.
//! - [`modal`]: natural modes (dense or sparse subspace iteration), rigid modes flagged.
//!
//! Conventions (docs/architecture.md): SI units, x along the beam, z up, theta ~ dw/dx, omega in rad/s,
//! spring forces positive in compression.

pub mod assembly;
pub mod element;
pub mod error;
pub mod modal;
pub mod model;
pub mod schema;
pub mod section;
pub mod statics;

pub use assembly::{Assembly, BeamDofs, DofMap, Element, SparseMatrix, SpringElement};
pub use element::{Dof, Theory};
pub use error::{ModelError, SolveError};
pub use modal::{EigenMethod, ModalOptions, ModalSolution, Mode};
pub use model::{
    At, BeamSpec, Damper, DistributedLoad, Foundation, Model, PointLoad, PointMass, Prescribed,
    Rayleigh, Segment, Spring, Support, SupportKind,
};
pub use schema::{load_model, parse_model};
pub use section::{BeamProperties, Material, Section, SectionProperties};
pub use statics::{ElementForces, Partition, StaticSolution};
