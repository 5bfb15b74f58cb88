//! Linear (Airy) wave kinematics: finite-depth dispersion relation, wave number, celerity, elevation and the
//! linear dynamic pressure under a regular wave (thesis eq. 2.12 and E.5).
//!
//! Conventions (docs/architecture.md): x forward, z up with z = 0 at the still-water level, the heading `beta`
//! is the direction the waves travel measured from +x (beta = pi: head seas for a bow at +x), and every
//! harmonic quantity is a complex amplitude `Q` with `q(t) = Re(Q e^{+i w t})`. The incident wave of amplitude
//! `zeta_a` is
//!
//! ```text
//! zeta(x, y, t) = zeta_a cos(w t - k (x cos beta + y sin beta))      =>  Zeta = zeta_a e^{-i k (x cos beta + y sin beta)}
//! p_dyn(x, y, z, t) = rho g zeta_a cosh(k (h + z)) / cosh(k h) cos(...) =>  P = rho g Zeta(x, y) cosh(k(h+z))/cosh(kh)
//! ```
//!
//! which is `-rho dPhi/dt` of the potential of thesis eq. 2.12 (E.5 in deep water, where the depth factor is
//! e^{k z}). The hydrostatic part `-rho g z` is kept separate ([`hydrostatic_pressure`]).

use num_complex::Complex64;
use thiserror::Error;

/// Errors of the wave-kinematics functions; each names the offending argument and value.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum WaveError {
    #[error("wave frequency omega = {0} rad/s must be finite and >= 0")]
    Frequency(f64),
    #[error("water depth h = {0} m must be > 0 (use WaterDepth::Infinite for deep water)")]
    Depth(f64),
    #[error("gravity g = {0} m/s^2 must be finite and > 0")]
    Gravity(f64),
    #[error("wave number k = {0} 1/m must be finite and >= 0")]
    WaveNumber(f64),
    #[error("wave amplitude {0} m must be finite")]
    Amplitude(f64),
    #[error("point z = {z} m is outside the water column [-{depth}, 0] m")]
    OutsideWater { z: f64, depth: f64 },
    #[error(
        "dispersion relation did not converge for omega = {omega} rad/s, h = {depth} m: \
         residual {residual:e} after {iterations} iterations"
    )]
    NotConverged {
        omega: f64,
        depth: f64,
        residual: f64,
        iterations: usize,
    },
}

/// Water depth: finite (m, > 0) or infinite (deep water, k = w^2 / g exactly).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum WaterDepth {
    Finite(f64),
    Infinite,
}

impl WaterDepth {
    /// `Infinite` for `f64::INFINITY`, `Finite(h)` otherwise (validated when used).
    pub fn from_metres(h: f64) -> Self {
        if h == f64::INFINITY {
            WaterDepth::Infinite
        } else {
            WaterDepth::Finite(h)
        }
    }

    fn validate(self) -> Result<Self, WaveError> {
        match self {
            WaterDepth::Finite(h) if !(h.is_finite() && h > 0.0) => {
                if h == f64::INFINITY {
                    Ok(WaterDepth::Infinite)
                } else {
                    Err(WaveError::Depth(h))
                }
            }
            d => Ok(d),
        }
    }

    fn metres(self) -> f64 {
        match self {
            WaterDepth::Finite(h) => h,
            WaterDepth::Infinite => f64::INFINITY,
        }
    }
}

/// The wave number together with the convergence record of the Newton iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DispersionSolution {
    /// Wave number k (rad/m).
    pub k: f64,
    /// Newton iterations used (0 for the closed-form deep-water and still-water cases).
    pub iterations: usize,
    /// Relative residual |y tanh y - alpha| / alpha at the returned k (y = k h, alpha = w^2 h / g).
    pub residual: f64,
}

fn check_omega_g(omega: f64, g: f64) -> Result<(), WaveError> {
    if !(omega.is_finite() && omega >= 0.0) {
        return Err(WaveError::Frequency(omega));
    }
    if !(g.is_finite() && g > 0.0) {
        return Err(WaveError::Gravity(g));
    }
    Ok(())
}

/// Solves the dispersion relation w^2 = g k tanh(k h) (thesis eq. 2.12) for k.
///
/// Works on the dimensionless form `y tanh y = alpha` with `y = k h`, `alpha = w^2 h / g`. The start value is
/// the explicit approximation of Fenton & McKee (1990), `y0 = alpha coth(alpha^{3/4})^{2/3}` (better than
/// 1.5 % everywhere), followed by Newton steps safeguarded by the bracket `[max(alpha, sqrt(alpha)),
/// alpha + sqrt(alpha)]` (the root satisfies y >= alpha since tanh y <= 1, y >= sqrt(alpha) since
/// tanh y <= y, and y tanh y >= alpha at the upper end), stopping when the step is below 4 ulp. For
/// alpha < 1e-3 the start is the shallow-water series instead. For alpha >= 20, tanh(kh) is 1 in f64 and
/// the result is the deep-water value w^2/g exactly.
pub fn solve_dispersion(
    omega: f64,
    depth: WaterDepth,
    g: f64,
) -> Result<DispersionSolution, WaveError> {
    check_omega_g(omega, g)?;
    let depth = depth.validate()?;
    if omega == 0.0 {
        return Ok(DispersionSolution {
            k: 0.0,
            iterations: 0,
            residual: 0.0,
        });
    }
    let h = match depth {
        WaterDepth::Infinite => {
            return Ok(DispersionSolution {
                k: omega * omega / g,
                iterations: 0,
                residual: 0.0,
            });
        }
        WaterDepth::Finite(h) => h,
    };
    let alpha = omega * omega * h / g;
    if !alpha.is_finite() {
        return Err(WaveError::NotConverged {
            omega,
            depth: h,
            residual: f64::NAN,
            iterations: 0,
        });
    }
    if alpha >= 20.0 {
        // y >= alpha >= 20 makes tanh y = 1 in f64 (1 - tanh 20 = 8e-18 < eps/2): the deep-water value
        return Ok(DispersionSolution {
            k: omega * omega / g,
            iterations: 0,
            residual: 0.0,
        });
    }
    let f = |y: f64| y * y.tanh() - alpha;
    let mut lo = alpha.max(alpha.sqrt());
    let mut hi = alpha + alpha.sqrt();
    while f(hi) < 0.0 {
        // never met for finite alpha (see above); kept so a rounding corner cannot leave the root outside
        hi *= 2.0;
    }
    let mut y = if alpha < 1e-3 {
        // shallow-water series of y tanh y = alpha (Fenton's start loses digits to rounding here)
        alpha.sqrt() * (1.0 + alpha / 6.0 - 11.0 * alpha * alpha / 360.0)
    } else {
        alpha * (1.0 / alpha.powf(0.75).tanh()).powf(2.0 / 3.0)
    };
    if !(y >= lo && y <= hi) {
        y = 0.5 * (lo + hi);
    }
    const MAX_ITER: usize = 100;
    for it in 1..=MAX_ITER {
        let t = y.tanh();
        let fy = y * t - alpha;
        if fy > 0.0 {
            hi = hi.min(y);
        } else {
            lo = lo.max(y);
        }
        // d/dy (y tanh y) = tanh y + y sech^2 y = tanh y + y (1 - tanh^2 y)
        let dfy = t + y * (1.0 - t * t);
        let mut y_new = y - fy / dfy;
        if !(lo..=hi).contains(&y_new) {
            y_new = 0.5 * (lo + hi);
        }
        let step = (y_new - y).abs();
        y = y_new;
        if step <= 4.0 * f64::EPSILON * y || hi - lo <= 4.0 * f64::EPSILON * y {
            let residual = (f(y) / alpha).abs();
            return Ok(DispersionSolution {
                k: y / h,
                iterations: it,
                residual,
            });
        }
    }
    Err(WaveError::NotConverged {
        omega,
        depth: h,
        residual: (f(y) / alpha).abs(),
        iterations: MAX_ITER,
    })
}

/// Wave number k (rad/m) from the dispersion relation (see [`solve_dispersion`]).
pub fn wave_number(omega: f64, depth: WaterDepth, g: f64) -> Result<f64, WaveError> {
    solve_dispersion(omega, depth, g).map(|s| s.k)
}

/// Angular frequency of a wave of number k: w = sqrt(g k tanh(k h)) (the inverse of [`wave_number`]).
pub fn omega_from_wave_number(k: f64, depth: WaterDepth, g: f64) -> Result<f64, WaveError> {
    if !(k.is_finite() && k >= 0.0) {
        return Err(WaveError::WaveNumber(k));
    }
    check_omega_g(0.0, g)?;
    let t = match depth.validate()? {
        WaterDepth::Infinite => 1.0,
        WaterDepth::Finite(h) => (k * h).tanh(),
    };
    Ok((g * k * t).sqrt())
}

/// Wave length 2 pi / k (m).
pub fn wave_length(omega: f64, depth: WaterDepth, g: f64) -> Result<f64, WaveError> {
    let k = wave_number(omega, depth, g)?;
    Ok(2.0 * std::f64::consts::PI / k)
}

/// Phase velocity (celerity) c = w / k (m/s); the shallow-water limit sqrt(g h) at w = 0.
pub fn celerity(omega: f64, depth: WaterDepth, g: f64) -> Result<f64, WaveError> {
    let k = wave_number(omega, depth, g)?;
    if k == 0.0 {
        return match depth.validate()? {
            WaterDepth::Finite(h) => Ok((g * h).sqrt()),
            WaterDepth::Infinite => Ok(f64::INFINITY),
        };
    }
    Ok(omega / k)
}

/// Group velocity c_g = c/2 (1 + 2 k h / sinh(2 k h)) (m/s).
pub fn group_velocity(omega: f64, depth: WaterDepth, g: f64) -> Result<f64, WaveError> {
    let c = celerity(omega, depth, g)?;
    let k = wave_number(omega, depth, g)?;
    let n = match depth.validate()? {
        WaterDepth::Infinite => 0.5,
        WaterDepth::Finite(h) => {
            let y = 2.0 * k * h;
            if y == 0.0 {
                1.0
            } else if y > 700.0 {
                0.5
            } else {
                0.5 * (1.0 + y / y.sinh())
            }
        }
    };
    Ok(n * c)
}

/// Depth attenuation cosh(k (h + z)) / cosh(k h) for -h <= z <= 0 (e^{k z} in deep water), evaluated without
/// overflow for large k h as e^{k z} (1 + e^{-2 k (h + z)}) / (1 + e^{-2 k h}).
pub fn depth_factor(k: f64, z: f64, depth: WaterDepth) -> Result<f64, WaveError> {
    if !(k.is_finite() && k >= 0.0) {
        return Err(WaveError::WaveNumber(k));
    }
    let depth = depth.validate()?;
    let h = depth.metres();
    if !(z <= 0.0 && z >= -h) || z.is_nan() {
        return Err(WaveError::OutsideWater { z, depth: h });
    }
    Ok(match depth {
        WaterDepth::Infinite => (k * z).exp(),
        WaterDepth::Finite(h) => {
            (k * z).exp() * (1.0 + (-2.0 * k * (h + z)).exp()) / (1.0 + (-2.0 * k * h).exp())
        }
    })
}

/// Hydrostatic pressure -rho g z (Pa, gauge), the part of thesis eq. E.5 that is not harmonic.
pub fn hydrostatic_pressure(rho: f64, g: f64, z: f64) -> f64 {
    -rho * g * z
}

/// A regular linear wave: amplitude, frequency, heading and the medium. Construct with [`RegularWave::new`],
/// which solves the dispersion relation once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegularWave {
    /// Wave amplitude zeta_a (m).
    pub amplitude: f64,
    /// Angular frequency w (rad/s).
    pub omega: f64,
    /// Direction the waves travel, from +x (rad); pi = head seas.
    pub heading: f64,
    pub depth: WaterDepth,
    /// Water density (kg/m^3).
    pub rho: f64,
    /// Gravity (m/s^2).
    pub g: f64,
    /// Wave number from the dispersion relation (rad/m).
    pub k: f64,
}

impl RegularWave {
    pub fn new(
        amplitude: f64,
        omega: f64,
        heading: f64,
        depth: WaterDepth,
        rho: f64,
        g: f64,
    ) -> Result<Self, WaveError> {
        let k = wave_number(omega, depth, g)?;
        if !amplitude.is_finite() {
            return Err(WaveError::Amplitude(amplitude));
        }
        Ok(RegularWave {
            amplitude,
            omega,
            heading,
            depth: depth.validate()?,
            rho,
            g,
            k,
        })
    }

    /// Complex elevation amplitude zeta_a e^{-i k (x cos beta + y sin beta)} (project convention e^{+i w t}).
    pub fn elevation_amplitude(&self, x: f64, y: f64) -> Complex64 {
        let phase = -self.k * (x * self.heading.cos() + y * self.heading.sin());
        Complex64::from_polar(self.amplitude, phase)
    }

    /// Elevation at time t: Re(Zeta e^{i w t}) = zeta_a cos(w t - k (x cos beta + y sin beta)).
    pub fn elevation(&self, x: f64, y: f64, t: f64) -> f64 {
        (self.elevation_amplitude(x, y) * Complex64::from_polar(1.0, self.omega * t)).re
    }

    /// Complex amplitude of the linear dynamic pressure -rho dPhi/dt at (x, y, z), z <= 0 (Pa).
    pub fn pressure_amplitude(&self, x: f64, y: f64, z: f64) -> Result<Complex64, WaveError> {
        let f = depth_factor(self.k, z, self.depth)?;
        Ok(self.elevation_amplitude(x, y) * (self.rho * self.g * f))
    }

    /// Total linear pressure at time t: hydrostatic -rho g z plus the dynamic part (thesis eq. E.5).
    pub fn pressure(&self, x: f64, y: f64, z: f64, t: f64) -> Result<f64, WaveError> {
        let p = self.pressure_amplitude(x, y, z)?;
        Ok(hydrostatic_pressure(self.rho, self.g, z)
            + (p * Complex64::from_polar(1.0, self.omega * t)).re)
    }
}
