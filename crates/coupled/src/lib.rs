//! `shipcargo-coupled`: ship-cargo scenarios. Hull (shipcargo-vessel) and cargo beams in one linear part,
//! saddles, lashings and stoppers as linear springs with nonlinear contact corrections, solved at a sea state by
//! harmonic balance (two-way), and the linear variant (every contact a linear spring, tension allowed).
//!
//! The definition, the assembled system and the analyses are separate: [`scenario`] reads and validates a
//! scenario file ([`Scenario`]), [`assembly`] builds its linear system and contacts ([`CoupledModel`]:
//! two-way, or one-way with the cargo on imposed bases, [`oneway`]), and the analyses are functions of the
//! assembled system: [`run()`] at one sea state with the static contact state, [`sweep()`] in wave
//! frequency or amplitude by pseudo-arclength continuation, [`modes()`] the coupled eigenfrequencies.
//! Records and summaries: [`records`], [`output`]. Equations: docs/coupled.md.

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

pub use assembly::{vessel_of, Contact, CoupledModel, ModelSystem};
pub use modes::{modes, CoupledMode};
pub use run::{
    problem, run, run_with, static_coefficients, varying_problem, BeamResult, ContactResult,
    RunResult,
};
pub use scenario::{Mode, Scenario, ScenarioError, ScenarioTables};
pub use sweep::{
    sweep, SweepFold, SweepProgress, SweepResult, SweepSettings, SweepStabilityChange,
};
