//! One-sided wave elevation spectra S(omega) in m^2 s/rad: Pierson-Moskowitz, JONSWAP and tabulated.
//!
//! Pierson-Moskowitz (DNV-RP-C205, sec. 3.5.5.1):
//!
//! ```text
//! S_PM(omega) = 5/16 Hs^2 omega_p^4 omega^-5 exp(-5/4 (omega / omega_p)^-4),   omega_p = 2 pi / Tp
//! ```
//!
//! JONSWAP (DNV-RP-C205, sec. 3.5.5.2), the PM spectrum with a peak enhancement and the normalising factor
//! `A_gamma` of the recommended practice:
//!
//! ```text
//! S_J(omega) = A_gamma S_PM(omega) gamma^exp(-0.5 ((omega - omega_p) / (sigma omega_p))^2)
//! A_gamma = 1 - 0.287 ln(gamma),   sigma = 0.07 (omega <= omega_p), 0.09 (omega > omega_p)
//! ```
//!
//! `A_gamma` is an approximation: for gamma = 3.3 the zeroth moment of S_J gives 4 sqrt(m0) within about
//! 0.5 % of Hs (the figure is checked by `tests/spectra.rs`); with gamma = 1 S_J is S_PM exactly.
//!
//! Spectral moments `m_n = int_0^inf omega^n S(omega) d omega` (n < 4: the omega^-5 tail makes m_4 diverge) are
//! integrated by composite Simpson up to `12 omega_p` plus the closed-form tail `int omega^(n-5) (1 - beta
//! omega^-4) d omega` beyond, where the peak enhancement has died out; a table's moments are integrated exactly
//! over its linear pieces.

use crate::error::SeaError;
use crate::table::{increasing, non_negative, read_records};
use std::path::Path;

/// Default JONSWAP peak enhancement factor: the mean value of the JONSWAP measurements (Hasselmann et al.
/// 1973) that DNV-RP-C205 quotes with the spectrum. The recommended practice's Tp / sqrt(Hs) rule for gamma
/// (sec. 3.5.5.5) is not applied; give `gamma` to use it.
pub const DEFAULT_GAMMA: f64 = 3.3;

/// A tabulated spectrum: strictly increasing frequencies, densities >= 0, linear interpolation between the
/// points and zero outside their range.
#[derive(Debug, Clone, PartialEq)]
pub struct TabulatedSpectrum {
    omega: Vec<f64>,
    density: Vec<f64>,
}

/// One row of a tabulated-spectrum CSV.
#[derive(serde::Deserialize)]
struct SpectrumRow {
    omega_rad_s: f64,
    s_m2_s: f64,
}

impl TabulatedSpectrum {
    /// Validates the table (at least two points, omega >= 0 strictly increasing, S >= 0, all finite).
    pub fn new(omega: Vec<f64>, density: Vec<f64>) -> Result<Self, SeaError> {
        validate_table(&omega, &density, "table")?;
        Ok(Self { omega, density })
    }

    /// Reads a CSV with the columns `omega_rad_s, s_m2_s` (header row; other columns ignored).
    pub fn read_csv(path: &Path) -> Result<Self, SeaError> {
        let (shown, rows) = read_records(path, ["omega_rad_s", "s_m2_s"], |r: &SpectrumRow| {
            [r.omega_rad_s, r.s_m2_s]
        })?;
        let mut omega = Vec::with_capacity(rows.len());
        let mut density = Vec::with_capacity(rows.len());
        for (line, r) in rows {
            non_negative(&shown, line, "omega_rad_s", r.omega_rad_s)?;
            non_negative(&shown, line, "s_m2_s", r.s_m2_s)?;
            increasing(&shown, line, r.omega_rad_s, omega.last())?;
            omega.push(r.omega_rad_s);
            density.push(r.s_m2_s);
        }
        if omega.len() < 2 {
            return Err(SeaError::TooFew {
                field: "sea_state.spectrum_file rows",
                count: omega.len(),
                needed: 2,
            });
        }
        Ok(Self { omega, density })
    }

    pub fn omega(&self) -> &[f64] {
        &self.omega
    }

    pub fn density(&self) -> &[f64] {
        &self.density
    }

    fn eval(&self, w: f64) -> f64 {
        let n = self.omega.len();
        if !(w >= self.omega[0] && w <= self.omega[n - 1]) {
            return 0.0;
        }
        let j = self.omega.partition_point(|&x| x <= w).clamp(1, n - 1);
        let (w0, w1) = (self.omega[j - 1], self.omega[j]);
        let t = (w - w0) / (w1 - w0);
        self.density[j - 1] + t * (self.density[j] - self.density[j - 1])
    }

    fn moment(&self, n: i32) -> f64 {
        // Three-point Gauss-Legendre per linear piece: exact for omega^n times a line up to n = 4.
        let x = [-(0.6f64).sqrt(), 0.0, (0.6f64).sqrt()];
        let wgt = [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0];
        let mut sum = 0.0;
        for j in 1..self.omega.len() {
            let (w0, w1) = (self.omega[j - 1], self.omega[j]);
            let (s0, s1) = (self.density[j - 1], self.density[j]);
            let half = 0.5 * (w1 - w0);
            let mid = 0.5 * (w1 + w0);
            for k in 0..3 {
                let w = mid + half * x[k];
                let s = s0 + (s1 - s0) * (w - w0) / (w1 - w0);
                sum += wgt[k] * half * w.powi(n) * s;
            }
        }
        sum
    }
}

pub(crate) fn validate_table(
    omega: &[f64],
    density: &[f64],
    field: &'static str,
) -> Result<(), SeaError> {
    if omega.len() != density.len() {
        return Err(SeaError::LengthMismatch {
            field,
            got: density.len(),
            expected: omega.len(),
        });
    }
    if omega.len() < 2 {
        return Err(SeaError::TooFew {
            field,
            count: omega.len(),
            needed: 2,
        });
    }
    for (j, (&w, &s)) in omega.iter().zip(density).enumerate() {
        if !w.is_finite() || w < 0.0 || (j > 0 && w <= omega[j - 1]) {
            return Err(SeaError::InvalidValue {
                field,
                value: w,
                reason: "frequencies must be finite, >= 0 and strictly increasing",
            });
        }
        if !s.is_finite() || s < 0.0 {
            return Err(SeaError::InvalidValue {
                field,
                value: s,
                reason: "spectral densities must be finite and >= 0",
            });
        }
    }
    Ok(())
}

/// A one-sided wave elevation spectrum.
#[derive(Debug, Clone, PartialEq)]
pub enum Spectrum {
    /// DNV-RP-C205 sec. 3.5.5.1.
    PiersonMoskowitz { hs: f64, tp: f64 },
    /// DNV-RP-C205 sec. 3.5.5.2 with `A_gamma = 1 - 0.287 ln(gamma)`.
    Jonswap { hs: f64, tp: f64, gamma: f64 },
    /// Linear interpolation of a table, zero outside it.
    Table(TabulatedSpectrum),
}

fn positive(field: &'static str, value: f64) -> Result<f64, SeaError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SeaError::NotPositive { field, value })
    }
}

impl Spectrum {
    /// Pierson-Moskowitz spectrum; `hs` (m) and `tp` (s) must be > 0.
    pub fn pierson_moskowitz(hs: f64, tp: f64) -> Result<Self, SeaError> {
        Ok(Self::PiersonMoskowitz {
            hs: positive("sea_state.hs", hs)?,
            tp: positive("sea_state.tp", tp)?,
        })
    }

    /// JONSWAP spectrum; `gamma` >= 1 (DNV-RP-C205 gives 1 <= gamma <= 7 for its Tp/sqrt(Hs) rule; larger
    /// values are accepted as long as A_gamma stays > 0, i.e. gamma < e^(1/0.287) ~ 32.6).
    pub fn jonswap(hs: f64, tp: f64, gamma: f64) -> Result<Self, SeaError> {
        let hs = positive("sea_state.hs", hs)?;
        let tp = positive("sea_state.tp", tp)?;
        if !(gamma.is_finite() && gamma >= 1.0 && 1.0 - 0.287 * gamma.ln() > 0.0) {
            return Err(SeaError::InvalidValue {
                field: "sea_state.gamma",
                value: gamma,
                reason: "the peak enhancement factor must be >= 1 and keep A_gamma = 1 - 0.287 ln(gamma) > 0",
            });
        }
        Ok(Self::Jonswap { hs, tp, gamma })
    }

    /// Peak frequency (rad/s): 2 pi / Tp, or the table's largest density.
    pub fn peak_frequency(&self) -> f64 {
        match self {
            Self::PiersonMoskowitz { tp, .. } | Self::Jonswap { tp, .. } => {
                2.0 * std::f64::consts::PI / tp
            }
            Self::Table(t) => {
                let (j, _) = t
                    .density
                    .iter()
                    .enumerate()
                    .fold(
                        (0, f64::MIN),
                        |best, (j, &s)| {
                            if s > best.1 {
                                (j, s)
                            } else {
                                best
                            }
                        },
                    );
                t.omega[j]
            }
        }
    }

    /// The spectral density S(omega) (m^2 s/rad); zero for omega <= 0.
    pub fn density(&self, omega: f64) -> f64 {
        match self {
            Self::PiersonMoskowitz { hs, tp } => pm_density(*hs, *tp, omega),
            Self::Jonswap { hs, tp, gamma } => jonswap_density(*hs, *tp, *gamma, omega),
            Self::Table(t) => t.eval(omega),
        }
    }

    /// The spectral moment `m_n = int_0^inf omega^n S(omega) d omega` for n = -1, 0, 1, 2, 3 (m_n of the
    /// parametric spectra diverges for n >= 4; a table has finite moments of every order >= 0).
    pub fn moment(&self, n: i32) -> Result<f64, SeaError> {
        match self {
            Self::Table(t) => {
                if n < 0 && t.omega[0] == 0.0 {
                    return Err(SeaError::InvalidValue {
                        field: "moment order n",
                        value: n as f64,
                        reason: "negative moments need a table that starts above omega = 0",
                    });
                }
                Ok(t.moment(n))
            }
            _ => {
                if !(-1..4).contains(&n) {
                    return Err(SeaError::InvalidValue {
                        field: "moment order n",
                        value: n as f64,
                        reason:
                            "moments of a spectrum with an omega^-5 tail exist for -1 <= n <= 3",
                    });
                }
                Ok(self.parametric_moment(n))
            }
        }
    }

    fn parametric_moment(&self, n: i32) -> f64 {
        let (hs, tp, scale) = match self {
            Self::PiersonMoskowitz { hs, tp } => (*hs, *tp, 1.0),
            Self::Jonswap { hs, tp, gamma } => (*hs, *tp, 1.0 - 0.287 * gamma.ln()),
            Self::Table(_) => unreachable!("tables are integrated piecewise"),
        };
        let wp = 2.0 * std::f64::consts::PI / tp;
        let cut = 12.0 * wp;
        // The integrand is below 1e-300 under 0.04 omega_p; composite Simpson on 24000 intervals.
        let intervals = 24_000usize;
        let h = cut / intervals as f64;
        let f = |w: f64| {
            if w <= 0.0 {
                0.0
            } else {
                w.powi(n) * self.density(w)
            }
        };
        let mut sum = f(0.0) + f(cut);
        for i in 1..intervals {
            let w = i as f64 * h;
            sum += if i % 2 == 1 { 4.0 } else { 2.0 } * f(w);
        }
        let body = sum * h / 3.0;
        // Tail beyond the cut: gamma^r = 1 there (r < 1e-300), exp(-beta w^-4) = 1 - beta w^-4 + O(w^-8).
        let alpha = scale * 5.0 / 16.0 * hs * hs * wp.powi(4);
        let beta = 1.25 * wp.powi(4);
        let nf = n as f64;
        let tail =
            alpha * (cut.powf(nf - 4.0) / (4.0 - nf) - beta * cut.powf(nf - 8.0) / (8.0 - nf));
        body + tail
    }

    /// Significant wave height from the zeroth moment, `Hm0 = 4 sqrt(m0)`.
    pub fn hm0(&self) -> f64 {
        4.0 * self.moment(0).map_or(0.0, f64::sqrt)
    }
}

/// S_PM(omega) of DNV-RP-C205 sec. 3.5.5.1.
pub fn pm_density(hs: f64, tp: f64, omega: f64) -> f64 {
    if omega <= 0.0 {
        return 0.0;
    }
    let wp = 2.0 * std::f64::consts::PI / tp;
    let x4 = (omega / wp).powi(-4);
    5.0 / 16.0 * hs * hs * wp.powi(4) * omega.powi(-5) * (-1.25 * x4).exp()
}

/// S_J(omega) of DNV-RP-C205 sec. 3.5.5.2, with A_gamma = 1 - 0.287 ln(gamma).
pub fn jonswap_density(hs: f64, tp: f64, gamma: f64, omega: f64) -> f64 {
    if omega <= 0.0 {
        return 0.0;
    }
    let wp = 2.0 * std::f64::consts::PI / tp;
    let sigma = if omega <= wp { 0.07 } else { 0.09 };
    let r = (-0.5 * ((omega - wp) / (sigma * wp)).powi(2)).exp();
    (1.0 - 0.287 * gamma.ln()) * pm_density(hs, tp, omega) * gamma.powf(r)
}
