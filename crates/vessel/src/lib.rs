//! `shipcargo-vessel`: the flexible hull in waves.
//!
//! A hull Timoshenko beam (named in the scenario file or generated from the station table) floats on a
//! hydrostatic foundation c(x) and carries frequency-dependent added-mass and damping foundations a(x; w),
//! b(x; w) (fitted to the database's moments, or from a sectional table) and consistent wave loads (the
//! thesis' pressure distributions, a two-moment variant that reproduces both X3 and X5, or a sectional
//! table). [`Vessel`] offers still-water equilibrium, hull RAOs, dry and wet modes, and the per-harmonic
//! linear part [`VesselLinear`] for the harmonic balance engine.
//!
//! It knows hulls and waves, not cargo. Conventions: docs/architecture.md; the hull's beam axes have
//! theta ~ dw/dx, the database pitch is bow down positive, converted in [`hull::rigid_motion`] and
//! [`hull::pitch_from_theta`] only. Theory and verification: docs/vessel.md; the file: docs/scenario-schema.md.

// `!(x > 0.0)` is how a check that also rejects NaN reads most plainly.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod config;
pub mod distribution;
pub mod error;
pub mod hull;
pub mod linear;
pub mod loading;
pub mod radiation;
pub mod sections;
pub mod surge;
mod vessel;

pub use config::{
    Ballast, ExcitationKind, FrequencyDependence, HydroFormat, Hydrostatics, Radiation,
    ScenarioText, Surge, VesselFile,
};
pub use distribution::Distribution;
pub use error::{Result, VesselError};
pub use linear::VesselLinear;
pub use loading::{LoadingCondition, Placement};
pub use sections::SectionTable;
pub use vessel::{ModeKind, RaoPoint, StillWater, Vessel, VesselMode, VesselSettings, WaveLoad};
