//! Friction contact: a unilateral normal spring and a Jenkins element (a tangential spring in series
//! with a Coulomb slider) whose slip limit follows the normal force at every instant.
//!
//! Coordinates, like the other elements (docs/hbm.md, "Element laws"): g_n = W_n^T q grows as the two
//! bodies approach, g_t = W_t^T q is their tangential relative displacement. The law at one instant is
//!
//!   f_n = k_n max(g_n - gap, 0),
//!   f_t = k_t (g_t - s),   |f_t| <= mu f_n,
//!
//! where the slip point s moves only when the limit is reached (then s = g_t - sign(f_t) mu f_n / k_t)
//! and follows g_t while the contact is open (f_n = 0), so that a recontact starts at zero tangential
//! force. This is the elastic dry-friction (Jenkins) element of Krack & Gross (2019) ch. 2 with the
//! normal-load-dependent limit of stick-slip-separation contacts (Yang, Chu & Menq 1998; Petrov & Ewins
//! 2003). The element adds W_n f_n + W_t f_t to the left-hand side, like a spring.
//!
//! The law is history dependent. Time integration applies [`FrictionContact::step`] once per converged
//! step; the harmonic balance marches the same step over the samples of a period
//! ([`FrictionContact::periodic`]) until the period repeats. The linearisation of the marched law is exact:
//! the tangential force at a sample depends only on the samples at that instant and at the last reset of
//! the slip point (the last slip or open sample before it), so each sample carries at most four partial
//! derivatives ([`TangentialDependence`]).

use crate::error::HbmError;
use crate::fourier::FourierBasis;
use serde::{Deserialize, Serialize};

/// Parameters of one friction contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FrictionContact {
    /// k_n [N/m]: the normal (contact) stiffness.
    pub normal_stiffness: f64,
    /// k_t [N/m]: the tangential (shear) stiffness in stick.
    pub tangential_stiffness: f64,
    /// mu [-]: the friction coefficient.
    pub friction: f64,
    /// Normal gap [m]: contact while g_n > gap; negative = initial interference.
    pub gap: f64,
}

/// State of the contact at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrictionPhase {
    /// f_n = 0: no normal contact, no tangential force.
    Open,
    /// In contact, |f_t| < mu f_n: the slip point stays.
    Stick,
    /// In contact and slipping with f_t = +mu f_n.
    SlipPositive,
    /// In contact and slipping with f_t = -mu f_n.
    SlipNegative,
}

impl FrictionPhase {
    /// Open or slipping: the slip point is reset at this instant.
    pub fn resets(self) -> bool {
        !matches!(self, FrictionPhase::Stick)
    }

    fn slip_sign(self) -> f64 {
        match self {
            FrictionPhase::SlipPositive => 1.0,
            FrictionPhase::SlipNegative => -1.0,
            _ => 0.0,
        }
    }
}

/// The contact forces after one step of the law and their derivatives with the previous slip point held
/// (the consistent tangent of the step for an implicit time integrator).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionStep {
    pub normal_force: f64,
    pub tangential_force: f64,
    /// The slip point after the step [m].
    pub slip_point: f64,
    pub phase: FrictionPhase,
    /// df_n/dg_n.
    pub dfn_dgn: f64,
    /// df_t/dg_n (non-zero while slipping: the limit mu f_n moves with g_n).
    pub dft_dgn: f64,
    /// df_t/dg_t (k_t in stick, zero while slipping or open).
    pub dft_dgt: f64,
}

/// Partial derivatives of the tangential force at one sample of a periodic march with respect to the
/// samples it depends on: its own instant j and the instant r of the last reset of the slip point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TangentialDependence {
    /// df_t[j]/dg_n[j].
    pub own_normal: f64,
    /// df_t[j]/dg_t[j].
    pub own_tangential: f64,
    /// The sample r of the last reset before j (cyclically, r may equal j only for a slip or open
    /// sample, whose dependence is then all in `own_*`); `None` while sticking with no reset in the
    /// period.
    pub reset: Option<usize>,
    /// df_t[j]/dg_n[r].
    pub reset_normal: f64,
    /// df_t[j]/dg_t[r].
    pub reset_tangential: f64,
}

/// The periodic state of a friction contact over one period of samples.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PeriodicFriction {
    pub normal_force: Vec<f64>,
    pub tangential_force: Vec<f64>,
    /// The slip point after each sample [m].
    pub slip_point: Vec<f64>,
    pub phase: Vec<FrictionPhase>,
    /// df_n[j]/dg_n[j].
    pub dfn_dgn: Vec<f64>,
    pub tangential: Vec<TangentialDependence>,
    /// Periods marched until the slip point at the end of a period repeated.
    pub periods: usize,
    /// True when the contact sticks over the whole period: the slip point is the one given (the state
    /// is neutral in the slip point, which the caller fixes by its own rule).
    pub sticks_throughout: bool,
}

impl FrictionContact {
    /// Checks the parameters; `field` names the element in the message (e.g. `elements[2]`).
    pub fn validate(&self, field: &str) -> Result<(), HbmError> {
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(HbmError::input(
                    format!("{field}.{name}"),
                    format!("must be a finite positive number, got {v}"),
                ))
            }
        };
        positive("normal_stiffness", self.normal_stiffness)?;
        positive("tangential_stiffness", self.tangential_stiffness)?;
        if !(self.friction.is_finite() && self.friction >= 0.0) {
            return Err(HbmError::input(
                format!("{field}.friction"),
                format!("must be a finite number >= 0, got {}", self.friction),
            ));
        }
        if !self.gap.is_finite() {
            return Err(HbmError::input(
                format!("{field}.gap"),
                format!("must be finite, got {}", self.gap),
            ));
        }
        Ok(())
    }

    /// f_n = k_n max(g_n - gap, 0).
    pub fn normal_force(&self, g_n: f64) -> f64 {
        self.normal_stiffness * (g_n - self.gap).max(0.0)
    }

    /// One step of the law from the slip point `slip_point` to the instant (g_n, g_t): an elastic
    /// predictor f_t = k_t (g_t - s) and a return onto the slip limit |f_t| = mu f_n when it is exceeded
    /// (the return mapping of a rigid-plastic slider, exact for this one-dimensional law).
    pub fn step(&self, slip_point: f64, g_n: f64, g_t: f64) -> FrictionStep {
        let kt = self.tangential_stiffness;
        let penetration = g_n - self.gap;
        if penetration <= 0.0 {
            return FrictionStep {
                normal_force: 0.0,
                tangential_force: 0.0,
                slip_point: g_t,
                phase: FrictionPhase::Open,
                dfn_dgn: 0.0,
                dft_dgn: 0.0,
                dft_dgt: 0.0,
            };
        }
        let normal_force = self.normal_stiffness * penetration;
        let limit = self.friction * normal_force;
        let trial = kt * (g_t - slip_point);
        if trial.abs() <= limit {
            return FrictionStep {
                normal_force,
                tangential_force: trial,
                slip_point,
                phase: FrictionPhase::Stick,
                dfn_dgn: self.normal_stiffness,
                dft_dgn: 0.0,
                dft_dgt: kt,
            };
        }
        let (phase, sign) = if trial > 0.0 {
            (FrictionPhase::SlipPositive, 1.0)
        } else {
            (FrictionPhase::SlipNegative, -1.0)
        };
        let tangential_force = sign * limit;
        FrictionStep {
            normal_force,
            tangential_force,
            slip_point: g_t - tangential_force / kt,
            phase,
            dfn_dgn: self.normal_stiffness,
            dft_dgn: sign * self.friction * self.normal_stiffness,
            dft_dgt: 0.0,
        }
    }

    /// Marches the law over the samples of one period (g_n[j], g_t[j] at equally spaced instants in
    /// time order) from `initial_slip_point` until the period repeats.
    ///
    /// After the first reset (a slip or open sample) the state depends only on the samples since that
    /// reset, so the second period is periodic; the march stops when the slip point at the end of a
    /// period equals the one a period before to 1e-12 of the largest |g_t| (at least two periods, at most
    /// four), or as soon as a sample of a later period reaches exactly the state (slip point and phase)
    /// it had a period before: the rest of the period then repeats, so it is not marched again. Without
    /// any reset the contact sticks throughout with the given slip point.
    pub fn periodic(&self, g_n: &[f64], g_t: &[f64], initial_slip_point: f64) -> PeriodicFriction {
        let mut out = PeriodicFriction::default();
        self.periodic_into(g_n, g_t, initial_slip_point, &mut out);
        out
    }

    /// [`Self::periodic`] into `out`, whose arrays are reused (the AFT marches at every residual).
    pub fn periodic_into(
        &self,
        g_n: &[f64],
        g_t: &[f64],
        initial_slip_point: f64,
        out: &mut PeriodicFriction,
    ) {
        let n = g_n.len().min(g_t.len());
        out.normal_force.resize(n, 0.0);
        out.tangential_force.resize(n, 0.0);
        out.slip_point.resize(n, 0.0);
        out.phase.resize(n, FrictionPhase::Stick);
        out.dfn_dgn.resize(n, 0.0);
        out.tangential.resize(n, TangentialDependence::default());
        out.periods = 0;
        out.sticks_throughout = true;
        if n == 0 {
            return;
        }
        let scale = g_t.iter().fold(0.0_f64, |m, v| m.max(v.abs())).max(1e-300);
        let mut s = initial_slip_point;
        let mut end_of_last = f64::NAN;
        const MAX_PERIODS: usize = 4;
        'march: for period in 1..=MAX_PERIODS {
            for j in 0..n {
                let st = self.step(s, g_n[j], g_t[j]);
                if period >= 2 && st.slip_point == out.slip_point[j] && st.phase == out.phase[j] {
                    // The state at j equals the previous period's, so every later sample repeats it
                    // too: the period is periodic, identical to completing the march.
                    out.periods = period;
                    break 'march;
                }
                s = st.slip_point;
                out.normal_force[j] = st.normal_force;
                out.tangential_force[j] = st.tangential_force;
                out.slip_point[j] = st.slip_point;
                out.phase[j] = st.phase;
                out.dfn_dgn[j] = st.dfn_dgn;
            }
            out.periods = period;
            if period >= 2 && (s - end_of_last).abs() <= 1e-12 * scale {
                break;
            }
            end_of_last = s;
        }
        out.sticks_throughout = !out.phase.iter().any(|p| p.resets());
        self.linearize(out);
    }

    /// Fills the exact partial derivatives of the marched tangential force (see
    /// [`TangentialDependence`]): with the last reset at r before a sticking sample j,
    /// s = g_t[r] - sigma_r mu k_n (g_n[r] - gap) / k_t (sigma_r = 0 for an open r), so
    /// f_t[j] = k_t (g_t[j] - g_t[r]) + sigma_r mu k_n (g_n[r] - gap).
    fn linearize(&self, out: &mut PeriodicFriction) {
        let n = out.phase.len();
        let kt = self.tangential_stiffness;
        let mu_kn = self.friction * self.normal_stiffness;
        // The last reset before sample 0 is the last reset of the period (the state is periodic).
        let mut last_reset = (0..n).rev().find(|&j| out.phase[j].resets());
        for j in 0..n {
            let phase = out.phase[j];
            out.tangential[j] = match phase {
                FrictionPhase::Open => TangentialDependence::default(),
                FrictionPhase::SlipPositive | FrictionPhase::SlipNegative => TangentialDependence {
                    own_normal: phase.slip_sign() * mu_kn,
                    ..Default::default()
                },
                FrictionPhase::Stick => match last_reset {
                    None => TangentialDependence {
                        own_tangential: kt,
                        ..Default::default()
                    },
                    Some(r) => TangentialDependence {
                        own_tangential: kt,
                        reset: Some(r),
                        reset_tangential: -kt,
                        reset_normal: out.phase[r].slip_sign() * mu_kn,
                        ..Default::default()
                    },
                },
            };
            if phase.resets() {
                last_reset = Some(j);
            }
        }
    }

    /// Regularised variant: the same normal spring and f_t = mu f_n tanh(v_t / v_s) in the tangential
    /// slip velocity v_t = g_t' (no stick stiffness). Returns (f_n, f_t, df_n/dg_n, df_t/dg_n, df_t/dv_t).
    pub fn regularized(
        &self,
        velocity_scale: f64,
        g_n: f64,
        v_t: f64,
    ) -> (f64, f64, f64, f64, f64) {
        if g_n - self.gap <= 0.0 {
            return (0.0, 0.0, 0.0, 0.0, 0.0);
        }
        let f_n = self.normal_force(g_n);
        let th = (v_t / velocity_scale).tanh();
        let f_t = self.friction * f_n * th;
        (
            f_n,
            f_t,
            self.normal_stiffness,
            self.friction * self.normal_stiffness * th,
            self.friction * f_n * (1.0 - th * th) / velocity_scale,
        )
    }
}

/// Per-thread work arrays of the Coulomb AFT (samples, the march, spectra, the stick groups' masked
/// reset derivatives, the forces and Jacobian blocks), reused by every call.
#[derive(Default)]
struct MarchWork {
    gn: Vec<f64>,
    gt: Vec<f64>,
    p: PeriodicFriction,
    own_n: Vec<f64>,
    own_t: Vec<f64>,
    slot: Vec<usize>,
    /// per stick group: its reset instant r, df_t/dg_n[r] and the group's indicator over the samples
    groups: Vec<(usize, f64, Vec<f64>)>,
    sa: Vec<num_complex::Complex64>,
    sb: Vec<num_complex::Complex64>,
    normal_force: Vec<f64>,
    tangential_force: Vec<f64>,
    jac: [Vec<f64>; 3],
}

thread_local! {
    static MARCH_WORK: std::cell::RefCell<MarchWork> = std::cell::RefCell::new(MarchWork::default());
}

/// Tangential law of a [`FrictionElement`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case", tag = "type")]
pub enum FrictionLaw {
    /// The Jenkins element (stick stiffness k_t, Coulomb slider; [`FrictionContact::periodic`]).
    #[default]
    Coulomb,
    /// f_t = mu f_n tanh(g_t' / v_s) ([`FrictionContact::regularized`]); k_t is not used.
    Regularized {
        /// v_s [m/s].
        velocity_scale: f64,
    },
}

/// A friction contact as an element of a model: the contact law on two coordinates, the normal one
/// g_n = W_n^T q (+ imposed motion) and the tangential one g_t = W_t^T q. It adds W_n f_n + W_t f_t to
/// the left-hand side like a spring (docs/hbm.md, "Friction contact").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrictionElement {
    pub contact: FrictionContact,
    pub law: FrictionLaw,
    /// W_n over all DOFs of the linear part (free and imposed).
    pub normal: Vec<f64>,
    /// W_t over all DOFs of the linear part.
    pub tangent: Vec<f64>,
    /// The slip point of a contact that sticks over the whole period [m] (the Coulomb law's state is
    /// then neutral in it; 0 = the tangential spring is unstressed at g_t = 0, the static state's
    /// position). A period that slips or opens does not depend on it.
    pub initial_slip_point: f64,
    /// Whether the element's normal force acts on the model (W_n f_n on the left-hand side). False when
    /// another element carries the normal contact (a saddle's own contact law, with its dashpot and
    /// regularisation) and the friction contact reads the normal force only for its limit mu f_n.
    #[serde(default = "applies_normal_force_default")]
    pub applies_normal_force: bool,
    /// Whether the linear part holds the stick spring k_t W_t W_t^T: the element then adds the complement
    /// f_t - k_t g_t (as a contact's correction does), so that a coordinate held only by friction keeps an
    /// invertible linear part for the condensed balance (docs/hbm.md, "Condensation").
    #[serde(default)]
    pub stick_spring_in_linear_part: bool,
}

fn applies_normal_force_default() -> bool {
    true
}

impl FrictionElement {
    /// A Coulomb (Jenkins) contact with the slip point 0.
    pub fn coulomb(contact: FrictionContact, normal: Vec<f64>, tangent: Vec<f64>) -> Self {
        Self {
            contact,
            law: FrictionLaw::Coulomb,
            normal,
            tangent,
            initial_slip_point: 0.0,
            applies_normal_force: true,
            stick_spring_in_linear_part: false,
        }
    }

    /// Checks the parameters (the directions are checked by the problem); `field` names the element.
    pub fn validate(&self, field: &str) -> Result<(), HbmError> {
        self.contact.validate(field)?;
        if let FrictionLaw::Regularized { velocity_scale } = self.law {
            if !(velocity_scale.is_finite() && velocity_scale > 0.0) {
                return Err(HbmError::input(
                    format!("{field}.velocity_scale"),
                    format!("must be a finite positive number, got {velocity_scale}"),
                ));
            }
        }
        if !self.initial_slip_point.is_finite() {
            return Err(HbmError::input(
                format!("{field}.initial_slip_point"),
                format!("must be finite, got {}", self.initial_slip_point),
            ));
        }
        Ok(())
    }

    /// True if the tangential force depends on the velocity (the regularised law).
    pub fn velocity_dependent(&self) -> bool {
        matches!(self.law, FrictionLaw::Regularized { .. })
    }

    /// The AFT of the element's law at angular frequency `omega` (see [`FrictionContact::aft`] and
    /// [`FrictionContact::aft_regularized`]), without the marched samples (`periodic` is None).
    pub fn aft(
        &self,
        basis: &FourierBasis,
        g_n: &[f64],
        g_t: &[f64],
        omega: f64,
        jacobian: bool,
    ) -> FrictionAft {
        match self.law {
            FrictionLaw::Coulomb => {
                self.contact
                    .aft_work(basis, g_n, g_t, self.initial_slip_point, jacobian, false)
            }
            FrictionLaw::Regularized { velocity_scale } => {
                self.contact
                    .aft_regularized(basis, velocity_scale, g_n, g_t, omega)
            }
        }
    }

    /// The forces (f_n, f_t) at one instant for time series: the Coulomb law marched over the samples
    /// `g_n`, `g_t` of one period (its periodic state), the regularised one from the rate `v_t`.
    pub fn period_forces(&self, g_n: &[f64], g_t: &[f64], v_t: &[f64]) -> (Vec<f64>, Vec<f64>) {
        match self.law {
            FrictionLaw::Coulomb => {
                let p = self.contact.periodic(g_n, g_t, self.initial_slip_point);
                (p.normal_force, p.tangential_force)
            }
            FrictionLaw::Regularized { velocity_scale } => g_n
                .iter()
                .zip(v_t)
                .map(|(&gn, &vt)| {
                    let r = self.contact.regularized(velocity_scale, gn, vt);
                    (r.0, r.1)
                })
                .unzip(),
        }
    }
}

/// Harmonics of the contact forces over one period and their Jacobian with respect to the harmonics of
/// the two coordinates (each (2H+1)^2, row-major; dF_n/dG_t is zero).
#[derive(Debug, Clone, PartialEq)]
pub struct FrictionAft {
    pub normal_force: Vec<f64>,
    pub tangential_force: Vec<f64>,
    /// dF_n/dG_n.
    pub jac_nn: Vec<f64>,
    /// dF_t/dG_n.
    pub jac_tn: Vec<f64>,
    /// dF_t/dG_t.
    pub jac_tt: Vec<f64>,
    /// dF_t/dG_t' (the velocity part alone, for Hill's method): regularised law only, empty otherwise.
    pub jac_tv: Vec<f64>,
    /// dF_t/domega at fixed coefficients (non-zero for the regularised law only).
    pub tangential_domega: Vec<f64>,
    /// The marched samples (Coulomb law) for diagnostics; `None` for the regularised law.
    pub periodic: Option<PeriodicFriction>,
}

impl FrictionContact {
    /// Alternating frequency-time evaluation of the Coulomb (Jenkins) law: the coordinates' harmonics
    /// `g_n`, `g_t` (2H+1 each, harmonic-major [G0, Gc1, Gs1, ...]) are synthesised at the basis'
    /// samples, the law is marched to its periodic state ([`Self::periodic`]) and the forces are
    /// projected back. The Jacobian is that of the marched law, not a finite difference: the column of
    /// dF_t/dG_t for coefficient l is the projection of the samples own_t[j] E[j, l] + reset_t[j]
    /// E[r_j, l] (E the synthesis matrix), and likewise for dF_t/dG_n.
    pub fn aft(
        &self,
        basis: &FourierBasis,
        g_n: &[f64],
        g_t: &[f64],
        initial_slip_point: f64,
    ) -> FrictionAft {
        self.aft_with(basis, g_n, g_t, initial_slip_point, true)
    }

    /// As [`Self::aft`]; without `jacobian` only the forces (the Jacobian blocks are left empty).
    ///
    /// The own-instant part of the Jacobian is a product matrix E^+ diag(own) E like any memoryless law.
    /// The reset part, sum_j A[., j] reset[j] E[r_j, l], groups the sticking samples by their reset
    /// instant r: per group one projection c_r = A (reset masked to the group) and the outer product
    /// c_r E[r, .]. A period has as many groups as stick intervals (two for plain stick-slip), so the
    /// Jacobian costs a few FFTs instead of one per coefficient.
    pub fn aft_with(
        &self,
        basis: &FourierBasis,
        g_n: &[f64],
        g_t: &[f64],
        initial_slip_point: f64,
        jacobian: bool,
    ) -> FrictionAft {
        self.aft_work(basis, g_n, g_t, initial_slip_point, jacobian, true)
    }

    /// The march of [`Self::aft_with`] on per-thread work arrays; `keep`: return the marched samples
    /// ([`FrictionAft::periodic`]; the engine does not need them and saves their copy).
    pub(crate) fn aft_work(
        &self,
        basis: &FourierBasis,
        g_n: &[f64],
        g_t: &[f64],
        initial_slip_point: f64,
        jacobian: bool,
        keep: bool,
    ) -> FrictionAft {
        MARCH_WORK.with(|w| {
            let w = &mut *w.borrow_mut();
            self.aft_in(basis, g_n, g_t, initial_slip_point, jacobian, w);
            let nco = basis.n_coef();
            FrictionAft {
                normal_force: w.normal_force.clone(),
                tangential_force: w.tangential_force.clone(),
                jac_nn: if jacobian {
                    w.jac[0].clone()
                } else {
                    Vec::new()
                },
                jac_tn: if jacobian {
                    w.jac[1].clone()
                } else {
                    Vec::new()
                },
                jac_tt: if jacobian {
                    w.jac[2].clone()
                } else {
                    Vec::new()
                },
                jac_tv: Vec::new(),
                tangential_domega: vec![0.0; nco],
                periodic: keep.then(|| w.p.clone()),
            }
        })
    }

    /// True if the marched period of the Coulomb law has samples in more than one phase (its AFT
    /// residual then has kinks where a sample changes phase).
    pub(crate) fn phases_mix(
        &self,
        basis: &FourierBasis,
        g_n: &[f64],
        g_t: &[f64],
        initial_slip_point: f64,
    ) -> bool {
        MARCH_WORK.with(|w| {
            let w = &mut *w.borrow_mut();
            w.gn.resize(basis.samples(), 0.0);
            w.gt.resize(basis.samples(), 0.0);
            basis.synthesize(g_n, &mut w.gn);
            basis.synthesize(g_t, &mut w.gt);
            self.periodic_into(&w.gn, &w.gt, initial_slip_point, &mut w.p);
            w.p.phase.iter().any(|&x| x != w.p.phase[0])
        })
    }

    fn aft_in(
        &self,
        basis: &FourierBasis,
        g_n: &[f64],
        g_t: &[f64],
        initial_slip_point: f64,
        jacobian: bool,
        w: &mut MarchWork,
    ) {
        let (nn, nco, h) = (basis.samples(), basis.n_coef(), basis.harmonics());
        w.gn.resize(nn, 0.0);
        w.gt.resize(nn, 0.0);
        basis.synthesize(g_n, &mut w.gn);
        basis.synthesize(g_t, &mut w.gt);
        self.periodic_into(&w.gn, &w.gt, initial_slip_point, &mut w.p);
        let p = &w.p;
        w.normal_force.resize(nco, 0.0);
        w.tangential_force.resize(nco, 0.0);
        let (sa, sb) = (&mut w.sa, &mut w.sb);
        basis.spectrum_pair_low(&p.normal_force, &p.tangential_force, h, sa, sb);
        basis.analyze_from_spectrum(sa, &mut w.normal_force);
        basis.analyze_from_spectrum(sb, &mut w.tangential_force);
        if !jacobian {
            return;
        }
        for jac in &mut w.jac {
            jac.resize(nco * nco, 0.0);
        }
        let [jac_nn, jac_tn, jac_tt] = &mut w.jac;
        w.own_n.clear();
        w.own_n.extend(p.tangential.iter().map(|d| d.own_normal));
        w.own_t.clear();
        w.own_t
            .extend(p.tangential.iter().map(|d| d.own_tangential));
        basis.spectrum_low(&p.dfn_dgn, 2 * h, sa);
        basis.product_matrix_low(sa, jac_nn);
        basis.spectrum_pair_low(&w.own_n, &w.own_t, 2 * h, sa, sb);
        basis.product_matrix_low(sa, jac_tn);
        basis.product_matrix_low(sb, jac_tt);
        // Sticking samples grouped by their reset instant r (group slot[r]). Within a group the reset
        // derivatives are constant, df_t/dg_t[r] = -k_t and df_t/dg_n[r] = sigma_r mu k_n, so a group needs
        // only the projection a_g of its indicator; the indicators sum to the stick indicator own_t / k_t
        // (every sticking sample has a reset once the period has one), whose projection is known from
        // jac_tt's spectrum: the last group's a_g is the difference, without an FFT of its own. (The
        // indicator arrays are reused from call to call.)
        let kt = self.tangential_stiffness;
        let mut rest = vec![0.0; nco];
        basis.analyze_from_spectrum(sb, &mut rest);
        rest.iter_mut().for_each(|x| *x /= kt);
        w.slot.clear();
        w.slot.resize(nn, usize::MAX);
        let mut groups = 0;
        for (j, d) in p.tangential.iter().enumerate() {
            let Some(r) = d.reset else { continue };
            if w.slot[r] == usize::MAX {
                w.slot[r] = groups;
                if w.groups.len() == groups {
                    w.groups.push((0, 0.0, Vec::new()));
                }
                let g = &mut w.groups[groups];
                g.0 = r;
                g.1 = d.reset_normal;
                g.2.clear();
                g.2.resize(nn, 0.0);
                groups += 1;
            }
            w.groups[w.slot[r]].2[j] = 1.0;
        }
        let mut a = vec![0.0; nco];
        let mut e = vec![0.0; nco];
        for (g, (r, reset_normal, indicator)) in w.groups[..groups].iter().enumerate() {
            if g + 1 < groups {
                basis.spectrum_low(indicator, h, sa);
                basis.analyze_from_spectrum(sa, &mut a);
                for (x, y) in rest.iter_mut().zip(&a) {
                    *x -= y;
                }
            } else {
                a.copy_from_slice(&rest);
            }
            // E[r, l]: the basis functions at tau_r
            let tau = basis.tau(*r);
            e[0] = 1.0;
            for k in 1..=h {
                let (s, c) = (k as f64 * tau).sin_cos();
                e[2 * k - 1] = c;
                e[2 * k] = s;
            }
            for row in 0..nco {
                let (an, at) = (reset_normal * a[row], -kt * a[row]);
                let (rn, rt) = (
                    &mut jac_tn[row * nco..(row + 1) * nco],
                    &mut jac_tt[row * nco..(row + 1) * nco],
                );
                for l in 0..nco {
                    rn[l] += an * e[l];
                    rt[l] += at * e[l];
                }
            }
        }
    }

    /// Alternating frequency-time evaluation of the regularised law ([`Self::regularized`]) at angular
    /// frequency `omega`; no history, so the Jacobian is the usual product matrix of the sample
    /// derivatives, with the velocity term through the derivative operator Nabla(omega).
    pub fn aft_regularized(
        &self,
        basis: &FourierBasis,
        velocity_scale: f64,
        g_n: &[f64],
        g_t: &[f64],
        omega: f64,
    ) -> FrictionAft {
        let (nn, nco) = (basis.samples(), basis.n_coef());
        let mut gn = vec![0.0; nn];
        let mut vt = vec![0.0; nn];
        let mut dgt = vec![0.0; nco];
        basis.synthesize(g_n, &mut gn);
        basis.derivative(g_t, omega, &mut dgt);
        basis.synthesize(&dgt, &mut vt);
        let (mut fns, mut fts) = (vec![0.0; nn], vec![0.0; nn]);
        let (mut dnn, mut dtn, mut dtv) = (vec![0.0; nn], vec![0.0; nn], vec![0.0; nn]);
        for j in 0..nn {
            let (f_n, f_t, a, b, c) = self.regularized(velocity_scale, gn[j], vt[j]);
            fns[j] = f_n;
            fts[j] = f_t;
            dnn[j] = a;
            dtn[j] = b;
            dtv[j] = c;
        }
        let mut normal_force = vec![0.0; nco];
        let mut tangential_force = vec![0.0; nco];
        basis.analyze(&fns, &mut normal_force);
        basis.analyze(&fts, &mut tangential_force);
        let mut jac_nn = vec![0.0; nco * nco];
        let mut jac_tn = vec![0.0; nco * nco];
        let mut jac_tv = vec![0.0; nco * nco];
        basis.product_matrix(&basis.spectrum(&dnn), &mut jac_nn);
        basis.product_matrix(&basis.spectrum(&dtn), &mut jac_tn);
        basis.product_matrix(&basis.spectrum(&dtv), &mut jac_tv);
        // dF_t/dG_t = A_v Nabla(omega); dF_t/domega = A_v Nabla(1) G_t.
        let mut jac_tt = vec![0.0; nco * nco];
        let mut tangential_domega = vec![0.0; nco];
        basis.add_velocity_terms(&jac_tv, g_t, omega, &mut jac_tt, &mut tangential_domega);
        FrictionAft {
            normal_force,
            tangential_force,
            jac_nn,
            jac_tn,
            jac_tt,
            jac_tv,
            tangential_domega,
            periodic: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn contact() -> FrictionContact {
        FrictionContact {
            normal_stiffness: 1.0e8,
            tangential_stiffness: 2.0e7,
            friction: 0.3,
            gap: 0.0,
        }
    }

    fn samples(n: usize, f: impl Fn(f64) -> f64) -> Vec<f64> {
        (0..n).map(|j| f(2.0 * PI * j as f64 / n as f64)).collect()
    }

    /// Energy dissipated per cycle, the loop integral of f_t dg_t (trapezoidal over the closed loop).
    fn dissipated(gt: &[f64], ft: &[f64]) -> f64 {
        let n = gt.len();
        (0..n)
            .map(|j| {
                let k = (j + 1) % n;
                0.5 * (ft[j] + ft[k]) * (gt[k] - gt[j])
            })
            .sum()
    }

    #[test]
    fn constant_normal_load_dissipates_the_jenkins_loop_energy() {
        // Constant normal force N and g_t = A sin(tau): the Jenkins loop dissipates
        // 4 mu N (A - mu N / k_t) per cycle for A > mu N / k_t (Krack & Gross 2019, ch. 2).
        let c = contact();
        let n = 20_000;
        let penetration = 1.0e-4;
        let normal = c.normal_stiffness * penetration;
        let slip_amp = c.friction * normal / c.tangential_stiffness;
        for amplitude in [1.5 * slip_amp, 4.0 * slip_amp, 20.0 * slip_amp] {
            let gn = vec![penetration; n];
            let gt = samples(n, |t| amplitude * t.sin());
            let p = c.periodic(&gn, &gt, 0.0);
            assert!(p.periods <= 3, "periods {}", p.periods);
            let w = dissipated(&gt, &p.tangential_force);
            let exact = 4.0 * c.friction * normal * (amplitude - slip_amp);
            assert!(
                (w - exact).abs() <= 2e-4 * exact,
                "A = {amplitude}: {w} vs {exact}"
            );
            let peak = p
                .tangential_force
                .iter()
                .fold(0.0_f64, |m, f| m.max(f.abs()));
            assert!((peak - c.friction * normal).abs() <= 1e-9 * normal);
        }
    }

    #[test]
    fn small_amplitude_sticks_and_keeps_the_given_slip_point() {
        let c = contact();
        let n = 64;
        let gn = vec![1e-4; n];
        let amplitude = 0.5 * c.friction * c.normal_stiffness * 1e-4 / c.tangential_stiffness;
        let gt = samples(n, |t| amplitude * t.cos());
        let p = c.periodic(&gn, &gt, 0.25 * amplitude);
        assert!(p.sticks_throughout);
        for j in 0..n {
            let expect = c.tangential_stiffness * (gt[j] - 0.25 * amplitude);
            assert!((p.tangential_force[j] - expect).abs() <= 1e-9 * expect.abs().max(1.0));
        }
    }

    #[test]
    fn separation_zeroes_the_tangential_force_and_recontact_starts_from_zero() {
        let c = contact();
        let n = 400;
        // The normal gap opens over part of the period while the tangential motion goes on.
        let gn = samples(n, |t| 1e-4 * (0.3 + t.cos()));
        let gt = samples(n, |t| 2e-4 * t.sin());
        let p = c.periodic(&gn, &gt, 0.0);
        let mut saw_open = false;
        for j in 0..n {
            if gn[j] <= 0.0 {
                saw_open = true;
                assert_eq!(p.phase[j], FrictionPhase::Open);
                assert_eq!(p.tangential_force[j], 0.0);
                assert_eq!(p.slip_point[j], gt[j]);
            }
            let prev = (j + n - 1) % n;
            if p.phase[prev] == FrictionPhase::Open && p.phase[j] != FrictionPhase::Open {
                // The first closed sample loads from the last open position: k_t (g_t[j] - g_t[j-1]) or
                // the (small) limit, whichever is smaller.
                let expect = c.tangential_stiffness * (gt[j] - gt[prev]);
                let limit = c.friction * p.normal_force[j];
                assert!((p.tangential_force[j].abs() - expect.abs().min(limit)).abs() <= 1e-6);
            }
            assert!(p.tangential_force[j].abs() <= c.friction * p.normal_force[j] * (1.0 + 1e-12));
        }
        assert!(saw_open);
    }

    #[test]
    fn the_march_does_not_depend_on_the_initial_slip_point_once_it_slips() {
        let c = contact();
        let n = 256;
        let gn = samples(n, |t| 1e-4 * (1.0 + 0.5 * (t + 0.4).cos()));
        let gt = samples(n, |t| 5e-6 + 4e-4 * t.sin() + 1e-4 * (2.0 * t).cos());
        let a = c.periodic(&gn, &gt, 0.0);
        let b = c.periodic(&gn, &gt, 3e-5);
        assert!(!a.sticks_throughout);
        for j in 0..n {
            assert!((a.tangential_force[j] - b.tangential_force[j]).abs() <= 1e-9);
        }
        // The marched period is the fixed point of stepping sample by sample (the time integrator's law).
        let mut s = a.slip_point[n - 1];
        for j in 0..n {
            let st = c.step(s, gn[j], gt[j]);
            assert_eq!(st.tangential_force, a.tangential_force[j]);
            s = st.slip_point;
        }
    }

    #[test]
    fn linearisation_matches_finite_differences_of_the_march() {
        // Central differences of the whole march (a perturbed sample changes every later force through the
        // slip point); the perturbation is small enough that no sample changes phase.
        let c = contact();
        let n = 96;
        let gn = samples(n, |t| 1e-4 * (0.4 + (t + 0.3).cos()));
        let gt = samples(n, |t| 6e-6 * t.sin() + 2e-6 * (3.0 * t).cos());
        let p = c.periodic(&gn, &gt, 0.0);
        assert!(p.phase.contains(&FrictionPhase::Open));
        assert!(p.phase.contains(&FrictionPhase::Stick));
        assert!(p
            .phase
            .iter()
            .any(|x| matches!(x, FrictionPhase::SlipPositive | FrictionPhase::SlipNegative)));
        let h = 1e-12;
        let mut checked = 0;
        for i in 0..n {
            for normal in [true, false] {
                let (mut plus_n, mut plus_t) = (gn.clone(), gt.clone());
                let (mut minus_n, mut minus_t) = (gn.clone(), gt.clone());
                if normal {
                    plus_n[i] += h;
                    minus_n[i] -= h;
                } else {
                    plus_t[i] += h;
                    minus_t[i] -= h;
                }
                let fp = c.periodic(&plus_n, &plus_t, 0.0);
                let fm = c.periodic(&minus_n, &minus_t, 0.0);
                if fp.phase != p.phase || fm.phase != p.phase {
                    continue;
                }
                checked += 1;
                for j in 0..n {
                    let fd = (fp.tangential_force[j] - fm.tangential_force[j]) / (2.0 * h);
                    let d = &p.tangential[j];
                    let mut exact = 0.0;
                    if i == j {
                        exact += if normal {
                            d.own_normal
                        } else {
                            d.own_tangential
                        };
                    }
                    if d.reset == Some(i) {
                        exact += if normal {
                            d.reset_normal
                        } else {
                            d.reset_tangential
                        };
                    }
                    let scale = c.tangential_stiffness;
                    assert!(
                        (fd - exact).abs() <= 1e-4 * scale,
                        "df_t[{j}]/dg_{}[{i}]: fd {fd}, exact {exact}",
                        if normal { "n" } else { "t" }
                    );
                }
            }
        }
        assert!(
            checked >= 2 * n - 4,
            "only {checked} perturbations kept every phase"
        );
    }

    #[test]
    fn regularised_law_tends_to_coulomb() {
        let c = contact();
        let (f_n, f_t, _, _, dv) = c.regularized(1e-3, 1e-4, 0.5);
        assert!((f_t - c.friction * f_n).abs() <= 1e-9 * f_n);
        assert!(dv >= 0.0);
        assert_eq!(c.regularized(1e-3, -1e-4, 0.5).1, 0.0);
    }

    #[test]
    fn bad_parameters_name_the_field() {
        let mut c = contact();
        c.friction = -0.1;
        let e = c.validate("elements[3]").unwrap_err().to_string();
        assert!(e.contains("elements[3].friction"), "{e}");
        c = contact();
        c.tangential_stiffness = 0.0;
        let e = c.validate("elements[0]").unwrap_err().to_string();
        assert!(e.contains("tangential_stiffness"), "{e}");
    }

    #[test]
    fn first_harmonic_is_the_jenkins_describing_function() {
        // Constant normal load, g_t = A cos(tau): the cosine coefficient of f_t is k_t A (beta - sin 2beta / 2)
        // / pi with cos beta = 1 - 2 x_s / A, x_s = mu N / k_t (Griffin 1980; Krack & Gross 2019, ch. 2),
        // and the sine coefficient follows from the dissipated energy, b_1 = 4 mu N (1 - x_s / A) / pi.
        let c = contact();
        let basis = FourierBasis::new(5, 4096).unwrap();
        let penetration = 1.0e-4;
        let normal = c.normal_stiffness * penetration;
        let xs = c.friction * normal / c.tangential_stiffness;
        for ratio in [1.3, 3.0, 10.0] {
            let a = ratio * xs;
            let mut gn = vec![0.0; 11];
            let mut gt = vec![0.0; 11];
            gn[0] = penetration;
            gt[1] = a;
            let r = c.aft(&basis, &gn, &gt, 0.0);
            let beta = (1.0 - 2.0 * xs / a).acos();
            let a1 = c.tangential_stiffness * a * (beta - (2.0 * beta).sin() / 2.0) / PI;
            let b1 = 4.0 * c.friction * normal * (1.0 - xs / a) / PI;
            let scale = c.friction * normal;
            assert!(
                (r.tangential_force[1] - a1).abs() <= 2e-3 * scale,
                "{ratio}: {} vs {a1}",
                r.tangential_force[1]
            );
            assert!(
                (r.tangential_force[2].abs() - b1).abs() <= 2e-3 * scale,
                "{ratio}: {} vs {b1}",
                r.tangential_force[2]
            );
            assert!((r.normal_force[0] - normal).abs() <= 1e-9 * normal);
        }
    }

    #[test]
    fn aft_jacobian_matches_finite_differences() {
        let c = contact();
        let basis = FourierBasis::new(3, 256).unwrap();
        let nco = basis.n_coef();
        let gn = vec![4e-5, 1e-4, 3e-5, 0.0, 2e-5, 1e-5, 0.0];
        let gt = vec![1e-5, 2e-4, -1e-4, 3e-5, 0.0, 0.0, 2e-5];
        let r = c.aft(&basis, &gn, &gt, 0.0);
        let p = r.periodic.as_ref().unwrap();
        assert!(p.phase.contains(&FrictionPhase::Open) && !p.sticks_throughout);
        let h = 1e-11;
        let mut worst = 0.0_f64;
        let mut checked = 0;
        for l in 0..nco {
            for normal in [true, false] {
                let shift = |sign: f64| {
                    let (mut a, mut b) = (gn.clone(), gt.clone());
                    if normal {
                        a[l] += sign * h;
                    } else {
                        b[l] += sign * h;
                    }
                    c.aft(&basis, &a, &b, 0.0)
                };
                let (fp, fm) = (shift(1.0), shift(-1.0));
                if fp.periodic.as_ref().unwrap().phase != p.phase
                    || fm.periodic.as_ref().unwrap().phase != p.phase
                {
                    continue;
                }
                checked += 1;
                for k in 0..nco {
                    let fd = (fp.tangential_force[k] - fm.tangential_force[k]) / (2.0 * h);
                    let exact = if normal {
                        r.jac_tn[k * nco + l]
                    } else {
                        r.jac_tt[k * nco + l]
                    };
                    worst = worst.max((fd - exact).abs() / c.tangential_stiffness);
                    let fdn = (fp.normal_force[k] - fm.normal_force[k]) / (2.0 * h);
                    let exact_n = if normal { r.jac_nn[k * nco + l] } else { 0.0 };
                    worst = worst.max((fdn - exact_n).abs() / c.normal_stiffness);
                }
            }
        }
        assert_eq!(checked, 2 * nco, "a perturbation changed a phase");
        assert!(
            worst <= 1e-4,
            "largest Jacobian error {worst:e} of the stiffness"
        );
    }

    #[test]
    fn regularised_aft_jacobian_matches_finite_differences() {
        let c = contact();
        let basis = FourierBasis::new(3, 128).unwrap();
        let nco = basis.n_coef();
        let (vs, omega) = (2e-4, 0.7);
        let gn = vec![4e-5, 1e-4, 3e-5, 0.0, 2e-5, 1e-5, 0.0];
        let gt = vec![1e-5, 2e-4, -1e-4, 3e-5, 0.0, 0.0, 2e-5];
        let r = c.aft_regularized(&basis, vs, &gn, &gt, omega);
        let mut worst = 0.0_f64;
        let h = 1e-11;
        for l in 0..nco {
            let mut plus = gt.clone();
            let mut minus = gt.clone();
            plus[l] += h;
            minus[l] -= h;
            let fp = c.aft_regularized(&basis, vs, &gn, &plus, omega);
            let fm = c.aft_regularized(&basis, vs, &gn, &minus, omega);
            for k in 0..nco {
                let fd = (fp.tangential_force[k] - fm.tangential_force[k]) / (2.0 * h);
                worst = worst.max(
                    (fd - r.jac_tt[k * nco + l]).abs()
                        / (c.friction * c.normal_stiffness * 1e-4 / vs),
                );
            }
        }
        let (wp, wm) = (omega * (1.0 + 1e-7), omega * (1.0 - 1e-7));
        let fp = c.aft_regularized(&basis, vs, &gn, &gt, wp);
        let fm = c.aft_regularized(&basis, vs, &gn, &gt, wm);
        for k in 0..nco {
            let fd = (fp.tangential_force[k] - fm.tangential_force[k]) / (wp - wm);
            let scale = r
                .tangential_domega
                .iter()
                .fold(1.0_f64, |m, v| m.max(v.abs()));
            assert!((fd - r.tangential_domega[k]).abs() <= 1e-5 * scale);
        }
        assert!(worst <= 1e-5, "{worst:e}");
    }
}
