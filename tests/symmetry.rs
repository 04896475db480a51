//! Symmetry reductions (`numerics.symmetry: true`): a scene that repeats itself is
//! solved on one sector with periodic ends and repeated, and with `kt` on half of it,
//! between two mirror lines, and reflected; the output is the whole interface, the same
//! datasets, and agrees with the full solve to round-off.
mod common;
use common::*;
use tissuegrowth::geometry::{PoreShape, Substrate};
use tissuegrowth::numerics::reconstruction::Limiter;
use tissuegrowth::numerics::Integrator;
use tissuegrowth::simulation::{
    run, symmetry_copies, symmetry_reduction, RunRecord, RunSpec, Scheme,
};

fn reduced(mut s: RunSpec) -> RunSpec {
    s.numerics.symmetry = true;
    s
}

/// Largest difference between two records over every output and field, relative to
/// the field's own scale.
fn compare(name: &str, full: &RunRecord, red: &RunRecord) {
    assert_eq!(full.outcome, red.outcome, "{name}");
    assert!(
        // Measured: at most 1.3e-14 (the closing triangle on 192 cells).
        (full.outcome_time - red.outcome_time).abs() <= 1e-13 * full.outcome_time.max(1.0),
        "{name}: outcome at {} vs {}",
        full.outcome_time,
        red.outcome_time
    );
    assert_eq!(full.snapshots.len(), red.snapshots.len(), "{name}");
    assert_eq!(full.status.steps, red.status.steps, "{name}: same steps");
    let mut worst = 0.0f64;
    for (a, b) in full.snapshots.iter().zip(&red.snapshots) {
        for (u, v) in [
            (&a.x, &b.x),
            (&a.y, &b.y),
            (&a.r, &b.r),
            (&a.rho, &b.rho),
            (&a.eta, &b.eta),
        ] {
            assert_eq!(u.len(), v.len(), "{name}: whole interface");
            let scale = u.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
            for (p, q) in u.iter().zip(v) {
                worst = worst.max((p - q).abs() / scale);
            }
        }
    }
    for (u, v) in [
        (&full.series.n, &red.series.n),
        (&full.series.length, &red.series.length),
        (&full.series.tissue_area, &red.series.tissue_area),
    ] {
        let scale = u.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
        for (p, q) in u.iter().zip(v) {
            worst = worst.max((p - q).abs() / scale);
        }
    }
    println!(
        "{name:32} {:>12} steps {:>6}  largest relative difference {worst:.1e}  ({:.3} s → {:.3} s)",
        red.outcome.name(),
        red.status.steps,
        full.wall_seconds,
        red.wall_seconds
    );
    // Measured: at most 7.5e-14 where the pore stays open; 2.3e-10 in the last state a
    // closing triangle keeps before its event (1.5e-12 in the outputs before it).
    let bound = if full.outcome.name() == "pore_closed" {
        1e-9
    } else {
        5e-13
    };
    assert!(
        worst < bound,
        "{name}: reduced and full differ by {worst:.2e}"
    );
}

/// A bioscaffold pore as the paper's manifests run it: concave-only law, IMEX, 256 cells.
fn bioscaffold(substrate: Substrate) -> RunSpec {
    with_integrator(
        spec(
            substrate,
            concave_only(physics(1e-4, 0.1)),
            Scheme::Kt,
            256,
            21.0,
            7.0,
        ),
        Integrator::ImexSsp2,
    )
}

#[test]
fn reduced_solves_agree_with_full_solves_in_the_paper_scenes() {
    let cases: Vec<(&str, RunSpec, usize)> = vec![
        (
            "cosine k=3 D=0.0075 (kt)",
            spec(cosine(), physics(0.0075, 0.0), Scheme::Kt, 384, 25.0, 5.0),
            6,
        ),
        (
            "cosine k=3 D=0.0075 (fd)",
            spec(cosine(), physics(0.0075, 0.0), Scheme::Fd, 384, 10.0, 5.0),
            3,
        ),
        (
            "square D=0.005 (kt)",
            spec(polygon9(4), physics(0.005, 0.0), Scheme::Kt, 256, 13.0, 6.5),
            8,
        ),
        (
            "hexagon D=1e-4 (imex)",
            with_integrator(
                spec(polygon9(6), physics(1e-4, 0.0), Scheme::Kt, 384, 26.0, 2.6),
                Integrator::ImexSsp2,
            ),
            12,
        ),
        (
            "triangle D=0.005, closes (kt)",
            spec(polygon9(3), physics(0.005, 0.0), Scheme::Kt, 192, 30.0, 2.6),
            6,
        ),
        (
            // 22 solved cells: the oscillation check must not compare the two ends of a
            // mirror sector as neighbours (it once stopped this run as `oscillating`).
            "triangle 132 cells, closes (imex+mc)",
            {
                let mut s = with_integrator(
                    spec(polygon9(3), physics(0.005, 0.0), Scheme::Kt, 132, 30.0, 1.0),
                    Integrator::ImexSsp2,
                );
                s.numerics.limiter = Limiter::Mc;
                s
            },
            6,
        ),
        (
            "circle A=0.1 D=0.01 (kt)",
            spec(circle(1.0), physics(0.01, 0.1), Scheme::Kt, 256, 20.0, 5.0),
            32,
        ),
        (
            "cross, concave-only (imex)",
            bioscaffold(Substrate::Pore(PoreShape::cross(0.75, 0.5).unwrap())),
            8,
        ),
        (
            // Mirror only, about the vertical: the solved half starts a quarter turn on.
            "semicircle, concave-only (imex)",
            bioscaffold(Substrate::Pore(PoreShape::semicircle(0.75))),
            2,
        ),
    ];
    for (name, s, copies) in cases {
        assert_eq!(symmetry_copies(&s), 1, "{name}: off unless asked");
        let r = reduced(s.clone());
        assert_eq!(symmetry_copies(&r), copies, "{name}");
        let red = run(&r);
        compare(name, &run(&s), &red);
        if r.numerics.scheme == Scheme::Kt {
            assert!(
                // Measured: at most 5.0e-15 (circle, A = 0.1).
                red.max_cell_error() < 5e-14,
                "{name}: a sector conserves cells, {:.1e}",
                red.max_cell_error()
            );
        }
    }
}

/// A short reduced run of `substrate` on `cells` cells: only its reduction is looked at.
fn asked(substrate: Substrate, scheme: Scheme, cells: usize) -> RunSpec {
    reduced(spec(substrate, physics(1e-3, 0.0), scheme, cells, 1.0, 1.0))
}

#[test]
fn scenes_without_the_symmetry_or_an_indivisible_grid_are_solved_whole() {
    let reduction = |s: &RunSpec| {
        let r = symmetry_reduction(s);
        (r.copies, r.mirror, r.offset)
    };
    // The semicircle has no rotation, and `fd` keeps periodic stencils: no mirror.
    let semicircle = Substrate::Pore(PoreShape::semicircle(0.75));
    assert_eq!(symmetry_copies(&asked(semicircle, Scheme::Fd, 256)), 1);
    // The mirror lines of this pentagon lie at odd multiples of π/10 from the x axis:
    // on faces of 100 cells (20 cells of 10 in each half sector), not of 110 (5
    // rotational sectors of 22 cells).
    assert_eq!(
        reduction(&asked(polygon9(5), Scheme::Kt, 100)),
        (5, true, 65)
    );
    assert_eq!(
        reduction(&asked(polygon9(5), Scheme::Kt, 110)),
        (5, false, 0)
    );
    // 100 cells do not split into 3 periods of the cosine, but into two mirror halves.
    assert_eq!(reduction(&asked(cosine(), Scheme::Kt, 100)), (1, true, 0));
    // A square on 100 cells: 4 sectors of 25 cells (no even split), or 2 of 50 halved;
    // with `fd`: rotation only.
    assert_eq!(symmetry_copies(&asked(polygon9(4), Scheme::Kt, 100)), 4);
    assert_eq!(
        reduction(&asked(polygon9(4), Scheme::Fd, 100)),
        (4, false, 0)
    );
    // A circle is any number of sectors of at least 8 cells.
    assert_eq!(symmetry_copies(&asked(circle(1.0), Scheme::Kt, 100)), 10);
}
