//! `curve`, the front-tracking scheme for any closed outline: against the circle's closed
//! form, against converged `kt` on the square, its two balances (cells to round-off, the
//! tissue area law to the time integration), its order under refinement, and a pore
//! that is not star-shaped.
mod common;
use common::*;
use std::f64::consts::PI;
use tissuegrowth::geometry::outline::Outline;
use tissuegrowth::geometry::PoreShape;
use tissuegrowth::model::Physics;
use tissuegrowth::numerics::curve::{Curve, CurveError, CurveState};
use tissuegrowth::numerics::{Front, Integrator};
use tissuegrowth::simulation::{run, Scheme};

/// Run to `end` days at `safety`; the state there and the steps taken.
fn advance(mut c: Curve, end: f64, safety: f64) -> (Curve, usize) {
    let (mut t, mut steps) = (0.0, 0);
    while t < end {
        t += c.advance(safety, end - t);
        steps += 1;
    }
    (c, steps)
}

/// The square of perimeter 9 (`polygon9(4)`: bottom side horizontal, centred at 0).
fn square() -> Outline {
    let h = 9.0 / 8.0;
    Outline::new(&[[-h, -h], [h, -h], [h, h], [-h, h]]).expect("a square")
}

fn on_square(points: usize, phys: Physics) -> Curve {
    Curve::new(&square().resampled(points).expect("enough points"), phys).expect("a front")
}

/// Distance from `p` to the polygon of `s`.
fn distance(s: &CurveState, p: [f64; 2]) -> f64 {
    let n = s.len();
    (0..n)
        .map(|i| {
            let j = (i + 1) % n;
            let (ax, ay) = (s.x[i], s.y[i]);
            let (ex, ey) = (s.x[j] - ax, s.y[j] - ay);
            let t = (((p[0] - ax) * ex + (p[1] - ay) * ey) / (ex * ex + ey * ey)).clamp(0.0, 1.0);
            (ax + t * ex - p[0]).hypot(ay + t * ey - p[1])
        })
        .fold(f64::INFINITY, f64::min)
}

/// Mean and largest distance from the points `(x, y)` to the polygon of `s`.
fn distances(s: &CurveState, x: &[f64], y: &[f64]) -> (f64, f64) {
    let d: Vec<f64> = x
        .iter()
        .zip(y)
        .map(|(&x, &y)| distance(s, [x, y]))
        .collect();
    (
        d.iter().sum::<f64>() / d.len() as f64,
        d.iter().copied().fold(0.0, f64::max),
    )
}

#[test]
fn a_circular_pore_follows_the_closed_form() {
    let (r0, v0) = (1.0, 0.016);
    for a in [0.0, 0.1] {
        let n = 16384;
        // Vertices on the radius whose polygon has the circle's area.
        let rv = r0 * (2.0 * PI / (n as f64 * (2.0 * PI / n as f64).sin())).sqrt();
        let c = Curve::sampled(
            n,
            |u| [rv * (2.0 * PI * u).cos(), rv * (2.0 * PI * u).sin()],
            physics(0.01, a),
        )
        .expect("a front");
        let end = 10.0;
        let (c, steps) = advance(c, end, 0.8);
        let s = c.state();
        let decay: f64 = if a == 0.0 {
            end
        } else {
            (1.0 - (-a * end).exp()) / a
        };
        let r = r0 * (1.0 - 2.0 * v0 / r0 * decay).sqrt();
        let n_exact = v0 * 2.0 * PI * r0 * (-a * end).exp();
        let rho_exact = n_exact / (2.0 * PI * r);
        let r_area = (s.area() / PI).sqrt();
        let rho_mean = s.cells() / s.length();
        let (er, ep) = (
            (r_area - r).abs() / r,
            (rho_mean - rho_exact).abs() / rho_exact,
        );
        let spread = s
            .density()
            .iter()
            .fold(0.0f64, |m, p| m.max((p - rho_mean).abs()))
            / rho_mean;
        println!(
            "circle A={a}, {n} points, {steps} steps: R error {er:.1e}, rho error {ep:.1e}, rho spread {spread:.1e}"
        );
        // Measured: 1.4e-9 (A = 0) and 7.8e-10 (A = 0.1) for both; the polygon's ρ = N/L
        // is off the circle's by π²/(6n²) = 6e-9 at most, and N0 = ρ0 L by the same.
        assert!(er < 1e-8 && ep < 1e-8, "R {er:.2e}, rho {ep:.2e}");
        // Measured: 6.2e-14.
        assert!(
            spread < 5e-13,
            "a regular polygon stays uniform: {spread:.1e}"
        );
    }
}

#[test]
fn cells_are_conserved_and_decay_exactly() {
    for (a, d) in [(0.0, 0.005), (0.1, 1e-4), (0.1, 1.0)] {
        let c = on_square(512, physics(d, a));
        let n0 = c.state().cells();
        let (c, steps) = advance(c, 13.0, 0.8);
        let want = n0 * (-a * 13.0f64).exp();
        let err = (c.state().cells() - want).abs() / want;
        println!(
            "square A={a} D={d}: {steps} steps, {} merges, N error {err:.1e}",
            c.remeshes()
        );
        assert!(c.remeshes() > 0, "the corners made the mesh merge");
        // Measured: at most 2.8e-15.
        assert!(err < 3e-14, "N error {err:.2e}");
    }
}

#[test]
fn tissue_area_grows_at_kf_times_cell_number() {
    // A = 0: A_T(t) = kf N0 t. The semi-discrete scheme keeps dA/dt = −kf N exactly,
    // its merges and splits keep the area, and each motion step is projected back onto
    // the area it must have (`project_area`): what is left is round-off, at any step.
    let err = |safety: f64| {
        let c = on_square(1024, physics(0.005, 0.0));
        let (a0, n0) = (c.state().area(), c.state().cells());
        let (c, steps) = advance(c, 13.0, safety);
        let want = n0 * 13.0;
        (((a0 - c.state().area()) - want).abs() / want, steps)
    };
    for safety in [0.8, 0.4, 0.2] {
        let (e, steps) = err(safety);
        println!("area law at safety {safety}: {e:.1e} after {steps} steps");
        // Measured: 1.4e-13, 3.0e-13, 3.4e-13 (round-off growing with the steps; the
        // unprojected scheme had 7.8e-9 at safety 0.8, falling at third order).
        assert!(e < 2e-12, "{e:.2e}");
    }
}

#[test]
fn the_square_agrees_with_converged_kt() {
    let end = 13.0;
    let mut reference = spec(polygon9(4), physics(0.005, 0.0), Scheme::Kt, 4096, end, end);
    reference.numerics.front = Front::HamiltonJacobi;
    reference.numerics.integrator = Integrator::SspRk3;
    reference.numerics.symmetry = true;
    let kt = run(&reference);
    let last = kt.snapshots.last().expect("an output");
    let k = kt.series.length.len() - 1;
    let mut worst = Vec::new();
    for points in [128, 256, 512, 1024] {
        let c = on_square(points, physics(0.005, 0.0));
        let (a0, n0) = (c.state().area(), c.state().cells());
        let (c, _) = advance(c, end, 0.8);
        let s = c.state();
        let (mean, max) = distances(s, &last.x, &last.y);
        let rel = |a: f64, b: f64| (a - b).abs() / b;
        let (e_at, e_l, e_n) = (
            rel(a0 - s.area(), kt.series.tissue_area[k]),
            rel(s.length(), kt.series.length[k]),
            rel(s.cells(), kt.series.n[k]),
        );
        println!(
            "square {points} points: distance to kt-hj 4096 mean {mean:.2e} max {max:.2e}; A_T {e_at:.1e}, L {e_l:.1e}, N {e_n:.1e} (N0 {n0:.6})"
        );
        // Measured: mean 8.0e-5 at 256 points, 2.2e-5 at 512; L 1.6e-4 at 256, 4.0e-5 at 512.
        if points >= 256 {
            assert!(mean < 1e-4, "{points}: mean distance {mean:.2e}");
        }
        if points >= 512 {
            assert!(e_at < 1e-4 && e_l < 1e-4 && e_n < 1e-4, "{points}");
        }
        worst.push(max);
    }
    assert!(
        worst.windows(2).all(|w| w[1] < w[0]),
        "the largest distance shrinks: {worst:?}"
    );
}

#[test]
fn the_interface_converges_at_second_order() {
    let end = 13.0;
    let solve = |points: usize| advance(on_square(points, physics(0.005, 0.0)), end, 0.8).0;
    let finest = solve(4096);
    let errs: Vec<f64> = [128, 256, 512, 1024]
        .iter()
        .map(|&n| {
            let s = solve(n);
            let st = s.state();
            distances(finest.state(), &st.x, &st.y).0
        })
        .collect();
    let orders: Vec<f64> = errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!("square: mean distance to 4096 points {errs:?}, orders {orders:.2?}");
    for o in &orders {
        assert!((o - 2.0).abs() < 0.3, "order {o:.2}");
    }
}

/// A C-shaped pore (not star-shaped about any point): an annular sector of radii 0.5
/// and 1 mm over 270°, whose inner arc bulges into the void.
fn c_shape(arc_points: usize) -> Vec<[f64; 2]> {
    let (lo, hi) = (0.25 * PI, 1.75 * PI);
    let mut p = Vec::new();
    for i in 0..arc_points {
        let a = lo + (hi - lo) * i as f64 / arc_points as f64;
        p.push([a.cos(), a.sin()]);
    }
    for i in 0..arc_points {
        let a = hi - (hi - lo) * i as f64 / arc_points as f64;
        p.push([0.5 * a.cos(), 0.5 * a.sin()]);
    }
    p
}

#[test]
fn a_c_shaped_pore_grows_with_its_balances_kept() {
    let outline = Outline::new(&c_shape(48)).expect("a simple outline");
    assert!(
        PoreShape::star_polygon(outline.points(), None).is_err(),
        "the C is not star-shaped"
    );
    for d in [1e-4, 0.01] {
        let c =
            Curve::new(&outline.resampled(512).expect("points"), physics(d, 0.0)).expect("a front");
        let (a0, n0) = (c.state().area(), c.state().cells());
        let (c, steps) = advance(c, 10.0, 0.8);
        let s = c.state();
        let finite = s.x.iter().chain(&s.y).chain(&s.m).all(|v| v.is_finite());
        let n_err = (s.cells() - n0).abs() / n0;
        let area_err = ((a0 - s.area()) - n0 * 10.0).abs() / (n0 * 10.0);
        println!(
            "C shape D={d}: {steps} steps, {} merges, N error {n_err:.1e}, area law {area_err:.1e}, A_T {:.5}",
            c.remeshes(),
            a0 - s.area()
        );
        assert!(finite);
        // Measured: 2.2e-15; the area law 2.4e-14 (D = 1e-4, where the cells crowd into
        // the C's ends) and 9.4e-14 (D = 0.01) at the default safety (3.2e-7 and 4.6e-9
        // before the motion was projected onto it).
        assert!(n_err < 1e-14, "{n_err:.1e}");
        assert!(area_err < 1e-12, "{area_err:.1e}");
    }
}

#[test]
fn too_few_or_clockwise_points_are_refused() {
    let p = physics(0.0, 0.0);
    let square = square().resampled(16).expect("points");
    assert_eq!(
        Curve::new(&square[..5], p.clone()).err(),
        Some(CurveError::TooFewPoints(5))
    );
    let mut clockwise = square.clone();
    clockwise.reverse();
    assert_eq!(
        Curve::new(&clockwise, p.clone()).err(),
        Some(CurveError::NotCounterClockwise)
    );
    assert!(Curve::new(&square, p).is_ok());
}

/// `numerics: {scheme: curve}` from a manifest: the circle's tissue area against the
/// closed form kf ∫N dt = kf N0 (1 − e^(−At))/A, the cells against N0 e^(−At), and the
/// whole record (points on the circle of the void's area, one point per cell).
#[test]
fn a_manifest_runs_curve_on_a_pore() {
    let text = "geometry: {shape: circle, radius: 1}\n\
                physics: {diffusivity: 0.01, depletion_rate: 0.1}\n\
                numerics: {scheme: curve, cells: 1024}\n\
                time: {end: 20, output_interval: 5}\n";
    let scene = tissuegrowth::experiment::parse_scene(text, "circle.yaml").expect("a scene");
    assert_eq!(scene.spec.numerics.scheme, Scheme::Curve);
    let rec = run(&scene.spec);
    assert_eq!(rec.outcome, tissuegrowth::simulation::Outcome::Completed);
    assert_eq!(rec.snapshots.len(), 5);
    let a = 0.1;
    let mut worst = 0.0f64;
    for (k, &t) in rec.series.time.iter().enumerate() {
        let produced = rec.n0 * (1.0 - (-a * t).exp()) / a;
        if t > 0.0 {
            worst = worst.max((rec.series.tissue_area[k] - produced).abs() / produced);
        }
        let snap = &rec.snapshots[k];
        assert_eq!(snap.x.len(), 1024);
        // The regular polygon stays regular: every point at one radius.
        let r: Vec<f64> = snap
            .x
            .iter()
            .zip(&snap.y)
            .map(|(x, y)| x.hypot(*y))
            .collect();
        let spread = r.iter().fold(0.0f64, |m, v| m.max((v - r[0]).abs()));
        // Measured: at most 2.2e-15.
        assert!(spread < 2e-14, "t = {t}: radii spread {spread:.1e}");
    }
    println!(
        "circle by manifest: A_T within {worst:.1e} of kf ∫N dt, N within {:.1e}",
        rec.max_cell_error()
    );
    // Measured: 1.6e-14 and 3.9e-15 (depletion enters the motion exactly, through its
    // own time σ, and each motion step is projected onto the area law; a half-step
    // splitting of depletion left 1.1e-5).
    assert!(worst < 5e-13, "{worst:.1e}");
    assert!(rec.max_cell_error() < 1e-14);
}

/// A coarse polygon of many corners is no oscillation: the cross (12 corners) at 128
/// points, where each corner is resolved by up to three vertices whose densities
/// alternate (the runs counted `oscillating` at 27 % of the points before extrema were
/// counted only in runs of four or more).
#[test]
fn a_coarse_cross_runs_to_its_end_without_being_called_oscillating() {
    let cross = tissuegrowth::geometry::Substrate::Pore(
        PoreShape::cross(0.75, 0.5).expect("a valid cross"),
    );
    for (d, a) in [(0.005, 0.1), (1e-4, 0.0), (0.005, 0.0), (1e-4, 0.1)] {
        let r = run(&spec(
            cross.clone(),
            physics(d, a),
            Scheme::Curve,
            128,
            21.0,
            1.0,
        ));
        assert!(
            matches!(
                r.outcome,
                tissuegrowth::simulation::Outcome::Completed
                    | tissuegrowth::simulation::Outcome::PoreClosed
            ),
            "D = {d}, A = {a}: {:?} {}",
            r.outcome,
            r.detail
        );
        assert!(r.max_cell_error() < 1e-13, "D = {d}, A = {a}");
    }
}
