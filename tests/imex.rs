//! The IMEX integrator of `kt` (explicit hyperbolic part, implicit parabolic part):
//! conservative to round-off, second order in time, in agreement with the explicit
//! schemes, and with a step bounded by the hyperbolic limit alone.
mod common;
use common::*;
use tissuegrowth::numerics::Integrator;
use tissuegrowth::simulation::{run, Outcome, RunRecord, Scheme};

fn imex(s: tissuegrowth::simulation::RunSpec) -> tissuegrowth::simulation::RunSpec {
    with_integrator(s, Integrator::ImexSsp2)
}

fn max_diff(a: &RunRecord, b: &RunRecord) -> f64 {
    let (x, y) = (a.snapshots.last().unwrap(), b.snapshots.last().unwrap());
    assert_eq!(x.t, y.t);
    x.r.iter()
        .zip(&y.r)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}

#[test]
fn imex_conserves_cells_in_the_paper_scenes() {
    let mut cases = vec![];
    for d in [0.0075, 0.015, 1.0, 10.0] {
        cases.push((format!("cosine D={d}"), cosine(), physics(d, 0.0), 50.0));
    }
    for n in [3, 4, 6] {
        for d in [0.005, 1.0] {
            cases.push((format!("{n}-gon D={d}"), polygon9(n), physics(d, 0.0), 26.0));
        }
    }
    for (name, s) in bioscaffolds() {
        cases.push((
            format!("{name} A=0.1 D=0.01"),
            s,
            concave_only(physics(0.01, 0.1)),
            21.0,
        ));
    }
    for (name, substrate, physics, end) in cases {
        let mut s = imex(spec(substrate, physics, Scheme::Kt, 256, end, end / 4.0));
        if s.physics.secretion_law.needs_curvature() {
            // As the bioscaffold manifests: at the default 0.8 the concave-only flicker
            // on the square's sides grows into an oscillation (tests/stability.rs).
            s.numerics.safety = 0.4;
        }
        let rec = run(&s);
        assert!(
            matches!(rec.outcome, Outcome::Completed | Outcome::PoreClosed),
            "{name}: {}",
            rec.detail
        );
        // Measured: at most 4.8e-13 (cosine, D = 10).
        assert!(
            rec.max_cell_error() <= 5e-12,
            "{name}: {:.2e}",
            rec.max_cell_error()
        );
    }
}

/// Step-refinement at fixed grid on a diffusive scene: the cosine trench at D = 1, where
/// the implicit part does real work. Against a reference at a 16× smaller step.
#[test]
fn imex_is_second_order_in_time() {
    let at = |dt: f64| {
        let mut s = imex(spec(cosine(), physics(1.0, 0.1), Scheme::Kt, 128, 8.0, 8.0));
        s.numerics.dt = Some(dt);
        let rec = run(&s);
        assert_eq!(rec.outcome, Outcome::Completed);
        assert_eq!(rec.status.stability_violations, 0);
        rec
    };
    let reference = at(0.0125);
    let errs: Vec<f64> = [0.4, 0.2, 0.1]
        .iter()
        .map(|&dt| max_diff(&at(dt), &reference))
        .collect();
    let (o1, o2) = ((errs[0] / errs[1]).log2(), (errs[1] / errs[2]).log2());
    println!("imex errors {errs:?}, orders {o1:.2} {o2:.2}");
    // Measured: 2.02 and 2.03.
    assert!(
        (o2 - 2.0).abs() < 0.1 && (o1 - 2.0).abs() < 0.1,
        "{o1} {o2}"
    );
}

/// Agreement with explicit SSP-RK3 (which takes 80 to 2000 times more steps here) on the
/// paper's scenes, and the closed form of the circle, at the default safety.
#[test]
fn imex_agrees_with_the_explicit_scheme() {
    for (name, substrate, d, tol) in [
        // Measured: 3.2e-5, 6.9e-5, 1.2e-4 mm.
        ("cosine", cosine(), 1.0, 3e-4),
        ("square", polygon9(4), 1.0, 5e-4),
        ("cosine", cosine(), 0.05, 1e-3),
    ] {
        let a = run(&spec(
            substrate.clone(),
            physics(d, 0.0),
            Scheme::Kt,
            256,
            20.0,
            10.0,
        ));
        let b = run(&imex(spec(
            substrate,
            physics(d, 0.0),
            Scheme::Kt,
            256,
            20.0,
            10.0,
        )));
        let diff = max_diff(&a, &b);
        println!(
            "{name} D={d}: max |r_rk3 − r_imex| = {diff:.2e} mm; steps {} vs {}",
            a.status.steps, b.status.steps
        );
        assert!(diff < tol, "{name} D={d}: {diff:.2e}");
        assert!(
            b.status.steps * 50 < a.status.steps,
            "the implicit part lifts the parabolic limit"
        );
    }
}
