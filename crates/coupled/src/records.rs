//! Labelled HDF5 records of a run, a sweep and the coupled modes (docs/store.md): named dimensions (DOF,
//! harmonic, time, saddle, lashing, stopper, cargo, x along each beam, point, mode) that xarray reads, and
//! the physical results as variables over them.
//!
//! The per-object results are taken from the JSON summary ([`summary_json`]) field by field: every scalar of
//! a saddle (lashing, stopper, cargo) entry becomes a variable over `saddle`, every per-harmonic array one
//! over (`saddle`, `harmonic`); the `hull` object's scalars and arrays likewise; a `loading` object (and any
//! other object at the top level) becomes a group of attributes. A field added to the summary therefore
//! lands in the record as it is, and the record equals the JSON to round-off by construction.

use crate::assembly::{Contact, CoupledModel};
use crate::modes::CoupledMode;
use crate::output::{summary_json, sweep_json};
use crate::run::{BeamResult, RunResult};
use crate::scenario::ScenarioSource;
use crate::sweep::SweepResult;
use serde_json::{Map, Value};
use shipcargo_beam::Dof;
use shipcargo_hbm::{FourierBasis, Harmonics};
use shipcargo_store::ndarray::{Array1, Array2, Array3, ArrayD, IxDyn};
use shipcargo_store::num_complex::Complex64;
use shipcargo_store::{
    AttrValue, BranchMarker, BranchRecord, Coordinates, LabelledRecord, SolutionRecord, Variable,
};
use std::collections::BTreeMap;

/// Kind of a run record.
pub const RUN_KIND: &str = "coupled_run";
/// Kind of a sweep record.
pub const SWEEP_KIND: &str = "coupled_sweep";
/// Kind of a modes record.
pub const MODES_KIND: &str = "coupled_modes";

const HARMONIC_CONVENTION: &str = "k = 0..H; a signal is x(t) = sum_k (x_cos[k] cos(k omega t) + \
    x_sin[k] sin(k omega t)) with x_sin[0] = 0; complex amplitude X_k = x_cos[k] - i x_sin[k], \
    x(t) = Re(sum_k X_k exp(+i k omega t))";

/// Per-object groups of the summary: JSON key, dimension, variable prefix.
const GROUPS: &[(&str, &str, &str)] = &[
    ("saddles", "saddle", "saddle"),
    ("lashings", "lashing", "lashing"),
    ("stoppers", "stopper", "stopper"),
    ("cargo", "cargo", "cargo"),
];

/// Top-level summary keys written as variables or attributes by the writers themselves.
const HANDLED: &[&str] = &[
    "saddles",
    "lashings",
    "stoppers",
    "cargo",
    "hull",
    "static",
    "newton",
    "omega",
    "amplitude",
    "stable",
    "critical_exponent",
    "floquet_exponents",
];

fn units_of(field: &str) -> &'static str {
    let f = field;
    if f.contains("fraction") {
        "1"
    } else if f.contains("dissipation") {
        "J"
    } else if f.contains("slip_per_cycle") || f.contains("axial_displacement") {
        "m"
    } else if f.contains("stress") {
        "Pa"
    } else if f.ends_with("_at") {
        "m"
    } else if f.contains("moment") {
        "N m"
    } else if f.contains("force") {
        "N"
    } else if f.contains("gap") || f.contains("deflection") || f.contains("heave") {
        "m"
    } else if f.contains("pitch") {
        "rad"
    } else {
        ""
    }
}

fn description_of(prefix: &str, field: &str) -> String {
    let known = match field {
        "force_max" => {
            "largest contact force over the period, per item (compression / tension positive)"
        }
        "force_min" => "smallest contact force over the period, per item",
        "force_mean" => "mean contact force over the period, per item",
        "force_cos" | "force_sin" => {
            "Fourier coefficients of the contact force per item (harmonic convention)"
        }
        "gap_max" => "largest opening over the period (m, positive open, zero at first contact)",
        "gap_min" => "smallest opening over the period",
        "gap_cos" | "gap_sin" => "Fourier coefficients of the opening (harmonic convention)",
        "open_fraction" => "share of the period without contact force",
        "deflection_max" | "deflection_min" => {
            "deflection of the saddle's support (deck minus saddle node), NaN without a saddle node"
        }
        "deflection_cos" | "deflection_sin" => {
            "Fourier coefficients of the support deflection, NaN without a saddle node"
        }
        "friction_force_max" | "friction_force_min" => {
            "friction force on the cargo over the period (N per item, +x forward), NaN without friction"
        }
        "friction_force_cos" | "friction_force_sin" => {
            "Fourier coefficients of the friction force on the cargo (harmonic convention)"
        }
        "stick_fraction" => "share of the period the cargo sticks to the saddle, NaN without friction",
        "slip_fraction" => "share of the period the cargo slips on the saddle, NaN without friction",
        "slip_per_cycle" => "total travel of the slip over a period (m), NaN without friction",
        "dissipation_per_cycle" => "energy the friction dissipates over a period (J per item)",
        "axial_displacement_max" | "axial_displacement_min" => {
            "the cargo's axial displacement relative to the deck at the saddle (m, +x forward)"
        }
        "axial_displacement_cos" | "axial_displacement_sin" => {
            "Fourier coefficients of the cargo's axial displacement relative to the deck"
        }
        "max_abs_moment" => "largest |M| over the period and the beam, per item",
        "max_abs_moment_at" => {
            "where the largest |M| occurs (m on the beam; database axes for the hull)"
        }
        "max_bending_stress" => "M c / I at the largest |M| (NaN without a fibre distance)",
        "max_deflection" => "largest deflection relative to the chord through the beam's ends",
        "heave_cos" | "heave_sin" => "heave at the database reference point (harmonic convention)",
        "pitch_cos" | "pitch_sin" => "pitch at the database reference point, bow down positive",
        _ => "",
    };
    if known.is_empty() {
        format!("the run summary's {prefix} field '{field}'")
    } else {
        known.to_string()
    }
}

/// A JSON value as a number: null is NaN, a bool is 1 / 0.
fn num(v: &Value) -> f64 {
    match v {
        Value::Number(n) => n.as_f64().unwrap_or(f64::NAN),
        Value::Bool(b) => f64::from(u8::from(*b)),
        _ => f64::NAN,
    }
}

fn array(shape: &[usize], data: Vec<f64>) -> ArrayD<f64> {
    ArrayD::from_shape_vec(IxDyn(shape), data).expect("shape and data agree")
}

fn numbers(v: Vec<f64>) -> Coordinates {
    Coordinates::Numbers(v)
}

/// A dimension/variable name from a beam name: letters, digits and '_' kept, the rest '_'.
fn sanitize(name: &str) -> String {
    name.chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect()
}

/// Attributes of a JSON object, nested objects flattened as `outer_inner`, arrays as JSON text.
fn flatten(prefix: &str, v: &Map<String, Value>, out: &mut BTreeMap<String, AttrValue>) {
    for (k, x) in v {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}_{k}")
        };
        match x {
            Value::Number(n) => {
                let a = match n.as_i64() {
                    Some(i) if !n.is_f64() => AttrValue::Int(i),
                    _ => AttrValue::Float(n.as_f64().unwrap_or(f64::NAN)),
                };
                out.insert(key, a);
            }
            Value::Bool(b) => {
                out.insert(key, AttrValue::Bool(*b));
            }
            Value::String(s) => {
                out.insert(key, AttrValue::Text(s.clone()));
            }
            Value::Null => {
                out.insert(key, AttrValue::Float(f64::NAN));
            }
            Value::Array(_) => {
                out.insert(key, AttrValue::Text(x.to_string()));
            }
            Value::Object(o) => flatten(&key, o, out),
        }
    }
}

/// The shared frame of a run or a sweep: `lead` is the point dimension of a sweep (None for a run), the
/// summaries one per point.
struct Frame<'a> {
    rec: LabelledRecord,
    points: &'a [Value],
    lead: Option<&'static str>,
    h: usize,
}

impl Frame<'_> {
    fn lead_dims<'b>(&self, rest: &[&'b str]) -> Vec<&'b str> {
        let mut d: Vec<&str> = self.lead.into_iter().collect();
        d.extend_from_slice(rest);
        d
    }

    fn lead_shape(&self, rest: &[usize]) -> Vec<usize> {
        let mut s: Vec<usize> = self
            .lead
            .map(|_| vec![self.points.len()])
            .unwrap_or_default();
        s.extend_from_slice(rest);
        s
    }

    /// A variable from `f(point summary)`: one value (or `width` values over `dims`) per point.
    fn per_point(
        &mut self,
        name: &str,
        dims: &[&str],
        width: &[usize],
        units: &str,
        description: &str,
        f: impl Fn(&Value) -> Vec<f64>,
    ) {
        let mut data = Vec::new();
        for p in self.points {
            let v = f(p);
            debug_assert_eq!(v.len(), width.iter().product::<usize>());
            data.extend(v);
        }
        let dims = self.lead_dims(dims);
        let shape = self.lead_shape(width);
        self.rec.var(Variable::numbers(
            name,
            &dims,
            array(&shape, data),
            units,
            description,
        ));
    }

    /// Saddles, lashings, stoppers and cargo: one variable per summary field (module documentation).
    fn objects(&mut self) {
        let h1 = self.h + 1;
        let Some(first) = self.points.first().cloned() else {
            return;
        };
        for &(key, dim, prefix) in GROUPS {
            let Some(items) = first[key].as_array().filter(|a| !a.is_empty()) else {
                continue;
            };
            let names: Vec<String> = items
                .iter()
                .map(|o| o["name"].as_str().unwrap_or_default().to_string())
                .collect();
            let m = names.len();
            let what = match dim {
                "cargo" => "cargo beam (per item of its count)",
                "saddle" => "saddle (forces per item of a count, compression positive)",
                "lashing" => "lashing (forces tension positive)",
                _ => "axial stopper (compression positive)",
            };
            self.rec.dim(
                dim,
                Coordinates::Texts(names),
                "",
                &format!("name of the {what}"),
            );
            // fields in the order of the first entry, then any later ones
            let mut fields: Vec<String> = Vec::new();
            for o in items {
                for k in o.as_object().into_iter().flat_map(|o| o.keys()) {
                    if k != "name" && !fields.contains(k) {
                        fields.push(k.clone());
                    }
                }
            }
            for field in fields {
                let harmonic = items.iter().any(|o| o[&field].is_array());
                let is_text = items.iter().all(|o| o[&field].is_string());
                if is_text {
                    continue;
                }
                let name = format!("{prefix}_{field}");
                let units = units_of(&field);
                let mut desc = description_of(prefix, &field);
                if harmonic {
                    desc = format!("{desc}; over harmonic: {HARMONIC_CONVENTION}");
                    self.per_point(&name, &[dim, "harmonic"], &[m, h1], units, &desc, |p| {
                        let mut v = vec![f64::NAN; m * h1];
                        for (j, o) in p[key].as_array().into_iter().flatten().enumerate().take(m) {
                            for (k, x) in o[&field].as_array().into_iter().flatten().enumerate() {
                                if k < h1 {
                                    v[j * h1 + k] = num(x);
                                }
                            }
                        }
                        v
                    });
                } else {
                    self.per_point(&name, &[dim], &[m], units, &desc, |p| {
                        let mut v = vec![f64::NAN; m];
                        for (j, o) in p[key].as_array().into_iter().flatten().enumerate().take(m) {
                            v[j] = num(&o[&field]);
                        }
                        v
                    });
                }
            }
        }
        // the static state
        for (key, dim) in [("saddles", "saddle"), ("stoppers", "stopper")] {
            let Some(items) = first["static"][key].as_array().filter(|a| !a.is_empty()) else {
                continue;
            };
            let m = items.len();
            if !self.rec.dims.iter().any(|d| d.name == dim) {
                continue;
            }
            self.per_point(
                &format!("static_{dim}_force"),
                &[dim],
                &[m],
                "N",
                "contact force of the static state (gravity, buoyancy, pretension, clearances), per item",
                |p| {
                    (0..m)
                        .map(|j| num(&p["static"][key][j]["force"]))
                        .collect()
                },
            );
        }
        // the hull at the reference point and its bending
        if let Some(hull) = first["hull"].as_object() {
            for (field, v) in hull {
                let name = format!("hull_{field}");
                let units = units_of(field);
                let desc = description_of("hull", field);
                if v.is_array() {
                    let desc = format!("{desc}; over harmonic: {HARMONIC_CONVENTION}");
                    let f = field.clone();
                    self.per_point(&name, &["harmonic"], &[h1], units, &desc, move |p| {
                        let mut out = vec![f64::NAN; h1];
                        for (k, x) in p["hull"][&f].as_array().into_iter().flatten().enumerate() {
                            if k < h1 {
                                out[k] = num(x);
                            }
                        }
                        out
                    });
                } else if !v.is_string() {
                    let f = field.clone();
                    self.per_point(&name, &[], &[], units, &desc, move |p| {
                        vec![num(&p["hull"][&f])]
                    });
                }
            }
        }
    }
}

/// Dimensions and coordinates of the DOFs of `m` (`n` DOFs): names, beam, position, component.
fn dof_axes(m: &CoupledModel, names: Vec<String>, rec: &mut LabelledRecord) {
    let asm = m.cargo_assembly();
    let n = names.len();
    let mut beam = Vec::with_capacity(n);
    let mut position = Vec::with_capacity(n);
    let mut component = Vec::with_capacity(n);
    for (g, name) in names.iter().enumerate() {
        match asm.dofs.describe(g) {
            Some((b, node, d)) if g < asm.dofs.len() => {
                beam.push(asm.dofs.beams[b].name.clone());
                position.push(asm.dofs.beams[b].x[node]);
                component.push(d.name().to_string());
            }
            _ => {
                // a one-way base: "base NAME:w"
                let (b, c) = name.rsplit_once(':').unwrap_or((name.as_str(), ""));
                beam.push(b.to_string());
                position.push(f64::NAN);
                component.push(c.to_string());
            }
        }
    }
    rec.dim(
        "dof",
        Coordinates::Texts(names),
        "",
        "degree of freedom: beam:x:component (x in m on the beam's axis), or base NAME:component",
    );
    rec.var(
        Variable::texts("dof_beam", "dof", beam, "beam (or one-way base) of the DOF")
            .as_coordinate(),
    );
    rec.var(
        Variable::numbers(
            "dof_position",
            &["dof"],
            array(&[n], position),
            "m",
            "x of the DOF's node on its beam's axis (NaN for a one-way base)",
        )
        .as_coordinate(),
    );
    rec.var(
        Variable::texts(
            "dof_component",
            "dof",
            component,
            "u (axial, m), w (vertical, m, up positive) or theta (rotation, rad, ~ dw/dx)",
        )
        .as_coordinate(),
    );
}

/// The `coefficient` dimension of the raw DOF coefficients: Q0, Qc1, Qs1, ..., QcH, QsH.
fn coefficient_axis(h: usize, rec: &mut LabelledRecord) {
    let mut labels = vec!["Q0".to_string()];
    let mut k = vec![0.0];
    let mut part = vec!["cos".to_string()];
    for i in 1..=h {
        labels.push(format!("Qc{i}"));
        labels.push(format!("Qs{i}"));
        k.extend([i as f64, i as f64]);
        part.extend(["cos".to_string(), "sin".to_string()]);
    }
    let nb = Harmonics::new(h).n_coef();
    rec.dim(
        "coefficient",
        Coordinates::Texts(labels),
        "",
        "harmonic coefficient of a DOF, [Q0, Qc1, Qs1, ..., QcH, QsH]: q(t) = Q0 + sum_k (Qc_k cos(k omega t) + Qs_k sin(k omega t))",
    );
    rec.var(
        Variable::numbers(
            "coefficient_harmonic",
            &["coefficient"],
            array(&[nb], k),
            "1",
            "harmonic k of the coefficient",
        )
        .as_coordinate(),
    );
    rec.var(
        Variable::texts("coefficient_part", "coefficient", part, "cos or sin part").as_coordinate(),
    );
}

fn harmonic_axis(h: usize, rec: &mut LabelledRecord) {
    rec.dim(
        "harmonic",
        numbers((0..=h).map(|k| k as f64).collect()),
        "1",
        &format!("harmonic number; *_cos / *_sin pairs: {HARMONIC_CONVENTION}"),
    );
}

/// Root attributes shared by runs and sweeps, and the top-level objects of the summary (`loading`, ...)
/// as attribute groups, its other scalars as attributes.
fn summary_attrs(
    summary: &Value,
    rec: &mut LabelledRecord,
    scenario: Option<&ScenarioSource>,
    scalars: bool,
) {
    if let Some(s) = scenario {
        rec.attrs
            .insert("scenario_path".into(), AttrValue::Text(s.path.clone()));
        rec.attrs
            .insert("scenario".into(), AttrValue::Text(s.text.clone()));
    }
    rec.attrs.insert(
        "harmonic_convention".into(),
        AttrValue::Text(HARMONIC_CONVENTION.into()),
    );
    let Some(obj) = summary.as_object() else {
        return;
    };
    for (k, v) in obj {
        if HANDLED.contains(&k.as_str()) {
            continue;
        }
        match v {
            Value::Object(o) => {
                let mut attrs = BTreeMap::new();
                flatten("", o, &mut attrs);
                rec.groups.insert(k.clone(), attrs);
            }
            other if scalars => {
                let mut m = Map::new();
                m.insert(k.clone(), other.clone());
                flatten("", &m, &mut rec.attrs);
            }
            _ => {}
        }
    }
}

/// Adds the moment envelope of a beam along its own `x_...` dimension.
fn envelope(rec: &mut LabelledRecord, b: &BeamResult, dim: &str, prefix: &str, what: &str) {
    let n = b.x.len();
    rec.dim(
        dim,
        numbers(b.x.clone()),
        "m",
        &format!("node positions of {what}"),
    );
    for (name, v, d) in [
        (
            "moment_mean",
            &b.moment_mean,
            "mean bending moment over the period",
        ),
        (
            "moment_max",
            &b.moment_max,
            "largest bending moment over the period",
        ),
        (
            "moment_min",
            &b.moment_min,
            "smallest bending moment over the period",
        ),
    ] {
        rec.var(Variable::numbers(
            format!("{prefix}_{name}"),
            &[dim],
            array(&[n], v.clone()),
            "N m",
            format!("{d} along {what} (sagging positive, per item)"),
        ));
    }
}

/// Distinct `x_...` dimension names for the beams, the hull first (`x_hull`).
fn beam_dims(names: &[String]) -> Vec<String> {
    let mut used = vec!["x_hull".to_string()];
    names
        .iter()
        .map(|n| {
            let mut d = format!("x_{}", sanitize(n));
            let mut i = 1;
            while used.contains(&d) {
                d = format!("x_{}_{i}", sanitize(n));
                i += 1;
            }
            used.push(d.clone());
            d
        })
        .collect()
}

/// Forces (per item) and openings of `contacts` at the `ns` samples of one period.
fn contact_series(r: &RunResult, contacts: &[Contact], ns: usize) -> (Vec<f64>, Vec<f64>) {
    let h = r.harmonics;
    let nb = Harmonics::new(h).n_coef();
    let n = r.coefficients.len() / nb;
    let mut force = Vec::with_capacity(contacts.len() * ns);
    let mut gap = Vec::with_capacity(contacts.len() * ns);
    // the contact coordinate's harmonics, then sampled: exact contact law, not a series of the force
    for c in contacts {
        let mut g = vec![0.0; nb];
        for &(i, w) in &c.terms {
            for (b, gb) in g.iter_mut().enumerate() {
                *gb += w * r.coefficients[b * n + i];
            }
        }
        for j in 0..ns {
            let tau = std::f64::consts::TAU * j as f64 / ns as f64;
            let (mut x, mut xdot) = (g[0], 0.0);
            for k in 1..=h {
                let (s, co) = (k as f64 * tau).sin_cos();
                x += g[Harmonics::cos(k)] * co + g[Harmonics::sin(k)] * s;
                xdot += k as f64 * r.omega * (g[Harmonics::sin(k)] * co - g[Harmonics::cos(k)] * s);
            }
            force.push(c.force(x, xdot, r.linear) / c.count as f64);
            gap.push(c.gap - x);
        }
    }
    (force, gap)
}

/// max_t |q_i(t)| over a period per DOF row of (n, 2H+1) coefficients, sampled 16 times per period of the
/// highest harmonic by inverse FFT.
fn peaks(coef: &Array2<f64>, h: usize) -> Array1<f64> {
    let nb = Harmonics::new(h).n_coef();
    let basis = FourierBasis::new(h, (16 * nb).next_power_of_two()).expect("valid basis");
    let mut x = vec![0.0; basis.samples()];
    let mut c = vec![0.0; nb];
    Array1::from_shape_fn(coef.nrows(), |i| {
        for (b, v) in c.iter_mut().enumerate() {
            *v = coef[(i, b)];
        }
        basis.synthesize(&c, &mut x);
        x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
    })
}

/// The run as the store's HDF5 solution record (all DOF harmonics, DOF names, the summary as an attribute).
pub fn solution_record(m: &CoupledModel, r: &RunResult) -> SolutionRecord {
    let n = r.coefficients.len() / Harmonics::new(r.harmonics).n_coef();
    solution_record_named(m.dof_names(n), r)
}

fn solution_record_named(names: Vec<String>, r: &RunResult) -> SolutionRecord {
    let n = r.coefficients.len() / (2 * r.harmonics + 1);
    let nb = 2 * r.harmonics + 1;
    let coef = Array2::from_shape_fn((n, nb), |(i, b)| r.coefficients[b * n + i]);
    let amplitude = Array1::from_shape_fn(n, |i| coef[(i, 1)].hypot(coef[(i, 2)]));
    let peak = peaks(&coef, r.harmonics);
    let mut settings = BTreeMap::new();
    settings.insert(
        "mode".into(),
        AttrValue::Text(if r.one_way { "one-way" } else { "two-way" }.into()),
    );
    settings.insert("linear".into(), AttrValue::Bool(r.linear));
    settings.insert("wave_amplitude".into(), AttrValue::Float(r.amplitude));
    settings.insert(
        "summary_json".into(),
        AttrValue::Text(summary_json(r).to_string()),
    );
    SolutionRecord {
        omega: r.omega,
        coefficients: coef,
        amplitude,
        peak,
        converged: r.converged,
        newton_iterations: r.newton.map_or(0, |n| n.iterations as u32),
        residual_norm: r.newton.map_or(0.0, |n| n.residual_norm),
        stable: r.stable,
        floquet_exponents: r
            .floquet_exponents
            .as_ref()
            .map(|e| Array1::from_iter(e.iter().map(|&(re, im)| Complex64::new(re, im)))),
        harmonics: r.harmonics as u32,
        samples: r.samples as u32,
        dof_names: Some(names),
        settings,
    }
}

/// The sweep as the store's branch (all DOF harmonics per point, folds, stability) with the per-point
/// tables beside it.
pub fn sweep_record(m: &CoupledModel, s: &SweepResult) -> BranchRecord {
    let np = s.points.len();
    let h = s.points.first().map_or(0, |r| r.harmonics);
    let nb = Harmonics::new(h).n_coef();
    let n = s.points.first().map_or(0, |r| r.coefficients.len() / nb);
    let coefficients =
        Array3::from_shape_fn((np, n, nb), |(p, i, b)| s.points[p].coefficients[b * n + i]);
    let amplitude = Array2::from_shape_fn((np, n), |(p, i)| {
        coefficients[(p, i, 1)].hypot(coefficients[(p, i, 2)])
    });
    let mut peak = Array2::zeros((np, n));
    for p in 0..np {
        let c = Array2::from_shape_fn((n, nb), |(i, b)| coefficients[(p, i, b)]);
        peak.row_mut(p).assign(&peaks(&c, h));
    }
    let stable: Option<Vec<bool>> = s.points.iter().map(|r| r.stable).collect();
    let floquet: Option<Vec<Vec<(f64, f64)>>> = s.floquet_exponents.iter().cloned().collect();
    // the reduced Hill method selects a varying number of exponents per point: pad with NaN
    let width = floquet
        .as_ref()
        .map_or(0, |f| f.iter().map(|e| e.len()).max().unwrap_or(0));
    let floquet = floquet.filter(|_| np > 0 && width > 0);
    let marker =
        |index: usize, omega: f64, kind: &str, becomes_stable: Option<bool>| BranchMarker {
            point_index: index as u64,
            omega,
            amplitude: (0..n)
                .map(|i| {
                    if index < np {
                        amplitude[(index, i)]
                    } else {
                        0.0
                    }
                })
                .collect(),
            kind: kind.into(),
            becomes_stable,
        };
    let folds = s
        .folds
        .iter()
        .map(|f| marker(f.index, f.omega, "fold", None))
        .collect();
    let stability_changes = s
        .stability_changes
        .iter()
        .map(|c| marker(c.index, c.omega, &c.kind, Some(c.becomes_stable)))
        .collect();
    let settings = sweep_settings(s);
    BranchRecord {
        omega: Array1::from_iter(s.points.iter().map(|r| r.omega)),
        excitation_scale: Some(Array1::from_iter(s.points.iter().map(|r| r.amplitude))),
        coefficients,
        amplitude,
        peak,
        stable: stable.filter(|_| np > 0).map(Array1::from),
        floquet_exponents: floquet.map(|f| {
            Array2::from_shape_fn((np, width), |(p, j)| {
                f[p].get(j).map_or(Complex64::new(f64::NAN, f64::NAN), |e| {
                    Complex64::new(e.0, e.1)
                })
            })
        }),
        newton_iterations: Array1::from_iter(
            s.points
                .iter()
                .map(|r| r.newton.map_or(0, |nr| nr.iterations as u32)),
        ),
        residual_norm: Array1::from_iter(
            s.points
                .iter()
                .map(|r| r.newton.map_or(0.0, |nr| nr.residual_norm)),
        ),
        step_size: Some(Array1::from(s.steps.clone())),
        folds,
        stability_changes,
        harmonics: h as u32,
        samples: s.points.first().map_or(0, |r| r.samples) as u32,
        termination: s
            .termination
            .clone()
            .unwrap_or_else(|| "reached end value".into()),
        dof_names: Some(m.dof_names(n)),
        settings,
    }
}

/// The settings of a sweep as record attributes (mode, variant, parameter and range, wall time, notes).
fn sweep_settings(s: &SweepResult) -> BTreeMap<String, AttrValue> {
    let mut settings = BTreeMap::new();
    let text = |v: &str| AttrValue::Text(v.into());
    let first = s.points.first();
    settings.insert(
        "mode".into(),
        text(if first.is_some_and(|r| r.one_way) {
            "one-way"
        } else {
            "two-way"
        }),
    );
    settings.insert(
        "linear".into(),
        AttrValue::Bool(first.is_some_and(|r| r.linear)),
    );
    settings.insert("sweep_parameter".into(), text(s.parameter.name()));
    settings.insert("sweep_from".into(), AttrValue::Float(s.settings.from));
    settings.insert("sweep_to".into(), AttrValue::Float(s.settings.to));
    settings.insert("sweep_step".into(), AttrValue::Float(s.settings.step));
    settings.insert("wall_time_s".into(), AttrValue::Float(s.wall_time_s));
    if let Some(note) = &s.stability_note {
        settings.insert("stability_note".into(), text(note));
    }
    settings
}

/// The labelled record of one run (docs/store.md, `coupled_run`).
pub fn run_record(m: &CoupledModel, r: &RunResult) -> LabelledRecord {
    let scenario = m.source.as_ref();
    let summary = summary_json(r);
    let h = r.harmonics;
    let n = r.coefficients.len() / Harmonics::new(h).n_coef();
    let names = m.dof_names(n);
    let sol = solution_record_named(names.clone(), r);
    let mut rec = LabelledRecord {
        kind: RUN_KIND.into(),
        ..Default::default()
    };
    summary_attrs(&summary, &mut rec, scenario, true);
    rec.attrs.insert(
        "newton_iterations".into(),
        AttrValue::Int(r.newton.map_or(0, |nr| nr.iterations as i64)),
    );
    rec.attrs.insert(
        "residual_norm".into(),
        AttrValue::Float(r.newton.map_or(0.0, |nr| nr.residual_norm)),
    );
    rec.attrs
        .insert("direct_solve".into(), AttrValue::Bool(r.newton.is_none()));
    rec.attrs
        .insert("summary_json".into(), AttrValue::Text(summary.to_string()));

    dof_axes(m, names, &mut rec);
    coefficient_axis(h, &mut rec);
    harmonic_axis(h, &mut rec);
    let ns = r.samples.max(1);
    let period = std::f64::consts::TAU / r.omega;
    rec.dim(
        "time",
        numbers((0..ns).map(|j| period * j as f64 / ns as f64).collect()),
        "s",
        "one period at the harmonic balance solve's time samples",
    );
    rec.var(Variable::scalar(
        "omega",
        r.omega,
        "rad/s",
        "wave (excitation) frequency",
    ));
    rec.var(Variable::scalar(
        "wave_amplitude",
        r.amplitude,
        "m",
        "wave amplitude",
    ));
    rec.var(Variable::scalar(
        "period",
        period,
        "s",
        "wave period 2 pi / omega",
    ));
    rec.var(Variable::scalar(
        "stable",
        r.stable.map_or(f64::NAN, |b| f64::from(u8::from(b))),
        "1",
        "Hill stability: 1 stable, 0 unstable, NaN not computed",
    ));
    let (cre, cim) = r.critical_exponent.unwrap_or((f64::NAN, f64::NAN));
    rec.var(Variable::scalar(
        "critical_exponent_real",
        cre,
        "1/s",
        "real part of the Floquet exponent with the largest real part (NaN: not computed)",
    ));
    rec.var(Variable::scalar(
        "critical_exponent_imag",
        cim,
        "1/s",
        "imaginary part of that exponent",
    ));
    if let Some(e) = r.floquet_exponents.as_ref().filter(|e| !e.is_empty()) {
        rec.dim(
            "exponent",
            numbers((0..e.len()).map(|i| i as f64).collect()),
            "1",
            "Floquet exponent number (Hill's method, reduced basis); x ~ exp(s t), stable when every Re s < 0",
        );
        for (name, part, re) in [
            ("floquet_exponent_real", "real", true),
            ("floquet_exponent_imag", "imaginary", false),
        ] {
            rec.var(Variable::numbers(
                name,
                &["exponent"],
                array(
                    &[e.len()],
                    e.iter().map(|z| if re { z.0 } else { z.1 }).collect(),
                ),
                "1/s",
                format!("{part} part of the Floquet exponents"),
            ));
        }
    }
    rec.var(Variable::numbers(
        "coefficients",
        &["dof", "coefficient"],
        sol.coefficients.into_dyn(),
        "m | rad",
        "harmonic coefficients of every DOF (m for u and w, rad for theta)",
    ));
    rec.var(Variable::numbers(
        "amplitude",
        &["dof"],
        sol.amplitude.into_dyn(),
        "m | rad",
        "fundamental amplitude sqrt(Qc1^2 + Qs1^2) per DOF",
    ));
    rec.var(Variable::numbers(
        "peak",
        &["dof"],
        sol.peak.into_dyn(),
        "m | rad",
        "max over one period of |q(t)| with all harmonics, per DOF",
    ));

    let mut frame = Frame {
        rec,
        points: std::slice::from_ref(&summary),
        lead: None,
        h,
    };
    frame.objects();
    let mut rec = frame.rec;
    // saddle, lashing and stopper forces and openings over the period, from the contact laws
    for (contacts, dim) in [
        (&m.saddles, "saddle"),
        (&m.lashings, "lashing"),
        (&m.stoppers, "stopper"),
    ] {
        if contacts.is_empty() || !rec.dims.iter().any(|d| d.name == dim) {
            continue;
        }
        let (force, gap) = contact_series(r, contacts, ns);
        let k = contacts.len();
        rec.var(Variable::numbers(
            format!("{dim}_force"),
            &[dim, "time"],
            array(&[k, ns], force),
            "N",
            "contact force over one period, per item, from the contact law at the DOF motion",
        ));
        rec.var(Variable::numbers(
            format!("{dim}_gap"),
            &[dim, "time"],
            array(&[k, ns], gap),
            "m",
            "opening over one period (positive open, zero at first contact)",
        ));
    }
    // moment envelopes along each cargo beam and the hull; the hull's at midship
    let names: Vec<String> = r.cargo.iter().map(|b| b.name.clone()).collect();
    for (b, dim) in r.cargo.iter().zip(beam_dims(&names)) {
        let prefix = format!("cargo_{}", &dim[2..]);
        envelope(
            &mut rec,
            b,
            &dim,
            &prefix,
            &format!("the cargo beam '{}' (m on the beam)", b.name),
        );
    }
    if let Some(hb) = &r.hull {
        envelope(&mut rec, hb, "x_hull", "hull", "the hull (database axes)");
        if let Some(v) = m.vessel() {
            let mid = 0.5 * v.assembly.dofs.beams[v.hull].length - v.settings.origin;
            let i = (0..hb.x.len())
                .min_by(|&a, &b| (hb.x[a] - mid).abs().total_cmp(&(hb.x[b] - mid).abs()))
                .unwrap_or(0);
            for (name, val, d) in [
                ("hull_midship_moment_mean", hb.moment_mean[i], "mean"),
                ("hull_midship_moment_max", hb.moment_max[i], "largest"),
                ("hull_midship_moment_min", hb.moment_min[i], "smallest"),
            ] {
                let mut var = Variable::scalar(
                    name,
                    val,
                    "N m",
                    &format!(
                        "{d} hull bending moment over the period at midship (sagging positive)"
                    ),
                );
                var.attrs.insert("x".into(), AttrValue::Float(hb.x[i]));
                rec.var(var);
            }
        }
    }
    rec
}

/// The labelled record of a sweep (docs/store.md, `coupled_sweep`).
pub fn sweep_labelled(m: &CoupledModel, s: &SweepResult) -> LabelledRecord {
    let scenario = m.source.as_ref();
    let summaries: Vec<Value> = s.points.iter().map(summary_json).collect();
    let np = s.points.len();
    let h = s.points.first().map_or(0, |r| r.harmonics);
    let nb = Harmonics::new(h).n_coef();
    let n = s.points.first().map_or(0, |r| r.coefficients.len() / nb);
    // harmonic-major per point -> (point, dof, coefficient)
    let mut coefficients = Vec::with_capacity(np * n * nb);
    for r in &s.points {
        for i in 0..n {
            coefficients.extend((0..nb).map(|b| r.coefficients[b * n + i]));
        }
    }
    let amplitude: Vec<f64> = (0..np * n)
        .map(|pi| coefficients[pi * nb + 1].hypot(coefficients[pi * nb + 2]))
        .collect();
    let mut rec = LabelledRecord {
        kind: SWEEP_KIND.into(),
        ..Default::default()
    };
    if let Some(first) = summaries.first() {
        summary_attrs(first, &mut rec, scenario, false);
    } else if let Some(sc) = scenario {
        summary_attrs(&Value::Null, &mut rec, Some(sc), false);
    }
    for (k, v) in sweep_settings(s) {
        rec.attrs.insert(k, v);
    }
    rec.attrs.insert(
        "termination".into(),
        AttrValue::Text(
            s.termination
                .clone()
                .unwrap_or_else(|| "reached end value".into()),
        ),
    );
    rec.attrs
        .insert("harmonics".into(), AttrValue::Int(h as i64));
    rec.attrs.insert(
        "samples".into(),
        AttrValue::Int(s.points.first().map_or(0, |r| r.samples) as i64),
    );
    rec.attrs
        .insert("complete".into(), AttrValue::Bool(s.complete()));
    rec.attrs.insert(
        "sweep_json".into(),
        AttrValue::Text(sweep_json(s).to_string()),
    );
    rec.dim(
        "point",
        numbers((0..np).map(|i| i as f64).collect()),
        "1",
        "point of the sweep, in continuation order (omega and wave_amplitude are its coordinates)",
    );
    rec.var(
        Variable::numbers(
            "omega",
            &["point"],
            array(&[np], s.points.iter().map(|r| r.omega).collect()),
            "rad/s",
            "wave frequency of the point",
        )
        .as_coordinate(),
    );
    rec.var(
        Variable::numbers(
            "wave_amplitude",
            &["point"],
            array(&[np], s.points.iter().map(|r| r.amplitude).collect()),
            "m",
            "wave amplitude of the point",
        )
        .as_coordinate(),
    );
    dof_axes(m, m.dof_names(n), &mut rec);
    coefficient_axis(h, &mut rec);
    harmonic_axis(h, &mut rec);
    rec.var(Variable::numbers(
        "coefficients",
        &["point", "dof", "coefficient"],
        array(&[np, n, nb], coefficients),
        "m | rad",
        "harmonic coefficients of every DOF per point",
    ));
    rec.var(Variable::numbers(
        "amplitude",
        &["point", "dof"],
        array(&[np, n], amplitude),
        "m | rad",
        "fundamental amplitude sqrt(Qc1^2 + Qs1^2)",
    ));
    let per = |name: &str, v: Vec<f64>, units: &str, d: &str| {
        Variable::numbers(name, &["point"], array(&[np], v), units, d)
    };
    rec.var(per(
        "stable",
        s.points
            .iter()
            .map(|r| r.stable.map_or(f64::NAN, |b| f64::from(u8::from(b))))
            .collect(),
        "1",
        "Hill stability: 1 stable, 0 unstable, NaN not computed",
    ));
    rec.var(per(
        "critical_exponent_real",
        s.points
            .iter()
            .map(|r| r.critical_exponent.map_or(f64::NAN, |e| e.0))
            .collect(),
        "1/s",
        "largest real part of the Floquet exponents (NaN: not computed)",
    ));
    rec.var(per(
        "converged",
        s.points
            .iter()
            .map(|r| f64::from(u8::from(r.converged)))
            .collect(),
        "1",
        "1 when the point's solve met its tolerance",
    ));
    rec.var(per(
        "newton_iterations",
        s.points
            .iter()
            .map(|r| r.newton.map_or(0.0, |nr| nr.iterations as f64))
            .collect(),
        "1",
        "corrector iterations of the point",
    ));
    rec.var(per(
        "residual_norm",
        s.points
            .iter()
            .map(|r| r.newton.map_or(0.0, |nr| nr.residual_norm))
            .collect(),
        "N",
        "norm of the harmonic balance residual at convergence",
    ));
    if s.steps.len() == np {
        rec.var(per(
            "step_size",
            s.steps.clone(),
            "1",
            "arc-length step (scaled space) that produced the point",
        ));
    }
    let width = s
        .points
        .iter()
        .filter_map(|r| r.floquet_exponents.as_ref().map(|e| e.len()))
        .max()
        .unwrap_or(0);
    if width > 0 {
        rec.dim(
            "exponent",
            numbers((0..width).map(|i| i as f64).collect()),
            "1",
            "Floquet exponent number; the reduced Hill method finds a varying number per point: NaN-padded; x ~ exp(s t), stable when every Re s < 0",
        );
        for (name, part, re) in [
            ("floquet_exponent_real", "real", true),
            ("floquet_exponent_imag", "imaginary", false),
        ] {
            let mut data = vec![f64::NAN; np * width];
            for (p, r) in s.points.iter().enumerate() {
                for (j, e) in r.floquet_exponents.iter().flatten().enumerate() {
                    data[p * width + j] = if re { e.0 } else { e.1 };
                }
            }
            rec.var(Variable::numbers(
                name,
                &["point", "exponent"],
                array(&[np, width], data),
                "1/s",
                format!("{part} part of the Floquet exponents per point (NaN-padded)"),
            ));
        }
    }
    // folds and stability changes
    let nf = s.folds.len();
    rec.dim(
        "fold",
        numbers((0..nf).map(|i| i as f64).collect()),
        "1",
        "fold (turning point) of the branch",
    );
    rec.var(Variable::numbers(
        "fold_point",
        &["fold"],
        array(&[nf], s.folds.iter().map(|f| f.index as f64).collect()),
        "1",
        "point at or just after the fold",
    ));
    rec.var(Variable::numbers(
        "fold_omega",
        &["fold"],
        array(&[nf], s.folds.iter().map(|f| f.omega).collect()),
        "rad/s",
        "interpolated wave frequency of the fold",
    ));
    rec.var(Variable::numbers(
        "fold_wave_amplitude",
        &["fold"],
        array(&[nf], s.folds.iter().map(|f| f.amplitude).collect()),
        "m",
        "wave amplitude of the fold",
    ));
    let nc = s.stability_changes.len();
    rec.dim(
        "stability_change",
        numbers((0..nc).map(|i| i as f64).collect()),
        "1",
        "change of stability along the branch",
    );
    let sc = &s.stability_changes;
    rec.var(Variable::numbers(
        "stability_change_point",
        &["stability_change"],
        array(&[nc], sc.iter().map(|c| c.index as f64).collect()),
        "1",
        "point at or just after the change",
    ));
    rec.var(Variable::numbers(
        "stability_change_omega",
        &["stability_change"],
        array(&[nc], sc.iter().map(|c| c.omega).collect()),
        "rad/s",
        "wave frequency of the change",
    ));
    rec.var(Variable::numbers(
        "stability_change_becomes_stable",
        &["stability_change"],
        array(
            &[nc],
            sc.iter()
                .map(|c| f64::from(u8::from(c.becomes_stable)))
                .collect(),
        ),
        "1",
        "1: the branch becomes stable there, 0: it becomes unstable",
    ));
    rec.var(Variable::texts(
        "stability_change_kind",
        "stability_change",
        sc.iter().map(|c| c.kind.clone()).collect(),
        "fold | period_doubling | neimark_sacker",
    ));
    let mut frame = Frame {
        rec,
        points: &summaries,
        lead: Some("point"),
        h,
    };
    frame.objects();
    frame.rec
}

/// The labelled record of the coupled modes (docs/store.md, `coupled_modes`); `added_mass` says how the
/// added mass was taken (dry, frozen at a frequency, self-consistent).
pub fn modes_record(m: &CoupledModel, modes: &[CoupledMode], added_mass: &str) -> LabelledRecord {
    let mut rec = LabelledRecord {
        kind: MODES_KIND.into(),
        ..Default::default()
    };
    if let Some(s) = &m.source {
        summary_attrs(&Value::Null, &mut rec, Some(s), false);
    }
    rec.attrs.remove("harmonic_convention");
    rec.attrs
        .insert("added_mass".into(), AttrValue::Text(added_mass.into()));
    let nm = modes.len();
    let n = modes
        .first()
        .map_or(m.cargo_assembly().dofs.len(), |md| md.shape.len());
    rec.dim(
        "mode",
        numbers(modes.iter().map(|md| md.index as f64).collect()),
        "1",
        "mode number (ascending frequency)",
    );
    dof_axes(m, m.dof_names(n), &mut rec);
    let per = |name: &str, v: Vec<f64>, units: &str, d: &str| {
        Variable::numbers(name, &["mode"], array(&[nm], v), units, d)
    };
    rec.var(per(
        "omega",
        modes.iter().map(|md| md.omega).collect(),
        "rad/s",
        "natural circular frequency",
    ));
    rec.var(per(
        "frequency_hz",
        modes.iter().map(|md| md.frequency_hz).collect(),
        "Hz",
        "natural frequency",
    ));
    rec.var(per(
        "hull_energy_fraction",
        modes.iter().map(|md| md.hull_energy_fraction).collect(),
        "1",
        "share of the mode's kinetic energy (phi^T M phi) in the hull DOFs",
    ));
    rec.var(per(
        "iterations",
        modes.iter().map(|md| md.iterations as f64).collect(),
        "1",
        "fixed-point iterations of the self-consistent added mass (0 for dry and frozen)",
    ));
    rec.var(per(
        "converged",
        modes
            .iter()
            .map(|md| f64::from(u8::from(md.converged)))
            .collect(),
        "1",
        "1 when the mode's frequency converged",
    ));
    let mut shape = Vec::with_capacity(nm * n);
    for md in modes {
        shape.extend(md.shape.iter().take(n));
        shape.extend(std::iter::repeat_n(
            f64::NAN,
            n.saturating_sub(md.shape.len()),
        ));
    }
    rec.var(Variable::numbers(
        "mode_shape",
        &["mode", "dof"],
        array(&[nm, n], shape),
        "m | rad",
        "mass-normalised mode shape over every DOF",
    ));
    // vertical deflection w of each beam's nodes (the hull's in database axes)
    let asm = m.cargo_assembly();
    let vessel = m.vessel();
    let hull = vessel.map(|v| v.hull);
    let cargo: Vec<usize> = (0..asm.dofs.beams.len())
        .filter(|&b| Some(b) != hull)
        .collect();
    let names: Vec<String> = cargo
        .iter()
        .map(|&b| asm.dofs.beams[b].name.clone())
        .collect();
    let mut beams: Vec<(usize, String, String, f64)> = Vec::new();
    if let (Some(v), Some(hb)) = (vessel, hull) {
        beams.push((hb, "x_hull".into(), "hull".into(), v.settings.origin));
    }
    for (&b, dim) in cargo.iter().zip(beam_dims(&names)) {
        let prefix = format!("cargo_{}", &dim[2..]);
        beams.push((b, dim, prefix, 0.0));
    }
    for (b, dim, prefix, origin) in beams {
        let bd = &asm.dofs.beams[b];
        let nx = bd.x.len();
        let w: Vec<usize> = asm.dofs.beam_dofs(b, Dof::W);
        rec.dim(
            &dim,
            numbers(bd.x.iter().map(|x| x - origin).collect()),
            "m",
            &format!("node positions of the beam '{}'", bd.name),
        );
        let mut data = Vec::with_capacity(nm * nx);
        for md in modes {
            data.extend(
                w.iter()
                    .map(|&g| md.shape.get(g).copied().unwrap_or(f64::NAN)),
            );
        }
        rec.var(Variable::numbers(
            format!("{prefix}_shape_w"),
            &["mode", &dim],
            array(&[nm, nx], data),
            "m",
            format!(
                "vertical deflection w of the beam '{}' in each mode",
                bd.name
            ),
        ));
    }
    rec
}
