//! The smooth concave-only law (`secretion_law: concave-smooth`, scale `kappa0`): well
//! posed where the paper's law is not. Its answer does not follow the time step, settles
//! under grid refinement, depends on `kappa0` monotonically, and on a circle whose
//! curvature is beyond the scale it is the constant law.
mod common;
use common::*;
use tissuegrowth::model::SecretionLaw;
use tissuegrowth::numerics::{Front, Integrator};
use tissuegrowth::simulation::{run, Outcome, RunRecord, RunSpec, Scheme};

fn smooth(kappa0: f64) -> tissuegrowth::model::Physics {
    let mut p = physics(1e-4, 0.1);
    p.secretion_law = SecretionLaw::ConcaveSmooth {
        kappa0,
        sensing_length: 0.0,
    };
    p
}

fn square() -> tissuegrowth::geometry::Substrate {
    bioscaffolds().remove(2).1
}

fn cross() -> tissuegrowth::geometry::Substrate {
    bioscaffolds().remove(3).1
}

fn solve(
    substrate: tissuegrowth::geometry::Substrate,
    kappa0: f64,
    cells: usize,
    safety: f64,
) -> RunRecord {
    let mut s: RunSpec = with_integrator(
        spec(substrate, smooth(kappa0), Scheme::Kt, cells, 21.0, 7.0),
        Integrator::ImexSsp2,
    );
    s.numerics.safety = safety;
    s.numerics.symmetry = true;
    let rec = run(&s);
    assert_eq!(rec.outcome, Outcome::Completed, "{}", rec.detail);
    rec
}

fn area(rec: &RunRecord) -> f64 {
    *rec.series.tissue_area.last().unwrap()
}

/// The paper's law moves A_T(21 d) of the square by a factor 2 with the step
/// (`experiments/concave-only-timestep.yaml`); this one does not move it.
#[test]
fn the_smooth_law_does_not_follow_the_time_step() {
    for (name, substrate) in [("square", square()), ("cross", cross())] {
        let (a, b) = (
            area(&solve(substrate.clone(), 2.0, 256, 0.8)),
            area(&solve(substrate, 2.0, 256, 0.2)),
        );
        // Measured: 1.5e-7 (square), 2.2e-6 (cross).
        let rel = (a - b).abs() / b;
        assert!(rel < 1e-5, "{name}: A_T {a} vs {b} ({rel:.1e})");
    }
}

/// Under grid refinement the differences of A_T(21 d) shrink (slowly: the cells beside a
/// corner see its curvature as about its angle over Δs, so they secrete at kf0 over a
/// width of a cell, an O(Δs) error).
#[test]
fn the_smooth_law_settles_under_grid_refinement() {
    for (name, substrate) in [("square", square()), ("cross", cross())] {
        let a: Vec<f64> = [256, 512, 1024]
            .into_iter()
            .map(|c| area(&solve(substrate.clone(), 2.0, c, 0.8)))
            .collect();
        let (d1, d2) = ((a[0] - a[1]).abs() / a[1], (a[1] - a[2]).abs() / a[2]);
        // Measured: square 1.6e-2, 1.1e-2; cross 3.0e-2, 6.8e-3.
        assert!(d2 < d1 && d2 < 1.5e-2, "{name}: {a:?}");
    }
}

/// A wider scale switches secretion off on more of the pore: A_T(21 d) falls as kappa0
/// grows, and as kappa0 → 0 it tends to the constant law's (straight sides secrete at
/// kf0/2, but the corners at once; measured on the square 0.553 at kappa0 = 0.03
/// against 0.56 for the constant law).
#[test]
fn the_answer_falls_with_kappa0_and_tends_to_the_constant_law() {
    let a: Vec<f64> = [0.125, 2.0, 32.0]
        .into_iter()
        .map(|k0| area(&solve(square(), k0, 256, 0.8)))
        .collect();
    // Measured at 256 cells: 0.538, 0.440, 0.311 mm²; the constant law 0.562.
    assert!(a[0] > a[1] && a[1] > a[2], "{a:?}");
    let mut constant = with_integrator(
        spec(square(), physics(1e-4, 0.1), Scheme::Kt, 256, 21.0, 7.0),
        Integrator::ImexSsp2,
    );
    constant.numerics.symmetry = true;
    let c = area(&run(&constant));
    assert!(
        (a[0] - c).abs() / c < 0.05,
        "kappa0 = 0.125: {} vs constant {c}",
        a[0]
    );
}

/// A circle of radius 0.5 has kappa = −2 everywhere: with kappa0 = 1 it secretes at kf0
/// everywhere, so the run is the constant law's to round-off, on both fronts.
#[test]
fn a_circle_beyond_the_scale_secretes_as_the_constant_law() {
    for front in [Front::Slope, Front::HamiltonJacobi] {
        let make = |p| {
            let mut s = spec(circle(0.5), p, Scheme::Kt, 64, 14.0, 7.0);
            s.numerics.front = front;
            run(&s)
        };
        let (a, b) = (make(smooth(1.0)), make(physics(1e-4, 0.1)));
        let (ra, rb) = (
            &a.snapshots.last().unwrap().r,
            &b.snapshots.last().unwrap().r,
        );
        let diff = ra
            .iter()
            .zip(rb)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        // The law returns kf0 exactly for kappa ≤ −kappa0, so the runs agree bitwise.
        assert_eq!(diff, 0.0, "{front:?}");
    }
}
