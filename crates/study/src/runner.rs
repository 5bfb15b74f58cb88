//! Running the cases: the base scenario edited per case, the coupled model built and solved, the maxima a
//! sea-fastening study compares kept as arrays, and every case appended to the study file as it finishes.

use crate::cases::{expand, toml_to_json, Case};
use crate::config::{Analysis, Keep, Study};
use crate::edit::{place_saddles, set_path};
use crate::{Result, StudyError};
use rayon::prelude::*;
use shipcargo_coupled::{CoupledModel, RunResult, SweepSettings};
use shipcargo_store::ndarray::{ArrayD, IxDyn};
use shipcargo_store::{
    ArrayResult, AttrValue, Axis, CaseRecord, CaseResult, CaseStatus, Coordinates, StudyFile,
};
use std::collections::{BTreeMap, HashSet};
use std::path::Path;
use std::sync::Mutex;
use std::time::Instant;

/// The scenario text of a case: the base with the case's values, mode and variant set.
pub fn case_scenario(study: &Study, case: &Case) -> Result<toml::Table> {
    let mut t: toml::Table = toml::from_str(&study.base_text).map_err(|e| {
        StudyError::input(
            "base",
            format!("{}: {}", study.base_path.display(), e.message()),
        )
    })?;
    let n_grid = study.file.grid.len();
    for (i, (p, v)) in case.values.iter().enumerate() {
        // the values are the grids' in order, then the random entries'
        let entry = if i < n_grid {
            format!("grid[{i}] ({p})")
        } else {
            format!("random[{}] ({p})", i - n_grid)
        };
        match study.file.grid.get(i).filter(|_| i < n_grid) {
            Some(g) if g.generator.is_some() => {
                let n = v.as_integer().expect("checked") as usize;
                place_saddles(&mut t, g.cargo.as_deref(), n, g.first, g.last, &entry)?;
            }
            _ => set_path(&mut t, p, v.clone(), &entry)?,
        }
        for (_, zp, zv) in case.zipped.iter().filter(|z| z.0 == i) {
            set_path(&mut t, zp, zv.clone(), &format!("grid[{i}] ({zp})"))?;
        }
    }
    if let Some(m) = &case.mode {
        t.insert("mode".into(), toml::Value::String(m.clone()));
    }
    if let Some(l) = case.linear {
        t.insert("linear".into(), toml::Value::Boolean(l));
    }
    Ok(t)
}

/// A (rows x columns) array result.
fn matrix_result(rows: &[Vec<f64>], units: &str, description: &str) -> CaseResult {
    let (n, m) = (rows.len(), rows.first().map_or(0, |r| r.len()));
    let data: Vec<f64> = rows.iter().flat_map(|r| r.iter().copied()).collect();
    CaseResult::Array(ArrayResult {
        data: ArrayD::from_shape_vec(IxDyn(&[n, m]), data).expect("rectangular"),
        units: units.into(),
        description: description.into(),
    })
}

/// Samples of the saddle forces over one period (`keep = ["period"]`).
const PERIOD_SAMPLES: usize = 64;

/// The outputs a study keeps besides the maxima (`[run] keep`) for one sea state.
fn kept_run(keep: &[Keep], r: &RunResult, out: &mut BTreeMap<String, CaseResult>) {
    let rows = |f: &dyn Fn(&shipcargo_coupled::ContactResult) -> Vec<f64>| -> Vec<Vec<f64>> {
        r.saddles.iter().map(f).collect()
    };
    if keep.contains(&Keep::Harmonics) {
        for (name, v, units, what) in [
            (
                "saddle_force_cos",
                rows(&|s| s.force_cos.clone()),
                "N",
                "saddle force cos coefficients (saddle x harmonic k = 0..H)",
            ),
            (
                "saddle_force_sin",
                rows(&|s| s.force_sin.clone()),
                "N",
                "saddle force sin coefficients (saddle x harmonic k = 0..H)",
            ),
            (
                "saddle_gap_cos",
                rows(&|s| s.gap_cos.clone()),
                "m",
                "saddle gap cos coefficients (saddle x harmonic k = 0..H)",
            ),
            (
                "saddle_gap_sin",
                rows(&|s| s.gap_sin.clone()),
                "m",
                "saddle gap sin coefficients (saddle x harmonic k = 0..H)",
            ),
        ] {
            out.insert(name.into(), matrix_result(&v, units, what));
        }
    }
    if keep.contains(&Keep::Period) {
        // from the force's H harmonics: the series the run's extremes are sampled from
        let phase: Vec<f64> = (0..PERIOD_SAMPLES)
            .map(|j| 2.0 * std::f64::consts::PI * j as f64 / PERIOD_SAMPLES as f64)
            .collect();
        let series: Vec<Vec<f64>> = r
            .saddles
            .iter()
            .map(|s| {
                phase
                    .iter()
                    .map(|&p| {
                        (0..s.force_cos.len())
                            .map(|k| {
                                s.force_cos[k] * (k as f64 * p).cos()
                                    + s.force_sin[k] * (k as f64 * p).sin()
                            })
                            .sum()
                    })
                    .collect()
            })
            .collect();
        out.insert(
            "saddle_force_period".into(),
            matrix_result(&series, "N", "saddle force over one period (saddle x sample at omega t = 2 pi j / 64), from its harmonics"),
        );
    }
}

fn array(v: Vec<f64>, units: &str, description: &str) -> CaseResult {
    let n = v.len();
    CaseResult::Array(ArrayResult {
        data: ArrayD::from_shape_vec(IxDyn(&[n]), v).expect("1-D"),
        units: units.into(),
        description: description.into(),
    })
}

/// The kept outputs of one sea state (or the largest over a sweep's points).
fn maxima(points: &[RunResult]) -> BTreeMap<String, CaseResult> {
    let ns = points[0].saddles.len();
    let nc = points[0].cargo.len();
    let over = |f: &dyn Fn(&RunResult, usize) -> f64, n: usize, max: bool| -> Vec<f64> {
        (0..n)
            .map(|j| {
                points.iter().map(|p| f(p, j)).fold(
                    if max {
                        f64::NEG_INFINITY
                    } else {
                        f64::INFINITY
                    },
                    if max { f64::max } else { f64::min },
                )
            })
            .collect()
    };
    let mut r = BTreeMap::new();
    r.insert(
        "saddle_force_max".into(),
        array(
            over(&|p, j| p.saddles[j].force_max, ns, true),
            "N",
            "largest saddle force per item",
        ),
    );
    r.insert(
        "saddle_force_min".into(),
        array(
            over(&|p, j| p.saddles[j].force_min, ns, false),
            "N",
            "smallest saddle force per item",
        ),
    );
    r.insert(
        "saddle_gap_max".into(),
        array(
            over(&|p, j| p.saddles[j].gap_max, ns, true),
            "m",
            "largest saddle opening",
        ),
    );
    r.insert(
        "saddle_open_fraction".into(),
        array(
            over(&|p, j| p.saddles[j].open_fraction, ns, true),
            "1",
            "largest share of the period a saddle is open",
        ),
    );
    let nst = points[0].stoppers.len();
    if nst > 0 {
        r.insert(
            "stopper_force_max".into(),
            array(
                over(&|p, j| p.stoppers[j].force_max, nst, true),
                "N",
                "largest stopper force per item",
            ),
        );
        r.insert(
            "stopper_force_min".into(),
            array(
                over(&|p, j| p.stoppers[j].force_min, nst, false),
                "N",
                "smallest stopper force per item",
            ),
        );
        r.insert(
            "stopper_open_fraction".into(),
            array(
                over(&|p, j| p.stoppers[j].open_fraction, nst, true),
                "1",
                "largest share of the period a stopper is open",
            ),
        );
    }
    r.insert(
        "cargo_max_abs_moment".into(),
        array(
            over(&|p, j| p.cargo[j].max_abs_moment, nc, true),
            "N m",
            "largest cargo bending moment per item",
        ),
    );
    r.insert(
        "cargo_max_bending_stress".into(),
        array(
            over(
                &|p, j| p.cargo[j].max_bending_stress.unwrap_or(f64::NAN),
                nc,
                true,
            ),
            "Pa",
            "largest bending stress of one item",
        ),
    );
    if points[0].hull.is_some() {
        r.insert(
            "hull_max_abs_moment".into(),
            array(
                over(
                    &|p, _| p.hull.as_ref().map_or(f64::NAN, |h| h.max_abs_moment),
                    1,
                    true,
                ),
                "N m",
                "largest hull bending moment",
            ),
        );
    }
    // 1 stable everywhere, 0 unstable somewhere, NaN not computed
    let stable = if points.iter().all(|p| p.stable.is_some()) {
        if points.iter().all(|p| p.stable == Some(true)) {
            1.0
        } else {
            0.0
        }
    } else {
        f64::NAN
    };
    r.insert(
        "stable".into(),
        array(
            vec![stable],
            "1",
            "Hill stability: 1 stable, 0 unstable, NaN not computed",
        ),
    );
    r
}

/// An edited scenario table as a parsed scenario named `name`, its relative paths resolved against the
/// directory of the base scenario `base_path`.
pub(crate) fn parse_scenario(
    table: &toml::Table,
    name: &str,
    base_path: &Path,
) -> std::result::Result<shipcargo_vessel::ScenarioText, String> {
    let text = toml::to_string(table).map_err(|e| e.to_string())?;
    let dir = base_path.parent().unwrap_or(Path::new("."));
    shipcargo_vessel::ScenarioText::parse(&text, name, dir).map_err(|e| e.to_string())
}

/// Runs one case; a failure is a failed case with its message, not an error of the study.
pub fn run_case(study: &Study, case: &Case) -> CaseRecord {
    let t0 = Instant::now();
    let mut input = serde_json::Value::Null;
    let outcome = (|| -> std::result::Result<BTreeMap<String, CaseResult>, String> {
        let table = case_scenario(study, case).map_err(|e| e.to_string())?;
        input = toml_to_json(&toml::Value::Table(table.clone()));
        let s = parse_scenario(&table, &case.name, &study.base_path)?;
        let m = CoupledModel::from_scenario(&s).map_err(|e| e.to_string())?;
        let run = &study.file.run;
        match run.analysis {
            Analysis::Run => {
                let w = m
                    .tables
                    .waves
                    .ok_or("the scenario has no [waves] (omega, amplitude)")?;
                let r = shipcargo_coupled::run_with(&m, w.omega, w.amplitude, run.stability)
                    .map_err(|e| e.to_string())?;
                let mut out = maxima(std::slice::from_ref(&r));
                kept_run(&run.keep, &r, &mut out);
                Ok(out)
            }
            Analysis::Sweep => {
                let mut st = SweepSettings::from_tables(&m.tables)
                    .ok_or("the scenario has no [sweep] (from, to, step)")?;
                st.stability = run.stability;
                let sw =
                    shipcargo_coupled::sweep(&m, &st, &mut |_| true).map_err(|e| e.to_string())?;
                if let Some(t) = &sw.termination {
                    return Err(format!("sweep stopped early: {t}"));
                }
                let mut r = maxima(&sw.points);
                if run.keep.contains(&Keep::Points) {
                    let col = |f: &dyn Fn(&RunResult) -> f64| {
                        sw.points.iter().map(f).collect::<Vec<f64>>()
                    };
                    r.insert(
                        "point_omega".into(),
                        array(
                            col(&|p| p.omega),
                            "rad/s",
                            "wave frequency of each branch point",
                        ),
                    );
                    r.insert(
                        "point_amplitude".into(),
                        array(
                            col(&|p| p.amplitude),
                            "m",
                            "wave amplitude of each branch point",
                        ),
                    );
                    r.insert(
                        "point_cargo_max_abs_moment".into(),
                        array(
                            col(&|p| p.cargo.iter().map(|c| c.max_abs_moment).fold(0.0, f64::max)),
                            "N m",
                            "largest cargo bending moment of each branch point",
                        ),
                    );
                    let rows: Vec<Vec<f64>> = sw
                        .points
                        .iter()
                        .map(|p| p.saddles.iter().map(|s| s.force_max).collect())
                        .collect();
                    r.insert(
                        "point_saddle_force_max".into(),
                        matrix_result(
                            &rows,
                            "N",
                            "largest saddle force per item (branch point x saddle)",
                        ),
                    );
                }
                r.insert(
                    "sweep_folds".into(),
                    array(
                        vec![sw.folds.len() as f64],
                        "1",
                        "turning points of the branch",
                    ),
                );
                Ok(r)
            }
            Analysis::Modes => {
                let kind = if run.dry {
                    shipcargo_vessel::ModeKind::Dry
                } else {
                    shipcargo_vessel::ModeKind::SelfConsistent
                };
                let modes = shipcargo_coupled::modes(&m, run.modes.unwrap_or(10), kind)
                    .map_err(|e| e.to_string())?;
                let mut r = BTreeMap::new();
                r.insert(
                    "omega".into(),
                    array(
                        modes.iter().map(|x| x.omega).collect(),
                        "rad/s",
                        "coupled eigenfrequencies",
                    ),
                );
                r.insert(
                    "hull_energy_fraction".into(),
                    array(
                        modes.iter().map(|x| x.hull_energy_fraction).collect(),
                        "1",
                        "share of the mode's kinetic energy in the hull",
                    ),
                );
                Ok(r)
            }
        }
    })();
    let (status, results) = match outcome {
        Ok(r) => (CaseStatus::Complete, r),
        Err(e) => (CaseStatus::Failed(e), BTreeMap::new()),
    };
    CaseRecord {
        name: case.name.clone(),
        parameters: case.parameters(),
        input,
        status,
        elapsed_s: Some(t0.elapsed().as_secs_f64()),
        results,
    }
}

/// How often (s) the journaled cases are merged into the study file while a study runs, so that a reader
/// of the file sees the progress; every case is safe in the journal as soon as it finishes.
const MERGE_INTERVAL_S: f64 = 30.0;

/// A case record as JSON, to move it between processes (a distributed run's workers return this):
/// `{"name", "parameters", "input", "status": "complete" | "failed", "error", "elapsed_s",
/// "results": {name: {"data": [...], "units", "description"}}}`. Only array results (what a study keeps).
pub fn record_to_json(rec: &CaseRecord) -> serde_json::Value {
    let results: serde_json::Map<String, serde_json::Value> = rec
        .results
        .iter()
        .filter_map(|(k, r)| match r {
            CaseResult::Array(a) => Some((
                k.clone(),
                serde_json::json!({
                    "data": a.data.iter().map(|v| if v.is_finite() { serde_json::json!(v) } else { serde_json::Value::Null }).collect::<Vec<_>>(),
                    "units": a.units,
                    "description": a.description,
                }),
            )),
            _ => None,
        })
        .collect();
    let (status, error) = match &rec.status {
        CaseStatus::Complete => ("complete", String::new()),
        CaseStatus::Failed(e) => ("failed", e.clone()),
    };
    serde_json::json!({
        "name": rec.name,
        "parameters": rec.parameters,
        "input": rec.input,
        "status": status,
        "error": error,
        "elapsed_s": rec.elapsed_s,
        "results": results,
    })
}

/// The inverse of [`record_to_json`] (null data values are NaN).
pub fn record_from_json(v: &serde_json::Value) -> Result<CaseRecord> {
    let bad = |m: &str| StudyError::input("case record", m.to_string());
    let name = v["name"]
        .as_str()
        .ok_or_else(|| bad("no 'name'"))?
        .to_string();
    let status = match v["status"].as_str() {
        Some("complete") => CaseStatus::Complete,
        Some("failed") => CaseStatus::Failed(v["error"].as_str().unwrap_or("").to_string()),
        _ => return Err(bad("'status' must be \"complete\" or \"failed\"")),
    };
    let mut results = BTreeMap::new();
    if let Some(m) = v["results"].as_object() {
        for (k, r) in m {
            let data: Vec<f64> = r["data"]
                .as_array()
                .ok_or_else(|| bad("a result without 'data'"))?
                .iter()
                .map(|x| x.as_f64().unwrap_or(f64::NAN))
                .collect();
            results.insert(
                k.clone(),
                array(
                    data,
                    r["units"].as_str().unwrap_or(""),
                    r["description"].as_str().unwrap_or(""),
                ),
            );
        }
    }
    Ok(CaseRecord {
        name,
        parameters: v["parameters"].clone(),
        input: v["input"].clone(),
        status,
        elapsed_s: v["elapsed_s"].as_f64(),
        results,
    })
}

/// What the progress callback sees after every case.
pub struct StudyProgress<'a> {
    pub done: usize,
    pub total: usize,
    pub case: &'a CaseRecord,
}

/// How a study ended.
#[derive(Debug, Clone, PartialEq)]
pub struct StudySummary {
    pub total: usize,
    /// Cases found in the file already (resume) and not run again.
    pub skipped: usize,
    pub completed: usize,
    pub failed: usize,
    pub wall_time_s: f64,
}

/// A study being written: its cases, the file, the cases still to run. The same writer serves the
/// threads of [`run_study`] and the client of a distributed run (the Python `run_dask`): cases may be
/// recorded in any order, each is journaled at once, and [`StudyRun::finish`] merges and writes the
/// labelled arrays.
pub struct StudyRun {
    study: Study,
    cases: Vec<Case>,
    file: StudyFile,
    pending: Vec<usize>,
    next_index: u64,
    last_merge: Instant,
    /// Cases found in the file already (resume).
    pub skipped: usize,
}

impl StudyRun {
    /// Checks the study (bad paths and values are input errors before anything runs), creates `out` (or,
    /// with `resume`, opens it and merges what an interrupted run journaled; without, an existing `out` is
    /// an error) and lists the cases still to run.
    pub fn open(study: &Study, out: &Path, resume: bool) -> Result<Self> {
        let cases = expand(study);
        if cases.is_empty() {
            return Err(StudyError::input("grid", "the study has no cases"));
        }
        for c in [&cases[0], &cases[cases.len() - 1]] {
            let t = case_scenario(study, c)?;
            let s = parse_scenario(&t, "study", &study.base_path)
                .map_err(|e| StudyError::input("base", e))?;
            shipcargo_coupled::ScenarioTables::from_text(&s)
                .map_err(|e| StudyError::input("grid", format!("{}: {e}", c.name)))?;
        }
        if out.exists() && !resume {
            return Err(StudyError::input(
                "out",
                format!(
                    "{} exists: give --resume to finish it, or another file",
                    out.display()
                ),
            ));
        }
        let mut meta = BTreeMap::new();
        meta.insert(
            "base".into(),
            AttrValue::Text(study.base_path.display().to_string()),
        );
        meta.insert("study_toml".into(), AttrValue::Text(study_text(study)));
        meta.insert("n_cases".into(), AttrValue::Int(cases.len() as i64));
        let file = StudyFile::open_or_create(
            out,
            &study.name,
            study.file.description.as_deref().unwrap_or(""),
            &meta,
        )?;
        // a resumed study: the cases the interrupted run journaled count as done
        file.merge_journal()?;
        let listed = file.cases()?;
        let next_index = listed.iter().map(|c| c.case_index + 1).max().unwrap_or(0);
        let have: HashSet<String> = listed.into_iter().map(|c| c.name).collect();
        let pending: Vec<usize> = (0..cases.len())
            .filter(|&i| !have.contains(&cases[i].name))
            .collect();
        Ok(StudyRun {
            study: study.clone(),
            skipped: cases.len() - pending.len(),
            cases,
            file,
            pending,
            next_index,
            last_merge: Instant::now(),
        })
    }

    /// Every case of the study, in order.
    pub fn cases(&self) -> &[Case] {
        &self.cases
    }

    /// Indices (into [`Self::cases`]) of the cases still to run.
    pub fn pending(&self) -> &[usize] {
        &self.pending
    }

    /// Keeps one finished case (journal; merged into the file every [`MERGE_INTERVAL_S`]).
    pub fn record(&mut self, rec: &CaseRecord) -> Result<()> {
        if !self.cases.iter().any(|c| c.name == rec.name) {
            return Err(StudyError::input(
                "case",
                format!("'{}' is not a case of this study", rec.name),
            ));
        }
        self.file.journal_case(rec, self.next_index)?;
        self.next_index += 1;
        if self.last_merge.elapsed().as_secs_f64() > MERGE_INTERVAL_S {
            self.file.merge_journal()?;
            self.last_merge = Instant::now();
        }
        Ok(())
    }

    /// Merges the journal into the file and writes the labelled arrays.
    pub fn finish(self) -> Result<()> {
        self.file.merge_journal()?;
        labelled(&self.study, &self.cases, self.file.path())
    }

    /// Merges the journal without finishing (after a failure, so that every journaled case is in the
    /// file).
    pub fn merge(&self) -> Result<()> {
        self.file.merge_journal()?;
        Ok(())
    }
}

/// Runs the study into `out` with `jobs` threads. With `resume`, the cases already in `out` are kept and
/// not run again; without, an existing `out` is an error. Every case is checked for bad paths before any
/// runs (the first and last case's scenarios must parse).
pub fn run_study(
    study: &Study,
    out: &Path,
    jobs: usize,
    resume: bool,
    progress: &(dyn Fn(&StudyProgress) + Sync),
) -> Result<StudySummary> {
    let t0 = Instant::now();
    let run = StudyRun::open(study, out, resume)?;
    let total = run.cases.len();
    let skipped = run.skipped;
    let pending: Vec<Case> = run.pending.iter().map(|&i| run.cases[i].clone()).collect();
    let run = Mutex::new(run);
    let done = Mutex::new((skipped, 0usize, 0usize));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| StudyError::input("jobs", e.to_string()))?;
    let written: Result<()> = pool.install(|| {
        pending.par_iter().try_for_each(|c| -> Result<()> {
            let rec = run_case(study, c);
            run.lock().unwrap_or_else(|e| e.into_inner()).record(&rec)?;
            let mut d = done.lock().unwrap_or_else(|e| e.into_inner());
            d.0 += 1;
            match rec.status {
                CaseStatus::Complete => d.1 += 1,
                CaseStatus::Failed(_) => d.2 += 1,
            }
            progress(&StudyProgress {
                done: d.0,
                total,
                case: &rec,
            });
            Ok(())
        })
    });
    let run = run.into_inner().unwrap_or_else(|e| e.into_inner());
    match written {
        Ok(()) => run.finish()?,
        Err(e) => {
            // every journaled case into the file before reporting the failure
            let _ = run.merge();
            return Err(e);
        }
    }
    let (_, completed, failed) = *done.lock().unwrap_or_else(|e| e.into_inner());
    Ok(StudySummary {
        total,
        skipped,
        completed,
        failed,
        wall_time_s: t0.elapsed().as_secs_f64(),
    })
}

/// The labelled arrays over the study's axes (store::labelled): the grid axes (named by their paths), the
/// Monte Carlo sample, then the listed variants, in the order the cases are numbered.
fn labelled(study: &Study, cases: &[Case], out: &Path) -> Result<()> {
    let mut axes = Vec::new();
    let name = |p: &str| p.replace('/', "_");
    for g in &study.file.grid {
        let v = crate::cases::axis_values(g);
        let numbers: Option<Vec<f64>> = v
            .iter()
            .map(|x| x.as_float().or_else(|| x.as_integer().map(|i| i as f64)))
            .collect();
        let values = match numbers {
            Some(n) => Coordinates::Numbers(n),
            None => Coordinates::Texts(
                v.iter()
                    .map(|x| x.as_str().map_or_else(|| x.to_string(), String::from))
                    .collect(),
            ),
        };
        let description = if g.generator.is_some() {
            "number of saddles, placed evenly".to_string()
        } else {
            format!("scenario value {}", g.path)
        };
        axes.push(Axis {
            name: name(&g.path),
            values,
            description,
        });
    }
    let mut extras = Vec::new();
    for g in &study.file.grid {
        if let (Some(paths), Some(values)) = (&g.paths, &g.values) {
            for (j, p) in paths.iter().enumerate().skip(1) {
                let v: Option<Vec<f64>> = values
                    .iter()
                    .map(|x| {
                        let y = &x.as_array().expect("checked")[j];
                        y.as_float().or_else(|| y.as_integer().map(|i| i as f64))
                    })
                    .collect();
                if let Some(v) = v {
                    extras.push((name(p), name(&g.path), v, format!("scenario value {p}")));
                }
            }
        }
    }
    if let Some(r) = study.file.random.first() {
        axes.push(Axis {
            name: "sample".into(),
            values: Coordinates::Numbers((0..r.samples).map(|i| i as f64).collect()),
            description: "Monte Carlo sample".into(),
        });
        for r in &study.file.random {
            extras.push((
                name(&r.path),
                "sample".to_string(),
                crate::cases::draws(r),
                format!("drawn value of {} ({:?})", r.path, r.distribution).to_lowercase(),
            ));
        }
    }
    if let Some(m) = &study.file.run.mode {
        axes.push(Axis {
            name: "mode".into(),
            values: Coordinates::Texts(m.to_vec()),
            description: "coupling: two-way or one-way".into(),
        });
    }
    if let Some(l) = &study.file.run.linear {
        axes.push(Axis {
            name: "linear".into(),
            values: Coordinates::Numbers(
                l.to_vec()
                    .iter()
                    .map(|&b| if b { 1.0 } else { 0.0 })
                    .collect(),
            ),
            description: "1: every contact a linear spring; 0: the nonlinear laws".into(),
        });
    }
    let names: Vec<String> = cases.iter().map(|c| c.name.clone()).collect();
    let file = StudyFile::open(out)?;
    file.write_labelled(&axes, &names, &extras)?;
    Ok(())
}

/// The study as TOML with every grid's values spelled out (stored with the results so the file documents
/// its own input).
fn study_text(study: &Study) -> String {
    let mut t = toml::Table::new();
    t.insert("base".into(), toml::Value::String(study.file.base.clone()));
    t.insert("name".into(), toml::Value::String(study.name.clone()));
    let grid: Vec<toml::Value> = study
        .file
        .grid
        .iter()
        .map(|g| {
            let mut e = toml::Table::new();
            e.insert("path".into(), toml::Value::String(g.path.clone()));
            if let Some(p) = &g.paths {
                e.insert(
                    "paths".into(),
                    toml::Value::Array(p.iter().cloned().map(toml::Value::String).collect()),
                );
            }
            if g.generator.is_some() {
                e.insert("generator".into(), toml::Value::String("saddles".into()));
                if let Some(c) = &g.cargo {
                    e.insert("cargo".into(), toml::Value::String(c.clone()));
                }
                for (k, v) in [("first", g.first), ("last", g.last)] {
                    if let Some(x) = v {
                        e.insert(k.into(), toml::Value::Float(x));
                    }
                }
            }
            e.insert(
                "values".into(),
                toml::Value::Array(match (&g.paths, &g.values) {
                    (Some(_), Some(v)) => v.clone(),
                    _ => crate::cases::axis_values(g),
                }),
            );
            toml::Value::Table(e)
        })
        .collect();
    t.insert("grid".into(), toml::Value::Array(grid));
    toml::to_string(&t).unwrap_or_default()
}
