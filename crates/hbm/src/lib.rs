//! Generic harmonic balance engine (AFT) for M q'' + D q' + K q + f_nl(q, q') = f_ex(t) with a linear part
//! given per harmonic as a dynamic stiffness Z_k(omega): condensation onto the nonlinear coordinates,
//! damped Newton with scaling, pseudo-arclength continuation in frequency and amplitude, Hill stability,
//! time reconstruction and a Newmark integrator for cross-checks. It knows nothing about ships.
//!
//! Conventions (docs/hbm.md): q(t) = Q0 + sum_k (Qc_k cos k w t + Qs_k sin k w t); real unknowns ordered
//! harmonic-major `[Q0; Qc1; Qs1; ...; QcH; QsH]` with one block of n values each (NLvib's ordering);
//! complex amplitude Q_k = Qc_k - i Qs_k; element forces are positive in compression.

// Dense and block-sparse matrix code indexes several arrays with the same loop variable; iterator chains
// would hide the equations.
#![allow(clippy::needless_range_loop)]

mod band;
pub mod branch;
pub mod continuation;
pub mod driver;
pub mod elements;
pub mod error;
pub mod fourier;
pub mod friction;
pub mod harmonics;
mod hill;
mod krylov;
pub mod linear;
pub mod newmark;
pub mod newton;
pub mod problem;
pub mod profile;
pub mod reduced;
pub mod spec;
pub mod stability;
pub mod time;

pub use branch::{
    amplitudes_and_peaks, Branch, BranchPoint, ContinuationSettings, Fold, Parameter, Progress,
    RefinedPeak, StabilityChange,
};
pub use continuation::{Corrector, ExtendedResidual, Termination};
pub use driver::{continue_branch, continue_branch_from, refine_maximum, HbmCurve};
pub use elements::{Law, NonlinearElement, Regularization};
pub use error::{HbmError, NewtonFailure};
/// Re-exported so that users build sparse matrices with the same faer version.
pub use faer;
pub use friction::{FrictionContact, FrictionElement, FrictionLaw};

/// Run faer's dense kernels on the calling thread. Unless told otherwise faer runs its LUs, products and
/// eigen-solves on its thread pool; the fast Hill stability calls them at every continuation point on small
/// matrices (LUs and products of order 64 to a few hundred), where waking the pool's threads costs more
/// than it saves (the NLvib 2-DOF sweep: ~2 400 futex and ~5 100 sched_yield calls, 0.12-0.14 s against
/// 0.11-0.12 s), and the studies parallelise over cases instead.
/// Programs call this once at start (the CLI and the Python module do; the benchmarks and examples set
/// the same).
pub fn sequential_dense_kernels() {
    faer::set_global_parallelism(faer::Par::Seq);
}
pub use fourier::FourierBasis;
pub use harmonics::Harmonics;
pub use linear::{ConstantMdk, LinearPart};
pub use newton::{NewtonReport, NewtonSettings};
pub use num_complex::Complex64;
pub use problem::{
    Excitation, ExcitationHarmonics, ExcitationSource, Formulation, HbmProblem, HbmSettings,
    Solution,
};
pub use profile::Timings;
pub use reduced::{BasisInfo, ReducedModel, ReductionSettings, StabilityMethod};
pub use spec::SystemSpec;
pub use stability::{Bifurcation, Stability};
