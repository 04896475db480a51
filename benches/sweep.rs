//! Sweep throughput: eight equal runs on one and on two worker threads, and the cost of
//! the HDF5 writing inside a sweep at the default output cadence.
//!
//! `cargo bench --bench sweep` prints the times; `jobs-1 / jobs-2` is the parallel
//! speed-up, and `write` against `jobs-2` the share of a sweep spent writing HDF5.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use tissuegrowth::experiment::parse_manifest;
use tissuegrowth::runner::{sweep, Options};
use tissuegrowth::simulation::run;
use tissuegrowth::store::{write_file, FileInfo, StoredRun};

/// Eight runs of about 0.3 s each: a square pore at intermediate D, as in the paper,
/// with the paper's output cadence (every 2.6 days).
const EQUAL_RUNS: &str = "\
name: bench
geometry: {shape: square, perimeter: 9}
physics:
  diffusivity: {start: 0.004, stop: 0.0047, count: 8}
numerics: {scheme: kt, cells: 1024}
time: {end: 26, output_interval: 2.6}
";

fn benches(c: &mut Criterion) {
    let m = parse_manifest(EQUAL_RUNS, "bench.yaml").expect("the bench manifest is valid");
    let dir = std::env::temp_dir().join(format!("tg-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10);
    g.throughput(Throughput::Elements(m.runs.len() as u64));
    for jobs in [1, 2] {
        let opts = Options {
            out: dir.join(format!("jobs{jobs}.h5")),
            jobs,
            force: true,
            quiet: true,
            cancel: Default::default(),
            shard: None,
            existing: Default::default(),
        };
        g.bench_function(format!("jobs-{jobs}"), |b| {
            b.iter(|| black_box(sweep(&m, &opts).expect("sweep")))
        });
    }
    // The writing alone: every run appended to a journal (flushed once, as a batch of
    // group commit is) and then the whole file, as a sweep does.
    let stored: Vec<StoredRun> = m
        .runs
        .iter()
        .map(|p| StoredRun::new(p, &run(&p.spec)))
        .collect();
    let info = FileInfo {
        name: m.name.clone(),
        manifest: m.text.clone(),
        manifest_file: m.file.clone(),
        axes: vec![],
        created: String::new(),
        shard: None,
        tool_version: String::new(),
    };
    let journal = dir.join("bench.h5.journal");
    g.bench_function("write-journal", |b| {
        b.iter(|| {
            let mut w = tissuegrowth::store::journal::Writer::open(&journal, 0).expect("journal");
            for r in &stored {
                w.append(r).expect("appended");
            }
            w.sync().expect("flushed")
        })
    });
    g.bench_function("write-file", |b| {
        b.iter(|| write_file(&dir.join("write.h5"), &info, &stored).expect("file"))
    });
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(sweeps, benches);
criterion_main!(sweeps);
