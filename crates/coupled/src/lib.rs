//! `shipcargo-coupled`: ship-cargo scenarios. Hull (shipcargo-vessel) and cargo beams in one linear part,
//! saddles, lashings and stoppers as linear springs with nonlinear contact corrections, solved at a sea state by
//! harmonic balance (two-way), and the linear variant (every contact a linear spring, tension allowed).
//!
//! Two-way, one-way (oneway.rs) and their linear variants at one sea state with the static contact state
//! (run.rs), sweeps in wave frequency or amplitude by pseudo-arclength continuation (sweep.rs), and
//! coupled modes (modes.rs). Equations: docs/coupled.md.

// `!(x > 0.0)` is how a check that also rejects NaN reads most plainly.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Sparse-pattern loops index values and row indices with the same position.
#![allow(clippy::needless_range_loop)]

pub mod assembly;
pub mod modes;
pub mod oneway;
pub mod output;
pub mod records;
pub mod run;
pub mod scenario;
pub mod sweep;

pub use assembly::{Contact, CoupledModel, ModelSystem};
pub use modes::{modes, CoupledMode};
pub use run::{
    problem, run, run_with, static_coefficients, varying_problem, BeamResult, ContactResult,
    RunResult,
};
pub use scenario::{Mode, Scenario, ScenarioError, ScenarioTables};
pub use sweep::{
    sweep, SweepFold, SweepProgress, SweepResult, SweepSettings, SweepStabilityChange,
};
