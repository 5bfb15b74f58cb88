//! The scenario tables of the coupled model (docs/scenario-schema.md, "Cargo and sea-fastening"):
//! `mode`, `linear`, `[[cargo]]`, `[[saddle]]`, `[[lashing]]`, `[[stopper]]`, `[[deck_motion]]`,
//! `[waves]`, `[analysis]`, `[sweep]`.

use serde::Deserialize;
use shipcargo_vessel::{ScenarioText, VesselError};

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
}

impl SaddleFile {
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

    /// Whether a cargo beam has stoppers (its axial motion is then theirs, not held at its first saddle).
    pub fn has_stoppers(&self, beam: &str) -> bool {
        self.stopper.iter().any(|s| s.cargo == beam)
    }

    /// Items carried by a cargo beam (1 for a beam that is no cargo).
    pub fn count_of(&self, beam: &str) -> u32 {
        self.cargo_of(beam).map_or(1, |c| c.count)
    }

    /// The tables of a parsed scenario file (the `[vessel]` table is the vessel crate's).
    pub fn from_scenario(s: &ScenarioText) -> Result<Self, VesselError> {
        let mut t = s.scenario.clone();
        t.remove("vessel");
        toml::Value::Table(t)
            .try_into()
            .map_err(|e: toml::de::Error| {
                VesselError::input("scenario", e.message().replace('\n', " "))
            })
    }
}
