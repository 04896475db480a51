//! The measurements of `docs/numerics.md` on the smooth concave-only law with a sensing
//! length (issue 12 part 4): A_T(21 d) of the bioscaffold square and cross (A = 0.1,
//! D = 1e-4, IMEX-SSP2, mirror halves), one run at a time.
//!
//! ```text
//! cargo run --release --example sensing_length -- grids SHAPE ELL KAPPA0 CELLS... [FLAGS]
//! cargo run --release --example sensing_length -- ell SHAPE KAPPA0 CELLS ELL...
//! cargo run --release --example sensing_length -- kappa0 SHAPE ELL CELLS KAPPA0...
//! ```
//!
//! `grids`: A_T(21 d) at each grid and its relative change from the grid before, with
//! the steps and wall seconds; `ELL` 0 is the curvature at a point, which runs with the
//! metric starting cells as today's law does. Flags: `--metric` keeps those cells with
//! `ELL` > 0, `--exact` takes the exact ones with `ELL` = 0, `--slope` the paper's slope
//! front (default: the Hamilton–Jacobi front), `--safety=S` another fraction of the step
//! limit. `ell` and `kappa0`: A_T(21 d) at one grid for each value; `KAPPA0` 0 is the
//! constant law. The tables of `docs/numerics.md` are, after the `--`:
//!
//! ```text
//! grids square 0.2 2 256 512 1024 2048 4096 8192
//! grids cross 0.2 2 256 512 1024 2048 4096 8192
//! grids square 0 2 256 512 1024 2048 4096
//! grids cross 0 2 256 512 1024 2048 4096
//! grids cross 0.2 2 512 1024 2048 4096 8192 --metric
//! grids cross 0 2 256 512 1024 2048 --exact
//! ell square 2 8192 0.4 0.2 0.1 0.05 0.025 0.0125     (and at 4096; and the cross)
//! kappa0 square 0.2 4096 0 0.03 0.125 0.5 2 8 32      (and the cross)
//! ```

use std::time::Instant;
use tissuegrowth::geometry::{PoreShape, Substrate};
use tissuegrowth::model::{Physics, SecretionLaw};
use tissuegrowth::numerics::{Front, Integrator, StartingCells};
use tissuegrowth::simulation::{run, Numerics, Outcome, RunSpec, Scheme, TimeSpec};

struct Choice {
    front: Front,
    cells: StartingCells,
    safety: f64,
}

fn substrate(name: &str) -> Substrate {
    match name {
        "square" => Substrate::Pore(PoreShape::regular_polygon(4, 1.0, 0.0)),
        "cross" => Substrate::Pore(PoreShape::cross(0.75, 0.5).expect("the cross")),
        other => panic!("shape {other}: square or cross"),
    }
}

/// `(A_T(21 d), steps, wall seconds, max cell error, outcome)`.
fn solve(
    shape: &str,
    ell: f64,
    kappa0: f64,
    cells: usize,
    c: &Choice,
) -> (f64, u64, f64, f64, Outcome) {
    let secretion_law = if kappa0 == 0.0 {
        SecretionLaw::Constant
    } else {
        SecretionLaw::ConcaveSmooth {
            kappa0,
            sensing_length: ell,
        }
    };
    let mut numerics = Numerics::new(Scheme::Kt, cells);
    numerics.integrator = Integrator::ImexSsp2;
    numerics.symmetry = true;
    numerics.front = c.front;
    numerics.starting_cells = c.cells;
    numerics.safety = c.safety;
    let spec = RunSpec {
        substrate: substrate(shape),
        physics: Physics {
            diffusivity: 1e-4,
            depletion_rate: 0.1,
            secretion_law,
            ..Physics::default()
        },
        numerics,
        time: TimeSpec::every(21.0, 7.0),
    };
    let clock = Instant::now();
    let rec = run(&spec);
    let wall = clock.elapsed().as_secs_f64();
    let area = *rec.series.tissue_area.last().expect("a series");
    (
        area,
        rec.status.steps,
        wall,
        rec.max_cell_error(),
        rec.outcome,
    )
}

fn numbers(args: &[String]) -> Vec<f64> {
    args.iter()
        .filter(|a| !a.starts_with("--"))
        .map(|a| a.parse().expect("a number"))
        .collect()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let flag = |f: &str| args.iter().any(|a| a == f);
    let what = args.first().map(String::as_str).unwrap_or("");
    let shape = args.get(1).map(String::as_str).unwrap_or("square");
    let rest = numbers(args.get(2..).unwrap_or(&[]));
    let choice = |ell: f64| Choice {
        front: if flag("--slope") {
            Front::Slope
        } else {
            Front::HamiltonJacobi
        },
        cells: if flag("--exact") || (ell > 0.0 && !flag("--metric")) {
            StartingCells::Exact
        } else {
            StartingCells::Metric
        },
        safety: args
            .iter()
            .find_map(|a| a.strip_prefix("--safety="))
            .map_or(0.8, |v| v.parse().expect("a safety")),
    };
    match what {
        "grids" => {
            let (ell, kappa0) = (rest[0], rest[1]);
            println!("{shape}, ell = {ell} mm, kappa0 = {kappa0}/mm");
            println!("cells  A_T(21 d) mm²   rel. change   steps  wall s  cell error  outcome");
            let mut last: Option<f64> = None;
            for &cells in &rest[2..] {
                let (a, steps, wall, err, outcome) =
                    solve(shape, ell, kappa0, cells as usize, &choice(ell));
                let change = last.map_or("-".into(), |b| format!("{:.1e}", (a - b).abs() / a));
                println!(
                    "{cells:>5}  {a:.10}  {change:>11}  {steps:>6}  {wall:>6.2}  {err:>10.1e}  {}",
                    outcome.name()
                );
                last = (outcome == Outcome::Completed).then_some(a);
            }
        }
        "ell" | "kappa0" => {
            let (fixed, cells) = (rest[0], rest[1] as usize);
            println!(
                "{shape}, {} = {fixed}, {cells} cells",
                if what == "ell" { "kappa0" } else { "ell" }
            );
            println!("{what:>7}  A_T(21 d) mm²   steps  wall s  outcome");
            for &v in &rest[2..] {
                let (ell, kappa0) = if what == "ell" {
                    (v, fixed)
                } else {
                    (fixed, v)
                };
                let (a, steps, wall, _, outcome) = solve(shape, ell, kappa0, cells, &choice(ell));
                println!(
                    "{v:>7}  {a:.8}  {steps:>6}  {wall:>6.2}  {}",
                    outcome.name()
                );
            }
        }
        _ => eprintln!("usage: sensing_length grids|ell|kappa0 SHAPE …  (see the file's doc)"),
    }
}
