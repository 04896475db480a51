//! Recovery and coverage of the real-data fit (`make fit-real-coverage`; slow, so ignored
//! by `cargo test`): synthetic data made on the 41 REAL traced outlines of
//! experiments/fit/scaffold-pores.yaml at a known (v0, A, D) off its grid, by runs of 4×
//! the fit's cells (twice the cells its residuals are corrected to, `fit.refine`, where
//! that is more), with Gaussian noise of the likelihood's own kind (areas + N(0, σ_A²),
//! traced points moved across the front, along its normal, by N(0, σ_x²)), each pore on
//! its own imaging day, then fitted exactly as the real analysis is (its 256 cells): day 7
//! fitted, day 14 held out and predicted, v0, A and D free with the manifest's bounds and
//! 15-point profiles. Over 20 seeded replicates at σ_x = 3 µm each 95 % interval must hold
//! the truth in at least 17, and the held-out areas should fall inside their 95 %
//! prediction intervals about as often. At 10 µm, 5 replicates of that noise and 5 of
//! isotropic noise (in x and in y, which the likelihood does not assume) are reported
//! beside it, not asserted. Writes its table to
//! results/fit-real-coverage.md for docs/fitting.md.
//!
//!   cargo test --release --test fit_real_coverage -- --ignored --nocapture
//!
//! (`TISSUEGROWTH_REPLICATES`, `TISSUEGROWTH_SIGMA_X_UM=3`, `TISSUEGROWTH_REPORTED_UM=10`,
//! `TISSUEGROWTH_REPORTED_REPLICATES`, `TISSUEGROWTH_FIT_CELLS`,
//! `TISSUEGROWTH_TRUTH_FACTOR` (the truth's cells over the fit's) and
//! `TISSUEGROWTH_SIGMA_AREA` (mm²) change the
//! design: e.g. noise-free data, `TISSUEGROWTH_SIGMA_AREA=1e-9 TISSUEGROWTH_SIGMA_X_UM=1e-6`,
//! show the discretisation's own bias.)

mod common;

use common::{contains, Normal};
use std::fmt::Write as _;
use tissuegrowth::experiment::{parse_manifest, Manifest};
use tissuegrowth::fit::data::{AreaPoint, Measurements, Trace};
use tissuegrowth::fit::profile::estimate_with_uncertainty;
use tissuegrowth::fit::settings::{from_manifest, split};
use tissuegrowth::fit::{error_map, shape_of, FitOptions};
use tissuegrowth::measured::IntervalEnd;
use tissuegrowth::store::{Field, Series, StoredRun};

const MANIFEST: &str = "experiments/fit/scaffold-pores.yaml";
/// The truth: v0 (mm/day), A (1/day), D (mm²/day), none on the fit's grid (A by 0.025,
/// D at √10 steps from 1e-5) and v0 not the manifest's 0.004.
const TRUTH: [(&str, f64); 3] = [
    ("v0", 0.0047),
    ("depletion_rate", 0.061),
    ("diffusivity", 7.3e-4),
];
const RHO0: f64 = 0.004;
/// The real manifest: its text, its fit section's `refine`, and its runs' cells (the
/// fit's, unless `TISSUEGROWTH_FIT_CELLS` says otherwise).
struct Real {
    text: String,
    refine: usize,
    cells: usize,
}

impl Real {
    fn load() -> Self {
        let text = std::fs::read_to_string(MANIFEST).expect("the real manifest");
        let m = parse_manifest(&text, MANIFEST).expect("the real manifest parses");
        let refine = from_manifest(&m).expect("its fit section").refine;
        let cells = m.runs[0].spec.numerics.cells;
        Real {
            text,
            refine,
            cells,
        }
    }

    /// The real manifest with its physics block replaced and its cells set.
    fn with(&self, physics: &[String], cells: usize) -> Manifest {
        let text = &self.text;
        let start = text.find("\nphysics:\n").expect("a physics block") + 1;
        let end = text.find("\nnumerics:").expect("a numerics line") + 1;
        let block: String = physics.iter().map(|l| format!("  {l}\n")).collect();
        let text = format!("{}physics:\n{block}{}", &text[..start], &text[end..]).replace(
            &format!("cells: {}", self.cells),
            &format!("cells: {cells}"),
        );
        parse_manifest(&text, MANIFEST).expect("the edited manifest parses")
    }
}

fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}
/// Points traced a pore: 64, as the VOID_ files' 21–96.
const TRACED: usize = 64;
/// Noise levels: below what the real fit estimates (σ̂_A = 0.025 mm², σ̂_x = 18 µm, both
/// holding the model's misfit too) so that the intervals mean something; the traced
/// points' at a careful tracing's 3 µm (asserted) and a rough one's 10 µm (reported,
/// with isotropic noise beside it: `designs`). D is read from the
/// corners' shape at the µm level, where the fit's own discretisation error (0.2 µm RMS at
/// 256 cells) and the noise's kind both start to matter (docs/fitting.md).
const SIGMA_AREA: f64 = 0.01;

fn run_all(m: &Manifest) -> Vec<StoredRun> {
    use rayon::prelude::*;
    m.runs
        .par_iter()
        .map(|p| StoredRun::new(p, &tissuegrowth::simulation::run(&p.spec)))
        .collect()
}

/// The imaging day a pore's id names (`CRS500DAY<d>IMAGE…`).
fn day_of(label: &str) -> f64 {
    let digits: String = label
        .split("DAY")
        .nth(1)
        .expect("a DAY in the id")
        .chars()
        .take_while(char::is_ascii_digit)
        .collect();
    digits.parse().expect("a day")
}

/// How the traced points are moved off the truth's front.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Noise {
    /// Along the front's normal by N(0, σ_x²): the likelihood's own kind (a tracing
    /// misplaces a point across the outline; where along it a point sits is arbitrary).
    Normal,
    /// By N(0, σ_x²) in x and in y: the tangential part moves a point along the front,
    /// harmless on a straight side, but outward by about σ_x²/(2R) on average where the
    /// front turns with radius R (docs/fitting.md).
    Isotropic,
}

impl Noise {
    fn text(self) -> &'static str {
        match self {
            Noise::Normal => "along the front's normal",
            Noise::Isotropic => "in x and in y",
        }
    }
}

/// One row of the table: a noise level and kind, its replicates, and whether its
/// coverage is asserted (the likelihood's own kind) or only reported (another kind, to
/// show what the likelihood's assumption is worth).
struct Design {
    sigma_x: f64,
    noise: Noise,
    replicates: u64,
    asserted: bool,
}

/// The likelihood's kind at each level of `TISSUEGROWTH_SIGMA_X_UM` (µm; default 3),
/// `TISSUEGROWTH_REPLICATES` each (20), asserted; then, reported only, both kinds at each
/// level of `TISSUEGROWTH_REPORTED_UM` (default 10), `TISSUEGROWTH_REPORTED_REPLICATES`
/// each (5; 0 leaves them out).
fn designs() -> Vec<Design> {
    let levels = |name: &str, default: &str| -> Vec<f64> {
        std::env::var(name)
            .unwrap_or_else(|_| default.into())
            .split(',')
            .filter_map(|x| x.trim().parse::<f64>().ok())
            .map(|um| um * 1e-3)
            .collect()
    };
    let replicates = env_or("TISSUEGROWTH_REPLICATES", 20u64);
    let reported = env_or("TISSUEGROWTH_REPORTED_REPLICATES", 5u64);
    let mut out: Vec<Design> = levels("TISSUEGROWTH_SIGMA_X_UM", "3")
        .into_iter()
        .map(|sigma_x| Design {
            sigma_x,
            noise: Noise::Normal,
            replicates,
            asserted: true,
        })
        .collect();
    if reported > 0 {
        for sigma_x in levels("TISSUEGROWTH_REPORTED_UM", "10") {
            for noise in [Noise::Normal, Noise::Isotropic] {
                out.push(Design {
                    sigma_x,
                    noise,
                    replicates: reported,
                    asserted: false,
                });
            }
        }
    }
    out
}

fn measurements(
    truth: &[StoredRun],
    sigma_area: f64,
    sigma_x: f64,
    noise: Noise,
    seed: u64,
) -> Measurements {
    let mut rng = Normal(seed);
    let (mut areas, mut traces) = (Vec::new(), Vec::new());
    for r in truth {
        let shape = shape_of(r);
        let day = day_of(&shape);
        let k = r
            .time
            .iter()
            .position(|&t| t == day)
            .expect("the day is an output");
        let cells = r.s.len();
        let (x, y) = (r.field(Field::X), r.field(Field::Y));
        areas.push(AreaPoint {
            shape: shape.clone(),
            day,
            area: r.series_of(Series::TissueArea)[k] + sigma_area * rng.sample(),
            line: areas.len() + 2,
        });
        let at = |j: usize| [x[k * cells + j % cells], y[k * cells + j % cells]];
        traces.push(Trace {
            shape,
            day,
            points: (0..cells)
                .step_by(cells / TRACED)
                .map(|j| {
                    let p = at(j);
                    match noise {
                        Noise::Normal => {
                            // The front's normal at the point, from its neighbours (at a
                            // kink, the bisector's).
                            let (a, b) = (at(j + cells - 1), at(j + 1));
                            let (tx, ty) = (b[0] - a[0], b[1] - a[1]);
                            let e = sigma_x * rng.sample() / tx.hypot(ty);
                            [p[0] - e * ty, p[1] + e * tx]
                        }
                        Noise::Isotropic => {
                            [p[0] + sigma_x * rng.sample(), p[1] + sigma_x * rng.sample()]
                        }
                    }
                })
                .collect(),
            line: traces.len() + 2,
        });
    }
    common::measurements(areas, traces)
}

/// A noise level in µm for the table, to the nanometre (so 1e-9 mm reads 0).
fn micrometres(mm: f64) -> f64 {
    (mm * 1e6).round() / 1e3
}

fn end_text(e: &IntervalEnd) -> String {
    match e {
        IntervalEnd::At(x) => format!("{x:.3e}"),
        IntervalEnd::Open { .. } => "open".into(),
    }
}

#[test]
#[ignore = "slow (minutes): make fit-real-coverage"]
fn on_the_real_outlines_the_intervals_cover_the_truth() {
    let real = Real::load();
    let refine = real.refine;
    // Finer than the runs the fit corrects its own to (`fit.refine`), so that the
    // correction's runs are not the truth's.
    let factor = env_or("TISSUEGROWTH_TRUTH_FACTOR", (2 * refine).max(4));
    let sigma_area = env_or("TISSUEGROWTH_SIGMA_AREA", SIGMA_AREA);
    // The truth's cells are finer, so that discretisation error is part of what the fit
    // meets, as with real data.
    let fit_cells = env_or("TISSUEGROWTH_FIT_CELLS", real.cells);
    let truth_cells = factor * fit_cells;
    let truth_physics = vec![
        format!("rho0: {RHO0}"),
        format!("kf0: {}", TRUTH[0].1 / RHO0),
        format!("depletion_rate: {}", TRUTH[1].1),
        format!("diffusivity: {}", TRUTH[2].1),
    ];
    let truth = run_all(&real.with(&truth_physics, truth_cells));
    let grid_physics = vec![
        format!("rho0: {RHO0}"),
        "depletion_rate: [0.025, 0.1]".into(),
        "diffusivity: [1e-4, 3.1622776601683795e-3]".into(),
    ];
    let m = real.with(&grid_physics, fit_cells);
    let grid = run_all(&m);
    let settings = from_manifest(&m).expect("the manifest's fit section");
    let hold_out = settings
        .hold_out
        .clone()
        .expect("the manifest holds out day 14");
    let options = FitOptions {
        jobs: 2,
        ..FitOptions::default()
    };
    let mut table = String::from("<!-- block: fit-real-coverage -->\n");
    let _ = writeln!(
        table,
        "Truth v0 = {} mm/day, A = {} /day, D = {:e} mm²/day on the 41 real outlines at {truth_cells} cells; fitted at {fit_cells} cells, as the real analysis (residuals corrected to runs of {} cells: `fit.refine`); noise σ_A = {sigma_area} mm² on areas and σ_x on {TRACED} traced front points a pore; day 7 fitted (26 pores), day 14 (15 pores) held out. Coverage asserted (at least 17 in 20) for the likelihood's own kind of noise; isotropic noise reported beside it.\n",
        TRUTH[0].1,
        TRUTH[1].1,
        TRUTH[2].1,
        refine * fit_cells,
    );
    table += "| σ_x | noise | 95 % intervals holding v0 | A | D | open intervals (v0, A, D) | held-out areas inside their prediction intervals | asserted | seconds |\n|---|---|---|---|---|---|---|---|---|\n";
    let mut details = String::new();
    let mut failed = Vec::new();
    for Design {
        sigma_x,
        noise,
        replicates,
        asserted,
    } in designs()
    {
        let started = std::time::Instant::now();
        let mut covered = [0usize; 3];
        let mut open = [0usize; 3];
        let (mut inside, mut held) = (0usize, 0usize);
        let mut rows = String::new();
        for seed in 0..replicates {
            let data = measurements(&truth, sigma_area, sigma_x, noise, 5000 + seed);
            let (fitted, held_out) = split(data, &hold_out).expect("day 14 is there to hold out");
            let map = error_map(&grid, &fitted, &options).expect("the map");
            let (e, u) = estimate_with_uncertainty(
                &m.runs, &grid, &fitted, &held_out, &map, &settings, &options,
            )
            .expect("the fit")
            .expect("something is free");
            let u = u.expect("profiles");
            let mut row = format!(
                "| {} µm | {} | {seed} |",
                micrometres(sigma_x),
                noise.text()
            );
            for (k, (name, value)) in TRUTH.iter().enumerate() {
                let p = u
                    .profiles
                    .iter()
                    .find(|p| p.name == *name)
                    .expect("a profile each");
                assert!(
                    contains(p, p.estimate),
                    "seed {seed}: {name}'s estimate {} outside its own interval",
                    p.estimate
                );
                let hit = contains(p, *value);
                covered[k] += usize::from(hit);
                let is_open = p.lower.is_open() || p.upper.is_open();
                open[k] += usize::from(is_open);
                let _ = write!(
                    row,
                    " {:.3e} [{}, {}]{} |",
                    p.estimate,
                    end_text(&p.lower),
                    end_text(&p.upper),
                    if hit { "" } else { " ✗" }
                );
            }
            let prediction = u.prediction.expect("day 14 predicted");
            let n_inside = prediction.rows.iter().filter(|r| r.inside()).count();
            inside += n_inside;
            held += prediction.rows.len();
            let _ = write!(
                row,
                " {n_inside}/{} | {:.3} | {:.1} |",
                prediction.rows.len(),
                e.sigma_area,
                e.sigma_distance * 1e3
            );
            eprintln!("{row}");
            rows += &row;
            rows.push('\n');
        }
        let _ = writeln!(
            table,
            "| {} µm | {} | {}/{replicates} | {}/{replicates} | {}/{replicates} | {}, {}, {} | {inside}/{held} | {} | {:.0} |",
            micrometres(sigma_x),
            noise.text(),
            covered[0],
            covered[1],
            covered[2],
            open[0],
            open[1],
            open[2],
            if asserted { "yes" } else { "no" },
            started.elapsed().as_secs_f64()
        );
        details += &rows;
        for (k, (name, _)) in TRUTH.iter().enumerate() {
            if asserted && covered[k] * 20 < 17 * replicates as usize {
                failed.push(format!(
                    "σ_x = {} µm ({}): {name}: {} of {replicates} intervals hold the truth",
                    micrometres(sigma_x),
                    noise.text(),
                    covered[k]
                ));
            }
        }
    }
    table += "<!-- /block -->\n\n<details><summary>Every replicate</summary>\n\n| σ_x | noise | seed | v0 | A | D | held out inside | σ̂_A (mm²) | σ̂_x (µm) |\n|---|---|---|---|---|---|---|---|---|\n";
    table += &details;
    table += "\n</details>\n";
    std::fs::create_dir_all("results").expect("results/");
    std::fs::write("results/fit-real-coverage.md", &table).expect("the table");
    eprintln!("{table}");
    assert!(failed.is_empty(), "{}", failed.join("; "));
}
