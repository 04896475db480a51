//! `scheme: auto` meets its tolerance: the true interface-position error of what it
//! returns, against the closed form or a much finer reference, is within the tolerance.
mod common;
use common::*;
use tissuegrowth::experiment::parse_manifest;
use tissuegrowth::numerics::Integrator;
use tissuegrowth::simulation::{run, Numerics, RunRecord, RunSpec, Scheme};

/// Largest |r − r_ref| over the cells and the outputs (the tolerance bounds the maximum
/// interface error); the reference interpolated (periodic, linear) to the run's cell
/// centres.
fn true_error(rec: &RunRecord, reference: &dyn Fn(usize, f64) -> f64) -> f64 {
    let mut worst: f64 = 0.0;
    for (k, snap) in rec.snapshots.iter().enumerate() {
        let n = snap.r.len();
        for (i, r) in snap.r.iter().enumerate() {
            worst = worst.max((r - reference(k, (i as f64 + 0.5) / n as f64)).abs());
        }
    }
    worst
}

fn interpolate(values: &[f64], u: f64) -> f64 {
    // `values` at cell centres (j + ½)/m of [0, 1), periodic.
    let m = values.len();
    let x = (u * m as f64 - 0.5).rem_euclid(m as f64);
    let j = x.floor() as usize % m;
    let w = x - x.floor();
    values[j] + w * (values[(j + 1) % m] - values[j])
}

fn auto(mut s: RunSpec, tolerance: f64) -> RunSpec {
    s.numerics = Numerics::auto(tolerance);
    s
}

#[test]
fn auto_meets_its_tolerance_in_three_scenes() {
    // The circle against its closed form.
    for tolerance in [1e-3, 1e-4] {
        let (r0, a, t_end) = (1.0, 0.1, 20.0);
        let s = auto(
            spec(circle(r0), physics(0.01, a), Scheme::Kt, 8, t_end, 5.0),
            tolerance,
        );
        let rec = run(&s);
        let times: Vec<f64> = rec.snapshots.iter().map(|s| s.t).collect();
        let exact = |k: usize, _u: f64| {
            let t = times[k];
            r0 * (1.0 - 2.0 * 0.016 / r0 * (1.0 - (-a * t).exp()) / a).sqrt()
        };
        let info = rec.auto.clone().expect("auto info");
        let err = true_error(&rec, &exact);
        println!(
            "circle  tol {tolerance:.0e}: {} est {:.2e} true {err:.2e}",
            info.choice, info.error_estimate
        );
        assert!(info.met && err <= tolerance, "circle: {err:.2e}");
    }
    // The cosine trench and the square pore against references at least 4 times finer
    // than what auto picks at this tolerance (on the Hamilton–Jacobi front, as auto).
    // Measured (largest over cells and outputs; auto revision 5, revision 2 of the
    // Hamilton–Jacobi front, 2026-12-25): cosine 528 cells, estimate 1.38e-4, true 8.05e-5
    // mm; square 512 cells, 2.19e-4 and 5.98e-5; cosine D = 1, 528 cells, 2.06e-4 and
    // 1.52e-4 mm (revision 1 of the front, auto revision 4: 2.8e-4 and 1.6e-4, 2.6e-4 and
    // 8.6e-5, 3.6e-4 and 3.1e-4).
    let tolerance = 1e-3;
    for (name, substrate, d, end, reference_cells) in [
        ("cosine", cosine(), 0.0075, 25.0, 4224),
        ("square", polygon9(4), 0.005, 13.0, 4096),
        ("cosine D=1", cosine(), 1.0, 50.0, 4224),
    ] {
        let mut fine = with_integrator(
            spec(
                substrate.clone(),
                physics(d, 0.0),
                Scheme::Kt,
                reference_cells,
                end,
                end / 2.0,
            ),
            Integrator::ImexSsp2,
        );
        fine.numerics.symmetry = true;
        fine.numerics.front = tissuegrowth::numerics::Front::HamiltonJacobi;
        let reference = run(&fine);
        let rec = run(&auto(
            spec(substrate, physics(d, 0.0), Scheme::Kt, 8, end, end / 2.0),
            tolerance,
        ));
        let info = rec.auto.clone().expect("auto info");
        let err = true_error(&rec, &|k, u| interpolate(&reference.snapshots[k].r, u));
        println!(
            "{name}  tol {tolerance:.0e}: {} est {:.2e} true {err:.2e} ({:.3} s)",
            info.choice, info.error_estimate, rec.wall_seconds
        );
        assert!(info.met, "{name}: {}", info.ladder);
        assert!(
            rec.numerics.cells * 4 <= reference_cells,
            "{name}: the reference is too close"
        );
        assert!(
            err <= tolerance,
            "{name}: true error {err:.2e} > {tolerance:.0e}"
        );
        assert_eq!(rec.numerics.integrator, Integrator::ImexSsp2);
    }
}

/// Auto's estimate covers the time error of the step it returns: at D = 1e-5 the cosine's
/// interface depends on the step at the 1e-4 mm level (MC limiter, Hamilton–Jacobi
/// front), which the grid ladder alone under-estimated (measured before the time check:
/// estimate 2.14e-4 mm against a true error of 2.29e-4 at 2112 cells, safety 0.8). With
/// the time check on the same grid (auto revision 3): the same grid at safety 0.4,
/// estimate 3.67e-4 (space 2.15e-4, time 1.52e-4) against a true error of 2.13e-4. With
/// the time check from the grid below (revision 4): the 2112-cell solve at safety 0.8 is
/// returned, its time error taken as 1056 cells' from safety 0.8 to 0.4 (whose step is
/// 2112's): estimate 5.70e-4 (space 2.14e-4, time 3.56e-4) against a true error of
/// 2.27e-4 (revision 1 of the front; on revision 2, auto revision 5, 2026-12-25: 2112
/// cells, estimate 4.11e-4 with time 1.60e-4, true error 1.53e-4; auto revision 6, whose
/// ladder there is SSP-RK3's and accepts the first-order bound within the tolerance: 528
/// cells, estimate 7.49e-4 with time 1.0e-5, true error 5.96e-4). The reference is 4 ×
/// finer at an eighth of the step (its own time error, against half that step again,
/// 2e-5 mm).
#[test]
fn auto_estimate_covers_the_time_error_of_its_step() {
    let (d, end, reference_cells) = (1e-5, 10.0, 8448);
    let mut fine = with_integrator(
        spec(
            cosine(),
            physics(d, 0.0),
            Scheme::Kt,
            reference_cells,
            end,
            2.0,
        ),
        Integrator::ImexSsp2,
    );
    fine.numerics.symmetry = true;
    fine.numerics.front = tissuegrowth::numerics::Front::HamiltonJacobi;
    fine.numerics.limiter = tissuegrowth::numerics::reconstruction::Limiter::Mc;
    fine.numerics.safety = 0.1;
    let reference = run(&fine);
    let rec = run(&auto(
        spec(cosine(), physics(d, 0.0), Scheme::Kt, 8, end, 2.0),
        1e-3,
    ));
    let info = rec.auto.clone().expect("auto info");
    let err = true_error(&rec, &|k, u| interpolate(&reference.snapshots[k].r, u));
    println!(
        "cosine D=1e-5: {} est {:.2e} true {err:.2e}; {}",
        info.choice, info.error_estimate, info.reason
    );
    assert!(rec.numerics.cells * 4 <= reference_cells);
    assert!(info.met && info.reason.contains("time: max |r(dt) - r(dt/2)|"));
    // The returned solve is the one at the ladder's step, its time error measured on the
    // grid below at half the step (that is, at this grid's step).
    assert_eq!(rec.numerics.safety, 0.8);
    let below = format!("on {} cells at safety 0.4", rec.numerics.cells / 2);
    assert!(info.reason.contains(&below), "{}", info.reason);
    assert!(
        err <= info.error_estimate,
        "true error {err:.2e} above the estimate {:.2e}",
        info.error_estimate
    );
}

/// Where both integrators fail on a coarse grid, auto refines: started from 32 cells,
/// the triangle at D = 0.005 (closing near 26 days) is tried on 33 (the cheapest of
/// [32, 64) once reduced), where the Hamilton–Jacobi front oscillates with IMEX-SSP2 and
/// with SSP-RK3; from 66 cells it completes and meets the tolerance (on 1056). (Revision
/// 1 of the front failed both ways on the cosine at D = 1 on 33 cells; revision 2's
/// SSP-RK3 completes there.)
#[test]
fn auto_refines_past_a_grid_where_both_integrators_fail() {
    let mut s = auto(
        spec(polygon9(3), physics(0.005, 0.0), Scheme::Kt, 8, 26.0, 13.0),
        1e-3,
    );
    s.numerics.cells = 32;
    let rec = run(&s);
    let info = rec.auto.clone().expect("auto info");
    println!("{}\n{}", info.ladder, info.reason);
    assert!(
        info.ladder.starts_with("33:imex-ssp2:oscillating"),
        "{}",
        info.ladder
    );
    assert!(
        info.ladder.contains("33:ssp-rk3:oscillating"),
        "{}",
        info.ladder
    );
    assert!(info.met, "{}", info.ladder);
    assert_eq!(rec.outcome.name(), "completed");
    assert_eq!(rec.numerics.integrator, Integrator::ImexSsp2);
    assert!(info
        .reason
        .contains("ssp-rk3 ended `oscillating` at 33 cells, so imex-ssp2 from 66 cells"));
}

#[test]
fn auto_declines_the_concave_only_law_on_straight_sides() {
    // The square flickers (its result follows the step), the circle does not.
    for (name, substrate, met) in [
        ("square", polygon9(4), false),
        ("circle", circle(0.5), true),
    ] {
        let rec = run(&auto(
            spec(
                substrate,
                concave_only(physics(1e-4, 0.1)),
                Scheme::Kt,
                8,
                7.0,
                7.0,
            ),
            1e-3,
        ));
        let info = rec.auto.clone().expect("auto info");
        println!("{name}: {} | {}", info.ladder, info.reason);
        assert_eq!(info.met, met, "{name}");
        assert_eq!(info.reason.contains("flickers"), !met, "{name}");
        if !met {
            assert!(
                info.error_estimate.is_nan() && !info.ladder.contains(' '),
                "{name}: one solve"
            );
        }
    }
}

#[test]
fn auto_manifests_give_a_tolerance_and_nothing_it_chooses() {
    let ok = parse_manifest(
        "geometry: {shape: square, perimeter: 9}\nphysics: {diffusivity: 0.005}\nnumerics: {scheme: auto, tolerance: 1e-3}\ntime: {end: 1}\n",
        "m.yaml",
    )
    .unwrap();
    assert_eq!(ok.runs[0].spec.numerics.scheme.tolerance(), Some(1e-3));
    for (numerics, key, says) in [
        ("{scheme: auto}", "numerics.tolerance", "needs `tolerance`"),
        (
            "{scheme: auto, tolerance: 1e-3, cells: 256}",
            "numerics.cells",
            "chosen by `scheme: auto`",
        ),
        (
            "{scheme: auto, tolerance: 1e-3, integrator: euler}",
            "numerics.integrator",
            "chosen by",
        ),
        (
            "{scheme: kt, cells: 64, tolerance: 1e-3}",
            "numerics.tolerance",
            "applies to `scheme: auto` only",
        ),
        ("{scheme: auto, tolerance: -1}", "numerics.tolerance", ""),
        (
            "{scheme: auto, tolerance: 1e-3, time_tolerance: 1e-4}",
            "numerics.time_tolerance",
            "chosen by",
        ),
        (
            "{scheme: auto, tolerance: 1e-3, front: slope}",
            "numerics.front",
            "chosen by",
        ),
    ] {
        let text = format!("geometry: {{shape: square, perimeter: 9}}\nphysics: {{diffusivity: 0.005}}\nnumerics: {numerics}\ntime: {{end: 1}}\n");
        let e = parse_manifest(&text, "m.yaml").unwrap_err();
        assert_eq!(e.key, key, "{numerics}: {e}");
        assert!(e.to_string().contains(says), "{numerics}: {e}");
        // A key that is there is located; a missing one has no line to point at.
        assert_eq!(
            e.position.is_some(),
            numerics.contains(&key[9..]),
            "{numerics}: {e}"
        );
    }
}
