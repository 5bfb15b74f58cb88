//! `shipcargo-coupled`: ship-cargo scenarios. Hull (shipcargo-vessel) and cargo beams in one linear part,
//! saddles and lashings as linear springs with nonlinear contact corrections, solved at a sea state by
//! harmonic balance (two-way), and the linear variant (every contact a linear spring, tension allowed).
//!
//! This version: two-way and linear two-way at one sea state with the static contact state. One-way mode,
//! stoppers, deck motion, saddle DOFs, sweeps and coupled modes are not here yet (they are rejected with a
//! message naming the key). Equations: docs/coupled.md.

// `!(x > 0.0)` is how a check that also rejects NaN reads most plainly.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod config;
pub mod model;
pub mod run;

pub use config::{Mode, ScenarioTables};
pub use model::{Contact, CoupledModel};
pub use run::{ContactResult, RunResult};
