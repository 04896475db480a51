//! The sweep's journal from the library's side: a sweep resumed from a journal, or from
//! the part files of the versions before it, writes the runs an uninterrupted sweep does,
//! bit for bit, and computes nothing stored again.

use std::path::{Path, PathBuf};
use tissuegrowth::experiment::parse_manifest;
use tissuegrowth::runner::{parts_dir, sweep, Options};
use tissuegrowth::simulation::run;
use tissuegrowth::store::journal::{self, journal_path};
use tissuegrowth::store::{read_file, write_part, StoredRun};

const SIX: &str = "\
name: six
geometry: {shape: cosine, mean: 2, amplitude: 0.5, wavenumber: 3}
physics:
  diffusivity: {start: 1e-3, stop: 1e-2, count: 3}
  depletion_rate: {start: 0, stop: 0.1, count: 2}
numerics: {scheme: kt, cells: 32}
time: {end: 2, output_interval: 0.5}
";

struct Dir(PathBuf);

impl Drop for Dir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn dir(name: &str) -> Dir {
    let d = std::env::temp_dir().join(format!("tg-journal-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    Dir(d)
}

fn options(out: &Path) -> Options {
    Options {
        out: out.to_path_buf(),
        jobs: 2,
        force: false,
        quiet: true,
        cancel: Default::default(),
        shard: None,
        existing: Default::default(),
    }
}

/// A run's data and attributes, the wall time aside (it is measured anew each time).
fn comparable(mut r: StoredRun) -> StoredRun {
    r.attrs.retain(|(k, _)| k != "wall_seconds");
    // A file gives attributes in its own (name) order.
    r.attrs.sort_by(|a, b| a.0.cmp(&b.0));
    r
}

fn runs_of(path: &Path) -> Vec<StoredRun> {
    let (_, runs) = read_file(path).expect("reads");
    runs.into_iter().map(comparable).collect()
}

/// Bits of every number, so that NaN payloads and signed zeros count.
fn bits(runs: &[StoredRun]) -> Vec<u8> {
    let mut out = Vec::new();
    for r in runs {
        journal::encode(r, &mut out);
    }
    out
}

#[test]
fn a_sweep_resumes_from_its_journal_and_from_old_parts_bit_for_bit() {
    let d = dir("resume");
    let m = parse_manifest(SIX, "six.yaml").expect("valid");
    let whole = d.0.join("whole.h5");
    sweep(&m, &options(&whole)).expect("sweep");
    assert!(!journal_path(&whole).exists());

    // Two runs in a journal (as a killed sweep leaves them), one as an old part.
    let out = d.0.join("out.h5");
    let stored: Vec<StoredRun> = m.runs[..3]
        .iter()
        .map(|p| StoredRun::new(p, &run(&p.spec)))
        .collect();
    let mut w = journal::Writer::open(&journal_path(&out), 0).expect("journal");
    w.append(&stored[0]).expect("appends");
    w.append(&stored[1]).expect("appends");
    drop(w);
    write_part(&parts_dir(&out), &stored[2]).expect("part");
    let rep = sweep(&m, &options(&out)).expect("resumed");
    assert_eq!((rep.reused, rep.computed), (3, 3));
    assert!(!journal_path(&out).exists() && !parts_dir(&out).exists());
    assert!(bits(&runs_of(&out)) == bits(&runs_of(&whole)));
    // The stored runs are those of the journal and the part, not computed again.
    let back = runs_of(&out);
    for s in &stored {
        let b = back.iter().find(|r| r.id == s.id).expect("there");
        assert_eq!(b.attr("wall_seconds"), None);
        assert!(
            bits(std::slice::from_ref(b)) == bits(&[comparable(s.clone())]),
            "{}",
            s.id
        );
    }
    let (_, full) = read_file(&out).expect("reads");
    for s in &stored {
        let b = full.iter().find(|r| r.id == s.id).expect("there");
        assert_eq!(b.attr("wall_seconds"), s.attr("wall_seconds"));
    }
}

#[test]
fn merge_streams_the_shards_into_the_whole_sweeps_file() {
    let d = dir("merge");
    let m = parse_manifest(SIX, "six.yaml").expect("valid");
    let whole = d.0.join("whole.h5");
    sweep(&m, &options(&whole)).expect("sweep");
    let mut shards = Vec::new();
    for i in 1..=2 {
        let path = d.0.join(format!("shard-{i}.h5"));
        let mut o = options(&path);
        o.shard = Some((i, 2));
        sweep(&tissuegrowth::runner::shard(&m, i, 2), &o).expect("shard");
        shards.push(path);
    }
    let merged = d.0.join("merged.h5");
    assert_eq!(
        tissuegrowth::runner::merge(&shards, &merged).expect("merge"),
        6
    );
    assert!(bits(&runs_of(&merged)) == bits(&runs_of(&whole)));
}
