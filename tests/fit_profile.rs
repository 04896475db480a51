//! The fit's uncertainty on synthetic data made at a KNOWN (A, D) with KNOWN Gaussian
//! noise of the likelihood's kind (areas + N(0, σ_A²), traced points moved by N(0, σ_x²)
//! in x and in y), by the fit's own numerics on cheap scenes (a square and a circular
//! pore, 64 cells, 14 days), so that the likelihood's model is the data's: the profile's
//! minimum is the estimate's, the 95 % interval holds the truth, it narrows with less
//! noise and more data, a parameter the data cannot see has an open interval, runs are
//! reused, held-out areas are predicted, and over seeded replicates the intervals cover
//! the truth as often as 95 % intervals should.
mod common;

use common::{contains, Normal};
use tissuegrowth::experiment::{parse_manifest, Manifest};
use tissuegrowth::fit::data::{AreaPoint, Measurements, Trace};
use tissuegrowth::fit::profile::estimate_with_uncertainty;
use tissuegrowth::fit::settings::{Bounded, Free, Scale, Settings};
use tissuegrowth::fit::{error_map, shape_of, FitOptions};
use tissuegrowth::measured::{Estimate, IntervalEnd, Profile, Uncertainty};
use tissuegrowth::store::{Field, Series, StoredRun};

const TRUTH_A: f64 = 0.093;
const TRUTH_D: f64 = 2.2e-3;

const SCENE: &str = "\
name: NAME
geometry:
  - {shape: square, side: 1.0}
  - {shape: circle, radius: 0.5}
physics:
  secretion_law: constant
  depletion_rate: A
  diffusivity: D
numerics: {scheme: kt, integrator: imex-ssp2, cells: 64}
time: {end: 14, output_times: [7, 14]}
";

fn scene(name: &str, a: &str, d: &str, edit: &dyn Fn(String) -> String) -> Manifest {
    let text = edit(
        SCENE
            .replace("NAME", name)
            .replace("depletion_rate: A", &format!("depletion_rate: {a}"))
            .replace("diffusivity: D", &format!("diffusivity: {d}")),
    );
    parse_manifest(&text, &format!("{name}.yaml")).expect("the scene parses")
}

fn run_all(m: &Manifest) -> Vec<StoredRun> {
    m.runs
        .iter()
        .map(|p| StoredRun::new(p, &tissuegrowth::simulation::run(&p.spec)))
        .collect()
}

/// What is measured, and how noisily.
#[derive(Clone, Copy)]
struct Noise {
    sigma_area: f64,
    sigma_x: f64,
    /// Every `stride`-th interface point is traced.
    stride: usize,
    seed: u64,
}

/// The truth's tissue area on days 7 and 14 and its interface on both days, with noise.
fn measurements(truth: &[StoredRun], n: Noise) -> Measurements {
    let mut rng = Normal(n.seed);
    let (mut areas, mut traces) = (Vec::new(), Vec::new());
    for r in truth {
        let shape = shape_of(r);
        let area = r.series_of(Series::TissueArea);
        let cells = r.s.len();
        let (x, y) = (r.field(Field::X), r.field(Field::Y));
        for (k, &day) in r.time.iter().enumerate().filter(|(_, &t)| t > 0.0) {
            areas.push(AreaPoint {
                shape: shape.clone(),
                day,
                area: area[k] + n.sigma_area * rng.sample(),
                line: areas.len() + 2,
            });
            traces.push(Trace {
                shape: shape.clone(),
                day,
                points: (0..cells)
                    .step_by(n.stride)
                    .map(|j| {
                        let i = k * cells + j;
                        [
                            x[i] + n.sigma_x * rng.sample(),
                            y[i] + n.sigma_x * rng.sample(),
                        ]
                    })
                    .collect(),
                line: traces.len() + 2,
            });
        }
    }
    common::measurements(areas, traces)
}

fn free() -> Vec<Bounded> {
    vec![
        Bounded::new(Free::DepletionRate, 0.04, 0.2, Scale::Linear).unwrap(),
        Bounded::new(Free::Diffusivity, 1e-5, 1e-1, Scale::Log).unwrap(),
    ]
}

/// A fit's grid: A and D on a coarse grid around (not on) the truth.
fn grid(edit: &dyn Fn(String) -> String) -> (Manifest, Vec<StoredRun>) {
    let m = scene(
        "grid",
        "[0.06, 0.08, 0.1, 0.12, 0.14]",
        "{start: 1e-4, stop: 1e-2, count: 3, spacing: log}",
        edit,
    );
    let runs = run_all(&m);
    (m, runs)
}

fn truth(edit: &dyn Fn(String) -> String) -> Vec<StoredRun> {
    run_all(&scene(
        "truth",
        &TRUTH_A.to_string(),
        &TRUTH_D.to_string(),
        edit,
    ))
}

fn options() -> FitOptions {
    FitOptions {
        jobs: 2,
        ..FitOptions::default()
    }
}

fn fit(
    grid: &(Manifest, Vec<StoredRun>),
    data: &Measurements,
    held: &[AreaPoint],
    s: &Settings,
) -> (Estimate, Uncertainty) {
    let map = error_map(&grid.1, data, &options()).expect("the map");
    let (e, u) = estimate_with_uncertainty(&grid.0.runs, &grid.1, data, held, &map, s, &options())
        .expect("the fit")
        .expect("something is free");
    (e, u.expect("profiles"))
}

fn settings(free: Vec<Bounded>) -> Settings {
    Settings {
        free: Some(free),
        ..Settings::default()
    }
}

const NOISE: Noise = Noise {
    sigma_area: 3e-3,
    sigma_x: 5e-3,
    stride: 2,
    seed: 7,
};

fn show(p: &Profile) -> String {
    format!(
        "{} = {:.5e} [{:?}, {:?}] over {} points",
        p.symbol,
        p.estimate,
        p.lower,
        p.upper,
        p.values.len()
    )
}

#[test]
fn the_profiles_minimum_is_the_estimate_and_the_interval_holds_the_truth() {
    let g = grid(&|t| t);
    let data = measurements(&truth(&|t| t), NOISE);
    let started = std::time::Instant::now();
    let (e, u) = fit(&g, &data, &[], &settings(free()));
    eprintln!("{:.2} s", started.elapsed().as_secs_f64());
    assert_eq!(u.profiles.len(), 2);
    for (p, truth) in u.profiles.iter().zip([TRUTH_A, TRUTH_D]) {
        eprintln!("{}", show(p));
        // At least 15 points, the estimate's among them at its value.
        assert!(p.values.len() >= 15, "{}", show(p));
        assert!(p.values.windows(2).all(|w| w[0] < w[1]));
        let at = p
            .values
            .iter()
            .position(|&v| v == p.estimate)
            .expect("the estimate");
        assert_eq!(p.neg2_log_likelihood[at], e.value);
        // The profile's minimum is the optimum: no point of it is more than a little
        // below the estimate (the search's tolerance), none is above the threshold
        // next to it.
        let least = p
            .neg2_log_likelihood
            .iter()
            .copied()
            .filter(|v| !v.is_nan())
            .fold(f64::INFINITY, f64::min);
        assert!(least >= e.value - 0.05, "{least} < {}", e.value);
        assert!(e.value - u.minimum < 0.05, "{}", u.minimum);
        // Closed on both sides, around the estimate, and holding the truth.
        let (lo, hi) = (p.lower.value(), p.upper.value());
        assert!(lo < p.estimate && p.estimate < hi, "{}", show(p));
        assert!(contains(p, truth), "truth {truth} outside {}", show(p));
        assert!(
            !p.returns_below,
            "a smooth profile: {:?}",
            p.neg2_log_likelihood
        );
        // Both ends were bracketed by points either side of the threshold.
        let rise = |v: f64| v - u.minimum;
        assert!(rise(p.neg2_log_likelihood[0]) > u.threshold, "{}", show(p));
        assert!(rise(*p.neg2_log_likelihood.last().unwrap()) > u.threshold);
    }
    // The same point is never run twice: the profiles' warm starts and the estimate's
    // centre come back from the cache.
    assert_eq!(u.runs_asked, u.runs_computed + u.cache_hits);
    assert!(u.cache_hits > 0);
    eprintln!(
        "runs: {} asked, {} computed, {} cache hits",
        u.runs_asked, u.runs_computed, u.cache_hits
    );
}

#[test]
fn intervals_narrow_with_less_noise_and_more_data() {
    let g = grid(&|t| t);
    let t = truth(&|t| t);
    let width = |n: Noise| -> Vec<f64> {
        let (_, u) = fit(&g, &measurements(&t, n), &[], &settings(free()));
        u.profiles
            .iter()
            .map(|p| {
                eprintln!("sigma_x {} stride {}: {}", n.sigma_x, n.stride, show(p));
                let (lo, hi) = (p.lower.value(), p.upper.value());
                match p.name {
                    "diffusivity" => (hi / lo).log10(),
                    _ => hi - lo,
                }
            })
            .collect()
    };
    let base = width(NOISE);
    let quieter = width(Noise {
        sigma_area: NOISE.sigma_area / 3.0,
        sigma_x: NOISE.sigma_x / 3.0,
        ..NOISE
    });
    let sparser = width(Noise { stride: 8, ..NOISE });
    for k in 0..2 {
        // A third of the noise: a third of the width (measured 0.33 in A, 0.35 in
        // log10 D). A quarter of the traced points: wider, by less than the twice of the
        // points alone since the areas are all kept (measured 1.44 in A, 1.23 in D).
        assert!(quieter[k] < 0.5 * base[k], "{quieter:?} vs {base:?}");
        assert!(sparser[k] > 1.15 * base[k], "{sparser:?} vs {base:?}");
    }
}

#[test]
fn a_parameter_the_data_cannot_see_has_an_open_interval() {
    // A circular pore with uniform density fills at a rate independent of D (the closed
    // form of docs/numerics.md): D's profile is flat, so its interval is open at both
    // bounds; A's stays closed.
    let circle_only = |t: String| t.replace("  - {shape: square, side: 1.0}\n", "");
    let g = grid(&circle_only);
    let data = measurements(&truth(&circle_only), NOISE);
    let (_, u) = fit(&g, &data, &[], &settings(free()));
    let (a, d) = (&u.profiles[0], &u.profiles[1]);
    eprintln!("{}\n{}", show(a), show(d));
    assert!(!a.lower.is_open() && !a.upper.is_open(), "{}", show(a));
    assert!(
        matches!(d.lower, IntervalEnd::Open { at_bound: true, last } if last == 1e-5),
        "{}",
        show(d)
    );
    assert!(
        matches!(d.upper, IntervalEnd::Open { at_bound: true, last } if last == 1e-1),
        "{}",
        show(d)
    );
    assert!(d.lower.value().is_nan() && d.upper.value().is_nan());
}

#[test]
fn held_out_areas_are_predicted_with_intervals_from_the_profiles() {
    let g = grid(&|t| t);
    let all = measurements(&truth(&|t| t), NOISE);
    let (fitted, held): (Vec<AreaPoint>, Vec<AreaPoint>) =
        all.areas.iter().cloned().partition(|a| a.day != 14.0);
    let data = Measurements {
        areas: fitted,
        traces: all
            .traces
            .iter()
            .filter(|t| t.day != 14.0)
            .cloned()
            .collect(),
        ..all.clone()
    };
    let (e, u) = fit(&g, &data, &held, &settings(free()));
    let p = u.prediction.expect("predictions");
    assert_eq!(p.rows.len(), 2);
    for r in &p.rows {
        eprintln!(
            "{} day {}: measured {:.5}, predicted {:.5} [{:.5}, {:.5}] prediction [{:.5}, {:.5}]",
            r.shape,
            r.day,
            r.measured,
            r.at_estimate,
            r.confidence.0,
            r.confidence.1,
            r.prediction.0,
            r.prediction.1
        );
        assert!(r.confidence.0 <= r.at_estimate && r.at_estimate <= r.confidence.1);
        assert!(
            r.confidence.1 > r.confidence.0,
            "parameter uncertainty shows"
        );
        let noise = r.prediction.1 - r.confidence.1;
        assert!((noise - p.z * e.sigma_area).abs() < 1e-15);
        assert!(r.inside(), "{r:?}");
    }
    // The band's runs of the held-out day come from the profiles' points: the points
    // were run for the fit already, only the days differ, so none is run twice.
    assert_eq!(u.runs_asked, u.runs_computed + u.cache_hits);
}

/// Seeded replicates: the truth's data with fresh noise each; each free parameter's 95 %
/// interval should hold the truth in about 95 % of them (binomial: at 95 %, 17 or more
/// of 20 with probability 0.98).
#[test]
fn over_seeded_replicates_the_intervals_cover_the_truth() {
    let replicates = 20;
    let g = grid(&|t| t);
    let t = truth(&|t| t);
    let started = std::time::Instant::now();
    let mut covered = [0usize; 2];
    for seed in 0..replicates {
        let data = measurements(
            &t,
            Noise {
                seed: 1000 + seed,
                ..NOISE
            },
        );
        let (_, u) = fit(&g, &data, &[], &settings(free()));
        for (k, (p, truth)) in u.profiles.iter().zip([TRUTH_A, TRUTH_D]).enumerate() {
            let inside = contains(p, truth);
            covered[k] += usize::from(inside);
            if !inside {
                eprintln!("seed {seed}: truth {truth} outside {}", show(p));
            }
        }
    }
    eprintln!(
        "coverage over {replicates} replicates: A {}, D {}; {:.1} s",
        covered[0],
        covered[1],
        started.elapsed().as_secs_f64()
    );
    for c in covered {
        assert!(c >= 17, "{covered:?} of {replicates}");
    }
}
