//! Harmonic components of an irregular sea and its elevation at the reference point,
//!
//! ```text
//! eta(t) = sum_i a_i cos(omega_i t + phi_i)
//! ```
//!
//! the same phase convention as a regular wave of the project (`q(t) = Re(Q e^{+i omega t})`): component i has
//! the complex amplitude `Z_i = a_i e^{i phi_i}`, and a linear response with transfer function H(omega) is
//! `sum_i |H(omega_i)| a_i cos(omega_i t + phi_i + arg H(omega_i))` ([`Components::response`]).
//!
//! Discretisation of a spectrum over `[omega_min, omega_max]` into N components with deterministic amplitudes
//! `a_i = sqrt(2 S(omega_i) d_omega)` (so that `sum a_i^2 / 2` is the midpoint rule for m0) and phases drawn
//! uniformly in [0, 2 pi) from a ChaCha8 generator seeded with `seed` (reproducible across platforms):
//!
//! - `Equal`: `omega_i = omega_min + (i - 1/2) d_omega`, `d_omega = (omega_max - omega_min) / N`. The record's
//!   complex envelope repeats with the period `T_r = 2 pi / d_omega`, so a record is only a valid sample of the
//!   sea if its duration is shorter than `T_r`: `N > (omega_max - omega_min) duration / (2 pi)`.
//! - `Random`: each frequency is drawn uniformly inside its own bin of width d_omega (stratified jitter), so
//!   the frequency differences are incommensurate and the record does not repeat; the amplitude uses the
//!   bin width, which keeps `E[sum a_i^2 / 2]` equal to the integral of S over the band.
//!
//! A component set from a file is periodic only if its frequency differences are integer multiples of the
//! smallest one ([`Components::repeat_period`]).

use crate::error::SeaError;
use crate::spectrum::Spectrum;
use crate::table::{increasing, non_negative, read_records};
use num_complex::Complex64;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;
use std::path::Path;

/// How component frequencies are placed in the band.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Spacing {
    Equal,
    Random,
}

/// Discretisation of a spectrum: number of components and band (rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Discretisation {
    pub components: usize,
    pub omega_min: f64,
    pub omega_max: f64,
    pub spacing: Spacing,
}

impl Discretisation {
    /// Band width per component.
    pub fn d_omega(&self) -> f64 {
        (self.omega_max - self.omega_min) / self.components as f64
    }

    /// The smallest number of equally spaced components over `[omega_min, omega_max]` whose repeat period
    /// exceeds `duration` (as f64, so that an absurd duration is reported rather than wrapped).
    pub fn components_for(duration: f64, omega_min: f64, omega_max: f64) -> f64 {
        ((omega_max - omega_min) * duration / (2.0 * PI)).floor() + 1.0
    }

    fn validate(&self) -> Result<(), SeaError> {
        if self.components > MAX_COMPONENTS {
            return Err(SeaError::TooMany {
                field: "sea_state.components",
                count: self.components as f64,
                limit: MAX_COMPONENTS,
            });
        }
        if self.components == 0 {
            return Err(SeaError::TooFew {
                field: "sea_state.components",
                count: 0,
                needed: 1,
            });
        }
        if !(self.omega_min.is_finite() && self.omega_min >= 0.0) {
            return Err(SeaError::InvalidValue {
                field: "sea_state.omega_min",
                value: self.omega_min,
                reason: "must be finite and >= 0",
            });
        }
        if !(self.omega_max.is_finite() && self.omega_max > self.omega_min) {
            return Err(SeaError::InvalidValue {
                field: "sea_state.omega_max",
                value: self.omega_max,
                reason: "must be finite and > omega_min",
            });
        }
        Ok(())
    }
}

/// A set of harmonic components `(omega_i, a_i, phi_i)`, frequencies ascending.
#[derive(Debug, Clone, PartialEq)]
pub struct Components {
    pub omega: Vec<f64>,
    pub amplitude: Vec<f64>,
    pub phase: Vec<f64>,
}

/// The largest component set built from a spectrum (about 100 MB with its complex amplitudes).
pub const MAX_COMPONENTS: usize = 2_000_000;

/// Relative tolerance on frequency differences when deciding whether a set is equally spaced.
const SPACING_TOLERANCE: f64 = 1e-6;

/// One row of a components CSV.
#[derive(serde::Deserialize)]
struct ComponentRow {
    omega_rad_s: f64,
    amplitude_m: f64,
    phase_rad: f64,
}

impl Components {
    /// Validates and builds a component set (omega > 0 strictly increasing, a >= 0, all finite).
    pub fn new(omega: Vec<f64>, amplitude: Vec<f64>, phase: Vec<f64>) -> Result<Self, SeaError> {
        let n = omega.len();
        if amplitude.len() != n {
            return Err(SeaError::LengthMismatch {
                field: "amplitude",
                got: amplitude.len(),
                expected: n,
            });
        }
        if phase.len() != n {
            return Err(SeaError::LengthMismatch {
                field: "phase",
                got: phase.len(),
                expected: n,
            });
        }
        if n == 0 {
            return Err(SeaError::TooFew {
                field: "components",
                count: 0,
                needed: 1,
            });
        }
        for j in 0..n {
            if !(omega[j].is_finite() && omega[j] > 0.0) || (j > 0 && omega[j] <= omega[j - 1]) {
                return Err(SeaError::InvalidValue {
                    field: "omega",
                    value: omega[j],
                    reason: "component frequencies must be finite, > 0 and strictly increasing",
                });
            }
            if !(amplitude[j].is_finite() && amplitude[j] >= 0.0) {
                return Err(SeaError::InvalidValue {
                    field: "amplitude",
                    value: amplitude[j],
                    reason: "component amplitudes must be finite and >= 0",
                });
            }
            if !phase[j].is_finite() {
                return Err(SeaError::InvalidValue {
                    field: "phase",
                    value: phase[j],
                    reason: "component phases must be finite",
                });
            }
        }
        Ok(Self {
            omega,
            amplitude,
            phase,
        })
    }

    /// Discretises `spectrum` (module docs) with phases from `seed`.
    pub fn from_spectrum(
        spectrum: &Spectrum,
        disc: &Discretisation,
        seed: u64,
    ) -> Result<Self, SeaError> {
        disc.validate()?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let n = disc.components;
        let dw = disc.d_omega();
        let mut omega = Vec::with_capacity(n);
        for i in 0..n {
            let offset = match disc.spacing {
                Spacing::Equal => 0.5,
                Spacing::Random => rng.random::<f64>(),
            };
            omega.push(disc.omega_min + (i as f64 + offset) * dw);
        }
        // A random frequency can land on omega_min = 0; such a component carries S(0) = 0 anyway.
        if omega[0] <= 0.0 {
            omega[0] = 0.5 * dw * 1e-9;
        }
        let amplitude: Vec<f64> = omega
            .iter()
            .map(|&w| (2.0 * spectrum.density(w) * dw).sqrt())
            .collect();
        let phase: Vec<f64> = (0..n).map(|_| 2.0 * PI * rng.random::<f64>()).collect();
        Self::new(omega, amplitude, phase)
    }

    /// Reads a components CSV with the columns `omega_rad_s, amplitude_m, phase_rad` (header row, other
    /// columns ignored, rows in increasing frequency).
    pub fn read_csv(path: &Path) -> Result<Self, SeaError> {
        let (shown, rows) = read_records(
            path,
            ["omega_rad_s", "amplitude_m", "phase_rad"],
            |r: &ComponentRow| [r.omega_rad_s, r.amplitude_m, r.phase_rad],
        )?;
        let mut omega = Vec::with_capacity(rows.len());
        let mut amplitude = Vec::with_capacity(rows.len());
        let mut phase = Vec::with_capacity(rows.len());
        for (line, r) in rows {
            if r.omega_rad_s <= 0.0 {
                return Err(SeaError::NotPositiveInFile {
                    path: shown,
                    line,
                    column: "omega_rad_s",
                    value: r.omega_rad_s,
                });
            }
            non_negative(&shown, line, "amplitude_m", r.amplitude_m)?;
            increasing(&shown, line, r.omega_rad_s, omega.last())?;
            omega.push(r.omega_rad_s);
            amplitude.push(r.amplitude_m);
            phase.push(r.phase_rad);
        }
        if omega.is_empty() {
            return Err(SeaError::TooFew {
                field: "components_file rows",
                count: 0,
                needed: 1,
            });
        }
        Self::new(omega, amplitude, phase)
    }

    /// The CSV text read by [`Components::read_csv`] (values printed to round-trip exactly).
    pub fn to_csv(&self) -> String {
        let mut out = String::from("omega_rad_s,amplitude_m,phase_rad\n");
        for j in 0..self.omega.len() {
            out.push_str(&format!(
                "{:?},{:?},{:?}\n",
                self.omega[j], self.amplitude[j], self.phase[j]
            ));
        }
        out
    }

    /// Writes [`Components::to_csv`] to `path`.
    pub fn write_csv(&self, path: &Path) -> Result<(), SeaError> {
        std::fs::write(path, self.to_csv()).map_err(|e| SeaError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })
    }

    pub fn len(&self) -> usize {
        self.omega.len()
    }

    pub fn is_empty(&self) -> bool {
        self.omega.is_empty()
    }

    /// Variance of the elevation, `sum a_i^2 / 2` (m^2).
    pub fn variance(&self) -> f64 {
        self.amplitude.iter().map(|a| 0.5 * a * a).sum()
    }

    /// Complex amplitudes `a_i e^{i phi_i}`.
    pub fn complex_amplitudes(&self) -> Vec<Complex64> {
        self.amplitude
            .iter()
            .zip(&self.phase)
            .map(|(&a, &p)| Complex64::from_polar(a, p))
            .collect()
    }

    /// The repeat period `2 pi / d` when every frequency difference is an integer multiple of the smallest
    /// one `d` (within a relative 1e-6; for one component `2 pi / omega_1`), `None` for an aperiodic set.
    pub fn repeat_period(&self) -> Option<f64> {
        if self.omega.len() == 1 {
            return Some(2.0 * PI / self.omega[0]);
        }
        let d_min = self
            .omega
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min);
        let commensurate = self.omega.windows(2).all(|w| {
            let ratio = (w[1] - w[0]) / d_min;
            (ratio - ratio.round()).abs() <= SPACING_TOLERANCE * ratio.max(1.0)
        });
        commensurate.then_some(2.0 * PI / d_min)
    }

    /// Errors if the set repeats within `duration` (names `duration` and the component count).
    pub fn check_duration(&self, duration: f64) -> Result<(), SeaError> {
        if !(duration.is_finite() && duration > 0.0) {
            return Err(SeaError::NotPositive {
                field: "sea_state.duration",
                value: duration,
            });
        }
        if let Some(period) = self.repeat_period() {
            if duration >= period {
                return Err(SeaError::DurationExceedsRepeatPeriod {
                    duration,
                    repeat_period: period,
                    components: self.omega.len(),
                    d_omega: 2.0 * PI / period,
                });
            }
        }
        Ok(())
    }

    /// eta(t) at one instant.
    pub fn elevation(&self, t: f64) -> f64 {
        self.omega
            .iter()
            .zip(&self.amplitude)
            .zip(&self.phase)
            .map(|((&w, &a), &p)| a * (w * t + p).cos())
            .sum()
    }

    /// eta at `t0 + k dt`, k = 0..samples ([`Components::response`] with H = 1).
    pub fn elevation_series(&self, t0: f64, dt: f64, samples: usize) -> Vec<f64> {
        let unit = vec![Complex64::new(1.0, 0.0); self.omega.len()];
        self.response(&unit, t0, dt, samples)
            .expect("one unit transfer value per component")
    }

    /// The linear response `sum_i Re(H_i a_i e^{i (omega_i t + phi_i)})` at `t0 + k dt`, with `transfer[i]` =
    /// H(omega_i). Each component's phasor is advanced by one complex multiplication per step and re-anchored
    /// with an exact exponential every 256 steps, which keeps the round-off of the recursion below 1e-12
    /// relative.
    pub fn response(
        &self,
        transfer: &[Complex64],
        t0: f64,
        dt: f64,
        samples: usize,
    ) -> Result<Vec<f64>, SeaError> {
        if transfer.len() != self.omega.len() {
            return Err(SeaError::LengthMismatch {
                field: "transfer",
                got: transfer.len(),
                expected: self.omega.len(),
            });
        }
        const ANCHOR: usize = 256;
        let mut out = vec![0.0; samples];
        let amplitudes = self.complex_amplitudes();
        for ((&w, z), h) in self.omega.iter().zip(&amplitudes).zip(transfer) {
            let c = h * z;
            let step = Complex64::from_polar(1.0, w * dt);
            let mut start = 0;
            while start < samples {
                let end = (start + ANCHOR).min(samples);
                let mut phasor = c * Complex64::from_polar(1.0, w * (t0 + start as f64 * dt));
                for value in &mut out[start..end] {
                    *value += phasor.re;
                    phasor *= step;
                }
                start = end;
            }
        }
        Ok(out)
    }
}
