//! Time-error control by step doubling (`numerics.time_tolerance`): the stability-limited
//! step of IMEX-SSP2 leaves a time error in L(100) of the cosine at D = 1 of 5e-5 mm; the
//! controlled step brings it within 1e-6 of the time-converged value, and every half step
//! conserves cells as the scheme does.
mod common;
use common::*;
use tissuegrowth::numerics::{Front, Integrator};
use tissuegrowth::simulation::{run, Outcome, RunRecord, Scheme};

fn cosine_d1(integrator: Integrator, safety: f64, time_tolerance: Option<f64>) -> RunRecord {
    let mut s = with_integrator(
        spec(cosine(), physics(1.0, 0.0), Scheme::Kt, 256, 100.0, 10.0),
        integrator,
    );
    s.numerics.front = Front::HamiltonJacobi;
    s.numerics.symmetry = true;
    s.numerics.safety = safety;
    s.numerics.time_tolerance = time_tolerance;
    let rec = run(&s);
    assert_eq!(rec.outcome, Outcome::Completed, "{}", rec.detail);
    rec
}

fn final_length(rec: &RunRecord) -> f64 {
    *rec.series.length.last().unwrap()
}

#[test]
fn the_controlled_step_meets_the_time_error_target() {
    // The time-converged value on this grid: SSP-RK3 at a fifth of its limit (at a tenth
    // and a twentieth it moves by 1e-13).
    let converged = final_length(&cosine_d1(Integrator::SspRk3, 0.2, None));
    let plain = cosine_d1(Integrator::ImexSsp2, 0.8, None);
    let controlled = cosine_d1(Integrator::ImexSsp2, 0.8, Some(3e-4));
    let (e_plain, e_controlled) = (
        (final_length(&plain) - converged).abs(),
        (final_length(&controlled) - converged).abs(),
    );
    // Measured: 5.2e-5 mm in 281 steps without control, 5.5e-7 mm in 5883 steps with it.
    assert!(e_plain > 1e-5, "{e_plain:.2e}");
    assert!(e_controlled < 1e-6, "{e_controlled:.2e}");
    assert!(controlled.status.steps > 5 * plain.status.steps);
    // Each accepted step is two half steps of the scheme: cells stay at round-off.
    assert!(
        controlled.max_cell_error() < 1e-12,
        "{:.1e}",
        controlled.max_cell_error()
    );
}

/// A tighter tolerance gives a smaller error.
#[test]
fn a_tighter_time_tolerance_gives_a_smaller_time_error() {
    let reference = final_length(&cosine_d1(Integrator::SspRk3, 0.2, None));
    let err =
        |tol| (final_length(&cosine_d1(Integrator::ImexSsp2, 0.8, Some(tol))) - reference).abs();
    let (loose, tight) = (err(1e-3), err(2e-4));
    // Measured: 1.3e-5 and 2.4e-7 mm.
    assert!(tight < 0.1 * loose, "{loose:.2e} vs {tight:.2e}");
}

/// A tolerance below round-off cannot be met: the controller steps at its floor (a
/// 1e-12 fraction of the run) instead of shrinking the step for ever, and the run ends
/// at its step budget.
#[test]
fn a_tolerance_below_round_off_steps_at_the_floor() {
    let mut s = with_integrator(
        spec(cosine(), physics(1.0, 0.0), Scheme::Kt, 32, 1.0, 1.0),
        Integrator::SspRk3,
    );
    s.numerics.time_tolerance = Some(1e-30);
    s.numerics.max_steps = 200;
    let rec = run(&s);
    assert_eq!(rec.outcome, Outcome::StepLimit, "{}", rec.detail);
    assert!(
        rec.status.dt_min >= 1e-12,
        "dt fell to {:e}",
        rec.status.dt_min
    );
}
