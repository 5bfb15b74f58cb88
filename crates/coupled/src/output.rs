//! What the front ends print and store of a run: the JSON summary (docs/coupled.md, "Output") and the HDF5
//! solution record (docs/store.md), shared by the CLI and the Python package.

use crate::model::CoupledModel;
use crate::run::{BeamResult, ContactResult, RunResult};
use serde_json::{json, Value};
use shipcargo_store::ndarray::{Array1, Array2};
use shipcargo_store::{AttrValue, SolutionRecord};
use std::collections::BTreeMap;

fn contact_json(c: &ContactResult) -> Value {
    json!({
        "name": c.name, "force_max": c.force_max, "force_min": c.force_min, "force_mean": c.force_mean,
        "force_cos": c.force_cos, "force_sin": c.force_sin, "gap_max": c.gap_max, "gap_min": c.gap_min,
        "gap_cos": c.gap_cos, "gap_sin": c.gap_sin, "open_fraction": c.open_fraction,
    })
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
        "static": {"saddles": r.static_saddles.iter().map(|(n, f)| json!({"name": n, "force": f})).collect::<Vec<_>>()},
        "saddles": r.saddles.iter().map(contact_json).collect::<Vec<_>>(),
        "lashings": r.lashings.iter().map(contact_json).collect::<Vec<_>>(),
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
    })
}

/// The run as the store's HDF5 solution record (all DOF harmonics, DOF names, the summary as an attribute).
pub fn solution_record(m: &CoupledModel, r: &RunResult) -> SolutionRecord {
    let n = r.coefficients.len() / (2 * r.harmonics + 1);
    let nb = 2 * r.harmonics + 1;
    let coef = Array2::from_shape_fn((n, nb), |(i, b)| r.coefficients[b * n + i]);
    let amplitude = Array1::from_shape_fn(n, |i| coef[(i, 1)].hypot(coef[(i, 2)]));
    let ns = 64 * nb;
    let peak = Array1::from_shape_fn(n, |i| {
        (0..ns)
            .map(|j| {
                let t = std::f64::consts::TAU * j as f64 / ns as f64;
                let v = coef[(i, 0)]
                    + (1..=r.harmonics)
                        .map(|k| {
                            coef[(i, 2 * k - 1)] * (k as f64 * t).cos()
                                + coef[(i, 2 * k)] * (k as f64 * t).sin()
                        })
                        .sum::<f64>();
                v.abs()
            })
            .fold(0.0, f64::max)
    });
    let names = (0..n).map(|g| m.dof_name(g)).collect();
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
        converged: true,
        newton_iterations: r.newton.map_or(0, |n| n.iterations as u32),
        residual_norm: r.newton.map_or(0.0, |n| n.residual_norm),
        stable: r.stable,
        floquet_exponents: None,
        harmonics: r.harmonics as u32,
        samples: 0,
        dof_names: Some(names),
        settings,
    }
}
