//! Study files: one group per case under `/cases`, each with its parameters and full input as JSON
//! attributes, a status (`complete` / `failed` with the error text) and any number of results.
//! Cases are appended one at a time, each append atomic (copy, add, rename), so a study interrupted
//! halfway keeps every case finished before the interruption and can be resumed by skipping the names
//! already present.

use crate::atomic::{modify_atomic, open_read};
use crate::error::{invalid, schema, Context, Result, StoreError};
use crate::h5util::{
    create_group, get_attr_map, get_scalar, get_str, has_attr, open_group, read_ds, set_attr_map,
    set_scalar, set_str, write_ds, AttrValue,
};
use crate::record::{check_kind, kind_of, tag, tag_root, Record, TAG_ATTRS};
use crate::{BranchRecord, HydroRecord, ModalRecord, SolutionRecord};
use hdf5::Group;
use ndarray::{ArrayD, IxDyn};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Outcome of one case.
#[derive(Clone, Debug, PartialEq)]
pub enum CaseStatus {
    Complete,
    /// The case ran and failed; the text is the error message (e.g. a non-convergence report).
    Failed(String),
}

/// A plain numeric array result with units (e.g. saddle force maxima, a time history).
#[derive(Clone, Debug, PartialEq)]
pub struct ArrayResult {
    pub data: ArrayD<f64>,
    pub units: String,
    pub description: String,
}

/// One named result of a case.
#[derive(Clone, Debug, PartialEq)]
pub enum CaseResult {
    Branch(Box<BranchRecord>),
    Solution(Box<SolutionRecord>),
    Modal(Box<ModalRecord>),
    Hydro(Box<HydroRecord>),
    Array(ArrayResult),
}

/// One case of a study.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseRecord {
    /// Group name: unique in the study, no '/', not '.'.
    pub name: String,
    /// The parameters that vary across the study (e.g. `{"gap": 0.01, "heading_deg": 180}`).
    pub parameters: serde_json::Value,
    /// The complete input of the case, enough to rerun it.
    pub input: serde_json::Value,
    pub status: CaseStatus,
    /// Wall time of the case, s, when measured.
    pub elapsed_s: Option<f64>,
    /// Named results, in name order.
    pub results: BTreeMap<String, CaseResult>,
}

fn check_name(field: &str, name: &str) -> Result<()> {
    if name.is_empty() || name == "." || name == ".." || name.contains('/') {
        return Err(invalid(
            field,
            format!("'{name}' is not a valid group name (non-empty, no '/', not '.')"),
        ));
    }
    Ok(())
}

fn json_attr(g: &Group, name: &str) -> Result<serde_json::Value> {
    let s = get_str(g, name)?;
    serde_json::from_str(&s).map_err(|source| StoreError::Json {
        location: format!("{}@{name}", g.name()),
        source,
    })
}

fn json_text(value: &serde_json::Value, location: &str) -> Result<String> {
    serde_json::to_string(value).map_err(|source| StoreError::Json {
        location: location.to_owned(),
        source,
    })
}

impl CaseRecord {
    fn write_into(&self, cases: &Group, index: u64) -> Result<()> {
        check_name("case.name", &self.name)?;
        for k in self.results.keys() {
            check_name(&format!("case '{}' result name", self.name), k)?;
        }
        let g = create_group(cases, &self.name)?;
        tag(&g, "study_case")?;
        set_scalar(&g, "case_index", index as i64)?;
        match &self.status {
            CaseStatus::Complete => {
                set_str(&g, "status", "complete")?;
                set_str(&g, "error", "")?;
            }
            CaseStatus::Failed(e) => {
                set_str(&g, "status", "failed")?;
                set_str(&g, "error", e)?;
            }
        }
        let loc = g.name();
        set_str(&g, "parameters", &json_text(&self.parameters, &loc)?)?;
        set_str(&g, "input", &json_text(&self.input, &loc)?)?;
        if let Some(t) = self.elapsed_s {
            set_scalar(&g, "elapsed_s", t)?;
        }
        for (k, r) in &self.results {
            match r {
                CaseResult::Branch(b) => b.write_child(&g, k)?,
                CaseResult::Solution(s) => s.write_child(&g, k)?,
                CaseResult::Modal(m) => m.write_child(&g, k)?,
                CaseResult::Hydro(h) => h.write_child(&g, k)?,
                CaseResult::Array(a) => {
                    let ds = write_ds(&g, k, &a.data, &a.units, &a.description)?;
                    set_str(&ds, "kind", "array")?;
                }
            }
        }
        Ok(())
    }

    fn read_from(g: &Group) -> Result<Self> {
        check_kind(g, "study_case")?;
        let status = match get_str(g, "status")?.as_str() {
            "complete" => CaseStatus::Complete,
            "failed" => CaseStatus::Failed(get_str(g, "error")?),
            other => {
                return Err(schema(
                    g.name(),
                    format!("status '{other}' is neither 'complete' nor 'failed'"),
                ))
            }
        };
        let mut results = BTreeMap::new();
        for name in g.member_names().ctx(|| format!("listing {}", g.name()))? {
            if let Ok(child) = g.group(&name) {
                let r = match kind_of(&child).as_deref() {
                    Some(BranchRecord::KIND) => {
                        CaseResult::Branch(Box::new(BranchRecord::read_from(&child)?))
                    }
                    Some(SolutionRecord::KIND) => {
                        CaseResult::Solution(Box::new(SolutionRecord::read_from(&child)?))
                    }
                    Some(ModalRecord::KIND) => {
                        CaseResult::Modal(Box::new(ModalRecord::read_from(&child)?))
                    }
                    Some(HydroRecord::KIND) => {
                        CaseResult::Hydro(Box::new(HydroRecord::read_from(&child)?))
                    }
                    other => {
                        return Err(schema(
                            child.name(),
                            format!("unknown result kind {other:?}"),
                        ))
                    }
                };
                results.insert(name, r);
            } else {
                let ds = g
                    .dataset(&name)
                    .ctx(|| format!("opening {}/{name}", g.name()))?;
                let data = read_ds::<f64, IxDyn>(g, &name)?;
                let description = if has_attr(&ds, "description") {
                    get_str(&ds, "description")?
                } else {
                    String::new()
                };
                results.insert(
                    name,
                    CaseResult::Array(ArrayResult {
                        data,
                        units: get_str(&ds, "units")?,
                        description,
                    }),
                );
            }
        }
        Ok(CaseRecord {
            name: g.name().rsplit('/').next().unwrap_or_default().to_owned(),
            parameters: json_attr(g, "parameters")?,
            input: json_attr(g, "input")?,
            status,
            elapsed_s: if has_attr(g, "elapsed_s") {
                Some(get_scalar(g, "elapsed_s")?)
            } else {
                None
            },
            results,
        })
    }
}

/// Summary of a case without its results (cheap to list).
#[derive(Clone, Debug, PartialEq)]
pub struct CaseSummary {
    pub name: String,
    pub case_index: u64,
    pub status: CaseStatus,
    pub parameters: serde_json::Value,
}

/// A study file on disk.
#[derive(Clone, Debug)]
pub struct StudyFile {
    path: PathBuf,
}

impl StudyFile {
    /// Opens the study at `path`, creating it (with `name`, `description` and `metadata` as root
    /// attributes) if it does not exist. An existing file must be a study.
    pub fn open_or_create(
        path: impl AsRef<Path>,
        name: &str,
        description: &str,
        metadata: &BTreeMap<String, AttrValue>,
    ) -> Result<Self> {
        let path = path.as_ref().to_path_buf();
        if path.exists() {
            return Self::open(path);
        }
        modify_atomic(&path, |file, existed| {
            if existed {
                // Created by someone else between our check and the lock: accept it if it is a study.
                return check_kind(file, "study");
            }
            tag_root(file)?;
            tag(file, "study")?;
            set_str(file, "study_name", name)?;
            set_str(file, "description", description)?;
            set_attr_map(
                file,
                metadata,
                &[TAG_ATTRS, &["study_name", "description"]].concat(),
            )?;
            create_group(file, "cases").map(|_| ())
        })?;
        Ok(StudyFile { path })
    }

    /// Opens an existing study file.
    pub fn open(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref().to_path_buf();
        let file = open_read(&path)?;
        check_kind(&file, "study")?;
        Ok(StudyFile { path })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Study name, description and metadata attributes.
    pub fn metadata(&self) -> Result<(String, String, BTreeMap<String, AttrValue>)> {
        let file = open_read(&self.path)?;
        Ok((
            get_str(&file, "study_name")?,
            get_str(&file, "description")?,
            get_attr_map(&file, &[TAG_ATTRS, &["study_name", "description"]].concat())?,
        ))
    }

    /// Appends one case atomically. A case of the same name is an error unless `replace` is set,
    /// in which case the old one is removed first (e.g. re-running a failed case).
    pub fn append_case(&self, case: &CaseRecord, replace: bool) -> Result<()> {
        check_name("case.name", &case.name)?;
        modify_atomic(&self.path, |file, existed| {
            if !existed {
                return Err(StoreError::Io {
                    path: self.path.clone(),
                    source: std::io::Error::new(
                        std::io::ErrorKind::NotFound,
                        "study file disappeared",
                    ),
                });
            }
            check_kind(file, "study")?;
            let cases = open_group(file, "cases")?;
            let mut next_index = cases.len();
            if cases.link_exists(&case.name) {
                if !replace {
                    return Err(invalid(
                        "case.name",
                        format!("case '{}' already exists in the study", case.name),
                    ));
                }
                let old = open_group(&cases, &case.name)?;
                next_index = get_scalar::<i64>(&old, "case_index")? as u64;
                cases
                    .unlink(&case.name)
                    .ctx(|| format!("removing old case {}", case.name))?;
            }
            case.write_into(&cases, next_index)
        })
    }

    /// Names and statuses of all cases, in the order they were first appended.
    pub fn cases(&self) -> Result<Vec<CaseSummary>> {
        let file = open_read(&self.path)?;
        let cases = open_group(&file, "cases")?;
        let mut out = Vec::new();
        for name in cases.member_names().ctx(|| "listing /cases".into())? {
            let g = open_group(&cases, &name)?;
            let status = match get_str(&g, "status")?.as_str() {
                "complete" => CaseStatus::Complete,
                _ => CaseStatus::Failed(get_str(&g, "error")?),
            };
            out.push(CaseSummary {
                name,
                case_index: get_scalar::<i64>(&g, "case_index")? as u64,
                status,
                parameters: json_attr(&g, "parameters")?,
            });
        }
        out.sort_by_key(|c| c.case_index);
        Ok(out)
    }

    /// Whether a case of this name is stored (for resuming a study).
    pub fn contains(&self, name: &str) -> Result<bool> {
        let file = open_read(&self.path)?;
        Ok(open_group(&file, "cases")?.link_exists(name))
    }

    /// Reads one case with all its results.
    pub fn read_case(&self, name: &str) -> Result<CaseRecord> {
        let file = open_read(&self.path)?;
        let cases = open_group(&file, "cases")?;
        let g = open_group(&cases, name)?;
        CaseRecord::read_from(&g)
    }
}
