//! Reading files back: for resume, for assembling parts, for checks and tests.

use super::layout::*;
use super::record::{Attr, StoredFront, StoredRun};
use super::write::FileInfo;
use crate::numerics::{FrontEvent, FrontEventKind};
use hdf5::types::{TypeDescriptor, VarLenUnicode};
use hdf5::{File, Group, Location};
use std::path::Path;

/// Why a file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    #[error("{path}: cannot be read as HDF5: {reason}")]
    Unreadable { path: String, reason: String },
    #[error("{path}: not a tissuegrowth result file ({reason})")]
    Foreign { path: String, reason: String },
    #[error("{path}: written with layout version {found}, this tool reads {OLDEST_READABLE} to {LAYOUT_VERSION}")]
    Version { path: String, found: i64 },
    #[error("{path}: {what}: {reason}")]
    Hdf5 {
        path: String,
        what: String,
        reason: String,
    },
    #[error("{path}: {reason}")]
    Io { path: String, reason: String },
}

pub(super) fn get_attr(loc: &Location, name: &str) -> hdf5::Result<Attr> {
    let a = loc.attr(name)?;
    Ok(match a.dtype()?.to_descriptor()? {
        TypeDescriptor::Float(_) => Attr::Num(a.read_scalar::<f64>()?),
        TypeDescriptor::Integer(_) | TypeDescriptor::Unsigned(_) => {
            Attr::Int(a.read_scalar::<i64>()?)
        }
        _ => Attr::Text(a.read_scalar::<VarLenUnicode>()?.as_str().to_string()),
    })
}

fn text_attr(loc: &Location, name: &str) -> Option<String> {
    get_attr(loc, name)
        .ok()
        .and_then(|a| a.as_text().map(str::to_string))
}

/// Open `path` as one of this tool's files, checking who wrote it and the layout version.
fn open(path: &Path) -> Result<File, StoreError> {
    let p = path.display().to_string();
    if !path.exists() {
        return Err(StoreError::Io {
            path: p,
            reason: "no such file".into(),
        });
    }
    // The library would print its error stack for a file that is not HDF5; the error
    // returned says the same in one line.
    hdf5::silence_errors(true);
    let file = super::bounded_cache()
        .open(path)
        .map_err(|e| StoreError::Unreadable {
            path: p.clone(),
            reason: e.to_string(),
        })?;
    match text_attr(&file, "tool") {
        Some(t) if t == TOOL => {}
        Some(t) => {
            return Err(StoreError::Foreign {
                path: p,
                reason: format!("written by `{t}`"),
            })
        }
        None => {
            return Err(StoreError::Foreign {
                path: p,
                reason: "no `tool` attribute at the root".into(),
            })
        }
    }
    match get_attr(&file, "layout_version")
        .ok()
        .and_then(|a| a.as_f64())
    {
        Some(v) if (OLDEST_READABLE..=LAYOUT_VERSION).contains(&(v as i64)) => Ok(file),
        Some(v) => Err(StoreError::Version {
            path: p,
            found: v as i64,
        }),
        None => Err(StoreError::Foreign {
            path: p,
            reason: "no `layout_version` attribute".into(),
        }),
    }
}

fn runs_group(file: &File, path: &Path) -> Result<Group, StoreError> {
    file.group(RUNS).map_err(|e| StoreError::Hdf5 {
        path: path.display().to_string(),
        what: format!("group /{RUNS}"),
        reason: e.to_string(),
    })
}

/// Ids of the runs stored in a file.
pub fn read_run_ids(path: &Path) -> Result<Vec<String>, StoreError> {
    Reader::open(path)?.ids()
}

/// Run `id` of layouts 1 to 3 from its group; without `fields` (and a front's
/// `component`) unless `whole`.
fn read_run(g: &Group, id: &str, whole: bool) -> hdf5::Result<StoredRun> {
    let mut attrs = Vec::new();
    for name in g.attr_names()? {
        attrs.push((name.clone(), get_attr(g, &name)?));
    }
    let read = |name: &str| -> hdf5::Result<Vec<f64>> { g.dataset(name)?.read_raw::<f64>() };
    Ok(StoredRun {
        id: id.to_string(),
        attrs,
        time: read(TIME)?,
        s: read(S)?,
        fields: FIELDS
            .iter()
            .map(|(n, _, _)| if whole { read(n) } else { Ok(Vec::new()) })
            .collect::<hdf5::Result<_>>()?,
        series: SERIES
            .iter()
            .map(|(n, _, _)| read(n))
            .collect::<hdf5::Result<_>>()?,
        front: read_front(g, whole)?,
    })
}

/// A tracked front's labels and events, where the run has them (`curve`, layout 3).
fn read_front(g: &Group, whole: bool) -> hdf5::Result<Option<StoredFront>> {
    if !g.link_exists(COMPONENT.0) {
        return Ok(None);
    }
    let component = if whole {
        g.dataset(COMPONENT.0)?.read_raw::<i32>()?
    } else {
        Vec::new()
    };
    let column = |name: &str| -> hdf5::Result<Vec<f64>> { g.dataset(name)?.read_raw::<f64>() };
    let numbers: Vec<Vec<f64>> = EVENT_NUMBERS
        .iter()
        .map(|(n, _, _)| column(n))
        .collect::<hdf5::Result<_>>()?;
    let kinds = g.dataset(EVENT_KIND.0)?.read_raw::<VarLenUnicode>()?;
    let mut events = Vec::with_capacity(kinds.len());
    for (i, k) in kinds.iter().enumerate() {
        let kind = k
            .as_str()
            .parse::<FrontEventKind>()
            .map_err(|_| hdf5::Error::from(format!("event {i}: unknown kind `{k}`")))?;
        let at = |c: usize| numbers[c].get(i).copied().unwrap_or(f64::NAN);
        events.push(FrontEvent::from_numbers(kind, std::array::from_fn(at)));
    }
    Ok(Some(StoredFront { component, events }))
}

/// One of this tool's files open for reading run by run, so that a file of any size is
/// read with one run in memory at a time.
pub struct Reader {
    path: std::path::PathBuf,
    file: File,
    runs: Runs,
}

/// Where a file keeps its runs.
enum Runs {
    /// One group per run, `runs/<id>` (layouts 1 to 3, part files).
    Groups(Group),
    /// Members of blocks, attributes in columns (layout 4).
    Blocks(Box<super::blocks::BlockReader>),
}

impl Reader {
    /// Open `path`, checking who wrote it and its layout version.
    pub fn open(path: &Path) -> Result<Reader, StoreError> {
        let file = open(path)?;
        let version = get_attr(&file, "layout_version")
            .ok()
            .and_then(|a| a.as_f64())
            .unwrap_or(0.0) as i64;
        let runs = if version <= LAYOUT_RUN_GROUPS {
            Runs::Groups(runs_group(&file, path)?)
        } else {
            Runs::Blocks(Box::new(super::blocks::BlockReader::open(&file).map_err(
                |e| StoreError::Hdf5 {
                    path: path.display().to_string(),
                    what: format!("the runs (/{BLOCKS} and the attribute columns)"),
                    reason: e.to_string(),
                },
            )?))
        };
        Ok(Reader {
            path: path.to_path_buf(),
            file,
            runs,
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    fn err(&self, what: String, e: hdf5::Error) -> StoreError {
        StoreError::Hdf5 {
            path: self.path.display().to_string(),
            what,
            reason: e.to_string(),
        }
    }

    /// The ids of its runs, in the order of the summary (or of the group for a part file).
    pub fn ids(&self) -> Result<Vec<String>, StoreError> {
        let groups = match &self.runs {
            Runs::Blocks(b) => return Ok(b.ids().to_vec()),
            Runs::Groups(g) => g,
        };
        let mut ids = groups
            .member_names()
            .map_err(|e| self.err(format!("members of /{RUNS}"), e))?;
        if let Ok(ds) = self.file.dataset(ID) {
            let order: Vec<String> = ds
                .read_raw::<VarLenUnicode>()
                .map_err(|e| self.err("/id".into(), e))?
                .iter()
                .map(|s| s.as_str().to_string())
                .collect();
            if order.len() == ids.len() {
                ids = order;
            }
        }
        Ok(ids)
    }

    /// The run `id`.
    pub fn run(&self, id: &str) -> Result<StoredRun, StoreError> {
        self.read(id, true)
    }

    /// The run `id` without its bulk data: `fields` (and a tracked front's `component`)
    /// are left empty, not read; what the summary of a file needs ([`Pass::Summary`]).
    ///
    /// [`Pass::Summary`]: super::Pass::Summary
    pub fn run_summary(&self, id: &str) -> Result<StoredRun, StoreError> {
        self.read(id, false)
    }

    fn read(&self, id: &str, whole: bool) -> Result<StoredRun, StoreError> {
        match &self.runs {
            Runs::Groups(g) => g.group(id).and_then(|rg| read_run(&rg, id, whole)),
            Runs::Blocks(b) => b.run(id, whole),
        }
        .map_err(|e| self.err(format!("run {id}"), e))
    }

    /// Its root information, where it has a manifest (a part file has none).
    pub fn info(&self) -> Option<FileInfo> {
        let file = &self.file;
        text_attr(file, "manifest").map(|manifest| FileInfo {
            name: text_attr(file, "name").unwrap_or_default(),
            manifest,
            manifest_file: text_attr(file, "manifest_file").unwrap_or_default(),
            axes: text_attr(file, "axes")
                .unwrap_or_default()
                .split_whitespace()
                .filter_map(|a| {
                    a.split_once('=')
                        .map(|(k, n)| (k.to_string(), n.parse().unwrap_or(0)))
                })
                .collect(),
            created: text_attr(file, "created").unwrap_or_default(),
            shard: text_attr(file, "shard"),
            tool_version: text_attr(file, "tool_version").unwrap_or_default(),
        })
    }
}

/// Everything in a file: its root information (where present) and every run, in the
/// order of the summary (or of the group for a part file). Holds every run in memory:
/// for small files ([`Reader`] reads run by run).
pub fn read_file(path: &Path) -> Result<(Option<FileInfo>, Vec<StoredRun>), StoreError> {
    let r = Reader::open(path)?;
    let runs = r
        .ids()?
        .iter()
        .map(|id| r.run(id))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((r.info(), runs))
}
