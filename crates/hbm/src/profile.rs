//! Per-thread wall-clock accounting of the parts of a continuation (AFT, frequency data, dense linear
//! solves, stability, output assembly). Thread-local, so concurrent branches on other threads do not mix;
//! the cost is two `Instant::now()` per timed call.

use serde::{Deserialize, Serialize};
use std::cell::Cell;
use std::time::Instant;

/// Timed parts.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Part {
    Aft = 0,
    FrequencyData = 1,
    LinearSolve = 2,
    Stability = 3,
    Output = 4,
}

thread_local! {
    static NANOS: Cell<[u64; 5]> = const { Cell::new([0; 5]) };
    static CALLS: Cell<[u64; 5]> = const { Cell::new([0; 5]) };
}

/// Adds the time from its creation to its drop to one part.
pub(crate) struct Timer(Part, Instant);

impl Timer {
    pub(crate) fn start(part: Part) -> Self {
        Timer(part, Instant::now())
    }
}

impl Drop for Timer {
    fn drop(&mut self) {
        let dt = self.1.elapsed().as_nanos() as u64;
        NANOS.with(|c| {
            let mut v = c.get();
            v[self.0 as usize] += dt;
            c.set(v);
        });
        CALLS.with(|c| {
            let mut v = c.get();
            v[self.0 as usize] += 1;
            c.set(v);
        });
    }
}

/// Wall time per part [s] (what is left of the total is continuation bookkeeping: predictor, corrector
/// assembly, scaling).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Timings {
    /// Alternating frequency-time evaluation of the element forces and Jacobians.
    pub aft_s: f64,
    /// Factorisations, receptances and linear responses per frequency (`HbmProblem::frequency_data`).
    pub frequency_data_s: f64,
    /// Dense solves of the Newton, corrector and tangent systems.
    pub linear_solve_s: f64,
    /// Stability of the branch points.
    pub stability_s: f64,
    /// Recovery of all DOFs, amplitudes and peaks of the branch points.
    pub output_s: f64,
    /// Whole continuation.
    pub total_s: f64,
    /// Timed calls per part (AFT, frequency data, linear solves, stability, output): a load-independent
    /// measure of the work (each frequency-data call factorises every harmonic; a derivative completion
    /// counts as a call too).
    #[serde(default)]
    pub calls: [u64; 5],
}

pub(crate) fn snapshot() -> ([u64; 5], [u64; 5]) {
    (NANOS.with(|c| c.get()), CALLS.with(|c| c.get()))
}

impl Timings {
    /// Times accumulated on this thread since `start` (a [`snapshot`]).
    pub(crate) fn since(start: ([u64; 5], [u64; 5]), total_s: f64) -> Self {
        let (now, calls) = snapshot();
        let (start, calls0) = start;
        let d = |i: usize| (now[i] - start[i]) as f64 * 1e-9;
        Timings {
            aft_s: d(0),
            frequency_data_s: d(1),
            linear_solve_s: d(2),
            stability_s: d(3),
            output_s: d(4),
            total_s,
            calls: std::array::from_fn(|i| calls[i] - calls0[i]),
        }
    }
}
