//! Sea-fastening design search (the thesis' design flow chart, fig. 6.25, automated): for a cargo on its
//! vessel, one or more sea states and the limits of Table 6.13 (largest saddle force, largest bending
//! stress), find the layout with the fewest saddles that meets both limits in every sea state, and among
//! those the lowest largest saddle force; report every evaluated design and the Pareto front.
//!
//! Variables per number of saddles n: the saddles' stiffness k (log scale), the span (the outer saddles at
//! a L and (1 - a) L of the cargo, the others evenly between, edit::place_saddles) and optionally the
//! lashing pretension (log scale). For every n in ascending order: a grid over the variables (the responses
//! are non-smooth in them: saddles open and close), then Nelder-Mead (argmin) from the best grid point on
//! the penalised objective F_max / F_lim + P (sum of the relative limit violations), in the variables
//! scaled to [0, 1]. The search stops at the first n with a feasible design after refining it, unless
//! `all_counts` asks for every n (for the Pareto front over n).

use crate::edit::{cargo_saddles, place_saddles, saddle_at, set_path};
use crate::{Result, StudyError};
use argmin::core::{CostFunction, Executor};
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use shipcargo_coupled::CoupledModel;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Range {
    pub from: f64,
    pub to: f64,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SeaState {
    pub omega: f64,
    pub amplitude: f64,
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Largest saddle force per item, N (Table 6.13: 7 MN).
    pub saddle_force: f64,
    /// Largest bending stress of the cargo, Pa (Table 6.13: 20 MPa).
    pub bending_stress: f64,
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SearchFile {
    /// Numbers of saddles to try, ascending.
    pub saddles: Vec<usize>,
    /// Per-saddle stiffness range, N/m (log scale).
    pub stiffness: Range,
    /// Outer saddle position as a fraction a of the cargo length (saddles from a L to (1 - a) L); absent:
    /// the base scenario's outer saddles.
    pub span: Option<Range>,
    /// Pretension range of every lashing, N (log scale); absent: the base scenario's.
    pub lashing_pretension: Option<Range>,
    /// Grid points per variable (default 9).
    pub grid: Option<usize>,
    /// Nelder-Mead iterations of the refinement (default 40; 0: grid only).
    pub iterations: Option<usize>,
    /// Search every number of saddles, not only up to the first feasible one.
    #[serde(default)]
    pub all_counts: bool,
}

/// The design file (docs/study-schema.md, design search).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DesignFile {
    pub base: String,
    /// The cargo whose saddles are designed (optional with one cargo).
    pub cargo: Option<String>,
    /// "two-way" | "one-way" (default: the scenario's).
    pub mode: Option<String>,
    pub limits: Limits,
    /// Sea states every design must meet the limits in (default: the scenario's [waves]).
    #[serde(default)]
    pub sea_state: Vec<SeaState>,
    pub search: SearchFile,
}

/// One evaluated design.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Design {
    pub saddles: usize,
    /// Per-saddle stiffness, N/m.
    pub stiffness: f64,
    /// Outer saddle positions on the cargo, m.
    pub first: f64,
    pub last: f64,
    pub lashing_pretension: Option<f64>,
    /// Largest saddle force over saddles and sea states, N; largest bending stress, Pa (NaN: failed).
    pub saddle_force_max: f64,
    pub bending_stress_max: f64,
    pub feasible: bool,
    /// "grid" or "refined".
    pub stage: String,
    /// Why the design could not be evaluated (a non-converged solve), if so.
    pub error: Option<String>,
}

#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct DesignResult {
    /// The feasible design with the fewest saddles and then the lowest largest saddle force (None: no
    /// design in the search box meets the limits).
    pub chosen: Option<Design>,
    /// Non-dominated designs in (number of saddles, F_max, sigma_max), feasible ones only.
    pub pareto: Vec<Design>,
    pub evaluations: Vec<Design>,
    pub wall_time_s: f64,
}

/// A parsed design search with its base scenario.
#[derive(Debug, Clone)]
pub struct DesignSearch {
    pub file: DesignFile,
    pub base_path: PathBuf,
    base: toml::Table,
    cargo: String,
    cargo_length: f64,
    /// The base's outer saddles as fractions of the cargo length.
    base_span: (f64, f64),
    sea_states: Vec<SeaState>,
}

fn bad(field: &str, m: impl Into<String>) -> StudyError {
    StudyError::input(field, m)
}

fn check_range(field: &str, r: &Range, positive: bool) -> Result<()> {
    if !(r.from.is_finite() && r.to.is_finite() && r.to >= r.from) {
        return Err(bad(
            field,
            format!(
                "from = {} and to = {} must be finite with to >= from",
                r.from, r.to
            ),
        ));
    }
    if positive && r.from <= 0.0 {
        return Err(bad(
            field,
            format!("from = {} must be > 0 (log scale)", r.from),
        ));
    }
    Ok(())
}

impl DesignSearch {
    pub fn from_path(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| bad("design", format!("{}: cannot read: {e}", path.display())))?;
        let file: DesignFile = toml::from_str(&text).map_err(|e| {
            bad(
                "design",
                format!("{}: {}", path.display(), e.message().replace('\n', " ")),
            )
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Self::new(file, dir)
    }

    pub fn new(file: DesignFile, dir: &Path) -> Result<Self> {
        let base_path = dir.join(&file.base);
        let base_text = std::fs::read_to_string(&base_path)
            .map_err(|e| bad("base", format!("{}: cannot read: {e}", base_path.display())))?;
        let base: toml::Table = toml::from_str(&base_text)
            .map_err(|e| bad("base", format!("{}: {}", base_path.display(), e.message())))?;
        let l = &file.limits;
        for (f, v) in [
            ("limits.saddle_force", l.saddle_force),
            ("limits.bending_stress", l.bending_stress),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(f, format!("{v} must be a positive number")));
            }
        }
        let s = &file.search;
        if s.saddles.is_empty() || s.saddles.iter().any(|&n| n < 2) {
            return Err(bad("search.saddles", "give numbers of saddles, each >= 2"));
        }
        if s.saddles.windows(2).any(|w| w[1] <= w[0]) {
            return Err(bad("search.saddles", "must be ascending"));
        }
        check_range("search.stiffness", &s.stiffness, true)?;
        if let Some(r) = &s.span {
            check_range("search.span", r, false)?;
            if !(r.from > 0.0 && r.to < 0.5) {
                return Err(bad(
                    "search.span",
                    format!("fractions {}..{} must lie in (0, 0.5)", r.from, r.to),
                ));
            }
        }
        if let Some(r) = &s.lashing_pretension {
            check_range("search.lashing_pretension", r, true)?;
            let lashings = base
                .get("lashing")
                .and_then(|v| v.as_array())
                .map_or(0, |a| a.len());
            if lashings == 0 {
                return Err(bad(
                    "search.lashing_pretension",
                    "the base scenario has no [[lashing]]",
                ));
            }
        }
        if s.grid == Some(0) {
            return Err(bad("search.grid", "must be at least 1"));
        }
        if let Some(m) = &file.mode {
            if m != "two-way" && m != "one-way" {
                return Err(bad(
                    "mode",
                    format!("'{m}': expected \"two-way\" or \"one-way\""),
                ));
            }
        }
        // the cargo and its saddles (sorted by position)
        let (cargo, saddles, _) = cargo_saddles(&base, file.cargo.as_deref(), "cargo")?;
        let cargo_length = base
            .get("beam")
            .and_then(|v| v.as_array())
            .and_then(|a| {
                a.iter()
                    .find(|b| b.get("name").and_then(|n| n.as_str()) == Some(cargo.as_str()))
            })
            .and_then(|b| b.get("length"))
            .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
            .ok_or_else(|| {
                bad(
                    "cargo",
                    format!("no [[beam]] '{cargo}' with a length in the base scenario"),
                )
            })?;
        let (lo, hi) = (
            saddle_at(&saddles[0]).expect("checked"),
            saddle_at(&saddles[saddles.len() - 1]).expect("checked"),
        );
        let sea_states = if file.sea_state.is_empty() {
            let w = base
                .get("waves")
                .and_then(|v| v.as_table())
                .ok_or_else(|| {
                    bad(
                        "sea_state",
                        "give [[sea_state]] (omega, amplitude) or a [waves] table in the base",
                    )
                })?;
            let num = |k: &str| {
                w.get(k)
                    .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
                    .ok_or_else(|| bad("sea_state", format!("the base's [waves] has no {k}")))
            };
            vec![SeaState {
                omega: num("omega")?,
                amplitude: num("amplitude")?,
            }]
        } else {
            file.sea_state.clone()
        };
        for (i, s) in sea_states.iter().enumerate() {
            if !(s.omega.is_finite()
                && s.omega > 0.0
                && s.amplitude.is_finite()
                && s.amplitude >= 0.0)
            {
                return Err(bad(
                    &format!("sea_state[{i}]"),
                    format!(
                        "omega = {} must be > 0 and amplitude = {} >= 0",
                        s.omega, s.amplitude
                    ),
                ));
            }
        }
        Ok(DesignSearch {
            file,
            base_path,
            base,
            cargo,
            cargo_length,
            base_span: (lo / cargo_length, hi / cargo_length),
            sea_states,
        })
    }

    /// Positions of the outer saddles (m on the cargo) for span fraction `a` (None: the base's).
    fn span_at(&self, a: Option<f64>) -> (f64, f64) {
        match a {
            Some(a) => (a * self.cargo_length, (1.0 - a) * self.cargo_length),
            None => (
                self.base_span.0 * self.cargo_length,
                self.base_span.1 * self.cargo_length,
            ),
        }
    }

    /// Evaluates one design in every sea state (nonlinear model).
    pub fn evaluate(
        &self,
        n: usize,
        k: f64,
        a: Option<f64>,
        pretension: Option<f64>,
        stage: &str,
    ) -> Design {
        let (first, last) = self.span_at(a);
        let mut d = Design {
            saddles: n,
            stiffness: k,
            first,
            last,
            lashing_pretension: pretension,
            saddle_force_max: f64::NAN,
            bending_stress_max: f64::NAN,
            feasible: false,
            stage: stage.into(),
            error: None,
        };
        let outcome = (|| -> std::result::Result<(f64, f64), String> {
            let mut t = self.base.clone();
            place_saddles(
                &mut t,
                Some(&self.cargo),
                n,
                Some(first),
                Some(last),
                "design",
            )
            .map_err(|e| e.to_string())?;
            set_path(
                &mut t,
                "saddle.*.stiffness",
                toml::Value::Float(k),
                "design",
            )
            .map_err(|e| e.to_string())?;
            if let Some(p) = pretension {
                set_path(
                    &mut t,
                    "lashing.*.pretension",
                    toml::Value::Float(p),
                    "design",
                )
                .map_err(|e| e.to_string())?;
            }
            t.insert("linear".into(), toml::Value::Boolean(false));
            if let Some(m) = &self.file.mode {
                t.insert("mode".into(), toml::Value::String(m.clone()));
            }
            let s = crate::runner::parse_scenario(&t, "design", &self.base_path)?;
            let m = CoupledModel::from_scenario(&s).map_err(|e| e.to_string())?;
            let ci = m
                .cargo
                .iter()
                .position(|c| c.beam == self.cargo)
                .unwrap_or(0);
            let (mut f, mut sig) = (0.0f64, 0.0f64);
            for ss in &self.sea_states {
                let r = shipcargo_coupled::run(&m, ss.omega, ss.amplitude)
                    .map_err(|e| e.to_string())?;
                for sd in &r.saddles {
                    f = f.max(sd.force_max);
                }
                sig = sig.max(r.cargo[ci].max_bending_stress.unwrap_or(f64::NAN));
            }
            Ok((f, sig))
        })();
        match outcome {
            Ok((f, s)) => {
                d.saddle_force_max = f;
                d.bending_stress_max = s;
                d.feasible =
                    f <= self.file.limits.saddle_force && s <= self.file.limits.bending_stress;
            }
            Err(e) => d.error = Some(e),
        }
        d
    }

    /// The penalised objective (module documentation): smaller is better, feasible designs below 1 + ...
    fn merit(&self, d: &Design) -> f64 {
        let l = &self.file.limits;
        if !(d.saddle_force_max.is_finite() && d.bending_stress_max.is_finite()) {
            return 1e6;
        }
        let f = d.saddle_force_max / l.saddle_force;
        let s = d.bending_stress_max / l.bending_stress;
        f + 100.0 * ((f - 1.0).max(0.0) + (s - 1.0).max(0.0))
    }

    /// Runs the search on `jobs` threads; `progress(evaluations so far)` after every batch.
    pub fn run(&self, jobs: usize, progress: &(dyn Fn(usize) + Sync)) -> Result<DesignResult> {
        let t0 = std::time::Instant::now();
        let s = &self.file.search;
        let g = s.grid.unwrap_or(9);
        let lin = |r: &Range, i: usize| {
            if g == 1 {
                0.5 * (r.from + r.to)
            } else {
                r.from + (r.to - r.from) * i as f64 / (g - 1) as f64
            }
        };
        let log = |r: &Range, i: usize| {
            if g == 1 {
                (0.5 * (r.from.ln() + r.to.ln())).exp()
            } else {
                (r.from.ln() + (r.to.ln() - r.from.ln()) * i as f64 / (g - 1) as f64).exp()
            }
        };
        let spans: Vec<Option<f64>> = match &s.span {
            Some(r) => (0..g).map(|i| Some(lin(r, i))).collect(),
            None => vec![None],
        };
        let pre: Vec<Option<f64>> = match &s.lashing_pretension {
            Some(r) => (0..g).map(|i| Some(log(r, i))).collect(),
            None => vec![None],
        };
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(jobs.max(1))
            .build()
            .map_err(|e| bad("jobs", e.to_string()))?;
        let mut all: Vec<Design> = Vec::new();
        for &n in &s.saddles {
            let mut points = Vec::new();
            for i in 0..g {
                for a in &spans {
                    for p in &pre {
                        points.push((log(&s.stiffness, i), *a, *p));
                    }
                }
            }
            let grid: Vec<Design> = pool.install(|| {
                points
                    .par_iter()
                    .map(|&(k, a, p)| self.evaluate(n, k, a, p, "grid"))
                    .collect()
            });
            all.extend(grid.iter().cloned());
            progress(all.len());
            let best = grid
                .iter()
                .filter(|d| d.error.is_none())
                .min_by(|x, y| self.merit(x).total_cmp(&self.merit(y)))
                .cloned();
            let iterations = s.iterations.unwrap_or(40);
            if let (Some(b), true) = (best, iterations > 0) {
                let refined = self.refine(n, &b, iterations)?;
                all.extend(refined);
                progress(all.len());
            }
            if !s.all_counts && all.iter().any(|d| d.saddles == n && d.feasible) {
                break;
            }
        }
        let chosen = all
            .iter()
            .filter(|d| d.feasible)
            .min_by(|x, y| {
                x.saddles
                    .cmp(&y.saddles)
                    .then(x.saddle_force_max.total_cmp(&y.saddle_force_max))
            })
            .cloned();
        let feasible: Vec<&Design> = all.iter().filter(|d| d.feasible).collect();
        let dominates = |x: &Design, y: &Design| {
            let (a, b) = (
                [x.saddles as f64, x.saddle_force_max, x.bending_stress_max],
                [y.saddles as f64, y.saddle_force_max, y.bending_stress_max],
            );
            a.iter().zip(&b).all(|(p, q)| p <= q) && a.iter().zip(&b).any(|(p, q)| p < q)
        };
        let mut pareto: Vec<Design> = feasible
            .iter()
            .filter(|d| !feasible.iter().any(|o| dominates(o, d)))
            .map(|d| (*d).clone())
            .collect();
        pareto.sort_by(|x, y| {
            x.saddles
                .cmp(&y.saddles)
                .then(x.saddle_force_max.total_cmp(&y.saddle_force_max))
        });
        pareto.dedup_by(|x, y| {
            x.saddles == y.saddles
                && x.saddle_force_max == y.saddle_force_max
                && x.bending_stress_max == y.bending_stress_max
        });
        Ok(DesignResult {
            chosen,
            pareto,
            evaluations: all,
            wall_time_s: t0.elapsed().as_secs_f64(),
        })
    }

    /// Nelder-Mead from `start` in the unit cube of the variables (log k, span, log pretension); every
    /// evaluated design is returned.
    fn refine(&self, n: usize, start: &Design, iterations: usize) -> Result<Vec<Design>> {
        let s = &self.file.search;
        let unit = |r: &Range, v: f64, logscale: bool| -> f64 {
            if r.to == r.from {
                return 0.5;
            }
            if logscale {
                (v.ln() - r.from.ln()) / (r.to.ln() - r.from.ln())
            } else {
                (v - r.from) / (r.to - r.from)
            }
        };
        let mut x0 = vec![unit(&s.stiffness, start.stiffness, true)];
        if let Some(r) = &s.span {
            x0.push(unit(r, start.first / self.cargo_length, false));
        }
        if let (Some(r), Some(p)) = (&s.lashing_pretension, start.lashing_pretension) {
            x0.push(unit(r, p, true));
        }
        let dim = x0.len();
        // initial simplex: the start and a step of 0.1 of the box along each variable (inwards)
        let mut simplex = vec![x0.clone()];
        for j in 0..dim {
            let mut v = x0.clone();
            v[j] = if v[j] + 0.1 <= 1.0 {
                v[j] + 0.1
            } else {
                v[j] - 0.1
            };
            simplex.push(v);
        }
        let evaluated = std::sync::Mutex::new(Vec::new());
        let problem = Objective {
            search: self,
            n,
            evaluated: &evaluated,
        };
        let solver = NelderMead::new(simplex)
            .with_sd_tolerance(1e-4)
            .map_err(|e| bad("search", format!("Nelder-Mead: {e}")))?;
        let res = Executor::new(problem, solver)
            .configure(|st| st.max_iters(iterations as u64))
            .run()
            .map_err(|e| bad("search", format!("Nelder-Mead: {e}")))?;
        drop(res);
        Ok(evaluated.into_inner().unwrap_or_else(|e| e.into_inner()))
    }

    /// The design at unit-cube coordinates `x` (clamped to the box).
    fn at_unit(&self, n: usize, x: &[f64]) -> Design {
        let s = &self.file.search;
        let c = |v: f64| v.clamp(0.0, 1.0);
        let from_unit_log =
            |r: &Range, u: f64| (r.from.ln() + (r.to.ln() - r.from.ln()) * c(u)).exp();
        let k = from_unit_log(&s.stiffness, x[0]);
        let mut j = 1;
        let a = s.span.as_ref().map(|r| {
            let v = r.from + (r.to - r.from) * c(x[j]);
            j += 1;
            v
        });
        let p = s
            .lashing_pretension
            .as_ref()
            .map(|r| from_unit_log(r, x[j]));
        self.evaluate(n, k, a, p, "refined")
    }
}

struct Objective<'a> {
    search: &'a DesignSearch,
    n: usize,
    evaluated: &'a std::sync::Mutex<Vec<Design>>,
}

impl CostFunction for Objective<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Self::Param) -> std::result::Result<f64, argmin::core::Error> {
        let d = self.search.at_unit(self.n, x);
        // outside the box: the clamped design plus the distance, so the simplex comes back
        let outside: f64 = x.iter().map(|v| (v - v.clamp(0.0, 1.0)).abs()).sum();
        let m = self.search.merit(&d) + 10.0 * outside;
        self.evaluated
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(d);
        Ok(m)
    }
}
