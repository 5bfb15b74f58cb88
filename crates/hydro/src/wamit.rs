//! Readers for WAMIT numeric output (`.1`, `.2`/`.3`/`.3fk`/`.3sc`, `.4`, `.hst`, the `.gdf` header), the
//! route also for WASIM/WADAM results exported in WAMIT format.
//!
//! WAMIT writes non-dimensional values (manual ch. 3-4) with the density rho, gravity g, the length scale
//! L = ULEN of the GDF file and the wave amplitude A (values are per unit amplitude, so A = 1 m here):
//!
//! | file | quantity | stored value | k, m, n |
//! |------|----------|--------------|---------|
//! | `.1` | added mass `A_ij` | `A_ij / (rho L^k)` | k = 3 (i,j <= 3), 4 (one rotation), 5 (both) |
//! | `.1` | damping `B_ij` | `B_ij / (rho w L^k)` | same k |
//! | `.2/.3` | excitation `X_i` | `X_i / (rho g A L^m)` | m = 2 (force), 3 (moment) |
//! | `.4` | motion `xi_i` | `xi_i / (A / L^n)` | n = 0 (translation), 1 (rotation) |
//! | `.hst` | restoring `C_ij` | `C_ij / (rho g L^k)` | k = 2 (i,j <= 3), 3 (one rotation), 4 (both) |
//!
//! The first column is the wave period in seconds (WAMIT's default IPEROUT = 1); period -1 is the infinite
//! period (zero frequency) and period 0 the zero period (infinite frequency) added-mass limit, written with A
//! only. Indices follow WAMIT's definition: in `.1`, `I` is the force mode and `J` the motion mode
//! (`A_IJ` = force I due to motion J). Phases are WAMIT's `Re(X e^{+iwt}) = |X| cos(wt + Pha)`, relative to
//! the incident elevation at the origin: the project's convention, so no conjugation is applied.
//!
//! Caveats about files that only claim WAMIT format ([`WamitOptions`] has switches for both):
//! * Capytaine 3.0.0's `.1` export writes I = radiating and J = influenced DOF, the transpose of WAMIT's
//!   definition (set `transpose_radiation`).
//! * Capytaine 3.0.0's exporter writes WAMIT's own labels (period -1 = omega 0, period 0 = omega inf),
//!   although its docstring says the opposite; some development versions wrote them swapped. For files
//!   from such a writer set `swap_period_limits`: reading a correct file with it confuses A(0) and A(inf)
//!   (a factor of about two for the reference vessel's A33).

use crate::database::{dof_list, HydroDatabase, Matrix6, Provenance, WaveResponse, DOF_NAMES};
use crate::error::{HydroError, Result};
use crate::text::{inconsistent, mode, number, parse_err, whitespace_rows, Row};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// Meaning of the first column of the numeric files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum FirstColumn {
    /// Wave period in seconds (WAMIT default, IPEROUT = 1); -1 and 0 mark the zero/infinite-frequency limits.
    #[default]
    Period,
    /// Radian frequency in rad/s (IPEROUT = 2); 0 marks the zero-frequency limit.
    Omega,
}

/// Dimensional constants and dialect switches for reading WAMIT-format files.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WamitOptions {
    /// Water density; `None` = 1025 kg/m^3 (recorded in the provenance).
    pub rho: Option<f64>,
    /// Gravity; `None` = from the `.gdf` header when one is read, else 9.81 m/s^2.
    pub g: Option<f64>,
    /// Length scale ULEN; `None` = from the `.gdf` header when one is read, else 1 m.
    pub ulen: Option<f64>,
    /// Water depth, m; `None` = infinite (the numeric files do not carry it).
    pub depth: Option<f64>,
    /// Reference point of the data (WAMIT: the body origin), m.
    pub reference_point: [f64; 3],
    pub first_column: FirstColumn,
    /// Swap I and J of `.1` rows (Capytaine 3.0.0 export).
    pub transpose_radiation: bool,
    /// Read period -1 as omega = inf and period 0 as omega = 0: only for writers that swap WAMIT's labels
    /// (some Capytaine development versions; not 3.0.0).
    pub swap_period_limits: bool,
}

impl Default for WamitOptions {
    fn default() -> Self {
        WamitOptions {
            rho: None,
            g: None,
            ulen: None,
            depth: None,
            reference_point: [0.0; 3],
            first_column: FirstColumn::Period,
            transpose_radiation: false,
            swap_period_limits: false,
        }
    }
}

/// Resolved constants for undoing the non-dimensionalisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scales {
    pub rho: f64,
    pub g: f64,
    pub ulen: f64,
}

/// Number of rotational indices among the DOFs (0-based) given.
fn rotations(dofs: &[usize]) -> i32 {
    dofs.iter().filter(|&&d| d >= 3).count() as i32
}

/// `A_ij = Abar * rho L^k`, k = 3 + number of rotational indices.
pub fn radiation_scale(s: &Scales, i: usize, j: usize) -> f64 {
    s.rho * s.ulen.powi(3 + rotations(&[i, j]))
}

/// `X_i = Xbar * rho g A L^m`, m = 2 + (i rotational), A = 1 m.
pub fn excitation_scale(s: &Scales, i: usize) -> f64 {
    s.rho * s.g * s.ulen.powi(2 + rotations(&[i]))
}

/// `xi_i = xibar * A / L^n`, n = (i rotational), A = 1 m.
pub fn motion_scale(s: &Scales, i: usize) -> f64 {
    1.0 / s.ulen.powi(rotations(&[i]))
}

/// `C_ij = Cbar * rho g L^k`, k = 2 + number of rotational indices.
pub fn hydrostatic_scale(s: &Scales, i: usize, j: usize) -> f64 {
    s.rho * s.g * s.ulen.powi(2 + rotations(&[i, j]))
}

/// What the first column of a row stands for.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Abscissa {
    Omega(f64),
    ZeroFrequency,
    InfiniteFrequency,
}

fn abscissa(
    file: &str,
    row: &Row,
    value: f64,
    opt: &WamitOptions,
    allow_limits: bool,
) -> Result<Abscissa> {
    let out = match opt.first_column {
        FirstColumn::Period => {
            if value > 0.0 {
                Abscissa::Omega(2.0 * PI / value)
            } else if value == -1.0 {
                if opt.swap_period_limits {
                    Abscissa::InfiniteFrequency
                } else {
                    Abscissa::ZeroFrequency
                }
            } else if value == 0.0 {
                if opt.swap_period_limits {
                    Abscissa::ZeroFrequency
                } else {
                    Abscissa::InfiniteFrequency
                }
            } else {
                return Err(parse_err(
                    file,
                    row.line,
                    format!(
                        "period {value} is negative (only -1, the infinite-period limit, may be)"
                    ),
                ));
            }
        }
        FirstColumn::Omega => {
            if value > 0.0 {
                Abscissa::Omega(value)
            } else if value == 0.0 {
                Abscissa::ZeroFrequency
            } else {
                return Err(parse_err(
                    file,
                    row.line,
                    format!("frequency {value} rad/s is negative"),
                ));
            }
        }
    };
    if !allow_limits && !matches!(out, Abscissa::Omega(_)) {
        return Err(parse_err(
            file,
            row.line,
            format!("first column {value} is a zero/infinite-frequency limit, which this file cannot hold"),
        ));
    }
    Ok(out)
}

/// Groups rows into contiguous blocks of equal first-column value; checks that a value never reappears
/// and that the regular (non-limit) values are strictly monotonic.
fn blocks<'a, 'b>(
    file: &str,
    rows: &'b [Row<'a>],
    limits: &[f64],
) -> Result<Vec<(f64, Vec<&'b Row<'a>>)>> {
    let mut out: Vec<(f64, Vec<&Row>)> = vec![];
    let mut seen: BTreeMap<u64, usize> = BTreeMap::new();
    for row in rows {
        let v = number(file, row.line, "first column", row.fields[0])?;
        match out.last_mut() {
            Some((last, list)) if *last == v => list.push(row),
            _ => {
                if let Some(first) = seen.get(&v.to_bits()) {
                    return Err(parse_err(
                        file,
                        row.line,
                        format!(
                            "first-column value {v} appears again (its block began at line {first}); rows of one \
                             period must be contiguous"
                        ),
                    ));
                }
                seen.insert(v.to_bits(), row.line);
                out.push((v, vec![row]));
            }
        }
    }
    // Monotonic check over the regular values, in file order.
    let regular: Vec<(f64, usize)> = out
        .iter()
        .filter(|(v, _)| !limits.contains(v))
        .map(|(v, rows)| (*v, rows[0].line))
        .collect();
    if regular.len() >= 3 {
        let increasing = regular[1].0 > regular[0].0;
        for w in regular.windows(2).skip(1) {
            if (w[1].0 > w[0].0) != increasing {
                return Err(parse_err(
                    file,
                    w[1].1,
                    format!(
                        "period/frequency column is not monotonic: {} follows {} after {} values",
                        w[1].0,
                        w[0].0,
                        if increasing {
                            "increasing"
                        } else {
                            "decreasing"
                        }
                    ),
                ));
            }
        }
    }
    Ok(out)
}

fn limit_values(opt: &WamitOptions) -> Vec<f64> {
    match opt.first_column {
        FirstColumn::Period => vec![-1.0, 0.0],
        FirstColumn::Omega => vec![0.0],
    }
}

/// Added mass and damping read from a `.1` file, dimensional, sorted by increasing omega.
#[derive(Clone, Debug, PartialEq)]
pub struct RadiationTable {
    pub omega: Vec<f64>,
    pub dofs: [bool; 6],
    pub added_mass: Vec<Matrix6>,
    pub damping: Vec<Matrix6>,
    pub added_mass_zero: Option<Matrix6>,
    pub added_mass_infinite: Option<Matrix6>,
    /// Rows skipped (generalised modes > 6).
    pub skipped_rows: usize,
}

/// omega, first line, A, B, (I, J) entries of one period block.
type RegularBlock = (f64, usize, Matrix6, Matrix6, BTreeSet<(usize, usize)>);

/// Parses a WAMIT `.1` file (`PER I J Abar [Bbar]`).
pub fn parse_radiation(
    text: &str,
    file: &str,
    opt: &WamitOptions,
    s: &Scales,
) -> Result<RadiationTable> {
    let rows = whitespace_rows(text);
    if rows.is_empty() {
        return Err(inconsistent(file, "no data rows".into()));
    }
    let limits = limit_values(opt);
    let mut regular: Vec<RegularBlock> = vec![];
    let mut zero: Option<Matrix6> = None;
    let mut infinite: Option<Matrix6> = None;
    let mut dofs = [false; 6];
    let mut skipped = 0;
    let mut reference_pairs: Option<(BTreeSet<(usize, usize)>, f64)> = None;
    for (value, block) in blocks(file, &rows, &limits)? {
        let first = block[0];
        let kind = abscissa(file, first, value, opt, true)?;
        let mut a = [[0.0; 6]; 6];
        let mut b = [[0.0; 6]; 6];
        let mut pairs = BTreeSet::new();
        for row in &block {
            let n = row.fields.len();
            let is_limit = !matches!(kind, Abscissa::Omega(_));
            if !(n == 5 || (is_limit && n == 4)) {
                return Err(parse_err(
                    file,
                    row.line,
                    format!(
                        "expected 5 columns (PER I J A B){}, found {n}",
                        if is_limit {
                            " or 4 for a limit row"
                        } else {
                            ""
                        }
                    ),
                ));
            }
            let i = mode(file, row.line, "I", row.fields[1])?;
            let j = mode(file, row.line, "J", row.fields[2])?;
            let abar = number(file, row.line, "A", row.fields[3])?;
            let bbar = if n == 5 {
                number(file, row.line, "B", row.fields[4])?
            } else {
                0.0
            };
            let (Some(i), Some(j)) = (i, j) else {
                skipped += 1;
                continue;
            };
            let (i, j) = if opt.transpose_radiation {
                (j, i)
            } else {
                (i, j)
            };
            if !pairs.insert((i, j)) {
                return Err(parse_err(
                    file,
                    row.line,
                    format!(
                        "entry ({}, {}) given twice for first-column value {value}",
                        i + 1,
                        j + 1
                    ),
                ));
            }
            let scale = radiation_scale(s, i, j);
            a[i][j] = abar * scale;
            dofs[i] = true;
            dofs[j] = true;
            if let Abscissa::Omega(w) = kind {
                b[i][j] = bbar * scale * w;
            }
        }
        match kind {
            Abscissa::ZeroFrequency => zero = Some(a),
            Abscissa::InfiniteFrequency => infinite = Some(a),
            Abscissa::Omega(w) => {
                // Every period must list the same (I, J) entries: a truncated file drops the last ones.
                match &reference_pairs {
                    None => reference_pairs = Some((pairs.clone(), value)),
                    Some((reference, ref_value)) => {
                        if let Some(p) = reference.difference(&pairs).next() {
                            return Err(inconsistent(
                                file,
                                format!(
                                    "first-column value {value} (from line {}) lacks entry ({}, {}) that {ref_value} has \
                                     (truncated file or missing DOF)",
                                    first.line,
                                    p.0 + 1,
                                    p.1 + 1
                                ),
                            ));
                        }
                        if let Some(p) = pairs.difference(reference).next() {
                            return Err(inconsistent(
                                file,
                                format!(
                                    "first-column value {value} (from line {}) has entry ({}, {}) that {ref_value} lacks",
                                    first.line,
                                    p.0 + 1,
                                    p.1 + 1
                                ),
                            ));
                        }
                    }
                }
                regular.push((w, first.line, a, b, pairs));
            }
        }
    }
    if regular.is_empty() {
        return Err(inconsistent(
            file,
            "no finite, non-zero frequency in the file".into(),
        ));
    }
    regular.sort_by(|x, y| x.0.total_cmp(&y.0));
    for w in regular.windows(2) {
        if w[1].0 <= w[0].0 * (1.0 + 1e-12) {
            return Err(inconsistent(
                file,
                format!(
                    "frequencies {} and {} rad/s (lines {}, {}) coincide",
                    w[0].0, w[1].0, w[0].1, w[1].1
                ),
            ));
        }
    }
    if !dofs.iter().any(|d| *d) {
        return Err(inconsistent(
            file,
            "no rigid-body mode (1..6) in the file".into(),
        ));
    }
    Ok(RadiationTable {
        omega: regular.iter().map(|r| r.0).collect(),
        dofs,
        added_mass: regular.iter().map(|r| r.2).collect(),
        damping: regular.iter().map(|r| r.3).collect(),
        added_mass_zero: zero,
        added_mass_infinite: infinite,
        skipped_rows: skipped,
    })
}

/// A complex per-heading table read from `.2/.3/.3fk/.3sc` or `.4`, dimensional, sorted by omega.
#[derive(Clone, Debug, PartialEq)]
pub struct WaveTable {
    pub omega: Vec<f64>,
    /// Headings, rad, increasing.
    pub heading: Vec<f64>,
    pub response: WaveResponse,
    pub skipped_rows: usize,
}

/// Which kind of complex file is read (decides the dimensional scale).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WaveKind {
    Excitation,
    Motion,
}

/// Parses `PER BETA I Mod Pha Re Im` rows (`.2`, `.3`, `.3fk`, `.3sc`, `.4`).
pub fn parse_wave(
    text: &str,
    file: &str,
    kind: WaveKind,
    opt: &WamitOptions,
    s: &Scales,
) -> Result<WaveTable> {
    let rows = whitespace_rows(text);
    if rows.is_empty() {
        return Err(inconsistent(file, "no data rows".into()));
    }
    let limits = limit_values(opt);
    // Per period: heading (deg bits) -> dof -> value.
    type PerHeading = BTreeMap<u64, (f64, BTreeMap<usize, Complex64>)>;
    let mut periods: Vec<(f64, usize, PerHeading)> = vec![];
    let mut dofs = [false; 6];
    let mut skipped = 0;
    for (value, block) in blocks(file, &rows, &limits)? {
        let first = block[0];
        let Abscissa::Omega(w) = abscissa(file, first, value, opt, false)? else {
            unreachable!("limits rejected by abscissa()")
        };
        let mut per: PerHeading = BTreeMap::new();
        for row in &block {
            if row.fields.len() != 7 {
                return Err(parse_err(
                    file,
                    row.line,
                    format!(
                        "expected 7 columns (PER BETA I Mod Pha Re Im), found {}",
                        row.fields.len()
                    ),
                ));
            }
            let beta = number(file, row.line, "BETA", row.fields[1])?;
            let i = mode(file, row.line, "I", row.fields[2])?;
            let modulus = number(file, row.line, "Mod", row.fields[3])?;
            let _phase = number(file, row.line, "Pha", row.fields[4])?;
            let re = number(file, row.line, "Re", row.fields[5])?;
            let im = number(file, row.line, "Im", row.fields[6])?;
            // Mod and (Re, Im) are written independently: a garbled row rarely keeps them consistent.
            let m = re.hypot(im);
            if (m - modulus).abs() > 2e-3 * modulus.max(m) + 1e-12 {
                return Err(parse_err(
                    file,
                    row.line,
                    format!("Mod = {modulus} but |Re + i Im| = {m}: row garbled"),
                ));
            }
            let Some(i) = i else {
                skipped += 1;
                continue;
            };
            // Normalise -0.0 so that 0 and -0 are the same heading.
            let beta = if beta == 0.0 { 0.0 } else { beta };
            let entry = per.entry(beta.to_bits()).or_insert((beta, BTreeMap::new()));
            if entry.1.contains_key(&i) {
                return Err(parse_err(
                    file,
                    row.line,
                    format!(
                        "DOF {} at heading {beta} deg given twice for first-column value {value}",
                        i + 1
                    ),
                ));
            }
            let scale = match kind {
                WaveKind::Excitation => excitation_scale(s, i),
                WaveKind::Motion => motion_scale(s, i),
            };
            entry.1.insert(i, Complex64::new(re, im) * scale);
            dofs[i] = true;
        }
        periods.push((w, first.line, per));
    }
    // All periods: same headings; every (period, heading): same DOFs.
    let (ref_w, ref_line, ref_per) = periods[0].clone();
    let ref_per = &ref_per;
    let ref_headings: Vec<u64> = ref_per.keys().copied().collect();
    let ref_dofs: BTreeSet<usize> = ref_per
        .values()
        .next()
        .map(|v| v.1.keys().copied().collect())
        .unwrap_or_default();
    for (w, line, per) in &periods {
        let hs: Vec<u64> = per.keys().copied().collect();
        if hs != ref_headings {
            let missing: Vec<String> = ref_per
                .iter()
                .filter(|(k, _)| !per.contains_key(k))
                .map(|(_, v)| format!("{} deg", v.0))
                .collect();
            let extra: Vec<String> = per
                .iter()
                .filter(|(k, _)| !ref_per.contains_key(k))
                .map(|(_, v)| format!("{} deg", v.0))
                .collect();
            return Err(inconsistent(
                file,
                format!(
                    "period block at line {line} (omega {w:.6} rad/s) has different headings than the block at line \
                     {ref_line} (omega {ref_w:.6}): missing [{}], extra [{}]",
                    missing.join(", "),
                    extra.join(", ")
                ),
            ));
        }
        for (beta, map) in per.values() {
            let ds: BTreeSet<usize> = map.keys().copied().collect();
            if ds != ref_dofs {
                let names = |set: &BTreeSet<usize>| {
                    let mut m = [false; 6];
                    for &d in set {
                        m[d] = true;
                    }
                    dof_list(&m)
                };
                return Err(inconsistent(
                    file,
                    format!(
                        "block at line {line} (omega {w:.6} rad/s), heading {beta} deg has DOFs [{}], other rows [{}] \
                         (truncated file or missing DOF)",
                        names(&ds),
                        names(&ref_dofs)
                    ),
                ));
            }
        }
    }
    periods.sort_by(|a, b| a.0.total_cmp(&b.0));
    for w in periods.windows(2) {
        if w[1].0 <= w[0].0 * (1.0 + 1e-12) {
            return Err(inconsistent(
                file,
                format!("frequencies {} and {} rad/s coincide", w[0].0, w[1].0),
            ));
        }
    }
    let mut headings: Vec<(u64, f64)> = ref_per.iter().map(|(k, v)| (*k, v.0)).collect();
    headings.sort_by(|a, b| a.1.total_cmp(&b.1));
    let values: Vec<Vec<[Complex64; 6]>> = headings
        .iter()
        .map(|(key, _)| {
            periods
                .iter()
                .map(|(_, _, per)| {
                    let mut v = [Complex64::new(0.0, 0.0); 6];
                    for (d, c) in &per[key].1 {
                        v[*d] = *c;
                    }
                    v
                })
                .collect()
        })
        .collect();
    if !dofs.iter().any(|d| *d) {
        return Err(inconsistent(
            file,
            "no rigid-body mode (1..6) in the file".into(),
        ));
    }
    Ok(WaveTable {
        omega: periods.iter().map(|p| p.0).collect(),
        heading: headings.iter().map(|h| h.1.to_radians()).collect(),
        response: WaveResponse { dofs, values },
        skipped_rows: skipped,
    })
}

/// Parses a `.hst` file (`I J Cbar`), dimensional.
pub fn parse_hydrostatics(text: &str, file: &str, s: &Scales) -> Result<Matrix6> {
    let rows = whitespace_rows(text);
    if rows.is_empty() {
        return Err(inconsistent(file, "no data rows".into()));
    }
    let mut c = [[0.0; 6]; 6];
    let mut seen = BTreeSet::new();
    for row in &rows {
        if row.fields.len() != 3 {
            return Err(parse_err(
                file,
                row.line,
                format!("expected 3 columns (I J C), found {}", row.fields.len()),
            ));
        }
        let i = mode(file, row.line, "I", row.fields[0])?;
        let j = mode(file, row.line, "J", row.fields[1])?;
        let v = number(file, row.line, "C", row.fields[2])?;
        let (Some(i), Some(j)) = (i, j) else { continue };
        if !seen.insert((i, j)) {
            return Err(parse_err(
                file,
                row.line,
                format!("entry ({}, {}) given twice", i + 1, j + 1),
            ));
        }
        c[i][j] = v * hydrostatic_scale(s, i, j);
    }
    Ok(c)
}

/// ULEN and GRAV from line 2 of a WAMIT `.gdf` file.
pub fn parse_gdf_header(text: &str, file: &str) -> Result<(f64, f64)> {
    let mut lines = text.lines();
    lines
        .next()
        .ok_or_else(|| inconsistent(file, "empty GDF file".into()))?;
    let second = lines
        .next()
        .ok_or_else(|| parse_err(file, 2, "missing line 2 (ULEN GRAV)".into()))?;
    let fields: Vec<&str> = second.split_whitespace().collect();
    if fields.len() < 2 {
        return Err(parse_err(
            file,
            2,
            format!("expected 'ULEN GRAV', found '{second}'"),
        ));
    }
    let ulen = number(file, 2, "ULEN", fields[0])?;
    let g = number(file, 2, "GRAV", fields[1])?;
    if ulen <= 0.0 || g <= 0.0 {
        return Err(parse_err(
            file,
            2,
            format!("ULEN = {ulen} and GRAV = {g} must be positive"),
        ));
    }
    Ok((ulen, g))
}

/// The WAMIT files that make up one database.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WamitFiles {
    pub radiation: Option<PathBuf>,
    pub excitation: Option<PathBuf>,
    pub haskind: Option<PathBuf>,
    pub froude_krylov: Option<PathBuf>,
    pub scattering: Option<PathBuf>,
    pub rao: Option<PathBuf>,
    pub hydrostatics: Option<PathBuf>,
    pub gdf: Option<PathBuf>,
}

const EXTENSIONS: [&str; 8] = ["1", "2", "3", "3fk", "3sc", "4", "hst", "gdf"];

fn extension_of(path: &Path) -> Option<String> {
    let name = path.file_name()?.to_str()?;
    let (_, ext) = name.rsplit_once('.')?;
    let ext = ext.to_ascii_lowercase();
    EXTENSIONS.contains(&ext.as_str()).then_some(ext)
}

impl WamitFiles {
    /// Sorts explicit files by extension; a path without a WAMIT extension is a prefix (`dir/vessel` ->
    /// `dir/vessel.1`, `.3`, ...) and contributes every file that exists.
    pub fn from_paths(paths: &[PathBuf]) -> Result<Self> {
        let mut f = WamitFiles::default();
        let mut set = |ext: &str, p: PathBuf| -> Result<()> {
            let slot = match ext {
                "1" => &mut f.radiation,
                "2" => &mut f.haskind,
                "3" => &mut f.excitation,
                "3fk" => &mut f.froude_krylov,
                "3sc" => &mut f.scattering,
                "4" => &mut f.rao,
                "hst" => &mut f.hydrostatics,
                _ => &mut f.gdf,
            };
            if let Some(old) = slot {
                if *old != p {
                    return Err(HydroError::Invalid(format!(
                        "two .{ext} files given: {} and {}",
                        old.display(),
                        p.display()
                    )));
                }
            }
            *slot = Some(p);
            Ok(())
        };
        for p in paths {
            if p.is_dir() {
                return Err(HydroError::Io {
                    file: p.display().to_string(),
                    reason: "is a directory; give a file prefix (e.g. dir/vessel) or the files"
                        .into(),
                });
            }
            match extension_of(p) {
                Some(ext) => set(&ext, p.clone())?,
                None => {
                    let mut found = false;
                    for ext in EXTENSIONS {
                        let cand = PathBuf::from(format!("{}.{ext}", p.display()));
                        if cand.is_file() {
                            set(ext, cand)?;
                            found = true;
                        }
                    }
                    if !found {
                        return Err(HydroError::Io {
                            file: p.display().to_string(),
                            reason: "no WAMIT file (.1, .3, .hst, ...) with this prefix".into(),
                        });
                    }
                }
            }
        }
        Ok(f)
    }
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| HydroError::Io {
        file: path.display().to_string(),
        reason: e.to_string(),
    })
}

fn same_grid(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= 1e-6 * x.abs().max(y.abs()))
}

fn grid_mismatch(file: &str, grid: &[f64], reference: &[f64]) -> HydroError {
    let missing: Vec<String> = reference
        .iter()
        .filter(|w| !grid.iter().any(|x| (*x - **w).abs() <= 1e-6 * w.abs()))
        .map(|w| format!("{w:.6}"))
        .collect();
    let extra: Vec<String> = grid
        .iter()
        .filter(|w| !reference.iter().any(|x| (*x - **w).abs() <= 1e-6 * w.abs()))
        .map(|w| format!("{w:.6}"))
        .collect();
    inconsistent(
        file,
        format!(
            "frequencies differ from the radiation file: missing [{}] rad/s, extra [{}] rad/s",
            missing.join(", "),
            extra.join(", ")
        ),
    )
}

/// Reads a set of WAMIT files into a database (see the module docs for units and caveats).
pub fn load_wamit(paths: &[PathBuf], opt: &WamitOptions) -> Result<HydroDatabase> {
    let files = WamitFiles::from_paths(paths)?;
    let mut notes = vec![];
    let mut read_files = vec![];
    let (mut ulen, mut g) = (1.0, 9.81);
    let mut from_gdf = false;
    if let Some(p) = &files.gdf {
        let (u, gg) = parse_gdf_header(&read(p)?, &p.display().to_string())?;
        ulen = u;
        g = gg;
        from_gdf = true;
        read_files.push(p.display().to_string());
    }
    if let Some(u) = opt.ulen {
        ulen = u;
        notes.push(format!("ULEN = {u} m given by the caller"));
    } else {
        notes.push(format!(
            "ULEN = {ulen} m {}",
            if from_gdf {
                "from the GDF header"
            } else {
                "(default)"
            }
        ));
    }
    if let Some(gg) = opt.g {
        g = gg;
        notes.push(format!("g = {gg} m/s^2 given by the caller"));
    } else {
        notes.push(format!(
            "g = {g} m/s^2 {}",
            if from_gdf {
                "from the GDF header"
            } else {
                "(default)"
            }
        ));
    }
    let rho = match opt.rho {
        Some(r) => {
            notes.push(format!("rho = {r} kg/m^3 given by the caller"));
            r
        }
        None => {
            notes.push("rho = 1025 kg/m^3 (default; WAMIT numeric files do not carry it)".into());
            1025.0
        }
    };
    for (name, v) in [("rho", rho), ("g", g), ("ULEN", ulen)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(HydroError::Invalid(format!(
                "{name} = {v} must be positive"
            )));
        }
    }
    let s = Scales { rho, g, ulen };
    if opt.transpose_radiation {
        notes.push(".1 rows read with I and J swapped (Capytaine export dialect)".into());
    }
    if opt.swap_period_limits {
        notes.push(
            "period -1 read as omega = inf and 0 as omega = 0 (Capytaine export dialect)".into(),
        );
    }
    let rad_path = files.radiation.as_ref().ok_or_else(|| {
        HydroError::Missing("no WAMIT .1 file (added mass and damping) among the inputs".into())
    })?;
    let rad_name = rad_path.display().to_string();
    let rad = parse_radiation(&read(rad_path)?, &rad_name, opt, &s)?;
    read_files.push(rad_name.clone());
    if rad.skipped_rows > 0 {
        notes.push(format!(
            "{rad_name}: {} rows of generalised modes (> 6) skipped",
            rad.skipped_rows
        ));
    }

    let mut heading: Option<(Vec<f64>, String)> = None;
    let mut load_wave =
        |path: &Option<PathBuf>, kind: WaveKind, label: &str| -> Result<Option<WaveResponse>> {
            let Some(p) = path else { return Ok(None) };
            let name = p.display().to_string();
            let t = parse_wave(&read(p)?, &name, kind, opt, &s)?;
            if !same_grid(&t.omega, &rad.omega) {
                return Err(grid_mismatch(&name, &t.omega, &rad.omega));
            }
            match &heading {
                None => heading = Some((t.heading.clone(), name.clone())),
                Some((h, first)) => {
                    if h.len() != t.heading.len()
                        || h.iter().zip(&t.heading).any(|(a, b)| (a - b).abs() > 1e-6)
                    {
                        return Err(inconsistent(
                            &name,
                            format!(
                                "headings {:?} deg differ from those of {first} {:?} deg",
                                t.heading.iter().map(|b| b.to_degrees()).collect::<Vec<_>>(),
                                h.iter().map(|b| b.to_degrees()).collect::<Vec<_>>()
                            ),
                        ));
                    }
                }
            }
            for (d, dof_name) in DOF_NAMES.iter().enumerate() {
                if t.response.dofs[d] && !rad.dofs[d] && kind == WaveKind::Excitation {
                    return Err(inconsistent(
                        &name,
                        format!(
                            "{label} has DOF {} that the radiation file {rad_name} lacks",
                            dof_name
                        ),
                    ));
                }
            }
            read_files.push(name);
            Ok(Some(t.response))
        };
    let excitation = match (&files.excitation, &files.haskind) {
        (Some(_), haskind) => {
            if haskind.is_some() {
                notes.push("both .3 (diffraction) and .2 (Haskind) given: .3 used".into());
            }
            load_wave(&files.excitation, WaveKind::Excitation, "excitation")?
        }
        (None, Some(_)) => {
            notes.push("excitation from the Haskind relations (.2)".into());
            load_wave(&files.haskind, WaveKind::Excitation, "excitation")?
        }
        (None, None) => None,
    };
    let froude_krylov = load_wave(
        &files.froude_krylov,
        WaveKind::Excitation,
        "Froude-Krylov force",
    )?;
    let diffraction = load_wave(&files.scattering, WaveKind::Excitation, "scattering force")?;
    let rao = load_wave(&files.rao, WaveKind::Motion, "RAO")?;
    let heading = heading.map(|h| h.0).unwrap_or_default();
    let hydrostatic = match &files.hydrostatics {
        Some(p) => {
            let name = p.display().to_string();
            let c = parse_hydrostatics(&read(p)?, &name, &s)?;
            read_files.push(name);
            Some(c)
        }
        None => None,
    };
    let db = HydroDatabase {
        omega: rad.omega,
        heading,
        dofs: rad.dofs,
        added_mass: rad.added_mass,
        damping: rad.damping,
        added_mass_zero: rad.added_mass_zero,
        added_mass_infinite: rad.added_mass_infinite,
        hydrostatic,
        excitation,
        froude_krylov,
        diffraction,
        rao,
        mass: None,
        reference_point: opt.reference_point,
        rho,
        g,
        depth: opt.depth,
        provenance: Provenance {
            format: "wamit".into(),
            files: read_files,
            notes,
        },
    };
    db.validate()?;
    Ok(db)
}
