//! Typed errors of the harmonic balance engine. Nothing in this crate panics on bad input.

use thiserror::Error;

/// Why a Newton iteration stopped without meeting its tolerance.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NewtonFailure {
    /// Iterations performed.
    pub iterations: usize,
    /// Scaled residual norm (infinity norm, relative) at the last iterate.
    pub residual_norm: f64,
    /// Scaled norm of the last Newton step actually taken.
    pub last_step_norm: f64,
    /// Line-search factor of the last step (1 = full Newton step).
    pub last_damping: f64,
    /// Short reason: "max iterations", "singular Jacobian", "non-finite residual".
    pub reason: String,
}

impl std::fmt::Display for NewtonFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} after {} iterations (scaled residual {:.3e}, last step {:.3e}, damping {:.3})",
            self.reason,
            self.iterations,
            self.residual_norm,
            self.last_step_norm,
            self.last_damping
        )
    }
}

#[derive(Debug, Error)]
pub enum HbmError {
    /// A field of the input is wrong; `field` names it (e.g. `system.mass[1]`).
    #[error("{field}: {message}")]
    Input { field: String, message: String },
    /// The dynamic stiffness Z_k(omega) could not be factorised (resonance of an undamped system, rigid
    /// body mode at k = 0, ...).
    #[error("dynamic stiffness of harmonic {harmonic} at omega = {omega} is singular: {detail}")]
    Singular {
        harmonic: usize,
        omega: f64,
        detail: String,
    },
    /// Newton did not converge at a fixed parameter.
    #[error("Newton did not converge at omega = {omega}: {failure}")]
    NotConverged { omega: f64, failure: NewtonFailure },
    /// A linear-algebra operation failed for another reason.
    #[error("linear algebra: {0}")]
    Linear(String),
}

impl HbmError {
    pub fn input(field: impl Into<String>, message: impl Into<String>) -> Self {
        HbmError::Input {
            field: field.into(),
            message: message.into(),
        }
    }
}
