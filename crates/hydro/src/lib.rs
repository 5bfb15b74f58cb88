//! Hydrodynamic database, importers, rigid-body RAOs, wave kinematics, sectional distribution fitting and
//! wave-pressure distributions (see README.md).

// Owned by the wave/fit/pressure side: plain functions on numbers, independent of the database type.
pub mod fit;
pub mod pressure;
pub mod waves;
