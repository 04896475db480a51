//! The stored interface at kinks: the troughs of a cosine trench and the corners of a
//! polygon pore, where the slope jumps. Measured against the interface's own smooth sides
//! (a notch or a bump of the cells nearest a kink), against the envelope of circles (an
//! independent construction of the front), and as the order of convergence of the mean
//! and the maximum interface error against a fine reference.
mod common;
use common::*;
use tissuegrowth::numerics::{Front, Integrator};
use tissuegrowth::simulation::{run, Outcome, RunRecord, RunSpec, Scheme, Snapshot};

fn on_front(mut s: RunSpec, front: Front) -> RunSpec {
    s.numerics.front = front;
    s.numerics.integrator = Integrator::ImexSsp2;
    s
}

/// Least-squares quadratic through `(t, y)`, evaluated at 0.
#[allow(clippy::needless_range_loop)]
fn quadratic_at_zero(t: &[f64], y: &[f64]) -> f64 {
    // Normal equations of a + b t + c t².
    let mut m = [[0.0f64; 4]; 3];
    for (&t, &y) in t.iter().zip(y) {
        let row = [1.0, t, t * t];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += row[i] * row[j];
            }
            m[i][3] += row[i] * y;
        }
    }
    // Gaussian elimination (the 3 × 3 system is well conditioned for 6 spread points).
    for c in 0..3 {
        for r in c + 1..3 {
            let f = m[r][c] / m[c][c];
            for k in c..4 {
                m[r][k] -= f * m[c][k];
            }
        }
    }
    let mut x = [0.0; 3];
    for r in (0..3).rev() {
        let s: f64 = (r + 1..3).map(|k| m[r][k] * x[k]).sum();
        x[r] = (m[r][3] - s) / m[r][r];
    }
    x[0]
}

/// The trench measure of issue 12: the higher of two quadratics fitted through the cells
/// 2–7 away on either side of cell `i`, evaluated at its x, minus its `h` (positive: the
/// cell lags behind its sides' envelope).
fn trench_gap(snap: &Snapshot, i: usize) -> f64 {
    let n = snap.x.len() as isize;
    let dx = snap.x[1] - snap.x[0];
    let side = |ks: std::ops::Range<isize>| {
        let t: Vec<f64> = ks.clone().map(|k| k as f64 * dx).collect();
        let y: Vec<f64> = ks
            .map(|k| snap.y[(i as isize + k).rem_euclid(n) as usize])
            .collect();
        quadratic_at_zero(&t, &y)
    };
    side(-7..-1).max(side(2..8)) - snap.y[i]
}

/// The pore measure: the distance of cell `i` from the pore's centre minus the nearer of
/// the two lines fitted through the cells 2–7 away on either side, along the ray through
/// it (positive: the corner cell lags outside its sides).
fn corner_gap(snap: &Snapshot, i: usize) -> f64 {
    let n = snap.x.len() as isize;
    let dir = {
        let d = snap.x[i].hypot(snap.y[i]);
        [snap.x[i] / d, snap.y[i] / d]
    };
    let line_along_ray = |ks: std::ops::Range<isize>| {
        let pts: Vec<[f64; 2]> = ks
            .map(|k| {
                let j = (i as isize + k).rem_euclid(n) as usize;
                [snap.x[j], snap.y[j]]
            })
            .collect();
        let m = pts.len() as f64;
        let c = [
            pts.iter().map(|p| p[0]).sum::<f64>() / m,
            pts.iter().map(|p| p[1]).sum::<f64>() / m,
        ];
        // Principal direction of the points' scatter: the fitted line's tangent.
        let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
        for p in &pts {
            let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
            sxx += dx * dx;
            sxy += dx * dy;
            syy += dy * dy;
        }
        let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
        let normal = [-angle.sin(), angle.cos()];
        (c[0] * normal[0] + c[1] * normal[1]) / (dir[0] * normal[0] + dir[1] * normal[1])
    };
    snap.x[i].hypot(snap.y[i]) - line_along_ray(-7..-1).min(line_along_ray(2..8))
}

/// The two cells nearest each of the points `at` (by the angle or x that `coord` gives).
fn nearest_cells(
    snap: &Snapshot,
    at: &[f64],
    coord: impl Fn(usize) -> f64,
    period: f64,
) -> Vec<usize> {
    let mut out = vec![];
    for &a in at {
        let dist = |i: usize| {
            let d = (coord(i) - a).rem_euclid(period);
            d.min(period - d)
        };
        let mut idx: Vec<usize> = (0..snap.x.len()).collect();
        idx.sort_by(|&p, &q| dist(p).total_cmp(&dist(q)));
        out.extend_from_slice(&idx[..2]);
    }
    out
}

/// Largest |gap| over the cells nearest the cosine's three troughs at the last output.
fn worst_trough_gap(rec: &RunRecord) -> f64 {
    let snap = rec.snapshots.last().unwrap();
    let troughs = [TAU / 6.0, TAU / 2.0, 5.0 * TAU / 6.0];
    nearest_cells(snap, &troughs, |i| snap.x[i], TAU)
        .into_iter()
        .map(|i| trench_gap(snap, i).abs())
        .fold(0.0, f64::max)
}

/// Largest |gap| over the cells nearest the corners of the regular n-gon.
fn worst_corner_gap(rec: &RunRecord, sides: usize) -> f64 {
    let snap = rec.snapshots.last().unwrap();
    // `PoreShape::regular_polygon`'s first vertex.
    let start = -TAU / 4.0 - TAU / (2.0 * sides as f64);
    let corners: Vec<f64> = (0..sides)
        .map(|k| start + TAU * k as f64 / sides as f64)
        .collect();
    nearest_cells(snap, &corners, |i| snap.y[i].atan2(snap.x[i]), TAU)
        .into_iter()
        .map(|i| corner_gap(snap, i).abs())
        .fold(0.0, f64::max)
}

/// Cosine trench at D = 1, 100 days (the scene): the paper's slope front leaves
/// a notch of 0.75 mm at every grid; the Hamilton–Jacobi front none beyond 1e-3 mm at
/// 512 cells, and it shrinks under refinement.
#[test]
fn no_notch_at_the_cosine_troughs() {
    let gap = |front, cells| {
        let rec = run(&on_front(
            spec(cosine(), physics(1.0, 0.0), Scheme::Kt, cells, 100.0, 100.0),
            front,
        ));
        assert_eq!(rec.outcome, Outcome::Completed, "{}", rec.detail);
        worst_trough_gap(&rec)
    };
    let hj: Vec<f64> = [256, 512, 1024]
        .into_iter()
        .map(|c| gap(Front::HamiltonJacobi, c))
        .collect();
    println!("trough gaps at 256, 512, 1024 cells: {hj:?} mm");
    // Measured: 6.5e-5, 8.6e-6, 1.1e-6 mm (revision 1 of the front: 5.6e-5, 7.5e-6, 9.7e-7).
    // The target is 1e-3 mm at 512 cells; held to 3× what is measured.
    assert!(hj[1] < 2e-5, "{hj:?}");
    assert!(
        hj[0] > 3.0 * hj[1] && hj[1] > 3.0 * hj[2],
        "not shrinking: {hj:?}"
    );
    // The paper's front, for the record: measured 0.75 mm at 512 cells.
    let slope = gap(Front::Slope, 512);
    assert!(slope > 0.5, "the slope front's notch was 0.75 mm: {slope}");
}

/// The trough cell against the envelope of circles of radius `∫ v dt` about the initial
/// curve (model notes, "Kinks and corners"): exact for uniform ρ, which D = 1 nearly
/// keeps (ρ varies by 2.5 % at 50 days), so agreement to 0.01 mm is the test.
#[test]
fn the_trough_sits_on_the_envelope_of_circles() {
    let mut s = on_front(
        spec(cosine(), physics(1.0, 0.0), Scheme::Kt, 1024, 50.0, 0.25),
        Front::HamiltonJacobi,
    );
    s.numerics.symmetry = true;
    let rec = run(&s);
    // d = ∫ kf N/L dt by the trapezoid rule over the outputs (kf = 1).
    let (t, n, l) = (&rec.series.time, &rec.series.n, &rec.series.length);
    let d: f64 = (1..t.len())
        .map(|k| 0.5 * (t[k] - t[k - 1]) * (n[k] / l[k] + n[k - 1] / l[k - 1]))
        .sum();
    let h0 = |x: f64| 2.0 + 0.5 * (3.0 * x).cos();
    let envelope = (0..=200_000)
        .map(|j| {
            let y = TAU / 2.0 - d + 2.0 * d * j as f64 / 200_000.0;
            h0(y) + (d * d - (TAU / 2.0 - y).powi(2)).max(0.0).sqrt()
        })
        .fold(f64::NEG_INFINITY, f64::max);
    let snap = rec.snapshots.last().unwrap();
    let trough = nearest_cells(snap, &[TAU / 2.0], |i| snap.x[i], TAU);
    for i in trough {
        // Measured: 2.7265 against 2.7220 mm.
        let gap = (snap.y[i] - envelope).abs();
        assert!(
            gap < 1e-2,
            "cell {i}: h = {} vs envelope {envelope}",
            snap.y[i]
        );
    }
}

/// The triangle of perimeter 9 at D = 1 and 13 days: corner cells on the lines through
/// their sides to 5e-3 mm, shrinking with the grid.
#[test]
fn corners_stay_on_their_sides() {
    let gap = |front, cells| {
        let rec = run(&on_front(
            spec(
                polygon9(3),
                physics(1.0, 0.0),
                Scheme::Kt,
                cells,
                13.0,
                13.0,
            ),
            front,
        ));
        assert_eq!(rec.outcome, Outcome::Completed, "{}", rec.detail);
        worst_corner_gap(&rec, 3)
    };
    let hj: Vec<f64> = [255, 510, 1020]
        .into_iter()
        .map(|c| gap(Front::HamiltonJacobi, c))
        .collect();
    println!("corner gaps at 255, 510, 1020 cells: {hj:?} mm");
    // Measured: 1.5e-4, 8.3e-5, 2.1e-5 mm (revision 1 of the front: 2.5e-4, 8.8e-5,
    // 2.4e-5). The target is 5e-3 mm; held to 3× what is measured.
    assert!(hj[1] < 3e-4, "{hj:?}");
    assert!(
        hj[0] > 1.5 * hj[1] && hj[1] > 2.0 * hj[2],
        "not shrinking: {hj:?}"
    );
    let slope = gap(Front::Slope, 510);
    assert!(
        slope > 0.05,
        "the slope front's corners lagged 0.3 mm: {slope}"
    );
}

/// Mean and maximum of |r − r_ref| of the last output, the reference interpolated
/// (periodic, linear) to the run's cell centres.
fn errors(run: &RunRecord, reference: &RunRecord) -> (f64, f64) {
    let (a, b) = (
        run.snapshots.last().unwrap(),
        reference.snapshots.last().unwrap(),
    );
    let (n, m) = (a.r.len(), b.r.len());
    let mut sum = 0.0;
    let mut max = 0.0f64;
    for i in 0..n {
        // Cell centres (i + 1/2) Δs: the reference's position in its own cell units.
        let pos = (i as f64 + 0.5) * m as f64 / n as f64 - 0.5;
        let j = pos.floor();
        let w = pos - j;
        let at = |k: f64| b.r[(k as isize).rem_euclid(m as isize) as usize];
        let e = (a.r[i] - ((1.0 - w) * at(j) + w * at(j + 1.0))).abs();
        sum += e;
        max = max.max(e);
    }
    (sum / n as f64, max)
}

/// Observed orders on the work-precision charts' scenes (cosine D = 0.0075 at 25 d,
/// square D = 0.005 at 13 d), IMEX-SSP2 + MC on the Hamilton–Jacobi front, against a
/// reference at 8× the finest grid: mean and maximum converge at second order.
#[test]
fn second_order_at_kinks_in_the_mean_and_the_maximum() {
    let scenes = [
        ("cosine", cosine(), 0.0075, 25.0),
        ("square", polygon9(4), 0.005, 13.0),
    ];
    for (name, substrate, d, end) in scenes {
        let make_on = |front, cells| {
            let mut s = on_front(
                spec(
                    substrate.clone(),
                    physics(d, 0.0),
                    Scheme::Kt,
                    cells,
                    end,
                    end,
                ),
                front,
            );
            s.numerics.limiter = tissuegrowth::numerics::reconstruction::Limiter::Mc;
            s.numerics.symmetry = true;
            run(&s)
        };
        let make = |cells| make_on(Front::HamiltonJacobi, cells);
        let reference = make(8192);
        let errs: Vec<(f64, f64)> = [256, 512, 1024]
            .into_iter()
            .map(|c| errors(&make(c), &reference))
            .collect();
        let order = |k: usize, f: fn(&(f64, f64)) -> f64| (f(&errs[k - 1]) / f(&errs[k])).log2();
        // Measured against this 8192-cell reference (revision 2 of the front): cosine
        // mean orders 1.87, 1.92, maximum 1.91, 1.93; square mean 1.98, 1.97, maximum
        // 2.53, 2.25 (revision 1: cosine 2.03, 2.04 and 2.02, 2.01; square 1.91, 1.95
        // and 2.25, 1.94).
        for k in 1..3 {
            let (mean, max) = (order(k, |e| e.0), order(k, |e| e.1));
            assert!(
                mean >= 1.8 && max >= 1.7,
                "{name}: orders {mean:.2}, {max:.2} ({errs:?})"
            );
        }
        // The best variant on the paper's slope front (IMEX-SSP2 + MC) at 1024 cells:
        // measured 8.5× (cosine: 8.1e-5 against 9.6e-6 mm) and 139× (square: 5.05e-4
        // against 3.6e-6 mm) the error of this front on revision 2 (revision 1: 8.7×,
        // 130×); the issue asks for at least 4×.
        let (old, _) = errors(&make_on(Front::Slope, 1024), &reference);
        eprintln!(
            "{name}: (mean, max) errors {errs:?}; slope front at 1024: {old:.2e} ({:.1}x)",
            old / errs[2].0
        );
        assert!(
            old >= 4.0 * errs[2].0,
            "{name}: slope front {old:.2e} vs {:.2e}",
            errs[2].0
        );
    }
}

/// Cells are conserved to round-off on the Hamilton–Jacobi front in every paper scene,
/// explicit and IMEX, on whole interfaces and mirror sectors. The bioscaffold pores run
/// under the constant law except the circle: the concave-only law oscillates on straight
/// sides on this front (pinned below).
#[test]
fn hamilton_jacobi_front_conserves_cells_in_the_paper_scenes() {
    let mut cases = vec![];
    for d in [1e-4, 0.0075, 0.015, 1.0] {
        cases.push((format!("cosine D={d}"), cosine(), physics(d, 0.0), 50.0));
    }
    for n in [3, 4, 6] {
        for d in [1e-4, 0.005, 1.0] {
            cases.push((format!("{n}-gon D={d}"), polygon9(n), physics(d, 0.0), 26.0));
        }
    }
    for (name, s) in bioscaffolds() {
        let law = if name == "circle" {
            concave_only(physics(1e-4, 0.1))
        } else {
            physics(1e-4, 0.1)
        };
        cases.push((format!("{name} A=0.1 D=1e-4"), s, law, 21.0));
    }
    cases.push(("circle A=0.1".into(), circle(1.0), physics(0.01, 0.1), 20.0));
    for (name, substrate, physics, end) in cases {
        for (integrator, symmetry) in [
            (Integrator::ImexSsp2, false),
            (Integrator::ImexSsp2, true),
            (Integrator::SspRk3, true),
        ] {
            let mut s = spec(
                substrate.clone(),
                physics.clone(),
                Scheme::Kt,
                256,
                end,
                end / 4.0,
            );
            s.numerics.front = Front::HamiltonJacobi;
            s.numerics.integrator = integrator;
            s.numerics.symmetry = symmetry;
            if s.physics.secretion_law.needs_curvature() {
                s.numerics.safety = 0.4;
            }
            let rec = run(&s);
            assert!(
                matches!(rec.outcome, Outcome::Completed | Outcome::PoreClosed),
                "{name} {integrator:?} {symmetry}: {:?} {}",
                rec.outcome,
                rec.detail
            );
            // Measured: at most 2e-13 (IMEX on a whole interface).
            assert!(
                rec.max_cell_error() <= 1e-12,
                "{name} {integrator:?}: {:.2e}",
                rec.max_cell_error()
            );
        }
    }
}

/// With constant kf the tissue area obeys `A_T = kf N0 t` (A = 0): on this front the
/// scheme's `r_t = kf eta` makes it hold to round-off on a trench (`h_t` is linear in
/// `eta`) and to the time integrator's error in a pore (`A_T` is quadratic in `R`).
#[test]
fn tissue_area_law_holds_on_the_hamilton_jacobi_front() {
    // Measured: 3e-15 (cosine), 6.1e-7 (square, IMEX-SSP2 at 256 cells).
    for (name, substrate, end, bound) in [
        ("cosine", cosine(), 50.0, 1e-13),
        ("square", polygon9(4), 13.0, 3e-6),
    ] {
        let s = on_front(
            spec(
                substrate,
                physics(0.005, 0.0),
                Scheme::Kt,
                256,
                end,
                end / 2.0,
            ),
            Front::HamiltonJacobi,
        );
        let rec = run(&s);
        for (k, &t) in rec.series.time.iter().enumerate() {
            let exact = rec.n0 * t;
            let err = (rec.series.tissue_area[k] - exact).abs() / exact.max(1e-300);
            assert!(t == 0.0 || err < bound, "{name} t={t}: {err:.2e}");
        }
    }
}

/// Where the Hamilton–Jacobi front fails: under the paper's concave-only law a straight
/// side switches secretion on and off from cell to cell (the law is not well posed
/// there, `tests/stability.rs`), and with no dissipation of its own in `r` the zigzag
/// grows: the run stops as `oscillating` within days. On the circle it never flickers.
#[test]
fn hamilton_jacobi_front_under_the_concave_only_law_oscillates_on_straight_sides() {
    for (name, substrate) in bioscaffolds() {
        let mut s = on_front(
            spec(
                substrate,
                concave_only(physics(1e-4, 0.1)),
                Scheme::Kt,
                256,
                21.0,
                7.0,
            ),
            Front::HamiltonJacobi,
        );
        s.numerics.safety = 0.4;
        let rec = run(&s);
        if name == "circle" {
            assert_eq!(rec.outcome, Outcome::Completed, "{}", rec.detail);
        } else {
            // Measured: at 0.46 (cross), 0.75 (square) and 1.78 days (semicircle).
            assert_eq!(rec.outcome, Outcome::Oscillating, "{name}: {}", rec.detail);
            assert!(rec.outcome_time < 3.0, "{name}: {}", rec.outcome_time);
        }
    }
}

/// The front does not hang on round-off: the cosine at D = 1e-5 (where kinks form beside
/// the troughs and travel up the flanks), its initial amplitude changed by 1e-13
/// relative, which moves the exact front by about 5e-14 mm. ENO's choice of second
/// difference flipped with round-off at the flanks' inflections and amplified that to
/// 6e-4 mm at 14 days on 2112 cells (2e-6 already at 2 days); the smooth choice keeps it
/// at 2e-11 (measured), and the slope front, which has no such choice, at 5e-14.
#[test]
fn the_hamilton_jacobi_front_does_not_amplify_round_off() {
    let front = |amplitude: &str| {
        let text = format!(
            "name: t\ngeometry: {{shape: cosine, mean: 2.0, amplitude: {amplitude}, wavenumber: 3}}\n\
             physics: {{diffusivity: 1e-5}}\n\
             numerics: {{scheme: kt, front: hamilton-jacobi, integrator: imex-ssp2, \
             reconstruction: mc, symmetry: true, cells: 2112}}\n\
             time: {{end: 14, output_interval: 7}}\n"
        );
        let m = tissuegrowth::experiment::parse_manifest(&text, "t.yaml")
            .unwrap_or_else(|e| panic!("{e}"));
        let rec = run(&m.runs[0].spec);
        assert_eq!(rec.outcome, Outcome::Completed, "{}", rec.detail);
        rec
    };
    let (a, b) = (front("0.5"), front("0.50000000000005"));
    let moved = a
        .snapshots
        .iter()
        .zip(&b.snapshots)
        .flat_map(|(p, q)| p.r.iter().zip(&q.r).map(|(x, y)| (x - y).abs()))
        .fold(0.0, f64::max);
    assert!(
        moved < 1e-9,
        "a 1e-13 change moved the front by {moved:.1e} mm"
    );
}
