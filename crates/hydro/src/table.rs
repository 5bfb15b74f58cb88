//! The documented CSV table format (docs/hydro.md, "CSV tables"): one file per quantity, dimensional SI
//! values, a `# key: value` header stating the quantity, the frequency column and the phase convention.
//!
//! ```text
//! # shipcargo hydro table
//! # quantity: excitation
//! # frequency: omega            (omega [rad/s] | period [s] | hz)
//! # phase_convention: lead      (lead: x = |X| cos(wt + phase); lag: x = |X| cos(wt - phase))
//! # phase_unit: deg             (deg | rad; headings use the same unit)
//! # rho: 1025
//! # g: 9.81
//! omega,heading,dof,amplitude,phase
//! 0.5,180,heave,1.21e7,-3.2
//! ```
//! Quantities and their columns:
//! * `added_mass`, `damping`: `<freq>,i,j,value` (i = force DOF, j = motion DOF; `added_mass` also accepts
//!   frequency `0` and `inf` rows for the zero/infinite-frequency limits);
//! * `hydrostatic`, `mass`: `i,j,value`;
//! * `excitation`, `froude_krylov`, `diffraction`, `rao`: `<freq>,heading,dof,amplitude,phase` or
//!   `<freq>,heading,dof,re,im` (the latter needs `# time_convention: exp(+iwt)` or `exp(-iwt)`).
//!
//! DOFs are names (`surge` ... `yaw`) or numbers 1-6. Optional header keys: `rho`, `g`, `depth`
//! (m or `infinite`), `reference_point` (`x y z`), `source`.

use crate::convention::{from_amplitude_phase, to_project, PhaseConvention, TimeConvention};
use crate::database::{dof_index, HydroDatabase, Matrix6, Provenance, WaveResponse, DOF_NAMES};
use crate::error::{HydroError, Result};
use crate::text::{inconsistent, number, parse_err};
use num_complex::Complex64;
use shipcargo_tabular::{Dialect, Row, Table as CsvTable};
use std::collections::{BTreeMap, BTreeSet};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// The quantity a table holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Quantity {
    AddedMass,
    Damping,
    Hydrostatic,
    Mass,
    Excitation,
    FroudeKrylov,
    Diffraction,
    Rao,
}

impl Quantity {
    fn parse(s: &str) -> Option<Self> {
        Some(match s.trim().to_ascii_lowercase().as_str() {
            "added_mass" => Self::AddedMass,
            "damping" => Self::Damping,
            "hydrostatic" | "hydrostatics" => Self::Hydrostatic,
            "mass" => Self::Mass,
            "excitation" => Self::Excitation,
            "froude_krylov" => Self::FroudeKrylov,
            "diffraction" => Self::Diffraction,
            "rao" => Self::Rao,
            _ => return None,
        })
    }

    fn name(self) -> &'static str {
        match self {
            Self::AddedMass => "added_mass",
            Self::Damping => "damping",
            Self::Hydrostatic => "hydrostatic",
            Self::Mass => "mass",
            Self::Excitation => "excitation",
            Self::FroudeKrylov => "froude_krylov",
            Self::Diffraction => "diffraction",
            Self::Rao => "rao",
        }
    }
}

/// Unit of the frequency column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum FrequencyColumn {
    Omega,
    Period,
    Hertz,
}

/// A parsed table: header values and typed content.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    pub file: String,
    pub quantity: Quantity,
    pub rho: Option<f64>,
    pub g: Option<f64>,
    /// `Some(None)` = stated infinite.
    pub depth: Option<Option<f64>>,
    pub reference_point: Option<[f64; 3]>,
    pub source: Option<String>,
    pub content: Content,
}

/// Typed content of a table.
#[derive(Clone, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)] // a handful per load
pub enum Content {
    /// Per-frequency 6x6 matrices (sorted omega), DOF mask, zero/infinite-frequency limits.
    Frequency {
        omega: Vec<f64>,
        matrices: Vec<Matrix6>,
        dofs: [bool; 6],
        zero: Option<Matrix6>,
        infinite: Option<Matrix6>,
    },
    /// One 6x6 matrix.
    Constant(Matrix6),
    /// Complex per heading (rad, sorted), omega (sorted), DOF; project convention.
    Wave {
        omega: Vec<f64>,
        heading: Vec<f64>,
        response: WaveResponse,
    },
}

/// Separators `,`, `;` or tab (one line may mix them), no quoting, case-insensitive column names.
const DIALECT: Dialect = Dialect {
    delimiters: b",;\t",
    quoting: false,
    flexible: true,
    lowercase_header: true,
};

/// omega (None = a limit), is-zero-limit, first line, matrix, (i, j) entries.
type FrequencyBlock = (Option<f64>, bool, usize, Matrix6, BTreeSet<(usize, usize)>);

/// The `# key: value` lines above the column line: lower-case key -> (value, line).
struct HeaderKeys(BTreeMap<String, (String, usize)>);

impl HeaderKeys {
    fn read(csv: &CsvTable, file: &str) -> Result<Self> {
        let mut keys = BTreeMap::new();
        for comment in csv.comments_before_header() {
            let line = comment.line as usize;
            if let Some((key, value)) = comment.text.split_once(':') {
                // Text after two spaces and '(' is a comment in the examples: "lead   (lead: ...)".
                let value = value.split("  (").next().unwrap_or("").trim().to_string();
                let key = key.trim().to_ascii_lowercase();
                if !key.contains(' ') {
                    if keys.contains_key(&key) {
                        return Err(parse_err(
                            file,
                            line,
                            format!("header key '{key}' given twice"),
                        ));
                    }
                    keys.insert(key, (value, line));
                }
            }
        }
        Ok(Self(keys))
    }

    fn get(&self, key: &str) -> Option<(&str, usize)> {
        self.0.get(key).map(|(v, l)| (v.as_str(), *l))
    }

    /// An optional positive number.
    fn positive(&self, file: &str, key: &str) -> Result<Option<f64>> {
        match self.get(key) {
            None => Ok(None),
            Some((v, l)) => {
                let x = number(file, l, key, v)?;
                if x <= 0.0 {
                    return Err(parse_err(file, l, format!("{key} = {x} must be positive")));
                }
                Ok(Some(x))
            }
        }
    }

    /// `Some(None)` = stated infinite.
    fn depth(&self, file: &str) -> Result<Option<Option<f64>>> {
        Ok(match self.get("depth") {
            None => None,
            Some((v, l)) => {
                let lv = v.to_ascii_lowercase();
                if lv == "inf" || lv == "infinite" || lv == "deep" {
                    Some(None)
                } else {
                    let d = number(file, l, "depth", v)?;
                    if d <= 0.0 {
                        return Err(parse_err(
                            file,
                            l,
                            format!("depth = {d} must be positive or 'infinite'"),
                        ));
                    }
                    Some(Some(d))
                }
            }
        })
    }

    fn reference_point(&self, file: &str) -> Result<Option<[f64; 3]>> {
        Ok(match self.get("reference_point") {
            None => None,
            Some((v, l)) => {
                let parts: Vec<&str> = v.split([' ', ',']).filter(|s| !s.is_empty()).collect();
                if parts.len() != 3 {
                    return Err(parse_err(
                        file,
                        l,
                        format!("reference_point needs 3 numbers, got '{v}'"),
                    ));
                }
                let mut p = [0.0; 3];
                for (k, s) in parts.iter().enumerate() {
                    p[k] = number(file, l, "reference_point", s)?;
                }
                Some(p)
            }
        })
    }
}

/// What the content readers share: the file, its header keys, its columns and its rows.
struct Body<'a> {
    file: &'a str,
    keys: &'a HeaderKeys,
    quantity: Quantity,
    cols: &'a [String],
    col_line: usize,
    rows: &'a [Row],
}

impl Body<'_> {
    fn freq_column(&self) -> Result<FrequencyColumn> {
        let (file, name, line) = (self.file, self.cols[0].as_str(), self.col_line);
        let declared = self
            .keys
            .get("frequency")
            .map(|(v, _)| v.to_ascii_lowercase());
        let from_col = match name {
            "omega" => FrequencyColumn::Omega,
            "period" => FrequencyColumn::Period,
            "hz" | "frequency_hz" => FrequencyColumn::Hertz,
            other => {
                return Err(parse_err(
                    file,
                    line,
                    format!("first column '{other}' must be omega [rad/s], period [s] or hz"),
                ))
            }
        };
        if let Some(d) = declared {
            let want = match d.as_str() {
                "omega" => FrequencyColumn::Omega,
                "period" => FrequencyColumn::Period,
                "hz" | "frequency_hz" => FrequencyColumn::Hertz,
                _ => return Err(inconsistent(file, format!("unknown '# frequency: {d}'"))),
            };
            if want != from_col {
                return Err(parse_err(
                    file,
                    line,
                    format!("header says frequency '{d}' but the first column is '{name}'"),
                ));
            }
        }
        Ok(from_col)
    }

    /// Frequency value -> omega (finite), or the limit markers 0 / inf (added mass only).
    fn to_omega(
        &self,
        fc: FrequencyColumn,
        line: usize,
        text: &str,
        allow_limits: bool,
    ) -> Result<Option<f64>> {
        let file = self.file;
        let lt = text.to_ascii_lowercase();
        let is_inf = lt == "inf" || lt == "infinity";
        let v = if is_inf {
            f64::INFINITY
        } else {
            number(file, line, "frequency", text)?
        };
        let omega = match fc {
            FrequencyColumn::Omega => v,
            FrequencyColumn::Hertz => 2.0 * PI * v,
            FrequencyColumn::Period => {
                if v == 0.0 {
                    f64::INFINITY
                } else if is_inf {
                    0.0
                } else {
                    2.0 * PI / v
                }
            }
        };
        if omega < 0.0 {
            return Err(parse_err(file, line, format!("negative frequency {text}")));
        }
        if omega == 0.0 || omega.is_infinite() {
            if allow_limits {
                return Ok(None);
            }
            return Err(parse_err(
                file,
                line,
                format!(
                    "frequency {text} is a zero/infinite limit, allowed only in added_mass tables"
                ),
            ));
        }
        Ok(Some(omega))
    }

    fn dof(&self, line: usize, text: &str, what: &str) -> Result<usize> {
        dof_index(text).ok_or_else(|| {
            parse_err(
                self.file,
                line,
                format!("{what}: '{text}' is not a DOF (surge..yaw or 1..6)"),
            )
        })
    }

    fn expect_cols(&self, want: &[&str]) -> Result<()> {
        let got: Vec<&str> = self.cols.iter().map(|s| s.as_str()).collect();
        if got[..] != want[..] {
            return Err(parse_err(
                self.file,
                self.col_line,
                format!(
                    "{} table needs columns '{}', found '{}'",
                    self.quantity.name(),
                    want.join(","),
                    got.join(",")
                ),
            ));
        }
        Ok(())
    }

    /// `hydrostatic`, `mass`: `i,j,value`.
    fn constant(&self) -> Result<Content> {
        let file = self.file;
        self.expect_cols(&["i", "j", "value"])?;
        let mut m = [[0.0; 6]; 6];
        let mut seen = BTreeSet::new();
        for row in self.rows {
            let line = row.line as usize;
            let i = self.dof(line, row.get(0), "i")?;
            let j = self.dof(line, row.get(1), "j")?;
            if !seen.insert((i, j)) {
                return Err(parse_err(
                    file,
                    line,
                    format!("({}, {}) given twice", DOF_NAMES[i], DOF_NAMES[j]),
                ));
            }
            m[i][j] = number(file, line, "value", row.get(2))?;
        }
        Ok(Content::Constant(m))
    }

    /// `added_mass`, `damping`: `<freq>,i,j,value`.
    fn frequency(&self) -> Result<Content> {
        let (file, quantity) = (self.file, self.quantity);
        let fc = self.freq_column()?;
        self.expect_cols(&[self.cols[0].as_str(), "i", "j", "value"])?;
        let mut per: Vec<FrequencyBlock> = vec![];
        let mut dofs = [false; 6];
        for row in self.rows {
            let line = row.line as usize;
            let lt = row.get(0).to_ascii_lowercase();
            let w = self.to_omega(fc, line, row.get(0), quantity == Quantity::AddedMass)?;
            // Limits: which one? omega 0 (or period inf) vs omega inf (or period 0).
            let zero_limit = w.is_none()
                && match fc {
                    FrequencyColumn::Period => lt == "inf" || lt == "infinity",
                    _ => lt != "inf" && lt != "infinity",
                };
            let i = self.dof(line, row.get(1), "i")?;
            let j = self.dof(line, row.get(2), "j")?;
            let v = number(file, line, "value", row.get(3))?;
            let pos = per.iter().position(|(pw, pz, ..)| match (pw, w) {
                (Some(a), Some(b)) => (a - b).abs() <= 1e-9 * a.abs(),
                (None, None) => *pz == zero_limit,
                _ => false,
            });
            let k = match pos {
                Some(k) => k,
                None => {
                    per.push((w, zero_limit, line, [[0.0; 6]; 6], BTreeSet::new()));
                    per.len() - 1
                }
            };
            if !per[k].4.insert((i, j)) {
                return Err(parse_err(
                    file,
                    line,
                    format!(
                        "({}, {}) given twice for frequency {}",
                        DOF_NAMES[i],
                        DOF_NAMES[j],
                        row.get(0)
                    ),
                ));
            }
            per[k].3[i][j] = v;
            dofs[i] = true;
            dofs[j] = true;
        }
        let mut zero = None;
        let mut infinite = None;
        let mut regular = vec![];
        for (w, z, line, m, pairs) in per {
            match w {
                Some(w) => regular.push((w, line, m, pairs)),
                None if z => zero = Some(m),
                None => infinite = Some(m),
            }
        }
        if regular.is_empty() {
            return Err(inconsistent(file, "no finite, non-zero frequency".into()));
        }
        check_monotonic_rows(
            file,
            &regular.iter().map(|r| (r.0, r.1)).collect::<Vec<_>>(),
        )?;
        let reference = regular[0].3.clone();
        for (w, line, _, pairs) in &regular {
            if let Some(p) = reference.symmetric_difference(pairs).next() {
                return Err(inconsistent(
                    file,
                    format!(
                        "frequency {w:.6} rad/s (first row at line {line}) does not have the same (i, j) entries as \
                         the first frequency: ({}, {}) differs (missing DOF or frequency rows)",
                        DOF_NAMES[p.0], DOF_NAMES[p.1]
                    ),
                ));
            }
        }
        regular.sort_by(|a, b| a.0.total_cmp(&b.0));
        Ok(Content::Frequency {
            omega: regular.iter().map(|r| r.0).collect(),
            matrices: regular.iter().map(|r| r.2).collect(),
            dofs,
            zero,
            infinite,
        })
    }

    /// `excitation`, `froude_krylov`, `diffraction`, `rao`: `<freq>,heading,dof,amplitude,phase` or
    /// `<freq>,heading,dof,re,im`.
    fn wave(&self) -> Result<Content> {
        let (file, quantity, cols) = (self.file, self.quantity, self.cols);
        let get = |key: &str| self.keys.get(key);
        let fc = self.freq_column()?;
        let polar = cols.len() == 5 && cols[3] == "amplitude" && cols[4] == "phase";
        let cartesian = cols.len() == 5 && cols[3] == "re" && cols[4] == "im";
        if !(polar || cartesian) || cols[1] != "heading" || cols[2] != "dof" {
            return Err(parse_err(
                file,
                self.col_line,
                format!(
                    "{} table needs columns '<freq>,heading,dof,amplitude,phase' or '<freq>,heading,dof,re,im', \
                     found '{}'",
                    quantity.name(),
                    cols.join(",")
                ),
            ));
        }
        let angle_unit = match get("phase_unit").map(|(v, l)| (v.to_ascii_lowercase(), l)) {
            None => {
                return Err(inconsistent(
                    file,
                    "missing '# phase_unit: deg|rad' (also used for headings)".into(),
                ))
            }
            Some((u, _)) if u == "deg" || u == "degree" || u == "degrees" => PI / 180.0,
            Some((u, _)) if u == "rad" || u == "radian" || u == "radians" => 1.0,
            Some((u, l)) => {
                return Err(parse_err(
                    file,
                    l,
                    format!("phase_unit '{u}' must be deg or rad"),
                ))
            }
        };
        let (phase_conv, time_conv) = if polar {
            let (v, l) = get("phase_convention").ok_or_else(|| {
                inconsistent(
                    file,
                    "missing '# phase_convention: lead|lag' for amplitude/phase columns".into(),
                )
            })?;
            let c = PhaseConvention::parse(v).ok_or_else(|| {
                parse_err(
                    file,
                    l,
                    format!("phase_convention '{v}' must be lead or lag"),
                )
            })?;
            (Some(c), None)
        } else {
            let (v, l) = get("time_convention").ok_or_else(|| {
                inconsistent(
                    file,
                    "missing '# time_convention: exp(+iwt)|exp(-iwt)' for re/im columns".into(),
                )
            })?;
            let c = TimeConvention::parse(v).ok_or_else(|| {
                parse_err(
                    file,
                    l,
                    format!("time_convention '{v}' must be exp(+iwt) or exp(-iwt)"),
                )
            })?;
            (None, Some(c))
        };
        // heading bits -> omega bits -> dof -> value
        let mut cells: BTreeMap<u64, BTreeMap<u64, BTreeMap<usize, Complex64>>> = BTreeMap::new();
        // Per heading, the distinct frequencies in file order (for the monotonic check).
        let mut runs: BTreeMap<u64, Vec<(f64, usize)>> = BTreeMap::new();
        let mut dofs = [false; 6];
        for row in self.rows {
            let line = row.line as usize;
            let w = self
                .to_omega(fc, line, row.get(0), false)?
                .expect("limits rejected");
            let h = number(file, line, "heading", row.get(1))? * angle_unit;
            let h = if h == 0.0 { 0.0 } else { h };
            let run = runs.entry(h.to_bits()).or_default();
            if run.last().map(|f| f.0) != Some(w) {
                run.push((w, line));
            }
            let d = self.dof(line, row.get(2), "dof")?;
            let a = number(file, line, cols[3].as_str(), row.get(3))?;
            let b = number(file, line, cols[4].as_str(), row.get(4))?;
            let value = match (phase_conv, time_conv) {
                (Some(pc), _) => {
                    if a < 0.0 {
                        return Err(parse_err(file, line, format!("amplitude {a} is negative")));
                    }
                    from_amplitude_phase(a, b * angle_unit, pc)
                }
                (_, Some(tc)) => to_project(Complex64::new(a, b), tc),
                _ => unreachable!(),
            };
            let slot = cells
                .entry(h.to_bits())
                .or_default()
                .entry(w.to_bits())
                .or_default();
            if slot.insert(d, value).is_some() {
                return Err(parse_err(
                    file,
                    line,
                    format!(
                        "{} at heading {} and frequency {} given twice",
                        DOF_NAMES[d],
                        row.get(1),
                        row.get(0)
                    ),
                ));
            }
            dofs[d] = true;
        }
        for run in runs.values() {
            check_monotonic_rows(file, run)?;
        }
        let mut headings: Vec<f64> = cells.keys().map(|k| f64::from_bits(*k)).collect();
        headings.sort_by(|a, b| a.total_cmp(b));
        let mut omegas: Vec<f64> = cells
            .values()
            .flat_map(|m| m.keys().copied())
            .collect::<BTreeSet<u64>>()
            .into_iter()
            .map(f64::from_bits)
            .collect();
        omegas.sort_by(|a, b| a.total_cmp(b));
        omegas.dedup();
        let mut values = vec![];
        for h in &headings {
            let per_w = &cells[&h.to_bits()];
            let mut row = vec![];
            for w in &omegas {
                let Some(cell) = per_w.get(&w.to_bits()) else {
                    return Err(inconsistent(
                        file,
                        format!(
                            "heading {} has no rows for omega {w:.6} rad/s (missing frequency)",
                            h / angle_unit
                        ),
                    ));
                };
                let mut v = [Complex64::new(0.0, 0.0); 6];
                for d in 0..6 {
                    match cell.get(&d) {
                        Some(c) => v[d] = *c,
                        None if dofs[d] => {
                            return Err(inconsistent(
                                file,
                                format!(
                                "heading {}, omega {w:.6} rad/s lacks DOF {} that other rows have",
                                h / angle_unit,
                                DOF_NAMES[d]
                            ),
                            ))
                        }
                        None => {}
                    }
                }
                row.push(v);
            }
            values.push(row);
        }
        Ok(Content::Wave {
            omega: omegas,
            heading: headings,
            response: WaveResponse { dofs, values },
        })
    }
}

/// Parses one CSV table (see the module docs). `file` names the source in messages.
pub fn parse_table(text: &str, file: &str) -> Result<Table> {
    let csv = CsvTable::parse(text, &DIALECT).map_err(|e| inconsistent(file, e.to_string()))?;
    let keys = HeaderKeys::read(&csv, file)?;
    let (qtext, qline) = keys.get("quantity").ok_or_else(|| {
        inconsistent(file, "missing '# quantity: ...' header line (added_mass, damping, hydrostatic, mass, excitation, froude_krylov, diffraction, rao)".into())
    })?;
    let quantity = Quantity::parse(qtext)
        .ok_or_else(|| parse_err(file, qline, format!("unknown quantity '{qtext}'")))?;
    let rho = keys.positive(file, "rho")?;
    let g = keys.positive(file, "g")?;
    let depth = keys.depth(file)?;
    let reference_point = keys.reference_point(file)?;
    let header = csv
        .header
        .as_ref()
        .ok_or_else(|| inconsistent(file, "no column header line".into()))?;
    if csv.rows.is_empty() {
        return Err(inconsistent(file, "no data rows".into()));
    }
    for row in &csv.rows {
        if row.len() != header.len() {
            return Err(parse_err(
                file,
                row.line as usize,
                format!(
                    "expected {} columns ({}), found {}",
                    header.len(),
                    header.join(","),
                    row.len()
                ),
            ));
        }
    }
    let body = Body {
        file,
        keys: &keys,
        quantity,
        cols: header.names(),
        col_line: header.line as usize,
        rows: &csv.rows,
    };
    let content = match quantity {
        Quantity::Hydrostatic | Quantity::Mass => body.constant()?,
        Quantity::AddedMass | Quantity::Damping => body.frequency()?,
        Quantity::Excitation | Quantity::FroudeKrylov | Quantity::Diffraction | Quantity::Rao => {
            body.wave()?
        }
    };
    Ok(Table {
        file: file.into(),
        quantity,
        rho,
        g,
        depth,
        reference_point,
        source: keys.get("source").map(|(v, _)| v.to_string()),
        content,
    })
}

/// Distinct frequencies in file order must be strictly monotonic (rows of one frequency contiguous).
fn check_monotonic_rows(file: &str, rows: &[(f64, usize)]) -> Result<()> {
    if rows.len() < 3 {
        return Ok(());
    }
    let increasing = rows[1].0 > rows[0].0;
    for w in rows.windows(2).skip(1) {
        if (w[1].0 > w[0].0) != increasing {
            return Err(parse_err(
                file,
                w[1].1,
                format!(
                    "frequency column is not monotonic (or rows of one frequency are not contiguous): {:.6} rad/s \
                     follows {:.6} rad/s",
                    w[1].0, w[0].0
                ),
            ));
        }
    }
    Ok(())
}

fn same_grid(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= 1e-6 * x.abs().max(y.abs()))
}

/// Reads CSV tables (one per quantity) into a database. Needs `added_mass` and `damping`; the others are
/// optional. Header constants must agree between files; rho and g default to 1025 and 9.81 when no file
/// states them.
pub fn load_tables(paths: &[PathBuf]) -> Result<HydroDatabase> {
    let mut tables = vec![];
    for p in paths {
        let text = read(p)?;
        tables.push(parse_table(&text, &p.display().to_string())?);
    }
    assemble_tables(tables)
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| HydroError::Io {
        file: path.display().to_string(),
        reason: e.to_string(),
    })
}

/// Assembles parsed tables into a database (see [`load_tables`]).
pub fn assemble_tables(tables: Vec<Table>) -> Result<HydroDatabase> {
    let mut notes = vec![];
    let mut by_q: BTreeMap<Quantity, Table> = BTreeMap::new();
    // Header constants must agree.
    let mut rho: Option<(f64, String)> = None;
    let mut g: Option<(f64, String)> = None;
    let mut depth: Option<(Option<f64>, String)> = None;
    let mut refp: Option<([f64; 3], String)> = None;
    let mut files = vec![];
    for t in tables {
        files.push(t.file.clone());
        macro_rules! agree {
            ($slot:ident, $val:expr, $name:literal) => {
                if let Some(v) = $val {
                    match &$slot {
                        Some((old, f)) if *old != v => {
                            return Err(inconsistent(
                                &t.file,
                                format!("{} = {:?} differs from {:?} in {f}", $name, v, old),
                            ))
                        }
                        _ => $slot = Some((v, t.file.clone())),
                    }
                }
            };
        }
        agree!(rho, t.rho, "rho");
        agree!(g, t.g, "g");
        agree!(depth, t.depth, "depth");
        agree!(refp, t.reference_point, "reference_point");
        if let Some(s) = &t.source {
            notes.push(format!("{}: source: {s}", t.file));
        }
        if let Some(old) = by_q.get(&t.quantity) {
            return Err(inconsistent(
                &t.file,
                format!(
                    "second {} table (the first is {})",
                    t.quantity.name(),
                    old.file
                ),
            ));
        }
        by_q.insert(t.quantity, t);
    }
    let take_freq =
        |q: Quantity, by_q: &mut BTreeMap<Quantity, Table>| -> Result<(String, Content)> {
            let t = by_q.remove(&q).ok_or_else(|| {
                HydroError::Missing(format!("no {} table among the inputs", q.name()))
            })?;
            Ok((t.file, t.content))
        };
    let (am_file, am) = take_freq(Quantity::AddedMass, &mut by_q)?;
    let (b_file, bm) = take_freq(Quantity::Damping, &mut by_q)?;
    let Content::Frequency {
        omega,
        matrices: added_mass,
        dofs,
        zero,
        infinite,
    } = am
    else {
        unreachable!()
    };
    let Content::Frequency {
        omega: omega_b,
        matrices: damping,
        dofs: dofs_b,
        zero: zb,
        infinite: ib,
    } = bm
    else {
        unreachable!()
    };
    if zb.is_some() || ib.is_some() {
        return Err(inconsistent(
            &b_file,
            "damping tables cannot have zero/infinite-frequency rows".into(),
        ));
    }
    if !same_grid(&omega, &omega_b) {
        return Err(inconsistent(
            &b_file,
            format!("frequencies differ from those of {am_file} (missing or extra frequency rows)"),
        ));
    }
    if dofs != dofs_b {
        return Err(inconsistent(
            &b_file,
            format!("DOFs differ from those of {am_file}"),
        ));
    }
    let constant = |q: Quantity, by_q: &mut BTreeMap<Quantity, Table>| -> Option<Matrix6> {
        by_q.remove(&q).map(|t| match t.content {
            Content::Constant(m) => m,
            _ => unreachable!(),
        })
    };
    let hydrostatic = constant(Quantity::Hydrostatic, &mut by_q);
    let mass = constant(Quantity::Mass, &mut by_q);
    let mut heading: Option<(Vec<f64>, String)> = None;
    let mut wave =
        |q: Quantity, by_q: &mut BTreeMap<Quantity, Table>| -> Result<Option<WaveResponse>> {
            let Some(t) = by_q.remove(&q) else {
                return Ok(None);
            };
            let Content::Wave {
                omega: w,
                heading: h,
                response,
            } = t.content
            else {
                unreachable!()
            };
            if !same_grid(&w, &omega) {
                return Err(inconsistent(
                    &t.file,
                    format!(
                        "frequencies differ from those of {am_file} (missing or extra frequencies)"
                    ),
                ));
            }
            match &heading {
                None => heading = Some((h, t.file.clone())),
                Some((h0, f0)) => {
                    if h0.len() != h.len() || h0.iter().zip(&h).any(|(a, b)| (a - b).abs() > 1e-9) {
                        return Err(inconsistent(
                            &t.file,
                            format!("headings differ from those of {f0}"),
                        ));
                    }
                }
            }
            if q != Quantity::Rao {
                for d in 0..6 {
                    if response.dofs[d] && !dofs[d] {
                        return Err(inconsistent(
                            &t.file,
                            format!(
                                "{} has DOF {} that the radiation tables lack",
                                q.name(),
                                DOF_NAMES[d]
                            ),
                        ));
                    }
                }
            }
            Ok(Some(response))
        };
    let excitation = wave(Quantity::Excitation, &mut by_q)?;
    let froude_krylov = wave(Quantity::FroudeKrylov, &mut by_q)?;
    let diffraction = wave(Quantity::Diffraction, &mut by_q)?;
    let rao = wave(Quantity::Rao, &mut by_q)?;
    let rho = rho.map(|r| r.0).unwrap_or_else(|| {
        notes.push("rho = 1025 kg/m^3 (default: no table states it)".into());
        1025.0
    });
    let g = g.map(|r| r.0).unwrap_or_else(|| {
        notes.push("g = 9.81 m/s^2 (default: no table states it)".into());
        9.81
    });
    let db = HydroDatabase {
        omega,
        heading: heading.map(|h| h.0).unwrap_or_default(),
        dofs,
        added_mass,
        damping,
        added_mass_zero: zero,
        added_mass_infinite: infinite,
        hydrostatic,
        excitation,
        froude_krylov,
        diffraction,
        rao,
        mass,
        reference_point: refp.map(|r| r.0).unwrap_or([0.0; 3]),
        rho,
        g,
        depth: depth.and_then(|d| d.0),
        provenance: Provenance {
            format: "csv".into(),
            files,
            notes,
        },
    };
    db.validate()?;
    Ok(db)
}
