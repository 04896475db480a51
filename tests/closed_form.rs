//! Circular pore with uniform cells: R(t) and rho(t) against the closed form of
//! `../shared/model-notes.md` (paper Eqs. `mcf-circle`, `calibration1`):
//! R(t) = R0 sqrt(1 − 2 (v0/R0)(1 − e^{−At})/A), rho = N0 e^{−At} / (2π R).
mod common;
use common::*;
use tissuegrowth::numerics::Integrator;
use tissuegrowth::simulation::{run, Outcome, RunRecord, RunSpec, Scheme, TimeSpec};

const R0: f64 = 1.0;
const V0: f64 = 0.016;

fn exact_radius(a: f64, t: f64) -> f64 {
    let decayed = if a == 0.0 {
        t
    } else {
        (1.0 - (-a * t).exp()) / a
    };
    R0 * (1.0 - 2.0 * V0 / R0 * decayed).sqrt()
}

/// Largest relative error of R and of rho over the output times.
fn errors(rec: &RunRecord, a: f64) -> (f64, f64) {
    let (mut er, mut ep) = (0.0f64, 0.0f64);
    for snap in &rec.snapshots {
        let r = exact_radius(a, snap.t);
        let rho = V0 * R0 * (-a * snap.t).exp() / r;
        for (rn, pn) in snap.r.iter().zip(&snap.rho) {
            er = er.max((rn - r).abs() / r);
            ep = ep.max((pn - rho).abs() / rho);
        }
    }
    (er, ep)
}

fn circle_spec(scheme: Scheme, integrator: Integrator, cells: usize, d: f64, a: f64) -> RunSpec {
    let mut s = spec(circle(R0), physics(d, a), scheme, cells, 25.0, 5.0);
    s.numerics.integrator = integrator;
    s
}

/// Observed order from errors on grids refined by 2, at a fixed Courant number: the step
/// is halved with the cell width (5/16 day at 32 cells), as a refinement study does. The
/// uniform circle has no spatial error, so the order seen is the time integrator's.
fn observed_order(
    scheme: Scheme,
    integrator: Integrator,
    a: f64,
    grids: &[usize],
) -> (Vec<f64>, f64) {
    let errs: Vec<f64> = grids
        .iter()
        .map(|&n| {
            let mut s = circle_spec(scheme, integrator, n, 1e-4, a);
            s.numerics.dt = Some(5.0 / 16.0 * 32.0 / n as f64);
            let rec = run(&s);
            assert_eq!(rec.outcome, Outcome::Completed);
            assert_eq!(
                rec.status.stability_violations, 0,
                "the refinement steps stay stable"
            );
            let (er, ep) = errors(&rec, a);
            er.max(ep)
        })
        .collect();
    let k = errs.len() - 1;
    let order = (errs[k - 1] / errs[k]).log2();
    (errs, order)
}

#[test]
fn kt_converges_to_the_closed_form_at_the_integrator_order() {
    for a in [0.0, 0.1] {
        for (integrator, expected, grids) in [
            (Integrator::Euler, 1.0, [32, 64, 128]),
            (Integrator::SspRk2, 2.0, [32, 64, 128]),
            (Integrator::SspRk3, 3.0, [16, 32, 64]),
            (Integrator::ImexSsp2, 2.0, [32, 64, 128]),
        ] {
            let (errs, order) = observed_order(Scheme::Kt, integrator, a, &grids);
            println!(
                "kt {:8} A={a}: errors {errs:?}, observed order {order:.2}",
                integrator.name()
            );
            // At A = 0, R' = −c/R happens to make Heun's local error O(dt⁴): SSP-RK2 is
            // third order there. At A > 0 every method shows its own order. IMEX's
            // explicit part is the same Heun method (its implicit part is idle on a
            // uniform circle).
            let heun = matches!(integrator, Integrator::SspRk2 | Integrator::ImexSsp2);
            let expected = if a == 0.0 && heun { 3.0 } else { expected };
            // Measured: at most 0.009 off (SSP-RK3, A = 0.1: 3.009).
            assert!(
                (order - expected).abs() < 0.05,
                "observed order {order} for {integrator:?}, expected {expected}"
            );
        }
    }
    // The stated accuracy of the default configuration (SSP-RK3, adaptive step, 256
    // cells): 4.3e-8 measured.
    let (er, ep) = errors(
        &run(&circle_spec(Scheme::Kt, Integrator::SspRk3, 256, 1e-4, 0.1)),
        0.1,
    );
    assert!(
        er < 1e-7 && ep < 1e-7,
        "R error {er:.2e}, rho error {ep:.2e}"
    );
}

#[test]
fn fd_converges_to_the_closed_form_at_first_order() {
    for a in [0.0, 0.1] {
        let (errs, order) = observed_order(Scheme::Fd, Integrator::Euler, a, &[32, 64, 128]);
        println!("fd A={a}: errors {errs:?}, observed order {order:.2}");
        // Measured: 0.975 (A = 0).
        assert!((order - 1.0).abs() < 0.1, "observed order {order}");
    }
}

/// Rotation symmetry makes the solution independent of D: every D gives the same
/// interface and density to round-off, and KT stays within its stated closed-form error.
#[test]
fn circle_solution_does_not_depend_on_diffusivity() {
    for scheme in [Scheme::Kt, Scheme::Fd] {
        for a in [0.0, 0.1] {
            let reference = run(&circle_spec(scheme, Integrator::SspRk3, 64, 0.0, a));
            for d in [1e-4, 0.0075, 1.0] {
                let rec = run(&circle_spec(scheme, Integrator::SspRk3, 64, d, a));
                let last = rec.snapshots.last().unwrap();
                let base = reference.snapshots.last().unwrap();
                assert_eq!(last.t, base.t);
                for (x, y) in last
                    .r
                    .iter()
                    .zip(&base.r)
                    .chain(last.rho.iter().zip(&base.rho))
                {
                    // Different D takes different steps (the parabolic limit), so KT
                    // agrees to its time-integration error, FD (whose step ignores D) to round-off.
                    let tol = if scheme == Scheme::Kt { 1e-5 } else { 1e-12 };
                    assert!(
                        (x - y).abs() <= tol * y.abs(),
                        "{scheme:?} D={d} A={a}: {x} vs {y}"
                    );
                }
            }
            if scheme == Scheme::Kt {
                let (er, ep) = errors(&reference, a);
                assert!(er < 1e-5 && ep < 1e-5, "A={a}: {er:.2e} {ep:.2e}");
            }
        }
    }
}

/// With A = 0 the pore closes at t_c = R0/(2 v0) = 31.25 days; the run must stop there
/// with `pore_closed`, not run on into NaNs.
#[test]
fn circular_pore_closes_at_the_closed_form_time() {
    let mut s = spec(circle(R0), physics(1e-4, 0.0), Scheme::Kt, 64, 40.0, 5.0);
    s.time = TimeSpec::every(40.0, 5.0);
    let rec = run(&s);
    assert_eq!(rec.outcome, Outcome::PoreClosed, "{}", rec.detail);
    let tc = R0 / (2.0 * V0);
    // Measured: 1.2e-6 t_c (the closure fraction 1e-3 of R0 is reached 1e-6 t_c before
    // t_c). At 1e-3 t_c, as this was, a closure fraction 30× too large passed.
    assert!(
        (rec.outcome_time - tc).abs() < 1e-5 * tc,
        "closed at {} vs {tc}",
        rec.outcome_time
    );
    // Everything up to the event is kept: snapshots at 0, 5, …, 30 and the last good state.
    assert_eq!(rec.snapshots.len(), 8);
    assert!(rec
        .snapshots
        .iter()
        .all(|s| s.rho.iter().all(|r| r.is_finite())));
}
