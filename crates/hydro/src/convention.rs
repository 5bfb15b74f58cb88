//! Time and phase conventions of complex amplitudes, and their conversion to the project's.
//!
//! The project (architecture.md, "Conventions") writes a harmonic quantity as
//! `q(t) = Qc cos(w t) + Qs sin(w t) = Re(Q e^{+i w t})` with `Q = Qc - i Qs`; a phase `eps` means
//! `cos(w t + eps)`, i.e. `Q = |Q| e^{i eps}` (phase *lead*).
//!
//! * WAMIT (manual ch. 3, eq. 3.1) uses `Re((U + iV) e^{+i w t}) = W cos(w t + delta)` with the incident
//!   elevation at the origin `A cos(w t)`: identical to the project's, so WAMIT numbers need no conjugation.
//! * Capytaine (and Nemoh) use `x(t) = Re(X e^{-i w t})`; its incoming potential is minus the conjugate of
//!   WAMIT's, so Froude-Krylov, diffraction and total excitation are the complex conjugates of WAMIT's
//!   (Capytaine docs, "Conventions"). Converting is `Q = conj(X)`.
//! * Tables typed from other programs often give amplitude and a phase *lag* (`cos(w t - phi)`), which is
//!   `Q = |Q| e^{-i phi}`.

use num_complex::Complex64;
use serde::{Deserialize, Serialize};

/// The time factor a source attaches to its complex amplitudes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum TimeConvention {
    /// `x(t) = Re(X e^{+i w t})` (WAMIT, WASIM/WADAM WAMIT export, this project).
    ExpPlusIwt,
    /// `x(t) = Re(X e^{-i w t})` (Capytaine, Nemoh).
    ExpMinusIwt,
}

impl TimeConvention {
    /// Parses `exp(+iwt)` / `exp(-iwt)` (spaces and case ignored; `e^{+iwt}` spellings accepted too).
    pub fn parse(text: &str) -> Option<Self> {
        let t: String = text
            .chars()
            .filter(|c| !c.is_whitespace() && !"{}^()".contains(*c))
            .collect::<String>()
            .to_ascii_lowercase()
            .replace("ω", "w");
        match t.as_str() {
            "exp+iwt" | "e+iwt" | "expiwt" | "eiwt" | "+iwt" | "wamit" => Some(Self::ExpPlusIwt),
            "exp-iwt" | "e-iwt" | "-iwt" | "capytaine" => Some(Self::ExpMinusIwt),
            _ => None,
        }
    }
}

/// How a phase angle in a table relates to the time signal.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum PhaseConvention {
    /// `x(t) = |X| cos(w t + phase)` (WAMIT's `Pha`, the project's).
    Lead,
    /// `x(t) = |X| cos(w t - phase)`.
    Lag,
}

impl PhaseConvention {
    /// Parses `lead`, `lag`, `cos(wt+phase)` or `cos(wt-phase)`.
    pub fn parse(text: &str) -> Option<Self> {
        let t: String = text
            .chars()
            .filter(|c| !c.is_whitespace())
            .collect::<String>()
            .to_ascii_lowercase();
        match t.as_str() {
            "lead" | "cos(wt+phase)" | "cos(wt+phi)" | "cos(wt+eps)" => Some(Self::Lead),
            "lag" | "cos(wt-phase)" | "cos(wt-phi)" | "cos(wt-eps)" => Some(Self::Lag),
            _ => None,
        }
    }
}

/// Converts a complex amplitude given in `convention` to the project's `e^{+i w t}` convention.
pub fn to_project(value: Complex64, convention: TimeConvention) -> Complex64 {
    match convention {
        TimeConvention::ExpPlusIwt => value,
        // Re(X e^{-iwt}) = Re(conj(X) e^{+iwt}).
        TimeConvention::ExpMinusIwt => value.conj(),
    }
}

/// Converts a project complex amplitude to `convention` (inverse of [`to_project`]).
pub fn from_project(value: Complex64, convention: TimeConvention) -> Complex64 {
    // Conjugation is an involution, so the map is its own inverse.
    to_project(value, convention)
}

/// Project complex amplitude from an amplitude and a phase (radians) in `convention`.
pub fn from_amplitude_phase(amplitude: f64, phase: f64, convention: PhaseConvention) -> Complex64 {
    let eps = match convention {
        PhaseConvention::Lead => phase,
        PhaseConvention::Lag => -phase,
    };
    Complex64::from_polar(amplitude, eps)
}

/// Amplitude and phase lead (radians, in (-pi, pi]) of a project complex amplitude:
/// `q(t) = amplitude * cos(w t + phase)`.
pub fn amplitude_phase(value: Complex64) -> (f64, f64) {
    (value.norm(), value.arg())
}

/// Evaluates the real signal `Re(Q e^{+i w t})` of a project amplitude (used by tests and plots).
pub fn signal(value: Complex64, omega: f64, t: f64) -> f64 {
    (value * Complex64::from_polar(1.0, omega * t)).re
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A Capytaine amplitude converted to the project's must give the same real time signal.
    #[test]
    fn capytaine_to_project_keeps_the_time_signal() {
        let x_cap = Complex64::new(0.3, -1.7);
        let omega = 0.7;
        let q = to_project(x_cap, TimeConvention::ExpMinusIwt);
        for k in 0..20 {
            let t = 0.37 * k as f64;
            let cap_signal = (x_cap * Complex64::from_polar(1.0, -omega * t)).re;
            assert!((signal(q, omega, t) - cap_signal).abs() < 1e-12);
        }
        assert_eq!(from_project(q, TimeConvention::ExpMinusIwt), x_cap);
    }

    /// Qc cos + Qs sin with Q = Qc - i Qs (architecture.md) and phase lead/lag tables.
    #[test]
    fn cosine_sine_parts_and_phase_conventions() {
        let (qc, qs) = (1.2, -0.4);
        let q = Complex64::new(qc, -qs);
        let omega = 1.3;
        for k in 0..10 {
            let t = 0.21 * k as f64;
            let direct = qc * (omega * t).cos() + qs * (omega * t).sin();
            assert!((signal(q, omega, t) - direct).abs() < 1e-12);
        }
        // cos(wt + 30deg) given as lead 30 deg and as lag -30 deg.
        let a = from_amplitude_phase(2.0, 30f64.to_radians(), PhaseConvention::Lead);
        let b = from_amplitude_phase(2.0, -30f64.to_radians(), PhaseConvention::Lag);
        assert!((a - b).norm() < 1e-14);
        let t = 0.4;
        let expect = 2.0 * (omega * t + 30f64.to_radians()).cos();
        assert!((signal(a, omega, t) - expect).abs() < 1e-12);
        let (amp, ph) = amplitude_phase(a);
        assert!((amp - 2.0).abs() < 1e-14 && (ph - 30f64.to_radians()).abs() < 1e-14);
    }

    #[test]
    fn parse_convention_names() {
        assert_eq!(
            TimeConvention::parse("exp(-i w t)"),
            Some(TimeConvention::ExpMinusIwt)
        );
        assert_eq!(
            TimeConvention::parse("e^{+iwt}"),
            Some(TimeConvention::ExpPlusIwt)
        );
        assert_eq!(TimeConvention::parse("sometimes"), None);
        assert_eq!(
            PhaseConvention::parse("cos(wt - phase)"),
            Some(PhaseConvention::Lag)
        );
        assert_eq!(PhaseConvention::parse("LEAD"), Some(PhaseConvention::Lead));
    }
}
