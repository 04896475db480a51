//! Runs that cannot finish say why, stop at the event, and keep what came before it.
mod common;
use common::*;
use tissuegrowth::numerics::Integrator;
use tissuegrowth::simulation::{run, Outcome, RunRecord, Scheme};

fn assert_kept_until_event(rec: &RunRecord) {
    let last = rec.series.time.last().copied().unwrap();
    assert!(
        last <= rec.outcome_time,
        "kept data ends at {last}, after the event at {}",
        rec.outcome_time
    );
    assert!(rec
        .snapshots
        .iter()
        .all(|s| s.rho.iter().chain(&s.r).all(|v| v.is_finite())));
    assert_eq!(rec.snapshots.len(), rec.series.time.len());
}

/// Forward Euler on explicit diffusion at twice its stability limit: the run reports the
/// violation and ends with a named failure instead of writing noise.
#[test]
fn forced_step_beyond_the_stability_limit_is_reported_and_detected() {
    let mut s = with_integrator(
        spec(cosine(), physics(1.0, 0.0), Scheme::Kt, 128, 10.0, 1.0),
        Integrator::Euler,
    );
    // Parabolic limit Δx²/(2D) with Δx = 2π/128: 1.2e-3 day.
    s.numerics.dt = Some(2.4e-3);
    let rec = run(&s);
    println!(
        "{} at {}: {}",
        rec.outcome.name(),
        rec.outcome_time,
        rec.detail
    );
    assert!(
        matches!(
            rec.outcome,
            Outcome::Oscillating
                | Outcome::NegativeDensity
                | Outcome::Unstable
                | Outcome::NonFinite
        ),
        "{}",
        rec.outcome.name()
    );
    assert!(rec.status.stability_violations > 0 && rec.status.stability_ratio_max > 1.5);
    assert!(rec.outcome_time < 10.0);
    assert_kept_until_event(&rec);
}

#[test]
fn forced_step_within_the_limit_runs_clean() {
    let mut s = spec(cosine(), physics(1.0, 0.0), Scheme::Kt, 128, 1.0, 0.5);
    s.numerics.dt = Some(1e-3);
    let rec = run(&s);
    assert_eq!(rec.outcome, Outcome::Completed);
    assert_eq!(rec.status.stability_violations, 0);
    assert_eq!(rec.status.steps, 1000);
}

#[test]
fn step_budget_ends_the_run_with_step_limit() {
    let mut s = spec(polygon9(4), physics(1.0, 0.0), Scheme::Kt, 128, 26.0, 2.6);
    s.numerics.max_steps = 500;
    let rec = run(&s);
    assert_eq!(rec.outcome, Outcome::StepLimit);
    assert_eq!(rec.status.steps, 500);
    assert!(rec.outcome_time > 0.0 && rec.outcome_time < 26.0);
    assert_kept_until_event(&rec);
}

/// The non-conservative scheme with the concave-only law piles cells into the corner
/// cells of a square pore without bound (the crowding term is explicit and nothing
/// carries cells out of a corner that only it may fill): the run must be stopped as
/// `unstable`, not reported as a pore that closed.
#[test]
fn fd_blow_up_in_a_cornered_pore_is_called_unstable() {
    let (_, square) = bioscaffolds()
        .into_iter()
        .find(|(n, _)| *n == "square")
        .unwrap();
    let mut s = spec(
        square,
        concave_only(physics(1e-4, 0.0)),
        Scheme::Fd,
        256,
        21.0,
        7.0,
    );
    // By default the drift in the cell number stops it first …
    let drift = run(&s);
    assert_eq!(drift.outcome, Outcome::NotConserved, "{}", drift.detail);
    // … and with that check relaxed, the blow-up itself is named.
    s.numerics.cell_error_limit = 1e3;
    let rec = run(&s);
    assert_eq!(rec.outcome, Outcome::Unstable, "{}", rec.detail);
    assert!(rec.outcome_time > drift.outcome_time);
    assert_kept_until_event(&rec);
    // The same scene on KT completes with cells conserved.
    let (_, square) = bioscaffolds()
        .into_iter()
        .find(|(n, _)| *n == "square")
        .unwrap();
    let kt = run(&spec(
        square,
        concave_only(physics(1e-4, 0.0)),
        Scheme::Kt,
        256,
        21.0,
        7.0,
    ));
    assert_eq!(kt.outcome, Outcome::Completed);
}

#[test]
fn cli_warns_about_a_forced_unstable_step_and_exits_1() {
    let dir = Scratch::new("outcome");
    let path = dir.write(
        "unstable.yaml",
        "geometry: {shape: cosine, mean: 2, amplitude: 0.5, wavenumber: 3}\n\
         physics: {diffusivity: 1}\n\
         numerics: {scheme: kt, integrator: euler, cells: 128, dt: 0.0024}\n\
         time: {end: 10, output_interval: 1}\n",
    );
    let out = dir.run(&path);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{text}");
    assert!(
        text.contains("WARNING") && text.contains("exceeded the stability limit"),
        "{text}"
    );
}
