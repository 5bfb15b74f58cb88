//! Fourier basis of order H sampled at N equidistant points of one period (AFT scheme, Krack & Gross ch. 2.4).
//!
//! Per scalar signal the real coefficients are ordered `[c0, c1, s1, ..., cH, sH]` (the NLvib ordering):
//! x(tau) = c0 + sum_k (c_k cos k tau + s_k sin k tau), tau = omega t, tau_j = 2 pi j / N.
//! The discrete projection is c0 = (1/N) sum x_j, c_k = (2/N) sum x_j cos k tau_j, s_k = (2/N) sum x_j sin k tau_j,
//! i.e. the complex harmonic X_k = c_k - i s_k = (2/N) sum x_j e^{-i k tau_j} (hbm-notes, "AFT").

use crate::error::HbmError;
use num_complex::Complex64 as C64;
use rustfft::{Fft, FftPlanner};
use std::cell::RefCell;
use std::sync::Arc;

thread_local! {
    static SPECTRUM: RefCell<Vec<C64>> = const { RefCell::new(Vec::new()) };
    /// FFT work arrays reused by every transform on this thread (no allocation per AFT call).
    static FFT_WORK: RefCell<(Vec<C64>, Vec<C64>)> = const { RefCell::new((Vec::new(), Vec::new())) };
}

/// Fourier basis with cached FFT plans.
#[derive(Clone)]
pub struct FourierBasis {
    harmonics: usize,
    samples: usize,
    forward: Arc<dyn Fft<f64>>,
    inverse: Arc<dyn Fft<f64>>,
}

impl std::fmt::Debug for FourierBasis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FourierBasis")
            .field("harmonics", &self.harmonics)
            .field("samples", &self.samples)
            .finish()
    }
}

/// Default number of time samples for `h` harmonics: a power of two of at least 32 h (and 64), far above
/// the 2H+1 minimum because piecewise-linear contact forces alias slowly (hbm-notes, "AFT"; NLvib uses
/// N = 1024 for H = 21).
pub fn default_samples(h: usize) -> usize {
    (32 * h.max(1)).max(64).next_power_of_two()
}

impl FourierBasis {
    /// Basis of `harmonics` (H >= 0) with `samples` (N >= 2H+1) time samples.
    pub fn new(harmonics: usize, samples: usize) -> Result<Self, HbmError> {
        if samples < 2 * harmonics + 1 {
            return Err(HbmError::input(
                "hbm.samples",
                format!("{samples} time samples cannot resolve {harmonics} harmonics (need at least 2H+1 = {})", 2 * harmonics + 1),
            ));
        }
        let mut planner = FftPlanner::new();
        Ok(Self {
            harmonics,
            samples,
            forward: planner.plan_fft_forward(samples),
            inverse: planner.plan_fft_inverse(samples),
        })
    }

    pub fn harmonics(&self) -> usize {
        self.harmonics
    }
    pub fn samples(&self) -> usize {
        self.samples
    }
    /// Number of real coefficients per scalar signal, 2H+1.
    pub fn n_coef(&self) -> usize {
        2 * self.harmonics + 1
    }
    /// tau_j = 2 pi j / N.
    pub fn tau(&self, j: usize) -> f64 {
        2.0 * std::f64::consts::PI * j as f64 / self.samples as f64
    }

    /// Samples x_j = x(tau_j) of the signal with coefficients `coef` (length 2H+1), by one inverse FFT.
    pub fn synthesize(&self, coef: &[f64], out: &mut [f64]) {
        let n = self.samples;
        FFT_WORK.with(|w| {
            let (buf, scratch) = &mut *w.borrow_mut();
            buf.clear();
            buf.resize(n, C64::new(0.0, 0.0));
            buf[0] = C64::new(coef[0], 0.0);
            for k in 1..=self.harmonics {
                // x = Re sum X_k e^{ik tau} = sum (X_k e^{ik tau} + conj) / 2 with X_k = c - i s.
                let half = C64::new(coef[2 * k - 1], -coef[2 * k]) * 0.5;
                buf[k] += half;
                buf[n - k] += half.conj();
            }
            scratch.resize(self.inverse.get_inplace_scratch_len(), C64::new(0.0, 0.0));
            self.inverse.process_with_scratch(buf, scratch);
            for (o, b) in out.iter_mut().zip(buf.iter()) {
                *o = b.re;
            }
        })
    }

    /// Coefficients of the time derivative d/dt of the signal (`Nabla`): per harmonic (c, s) -> k w (s, -c).
    pub fn derivative(&self, coef: &[f64], omega: f64, out: &mut [f64]) {
        out[0] = 0.0;
        for k in 1..=self.harmonics {
            let kw = k as f64 * omega;
            out[2 * k - 1] = kw * coef[2 * k];
            out[2 * k] = -kw * coef[2 * k - 1];
        }
    }

    /// Discrete spectrum S_m = (1/N) sum_j x_j e^{-i m tau_j}, m = 0..N-1 (one forward FFT).
    pub fn spectrum(&self, samples: &[f64]) -> Vec<C64> {
        let mut buf = Vec::with_capacity(self.samples);
        self.spectrum_into(samples, &mut buf);
        buf
    }

    /// [`Self::spectrum`] into a reused buffer.
    pub fn spectrum_into(&self, samples: &[f64], buf: &mut Vec<C64>) {
        let scale = 1.0 / self.samples as f64;
        buf.clear();
        buf.extend(samples.iter().map(|&x| C64::new(x * scale, 0.0)));
        FFT_WORK.with(|w| {
            let (_, scratch) = &mut *w.borrow_mut();
            scratch.resize(self.forward.get_inplace_scratch_len(), C64::new(0.0, 0.0));
            self.forward.process_with_scratch(buf, scratch);
        })
    }

    /// Projection of samples onto the basis (the discrete Fourier coefficients up to H).
    pub fn analyze(&self, samples: &[f64], out: &mut [f64]) {
        SPECTRUM.with(|s| {
            let s = &mut *s.borrow_mut();
            self.spectrum_into(samples, s);
            self.analyze_from_spectrum(s, out);
        })
    }

    /// Coefficients from a spectrum returned by [`Self::spectrum`].
    pub fn analyze_from_spectrum(&self, s: &[C64], out: &mut [f64]) {
        out[0] = s[0].re;
        for k in 1..=self.harmonics {
            out[2 * k - 1] = 2.0 * s[k].re;
            out[2 * k] = -2.0 * s[k].im;
        }
    }

    /// Matrix A (row-major, (2H+1)^2) of the map delta coef -> projection of (d(t) * delta signal(t)),
    /// i.e. E^+ diag(d_j) E, computed exactly from the discrete spectrum of d up to order 2H (mod N):
    /// with S_m = a_m - i b_m, (2/N) sum d cos k cos l = a_{k-l} + a_{k+l}, etc. (hbm-notes, "AFT").
    pub fn product_matrix(&self, d_spectrum: &[C64], out: &mut [f64]) {
        let h = self.harmonics;
        let nc = self.n_coef();
        let n = self.samples as isize;
        let a = |m: isize| d_spectrum[m.rem_euclid(n) as usize].re;
        // b_m = (1/N) sum d sin(m tau) = -Im S_m.
        let b = |m: isize| -d_spectrum[m.rem_euclid(n) as usize].im;
        out[0] = a(0);
        for l in 1..=h {
            let li = l as isize;
            out[2 * l - 1] = a(li);
            out[2 * l] = b(li);
        }
        for k in 1..=h {
            let ki = k as isize;
            let rc = (2 * k - 1) * nc;
            let rs = (2 * k) * nc;
            out[rc] = 2.0 * a(ki);
            out[rs] = 2.0 * b(ki);
            for l in 1..=h {
                let li = l as isize;
                out[rc + 2 * l - 1] = a(ki - li) + a(ki + li);
                out[rc + 2 * l] = b(li + ki) + b(li - ki);
                out[rs + 2 * l - 1] = b(ki + li) + b(ki - li);
                out[rs + 2 * l] = a(ki - li) - a(ki + li);
            }
        }
    }

    /// The derivative operator as a dense (2H+1)^2 row-major matrix for angular frequency `omega`.
    pub fn derivative_matrix(&self, omega: f64) -> Vec<f64> {
        let nc = self.n_coef();
        let mut m = vec![0.0; nc * nc];
        for k in 1..=self.harmonics {
            let kw = k as f64 * omega;
            m[(2 * k - 1) * nc + 2 * k] = kw;
            m[(2 * k) * nc + 2 * k - 1] = -kw;
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn synthesize_then_analyze_is_identity_and_matches_direct_sum() {
        let b = FourierBasis::new(4, 17).unwrap();
        let coef = [0.3, 1.0, -0.5, 0.2, 0.7, -0.1, 0.05, 0.4, -0.3];
        let mut x = vec![0.0; 17];
        b.synthesize(&coef, &mut x);
        for (j, xj) in x.iter().enumerate() {
            let t = b.tau(j);
            let mut direct = coef[0];
            for k in 1..=4 {
                direct +=
                    coef[2 * k - 1] * (k as f64 * t).cos() + coef[2 * k] * (k as f64 * t).sin();
            }
            assert!((xj - direct).abs() < 1e-13);
        }
        let mut back = [0.0; 9];
        b.analyze(&x, &mut back);
        for (a, c) in back.iter().zip(coef.iter()) {
            assert!((a - c).abs() < 1e-13);
        }
    }

    #[test]
    fn product_matrix_equals_explicit_projection() {
        let (h, n) = (3, 11);
        let b = FourierBasis::new(h, n).unwrap();
        let d: Vec<f64> = (0..n)
            .map(|j| 1.0 + (j as f64 * 0.7).sin() + 0.3 * (j as f64).cos().powi(3))
            .collect();
        let mut a = vec![0.0; 49];
        b.product_matrix(&b.spectrum(&d), &mut a);
        for col in 0..7 {
            let mut e = vec![0.0; 7];
            e[col] = 1.0;
            let mut x = vec![0.0; n];
            b.synthesize(&e, &mut x);
            let prod: Vec<f64> = x.iter().zip(d.iter()).map(|(x, d)| x * d).collect();
            let mut p = vec![0.0; 7];
            b.analyze(&prod, &mut p);
            for row in 0..7 {
                assert!(
                    (a[row * 7 + col] - p[row]).abs() < 1e-12,
                    "row {row} col {col}"
                );
            }
        }
    }
}
