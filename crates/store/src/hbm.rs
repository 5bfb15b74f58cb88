//! HBM results: a single periodic solution and a continuation branch.
//!
//! Harmonic coefficients are stored per DOF in the NLvib ordering the whole project uses,
//! `[Q0, Qc1, Qs1, ..., QcH, QsH]`, with q(t) = Q0 + sum_k (Qc_k cos k w t + Qs_k sin k w t).

use crate::error::{invalid, Result};
use crate::h5util::{
    check_shape, create_group, get_attr_map, get_scalar, get_str, get_str_list, has_attr,
    open_group, read_ds, read_opt_ds, set_attr_map, set_scalar, set_str, set_str_list, write_ds,
    AttrValue,
};
use crate::record::{Record, TAG_ATTRS};
use hdf5::types::VarLenUnicode;
use hdf5::Group;
use ndarray::{Array0, Array1, Array2, Array3, Ix1, Ix2, Ix3};
use num_complex::Complex64;
use std::collections::BTreeMap;

const COEFF_ORDER: &str = "per DOF [Q0, Qc1, Qs1, ..., QcH, QsH]; \
    q(t) = Q0 + sum_k (Qc_k cos(k omega t) + Qs_k sin(k omega t))";

/// A point of a branch where something happens: a fold (turning point) or a change of stability.
#[derive(Clone, Debug, PartialEq)]
pub struct BranchMarker {
    /// Index of the branch point at (or just before) the event.
    pub point_index: u64,
    /// Excitation frequency of the event, rad/s (may be interpolated between points).
    pub omega: f64,
    /// Fundamental amplitude per DOF at the event.
    pub amplitude: Vec<f64>,
    /// `"fold"`, `"period_doubling"`, `"neimark_sacker"`, ...
    pub kind: String,
    /// For stability changes: whether the branch becomes stable there; `None` for folds.
    pub becomes_stable: Option<bool>,
}

/// A continuation branch as stored. `n` points, `n_dof` DOFs, `H` harmonics.
#[derive(Clone, Debug, PartialEq)]
pub struct BranchRecord {
    /// Excitation frequency of each point, rad/s, (n,).
    pub omega: Array1<f64>,
    /// Excitation scale factor of each point for amplitude continuation, (n,); `None` for a
    /// frequency sweep at fixed excitation.
    pub excitation_scale: Option<Array1<f64>>,
    /// Harmonic coefficients, (n, n_dof, 2H+1).
    pub coefficients: Array3<f64>,
    /// Fundamental amplitude sqrt(Qc1^2 + Qs1^2), (n, n_dof).
    pub amplitude: Array2<f64>,
    /// max_t |q(t)| over one period with all harmonics, (n, n_dof).
    pub peak: Array2<f64>,
    /// Hill stability of each point, (n,); `None` if stability was not computed.
    pub stable: Option<Array1<bool>>,
    /// Floquet exponents of each point, (n, m), 1/s; `None` if not computed.
    pub floquet_exponents: Option<Array2<Complex64>>,
    /// Newton iterations of each point's corrector, (n,).
    pub newton_iterations: Array1<u32>,
    /// Residual norm at convergence, (n,).
    pub residual_norm: Array1<f64>,
    /// Arc-length step that produced each point, (n,); `None` if not recorded.
    pub step_size: Option<Array1<f64>>,
    /// Turning points of the branch.
    pub folds: Vec<BranchMarker>,
    /// Stability changes (including folds when stability was computed).
    pub stability_changes: Vec<BranchMarker>,
    /// Number of harmonics H.
    pub harmonics: u32,
    /// Number of AFT time samples per period N.
    pub samples: u32,
    /// Why the continuation stopped (e.g. "reached end value", "step below minimum at omega = ...").
    pub termination: String,
    /// Optional DOF names (length n_dof).
    pub dof_names: Option<Vec<String>>,
    /// Solver settings (tolerances, step bounds, ...), stored as attributes of the branch group.
    pub settings: BTreeMap<String, AttrValue>,
}

const BRANCH_RESERVED: &[&str] = &[
    "harmonics",
    "samples",
    "n_points",
    "n_dof",
    "termination",
    "dof_names",
    "coefficient_order",
];

fn write_markers(parent: &Group, name: &str, markers: &[BranchMarker], n_dof: usize) -> Result<()> {
    let g = create_group(parent, name)?;
    let nf = markers.len();
    let mut amp = Array2::<f64>::zeros((nf, n_dof));
    for (i, m) in markers.iter().enumerate() {
        if m.amplitude.len() != n_dof {
            return Err(invalid(
                format!("{name}[{i}].amplitude"),
                format!(
                    "has {} entries, expected n_dof = {n_dof}",
                    m.amplitude.len()
                ),
            ));
        }
        for (j, a) in m.amplitude.iter().enumerate() {
            amp[[i, j]] = *a;
        }
    }
    let idx = Array1::from_iter(markers.iter().map(|m| m.point_index));
    let om = Array1::from_iter(markers.iter().map(|m| m.omega));
    let kinds = markers
        .iter()
        .map(|m| {
            m.kind
                .parse::<VarLenUnicode>()
                .map_err(|e| invalid(format!("{name}.kind"), e.to_string()))
        })
        .collect::<Result<Vec<_>>>()?;
    write_ds(
        &g,
        "point_index",
        &idx,
        "1",
        "index of the branch point at or just before the event",
    )?;
    write_ds(
        &g,
        "omega",
        &om,
        "rad/s",
        "excitation frequency of the event",
    )?;
    write_ds(
        &g,
        "amplitude",
        &amp,
        "DOF units",
        "fundamental amplitude per DOF at the event",
    )?;
    write_ds(
        &g,
        "kind",
        &Array1::from(kinds),
        "",
        "fold | period_doubling | neimark_sacker",
    )?;
    let bs = Array1::from_iter(markers.iter().map(|m| match m.becomes_stable {
        Some(true) => 1i8,
        Some(false) => 0,
        None => -1,
    }));
    write_ds(
        &g,
        "becomes_stable",
        &bs,
        "",
        "1: the branch becomes stable here, 0: it becomes unstable, -1: not applicable (folds)",
    )?;
    Ok(())
}

fn read_markers(parent: &Group, name: &str) -> Result<Vec<BranchMarker>> {
    let g = open_group(parent, name)?;
    let idx = read_ds::<u64, Ix1>(&g, "point_index")?;
    let om = read_ds::<f64, Ix1>(&g, "omega")?;
    let amp = read_ds::<f64, Ix2>(&g, "amplitude")?;
    let kind = read_ds::<VarLenUnicode, Ix1>(&g, "kind")?;
    let bs = read_ds::<i8, Ix1>(&g, "becomes_stable")?;
    let n = idx.len();
    if om.len() != n || amp.nrows() != n || kind.len() != n || bs.len() != n {
        return Err(crate::error::schema(
            g.name(),
            "point_index, omega, amplitude, kind and becomes_stable differ in length",
        ));
    }
    Ok((0..n)
        .map(|i| BranchMarker {
            point_index: idx[i],
            omega: om[i],
            amplitude: amp.row(i).to_vec(),
            kind: kind[i].as_str().to_owned(),
            becomes_stable: match bs[i] {
                1 => Some(true),
                0 => Some(false),
                _ => None,
            },
        })
        .collect())
}

impl Record for BranchRecord {
    const KIND: &'static str = "hbm_branch";

    fn validate(&self) -> Result<()> {
        let n = self.omega.len();
        let (cn, n_dof, nc) = self.coefficients.dim();
        check_shape("branch.coefficients", &[cn], &[n])?;
        let expected = Harmonics::new(self.harmonics as usize).n_coef();
        if nc != expected {
            return Err(invalid(
                "branch.coefficients",
                format!(
                    "last dimension {nc} is not 2H+1 = {expected} for harmonics = {}",
                    self.harmonics
                ),
            ));
        }
        check_shape("branch.amplitude", self.amplitude.shape(), &[n, n_dof])?;
        check_shape("branch.peak", self.peak.shape(), &[n, n_dof])?;
        check_shape(
            "branch.newton_iterations",
            self.newton_iterations.shape(),
            &[n],
        )?;
        check_shape("branch.residual_norm", self.residual_norm.shape(), &[n])?;
        if let Some(s) = &self.stable {
            check_shape("branch.stable", s.shape(), &[n])?;
        }
        if let Some(s) = &self.excitation_scale {
            check_shape("branch.excitation_scale", s.shape(), &[n])?;
        }
        if let Some(s) = &self.step_size {
            check_shape("branch.step_size", s.shape(), &[n])?;
        }
        if let Some(f) = &self.floquet_exponents {
            check_shape("branch.floquet_exponents", &[f.nrows()], &[n])?;
        }
        if let Some(d) = &self.dof_names {
            check_shape("branch.dof_names", &[d.len()], &[n_dof])?;
        }
        Ok(())
    }

    fn write_body(&self, g: &Group) -> Result<()> {
        let (n, n_dof, _) = self.coefficients.dim();
        set_scalar(g, "harmonics", self.harmonics as i64)?;
        set_scalar(g, "samples", self.samples as i64)?;
        set_scalar(g, "n_points", n as i64)?;
        set_scalar(g, "n_dof", n_dof as i64)?;
        set_str(g, "termination", &self.termination)?;
        set_str(g, "coefficient_order", COEFF_ORDER)?;
        if let Some(d) = &self.dof_names {
            set_str_list(g, "dof_names", d)?;
        }
        set_attr_map(g, &self.settings, &[TAG_ATTRS, BRANCH_RESERVED].concat())?;

        write_ds(g, "omega", &self.omega, "rad/s", "excitation frequency")?;
        if let Some(s) = &self.excitation_scale {
            write_ds(
                g,
                "excitation_scale",
                s,
                "1",
                "factor on the excitation (amplitude continuation)",
            )?;
        }
        let c = write_ds(
            g,
            "coefficients",
            &self.coefficients,
            "DOF units",
            "harmonic coefficients, dims (point, dof, coefficient)",
        )?;
        set_str(&c, "coefficient_order", COEFF_ORDER)?;
        write_ds(
            g,
            "amplitude",
            &self.amplitude,
            "DOF units",
            "fundamental amplitude sqrt(Qc1^2 + Qs1^2), dims (point, dof)",
        )?;
        write_ds(
            g,
            "peak",
            &self.peak,
            "DOF units",
            "max over one period of |q(t)| with all harmonics, dims (point, dof)",
        )?;
        if let Some(s) = &self.stable {
            write_ds(
                g,
                "stable",
                s,
                "",
                "Hill stability: all Floquet exponents have negative real part",
            )?;
        }
        if let Some(f) = &self.floquet_exponents {
            write_ds(
                g,
                "floquet_exponents",
                f,
                "1/s",
                "Floquet exponents per point (Hill's method), dims (point, exponent)",
            )?;
        }
        write_ds(
            g,
            "newton_iterations",
            &self.newton_iterations,
            "1",
            "Newton iterations of the corrector",
        )?;
        write_ds(
            g,
            "residual_norm",
            &self.residual_norm,
            "force units",
            "norm of the harmonic balance residual at convergence",
        )?;
        if let Some(s) = &self.step_size {
            write_ds(
                g,
                "step_size",
                s,
                "1",
                "arc-length step (scaled space) that produced the point",
            )?;
        }
        write_markers(g, "folds", &self.folds, n_dof)?;
        write_markers(g, "stability_changes", &self.stability_changes, n_dof)?;
        Ok(())
    }

    fn read_body(g: &Group) -> Result<Self> {
        let harmonics: i64 = get_scalar(g, "harmonics")?;
        let samples: i64 = get_scalar(g, "samples")?;
        let dof_names = if has_attr(g, "dof_names") {
            Some(get_str_list(g, "dof_names")?)
        } else {
            None
        };
        let rec = BranchRecord {
            omega: read_ds(g, "omega")?,
            excitation_scale: read_opt_ds(g, "excitation_scale")?,
            coefficients: read_ds::<f64, Ix3>(g, "coefficients")?,
            amplitude: read_ds(g, "amplitude")?,
            peak: read_ds(g, "peak")?,
            stable: read_opt_ds(g, "stable")?,
            floquet_exponents: read_opt_ds(g, "floquet_exponents")?,
            newton_iterations: read_ds(g, "newton_iterations")?,
            residual_norm: read_ds(g, "residual_norm")?,
            step_size: read_opt_ds(g, "step_size")?,
            folds: read_markers(g, "folds")?,
            stability_changes: read_markers(g, "stability_changes")?,
            harmonics: u32::try_from(harmonics)
                .map_err(|_| crate::error::schema(g.name(), "harmonics out of range"))?,
            samples: u32::try_from(samples)
                .map_err(|_| crate::error::schema(g.name(), "samples out of range"))?,
            termination: get_str(g, "termination")?,
            dof_names,
            settings: get_attr_map(g, &[TAG_ATTRS, BRANCH_RESERVED].concat())?,
        };
        rec.validate()
            .map_err(|e| crate::error::schema(g.name(), e.to_string()))?;
        Ok(rec)
    }
}

/// One periodic solution at a fixed frequency.
#[derive(Clone, Debug, PartialEq)]
pub struct SolutionRecord {
    /// Excitation frequency, rad/s.
    pub omega: f64,
    /// Harmonic coefficients, (n_dof, 2H+1).
    pub coefficients: Array2<f64>,
    /// Fundamental amplitude per DOF, (n_dof,).
    pub amplitude: Array1<f64>,
    /// max_t |q(t)| per DOF, (n_dof,).
    pub peak: Array1<f64>,
    pub converged: bool,
    pub newton_iterations: u32,
    pub residual_norm: f64,
    /// Hill stability; `None` if not computed.
    pub stable: Option<bool>,
    /// Floquet exponents, 1/s; `None` if not computed.
    pub floquet_exponents: Option<Array1<Complex64>>,
    pub harmonics: u32,
    pub samples: u32,
    pub dof_names: Option<Vec<String>>,
    pub settings: BTreeMap<String, AttrValue>,
}

const SOLUTION_RESERVED: &[&str] = &[
    "harmonics",
    "samples",
    "n_dof",
    "converged",
    "newton_iterations",
    "residual_norm",
    "stable",
    "dof_names",
    "coefficient_order",
];

impl Record for SolutionRecord {
    const KIND: &'static str = "hbm_solution";

    fn validate(&self) -> Result<()> {
        let (n_dof, nc) = self.coefficients.dim();
        if nc != Harmonics::new(self.harmonics as usize).n_coef() {
            return Err(invalid(
                "solution.coefficients",
                format!(
                    "second dimension {nc} is not 2H+1 for harmonics = {}",
                    self.harmonics
                ),
            ));
        }
        check_shape("solution.amplitude", self.amplitude.shape(), &[n_dof])?;
        check_shape("solution.peak", self.peak.shape(), &[n_dof])?;
        if let Some(d) = &self.dof_names {
            check_shape("solution.dof_names", &[d.len()], &[n_dof])?;
        }
        Ok(())
    }

    fn write_body(&self, g: &Group) -> Result<()> {
        set_scalar(g, "harmonics", self.harmonics as i64)?;
        set_scalar(g, "samples", self.samples as i64)?;
        set_scalar(g, "n_dof", self.coefficients.nrows() as i64)?;
        set_scalar(g, "converged", self.converged)?;
        set_scalar(g, "newton_iterations", self.newton_iterations as i64)?;
        set_scalar(g, "residual_norm", self.residual_norm)?;
        if let Some(s) = self.stable {
            set_scalar(g, "stable", s)?;
        }
        set_str(g, "coefficient_order", COEFF_ORDER)?;
        if let Some(d) = &self.dof_names {
            set_str_list(g, "dof_names", d)?;
        }
        set_attr_map(g, &self.settings, &[TAG_ATTRS, SOLUTION_RESERVED].concat())?;
        write_ds(
            g,
            "omega",
            &Array0::from_elem((), self.omega),
            "rad/s",
            "excitation frequency",
        )?;
        write_ds(
            g,
            "coefficients",
            &self.coefficients,
            "DOF units",
            "harmonic coefficients, dims (dof, coefficient)",
        )?;
        write_ds(
            g,
            "amplitude",
            &self.amplitude,
            "DOF units",
            "fundamental amplitude sqrt(Qc1^2 + Qs1^2)",
        )?;
        write_ds(
            g,
            "peak",
            &self.peak,
            "DOF units",
            "max over one period of |q(t)|",
        )?;
        if let Some(f) = &self.floquet_exponents {
            write_ds(
                g,
                "floquet_exponents",
                f,
                "1/s",
                "Floquet exponents (Hill's method)",
            )?;
        }
        Ok(())
    }

    fn read_body(g: &Group) -> Result<Self> {
        let omega = read_ds::<f64, ndarray::Ix0>(g, "omega")?.into_scalar();
        let it: i64 = get_scalar(g, "newton_iterations")?;
        let h: i64 = get_scalar(g, "harmonics")?;
        let n: i64 = get_scalar(g, "samples")?;
        let rec = SolutionRecord {
            omega,
            coefficients: read_ds(g, "coefficients")?,
            amplitude: read_ds(g, "amplitude")?,
            peak: read_ds(g, "peak")?,
            converged: get_scalar(g, "converged")?,
            newton_iterations: it.clamp(0, u32::MAX as i64) as u32,
            residual_norm: get_scalar(g, "residual_norm")?,
            stable: if has_attr(g, "stable") {
                Some(get_scalar(g, "stable")?)
            } else {
                None
            },
            floquet_exponents: read_opt_ds(g, "floquet_exponents")?,
            harmonics: h.clamp(0, u32::MAX as i64) as u32,
            samples: n.clamp(0, u32::MAX as i64) as u32,
            dof_names: if has_attr(g, "dof_names") {
                Some(get_str_list(g, "dof_names")?)
            } else {
                None
            },
            settings: get_attr_map(g, &[TAG_ATTRS, SOLUTION_RESERVED].concat())?,
        };
        rec.validate()
            .map_err(|e| crate::error::schema(g.name(), e.to_string()))?;
        Ok(rec)
    }
}

// ---- conversions from the hbm crate's results ------------------------------------------------------------

use shipcargo_hbm::{Bifurcation, Branch, Harmonics, Parameter, Termination};

/// Flattens a serde-serialisable settings struct into attribute values, `prefix_field_subfield`; `null`s
/// are skipped. Generic so that new solver settings are stored without touching the store.
pub fn flatten_settings(
    prefix: &str,
    value: &serde_json::Value,
    out: &mut BTreeMap<String, AttrValue>,
) {
    use serde_json::Value;
    match value {
        Value::Null => {}
        Value::Bool(b) => {
            out.insert(prefix.to_owned(), AttrValue::Bool(*b));
        }
        Value::Number(n) => {
            let v = match (n.as_i64(), n.as_f64()) {
                (Some(i), _) => AttrValue::Int(i),
                (None, Some(f)) => AttrValue::Float(f),
                _ => AttrValue::Text(n.to_string()),
            };
            out.insert(prefix.to_owned(), v);
        }
        Value::String(s) => {
            out.insert(prefix.to_owned(), AttrValue::Text(s.clone()));
        }
        Value::Array(_) => {
            out.insert(prefix.to_owned(), AttrValue::Text(value.to_string()));
        }
        Value::Object(m) => {
            for (k, v) in m {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}_{k}")
                };
                flatten_settings(&key, v, out);
            }
        }
    }
}

fn bifurcation_name(b: &Bifurcation) -> &'static str {
    match b {
        Bifurcation::Fold => "fold",
        Bifurcation::PeriodDoubling => "period_doubling",
        Bifurcation::NeimarkSacker => "neimark_sacker",
    }
}

/// Short name of why a branch ended (`reached_end`, `step_too_small`, ...); details go to the settings.
pub fn termination_name(t: &Termination) -> &'static str {
    match t {
        Termination::ReachedEnd => "reached_end",
        Termination::MaxPoints => "max_points",
        Termination::LeftRange { .. } => "left_range",
        Termination::StepTooSmall { .. } => "step_too_small",
        Termination::LinearFailure { .. } => "linear_failure",
        Termination::Cancelled => "cancelled",
    }
}

/// Reorders harmonic-major coefficients `[b * n_dof + i]` (the hbm crate's layout) into (n_dof, 2H+1).
pub fn coefficients_per_dof(harmonic_major: &[f64], n_dof: usize) -> Array2<f64> {
    let nc = harmonic_major.len() / n_dof.max(1);
    Array2::from_shape_fn((n_dof, nc), |(i, b)| harmonic_major[b * n_dof + i])
}

impl From<&Branch> for BranchRecord {
    fn from(b: &Branch) -> Self {
        let n = b.points.len();
        let n_dof = b.n_dof;
        let h = b.hbm.harmonics;
        let nc = Harmonics::new(h).n_coef();
        let mut coefficients = Array3::<f64>::zeros((n, n_dof, nc));
        for (p, pt) in b.points.iter().enumerate() {
            for i in 0..n_dof {
                for c in 0..nc {
                    coefficients[[p, i, c]] = pt.coefficients[c * n_dof + i];
                }
            }
        }
        let per_dof = |f: &dyn Fn(&shipcargo_hbm::BranchPoint) -> &Vec<f64>| {
            Array2::from_shape_fn((n, n_dof), |(p, i)| f(&b.points[p])[i])
        };
        let stable = b
            .points
            .iter()
            .map(|p| p.stable)
            .collect::<Option<Vec<bool>>>()
            .filter(|_| n > 0)
            .map(Array1::from);
        let floquet = b
            .points
            .iter()
            .map(|p| p.floquet_exponents.clone())
            .collect::<Option<Vec<_>>>()
            .filter(|v| n > 0 && v.iter().all(|e| e.len() == v[0].len()))
            .map(|v| {
                let m = v[0].len();
                Array2::from_shape_fn((n, m), |(p, j)| Complex64::new(v[p][j].0, v[p][j].1))
            });
        let mut settings = BTreeMap::new();
        if let Ok(v) = serde_json::to_value(&b.hbm) {
            flatten_settings("hbm", &v, &mut settings);
        }
        if let Ok(v) = serde_json::to_value(&b.continuation) {
            flatten_settings("continuation", &v, &mut settings);
        }
        settings.remove("hbm_harmonics");
        settings.remove("hbm_samples");
        if let Ok(v) = serde_json::to_value(&b.termination) {
            if v.as_object().is_some_and(|o| o.len() > 1) {
                settings.insert("termination_detail".into(), AttrValue::Text(v.to_string()));
            }
        }
        if let Some(note) = &b.stability_note {
            settings.insert("stability_note".into(), AttrValue::Text(note.clone()));
        }
        settings.insert("wall_time_s".into(), AttrValue::Float(b.wall_time_s));
        settings.insert(
            "total_newton_iterations".into(),
            AttrValue::Int(b.total_newton_iterations as i64),
        );
        BranchRecord {
            omega: Array1::from_iter(b.points.iter().map(|p| p.omega)),
            excitation_scale: (b.continuation.parameter == Parameter::Amplitude)
                .then(|| Array1::from_iter(b.points.iter().map(|p| p.lambda))),
            coefficients,
            amplitude: per_dof(&|p| &p.amplitude),
            peak: per_dof(&|p| &p.peak),
            stable,
            floquet_exponents: floquet,
            newton_iterations: Array1::from_iter(
                b.points
                    .iter()
                    .map(|p| p.newton_iterations.min(u32::MAX as usize) as u32),
            ),
            residual_norm: Array1::from_iter(b.points.iter().map(|p| p.residual_norm)),
            step_size: Some(Array1::from_iter(b.points.iter().map(|p| p.step))),
            folds: b
                .folds
                .iter()
                .map(|f| BranchMarker {
                    point_index: f.index as u64,
                    omega: f.omega,
                    amplitude: f.amplitude.clone(),
                    kind: "fold".into(),
                    becomes_stable: None,
                })
                .collect(),
            stability_changes: b
                .stability_changes
                .iter()
                .map(|s| {
                    // Interpolated amplitude between the two points that bracket the change.
                    let i = s.index.min(n.saturating_sub(1));
                    let j = i.saturating_sub(1);
                    let amp = (0..n_dof)
                        .map(|d| 0.5 * (b.points[i].amplitude[d] + b.points[j].amplitude[d]))
                        .collect();
                    BranchMarker {
                        point_index: s.index as u64,
                        omega: s.omega,
                        amplitude: amp,
                        kind: bifurcation_name(&s.kind).into(),
                        becomes_stable: Some(s.becomes_stable),
                    }
                })
                .collect(),
            harmonics: h as u32,
            samples: b.hbm.samples as u32,
            termination: termination_name(&b.termination).into(),
            dof_names: None,
            settings,
        }
    }
}

/// One column of a [`PointTable`]: a value per branch point and object, (n_points, n_objects).
#[derive(Clone, Debug, PartialEq)]
pub struct PointColumn {
    pub name: String,
    pub values: Array2<f64>,
    pub units: String,
    pub description: String,
}

/// Per-point results of a branch for a set of named objects (saddles, lashings, cargo items), stored as a
/// child group `group` of the branch with a `names` attribute and one dataset per column.
#[derive(Clone, Debug, PartialEq)]
pub struct PointTable {
    pub group: String,
    pub names: Vec<String>,
    pub columns: Vec<PointColumn>,
}

impl BranchRecord {
    /// Saves the branch as a single-object file (as [`Record::save`]) with `tables` as child groups of the
    /// root. Atomic.
    pub fn save_with_tables(
        &self,
        path: impl AsRef<std::path::Path>,
        tables: &[PointTable],
    ) -> Result<()> {
        self.validate()?;
        let n = self.omega.len();
        for t in tables {
            if t.group.is_empty() || ["folds", "stability_changes"].contains(&t.group.as_str()) {
                return Err(invalid(
                    "tables.group",
                    format!("'{}' is not a free group name", t.group),
                ));
            }
            for c in &t.columns {
                check_shape(
                    &format!("{}/{}", t.group, c.name),
                    c.values.shape(),
                    &[n, t.names.len()],
                )?;
            }
        }
        crate::atomic::write_atomic(path, |file| {
            crate::record::tag_root(file)?;
            crate::record::tag(file, Self::KIND)?;
            self.write_body(file)?;
            for t in tables {
                let g = create_group(file, &t.group)?;
                set_str_list(&g, "names", &t.names)?;
                for c in &t.columns {
                    write_ds(&g, &c.name, &c.values, &c.units, &c.description)?;
                }
            }
            Ok(())
        })
    }

    /// Reads the tables `groups` written by [`Self::save_with_tables`].
    pub fn load_tables(
        path: impl AsRef<std::path::Path>,
        groups: &[&str],
    ) -> Result<Vec<PointTable>> {
        let file = crate::atomic::open_read(path)?;
        groups
            .iter()
            .map(|name| {
                let g = open_group(&file, name)?;
                let names = get_str_list(&g, "names")?;
                let mut columns = Vec::new();
                for ds in g
                    .member_names()
                    .map_err(|e| invalid(name.to_string(), e.to_string()))?
                {
                    let d = g
                        .dataset(&ds)
                        .map_err(|e| invalid(format!("{name}/{ds}"), e.to_string()))?;
                    columns.push(PointColumn {
                        values: read_ds::<f64, Ix2>(&g, &ds)?,
                        units: get_str(&d, "units")?,
                        description: get_str(&d, "description").unwrap_or_default(),
                        name: ds,
                    });
                }
                Ok(PointTable {
                    group: name.to_string(),
                    names,
                    columns,
                })
            })
            .collect()
    }
}
