//! The cases of a study: the outer product of the grids (first grid slowest), times the Monte Carlo
//! samples, times the run variants (mode x linear). Random draws depend on the seed only, so a resumed or
//! re-run study draws the same values.

use crate::config::{DistributionKind, GridFile, RandomFile, Scale, Study};
use rand::SeedableRng;
use rand_distr::{Distribution, LogNormal, Normal, Uniform};
use std::collections::BTreeMap;

/// One case: its name, the scenario values it sets (dotted path -> value) and where it sits in the study.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    pub index: usize,
    pub name: String,
    pub values: Vec<(String, toml::Value)>,
    /// Index along every grid axis.
    pub grid_index: Vec<usize>,
    /// Monte Carlo sample (None without `[[random]]`).
    pub sample: Option<usize>,
    /// Values of the further paths of grids with several `paths`: (grid, path, value).
    pub zipped: Vec<(usize, String, toml::Value)>,
    pub mode: Option<String>,
    pub linear: Option<bool>,
}

impl Case {
    /// The parameters as JSON (path -> value, plus mode, linear, sample), stored with the case.
    pub fn parameters(&self) -> serde_json::Value {
        let mut m = BTreeMap::new();
        let pairs = self.values.iter().map(|(p, v)| (p, v));
        for (p, v) in pairs.chain(self.zipped.iter().map(|(_, p, v)| (p, v))) {
            m.insert(p.clone(), toml_to_json(v));
        }
        if let Some(mo) = &self.mode {
            m.insert("mode".into(), serde_json::Value::from(mo.clone()));
        }
        if let Some(l) = self.linear {
            m.insert("linear".into(), serde_json::Value::from(l));
        }
        if let Some(s) = self.sample {
            m.insert("sample".into(), serde_json::Value::from(s));
        }
        serde_json::Value::Object(m.into_iter().collect())
    }
}

pub fn toml_to_json(v: &toml::Value) -> serde_json::Value {
    serde_json::to_value(v).unwrap_or(serde_json::Value::Null)
}

/// The values of one grid axis (with several `paths`: the first path's).
pub fn axis_values(g: &GridFile) -> Vec<toml::Value> {
    if let Some(v) = &g.values {
        if g.paths.is_some() {
            return v
                .iter()
                .map(|x| {
                    x.as_array()
                        .and_then(|a| a.first())
                        .cloned()
                        .expect("checked")
                })
                .collect();
        }
        return v.clone();
    }
    let (a, b, n) = (
        g.from.expect("checked"),
        g.to.expect("checked"),
        g.count.expect("checked"),
    );
    (0..n)
        .map(|i| {
            let f = if n == 1 {
                0.0
            } else {
                i as f64 / (n - 1) as f64
            };
            toml::Value::Float(match g.scale {
                Scale::Linear => a + (b - a) * f,
                Scale::Log => (a.ln() + (b.ln() - a.ln()) * f).exp(),
            })
        })
        .collect()
}

/// The values the further `paths` of a grid take at its point `i` (empty for a grid of one path).
pub fn zipped_values(g: &GridFile, i: usize) -> Vec<(String, toml::Value)> {
    match (&g.paths, &g.values) {
        (Some(p), Some(v)) => {
            let a = v[i].as_array().expect("checked");
            p.iter()
                .skip(1)
                .cloned()
                .zip(a.iter().skip(1).cloned())
                .collect()
        }
        _ => Vec::new(),
    }
}

/// The draws of one random entry.
pub fn draws(r: &RandomFile) -> Vec<f64> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(r.seed);
    let f = |o: Option<f64>| o.expect("checked");
    (0..r.samples)
        .map(|_| match r.distribution {
            DistributionKind::Uniform => Uniform::new(f(r.low), f(r.high))
                .expect("checked")
                .sample(&mut rng),
            DistributionKind::Normal => Normal::new(f(r.mean), f(r.std))
                .expect("checked")
                .sample(&mut rng),
            DistributionKind::Lognormal => LogNormal::new(f(r.mu), f(r.sigma))
                .expect("checked")
                .sample(&mut rng),
        })
        .collect()
}

fn variants(s: &Study) -> Vec<(Option<String>, Option<bool>)> {
    let modes: Vec<Option<String>> = s
        .file
        .run
        .mode
        .as_ref()
        .map_or(vec![None], |m| m.to_vec().into_iter().map(Some).collect());
    let lin: Vec<Option<bool>> = s
        .file
        .run
        .linear
        .as_ref()
        .map_or(vec![None], |m| m.to_vec().into_iter().map(Some).collect());
    let mut out = Vec::new();
    for m in &modes {
        for l in &lin {
            out.push((m.clone(), *l));
        }
    }
    out
}

/// Number of cases, without building them.
pub fn count(s: &Study) -> usize {
    let mut n: usize = 1;
    for g in &s.file.grid {
        let k = g.values.as_ref().map_or(g.count.unwrap_or(0), |v| v.len());
        n = n.saturating_mul(k);
    }
    if let Some(r) = s.file.random.first() {
        n = n.saturating_mul(r.samples);
    }
    n.saturating_mul(variants(s).len())
}

/// Every case of the study, in order.
pub fn expand(s: &Study) -> Vec<Case> {
    let axes: Vec<Vec<toml::Value>> = s.file.grid.iter().map(axis_values).collect();
    let random: Vec<Vec<f64>> = s.file.random.iter().map(draws).collect();
    let samples = s.file.random.first().map(|r| r.samples);
    let vars = variants(s);
    let n_grid: usize = axes.iter().map(|a| a.len()).product();
    let mut out = Vec::new();
    for gi in 0..n_grid {
        // row-major: the first grid varies slowest
        let mut idx = vec![0; axes.len()];
        let mut rest = gi;
        for (d, a) in axes.iter().enumerate().rev() {
            idx[d] = rest % a.len();
            rest /= a.len();
        }
        for sample in 0..samples.unwrap_or(1) {
            for (mode, linear) in &vars {
                let mut values: Vec<(String, toml::Value)> = s
                    .file
                    .grid
                    .iter()
                    .zip(&idx)
                    .zip(&axes)
                    .map(|((g, &i), a)| (g.path.clone(), a[i].clone()))
                    .collect();
                if samples.is_some() {
                    for (r, d) in s.file.random.iter().zip(&random) {
                        values.push((r.path.clone(), toml::Value::Float(d[sample])));
                    }
                }
                let zipped = s
                    .file
                    .grid
                    .iter()
                    .zip(&idx)
                    .enumerate()
                    .flat_map(|(gi, (g, &i))| {
                        zipped_values(g, i)
                            .into_iter()
                            .map(move |(p, v)| (gi, p, v))
                    })
                    .collect();
                let index = out.len();
                out.push(Case {
                    index,
                    name: format!("case-{index:06}"),
                    values,
                    grid_index: idx.clone(),
                    sample: samples.map(|_| sample),
                    zipped,
                    mode: mode.clone(),
                    linear: *linear,
                });
            }
        }
    }
    out
}
