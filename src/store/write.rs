//! Writing runs and files.

use super::dimscale;
use super::layout::*;
use super::record::{Attr, StoredRun};
use hdf5::types::VarLenUnicode;
use hdf5::{File, Group, Location, Result};
use ndarray::{Array2, ArrayView1};
use std::path::{Path, PathBuf};

/// What the root of a file records about the manifest it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct FileInfo {
    pub name: String,
    pub manifest: String,
    pub manifest_file: String,
    /// Sweep axes and their lengths.
    pub axes: Vec<(String, usize)>,
    pub created: String,
    /// `I/N` for one shard of a sharded sweep; `None` for a whole sweep.
    pub shard: Option<String>,
    /// Version of the tool that wrote the file (written from this build; read back).
    pub tool_version: String,
}

pub(super) fn text(s: &str) -> VarLenUnicode {
    // HDF5 strings cannot hold NUL; nothing this tool writes should contain one.
    s.replace('\0', "\u{FFFD}").parse().unwrap_or_default()
}

pub(super) fn put_attr(loc: &Location, name: &str, value: &Attr) -> Result<()> {
    match value {
        Attr::Num(v) => loc.new_attr::<f64>().create(name)?.write_scalar(v),
        Attr::Int(v) => loc.new_attr::<i64>().create(name)?.write_scalar(v),
        Attr::Text(s) => loc
            .new_attr::<VarLenUnicode>()
            .create(name)?
            .write_scalar(&text(s)),
    }
}

pub(super) fn describe(ds: &hdf5::Dataset, units: &str, long_name: &str) -> Result<()> {
    put_attr(ds, "units", &Attr::Text(units.into()))?;
    put_attr(ds, "long_name", &Attr::Text(long_name.into()))
}

/// A dataset `name` of `data` over one dimension, `scale`, with its units and long name.
fn over_one<T: hdf5::H5Type>(
    g: &Group,
    name: &str,
    data: &[T],
    scale: &hdf5::Dataset,
    (units, long): (&str, &str),
) -> Result<()> {
    let ds = g
        .new_dataset_builder()
        .with_data(ArrayView1::from(data))
        .create(name)?;
    dimscale::attach(&ds, scale, 0)?;
    describe(&ds, units, long)
}

/// A dataset `name` of `data`, row-major over (time, s), with its units and long name.
fn over_time_and_s<T: hdf5::H5Type + Clone>(
    g: &Group,
    name: &str,
    data: &[T],
    (time, s): (&hdf5::Dataset, &hdf5::Dataset),
    (units, long): (&str, &str),
) -> Result<()> {
    let a = Array2::from_shape_vec((time.size(), s.size()), data.to_vec())
        .map_err(|e| hdf5::Error::from(e.to_string()))?;
    let ds = g.new_dataset_builder().with_data(&a).create(name)?;
    dimscale::attach(&ds, time, 0)?;
    dimscale::attach(&ds, s, 1)?;
    describe(&ds, units, long)
}

/// Write one run as group `parent/<id>`, as layouts 1 to 3 did (now only part files).
fn write_run(parent: &Group, run: &StoredRun) -> Result<()> {
    let g = parent.create_group(&run.id)?;
    for (k, v) in &run.attrs {
        put_attr(&g, k, v)?;
    }
    let time = g
        .new_dataset_builder()
        .with_data(ArrayView1::from(&run.time[..]))
        .create(TIME)?;
    dimscale::set_scale(&time, TIME)?;
    describe(&time, "day", "output time")?;
    let s = s_scale(&g, &run.s)?;
    for ((name, units, long), data) in FIELDS.iter().zip(&run.fields) {
        over_time_and_s(&g, name, data, (&time, &s), (units, long))?;
    }
    for ((name, units, long), data) in SERIES.iter().zip(&run.series) {
        over_one(&g, name, data, &time, (units, long))?;
    }
    if let Some(front) = &run.front {
        write_front(&g, front, (&time, &s))?;
    }
    Ok(())
}

/// A tracked front's `component` over (time, s) and its events over `event`.
fn write_front(
    g: &Group,
    front: &super::record::StoredFront,
    (time, s): (&hdf5::Dataset, &hdf5::Dataset),
) -> Result<()> {
    let (name, units, long) = COMPONENT;
    over_time_and_s(g, name, &front.component, (time, s), (units, long))?;
    let ev = &front.events;
    let scale = index_scale(
        g,
        EVENT,
        ev.len(),
        "index of the change of the front's topology",
    )?;
    let columns: [Vec<f64>; 5] = [
        ev.iter().map(|e| e.time).collect(),
        ev.iter().map(|e| e.x).collect(),
        ev.iter().map(|e| e.y).collect(),
        ev.iter().map(|e| e.cells).collect(),
        ev.iter().map(|e| e.area).collect(),
    ];
    for ((name, units, long), data) in EVENT_NUMBERS.iter().zip(&columns) {
        over_one(g, name, data, &scale, (units, long))?;
    }
    let (name, units, long) = EVENT_KIND;
    let kinds: Vec<VarLenUnicode> = ev.iter().map(|e| text(e.kind.name())).collect();
    over_one(g, name, &kinds, &scale, (units, long))
}

/// What the first pass over the runs learns of them, so that the file can then be
/// written one run at a time: the summary's columns that are there and those that vary,
/// the output times, the blocks' sizes and the attributes' kinds. Nothing of it is kept
/// per run (the second pass writes the columns as the runs go by), so that it does not
/// grow with their number.
struct Summary {
    runs: usize,
    /// By their values' bits: NaN one value, -0 another than 0.
    numbers: Vec<Probe<u64>>,
    names: Vec<Probe<String>>,
    /// Each distinct output-time vector once (runs of a sweep mostly share one).
    times: std::collections::HashSet<Vec<u64>>,
    /// The blocks of runs on one grid.
    blocks: Blocks,
    /// Every per-run attribute's name, with the kinds of value it takes.
    attributes: std::collections::BTreeMap<String, Kinds>,
}

/// The kinds of value an attribute takes over the runs.
#[derive(Clone, Copy, Debug, Default)]
struct Kinds {
    number: bool,
    integer: bool,
    text: bool,
}

/// A block: the runs of one grid `s` (and, tracked fronts apart, of one kind), in the
/// order of the summary.
struct BlockPlan {
    s: Vec<f64>,
    front: bool,
    members: usize,
    /// The most outputs of a member: the block's `output` dimension.
    outputs: usize,
    events: usize,
}

/// A run's block: by its grid's bits and whether it tracks a front.
type BlockKey = (Vec<u64>, bool);

#[derive(Default)]
struct Blocks {
    plans: Vec<BlockPlan>,
    by_key: std::collections::HashMap<BlockKey, usize>,
}

fn block_key(r: &StoredRun) -> BlockKey {
    (bits(&r.s), r.front.is_some())
}

impl Blocks {
    fn push(&mut self, r: &StoredRun) {
        let next = self.plans.len();
        let k = *self.by_key.entry(block_key(r)).or_insert(next);
        if k == next {
            self.plans.push(BlockPlan {
                s: r.s.clone(),
                front: r.front.is_some(),
                members: 0,
                outputs: 0,
                events: 0,
            });
        }
        let b = &mut self.plans[k];
        b.members += 1;
        b.outputs = b.outputs.max(r.time.len());
        b.events += r.front.as_ref().map_or(0, |f| f.events.len());
    }
}

/// A summary column as the first pass sees it: whether some run has the attribute, the
/// first run's value, and whether another run's differs.
struct Probe<T> {
    name: &'static str,
    /// Some run has the attribute.
    present: bool,
    first: Option<T>,
    varies: bool,
}

impl<T: PartialEq> Probe<T> {
    fn new(name: &'static str) -> Self {
        Probe {
            name,
            present: false,
            first: None,
            varies: false,
        }
    }

    fn see(&mut self, value: T, present: bool) {
        self.present |= present;
        match &self.first {
            None => self.first = Some(value),
            Some(f) => self.varies |= *f != value,
        }
    }
}

/// Where each of [`FINAL_OF`] is among [`SERIES`].
fn final_series() -> Vec<usize> {
    FINAL_OF
        .iter()
        .map(|name| {
            SERIES
                .iter()
                .position(|(n, _, _)| n == name)
                .expect("FINAL_OF names series of the layout")
        })
        .collect()
}

impl Summary {
    fn new() -> Self {
        let (numbers, names) = summary_columns();
        Summary {
            runs: 0,
            numbers: numbers.into_iter().map(Probe::new).collect(),
            names: names.into_iter().map(Probe::new).collect(),
            times: Default::default(),
            blocks: Blocks::default(),
            attributes: Default::default(),
        }
    }

    fn push(&mut self, r: &StoredRun) {
        self.runs += 1;
        for c in &mut self.numbers {
            let a = r.attr(c.name);
            // By their bits: NaN is one value, -0 another than 0.
            c.see(
                a.and_then(Attr::as_f64).unwrap_or(f64::NAN).to_bits(),
                a.is_some(),
            );
        }
        for c in &mut self.names {
            let a = r.attr(c.name);
            let v = a.and_then(Attr::as_text).unwrap_or("");
            let present = a.is_some();
            match &c.first {
                // Compared without a copy: most runs repeat the first's.
                Some(f) if f == v => c.present |= present,
                _ => c.see(v.to_string(), present),
            }
        }
        if !self.times.contains(&bits(&r.time)) {
            self.times.insert(bits(&r.time));
        }
        self.blocks.push(r);
        for (name, a) in &r.attrs {
            let k = match self.attributes.get_mut(name) {
                Some(k) => k,
                None => self.attributes.entry(name.clone()).or_default(),
            };
            match a {
                Attr::Num(_) => k.number = true,
                Attr::Int(_) => k.integer = true,
                Attr::Text(_) => k.text = true,
            }
        }
    }

    /// The union of every run's output times, sorted.
    fn union_of_times(&self) -> Vec<f64> {
        let mut times: Vec<f64> = self
            .times
            .iter()
            .flat_map(|t| t.iter().map(|&b| f64::from_bits(b)))
            .collect();
        times.sort_by(f64::total_cmp);
        times.dedup();
        times
    }
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Runs of the summary's columns held before they are written.
const SUMMARY_BLOCK_RUNS: usize = 4096;

/// A column over `run` and its values not yet written.
struct ColumnOut {
    ds: hdf5::Dataset,
    values: Buffer,
}

impl ColumnOut {
    fn new(ds: hdf5::Dataset, t: ColumnType) -> Self {
        ColumnOut {
            ds,
            values: Buffer::new(t),
        }
    }
}

/// The summary's columns over `run` (the ids, the summary's numbers and names, each run's
/// block and member), written a block of runs at a time as the second pass goes by.
struct SummaryColumns {
    id: ColumnOut,
    numbers: Vec<(&'static str, ColumnOut)>,
    names: Vec<(&'static str, ColumnOut)>,
    block: ColumnOut,
    member: ColumnOut,
    first: usize,
    filled: usize,
}

impl SummaryColumns {
    fn push(&mut self, r: &StoredRun, (block, member): (usize, usize)) -> Result<()> {
        if let Buffer::Text(v) = &mut self.id.values {
            v.push(text(&r.id));
        }
        for (name, c) in self.numbers.iter_mut().chain(self.names.iter_mut()) {
            c.values.push(r.attr(name));
        }
        for (c, v) in [(&mut self.block, block), (&mut self.member, member)] {
            if let Buffer::I64(values) = &mut c.values {
                values.push(v as i64);
            }
        }
        self.filled += 1;
        if self.filled == SUMMARY_BLOCK_RUNS {
            self.flush()?;
        }
        Ok(())
    }

    fn flush(&mut self) -> Result<()> {
        if self.filled == 0 {
            return Ok(());
        }
        let columns = [&mut self.id, &mut self.block, &mut self.member]
            .into_iter()
            .chain(self.numbers.iter_mut().map(|(_, c)| c))
            .chain(self.names.iter_mut().map(|(_, c)| c));
        for c in columns {
            c.values.write(&c.ds, self.first)?;
        }
        self.first += self.filled;
        self.filled = 0;
        Ok(())
    }
}

/// The per-run summary over the `run` dimension at the root (its datasets, filled run by
/// run by [`SummaryColumns`]), and the stacked series' datasets (by [`Stacked`]).
fn write_summary(f: &Group, sum: &Summary) -> Result<(SummaryColumns, Stacked, AttrColumns)> {
    let n = sum.runs;
    let run = index_scale(f, RUN, n, "run index")?;
    let ds = f.new_dataset::<VarLenUnicode>().shape(n).create(ID)?;
    dimscale::attach(&ds, &run, 0)?;
    describe(&ds, "", "run id; its data: blocks/<block>, its member")?;
    let id = ColumnOut::new(ds, ColumnType::Text);
    // A geometry key none of the runs' shapes takes (a radius in a sweep of trenches) is
    // no column; with no runs at all, every column is there, empty.
    let present = |p: bool| n == 0 || p;
    // Parameters that vary, and the outcome, are the stacked series' coordinates.
    let (parameters, parameter_names) = crate::experiment::registry::summary_columns();
    let mut varying = Vec::new();
    let mut numbers = Vec::new();
    for c in sum.numbers.iter().filter(|c| present(c.present)) {
        if parameters.contains(&c.name) && c.varies {
            varying.push(c.name);
        }
        let ds = f.new_dataset::<f64>().shape(n).create(c.name)?;
        dimscale::attach(&ds, &run, 0)?;
        numbers.push((c.name, ColumnOut::new(ds, ColumnType::F64)));
    }
    let mut names = Vec::new();
    for c in sum.names.iter().filter(|c| present(c.present)) {
        if c.name == OUTCOME || (parameter_names.contains(&c.name) && c.varies) {
            varying.push(c.name);
        }
        let ds = f.new_dataset::<VarLenUnicode>().shape(n).create(c.name)?;
        dimscale::attach(&ds, &run, 0)?;
        names.push((c.name, ColumnOut::new(ds, ColumnType::Text)));
    }
    let mut places = Vec::with_capacity(2);
    for (name, long) in [
        (BLOCK, "the run's block: the group blocks/<block>"),
        (MEMBER, "the run's member in its block"),
    ] {
        let ds = f.new_dataset::<i64>().shape(n).create(name)?;
        dimscale::attach(&ds, &run, 0)?;
        describe(&ds, "1", long)?;
        places.push(ColumnOut::new(ds, ColumnType::I64));
    }
    let member = places.pop().expect("two columns");
    let block = places.pop().expect("two columns");
    let columns = SummaryColumns {
        id,
        numbers,
        names,
        block,
        member,
        first: 0,
        filled: 0,
    };
    let attributes = AttrColumns::create(f, sum, &run)?;
    let stacked = write_stacked(f, sum, &run, &varying)?;
    Ok((columns, stacked, attributes))
}

/// Every run's series over (run, time) at the root, `time` the union of the runs'
/// output times (NaN where a run has none: it ended first, or its outputs differ), and
/// their last values as summary columns (filled run by run by [`Stacked`]). Each stacked
/// series names the summary columns that vary (and the outcome) as its coordinates, so
/// that xarray puts them on `run`.
fn write_stacked(
    f: &Group,
    sum: &Summary,
    run: &hdf5::Dataset,
    varying: &[&str],
) -> Result<Stacked> {
    let times = sum.union_of_times();
    let time = f
        .new_dataset_builder()
        .with_data(ArrayView1::from(&times[..]))
        .create(TIME)?;
    dimscale::set_scale(&time, TIME)?;
    describe(&time, "day", "output times of any run")?;
    let coordinates = varying.join(" ");
    let mut datasets = Vec::with_capacity(SERIES.len());
    for (name, units, long) in SERIES {
        let ds = f
            .new_dataset::<f64>()
            .shape((sum.runs, times.len()))
            .create(*name)?;
        dimscale::attach(&ds, run, 0)?;
        dimscale::attach(&ds, &time, 1)?;
        describe(&ds, units, long)?;
        if !coordinates.is_empty() {
            put_attr(&ds, "coordinates", &Attr::Text(coordinates.clone()))?;
        }
        datasets.push(ds);
    }
    let mut finals = Vec::with_capacity(FINAL_OF.len());
    for (name, k) in FINAL_OF.iter().zip(final_series()) {
        let ds = f
            .new_dataset::<f64>()
            .shape(sum.runs)
            .create(format!("{name}{FINAL}").as_str())?;
        dimscale::attach(&ds, run, 0)?;
        let (_, units, long) = SERIES[k];
        describe(&ds, units, &format!("{long}, at the run's last output"))?;
        finals.push((k, ds, Vec::new()));
    }
    Ok(Stacked::new(datasets, times, finals))
}

/// The stacked series and their final values, written a block of runs at a time as the
/// runs go by.
struct Stacked {
    datasets: Vec<hdf5::Dataset>,
    times: Vec<f64>,
    /// Per final value, its series' index, its column and the block's values.
    finals: Vec<(usize, hdf5::Dataset, Vec<f64>)>,
    /// Per series, the rows of the block not yet written.
    block: Vec<Array2<f64>>,
    /// The first run of the block, and how many rows of it are filled.
    first: usize,
    filled: usize,
}

/// Bytes of stacked rows held before they are written.
const STACKED_BLOCK_BYTES: usize = 8 << 20;

impl Stacked {
    fn new(
        datasets: Vec<hdf5::Dataset>,
        times: Vec<f64>,
        finals: Vec<(usize, hdf5::Dataset, Vec<f64>)>,
    ) -> Self {
        let rows = (STACKED_BLOCK_BYTES / (8 * times.len().max(1) * SERIES.len())).max(1);
        Stacked {
            block: vec![Array2::from_elem((rows, times.len()), f64::NAN); datasets.len()],
            datasets,
            times,
            finals,
            first: 0,
            filled: 0,
        }
    }

    fn push(&mut self, r: &StoredRun) -> Result<()> {
        // Where the run's outputs fall among all output times.
        let columns: Vec<usize> = r
            .time
            .iter()
            .map(|t| self.times.partition_point(|u| u < t))
            .collect();
        for (a, series) in self.block.iter_mut().zip(&r.series) {
            let mut row = a.row_mut(self.filled);
            row.fill(f64::NAN);
            for (&j, v) in columns.iter().zip(series) {
                row[j] = *v;
            }
        }
        for (k, _, values) in &mut self.finals {
            values.push(r.series[*k].last().copied().unwrap_or(f64::NAN));
        }
        self.filled += 1;
        if self.filled == self.block[0].nrows() {
            self.flush()?;
        }
        Ok(())
    }

    fn flush(&mut self) -> Result<()> {
        if self.filled == 0 {
            return Ok(());
        }
        let (a, b) = (self.first, self.first + self.filled);
        for (ds, block) in self.datasets.iter().zip(&self.block) {
            ds.write_slice(
                block.slice(ndarray::s![..self.filled, ..]),
                ndarray::s![a..b, ..],
            )?;
        }
        for (_, ds, values) in &mut self.finals {
            ds.write_slice(ArrayView1::from(&values[..]), ndarray::s![a..b])?;
            values.clear();
        }
        self.first = b;
        self.filled = 0;
        Ok(())
    }
}

/// The prefix of the temporary names of `path`: `NAME.tmp-`, then a process id.
fn temporary_prefix(path: &Path) -> std::ffi::OsString {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".tmp-");
    name
}

fn temporary(path: &Path) -> PathBuf {
    let mut name = temporary_prefix(path);
    name.push(std::process::id().to_string());
    path.with_file_name(name)
}

/// A temporary file of `path` that a killed process left behind, and was removed.
#[derive(Clone, Debug, PartialEq)]
pub struct StaleTemporary {
    pub path: PathBuf,
    pub pid: u32,
    pub bytes: u64,
}

/// Remove the temporaries of `path` (`NAME.tmp-PID` beside it, as [`replace_whole`]
/// names them) whose process is no longer running on this machine: what a kill while
/// the file was written leaves. A temporary of a running process (another write of the
/// same file, or this one) is kept, and so is every other file. Where whether a process
/// runs cannot be told (no `/proc`), nothing is removed. Returns what was removed.
pub fn remove_stale_temporaries(path: &Path) -> Vec<StaleTemporary> {
    let mut removed = Vec::new();
    if !Path::new("/proc/self").exists() {
        return removed;
    }
    let prefix = temporary_prefix(path);
    let prefix = prefix.to_string_lossy();
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let Ok(entries) = std::fs::read_dir(dir) else {
        return removed;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name
            .to_str()
            .and_then(|n| n.strip_prefix(prefix.as_ref()))
            .filter(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()))
            .and_then(|p| p.parse::<u32>().ok())
        else {
            continue;
        };
        let running = pid == std::process::id() || Path::new(&format!("/proc/{pid}")).exists();
        let Ok(meta) = entry.metadata() else {
            continue;
        };
        if running || !meta.is_file() {
            continue;
        }
        let stale = path.with_file_name(&name);
        if std::fs::remove_file(&stale).is_ok() {
            removed.push(StaleTemporary {
                path: stale,
                pid,
                bytes: meta.len(),
            });
        }
    }
    removed.sort_by(|a, b| a.path.cmp(&b.path));
    removed
}

/// Move a finished file into place in one rename; `durable` flushes it to disk first
/// (and the directory after), so that it survives a power cut, not only a killed process.
fn commit(tmp: &Path, path: &Path, durable: bool) -> std::io::Result<()> {
    if durable {
        std::fs::File::open(tmp)?.sync_all()?;
    }
    std::fs::rename(tmp, path)?;
    if !durable {
        return Ok(());
    }
    if let Some(dir) = path.parent() {
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        std::fs::File::open(dir)?.sync_all()?;
    }
    Ok(())
}

pub(super) fn io(e: std::io::Error) -> hdf5::Error {
    hdf5::Error::from(e.to_string())
}

/// Write one finished run to `dir/<id>.h5`, atomically, as sweeps did before the journal
/// (`OUT.h5.parts/`, layout 3): a sweep still resumes from such parts, and this writes
/// them for the tests that it does.
pub fn write_part(dir: &Path, run: &StoredRun) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).map_err(io)?;
    let path = dir.join(format!("{}.h5", run.id));
    let tmp = temporary(&path);
    {
        let f = File::create(&tmp)?;
        put_attr(&f, "tool", &Attr::Text(TOOL.into()))?;
        put_attr(&f, "layout_version", &Attr::Int(LAYOUT_RUN_GROUPS))?;
        write_run(&f.create_group(RUNS)?, run)?;
        f.close()?;
    }
    commit(&tmp, &path, false).map_err(io)?;
    Ok(path)
}

/// Write a whole result file atomically: a new file under a temporary name, then a
/// rename over `path`, so readers only ever see a complete file.
pub fn write_file(path: &Path, info: &FileInfo, runs: &[StoredRun]) -> Result<()> {
    write_runs(path, info, runs.len(), &mut |i, _, f| f(&runs[i]))
}

/// What a pass of [`write_runs`] over the runs reads of each.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pass {
    /// The first pass, for the summary: a run's attributes, output times, grid `s`,
    /// series and a tracked front's events. Its `fields` (and its front's `component`)
    /// are not looked at, so a source may leave them empty rather than read them.
    Summary,
    /// The second pass: the whole run.
    Whole,
}

/// Hands run `i` of a file being written to the function given, as much of it as the
/// pass needs.
pub type Visit<'a> =
    dyn FnMut(usize, Pass, &mut dyn FnMut(&StoredRun) -> Result<()>) -> Result<()> + 'a;

/// [`write_file`] for runs that are not all in memory: `visit(i, pass, f)` calls `f`
/// with the `i`-th of `n` runs, and is asked for each run twice (the summary, then the
/// runs: [`Pass`]), so that only one run need be in memory at a time and its bulk data
/// need be read only once.
pub fn write_runs(path: &Path, info: &FileInfo, n: usize, visit: &mut Visit) -> Result<()> {
    replace_whole(path, |tmp| {
        let f = File::create(tmp)?;
        put_attr(&f, "tool", &Attr::Text(TOOL.into()))?;
        put_attr(&f, "layout_version", &Attr::Int(LAYOUT_VERSION))?;
        put_attr(&f, "tool_version", &Attr::Text(info.tool_version.clone()))?;
        put_attr(
            &f,
            "git_commit",
            &Attr::Text(env!("TISSUEGROWTH_GIT_COMMIT").into()),
        )?;
        put_attr(&f, "created", &Attr::Text(info.created.clone()))?;
        put_attr(&f, "name", &Attr::Text(info.name.clone()))?;
        put_attr(&f, "manifest", &Attr::Text(info.manifest.clone()))?;
        put_attr(&f, "manifest_file", &Attr::Text(info.manifest_file.clone()))?;
        put_attr(&f, "run_count", &Attr::Int(n as i64))?;
        let axes: Vec<String> = info.axes.iter().map(|(k, n)| format!("{k}={n}")).collect();
        put_attr(&f, "axes", &Attr::Text(axes.join(" ")))?;
        if let Some(shard) = &info.shard {
            put_attr(&f, "shard", &Attr::Text(shard.clone()))?;
        }
        let mut sum = Summary::new();
        for i in 0..n {
            visit(i, Pass::Summary, &mut |r| {
                sum.push(r);
                Ok(())
            })?;
        }
        if sum.runs != n {
            return Err(hdf5::Error::from(format!(
                "{} runs given for {n}",
                sum.runs
            )));
        }
        let (mut summary, mut stacked, mut columns) = write_summary(&f, &sum)?;
        let mut blocks = BlockWriter::create(&f, sum.blocks)?;
        for i in 0..n {
            visit(i, Pass::Whole, &mut |r| {
                let place = blocks.push(r)?;
                summary.push(r, place)?;
                columns.push(r)?;
                stacked.push(r)
            })?;
        }
        if blocks.next != n {
            return Err(hdf5::Error::from("fewer runs than the first pass saw"));
        }
        blocks.flush()?;
        summary.flush()?;
        stacked.flush()?;
        columns.flush()?;
        drop((summary, stacked, columns, blocks));
        f.close()
    })
}

/// Replace `path` whole: `fill` writes the new file under a temporary name, which is
/// then flushed and renamed over `path`, or removed if `fill` fails.
pub(super) fn replace_whole(path: &Path, fill: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let tmp = temporary(path);
    match fill(&tmp) {
        Ok(()) => commit(&tmp, path, true).map_err(io),
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(e)
        }
    }
}

/// UTC time now as `YYYY-MM-DDTHH:MM:SSZ`.
pub fn now_utc() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0) as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

/// The type of a per-run attribute's column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum ColumnType {
    F64,
    I64,
    Text,
}

/// Values of a column not yet written.
enum Buffer {
    F64(Vec<f64>),
    I64(Vec<i64>),
    Text(Vec<VarLenUnicode>),
}

impl Buffer {
    fn new(t: ColumnType) -> Self {
        match t {
            ColumnType::F64 => Buffer::F64(Vec::new()),
            ColumnType::I64 => Buffer::I64(Vec::new()),
            ColumnType::Text => Buffer::Text(Vec::new()),
        }
    }

    /// Append a run's value, `a` where it is of this column's kind, else the column's
    /// filler (NaN, 0, empty).
    fn push(&mut self, a: Option<&Attr>) {
        match self {
            Buffer::F64(v) => v.push(a.and_then(Attr::as_f64).unwrap_or(f64::NAN)),
            Buffer::I64(v) => v.push(match a {
                Some(Attr::Int(i)) => *i,
                _ => 0,
            }),
            Buffer::Text(v) => v.push(text(a.and_then(Attr::as_text).unwrap_or(""))),
        }
    }

    fn write(&mut self, ds: &hdf5::Dataset, first: usize) -> Result<()> {
        let n = match self {
            Buffer::F64(v) => v.len(),
            Buffer::I64(v) => v.len(),
            Buffer::Text(v) => v.len(),
        };
        let at = ndarray::s![first..first + n];
        match self {
            Buffer::F64(v) => ds.write_slice(ArrayView1::from(&v[..]), at)?,
            Buffer::I64(v) => ds.write_slice(ArrayView1::from(&v[..]), at)?,
            Buffer::Text(v) => ds.write_slice(ArrayView1::from(&v[..]), at)?,
        }
        match self {
            Buffer::F64(v) => v.clear(),
            Buffer::I64(v) => v.clear(),
            Buffer::Text(v) => v.clear(),
        }
        Ok(())
    }
}

/// One per-run attribute's columns: its own (`None` where it is one of the summary's,
/// written with it) and the one of values of another kind, if some run has such.
struct AttrColumn {
    name: String,
    /// The type of its own column (of the summary's, where it is one).
    own_type: ColumnType,
    own: Option<(hdf5::Dataset, Buffer)>,
    other: Option<(hdf5::Dataset, Buffer)>,
}

/// Every per-run attribute as columns over `run` at the root, with each run's kind of
/// each attribute over (run, attribute), written a block of runs at a time.
struct AttrColumns {
    columns: Vec<AttrColumn>,
    kind: hdf5::Dataset,
    kinds: Vec<i8>,
    first: usize,
    filled: usize,
}

/// Runs whose attribute values are held before they are written.
const ATTR_BLOCK_RUNS: usize = 4096;

/// Root names that are not attribute columns.
fn reserved(name: &str) -> bool {
    [
        RUN,
        TIME,
        BLOCK,
        MEMBER,
        ATTRIBUTE,
        ATTRIBUTE_NAME,
        ATTRIBUTE_KIND,
        BLOCKS,
        RUNS,
        FIT,
    ]
    .contains(&name)
        || SERIES.iter().any(|(n, _, _)| *n == name)
        || FINAL_OF.iter().any(|n| format!("{n}{FINAL}") == name)
}

impl AttrColumns {
    fn create(f: &Group, sum: &Summary, run: &hdf5::Dataset) -> Result<Self> {
        let n = sum.runs;
        let (numbers, names) = summary_columns();
        let mut columns = Vec::with_capacity(sum.attributes.len());
        for (name, k) in &sum.attributes {
            if reserved(name) {
                return Err(hdf5::Error::from(format!(
                    "a run's attribute `{name}` has the name of another column at the root"
                )));
            }
            let summary =
                numbers.contains(&name.as_str()) || names.contains(&name.as_str()) || name == ID;
            let own = if numbers.contains(&name.as_str()) {
                ColumnType::F64
            } else if summary {
                ColumnType::Text
            } else if k.number {
                ColumnType::F64
            } else if k.integer {
                ColumnType::I64
            } else {
                ColumnType::Text
            };
            let other = match own {
                ColumnType::Text => (k.number || k.integer).then_some(ColumnType::F64),
                _ => k.text.then_some(ColumnType::Text),
            };
            let column = |name: &str, t: ColumnType, long: String| -> Result<_> {
                let b = f.new_dataset_builder();
                let ds = match t {
                    ColumnType::F64 => b.empty::<f64>().shape(n).create(name)?,
                    ColumnType::I64 => b.empty::<i64>().shape(n).create(name)?,
                    ColumnType::Text => b.empty::<VarLenUnicode>().shape(n).create(name)?,
                };
                dimscale::attach(&ds, run, 0)?;
                put_attr(&ds, "long_name", &Attr::Text(long))?;
                Ok((ds, Buffer::new(t)))
            };
            let own_type = own;
            let own = if summary {
                None
            } else {
                Some(column(name, own, format!("the run's attribute {name}"))?)
            };
            let other = match other {
                Some(t @ ColumnType::F64) => Some(column(
                    &format!("{name}{NUMBER_SUFFIX}"),
                    t,
                    format!("the run's attribute {name} where it is a number"),
                )?),
                Some(t) => Some(column(
                    &format!("{name}{TEXT_SUFFIX}"),
                    t,
                    format!("the run's attribute {name} where it is a text"),
                )?),
                None => None,
            };
            columns.push(AttrColumn {
                name: name.clone(),
                own_type,
                own,
                other,
            });
        }
        let scale = index_scale(f, ATTRIBUTE, columns.len(), "index of a per-run attribute")?;
        let names: Vec<VarLenUnicode> = columns.iter().map(|c| text(&c.name)).collect();
        over_one(
            f,
            ATTRIBUTE_NAME,
            &names,
            &scale,
            ("", "name of a per-run attribute: its column over run"),
        )?;
        let kind = f
            .new_dataset::<i8>()
            .shape((n, columns.len()))
            .create(ATTRIBUTE_KIND)?;
        dimscale::attach(&kind, run, 0)?;
        dimscale::attach(&kind, &scale, 1)?;
        describe(
            &kind,
            "1",
            "the run's attribute: 0 absent, 1 number, 2 integer, 3 text",
        )?;
        Ok(AttrColumns {
            kinds: Vec::with_capacity(ATTR_BLOCK_RUNS * columns.len()),
            columns,
            kind,
            first: 0,
            filled: 0,
        })
    }

    fn push(&mut self, r: &StoredRun) -> Result<()> {
        let attrs: std::collections::HashMap<&str, &Attr> =
            r.attrs.iter().map(|(k, v)| (k.as_str(), v)).collect();
        for c in &mut self.columns {
            let a = attrs.get(c.name.as_str()).copied();
            if c.name == ID && a.is_some_and(|a| a.as_text() != Some(r.id.as_str())) {
                return Err(hdf5::Error::from(format!(
                    "run {}: its attribute id is not its id",
                    r.id
                )));
            }
            self.kinds.push(match a {
                None => KIND_ABSENT,
                Some(Attr::Num(_)) => KIND_NUMBER,
                Some(Attr::Int(_)) => KIND_INTEGER,
                Some(Attr::Text(_)) => KIND_TEXT,
            });
            // Each value once: in the column of its kind.
            let own_is_text = c.own_type == ColumnType::Text;
            let in_own = match a {
                Some(Attr::Text(_)) => own_is_text,
                Some(_) => !own_is_text,
                None => true,
            };
            if let Some((_, b)) = &mut c.own {
                b.push(a.filter(|_| in_own));
            }
            if let Some((_, b)) = &mut c.other {
                b.push(a.filter(|_| !in_own));
            }
        }
        self.filled += 1;
        if self.filled == ATTR_BLOCK_RUNS {
            self.flush()?;
        }
        Ok(())
    }

    fn flush(&mut self) -> Result<()> {
        if self.filled == 0 {
            return Ok(());
        }
        for c in &mut self.columns {
            for (ds, b) in c.own.iter_mut().chain(c.other.iter_mut()) {
                b.write(ds, self.first)?;
            }
        }
        let a = Array2::from_shape_vec(
            (self.filled, self.columns.len()),
            std::mem::take(&mut self.kinds),
        )
        .map_err(|e| hdf5::Error::from(e.to_string()))?;
        if !self.columns.is_empty() {
            self.kind
                .write_slice(&a, ndarray::s![self.first..self.first + self.filled, ..])?;
        }
        self.first += self.filled;
        self.filled = 0;
        Ok(())
    }
}

/// One block's datasets, filled member by member.
struct BlockOut {
    id: hdf5::Dataset,
    /// The ids of the members from `ids_first` on, not yet written: written a few
    /// thousand at a time, since each write of texts costs HDF5 a conversion buffer of
    /// its own (2 MB allocated and cleared), which per run was most of the writing.
    ids: Vec<VarLenUnicode>,
    ids_first: usize,
    outputs: hdf5::Dataset,
    time: hdf5::Dataset,
    fields: Vec<hdf5::Dataset>,
    series: Vec<hdf5::Dataset>,
    component: Option<hdf5::Dataset>,
    /// `event_member`, the numbers over `event`, `event_kind`.
    events: Option<(hdf5::Dataset, Vec<hdf5::Dataset>, hdf5::Dataset)>,
    /// Its members (the first pass's count).
    members: usize,
    nt: usize,
    ns: usize,
    next_event: usize,
}

impl BlockOut {
    fn flush_ids(&mut self) -> Result<()> {
        if self.ids.is_empty() {
            return Ok(());
        }
        let (a, b) = (self.ids_first, self.ids_first + self.ids.len());
        self.id
            .write_slice(ArrayView1::from(&self.ids[..]), ndarray::s![a..b])?;
        self.ids_first = b;
        self.ids.clear();
        Ok(())
    }
}

/// Every block of a file, each run written as the next member of its block, in the
/// order of the first pass.
struct BlockWriter {
    blocks: Vec<BlockOut>,
    by_key: std::collections::HashMap<BlockKey, usize>,
    /// Per block, the members written.
    members: Vec<usize>,
    /// Runs written.
    next: usize,
}

/// The interface parameter `s` of a run or a block, a dimension scale.
fn s_scale(g: &Group, s: &[f64]) -> Result<hdf5::Dataset> {
    let d = g
        .new_dataset_builder()
        .with_data(ArrayView1::from(s))
        .create(S)?;
    dimscale::set_scale(&d, S)?;
    describe(
        &d,
        "mm or rad",
        "interface parameter: x (trench) or theta (pore)",
    )?;
    Ok(d)
}

/// A dimension of `n` entries (its coordinate the index) in `g`.
pub(super) fn index_scale(g: &Group, name: &str, n: usize, long: &str) -> Result<hdf5::Dataset> {
    let index: Vec<i64> = (0..n as i64).collect();
    let ds = g
        .new_dataset_builder()
        .with_data(ArrayView1::from(&index[..]))
        .create(name)?;
    dimscale::set_scale(&ds, name)?;
    describe(&ds, "1", long)?;
    Ok(ds)
}

impl BlockWriter {
    fn create(f: &Group, blocks: Blocks) -> Result<Self> {
        let parent = f.create_group(BLOCKS)?;
        let mut out = Vec::with_capacity(blocks.plans.len());
        for (k, b) in blocks.plans.iter().enumerate() {
            let g = parent.create_group(&k.to_string())?;
            let (m, nt, ns) = (b.members, b.outputs, b.s.len());
            let member = index_scale(&g, MEMBER, m, "member of the block")?;
            let output = index_scale(&g, OUTPUT, nt, "index of the output")?;
            let s = s_scale(&g, &b.s)?;
            let over = |ds: &hdf5::Dataset, dims: &[&hdf5::Dataset]| -> Result<()> {
                for (i, d) in dims.iter().enumerate() {
                    dimscale::attach(ds, d, i as u32)?;
                }
                Ok(())
            };
            let id = g.new_dataset::<VarLenUnicode>().shape(m).create(ID)?;
            over(&id, &[&member])?;
            describe(&id, "", "run id")?;
            let outputs = g.new_dataset::<i64>().shape(m).create(OUTPUTS)?;
            over(&outputs, &[&member])?;
            describe(
                &outputs,
                "1",
                "the run's number of outputs (the rest is NaN)",
            )?;
            let time = g.new_dataset::<f64>().shape((m, nt)).create(OUTPUT_TIME)?;
            over(&time, &[&member, &output])?;
            describe(&time, "day", "output time")?;
            let mut fields = Vec::with_capacity(FIELDS.len());
            for (name, units, long) in FIELDS {
                let ds = g.new_dataset::<f64>().shape((m, nt, ns)).create(*name)?;
                over(&ds, &[&member, &output, &s])?;
                describe(&ds, units, long)?;
                fields.push(ds);
            }
            let mut series = Vec::with_capacity(SERIES.len());
            for (name, units, long) in SERIES {
                let ds = g.new_dataset::<f64>().shape((m, nt)).create(*name)?;
                over(&ds, &[&member, &output])?;
                describe(&ds, units, long)?;
                series.push(ds);
            }
            let (component, events) = if b.front {
                let (name, units, long) = COMPONENT;
                let c = g.new_dataset::<i32>().shape((m, nt, ns)).create(name)?;
                over(&c, &[&member, &output, &s])?;
                describe(&c, units, long)?;
                let event = index_scale(
                    &g,
                    EVENT,
                    b.events,
                    "index of the change of the front's topology",
                )?;
                let em = g
                    .new_dataset::<i64>()
                    .shape(b.events)
                    .create(EVENT_MEMBER)?;
                over(&em, &[&event])?;
                describe(&em, "1", "the member whose front changed")?;
                let mut numbers = Vec::with_capacity(EVENT_NUMBERS.len());
                for (name, units, long) in EVENT_NUMBERS {
                    let ds = g.new_dataset::<f64>().shape(b.events).create(*name)?;
                    over(&ds, &[&event])?;
                    describe(&ds, units, long)?;
                    numbers.push(ds);
                }
                let (name, units, long) = EVENT_KIND;
                let kind = g
                    .new_dataset::<VarLenUnicode>()
                    .shape(b.events)
                    .create(name)?;
                over(&kind, &[&event])?;
                describe(&kind, units, long)?;
                (Some(c), Some((em, numbers, kind)))
            } else {
                (None, None)
            };
            out.push(BlockOut {
                id,
                ids: Vec::new(),
                ids_first: 0,
                outputs,
                time,
                fields,
                series,
                component,
                events,
                members: m,
                nt,
                ns,
                next_event: 0,
            });
        }
        Ok(BlockWriter {
            members: vec![0; out.len()],
            blocks: out,
            by_key: blocks.by_key,
            next: 0,
        })
    }

    /// Write the ids not yet written.
    fn flush(&mut self) -> Result<()> {
        self.blocks.iter_mut().try_for_each(BlockOut::flush_ids)
    }

    /// Write the next run (in the order of the first pass) as the next member of its
    /// block; its block and member.
    fn push(&mut self, r: &StoredRun) -> Result<(usize, usize)> {
        let not_seen =
            || hdf5::Error::from(format!("run {}: not the run the first pass saw", r.id));
        let k = *self.by_key.get(&block_key(r)).ok_or_else(not_seen)?;
        let m = self.members[k];
        let b = &mut self.blocks[k];
        let (nt, ns, rt) = (b.nt, b.ns, r.time.len());
        if m >= b.members || r.s.len() != ns || rt > nt {
            return Err(not_seen());
        }
        self.members[k] += 1;
        self.next += 1;
        let one = ndarray::s![m..m + 1];
        b.ids.push(text(&r.id));
        if b.ids.len() == SUMMARY_BLOCK_RUNS {
            b.flush_ids()?;
        }
        b.outputs
            .write_slice(ArrayView1::from(&[rt as i64][..]), one)?;
        let padded = |v: &[f64]| {
            let mut row = vec![f64::NAN; nt];
            row[..v.len()].copy_from_slice(v);
            row
        };
        let row = ndarray::s![m, ..];
        b.time
            .write_slice(ArrayView1::from(&padded(&r.time)[..]), row)?;
        for (ds, v) in b.series.iter().zip(&r.series) {
            ds.write_slice(ArrayView1::from(&padded(v)[..]), row)?;
        }
        if nt * ns == 0 {
            return Ok((k, m));
        }
        let slab = ndarray::s![m, .., ..];
        let grid = |v: Vec<f64>| {
            Array2::from_shape_vec((nt, ns), v).map_err(|e| hdf5::Error::from(e.to_string()))
        };
        for (ds, v) in b.fields.iter().zip(&r.fields) {
            let mut all = v.clone();
            all.resize(nt * ns, f64::NAN);
            ds.write_slice(&grid(all)?, slab)?;
        }
        if let (Some(ds), Some(front)) = (&b.component, &r.front) {
            let mut all = front.component.clone();
            all.resize(nt * ns, -1);
            let a = Array2::from_shape_vec((nt, ns), all)
                .map_err(|e| hdf5::Error::from(e.to_string()))?;
            ds.write_slice(&a, slab)?;
        }
        if let (Some((em, numbers, kind)), Some(front)) = (&b.events, &r.front) {
            let ev = &front.events;
            if !ev.is_empty() {
                let at = ndarray::s![b.next_event..b.next_event + ev.len()];
                em.write_slice(ArrayView1::from(&vec![m as i64; ev.len()][..]), at)?;
                let columns: [Vec<f64>; 5] = [
                    ev.iter().map(|e| e.time).collect(),
                    ev.iter().map(|e| e.x).collect(),
                    ev.iter().map(|e| e.y).collect(),
                    ev.iter().map(|e| e.cells).collect(),
                    ev.iter().map(|e| e.area).collect(),
                ];
                for (ds, v) in numbers.iter().zip(&columns) {
                    ds.write_slice(ArrayView1::from(&v[..]), at)?;
                }
                let kinds: Vec<VarLenUnicode> = ev.iter().map(|e| text(e.kind.name())).collect();
                kind.write_slice(ArrayView1::from(&kinds[..]), at)?;
                b.next_event += ev.len();
            }
        }
        Ok((k, m))
    }
}
