//! `curve` against what is already verified, beyond the circle and the square of
//! `tests/curve.rs` (issue 15, "How it must be shown"): the hexagon, the cross and
//! off-centre `star-polygon`s against converged `kt` with the Hamilton–Jacobi front (the
//! kink-correct `kt`), and the order of convergence of the interface on the non-star
//! pores of `experiments/outlines/non-star.yaml`, which nothing else can run.
//!
//! Distances between interfaces are between polylines whose points differ: the mean
//! (and largest) over the points of one of the distance to the other's polygon.
//!
//! The `kt` references run IMEX-SSP2 at safety 0.1 (the step bounded by the front's
//! waves only, so a 4096-cell reference takes thousands of steps, not the hundreds of
//! thousands SSP-RK3's diffusive limit takes) with exact starting cells (N0 = ρ0 × the
//! perimeter, as `curve` starts; the metric's N0 differs by the corners' cells, 3e-4 on
//! the cross). Measured once against SSP-RK3 at the default safety on the same grids:
//! mean distance 2.2e-10 mm (hexagon, 6144 cells) and 1.5e-8 mm (pentagon, 4096), so
//! the reference's time error is far below what is compared here.
//!
//! Measured with `cargo test --release --test curve_agreement -- --nocapture`,
//! 2026-12-14.
mod common;
use common::*;
use std::f64::consts::PI;
use tissuegrowth::geometry::{PoreShape, Substrate};
use tissuegrowth::numerics::{Front, Integrator, StartingCells};
use tissuegrowth::simulation::{run, Outcome, RunRecord, RunSpec, Scheme, TimeSpec};

const D: f64 = 0.005;

/// Converged `kt`: Hamilton–Jacobi front, IMEX-SSP2 at safety 0.1, exact starting cells,
/// on one mirror half of a sector where `symmetry` (the result is the whole interface).
fn kt_reference(sub: &Substrate, cells: usize, end: f64, symmetry: bool) -> RunRecord {
    let mut s = spec(sub.clone(), physics(D, 0.0), Scheme::Kt, cells, end, end);
    s.numerics.front = Front::HamiltonJacobi;
    s.numerics.integrator = Integrator::ImexSsp2;
    s.numerics.safety = 0.1;
    s.numerics.starting_cells = StartingCells::Exact;
    s.numerics.symmetry = symmetry;
    let r = run(&s);
    assert_eq!(r.outcome, Outcome::Completed, "kt {cells}: {}", r.detail);
    r
}

fn curve_run(sub: &Substrate, points: usize, end: f64) -> RunRecord {
    let r = run(&spec(
        sub.clone(),
        physics(D, 0.0),
        Scheme::Curve,
        points,
        end,
        end,
    ));
    assert_eq!(
        r.outcome,
        Outcome::Completed,
        "curve {points}: {}",
        r.detail
    );
    r
}

/// The interface at the last output.
fn last(r: &RunRecord) -> (&[f64], &[f64]) {
    let s = r.snapshots.last().expect("an output");
    (&s.x, &s.y)
}

/// How far `r` is from the reference `kt` at their last output: the mean and largest
/// distance of `kt`'s points to `r`'s polygon, and A_T, L, N relative to `kt`'s.
#[derive(Debug, Clone, Copy)]
struct Agreement {
    mean: f64,
    max: f64,
    tissue_area: f64,
    length: f64,
    cells: f64,
}

fn agreement(r: &RunRecord, kt: &RunRecord) -> Agreement {
    let ((x, y), (kx, ky)) = (last(r), last(kt));
    let (mean, max) = polygon_distances(kx, ky, x, y);
    let (i, k) = (r.series.n.len() - 1, kt.series.n.len() - 1);
    assert_eq!(r.series.time[i], kt.series.time[k], "equal times");
    let rel = |a: &[f64], b: &[f64]| (a[i] - b[k]).abs() / b[k];
    Agreement {
        mean,
        max,
        tissue_area: rel(&r.series.tissue_area, &kt.series.tissue_area),
        length: rel(&r.series.length, &kt.series.length),
        cells: rel(&r.series.n, &kt.series.n),
    }
}

/// `curve` at each of `points` against the reference, printed.
fn against(
    label: &str,
    sub: &Substrate,
    kt: &RunRecord,
    points: &[usize],
    end: f64,
) -> Vec<Agreement> {
    points
        .iter()
        .map(|&n| {
            let c = curve_run(sub, n, end);
            let a = agreement(&c, kt);
            println!(
                "{label} {n} points ({} steps): mean {:.2e} max {:.2e} mm; A_T {:.1e}, L {:.1e}, N {:.1e}",
                c.status.steps, a.mean, a.max, a.tissue_area, a.length, a.cells
            );
            a
        })
        .collect()
}

/// The reference is converged: `kt` at half its cells against it.
fn reference_change(label: &str, sub: &Substrate, kt: &RunRecord, end: f64, sym: bool) -> f64 {
    let cells = kt.numerics.cells / 2;
    let half = kt_reference(sub, cells, end, sym);
    let a = agreement(&half, kt);
    println!(
        "{label}: kt {cells} against kt {} ({} steps): mean {:.2e} max {:.2e} mm; L {:.1e}",
        kt.numerics.cells, kt.status.steps, a.mean, a.max, a.length
    );
    a.mean
}

/// The criterion at the resolutions from `from` on: mean distance and A_T, L, N
/// within 1e-4 (here within `mean`, `scalars`), and the largest distance shrinking.
fn assert_agrees(label: &str, a: &[Agreement], from: usize, mean: f64, scalars: f64) {
    for (k, a) in a.iter().enumerate().skip(from) {
        assert!(a.mean < mean, "{label} #{k}: mean {:.2e}", a.mean);
        let worst = a.tissue_area.max(a.length).max(a.cells);
        assert!(worst < scalars, "{label} #{k}: {a:?}");
    }
    assert!(
        a.windows(2).all(|w| w[1].max < w[0].max),
        "{label}: the largest distance shrinks: {a:?}"
    );
}

/// The hexagon of perimeter 9 mm, D = 0.005, 13 days (it closes at about 80): `curve`
/// at 128, 256, 512, 1024 points against `kt` at 6144 cells (one mirror half of a
/// sector: 512 cells solved).
///
/// Measured: mean distance 2.2e-4, 6.5e-5, 1.7e-5, 5.8e-6 mm; largest 1.05e-3, 3.5e-4,
/// 1.55e-4, 1.16e-4 mm (at the corners); from 256 points A_T, L, N within 5.5e-13,
/// 1.8e-5, 1.2e-15 of `kt`'s. The reference moves by 7.8e-7 mm (mean) from 3072 cells.
#[test]
fn the_hexagon_agrees_with_converged_kt() {
    let (sub, end) = (polygon9(6), 13.0);
    let kt = kt_reference(&sub, 6144, end, true);
    let change = reference_change("hexagon", &sub, &kt, end, true);
    assert!(change < 5e-6, "{change:.1e}");
    let a = against("hexagon", &sub, &kt, &[128, 256, 512, 1024], end);
    assert_agrees("hexagon", &a, 1, 1e-4, 1e-4);
    assert!(a[3].mean < 5e-5, "{:.1e}", a[3].mean);
}

/// An off-centre `star-polygon`: an irregular convex pentagon (sides 1.1 to 1.8 mm,
/// perimeter 6.49 mm) off the origin, star-shaped about its `centre` (0.6, 0), which is
/// not its centroid (0.526, 0.172): `kt` solves R(θ) about that point. D = 0.005,
/// 13 days; `curve` at 128 … 1024 points against `kt` at 4096 cells (the whole
/// interface: it has no symmetry).
///
/// Measured: mean distance 1.8e-4, 4.6e-5, 1.3e-5, 5.1e-6 mm; largest 1.14e-3, 2.7e-4,
/// 1.3e-4, 7.3e-5 mm; from 256 points A_T, L, N within 1.3e-12, 7.4e-5, 1.7e-15. The
/// reference moves by 5.5e-6 mm (mean) from 2048 cells.
#[test]
fn an_off_centre_star_polygon_agrees_with_converged_kt() {
    let vertices = [
        [0.2, -0.9],
        [1.3, -0.6],
        [1.5, 0.5],
        [0.6, 1.2],
        [-0.6, 0.7],
    ];
    let shape = PoreShape::star_polygon(&vertices, Some([0.6, 0.0])).expect("star-shaped");
    let (sub, end) = (Substrate::Pore(shape), 13.0);
    let kt = kt_reference(&sub, 4096, end, false);
    let change = reference_change("pentagon", &sub, &kt, end, false);
    assert!(change < 5e-5, "{change:.1e}");
    let a = against("pentagon", &sub, &kt, &[128, 256, 512, 1024], end);
    assert_agrees("pentagon", &a, 1, 1e-4, 1e-4);
    assert!(a[3].mean < 5e-5, "{:.1e}", a[3].mean);
}

/// The bioscaffold cross (arms 0.75 mm from the centre, 0.5 mm wide), 6 days.
fn cross() -> Substrate {
    Substrate::Pore(PoreShape::cross(0.75, 0.5).expect("a valid cross"))
}

/// A five-pointed star (tips at 1 mm, inner corners at 0.6 mm from its middle), its
/// middle at (0.3, −0.2) and its `centre` at (0.38, −0.15), off both.
fn pointed_star() -> Substrate {
    let vertices: Vec<[f64; 2]> = (0..10)
        .map(|k| {
            let a = PI / 2.0 + PI * k as f64 / 5.0;
            let r = if k % 2 == 0 { 1.0 } else { 0.6 };
            [0.3 + r * a.cos(), -0.2 + r * a.sin()]
        })
        .collect();
    Substrate::Pore(PoreShape::star_polygon(&vertices, Some([0.38, -0.15])).expect("star-shaped"))
}

/// Where the outline has corners that are convex for the tissue (reflex for the void:
/// the cross's four inner corners, the star's five), the exact front, and `kt`, open
/// them into arcs at once; `curve` moves such a vertex at `kf ρ` along its bisector
/// (onto Huygens' arc, not the mitre) and splits the edges beside it on the arc. The
/// issue's criterion (mean distance and A_T, L, N within 1e-4) from 1024 points, the
/// largest distance shrinking.
///
/// Measured against `kt` at 4096 cells (cross: mirror halves; star: whole). Cross at 6
/// days, 256, 512, 1024, 2048 points: mean distance 1.8e-4, 8.8e-5, 7.1e-5, 6.9e-5 mm
/// (the last two at the reference's own level: it moves by 4.3e-5 mm, mean, from 2048
/// cells, and by 1.3e-4 from 1024 to 8192 at its arm tips' corners); largest 1.3e-3,
/// 5.0e-4, 2.2e-4, 2.0e-4 mm; L 9.6e-4, 2.0e-4, 7.7e-6, 6.0e-5; A_T within 1.4e-11, N
/// within 5.9e-15. Star at 8 days, 256, 512, 1024 points: mean 1.2e-4, 3.7e-5, 1.4e-5
/// mm; largest 8.4e-4, 3.7e-4, 1.6e-4 mm; L 7.4e-4, 2.4e-4, 7.6e-5; A_T within
/// 4.8e-12, N within 1.5e-15. (With the mitre at those corners, before: cross mean
/// 1.9e-3 … 1.2e-3 mm, largest 1.7e-2 … 1.2e-2, L 1.9e-2 … 8.8e-3; star mean 3.8e-4 …
/// 2.3e-4.) The cross's reference moves by 4.3e-5 mm (mean) from 2048 cells, the star's
/// by 1.3e-5.
#[test]
fn the_cross_and_a_pointed_star_agree_with_converged_kt() {
    for (label, sub, end, sym, points) in [
        ("cross", cross(), 6.0, true, vec![256, 512, 1024, 2048]),
        ("star", pointed_star(), 8.0, false, vec![256, 512, 1024]),
    ] {
        let kt = kt_reference(&sub, 4096, end, sym);
        let a = against(label, &sub, &kt, &points, end);
        for a in &a {
            assert!(a.tissue_area < 1e-6 && a.cells < 5e-14, "{label}: {a:?}");
        }
        assert_agrees(label, &a, 2, 1e-4, 1e-4);
    }
}

/// The runs of `experiments/outlines/non-star.yaml` by label.
fn non_star(label: &str) -> RunSpec {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/experiments/outlines/non-star.yaml"
    );
    let m = tissuegrowth::experiment::load_manifest(std::path::Path::new(path))
        .expect("the non-star manifest");
    m.runs
        .into_iter()
        .find(|r| r.label.as_deref() == Some(label))
        .expect("a run of that label")
        .spec
}

/// `label` run to `end` days at each of `points` (cells conserved to round-off).
fn ladder(label: &str, end: f64, points: &[usize]) -> Vec<RunRecord> {
    points
        .iter()
        .map(|&n| {
            let mut s = non_star(label);
            s.numerics.cells = n;
            s.time = TimeSpec::every(end, end);
            let r = run(&s);
            assert_eq!(r.outcome, Outcome::Completed, "{label} {n}: {}", r.detail);
            assert!(r.max_cell_error() < 1e-13, "{label} {n}");
            r
        })
        .collect()
}

/// The mean and largest distance of each run's points to the next run's polygon, over
/// its points farther than `away` from every one of `corners`.
fn successive(runs: &[RunRecord], corners: &[[f64; 2]], away: f64) -> Vec<(f64, f64)> {
    runs.windows(2)
        .map(|w| {
            let ((x, y), (nx, ny)) = (last(&w[0]), last(&w[1]));
            let (x, y): (Vec<f64>, Vec<f64>) = x
                .iter()
                .zip(y)
                .filter(|(x, y)| corners.iter().all(|c| (*x - c[0]).hypot(*y - c[1]) > away))
                .unzip();
            polygon_distances(&x, &y, nx, ny)
        })
        .collect()
}

fn pairs(d: &[(f64, f64)]) -> String {
    let p: Vec<String> = d.iter().map(|(a, b)| format!("{a:.2e}/{b:.2e}")).collect();
    p.join(", ")
}

fn orders(d: &[(f64, f64)]) -> Vec<f64> {
    d.windows(2).map(|w| (w[0].0 / w[1].0).log2()).collect()
}

/// Observed order of the interface position on the three non-star pores (D = 0.001, the
/// manifest's), from the mean distance between successive resolutions (each doubling
/// the points): the C at 10 days (it closes at 13.6), the wavy square at 1 day (its
/// pockets pinch off at 1.6), the hourglass at 5 days (its neck pinches at 6.4).
///
/// Measured (mean distance of each to the next; orders):
/// - C, 256 … 2048 points: 3.3e-4, 7.1e-5, 2.1e-5 mm; orders 2.20, 1.77 (the largest
///   distances 3.8e-3, 6.3e-4, 1.9e-4 mm);
/// - wavy square, 512 … 4096 points (it has 384): 9.7e-5, 2.4e-5, 8.5e-6 mm; orders
///   2.00, 1.52 (largest 4.4e-4, 1.4e-4, 9.7e-5 mm);
/// - hourglass, 256 … 2048 points: 4.4e-4, 9.1e-5, 2.6e-5 mm; orders 2.28, 1.82 (largest
///   1.9e-3, 8.2e-4, 3.5e-4 mm, at the neck's four mouths, corners convex for the
///   tissue: they opened into fans, and converge; with the mitre they kept before the
///   largest stayed at 1.4e-3 … 2.1e-3 mm from 1024 to 8192 points and the orders were
///   1.94, 1.02). Farther than 0.2 mm from those corners the orders are 2.17, 1.96.
#[test]
fn the_non_star_pores_converge() {
    // Corners of the hourglass's neck.
    let mouths = [[1.0, 0.4], [1.4, 0.4], [1.4, 0.6], [1.0, 0.6]];
    // The two finest resolutions' mean distance is asserted within the 1e-3 mm
    // and within 10× what was measured.
    for (label, end, points, within) in [
        ("c-shape", 10.0, [256, 512, 1024, 2048], 2e-4),
        ("wavy-square", 1.0, [512, 1024, 2048, 4096], 7e-5),
        ("hourglass", 5.0, [256, 512, 1024, 2048], 3e-4),
    ] {
        let runs = ladder(label, end, &points);
        let d = successive(&runs, &[], 0.0);
        let o = orders(&d);
        println!("{label} at {end} d, {points:?} points: mean, largest distance to the next {}; orders {o:.2?}", pairs(&d));
        let finest = d.last().expect("three distances").0;
        assert!(finest < 1e-3 && finest < within, "{label}: {finest:.1e}");
        if label == "hourglass" {
            let away = successive(&runs, &mouths, 0.2);
            let oa = orders(&away);
            println!(
                "{label} farther than 0.2 mm from the neck's corners: {}; orders {oa:.2?}",
                pairs(&away)
            );
            assert!(oa.iter().all(|&o| o > 1.6), "{label}: {oa:?}");
        }
        assert!(o.iter().all(|&o| o > 1.4), "{label}: {o:?}");
    }
}
