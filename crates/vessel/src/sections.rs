//! Sectional (strip) table CSV: added mass, damping, optional hydrostatic stiffness and optional wave force
//! per metre of hull, per frequency (and heading), in the axes of the hydrodynamic database.
//! Format: docs/scenario-schema.md, "Sectional table".

use crate::distribution::Distribution;
use crate::error::{Result, VesselError};
use num_complex::Complex64 as C64;
use shipcargo_tabular::{finite, Dialect, NumberError, Table as CsvTable};

/// Where the values of one frequency sit along the hull.
#[derive(Debug, Clone, PartialEq)]
pub enum Layout {
    /// `x_m`: values at points, linear in between.
    Points(Vec<f64>),
    /// `x_from_m, x_to_m`: one constant value per strip.
    Strips(Vec<(f64, f64)>),
}

impl Layout {
    fn distribution(&self, v: &[f64]) -> Distribution {
        match self {
            Layout::Points(x) => Distribution::linear(x, v),
            Layout::Strips(s) => {
                let from: Vec<f64> = s.iter().map(|p| p.0).collect();
                let to: Vec<f64> = s.iter().map(|p| p.1).collect();
                Distribution::strips(&from, &to, v)
            }
        }
    }

    /// Position that carries value i (the point, or the strip's middle).
    fn position(&self, i: usize) -> f64 {
        match self {
            Layout::Points(x) => x[i],
            Layout::Strips(s) => 0.5 * (s[i].0 + s[i].1),
        }
    }

    fn len(&self) -> usize {
        match self {
            Layout::Points(x) => x.len(),
            Layout::Strips(s) => s.len(),
        }
    }

    /// First and last x covered.
    pub fn span(&self) -> (f64, f64) {
        match self {
            Layout::Points(x) => (x[0], x[x.len() - 1]),
            Layout::Strips(s) => (s[0].0, s[s.len() - 1].1),
        }
    }
}

/// Wave force per metre of hull per metre of wave amplitude for one heading, project convention
/// q(t) = Re(Q e^{+i w t}), phase relative to the incident crest at the database reference point.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionForce {
    /// Heading (rad, direction the waves travel); None when the table has no heading column.
    pub heading: Option<f64>,
    /// Per frequency, per value of the layout.
    pub values: Vec<Vec<C64>>,
}

/// A parsed sectional table.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionTable {
    pub source: String,
    /// Ascending frequencies, rad/s.
    pub omega: Vec<f64>,
    pub layout: Layout,
    /// a33 per frequency (kg/m).
    pub a33: Vec<Distribution>,
    /// b33 per frequency (N s/m^2).
    pub b33: Vec<Distribution>,
    /// c33 (N/m^2), from the first frequency's rows, when the column is present.
    pub c33: Option<Distribution>,
    pub force: Vec<SectionForce>,
}

/// (lo, hi, t) with t in [0, 1] for `w` inside `grid` (ascending); None outside.
pub fn bracket(grid: &[f64], w: f64) -> Option<(usize, usize, f64)> {
    let n = grid.len();
    let tol = 1e-9 * grid[n - 1].abs().max(1.0);
    if n == 1 {
        return ((w - grid[0]).abs() <= tol).then_some((0, 0, 0.0));
    }
    if w < grid[0] - tol || w > grid[n - 1] + tol {
        return None;
    }
    let i = grid.partition_point(|&g| g <= w).clamp(1, n - 1);
    let (lo, hi) = (i - 1, i);
    let t = ((w - grid[lo]) / (grid[hi] - grid[lo])).clamp(0.0, 1.0);
    Some((lo, hi, t))
}

struct Row {
    line: usize,
    omega: f64,
    heading: Option<f64>,
    x: (f64, f64),
    a: f64,
    b: f64,
    c: Option<f64>,
    f: Option<C64>,
}

impl SectionTable {
    /// Reads a table from a file.
    pub fn from_path(path: &std::path::Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            VesselError::input(
                "vessel.sections",
                format!("{}: cannot read: {e}", path.display()),
            )
        })?;
        Self::from_csv_str(&text, &path.display().to_string())
    }

    /// Parses the CSV text; `source` names it in errors (`file line N: ...`).
    pub fn from_csv_str(text: &str, source: &str) -> Result<Self> {
        let at = |line: usize, m: String| VesselError::input(format!("{source} line {line}"), m);
        let csv = CsvTable::parse(text, &Dialect::PLAIN)
            .map_err(|e| VesselError::input(source, e.to_string()))?;
        // '# convention:' comments anywhere in the file, the last one wins; an unknown one is reported in
        // file order with the header and row errors (`earlier`).
        let mut convention: Option<bool> = None; // Some(true): exp(+iwt)
        let mut bad_convention: Option<(usize, String)> = None;
        for c in &csv.comments {
            if let Some(v) = c.text.trim().strip_prefix("convention:") {
                let v: String = v.chars().filter(|c| !c.is_whitespace()).collect();
                convention = Some(match v.as_str() {
                    "exp(+iwt)" | "exp(iwt)" => true,
                    "exp(-iwt)" => false,
                    other => {
                        let m = format!("convention '{other}': expected exp(+iwt) or exp(-iwt)");
                        bad_convention = Some((c.line as usize, m));
                        break;
                    }
                });
            }
        }
        let earlier = |line: u64| match &bad_convention {
            Some((l, m)) if (*l as u64) < line => Err(at(*l, m.clone())),
            _ => Ok(()),
        };
        let mut rows = Vec::new();
        let mut cols: Option<Columns> = None;
        if let Some(header) = &csv.header {
            earlier(header.line)?;
            let c = cols.insert(Columns::find(header.names(), source)?);
            let ncol = header.len();
            for row in &csv.rows {
                earlier(row.line)?;
                let line = row.line as usize;
                if row.len() != ncol {
                    return Err(at(
                        line,
                        format!("{} fields, the header has {ncol}", row.len()),
                    ));
                }
                let num = |i: usize| -> Result<f64> {
                    let name = &header.names()[i];
                    finite(row.get(i)).map_err(|e| match e {
                        NumberError::NotANumber => {
                            at(line, format!("{name} = '{}' is not a number", row.get(i)))
                        }
                        NumberError::NotFinite(v) => {
                            at(line, format!("{name} = {v} is not finite"))
                        }
                    })
                };
                let x = match c.x {
                    XCols::Points(i) => {
                        let x = num(i)?;
                        (x, x)
                    }
                    XCols::Strips(i, j) => {
                        let (a, b) = (num(i)?, num(j)?);
                        if !(b > a) {
                            return Err(at(
                                line,
                                format!("x_to_m = {b} must be greater than x_from_m = {a}"),
                            ));
                        }
                        (a, b)
                    }
                };
                let omega = num(c.omega)?;
                if !(omega > 0.0) {
                    return Err(at(line, format!("omega_rad_s = {omega} must be > 0")));
                }
                rows.push(Row {
                    line,
                    omega,
                    heading: c.heading.map(num).transpose()?.map(f64::to_radians),
                    x,
                    a: num(c.a33)?,
                    b: num(c.b33)?,
                    c: c.c33.map(num).transpose()?,
                    f: match c.f3 {
                        Some((i, j)) => Some(C64::new(num(i)?, num(j)?)),
                        None => None,
                    },
                });
            }
        }
        if let Some((l, m)) = bad_convention {
            return Err(at(l, m));
        }
        let cols = cols.ok_or_else(|| VesselError::input(source, "no header line"))?;
        if rows.is_empty() {
            return Err(VesselError::input(source, "no data rows"));
        }
        let plus = match (cols.f3.is_some(), convention) {
            (true, None) => {
                return Err(VesselError::input(
                    source,
                    "force columns need a '# convention: exp(+iwt)' or '# convention: exp(-iwt)' comment",
                ))
            }
            (_, c) => c.unwrap_or(true),
        };
        // Group by frequency and heading, in file order of first appearance, then sort.
        let mut omegas: Vec<f64> = rows.iter().map(|r| r.omega).collect();
        omegas.sort_by(f64::total_cmp);
        omegas.dedup();
        let mut headings: Vec<Option<f64>> = Vec::new();
        for r in &rows {
            if !headings.iter().any(|h| same_heading(*h, r.heading)) {
                headings.push(r.heading);
            }
        }
        let group = |w: f64, h: Option<f64>| -> Vec<&Row> {
            let mut g: Vec<&Row> = rows
                .iter()
                .filter(|r| r.omega == w && same_heading(r.heading, h))
                .collect();
            g.sort_by(|a, b| a.x.0.total_cmp(&b.x.0));
            g
        };
        let first = group(omegas[0], headings[0]);
        if first.is_empty() {
            // The first row's heading is missing at the lowest frequency: there is no layout to compare with.
            return Err(at(
                rows[0].line,
                format!(
                    "heading_deg = {} has no rows at the lowest frequency omega_rad_s = {}: every frequency needs \
                     the same headings",
                    headings[0].map_or(0.0, f64::to_degrees),
                    omegas[0]
                ),
            ));
        }
        let layout = match cols.x {
            XCols::Points(_) => Layout::Points(first.iter().map(|r| r.x.0).collect()),
            XCols::Strips(..) => Layout::Strips(first.iter().map(|r| r.x).collect()),
        };
        check_layout(&layout, first[0].line, source)?;
        let mut a33 = Vec::new();
        let mut b33 = Vec::new();
        let mut force: Vec<SectionForce> = headings
            .iter()
            .map(|&h| SectionForce {
                heading: h,
                values: Vec::new(),
            })
            .collect();
        let mut c33 = None;
        for &w in &omegas {
            for (hi, &h) in headings.iter().enumerate() {
                let g = group(w, h);
                if g.len() != layout.len() {
                    let line = g.first().map_or(first[0].line, |r| r.line);
                    return Err(at(
                        line,
                        format!(
                            "omega_rad_s = {w}{}: {} rows, the first frequency has {}",
                            h.map_or(String::new(), |h| format!(
                                ", heading_deg = {}",
                                h.to_degrees()
                            )),
                            g.len(),
                            layout.len()
                        ),
                    ));
                }
                for (i, r) in g.iter().enumerate() {
                    let same = match &layout {
                        Layout::Points(x) => (r.x.0 - x[i]).abs() <= 1e-9 * x[i].abs().max(1.0),
                        Layout::Strips(s) => {
                            (r.x.0 - s[i].0).abs() <= 1e-9 * s[i].0.abs().max(1.0)
                                && (r.x.1 - s[i].1).abs() <= 1e-9 * s[i].1.abs().max(1.0)
                        }
                    };
                    if !same {
                        return Err(at(
                            r.line,
                            format!(
                                "x = {} differs from the first frequency's positions: every frequency needs the same x",
                                r.x.0
                            ),
                        ));
                    }
                }
                if hi == 0 {
                    let a: Vec<f64> = g.iter().map(|r| r.a).collect();
                    let b: Vec<f64> = g.iter().map(|r| r.b).collect();
                    a33.push(layout.distribution(&a));
                    b33.push(layout.distribution(&b));
                    if c33.is_none() {
                        if let Some(c) = g.iter().map(|r| r.c).collect::<Option<Vec<f64>>>() {
                            c33 = Some(layout.distribution(&c));
                        }
                    }
                }
                if cols.f3.is_some() {
                    let f: Vec<C64> = g
                        .iter()
                        .map(|r| {
                            let f = r.f.expect("force column");
                            if plus {
                                f
                            } else {
                                f.conj()
                            }
                        })
                        .collect();
                    force[hi].values.push(f);
                }
            }
        }
        if cols.f3.is_none() {
            force.clear();
        }
        Ok(SectionTable {
            source: source.to_string(),
            omega: omegas,
            layout,
            a33,
            b33,
            c33,
            force,
        })
    }

    /// True when the table carries wave forces.
    pub fn has_force(&self) -> bool {
        !self.force.is_empty()
    }

    /// The force rows for `heading` (rad); a table without a heading column serves every heading.
    pub fn force_for(&self, heading: f64) -> Result<&SectionForce> {
        if self.force.is_empty() {
            return Err(VesselError::input(
                "vessel.excitation",
                format!(
                    "\"sections\" needs f3_re_n_per_m2 and f3_im_n_per_m2 columns in {}",
                    self.source
                ),
            ));
        }
        self.force
            .iter()
            .find(|f| {
                f.heading
                    .is_none_or(|h| same_heading(Some(h), Some(heading)))
            })
            .ok_or_else(|| {
                let have: Vec<String> = self
                    .force
                    .iter()
                    .filter_map(|f| f.heading.map(|h| format!("{}", h.to_degrees())))
                    .collect();
                VesselError::input(
                    "vessel.heading_deg",
                    format!(
                        "{} is not in the sectional table {} (it has {})",
                        heading.to_degrees(),
                        self.source,
                        have.join(", ")
                    ),
                )
            })
    }

    /// Sectional force distribution (real and imaginary parts) at `omega` for `heading`, per metre of wave
    /// amplitude. The incident-wave phase e^{-i k x cos beta} is taken out before the linear interpolation
    /// in omega and put back after (near the bow the phase of f3 turns fast with omega); `wave_number` gives
    /// k(omega).
    pub fn force_at(
        &self,
        omega: f64,
        heading: f64,
        wave_number: impl Fn(f64) -> Result<f64>,
    ) -> Result<(Distribution, Distribution)> {
        let rows = self.force_for(heading)?;
        let (lo, hi, t) = self.bracket_or_error(omega, "vessel.excitation")?;
        let kc = |w: f64| -> Result<f64> { Ok(wave_number(w)? * heading.cos()) };
        let (klo, khi, k) = (kc(self.omega[lo])?, kc(self.omega[hi])?, kc(omega)?);
        let n = self.layout.len();
        let mut re = Vec::with_capacity(n);
        let mut im = Vec::with_capacity(n);
        for i in 0..n {
            let x = self.layout.position(i);
            let a = rows.values[lo][i] * C64::from_polar(1.0, klo * x);
            let b = rows.values[hi][i] * C64::from_polar(1.0, khi * x);
            let f = (a * (1.0 - t) + b * t) * C64::from_polar(1.0, -k * x);
            re.push(f.re);
            im.push(f.im);
        }
        Ok((self.layout.distribution(&re), self.layout.distribution(&im)))
    }

    /// Bracket of `omega` in the table's frequencies, or bad input naming the frequency and the table.
    pub fn bracket_or_error(&self, omega: f64, field: &str) -> Result<(usize, usize, f64)> {
        bracket(&self.omega, omega).ok_or_else(|| {
            let range = if self.omega.len() == 1 {
                format!("its only frequency is {} rad/s", self.omega[0])
            } else {
                format!(
                    "it covers {} to {} rad/s",
                    self.omega[0],
                    self.omega[self.omega.len() - 1]
                )
            };
            VesselError::input(
                field,
                format!(
                    "omega = {omega} rad/s is outside the sectional table {} ({range})",
                    self.source
                ),
            )
        })
    }
}

fn same_heading(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => {
            let d = (a - b).rem_euclid(std::f64::consts::TAU);
            d.min(std::f64::consts::TAU - d) < 1e-6
        }
        _ => false,
    }
}

fn check_layout(layout: &Layout, line: usize, source: &str) -> Result<()> {
    let err = |m: String| VesselError::input(format!("{source} line {line}"), m);
    match layout {
        Layout::Points(x) => {
            if x.len() < 2 {
                return Err(err("x_m: at least two positions per frequency".into()));
            }
            if let Some(w) = x.windows(2).find(|w| !(w[1] > w[0])) {
                return Err(err(format!(
                    "x_m = {} appears twice for one frequency",
                    w[1]
                )));
            }
        }
        Layout::Strips(s) => {
            if let Some(w) = s
                .windows(2)
                .find(|w| w[1].0 < w[0].1 - 1e-9 * w[0].1.abs().max(1.0))
            {
                return Err(err(format!(
                    "strips [{}, {}] and [{}, {}] overlap",
                    w[0].0, w[0].1, w[1].0, w[1].1
                )));
            }
        }
    }
    Ok(())
}

enum XCols {
    Points(usize),
    Strips(usize, usize),
}

struct Columns {
    omega: usize,
    x: XCols,
    heading: Option<usize>,
    a33: usize,
    b33: usize,
    c33: Option<usize>,
    f3: Option<(usize, usize)>,
}

impl Columns {
    fn find(names: &[String], source: &str) -> Result<Self> {
        let find = |n: &str| names.iter().position(|c| c == n);
        let need = |n: &str| {
            find(n).ok_or_else(|| {
                VesselError::input(
                    format!("{source}: header"),
                    format!("missing column '{n}' (have: {})", names.join(", ")),
                )
            })
        };
        let x = match (find("x_m"), find("x_from_m"), find("x_to_m")) {
            (Some(i), None, None) => XCols::Points(i),
            (None, Some(i), Some(j)) => XCols::Strips(i, j),
            _ => {
                return Err(VesselError::input(
                    format!("{source}: header"),
                    "give either x_m or both x_from_m and x_to_m",
                ))
            }
        };
        let f3 = match (find("f3_re_n_per_m2"), find("f3_im_n_per_m2")) {
            (Some(i), Some(j)) => Some((i, j)),
            (None, None) => None,
            _ => {
                return Err(VesselError::input(
                    format!("{source}: header"),
                    "f3_re_n_per_m2 and f3_im_n_per_m2 go together",
                ))
            }
        };
        Ok(Columns {
            omega: need("omega_rad_s")?,
            x,
            heading: find("heading_deg"),
            a33: need("a33_kg_per_m")?,
            b33: need("b33_n_s_per_m2")?,
            c33: find("c33_n_per_m2"),
            f3,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TABLE: &str = "# test\n# convention: exp(-iwt)\n\
        omega_rad_s,x_from_m,x_to_m,heading_deg,a33_kg_per_m,b33_n_s_per_m2,f3_re_n_per_m2,f3_im_n_per_m2\n\
        0.5,-1,0,180,10,1,2,3\n0.5,0,1,180,20,2,4,5\n\
        1.0,-1,0,180,30,3,6,7\n1.0,0,1,180,40,4,8,9\n";

    #[test]
    fn parses_strips_and_converts_the_convention() {
        let t = SectionTable::from_csv_str(TABLE, "t.csv").unwrap();
        assert_eq!(t.omega, vec![0.5, 1.0]);
        assert_eq!(t.a33[1].segments[0].v0, 30.0);
        let f = t.force_for(std::f64::consts::PI).unwrap();
        assert_eq!(f.values[0][0], C64::new(2.0, -3.0));
    }

    #[test]
    fn force_interpolation_removes_the_incident_phase() {
        // A pure travelling wave f = F e^{-i k x cos b} with constant F is reproduced exactly in between.
        let k = |w: f64| Ok(w * w / 9.81);
        let beta = std::f64::consts::PI;
        let x = [-40.0, 0.0, 40.0];
        let mut text = String::from("# convention: exp(+iwt)\nomega_rad_s,x_m,a33_kg_per_m,b33_n_s_per_m2,f3_re_n_per_m2,f3_im_n_per_m2\n");
        for w in [0.5f64, 1.0] {
            for &xi in &x {
                let f = C64::new(3.0, 1.0) * C64::from_polar(1.0, -k(w).unwrap() * xi * beta.cos());
                text += &format!("{w},{xi},1,1,{},{}\n", f.re, f.im);
            }
        }
        let t = SectionTable::from_csv_str(&text, "t").unwrap();
        let (re, im) = t.force_at(0.8, beta, k).unwrap();
        for &xi in &x {
            let want =
                C64::new(3.0, 1.0) * C64::from_polar(1.0, -k(0.8).unwrap() * xi * beta.cos());
            assert!((re.value_at(xi) - want.re).abs() < 1e-12);
            assert!((im.value_at(xi) - want.im).abs() < 1e-12);
        }
        assert!(t.force_at(1.2, beta, k).unwrap_err().is_input());
    }

    #[test]
    fn missing_columns_and_convention_are_named() {
        let e =
            SectionTable::from_csv_str("omega_rad_s,x_m,a33_kg_per_m\n1,0,1\n", "t").unwrap_err();
        assert!(e.to_string().contains("b33_n_s_per_m2"), "{e}");
        let e = SectionTable::from_csv_str(
            "omega_rad_s,x_m,a33_kg_per_m,b33_n_s_per_m2,f3_re_n_per_m2,f3_im_n_per_m2\n1,0,1,1,1,1\n1,1,1,1,1,1\n",
            "t",
        )
        .unwrap_err();
        assert!(e.to_string().contains("convention"), "{e}");
    }

    #[test]
    fn a_heading_missing_at_the_lowest_frequency_is_bad_input() {
        let text = "omega_rad_s,x_m,heading_deg,a33_kg_per_m,b33_n_s_per_m2\n\
            1.0,0,0,1,1\n1.0,1,0,1,1\n0.5,0,180,1,1\n0.5,1,180,1,1\n";
        let e = SectionTable::from_csv_str(text, "t").unwrap_err();
        assert!(e.is_input());
        assert!(
            e.to_string().contains(
                "t line 2: heading_deg = 0 has no rows at the lowest frequency omega_rad_s = 0.5"
            ),
            "{e}"
        );
    }
}
