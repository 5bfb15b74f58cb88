//! Wave-pressure distribution along the hull from a panel code's global excitation (thesis appendix E.2.1,
//! "Hydrodynamic load distribution", eq. E.7, E.9-E.11), and the station table it works on.
//!
//! # Model
//!
//! The pressure on the waterplane projection of station x has the shape of the undisturbed wave (thesis
//! eq. E.7), attenuated to the local draught d(x):
//!
//! ```text
//! P(x) = p_a e^{i eps} D(k, d(x)) e^{-i k x cos beta}        (complex amplitude, q = Re(Q e^{+i w t}))
//! f(x) = b(x) P(x)                                           (upward force per metre)
//! ```
//!
//! with D = e^{-k d} in deep water and cosh(k (h - d)) / cosh(k h) in finite depth, b the waterplane breadth,
//! beta the direction the waves travel (pi = head seas: e^{+i k x}, thesis' cos(w t + k x)). b and d are linear
//! between stations. The global heave force and pitch moment it implies are
//!
//! ```text
//! F3 = p_a e^{i eps} I3,   I3 = int b D e^{-i k x cos beta} dx
//! F5 = p_a e^{i eps} I5,   I5 = -int x b D e^{-i k x cos beta} dx     (pitch positive bow down)
//! ```
//!
//! # Optimisation (E.9-E.10)
//!
//! The thesis asks for the smallest pressure amplitude whose force sum reaches the diffraction force amplitude
//! at the instant of maximum heave force: min over eps of F3a / sum_i A_i e^{k z_i} cos(k x_i + eps), f > 0.
//! Since sum_i A_i e^{k z_i} cos(k x_i + eps) = Re(e^{i eps} I3) <= |I3|, the minimum is p_a = F3a / |I3|,
//! reached at eps = -arg I3 (a closed form; tests check it against a brute-force scan of the thesis
//! objective). We keep the force phase, which the thesis set to 0: eps = arg X3 - arg I3, so the
//! distribution's total force equals the complex diffraction force X3 exactly (phase included). The pitch
//! variant does the same with I5 and X5.
//!
//! Whichever variant is chosen, the other global quantity is then implied, not imposed; its mismatch with the
//! panel code (thesis Table E.4: 30 % in pitch at 0.6 rad/s) is reported by [`Mismatch`].
//!
//! # Nodal loads
//!
//! `nodal_force[i] = int N_i(x) f(x) dx` with hat functions N_i: the consistent nodal forces for a
//! piecewise-linear displacement field; they sum to F3 and their first moment is exactly -F5. For Hermite
//! (Euler-Bernoulli beam) elements [`PressureDistribution::hermite_nodal_loads`] gives forces and moments in
//! the beam's theta = dw/dx convention. All integrals use 6-point Gauss-Legendre on sub-intervals no longer
//! than 1/k, so short waves on a coarse station table are integrated accurately.

use num_complex::Complex64;
use shipcargo_tabular::{finite, Dialect, NumberError, Table};
use thiserror::Error;

use crate::waves::WaterDepth;

/// Errors of the station table and the pressure distribution.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum PressureError {
    #[error("{file}:{line}: {problem}")]
    Parse {
        file: String,
        line: usize,
        problem: String,
    },
    #[error("stations: {0}")]
    Stations(String),
    #[error("hydrodynamic database: {0}")]
    Database(String),
    #[error("wave number k = {0} 1/m must be finite and >= 0")]
    WaveNumber(f64),
    #[error("heading {0} rad must be finite")]
    Heading(f64),
    #[error("target {variant} amplitude {value} is not finite")]
    Target { variant: String, value: String },
    #[error(
        "{variant} variant: the wave shape integrates to |I| = {integral:e} (relative {relative:e}) at k = {k} 1/m; \
         the pressure amplitude would be unbounded (the thesis' peaks, fig. E.21)"
    )]
    Degenerate {
        variant: String,
        integral: f64,
        relative: f64,
        k: f64,
    },
}

/// Comma-separated, no quoting, case-insensitive column names.
const STATION_DIALECT: Dialect = Dialect {
    lowercase_header: true,
    ..Dialect::PLAIN
};

/// A station table (data/reference-vessel/stations.csv format, docs/hydro-distributions.md): x forward from
/// the database reference point, waterplane breadth and local draught, and optional structural columns.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StationTable {
    pub x: Vec<f64>,
    pub breadth: Vec<f64>,
    pub draught: Vec<f64>,
    /// Lightship mass per metre (kg/m), if given.
    pub lightship_mass_per_m: Option<Vec<f64>>,
    /// Deadweight mass per metre (kg/m), if given.
    pub deadweight_mass_per_m: Option<Vec<f64>>,
    /// Bending stiffness EI (N m^2), if given.
    pub ei: Option<Vec<f64>>,
    /// Shear stiffness GA (N), if given.
    pub ga: Option<Vec<f64>>,
    /// Axial stiffness EA of the hull girder (N), if given.
    #[serde(default)]
    pub ea: Option<Vec<f64>>,
    /// Submerged sectional area S(x) (m^2), if given: buoyancy for hulls that are not wall-sided; absent,
    /// S = b d. The breadth stays the waterline breadth of the hydrostatic spring.
    #[serde(default)]
    pub area: Option<Vec<f64>>,
}

impl StationTable {
    /// A table from plain arrays (structural columns absent).
    pub fn new(x: Vec<f64>, breadth: Vec<f64>, draught: Vec<f64>) -> Result<Self, PressureError> {
        let t = StationTable {
            x,
            breadth,
            draught,
            lightship_mass_per_m: None,
            deadweight_mass_per_m: None,
            ei: None,
            ga: None,
            ea: None,
            area: None,
        };
        t.validate()?;
        Ok(t)
    }

    /// Submerged sectional area at station i: the `area_m2` column, or b d for a wall-sided section.
    pub fn section_area(&self, i: usize) -> f64 {
        match &self.area {
            Some(a) => a[i],
            None => self.breadth[i] * self.draught[i],
        }
    }

    /// Submerged sectional areas at every station (m^2).
    pub fn section_areas(&self) -> Vec<f64> {
        (0..self.x.len()).map(|i| self.section_area(i)).collect()
    }

    fn validate(&self) -> Result<(), PressureError> {
        let n = self.x.len();
        if n < 2 {
            return Err(PressureError::Stations(format!(
                "need at least 2 stations, got {n}"
            )));
        }
        if self.breadth.len() != n || self.draught.len() != n {
            return Err(PressureError::Stations(format!(
                "{} x values, {} breadths, {} draughts",
                n,
                self.breadth.len(),
                self.draught.len()
            )));
        }
        for i in 0..n {
            if !self.x[i].is_finite() || (i > 0 && self.x[i] <= self.x[i - 1]) {
                return Err(PressureError::Stations(format!(
                    "x[{i}] = {} m: x must be finite and strictly increasing",
                    self.x[i]
                )));
            }
            if !(self.breadth[i].is_finite() && self.breadth[i] >= 0.0) {
                return Err(PressureError::Stations(format!(
                    "breadth[{i}] = {} m must be >= 0",
                    self.breadth[i]
                )));
            }
            if !(self.draught[i].is_finite() && self.draught[i] >= 0.0) {
                return Err(PressureError::Stations(format!(
                    "draught[{i}] = {} m must be >= 0",
                    self.draught[i]
                )));
            }
        }
        for (name, col) in [("ea_n", &self.ea), ("area_m2", &self.area)] {
            if let Some(v) = col {
                if v.len() != n {
                    return Err(PressureError::Stations(format!(
                        "{} values of {name} for {n} stations",
                        v.len()
                    )));
                }
                if let Some(i) = v.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
                    return Err(PressureError::Stations(format!(
                        "{name} at x = {} m is {}: it must be > 0 and finite",
                        self.x[i], v[i]
                    )));
                }
            }
        }
        Ok(())
    }

    /// Parses the CSV station table: '#' comment lines, one header line naming the columns, then one row per
    /// station. Required columns `x_m`, `breadth_m`, `draught_m`; optional `lightship_kg_per_m`,
    /// `deadweight_kg_per_m`, `ei_n_m2`, `ga_n`, `ea_n`, `area_m2`; other columns are ignored. `source` names the file in errors.
    pub fn from_csv_str(text: &str, source: &str) -> Result<Self, PressureError> {
        let perr = |line: usize, problem: String| PressureError::Parse {
            file: source.into(),
            line,
            problem,
        };
        let table = Table::parse(text, &STATION_DIALECT).map_err(|e| perr(1, e.to_string()))?;
        let h = table
            .header
            .as_ref()
            .ok_or_else(|| perr(1, "no header line (x_m,breadth_m,draught_m,...)".into()))?;
        let mut rows: Vec<(usize, Vec<f64>)> = Vec::with_capacity(table.rows.len());
        for row in &table.rows {
            let line = row.line as usize;
            if row.len() != h.len() {
                return Err(perr(
                    line,
                    format!("{} fields, the header has {}", row.len(), h.len()),
                ));
            }
            let mut vals = Vec::with_capacity(row.len());
            for (name, f) in h.names().iter().zip(row.fields()) {
                vals.push(finite(f).map_err(|e| {
                    perr(
                        line,
                        match e {
                            NumberError::NotANumber => {
                                format!("column '{name}': '{f}' is not a number")
                            }
                            NumberError::NotFinite(_) => {
                                format!("column '{name}': value {f} is not finite")
                            }
                        },
                    )
                })?);
            }
            rows.push((line, vals));
        }
        let hline = h.line as usize;
        let col = |name: &str| h.position(name);
        let need = |name: &str| {
            col(name).ok_or_else(|| perr(hline, format!("required column '{name}' missing")))
        };
        let (cx, cb, cd) = (need("x_m")?, need("breadth_m")?, need("draught_m")?);
        if rows.len() < 2 {
            return Err(perr(
                hline,
                format!("{} station rows; need at least 2", rows.len()),
            ));
        }
        for w in rows.windows(2) {
            if w[1].1[cx] <= w[0].1[cx] {
                return Err(perr(
                    w[1].0,
                    format!(
                        "x_m = {} does not increase (previous {})",
                        w[1].1[cx], w[0].1[cx]
                    ),
                ));
            }
        }
        for (l, r) in &rows {
            if r[cb] < 0.0 || r[cd] < 0.0 {
                return Err(perr(
                    *l,
                    format!("negative breadth_m {} or draught_m {}", r[cb], r[cd]),
                ));
            }
        }
        let get = |c: usize| rows.iter().map(|(_, r)| r[c]).collect::<Vec<f64>>();
        let opt = |name: &str| col(name).map(get);
        let t = StationTable {
            x: get(cx),
            breadth: get(cb),
            draught: get(cd),
            lightship_mass_per_m: opt("lightship_kg_per_m"),
            deadweight_mass_per_m: opt("deadweight_kg_per_m"),
            ei: opt("ei_n_m2"),
            ga: opt("ga_n"),
            ea: opt("ea_n"),
            area: opt("area_m2"),
        };
        t.validate()?;
        Ok(t)
    }

    /// Waterplane area int b dx (m^2), b linear between stations.
    pub fn waterplane_area(&self) -> f64 {
        self.x
            .windows(2)
            .zip(self.breadth.windows(2))
            .map(|(x, b)| 0.5 * (x[1] - x[0]) * (b[0] + b[1]))
            .sum()
    }
}

/// Which global quantity the distribution is made to reproduce.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PressureVariant {
    /// Match the heave force X3 (thesis eq. E.10).
    Heave,
    /// Match the pitch moment X5 (thesis' alternative, fig. E.22).
    Pitch,
}

impl std::fmt::Display for PressureVariant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            PressureVariant::Heave => "heave",
            PressureVariant::Pitch => "pitch",
        })
    }
}

/// Integrals of the unit-pressure wave shape over the hull (p_a = 1 Pa, eps = 0).
#[derive(Debug, Clone, PartialEq)]
pub struct WaveShape {
    /// I3 = int b D e^{-i k x cos beta} dx (N per Pa).
    pub heave: Complex64,
    /// I5 = -int x b D e^{-i k x cos beta} dx (N m per Pa).
    pub pitch: Complex64,
    /// int N_i b D e^{-i k x cos beta} dx per station (hat functions).
    pub nodal: Vec<Complex64>,
    /// Hermite element loads per station: (force, moment in theta = dw/dx convention).
    pub hermite: Vec<(Complex64, Complex64)>,
    /// int b dx and int |x| b dx: scales for "small" integrals.
    pub area: f64,
    pub first_moment_abs: f64,
}

/// 6-point Gauss-Legendre nodes and weights on [-1, 1].
pub const GL6: [(f64, f64); 6] = [
    (-0.932_469_514_203_152, 0.171_324_492_379_170),
    (-0.661_209_386_466_265, 0.360_761_573_048_139),
    (-0.238_619_186_083_197, 0.467_913_934_572_691),
    (0.238_619_186_083_197, 0.467_913_934_572_691),
    (0.661_209_386_466_265, 0.360_761_573_048_139),
    (0.932_469_514_203_152, 0.171_324_492_379_170),
];

/// Attenuation of the incident-wave pressure at depth `d` below the waterline: e^{-k d}, or
/// cosh(k (h - d)) / cosh(k h) in finite depth (overflow-free form).
pub fn attenuation(k: f64, d: f64, depth: WaterDepth) -> f64 {
    match depth {
        WaterDepth::Infinite => (-k * d).exp(),
        WaterDepth::Finite(h) => {
            let z = -d.min(h);
            (k * z).exp() * (1.0 + (-2.0 * k * (h + z)).exp()) / (1.0 + (-2.0 * k * h).exp())
        }
    }
}

/// Integrates the unit wave-pressure shape over the stations (see the module documentation).
pub fn wave_shape(
    stations: &StationTable,
    k: f64,
    heading: f64,
    depth: WaterDepth,
) -> Result<WaveShape, PressureError> {
    stations.validate()?;
    if !(k.is_finite() && k >= 0.0) {
        return Err(PressureError::WaveNumber(k));
    }
    if !heading.is_finite() {
        return Err(PressureError::Heading(heading));
    }
    if let WaterDepth::Finite(h) = depth {
        if !(h.is_finite() && h > 0.0) {
            return Err(PressureError::Stations(format!(
                "water depth {h} m must be > 0"
            )));
        }
    }
    let kc = k * heading.cos();
    let n = stations.x.len();
    let mut nodal = vec![Complex64::new(0.0, 0.0); n];
    let mut hermite = vec![(Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0)); n];
    let (mut i3, mut i5) = (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0));
    let (mut area, mut fm) = (0.0, 0.0);
    for e in 0..n - 1 {
        let (xa, xb) = (stations.x[e], stations.x[e + 1]);
        let le = xb - xa;
        // sub-intervals no longer than 1/k (and than the element) for the oscillating and decaying factors
        let m = ((k * le).ceil() as usize).max(1);
        for sub in 0..m {
            let (s0, s1) = (sub as f64 / m as f64, (sub + 1) as f64 / m as f64);
            for (g, wg) in GL6 {
                let s = s0 + 0.5 * (g + 1.0) * (s1 - s0);
                let wq = wg * 0.5 * (s1 - s0) * le;
                let x = xa + s * le;
                let b = stations.breadth[e] * (1.0 - s) + stations.breadth[e + 1] * s;
                let d = stations.draught[e] * (1.0 - s) + stations.draught[e + 1] * s;
                let f = Complex64::from_polar(b * attenuation(k, d, depth), -kc * x) * wq;
                i3 += f;
                i5 -= f * x;
                area += b * wq;
                fm += b * x.abs() * wq;
                nodal[e] += f * (1.0 - s);
                nodal[e + 1] += f * s;
                // cubic Hermite shape functions, theta = dw/dx
                let (h1, h2) = (
                    1.0 - 3.0 * s * s + 2.0 * s * s * s,
                    le * (s - 2.0 * s * s + s * s * s),
                );
                let (h3, h4) = (3.0 * s * s - 2.0 * s * s * s, le * (-s * s + s * s * s));
                hermite[e].0 += f * h1;
                hermite[e].1 += f * h2;
                hermite[e + 1].0 += f * h3;
                hermite[e + 1].1 += f * h4;
            }
        }
    }
    Ok(WaveShape {
        heave: i3,
        pitch: i5,
        nodal,
        hermite,
        area,
        first_moment_abs: fm,
    })
}

/// A pressure distribution matched to one global quantity, with everything it implies.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PressureDistribution {
    pub variant: PressureVariant,
    pub k: f64,
    pub heading: f64,
    /// Pressure amplitude p_a (Pa per metre of wave amplitude when the target is per unit amplitude).
    pub amplitude: f64,
    /// Phase eps (rad) of the pressure relative to the undisturbed wave shape.
    pub phase: f64,
    /// The phase that maximises the thesis objective E.10 (eps = -arg I), i.e. the thesis' result with its
    /// force phase set to 0.
    pub thesis_phase: f64,
    pub x: Vec<f64>,
    /// Consistent nodal forces (N), complex amplitudes.
    pub nodal_force: Vec<Complex64>,
    /// Hermite (cubic beam element) consistent nodal forces (N).
    pub hermite_force: Vec<Complex64>,
    /// Hermite consistent nodal moments (N m, beam theta = dw/dx convention).
    pub hermite_moment: Vec<Complex64>,
    /// Heave force the distribution implies (N).
    pub heave_force: Complex64,
    /// Pitch moment the distribution implies (N m, pitch positive bow down).
    pub pitch_moment: Complex64,
}

impl PressureDistribution {
    /// Amplitudes |F_i| of the nodal forces.
    pub fn nodal_amplitude(&self) -> Vec<f64> {
        self.nodal_force.iter().map(|f| f.norm()).collect()
    }

    /// Phases (rad) of the nodal forces: F_i(t) = |F_i| cos(w t + phase_i).
    pub fn nodal_phase(&self) -> Vec<f64> {
        self.nodal_force.iter().map(|f| f.arg()).collect()
    }

    /// Hermite consistent nodal (force, moment) pairs for beam elements between the stations.
    pub fn hermite_nodal_loads(&self) -> Vec<(Complex64, Complex64)> {
        self.hermite_force
            .iter()
            .cloned()
            .zip(self.hermite_moment.iter().cloned())
            .collect()
    }
}

/// Finds the pressure amplitude and phase so that the distribution reproduces `target` (the complex heave
/// force X3 in N, or pitch moment X5 in N m, per unit wave amplitude or for a given amplitude — the
/// distribution scales with it), and returns the nodal loads and the implied global force and moment.
pub fn pressure_distribution(
    stations: &StationTable,
    k: f64,
    heading: f64,
    depth: WaterDepth,
    variant: PressureVariant,
    target: Complex64,
) -> Result<PressureDistribution, PressureError> {
    if !(target.re.is_finite() && target.im.is_finite()) {
        return Err(PressureError::Target {
            variant: variant.to_string(),
            value: target.to_string(),
        });
    }
    let shape = wave_shape(stations, k, heading, depth)?;
    let (integral, scale) = match variant {
        PressureVariant::Heave => (shape.heave, shape.area),
        PressureVariant::Pitch => (shape.pitch, shape.first_moment_abs),
    };
    // Below this the target would need an unbounded pressure: report rather than return a huge number.
    let relative = integral.norm() / scale.max(f64::MIN_POSITIVE);
    if relative < 1e-9 {
        return Err(PressureError::Degenerate {
            variant: variant.to_string(),
            integral: integral.norm(),
            relative,
            k,
        });
    }
    let c = target / integral; // p_a e^{i eps}
    let hermite: Vec<(Complex64, Complex64)> =
        shape.hermite.iter().map(|(f, m)| (f * c, m * c)).collect();
    Ok(PressureDistribution {
        variant,
        k,
        heading,
        amplitude: c.norm(),
        phase: c.arg(),
        thesis_phase: -integral.arg(),
        x: stations.x.clone(),
        nodal_force: shape.nodal.iter().map(|f| f * c).collect(),
        hermite_force: hermite.iter().map(|(f, _)| *f).collect(),
        hermite_moment: hermite.iter().map(|(_, m)| *m).collect(),
        heave_force: shape.heave * c,
        pitch_moment: shape.pitch * c,
    })
}

/// Implied vs panel-code global loads.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Mismatch {
    /// |F3 implied| / |X3| - 1.
    pub heave_amplitude: f64,
    /// arg(F3 implied / X3) (rad).
    pub heave_phase: f64,
    /// |F5 implied| / |X5| - 1.
    pub pitch_amplitude: f64,
    /// arg(F5 implied / X5) (rad).
    pub pitch_phase: f64,
}

impl Mismatch {
    /// Compares the distribution's implied heave force and pitch moment with the panel code's X3, X5.
    pub fn of(dist: &PressureDistribution, x3: Complex64, x5: Complex64) -> Self {
        let r3 = dist.heave_force / x3;
        let r5 = dist.pitch_moment / x5;
        Mismatch {
            heave_amplitude: r3.norm() - 1.0,
            heave_phase: r3.arg(),
            pitch_amplitude: r5.norm() - 1.0,
            pitch_phase: r5.arg(),
        }
    }
}

/// A distribution built from a [`crate::HydroDatabase`] and its comparison with the database's excitation.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DatabasePressure {
    pub omega: f64,
    pub distribution: PressureDistribution,
    /// The panel code's heave force X3 and pitch moment X5 at omega (N and N m per metre of wave amplitude).
    pub heave_target: Complex64,
    pub pitch_target: Complex64,
    pub mismatch: Mismatch,
}

/// Convenience wrapper on a [`crate::HydroDatabase`]: k from its depth and g, X3 and X5 interpolated at
/// `omega` (amplitude and unwrapped phase, no extrapolation; within 1e-6 of a tabulated frequency that one is
/// used, [`crate::fit::snap_to_table`]) for a tabulated `heading` (rad).
pub fn pressure_from_database(
    db: &crate::HydroDatabase,
    stations: &StationTable,
    omega: f64,
    heading: f64,
    variant: PressureVariant,
) -> Result<DatabasePressure, PressureError> {
    let dberr = |e: crate::HydroError| PressureError::Database(e.to_string());
    let omega = crate::fit::snap_to_table(&db.omega, omega);
    let x = db
        .excitation_at(omega, heading, crate::database::Interpolation::default())
        .map_err(dberr)?;
    let exc = db.excitation.as_ref().map(|e| e.dofs).unwrap_or([false; 6]);
    if !(exc[2] && exc[4]) {
        return Err(PressureError::Database(
            "the database has no heave and pitch excitation".into(),
        ));
    }
    let depth = db
        .depth
        .map(WaterDepth::Finite)
        .unwrap_or(WaterDepth::Infinite);
    let k = crate::waves::wave_number(omega, depth, db.g)
        .map_err(|e| PressureError::Database(e.to_string()))?;
    let target = match variant {
        PressureVariant::Heave => x[2],
        PressureVariant::Pitch => x[4],
    };
    let distribution = pressure_distribution(stations, k, heading, depth, variant, target)?;
    let mismatch = Mismatch::of(&distribution, x[2], x[4]);
    Ok(DatabasePressure {
        omega,
        distribution,
        heave_target: x[2],
        pitch_target: x[4],
        mismatch,
    })
}
