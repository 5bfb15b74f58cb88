//! The scenario: its file (docs/scenario-schema.md, "Cargo and sea-fastening"), the tables of the coupled
//! layer (`mode`, `linear`, `[[cargo]]`, `[[saddle]]`, `[[lashing]]`, `[[stopper]]`, `[[deck_motion]]`,
//! `[waves]`, `[analysis]`, `[sweep]`) as typed fields, and their validation. The beam-model part and the
//! `[vessel]` table are the vessel crate's ([`ScenarioText`]); command-line overrides set the typed fields.
//! [`Scenario::validate`] holds every check of a scenario and runs before any assembly.

use serde::Deserialize;
use shipcargo_beam::Model;
use shipcargo_vessel::{ScenarioText, VesselError, VesselFile};
use thiserror::Error;

/// Top-level keys of a scenario file that the coupled layer reads (the fields of [`ScenarioTables`]);
/// `[vessel]` and the beam-model tables are the vessel crate's.
pub const SCENARIO_KEYS: &[&str] = &[
    "mode",
    "linear",
    "cargo",
    "saddle",
    "lashing",
    "stopper",
    "deck_motion",
    "waves",
    "analysis",
    "sweep",
];

/// Bad scenario input, naming the field and the value; or the vessel's error while reading its part.
#[derive(Debug, Error)]
pub enum ScenarioError {
    #[error("{field}: {message}")]
    Input { field: String, message: String },
    #[error(transparent)]
    Vessel(#[from] VesselError),
}

impl ScenarioError {
    pub fn input(field: impl Into<String>, message: impl Into<String>) -> Self {
        ScenarioError::Input {
            field: field.into(),
            message: message.into(),
        }
    }
}

impl From<ScenarioError> for VesselError {
    fn from(e: ScenarioError) -> Self {
        match e {
            ScenarioError::Input { field, message } => VesselError::Input { field, message },
            ScenarioError::Vessel(v) => v,
        }
    }
}

type Result<T> = std::result::Result<T, ScenarioError>;

fn input(field: impl Into<String>, m: impl Into<String>) -> ScenarioError {
    ScenarioError::input(field, m)
}

/// How hull and cargo interact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    /// Hull and cargo in one system; the saddle forces act back on the hull.
    #[default]
    TwoWay,
    /// The hull's motion imposed on the cargo (thesis eq. 5.7).
    OneWay,
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CargoFile {
    /// The `[[beam]]` that is this cargo.
    pub beam: String,
    /// Position on the hull beam of the cargo's x = 0, m.
    pub position: f64,
    /// Identical items side by side on identical sea-fastening, moving together (thesis: A and I times 4).
    #[serde(default = "one")]
    pub count: u32,
}

fn one() -> u32 {
    1
}

/// Contact law of a saddle or a stopper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ContactLaw {
    /// Exact piecewise-linear contact (compression only).
    #[default]
    Unilateral,
    /// Linear spring (tension allowed).
    Linear,
    /// Smooth contact f = k u (1 + tanh(p u)) / 2 with p = `regularization`.
    Regularized,
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SaddleFile {
    pub name: String,
    /// The cargo's beam name.
    pub cargo: String,
    /// Position on the cargo, m.
    pub at: f64,
    /// Contact stiffness, N/m (per item of a `count`).
    pub stiffness: f64,
    #[serde(default)]
    pub law: ContactLaw,
    pub regularization: Option<f64>,
    /// Clearance that must close before contact, m.
    #[serde(default)]
    pub gap: f64,
    /// Linear spring in parallel (the thesis' k_z at the outer saddles), N/m.
    pub linear_stiffness: Option<f64>,
    /// Rotational spring (the thesis' k_theta), N m/rad.
    pub rotational_stiffness: Option<f64>,
    /// Vertical dashpot, N s/m.
    pub damping: Option<f64>,
    /// The saddle's own mass, kg (per item): the saddle becomes a node of its own between the deck and
    /// the cargo (thesis fig. 5.6), on `support_stiffness` to the deck; its deflection is an output.
    pub mass: Option<f64>,
    /// The saddle's rotary inertia, kg m^2 (per item): gives the saddle node a rotation of its own, on
    /// `support_rotational_stiffness` to the deck.
    pub rotary_inertia: Option<f64>,
    /// Stiffness of the saddle structure between the deck and the saddle node, N/m (with `mass`).
    pub support_stiffness: Option<f64>,
    /// Rotational stiffness of the saddle structure, N m/rad (with `rotary_inertia`).
    pub support_rotational_stiffness: Option<f64>,
    /// Friction coefficient mu between the cargo and the saddle (absent: frictionless). The friction force
    /// is limited by mu times the saddle's normal force at every instant (docs/coupled.md, "Friction").
    pub friction: Option<f64>,
    /// The saddle's shear stiffness while the cargo sticks, N/m per item (required with `friction`).
    pub tangential_stiffness: Option<f64>,
    #[serde(default)]
    pub friction_law: FrictionLawFile,
    /// Slip velocity scale v_s of `friction_law = "regularized"`, m/s.
    pub friction_velocity: Option<f64>,
    /// Height of the friction contact (the saddle's top) above the hull beam's axis, m (required with
    /// `friction`: the deck's longitudinal motion there is u - z theta of the hull).
    pub hull_z: Option<f64>,
    /// Height of the friction contact relative to the cargo beam's axis, m, negative below it (required
    /// with `friction`; the bottom of a tube is minus its outer radius).
    pub cargo_z: Option<f64>,
}

/// Friction law of a saddle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum FrictionLawFile {
    /// Coulomb friction with the saddle's shear stiffness while stuck (a Jenkins element whose limit follows
    /// the normal force).
    #[default]
    Coulomb,
    /// mu f_n tanh(v / v_s) in the slip velocity v, v_s = `friction_velocity`.
    Regularized,
}

impl SaddleFile {
    /// Whether the saddle holds the cargo axially by friction.
    pub fn has_friction(&self) -> bool {
        self.friction.is_some()
    }

    /// Whether the saddle has a node of its own (mass or rotary inertia given).
    pub fn has_node(&self) -> bool {
        self.mass.is_some() || self.rotary_inertia.is_some()
    }

    /// The name of its node in the beam model.
    pub fn node_name(&self) -> String {
        format!("saddle {}", self.name)
    }
}

/// Lashing law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum LashingLaw {
    #[default]
    Linear,
    TensionOnly,
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LashingFile {
    pub name: String,
    pub cargo: String,
    /// Position on the cargo, m.
    pub at: f64,
    /// Position on the hull beam of the lashing's deck end, m.
    pub hull_at: f64,
    /// Vertical stiffness of the lashing, N/m.
    pub stiffness: f64,
    /// Pretension, N (a static load in the 0th harmonic).
    #[serde(default)]
    pub pretension: f64,
    #[serde(default)]
    pub law: LashingLaw,
}

/// Which way a stopper stops the cargo.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StopperDirection {
    /// Against the cargo moving aft (-x) relative to the deck: a stopper behind the cargo's aft end.
    Aft,
    /// Against the cargo moving forward (+x).
    Forward,
}

/// An axial stopper between the cargo and the deck (docs/coupled.md, "Stoppers").
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StopperFile {
    pub name: String,
    /// The cargo's beam name.
    pub cargo: String,
    /// Position on the cargo, m (the hull point is the cargo's position plus `at`).
    pub at: f64,
    /// Axial contact stiffness, N/m (per item of a `count`).
    pub stiffness: f64,
    #[serde(default)]
    pub law: ContactLaw,
    pub regularization: Option<f64>,
    /// Clearance that must close before contact, m; negative: the stopper is wedged against the cargo
    /// with that interference (a preload).
    #[serde(default)]
    pub gap: f64,
    /// The cargo motion it stops (default: aft for a stopper on the cargo's aft half, forward otherwise).
    pub direction: Option<StopperDirection>,
    /// Height of the contact point above the hull beam's axis, m.
    #[serde(default)]
    pub hull_z: f64,
    /// Height of the contact point relative to the cargo beam's axis, m (negative below it).
    #[serde(default)]
    pub cargo_z: f64,
}

impl StopperFile {
    /// The direction it stops, given the cargo's length.
    pub fn direction_on(&self, cargo_length: f64) -> StopperDirection {
        self.direction.unwrap_or(if self.at <= 0.5 * cargo_length {
            StopperDirection::Aft
        } else {
            StopperDirection::Forward
        })
    }
}

/// Which deck motion a `[[deck_motion]]` entry imposes at a saddle or lashing base.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum DeckDof {
    /// Vertical motion, m.
    #[default]
    W,
    /// Deck rotation, rad (theta ~ dw/dx): drives k_theta and tilts the saddle reactions.
    Theta,
}

/// Imposed motion of one saddle's (or lashing's, or stopper's) base in one-way mode without a vessel:
/// q(t) = cos cos(k w t) + sin sin(k w t), t = 0 where cos(w t) = 1. Harmonic 0 is a static offset
/// (`cos`); harmonic 1 scales with the wave amplitude (the given values are per metre of amplitude).
/// A saddle or lashing entry moves the base vertically (or rotates it, `dof = "theta"`); a stopper entry
/// moves the stopper's deck point axially (m, +x forward).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DeckMotionFile {
    #[serde(default)]
    pub saddle: Option<String>,
    #[serde(default)]
    pub stopper: Option<String>,
    #[serde(default)]
    pub dof: Option<DeckDof>,
    #[serde(default = "one_usize")]
    pub harmonic: usize,
    #[serde(default)]
    pub cos: f64,
    #[serde(default)]
    pub sin: f64,
}

fn one_usize() -> usize {
    1
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WavesFile {
    /// Wave frequency, rad/s.
    pub omega: f64,
    /// Wave amplitude, m.
    pub amplitude: f64,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AnalysisFile {
    #[serde(default = "default_harmonics")]
    pub harmonics: usize,
    pub samples: Option<usize>,
    pub tolerance: Option<f64>,
    pub max_iterations: Option<usize>,
}

fn default_harmonics() -> usize {
    15
}

impl Default for AnalysisFile {
    fn default() -> Self {
        AnalysisFile {
            harmonics: default_harmonics(),
            samples: None,
            tolerance: None,
            max_iterations: None,
        }
    }
}

/// What a sweep varies.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum SweepParameter {
    /// Wave frequency, rad/s, at the `[waves]` amplitude.
    #[default]
    Omega,
    /// Wave amplitude, m, at the `[waves]` frequency.
    Amplitude,
}

impl SweepParameter {
    pub fn name(self) -> &'static str {
        match self {
            SweepParameter::Omega => "omega",
            SweepParameter::Amplitude => "amplitude",
        }
    }
}

/// The `[sweep]` table: continuation of the periodic response from `from` to `to`. `step` is the first
/// arc-length step in parameter units (the continuation adapts it between step/1000 and `step_max`,
/// default 5 step); the linear variant solves at every `step` from `from` to `to`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    #[serde(default)]
    pub parameter: SweepParameter,
    pub from: f64,
    pub to: f64,
    pub step: f64,
    pub step_max: Option<f64>,
    pub max_points: Option<usize>,
}

/// The scenario tables the coupled model reads.
#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct ScenarioTables {
    #[serde(default)]
    pub mode: Mode,
    #[serde(default)]
    pub linear: bool,
    #[serde(default)]
    pub cargo: Vec<CargoFile>,
    #[serde(default)]
    pub saddle: Vec<SaddleFile>,
    #[serde(default)]
    pub lashing: Vec<LashingFile>,
    #[serde(default)]
    pub stopper: Vec<StopperFile>,
    #[serde(default)]
    pub deck_motion: Vec<DeckMotionFile>,
    pub waves: Option<WavesFile>,
    #[serde(default)]
    pub analysis: AnalysisFile,
    pub sweep: Option<SweepFile>,
}

impl ScenarioTables {
    /// The `[[cargo]]` entry of a cargo beam.
    pub fn cargo_of(&self, beam: &str) -> Option<&CargoFile> {
        self.cargo.iter().find(|c| c.beam == beam)
    }

    /// Position on the hull of a cargo beam's x = 0 (0 for a beam that is no cargo).
    pub fn position_of(&self, beam: &str) -> f64 {
        self.cargo_of(beam).map_or(0.0, |c| c.position)
    }

    /// Whether a cargo beam has stoppers.
    pub fn has_stoppers(&self, beam: &str) -> bool {
        self.stopper.iter().any(|s| s.cargo == beam)
    }

    /// Whether a cargo beam has a saddle with friction.
    pub fn has_friction(&self, beam: &str) -> bool {
        self.saddle
            .iter()
            .any(|s| s.cargo == beam && s.has_friction())
    }

    /// Whether a cargo beam's axial motion is its sea-fastening's (stoppers or saddle friction), with the
    /// tilt of its reactions, rather than held to the deck at its first saddle.
    pub fn held_axially(&self, beam: &str) -> bool {
        self.has_stoppers(beam) || self.has_friction(beam)
    }

    /// Items carried by a cargo beam (1 for a beam that is no cargo).
    pub fn count_of(&self, beam: &str) -> u32 {
        self.cargo_of(beam).map_or(1, |c| c.count)
    }

    /// The tables of a parsed scenario file (the `[vessel]` table is the vessel crate's).
    pub fn from_text(s: &ScenarioText) -> Result<Self> {
        toml::Value::Table(s.layers.clone())
            .try_into()
            .map_err(|e: toml::de::Error| input("scenario", e.message().replace('\n', " ")))
    }
}

/// The file a scenario was read from: its path as given and its text as read, which records store verbatim.
#[derive(Clone, Debug, Default)]
pub struct ScenarioSource {
    pub path: String,
    pub text: String,
}

/// A scenario: the vessel crate's part of the file (beam model, `[vessel]`) and the coupled layer's tables.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The beam-model part and the `[vessel]` table, with the file's directory.
    pub text: ScenarioText,
    pub tables: ScenarioTables,
    /// The file, when the scenario was read from one.
    pub source: Option<ScenarioSource>,
}

impl Scenario {
    /// Reads a scenario file.
    pub fn from_path(path: &std::path::Path) -> Result<Self> {
        let (parsed, text) = ScenarioText::read(path)?;
        Ok(Scenario {
            source: Some(ScenarioSource {
                path: path.display().to_string(),
                text,
            }),
            ..Self::from_text(parsed)?
        })
    }

    /// The scenario of a parsed file.
    pub fn from_text(text: ScenarioText) -> Result<Self> {
        let tables = ScenarioTables::from_text(&text)?;
        Ok(Scenario {
            text,
            tables,
            source: None,
        })
    }

    /// The file's `mode` and `linear` replaced where given (command-line overrides).
    pub fn with_overrides(mut self, mode: Option<Mode>, linear: Option<bool>) -> Self {
        if let Some(m) = mode {
            self.tables.mode = m;
        }
        if let Some(l) = linear {
            self.tables.linear = l;
        }
        self
    }

    /// The `[vessel]` table, if present.
    pub fn vessel(&self) -> Result<Option<VesselFile>> {
        Ok(self.text.vessel()?)
    }

    /// The beam model of the file without a hull (the cargo beams, and a named hull beam), with the
    /// scenario's gravity (9.81 m/s^2 when the file gives none).
    pub(crate) fn file_model(&self) -> Result<Model> {
        let mut table = self.text.model.clone();
        if !table.contains_key("beam") {
            table.insert("beam".into(), toml::Value::Array(vec![]));
        }
        let file: shipcargo_beam::schema::ModelFile = toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| input("model", e.message().replace('\n', " ")))?;
        let mut model = file.into_model().map_err(|e| input("model", e.message))?;
        if !self.text.has_gravity {
            model.gravity = 9.81;
        }
        Ok(model)
    }

    /// Every check of the scenario: the mode against the vessel and the deck motion, the cargo and
    /// sea-fastening tables against the beam model and the hull, and the deck motion's entries.
    pub fn validate(&self) -> Result<()> {
        let t = &self.tables;
        let vf = self.vessel()?;
        let hull = match (t.mode, &vf) {
            (Mode::TwoWay, None) => {
                return Err(input("vessel", "the two-way model needs a [vessel] table"))
            }
            (Mode::TwoWay, Some(_)) if !t.deck_motion.is_empty() => {
                return Err(input(
                    "deck_motion",
                    "[[deck_motion]] drives the one-way mode only",
                ))
            }
            (Mode::OneWay, None) if t.deck_motion.is_empty() => return Err(input(
                "mode",
                "\"one-way\" needs a [vessel] table or [[deck_motion]] to move the saddle bases",
            )),
            (_, None) => None,
            (_, Some(vf)) => Some(vf),
        };
        match (t.mode, hull) {
            (Mode::TwoWay, Some(vf)) => {
                // the model with the hull beam (named or generated from the station table)
                let st = shipcargo_vessel::hull::load_stations(vf, &self.text)?;
                let (model, name) = shipcargo_vessel::hull::base_model(vf, &self.text, &st, 9.81)?;
                let len = model.beam(&name).map(|b| b.length).expect("hull");
                check_tables(&model, t, Some((&name, len)))?;
            }
            (_, hull) => {
                let model = self.file_model()?;
                check_tables(&model, t, None)?;
                if let Some(vf) = hull {
                    let st = shipcargo_vessel::hull::load_stations(vf, &self.text)?;
                    let (m, name) = shipcargo_vessel::hull::base_model(vf, &self.text, &st, 9.81)?;
                    let len = m.beam(&name).map(|b| b.length).expect("hull");
                    check_tables(&model, t, Some((&name, len)))?;
                }
            }
        }
        if t.mode == Mode::OneWay {
            if let Some(sd) = t.saddle.iter().find(|sd| sd.has_friction()) {
                return Err(input(
                    format!("saddle '{}'.friction", sd.name),
                    "friction needs the two-way model (mode = \"two-way\"): the one-way model imposes no axial deck motion at the saddles",
                ));
            }
        }
        if vf.is_none() {
            for (i, dm) in t.deck_motion.iter().enumerate() {
                t.deck_motion_target(i, dm)?;
            }
        }
        Ok(())
    }
}

/// What a `[[deck_motion]]` entry moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DeckMotionTarget {
    /// Saddle or lashing number (saddles first, then lashings) and the base DOF.
    Base(usize, DeckDof),
    /// Stopper number.
    Stopper(usize),
}

impl ScenarioTables {
    /// Whether the deck under saddle or lashing `i` (saddles first, then lashings) has a rotation DOF in
    /// one-way mode: where k_theta, a rotating saddle node or the tilt of the reaction (cargo with
    /// stoppers) needs it.
    pub fn base_rotates(&self, i: usize) -> bool {
        match self.saddle.get(i) {
            Some(sd) => {
                sd.rotational_stiffness.is_some_and(|v| v > 0.0)
                    || sd.rotary_inertia.is_some()
                    || self.held_axially(&sd.cargo)
            }
            None => self.held_axially(&self.lashing[i - self.saddle.len()].cargo),
        }
    }

    /// The base or stopper that `[[deck_motion]]` entry `i` moves.
    pub fn deck_motion_target(&self, i: usize, dm: &DeckMotionFile) -> Result<DeckMotionTarget> {
        let f = |k: &str| format!("deck_motion[{i}].{k}");
        let target = match (&dm.saddle, &dm.stopper) {
            (Some(name), None) => {
                let b = (self.saddle.iter().map(|s| &s.name))
                    .chain(self.lashing.iter().map(|l| &l.name))
                    .position(|n| n == name)
                    .ok_or_else(|| {
                        input(
                            f("saddle"),
                            format!("'{name}' is not a saddle or lashing of the scenario"),
                        )
                    })?;
                let dof = dm.dof.unwrap_or_default();
                if dof == DeckDof::Theta && !self.base_rotates(b) {
                    return Err(input(
                        f("dof"),
                        format!(
                            "the base of '{name}' does not rotate: it has no rotational_stiffness, no rotary_inertia and its cargo no stoppers"
                        ),
                    ));
                }
                DeckMotionTarget::Base(b, dof)
            }
            (None, Some(name)) => {
                if dm.dof.is_some() {
                    return Err(input(
                        f("dof"),
                        "a stopper's deck motion is axial (m, +x forward): leave dof out",
                    ));
                }
                let s = self
                    .stopper
                    .iter()
                    .position(|s| &s.name == name)
                    .ok_or_else(|| {
                        input(
                            f("stopper"),
                            format!("'{name}' is not a stopper of the scenario"),
                        )
                    })?;
                DeckMotionTarget::Stopper(s)
            }
            (Some(_), Some(_)) => {
                return Err(input(
                    f("stopper"),
                    "give either saddle (a saddle or lashing) or stopper, not both",
                ))
            }
            (None, None) => return Err(input(
                f("saddle"),
                "missing: the saddle, lashing (saddle = NAME) or stopper (stopper = NAME) it moves",
            )),
        };
        let harmonics = self.analysis.harmonics.max(1);
        if dm.harmonic > harmonics {
            return Err(input(
                format!("deck_motion[{i}].harmonic"),
                format!("{} exceeds analysis.harmonics = {harmonics}", dm.harmonic),
            ));
        }
        Ok(target)
    }
}

fn positive(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(input(field, format!("{v} must be a positive number")))
    }
}

fn non_negative(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(input(field, format!("{v} must be >= 0")))
    }
}

/// Checks the cargo and sea-fastening tables against the beam model; `hull` = (name, length) when there is
/// a hull to put the cargo on.
fn check_tables(model: &Model, t: &ScenarioTables, hull: Option<(&str, f64)>) -> Result<()> {
    if t.cargo.is_empty() {
        return Err(input("cargo", "the scenario has no [[cargo]]"));
    }
    let cargo_len = |beam: &str| model.beam(beam).map(|b| b.length);
    for (i, c) in t.cargo.iter().enumerate() {
        let f = format!("cargo[{i}]");
        if hull.is_some_and(|h| h.0 == c.beam) {
            return Err(input(
                format!("{f}.beam"),
                format!("'{}' is the hull", c.beam),
            ));
        }
        if t.cargo[..i].iter().any(|o| o.beam == c.beam) {
            return Err(input(
                format!("{f}.beam"),
                format!("'{}' is listed twice", c.beam),
            ));
        }
        if c.count == 0 {
            return Err(input(format!("{f}.count"), "must be at least 1"));
        }
        let len = cargo_len(&c.beam).ok_or_else(|| {
            input(
                format!("{f}.beam"),
                format!("'{}' is not a [[beam]] of the file", c.beam),
            )
        })?;
        if let Some((_, hl)) = hull {
            if !(c.position.is_finite() && c.position >= 0.0 && c.position + len <= hl + 1e-9) {
                return Err(input(
                    format!("{f}.position"),
                    format!(
                        "{} m puts the cargo ({len} m long) off the hull (0 to {hl} m)",
                        c.position
                    ),
                ));
            }
        }
        if !t.saddle.iter().any(|s| s.cargo == c.beam) {
            return Err(input(
                "saddle",
                format!("cargo '{}' has no [[saddle]]", c.beam),
            ));
        }
    }
    let on_cargo = |f: &str, beam: &str, at: f64| -> Result<()> {
        if !t.cargo.iter().any(|c| c.beam == beam) {
            return Err(input(
                format!("{f}.cargo"),
                format!("'{beam}' is not a [[cargo]] beam"),
            ));
        }
        let len = cargo_len(beam).unwrap_or(0.0);
        if !(at >= 0.0 && at <= len) {
            return Err(input(
                format!("{f}.at"),
                format!("{at} m is off cargo '{beam}' (0 to {len} m)"),
            ));
        }
        Ok(())
    };
    for (i, sd) in t.saddle.iter().enumerate() {
        let f = format!("saddle '{}'", sd.name);
        if t.saddle[..i].iter().any(|o| o.name == sd.name) {
            return Err(input(
                format!("saddle[{i}].name"),
                format!("'{}' is used twice", sd.name),
            ));
        }
        check_saddle(sd, &f)?;
        on_cargo(&f, &sd.cargo, sd.at)?;
    }
    for (i, l) in t.lashing.iter().enumerate() {
        let f = format!("lashing '{}'", l.name);
        if t.lashing[..i].iter().any(|o| o.name == l.name)
            || t.saddle.iter().any(|o| o.name == l.name)
        {
            return Err(input(
                format!("lashing[{i}].name"),
                format!("'{}' is used twice", l.name),
            ));
        }
        positive(&format!("{f}.stiffness"), l.stiffness)?;
        non_negative(&format!("{f}.pretension"), l.pretension)?;
        on_cargo(&f, &l.cargo, l.at)?;
        if let Some((_, hl)) = hull {
            if !(l.hull_at >= 0.0 && l.hull_at <= hl) {
                return Err(input(
                    format!("{f}.hull_at"),
                    format!("{} m is off the hull (0 to {hl} m)", l.hull_at),
                ));
            }
        }
    }
    for (i, st) in t.stopper.iter().enumerate() {
        let f = format!("stopper '{}'", st.name);
        if t.stopper[..i].iter().any(|o| o.name == st.name)
            || t.saddle.iter().any(|o| o.name == st.name)
            || t.lashing.iter().any(|o| o.name == st.name)
        {
            return Err(input(
                format!("stopper[{i}].name"),
                format!("'{}' is used twice", st.name),
            ));
        }
        positive(&format!("{f}.stiffness"), st.stiffness)?;
        for (k, v) in [
            ("gap", st.gap),
            ("hull_z", st.hull_z),
            ("cargo_z", st.cargo_z),
        ] {
            if !v.is_finite() {
                return Err(input(format!("{f}.{k}"), format!("{v} is not finite")));
            }
        }
        check_regularization(st.law, st.regularization, &f)?;
        on_cargo(&f, &st.cargo, st.at)?;
    }
    check_stopper_restraint(t, |b| cargo_len(b).unwrap_or(0.0))
}

/// A cargo with stoppers and frictionless saddles is held axially by the stoppers alone: it needs a
/// stopper each way (a linear one holds both ways), and no free travel between them, or its axial position
/// inside the clearance is undetermined (any position is an equilibrium while neither stopper touches).
fn check_stopper_restraint(t: &ScenarioTables, cargo_len: impl Fn(&str) -> f64) -> Result<()> {
    // friction at the saddles holds a cargo inside its stoppers' clearance
    for c in (t.cargo.iter()).filter(|c| t.has_stoppers(&c.beam) && !t.has_friction(&c.beam)) {
        let len = cargo_len(&c.beam);
        // the smallest clearance of the stoppers that hold each way
        let mut clearance = [f64::INFINITY; 2];
        for st in t.stopper.iter().filter(|s| s.cargo == c.beam) {
            let ways: &[usize] = match (st.law, st.direction_on(len)) {
                (ContactLaw::Linear, _) => &[0, 1],
                (_, StopperDirection::Aft) => &[0],
                (_, StopperDirection::Forward) => &[1],
            };
            for &w in ways {
                let g = if st.law == ContactLaw::Linear {
                    f64::NEG_INFINITY
                } else {
                    st.gap
                };
                clearance[w] = clearance[w].min(g);
            }
        }
        for (w, name) in [(0, "aft"), (1, "forward")] {
            if clearance[w] == f64::INFINITY {
                return Err(input(
                    "stopper",
                    format!(
                        "cargo '{}' has no stopper against {name} motion: the stoppers alone hold it axially (add one with direction = \"{name}\", or law = \"linear\", or give its saddles friction)",
                        c.beam
                    ),
                ));
            }
        }
        let travel = clearance[0] + clearance[1];
        if travel > 0.0 {
            return Err(input(
                "stopper",
                format!(
                    "cargo '{}' would move freely over {travel} m between its stoppers: give clearances whose sum over an aft and a forward stopper is <= 0 (a negative gap is a preload), or its saddles friction",
                    c.beam
                ),
            ));
        }
    }
    Ok(())
}

fn check_regularization(law: ContactLaw, regularization: Option<f64>, f: &str) -> Result<()> {
    if law == ContactLaw::Regularized {
        match regularization {
            Some(p) => positive(&format!("{f}.regularization"), p)?,
            None => {
                return Err(input(
                    format!("{f}.regularization"),
                    "law = \"regularized\" needs regularization (1/m, e.g. 1000)",
                ))
            }
        }
    }
    Ok(())
}

fn check_saddle(sd: &SaddleFile, f: &str) -> Result<()> {
    positive(&format!("{f}.stiffness"), sd.stiffness)?;
    if !sd.gap.is_finite() {
        return Err(input(
            format!("{f}.gap"),
            format!("{} is not finite", sd.gap),
        ));
    }
    for (k, v) in [
        ("linear_stiffness", sd.linear_stiffness),
        ("rotational_stiffness", sd.rotational_stiffness),
        ("damping", sd.damping),
    ] {
        if let Some(v) = v {
            non_negative(&format!("{f}.{k}"), v)?;
        }
    }
    check_regularization(sd.law, sd.regularization, f)?;
    for (k, v) in [("mass", sd.mass), ("rotary_inertia", sd.rotary_inertia)] {
        if let Some(v) = v {
            non_negative(&format!("{f}.{k}"), v)?;
        }
    }
    match (sd.has_node(), sd.support_stiffness) {
        (true, None) => {
            return Err(input(
                format!("{f}.support_stiffness"),
                "a saddle with mass or rotary_inertia needs support_stiffness (N/m, the saddle structure between deck and saddle)",
            ))
        }
        (true, Some(k)) => positive(&format!("{f}.support_stiffness"), k)?,
        (false, Some(_)) => {
            return Err(input(
                format!("{f}.support_stiffness"),
                "belongs to a saddle with its own mass (give mass)",
            ))
        }
        (false, None) => {}
    }
    match (sd.rotary_inertia.is_some(), sd.support_rotational_stiffness) {
        (true, None) => {
            return Err(input(
                format!("{f}.support_rotational_stiffness"),
                "a saddle with rotary_inertia needs support_rotational_stiffness (N m/rad)",
            ))
        }
        (true, Some(k)) => positive(&format!("{f}.support_rotational_stiffness"), k)?,
        (false, Some(_)) => {
            return Err(input(
                format!("{f}.support_rotational_stiffness"),
                "belongs to a saddle with rotary_inertia",
            ))
        }
        (false, None) => {}
    }
    check_friction(sd, f)
}

/// The friction of a saddle: mu and the shear stiffness together, a contact that carries compression only,
/// and the regularised law's velocity scale.
fn check_friction(sd: &SaddleFile, f: &str) -> Result<()> {
    let Some(mu) = sd.friction else {
        for (k, given) in [
            ("tangential_stiffness", sd.tangential_stiffness.is_some()),
            ("friction_velocity", sd.friction_velocity.is_some()),
            (
                "friction_law",
                sd.friction_law != FrictionLawFile::default(),
            ),
            ("hull_z", sd.hull_z.is_some()),
            ("cargo_z", sd.cargo_z.is_some()),
        ] {
            if given {
                return Err(input(
                    format!("{f}.{k}"),
                    "belongs to a saddle with friction (give friction, mu)",
                ));
            }
        }
        return Ok(());
    };
    non_negative(&format!("{f}.friction"), mu)?;
    match sd.tangential_stiffness {
        None => {
            return Err(input(
                format!("{f}.tangential_stiffness"),
                "a saddle with friction needs tangential_stiffness (N/m per item, the saddle's shear stiffness)",
            ))
        }
        Some(k) => positive(&format!("{f}.tangential_stiffness"), k)?,
    }
    match (sd.friction_law, sd.friction_velocity) {
        (FrictionLawFile::Regularized, None) => return Err(input(
            format!("{f}.friction_velocity"),
            "friction_law = \"regularized\" needs friction_velocity (m/s, the slip velocity scale)",
        )),
        (FrictionLawFile::Regularized, Some(v)) => positive(&format!("{f}.friction_velocity"), v)?,
        (FrictionLawFile::Coulomb, Some(_)) => {
            return Err(input(
                format!("{f}.friction_velocity"),
                "belongs to friction_law = \"regularized\"",
            ))
        }
        (FrictionLawFile::Coulomb, None) => {}
    }
    if sd.law == ContactLaw::Linear {
        return Err(input(
            format!("{f}.law"),
            "\"linear\" carries tension, which cannot limit friction: a saddle with friction needs law = \"unilateral\" or \"regularized\"",
        ));
    }
    if sd.has_node() {
        return Err(input(
            format!("{f}.friction"),
            "friction acts between the cargo and the deck: a saddle with its own node (mass, rotary_inertia) cannot have it",
        ));
    }
    for (k, v) in [("hull_z", sd.hull_z), ("cargo_z", sd.cargo_z)] {
        match v {
            None => {
                return Err(input(
                    format!("{f}.{k}"),
                    "a saddle with friction needs hull_z and cargo_z (m, the contact's height above the hull's axis and relative to the cargo's)",
                ))
            }
            Some(v) if !v.is_finite() => {
                return Err(input(format!("{f}.{k}"), format!("{v} is not finite")))
            }
            Some(_) => {}
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scenario_keys_are_the_tables_fields_and_none_is_the_beam_models() {
        // serde lists the fields of the tables when a key is unknown
        let e = toml::from_str::<ScenarioTables>("wavse = 1")
            .unwrap_err()
            .to_string();
        let listed = e.matches('`').count() / 2 - 1;
        assert_eq!(listed, SCENARIO_KEYS.len(), "{e}");
        for k in SCENARIO_KEYS {
            assert!(e.contains(&format!("`{k}`")), "{k}: {e}");
            assert!(!shipcargo_vessel::config::MODEL_KEYS.contains(k), "{k}");
            assert_ne!(*k, "vessel");
        }
    }
}
