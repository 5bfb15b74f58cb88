//! The `[vessel]` table of a scenario file (docs/scenario-schema.md) and the split of a scenario file into
//! the beam-model part (docs/model-schema.md) and the scenario tables that other layers read.

use crate::error::{Result, VesselError};
use serde::{Deserialize, Serialize};

/// Top-level keys of the beam-model schema (docs/model-schema.md). A scenario file's other keys are
/// `[vessel]`, read here, and the tables of the layers above the vessel, which this crate does not read.
pub const MODEL_KEYS: &[&str] = &[
    "gravity",
    "beam",
    "support",
    "spring",
    "damper",
    "mass",
    "load",
    "distributed_load",
    "foundation",
    "prescribed",
    "rayleigh",
    "mesh_point",
];

/// Hydrostatic restoring distribution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Hydrostatics {
    /// rho g b(x) on the deflection plus the sectional rotational spring rho g S(x) (z_B - z_G) on the
    /// section rotation, (z_B - z_G) uniform and taken from the database's C55 (rho g V (z_B - z_G) distributed
    /// with the submerged volume); without the database's hydrostatic stiffness, as `strip`.
    #[default]
    Sectional,
    /// rho g b(x) of the station table alone (C55 without rho g V (z_B - z_G)).
    Strip,
    /// rho g b(x) tilted to the database's C33, C35, C55 (keeps C55's rho g V (z_B - z_G)).
    Fit,
}

/// Added-mass and damping distributions a(x; w), b(x; w).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Radiation {
    /// Fitted to the database's (33, 35, 55) moments at every database frequency.
    #[default]
    Fit,
    /// The sectional table's a33, b33 as given.
    Sections,
    /// The sectional table's shapes tilted to the database's moments.
    SectionsMatched,
    /// No radiation (dry hull, hydrostatics only).
    None,
}

/// Wave load distribution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ExcitationKind {
    /// Pressure shape scaled to the database's heave force X3 (thesis eq. E.9-E.11).
    PressureHeave,
    /// Pressure shape scaled to the database's pitch moment X5.
    PressurePitch,
    /// Pressure shape times a complex linear function of x, reproducing both X3 and X5.
    #[default]
    PressureBoth,
    /// The sectional table's f3.
    Sections,
}

/// How the hydrodynamic coefficients depend on the harmonic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum FrequencyDependence {
    /// Harmonic k sees a(x; k w), b(x; k w); k = 0 sees hydrostatics only.
    #[default]
    Harmonic,
    /// Every harmonic uses the fundamental's a(x; w), b(x; w) (a constant-coefficient time-domain model).
    Frozen,
}

/// The hull's surge (its axial rigid-body motion).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Surge {
    /// The hull's axial motion held at the reference point; no surge radiation or excitation.
    #[default]
    Held,
    /// Surge released with the database's surge added mass, damping and excitation and their coupling
    /// with heave and pitch (docs/vessel.md, "Surge"); held for the static solve only.
    Free,
}

impl Surge {
    pub fn name(self) -> &'static str {
        match self {
            Surge::Held => "held",
            Surge::Free => "free",
        }
    }
}

/// Format of the hydrodynamic database file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum HydroFormat {
    Wamit,
    Json,
    Csv,
    Hdf5,
}

fn default_heading() -> f64 {
    180.0
}

/// Ballast of the loading condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Ballast {
    /// The station table's masses and the cargo as they are.
    #[default]
    None,
    /// Adds (c0 + c1 x) S(x) kg/m (S the submerged sectional area) so that weight = buoyancy and LCG = LCB
    /// with the cargo aboard.
    Auto,
}

impl Ballast {
    pub fn name(self) -> &'static str {
        match self {
            Ballast::None => "none",
            Ballast::Auto => "auto",
        }
    }
}

/// The `[vessel]` table as written in the file.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct VesselFile {
    /// Name of the `[[beam]]` that is the hull; absent: generated from the station table.
    pub beam: Option<String>,
    /// Name of the generated hull beam (default "hull").
    pub name: Option<String>,
    /// Element size of the generated hull beam, m (default: hull length / 100).
    pub element_size: Option<f64>,
    /// Young's modulus of the generated hull, Pa (default 205e9): I = EI / E (bending stresses, if asked).
    pub youngs_modulus: Option<f64>,
    /// Station table CSV (relative to the scenario file).
    pub stations: String,
    /// Hydrodynamic database: WAMIT prefix, project JSON, CSV table(s) or the store's HDF5.
    pub hydro: String,
    /// Format of `hydro`; absent: from the extension (.json, .h5/.hdf5, .csv; otherwise WAMIT).
    pub hydro_format: Option<HydroFormat>,
    /// Position on the hull beam of the database reference point (x_db = x_beam - origin); absent: the
    /// hull beam starts at the first station.
    pub origin: Option<f64>,
    #[serde(default = "default_heading")]
    pub heading_deg: f64,
    /// Water density, kg/m^3 (default: the database's, 1025 for WAMIT files).
    pub rho: Option<f64>,
    #[serde(default)]
    pub hydrostatics: Hydrostatics,
    #[serde(default)]
    pub radiation: Radiation,
    #[serde(default)]
    pub excitation: ExcitationKind,
    #[serde(default)]
    pub frequency_dependence: FrequencyDependence,
    /// Sectional table CSV for `radiation = "sections"`/`"sections-matched"` or `excitation = "sections"`.
    pub sections: Option<String>,
    /// Structural damping of the generated hull beam's elements, D = alpha M + beta K (hydrostatic and
    /// sea-fastening springs excluded); a named hull takes `rayleigh` on its `[[beam]]`.
    pub rayleigh: Option<HullDamping>,
    /// Ballast of the loading condition (the station table's `deadweight_kg_per_m` is everything except the
    /// scenario's cargo).
    #[serde(default)]
    pub ballast: Ballast,
    /// Run a loaded ship whose weight or LCG is off the buoyancy or LCB (the imbalance is reported).
    #[serde(default)]
    pub allow_unbalanced: bool,
    /// The hull's surge: `"held"` (default) or `"free"`.
    #[serde(default)]
    pub surge: Surge,
    /// Height of the hull beam's axis above the database reference point, m (default 0): the lever
    /// between the database's surge at the reference point and the beam's axial motion.
    pub axis_height: Option<f64>,
}

/// Rayleigh coefficients of the hull's structural damping.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HullDamping {
    #[serde(default)]
    pub alpha: f64,
    #[serde(default)]
    pub beta: f64,
}

impl VesselFile {
    /// Name of the hull beam: the named `[[beam]]`, or the generated beam's name ("hull" by default).
    pub fn hull_name(&self) -> String {
        self.beam
            .clone()
            .or(self.name.clone())
            .unwrap_or_else(|| "hull".into())
    }
}

/// A scenario file split into its beam-model part, its `[vessel]` table and the tables of other layers.
#[derive(Debug, Clone)]
pub struct ScenarioText {
    /// Directory of the scenario file: relative paths are taken from here.
    pub base_dir: std::path::PathBuf,
    /// Tables of the beam-model schema.
    pub model: toml::Table,
    /// The `[vessel]` table as written (read by [`ScenarioText::vessel`]).
    pub vessel_table: Option<toml::Value>,
    /// The tables of the layers above the vessel (cargo, sea-fastening, waves, ...): every top-level key
    /// that is neither the beam model's nor `vessel`. The vessel does not read them.
    pub layers: toml::Table,
    /// True when the file sets `gravity` (otherwise the vessel takes g from the database).
    pub has_gravity: bool,
}

impl ScenarioText {
    /// Parses TOML text; `source` names it in errors.
    pub fn parse(text: &str, source: &str, base_dir: &std::path::Path) -> Result<Self> {
        let table: toml::Table = toml::from_str(text).map_err(|e| {
            let msg = e.message().replace('\n', " ");
            let line = e
                .span()
                .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
            VesselError::input(
                match line {
                    Some(l) => format!("{source} line {l}"),
                    None => source.to_string(),
                },
                msg,
            )
        })?;
        let mut model = toml::Table::new();
        let mut layers = toml::Table::new();
        let mut vessel = None;
        for (k, v) in table {
            if k == "vessel" {
                vessel = Some(v);
            } else if MODEL_KEYS.contains(&k.as_str()) {
                model.insert(k, v);
            } else {
                layers.insert(k, v);
            }
        }
        let has_gravity = model.contains_key("gravity");
        Ok(ScenarioText {
            base_dir: base_dir.to_path_buf(),
            model,
            vessel_table: vessel,
            layers,
            has_gravity,
        })
    }

    /// Reads and parses a scenario file.
    pub fn from_path(path: &std::path::Path) -> Result<Self> {
        Ok(Self::read(path)?.0)
    }

    /// Reads and parses a scenario file, with the file's text as read (for a record of what was run).
    pub fn read(path: &std::path::Path) -> Result<(Self, String)> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            VesselError::input("scenario", format!("{}: cannot read: {e}", path.display()))
        })?;
        let dir = path
            .parent()
            .map(std::path::Path::to_path_buf)
            .unwrap_or_default();
        let parsed = Self::parse(&text, &path.display().to_string(), &dir)?;
        Ok((parsed, text))
    }

    /// The `[vessel]` table, if present.
    pub fn vessel(&self) -> Result<Option<VesselFile>> {
        // The surge key's own message: serde's would name the table, not the field.
        if let Some(v) = self.vessel_table.as_ref().and_then(|t| t.get("surge")) {
            if !matches!(v.as_str(), Some("held" | "free")) {
                return Err(VesselError::input(
                    "vessel.surge",
                    format!("{v} is not \"held\" or \"free\""),
                ));
            }
        }
        match &self.vessel_table {
            None => Ok(None),
            Some(v) => v
                .clone()
                .try_into()
                .map(Some)
                .map_err(|e: toml::de::Error| {
                    VesselError::input("vessel", e.message().replace('\n', " "))
                }),
        }
    }

    /// A path of the file, relative to the scenario's directory.
    pub fn resolve(&self, path: &str) -> std::path::PathBuf {
        let p = std::path::Path::new(path);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.base_dir.join(p)
        }
    }
}
