//! The harmonic-major layout of the real unknowns and its complex form (Krack & Gross ch. 2; NLvib's
//! ordering; docs/hbm.md "Conventions"). A periodic coordinate q(tau) = Q0 + sum_k (Qc_k cos k tau +
//! Qs_k sin k tau), tau = omega t, is stored as the blocks [Q0; Qc1; Qs1; ...; QcH; QsH] of n values each
//! (n coordinates: DOFs, free DOFs or element coordinates); block 0 is the mean, block 2k-1 the cosine and
//! block 2k the sine of harmonic k. Its complex amplitude is Q_k = Qc_k - i Qs_k, so that q(tau) =
//! Re(sum_k Q_k e^{i k tau}).

use num_complex::Complex64 as C64;

/// The harmonics 0..=H of a harmonic balance: the indexing of the 2H+1 coefficient blocks and the
/// conversion between a (cos, sin) pair and the complex amplitude.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Harmonics {
    h: usize,
}

impl Harmonics {
    /// Harmonics 0..=`h`.
    pub const fn new(h: usize) -> Self {
        Self { h }
    }

    /// The highest harmonic H.
    pub const fn highest(&self) -> usize {
        self.h
    }

    /// Number of coefficient blocks, 2H+1.
    pub const fn n_coef(&self) -> usize {
        2 * self.h + 1
    }

    /// Block of cos k tau (k >= 1).
    pub const fn cos(k: usize) -> usize {
        2 * k - 1
    }

    /// Block of sin k tau (k >= 1).
    pub const fn sin(k: usize) -> usize {
        2 * k
    }

    /// The blocks of harmonic k: 0 for the mean, cos and sin otherwise.
    pub fn blocks(k: usize) -> std::ops::RangeInclusive<usize> {
        if k == 0 {
            0..=0
        } else {
            Self::cos(k)..=Self::sin(k)
        }
    }

    /// Complex amplitude Q_k = Qc_k - i Qs_k of coordinate i from coefficients with n values per block
    /// (Q_0 = Q0, real).
    pub fn complex(v: &[f64], n: usize, k: usize, i: usize) -> C64 {
        if k == 0 {
            C64::new(v[i], 0.0)
        } else {
            C64::new(v[Self::cos(k) * n + i], -v[Self::sin(k) * n + i])
        }
    }

    /// Store the complex amplitude `z` of harmonic k of coordinate i: Qc_k = Re z, Qs_k = -Im z (the mean
    /// takes Re z).
    pub fn set_complex(out: &mut [f64], n: usize, k: usize, i: usize, z: C64) {
        if k == 0 {
            out[i] = z.re;
        } else {
            out[Self::cos(k) * n + i] = z.re;
            out[Self::sin(k) * n + i] = -z.im;
        }
    }

    /// Add the complex amplitude `z` of harmonic k to coordinate i (the mean takes Re z).
    pub fn add_complex(out: &mut [f64], n: usize, k: usize, i: usize, z: C64) {
        if k == 0 {
            out[i] += z.re;
        } else {
            out[Self::cos(k) * n + i] += z.re;
            out[Self::sin(k) * n + i] += -z.im;
        }
    }

    /// The excitation amplitude factor of harmonic k: the static part (k = 0) is not scaled by lambda.
    pub fn amplitude_factor(k: usize, lambda: f64) -> f64 {
        if k == 0 {
            1.0
        } else {
            lambda
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The complex amplitude of q(tau) = 0.5 + 2 cos tau - 3 sin tau + 0.25 sin 2 tau reproduces q as
    /// Re(sum Q_k e^{i k tau}).
    #[test]
    fn complex_amplitude_reproduces_the_signal() {
        let hs = Harmonics::new(2);
        let v = [0.5, 2.0, -3.0, 0.0, 0.25];
        assert_eq!(hs.n_coef(), v.len());
        for tau in [0.0, 0.3, 1.7, 4.0] {
            let q = 0.5 + 2.0 * f64::cos(tau) - 3.0 * f64::sin(tau) + 0.25 * f64::sin(2.0 * tau);
            let z: f64 = (0..=2)
                .map(|k| {
                    (Harmonics::complex(&v, 1, k, 0) * C64::from_polar(1.0, k as f64 * tau)).re
                })
                .sum();
            assert!((q - z).abs() < 1e-14, "{q} vs {z}");
        }
        let mut back = [0.0; 5];
        for k in 0..=2 {
            Harmonics::set_complex(&mut back, 1, k, 0, Harmonics::complex(&v, 1, k, 0));
        }
        assert_eq!(back, v);
        assert_eq!(Harmonics::blocks(0), 0..=0);
        assert_eq!(Harmonics::blocks(3), 5..=6);
    }
}
