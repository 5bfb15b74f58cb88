//! Fourier basis of order H sampled at N equidistant points of one period (AFT scheme, Krack & Gross ch. 2.4).
//!
//! Per scalar signal the real coefficients are ordered `[c0, c1, s1, ..., cH, sH]` (the NLvib ordering):
//! x(tau) = c0 + sum_k (c_k cos k tau + s_k sin k tau), tau = omega t, tau_j = 2 pi j / N.
//! The discrete projection is c0 = (1/N) sum x_j, c_k = (2/N) sum x_j cos k tau_j, s_k = (2/N) sum x_j sin k tau_j,
//! i.e. the complex harmonic X_k = c_k - i s_k = (2/N) sum x_j e^{-i k tau_j} (docs/hbm.md, "AFT").

use crate::error::HbmError;
use crate::harmonics::Harmonics;
use num_complex::Complex64 as C64;
use rustfft::{Fft, FftPlanner};
use std::cell::RefCell;
use std::sync::Arc;

thread_local! {
    static SPECTRUM: RefCell<Vec<C64>> = const { RefCell::new(Vec::new()) };
    /// FFT work arrays reused by every transform on this thread (no allocation per AFT call).
    static FFT_WORK: RefCell<(Vec<C64>, Vec<C64>)> = const { RefCell::new((Vec::new(), Vec::new())) };
}

/// Orders 2H up to which [`FourierBasis::product_matrix_low`] tabulates the spectrum on the stack.
const MAX_TABLE: usize = 128;

/// Fourier basis with cached FFT plans.
#[derive(Clone)]
pub struct FourierBasis {
    harmonics: usize,
    samples: usize,
    forward: Arc<dyn Fft<f64>>,
    inverse: Arc<dyn Fft<f64>>,
    /// For even N: transforms of length N/2 and the twiddles e^{-2 pi i k / N}, k < N/2, for real
    /// signals (one real signal of length N as N/2 complex samples; Press et al., Numerical Recipes,
    /// ch. 12.3 "FFT of real functions"): half the work of a complex FFT of length N.
    half: Option<HalfLength>,
}

#[derive(Clone)]
struct HalfLength {
    forward: Arc<dyn Fft<f64>>,
    inverse: Arc<dyn Fft<f64>>,
    twiddle: Vec<C64>,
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
/// the 2H+1 minimum because piecewise-linear contact forces alias slowly (docs/hbm.md, "AFT"; NLvib uses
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
        let half = (samples % 2 == 0 && samples >= 4).then(|| {
            let m = samples / 2;
            HalfLength {
                forward: planner.plan_fft_forward(m),
                inverse: planner.plan_fft_inverse(m),
                twiddle: (0..m)
                    .map(|k| {
                        C64::from_polar(
                            1.0,
                            -2.0 * std::f64::consts::PI * k as f64 / samples as f64,
                        )
                    })
                    .collect(),
            }
        });
        Ok(Self {
            harmonics,
            samples,
            forward: planner.plan_fft_forward(samples),
            inverse: planner.plan_fft_inverse(samples),
            half,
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

    /// Samples x_j = x(tau_j) of the signal with coefficients `coef` (length 2H+1), by one inverse FFT
    /// (of length N/2 for even N).
    pub fn synthesize(&self, coef: &[f64], out: &mut [f64]) {
        let n = self.samples;
        FFT_WORK.with(|w| {
            let (buf, scratch) = &mut *w.borrow_mut();
            if let Some(hl) = &self.half {
                // x_j = sum_q X_q e^{i q tau_j}; even and odd samples z_m = x_2m + i x_2m+1 are the
                // inverse DFT of length M = N/2 of Y_k = A_k + i B_k, A_k = X_k + X_{k+M},
                // B_k = (X_k - X_{k+M}) e^{2 pi i k/N} (x real).
                let m = n / 2;
                buf.clear();
                buf.resize(m, C64::new(0.0, 0.0));
                let mut add = |q: usize, x: C64| {
                    let (k, upper) = if q < m { (q, false) } else { (q - m, true) };
                    let iw = C64::new(0.0, 1.0) * hl.twiddle[k].conj();
                    buf[k] += if upper {
                        x * (1.0 - iw)
                    } else {
                        x * (1.0 + iw)
                    };
                };
                add(0, C64::new(coef[0], 0.0));
                for k in 1..=self.harmonics {
                    let half = C64::new(coef[Harmonics::cos(k)], -coef[Harmonics::sin(k)]) * 0.5;
                    add(k, half);
                    add(n - k, half.conj());
                }
                scratch.resize(hl.inverse.get_inplace_scratch_len(), C64::new(0.0, 0.0));
                hl.inverse.process_with_scratch(buf, scratch);
                for (o, z) in out.chunks_exact_mut(2).zip(buf.iter()) {
                    o[0] = z.re;
                    o[1] = z.im;
                }
                return;
            }
            buf.clear();
            buf.resize(n, C64::new(0.0, 0.0));
            buf[0] = C64::new(coef[0], 0.0);
            for k in 1..=self.harmonics {
                // x = Re sum X_k e^{ik tau} = sum (X_k e^{ik tau} + conj) / 2 with X_k = c - i s.
                let half = C64::new(coef[Harmonics::cos(k)], -coef[Harmonics::sin(k)]) * 0.5;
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

    /// The discrete spectrum S_m (as [`Self::spectrum`]) of a real signal for m = 0..=kmax only
    /// (kmax < N), into `out` (resized). One FFT of length N/2 for even N.
    pub fn spectrum_low(&self, samples: &[f64], kmax: usize, out: &mut Vec<C64>) {
        let n = self.samples;
        let scale = 1.0 / n as f64;
        out.clear();
        let Some(hl) = &self.half else {
            self.spectrum_into(samples, out);
            out.truncate(kmax + 1);
            return;
        };
        let m = n / 2;
        FFT_WORK.with(|w| {
            let (buf, scratch) = &mut *w.borrow_mut();
            buf.clear();
            buf.extend(
                samples
                    .chunks_exact(2)
                    .map(|p| C64::new(p[0] * scale, p[1] * scale)),
            );
            scratch.resize(hl.forward.get_inplace_scratch_len(), C64::new(0.0, 0.0));
            hl.forward.process_with_scratch(buf, scratch);
            // X_k = E_k + e^{-2 pi i k/N} O_k with E, O the DFTs of the even and odd samples:
            // E_k = (Z_k + conj Z_{M-k}) / 2, O_k = (Z_k - conj Z_{M-k}) / 2i (k mod M); X_{N-k} = conj X_k.
            let x = |k: usize| -> C64 {
                let (a, b) = (buf[k % m], buf[(m - k % m) % m].conj());
                let e = (a + b) * 0.5;
                let o = (a - b) * C64::new(0.0, -0.5);
                let tw = if k < m {
                    hl.twiddle[k]
                } else {
                    -hl.twiddle[k - m]
                };
                e + tw * o
            };
            out.extend((0..=kmax).map(|k| if k <= m { x(k) } else { x(n - k).conj() }));
        })
    }

    /// The spectra S_m (m = 0..=kmax) of two real signals at once, by one complex FFT of x + i y:
    /// X_k = (Z_k + conj Z_{N-k}) / 2, Y_k = (Z_k - conj Z_{N-k}) / 2i.
    pub fn spectrum_pair_low(
        &self,
        x: &[f64],
        y: &[f64],
        kmax: usize,
        sx: &mut Vec<C64>,
        sy: &mut Vec<C64>,
    ) {
        let n = self.samples;
        let scale = 1.0 / n as f64;
        sx.clear();
        sy.clear();
        FFT_WORK.with(|w| {
            let (buf, scratch) = &mut *w.borrow_mut();
            buf.clear();
            buf.extend(x.iter().zip(y).map(|(a, b)| C64::new(a * scale, b * scale)));
            scratch.resize(self.forward.get_inplace_scratch_len(), C64::new(0.0, 0.0));
            self.forward.process_with_scratch(buf, scratch);
            for k in 0..=kmax {
                let (a, b) = (buf[k], buf[(n - k) % n].conj());
                sx.push((a + b) * 0.5);
                sy.push((a - b) * C64::new(0.0, -0.5));
            }
        })
    }

    /// Coefficients of the time derivative d/dt of the signal (`Nabla`): per harmonic (c, s) -> k w (s, -c).
    pub fn derivative(&self, coef: &[f64], omega: f64, out: &mut [f64]) {
        out[0] = 0.0;
        for k in 1..=self.harmonics {
            let kw = k as f64 * omega;
            out[Harmonics::cos(k)] = kw * coef[Harmonics::sin(k)];
            out[Harmonics::sin(k)] = -kw * coef[Harmonics::cos(k)];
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
            self.spectrum_low(samples, self.harmonics, s);
            self.analyze_from_spectrum(s, out);
        })
    }

    /// Coefficients from a spectrum returned by [`Self::spectrum`].
    pub fn analyze_from_spectrum(&self, s: &[C64], out: &mut [f64]) {
        out[0] = s[0].re;
        for k in 1..=self.harmonics {
            out[Harmonics::cos(k)] = 2.0 * s[k].re;
            out[Harmonics::sin(k)] = -2.0 * s[k].im;
        }
    }

    /// Matrix A (row-major, (2H+1)^2) of the map delta coef -> projection of (d(t) * delta signal(t)),
    /// i.e. E^+ diag(d_j) E, computed exactly from the discrete spectrum of d up to order 2H (mod N):
    /// with S_m = a_m - i b_m, (2/N) sum d cos k cos l = a_{k-l} + a_{k+l}, etc. (docs/hbm.md, "AFT").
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
            let rc = Harmonics::cos(k) * nc;
            let rs = Harmonics::sin(k) * nc;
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

    /// As [`Self::product_matrix`] from the low part S_0..S_2H of the spectrum of a real d
    /// ([`Self::spectrum_low`] with kmax = 2H), using S_{-m} = conj S_m.
    pub fn product_matrix_low(&self, s: &[C64], out: &mut [f64]) {
        let h = self.harmonics;
        // a_m = Re S_m (even in m), b_m = -Im S_m (odd), tabulated for m = -2H..2H at index m + 2H
        let (mut ta, mut tb) = ([0.0f64; 2 * MAX_TABLE + 1], [0.0f64; 2 * MAX_TABLE + 1]);
        if 2 * h > MAX_TABLE {
            let (mut va, mut vb) = (vec![0.0; 4 * h + 1], vec![0.0; 4 * h + 1]);
            Self::fill_tables(s, h, &mut va, &mut vb);
            return self.product_matrix_tables(&va, &vb, out);
        }
        Self::fill_tables(s, h, &mut ta[..4 * h + 1], &mut tb[..4 * h + 1]);
        self.product_matrix_tables(&ta[..4 * h + 1], &tb[..4 * h + 1], out)
    }

    fn fill_tables(s: &[C64], h: usize, ta: &mut [f64], tb: &mut [f64]) {
        let z = 2 * h;
        for m in 0..=z {
            ta[z + m] = s[m].re;
            ta[z - m] = s[m].re;
            tb[z + m] = -s[m].im;
            tb[z - m] = s[m].im;
        }
    }

    fn product_matrix_tables(&self, ta: &[f64], tb: &[f64], out: &mut [f64]) {
        let h = self.harmonics;
        let nc = self.n_coef();
        let z = 2 * h;
        let a = |m: usize| ta[m];
        let b = |m: usize| tb[m];
        // indices are m + 2H
        out[0] = a(z);
        for l in 1..=h {
            out[2 * l - 1] = a(z + l);
            out[2 * l] = b(z + l);
        }
        for k in 1..=h {
            let rc = Harmonics::cos(k) * nc;
            let rs = Harmonics::sin(k) * nc;
            out[rc] = 2.0 * a(z + k);
            out[rs] = 2.0 * b(z + k);
            let (rowc, rows) = {
                let (lo, hi) = out.split_at_mut(rs);
                (&mut lo[rc..rc + nc], &mut hi[..nc])
            };
            for l in 1..=h {
                let (dif, sum) = (z + k - l, z + k + l);
                let ldif = z + l - k;
                rowc[2 * l - 1] = a(dif) + a(sum);
                rowc[2 * l] = b(sum) + b(ldif);
                rows[2 * l - 1] = b(sum) + b(dif);
                rows[2 * l] = a(dif) - a(sum);
            }
        }
    }

    /// The chain rule of a velocity-dependent law f(g, g'): with A_v = dF/dG' (row-major (2H+1)^2) and
    /// G' = Nabla(omega) G, adds A_v Nabla(omega) to `jac` (dF/dG) and sets `domega` = A_v Nabla(1) G
    /// (dF/domega at fixed coefficients).
    pub fn add_velocity_terms(
        &self,
        jac_velocity: &[f64],
        g: &[f64],
        omega: f64,
        jac: &mut [f64],
        domega: &mut [f64],
    ) {
        let nco = self.n_coef();
        let nab = self.derivative_matrix(omega);
        let mut g1 = vec![0.0; nco];
        self.derivative(g, 1.0, &mut g1);
        for r in 0..nco {
            for c in 0..nco {
                let mut s = 0.0;
                for m in 0..nco {
                    s += jac_velocity[r * nco + m] * nab[m * nco + c];
                }
                jac[r * nco + c] += s;
            }
            domega[r] = (0..nco).map(|m| jac_velocity[r * nco + m] * g1[m]).sum();
        }
    }

    /// The derivative operator as a dense (2H+1)^2 row-major matrix for angular frequency `omega`.
    pub fn derivative_matrix(&self, omega: f64) -> Vec<f64> {
        let nc = self.n_coef();
        let mut m = vec![0.0; nc * nc];
        for k in 1..=self.harmonics {
            let kw = k as f64 * omega;
            m[Harmonics::cos(k) * nc + Harmonics::sin(k)] = kw;
            m[Harmonics::sin(k) * nc + Harmonics::cos(k)] = -kw;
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
                direct += coef[Harmonics::cos(k)] * (k as f64 * t).cos()
                    + coef[Harmonics::sin(k)] * (k as f64 * t).sin();
            }
            assert!((xj - direct).abs() < 1e-13);
        }
        let mut back = [0.0; 9];
        b.analyze(&x, &mut back);
        for (a, c) in back.iter().zip(coef.iter()) {
            assert!((a - c).abs() < 1e-13);
        }
    }

    /// The half-length transforms of real signals (even N) against the complex ones, for N with
    /// 4H < N (disjoint halves) and N close to 2H + 1 (wrapped indices), and odd N (complex path).
    #[test]
    fn real_signal_transforms_match_the_complex_ones() {
        for (h, n) in [(3usize, 32usize), (4, 10), (5, 12), (4, 11), (21, 1024)] {
            let b = FourierBasis::new(h, n).unwrap();
            let coef: Vec<f64> = (0..2 * h + 1)
                .map(|i| ((i * 7 + 3) % 11) as f64 / 11.0 - 0.4)
                .collect();
            let mut x = vec![0.0; n];
            b.synthesize(&coef, &mut x);
            for (j, xj) in x.iter().enumerate() {
                let t = b.tau(j);
                let mut direct = coef[0];
                for k in 1..=h {
                    direct += coef[Harmonics::cos(k)] * (k as f64 * t).cos()
                        + coef[Harmonics::sin(k)] * (k as f64 * t).sin();
                }
                assert!((xj - direct).abs() < 1e-13, "h {h} n {n} j {j}");
            }
            let x: Vec<f64> = (0..n)
                .map(|j| (j as f64 * 0.37).sin().powi(3) + 0.1)
                .collect();
            let y: Vec<f64> = (0..n).map(|j| (j as f64 * 1.3).cos().max(0.0)).collect();
            let (fx, fy) = (b.spectrum(&x), b.spectrum(&y));
            let kmax = (2 * h).min(n - 1);
            let mut low = Vec::new();
            b.spectrum_low(&x, kmax, &mut low);
            let (mut px, mut py) = (Vec::new(), Vec::new());
            b.spectrum_pair_low(&x, &y, kmax, &mut px, &mut py);
            for k in 0..=kmax {
                assert!((low[k] - fx[k]).norm() < 1e-14, "h {h} n {n} k {k}");
                assert!((px[k] - fx[k]).norm() < 1e-14);
                assert!((py[k] - fy[k]).norm() < 1e-14);
            }
            if 2 * h < n {
                let nc = 2 * h + 1;
                let (mut full, mut lowm) = (vec![0.0; nc * nc], vec![0.0; nc * nc]);
                b.product_matrix(&fx, &mut full);
                b.product_matrix_low(&low, &mut lowm);
                for (p, q) in full.iter().zip(&lowm) {
                    assert!((p - q).abs() < 1e-13);
                }
            }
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
