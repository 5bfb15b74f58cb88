//! Study files: one group per case under `/cases`, each with its parameters and full input as JSON
//! attributes, a status (`complete` / `failed` with the error text) and any number of results.
//! Cases are appended one at a time, each append atomic (copy, add, rename), so a study interrupted
//! halfway keeps every case finished before the interruption and can be resumed by skipping the names
//! already present. A long study writes each case first into a journal beside the file (one small file per
//! case, also atomic) and merges the journal into the study file in batches: the cost of a case then does
//! not grow with the number already stored (an append copies the whole file).

use crate::atomic::{modify_atomic, open_read, write_atomic_unsynced};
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

    /// The journal directory beside the file: `<file>.journal/`, one `<case>.h5` per case not yet merged.
    pub fn journal_dir(&self) -> PathBuf {
        let mut s = self.path.as_os_str().to_owned();
        s.push(".journal");
        PathBuf::from(s)
    }

    /// Writes one case into the journal as its own file (temporary file and rename: a reader or a resumed
    /// study sees the whole case or none of it, also after SIGKILL). No fsync per case: after a power cut
    /// a journal file may be unreadable, and [`Self::merge_journal`] then drops it, so the case runs again.
    /// `index` orders the case among the study's.
    pub fn journal_case(&self, case: &CaseRecord, index: u64) -> Result<()> {
        check_name("case.name", &case.name)?;
        let dir = self.journal_dir();
        std::fs::create_dir_all(&dir).map_err(|e| StoreError::Io {
            path: dir.clone(),
            source: e,
        })?;
        write_atomic_unsynced(dir.join(format!("{}.h5", case.name)), |f| {
            tag_root(f)?;
            tag(f, "study")?;
            let cases = create_group(f, "cases")?;
            case.write_into(&cases, index)
        })
    }

    /// The journaled cases: (name, file), sorted by name.
    pub fn journal_entries(&self) -> Result<Vec<(String, PathBuf)>> {
        let dir = self.journal_dir();
        if !dir.is_dir() {
            return Ok(Vec::new());
        }
        let mut out = Vec::new();
        let rd = std::fs::read_dir(&dir).map_err(|e| StoreError::Io {
            path: dir.clone(),
            source: e,
        })?;
        for entry in rd.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            // temporary files of an interrupted write start with '.'
            if let Some(stem) = name.strip_suffix(".h5").filter(|_| !name.starts_with('.')) {
                out.push((stem.to_string(), entry.path()));
            }
        }
        out.sort();
        Ok(out)
    }

    /// Moves every journaled case into the study file in one atomic rewrite, then deletes the journal
    /// files (a case already in the file, merged before an interruption, is not added twice). Returns the
    /// number of cases added.
    pub fn merge_journal(&self) -> Result<usize> {
        let entries = self.journal_entries()?;
        if entries.is_empty() {
            return Ok(0);
        }
        let mut added = 0;
        modify_atomic(&self.path, |file, _| {
            check_kind(file, "study")?;
            let cases = open_group(file, "cases")?;
            for (name, path) in &entries {
                if cases.link_exists(name) {
                    continue;
                }
                // unreadable (cut short by a power loss): not added, so a resumed study runs it again
                let read = (|| -> Result<(u64, CaseRecord)> {
                    let f = open_read(path)?;
                    let g = open_group(&open_group(&f, "cases")?, name)?;
                    let index = get_scalar::<i64>(&g, "case_index")? as u64;
                    Ok((index, CaseRecord::read_from(&g)?))
                })();
                if let Ok((index, case)) = read {
                    case.write_into(&cases, index)?;
                    added += 1;
                }
            }
            Ok(())
        })?;
        for (_, path) in &entries {
            std::fs::remove_file(path).map_err(|e| StoreError::Io {
                path: path.clone(),
                source: e,
            })?;
        }
        // temporary files left by a write that was killed (this process writes under the same lock as it
        // merges, so none of them is in flight)
        if let Ok(rd) = std::fs::read_dir(self.journal_dir()) {
            for e in rd.flatten() {
                let n = e.file_name().to_string_lossy().into_owned();
                if n.starts_with('.') && n.ends_with(".tmp") {
                    let _ = std::fs::remove_file(e.path());
                }
            }
        }
        let _ = std::fs::remove_dir(self.journal_dir());
        Ok(added)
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
