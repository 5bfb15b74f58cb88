//! What the front ends print of a run or a sweep: the JSON summary (docs/coupled.md, "Output"), the per-point
//! tables and the CSV of a sweep, shared by the CLI and the Python package. The HDF5 records are [`crate::records`].

use crate::run::{BeamResult, ContactResult, RunResult};
use crate::sweep::SweepResult;
use serde_json::{json, Value};
use shipcargo_store::ndarray::Array2;
use shipcargo_store::{PointColumn, PointTable};

fn contact_json(c: &ContactResult) -> Value {
    let mut v = json!({
        "name": c.name, "force_max": c.force_max, "force_min": c.force_min, "force_mean": c.force_mean,
        "force_cos": c.force_cos, "force_sin": c.force_sin,
        "damping_force_max": c.damping_force_max, "damping_force_min": c.damping_force_min,
        "gap_max": c.gap_max, "gap_min": c.gap_min,
        "gap_cos": c.gap_cos, "gap_sin": c.gap_sin, "open_fraction": c.open_fraction,
        "deflection_max": c.deflection_max, "deflection_min": c.deflection_min,
        "deflection_cos": c.deflection_cos, "deflection_sin": c.deflection_sin,
    });
    if let (Some(f), Some(o)) = (&c.friction, v.as_object_mut()) {
        for (k, x) in [
            ("friction_force_max", json!(f.force_max)),
            ("friction_force_min", json!(f.force_min)),
            ("friction_force_cos", json!(f.force_cos)),
            ("friction_force_sin", json!(f.force_sin)),
            ("stick_fraction", json!(f.stick_fraction)),
            ("slip_fraction", json!(f.slip_fraction)),
            ("slip_per_cycle", json!(f.slip_per_cycle)),
            ("dissipation_per_cycle", json!(f.dissipation_per_cycle)),
            ("axial_displacement_max", json!(f.axial_displacement_max)),
            ("axial_displacement_min", json!(f.axial_displacement_min)),
            ("axial_displacement_cos", json!(f.axial_displacement_cos)),
            ("axial_displacement_sin", json!(f.axial_displacement_sin)),
        ] {
            o.insert(k.into(), x);
        }
    }
    v
}

fn beam_json(b: &BeamResult) -> Value {
    json!({
        "name": b.name, "max_abs_moment": b.max_abs_moment, "max_abs_moment_at": b.max_abs_moment_at,
        "max_bending_stress": b.max_bending_stress, "max_deflection": b.max_deflection,
    })
}

/// The JSON summary of one run (docs/coupled.md, "Output").
pub fn summary_json(r: &RunResult) -> Value {
    json!({
        "mode": if r.one_way { "one-way" } else { "two-way" },
        "linear": r.linear,
        "omega": r.omega,
        "amplitude": r.amplitude,
        "harmonics": r.harmonics,
        "stable": r.stable,
        "critical_exponent": r.critical_exponent.map(|(re, im)| vec![re, im]),
        "floquet_exponents": r.floquet_exponents.as_ref().map(|e| e.iter().map(|&(re, im)| vec![re, im]).collect::<Vec<_>>()),
        "converged": r.converged,
        "samples": r.samples,
        "static": {
            "saddles": r.static_saddles.iter().map(|(n, f)| json!({"name": n, "force": f})).collect::<Vec<_>>(),
            "stoppers": r.static_stoppers.iter().map(|(n, f)| json!({"name": n, "force": f})).collect::<Vec<_>>(),
        },
        "saddles": r.saddles.iter().map(contact_json).collect::<Vec<_>>(),
        "lashings": r.lashings.iter().map(contact_json).collect::<Vec<_>>(),
        "stoppers": r.stoppers.iter().map(contact_json).collect::<Vec<_>>(),
        "cargo": r.cargo.iter().map(beam_json).collect::<Vec<_>>(),
        "hull": match &r.hull {
            Some(h) => json!({
                "heave_cos": r.heave_cos, "heave_sin": r.heave_sin,
                "pitch_cos": r.pitch_cos, "pitch_sin": r.pitch_sin,
                "max_abs_moment": h.max_abs_moment,
                "max_abs_moment_at": h.max_abs_moment_at,
            }),
            None => Value::Null,
        },
        "newton": match &r.newton {
            Some(n) => json!({"iterations": n.iterations, "residual_norm": n.residual_norm, "last_step_norm": n.last_step_norm}),
            None => json!({"iterations": 0, "residual_norm": 0.0, "direct": true}),
        },
        "loading": r.loading.as_ref().map(loading_json),
    })
}

/// The loading condition as JSON (docs/coupled.md, "Output"): flat numbers, the ballast distribution nested.
pub fn loading_json(l: &shipcargo_vessel::LoadingCondition) -> Value {
    serde_json::to_value(l).unwrap_or(Value::Null)
}

/// The JSON of a sweep: every point's run summary, the folds and the stability changes.
pub fn sweep_json(s: &SweepResult) -> Value {
    json!({
        "parameter": s.parameter.name(),
        "points": s.points.iter().map(summary_json).collect::<Vec<_>>(),
        "folds": s.folds.iter().map(|f| json!({"index": f.index, "omega": f.omega, "amplitude": f.amplitude})).collect::<Vec<_>>(),
        "stability_changes": s.stability_changes.iter().map(|c| json!({
            "index": c.index, "omega": c.omega, "amplitude": c.amplitude, "kind": c.kind,
            "becomes_stable": c.becomes_stable})).collect::<Vec<_>>(),
        "complete": s.complete(),
        "termination": s.termination,
        "stability_note": s.stability_note,
        "newton_iterations": s.newton_iterations,
        "wall_time_s": s.wall_time_s,
        "timings": s.timings,
    })
}

/// Per-point columns of a sweep, per group (saddles, lashings, cargo, hull): (name, unit, description,
/// value of one object at one point).
type Column<T> = (&'static str, &'static str, &'static str, fn(&T) -> f64);

const CONTACT_COLUMNS: &[Column<ContactResult>] = &[
    (
        "force_max",
        "N",
        "largest contact force over the period, per item",
        |c| c.force_max,
    ),
    (
        "force_min",
        "N",
        "smallest contact force over the period, per item",
        |c| c.force_min,
    ),
    ("force_mean", "N", "mean contact force, per item", |c| {
        c.force_mean
    }),
    (
        "force_amplitude",
        "N",
        "first-harmonic amplitude of the contact force",
        |c| c.force_cos[1].hypot(c.force_sin[1]),
    ),
    (
        "gap_max",
        "m",
        "largest opening over the period (positive open)",
        |c| c.gap_max,
    ),
    ("gap_min", "m", "smallest opening over the period", |c| {
        c.gap_min
    }),
    (
        "open_fraction",
        "1",
        "share of the period without contact force",
        |c| c.open_fraction,
    ),
];

const BEAM_COLUMNS: &[Column<BeamResult>] = &[
    (
        "max_abs_moment",
        "N m",
        "largest |M| over the period and the beam, per item",
        |b| b.max_abs_moment,
    ),
    (
        "max_abs_moment_at",
        "m",
        "where the largest |M| occurs, m on the beam",
        |b| b.max_abs_moment_at,
    ),
    (
        "max_bending_stress",
        "Pa",
        "M c / I at the largest |M| (NaN without a fibre distance)",
        |b| b.max_bending_stress.unwrap_or(f64::NAN),
    ),
    (
        "max_deflection",
        "m",
        "largest deflection relative to the chord through the ends",
        |b| b.max_deflection,
    ),
];

fn table<T>(
    group: &str,
    points: &[RunResult],
    objects: fn(&RunResult) -> Vec<&T>,
    name: fn(&T) -> String,
    columns: &[Column<T>],
) -> Option<PointTable> {
    let first = objects(points.first()?);
    if first.is_empty() {
        return None;
    }
    let names: Vec<String> = first.iter().map(|o| name(o)).collect();
    let m = names.len();
    Some(PointTable {
        group: group.into(),
        names,
        columns: columns
            .iter()
            .map(|(col, units, description, f)| PointColumn {
                name: (*col).into(),
                values: Array2::from_shape_fn(
                    (points.len(), m),
                    |(p, j)| f(objects(&points[p])[j]),
                ),
                units: (*units).into(),
                description: (*description).into(),
            })
            .collect(),
    })
}

/// The sweep's per-point tables: saddles, lashings, stoppers, cargo and hull.
pub fn sweep_tables(s: &SweepResult) -> Vec<PointTable> {
    let p = &s.points;
    let mut t: Vec<PointTable> = [
        table(
            "saddles",
            p,
            |r| r.saddles.iter().collect(),
            |c| c.name.clone(),
            CONTACT_COLUMNS,
        ),
        table(
            "lashings",
            p,
            |r| r.lashings.iter().collect(),
            |c| c.name.clone(),
            CONTACT_COLUMNS,
        ),
        table(
            "stoppers",
            p,
            |r| r.stoppers.iter().collect(),
            |c| c.name.clone(),
            CONTACT_COLUMNS,
        ),
        table(
            "cargo",
            p,
            |r| r.cargo.iter().collect(),
            |b| b.name.clone(),
            BEAM_COLUMNS,
        ),
        table(
            "hull",
            p,
            |r| r.hull.iter().collect(),
            |b| b.name.clone(),
            BEAM_COLUMNS,
        ),
    ]
    .into_iter()
    .flatten()
    .collect();
    if p.first().is_some_and(|r| r.heave_cos.len() > 1) {
        let amp = |c: &[f64], s: &[f64]| c[1].hypot(s[1]);
        let col = |name: &str, units: &str, description: &str, f: &dyn Fn(&RunResult) -> f64| {
            PointColumn {
                name: name.into(),
                values: Array2::from_shape_fn((p.len(), 1), |(i, _)| f(&p[i])),
                units: units.into(),
                description: description.into(),
            }
        };
        t.push(PointTable {
            group: "reference_point".into(),
            names: vec!["reference point".into()],
            columns: vec![
                col(
                    "heave_amplitude",
                    "m",
                    "first-harmonic heave at the database reference point",
                    &|r| amp(&r.heave_cos, &r.heave_sin),
                ),
                col(
                    "pitch_amplitude",
                    "rad",
                    "first-harmonic pitch (bow down positive)",
                    &|r| amp(&r.pitch_cos, &r.pitch_sin),
                ),
            ],
        });
    }
    t
}

/// One CSV row per point: omega, amplitude, stable, then every table column as `{group}.{name}.{column}`.
pub fn sweep_csv(s: &SweepResult) -> String {
    let tables = sweep_tables(s);
    let mut out = String::from("omega,amplitude,stable");
    for t in &tables {
        for c in &t.columns {
            for n in &t.names {
                out.push_str(&format!(",{}.{}.{}", t.group, n.replace(',', ";"), c.name));
            }
        }
    }
    out.push('\n');
    for (i, r) in s.points.iter().enumerate() {
        let stable = match r.stable {
            Some(true) => "true",
            Some(false) => "false",
            None => "",
        };
        out.push_str(&format!("{:.12e},{:.12e},{stable}", r.omega, r.amplitude));
        for t in &tables {
            for c in &t.columns {
                for j in 0..t.names.len() {
                    out.push_str(&format!(",{:.9e}", c.values[(i, j)]));
                }
            }
        }
        out.push('\n');
    }
    out
}
