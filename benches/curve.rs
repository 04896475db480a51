//! `curve` against `kt` (issue 15, "Speed"). `cargo bench --bench curve`.
//!
//! - `step/square-pore/…`: one time step on the square of perimeter 9 mm at 256 and 1024
//!   points (cells), per point per step (`1 / throughput` is ns/point/step; `kt`'s step is
//!   its three SSP-RK3 stages, `curve`'s the Strang step: two TR-BDF2 diffusions, three
//!   SSP-RK3 motion stages, the remesh check). The step is forced tiny, so the state and
//!   the work stay the same across iterations.
//! - `run/void-outline`: a whole run (`tissuegrowth run` without a file) of a traced void
//!   of 95 points (`VOID_CRS500DAY14IMAGE11PORE1.dat`, µm, scale 0.001) with `curve` at
//!   100 points, D = 0.001, A = 0.1, to 21 days; the target is under 1 s on one
//!   core.
//! - `accuracy/square-1e-4`: whole runs of the square (D = 0.005, 13 days, whole
//!   interface, no symmetry) at the coarsest grid of each method whose interface is
//!   within 1e-4 mm (mean distance) of converged `kt` (Hamilton–Jacobi front, IMEX-SSP2 at
//!   safety 0.1, exact starting cells, 8192 cells); the grids are found when the bench
//!   starts and printed (`kt` with the slope front, the default, keeps a notch at the
//!   corners and may reach no grid of its ladder). The target: `curve` at most
//!   3× the wall time of `kt`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;
use tissuegrowth::experiment::parse_manifest;
use tissuegrowth::geometry::{sample, Grid, PoreShape, Shape};
use tissuegrowth::model::{Physics, Polar};
use tissuegrowth::numerics::curve::Curve;
use tissuegrowth::numerics::kt::Kt;
use tissuegrowth::numerics::kt_hj::KtHj;
use tissuegrowth::numerics::{Integrator, Solver, StepPolicy};
use tissuegrowth::simulation::{run, RunRecord, RunSpec};

fn physics() -> Physics {
    Physics {
        diffusivity: 0.005,
        ..Physics::default()
    }
}

fn steps(c: &mut Criterion) {
    let square = PoreShape::regular_polygon(4, 2.25, 0.0);
    let mut group = c.benchmark_group("step/square-pore");
    for n in [256, 1024] {
        group.throughput(Throughput::Elements(n as u64));
        let points = square.boundary(n).expect("enough points");
        let mut curve = Curve::new(&points, physics()).expect("a front");
        group.bench_function(BenchmarkId::new("curve", n), |b| {
            b.iter(|| black_box(curve.advance(0.8, 1e-9)));
        });
        let grid = Grid::new(n, square.period());
        let init = sample(&square, &grid);
        let policy = StepPolicy::Fixed { dt: 1e-9 };
        for (name, hj) in [("kt-ssp-rk3", false), ("kt-hj-ssp-rk3", true)] {
            let (p, i) = (Polar::WHOLE, Integrator::SspRk3);
            let mut solver: Box<dyn Solver> = if hj {
                Box::new(KtHj::new(p, physics(), grid.clone(), &init, i))
            } else {
                Box::new(Kt::new(p, physics(), grid.clone(), &init, i))
            };
            group.bench_function(BenchmarkId::new(name, n), |b| {
                b.iter(|| black_box(solver.step(0.0, policy, 1.0)));
            });
        }
    }
    group.finish();
}

fn spec_of(text: &str) -> RunSpec {
    parse_manifest(text, "bench.yaml")
        .expect("the bench manifest is valid")
        .runs[0]
        .spec
        .clone()
}

fn void_outline(c: &mut Criterion) {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/experiments/data/scaffold-pores/VOID_CRS500DAY14IMAGE11PORE1.dat"
    );
    let spec = spec_of(&format!(
        "name: run\ngeometry: {{shape: outline, file: {file}, scale: 0.001}}\n\
         physics: {{diffusivity: 0.001, depletion_rate: 0.1}}\n\
         numerics: {{scheme: curve, cells: 100}}\n\
         time: {{end: 21, output_interval: 1}}\n"
    ));
    let r = run(&spec);
    println!(
        "void outline, curve at 100 points: {:?} at {:.3} d, {} steps, N error {:.1e}",
        r.outcome,
        r.outcome_time,
        r.status.steps,
        r.max_cell_error()
    );
    let mut group = c.benchmark_group("run/void-outline");
    group.bench_function("curve-100", |b| b.iter(|| black_box(run(&spec))));
    group.finish();
}

/// The square of perimeter 9 mm, D = 0.005, 13 days, by `numerics`.
fn square(numerics: &str) -> RunSpec {
    spec_of(&format!(
        "name: run\ngeometry: {{shape: square, perimeter: 9}}\n\
         physics: {{diffusivity: 0.005}}\n\
         numerics: {{{numerics}}}\n\
         time: {{end: 13, output_interval: 13}}\n"
    ))
}

/// Mean distance of the reference's points to the polygon of `r`'s last interface.
fn mean_distance(reference: &RunRecord, r: &RunRecord) -> f64 {
    let (p, q) = (
        reference.snapshots.last().expect("an output"),
        r.snapshots.last().expect("an output"),
    );
    let n = q.x.len();
    let total: f64 = p
        .x
        .iter()
        .zip(&p.y)
        .map(|(&x, &y)| {
            (0..n)
                .map(|i| {
                    let j = (i + 1) % n;
                    let (ax, ay) = (q.x[i], q.y[i]);
                    let (ex, ey) = (q.x[j] - ax, q.y[j] - ay);
                    let t = (((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey)).clamp(0.0, 1.0);
                    (ax + t * ex - x).hypot(ay + t * ey - y)
                })
                .fold(f64::INFINITY, f64::min)
        })
        .sum();
    total / p.x.len() as f64
}

fn equal_accuracy(c: &mut Criterion) {
    let reference = run(&square(
        "scheme: kt, front: hamilton-jacobi, integrator: imex-ssp2, safety: 0.1, \
         starting_cells: exact, symmetry: true, cells: 8192",
    ));
    let methods: [(&str, &str, &[usize]); 4] = [
        ("curve", "scheme: curve", &[128, 192, 256, 384, 512]),
        (
            "kt-ssp-rk3",
            "scheme: kt, integrator: ssp-rk3",
            &[256, 512, 1024, 2048],
        ),
        (
            "kt-hj-ssp-rk3",
            "scheme: kt, front: hamilton-jacobi, integrator: ssp-rk3",
            &[256, 384, 512, 768, 1024, 1536, 2048],
        ),
        (
            "kt-hj-imex-ssp2",
            "scheme: kt, front: hamilton-jacobi, integrator: imex-ssp2",
            &[256, 384, 512, 768, 1024, 1536, 2048],
        ),
    ];
    let mut chosen = Vec::new();
    for (name, numerics, grids) in methods {
        let found = grids.iter().find_map(|&n| {
            let spec = square(&format!("{numerics}, cells: {n}"));
            let r = run(&spec);
            let d = mean_distance(&reference, &r);
            println!(
                "square, {name} at {n}: mean distance {d:.2e} mm, {} steps, {:.4} s",
                r.status.steps, r.wall_seconds
            );
            (d <= 1e-4).then_some((name, n, spec))
        });
        match found {
            Some(f) => chosen.push(f),
            None => println!("square, {name}: no grid of {grids:?} within 1e-4 mm"),
        }
    }
    // The shortest of 20 runs each, taken in turn, so that other work on the machine
    // weighs on every method alike; relative to `curve`'s.
    let mut best = vec![f64::INFINITY; chosen.len()];
    for _ in 0..20 {
        for (k, (_, _, spec)) in chosen.iter().enumerate() {
            let start = std::time::Instant::now();
            black_box(run(spec));
            best[k] = best[k].min(start.elapsed().as_secs_f64());
        }
    }
    for (k, (name, n, _)) in chosen.iter().enumerate() {
        println!(
            "square at 1e-4 mm, {name} at {n}: shortest of 20 runs {:.2} ms, curve / it {:.2}",
            1e3 * best[k],
            best[0] / best[k]
        );
    }
    let mut group = c.benchmark_group("accuracy/square-1e-4");
    group.sample_size(10);
    for (name, n, spec) in &chosen {
        group.bench_function(BenchmarkId::new(*name, n), |b| {
            b.iter(|| black_box(run(spec)))
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = steps, void_outline, equal_accuracy
}
criterion_main!(benches);
