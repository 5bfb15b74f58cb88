//! The study file (docs/study-schema.md): `base`, `[[grid]]`, `[[random]]`, `[run]`.

use crate::{Result, StudyError};
use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum Scale {
    #[default]
    Linear,
    Log,
}

/// Generated sea-fastening layouts along a grid axis.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Generator {
    /// `values` are numbers of saddles, placed evenly on one cargo (edit::place_saddles).
    Saddles,
}

/// One grid axis: explicit `values`, or `count` values from `from` to `to`; or a `generator` with its
/// `values` (numbers of saddles) and its placement (`cargo`, `first`, `last`).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GridFile {
    /// Dotted path into the scenario; for a generator its label in the case parameters (default
    /// `saddles.CARGO.count`).
    #[serde(default)]
    pub path: String,
    /// Several paths set together along one axis (a length and the saddle positions that scale with it):
    /// `values` are then arrays of one value per path; the axis is labelled by the first path.
    pub paths: Option<Vec<String>>,
    pub generator: Option<Generator>,
    /// The cargo whose saddles a generator places (optional when the scenario's saddles hold one cargo).
    pub cargo: Option<String>,
    /// Positions on the cargo (m) of the first and last generated saddle; default: the base scenario's
    /// outermost saddles of that cargo.
    pub first: Option<f64>,
    pub last: Option<f64>,
    pub values: Option<Vec<toml::Value>>,
    pub from: Option<f64>,
    pub to: Option<f64>,
    pub count: Option<usize>,
    #[serde(default)]
    pub scale: Scale,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum DistributionKind {
    Uniform,
    Normal,
    Lognormal,
}

/// One random scenario value: `uniform` (`low`, `high`), `normal` (`mean`, `std`) or `lognormal` (`mu`,
/// `sigma` of the logarithm), `samples` draws from `seed`.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RandomFile {
    pub path: String,
    pub distribution: DistributionKind,
    pub low: Option<f64>,
    pub high: Option<f64>,
    pub mean: Option<f64>,
    pub std: Option<f64>,
    pub mu: Option<f64>,
    pub sigma: Option<f64>,
    pub samples: usize,
    #[serde(default)]
    pub seed: u64,
}

/// What each case computes.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum Analysis {
    /// One sea state (`[waves]` of the scenario).
    #[default]
    Run,
    /// The scenario's `[sweep]`.
    Sweep,
    /// Coupled eigenfrequencies.
    Modes,
}

/// A value or a list of values (each runs).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum OneOrMany<T> {
    One(T),
    Many(Vec<T>),
}

impl<T: Clone> OneOrMany<T> {
    pub fn to_vec(&self) -> Vec<T> {
        match self {
            OneOrMany::One(v) => vec![v.clone()],
            OneOrMany::Many(v) => v.clone(),
        }
    }
}

#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct RunFile {
    #[serde(default)]
    pub analysis: Analysis,
    /// "two-way" | "one-way", or a list; absent: the scenario's.
    pub mode: Option<OneOrMany<String>>,
    /// false | true, or a list; absent: the scenario's.
    pub linear: Option<OneOrMany<bool>>,
    /// Hill stability of every nonlinear case (default false: it costs about 0.2 s a case).
    #[serde(default)]
    pub stability: bool,
    /// Number of modes of `analysis = "modes"` (default 10).
    pub modes: Option<usize>,
    /// Dry modes (no added mass) for `analysis = "modes"`.
    #[serde(default)]
    pub dry: bool,
    /// Outputs kept per case besides the maxima (which are always kept): "harmonics" (saddle force and
    /// gap coefficients, saddle x harmonic), "period" (saddle forces over one period), "points" (a
    /// sweep's per-point values).
    #[serde(default)]
    pub keep: Vec<Keep>,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Keep {
    Maxima,
    Harmonics,
    Period,
    Points,
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StudyFileToml {
    /// The base scenario, relative to the study file.
    pub base: String,
    pub name: Option<String>,
    pub description: Option<String>,
    #[serde(default)]
    pub grid: Vec<GridFile>,
    #[serde(default)]
    pub random: Vec<RandomFile>,
    #[serde(default)]
    pub run: RunFile,
}

/// A parsed and checked study.
#[derive(Debug, Clone)]
pub struct Study {
    pub file: StudyFileToml,
    /// The base scenario file and its text.
    pub base_path: PathBuf,
    pub base_text: String,
    pub name: String,
}

/// Most cases a study may have (a typo in a count must not queue a billion runs).
pub const MAX_CASES: usize = 1_000_000;

impl Study {
    pub fn from_path(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            StudyError::input("study", format!("{}: cannot read: {e}", path.display()))
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Self::from_str_in(&text, dir, &path.display().to_string())
    }

    /// Parses study text whose relative paths are relative to `dir`; `source` names it in errors.
    pub fn from_str_in(text: &str, dir: &Path, source: &str) -> Result<Self> {
        let mut file: StudyFileToml = toml::from_str(text).map_err(|e| {
            StudyError::input(
                "study",
                format!("{source}: {}", e.message().replace('\n', " ")),
            )
        })?;
        for g in &mut file.grid {
            if let Some(p) = g.paths.as_ref().and_then(|p| p.first()) {
                if g.path.is_empty() {
                    g.path = p.clone();
                }
            }
            if g.generator.is_some() && g.path.is_empty() {
                g.path = match &g.cargo {
                    Some(c) => format!("saddles.\"{c}\".count"),
                    None => "saddles.count".into(),
                };
            }
        }
        let base_path = dir.join(&file.base);
        let base_text = std::fs::read_to_string(&base_path).map_err(|e| {
            StudyError::input("base", format!("{}: cannot read: {e}", base_path.display()))
        })?;
        let name = file.name.clone().unwrap_or_else(|| {
            Path::new(source)
                .file_stem()
                .map_or("study".into(), |s| s.to_string_lossy().into_owned())
        });
        let s = Study {
            file,
            base_path,
            base_text,
            name,
        };
        s.check()?;
        Ok(s)
    }

    fn check(&self) -> Result<()> {
        let bad = |f: String, m: String| Err(StudyError::input(f, m));
        for (i, g) in self.file.grid.iter().enumerate() {
            let f = format!("grid[{i}] ({})", g.path);
            if let Some(paths) = &g.paths {
                if paths.is_empty() || g.generator.is_some() {
                    return bad(
                        format!("grid[{i}].paths"),
                        "needs at least one path, and no generator".into(),
                    );
                }
                let ok = g.values.as_ref().is_some_and(|v| {
                    !v.is_empty()
                        && v.iter()
                            .all(|x| x.as_array().is_some_and(|a| a.len() == paths.len()))
                });
                if !ok {
                    return bad(
                        format!("{f}.values"),
                        format!(
                            "with paths = [{} paths], values must be arrays of {} values each",
                            paths.len(),
                            paths.len()
                        ),
                    );
                }
            }
            if g.generator.is_none() {
                if g.path.is_empty() {
                    return bad(format!("grid[{i}].path"), "is required".into());
                }
                for (k, v) in [
                    ("cargo", g.cargo.is_some()),
                    ("first", g.first.is_some()),
                    ("last", g.last.is_some()),
                ] {
                    if v {
                        return bad(
                            format!("{f}.{k}"),
                            "belongs to generator = \"saddles\"".into(),
                        );
                    }
                }
            } else {
                let ok = g
                    .values
                    .as_ref()
                    .is_some_and(|v| v.iter().all(|x| x.as_integer().is_some_and(|n| n >= 2)));
                if !ok {
                    return bad(
                        format!("{f}.values"),
                        "generator = \"saddles\" needs values = [numbers of saddles, each >= 2]"
                            .into(),
                    );
                }
                for (k, v) in [("first", g.first), ("last", g.last)] {
                    if v.is_some_and(|x| !x.is_finite()) {
                        return bad(format!("{f}.{k}"), "must be finite".into());
                    }
                }
            }
            match (&g.values, g.from, g.to, g.count) {
                (Some(v), None, None, None) => {
                    if v.is_empty() {
                        return bad(format!("{f}.values"), "is empty".into());
                    }
                }
                (None, Some(a), Some(b), Some(n)) => {
                    if !(a.is_finite() && b.is_finite()) {
                        return bad(f, format!("from = {a} and to = {b} must be finite"));
                    }
                    if n == 0 {
                        return bad(format!("{f}.count"), "must be at least 1".into());
                    }
                    if g.scale == Scale::Log && !(a > 0.0 && b > 0.0) {
                        return bad(
                            format!("{f}.from"),
                            format!("a log scale needs from and to > 0 (from = {a}, to = {b})"),
                        );
                    }
                }
                _ => return bad(f, "give either values = [...] or from, to and count".into()),
            }
        }
        let mut samples = None;
        for (i, r) in self.file.random.iter().enumerate() {
            let f = format!("random[{i}] ({})", r.path);
            let need = |k: &str, v: Option<f64>| -> Result<f64> {
                match v {
                    Some(x) if x.is_finite() => Ok(x),
                    Some(x) => Err(StudyError::input(
                        format!("{f}.{k}"),
                        format!("{x} is not finite"),
                    )),
                    None => Err(StudyError::input(
                        format!("{f}.{k}"),
                        format!("is required by distribution {:?}", r.distribution).to_lowercase(),
                    )),
                }
            };
            match r.distribution {
                DistributionKind::Uniform => {
                    let (lo, hi) = (need("low", r.low)?, need("high", r.high)?);
                    if !(lo < hi) {
                        return bad(format!("{f}.high"), format!("{hi} must be > low = {lo}"));
                    }
                }
                DistributionKind::Normal => {
                    need("mean", r.mean)?;
                    let s = need("std", r.std)?;
                    if !(s > 0.0) {
                        return bad(format!("{f}.std"), format!("{s} must be > 0"));
                    }
                }
                DistributionKind::Lognormal => {
                    need("mu", r.mu)?;
                    let s = need("sigma", r.sigma)?;
                    if !(s > 0.0) {
                        return bad(format!("{f}.sigma"), format!("{s} must be > 0"));
                    }
                }
            }
            if r.samples == 0 {
                return bad(format!("{f}.samples"), "must be at least 1".into());
            }
            match samples {
                None => samples = Some(r.samples),
                Some(n) if n != r.samples => {
                    return bad(
                        format!("{f}.samples"),
                        format!(
                            "{} differs from the {n} samples of random[0]: the draws form one sample set",
                            r.samples
                        ),
                    )
                }
                _ => {}
            }
        }
        if let Some(m) = &self.file.run.mode {
            for v in m.to_vec() {
                if v != "two-way" && v != "one-way" {
                    return bad(
                        "run.mode".into(),
                        format!("'{v}': expected \"two-way\" or \"one-way\""),
                    );
                }
            }
        }
        let total = crate::cases::count(self);
        if total > MAX_CASES {
            return bad(
                "grid".into(),
                format!("{total:.3e} cases exceed the limit of {MAX_CASES}"),
            );
        }
        Ok(())
    }
}
