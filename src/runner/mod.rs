//! Sweeps: runs of a manifest computed on a rayon pool, handed through a channel to one
//! writer thread (HDF5 is not thread-safe), with progress, resume and atomic output.

mod kept;
mod progress;
pub mod slurm;

use crate::experiment::Grid;
use crate::simulation::{estimate, run_cancellable};
use crate::store::journal::{self, journal_path};
use crate::store::{write_runs, FileInfo, Pass, Reader, StoreError, StoredRun};
use kept::{Kept, Shelf};
use progress::{Done, Progress};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::sync::Arc;
use std::time::Instant;

/// How to run a sweep.
#[derive(Clone, Debug)]
pub struct Options {
    pub out: PathBuf,
    /// Worker threads (rayon pool size).
    pub jobs: usize,
    /// Recompute every run, ignoring what the file and the journal already hold.
    pub force: bool,
    /// Print nothing while running.
    pub quiet: bool,
    /// Set (by a signal handler) to stop: runs in flight are abandoned, the finished
    /// ones are written, and the sweep returns [`SweepError::Interrupted`].
    pub cancel: Arc<AtomicBool>,
    /// `(I, N)` when this sweep is shard I of N (the manifest given is already sliced).
    pub shard: Option<(usize, usize)>,
    /// What may happen to an existing output file's runs.
    pub existing: Existing,
}

/// What a sweep may do with an existing output file that is not simply an earlier state
/// of this manifest's. By default nothing computed is lost: a file of another manifest is
/// refused, and the runs this manifest no longer has are set aside in a file beside it.
#[derive(Clone, Copy, Debug, Default)]
pub struct Existing {
    /// Write over a result file of another manifest (its runs are set aside too).
    pub replace: bool,
    /// Drop the runs this manifest no longer has instead of setting them aside.
    pub prune: bool,
}

/// Where the runs of `out` that its manifest no longer has are set aside: a result file of
/// the tool beside it, under the manifest that made them (run that manifest on it to
/// resume them, or `merge` it back).
pub fn set_aside_path(out: &Path) -> PathBuf {
    let stem = out
        .file_stem()
        .map(|s| s.to_os_string())
        .unwrap_or_default();
    let mut name = stem;
    name.push(".set-aside.h5");
    out.with_file_name(name)
}

/// What a sweep did.
#[derive(Clone, Debug, Default)]
pub struct Report {
    pub total: usize,
    pub computed: usize,
    /// Runs taken from the existing file or from the journal of an interrupted sweep.
    pub reused: usize,
    /// Runs not in this manifest that the previous file (or an interrupted sweep's journal)
    /// held: set aside in [`Report::set_aside_in`], or dropped with `--prune`.
    pub not_in_manifest: usize,
    /// The file they were set aside in (`None`: dropped, or there were none).
    pub set_aside_in: Option<PathBuf>,
    /// Runs that ended with a numerical failure: (id, outcome).
    pub failures: Vec<(String, String)>,
    /// The largest `max_cell_error` of the runs (NaN ones left out; 0 for none).
    pub worst_cell_error: f64,
    pub wall_seconds: f64,
    /// Seconds the writer thread spent appending to the journal and flushing it, beside
    /// the computing.
    pub journal_seconds: f64,
    /// Seconds spent writing the HDF5 result file (and a set-aside file) after the runs.
    pub write_seconds: f64,
    /// The run, when the manifest has exactly one (its summary is printed).
    pub single: Option<StoredRun>,
}

#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("{0}; the file was left as it was")]
    Existing(StoreError),
    #[error("{path} holds the runs of manifest `{theirs}`, not of `{ours}`; the file was left as it was: give another -o, or --replace to write over it (its runs are set aside in {aside}, or dropped with --prune)")]
    OtherManifest {
        path: String,
        theirs: String,
        ours: String,
        aside: String,
    },
    #[error("cannot read the journal {reason}; nothing was computed or written: move it away to start afresh")]
    Journal { reason: String },
    #[error("cannot write {path}: {reason}; the {kept} runs finished so far are kept in {journal}: fix the cause and run the same command again to resume")]
    Write {
        path: String,
        reason: String,
        kept: usize,
        journal: String,
    },
    #[error("interrupted: {done} of {total} runs are stored in {out} (runs in flight were abandoned); run the same command again to resume")]
    Interrupted {
        done: usize,
        total: usize,
        out: String,
    },
    #[error("cannot start {jobs} worker threads: {reason}")]
    Pool { jobs: usize, reason: String },
}

/// Directory of the part files in which versions before the journal kept the finished
/// runs of an unfinished sweep into `out`; a sweep still resumes from them.
pub fn parts_dir(out: &Path) -> PathBuf {
    let mut name = out
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".parts");
    out.with_file_name(name)
}

/// The part files in the parts directory, by run id; a part that cannot be read (cut off
/// by a kill before its rename) is skipped and its run computed again.
fn read_parts(dir: &Path) -> Vec<(String, Kept)> {
    let mut found = Vec::new();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return found;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.extension().and_then(|e| e.to_str()) != Some("h5") {
            continue;
        }
        if let Ok(ids) = Reader::open(&path).and_then(|r| r.ids()) {
            for id in ids {
                found.push((id, Kept::Part(path.clone())));
            }
        }
    }
    found
}

/// Run every run of `g` not already stored, then write the result file. Each run's spec
/// is built when it is computed ([`Grid::planned`]); what the sweep holds of each run is
/// where it is kept (a few dozen bytes), so that memory hardly grows with the runs.
pub fn sweep(g: &impl AsRef<Grid>, opts: &Options) -> Result<Report, SweepError> {
    let g = g.as_ref();
    let start = Instant::now();
    let journal = journal_path(&opts.out);
    let parts = parts_dir(&opts.out);
    let Stored {
        runs: mut stored,
        unwanted,
        info: old_info,
        mut shelf,
        journal_len,
    } = already_stored(g, opts, &journal, &parts)?;
    // What a kill while the file (or the set-aside file) was written left behind.
    remove_stale_temporaries(&opts.out);
    remove_stale_temporaries(&set_aside_path(&opts.out));
    let todo = longest_first(g, &stored);
    let reused = g.len() - todo.len();
    // Opening the journal is the check that the output can be written at all, before
    // anything is computed.
    let writer = journal::Writer::open(&journal, journal_len)
        .map_err(|reason| write_error(&journal, &parts, &journal, reason))?;
    let progress = Progress::new(g.len(), reused, opts.quiet);
    let (new_runs, journal_seconds) = compute(g, &todo, opts, writer, &parts, progress)?;
    let computed = new_runs.len();
    if computed > 0 && shelf.journal.is_none() {
        shelf.journal = Some(
            journal::Reader::open(&journal)
                .map_err(|reason| write_error(&journal, &parts, &journal, reason))?,
        );
    }
    for (i, kept) in new_runs {
        stored[i] = Some(kept);
    }
    // The runs to write, in the manifest's order.
    let runs: Vec<usize> = (0..g.len()).filter(|&i| stored[i].is_some()).collect();
    let info = file_info(g, opts);
    let t = Instant::now();
    let not_in_manifest = unwanted.len();
    // Set aside first: a failure there leaves the previous result file as it was.
    let set_aside_in = if opts.existing.prune || unwanted.is_empty() {
        None
    } else {
        Some(set_aside(
            &opts.out,
            old_info.as_ref().unwrap_or(&info),
            unwanted,
            &mut shelf,
            (&journal, &parts),
        )?)
    };
    let mut facts = Facts::new(runs.len());
    write_runs(&opts.out, &info, runs.len(), &mut |j, pass, f| {
        let i = runs[j];
        let kept = stored[i]
            .as_ref()
            .ok_or_else(|| hdf5::Error::from("a run to write is not stored"))?;
        shelf.visit(&g.id(i), kept, pass, &mut |r| {
            if pass == Pass::Whole {
                facts.note(r);
            }
            f(r)
        })
    })
    .map_err(|e| write_error(&journal, &parts, &opts.out, e.to_string()))?;
    let write_seconds = t.elapsed().as_secs_f64();
    // The result file is in place (and on disk): what the journal and the parts held
    // is in it.
    drop(shelf);
    let _ = std::fs::remove_file(&journal);
    let _ = std::fs::remove_dir_all(&parts);
    if opts.cancel.load(Ordering::Relaxed) && runs.len() < g.len() {
        return Err(SweepError::Interrupted {
            done: runs.len(),
            total: g.len(),
            out: opts.out.display().to_string(),
        });
    }
    Ok(Report {
        total: g.len(),
        computed,
        reused,
        not_in_manifest,
        set_aside_in,
        failures: facts.failures,
        worst_cell_error: facts.worst_cell_error,
        wall_seconds: start.elapsed().as_secs_f64(),
        journal_seconds,
        write_seconds,
        single: facts.single,
    })
}

/// What the report says of the runs written, noted as the file is written (each run
/// once, in the pass that reads it whole).
struct Facts {
    runs: usize,
    failures: Vec<(String, String)>,
    worst_cell_error: f64,
    /// The run, when there is exactly one.
    single: Option<StoredRun>,
}

impl Facts {
    fn new(runs: usize) -> Self {
        Facts {
            runs,
            failures: Vec::new(),
            worst_cell_error: 0.0,
            single: None,
        }
    }

    fn note(&mut self, r: &StoredRun) {
        let res = r.results();
        if res.failed() {
            self.failures.push((r.id.clone(), res.outcome.clone()));
        }
        if !res.max_cell_error.is_nan() {
            self.worst_cell_error = self.worst_cell_error.max(res.max_cell_error);
        }
        if self.runs == 1 {
            self.single = Some(r.clone());
        }
    }
}

/// What an existing output, the journal and the parts of an interrupted sweep hold.
struct Stored {
    /// Where each run of the grid is kept, if it is (none with `force`).
    runs: Vec<Option<Kept>>,
    /// The runs it no longer has.
    unwanted: Vec<(String, Kept)>,
    /// The existing output's description of itself.
    info: Option<FileInfo>,
    /// The files they are in.
    shelf: Shelf,
    /// Bytes of the journal that are whole records.
    journal_len: u64,
}

impl Stored {
    /// Note that run `id` is kept as `kept`: a later source wins (a run in the journal
    /// was finished after the file was written).
    fn put(
        &mut self,
        index: &HashMap<u64, usize>,
        unwanted: &mut HashMap<String, usize>,
        id: String,
        kept: Kept,
    ) {
        if let Some(&i) = Grid::key_of(&id).and_then(|k| index.get(&k)) {
            self.runs[i] = Some(kept);
        } else if let Some(&k) = unwanted.get(&id) {
            self.unwanted[k].1 = kept;
        } else {
            unwanted.insert(id.clone(), self.unwanted.len());
            self.unwanted.push((id, kept));
        }
    }
}

/// The runs of `g` that the existing output, the journal and the parts already hold, and
/// those they hold that `g` no longer has. A file of another manifest is refused unless
/// `existing.replace`. Damage in the journal is said on standard error; those runs are
/// computed again.
fn already_stored(
    g: &Grid,
    opts: &Options,
    journal: &Path,
    parts: &Path,
) -> Result<Stored, SweepError> {
    let mut stored = Stored {
        runs: (0..g.len()).map(|_| None).collect(),
        unwanted: Vec::new(),
        info: None,
        shelf: Shelf::default(),
        journal_len: 0,
    };
    // Refuse a file that is not ours (or is damaged) before reading anything else.
    let existing = if opts.out.exists() {
        let reader = Reader::open(&opts.out).map_err(SweepError::Existing)?;
        let ids = reader.ids().map_err(SweepError::Existing)?;
        let file_info = reader.info();
        if let Some(theirs) = file_info.as_ref().filter(|i| i.name != g.name) {
            if !opts.existing.replace {
                return Err(SweepError::OtherManifest {
                    path: opts.out.display().to_string(),
                    theirs: theirs.name.clone(),
                    ours: g.name.clone(),
                    aside: set_aside_path(&opts.out).display().to_string(),
                });
            }
        }
        stored.info = file_info;
        Some((reader, ids))
    } else {
        None
    };
    let scan = journal::scan(journal).map_err(|reason| SweepError::Journal { reason })?;
    for p in &scan.problems {
        eprintln!("tissuegrowth: {p}");
    }
    if !scan.entries.is_empty() {
        stored.shelf.journal =
            Some(journal::Reader::open(journal).map_err(|reason| SweepError::Journal { reason })?);
    }
    stored.journal_len = scan.good_len;
    let index: HashMap<u64, usize> = (0..g.len()).map(|i| (g.key(i), i)).collect();
    let mut unwanted = HashMap::new();
    // Later sources win: a run in the journal was finished after the file was written.
    if let Some((reader, ids)) = existing {
        for id in ids {
            stored.put(&index, &mut unwanted, id, Kept::File(0));
        }
        stored.shelf.files.push(reader);
    }
    for (id, kept) in read_parts(parts) {
        stored.put(&index, &mut unwanted, id, kept);
    }
    for e in scan.entries {
        let kept = Kept::Journal {
            offset: e.offset,
            len: e.len,
        };
        stored.put(&index, &mut unwanted, e.id, kept);
    }
    if opts.force {
        stored.runs.iter_mut().for_each(|k| *k = None);
    }
    Ok(stored)
}

/// Adds `runs` to the set-aside file beside `out` (keeping what it holds), under `info`.
fn set_aside(
    out: &Path,
    info: &FileInfo,
    mut runs: Vec<(String, Kept)>,
    shelf: &mut Shelf,
    (journal, parts): (&Path, &Path),
) -> Result<PathBuf, SweepError> {
    let path = set_aside_path(out);
    if path.exists() {
        let earlier = Reader::open(&path).map_err(SweepError::Existing)?;
        let ids = earlier.ids().map_err(SweepError::Existing)?;
        let new: std::collections::HashSet<String> = runs.iter().map(|r| r.0.clone()).collect();
        let k = shelf.files.len();
        runs.extend(
            ids.into_iter()
                .filter(|id| !new.contains(id))
                .map(|id| (id, Kept::File(k))),
        );
        shelf.files.push(earlier);
    }
    write_runs(&path, info, runs.len(), &mut |i, pass, f| {
        let (id, kept) = &runs[i];
        shelf.visit(id, kept, pass, f)
    })
    .map_err(|e| write_error(journal, parts, &path, e.to_string()))?;
    Ok(path)
}

/// The runs still to compute (their indices in `g`), longest first, taken one at a time
/// by whichever worker is free: the greedy schedule that keeps one slow run from being
/// started last.
fn longest_first(g: &Grid, stored: &[Option<Kept>]) -> Vec<usize> {
    let mut todo: Vec<(usize, f64)> = (0..g.len())
        .filter(|&i| stored[i].is_none())
        .map(|i| (i, estimate(&g.planned(i).spec).cell_updates))
        .collect();
    todo.sort_by(|a, b| b.1.total_cmp(&a.1));
    todo.into_iter().map(|(i, _)| i).collect()
}

/// A write to `path` failed: the runs finished so far stay in the journal (and in the
/// parts of an earlier version) for a resume.
fn write_error(journal: &Path, parts: &Path, path: &Path, reason: String) -> SweepError {
    let mut kept: std::collections::HashSet<String> =
        read_parts(parts).into_iter().map(|(id, _)| id).collect();
    if let Ok(scan) = journal::scan(journal) {
        kept.extend(scan.entries.into_iter().map(|e| e.id));
    }
    // The reason may begin with the path it is about, which the message names already.
    let shown = path.display().to_string();
    let reason = match reason.strip_prefix(&format!("{shown}: ")) {
        Some(rest) => rest.to_string(),
        None => reason,
    };
    SweepError::Write {
        path: shown,
        reason,
        kept: kept.len(),
        journal: journal.display().to_string(),
    }
}

/// What the writer thread did: the runs it wrote (their indices in the grid) and where
/// their records are, in the order they finished, whether it stopped on an error, and
/// the seconds it spent writing.
struct Written {
    runs: Vec<(usize, Kept)>,
    result: Result<(), String>,
    seconds: f64,
}

/// Compute the runs `todo` of `g` on `opts.jobs` workers (each builds the spec of the
/// run it takes); each finished run is appended to the journal as soon as it arrives, so
/// that an interrupted sweep keeps it. Where the runs computed are kept, and the seconds
/// spent writing them.
fn compute(
    g: &Grid,
    todo: &[usize],
    opts: &Options,
    writer: journal::Writer,
    parts: &Path,
    progress: Progress,
) -> Result<(Vec<(usize, Kept)>, f64), SweepError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs)
        .build()
        .map_err(|e| SweepError::Pool {
            jobs: opts.jobs,
            reason: e.to_string(),
        })?;
    let path = writer.path().to_path_buf();
    let (tx, rx) = mpsc::sync_channel::<(usize, StoredRun)>(2 * opts.jobs.max(1));
    let writer = spawn_writer(rx, writer, progress);
    let next = AtomicUsize::new(0);
    pool.scope(|scope| {
        for _ in 0..opts.jobs {
            let (tx, next, cancel) = (tx.clone(), &next, &opts.cancel);
            scope.spawn(move |_| {
                while let Some(&i) = todo.get(next.fetch_add(1, Ordering::Relaxed)) {
                    let planned = g.planned(i);
                    let Some(rec) = run_cancellable(&planned.spec, cancel) else {
                        break;
                    };
                    // A closed channel means the writer stopped on an error: stop computing.
                    if tx.send((i, StoredRun::new(&planned, &rec))).is_err() {
                        break;
                    }
                }
            });
        }
    });
    drop(tx);
    let written = writer.join().unwrap_or_else(|_| Written {
        runs: Vec::new(),
        result: Err("the writer thread panicked".into()),
        seconds: 0.0,
    });
    written
        .result
        .map_err(|reason| write_error(&path, parts, &path, reason))?;
    Ok((written.runs, written.seconds))
}

/// The one thread that writes (HDF5 is not thread-safe, and one appender keeps the
/// journal whole): every run received is appended to the journal at once, and the
/// journal flushed to disk in groups ([`journal::Writer::sync_due`]); a run is reported
/// finished once flushed. Until the channel closes or a write fails.
fn spawn_writer(
    rx: mpsc::Receiver<(usize, StoredRun)>,
    mut journal: journal::Writer,
    progress: Progress,
) -> std::thread::JoinHandle<Written> {
    std::thread::spawn(move || {
        let mut done = Vec::new();
        let mut pending: Vec<Done> = Vec::new();
        let mut write_seconds = 0.0;
        let flush = |journal: &mut journal::Writer, pending: &mut Vec<Done>, secs: &mut f64| {
            let t = Instant::now();
            let synced = journal.sync();
            *secs += t.elapsed().as_secs_f64();
            for d in pending.drain(..) {
                progress.finished(&d);
            }
            synced
        };
        let result = loop {
            let next = match journal.sync_due() {
                None => rx.recv().map_err(|_| mpsc::RecvTimeoutError::Disconnected),
                Some(due) => rx.recv_timeout(due.saturating_duration_since(Instant::now())),
            };
            match next {
                Ok((i, r)) => {
                    let t = Instant::now();
                    match journal.append(&r) {
                        Ok(e) => done.push((
                            i,
                            Kept::Journal {
                                offset: e.offset,
                                len: e.len,
                            },
                        )),
                        Err(e) => break Err(e),
                    }
                    write_seconds += t.elapsed().as_secs_f64();
                    pending.push(Done::of(&r));
                    if journal.sync_due().is_some_and(|due| due <= Instant::now()) {
                        if let Err(e) = flush(&mut journal, &mut pending, &mut write_seconds) {
                            break Err(e);
                        }
                    }
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    if let Err(e) = flush(&mut journal, &mut pending, &mut write_seconds) {
                        break Err(e);
                    }
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    break flush(&mut journal, &mut pending, &mut write_seconds);
                }
            }
        };
        progress.close();
        Written {
            runs: done,
            result,
            seconds: write_seconds,
        }
    })
}

fn file_info(g: &Grid, opts: &Options) -> FileInfo {
    FileInfo {
        name: g.name.clone(),
        manifest: g.text.clone(),
        manifest_file: g.file.clone(),
        axes: g.axes.iter().map(|a| (a.key.clone(), a.len)).collect(),
        created: crate::store::now_utc(),
        shard: opts.shard.map(|(i, n)| format!("{i}/{n}")),
        tool_version: env!("CARGO_PKG_VERSION").into(),
    }
}

/// The manifest's grid restricted to shard `i` of `n`, balanced by each run's estimated
/// cost.
pub fn shard(g: &impl AsRef<Grid>, i: usize, n: usize) -> Grid {
    let g = g.as_ref();
    let costs: Vec<f64> = (0..g.len())
        .map(|k| estimate(&g.planned(k).spec).cell_updates)
        .collect();
    g.select(&crate::experiment::shard::shard_indices(&costs, i, n))
}

#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    #[error("{0}")]
    Read(StoreError),
    #[error("{0} holds no manifest (root attribute `manifest`): not a sweep result")]
    NoManifest(String),
    #[error("{a} and {b} come from different manifests")]
    Manifest { a: String, b: String },
    #[error("{a} was written by tissuegrowth {va}, {b} by {vb}: merge shards of one version")]
    Version {
        a: String,
        va: String,
        b: String,
        vb: String,
    },
    #[error("run {id} is in both {a} and {b}: the shards overlap")]
    Overlap { id: String, a: String, b: String },
    #[error("the manifest stored in the shards is no longer valid: {0}")]
    Manifest2(crate::experiment::SceneError),
    #[error("run {id} in {file} is not a run of the manifest")]
    Stray { id: String, file: String },
    #[error("{count} of {total} runs are missing from the shards: {list}")]
    Missing {
        count: usize,
        total: usize,
        list: String,
    },
    #[error("the output {0} is also an input: merge into a new file")]
    OutputIsInput(String),
    #[error("cannot write {path}: {reason}")]
    Write { path: String, reason: String },
}

/// Merge shard files of one manifest into one file laid out as a whole sweep's. Inputs
/// are only read; the output is written atomically, so an interrupted merge is simply
/// run again.
pub fn merge(inputs: &[PathBuf], out: &Path) -> Result<usize, MergeError> {
    let (mut info, mut by_id, mut shelf) = read_shards(inputs, out)?;
    let g = crate::experiment::parse_grid(&info.manifest, &info.manifest_file)
        .map_err(MergeError::Manifest2)?;
    check_complete(&g, &by_id)?;
    let mut runs = Vec::with_capacity(g.len());
    for i in 0..g.len() {
        if let Some(kept) = by_id.remove(&g.id(i)) {
            runs.push((i, kept));
        }
    }
    if let Some((id, kept)) = by_id.into_iter().next() {
        return Err(MergeError::Stray {
            id,
            file: shelf.file_of(&kept),
        });
    }
    info.shard = None;
    info.created = crate::store::now_utc();
    remove_stale_temporaries(out);
    // The shards are read run by run as the output is written: memory stays that of one
    // run, whatever the sweep's size; the first pass reads only the summary's part of
    // each run, so that each run's bulk data are read once.
    write_runs(out, &info, runs.len(), &mut |j, pass, f| {
        let (i, kept) = &runs[j];
        shelf.visit(&g.id(*i), kept, pass, f)
    })
    .map_err(|e| MergeError::Write {
        path: shown(out),
        reason: e.to_string(),
    })?;
    Ok(runs.len())
}

/// Remove the temporaries of `path` that a process killed while writing it left (never
/// one of a running process), saying so on standard error.
fn remove_stale_temporaries(path: &Path) {
    for t in crate::store::remove_stale_temporaries(path) {
        eprintln!(
            "tissuegrowth: removed {} ({:.1} MB), the temporary of process {}, which stopped while writing {} and is no longer running",
            t.path.display(),
            t.bytes as f64 / 1e6,
            t.pid,
            path.display()
        );
    }
}

/// Runs by id, each where it is kept among the shards (`Kept::File(k)`: the shelf's k-th).
type ShardRuns = HashMap<String, Kept>;

fn shown(p: &Path) -> String {
    p.display().to_string()
}

/// The file information of the first shard and every run of the shards by id, with the
/// shard it came from; shards of different manifests or versions, and a run in two
/// shards, are refused. The shards stay open on the shelf.
fn read_shards(inputs: &[PathBuf], out: &Path) -> Result<(FileInfo, ShardRuns, Shelf), MergeError> {
    let mut info: Option<(String, FileInfo)> = None;
    let mut by_id: ShardRuns = HashMap::new();
    let mut shelf = Shelf::default();
    for input in inputs {
        if input
            .canonicalize()
            .ok()
            .is_some_and(|c| out.canonicalize().ok() == Some(c))
        {
            return Err(MergeError::OutputIsInput(shown(out)));
        }
        let reader = Reader::open(input).map_err(MergeError::Read)?;
        let fi = reader
            .info()
            .ok_or_else(|| MergeError::NoManifest(shown(input)))?;
        match &info {
            None => info = Some((shown(input), fi)),
            Some((first, f0)) => same_sweep(first, f0, &shown(input), &fi)?,
        }
        let k = shelf.files.len();
        for id in reader.ids().map_err(MergeError::Read)? {
            if let Some(other) = by_id.get(&id) {
                return Err(MergeError::Overlap {
                    a: shelf.file_of(other),
                    id,
                    b: shown(input),
                });
            }
            by_id.insert(id, Kept::File(k));
        }
        shelf.files.push(reader);
    }
    let Some((_, info)) = info else {
        return Err(MergeError::Missing {
            count: 0,
            total: 0,
            list: "no input files".into(),
        });
    };
    Ok((info, by_id, shelf))
}

/// Shards `a` and `b` (with their file information) are of one sweep: one manifest,
/// one version.
fn same_sweep(a: &str, fa: &FileInfo, b: &str, fb: &FileInfo) -> Result<(), MergeError> {
    if fa.manifest != fb.manifest {
        return Err(MergeError::Manifest {
            a: a.to_string(),
            b: b.to_string(),
        });
    }
    if fa.tool_version != fb.tool_version {
        return Err(MergeError::Version {
            a: a.to_string(),
            va: fa.tool_version.clone(),
            b: b.to_string(),
            vb: fb.tool_version.clone(),
        });
    }
    Ok(())
}

/// Every run of `g` is in one of the shards.
fn check_complete(g: &Grid, by_id: &ShardRuns) -> Result<(), MergeError> {
    let missing: Vec<String> = (0..g.len())
        .map(|i| g.id(i))
        .filter(|id| !by_id.contains_key(id))
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    let mut list = missing
        .iter()
        .take(20)
        .map(String::as_str)
        .collect::<Vec<_>>()
        .join(", ");
    if missing.len() > 20 {
        list += ", …";
    }
    Err(MergeError::Missing {
        count: missing.len(),
        total: g.len(),
        list,
    })
}
