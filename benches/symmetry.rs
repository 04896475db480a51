//! Whole runs solved whole and on one sector (`numerics.symmetry: true`): the paper's
//! symmetric scenes at the paper's grids. `cargo bench --bench symmetry`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use tissuegrowth::experiment::parse_manifest;
use tissuegrowth::simulation::run;

const SCENES: &[(&str, &str)] = &[
    (
        "cosine-k3-D0.0075-384",
        "geometry: {shape: cosine, mean: 2, amplitude: 0.5, wavenumber: 3}\nphysics: {diffusivity: 0.0075}\nnumerics: {scheme: kt, cells: 384, symmetry: S}\ntime: {end: 25, output_interval: 8.33}\n",
    ),
    (
        "square-D0.005-512",
        "geometry: {shape: square, perimeter: 9}\nphysics: {diffusivity: 0.005}\nnumerics: {scheme: kt, cells: 512, symmetry: S}\ntime: {end: 13, output_interval: 2.6}\n",
    ),
    (
        "circle-A0.1-D0.01-512",
        "geometry: {shape: circle, radius: 1}\nphysics: {diffusivity: 0.01, depletion_rate: 0.1}\nnumerics: {scheme: kt, cells: 512, symmetry: S}\ntime: {end: 20, output_interval: 5}\n",
    ),
];

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("symmetry");
    g.sample_size(10);
    for (name, text) in SCENES {
        for flag in ["false", "true"] {
            let m = parse_manifest(&text.replace("S", flag), "bench.yaml")
                .expect("the bench scenes are valid");
            let spec = m.runs[0].spec.clone();
            let label = if flag == "true" { "sector" } else { "whole" };
            g.bench_function(format!("{name}/{label}"), |b| {
                b.iter(|| black_box(run(&spec)))
            });
        }
    }
    g.finish();
}

criterion_group!(symmetry, benches);
criterion_main!(symmetry);
