//! Cell conservation, N(t) = N0 e^{−At}, over the whole run of every scene of the paper.
//! KT is conservative and integrates depletion exactly: it must hold to round-off
//! (≤ 1e-10; the paper's worst was 3%). FD is not conservative: its error is measured and
//! printed (`cargo test --test conservation -- --nocapture`), not bounded.
mod common;
use common::*;
use tissuegrowth::geometry::Substrate;
use tissuegrowth::model::Physics;
use tissuegrowth::simulation::{run, Outcome, RunRecord, Scheme};

/// (scene, substrate, physics, end, output interval, cells)
fn paper_scenes() -> Vec<(String, Substrate, Physics, f64, f64, usize)> {
    let mut v = Vec::new();
    // figCosine / figLength: cosine trench at the paper's four diffusivities.
    for d in [1e-4, 0.0075, 0.015, 1.0] {
        let cells = if d >= 1.0 { 128 } else { 256 };
        v.push((
            format!("cosine D={d}"),
            cosine(),
            physics(d, 0.0),
            50.0,
            8.33,
            cells,
        ));
    }
    // figVariousShapes: triangle, square, hexagon of perimeter 9 mm to day 26.
    for (name, n) in [("triangle", 3), ("square", 4), ("hexagon", 6)] {
        for d in [1e-4, 0.005, 1.0] {
            let cells = if d >= 1.0 { 128 } else { 256 };
            v.push((
                format!("{name} D={d}"),
                polygon9(n),
                physics(d, 0.0),
                26.0,
                2.6,
                cells,
            ));
        }
    }
    // figCompareBidan: the bioscaffold pores, concave-only secretion, to day 21.
    for (name, substrate) in bioscaffolds() {
        for (d, a) in [(1e-4, 0.0), (1e-4, 0.1), (0.01, 0.1), (0.01, 0.0)] {
            v.push((
                format!("{name} D={d} A={a}"),
                substrate.clone(),
                concave_only(physics(d, a)),
                21.0,
                7.0,
                256,
            ));
        }
    }
    v
}

/// Every paper scene with `scheme`; `cell_error_limit` as the default unless given (the
/// fd table measures its losses past the 1 % at which a run normally ends).
fn runs(scheme: Scheme, cell_error_limit: Option<f64>) -> Vec<(String, RunRecord)> {
    paper_scenes()
        .into_iter()
        .map(|(name, substrate, physics, end, every, cells)| {
            let mut s = spec(substrate, physics, scheme, cells, end, every);
            if let Some(limit) = cell_error_limit {
                s.numerics.cell_error_limit = limit;
            }
            (name, run(&s))
        })
        .collect()
}

#[test]
fn kt_conserves_cells_to_round_off_in_every_paper_scene() {
    let mut worst = 0.0f64;
    for (name, rec) in runs(Scheme::Kt, None) {
        let err = rec.max_cell_error();
        println!(
            "kt {name:28} {:>16} at t={:7.3}  max cell error {err:.2e}  steps {}",
            rec.outcome.name(),
            rec.outcome_time,
            rec.status.steps
        );
        assert!(
            matches!(rec.outcome, Outcome::Completed | Outcome::PoreClosed),
            "{name}: {} {}",
            rec.outcome.name(),
            rec.detail
        );
        // Measured: at most 7.6e-15 (circle, A = 0.1); round-off grows with the steps.
        assert!(err <= 5e-14, "{name}: cell-number error {err:.3e}");
        worst = worst.max(err);
    }
    println!("kt worst cell-number error over the paper's scenes: {worst:.2e}");
}

#[test]
fn fd_cell_error_is_measured_and_large_where_cusps_form() {
    let mut table = Vec::new();
    for (name, rec) in runs(Scheme::Fd, Some(10.0)) {
        let err = rec.max_cell_error();
        println!(
            "fd {name:28} {:>16} at t={:7.3}  max cell error {err:.2e}",
            rec.outcome.name(),
            rec.outcome_time
        );
        assert!(err.is_finite());
        table.push((name, err, rec.outcome));
    }
    // The paper's finding: finite differences on the non-conservative form lose cells
    // at low diffusivity as cusps form. A scheme that did not would not be the paper's.
    let at = |scene: &str| {
        table
            .iter()
            .find(|(n, _, _)| n == scene)
            .unwrap_or_else(|| panic!("{scene}"))
    };
    let cusp = at("cosine D=0.0001").1;
    // Measured: 3.7e-2 (a gain; the run ends oscillating at 21.5 d).
    assert!(cusp > 1e-2, "fd cell error at D = 1e-4: {cusp:.2e}");
    // docs/validation.md's table: on the cosine and polygon scenes that complete, fd is off by
    // 1.6 % (cosine, D = 0.0075) to 37 % (triangle, D = 1); held to those ends ± 20 %.
    let completed: Vec<_> = table
        .iter()
        .filter(|(n, _, o)| {
            let paper = ["cosine", "triangle", "square", "hexagon"];
            *o == Outcome::Completed && paper.iter().any(|p| n.starts_with(p)) && !n.contains(" A=")
        })
        .collect();
    assert_eq!(completed.len(), 9, "{completed:?}");
    let lo = completed.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
    let hi = completed.iter().map(|r| r.1).fold(0.0, f64::max);
    assert!(
        (0.8 * 0.0156..=1.2 * 0.0156).contains(&lo),
        "smallest fd loss {lo:.3e}"
    );
    assert!(
        (0.8 * 0.371..=1.2 * 0.371).contains(&hi),
        "largest fd loss {hi:.3e}"
    );
    // Every completed scene's loss, not only the ends (a dropped drift term that raises
    // the cosine's 1.6 % to 11 % kept both ends in range): measured 2026-12-13, ± 20 %.
    for (scene, measured) in [
        ("cosine D=0.0075", 1.56e-2),
        ("cosine D=0.015", 1.14e-1),
        ("cosine D=1", 2.45e-1),
        ("triangle D=0.005", 2.42e-1),
        ("triangle D=1", 3.71e-1),
        ("square D=0.005", 4.26e-2),
        ("square D=1", 1.43e-1),
        ("hexagon D=0.005", 2.24e-2),
        ("hexagon D=1", 8.60e-2),
    ] {
        let (_, err, outcome) = at(scene);
        assert_eq!(*outcome, Outcome::Completed, "{scene}");
        assert!(
            (0.8 * measured..=1.2 * measured).contains(err),
            "{scene}: fd loss {err:.3e}, measured {measured:.2e}"
        );
    }
}

#[test]
fn kt_with_the_mc_limiter_conserves_cells_too() {
    use tissuegrowth::numerics::reconstruction::Limiter;
    for (name, substrate, physics, end, every, cells) in paper_scenes() {
        if physics.secretion_law.needs_curvature() {
            continue; // auto keeps minmod there; the flicker was mapped with it
        }
        let mut s = spec(substrate, physics, Scheme::Kt, cells, end, every);
        s.numerics.limiter = Limiter::Mc;
        let rec = run(&s);
        assert!(
            matches!(rec.outcome, Outcome::Completed | Outcome::PoreClosed),
            "{name}: {} {}",
            rec.outcome.name(),
            rec.detail
        );
        // Measured: at most 2.5e-15 (square, D = 1).
        assert!(
            rec.max_cell_error() <= 2.5e-14,
            "{name}: {:.2e}",
            rec.max_cell_error()
        );
    }
}
