//! Where methods fail, each failure detected and named instead of written as results
//! (the maps of `make stability` show the regions; these pin one point of each).
mod common;
use common::*;
use tissuegrowth::numerics::Integrator;
use tissuegrowth::simulation::{run, Outcome, RunRecord, RunSpec, Scheme};

fn with_safety(mut s: RunSpec, safety: f64) -> RunSpec {
    s.numerics.safety = safety;
    s
}

fn describe(rec: &RunRecord) -> String {
    format!(
        "{} at t = {:.4}: {}",
        rec.outcome.name(),
        rec.outcome_time,
        rec.detail
    )
}

/// The stored data end at the event and hold nothing the checks would have refused.
fn assert_clean_until(rec: &RunRecord) {
    assert!(rec.series.time.last().copied().unwrap() <= rec.outcome_time);
    assert!(rec
        .snapshots
        .iter()
        .all(|s| s.rho.iter().all(|v| v.is_finite() && *v >= 0.0)));
}

#[test]
fn explicit_diffusion_past_its_limit_is_caught_by_every_explicit_integrator() {
    for integrator in [Integrator::Euler, Integrator::SspRk2, Integrator::SspRk3] {
        let base = with_integrator(
            spec(cosine(), physics(1.0, 0.0), Scheme::Kt, 128, 5.0, 1.0),
            integrator,
        );
        let ok = run(&with_safety(base.clone(), 0.8));
        assert_eq!(ok.outcome, Outcome::Completed, "{}", describe(&ok));
        // At twice the (parabolic) limit the step amplifies the grid-scale mode.
        let bad = run(&with_safety(base, 2.0));
        assert!(
            matches!(
                bad.outcome,
                Outcome::Oscillating | Outcome::NegativeDensity | Outcome::Unstable
            ),
            "{integrator:?}: {}",
            describe(&bad)
        );
        assert!(bad.status.stability_violations > 0);
        assert!(bad.outcome_time < 5.0);
        assert_clean_until(&bad);
    }
}

#[test]
fn euler_past_the_hyperbolic_limit_is_caught_at_low_diffusivity() {
    let base = with_integrator(
        spec(cosine(), physics(1e-4, 0.0), Scheme::Kt, 128, 20.0, 5.0),
        Integrator::Euler,
    );
    assert_eq!(
        run(&with_safety(base.clone(), 1.0)).outcome,
        Outcome::Completed
    );
    let bad = run(&with_safety(base, 4.0));
    assert!(
        matches!(bad.outcome, Outcome::Oscillating | Outcome::NegativeDensity),
        "{}",
        describe(&bad)
    );
    assert_clean_until(&bad);
}

#[test]
fn fd_losing_cells_as_cusps_form_is_stopped_at_the_limit() {
    // The paper's finding at low D, turned into an outcome: the run ends when the cell
    // number is 1 % off (here the non-conservative upwinding at the cusps makes cells),
    // keeping the data from before.
    let rec = run(&spec(
        cosine(),
        physics(1e-4, 0.0),
        Scheme::Fd,
        256,
        50.0,
        1.0,
    ));
    assert_eq!(rec.outcome, Outcome::NotConserved, "{}", describe(&rec));
    assert!(
        rec.detail.contains("% of the cells (limit 1 %)"),
        "{}",
        rec.detail
    );
    assert!(rec.outcome_time > 1.0 && rec.outcome_time < 50.0);
    assert!(rec.series.cell_error.iter().all(|e| *e <= 0.01));
    // kt on the same scene keeps every cell.
    let kt = run(&spec(
        cosine(),
        physics(1e-4, 0.0),
        Scheme::Kt,
        256,
        50.0,
        1.0,
    ));
    assert_eq!(kt.outcome, Outcome::Completed);
}

#[test]
fn the_cell_error_limit_is_the_users_to_set() {
    // To day 20: later the cusps make fd oscillate (the map's next failure).
    let mut s = spec(cosine(), physics(1e-4, 0.0), Scheme::Fd, 256, 20.0, 1.0);
    s.numerics.cell_error_limit = 0.5;
    let rec = run(&s);
    assert_eq!(rec.outcome, Outcome::Completed, "{}", describe(&rec));
    assert!(rec.max_cell_error() > 0.01);
}

#[test]
fn imex_on_a_coarse_grid_at_high_diffusivity_is_caught_oscillating() {
    // IMEX-SSP2 steps at the hyperbolic limit; on 32 cells at D = 1 that is ~2 days, and
    // the explicit crowding term, taken with the implicitly diffused state, zigzags.
    let coarse = with_integrator(
        spec(cosine(), physics(1.0, 0.0), Scheme::Kt, 32, 20.0, 5.0),
        Integrator::ImexSsp2,
    );
    let rec = run(&with_safety(coarse, 0.5));
    assert_eq!(rec.outcome, Outcome::Oscillating, "{}", describe(&rec));
    assert_clean_until(&rec);
    let fine = with_integrator(
        spec(cosine(), physics(1.0, 0.0), Scheme::Kt, 128, 20.0, 5.0),
        Integrator::ImexSsp2,
    );
    assert_eq!(run(&fine).outcome, Outcome::Completed);
}

/// The Hamilton–Jacobi front's coarse-grid failure reaches lower D than the slope
/// front's (the map, IMEX-SSP2 + MC on 32 cells at the default step: it oscillates from
/// D = 0.1, the slope front at D = 1 only; at 1.25 × the limit from D = 0.01 against 0.1);
/// from 128 cells it completes at every D and step of the map up to 2 × the limit.
#[test]
fn hamilton_jacobi_imex_on_a_coarse_grid_is_caught_oscillating_from_lower_diffusivity() {
    let make = |front, cells| {
        let mut s = with_integrator(
            spec(cosine(), physics(0.1, 0.0), Scheme::Kt, cells, 20.0, 5.0),
            Integrator::ImexSsp2,
        );
        s.numerics.front = front;
        s.numerics.limiter = tissuegrowth::numerics::reconstruction::Limiter::Mc;
        run(&s)
    };
    let hj = make(tissuegrowth::numerics::Front::HamiltonJacobi, 32);
    assert_eq!(hj.outcome, Outcome::Oscillating, "{}", describe(&hj));
    assert_clean_until(&hj);
    let slope = make(tissuegrowth::numerics::Front::Slope, 32);
    assert_eq!(slope.outcome, Outcome::Completed, "{}", describe(&slope));
    let fine = make(tissuegrowth::numerics::Front::HamiltonJacobi, 128);
    assert_eq!(fine.outcome, Outcome::Completed, "{}", describe(&fine));
}

#[test]
fn concave_only_flicker_on_straight_sides_is_reported_and_absent_on_a_circle() {
    let (_, square) = bioscaffolds().remove(2);
    let rec = run(&spec(
        square,
        concave_only(physics(1e-4, 0.1)),
        Scheme::Kt,
        256,
        7.0,
        7.0,
    ));
    assert!(
        rec.status.flicker_max > 0.5,
        "flicker {}",
        rec.status.flicker_max
    );
    assert!(rec.status.flicker_time.is_some_and(|t| t < 7.0));
    let circle = run(&spec(
        circle(0.5),
        concave_only(physics(1e-4, 0.1)),
        Scheme::Kt,
        256,
        7.0,
        7.0,
    ));
    assert_eq!(circle.status.flicker_max, 0.0);
    assert!(circle.status.flicker_time.is_none());
}

#[test]
fn cli_warns_about_flicker_and_a_step_past_the_limit() {
    let dir = Scratch::new("stability");
    let path = dir.write(
        "square.yaml",
        "geometry: {shape: square, side: 1}\n\
         physics: {secretion_law: concave-only, diffusivity: 0.0001, depletion_rate: 0.1}\n\
         numerics: {scheme: kt, cells: 256, safety: 1.5}\n\
         time: {end: 7, output_interval: 7}\n",
    );
    let out = dir.run(&path);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("WARNING      the concave-only law flickers"),
        "{text}"
    );
    assert!(text.contains("exceeded the stability limit"), "{text}");
}
