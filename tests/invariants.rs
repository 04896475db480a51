//! Invariants of the model that any correct discretisation keeps: flat trenches advance
//! at v0 and stay flat, mirror-symmetric shapes stay symmetric, constant secretion gives
//! dA_T/dt = kf N, and the two schemes converge to the same interface.
mod common;
use common::*;
use tissuegrowth::geometry::{Substrate, TrenchProfile};
use tissuegrowth::numerics::Integrator;
use tissuegrowth::simulation::{run, Outcome, RunRecord, Scheme};

fn flat() -> Substrate {
    Substrate::Trench(TrenchProfile::Flat {
        height: 1.5,
        period: TAU,
    })
}

fn schemes() -> Vec<(Scheme, Integrator)> {
    vec![
        (Scheme::Kt, Integrator::Euler),
        (Scheme::Kt, Integrator::SspRk2),
        (Scheme::Kt, Integrator::SspRk3),
        (Scheme::Fd, Integrator::Euler),
    ]
}

#[test]
fn flat_trench_advances_at_exactly_v0_and_stays_flat() {
    for (scheme, integrator) in schemes() {
        for d in [0.0, 0.01, 1.0] {
            let rec = run(&with_integrator(
                spec(flat(), physics(d, 0.0), scheme, 64, 20.0, 5.0),
                integrator,
            ));
            assert_eq!(rec.outcome, Outcome::Completed);
            // Exact up to the round-off of adding dt·v0 once per step.
            let tol = 4.0 * f64::EPSILON * rec.status.steps as f64 * 2.0;
            for s in &rec.snapshots {
                let want = 1.5 + 0.016 * s.t;
                let spread = s.r.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v))
                    - s.r.iter().fold(f64::INFINITY, |m, v| m.min(*v));
                assert!(
                    // Measured: at most 6.7e-16 (fd, D = 1; kt exactly 0).
                    spread <= 5e-15,
                    "{scheme:?} D={d}: no longer flat, spread {spread:e}"
                );
                for (h, rho) in s.r.iter().zip(&s.rho) {
                    assert!(
                        (h - want).abs() < tol,
                        "{scheme:?} D={d}: h {h} vs {want} at t={}",
                        s.t
                    );
                    assert!((rho - 0.016).abs() < 1e-13 * 0.016, "{scheme:?}: rho {rho}");
                }
                // Measured: at most 4.6e-14 (fd, D = 1).
                assert!(s.kappa.iter().all(|k| k.abs() < 4e-13));
            }
        }
    }
}

#[test]
fn flat_trench_with_depletion_follows_the_decaying_speed() {
    let a = 0.1;
    let rec = run(&spec(flat(), physics(0.01, a), Scheme::Kt, 128, 20.0, 5.0));
    for s in &rec.snapshots {
        let want = 1.5 + 0.016 * (1.0 - (-a * s.t).exp()) / a;
        let rho = 0.016 * (-a * s.t).exp();
        for (h, r) in s.r.iter().zip(&s.rho) {
            // SSP-RK3 integrating h_t = v0 e^{−At} with its adaptive step.
            // Measured: 3.5e-13.
            assert!((h - want).abs() < 3e-12, "h {h} vs {want}");
            assert!((r - rho).abs() < 1e-15, "rho {r} vs {rho}");
        }
    }
}

/// Largest |f(i) − f(mirror(i))| relative to max |f|, over every snapshot.
fn asymmetry(rec: &RunRecord, mirror: impl Fn(usize, usize) -> usize) -> f64 {
    let mut worst = 0.0f64;
    for s in &rec.snapshots {
        let n = s.r.len();
        for field in [&s.r, &s.rho] {
            let scale = field.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for i in 0..n {
                worst = worst.max((field[i] - field[mirror(i, n)]).abs() / scale);
            }
        }
    }
    worst
}

#[test]
fn mirror_symmetric_shapes_stay_symmetric_to_round_off() {
    let reflect = |i: usize, n: usize| n - 1 - i; // s -> period - s
    let about_y_axis = |i: usize, n: usize| (n / 2 + n - 1 - i) % n; // θ -> π − θ
    type Mirror<'a> = &'a dyn Fn(usize, usize) -> usize;
    let cases: Vec<(&str, Substrate, Mirror)> = vec![
        ("cosine trench", cosine(), &reflect),
        ("square pore", polygon9(4), &reflect),
        ("triangular pore", polygon9(3), &about_y_axis),
        ("hexagonal pore", polygon9(6), &reflect),
    ];
    for (name, substrate, mirror) in cases {
        for (scheme, integrator) in [
            (Scheme::Kt, Integrator::SspRk3),
            (Scheme::Fd, Integrator::Euler),
        ] {
            for d in [1e-4, 0.005] {
                let rec = run(&with_integrator(
                    spec(substrate.clone(), physics(d, 0.0), scheme, 128, 20.0, 5.0),
                    integrator,
                ));
                let a = asymmetry(&rec, mirror);
                // Measured: at most 1.3e-13 (cosine, fd, D = 1e-4).
                assert!(a < 1e-12, "{name} {scheme:?} D={d}: asymmetry {a:.2e}");
            }
        }
    }
}

/// With constant kf, dA_T/dt = kf N exactly, so at A = 0 A_T(t) = kf N0 t. For a trench
/// `h_t = kf eta` makes this hold to round-off; for a pore A_T = ½∫(R0² − R²) is not
/// linear in the state, so it holds to the time-integration error.
#[test]
fn tissue_area_grows_at_kf_times_cell_number() {
    for (name, substrate, tol) in [
        // Measured: 9.3e-16, 2.7e-9, 8.9e-10 (a pore's A_T is quadratic in R, so its
        // time integration errs; a trench's is linear).
        ("cosine", cosine(), 1e-14),
        ("square", polygon9(4), 2e-8),
        ("circle", circle(1.0), 5e-9),
    ] {
        let rec = run(&spec(
            substrate,
            physics(1e-3, 0.0),
            Scheme::Kt,
            256,
            20.0,
            5.0,
        ));
        assert_eq!(rec.outcome, Outcome::Completed);
        for (t, a) in rec.series.time.iter().zip(&rec.series.tissue_area) {
            let want = rec.n0 * t;
            assert!(
                (a - want).abs() <= tol * want.max(1e-300) + 1e-15,
                "{name}: A_T({t}) = {a} vs kf N0 t = {want}"
            );
        }
    }
}

/// The paper's own cross-check: both schemes give the same interface at intermediate D.
/// On the cosine trench before cusps form (t = 8.33 day), KT converges at about second
/// order and FD at first; their difference is FD's error and shrinks with the grid.
#[test]
fn kt_and_fd_agree_at_intermediate_diffusivity() {
    for d in [0.0075, 0.05] {
        let gap = |n: usize| {
            let kt = run(&spec(cosine(), physics(d, 0.0), Scheme::Kt, n, 8.33, 8.33));
            let fd = run(&spec(cosine(), physics(d, 0.0), Scheme::Fd, n, 8.33, 8.33));
            let (a, b) = (kt.snapshots.last().unwrap(), fd.snapshots.last().unwrap());
            let dh =
                a.r.iter()
                    .zip(&b.r)
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max);
            let drho = a
                .rho
                .iter()
                .zip(&b.rho)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            (dh, drho / 0.016)
        };
        let (coarse, fine) = (gap(256), gap(1024));
        println!("D={d}: max|h_kt − h_fd| = {:.2e} mm (256 cells), {:.2e} mm (1024); rho: {:.2e}, {:.2e} of rho0", coarse.0, fine.0, coarse.1, fine.1);
        // Stated tolerance: 3e-3 mm at 256 cells (0.6% of the cosine's amplitude), 5% in rho.
        assert!(coarse.0 < 3e-3 && coarse.1 < 5e-2, "{coarse:?}");
        assert!(
            fine.0 < 0.5 * coarse.0,
            "the schemes converge together: {coarse:?} -> {fine:?}"
        );
    }
}
