//! One sea state: the static state with contact, the periodic response by harmonic balance, and the
//! summaries a naval architect reads (saddle forces over a period, detachment, cargo and hull moments).

use crate::model::{Contact, CoupledModel, ModelSystem};
use num_complex::Complex64 as C64;
use shipcargo_beam::Dof;
use shipcargo_hbm::linear::LinearSolver;
use shipcargo_hbm::reduced::{ReducedModel, ReductionSettings};
use shipcargo_hbm::LinearPart;
use shipcargo_hbm::{Excitation, HbmProblem, HbmSettings, NewtonReport};
use shipcargo_vessel::hull::pitch_from_theta;
use shipcargo_vessel::Vessel;
use shipcargo_vessel::VesselError;
use std::sync::Arc;

type Result<T> = std::result::Result<T, VesselError>;

/// Force and opening of one contact over a period.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactResult {
    pub name: String,
    /// Per item of a `count` (N): saddles compression positive, lashings tension positive.
    pub force_max: f64,
    pub force_min: f64,
    pub force_mean: f64,
    /// Fourier coefficients of the force, k = 0..H (force_sin[0] = 0).
    pub force_cos: Vec<f64>,
    pub force_sin: Vec<f64>,
    /// Opening (m, positive open, zero at first contact): cargo minus deck plus the clearance.
    pub gap_max: f64,
    pub gap_min: f64,
    pub gap_cos: Vec<f64>,
    pub gap_sin: Vec<f64>,
    /// Share of the period with zero contact force (tension in the linear variant).
    pub open_fraction: f64,
}

/// Bending of one beam over a period (per item of a `count` for cargo).
#[derive(Debug, Clone, PartialEq)]
pub struct BeamResult {
    pub name: String,
    /// Largest |M| over the period and the beam (N m) and where it occurs (m on the beam).
    pub max_abs_moment: f64,
    pub max_abs_moment_at: f64,
    /// M c / I at that moment (Pa); None when the section has no fibre distance.
    pub max_bending_stress: Option<f64>,
    /// Largest deflection relative to the chord through the beam's ends (m).
    pub max_deflection: f64,
}

/// The response at one sea state.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    pub omega: f64,
    pub amplitude: f64,
    pub harmonics: usize,
    pub linear: bool,
    /// Static saddle forces per item (N, compression positive).
    pub static_saddles: Vec<(String, f64)>,
    pub saddles: Vec<ContactResult>,
    pub lashings: Vec<ContactResult>,
    /// Heave (m) and pitch (rad, bow down) at the database reference point, per harmonic k = 0..H (empty
    /// without a vessel).
    pub heave_cos: Vec<f64>,
    pub heave_sin: Vec<f64>,
    pub pitch_cos: Vec<f64>,
    pub pitch_sin: Vec<f64>,
    /// One-way (bases moved by the hull or by the deck motion) or two-way.
    pub one_way: bool,
    pub cargo: Vec<BeamResult>,
    /// Bending of the hull (None in one-way mode without a vessel); `max_abs_moment_at` in database axes.
    pub hull: Option<BeamResult>,
    /// Hill stability of the periodic solution (reduced basis, shift-invert; hbm docs), None when not
    /// computed (linear variant, or not asked for).
    pub stable: Option<bool>,
    /// The Floquet exponent with the largest real part (Re, Im), 1/s, when computed.
    pub critical_exponent: Option<(f64, f64)>,
    /// Newton report of the periodic solve (None for the linear variant, solved directly).
    pub newton: Option<NewtonReport>,
    /// All DOF coefficients, harmonic-major [Q0; Qc1; Qs1; ...] over n DOFs.
    pub coefficients: Vec<f64>,
}

/// Samples per period for extremes and open fractions.
fn fine_samples(h: usize) -> usize {
    (32 * (2 * h + 1)).max(256)
}

/// (cos, sin) coefficients k = 0..H of DOF `dof` in harmonic-major coefficients over `n` DOFs.
fn dof_series(coef: &[f64], n: usize, h: usize, dof: usize) -> (Vec<f64>, Vec<f64>) {
    let mut c = vec![coef[dof]];
    let mut s = vec![0.0];
    for k in 1..=h {
        c.push(coef[(2 * k - 1) * n + dof]);
        s.push(coef[(2 * k) * n + dof]);
    }
    (c, s)
}

/// Rows [1, cos tau, sin tau, ..., cos H tau, sin H tau] at tau_j = 2 pi j / ns, j = 0..ns (flat, ns x (2H+1)):
/// sampling a series is then one dot product per sample.
fn basis_table(h: usize, ns: usize) -> Vec<f64> {
    let mut t = Vec::with_capacity(ns * (2 * h + 1));
    for j in 0..ns {
        let tau = std::f64::consts::TAU * j as f64 / ns as f64;
        t.push(1.0);
        for k in 1..=h {
            let (sn, cs) = (k as f64 * tau).sin_cos();
            t.push(cs);
            t.push(sn);
        }
    }
    t
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn synthesize(c: &[f64], s: &[f64], tau: f64) -> f64 {
    c[0] + (1..c.len())
        .map(|k| c[k] * (k as f64 * tau).cos() + s[k] * (k as f64 * tau).sin())
        .sum::<f64>()
}

/// Fourier coefficients k = 0..H of samples on [0, 2 pi).
fn analyze(v: &[f64], h: usize) -> (Vec<f64>, Vec<f64>) {
    let n = v.len() as f64;
    let mut c = vec![v.iter().sum::<f64>() / n];
    let mut s = vec![0.0];
    for k in 1..=h {
        let (mut a, mut b) = (0.0, 0.0);
        for (j, x) in v.iter().enumerate() {
            let t = k as f64 * std::f64::consts::TAU * j as f64 / n;
            a += x * t.cos();
            b += x * t.sin();
        }
        c.push(2.0 * a / n);
        s.push(2.0 * b / n);
    }
    (c, s)
}

fn contact_result(ct: &Contact, coef: &[f64], n: usize, h: usize, linear: bool) -> ContactResult {
    let (cc, cs) = dof_series(coef, n, h, ct.cargo_w);
    let (hc, hs) = dof_series(coef, n, h, ct.hull_w);
    let ns = fine_samples(h);
    let items = ct.count as f64;
    let mut force = Vec::with_capacity(ns);
    let mut opening = Vec::with_capacity(ns);
    for j in 0..ns {
        let tau = std::f64::consts::TAU * j as f64 / ns as f64;
        let g = ct.coordinate(synthesize(&cc, &cs, tau), synthesize(&hc, &hs, tau));
        force.push(ct.force(g, linear) / items);
        // saddles: contact once g reaches the clearance; the opening is gap - g
        opening.push(ct.gap - g);
    }
    // Open: the contact part is unloaded (nonlinear) or in tension (linear variant), i.e. u = g - gap < 0.
    let open = opening.iter().filter(|&&o| o > 0.0).count();
    let (force_cos, force_sin) = analyze(&force, h);
    let (gap_cos, gap_sin) = analyze(&opening, h);
    let max = |v: &[f64]| v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let min = |v: &[f64]| v.iter().cloned().fold(f64::INFINITY, f64::min);
    ContactResult {
        name: ct.name.clone(),
        force_max: max(&force),
        force_min: min(&force),
        force_mean: force_cos[0],
        force_cos,
        force_sin,
        gap_max: max(&opening),
        gap_min: min(&opening),
        gap_cos,
        gap_sin,
        open_fraction: open as f64 / ns as f64,
    }
}

/// Bending of beam number `beam` from the DOF coefficients: element-end moments from the element stiffness
/// (sagging positive) per harmonic, sampled over the period; `items` divides forces and moments.
fn beam_result(
    asm: &shipcargo_beam::Assembly,
    beam: usize,
    coef: &[f64],
    n: usize,
    h: usize,
    items: f64,
) -> BeamResult {
    let elems: Vec<&shipcargo_beam::Element> =
        asm.elements.iter().filter(|e| e.beam == beam).collect();
    let nb = 2 * h + 1;
    // moment coefficients at every node (left element's right end; node 0 from the first element)
    let mut nodes_x = vec![elems[0].x[0]];
    let mut mc: Vec<Vec<f64>> = Vec::new();
    let mut fibre: Vec<Option<f64>> = Vec::new();
    let end = |e: &shipcargo_beam::Element, b: usize, row: usize| -> f64 {
        (0..6)
            .map(|c| e.stiffness[(row, c)] * coef[b * n + e.dofs[c]])
            .sum::<f64>()
    };
    mc.push((0..nb).map(|b| -end(elems[0], b, 2)).collect());
    let sec = |e: &shipcargo_beam::Element| {
        e.properties
            .section
            .fibre
            .map(|c| c / e.properties.section.inertia)
    };
    fibre.push(sec(elems[0]));
    for e in &elems {
        nodes_x.push(e.x[1]);
        mc.push((0..nb).map(|b| end(e, b, 5)).collect());
        fibre.push(sec(e));
    }
    // deflection relative to the chord through the end nodes
    let bd = &asm.dofs.beams[beam];
    let wdof: Vec<usize> = (0..bd.x.len())
        .map(|i| asm.dofs.index(beam, i, Dof::W))
        .collect();
    let ns = fine_samples(h);
    let table = basis_table(h, ns);
    let wc: Vec<Vec<f64>> = wdof
        .iter()
        .map(|&d| (0..nb).map(|b| coef[b * n + d]).collect())
        .collect();
    let (mut best, mut at, mut stress, mut defl) = (0.0f64, 0.0, None, 0.0f64);
    let (x0, x1) = (bd.x[0], bd.x[bd.x.len() - 1]);
    let mut w = vec![0.0; wc.len()];
    for row in table.chunks_exact(nb) {
        for (i, m) in mc.iter().enumerate() {
            let v = dot(m, row) / items;
            if v.abs() > best {
                best = v.abs();
                at = nodes_x[i];
                // the section of a `count` beam is count times one item's, so M c / I of the lumped beam
                // (v items / I) is one item's stress
                stress = fibre[i].map(|cf| v.abs() * cf * items);
            }
        }
        for (wi, c) in w.iter_mut().zip(&wc) {
            *wi = dot(c, row);
        }
        let (w0, w1) = (w[0], w[w.len() - 1]);
        for (x, wi) in bd.x.iter().zip(&w) {
            let chord = w0 + (w1 - w0) * (x - x0) / (x1 - x0);
            defl = defl.max((wi - chord).abs());
        }
    }
    BeamResult {
        name: bd.name.clone(),
        max_abs_moment: best,
        max_abs_moment_at: at,
        max_bending_stress: stress,
        max_deflection: defl,
    }
}

impl CoupledModel {
    fn settings(&self) -> HbmSettings {
        let a = &self.tables.analysis;
        let mut s = HbmSettings::new(a.harmonics.max(1));
        if let Some(n) = a.samples {
            s.samples = n;
        }
        if let Some(t) = a.tolerance {
            s.newton.tolerance = t;
        }
        if let Some(m) = a.max_iterations {
            s.newton.max_iterations = m;
        }
        s
    }

    /// The linear system, loads and imposed motions at wave frequency `omega` for a wave of `amplitude` m.
    fn system(&self, omega: f64, amplitude: f64) -> Result<System> {
        match &self.system {
            ModelSystem::TwoWay(v) => {
                let load = v.wave_load(omega)?;
                // the fixed DOFs (surge) do not move
                let m = vec![C64::new(0.0, 0.0); v.fixed.len()];
                Ok(System {
                    linear: Arc::new(v.linear.clone()),
                    imposed: v.fixed.clone(),
                    f0: self.static_load.iter().map(|&f| C64::new(f, 0.0)).collect(),
                    f1: load.nodal.iter().map(|f| f * amplitude).collect(),
                    q0: m.clone(),
                    q1: m,
                    hull: None,
                })
            }
            ModelSystem::OneWay(o) => {
                let ([q0, q1], hull) = o.base_motion(omega)?;
                let n = o.n();
                Ok(System {
                    linear: Arc::new(o.linear.clone()),
                    imposed: o.imposed.clone(),
                    f0: self.static_load.iter().map(|&f| C64::new(f, 0.0)).collect(),
                    f1: vec![C64::new(0.0, 0.0); n],
                    q0,
                    q1: q1.iter().map(|q| q * amplitude).collect(),
                    hull: hull.map(|(sw, q1)| (sw, q1.iter().map(|q| q * amplitude).collect())),
                })
            }
        }
    }

    /// The harmonic balance problem at wave frequency `omega` for a wave of `amplitude` metres.
    pub fn problem(&self, omega: f64, amplitude: f64) -> Result<HbmProblem> {
        let sys = self.system(omega, amplitude)?;
        self.problem_of(&sys)
    }

    fn problem_of(&self, sys: &System) -> Result<HbmProblem> {
        let excitation = Excitation {
            force: vec![(0, sys.f0.clone()), (1, sys.f1.clone())],
            imposed_dofs: sys.imposed.clone(),
            imposed: vec![(0, sys.q0.clone()), (1, sys.q1.clone())],
        };
        HbmProblem::new(
            sys.linear.clone(),
            self.elements.clone(),
            &excitation,
            self.settings(),
        )
        .map_err(|e| VesselError::input("analysis", e.to_string()))
    }

    /// The response at one sea state (`omega` rad/s, wave `amplitude` m). The static state (gravity,
    /// buoyancy, pretension, clearances, contact) is solved first and starts the periodic solve.
    pub fn run(&self, omega: f64, amplitude: f64) -> Result<RunResult> {
        self.run_with(omega, amplitude, false)
    }

    /// As [`Self::run`], with Hill stability of the nonlinear solution when `stability` is set.
    pub fn run_with(&self, omega: f64, amplitude: f64, stability: bool) -> Result<RunResult> {
        if !(omega.is_finite() && omega > 0.0) {
            return Err(VesselError::input(
                "waves.omega",
                format!("{omega} must be > 0"),
            ));
        }
        if !(amplitude.is_finite() && amplitude >= 0.0) {
            return Err(VesselError::input(
                "waves.amplitude",
                format!("{amplitude} must be >= 0"),
            ));
        }
        let h = self.settings().harmonics;
        let sys = self.system(omega, amplitude)?;
        let n = sys.linear.n_dof();
        let linear = self.elements.is_empty();
        let mut verdict = None;
        let (coef, stat, newton) = if linear {
            // No contact corrections: Z_0 q_0 = f_0 and Z_1 q_1 = f_1 directly.
            let solver = LinearSolver::new(sys.linear.as_ref(), &sys.imposed)
                .map_err(|e| VesselError::solve("linear part", e))?;
            let solve = |k: usize, f: &[C64], qo: &[C64]| {
                solver
                    .solve_harmonic(sys.linear.as_ref(), k, omega, f, qo)
                    .map_err(|e| VesselError::solve(format!("linear part at {omega} rad/s"), e))
            };
            let q0 = solve(0, &sys.f0, &sys.q0)?;
            let q1 = solve(1, &sys.f1, &sys.q1)?;
            let mut coef = vec![0.0; n * (2 * h + 1)];
            for i in 0..n {
                coef[i] = q0[i].re;
                coef[n + i] = q1[i].re;
                coef[2 * n + i] = -q1[i].im;
            }
            let stat = coef[..n].to_vec();
            (coef, stat, None)
        } else {
            let p = self.problem_of(&sys)?;
            let err = |e: shipcargo_hbm::HbmError| match e {
                shipcargo_hbm::HbmError::Input { .. } => {
                    VesselError::input("analysis", e.to_string())
                }
                other => VesselError::solve(format!("harmonic balance at {omega} rad/s"), other),
            };
            // One set of frequency data (factorisations, receptances) serves the static and the periodic
            // solve; the engine's amplitude homotopy is the fallback when Newton from the static state fails.
            let mut fd = p.frequency_data(omega).map_err(err)?;
            let st = match p.solve_with(&mut fd, 0.0, None) {
                Ok(s) => s,
                Err(_) => p.solve(omega, 0.0, None).map_err(err)?,
            };
            let stat = st.coefficients[..n].to_vec();
            let sol = match p.solve_with(&mut fd, 1.0, Some(&st.unknowns)) {
                Ok(s) => s,
                Err(_) => p.solve(omega, 1.0, None).map_err(err)?,
            };
            if stability {
                let red = ReducedModel::new(&p, omega, omega, &ReductionSettings::default())
                    .map_err(|e| VesselError::solve("stability basis", e))?;
                let st = red
                    .stability(&p, omega, &sol.unknowns, 1.0)
                    .map_err(|e| VesselError::solve(format!("stability at {omega} rad/s"), e))?;
                // No exponent found means no verdict (never a silent "stable").
                if !st.exponents.is_empty() && st.critical.0.is_finite() {
                    verdict = Some((st.stable, st.critical));
                }
            }
            (sol.coefficients, stat, Some(sol.newton))
        };
        let static_saddles = self
            .saddles
            .iter()
            .map(|c| {
                let g = c.coordinate(stat[c.cargo_w], stat[c.hull_w]);
                (c.name.clone(), c.force(g, linear) / c.count as f64)
            })
            .collect();
        // The hull: the coupled system's own DOFs (two-way) or the hull that moved the bases (one-way).
        let hull_coef: Option<(&Vessel, Vec<f64>)> = match (&self.system, &sys.hull) {
            (ModelSystem::TwoWay(v), _) => Some((v.as_ref(), coef.clone())),
            (ModelSystem::OneWay(o), Some((sw, q1))) => {
                let v = o
                    .vessel
                    .as_ref()
                    .expect("hull motion comes from the vessel");
                let nv = sw.len();
                let mut c = vec![0.0; nv * (2 * h + 1)];
                for i in 0..nv {
                    c[i] = sw[i];
                    c[nv + i] = q1[i].re;
                    c[2 * nv + i] = -q1[i].im;
                }
                Some((v, c))
            }
            _ => None,
        };
        let (mut heave_cos, mut heave_sin, mut pitch_cos, mut pitch_sin, mut hull) =
            (vec![], vec![], vec![], vec![], None);
        if let Some((v, hc)) = &hull_coef {
            let nv = v.assembly.dofs.len();
            let node = v
                .assembly
                .dofs
                .node_at(v.hull, v.settings.origin)
                .expect("reference node");
            let w_ref = v.assembly.dofs.index(v.hull, node, Dof::W);
            let t_ref = v.assembly.dofs.index(v.hull, node, Dof::Theta);
            (heave_cos, heave_sin) = dof_series(hc, nv, h, w_ref);
            let (tc, ts) = dof_series(hc, nv, h, t_ref);
            pitch_cos = tc.into_iter().map(pitch_from_theta).collect();
            pitch_sin = ts.into_iter().map(pitch_from_theta).collect();
            let mut b = beam_result(&v.assembly, v.hull, hc, nv, h, 1.0);
            b.max_abs_moment_at -= v.settings.origin;
            hull = Some(b);
        }
        let cargo_asm = self.cargo_assembly();
        Ok(RunResult {
            omega,
            amplitude,
            harmonics: h,
            linear,
            one_way: matches!(self.system, ModelSystem::OneWay(_)),
            static_saddles,
            saddles: self
                .saddles
                .iter()
                .map(|c| contact_result(c, &coef, n, h, linear))
                .collect(),
            lashings: self
                .lashings
                .iter()
                .map(|c| contact_result(c, &coef, n, h, linear))
                .collect(),
            heave_cos,
            heave_sin,
            pitch_cos,
            pitch_sin,
            cargo: self
                .cargo
                .iter()
                .map(|c| {
                    let b = cargo_asm.dofs.beam_index(&c.beam).expect("cargo beam");
                    beam_result(cargo_asm, b, &coef, n, h, c.count as f64)
                })
                .collect(),
            hull,
            stable: verdict.map(|v| v.0),
            critical_exponent: verdict.map(|v| v.1),
            newton,
            coefficients: coef,
        })
    }
}

/// A linear part with its loads and imposed motions at one sea state.
struct System {
    linear: Arc<dyn LinearPart>,
    imposed: Vec<usize>,
    f0: Vec<C64>,
    f1: Vec<C64>,
    /// Imposed motion per harmonic 0 and 1, over `imposed`.
    q0: Vec<C64>,
    q1: Vec<C64>,
    /// One-way with a vessel: its still-water displacement and wave response (times the amplitude).
    hull: Option<(Vec<f64>, Vec<C64>)>,
}
