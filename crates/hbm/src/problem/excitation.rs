//! The excitation of a harmonic balance problem: forces and imposed displacements per harmonic, given
//! once or evaluated per frequency by a source, split onto the free and the imposed DOFs (thesis eq. 5.4).

use super::{czero, HbmProblem};
use crate::error::HbmError;
use num_complex::Complex64 as C64;
use std::sync::Arc;

/// Harmonic excitation. Complex amplitudes F_k = Fc_k - i Fs_k, so f(t) = Re(sum F_k e^{i k w t}).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Excitation {
    /// (harmonic k, force amplitudes over all n DOFs). k = 0 is the static load (gravity, pretension).
    pub force: Vec<(usize, Vec<C64>)>,
    /// DOFs (0-based) with imposed displacement (one-way mode, thesis eq. 5.4).
    pub imposed_dofs: Vec<usize>,
    /// (harmonic k, displacement amplitudes over `imposed_dofs`).
    pub imposed: Vec<(usize, Vec<C64>)>,
}

/// An excitation that changes with the excitation frequency: the wave load on a hull (the diffraction
/// force depends on omega), or the deck motion a hull imposes on its cargo. The imposed DOFs are fixed when
/// the problem is built; every evaluation returns values over exactly those DOFs.
pub trait ExcitationSource: Send + Sync {
    /// The excitation at `omega` (lambda = 1).
    fn excitation(&self, omega: f64) -> Result<Excitation, HbmError>;
}

/// The excitation split onto free and imposed DOFs, per harmonic 0..=H.
#[derive(Debug, Clone, PartialEq)]
pub struct ExcitationHarmonics {
    /// Forces on the free DOFs, on the imposed DOFs, and the imposed displacements.
    pub fc: Vec<Vec<C64>>,
    pub fo: Vec<Vec<C64>>,
    pub qo: Vec<Vec<C64>>,
}

impl ExcitationHarmonics {
    pub(super) fn zeros(h: usize, nc: usize, no: usize) -> Self {
        Self {
            fc: vec![vec![czero(); nc]; h + 1],
            fo: vec![vec![czero(); no]; h + 1],
            qo: vec![vec![czero(); no]; h + 1],
        }
    }

    /// (a - b) / d, harmonic by harmonic.
    pub(super) fn difference(a: &Self, b: &Self, d: f64) -> Self {
        let diff = |x: &[Vec<C64>], y: &[Vec<C64>]| -> Vec<Vec<C64>> {
            x.iter()
                .zip(y)
                .map(|(u, v)| u.iter().zip(v).map(|(p, q)| (p - q) / d).collect())
                .collect()
        };
        Self {
            fc: diff(&a.fc, &b.fc),
            fo: diff(&a.fo, &b.fo),
            qo: diff(&a.qo, &b.qo),
        }
    }
}

/// Where the excitation comes from.
#[derive(Clone)]
pub(super) enum ExcitationKind {
    Fixed(Arc<ExcitationHarmonics>),
    /// Evaluated at every frequency; its omega derivative by central differences (relative step
    /// [`SOURCE_STEP`]), since the sources interpolate tabulated hydrodynamic data.
    Varying(Arc<dyn ExcitationSource>),
}

/// Relative frequency step of the central difference d(excitation)/d(omega) of a varying source.
pub(super) const SOURCE_STEP: f64 = 1e-6;

impl HbmProblem {
    /// Split an excitation over all DOFs onto the free and imposed DOFs (`field` names it in errors).
    pub(super) fn split_excitation(
        &self,
        excitation: &Excitation,
        field: &str,
    ) -> Result<ExcitationHarmonics, HbmError> {
        let n = self.n_dof();
        let h = self.settings.harmonics;
        let mut imposed = excitation.imposed_dofs.clone();
        imposed.sort_unstable();
        if imposed != self.solver.imposed() {
            return Err(HbmError::input(
                format!("{field}.imposed_dofs"),
                format!(
                    "{:?} differ from the problem's imposed DOFs {:?}",
                    imposed,
                    self.solver.imposed()
                ),
            ));
        }
        let mut ex = ExcitationHarmonics::zeros(h, self.n_free(), imposed.len());
        for (k, f) in &excitation.force {
            if *k > h {
                return Err(HbmError::input(
                    field,
                    format!("force harmonic {k} exceeds hbm.harmonics = {h}"),
                ));
            }
            if f.len() != n {
                return Err(HbmError::input(
                    field,
                    format!(
                        "force of harmonic {k} has {} entries, expected {n}",
                        f.len()
                    ),
                ));
            }
            for (i, v) in f.iter().enumerate() {
                if !(v.re.is_finite() && v.im.is_finite()) {
                    return Err(HbmError::input(
                        field,
                        format!("force of harmonic {k} at DOF {i} is not finite ({v})"),
                    ));
                }
                let (imp, l) = self.local[i];
                if imp {
                    ex.fo[*k][l] += v
                } else {
                    ex.fc[*k][l] += v
                }
            }
        }
        for (k, q) in &excitation.imposed {
            if *k > h {
                return Err(HbmError::input(
                    format!("{field}.imposed"),
                    format!("harmonic {k} exceeds hbm.harmonics = {h}"),
                ));
            }
            if q.len() != excitation.imposed_dofs.len() {
                return Err(HbmError::input(
                    format!("{field}.imposed"),
                    format!(
                        "harmonic {k} has {} values for {} imposed DOFs",
                        q.len(),
                        imposed.len()
                    ),
                ));
            }
            for (v, &dof) in q.iter().zip(excitation.imposed_dofs.iter()) {
                if !(v.re.is_finite() && v.im.is_finite()) {
                    return Err(HbmError::input(
                        format!("{field}.imposed"),
                        format!("harmonic {k} at DOF {dof} is not finite ({v})"),
                    ));
                }
                ex.qo[*k][self.local[dof].1] += v;
            }
        }
        Ok(ex)
    }

    /// The excitation at `omega` (lambda = 1), split onto free and imposed DOFs.
    pub fn excitation_at(&self, omega: f64) -> Result<Arc<ExcitationHarmonics>, HbmError> {
        match &self.excitation {
            ExcitationKind::Fixed(ex) => Ok(ex.clone()),
            ExcitationKind::Varying(src) => {
                let e = src.excitation(omega)?;
                Ok(Arc::new(self.split_excitation(&e, "excitation source")?))
            }
        }
    }

    /// True if the excitation depends on the frequency.
    pub fn varying_excitation(&self) -> bool {
        matches!(self.excitation, ExcitationKind::Varying(_))
    }
}
