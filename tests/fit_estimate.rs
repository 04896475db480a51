//! The fit's estimate on data made at a KNOWN parameter point that lies on no grid line,
//! at a finer resolution than the fit's runs (tests/fixtures/fit/offgrid-truth.yaml:
//! 4× the cells, a quarter of the step fraction), without noise: the optimiser, started
//! at the grid's best point, lands far closer to the truth than that point, under either
//! objective; v0 = kf0·rho0 is recovered from data made at another rho0; bounds that
//! exclude the truth hold the estimate on them, and no run is made outside them.

mod common;
use tissuegrowth::experiment::{parse_manifest, Manifest};
use tissuegrowth::fit::data::{AreaPoint, Measurements, Trace};
use tissuegrowth::fit::estimate::estimate;
use tissuegrowth::fit::settings::{Bounded, Free, Objective, Scale, Settings};
use tissuegrowth::fit::{error_map, shape_of, ErrorMap, FitOptions};
use tissuegrowth::measured::Estimate;
use tissuegrowth::store::{Field, Series, StoredRun};

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/fit/");
const TRUTH_A: f64 = 0.087;
const TRUTH_D: f64 = 4.73e-4;

fn manifest(name: &str, edit: impl Fn(String) -> String) -> Manifest {
    let path = format!("{FIXTURES}{name}");
    let text = std::fs::read_to_string(&path).expect("the fixture");
    parse_manifest(&edit(text), &path).expect("the fixture parses")
}

fn run_all(m: &Manifest) -> Vec<StoredRun> {
    m.runs
        .iter()
        .map(|p| StoredRun::new(p, &tissuegrowth::simulation::run(&p.spec)))
        .collect()
}

/// Noise-free "measurements" of the truth's runs: the tissue area on every output day
/// after 0, the interface on days 7, 14 and 21 at every 4th point.
fn measurements(truth: &[StoredRun]) -> Measurements {
    let mut areas = Vec::new();
    let mut traces = Vec::new();
    for r in truth {
        let shape = shape_of(r);
        let area = r.series_of(Series::TissueArea);
        for (k, &t) in r.time.iter().enumerate().filter(|(_, &t)| t > 0.0) {
            areas.push(AreaPoint {
                shape: shape.clone(),
                day: t,
                area: area[k],
                line: areas.len() + 2,
            });
        }
        let n = r.s.len();
        let (x, y) = (r.field(Field::X), r.field(Field::Y));
        for day in [7.0, 14.0, 21.0] {
            let k = r
                .time
                .iter()
                .position(|&t| t == day)
                .expect("an output day");
            traces.push(Trace {
                shape: shape.clone(),
                day,
                points: (0..n)
                    .step_by(4)
                    .map(|j| [x[k * n + j], y[k * n + j]])
                    .collect(),
                line: traces.len() + 2,
            });
        }
    }
    common::measurements(areas, traces)
}

struct Fitted {
    grid: Manifest,
    runs: Vec<StoredRun>,
    data: Measurements,
    map: ErrorMap,
}

fn fitted(truth_edit: impl Fn(String) -> String) -> Fitted {
    let truth = run_all(&manifest("offgrid-truth.yaml", truth_edit));
    let data = measurements(&truth);
    let grid = manifest("offgrid-grid.yaml", |t| t);
    let runs = run_all(&grid);
    let map = error_map(&runs, &data, &options()).expect("the map");
    Fitted {
        grid,
        runs,
        data,
        map,
    }
}

fn options() -> FitOptions {
    FitOptions {
        jobs: 2,
        ..FitOptions::default()
    }
}

fn estimate_of(f: &Fitted, s: &Settings) -> Estimate {
    estimate(&f.grid.runs, &f.runs, &f.data, &f.map, s, &options())
        .expect("the estimate")
        .expect("something is free")
}

/// Distance from the truth in A and in log10 D.
fn off(a: f64, d: f64) -> (f64, f64) {
    ((a - TRUTH_A).abs(), (d / TRUTH_D).log10().abs())
}

#[test]
fn the_estimate_lands_far_closer_to_an_off_grid_truth_than_the_grids_best_point() {
    let f = fitted(|t| t);
    for objective in [Objective::Likelihood, Objective::Epsilon] {
        let s = Settings {
            objective,
            free: None,
            ..Settings::default()
        };
        let e = estimate_of(&f, &s);
        // The grid's own A and D, over its extent, D on a log scale (its spacing).
        let names: Vec<(&str, &str)> = e.free.iter().map(|x| (x.name, x.scale)).collect();
        assert_eq!(
            names,
            [("depletion_rate", "linear"), ("diffusivity", "log")]
        );
        let best = match objective {
            Objective::Epsilon => f.map.best,
            Objective::Likelihood => f.map.best_likelihood,
        }
        .expect("a grid minimum");
        let (ga, gd) = off(f.map.depletion_rate[best.0], f.map.diffusivity[best.1]);
        let (ea, ed) = off(e.depletion_rate, e.diffusivity);
        eprintln!(
            "{objective}: grid best off by {ga:.5} in A, {gd:.4} in log10 D; estimate (A = {:.6}, D = {:.4e}) off by {ea:.5}, {ed:.4}; {} points, {:.2} s",
            e.depletion_rate, e.diffusivity, e.evaluations, e.seconds
        );
        // Measured: the grid's best point (0.08, 1e-3) under both objectives is 0.007 off
        // in A and 0.325 in log10 D; the estimate is 0.00015 and 0.023 off (likelihood),
        // 0.00000 and 0.089 (epsilon). The rest is the runs' coarser discretisation.
        assert!(
            ea < 1e-3 && ea < ga / 5.0,
            "{objective}: A off by {ea}, grid {ga}"
        );
        let d_bound = match objective {
            Objective::Likelihood => 0.05,
            Objective::Epsilon => 0.15,
        };
        assert!(
            ed < d_bound && ed < gd / 2.0,
            "{objective}: log D off by {ed}, grid {gd}"
        );
        assert!(e.converged, "{e:?}");
        // The search is no worse than its start, and its start, the grid's best point
        // run afresh in memory, is the grid's value there to the last bit (the same runs).
        assert!(e.value < e.start_value);
        let grid_value = match objective {
            Objective::Epsilon => f.map.at(&f.map.epsilon, best),
            Objective::Likelihood => f.map.at(&f.map.neg2_log_likelihood, best),
        };
        assert_eq!(e.start_value, grid_value);
        assert!(e.evaluations < 150, "{}", e.evaluations);
    }
}

#[test]
fn v0_is_recovered_from_data_made_at_another_initial_density() {
    // The truth at rho0 = 0.02 (v0 = 0.02 mm/day); the fit's runs keep the default
    // rho0 = 0.016 and reach v0 through kf0.
    let f = fitted(|t| t.replace("diffusivity: 4.73e-4", "diffusivity: 4.73e-4\n  rho0: 0.02"));
    let free = vec![
        Bounded::new(Free::DepletionRate, 0.04, 0.2, Scale::Linear).unwrap(),
        Bounded::new(Free::Diffusivity, 1e-5, 1e-2, Scale::Log).unwrap(),
        Bounded::new(Free::V0, 0.008, 0.032, Scale::Log).unwrap(),
    ];
    let e = estimate_of(
        &f,
        &Settings {
            objective: Objective::Likelihood,
            free: Some(free),
            ..Settings::default()
        },
    );
    assert_eq!(e.free[2].start, 0.016);
    eprintln!(
        "v0 = {:.6} mm/day, A = {:.6}, D = {:.4e}; {} points, {:.2} s",
        e.v0, e.depletion_rate, e.diffusivity, e.evaluations, e.seconds
    );
    let (ea, ed) = off(e.depletion_rate, e.diffusivity);
    assert!((e.v0 / 0.02 - 1.0).abs() < 0.01, "v0 = {}", e.v0);
    assert!(ea < 2e-3 && ed < 0.1, "{e:?}");
}

#[test]
fn bounds_that_exclude_the_truth_hold_the_estimate_on_them() {
    let f = fitted(|t| t);
    let free = vec![
        Bounded::new(Free::DepletionRate, 0.05, 0.08, Scale::Linear).unwrap(),
        Bounded::new(Free::Diffusivity, 1e-4, 1e-2, Scale::Log).unwrap(),
    ];
    let e = estimate_of(
        &f,
        &Settings {
            objective: Objective::Likelihood,
            free: Some(free.clone()),
            ..Settings::default()
        },
    );
    // The truth's A = 0.087 is above the range: the estimate sits on its upper bound.
    assert_eq!(e.depletion_rate, 0.08);
    for row in &e.trace {
        for (b, v) in free.iter().zip(row) {
            assert!((b.lower..=b.upper).contains(v), "{row:?} outside {b:?}");
        }
    }
}

#[test]
fn runs_corrected_to_finer_runs_leave_a_fraction_of_the_discretisation_bias() {
    // The estimate's D is off by the fit's runs' coarser discretisation (above: 0.023 in
    // log10 D). These runs are on the paper's front, whose error converges at first order
    // where the square and the cross have corners (docs/numerics.md): corrected at the
    // estimate to runs of 2× and 3× the cells, about a half and a third of it should be
    // left (not 4×: the truth's own cells, where the correction would meet it exactly).
    // Measured: 0.0229 uncorrected, 0.0113 and 0.0033.
    let f = fitted(|t| t);
    let plain = estimate_of(&f, &Settings::default());
    let (pa, pd) = off(plain.depletion_rate, plain.diffusivity);
    assert!(plain.correction.is_none());
    let mut left = pd;
    for (refine, most) in [(2, 0.6), (3, 0.45)] {
        let refined = estimate_of(
            &f,
            &Settings {
                refine,
                ..Settings::default()
            },
        );
        let (ra, rd) = off(refined.depletion_rate, refined.diffusivity);
        let c = refined
            .correction
            .as_ref()
            .expect("the correction's record");
        eprintln!(
            "refine {refine}: plain off by {pa:.5} in A, {pd:.4} in log10 D; corrected (A = {:.6}, D = {:.4e}) off by {ra:.5}, {rd:.4}; points moved {:.2e} mm rms, {:.2e} at most, areas {:.2e} mm²; {} points",
            refined.depletion_rate,
            refined.diffusivity,
            c.rms_distance,
            c.max_distance,
            c.max_area,
            refined.evaluations
        );
        assert!(
            rd < most * pd && rd < left,
            "refine {refine}: log D off by {rd}, {pd} uncorrected"
        );
        left = rd;
        assert!(ra < 1e-3, "A off by {ra}");
        assert!(refined.converged);
        // The search before the correction is the plain one, to the last bit.
        let plain_values: Vec<f64> = plain.free.iter().map(|x| x.value).collect();
        assert_eq!(c.uncorrected, plain_values);
        assert_eq!(
            (c.factor, c.rounds),
            (refine, tissuegrowth::fit::discretisation::ROUNDS)
        );
        assert!(c.max_distance > 0.0 && c.rms_distance <= c.max_distance);
    }
}
