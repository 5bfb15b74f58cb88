//! One sea state: the static state with contact, the periodic response by harmonic balance, and the
//! summaries a naval architect reads (saddle forces over a period, detachment, cargo and hull moments).

use crate::assembly::{Contact, CoupledModel, ModelSystem};
use faer::Mat;
use num_complex::Complex64 as C64;
use shipcargo_beam::Dof;
use shipcargo_hbm::friction::FrictionPhase;
use shipcargo_hbm::linear::LinearSolver;
use shipcargo_hbm::reduced::{ReducedModel, ReductionSettings};
use shipcargo_hbm::LinearPart;
use shipcargo_hbm::{
    Excitation, ExcitationSource, HbmError, HbmProblem, HbmSettings, NewtonReport,
};
use shipcargo_hbm::{FrictionElement, FrictionLaw, Harmonics};
use shipcargo_vessel::hull::pitch_from_theta;
use shipcargo_vessel::Vessel;
use shipcargo_vessel::VesselError;
use std::sync::Arc;

type Result<T> = std::result::Result<T, VesselError>;

/// Force and opening of one contact over a period.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactResult {
    pub name: String,
    /// Per item of a `count` (N): saddles compression positive, lashings tension positive. The total of
    /// the contact spring and its dashpot (zero while open) and the parallel spring.
    pub force_max: f64,
    pub force_min: f64,
    pub force_mean: f64,
    /// Fourier coefficients of the force, k = 0..H (force_sin[0] = 0).
    pub force_cos: Vec<f64>,
    pub force_sin: Vec<f64>,
    /// The dashpot's share of the force (N per item, c g' while closed, zero while open): largest and
    /// smallest over the period (zero without `damping`).
    pub damping_force_max: f64,
    pub damping_force_min: f64,
    /// Opening (m, positive open, zero at first contact): cargo minus deck plus the clearance.
    pub gap_max: f64,
    pub gap_min: f64,
    pub gap_cos: Vec<f64>,
    pub gap_sin: Vec<f64>,
    /// Share of the period with zero contact force (tension in the linear variant).
    pub open_fraction: f64,
    /// Deflection of a saddle with its own node (m, compression of its support positive: deck minus
    /// saddle node): largest, smallest and harmonics; None / empty for saddles without a node and lashings.
    pub deflection_max: Option<f64>,
    pub deflection_min: Option<f64>,
    pub deflection_cos: Vec<f64>,
    pub deflection_sin: Vec<f64>,
    /// The friction of a saddle with `friction` (None: frictionless, or the linear variant).
    pub friction: Option<FrictionResult>,
}

/// The friction at a saddle over a period (docs/coupled.md, "Friction"), per item of a `count`.
#[derive(Debug, Clone, PartialEq)]
pub struct FrictionResult {
    /// Friction force on the cargo (N, +x forward): largest, smallest and harmonics k = 0..H.
    pub force_max: f64,
    pub force_min: f64,
    pub force_cos: Vec<f64>,
    pub force_sin: Vec<f64>,
    /// Shares of the period sticking and slipping (the rest is open).
    pub stick_fraction: f64,
    pub slip_fraction: f64,
    /// Total travel of the slider over a period (m).
    pub slip_per_cycle: f64,
    /// Energy the friction dissipates over a period (J).
    pub dissipation_per_cycle: f64,
    /// The cargo's axial displacement relative to the deck at the contact points (m, +x forward): largest,
    /// smallest and harmonics.
    pub axial_displacement_max: f64,
    pub axial_displacement_min: f64,
    pub axial_displacement_cos: Vec<f64>,
    pub axial_displacement_sin: Vec<f64>,
    /// The samples of a period (t_j = j T / ns): friction force on the cargo (N) and relative axial
    /// displacement (m), for time series and the hysteresis loop.
    pub force_samples: Vec<f64>,
    pub displacement_samples: Vec<f64>,
    /// The slip point (m, the slider's position on the delta axis; the regularised law: delta while in
    /// contact) at every sample.
    pub slip_samples: Vec<f64>,
    /// The state at every sample: "open", "stick" or "slip".
    pub state_samples: Vec<&'static str>,
}

/// The friction summary of friction contact `el` of a saddle of `items` items from the DOF coefficients
/// (`n` DOFs, harmonic-major), marched on the summary's samples (`table`).
#[allow(clippy::too_many_arguments)]
fn friction_result(
    el: &FrictionElement,
    items: f64,
    coef: &[f64],
    n: usize,
    h: usize,
    omega: f64,
    table: &[f64],
) -> FrictionResult {
    let nb = Harmonics::new(h).n_coef();
    let coordinate = |w: &[f64]| {
        let terms = w.iter().copied().enumerate().filter(|&(_, c)| c != 0.0);
        coordinate_harmonics(terms, coef, n, nb)
    };
    let (gn_h, gt_h) = (coordinate(&el.normal), coordinate(&el.tangent));
    let vt_h = rate(&gt_h, omega);
    let sample =
        |c: &[f64]| -> Vec<f64> { table.chunks_exact(nb).map(|row| dot(c, row)).collect() };
    let (gn, gt, vt) = (sample(&gn_h), sample(&gt_h), sample(&vt_h));
    let ns = gn.len();
    let (force, travel, state, slip): (Vec<f64>, Vec<f64>, Vec<&'static str>, Vec<f64>) =
        match el.law {
            FrictionLaw::Coulomb => {
                let p = el.contact.periodic(&gn, &gt, el.initial_slip_point);
                // the slider's travel at each sample: the change of the slip point since the previous one
                let travel = (0..ns)
                    .map(|j| p.slip_point[j] - p.slip_point[(j + ns - 1) % ns])
                    .collect();
                let state = p
                    .phase
                    .iter()
                    .map(|ph| match ph {
                        FrictionPhase::Open => "open",
                        FrictionPhase::Stick => "stick",
                        _ => "slip",
                    })
                    .collect();
                (p.tangential_force, travel, state, p.slip_point)
            }
            FrictionLaw::Regularized { .. } => {
                // no stick: the whole relative motion in contact is slip
                let (f_n, f_t) = el.period_forces(&gn, &gt, &vt);
                let travel = (0..ns)
                    .map(|j| {
                        if f_n[j] > 0.0 {
                            gt[j] - gt[(j + ns - 1) % ns]
                        } else {
                            0.0
                        }
                    })
                    .collect();
                let state = f_n
                    .iter()
                    .map(|&f| if f > 0.0 { "slip" } else { "open" })
                    .collect();
                (f_t, travel, state, gt.clone())
            }
        };
    // f_t acts on the cargo along -x (the element's W_t f_t on the left-hand side)
    let on_cargo: Vec<f64> = force.iter().map(|f| -f / items).collect();
    let (force_cos, force_sin) = analyze(&on_cargo, table, h);
    let (disp_cos, disp_sin) = analyze(&gt, table, h);
    let share = |what: &str| state.iter().filter(|&&s| s == what).count() as f64 / ns as f64;
    let max = |v: &[f64]| v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let min = |v: &[f64]| v.iter().cloned().fold(f64::INFINITY, f64::min);
    FrictionResult {
        force_max: max(&on_cargo),
        force_min: min(&on_cargo),
        force_cos,
        force_sin,
        stick_fraction: share("stick"),
        slip_fraction: share("slip"),
        slip_per_cycle: travel.iter().map(|d| d.abs()).sum(),
        // the slider's work f_t ds (trapezoidal in the force), per item
        dissipation_per_cycle: (0..ns)
            .map(|j| 0.5 * (force[j] + force[(j + ns - 1) % ns]) * travel[j])
            .sum::<f64>()
            / items,
        axial_displacement_max: max(&gt),
        axial_displacement_min: min(&gt),
        axial_displacement_cos: disp_cos,
        axial_displacement_sin: disp_sin,
        force_samples: on_cargo,
        displacement_samples: gt,
        slip_samples: slip,
        state_samples: state,
    }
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
    /// Moment envelope at the nodes x (m on the beam; database axes for the hull): mean, largest and
    /// smallest over the period (N m, sagging positive, per item).
    pub x: Vec<f64>,
    pub moment_mean: Vec<f64>,
    pub moment_max: Vec<f64>,
    pub moment_min: Vec<f64>,
}

/// The response at one sea state.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    pub omega: f64,
    pub amplitude: f64,
    pub harmonics: usize,
    pub linear: bool,
    /// Static saddle and stopper forces per item (N, compression positive).
    pub static_saddles: Vec<(String, f64)>,
    pub static_stoppers: Vec<(String, f64)>,
    pub saddles: Vec<ContactResult>,
    pub lashings: Vec<ContactResult>,
    /// Axial stoppers (compression positive; the gap is the opening of the clearance).
    pub stoppers: Vec<ContactResult>,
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
    /// Whether the periodic solve met its tolerance (the linear variant's direct solve always does; a solve
    /// that does not converge is an error, so a returned result has `true` unless a caller says otherwise).
    pub converged: bool,
    /// AFT time samples per period N of the harmonic balance solve.
    pub samples: usize,
    /// All Floquet exponents (Re, Im), 1/s, of the stability analysis (None when not computed).
    pub floquet_exponents: Option<Vec<(f64, f64)>>,
    /// All DOF coefficients, harmonic-major [Q0; Qc1; Qs1; ...] over n DOFs.
    pub coefficients: Vec<f64>,
    /// The loaded ship the run stands on (None without a vessel).
    pub loading: Option<shipcargo_vessel::LoadingCondition>,
}

/// Samples per period for extremes and open fractions.
fn fine_samples(h: usize) -> usize {
    (32 * Harmonics::new(h).n_coef()).max(256)
}

/// (cos, sin) coefficients k = 0..H of DOF `dof` in harmonic-major coefficients over `n` DOFs.
fn dof_series(coef: &[f64], n: usize, h: usize, dof: usize) -> (Vec<f64>, Vec<f64>) {
    let mut c = vec![coef[dof]];
    let mut s = vec![0.0];
    for k in 1..=h {
        c.push(coef[Harmonics::cos(k) * n + dof]);
        s.push(coef[Harmonics::sin(k) * n + dof]);
    }
    (c, s)
}

/// Rows [1, cos tau, sin tau, ..., cos H tau, sin H tau] at tau_j = 2 pi j / ns, j = 0..ns (flat, ns x (2H+1)):
/// sampling a series is then one dot product per sample.
fn basis_table(h: usize, ns: usize) -> Vec<f64> {
    let mut t = Vec::with_capacity(ns * Harmonics::new(h).n_coef());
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

/// Coefficients [c0, c1, s1, ..., cH, sH] (the rows of [`basis_table`]) of DOF `dof`.
fn dof_row(coef: &[f64], n: usize, nb: usize, dof: usize) -> Vec<f64> {
    (0..nb).map(|b| coef[b * n + dof]).collect()
}

/// The harmonics [c0, c1, s1, ...] of a coordinate g = sum c_i q_i with `terms` (i, c_i) over the DOF
/// coefficients `coef` (`n` DOFs, `nb` coefficients, harmonic-major).
fn coordinate_harmonics(
    terms: impl IntoIterator<Item = (usize, f64)>,
    coef: &[f64],
    n: usize,
    nb: usize,
) -> Vec<f64> {
    let mut g = vec![0.0; nb];
    for (i, c) in terms {
        for (gb, q) in g.iter_mut().zip(dof_row(coef, n, nb, i)) {
            *gb += c * q;
        }
    }
    g
}

/// Fourier coefficients k = 0..H (cos, sin) of samples on the grid of `table` (ns rows of 2H+1).
fn analyze(v: &[f64], table: &[f64], h: usize) -> (Vec<f64>, Vec<f64>) {
    let nb = Harmonics::new(h).n_coef();
    let ns = v.len() as f64;
    let mut acc = vec![0.0; nb];
    for (x, row) in v.iter().zip(table.chunks_exact(nb)) {
        for (a, r) in acc.iter_mut().zip(row) {
            *a += x * r;
        }
    }
    let mut c = vec![acc[0] / ns];
    let mut s = vec![0.0];
    for k in 1..=h {
        c.push(2.0 * acc[Harmonics::cos(k)] / ns);
        s.push(2.0 * acc[Harmonics::sin(k)] / ns);
    }
    (c, s)
}

/// The harmonics [c0, c1, s1, ...] of the rate dg/dt of a series g with harmonics `g` at frequency `omega`.
fn rate(g: &[f64], omega: f64) -> Vec<f64> {
    let mut v = vec![0.0; g.len()];
    for k in 1..=(g.len() - 1) / 2 {
        let kw = k as f64 * omega;
        v[Harmonics::cos(k)] = kw * g[Harmonics::sin(k)];
        v[Harmonics::sin(k)] = -kw * g[Harmonics::cos(k)];
    }
    v
}

#[allow(clippy::too_many_arguments)]
fn contact_result(
    ct: &Contact,
    coef: &[f64],
    n: usize,
    h: usize,
    omega: f64,
    linear: bool,
    table: &[f64],
) -> ContactResult {
    let nb = Harmonics::new(h).n_coef();
    // the contact coordinate's harmonics and those of its rate
    let coordinate = coordinate_harmonics(ct.terms.iter().copied(), coef, n, nb);
    let velocity = rate(&coordinate, omega);
    let ns = table.len() / nb;
    let items = ct.count as f64;
    let mut force = Vec::with_capacity(ns);
    let mut dashpot = Vec::with_capacity(ns);
    let mut opening = Vec::with_capacity(ns);
    for row in table.chunks_exact(nb) {
        let (g, gdot) = (dot(&coordinate, row), dot(&velocity, row));
        force.push(ct.force(g, gdot, linear) / items);
        dashpot.push(ct.damping_force(g, gdot, linear) / items);
        // saddles: contact once g reaches the clearance; the opening is gap - g
        opening.push(ct.gap - g);
    }
    // Open: the contact part is unloaded (nonlinear) or in tension (linear variant), i.e. u = g - gap < 0.
    let open = opening.iter().filter(|&&o| o > 0.0).count();
    let (force_cos, force_sin) = analyze(&force, table, h);
    let (gap_cos, gap_sin) = analyze(&opening, table, h);
    let max = |v: &[f64]| v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let min = |v: &[f64]| v.iter().cloned().fold(f64::INFINITY, f64::min);
    let deflection = ct.support.map(|(deck_w, _)| {
        let deck = dof_row(coef, n, nb, deck_w);
        let hull = dof_row(coef, n, nb, ct.hull_w);
        let d: Vec<f64> = table
            .chunks_exact(nb)
            .map(|row| dot(&deck, row) - dot(&hull, row))
            .collect();
        let (c, s) = analyze(&d, table, h);
        (max(&d), min(&d), c, s)
    });
    ContactResult {
        name: ct.name.clone(),
        force_max: max(&force),
        force_min: min(&force),
        force_mean: force_cos[0],
        force_cos,
        force_sin,
        damping_force_max: max(&dashpot),
        damping_force_min: min(&dashpot),
        gap_max: max(&opening),
        gap_min: min(&opening),
        gap_cos,
        gap_sin,
        open_fraction: open as f64 / ns as f64,
        deflection_max: deflection.as_ref().map(|d| d.0),
        deflection_min: deflection.as_ref().map(|d| d.1),
        deflection_cos: deflection.as_ref().map_or(Vec::new(), |d| d.2.clone()),
        deflection_sin: deflection.map_or(Vec::new(), |d| d.3),
        friction: None,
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
    table: &Mat<f64>,
) -> BeamResult {
    let elems: Vec<&shipcargo_beam::Element> =
        asm.elements.iter().filter(|e| e.beam == beam).collect();
    let nb = Harmonics::new(h).n_coef();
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
    let wc: Vec<Vec<f64>> = wdof
        .iter()
        .map(|&d| (0..nb).map(|b| coef[b * n + d]).collect())
        .collect();
    // samples over the period of every node's moment and deflection: one product with the basis table
    let cols = |v: &[Vec<f64>]| Mat::<f64>::from_fn(nb, v.len(), |b, i| v[i][b]);
    let moments = table * cols(&mc);
    let deflections = table * cols(&wc);
    let ns = table.nrows();
    let (mut best, mut at, mut stress, mut defl) = (0.0f64, 0.0, None, 0.0f64);
    let (x0, x1) = (bd.x[0], bd.x[bd.x.len() - 1]);
    let mut moment_max = vec![f64::NEG_INFINITY; mc.len()];
    let mut moment_min = vec![f64::INFINITY; mc.len()];
    for i in 0..mc.len() {
        for &m in moments.col_as_slice(i) {
            let v = m / items;
            moment_max[i] = moment_max[i].max(v);
            moment_min[i] = moment_min[i].min(v);
        }
        let peak = moment_max[i].abs().max(moment_min[i].abs());
        if peak > best {
            best = peak;
            at = nodes_x[i];
            // the section of a `count` beam is count times one item's, so M c / I of the lumped beam
            // (M items / I) is one item's stress
            stress = fibre[i].map(|cf| peak * cf * items);
        }
    }
    // deflection relative to the chord through the end nodes, at every sample
    let (first, last) = (
        deflections.col_as_slice(0),
        deflections.col_as_slice(wc.len() - 1),
    );
    for (i, x) in bd.x.iter().enumerate() {
        let xi = (x - x0) / (x1 - x0);
        let col = deflections.col_as_slice(i);
        for j in 0..ns {
            let chord = first[j] + (last[j] - first[j]) * xi;
            defl = defl.max((col[j] - chord).abs());
        }
    }
    BeamResult {
        name: bd.name.clone(),
        max_abs_moment: best,
        max_abs_moment_at: at,
        max_bending_stress: stress,
        max_deflection: defl,
        moment_mean: mc.iter().map(|m| m[0] / items).collect(),
        x: nodes_x,
        moment_max,
        moment_min,
    }
}

fn settings(model: &CoupledModel) -> HbmSettings {
    let a = &model.tables.analysis;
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

/// The linear part of the scenario's system and its imposed DOFs.
pub(crate) fn linear_part(model: &CoupledModel) -> (Arc<dyn LinearPart>, Vec<usize>) {
    match &model.system {
        ModelSystem::TwoWay(v) => (Arc::new(v.linear.clone()), v.fixed.clone()),
        ModelSystem::OneWay(o) => (Arc::new(o.linear.clone()), o.imposed.clone()),
    }
}

/// The loads and imposed motions of the sea state (`omega`, wave `amplitude` m).
pub(crate) fn loads(model: &CoupledModel, omega: f64, amplitude: f64) -> Result<Loads> {
    loads_at(
        &model.system,
        &model.static_load,
        settings(model).harmonics,
        omega,
        amplitude,
    )
}

/// The harmonic balance problem at wave frequency `omega` for a wave of `amplitude` metres.
pub fn problem(model: &CoupledModel, omega: f64, amplitude: f64) -> Result<HbmProblem> {
    let loads = loads(model, omega, amplitude)?;
    let (linear, _) = linear_part(model);
    HbmProblem::new(
        linear,
        model.elements.clone(),
        &loads.excitation(),
        settings(model),
    )
    .and_then(|p| p.with_friction(model.friction.clone()))
    .map_err(|e| VesselError::input("analysis", e.to_string()))
}

/// The harmonic balance problem whose wave load (two-way) or deck motion (one-way) is evaluated at every
/// frequency, for waves of `amplitude` m (harmonics k >= 1 scale with the problem's lambda on top).
/// `omega` checks the sizes once.
pub fn varying_problem(model: &CoupledModel, omega: f64, amplitude: f64) -> Result<HbmProblem> {
    let (linear, imposed) = linear_part(model);
    let source = SeaState {
        system: match &model.system {
            ModelSystem::TwoWay(v) => ModelSystem::TwoWay(v.clone()),
            ModelSystem::OneWay(o) => ModelSystem::OneWay(o.clone()),
        },
        static_load: model.static_load.clone(),
        harmonics: settings(model).harmonics,
        amplitude,
    };
    HbmProblem::with_source(
        linear,
        model.elements.clone(),
        &imposed,
        Arc::new(source),
        omega,
        settings(model),
    )
    .and_then(|p| p.with_friction(model.friction.clone()))
    .map_err(|e| VesselError::input("analysis", e.to_string()))
}

/// The static state with contact over all DOFs of the system (harmonic 0 at zero wave amplitude).
pub fn static_coefficients(model: &CoupledModel, omega: f64) -> Result<Vec<f64>> {
    check_sea_state(omega, 0.0)?;
    let loads = loads(model, omega, 0.0)?;
    let (linear, imposed) = linear_part(model);
    let n = linear.n_dof();
    if model.is_linear() {
        let solver = LinearSolver::new(linear.as_ref(), &imposed)
            .map_err(|e| VesselError::solve("linear part", e))?;
        let coef = linear_response(linear.as_ref(), &solver, &loads, omega)?;
        return Ok(coef[..n].to_vec());
    }
    let p = problem(model, omega, 0.0)?;
    let mut fd = p.frequency_data(omega).map_err(hbm_error(omega))?;
    Ok(static_state(&p, &mut fd, omega)?.coefficients[..n].to_vec())
}

/// The response at one sea state (`omega` rad/s, wave `amplitude` m). The static state (gravity,
/// buoyancy, pretension, clearances, contact) is solved first and starts the periodic solve.
pub fn run(model: &CoupledModel, omega: f64, amplitude: f64) -> Result<RunResult> {
    run_with(model, omega, amplitude, false)
}

/// As [`Self::run`], with Hill stability of the nonlinear solution when `stability` is set.
pub fn run_with(
    model: &CoupledModel,
    omega: f64,
    amplitude: f64,
    stability: bool,
) -> Result<RunResult> {
    check_sea_state(omega, amplitude)?;
    let loads = loads(model, omega, amplitude)?;
    if model.is_linear() {
        let (linear, imposed) = linear_part(model);
        let solver = LinearSolver::new(linear.as_ref(), &imposed)
            .map_err(|e| VesselError::solve("linear part", e))?;
        let coef = linear_response(linear.as_ref(), &solver, &loads, omega)?;
        let stat = coef[..linear.n_dof()].to_vec();
        return summarize(model, omega, amplitude, &coef, &stat, &loads, None, None);
    }
    let p = problem(model, omega, amplitude)?;
    let err = hbm_error(omega);
    // One set of frequency data (factorisations, receptances) serves the static and the periodic
    // solve; the engine's amplitude homotopy is the fallback when Newton from the static state fails.
    let mut fd = p.frequency_data(omega).map_err(&err)?;
    let st = static_state(&p, &mut fd, omega)?;
    let stat = st.coefficients[..p.n_dof()].to_vec();
    let sol = match p.solve_with(&mut fd, 1.0, Some(&st.unknowns)) {
        Ok(s) => s,
        Err(_) => p.solve(omega, 1.0, None).map_err(|e| match neutral_friction(model) {
            Some(cargo) if !matches!(e, shipcargo_hbm::HbmError::Input { .. }) => VesselError::solve(
                format!(
                    "harmonic balance at {omega} rad/s (cargo '{cargo}' is held axially by saddle friction alone: \
                     once it slips its mean position is neutral, shifted with its slip points it is the same \
                     periodic state, which this model does not fix; give it stoppers, or friction that holds it \
                     without slip; docs/coupled.md, \"Friction\")"
                ),
                e,
            ),
            _ => err(e),
        })?,
    };
    let mut verdict = None;
    let mut exponents = None;
    if stability {
        let red = ReducedModel::new(&p, omega, omega, &ReductionSettings::default())
            .map_err(|e| VesselError::solve("stability basis", e))?;
        let st = red
            .stability(&p, omega, &sol.unknowns, 1.0)
            .map_err(|e| VesselError::solve(format!("stability at {omega} rad/s"), e))?;
        // No exponent found means no verdict (never a silent "stable").
        if !st.exponents.is_empty() && st.critical.0.is_finite() {
            verdict = Some((st.stable, st.critical));
            exponents = Some(st.exponents.clone());
        }
    }
    let mut r = summarize(
        model,
        omega,
        amplitude,
        &sol.coefficients,
        &stat,
        &loads,
        Some(sol.newton),
        verdict,
    )?;
    r.floquet_exponents = exponents;
    Ok(r)
}

/// The summaries of a solution with DOF coefficients `coef` and static coefficients `stat`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn summarize(
    model: &CoupledModel,
    omega: f64,
    amplitude: f64,
    coef: &[f64],
    stat: &[f64],
    loads: &Loads,
    newton: Option<NewtonReport>,
    verdict: Option<(bool, (f64, f64))>,
) -> Result<RunResult> {
    let h = settings(model).harmonics;
    let n = stat.len();
    let linear = model.is_linear();
    let table = basis_table(h, fine_samples(h));
    let nb = Harmonics::new(h).n_coef();
    let tmat = Mat::<f64>::from_fn(table.len() / nb, nb, |j, b| table[j * nb + b]);
    let static_forces = |contacts: &[Contact]| {
        contacts
            .iter()
            .map(|c| {
                let g = c.coordinate(|i| stat[i]);
                (c.name.clone(), c.force(g, 0.0, linear) / c.count as f64)
            })
            .collect()
    };
    let static_saddles = static_forces(&model.saddles);
    let static_stoppers = static_forces(&model.stoppers);
    // The hull: the coupled system's own DOFs (two-way) or the hull that moved the bases (one-way).
    let hull_coef: Option<(&Vessel, Vec<f64>)> = match (&model.system, &loads.hull) {
        (ModelSystem::TwoWay(v), _) => Some((v.as_ref(), coef.to_vec())),
        (ModelSystem::OneWay(o), Some((sw, q1))) => {
            let v = o
                .vessel
                .as_ref()
                .expect("hull motion comes from the vessel");
            let nv = sw.len();
            let mut c = vec![0.0; nv * Harmonics::new(h).n_coef()];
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
        let mut b = beam_result(&v.assembly, v.hull, hc, nv, h, 1.0, &tmat);
        b.max_abs_moment_at -= v.settings.origin;
        b.x.iter_mut().for_each(|x| *x -= v.settings.origin);
        hull = Some(b);
    }
    let cargo_asm = model.cargo_assembly();
    Ok(RunResult {
        loading: model.vessel().map(|v| v.loading.clone()),
        omega,
        amplitude,
        harmonics: h,
        linear,
        one_way: matches!(model.system, ModelSystem::OneWay(_)),
        static_saddles,
        static_stoppers,
        stoppers: model
            .stoppers
            .iter()
            .map(|c| contact_result(c, coef, n, h, omega, linear, &table))
            .collect(),
        saddles: (model.saddles.iter())
            .zip(&model.saddle_friction)
            .map(|(c, fr)| ContactResult {
                friction: fr.map(|f| {
                    let el = &model.friction[f];
                    friction_result(el, c.count as f64, coef, n, h, omega, &table)
                }),
                ..contact_result(c, coef, n, h, omega, linear, &table)
            })
            .collect(),
        lashings: model
            .lashings
            .iter()
            .map(|c| contact_result(c, coef, n, h, omega, linear, &table))
            .collect(),
        heave_cos,
        heave_sin,
        pitch_cos,
        pitch_sin,
        cargo: model
            .cargo
            .iter()
            .map(|c| {
                let b = cargo_asm.dofs.beam_index(&c.beam).expect("cargo beam");
                beam_result(cargo_asm, b, coef, n, h, c.count as f64, &tmat)
            })
            .collect(),
        hull,
        stable: verdict.map(|v| v.0),
        critical_exponent: verdict.map(|v| v.1),
        newton,
        converged: true,
        samples: settings(model).samples,
        floquet_exponents: None,
        coefficients: coef.to_vec(),
    })
}

pub(crate) fn check_sea_state(omega: f64, amplitude: f64) -> Result<()> {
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
    Ok(())
}

/// Engine errors at `omega` as scenario errors: bad input names the analysis, the rest is a failed solve.
/// A cargo whose axial position only saddle friction holds (no stoppers), if any.
fn neutral_friction(model: &CoupledModel) -> Option<&str> {
    let t = &model.tables;
    (t.cargo.iter())
        .find(|c| t.has_friction(&c.beam) && !t.has_stoppers(&c.beam))
        .map(|c| c.beam.as_str())
}

pub(crate) fn hbm_error(omega: f64) -> impl Fn(shipcargo_hbm::HbmError) -> VesselError {
    move |e| match e {
        shipcargo_hbm::HbmError::Input { .. } => VesselError::input("analysis", e.to_string()),
        other => VesselError::solve(format!("harmonic balance at {omega} rad/s"), other),
    }
}

/// The static state with contact (lambda = 0: gravity, buoyancy, pretension, clearances) of `p`.
pub(crate) fn static_state(
    p: &HbmProblem,
    fd: &mut shipcargo_hbm::problem::FrequencyData,
    omega: f64,
) -> Result<shipcargo_hbm::Solution> {
    match p.solve_with(fd, 0.0, None) {
        Ok(s) => Ok(s),
        Err(_) => p.solve(omega, 0.0, None).map_err(hbm_error(omega)),
    }
}

/// The linear variant's response: no contact corrections, Z_k q_k = f_k for every loaded harmonic.
pub(crate) fn linear_response(
    linear: &dyn LinearPart,
    solver: &LinearSolver,
    loads: &Loads,
    omega: f64,
) -> Result<Vec<f64>> {
    let n = linear.n_dof();
    let h = loads.forces.len() - 1;
    let mut coef = vec![0.0; n * Harmonics::new(h).n_coef()];
    for k in 0..=h {
        if loads.forces[k].iter().all(|f| f.norm() == 0.0)
            && loads.motions[k].iter().all(|q| q.norm() == 0.0)
        {
            continue;
        }
        let q = solver
            .solve_harmonic(linear, k, omega, &loads.forces[k], &loads.motions[k])
            .map_err(|e| VesselError::solve(format!("linear part at {omega} rad/s"), e))?;
        for (i, z) in q.iter().enumerate().take(n) {
            Harmonics::set_complex(&mut coef, n, k, i, *z);
        }
    }
    Ok(coef)
}

/// Loads and imposed motions of `system` at one sea state, per harmonic 0..=H (harmonics k >= 1 times the
/// wave `amplitude`).
fn loads_at(
    system: &ModelSystem,
    static_load: &[f64],
    harmonics: usize,
    omega: f64,
    amplitude: f64,
) -> Result<Loads> {
    let zero = C64::new(0.0, 0.0);
    let f0: Vec<C64> = static_load.iter().map(|&f| C64::new(f, 0.0)).collect();
    let n = f0.len();
    let mut forces = vec![vec![zero; n]; harmonics + 1];
    forces[0] = f0;
    match system {
        ModelSystem::TwoWay(v) => {
            let load = v.wave_load(omega)?;
            forces[1] = load.nodal.iter().map(|f| f * amplitude).collect();
            Ok(Loads {
                imposed: v.fixed.clone(),
                forces,
                // the fixed DOFs (surge) do not move
                motions: vec![vec![zero; v.fixed.len()]; harmonics + 1],
                hull: None,
            })
        }
        ModelSystem::OneWay(o) => {
            let (mut motions, hull) = o.base_motion(omega, harmonics)?;
            for q in motions.iter_mut().skip(1) {
                q.iter_mut().for_each(|v| *v *= amplitude);
            }
            Ok(Loads {
                imposed: o.imposed.clone(),
                forces,
                motions,
                hull: hull.map(|(sw, q1)| (sw, q1.iter().map(|q| q * amplitude).collect())),
            })
        }
    }
}

/// The wave load (two-way) or the deck motion (one-way) evaluated at each frequency of a sweep.
struct SeaState {
    system: ModelSystem,
    static_load: Vec<f64>,
    harmonics: usize,
    amplitude: f64,
}

impl ExcitationSource for SeaState {
    fn excitation(&self, omega: f64) -> std::result::Result<Excitation, HbmError> {
        loads_at(
            &self.system,
            &self.static_load,
            self.harmonics,
            omega,
            self.amplitude,
        )
        .map(|l| l.excitation())
        .map_err(|e| HbmError::Linear(format!("sea state at {omega} rad/s: {e}")))
    }
}

/// Loads and imposed motions at one sea state.
pub(crate) struct Loads {
    imposed: Vec<usize>,
    /// Forces over all DOFs per harmonic 0..=H.
    forces: Vec<Vec<C64>>,
    /// Imposed motion per harmonic 0..=H, over `imposed`.
    motions: Vec<Vec<C64>>,
    /// One-way with a vessel: its still-water displacement and wave response (times the amplitude).
    hull: Option<(Vec<f64>, Vec<C64>)>,
}

impl Loads {
    fn excitation(&self) -> Excitation {
        let loaded = |v: &[C64]| v.iter().any(|z| z.norm() != 0.0);
        Excitation {
            force: (0..self.forces.len())
                .filter(|&k| k == 0 || loaded(&self.forces[k]))
                .map(|k| (k, self.forces[k].clone()))
                .collect(),
            imposed_dofs: self.imposed.clone(),
            imposed: (0..self.motions.len())
                .filter(|&k| k == 0 || loaded(&self.motions[k]))
                .map(|k| (k, self.motions[k].clone()))
                .collect(),
        }
    }
}
